"""How fragile are the optima? One-parameter sensitivity of the active loop and the ARIS.

Both devices are *designed* on the nominal model (Table 3, the paper's stack): the
active loop at ``eta = 180 deg`` with the gain ``|G*| = (K + F^s + F_0)/F_1`` that
zeroes the net stiffness (:func:`piezoavc.optimum_gain`, the paper's 24.8), the
passive ARIS with the absorber mass ``M_A*`` that puts its anti-resonance at the
forcing (the paper's 1.3 kg). Then one parameter of the *real* system is changed by
a relative amount ``delta`` while the design is kept, and three things are recorded:

- the optimum of the perturbed system (where the design should have been),
- the fuselage vibration reduction at the forcing frequency,
  ``20 log10(|a2| without device / |a2| with device)`` in dB, and
- for the active loop, whether the closed loop is still stable (eta = 180 deg is a
  pure gain in every realisation of :mod:`piezoavc.control`, so this is exactly
  ``K + F-tilde > 0``); an unstable loop has no steady state and its reduction is
  reported as ``nan``. The nominal optimum itself has ``K + F-tilde = 0``, a pole at
  s = 0: marginally stable, counted as not stable.

Parameters (:data:`ACTIVE_PARAMETERS`, :data:`PASSIVE_PARAMETERS`): the support
stiffness ``K``, the masses ``M_H``, ``M_F`` (and the absorber's ``M_A``), the
piezoelectric constants ``c33``, ``e33``, ``eps33`` of PZT-5H (their effect on
F^s, F_0, F_1 is derived through the FE stack constants and applied as a ratio to
the paper's feedback stiffnesses), and ``omega``, a detuning of the forcing
frequency (rotor speed) away from the design frequency.

Several parameters at once (:func:`combined`): every parameter of
:data:`COMBINED_PARAMETERS` is changed together, for the corners of a box
(:func:`box_corners`) or for seeded uniform draws inside it (:func:`monte_carlo`).
Both devices meet the same real system: the active loop sees the changed K, masses,
ceramic and forcing, the ARIS the changed K, masses, absorber mass and forcing.

The book's one robustness study of several parameters at once is
:func:`piezoavc.uncertainty.study` (the ceramic as a material, nine factors uniform in
+-5 %, the loop backed off to a stated margin, the ARIS tuned, shares with their
standard error); :func:`combined` stays for the one-parameter-at-a-time chapter until
its multi-parameter results move to :func:`piezoavc.uncertainty.study`.
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from . import _validate
from .dynamics import Helicopter, active_response, excitation_ratio, feedback_constants, optimum_gain, passive_response
from .material import PZT5H
from .mechanism import FeedbackStiffness, Mechanism, feedback_stiffness
from .stack import Stack, stack_constants

__all__ = [
    "ACTIVE_PARAMETERS",
    "PASSIVE_PARAMETERS",
    "COMBINED_PARAMETERS",
    "LEVER_RATIO",
    "Nominal",
    "optimum_absorber_mass",
    "nominal",
    "perturbed",
    "ActiveSensitivity",
    "PassiveSensitivity",
    "active_sensitivity",
    "passive_sensitivity",
    "worst_case",
    "robust_gain_factor",
    "Combined",
    "box_corners",
    "monte_carlo",
    "combined",
]

#: Parameters perturbed in :func:`active_sensitivity`.
ACTIVE_PARAMETERS = ("K", "M_H", "M_F", "c33", "e33", "eps33", "omega")
#: Parameters perturbed in :func:`passive_sensitivity`.
PASSIVE_PARAMETERS = ("K", "M_H", "M_F", "M_A", "omega")
_MATERIAL_PARAMETERS = ("c33", "e33", "eps33")
#: The paper's lever ratio L2/L1 of the ARIS.
LEVER_RATIO = 12.5
#: Every parameter of either device, in the column order of :func:`combined`.
COMBINED_PARAMETERS = ("K", "M_H", "M_F", "M_A", "c33", "e33", "eps33", "omega")


class Nominal(NamedTuple):
    """The nominal design: helicopter, feedback stiffnesses (N/m), forcing (rad/s),
    optimum gain |G*| (V/V) and optimum absorber mass M_A* (kg)."""

    helicopter: Helicopter
    feedback: FeedbackStiffness
    omega: float
    gain: float
    absorber_mass: float


def optimum_absorber_mass(
    r, helicopter: Helicopter = Helicopter(), lever_ratio=LEVER_RATIO, bounds=(0.05, 20.0)
) -> float:
    """Absorber mass (kg) minimising the fuselage response of the ARIS at ``r``.

    A log-spaced scan brackets the anti-resonance, which is then refined with a
    bounded scalar minimisation of ``log |x2|`` (the notch is as deep as the
    damping allows, so the minimum is sharp).

    See Also
    --------
    nominal : uses it for the nominal ARIS.
    piezoavc.reproduction.passive_minimum_mass : the same by golden section.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.robustness import optimum_absorber_mass
    >>> round(optimum_absorber_mass(piezoavc.excitation_ratio()), 2)  # kg
    1.29
    """
    from scipy.optimize import minimize_scalar

    r = _validate.positive("r", r)
    low, high = (_validate.positive("bounds", b, "kg") for b in bounds)
    masses = np.geomspace(low, high, 4001)
    values = np.abs(passive_response(r, masses, lever_ratio, helicopter).x2)
    k = int(np.argmin(values))
    a, b = masses[max(k - 1, 0)], masses[min(k + 1, masses.size - 1)]
    result = minimize_scalar(
        lambda m: np.log(abs(complex(passive_response(r, m, lever_ratio, helicopter).x2))),
        bounds=(a, b),
        method="bounded",
        options={"xatol": 1e-12 * b},
    )
    return float(result.x)


def nominal(constants="paper", helicopter: Helicopter = Helicopter()) -> Nominal:
    """The nominal design of both devices (see the module docstring).

    See Also
    --------
    perturbed : the real system around it.
    active_sensitivity : the loop in the perturbed systems.

    Examples
    --------
    >>> from piezoavc import robustness
    >>> design = robustness.nominal()
    >>> round(design.gain, 2), round(design.absorber_mass, 2)
    (24.83, 1.29)
    """
    feedback = feedback_constants(constants)
    omega = excitation_ratio(feedback, helicopter) * helicopter.omega_ref
    return Nominal(
        helicopter,
        feedback,
        omega,
        optimum_gain(feedback, helicopter),
        optimum_absorber_mass(omega / helicopter.omega_ref, helicopter),
    )


def _material_ratio(parameter: str, delta: float) -> np.ndarray:
    """Relative change of (F^s, F_0, F_1) when one PZT-5H constant changes by ``delta``."""
    return _material_ratio_kept(parameter, float(delta))


@lru_cache(maxsize=4096)
def _material_ratio_kept(parameter: str, delta: float) -> np.ndarray:
    # Kept per process (read-only): the sensitivity sweeps ask for the same few changes at every gain.
    ratio = _materials_ratio({parameter: delta})
    ratio.setflags(write=False)
    return ratio


def _materials_ratio(deltas) -> np.ndarray:
    """Relative change of (F^s, F_0, F_1) when PZT-5H constants change by ``deltas[name]`` together."""
    base = np.array(feedback_stiffness(stack_constants(Stack()), Mechanism()))
    material = dataclasses.replace(
        PZT5H, **{name: getattr(PZT5H, name) * (1.0 + delta) for name, delta in deltas.items()}
    )
    changed = np.array(feedback_stiffness(stack_constants(Stack(material=material)), Mechanism()))
    return changed / base


def perturbed(parameter: str, delta: float, design: Nominal):
    """``(helicopter, feedback, omega, absorber_mass)`` of the real system, ``parameter`` x (1 + delta).

    See Also
    --------
    nominal : the design.
    active_sensitivity : the reduction in each perturbed system.

    Examples
    --------
    >>> from piezoavc import robustness
    >>> design = robustness.nominal()
    >>> h, feedback, omega, mass = robustness.perturbed('omega', 0.05, design)
    >>> round(omega / design.omega, 12)
    1.05
    """
    _validate.choice("parameter", parameter, ACTIVE_PARAMETERS + ("M_A",))
    delta = _validate.finite("delta", delta)
    if delta <= -1.0:
        raise ValueError(f"delta must be > -1 (a relative change); got {delta!r}")
    _validate.instance("design", design, Nominal)
    h, feedback, omega, mass = design.helicopter, design.feedback, design.omega, design.absorber_mass
    if parameter in ("K", "M_H", "M_F"):
        h = dataclasses.replace(h, **{parameter: getattr(h, parameter) * (1.0 + delta)})
    elif parameter in _MATERIAL_PARAMETERS:
        feedback = FeedbackStiffness(*(np.array(feedback) * _material_ratio(parameter, delta)))
    elif parameter == "omega":
        omega = omega * (1.0 + delta)
    else:
        mass = mass * (1.0 + delta)
    return h, feedback, omega, mass


@lru_cache(maxsize=4096)
def _optimum_gain_kept(feedback, helicopter: Helicopter) -> float:
    # Kept per process: a sweep over the design gain asks for the same perturbed systems at every gain.
    return optimum_gain(feedback, helicopter)


@lru_cache(maxsize=4096)
def _baseline_a2_kept(r: float, helicopter: Helicopter):
    # The baseline's a2 at r, kept per process as _optimum_gain_kept.
    return active_response(r, system="baseline", helicopter=helicopter).a2


def _reduction(baseline, controlled):
    return 20.0 * np.log10(np.abs(baseline) / np.abs(controlled))


class ActiveSensitivity(NamedTuple):
    """Active loop versus ``delta`` (relative change of ``parameter``).

    ``optimum_gain``: |G*| of the perturbed system (V/V); ``stable``: closed loop at the
    design gain; ``reduction_db``: fuselage reduction at the design gain (nan if
    unstable); ``net_stiffness``: K + F-tilde at the design gain (N/m).
    """

    parameter: str
    delta: np.ndarray
    gain: float
    optimum_gain: np.ndarray
    stable: np.ndarray
    reduction_db: np.ndarray
    net_stiffness: np.ndarray


class PassiveSensitivity(NamedTuple):
    """ARIS versus ``delta``: optimum absorber mass (kg) and reduction (dB) at the design mass."""

    parameter: str
    delta: np.ndarray
    absorber_mass: float
    optimum_mass: np.ndarray
    reduction_db: np.ndarray


def active_sensitivity(
    parameter: str, deltas, design: Nominal | None = None, gain_factor: float = 1.0
) -> ActiveSensitivity:
    """Active loop at eta = 180 deg with the design gain ``gain_factor * |G*|`` (nominal).

    See Also
    --------
    passive_sensitivity : the ARIS.
    robust_gain_factor : the gain that survives every change.
    worst_case : the smallest reduction.

    Examples
    --------
    >>> from piezoavc import robustness
    >>> s = robustness.active_sensitivity('K', [-0.05, 0.0, 0.05])
    >>> len(s.reduction_db)
    3
    """
    _validate.choice("parameter", parameter, ACTIVE_PARAMETERS)
    deltas = _validate.finite_array("deltas", deltas)
    gain_factor = _validate.positive("gain_factor", gain_factor)
    design = nominal() if design is None else _validate.instance("design", design, Nominal)
    gain = gain_factor * design.gain
    optimum, stable, reduction, net = (np.empty(deltas.shape) for _ in range(4))
    for index, delta in np.ndenumerate(deltas):
        h, feedback, omega, _ = perturbed(parameter, float(delta), design)
        r = omega / h.omega_ref
        optimum[index] = _optimum_gain_kept(feedback, h)
        net[index] = h.K + feedback.Fs + feedback.F0 - feedback.F1 * gain
        # At exactly |G*| the net stiffness is zero: a pole at s = 0, marginal, not stable.
        stable[index] = net[index] > 1e-9 * (h.K + feedback.Fs + feedback.F0)
        if stable[index]:
            base = _baseline_a2_kept(r, h)
            with_loop = active_response(r, gain, 180.0, constants=feedback, helicopter=h).a2
            reduction[index] = _reduction(base, with_loop)
        else:
            reduction[index] = np.nan
    return ActiveSensitivity(parameter, deltas, gain, optimum, stable.astype(bool), reduction, net)


def passive_sensitivity(parameter: str, deltas, design: Nominal | None = None) -> PassiveSensitivity:
    """ARIS with the design absorber mass in the perturbed system.

    See Also
    --------
    active_sensitivity : the loop.
    worst_case : the smallest reduction.

    Examples
    --------
    >>> from piezoavc import robustness
    >>> s = robustness.passive_sensitivity('omega', [-0.05, 0.0, 0.05])
    >>> len(s.reduction_db)
    3
    """
    _validate.choice("parameter", parameter, PASSIVE_PARAMETERS)
    deltas = _validate.finite_array("deltas", deltas)
    design = nominal() if design is None else design
    optimum, reduction = np.empty(deltas.shape), np.empty(deltas.shape)
    for index, delta in np.ndenumerate(deltas):
        h, _, omega, mass = perturbed(parameter, float(delta), design)
        r = omega / h.omega_ref
        if parameter == "M_A":
            # The optimum of the system is unchanged; the design mass is what is wrong.
            optimum[index] = design.absorber_mass
        else:
            optimum[index] = optimum_absorber_mass(r, h)
        base = active_response(r, system="baseline", helicopter=h).a2
        reduction[index] = _reduction(base, passive_response(r, mass, LEVER_RATIO, h).a2)
    return PassiveSensitivity(parameter, deltas, design.absorber_mass, optimum, reduction)


def worst_case(results) -> float:
    """Smallest reduction (dB) over a collection of sensitivities; ``-inf`` if any was unstable.

    See Also
    --------
    active_sensitivity
    passive_sensitivity

    Examples
    --------
    >>> from piezoavc import robustness
    >>> s = robustness.passive_sensitivity('omega', [-0.05, 0.0, 0.05])
    >>> bool(robustness.worst_case([s]) == min(s.reduction_db))
    True
    """
    values = np.concatenate([np.ravel(result.reduction_db) for result in results])
    return float(-np.inf) if np.any(np.isnan(values)) else float(values.min())


def robust_gain_factor(deltas, design: Nominal | None = None) -> float:
    """Largest ``gain / |G*|`` that keeps K + F-tilde > 0 for every single-parameter change in ``deltas``.

    It is the smallest perturbed optimum gain over :data:`ACTIVE_PARAMETERS` divided by
    the nominal one.

    See Also
    --------
    active_sensitivity : the reduction at a backed-off gain.
    combined : several changes at once.

    Examples
    --------
    >>> from piezoavc import robustness
    >>> 0.0 < robustness.robust_gain_factor([-0.05, 0.05]) < 1.0
    True
    """
    design = nominal() if design is None else design
    smallest = min(float(np.min(active_sensitivity(p, deltas, design).optimum_gain)) for p in ACTIVE_PARAMETERS)
    return smallest / design.gain


class Combined(NamedTuple):
    """Both devices under several simultaneous changes (one row of ``deltas`` per case).

    ``deltas`` (n, 8): relative changes in the order of ``parameters``
    (:data:`COMBINED_PARAMETERS`); ``gain``: the active design gain (V/V);
    ``optimum_gain``: |G*| of each perturbed system (V/V); ``net_stiffness``:
    K + F-tilde at the design gain (N/m); ``stable``: the active loop at the design gain
    (eta = 180 deg: exactly ``net_stiffness > 0``); ``active_db``, ``passive_db``: the
    fuselage reduction at the (perturbed) forcing, dB (active: nan if unstable).
    """

    parameters: tuple
    deltas: np.ndarray
    gain: float
    optimum_gain: np.ndarray
    net_stiffness: np.ndarray
    stable: np.ndarray
    active_db: np.ndarray
    passive_db: np.ndarray

    @property
    def active_worst_db(self) -> float:
        """Smallest active reduction (dB); ``-inf`` if any case is unstable."""
        return float(-np.inf) if not self.stable.all() else float(self.active_db.min())

    @property
    def passive_worst_db(self) -> float:
        """Smallest ARIS reduction (dB) over the cases."""
        return float(self.passive_db.min())


def _check_box(box) -> float:
    box = _validate.positive("box", box)
    if box >= 1.0:
        raise ValueError(f"box must be in (0, 1) (a relative half-width); got {box!r}")
    return box


def box_corners(box) -> np.ndarray:
    """The 2^8 = 256 corners of the box ``|delta| <= box`` of :data:`COMBINED_PARAMETERS`, shape (256, 8).

    See Also
    --------
    monte_carlo : random draws in the same box.
    combined : evaluates them.

    Examples
    --------
    >>> from piezoavc import robustness
    >>> robustness.box_corners(0.05).shape
    (256, 8)
    """
    box = _check_box(box)
    count = len(COMBINED_PARAMETERS)
    signs = ((np.arange(2**count)[:, None] >> np.arange(count)[None, :]) & 1) * 2.0 - 1.0
    return box * signs


def monte_carlo(box, draws: int = 1000, seed: int = 0) -> np.ndarray:
    """``draws`` independent uniform changes in ``[-box, box]`` of each parameter, shape (draws, 8).

    ``seed`` seeds ``numpy.random.default_rng``, so the draws are reproducible.

    See Also
    --------
    box_corners : the corners of the box.
    combined : evaluates the draws.

    Examples
    --------
    >>> from piezoavc import robustness
    >>> draws = robustness.monte_carlo(0.05, draws=100)
    >>> draws.shape, bool(abs(draws).max() <= 0.05)
    ((100, 8), True)
    """
    box = _check_box(box)
    draws = _validate.integer_at_least("draws", draws, 1)
    seed = _validate.integer_at_least("seed", seed, 0)
    return np.random.default_rng(seed).uniform(-box, box, size=(draws, len(COMBINED_PARAMETERS)))


def combined(deltas, design: Nominal | None = None, gain_factor: float = 1.0) -> Combined:
    """Active loop (eta = 180 deg, design gain ``gain_factor * |G*|``) and ARIS (design mass) under
    the simultaneous relative changes ``deltas`` (shape (n, 8), columns :data:`COMBINED_PARAMETERS`).

    Raises
    ------
    ValueError
        if ``deltas`` is not finite, not of shape (n, 8), or has a change <= -1.

    See Also
    --------
    box_corners
    monte_carlo
    worst_case

    Examples
    --------
    >>> from piezoavc import robustness
    >>> result = robustness.combined(robustness.box_corners(0.02)[:4])
    >>> len(result.active_db)
    4
    """
    deltas = _validate.finite_array("deltas", deltas)
    if deltas.ndim == 1:
        deltas = deltas[None, :]
    if deltas.ndim != 2 or deltas.shape[1] != len(COMBINED_PARAMETERS):
        raise ValueError(
            f"deltas must have shape (n, {len(COMBINED_PARAMETERS)}), columns {COMBINED_PARAMETERS}; got {deltas.shape}"
        )
    if np.any(deltas <= -1.0):
        raise ValueError("deltas must be > -1 (relative changes)")
    gain_factor = _validate.positive("gain_factor", gain_factor)
    design = nominal() if design is None else design
    gain = gain_factor * design.gain
    n = deltas.shape[0]
    optimum, net, active, passive = (np.empty(n) for _ in range(4))
    stable = np.empty(n, dtype=bool)
    column = {name: k for k, name in enumerate(COMBINED_PARAMETERS)}
    for i, row in enumerate(deltas):
        h = dataclasses.replace(
            design.helicopter,
            **{name: getattr(design.helicopter, name) * (1.0 + row[column[name]]) for name in ("K", "M_H", "M_F")},
        )
        ratio = _materials_ratio({name: float(row[column[name]]) for name in _MATERIAL_PARAMETERS})
        feedback = FeedbackStiffness(*(np.array(design.feedback) * ratio))
        r = design.omega * (1.0 + row[column["omega"]]) / h.omega_ref
        mass = design.absorber_mass * (1.0 + row[column["M_A"]])
        optimum[i] = optimum_gain(feedback, h)
        net[i] = h.K + feedback.Fs + feedback.F0 - feedback.F1 * gain
        stable[i] = net[i] > 1e-9 * (h.K + feedback.Fs + feedback.F0)
        base = active_response(r, system="baseline", helicopter=h).a2
        active[i] = (
            _reduction(base, active_response(r, gain, 180.0, constants=feedback, helicopter=h).a2)
            if stable[i]
            else np.nan
        )
        passive[i] = _reduction(base, passive_response(r, mass, LEVER_RATIO, h).a2)
    return Combined(COMBINED_PARAMETERS, deltas, gain, optimum, net, stable, active, passive)
