"""Chapter 12's live figure: the MIMO T-matrix controller on the four-strut gearbox.

The converged command with ``W = I`` and ``R = r I`` is, with the singular value
decomposition of the sensed transfer ``T = U diag(sigma) V^H``,

    u(r) = -sum_k v_k sigma_k (u_k^H y0) / (sigma_k^2 + r),

so every station's harmonic is ``y0_j - sum_k B_jk / (sigma_k^2 + r)`` with
``B_jk = (T_all v_k)_j sigma_k (u_k^H y0)`` and every actuator's command
``-sum_k C_ik / (sigma_k^2 + r)``, ``C_ik = (v_k)_i sigma_k (u_k^H y0)``: a closed form in
the weighting whose complex coefficients, computed by :mod:`piezoavc.gearbox` for each
flight condition and for actuator 1 working or shorted, are the figure's fixed inputs.
The model is exact, not an interpolation: at any ``r`` it equals
:func:`piezoavc.hhc.converged_command` (``tests/test_gearbox.py``).
"""

from __future__ import annotations

import numpy as np

from ._cache import cached_model
from .spec import Axis, Curve, LiveFigure, MarginLimit, Parameter, SymbolicModel

__all__ = ["CONDITIONS", "SHOWN_STATIONS", "STATES", "gearbox_figure", "gearbox_model", "svd_coefficients"]

#: Flight conditions of the slider, in order (:func:`piezoavc.gearbox.flight_conditions`).
CONDITIONS = ("hover", "transition", "cruise")
#: Actuator 1's state on the slider: 0 shorted (failed), 1 working.
STATES = ("shorted", "working")
#: Stations drawn (indices into :func:`piezoavc.gearbox.medium_helicopter`'s stations).
SHOWN_STATIONS = (
    ("pilot", 0, "fuselage", "solid"),
    ("tail boom", 4, "hub", "solid"),
    ("aft cabin (not sensed)", 5, "limit", "dashed"),
)
N_ACT = 4
N_STATIONS = 6


def svd_coefficients(problem):
    """``(y0_all, B, C, sigma2)`` of the closed form of the module docstring for a
    :class:`piezoavc.gearbox.HarmonicProblem`, padded to four actuators (zero
    coefficients and ``sigma^2 = 1`` for a missing one).

    See Also
    --------
    gearbox_model : the closed form they feed.
    piezoavc.hhc.converged_command : what the closed form equals.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> from piezoavc.live.gearbox_model import svd_coefficients
    >>> frame = gearbox.medium_helicopter()
    >>> p = gearbox.harmonic_problem(frame, gearbox.HubLoad(F_z=100.0), 128.0)
    >>> y0, B, C, sigma2 = svd_coefficients(p)
    >>> B.shape, C.shape
    ((6, 4), (4, 4))
    """
    U, sigma, Vh = np.linalg.svd(problem.T, full_matrices=False)
    n = sigma.size
    projections = U.conj().T @ problem.z0  # u_k^H y0
    V = Vh.conj().T  # columns v_k
    B = np.zeros((problem.z0_all.size, N_ACT), dtype=complex)
    C = np.zeros((N_ACT, N_ACT), dtype=complex)
    B[:, :n] = (problem.T_all @ V) * (sigma * projections)
    full_V = np.zeros((N_ACT, n), dtype=complex)
    full_V[list(problem.actuators)] = V
    C[:, :n] = full_V * (sigma * projections)
    sigma2 = np.ones(N_ACT)
    sigma2[:n] = sigma**2
    return problem.z0_all, B, C, sigma2


def _key(c, a, name):
    return f"{name}_{c}_{a}"


@cached_model
def gearbox_model() -> SymbolicModel:
    """Station accelerations (m/s^2) and actuator field margins against ``x = log10(r / sigma_1^2)``.

    Sliders: ``condition`` (0, 1, 2: :data:`CONDITIONS`) and ``actuator1`` (0 shorted,
    1 working). Fixed inputs per condition ``c`` and state ``a``: ``y0re_j``, ``y0im_j``,
    ``Bre_j_k``, ``Bim_j_k``, ``Cre_i_k``, ``Cim_i_k``, ``s2_k`` and the scale
    ``s1``; ``vlim`` (V), the voltage limit.

    See Also
    --------
    gearbox_figure : the declaration that uses it.
    svd_coefficients : its fixed inputs.

    Examples
    --------
    >>> from piezoavc.live.gearbox_model import gearbox_model
    >>> sorted(gearbox_model().parameters)
    ['actuator1', 'condition']
    """
    import sympy as sp

    x = sp.Symbol("x", real=True)
    condition, actuator = sp.symbols("condition actuator1", real=True)
    fixed = {"vlim": sp.Symbol("vlim", positive=True)}

    def symbol(name):
        fixed.setdefault(name, sp.Symbol(name, real=True))
        return fixed[name]

    def select(expressions):
        """Piecewise over (condition, state): expressions[c][a]."""
        rows = []
        for c in range(len(CONDITIONS)):
            inner = sp.Piecewise((expressions[c][0], actuator < 0.5), (expressions[c][1], True))
            rows.append(inner)
        return sp.Piecewise((rows[0], condition < 0.5), (rows[1], condition < 1.5), (rows[2], True))

    outputs = {}
    station_parts = {}
    for c in range(len(CONDITIONS)):
        for a in range(len(STATES)):
            r = sp.Integer(10) ** x * symbol(_key(c, a, "s1"))
            denominators = [symbol(_key(c, a, f"s2_{k}")) + r for k in range(N_ACT)]
            for j in range(N_STATIONS):
                re = symbol(_key(c, a, f"y0re_{j}")) - sum(
                    symbol(_key(c, a, f"Bre_{j}_{k}")) / d for k, d in enumerate(denominators)
                )
                im = symbol(_key(c, a, f"y0im_{j}")) - sum(
                    symbol(_key(c, a, f"Bim_{j}_{k}")) / d for k, d in enumerate(denominators)
                )
                station_parts[(c, a, j)] = sp.sqrt(re**2 + im**2)
            for i in range(N_ACT):
                re = sum(symbol(_key(c, a, f"Cre_{i}_{k}")) / d for k, d in enumerate(denominators))
                im = sum(symbol(_key(c, a, f"Cim_{i}_{k}")) / d for k, d in enumerate(denominators))
                station_parts[(c, a, f"u{i}")] = sp.sqrt(re**2 + im**2)
    for label, j, _, _ in SHOWN_STATIONS:
        outputs[f"station_{j}"] = select([[station_parts[(c, a, j)] for a in range(2)] for c in range(3)])
    for i in range(N_ACT):
        voltage = select([[station_parts[(c, a, f"u{i}")] for a in range(2)] for c in range(3)])
        outputs[f"voltage_{i}"] = voltage
        outputs[f"field_margin_{i}"] = 1 - voltage / fixed["vlim"]
    return SymbolicModel("gearbox", x, {"condition": condition, "actuator1": actuator}, dict(fixed), outputs)


