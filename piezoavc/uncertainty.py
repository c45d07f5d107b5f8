"""The book's one robustness study: the paper's loop, the ARIS and HHC under the same uncertainty.

Three devices between hub and fuselage, each designed on the nominal model (Table 3,
the stack constants derived by the book, the paper's forcing at the sensor-only natural
frequency), each set the same way in every chapter that speaks of robustness:

- the paper's loop at ``eta = 180 deg``, *backed off* from the optimum gain
  ``|G*| = (K + F^s + F_0)/F_1`` (:func:`piezoavc.optimum_gain`) to
  ``(1 - GAIN_MARGIN) |G*|``: the nominal net stiffness ``K + F-tilde`` is then
  :data:`GAIN_MARGIN` (20 %) of the zero-gain stiffness ``K_0 = K + F^s + F_0``. At
  ``|G*|`` itself the design sits *on* the static-divergence boundary (a pole at s = 0),
  and every perturbation that lowers ``|G*|`` makes it unstable: that result
  (:func:`study` with ``gain_factor=1``) measures the boundary, not the device.
  Response eqs. (22)-(25) of the paper (:func:`piezoavc.active_response`), stability from
  the closed-loop poles of :func:`piezoavc.control.spectral_abscissa` (at 180 deg a pure gain);
- the passive ARIS *tuned*: the absorber mass that minimises the nominal fuselage response
  at the forcing (:func:`piezoavc.robustness.optimum_absorber_mass`, about 1.29 kg against
  the paper's 1.3 kg), stable because it is passive;
- the T-matrix controller of :mod:`piezoavc.hhc` with the estimate ``T^`` of the nominal
  model at the nominal forcing, evaluated quasi-statically: the converged fuselage
  harmonic ``z0 + T u_inf`` from the perturbed true ``T`` and ``z0`` and the nominal
  ``T^``, and the convergence eigenvalue ``lambda`` (stable iff ``|lambda| < 1``).

The real system differs from the nominal one by factors on :data:`PARAMETERS`: the
support stiffness ``K`` and damping ``C``, the hub, fuselage and absorber masses, and the
ceramic's ``c33``, ``e33``, ``eps33`` *as a material*: the perturbed PZT goes through the
stack model (:func:`piezoavc.stack.stack_constants`), so ``a1, b1, c1, c2`` change together
as one material makes them, and their ratio to the nominal FE constants is applied; and
on the forcing frequency (rotor speed). :func:`study` draws all nine factors independently
and uniformly in ``1 +- SPREAD`` (``SPREAD`` = 5 %) and reports each share with its
binomial standard error (:class:`Share`).

The measure is the fuselage reduction at the forcing,
``20 log10(|a2| of the baseline helicopter / |a2| with the device)`` in dB, the baseline
being the perturbed helicopter without any device; an unstable system has no steady state
and its reduction is ``nan``.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import _validate, hhc
from .dynamics import Helicopter, active_response, optimum_gain
from .material import PZT5H
from .stack import Stack, StackConstants, stack_constants

__all__ = [
    "GAIN_MARGIN",
    "LEVER_RATIO",
    "MATERIAL_PARAMETERS",
    "PARAMETERS",
    "SPREAD",
    "STABILITY_MARGIN",
    "STUDY_DRAWS",
    "Comparison",
    "Design",
    "Share",
    "Study",
    "corners",
    "design",
    "equal_weighting",
    "evaluate",
    "material_ratio",
    "monte_carlo",
    "perturbed_plant",
    "share",
    "static_stiffness",
    "study",
]

#: The uncertain parameters, in the column order of the perturbations (the forcing is
#: the separate ``omega_factor``): support, masses, and the PZT constants as a material.
PARAMETERS = ("K", "C", "M_H", "M_F", "M_A", "c33", "e33", "eps33")
#: The PZT constants of :data:`PARAMETERS`, perturbed on the material (see the module docstring).
MATERIAL_PARAMETERS = ("c33", "e33", "eps33")
#: Half-width of the uniform distribution of every factor of :func:`study`, forcing included.
SPREAD = 0.05
#: The loop's gain is backed off to ``(1 - GAIN_MARGIN) |G*|``: nominal ``K + F-tilde = GAIN_MARGIN K_0``.
GAIN_MARGIN = 0.2
#: Draws of :func:`study`: a share near 50 % then has a standard error of about 1 %.
STUDY_DRAWS = 2000
LEVER_RATIO = 12.5  # the paper's L2/L1
#: Spectral abscissa (1/s) below which the paper's loop counts as stable; the nominal
#: optimum has a pole at s = 0 (to rounding, about 10⁻¹² s⁻¹) and counts as marginal.
STABILITY_MARGIN = 1e-9


@dataclass(frozen=True)
class Design:
    """The three nominal designs (SI units): ``plant`` (:class:`piezoavc.hhc.Plant`),
    ``gain`` (V/V) of the paper's loop at 180 deg (``gain_factor`` times the optimum
    ``optimum_gain`` |G*|), ``absorber_mass`` (kg) of the ARIS, ``settings`` of the
    T-matrix loop and its estimate ``T_hat`` ((m/s^2)/V)."""

    plant: hhc.Plant = field(default_factory=hhc.Plant)
    gain: float = math.nan
    absorber_mass: float = 1.3
    settings: hhc.Settings = field(default_factory=hhc.Settings)
    T_hat: complex = complex(math.nan)
    optimum_gain: float = math.nan
    gain_factor: float = 1.0


def _reference_reductions(plant: hhc.Plant, gain: float):
    h = plant.helicopter
    r = plant.omega / h.omega_ref
    base = active_response(r, system="baseline", helicopter=h).a2
    loop = active_response(r, gain, 180.0, constants=plant.feedback, helicopter=h).a2
    stacks = active_response(r, 0.0, 0.0, constants=plant.feedback, helicopter=h).a2
    return float(20 * np.log10(abs(base / loop))), float(20 * np.log10(abs(base / stacks)))


def equal_weighting(plant: hhc.Plant | None = None, W=1.0, gain_factor=None) -> float:
    """The weighting ``R`` (V^-2) with which the nominal T-matrix loop (weighted law, exact
    ``T^``) reduces the fuselage as much as the paper's loop at ``gain_factor |G*|``
    (default ``1 - GAIN_MARGIN``, the backed-off design of :func:`design`).

    At the fixed point ``z / z0 = R / (|T|^2 W + R)``, so with ``D`` the paper loop's
    reduction and ``D0`` that of the uncontrolled stacks (both against the baseline),
    ``R = |T|^2 W q / (1 - q)`` with ``q = 10^{-(D - D0)/20}``.

    See Also
    --------
    design : uses it for the T-matrix loop's default ``R``.
    evaluate : the two loops' reductions, equal in the nominal system.

    Examples
    --------
    >>> f"{equal_weighting():.3g} V^-2"
    '1.66e-10 V^-2'
    >>> round(equal_weighting(W=2.0) / equal_weighting(W=1.0), 12)   # R is proportional to W
    2.0
    """
    W = _validate.positive("W", W, "(m/s^2)^-2")
    gain_factor = (
        1.0 - GAIN_MARGIN if gain_factor is None else _validate.in_range("gain_factor", gain_factor, 0.01, 1.0)
    )
    plant = hhc.Plant() if plant is None else plant
    paper_db, stacks_db = _reference_reductions(plant, gain_factor * optimum_gain(plant.feedback, plant.helicopter))
    q = 10.0 ** (-(paper_db - stacks_db) / 20.0)
    return abs(hhc.transfer(plant)) ** 2 * W * q / (1.0 - q)


def design(alpha=0.5, W=1.0, R=None, absorber_mass=None, plant: hhc.Plant | None = None, gain_factor=None) -> Design:
    """The nominal designs of the book's robustness study.

    Parameters
    ----------
    alpha, W : float
        Update step (-) and response weighting ((m/s^2)^-2) of the T-matrix loop.
    R : float, optional
        Command weighting (V^-2); default :func:`equal_weighting` (the same nominal
        reduction as the paper's loop at its design gain).
    absorber_mass : float, optional
        ARIS absorber mass (kg); default the tuned mass
        (:func:`piezoavc.robustness.optimum_absorber_mass` at the nominal forcing).
    gain_factor : float, optional
        The paper's loop at ``gain_factor |G*|``; default ``1 - GAIN_MARGIN`` (0.8).
        ``1`` puts the design on the stability boundary.

    Raises
    ------
    ValueError
        if ``gain_factor`` is not in [0.01, 1] or ``absorber_mass`` is not positive.

    See Also
    --------
    equal_weighting : the T-matrix loop's command weighting.
    study : the three designs in perturbed systems.
    piezoavc.optimum_gain : the optimum gain ``|G*|``.

    Examples
    --------
    >>> d = design()
    >>> round(d.optimum_gain, 2), round(d.gain / d.optimum_gain, 12)   # |G*| (V/V), backed off by 20 %
    (24.69, 0.8)
    >>> round(d.absorber_mass, 2)                                      # tuned ARIS (kg), paper 1.3 kg
    1.29
    """
    from .robustness import optimum_absorber_mass

    plant = hhc.Plant() if plant is None else plant
    gain_factor = (
        1.0 - GAIN_MARGIN if gain_factor is None else _validate.in_range("gain_factor", gain_factor, 0.01, 1.0)
    )
    h = plant.helicopter
    absorber_mass = (
        optimum_absorber_mass(plant.omega / h.omega_ref, h, LEVER_RATIO)
        if absorber_mass is None
        else _validate.positive("absorber_mass", absorber_mass, "kg")
    )
    R = equal_weighting(plant, W, gain_factor) if R is None else R
    settings = hhc.Settings(alpha=alpha, W=W, R=R)
    g_star = optimum_gain(plant.feedback, h)
    return Design(plant, gain_factor * g_star, absorber_mass, settings, hhc.transfer(plant), g_star, gain_factor)


def corners(delta=SPREAD) -> np.ndarray:
    """All ``2^8`` combinations of ``1 +- delta`` on :data:`PARAMETERS`, shape (256, 8).

    See Also
    --------
    monte_carlo : random factors inside the same box.
    evaluate : the three devices at given factors.

    Examples
    --------
    >>> c = corners(0.05)
    >>> c.shape, len(set(map(tuple, c)))          # 256 distinct corners
    ((256, 8), 256)
    >>> float(c.min()), float(c.max()), c.mean(axis=0).round(12)   # centred on the nominal system
    (0.95, 1.05, array([1., 1., 1., 1., 1., 1., 1., 1.]))
    """
    delta = _validate.in_range("delta", delta, 0.0, 0.5)
    return np.array(list(itertools.product((1.0 - delta, 1.0 + delta), repeat=len(PARAMETERS))))


def monte_carlo(draws=1000, delta=SPREAD, seed=0) -> np.ndarray:
    """Factors drawn independently and uniformly in ``[1 - delta, 1 + delta]``, shape (draws, 8).

    ``numpy.random.default_rng(seed)``: the same seed gives the same draws.

    See Also
    --------
    corners : the vertices of the same box.
    study : draws the factors and the forcing together, the same way.

    Examples
    --------
    >>> m = monte_carlo(1000, delta=0.05)
    >>> m.shape, bool(m.min() >= 0.95 and m.max() <= 1.05)
    ((1000, 8), True)
    >>> round(float(m.std()), 3), round(0.05 / 3 ** 0.5, 3)   # uniform: standard deviation delta / sqrt(3)
    (0.029, 0.029)
    """
    draws = _validate.integer_at_least("draws", draws, 1)
    delta = _validate.in_range("delta", delta, 0.0, 0.5)
    seed = _validate.integer_at_least("seed", seed, 0)
    rng = np.random.default_rng(seed)
    return 1.0 + delta * rng.uniform(-1.0, 1.0, size=(draws, len(PARAMETERS)))


@dataclass(frozen=True)
class Comparison:
    """The three devices for each perturbed system (arrays over the draws).

    ``factors`` (n, 8) on :data:`PARAMETERS`, ``omega_factor`` (n,) on the forcing;
    reductions in dB (``nan`` where unstable): ``paper_db``, ``aris_db``, ``hhc_db``;
    ``paper_abscissa`` (1/s), ``paper_status`` (``"stable"``, ``"marginal"``: a pole at
    s = 0 within :data:`STABILITY_MARGIN`, where the harmonic response exists but a static
    load drifts, or ``"unstable"``) and ``paper_stable`` (status ``"stable"``);
    ``hhc_eigenvalue`` (complex) and ``hhc_stable`` (``|lambda| < 1``); ``stacks_db``:
    the uncontrolled stacks alone (no device is the baseline, 0 dB).
    """

    factors: np.ndarray
    omega_factor: np.ndarray
    paper_db: np.ndarray
    paper_abscissa: np.ndarray
    paper_status: np.ndarray
    paper_stable: np.ndarray
    aris_db: np.ndarray
    hhc_db: np.ndarray
    hhc_eigenvalue: np.ndarray
    hhc_stable: np.ndarray
    stacks_db: np.ndarray


_NOMINAL_FE = None


def material_ratio(c33=1.0, e33=1.0, eps33=1.0) -> np.ndarray:
    """Factors on the stack constants ``(a1, b1, c1, c2)`` when the PZT's ``c33``, ``e33`` and
    ``eps33`` are multiplied by the given factors together, as one material.

    The perturbed material goes through the book's stack model (:func:`piezoavc.stack.stack_constants`
    of the default :class:`piezoavc.stack.Stack`); the result is its constants over the nominal ones.

    See Also
    --------
    perturbed_plant : applies the ratio to the plant's constants.
    piezoavc.stack.stack_constants : the stack model behind it.

    Examples
    --------
    >>> material_ratio()                     # the nominal material
    array([1., 1., 1., 1.])
    >>> round(float(material_ratio(c33=1.05)[0]), 3)   # a 5 % stiffer ceramic: a1 (m/N) about 5 % smaller
    0.945
    """
    global _NOMINAL_FE
    factors = {name: _validate.positive(name, value) for name, value in (("c33", c33), ("e33", e33), ("eps33", eps33))}
    if _NOMINAL_FE is None:
        _NOMINAL_FE = np.array(stack_constants(Stack()))
    if all(value == 1.0 for value in factors.values()):
        return np.ones(4)
    material = dataclasses.replace(PZT5H, **{name: getattr(PZT5H, name) * value for name, value in factors.items()})
    return np.array(stack_constants(Stack(material=material))) / _NOMINAL_FE


@functools.cache
def _default_stack() -> Stack:
    """One ``Stack()`` shared by the perturbed plants (frozen, so sharing it is safe; the
    plant's field default would build, and validate, a new equal one for every draw)."""
    return Stack()


def perturbed_plant(row, omega_factor, design: Design) -> tuple[hhc.Plant, float]:
    """The real system: ``(plant, absorber mass in kg)`` for factors ``row`` on :data:`PARAMETERS`.

    ``omega_factor`` multiplies the forcing frequency (rad/s) of ``design.plant``.

    Raises
    ------
    ValueError
        if ``row`` does not have one factor per parameter of :data:`PARAMETERS`.

    See Also
    --------
    material_ratio : the factors on the stack constants.
    evaluate : the three devices in many perturbed plants.

    Examples
    --------
    >>> d = design()
    >>> plant, mass = perturbed_plant([1.1, 1, 1, 1, 1.2, 1, 1, 1], 1.02, d)   # K +10 %, M_A +20 %
    >>> round(plant.helicopter.K / d.plant.helicopter.K, 12), round(mass / d.absorber_mass, 12)
    (1.1, 1.2)
    >>> round(plant.omega / d.plant.omega, 12)
    1.02
    """
    if len(row) != len(PARAMETERS):
        raise ValueError(f"row must have {len(PARAMETERS)} factors, on {PARAMETERS}; got {len(row)}")
    values = dict(zip(PARAMETERS, row))
    h0, c0 = design.plant.helicopter, design.plant.constants
    h = Helicopter(M_H=h0.M_H * values["M_H"], M_F=h0.M_F * values["M_F"], K=h0.K * values["K"], C=h0.C * values["C"])
    ratio = material_ratio(*(values[name] for name in MATERIAL_PARAMETERS))
    constants = StackConstants(*(np.array(c0) * ratio))
    plant = hhc.Plant(
        helicopter=h,
        constants=constants,
        mechanism=design.plant.mechanism,
        omega=design.plant.omega * omega_factor,
        stack=_default_stack(),
    )
    return plant, design.absorber_mass * values["M_A"]


def evaluate(factors, omega_factor=1.0, design: Design | None = None) -> Comparison:
    """The three devices in each perturbed system of ``factors`` (n, 8) and ``omega_factor``.

    The T-matrix loop is evaluated in one vectorised step: the true ``T`` and ``z0`` of
    all draws from a stacked solve of ``(i omega I - A) x = B``, then the eigenvalue and
    the fixed point of :mod:`piezoavc.hhc` broadcast over the draws.

    Raises
    ------
    ValueError
        if ``factors`` is not a positive finite array of shape (n, 8) or ``omega_factor``
        is not positive.

    See Also
    --------
    study : random draws of the factors, evaluated.
    corners : the vertices of the uncertainty box.
    perturbed_plant : one perturbed system.

    Examples
    --------
    >>> import numpy as np
    >>> r = evaluate(np.ones((1, 8)))                 # the nominal system
    >>> str(r.paper_status[0]), round(float(r.paper_db[0]), 2), round(float(r.hhc_db[0]), 2)   # equal, dB
    ('stable', 24.18, 24.18)
    >>> round(abs(complex(r.hhc_eigenvalue[0])), 12)   # exact estimate: lambda = 1 - alpha
    0.5
    """
    from . import _loop
    from . import control as _control
    from . import dynamics as _dynamics
    from .control import LoopModel, controller

    design = globals()["design"]() if design is None else design
    factors = _validate.finite_array("factors", factors, positive_only=True)
    if factors.ndim != 2 or factors.shape[1] != len(PARAMETERS):
        raise ValueError(f"factors must have shape (n, {len(PARAMETERS)}) over {PARAMETERS}; got {factors.shape}")
    n = factors.shape[0]
    omega_factor = np.broadcast_to(_validate.finite_array("omega_factor", omega_factor, positive_only=True), (n,))
    paper_db, abscissa, aris_db, stacks_db = (np.empty(n) for _ in range(4))
    A, B, C, D, omega = (
        np.empty((n, 4, 4)),
        np.empty((n, 4, 2)),
        np.empty((n, 4, 4)),
        np.empty((n, 4, 2)),
        np.empty(n),
    )
    baseline = np.empty(n, dtype=complex)
    # Everything that does not depend on the draw is validated and built once: the complex
    # gains of the three responses, the controller (tuned at the nominal forcing in
    # every draw) and the lambdified response functions. Each draw then calls the same
    # numerical kernels as active_response, passive_response and spectral_abscissa with the
    # same arguments, one draw at a time (scalar arithmetic, bit-identical to those calls).
    loop_gain = _dynamics.complex_gain(_dynamics._gain_array(design.gain), _dynamics._phase_array(180.0))
    zero_gain = _dynamics.complex_gain(_dynamics._gain_array(0.0), _dynamics._phase_array(0.0))
    active, passive = _dynamics._active_numeric(), _dynamics._passive_numeric()
    lever = _validate.finite_array("lever_ratio", LEVER_RATIO, positive_only=True).item()
    nominal = design.plant
    ctrl = controller(180.0, LoopModel(helicopter=nominal.helicopter, feedback=nominal.feedback, omega=nominal.omega))
    abscissa_gain = _control._check_gain(design.gain)

    def a2(r, h, feedback, G, system):
        beta = _dynamics._added_stiffness_of_gain(G, system, feedback) / h.K
        return complex(active(r, r * r, h.mu, h.zeta, beta.item())[3])

    for i in range(n):
        plant, mass = perturbed_plant(factors[i], omega_factor[i], design)
        h, feedback = plant.helicopter, plant.feedback
        r = _validate.finite_array("r", plant.omega / h.omega_ref, positive_only=True).item()
        base = a2(r, h, feedback, zero_gain, "baseline")
        loop = a2(r, h, feedback, loop_gain, "sensor+actuator")
        stacks = a2(r, h, feedback, zero_gain, "sensor+actuator")
        mu2 = (_validate.finite_array("absorber_mass", mass, nonnegative=True) / h.M_F).item()
        aris = complex(passive(r, r * r, h.mu, mu2, h.zeta, lever)[3])
        reduced_mass = h.M_H * h.M_F / (h.M_H + h.M_F)
        poles = np.linalg.eigvals(
            _loop.assemble(abscissa_gain, ctrl, reduced_mass, h.K + feedback.Fs + feedback.F0, h.C, feedback.F1)
        )
        abscissa[i] = float(np.max(poles[np.lexsort((poles.imag, poles.real))].real))
        paper_db[i] = hhc.reduction_db(base, loop)
        aris_db[i] = hhc.reduction_db(base, aris)
        stacks_db[i] = hhc.reduction_db(base, stacks)
        baseline[i] = base * 1.0 / h.M_F  # m/s^2 per N of hub load
        A[i], B[i], C[i], D[i] = hhc.plant_state_space(plant)
        omega[i] = plant.omega
    paper_stable = abscissa < -STABILITY_MARGIN
    status = np.where(paper_stable, "stable", np.where(abscissa <= STABILITY_MARGIN, "marginal", "unstable"))
    paper_db = np.where(status == "unstable", np.nan, paper_db)
    s = 1j * omega[:, None, None]
    H = np.einsum("nij,njk->nik", C, np.linalg.solve(s * np.eye(4) - A, B)) + D
    z0, T = H[:, 3, 0], H[:, 3, 1]
    st = design.settings
    lam = hhc.eigenvalue(T, design.T_hat, st.alpha, st.W, st.R, st.law)
    stable = np.abs(lam) < 1.0
    z = hhc.converged_response(z0, T, design.T_hat, st.W, st.R, st.law)
    hhc_db = np.where(stable, hhc.reduction_db(baseline, z), np.nan)
    return Comparison(
        factors,
        np.asarray(omega_factor, dtype=float).copy(),
        paper_db,
        abscissa,
        status,
        paper_stable,
        aris_db,
        hhc_db,
        lam,
        stable,
        stacks_db,
    )


def static_stiffness(design: Design | None = None) -> dict:
    """Stiffness across the support at zero frequency (N/m) with each device.

    What carries a step in the mean hub load (a thrust change): the paper's loop
    ``K0 + F1 G(0)`` with the realisation's static gain (:func:`piezoavc.control.controller`),
    the ARIS ``K`` (the absorber is a dynamic device), the T-matrix loop ``K0`` (it acts
    only at the forcing harmonic).

    See Also
    --------
    design : the devices.
    piezoavc.control.controller : the realisation whose static gain is used.

    Examples
    --------
    >>> k = static_stiffness()
    >>> round(k["paper"] / k["hhc"], 6)    # K + F-tilde = GAIN_MARGIN K0 at zero frequency
    0.2
    >>> f"{k['aris']:.4g} N/m"               # the support stiffness K of Table 3
    '3.994e+06 N/m'
    """
    from .control import LoopModel, controller

    design = globals()["design"]() if design is None else design
    plant = design.plant
    loop = LoopModel(helicopter=plant.helicopter, feedback=plant.feedback, omega=plant.omega)
    static_gain = complex(controller(180.0, loop).response(0.0)).real * design.gain
    return {
        "paper": plant.stiffness + plant.feedback.F1 * static_gain,
        "aris": plant.helicopter.K,
        "hhc": plant.stiffness,
    }


class Share(NamedTuple):
    """A share of the draws with its binomial standard error: ``count`` of ``draws``,
    ``fraction = count / draws`` and ``standard_error = sqrt(f (1 - f) / draws)`` (both
    as fractions, not per cent). ``str`` gives "48.2 ± 1.1 %", or for no event (every
    draw) the 95 % bound 3/n of the rule of three, "0 of 2000 (below 0.15 %, 95 % confidence)"."""

    count: int
    draws: int
    fraction: float
    standard_error: float

    @property
    def percent(self) -> float:
        """The share in per cent."""
        return 100.0 * self.fraction

    def __str__(self) -> str:
        if self.count in (0, self.draws):
            # The binomial standard error vanishes at 0 and 1: quote the 95 % bound of the
            # "rule of three" instead (no event in n draws: the rate is below 3/n).
            bound = 300.0 / self.draws
            return (
                f"0 of {self.draws} (below {bound:.2g} %, 95 % confidence)"
                if self.count == 0
                else f"{self.draws} of {self.draws} (above {100.0 - bound:.4g} %, 95 % confidence)"
            )
        return f"{self.percent:.1f} ± {100.0 * self.standard_error:.1f} %"


def share(mask) -> Share:
    """The share of ``True`` in the boolean array ``mask`` with its binomial standard error.

    Raises
    ------
    ValueError
        if ``mask`` is empty or not boolean.

    Examples
    --------
    >>> str(share([True, False, False, False]))   # sqrt(0.25 * 0.75 / 4) = 21.7 %
    '25.0 ± 21.7 %'

    See Also
    --------
    Study : its shares of unstable draws and of draws below a reduction.
    Share : the result.
    """
    mask = np.asarray(mask)
    if mask.dtype != bool or mask.size == 0:
        raise ValueError(f"mask must be a non-empty boolean array; got dtype {mask.dtype}, size {mask.size}")
    n, k = int(mask.size), int(mask.sum())
    f = k / n
    return Share(k, n, f, math.sqrt(f * (1.0 - f) / n))


@dataclass(frozen=True)
class Study:
    """The book's robustness study: the designs, the draws and the three devices in them.

    ``design`` (:class:`Design`), ``factors`` (n, 8) on :data:`PARAMETERS` and
    ``omega_factor`` (n,) on the forcing, all uniform in ``1 +- spread``; ``result``
    (:class:`Comparison`). Shares (:class:`Share`, with their standard error):
    :attr:`paper_unstable`, :attr:`hhc_unstable`; reductions in dB: :meth:`percentile`.
    """

    design: Design
    spread: float
    seed: int
    factors: np.ndarray
    omega_factor: np.ndarray
    result: Comparison

    @property
    def draws(self) -> int:
        return int(self.factors.shape[0])

    @property
    def paper_unstable(self) -> Share:
        """Draws in which the paper's loop is not stable (unstable or on the boundary)."""
        return share(~self.result.paper_stable)

    @property
    def hhc_unstable(self) -> Share:
        """Draws in which the T-matrix loop diverges (``|lambda| >= 1``)."""
        return share(~self.result.hhc_stable)

    def below(self, device: str, level_db: float) -> Share:
        """Draws in which ``device`` (``"paper"``, ``"aris"``, ``"hhc"``) reduces the fuselage by
        less than ``level_db`` dB, an unstable draw counting as below."""
        values = self._db(device)
        level_db = _validate.finite("level_db", level_db, "dB")
        return share(~(np.nan_to_num(values, nan=-np.inf) >= level_db))

    def percentile(self, device: str, q: float) -> float:
        """The ``q``-th percentile (0-100) of ``device``'s reduction in dB, an unstable draw
        counting as the worst (``-inf``, so the result is ``-inf`` if more than ``q`` % diverge)."""
        q = _validate.in_range("q", q, 0.0, 100.0)
        values = np.nan_to_num(self._db(device), nan=-np.inf)
        return float(np.percentile(values, q, method="lower"))

    def _db(self, device):
        device = _validate.choice("device", device, ("paper", "aris", "hhc"))
        return getattr(self.result, f"{device}_db")


def study(
    draws=STUDY_DRAWS, spread=SPREAD, seed=0, gain_factor=None, design: Design | None = None, damping=None
) -> Study:
    """The book's one robustness study (see the module docstring).

    ``draws`` independent draws of the nine factors (:data:`PARAMETERS` and the forcing),
    each uniform in ``[1 - spread, 1 + spread]``, seeded with ``seed``
    (``numpy.random.default_rng``); the designs of :func:`design` (the loop backed off to
    ``(1 - GAIN_MARGIN) |G*|``, or ``gain_factor |G*|``; the ARIS tuned) on the nominal
    helicopter with the support damping ``damping``. A different damping moves the
    designs with it: the ARIS is re-tuned (its tuned mass depends on ``C``), ``|G*|`` and
    the forcing do not (stiffnesses and masses only); the factor on ``C`` then
    multiplies the new ``C``.

    Parameters
    ----------
    draws : int
        Number of draws (at least 10); :data:`STUDY_DRAWS` by default.
    spread : float
        Half-width of the uniform distribution, a fraction in (0, 0.5].
    seed : int
        Seed of the draws.
    gain_factor : float, optional
        The loop's gain over ``|G*|``; if ``design`` is given too, the two must agree.
    design : Design, optional
        The nominal designs; default ``design(gain_factor=gain_factor)``.
    damping : float, optional
        Modal damping ratio of the support mode of the bare support (-, in [0, 1);
        :func:`piezoavc.damping.modal_damping_ratio`), set through
        :func:`piezoavc.damping.helicopter_with_damping_ratio`. Default (``None``): the
        paper's ``C`` = 68.64 N s/m of Table 3 (a ratio of 1.06 × 10⁻³). With ``design``
        given, the two must agree.

    Returns
    -------
    Study

    Raises
    ------
    ValueError
        if ``draws`` < 10, ``spread`` is outside (0, 0.5], ``damping`` is outside [0, 1),
        or ``gain_factor`` (``damping``) disagrees with ``design.gain_factor`` (with the
        damping ratio of ``design``'s helicopter).

    See Also
    --------
    evaluate : the three devices in given perturbed systems.
    piezoavc.robustness : one-parameter sensitivities of chapter 8.
    piezoavc.damping.robustness_at : this study at the paper's damping, 1 % and 2 %.

    Examples
    --------
    >>> s = study(draws=20)
    >>> s.paper_unstable.count, s.hhc_unstable.count   # of 20 draws at +-5 %
    (0, 2)
    >>> round(s.percentile("paper", 50), 1)            # median reduction (dB), nominal 24.2 dB
    24.6
    >>> wet = study(draws=20, damping=0.02)             # the support mode at 2 % of critical
    >>> round(wet.design.plant.helicopter.C, 1)          # N s/m, against the paper's 68.64
    1298.9
    >>> round(wet.percentile("aris", 50), 1) < round(s.percentile("aris", 50), 1)   # the notch fills up
    True
    """
    from .damping import helicopter_with_damping_ratio, modal_damping_ratio

    draws = _validate.integer_at_least("draws", draws, 10)
    spread = _validate.in_range("spread", spread, 1e-6, 0.5)
    seed = _validate.integer_at_least("seed", seed, 0)
    if damping is not None:
        damping = _validate.finite("damping", damping)
        if not 0.0 <= damping < 1.0:
            raise ValueError(f"damping must be a modal damping ratio in [0, 1) (or None: the paper's); got {damping!r}")
    if design is None:
        plant = hhc.Plant()
        if damping is not None:
            plant = hhc.Plant(helicopter=helicopter_with_damping_ratio(plant.helicopter, damping))
        design = globals()["design"](gain_factor=gain_factor, plant=plant)
    else:
        if gain_factor is not None and abs(gain_factor - design.gain_factor) > 1e-12:
            raise ValueError(f"gain_factor {gain_factor!r} disagrees with design.gain_factor {design.gain_factor!r}")
        if damping is not None:
            ratio = modal_damping_ratio(design.plant.helicopter)
            if abs(ratio - damping) > 1e-12 * max(1.0, damping) + 1e-15:
                raise ValueError(f"damping {damping!r} disagrees with the ratio {ratio!r} of design's helicopter")
    rng = np.random.default_rng(seed)
    sample = 1.0 + spread * rng.uniform(-1.0, 1.0, size=(draws, len(PARAMETERS) + 1))
    factors, omega_factor = sample[:, :-1], sample[:, -1]
    return Study(design, spread, seed, factors, omega_factor, evaluate(factors, omega_factor, design))
