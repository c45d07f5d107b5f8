"""An interactive figure, declared once and rendered twice.

A :class:`LiveFigure` names its sliders (:class:`Parameter`: label, unit, range, step,
default), the sampled axis, the plotted curves and the physical limits of the model, and
points at a :class:`SymbolicModel` built from the package's SymPy expressions. From that
one declaration

- :func:`piezoavc.live.bokeh_figure.render` makes the kernel-free figure of the HTML book:
  Bokeh sliders whose ``CustomJS`` runs JavaScript generated from the model
  (:mod:`piezoavc.live.codegen`);
- :class:`piezoavc.live.kernel.KernelFigure` makes the figure of a running notebook:
  ipywidgets sliders driving a matplotlib figure through the model lambdified for NumPy
  (:func:`piezoavc._lambdify.numeric_function`).

No range, label or formula is written twice: both renderers read this declaration, and
both evaluate the same SymPy expressions. :func:`evaluate` is the NumPy evaluation, which
the tests hold against the package's own functions (``active_response`` and friends).

Limits ("physics says where it stops"): a :class:`MarginLimit` is reached where a model
output (a margin such as K + Re F-tilde) is <= 0 at the current sliders; a
:class:`TableLimit` where a slider reaches a boundary tabulated against another slider
(the oscillatory stability boundary of the causal loop, computed by
:mod:`piezoavc.control`). Both renderers shade the plot and say which limit, with the
boundary value.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache

import numpy as np

from .. import _validate

__all__ = [
    "Axis",
    "Curve",
    "LiveFigure",
    "MarginLimit",
    "Parameter",
    "Reference",
    "SymbolicModel",
    "TableLimit",
    "evaluate",
    "evaluate_model",
    "format_number",
    "limit_status",
    "numeric_model",
    "readout_text",
]


def format_number(value: float, style: str) -> str:
    """``style`` ``"f3"``, ``"e4"``, ``"g4"`` or ``"p4"``: fixed, exponent, significant digits,
    or significant digits with a typeset power of ten (the book's read-outs: no e-notation).

    ``"p4"`` writes 4 significant digits, plainly from 0.001 to 10 000 and otherwise as
    ``1.052 × 10⁵`` (as :func:`piezoavc.plots.page.power_of_ten` does in prose). The
    JavaScript read-outs use ``toFixed``, ``toExponential``, ``toPrecision`` and the same
    power-of-ten rule with the same digits (:func:`piezoavc.live.bokeh_figure.render`).

    See Also
    --------
    readout_text : the read-out that formats its values with this.

    Examples
    --------
    >>> from piezoavc.live.spec import format_number
    >>> format_number(1234.5678, "f3"), format_number(1234.5678, "e4"), format_number(1234.5678, "g4")
    ('1234.568', '1.2346e+03', '1235')
    >>> format_number(105213.7, "p4"), format_number(-1.6e-8, "p4"), format_number(0.25, "p4")
    ('1.052 × 10⁵', '-1.600 × 10⁻⁸', '0.2500')
    """
    kind, digits = style[0], int(style[1:])
    if not math.isfinite(value):
        return "–"
    if kind == "p":
        return _power_of_ten(value, digits)
    return format(value, f".{digits}{kind}")


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _power_of_ten(value: float, digits: int) -> str:
    """``value`` with ``digits`` significant digits, a power of ten in superscripts outside 0.001-10 000."""
    if value == 0.0:
        return "0"
    exponent = math.floor(math.log10(abs(value)))
    mantissa = float(f"{value / 10.0**exponent:.{digits - 1}f}")
    if abs(mantissa) >= 10.0:  # 9.9996 rounded up to 10.000
        mantissa, exponent = mantissa / 10.0, exponent + 1
    if -3 <= exponent <= 4:
        return f"{value:.{max(digits - 1 - exponent, 0)}f}"
    return f"{mantissa:.{digits - 1}f} × 10" + str(exponent).translate(_SUPERSCRIPT)


@dataclass(frozen=True)
class Parameter:
    """A slider: ``name`` is the model argument it drives (a JavaScript identifier).

    ``label`` in words, ``symbol`` its symbol (Unicode, no LaTeX), ``unit`` ("–" when
    dimensionless), the range ``[low, high]``, ``step`` and ``default``; ``integer``
    sliders move in whole steps. ``digits``: decimals of the read-out.
    """

    name: str
    label: str
    symbol: str
    unit: str
    low: float
    high: float
    step: float
    default: float
    integer: bool = False
    digits: int = 2

    def __post_init__(self):
        for attribute in ("low", "high", "step", "default"):
            object.__setattr__(
                self, attribute, _validate.finite(f"{self.name}.{attribute}", getattr(self, attribute), self.unit)
            )
        if not self.low < self.high or self.step <= 0.0:
            raise ValueError(
                f"parameter {self.name!r} needs low < high and step > 0; "
                f"got [{self.low:g}, {self.high:g}], step {self.step:g}"
            )
        self.check(self.default)

    @property
    def title(self) -> str:
        """Slider title, e.g. ``"feedback gain |G| (V/V)"``."""
        return f"{self.label} {self.symbol} ({self.unit})"

    def check(self, value) -> float:
        """``value`` as a float in the range, else ``ValueError`` naming the parameter."""
        value = _validate.in_range(self.name, value, self.low, self.high, self.unit)
        if self.integer and value != round(value):
            raise ValueError(f"{self.name} must be a whole number in [{self.low:g}, {self.high:g}]; got {value:g}")
        return value


@dataclass(frozen=True)
class Axis:
    """An axis: ``label`` and ``unit`` as on :class:`Parameter`, fixed range, ``log`` scale.

    ``name``: for the sampled axis, the parameter name of the sampled variable (so that a
    limit on it can be drawn as a band of the axis).
    """

    label: str
    unit: str
    low: float
    high: float
    log: bool = False
    name: str = ""

    @property
    def title(self) -> str:
        return f"{self.label} ({self.unit})"


@dataclass(frozen=True)
class Curve:
    """A plotted model output: ``color`` a key of :data:`piezoavc.style.COLORS`."""

    output: str
    label: str
    color: str
    dash: str = "solid"


@dataclass(frozen=True)
class Reference:
    """A fixed curve drawn under the live ones (the baseline, a paper value, a limit).

    ``x`` and ``y`` are computed by the caller from the package; ``y`` alone (a
    number) draws a horizontal line, ``x`` alone a vertical one.
    """

    label: str
    color: str
    x: tuple | float | None = None
    y: tuple | float | None = None
    dash: str = "dashed"
    marker: str | None = None


@dataclass(frozen=True)
class MarginLimit:
    """Reached where the model output ``margin`` (in ``unit``) is <= 0 at the sliders.

    ``boundary``: an output giving the boundary value of ``boundary_parameter`` at the
    other sliders (nan where there is none), for the read-out.
    """

    margin: str
    message: str
    margin_label: str
    unit: str
    boundary: str | None = None
    boundary_parameter: str | None = None


@dataclass(frozen=True)
class TableLimit:
    """Reached where slider ``compared`` >= the boundary tabulated against slider ``along``.

    ``values`` and ``boundaries`` (same length, ``values`` increasing) come from the
    package; between samples the boundary is interpolated linearly; nan: no boundary.
    """

    along: str
    compared: str
    values: tuple
    boundaries: tuple
    message: str


@dataclass(frozen=True)
class SymbolicModel:
    """SymPy expressions of a figure: outputs as functions of the sampled variable,
    the sliders and fixed inputs.

    ``sampled``: the symbol of the horizontal axis; ``parameters`` and ``fixed``: name ->
    symbol (names are the :class:`Parameter` names and the keys of the figure's fixed
    values); ``outputs``: name -> real SymPy expression.
    """

    name: str
    sampled: object
    parameters: Mapping[str, object]
    fixed: Mapping[str, object]
    outputs: Mapping[str, object]

    @property
    def arguments(self) -> tuple:
        """Every symbol in the order of the generated functions: sampled, sliders, fixed."""
        return (self.sampled, *self.parameters.values(), *self.fixed.values())


@dataclass(frozen=True)
class LiveFigure:
    """The one declaration of an interactive figure (see the module docstring).

    ``model``: a zero-argument, cached builder of the :class:`SymbolicModel`;
    ``x``: the sampled axis (the model's ``sampled`` variable, ``samples`` points);
    ``fixed``: numeric values of the model's fixed symbols (SI, by name);
    ``readout``: a slider in the units of ``x`` that places a marker on every curve and
    reads the outputs there; ``readout_outputs``: (output, label, unit, style of
    :func:`format_number`) shown in
    the text read-out; ``limits`` and ``references`` as their classes say; ``valid``: an
    output that is > 0 where the model describes a physical system: the curves stop
    where it is not (the rhombus that cannot close, say).
    """

    key: str
    title: str
    model: Callable[[], SymbolicModel]
    x: Axis
    y: Axis
    parameters: tuple[Parameter, ...]
    curves: tuple[Curve, ...]
    fixed: Mapping[str, float]
    readout: Parameter | None = None
    readout_outputs: tuple = ()
    limits: tuple = ()
    references: tuple[Reference, ...] = ()
    samples: int = 600
    valid: str | None = None
    alt: str = ""

    def __post_init__(self):
        names = [p.name for p in self.parameters]
        if len(set(names)) != len(names) or (self.readout and self.readout.name in names):
            raise ValueError(f"figure {self.key!r}: parameter names must be unique; got {names}")
        _validate.integer_at_least("samples", self.samples, 2)
        object.__setattr__(self, "fixed", {k: _validate.finite(k, v) for k, v in self.fixed.items()})

    def parameter(self, name: str) -> Parameter:
        for parameter in (*self.parameters, *((self.readout,) if self.readout else ())):
            if parameter.name == name:
                return parameter
        raise ValueError(f"figure {self.key!r} has no parameter {name!r}")

    def values(self, **given) -> dict[str, float]:
        """Slider values: the defaults, replaced by ``given`` (each checked against its range)."""
        known = {p.name for p in self.parameters} | ({self.readout.name} if self.readout else set())
        unknown = set(given) - known
        if unknown:
            raise ValueError(
                f"figure {self.key!r} has no parameter(s) {sorted(unknown)}; its parameters are {sorted(known)}"
            )
        values = {p.name: p.default for p in self.parameters}
        if self.readout:
            values[self.readout.name] = self.readout.default
        values.update({name: self.parameter(name).check(value) for name, value in given.items()})
        return values

    def grid(self) -> np.ndarray:
        """The sampled values of the horizontal axis."""
        if self.x.log:
            return np.geomspace(self.x.low, self.x.high, self.samples)
        return np.linspace(self.x.low, self.x.high, self.samples)


@cache
def numeric_model(builder: Callable[[], SymbolicModel]):
    """The model lambdified once for NumPy: ``f(sampled, *parameters, *fixed) -> tuple``.

    See Also
    --------
    evaluate_model : the outputs by name, with the validity mask.
    evaluate : the outputs of a figure, by name.

    Examples
    --------
    >>> from piezoavc.live.models import stack_model
    >>> from piezoavc.live.spec import numeric_model
    >>> f = numeric_model(stack_model)
    >>> f is numeric_model(stack_model)  # cached
    True
    """
    from ._cache import numeric_function  # lambdify's code kept on disk

    model = builder()
    return numeric_function(model.arguments, list(model.outputs.values()))


def evaluate_model(builder, x, values, fixed, valid=None, curves=()) -> dict[str, np.ndarray]:
    """Every output of the model ``builder`` at the sampled ``x`` (array), slider ``values``
    and ``fixed`` inputs (dicts by name); ``curves`` (output names) are NaN where ``valid``
    (an output) is not > 0. What :func:`evaluate` does for a declaration.

    See Also
    --------
    evaluate : the same for a :class:`LiveFigure` (its sliders, fixed values, grid).
    numeric_model : the lambdified model it calls.

    Examples
    --------
    The fuselage response of chapter 4 at r = 1, |G| = 23 V/V, eta = 180 deg, against
    :func:`piezoavc.active_response`:

    >>> import numpy as np, piezoavc
    >>> from piezoavc.live import figures
    >>> from piezoavc.live.models import active_model
    >>> from piezoavc.live.spec import evaluate_model
    >>> f = figures.active_figure()
    >>> out = evaluate_model(active_model, [1.0], {"gain": 23.0, "phase_deg": 180.0}, f.fixed)
    >>> a2 = piezoavc.active_response(1.0, 23.0, 180.0).a2
    >>> round(float(out["log10_a2"][0]), 4), round(float(np.log10(abs(a2))), 4)
    (0.6606, 0.6606)
    """
    model = builder()
    x = np.atleast_1d(np.asarray(x, dtype=float))
    arguments = [values[name] for name in model.parameters] + [fixed[name] for name in model.fixed]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        columns = numeric_model(builder)(x, *arguments)
    out = {
        name: np.broadcast_to(np.asarray(column, dtype=float), x.shape).copy()
        for name, column in zip(model.outputs, columns)
    }
    if valid:
        outside = ~(out[valid] > 0.0)
        for name in curves:
            out[name][outside] = np.nan
    return out


def evaluate(figure: LiveFigure, x=None, **given) -> dict[str, np.ndarray]:
    """Every model output at the sampled ``x`` (default: the figure's grid) and sliders.

    See Also
    --------
    evaluate_model : the same for a model builder and explicit values.
    readout_text : the outputs at the read-out slider, as text.

    Examples
    --------
    Chapter 2's stack at t_p = 1 mm (101 layers, metal 0.5 mm): 51 metal and 50 piezo layers.

    >>> from piezoavc.live import figures
    >>> from piezoavc.live.spec import evaluate
    >>> out = evaluate(figures.stack_figure(), [1.0])
    >>> float(out["n_metal"][0]), float(out["n_piezo"][0]), round(float(out["b1_rel"][0]), 4)
    (51.0, 50.0, 0.6667)
    """
    values = figure.values(**given)
    x = figure.grid() if x is None else x
    return evaluate_model(figure.model, x, values, figure.fixed, figure.valid, [c.output for c in figure.curves])


def limit_status(figure: LiveFigure, **given) -> tuple[str | None, str]:
    """``(message, text)`` of the first limit reached at the sliders, or ``(None, "")``.

    ``text`` names the limit and gives the value that decides it, e.g.
    ``"statically divergent: K + Re F̃ = -3.1e+04 N/m ≤ 0 (boundary |G| = 24.83)"``.

    See Also
    --------
    MarginLimit, TableLimit : the limits it checks.
    readout_text : the other text of the figure.

    Examples
    --------
    >>> from piezoavc.live import figures
    >>> from piezoavc.live.spec import limit_status
    >>> s = figures.stability_figure()
    >>> limit_status(s)
    (None, '')
    >>> limit_status(s, gain=40.0)
    ('statically divergent', 'statically divergent: K + Re F̃ = ... N/m ≤ 0 (boundary |G| = 24.83 V/V)')
    """
    values = figure.values(**given)
    at = None
    for limit in figure.limits:
        if isinstance(limit, MarginLimit):
            if at is None:
                x = values[figure.readout.name] if figure.readout else figure.grid()[0]
                at = {k: float(v[0]) for k, v in evaluate(figure, [x], **given).items()}
            margin = at[limit.margin]
            if margin <= 0.0:
                text = f"{limit.message}: {limit.margin_label} = {margin:.4g} {limit.unit} ≤ 0"
                if limit.boundary and math.isfinite(at[limit.boundary]):
                    parameter = figure.parameter(limit.boundary_parameter)
                    text += f" (boundary {parameter.symbol} = {at[limit.boundary]:.4g} {parameter.unit})"
                return limit.message, text
        else:
            boundary = float(np.interp(values[limit.along], limit.values, limit.boundaries))
            if math.isfinite(boundary) and values[limit.compared] >= boundary:
                parameter = figure.parameter(limit.compared)
                return limit.message, (
                    f"{limit.message}: {parameter.symbol} = "
                    f"{values[limit.compared]:.4g} ≥ {boundary:.4g} {parameter.unit}"
                )
    return None, ""


def readout_text(figure: LiveFigure, **given) -> str:
    """The text read-out at the read-out slider: each ``readout_outputs`` value.

    See Also
    --------
    format_number : the formatting of each value.
    limit_status : the limit text.

    Examples
    --------
    >>> from piezoavc.live import figures
    >>> from piezoavc.live.spec import readout_text
    >>> readout_text(figures.stack_figure())
    'At t_p = 1.50 mm: metal layers = 51, piezo layers = 50, a₁ = ... m/N, b₁ = 7.900 V/N, ...'
    """
    values = figure.values(**given)
    if not figure.readout:
        return ""
    x = values[figure.readout.name]
    at = {k: float(v[0]) for k, v in evaluate(figure, [x], **given).items()}
    parts = [
        f"{label} = {format_number(at[output], style)}{' ' + unit if unit else ''}"
        for output, label, unit, style in figure.readout_outputs
    ]
    unit = "" if figure.readout.unit == "–" else f" {figure.readout.unit}"
    head = f"At {figure.readout.symbol} = {x:.{figure.readout.digits}f}{unit}"
    return head + ": " + ", ".join(parts) + "."