def gearbox_figure(airframe=None) -> LiveFigure:
    """Chapter 12: the station accelerations and the actuator voltages of the MIMO controller
    against the control weighting ``R = rho sigma_1^2 I`` (``x = log10 rho``), by flight condition,
    actuator 1 working or shorted.

    See Also
    --------
    gearbox_model : its SymPy model.
    piezoavc.live.explore : renders it.

    Examples
    --------
    >>> from piezoavc import live
    >>> figure = live.gearbox_figure()
    >>> [p.name for p in figure.parameters]
    ['condition', 'actuator1']
    """
    from .. import gearbox as gb

    airframe = gb.medium_helicopter() if airframe is None else airframe
    conditions = gb.flight_conditions(airframe)
    fixed = {"vlim": gb.voltage_limit()}
    for c, name in enumerate(CONDITIONS):
        condition = conditions[name]
        omega = gb.forcing(32.0, 4, 1, condition.rotor_speed_factor)
        for a, state in enumerate(STATES):
            devices = gb.Devices("hhc") if state == "working" else gb.Devices("hhc", failed=((0, "shorted"),))
            y0, B, C, sigma2 = svd_coefficients(gb.harmonic_problem(airframe, condition.n_per_rev, omega, devices))
            fixed[_key(c, a, "s1")] = float(sigma2[0])
            for j in range(N_STATIONS):
                fixed[_key(c, a, f"y0re_{j}")], fixed[_key(c, a, f"y0im_{j}")] = float(y0[j].real), float(y0[j].imag)
                for k in range(N_ACT):
                    fixed[_key(c, a, f"Bre_{j}_{k}")], fixed[_key(c, a, f"Bim_{j}_{k}")] = (
                        float(B[j, k].real),
                        float(B[j, k].imag),
                    )
            for i in range(N_ACT):
                for k in range(N_ACT):
                    fixed[_key(c, a, f"Cre_{i}_{k}")], fixed[_key(c, a, f"Cim_{i}_{k}")] = (
                        float(C[i, k].real),
                        float(C[i, k].imag),
                    )
            for k in range(N_ACT):
                fixed[_key(c, a, f"s2_{k}")] = float(sigma2[k])
    declaration = LiveFigure(
        key="gearbox",
        title="MIMO T-matrix control on four struts (Chapter 12)",
        model=gearbox_model,
        x=Axis("control weighting, log₁₀ ρ with R = ρ σ₁² I", "–", -6.0, 3.0, name="log10_rho"),
        y=Axis("acceleration amplitude at N/rev", "m/s²", 1e-6, 1e2, log=True),
        parameters=(
            Parameter(
                "condition",
                "flight condition (0 hover, 1 transition, 2 cruise)",
                "c",
                "–",
                0.0,
                2.0,
                1.0,
                0.0,
                integer=True,
                digits=0,
            ),
            Parameter(
                "actuator1",
                "actuator 1 (0 shorted, 1 working)",
                "act. 1",
                "–",
                0.0,
                1.0,
                1.0,
                1.0,
                integer=True,
                digits=0,
            ),
        ),
        curves=tuple(Curve(f"station_{j}", label, colour, dash) for label, j, colour, dash in SHOWN_STATIONS),
        fixed=fixed,
        readout=Parameter("log10_rho", "read-out weighting", "log₁₀ ρ", "–", -6.0, 3.0, 0.05, 2.0),
        readout_outputs=tuple((f"station_{j}", label, "m/s²", "g4") for label, j, _, _ in SHOWN_STATIONS)
        + tuple((f"voltage_{i}", f"|u{i + 1}|", "V", "f0") for i in range(N_ACT)),
        limits=tuple(
            MarginLimit(f"field_margin_{i}", f"actuator {i + 1} is past its field limit", f"1 − |u{i + 1}|/V_lim", "–")
            for i in range(N_ACT)
        ),
        samples=281,
        alt="Vertical acceleration at the pilot's seat, the tail boom and the unsensed aft cabin against the "
        "control weighting ρ of the four-actuator T-matrix controller, with sliders for the flight condition "
        "and actuator 1 working or shorted.",
    )
    return declaration
