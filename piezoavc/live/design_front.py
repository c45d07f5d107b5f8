"""Chapter 11's live figure: the lightest feasible design against the reduction target.

The front is not a closed form: each point is an optimisation (:func:`piezoavc.design.pareto_front`).
The figure's SymPy model is therefore the piecewise-linear interpolant through the
optimised points, whose values enter as the figure's fixed inputs; between the targets
that were optimised it is an interpolation, not an optimum (the read-out says which
targets were). Sliders: the target (read-out) and which hub load's front. The read-out
gives, for the lightest design, the field and the compression over their limits (1.000:
they bind), the clearance of the stack in the rhombus and the reduction; the band marks the targets above the last feasible one.
"""

from __future__ import annotations

import numpy as np

from ._cache import cached_model
from .spec import Axis, Curve, LiveFigure, MarginLimit, Parameter, SymbolicModel

__all__ = ["N_FRONTS", "N_TARGETS", "QUANTITIES", "front_figure", "front_model"]

#: Number of fronts (hub loads) and of optimised targets per front the model holds.
N_FRONTS, N_TARGETS = 3, 4
#: Interpolated quantities of the lightest design: name -> (label, unit, read-out style).
QUANTITIES = {
    "mass": ("mass of the device (stacks, links, frames, amplifier)", "kg", "f2"),
    "length": ("stack length", "mm", "f0"),
    "field_ratio": ("actuator field / rating window", "", "f3"),
    "stress_ratio": ("largest compression / limit", "", "f3"),
    "clearance": ("stack diameter / AC", "", "f3"),
    "reduction": ("reduction", "dB", "f2"),
}


def _interpolant(x, nodes, values):
    import sympy as sp

    pieces = []
    for j in range(len(nodes) - 1):
        line = values[j] + (values[j + 1] - values[j]) * (x - nodes[j]) / (nodes[j + 1] - nodes[j])
        pieces.append((line, x < nodes[j + 1]) if j < len(nodes) - 2 else (line, True))
    return sp.Piecewise(*pieces)


def _select(index, expressions):
    import sympy as sp

    return sp.Piecewise(*[(e, index < k + 0.5) for k, e in enumerate(expressions[:-1])], (expressions[-1], True))


@cached_model
def front_model() -> SymbolicModel:
    """Piecewise-linear interpolants of each front's quantities in the target ``x`` (dB).

    Fixed inputs: the targets ``t_j``, each front's node values ``<quantity>_<k>_<j>``,
    its last feasible target ``last_<k>``, and the ARIS masses ``aris_<j>``. Slider
    ``front`` (0, 1, 2) selects the front. ``feasible`` = last - x + 0.001 dB (> 0: the curve exists).

    See Also
    --------
    front_figure : the figure that fills the fixed inputs from three fronts.
    piezoavc.design.pareto_front : the fronts.

    Examples
    --------
    >>> from piezoavc.live.design_front import front_model
    >>> m = front_model()
    >>> str(m.sampled), list(m.parameters), list(m.outputs)
    ('target', ['front'], ['mass', 'length', 'field_ratio', 'stress_ratio', 'clearance', 'reduction', 'feasible', 'last', 'aris'])
    >>> len(m.fixed)  # 4 targets, 6 quantities x 3 fronts x 4 targets, 3 last targets, 4 ARIS masses
    83
    """
    import sympy as sp

    x = sp.Symbol("target", real=True)
    front = sp.Symbol("front", real=True)
    t = sp.symbols(f"t_0:{N_TARGETS}", real=True)
    fixed = {f"t_{j}": t[j] for j in range(N_TARGETS)}
    outputs = {}
    for name in QUANTITIES:
        per_front = []
        for k in range(N_FRONTS):
            nodes = sp.symbols(f"{name}_{k}_0:{N_TARGETS}", real=True)
            fixed.update({str(s): s for s in nodes})
            per_front.append(_interpolant(x, t, nodes))
        outputs[name] = _select(front, per_front)
    last = sp.symbols(f"last_0:{N_FRONTS}", real=True)
    fixed.update({str(s): s for s in last})
    outputs["feasible"] = _select(front, [l - x + sp.Rational(1, 1000) for l in last])
    outputs["last"] = _select(front, list(last))
    aris = sp.symbols(f"aris_0:{N_TARGETS}", real=True)
    fixed.update({str(s): s for s in aris})
    outputs["aris"] = _interpolant(x, t, aris)
    return SymbolicModel("design_front", x, {"front": front}, fixed, outputs)


