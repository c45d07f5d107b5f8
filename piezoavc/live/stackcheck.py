"""Chapter 9's interactive figure: what an error in the stack constants does to the notch.

The 1D stack model (the paper's) and the axisymmetric model (:mod:`piezoavc.axisymmetric`)
give feedback stiffnesses F_0 (from c1) and F_1 (from c2) a few percent apart, while F^s
(from a1) hardly moves. The optimum gain cancels the support stiffness exactly, so the
fuselage response at the forcing against the gain has a sharp notch whose position
depends on F_0 and F_1. This figure draws that response with sliders for relative
changes of F_0 and F_1 away from the 1D values; the defaults are the axisymmetric
model's changes (periodic-cell estimate of the 101-layer stack), the dashed curve is the
1D model.

The SymPy model is :func:`piezoavc.live.models.active_gain_model` with
``F_0 -> F_0 (1 + dF0/100)`` and ``F_1 -> F_1 (1 + dF1/100)`` and the phase fixed at
180 deg; nothing else is typed here. Kept in its own module (not in
:data:`piezoavc.live.figures.FIGURES`) so that the axisymmetric FE, which needs
scikit-fem, is imported only by chapter 9.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..dynamics import Helicopter, active_response, excitation_ratio, optimum_gain
from ..mechanism import FeedbackStiffness, Mechanism, feedback_stiffness
from ..stack import Stack, stack_constants
from . import models
from ._cache import cached_model
from .spec import Axis, Curve, LiveFigure, MarginLimit, Parameter, Reference, SymbolicModel

__all__ = ["axisymmetric_changes", "stack_check_figure", "stack_check_model"]


@cached_model
def stack_check_model() -> SymbolicModel:
    """log10 |x1''|, log10 |x2''| (acceleration ratios) at the forcing against |G| (eta = 180 deg) with F_0, F_1 changed by dF0, dF1 %.

    Sampled ``gain`` (V/V); sliders ``dF0``, ``dF1`` (%); fixed as
    :func:`piezoavc.live.models.active_gain_model` (``phase_deg`` among them).

    See Also
    --------
    piezoavc.live.models.active_gain_model : the model it changes.
    stack_check_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.stackcheck import stack_check_model
    >>> m = stack_check_model()
    >>> str(m.sampled), list(m.parameters), "phase_deg" in m.fixed
    ('|G|', ['dF0', 'dF1'], True)
    """
    import sympy as sp

    base = models.active_gain_model()
    dF0, dF1 = sp.symbols("dF0 dF1", real=True)
    F0, F1 = base.fixed["F0"], base.fixed["F1"]
    changed = {F0: F0 * (1 + dF0 / 100), F1: F1 * (1 + dF1 / 100)}
    outputs = {name: expression.subs(changed) for name, expression in base.outputs.items()}
    fixed = dict(base.fixed)
    fixed["phase_deg"] = base.parameters["phase_deg"]
    return SymbolicModel("stack_check", base.sampled, {"dF0": dF0, "dF1": dF1}, fixed, outputs)


def axisymmetric_changes(stack: Stack = Stack(), mechanism: Mechanism = Mechanism()) -> tuple[float, float]:
    """``(dF0, dF1)`` in % of the axisymmetric model's feedback stiffnesses against the 1D model's.

    From the periodic-cell estimate of ``stack`` (:func:`piezoavc.axisymmetric.periodic_estimate`).

    See Also
    --------
    piezoavc.axisymmetric.periodic_estimate : the corrected stack constants.
    piezoavc.dynamics.feedback_constants : the stiffnesses compared.
    stack_check_figure : the figure whose sliders start there.

    Examples
    --------
    The paper's stack and rhombus: F_0 about 0.9 % stiffer, F_1 about 2.5 % softer.

    >>> from piezoavc.live.stackcheck import axisymmetric_changes
    >>> [round(change, 2) for change in axisymmetric_changes()]
    [0.88, -2.47]
    """
    from .. import axisymmetric as ax

    one_d = feedback_stiffness(stack_constants(stack), mechanism)
    axi = feedback_stiffness(ax.periodic_estimate(stack, ax.cell_constants(stack)), mechanism)
    return 100.0 * (axi.F0 / one_d.F0 - 1.0), 100.0 * (axi.F1 / one_d.F1 - 1.0)


def stack_check_figure(
    stack: Stack = Stack(),
    mechanism: Mechanism = Mechanism(),
    helicopter: Helicopter | None = None,
    changes: tuple[float, float] | None = None,
) -> LiveFigure:
    """Chapter 9: fuselage and hub response at the forcing against |G| near the optimum.

    ``changes``: default slider values ``(dF0, dF1)`` in % (default
    :func:`axisymmetric_changes`); the dashed references are the 1D model's curves and
    the 1D optimum gain.

    See Also
    --------
    axisymmetric_changes : the default slider values.
    stack_check_model : its SymPy model.
    piezoavc.live.figures.stability_figure : the same response over the whole gain range.

    Examples
    --------
    >>> from piezoavc.live.stackcheck import stack_check_figure
    >>> f = stack_check_figure()
    >>> [(p.name, p.low, p.high, p.default) for p in f.parameters]
    [('dF0', -10.0, 10.0, 0.88), ('dF1', -10.0, 10.0, -2.47)]
    >>> f.readout.name, f.readout.default  # the 1D optimum gain, V/V
    ('gain', 24.69)
    """
    helicopter = helicopter or Helicopter()
    feedback: FeedbackStiffness = feedback_stiffness(stack_constants(stack), mechanism)
    forcing = excitation_ratio(feedback, helicopter)
    dF0, dF1 = axisymmetric_changes(stack, mechanism) if changes is None else changes
    declaration = LiveFigure(
        key="stack_check",
        title="Response at the forcing near the optimum gain: 1D against corrected constants",
        model=stack_check_model,
        x=Axis("feedback gain |G| (η = 180°)", "V/V", 20.0, 30.0, name="gain"),
        y=Axis("acceleration ratio at the forcing, log₁₀ |ẍ|", "–", -4.0, 2.0),
        parameters=(
            Parameter("dF0", "change of the actuator stiffness", "δF₀/F₀", "%", -10.0, 10.0, 0.01, round(dF0, 2)),
            Parameter("dF1", "change of the gain stiffness", "δF₁/F₁", "%", -10.0, 10.0, 0.01, round(dF1, 2)),
        ),
        curves=(Curve("log10_a1", "hub log₁₀|ẍ₁|", "hub"), Curve("log10_a2", "fuselage log₁₀|ẍ₂|", "fuselage")),
        fixed={
            "r": forcing,
            "mu": helicopter.mu,
            "zeta": helicopter.zeta,
            "K": helicopter.K,
            "Fs": feedback.Fs,
            "F0": feedback.F0,
            "F1": feedback.F1,
            "phase_deg": 180.0,
        },
        readout=Parameter(
            "gain", "read-out gain", "|G|", "V/V", 20.0, 30.0, 0.01, round(optimum_gain(feedback, helicopter), 2)
        ),
        readout_outputs=(
            ("log10_a2", "fuselage log₁₀|ẍ₂|", "", "f3"),
            ("log10_a1", "hub log₁₀|ẍ₁|", "", "f3"),
            ("static_margin", "K + Re F̃", "N/m", "p4"),
        ),
        limits=(
            MarginLimit(
                "static_margin",
                "statically divergent",
                "K + Re F̃",
                "N/m",
                boundary="divergence_gain",
                boundary_parameter="gain",
            ),
        ),
        samples=800,
        alt="Hub and fuselage response at the forcing against the gain near the optimum, with sliders for "
        "changes of F0 and F1; dashed: the 1D constants.",
    )
    grid = declaration.grid()
    one_d = active_response(forcing, grid, 180.0, constants=feedback, helicopter=helicopter)
    return replace(
        declaration,
        references=(
            Reference("fuselage, 1D constants", "fuselage", x=tuple(grid), y=tuple(np.log10(np.abs(one_d.a2)))),
            Reference("hub, 1D constants", "hub", x=tuple(grid), y=tuple(np.log10(np.abs(one_d.a1)))),
            Reference("optimum gain, 1D", "paper", x=float(optimum_gain(feedback, helicopter)), dash="dotted"),
        ),
    )