def front_figure(fronts) -> LiveFigure:
    """The live figure of ``fronts``: a sequence of three :class:`~piezoavc.design.ParetoFront`
    on the same four targets (increasing hub loads), each feasible at its lowest target.

    See Also
    --------
    piezoavc.design.pareto_front : the fronts (one per hub load).
    front_model : its SymPy model.

    Examples
    --------
    Chapter 11 builds it from :func:`piezoavc.design.pareto_front` (seconds per front,
    so not run here):

    >>> from piezoavc import design
    >>> from piezoavc.live.design_front import front_figure
    >>> fronts = [design.pareto_front(targets, requirements) for requirements in three_loads]  # doctest: +SKIP
    >>> front_figure(fronts).parameters[0].name  # doctest: +SKIP
    'front'

    Anything but three fronts is refused:

    >>> front_figure([])
    Traceback (most recent call last):
    ...
    ValueError: fronts must be 3 piezoavc.design.ParetoFront
    """
    from .. import design as dz

    fronts = list(fronts)
    if len(fronts) != N_FRONTS or not all(isinstance(f, dz.ParetoFront) for f in fronts):
        raise ValueError(f"fronts must be {N_FRONTS} piezoavc.design.ParetoFront")
    targets = fronts[0].targets_db
    if targets.size != N_TARGETS or any(not np.array_equal(f.targets_db, targets) for f in fronts):
        raise ValueError(f"every front must have the same {N_TARGETS} targets")
    fixed = {f"t_{j}": float(t) for j, t in enumerate(targets)}
    labels = []
    for k, front in enumerate(fronts):
        feasible = [r.feasible for r in front.results]
        if not feasible[0]:
            raise ValueError(f"front {k} has no feasible design at its lowest target")
        last = max(j for j, ok in enumerate(feasible) if ok)
        fixed[f"last_{k}"] = float(targets[last])
        labels.append(f"{k} → {front.requirements.hub_load:g} N")
        for j, result in enumerate(front.results):
            source = front.results[min(j, last)]  # beyond the last feasible: not drawn (valid)
            ev, req, d = source.evaluation, source.requirements, source.design
            values = {
                "mass": source.mass,
                "length": d.length * 1e3,
                "field_ratio": float(ev.actuator_field[0] / ev.field_limit[0]),
                "stress_ratio": float(ev.maximum_stress[0]) / req.load_path.compressive_stress_limit,
                "clearance": d.diameter / (float(ev.tan_psi[0]) * d.b),
                "reduction": float(ev.reduction_db[0]),
            }
            for name, value in values.items():
                fixed[f"{name}_{k}_{j}"] = float(value)
    for j, mass in enumerate(fronts[0].aris_mass):
        fixed[f"aris_{j}"] = float(mass)
    low, high = float(targets[0]), float(targets[-1])
    readout = Parameter("target", "reduction target", "Γ", "dB", low, high, 0.1, float(targets[-2]), digits=1)
    return LiveFigure(
        key="design",
        title="Lightest feasible design against the reduction target (chapter 11)",
        model=front_model,
        x=Axis("fuselage reduction target", "dB", low, high, name="target"),
        y=Axis("mass", "kg", 0.1, 1000.0, log=True),
        parameters=(
            Parameter(
                "front",
                "front (hub load): " + ", ".join(labels),
                "i",
                "–",
                0.0,
                float(N_FRONTS - 1),
                1.0,
                float(N_FRONTS - 1),
                integer=True,
                digits=0,
            ),
        ),
        curves=(
            Curve("mass", "lightest feasible device", "active"),
            Curve("aris", "ARIS absorber, same reduction", "passive", dash="dashed"),
        ),
        fixed=fixed,
        readout=readout,
        readout_outputs=tuple((name, label, unit, style) for name, (label, unit, style) in QUANTITIES.items()),
        limits=(
            MarginLimit(
                "feasible",
                "no feasible design found above this target",
                "last feasible target − R",
                "dB",
                boundary="last",
                boundary_parameter="target",
            ),
        ),
        valid="feasible",
        alt="Mass of the lightest feasible device against the reduction target, with the ARIS absorber mass.",
    )
