"""Closed-loop stability of the active system: a causal realisation of the complex gain.

The paper's controller is the complex gain ``G = |G| e^{i eta}`` of eq. (21),
``V_pa = G phi_induced``, and it is judged only by steady-state frequency responses
(22)-(25). A gain that is the same complex number at every frequency is not causal
(its impulse response is non-zero for t < 0 unless eta is 0 or 180 deg), so a
stability statement needs a realisation: a real, causal transfer function
``G(s)`` with ``G(i omega_exc) = |G| e^{i eta}`` at the forcing frequency, where it
reproduces the paper's frequency response exactly.

Sign convention: the paper's phasors are ``e^{+i omega t}``, so ``eta`` is a phase
*lead* of V_pa over phi. ``eta = 90 deg`` turns the feedback stiffness
``F1 |G| e^{i eta}`` into ``+i F1 |G|``, i.e. viscous-like damping at omega_exc, and
``eta = 270 deg`` into negative damping.

Three realisations (``realisation=``):

``"rate"`` (used by the book)
    stiffness plus filtered rate feedback,
    ``G(s) = |G| [d0 + d1 s w_f / (s + w_f)]``, with real ``d0, d1`` chosen so that
    ``G(i omega_exc) = |G| e^{i eta}`` exactly; ``w_f = rolloff * omega_exc``
    (``rolloff = inf`` gives the ideal ``|G| (cos eta + sin eta s / omega_exc)``).
    The in-phase part of the paper's gain becomes a stiffness and the quadrature
    part a viscous damper, which is the physical reading of eqs. (20)-(21); the
    static gain ``G(0) = |G| (cos eta - sin eta / rolloff)`` follows eta
    continuously.
``"allpass"``
    an inverting or non-inverting amplifier times a first-order all-pass,
    ``G(s) = +-|G| (a - s) / (a + s)``: unit magnitude at every frequency, phase lag
    below 180 deg, exact phase at omega_exc.
``"delay"``
    ``+-|G| e^{-s tau}`` with the same sign choice and ``tau = lag / omega_exc``,
    replaced by a Pade approximant (python-control ``pade``) of order
    ``pade_order``: a digital controller's natural realisation, but a
    transcendental characteristic equation.

For the allpass and delay realisations the sign is chosen to give the smallest lag:
``lag = (-eta) mod 360``; if ``lag >= 180`` the amplifier inverts and the filter
supplies ``lag - 180``. At ``eta = 0`` and ``180`` deg all three realisations are the
pure gains ``+-|G|``.

Stability is a property of the relative coordinate ``z = X1 - X2``. The free-free
2-DOF model of Fig. 2 also has a rigid-body mode (a double pole at s = 0, the whole
helicopter translating under the net load); the feedback acts only across the
support, so it neither excites nor stabilises that mode, and it is left out of the
stability analysis (it is kept in :func:`full_state_space` for the time domain).
With the reduced mass ``m_r = M_H M_F / (M_H + M_F)`` and ``K0 = K + F^s + F_0``::

    m_r z'' + C z' + K0 z + F1 u = (m_r / M_H) F_hub(t),    u = G(s) z,

and the characteristic equation is ``m_r s^2 + C s + K0 + F1 G(s) = 0``. At
``eta = 180 deg`` this is ``m_r s^2 + C s + K + F-tilde = 0``: the loop is stable while
the net stiffness is positive and diverges statically (a real pole through s = 0)
at ``|G| = (K + F^s + F_0) / F_1``, the paper's "optimum" gain
(:func:`piezoavc.optimum_gain`).

Only numpy is needed at import; python-control (the extra ``piezoavc[control]``) is
imported by :func:`loop_system`, :func:`closed_loop_statespace`, :func:`margins`,
:func:`closed_loop_poles_control` and the delay realisation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import _loop, _validate
from ._loop import STABILITY_KINDS, Controller, Stability, minimal_lag, rate_coefficients
from .dynamics import ACTIVE_SYSTEMS, Helicopter, feedback_constants, tuning_frequency
from .mechanism import FeedbackStiffness, Mechanism
from .stack import Stack

#: The causal realisations of the complex gain (module docstring).
REALISATIONS = _loop.REALISATIONS


@dataclass(frozen=True)
class LoopModel:
    """The active 2-DOF system with a causal realisation of the complex gain.

    Parameters
    ----------
    helicopter : Helicopter
        Masses, support and forcing (Table 3 by default).
    feedback : None, {"paper", "fe"} or FeedbackStiffness
        The feedback stiffnesses (N/m), by the rule of :func:`piezoavc.feedback_constants`
        with ``stack`` and ``mechanism``: ``None`` (default) derives them from a given
        stack or mechanism, else takes the paper's. After construction it holds the
        resolved :class:`~piezoavc.mechanism.FeedbackStiffness` (and ``stack``,
        ``mechanism`` are set to None: their stiffnesses are in ``feedback``).
    omega : float, optional
        The frequency in rad/s at which the realisation equals ``|G| e^{i eta}``.
        Default: ``helicopter.forcing``, or without one the paper's definition of the
        forcing, the sensor-only natural frequency (r = 3.177 for the paper), with a
        :class:`~piezoavc._validate.ForcingWarning` for a helicopter that is not the
        paper's. ``tuning`` records the source.
    realisation : {"rate", "allpass", "delay"}
        One of :data:`REALISATIONS`.
    rolloff : float
        The rate filter corner over omega (> 1, or ``inf``).
    pade_order : int
        The Pade order of the delay (1-12).
    stack, mechanism : Stack, Mechanism, optional
        The device, as for every function taking ``constants``.
    frequency_hz : float, optional
        ``omega`` given in Hz instead (not both).

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.control import LoopModel
    >>> round(LoopModel().r, 3)
    3.177
    >>> h = piezoavc.Helicopter(M_H=450.0, M_F=3800.0, K=9.0e6, C=3000.0, forcing=120.0)
    >>> LoopModel(helicopter=h, stack=piezoavc.Stack(n_layers=81)).omega
    120.0
    """

    helicopter: Helicopter = field(default_factory=Helicopter)
    feedback: object = None
    omega: float | None = None
    realisation: str = "rate"
    rolloff: float = 10.0
    pade_order: int = 6
    stack: Stack | None = None
    mechanism: Mechanism | None = None
    frequency_hz: float | None = field(default=None, compare=False)
    tuning: str = field(default="", init=False, compare=False)

    def __post_init__(self):
        _validate.instance("helicopter", self.helicopter, Helicopter)
        if isinstance(self.feedback, FeedbackStiffness) and self.stack is None and self.mechanism is None:
            feedback = feedback_constants(self.feedback)
        else:
            feedback = feedback_constants(self.feedback, self.stack, self.mechanism)
        object.__setattr__(self, "feedback", feedback)
        object.__setattr__(self, "stack", None)
        object.__setattr__(self, "mechanism", None)
        omega, source = tuning_frequency(
            self.helicopter, feedback, self.omega, self.frequency_hz, context="LoopModel", stacklevel=4
        )
        object.__setattr__(self, "omega", float(omega))
        object.__setattr__(self, "frequency_hz", None)
        object.__setattr__(self, "tuning", source)
        _validate.choice("realisation", self.realisation, REALISATIONS)
        rolloff = (
            _validate.positive("rolloff", self.rolloff)
            if not (isinstance(self.rolloff, (int, float, np.floating)) and self.rolloff == math.inf)
            else math.inf
        )
        if rolloff <= 1.0:
            raise ValueError(f"rolloff must be a real number > 1 or inf; got {_validate.show(rolloff)}")
        object.__setattr__(self, "rolloff", rolloff)
        order = _validate.integer_at_least("pade_order", self.pade_order, 1)
        if order > 12:
            raise ValueError(f"pade_order must be an integer in 1..12; got {order!r}")
        object.__setattr__(self, "pade_order", order)

    @property
    def reduced_mass(self) -> float:
        """``M_H M_F / (M_H + M_F)`` in kg: the mass of the relative coordinate."""
        h = self.helicopter
        return h.M_H * h.M_F / (h.M_H + h.M_F)

    @property
    def passive_stiffness(self) -> float:
        """``K0 = K + F^s + F_0`` in N/m: support plus sensor and actuator at zero gain."""
        return self.helicopter.K + self.feedback.Fs + self.feedback.F0

    @property
    def r(self) -> float:
        """The tuning frequency as the paper's ratio ``omega / omega_ref``."""
        return self.omega / self.helicopter.omega_ref

    def with_(self, **changes) -> LoopModel:
        """A copy with some fields changed (``omega=None`` re-derives the forcing).

        Changing ``helicopter`` alone keeps the tuning frequency (a perturbed helicopter
        forced as before); pass ``omega=None`` to take the new helicopter's.
        """
        if ("stack" in changes or "mechanism" in changes) and "feedback" not in changes:
            changes = {**changes, "feedback": None}
        values = {
            name: getattr(self, name)
            for name in ("helicopter", "feedback", "omega", "realisation", "rolloff", "pade_order")
        }
        values.update(changes)
        if "frequency_hz" in changes and "omega" not in changes:
            values["omega"] = None
        return LoopModel(**values)


def _check_phase(phase_deg) -> float:
    return _validate.finite("phase_deg", phase_deg, "deg")


def _check_gain(gain) -> float:
    return _validate.nonnegative("gain", gain, "V/V")


def controller(phase_deg, model: LoopModel = LoopModel()) -> Controller:
    """Unit-magnitude causal realisation of ``e^{i eta}`` at ``model.omega`` (see module doc).

    See Also
    --------
    LoopModel : the tuning frequency and realisation used.
    closed_loop_matrix : the loop this controller closes.

    Examples
    --------
    >>> from piezoavc.control import controller
    >>> controller(180.0).D.round(12).tolist()  # eta = 180 deg: the pure gain -1, no dynamics needed
    [[-1.0, 0.0]]
    """
    _validate.instance("model", model, LoopModel)
    return _loop.realise(phase_deg, model.omega, model.realisation, model.rolloff, model.pade_order)


def _plant(model: LoopModel):
    """Relative-coordinate plant ``x = [z, z']``, input the force across the support."""
    return _loop.plant(model.reduced_mass, model.passive_stiffness, model.helicopter.C)


def closed_loop_matrix(gain, phase_deg, model: LoopModel = LoopModel()) -> np.ndarray:
    """State matrix of the closed loop in ``[z, z', controller states]`` (SI units).

    ``m_r z'' = -C z' - K0 z - F1 |G| (C_c x_c + D_c [z, z'])``,
    ``x_c' = A_c x_c + B_c [z, z']``.

    See Also
    --------
    closed_loop_poles : its eigenvalues.
    closed_loop_matrices : the same for an array of gains.
    lagged_closed_loop_matrix : with amplifier, sensor and sampling lags.

    Examples
    --------
    >>> from piezoavc.control import closed_loop_matrix
    >>> A = closed_loop_matrix(10.0, 180.0)
    >>> A.shape, round(float(A[1, 0]), 1)  # 1/s^2: -(K0 - |G| F1) / m_r = -3262065.6 / 264
    ((3, 3), -12356.3)
    """
    gain = _check_gain(gain)
    ctrl = controller(phase_deg, model)
    return _assemble(gain, ctrl, model)


def closed_loop_matrices(gains, phase_deg, model: LoopModel = LoopModel()) -> np.ndarray:
    """:func:`closed_loop_matrix` for an array of gains (>= 0, V/V): shape ``gains.shape + (n, n)``.

    See Also
    --------
    closed_loop_matrix : one gain at a time.
    closed_loop_poles_sweep : their eigenvalues.

    Examples
    --------
    >>> import numpy as np
    >>> from piezoavc.control import closed_loop_matrices, closed_loop_matrix
    >>> A = closed_loop_matrices([0.0, 10.0], 180.0)
    >>> A.shape, bool(np.allclose(A[1], closed_loop_matrix(10.0, 180.0)))
    ((2, 3, 3), True)
    """
    gains = _validate.finite_array("gains", gains, nonnegative=True)
    return _assemble(gains, controller(phase_deg, model), model)


def _assemble(gain, ctrl: Controller, model: LoopModel):
    return _loop.assemble(
        gain, ctrl, model.reduced_mass, model.passive_stiffness, model.helicopter.C, model.feedback.F1
    )


def closed_loop_poles(gain, phase_deg, model: LoopModel = LoopModel()) -> np.ndarray:
    """Closed-loop poles (1/s) of the relative coordinate and the controller, sorted by real part.

    The rigid-body double pole at s = 0 is not included (see the module docstring).

    See Also
    --------
    spectral_abscissa : the largest real part alone.
    closed_loop_poles_control : the same poles from python-control.

    Examples
    --------
    >>> from piezoavc.control import closed_loop_poles
    >>> p = closed_loop_poles(10.0, 180.0)
    >>> round(float(p[-1].real), 4), round(float(abs(p[-1].imag)), 2)  # -C / 2 m_r and sqrt(3262065.6 / 264), 1/s
    (-0.13, 111.16)
    """
    poles = np.linalg.eigvals(closed_loop_matrix(gain, phase_deg, model))
    return poles[np.lexsort((poles.imag, poles.real))]


def spectral_abscissa(gain, phase_deg, model: LoopModel = LoopModel()) -> float:
    """Largest real part of the closed-loop poles, 1/s (> 0: unstable).

    See Also
    --------
    closed_loop_poles : every pole.
    stability_boundary : the gain where it turns positive.
    spectral_abscissa_batch : many loops at once.

    Examples
    --------
    >>> from piezoavc.control import spectral_abscissa
    >>> round(spectral_abscissa(10.0, 180.0), 4)  # -C / (2 m_r) = -68.64 / 528, 1/s
    -0.13
    >>> spectral_abscissa(30.0, 180.0) > 0  # beyond K0 / F1 = 24.83: divergent
    True
    """
    return float(np.max(closed_loop_poles(gain, phase_deg, model).real))


def spectral_abscissa_batch(gain, phase_deg, passive_stiffness, F1, model: LoopModel = LoopModel()) -> np.ndarray:
    """Spectral abscissa (1/s) of many rate-realisation loops at once, broadcast.

    Each loop is the relative coordinate of :func:`closed_loop_matrix` with its own
    ``|G|`` (V/V), ``eta`` (deg), ``K0 = K + F^s + F_0`` (N/m) and ``F1`` (N/m), and the
    reduced mass, damping, tuning frequency ``model.omega`` and ``model.rolloff`` of
    ``model`` (whose own feedback is not used). Only ``model.realisation == "rate"``
    is vectorised; other realisations raise ValueError.

    See Also
    --------
    spectral_abscissa : one loop of a LoopModel.
    hurwitz_margins : the same loops judged without eigenvalues.

    Examples
    --------
    >>> from piezoavc.control import spectral_abscissa_batch
    >>> s = spectral_abscissa_batch([10.0, 30.0], 180.0, 5462065.6, 220000.0)  # K0, F1 in N/m
    >>> s.round(4).tolist()  # 1/s: stable at 10, divergent at 30 > K0 / F1
    [-0.13, 65.5234]
    """
    if model.realisation != "rate":
        raise ValueError(f"spectral_abscissa_batch needs model.realisation == 'rate'; got {model.realisation!r}")
    gain = _validate.finite_array("gain", gain, nonnegative=True)
    phase = _validate.finite_array("phase_deg", phase_deg, unit="deg")
    K0 = _validate.finite_array("passive_stiffness", passive_stiffness, unit="N/m")
    F1 = _validate.finite_array("F1", F1, unit="N/m")
    gain, phase, K0, F1 = np.broadcast_arrays(gain, phase, K0, F1)
    d0, d1 = rate_coefficients(phase, model.omega, model.rolloff)
    m, c, k = model.reduced_mass, model.helicopter.C, F1 * gain
    if model.rolloff == math.inf:
        A = np.zeros(gain.shape + (2, 2))
        A[..., 0, 1] = 1.0
        A[..., 1, 0] = -(K0 + k * d0) / m
        A[..., 1, 1] = -(c + k * d1) / m
    else:
        wf = model.rolloff * model.omega
        A = np.zeros(gain.shape + (3, 3))
        A[..., 0, 1] = 1.0
        A[..., 1, 0] = -(K0 + k * (d0 + d1 * wf)) / m
        A[..., 1, 1] = -c / m
        A[..., 1, 2] = k * d1 * wf**2 / m
        A[..., 2, 0] = 1.0
        A[..., 2, 2] = -wf
    return np.linalg.eigvals(A).real.max(axis=-1)


def hurwitz_margins(gain, phase_deg, passive_stiffness, F1, model: LoopModel = LoopModel()) -> np.ndarray:
    """Routh-Hurwitz conditions of the rate-realisation loop, normalised, broadcast; all > 0: stable.

    The characteristic polynomial of :func:`spectral_abscissa_batch`'s loop is
    ``m s^3 + (C + m w_f) s^2 + (K0 + C w_f + F1 |G| (d0 + d1 w_f)) s + w_f (K0 + F1 |G| d0)``
    (``rolloff = inf``: ``m s^2 + (C + F1 |G| d1) s + K0 + F1 |G| d0``). Returned along the
    first axis: the constant coefficient (static divergence), the linear one and, for
    the cubic, the Hurwitz determinant ``a2 a1 - a3 a0`` (oscillatory instability), each
    over its value at ``|G| = 0``. Every condition is affine in ``|G|``, so a loop stable
    at ``|G|`` and at 0 is stable at every gain between: checking ``g |G|`` checks a
    gain margin ``g``.

    See Also
    --------
    spectral_abscissa_batch : the eigenvalue check of the same loops.
    stability_boundary : the first unstable gain of a LoopModel.

    Examples
    --------
    >>> from piezoavc.control import hurwitz_margins
    >>> h = hurwitz_margins(10.0, 180.0, 5462065.6, 220000.0)  # K0, F1 in N/m
    >>> round(float(h[0]), 4)  # 1 - |G| F1 / K0 = 1 - 2.2e6 / 5462065.6
    0.5972
    """
    if model.realisation != "rate":
        raise ValueError(f"hurwitz_margins needs model.realisation == 'rate'; got {model.realisation!r}")
    gain = _validate.finite_array("gain", gain, nonnegative=True)
    phase = _validate.finite_array("phase_deg", phase_deg, unit="deg")
    K0 = _validate.finite_array("passive_stiffness", passive_stiffness, positive_only=True, unit="N/m")
    F1 = _validate.finite_array("F1", F1, unit="N/m")
    gain, phase, K0, F1 = np.broadcast_arrays(gain, phase, K0, F1)
    d0, d1 = rate_coefficients(phase, model.omega, model.rolloff)
    m, c, k = model.reduced_mass, model.helicopter.C, F1 * gain
    if model.rolloff == math.inf:
        return np.stack([(K0 + k * d0) / K0, (c + k * d1) / c if c > 0 else np.sign(k * d1)])
    wf = model.rolloff * model.omega
    a3, a2 = m, c + m * wf
    a1, a0 = K0 + c * wf + k * (d0 + d1 * wf), wf * (K0 + k * d0)
    a1_0, a0_0 = K0 + c * wf, wf * K0
    return np.stack([a0 / a0_0, a1 / a1_0, (a2 * a1 - a3 * a0) / (a2 * a1_0 - a3 * a0_0)])


def closed_loop_poles_sweep(gains, phase_deg, model: LoopModel = LoopModel()) -> np.ndarray:
    """Closed-loop poles (1/s) for each gain magnitude of ``gains`` at one phase, vectorised.

    Parameters
    ----------
    gains : array_like
        Gain magnitudes ``|G|`` (V/V), finite and >= 0, 1-D.
    phase_deg : float
        Phase ``eta`` in degrees.
    model : LoopModel
        The loop and its realisation.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(gains), n)``: the ``n`` poles at each gain, unsorted (eigenvalues
        of :func:`closed_loop_matrix`; the rigid-body pair is not included).

    Raises
    ------
    ValueError
        For negative or non-finite gains, a non-1-D ``gains`` or a non-finite phase.

    See Also
    --------
    closed_loop_poles : one gain, sorted.
    loop_state : stability along the same gains.

    Examples
    --------
    >>> from piezoavc.control import closed_loop_poles_sweep
    >>> p = closed_loop_poles_sweep([0.0, 10.0], 180.0)
    >>> p.shape, round(float(abs(p[1].imag).max()), 2)  # sqrt((K0 - 10 F1) / m_r), rad/s
    ((2, 3), 111.16)
    """
    gains = _validate.finite_array("gains", gains, nonnegative=True)
    if gains.ndim != 1:
        raise ValueError("gains must be a 1-D array of |G| >= 0 (V/V)")
    return np.linalg.eigvals(closed_loop_matrices(gains, _check_phase(phase_deg), model))


class LoopState(NamedTuple):
    """Where a gain sweep at one phase stops being usable (arrays over ``gains``).

    ``divergent``: the paper's net stiffness ``K + Re F-tilde <= 0`` (no elastic mode;
    the frequency response describes no steady state). ``unstable``: the causal loop
    has a pole with real part >= 0 (``abscissa``, 1/s, of :func:`closed_loop_poles_sweep`).
    ``net_stiffness``: ``K + Re F-tilde`` in N/m.
    """

    gains: np.ndarray
    net_stiffness: np.ndarray
    divergent: np.ndarray
    abscissa: np.ndarray
    unstable: np.ndarray


def loop_state(gains, phase_deg, model: LoopModel = LoopModel()) -> LoopState:
    """Static divergence and closed-loop stability along the gains ``|G|`` at phase ``eta``.

    Parameters
    ----------
    gains : array_like
        Gain magnitudes ``|G|`` (V/V), finite and >= 0, 1-D.
    phase_deg : float
        Phase ``eta`` in degrees.
    model : LoopModel
        Helicopter, feedback constants and the causal realisation judged for stability.

    Returns
    -------
    LoopState

    Raises
    ------
    ValueError
        For negative or non-finite gains, a non-1-D ``gains`` or a non-finite phase.

    See Also
    --------
    closed_loop_poles_sweep : the poles behind ``abscissa``.
    stability_boundary : where the loop first becomes unstable.

    Examples
    --------
    >>> from piezoavc.control import loop_state
    >>> s = loop_state([0.0, 10.0, 30.0], 180.0)
    >>> s.net_stiffness.round(1).tolist()  # N/m: K0 - |G| F1, K0 = 5462065.6, F1 = 220000
    [5462065.6, 3262065.6, -1137934.4]
    >>> s.divergent.tolist()
    [False, False, True]
    """
    poles = closed_loop_poles_sweep(gains, phase_deg, model)
    gains = np.asarray(gains, dtype=float)
    fb = model.feedback
    net = model.helicopter.K + fb.Fs + fb.F0 + fb.F1 * gains * math.cos(math.radians(phase_deg))
    abscissa = poles.real.max(axis=-1)
    return LoopState(gains, net, net <= 0.0, abscissa, abscissa >= 0.0)


class StabilityMap(NamedTuple):
    """Spectral abscissa (1/s) on a grid: ``abscissa[i, j]`` at ``phases_deg[i]``, ``gains[j]``."""

    gains: np.ndarray
    phases_deg: np.ndarray
    abscissa: np.ndarray

    @property
    def stable(self) -> np.ndarray:
        return self.abscissa < 0.0


def stability_map(
    gains=np.linspace(0.0, 60.0, 61), phases_deg=np.linspace(0.0, 360.0, 73), model: LoopModel = LoopModel()
) -> StabilityMap:
    """Spectral abscissa over ``|G|`` x ``eta``, vectorised over the gains (eigvals of a stack).

    See Also
    --------
    spectral_abscissa : one point of the map.
    stability_boundary : the map's zero contour along one phase.

    Examples
    --------
    >>> from piezoavc.control import stability_map
    >>> m = stability_map([0.0, 10.0, 30.0], [180.0])
    >>> m.abscissa.round(2).tolist()  # 1/s, one row per phase
    [[-0.13, -0.13, 65.52]]
    """
    gains = _validate.finite_array("gains", gains, nonnegative=True)
    phases = _validate.finite_array("phases_deg", phases_deg, unit="deg")
    if gains.ndim != 1 or phases.ndim != 1:
        raise ValueError("gains and phases_deg must be 1-D arrays")
    out = np.empty((phases.size, gains.size))
    for i, eta in enumerate(phases):
        A = _assemble(gains, controller(eta, model), model)
        out[i] = np.linalg.eigvals(A).real.max(axis=-1)
    return StabilityMap(gains, phases, out)


def stability_boundary(phase_deg, model: LoopModel = LoopModel(), gain_max: float = 60.0, samples: int = 241) -> float:
    """Smallest ``|G|`` in ``[0, gain_max]`` at which the loop becomes unstable (nan if none).

    A scan over ``samples`` gains brackets the first sign change of the spectral
    abscissa; Brent's method then refines it to about 10⁻¹² relative.

    See Also
    --------
    lagged_stability_boundary : with the loop's lags.
    robust_gain : the largest gain meeting stated margins.

    Examples
    --------
    >>> from piezoavc.control import stability_boundary
    >>> round(stability_boundary(180.0), 4)  # V/V: K0 / F1 = 5462065.6 / 220000
    24.8276
    """
    from scipy.optimize import brentq

    gain_max = _validate.positive("gain_max", gain_max)
    samples = _validate.integer_at_least("samples", samples, 2)
    ctrl = controller(phase_deg, model)

    def abscissa(g):
        return float(np.linalg.eigvals(_assemble(g, ctrl, model)).real.max())

    gains = np.linspace(0.0, gain_max, samples)
    values = np.linalg.eigvals(_assemble(gains, ctrl, model)).real.max(axis=-1)
    if values[0] >= 0.0:
        return 0.0
    crossing = np.flatnonzero(values >= 0.0)
    if crossing.size == 0:
        return math.nan
    j = crossing[0]
    return float(brentq(abscissa, gains[j - 1], gains[j], xtol=1e-14, rtol=1e-13, maxiter=200))


def active_stability(
    gain=0.0,
    phase_deg=0.0,
    system="sensor+actuator",
    constants=None,
    helicopter: Helicopter = Helicopter(),
    stack: Stack | None = None,
    mechanism: Mechanism | None = None,
    realisation: str = "rate",
    rolloff: float = 10.0,
    omega: float | None = None,
    *,
    frequency_hz: float | None = None,
) -> Stability:
    """Stability of the closed loop behind :func:`piezoavc.active_response`.

    Parameters
    ----------
    gain, phase_deg : array_like
        ``|G|`` (V/V, >= 0) and ``eta`` (degrees), broadcast together.
    system : {"baseline", "sensor", "sensor+actuator"}
        Without the actuator the loop has no gain: baseline and sensor are passive.
    constants, stack, mechanism
        Source of the feedback stiffnesses (rule of :func:`piezoavc.feedback_constants`).
    helicopter : Helicopter
    realisation : {"rate", "allpass", "delay"}
        Causal realisation of the complex gain (module docstring); at eta = 0 and
        180 deg all are the pure gain.
    rolloff : float
        Rate-filter corner over ``omega`` (> 1 or inf).
    omega : float, optional
        Frequency in rad/s where the realisation equals ``|G| e^{i eta}``. Default:
        ``helicopter.forcing``; for a helicopter without one, the paper's definition
        of the forcing, the sensor-only natural frequency (with a
        :class:`~piezoavc._validate.ForcingWarning` unless it is the paper's helicopter).
    frequency_hz : float, optional
        The same frequency in Hz (give ``omega`` or ``frequency_hz``, not both).

    Returns
    -------
    Stability
        Kind, spectral abscissa (1/s), static margin K + Re F-tilde and static
        stiffness (N/m); Python scalars for scalar arguments, arrays otherwise;
        ``omega`` (rad/s) the tuning frequency used and ``tuning`` its source.

    Raises
    ------
    ValueError, TypeError
        For bad gains, phases, options or objects of the wrong type.

    Notes
    -----
    The poles are the eigenvalues of :func:`closed_loop_matrix` (relative
    coordinate and controller states). "Marginal" uses a tolerance of
    ``1e-9 sqrt(K_max / m_r)`` on the real parts, ``K_max`` the largest stiffness in
    the loop, well above the round-off of the 2-4 state eigenproblem.

    See Also
    --------
    stability_boundary : the first unstable gain at one phase.
    loop_state : stability along a sweep of gains.

    Examples
    --------
    >>> from piezoavc.control import active_stability
    >>> active_stability(24.8, 180.0, constants="fe").kind
    'statically divergent'
    >>> active_stability(20.0, 180.0).kind
    'stable'
    >>> import piezoavc
    >>> h = piezoavc.Helicopter(M_H=450.0, M_F=3800.0, K=9.0e6, C=3000.0, forcing=120.0)
    >>> active_stability(47.5, 182.0, helicopter=h).kind      # tuned at 120 rad/s
    'oscillatory unstable'
    """
    _validate.choice("system", system, ACTIVE_SYSTEMS)
    helicopter = _validate.instance("helicopter", helicopter, Helicopter)
    full = feedback_constants(constants, stack, mechanism)
    gain = _validate.nonempty("gain", _validate.finite_array("gain", gain, nonnegative=True, unit="V/V"))
    phase = _validate.nonempty("phase_deg", _validate.finite_array("phase_deg", phase_deg, unit="deg"))
    _validate.phase_in_degrees("phase_deg", phase)
    omega, source = tuning_frequency(helicopter, full, omega, frequency_hz, context="active_stability")
    used = _loop.feedback_for_system(system, full)
    model = LoopModel(helicopter, used, omega, realisation, rolloff)  # validates the options
    return _loop.stability(
        gain, phase, helicopter, used, model.omega, model.realisation, model.rolloff, model.pade_order, tuning=source
    )


def loop_frequency_response(gain, phase_deg, omega, model: LoopModel = LoopModel()) -> np.ndarray:
    """Loop gain ``L(i omega) = F1 G(i omega) / (K0 - m_r omega^2 + i omega C)``.

    With this L the characteristic equation is ``1 + L = 0`` (negative feedback), so
    the Nyquist criterion and the margins apply directly (the open loop is stable).

    See Also
    --------
    loop_system : the same L(s) as a python-control system.
    lagged_loop_response : times the loop's lags.
    margins : its gain and phase margins.

    Examples
    --------
    >>> from piezoavc.control import LoopModel, loop_frequency_response
    >>> L = loop_frequency_response(10.0, 180.0, LoopModel().omega)
    >>> round(float(abs(L)), 4)  # about 10 F1 / F0 = 2.2e6 / 623800 at the sensor-only frequency
    3.5264
    """
    gain = _check_gain(gain)
    _validate.instance("model", model, LoopModel)
    omega = _validate.finite_array("omega", omega, nonnegative=True, unit="rad/s")
    plant = 1.0 / (model.passive_stiffness - model.reduced_mass * omega**2 + 1j * omega * model.helicopter.C)
    return model.feedback.F1 * gain * controller(phase_deg, model).response(omega) * plant


def loop_system(gain, phase_deg, model: LoopModel = LoopModel()):
    """The open loop ``L(s)`` of :func:`loop_frequency_response` as a python-control ``StateSpace``.

    Parameters
    ----------
    gain, phase_deg : float
        ``|G|`` (V/V, >= 0) and ``eta`` (degrees).
    model : LoopModel

    Returns
    -------
    control.StateSpace
        SISO, time in s. Input ``"f_support"``: the force across the support (N)
        acting on the relative coordinate; output ``"f_actuator"``: the actuator force
        ``F1 u`` (N) that the loop feeds back, so that the closed loop is
        ``feedback(L, 1)`` (negative feedback) and ``stability_margins(L)`` applies.
        States ``z`` (m), ``zdot`` (m/s) and the controller's.

    Raises
    ------
    ModuleNotFoundError
        Without python-control (``pip install "piezoavc[control]"``).

    See Also
    --------
    loop_frequency_response : the same L(i omega) directly.
    margins : python-control's margins of it.

    Examples
    --------
    >>> from piezoavc.control import LoopModel, loop_system
    >>> L = loop_system(10.0, 180.0)
    >>> L.nstates, L.input_labels, L.output_labels
    (3, ['f_support'], ['f_actuator'])
    >>> round(abs(complex(L(1j * LoopModel().omega))), 4)  # as loop_frequency_response
    3.5264
    """
    ct = _validate.require("control", "control", "piezoavc.control.loop_system")
    gain = _check_gain(gain)
    ctrl = controller(phase_deg, model)
    Ap, Bp = _plant(model)
    n = ctrl.A.shape[0]
    # Series connection: plant (force -> [z, z']) into controller ([z, z'] -> u); L = F1 |G| u / f.
    A = np.block([[Ap, np.zeros((2, n))], [ctrl.B, ctrl.A]]) if n else Ap
    B = np.vstack([Bp, np.zeros((n, 1))])
    C = model.feedback.F1 * gain * np.hstack([ctrl.D, ctrl.C])
    states = ["z", "zdot"] + [f"controller{i}" for i in range(n)]
    return ct.ss(
        A, B, C, np.zeros((1, 1)), inputs=["f_support"], outputs=["f_actuator"], states=states, name="open_loop"
    )


#: Names of the outputs of :func:`closed_loop_statespace` with ``coordinates="absolute"``,
#: those of :class:`piezoavc.Response`.
CLOSED_LOOP_OUTPUTS = ("x1", "x2", "a1", "a2")
#: Names of the outputs of :func:`closed_loop_statespace` with ``coordinates="relative"``.
RELATIVE_OUTPUTS = ("z", "a1", "a2")
#: The two state-space forms of :func:`closed_loop_statespace`.
COORDINATES = ("relative", "absolute")


def closed_loop_statespace(gain, phase_deg, model: LoopModel = LoopModel(), coordinates: str = "relative"):
    """The closed loop of Fig. 2 as a python-control ``StateSpace`` in the paper's variables.

    Parameters
    ----------
    gain, phase_deg : float
        ``|G|`` (V/V, >= 0) and ``eta`` (degrees) of the realised controller.
    model : LoopModel
        Helicopter, feedback stiffnesses and causal realisation.
    coordinates : {"relative", "absolute"}
        ``"relative"`` (default): states ``z = X1 - X2`` (m), ``zdot`` (m/s) and the
        controller's; outputs ``"z"`` = ``(X1 - X2) K / P_0`` and ``"a1", "a2"`` =
        ``X'' M_F / P_0``. The rigid-body mode of the free pair (both masses
        translating under the net load) has no state here, so every pole is a pole of
        the loop; a step response of ``z`` settles (on the loop's time scale, ``1 /
        zeta omega``) and ``control.dcgain`` is finite: ``z`` tends to
        ``K (m_r / M_H) / (K + F^s + F_0 + F_1 G(0))`` and the accelerations to
        ``M_F / (M_H + M_F)``, the whole helicopter accelerating as one body.
        ``"absolute"``: the free-free model, states ``X1, X2`` (m), ``X1dot, X2dot``
        (m/s) and the controller's, outputs ``"x1", "x2"`` = ``X K / P_0`` and
        ``"a1", "a2"``, as in :class:`piezoavc.Response`; it keeps the rigid-body double
        pole at s = 0, so its displacements drift under a step and its DC gain is
        infinite (python-control's ``dcgain`` fails on it).

    Returns
    -------
    control.StateSpace
        Input ``"f"`` = ``F_hub / P_0``, the hub load over its amplitude (so that the
        transfer functions are per unit load). Time is in s, so ``sys(1j * omega)`` at
        ``omega = r omega_ref`` is the response at ``r``; at the tuning frequency
        ``model.omega`` it equals :func:`piezoavc.active_response` with the paper's
        complex gain (``z = x1 - x2``; for ``x = X e^{i omega t}``,
        ``X'' M_F / P_0 = -omega^2 X M_F / P_0``).

    Raises
    ------
    ModuleNotFoundError
        Without python-control (``pip install "piezoavc[control]"``).
    ValueError
        For an unknown ``coordinates``.

    See Also
    --------
    loop_system : the open loop for ``control.stability_margins``.
    full_state_space : the free-free system in SI units, with ``z`` and ``u``.

    Examples
    --------
    >>> import numpy as np, piezoavc
    >>> import control
    >>> from piezoavc.control import LoopModel, closed_loop_statespace
    >>> model = LoopModel()
    >>> sys = closed_loop_statespace(10.0, 180.0, model)
    >>> sys.output_labels
    ['z', 'a1', 'a2']
    >>> round(float(control.dcgain(sys)[2, 0]), 6)     # M_F / (M_H + M_F) = 2200 / 2500
    0.88
    >>> a2 = piezoavc.active_response(model.r, 10.0, 180.0).a2
    >>> bool(np.isclose(sys(1j * model.omega)[2, 0], a2))
    True
    """
    ct = _validate.require("control", "control", "piezoavc.control.closed_loop_statespace")
    _validate.choice("coordinates", coordinates, COORDINATES)
    h = model.helicopter
    if coordinates == "relative":
        gain = _check_gain(gain)
        ctrl = controller(phase_deg, model)
        A = _assemble(gain, ctrl, model)
        n = A.shape[0] - 2
        B = np.zeros((A.shape[0], 1))
        B[1, 0] = 1.0 / h.M_H  # m_r z'' = ... + (m_r / M_H) F_hub
        support = model.reduced_mass * A[1]  # the support force on the hub, over the states
        C = np.vstack([np.eye(1, A.shape[0]) * h.K, h.M_F / h.M_H * support, -support])
        D = np.array([[0.0], [h.M_F / h.M_H], [0.0]])
        states = ["z", "zdot"] + [f"controller{i}" for i in range(n)]
        return ct.ss(A, B, C, D, inputs=["f"], outputs=list(RELATIVE_OUTPUTS), states=states, name="closed_loop")
    full = full_state_space(gain, phase_deg, model)
    # Per unit load P_0: B and D scale by P_0 = 1; rows X -> K X, X'' -> M_F X''.
    scale = np.array([h.K, h.K, h.M_F, h.M_F])[:, None]
    n = full.A.shape[0] - 4
    states = ["X1", "X2", "X1dot", "X2dot"] + [f"controller{i}" for i in range(n)]
    return ct.ss(
        full.A,
        full.B,
        scale * full.C[:4],
        scale * full.D[:4],
        inputs=["f"],
        outputs=list(CLOSED_LOOP_OUTPUTS),
        states=states,
        name="closed_loop",
    )


class Margins(NamedTuple):
    """Classical margins of the loop (python-control ``stability_margins``).

    ``gain_margin`` is the factor by which |G| can grow before instability (inf if
    the Nyquist curve never crosses the negative real axis), ``phase_margin_deg`` the
    phase lag that can be added at the gain crossover (inf if |L| < 1 everywhere);
    the frequencies are in rad/s.

    Sign of the phase margin: python-control returns ``180 + angle L(i w_gc)`` with
    the angle taken in (-360, 0] deg, and among several crossovers the one of
    smallest magnitude. A *negative* phase margin does not mean instability here.
    At eta = 180 deg the loop gain is negative at low frequency,
    ``L(0) = -F1 |G| / K0`` (between -1 and 0 while the loop is stable), so the
    Nyquist curve starts on the negative real axis inside the unit circle and
    leaves it just past -1, at an angle a little above 180 deg: adding a phase
    *lead* of ``|phase_margin_deg|`` there (not a lag) would reach -1. Judge
    stability from the poles (:func:`active_stability`), and read a negative
    phase margin as a lead margin.
    """

    gain_margin: float
    phase_margin_deg: float
    phase_crossover: float
    gain_crossover: float


def margins(gain, phase_deg, model: LoopModel = LoopModel()) -> Margins:
    """Gain and phase margins of ``L(s)`` (:func:`loop_system`) from python-control.

    See :class:`Margins` for why a stable loop can have a negative phase margin.

    Raises
    ------
    ModuleNotFoundError
        Without python-control (``pip install "piezoavc[control]"``).

    See Also
    --------
    loop_system : the open loop measured.
    phase_margin : lag and lead margins, with the loop's lags.
    delay_margin : the added delay the loop tolerates.

    Examples
    --------
    >>> from piezoavc.control import margins
    >>> round(margins(10.0, 180.0).gain_margin, 4)  # (K0 / F1) / |G| = 24.8276 / 10
    2.4828
    """
    import warnings

    ct = _validate.require("control", "control", "piezoavc.control.margins")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # python-control warns when a margin does not exist
        gm, pm, _, wpc, wgc, _ = ct.stability_margins(loop_system(gain, phase_deg, model), returnall=False)
    return Margins(float(gm), float(pm), float(wpc), float(wgc))


def closed_loop_poles_control(gain, phase_deg, model: LoopModel = LoopModel()) -> np.ndarray:
    """Closed-loop poles from python-control: ``feedback(L, 1)`` of :func:`loop_system`.

    See Also
    --------
    closed_loop_poles : the same poles from the state matrix.
    loop_system : the open loop closed here.

    Examples
    --------
    >>> import numpy as np
    >>> from piezoavc.control import closed_loop_poles, closed_loop_poles_control
    >>> a = np.sort_complex(closed_loop_poles_control(10.0, 180.0))
    >>> bool(np.allclose(a, np.sort_complex(closed_loop_poles(10.0, 180.0))))
    True
    """

    ct = _validate.require("control", "control", "piezoavc.control.closed_loop_poles_control")
    poles = ct.feedback(loop_system(gain, phase_deg, model), 1).poles()
    return poles[np.lexsort((poles.imag, poles.real))]


class FullModel(NamedTuple):
    """Full 2-DOF closed loop ``q' = A q + B F_hub``, ``y = C q + D F_hub`` (SI units).

    States ``q = [X1, X2, X1', X2', controller states]``; outputs
    ``y = [X1, X2, X1'', X2'', z, u]`` in SI units (m, m/s^2), with ``z = X1 - X2`` and
    ``u = G(s) z`` (m), the controller output, so that ``V_pa = (phi / z) u``. The
    accelerations are dimensional, named ``X1ddot``, ``X2ddot`` (the non-dimensional
    ``a = X'' M_F / P_0`` of :class:`piezoavc.Response` are the outputs of
    :func:`closed_loop_statespace`).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    outputs: tuple = ("X1", "X2", "X1ddot", "X2ddot", "z", "u")


def full_state_space(gain, phase_deg, model: LoopModel = LoopModel()) -> FullModel:
    """The free-free 2-DOF system of Fig. 2 with the causal controller in the loop.

    See Also
    --------
    closed_loop_statespace : the same loop in the paper's variables.
    closed_loop_matrix : the relative coordinate alone.

    Examples
    --------
    >>> import numpy as np
    >>> from piezoavc.control import full_state_space
    >>> f = full_state_space(10.0, 180.0)
    >>> f.A.shape, f.outputs[4]
    ((5, 5), 'z')
    >>> round(float(np.linalg.eigvals(f.A).imag.max()), 2)  # the support mode, rad/s
    111.16
    """
    gain = _check_gain(gain)
    ctrl = controller(phase_deg, model)
    h, F1 = model.helicopter, model.feedback.F1
    n = ctrl.A.shape[0]
    # Internal support force on the hub, -(C z' + K0 z + F1 |G| (C_c x_c + D_c [z, z'])),
    # written as a row over [X1, X2, V1, V2, x_c].
    relative = np.array([[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]])  # [z, z'] from q
    support = np.hstack(
        [
            -(model.passive_stiffness * relative[0] + h.C * relative[1]) - F1 * gain * (ctrl.D @ relative)[0],
            -F1 * gain * ctrl.C[0],
        ]
    )
    size = 4 + n
    A = np.zeros((size, size))
    A[0, 2] = A[1, 3] = 1.0
    A[2] = support / h.M_H
    A[3] = -support / h.M_F
    if n:
        A[4:, :4] = ctrl.B @ relative
        A[4:, 4:] = ctrl.A
    B = np.zeros((size, 1))
    B[2, 0] = 1.0 / h.M_H
    C = np.zeros((6, size))
    C[0, 0] = C[1, 1] = 1.0
    C[2], C[3] = A[2], A[3]
    C[4, :4] = relative[0]
    C[5] = gain * np.hstack([(ctrl.D @ relative)[0], ctrl.C[0]])
    D = np.zeros((6, 1))
    D[2, 0] = 1.0 / h.M_H
    return FullModel(A, B, C, D)


__all__ = [
    "CLOSED_LOOP_OUTPUTS",
    "COORDINATES",
    "RELATIVE_OUTPUTS",
    "Controller",
    "FullModel",
    "LoopModel",
    "Margins",
    "REALISATIONS",
    "STABILITY_KINDS",
    "closed_loop_matrices",
    "Stability",
    "StabilityMap",
    "active_stability",
    "closed_loop_matrix",
    "closed_loop_poles",
    "closed_loop_poles_control",
    "closed_loop_statespace",
    "controller",
    "full_state_space",
    "loop_frequency_response",
    "loop_system",
    "margins",
    "minimal_lag",
    "spectral_abscissa",
    "stability_boundary",
    "stability_map",
    "LoopState",
    "closed_loop_poles_sweep",
    "loop_state",
    "hurwitz_margins",
    "rate_coefficients",
    "spectral_abscissa_batch",
]


# =====================================================================================
# Margins and lags (issue 15, item 7). A new section: the functions above are unchanged.
# =====================================================================================


@dataclass(frozen=True)
class LoopLags:
    """Lags between the stack's motion and the actuator's voltage that the paper leaves out.

    SI units; the bandwidths are in Hz, not rad/s.

    Parameters
    ----------
    amplifier_bandwidth : float
        -3 dB corner of the power amplifier, modelled as a first-order low-pass
        ``w_a / (s + w_a)``, ``w_a = 2 pi f_a``; ``inf`` (default) for none.
    sensor_bandwidth : float
        -3 dB corner of the sensor chain's low-pass (conditioning, anti-alias filter),
        first order; ``inf`` for none.
    sample_time : float
        Sampling period of a digital controller, s (>= 0; 0 for an analogue loop).
    sample_delays : float
        The loop's delay in sampling periods: half a period for the zero-order hold
        and one of computation by default, ``tau = 1.5 T``.
    sensor_highpass : float
        Corner of the sensor amplifier's DC blocking, Hz (>= 0; 0 for none), the
        high-pass ``s / (s + w_h)`` of :func:`piezoavc.electrical.sensor_amplifier`;
        its phase is a lead.
    pade_order : int
        Order of the Pade approximant of the delay in the eigenvalue analysis (1-12);
        frequency responses and margins use the exact ``e^{-i omega tau}``.

    Every lag multiplies the loop gain ``L(s)``; the controller is *not* retuned for
    them, so at the forcing the loop's phase is ``eta`` plus the lags' phase.
    """

    amplifier_bandwidth: float = math.inf
    sensor_bandwidth: float = math.inf
    sample_time: float = 0.0
    sample_delays: float = 1.5
    sensor_highpass: float = 0.0
    pade_order: int = 6

    def __post_init__(self):
        for name in ("amplifier_bandwidth", "sensor_bandwidth"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float, np.floating)) and value == math.inf):
                value = _validate.positive(name, value, "Hz")
            object.__setattr__(self, name, float(value))
        object.__setattr__(self, "sample_time", _validate.nonnegative("sample_time", self.sample_time, "s"))
        object.__setattr__(self, "sample_delays", _validate.nonnegative("sample_delays", self.sample_delays))
        object.__setattr__(
            self, "sensor_highpass", _validate.nonnegative("sensor_highpass", self.sensor_highpass, "Hz")
        )
        order = _validate.integer_at_least("pade_order", self.pade_order, 1)
        if order > 12:
            raise ValueError(f"pade_order must be an integer in 1..12; got {order!r}")
        object.__setattr__(self, "pade_order", order)

    @property
    def delay(self) -> float:
        """The loop's pure delay ``sample_delays * sample_time``, s."""
        return self.sample_delays * self.sample_time

    def _rational(self):
        """``[(num, den), ...]`` of the first-order factors (coefficients in s, highest first)."""
        factors = []
        for f in (self.amplifier_bandwidth, self.sensor_bandwidth):
            if f != math.inf:
                w = 2.0 * math.pi * f
                factors.append((np.array([w]), np.array([1.0, w])))
        if self.sensor_highpass > 0.0:
            factors.append((np.array([1.0, 0.0]), np.array([1.0, 2.0 * math.pi * self.sensor_highpass])))
        return factors

    def response(self, omega, extra_delay: float = 0.0) -> np.ndarray:
        """``H(i omega)`` of the lags (exact delay plus ``extra_delay`` in s), omega in rad/s."""
        omega = np.asarray(omega, dtype=float)
        s = 1j * omega
        value = np.exp(-s * (self.delay + extra_delay))
        for num, den in self._rational():
            value = value * np.polyval(num, s) / np.polyval(den, s)
        return value

    def statespace(self, extra_delay: float = 0.0):
        """SISO ``(A, B, C, D)`` of the lags, the delay (plus ``extra_delay``, s) by Pade."""
        from scipy import signal

        num, den = np.array([1.0]), np.array([1.0])
        for n, d in self._rational():
            num, den = np.polymul(num, n), np.polymul(den, d)
        tau = self.delay + extra_delay
        if tau > 0.0:
            pn, pd = _pade(tau, self.pade_order)
            num, den = np.polymul(num, pn), np.polymul(den, pd)
        if den.size == 1:
            return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[num[0] / den[0]]])
        A, B, C, D = signal.tf2ss(num, den)
        return A, B, C, D


def _pade(tau: float, order: int):
    """Numerator and denominator (highest power first) of the ``order`` Pade approximant of ``e^{-s tau}``."""
    k = np.arange(order + 1)
    coeff = (
        np.array(
            [
                math.factorial(2 * order - j)
                * math.factorial(order)
                / (math.factorial(2 * order) * math.factorial(j) * math.factorial(order - j))
                for j in k
            ]
        )
        * tau**k
    )
    num = (coeff * (-1.0) ** k)[::-1]
    den = coeff[::-1]
    return num, den


def _check_lags(lags) -> LoopLags:
    return LoopLags() if lags is None else _validate.instance("lags", lags, LoopLags)


def lagged_loop_response(
    gain, phase_deg, omega, model: LoopModel = LoopModel(), lags: LoopLags | None = None, extra_delay: float = 0.0
) -> np.ndarray:
    """``L(i omega) H(i omega)``: :func:`loop_frequency_response` times the lags (exact delay), omega in rad/s.

    See Also
    --------
    loop_frequency_response : without the lags.
    LoopLags : the amplifier, sensor and sampling lags.

    Examples
    --------
    >>> import numpy as np
    >>> from piezoavc.control import LoopModel, lagged_loop_response, loop_frequency_response
    >>> w = LoopModel().omega
    >>> ratio = lagged_loop_response(10.0, 180.0, w, extra_delay=1e-3) / loop_frequency_response(10.0, 180.0, w)
    >>> round(float(np.degrees(np.angle(ratio))), 3)  # deg: -omega tau = -135.376 rad/s x 1 ms
    -7.756
    """
    lags = _check_lags(lags)
    return loop_frequency_response(gain, phase_deg, omega, model) * lags.response(omega, extra_delay)


def lagged_closed_loop_matrix(
    gain, phase_deg, model: LoopModel = LoopModel(), lags: LoopLags | None = None, extra_delay: float = 0.0
) -> np.ndarray:
    """State matrix of the closed loop with the lags (delay by Pade), states ``[z, z', controller, lags]``.

    The open loop is the series plant -> controller -> lags, ``L H``; the loop is
    closed with negative feedback (``1 + L H = 0``, as :func:`loop_frequency_response`).

    See Also
    --------
    closed_loop_matrix : without the lags.
    lagged_spectral_abscissa : its largest real part.

    Examples
    --------
    >>> import math
    >>> from piezoavc.control import LoopLags, lagged_closed_loop_matrix
    >>> lagged_closed_loop_matrix(10.0, 180.0).shape  # no lags: closed_loop_matrix
    (3, 3)
    >>> lagged_closed_loop_matrix(10.0, 180.0, lags=LoopLags(amplifier_bandwidth=2 * math.pi * 1e3)).shape
    (4, 4)
    """
    lags = _check_lags(lags)
    gain = _check_gain(gain)
    extra = _validate.nonnegative("extra_delay", extra_delay, "s")
    ctrl = controller(phase_deg, model)
    Ap, Bp = _plant(model)
    nc = ctrl.A.shape[0]
    # plant + controller: input force, output u (m), states [z, z', x_c]
    A1 = np.block([[Ap, np.zeros((2, nc))], [ctrl.B, ctrl.A]]) if nc else Ap
    B1 = np.vstack([Bp, np.zeros((nc, 1))])
    C1 = np.hstack([ctrl.D, ctrl.C])
    Al, Bl, Cl, Dl = lags.statespace(extra)
    nl = Al.shape[0]
    k = model.feedback.F1 * gain
    n1 = A1.shape[0]
    A = np.zeros((n1 + nl, n1 + nl))
    A[:n1, :n1] = A1
    if nl:
        A[n1:, :n1] = Bl @ C1
        A[n1:, n1:] = Al
    # output of the lags: y = Cl x_l + Dl u; feedback force -k y on the plant input
    C = np.hstack([Dl[0, 0] * C1, Cl]) if nl else Dl[0, 0] * C1
    B = np.vstack([B1, np.zeros((nl, 1))])
    return A - k * (B @ C)


def lagged_spectral_abscissa(
    gain, phase_deg, model: LoopModel = LoopModel(), lags: LoopLags | None = None, extra_delay: float = 0.0
) -> float:
    """Largest real part (1/s) of the poles of :func:`lagged_closed_loop_matrix` (> 0: unstable).

    See Also
    --------
    spectral_abscissa : without the lags.
    lagged_stability_boundary : the gain where it turns positive.

    Examples
    --------
    >>> from piezoavc.control import lagged_spectral_abscissa
    >>> round(lagged_spectral_abscissa(10.0, 180.0), 4)  # no lags: -C / (2 m_r), 1/s
    -0.13
    """
    return float(np.linalg.eigvals(lagged_closed_loop_matrix(gain, phase_deg, model, lags, extra_delay)).real.max())


def _loop_polynomials(gain, phase_deg, model: LoopModel, lags: LoopLags):
    """Numerator and denominator in s (highest first) of the rational part of ``L H``."""
    from scipy import signal

    ctrl = controller(phase_deg, model)
    if ctrl.A.size:
        n0, den_c = signal.ss2tf(ctrl.A, ctrl.B[:, :1], ctrl.C, ctrl.D[:, :1])
        n1, _ = signal.ss2tf(ctrl.A, ctrl.B[:, 1:], ctrl.C, ctrl.D[:, 1:])
        num_c = np.polyadd(n0[0], np.polymul(n1[0], [1.0, 0.0]))
    else:
        num_c, den_c = np.array([ctrl.D[0, 1], ctrl.D[0, 0]]), np.array([1.0])
    num = model.feedback.F1 * gain * np.atleast_1d(num_c)
    den = np.polymul(np.atleast_1d(den_c), [model.reduced_mass, model.helicopter.C, model.passive_stiffness])
    for n, d in lags._rational():
        num, den = np.polymul(num, n), np.polymul(den, d)
    return np.trim_zeros(num, "f") if np.any(num) else np.array([0.0]), den


def _crossings(num, den, w0):
    """Positive frequencies (rad/s) where ``|N(i w)| = |D(i w)|``, and the loop's rational phase there."""
    from scipy.optimize import brentq

    def in_x(p):  # p(s) with s = i w0 x, as a polynomial in x (highest first)
        n = p.size - 1
        return p * (1j * w0) ** np.arange(n, -1, -1)

    def square(p):
        q = in_x(p)
        return np.polymul(q, np.conj(q)).real

    scale = max(np.abs(square(den)).max(), 1e-300)
    poly = np.polysub(square(num) / scale, square(den) / scale)
    roots = np.roots(np.trim_zeros(poly, "f")) if np.any(poly) else np.zeros(0)
    candidates = np.sort(roots[(np.abs(roots.imag) <= 1e-6 * np.abs(roots)) & (roots.real > 0)].real) * w0

    def f(w):
        s = 1j * w
        return float(np.log(abs(np.polyval(num, s))) - np.log(abs(np.polyval(den, s))))

    out = []
    for w in candidates:
        lo, hi = w * (1 - 1e-6), w * (1 + 1e-6)
        if f(lo) * f(hi) < 0.0:
            w = brentq(f, lo, hi, xtol=1e-14 * w, rtol=1e-14)
        if not out or abs(w - out[-1]) > 1e-9 * w:
            out.append(float(w))
    crossings = np.array(out)
    s = 1j * crossings
    return crossings, np.angle(np.polyval(num, s) / np.polyval(den, s))


def _margin_data(gain, phase_deg, model: LoopModel, lags: LoopLags):
    """``(stable, crossovers (rad/s), phase of L H there (rad, exact delay))``."""
    stable = lagged_spectral_abscissa(gain, phase_deg, model, lags) < 0.0
    if gain == 0.0:
        return stable, np.zeros(0), np.zeros(0)
    num, den = _loop_polynomials(gain, phase_deg, model, lags)
    crossings, theta = _crossings(num, den, model.omega)
    return stable, crossings, theta - crossings * lags.delay


def gain_crossovers(gain, phase_deg, model: LoopModel = LoopModel(), lags: LoopLags | None = None) -> np.ndarray:
    """Frequencies (rad/s, > 0, increasing) where ``|L(i omega) H(i omega)| = 1``.

    Exact: the positive real roots of ``|N(i w)|^2 - |D(i w)|^2`` (the delay has unit
    magnitude), in the frequency scaled by ``model.omega``, each polished by Brent's
    method on ``log |N / D|``.

    See Also
    --------
    phase_margin : the margins at these crossovers.
    delay_margin : the delay margin at these crossovers.

    Examples
    --------
    >>> from piezoavc.control import gain_crossovers
    >>> gain_crossovers(10.0, 180.0).round(2).tolist()  # rad/s
    [111.16, 170.36]
    """
    lags = _check_lags(lags)
    gain = _check_gain(gain)
    if gain == 0.0:
        return np.zeros(0)
    num, den = _loop_polynomials(gain, phase_deg, model, lags)
    return _crossings(num, den, model.omega)[0]


class PhaseMargin(NamedTuple):
    """Phase margins of the lagged loop ``L H`` at its gain crossovers (degrees, rad/s).

    ``lag_deg``: the smallest extra phase lag (the same at every frequency) that puts
    ``L H`` on -1 at a crossover, at ``lag_frequency``; ``lead_deg`` the same for a
    lead, at ``lead_frequency``; ``margin_deg = min(lag_deg, lead_deg)``. ``inf`` (and
    frequency ``nan``) when ``|L H|`` never reaches 1. ``crossovers`` (rad/s) and
    ``stable`` (the closed loop with the lags, by its poles). An unstable loop has no
    margin: its margins are reported as 0.
    """

    margin_deg: float
    lag_deg: float
    lead_deg: float
    lag_frequency: float
    lead_frequency: float
    crossovers: tuple
    stable: bool


def phase_margin(gain, phase_deg, model: LoopModel = LoopModel(), lags: LoopLags | None = None) -> PhaseMargin:
    """Phase margins (lag and lead) of the causal loop with its lags.

    Parameters
    ----------
    gain, phase_deg : float
        ``|G|`` (V/V, >= 0) and ``eta`` (deg) of the realisation of ``model``.
    model : LoopModel
    lags : LoopLags, optional
        Amplifier, sensor, sampling lags (none by default).

    Returns
    -------
    PhaseMargin

    Notes
    -----
    At each crossover ``w_i`` the phase ``theta_i = arg(L H)(i w_i)`` gives the lag
    ``(theta_i + 180) mod 360`` and the lead ``360`` minus it. The paper's loop near
    ``eta = 180`` deg crosses ``|L| = 1`` on the flank of the lightly damped support
    mode, where ``L`` is within the structural damping's angle of -1: its lead margin is
    a fraction of a degree, and any phase lead there (a sensor high-pass) destabilises it.
    python-control's ``stability_margins`` reports the same crossover as a negative
    phase margin (:class:`Margins`).

    See Also
    --------
    gain_crossovers : the frequencies it is measured at.
    delay_margin : the same crossovers, as a delay.
    phase_tolerance : an error in the phase setting instead.

    Examples
    --------
    >>> from piezoavc.control import phase_margin
    >>> pm = phase_margin(10.0, 180.0)
    >>> pm.stable, round(pm.lead_deg, 3), round(pm.lag_deg, 1)
    (True, 0.199, 180.3)
    """
    lags = _check_lags(lags)
    gain = _check_gain(gain)
    return _phase_margin(*_margin_data(gain, phase_deg, model, lags))


def _phase_margin(stable, crossings, theta) -> PhaseMargin:
    if not stable:
        return PhaseMargin(0.0, 0.0, 0.0, math.nan, math.nan, tuple(float(w) for w in crossings), False)
    if crossings.size == 0:
        return PhaseMargin(math.inf, math.inf, math.inf, math.nan, math.nan, (), True)
    lag = np.mod(np.degrees(theta) + 180.0, 360.0)
    lead = np.where(lag > 0.0, 360.0 - lag, 0.0)
    i, j = int(np.argmin(lag)), int(np.argmin(lead))
    return PhaseMargin(
        float(min(lag[i], lead[j])),
        float(lag[i]),
        float(lead[j]),
        float(crossings[i]),
        float(crossings[j]),
        tuple(float(w) for w in crossings),
        True,
    )


class DelayMargin(NamedTuple):
    """The extra pure delay (s) the lagged loop tolerates, and the frequency (rad/s) it destabilises at.

    ``delay = min_i lag_i / w_i`` over the gain crossovers (``inf`` with none);
    ``stable`` as in :class:`PhaseMargin` (0 for an unstable loop).
    """

    delay: float
    frequency: float
    stable: bool


def delay_margin(gain, phase_deg, model: LoopModel = LoopModel(), lags: LoopLags | None = None) -> DelayMargin:
    """Delay margin of the causal loop with its lags: the smallest added delay that makes it unstable.

    A delay ``tau`` turns ``L H`` by ``-w tau`` at every frequency, so a closed-loop pole
    reaches ``s = i w_i`` when ``w_i tau`` equals the lag margin at the crossover
    ``w_i``: ``tau = min_i lag_i / w_i`` (lags in rad). A delay adds lag only, never
    lead, so a loop that is endangered by a lead (the paper's near 180 deg) can have a
    large delay margin and a tiny lead margin at once.

    See Also
    --------
    phase_margin : the lag margin it divides by the crossover.
    gain_crossovers : the crossover frequencies.

    Examples
    --------
    >>> from piezoavc.control import delay_margin
    >>> d = delay_margin(10.0, 180.0)
    >>> d.stable, round(d.delay * 1e3, 2)   # ms
    (True, 18.47)
    """
    lags = _check_lags(lags)
    gain = _check_gain(gain)
    return _delay_margin(*_margin_data(gain, phase_deg, model, lags))


def _delay_margin(stable, crossings, theta) -> DelayMargin:
    if not stable:
        return DelayMargin(0.0, math.nan, False)
    if crossings.size == 0:
        return DelayMargin(math.inf, math.nan, True)
    tau = np.mod(theta + math.pi, 2.0 * math.pi) / crossings
    i = int(np.argmin(tau))
    return DelayMargin(float(tau[i]), float(crossings[i]), True)


class PhaseTolerance(NamedTuple):
    """How far the controller's phase setting ``eta`` can move before the loop is unstable (deg).

    ``lead_deg``: the largest increase of ``eta`` (realisation re-tuned at the forcing)
    keeping the loop stable, ``lag_deg`` the largest decrease (each capped at
    ``span_deg``; ``capped_*`` says so). 0 for an unstable loop.
    """

    lead_deg: float
    lag_deg: float
    capped_lead: bool
    capped_lag: bool


def phase_tolerance(
    gain, phase_deg, model: LoopModel = LoopModel(), lags: LoopLags | None = None, span_deg: float = 180.0
) -> PhaseTolerance:
    """Tolerance of the loop to an error in the controller's phase at the forcing.

    The realisation is rebuilt at ``eta + d`` for a scan of ``d`` (geometric from
    10⁻⁴ deg to ``span_deg``, both signs), and Brent's method finds where the spectral
    abscissa of :func:`lagged_closed_loop_matrix` first reaches zero. Unlike the phase
    margin (a rotation of ``L`` at its crossover), this is an error in the setting
    ``eta``, at the forcing, where the realisation is exact.

    See Also
    --------
    phase_margin : a rotation of L at its crossover instead.
    robust_gain : the largest gain meeting stated margins.

    Examples
    --------
    >>> from piezoavc.control import phase_tolerance
    >>> t = phase_tolerance(10.0, 180.0)
    >>> round(t.lead_deg, 3), t.lag_deg, t.capped_lag  # deg; the lag capped at span_deg
    (0.241, 180.0, True)
    """
    from scipy.optimize import brentq

    lags = _check_lags(lags)
    gain = _check_gain(gain)
    eta = _check_phase(phase_deg)
    span = _validate.positive("span_deg", span_deg, "deg")

    def sigma(d):
        return lagged_spectral_abscissa(gain, eta + d, model, lags)

    if sigma(0.0) >= 0.0:
        return PhaseTolerance(0.0, 0.0, False, False)
    steps = np.concatenate([[0.0], np.geomspace(1e-4, span, 140)])
    result = []
    for sign in (1.0, -1.0):
        previous = 0.0
        found = None
        for d in steps[1:]:
            if sigma(sign * d) >= 0.0:
                found = brentq(lambda x: sigma(sign * x), previous, d, xtol=1e-12, rtol=1e-12)
                break
            previous = d
        result.append((span, True) if found is None else (float(found), False))
    return PhaseTolerance(result[0][0], result[1][0], result[0][1], result[1][1])


class RobustGain(NamedTuple):
    """The largest gain meeting stated margins (:func:`robust_gain`).

    ``gain`` ``|G|`` (V/V), ``limited_by`` (``"gain margin"``, ``"phase margin"``,
    ``"delay margin"`` or ``"gain_max"``), the margins it has there: ``phase_margin``
    (:class:`PhaseMargin`), ``gain_margin`` (factor to the first unstable gain),
    ``delay_margin`` (:class:`DelayMargin`), and the required ``phase_margin_deg``,
    ``gain_margin_db``, ``delay_margin_s``.
    """

    gain: float
    limited_by: str
    phase_margin: PhaseMargin
    gain_margin: float
    delay_margin: DelayMargin
    phase_margin_deg: float
    gain_margin_db: float
    delay_margin_s: float


def lagged_stability_boundary(
    phase_deg,
    model: LoopModel = LoopModel(),
    lags: LoopLags | None = None,
    gain_max: float | None = None,
    samples: int = 241,
) -> float:
    """Smallest ``|G|`` in ``(0, gain_max]`` where the lagged loop is unstable (``inf`` if none).

    Scan then Brent on :func:`lagged_spectral_abscissa`; ``gain_max`` defaults to
    ``20 K0 / F1`` (twenty times the static-divergence gain at 180 deg).

    See Also
    --------
    stability_boundary : without the lags.
    lagged_spectral_abscissa : the function whose zero it finds.

    Examples
    --------
    >>> from piezoavc.control import lagged_stability_boundary
    >>> round(lagged_stability_boundary(180.0), 4)  # no lags: K0 / F1 = 5462065.6 / 220000
    24.8276
    """
    from scipy.optimize import brentq

    lags = _check_lags(lags)
    top = (
        20.0 * model.passive_stiffness / abs(model.feedback.F1)
        if gain_max is None
        else _validate.positive("gain_max", gain_max, "V/V")
    )
    samples = _validate.integer_at_least("samples", samples, 2)
    gains = np.linspace(0.0, top, samples)
    values = [lagged_spectral_abscissa(g, phase_deg, model, lags) for g in gains]
    if values[0] >= 0.0:
        return 0.0
    for j in range(1, samples):
        if values[j] >= 0.0:
            return float(
                brentq(
                    lambda g: lagged_spectral_abscissa(g, phase_deg, model, lags),
                    gains[j - 1],
                    gains[j],
                    xtol=1e-13 * top,
                    rtol=1e-13,
                )
            )
    return math.inf


def robust_gain(
    phase_deg,
    model: LoopModel = LoopModel(),
    phase_margin_deg: float = 30.0,
    gain_margin_db: float = 6.0,
    lags: LoopLags | None = None,
    delay_margin_s: float = 0.0,
    gain_max: float | None = None,
    samples: int = 121,
) -> RobustGain:
    """The largest gain ``|G|`` at ``eta = phase_deg`` meeting the stated margins, for every gain below it.

    Parameters
    ----------
    phase_deg : float
        ``eta`` (deg).
    model : LoopModel
    phase_margin_deg : float
        Required :attr:`PhaseMargin.margin_deg` (lag and lead), deg (>= 0).
    gain_margin_db : float
        Required gain margin, dB (>= 0): the lagged loop stays stable up to
        ``10^(gm/20) |G|``.
    lags : LoopLags, optional
    delay_margin_s : float
        Required extra delay the loop must tolerate, s (>= 0).
    gain_max : float, optional
        Upper end of the search, V/V (default ``20 K0 / F1``).
    samples : int
        Gains scanned before the bisection.

    Returns
    -------
    RobustGain
        The largest gain ``g`` such that every gain in ``(0, g]`` meets all margins
        (scan, then bisection on the first failing interval); ``limited_by`` names
        the binding margin.

    See Also
    --------
    phase_margin : the phase margins it requires.
    delay_margin : the delay margin it requires.
    lagged_stability_boundary : the gain margin's reference.

    Examples
    --------
    >>> from piezoavc.control import robust_gain
    >>> r = robust_gain(180.0, phase_margin_deg=0.0)     # 6 dB: half the optimum gain
    >>> round(r.gain, 3), r.limited_by
    (12.443, 'gain margin')
    """
    lags = _check_lags(lags)
    eta = _check_phase(phase_deg)
    pm_req = _validate.nonnegative("phase_margin_deg", phase_margin_deg, "deg")
    gm_req = _validate.nonnegative("gain_margin_db", gain_margin_db, "dB")
    dm_req = _validate.nonnegative("delay_margin_s", delay_margin_s, "s")
    top = (
        20.0 * model.passive_stiffness / abs(model.feedback.F1)
        if gain_max is None
        else _validate.positive("gain_max", gain_max, "V/V")
    )
    factor = 10.0 ** (gm_req / 20.0)
    boundary = lagged_stability_boundary(eta, model, lags, gain_max=top * factor, samples=samples)
    limit, limited_by = (min(top, boundary / factor), "gain margin")
    if top <= boundary / factor:
        limited_by = "gain_max"

    def failure(g):
        if g == 0.0:
            return None
        data = _margin_data(g, eta, model, lags)
        if pm_req > 0.0 and _phase_margin(*data).margin_deg < pm_req:
            return "phase margin"
        if dm_req > 0.0 and _delay_margin(*data).delay < dm_req:
            return "delay margin"
        return None

    gains = np.linspace(0.0, limit, samples)
    gain = limit
    if pm_req > 0.0 or dm_req > 0.0:
        for j in range(1, samples):
            reason = failure(gains[j])
            if reason is not None:
                lo, hi = gains[j - 1], gains[j]
                for _ in range(48):
                    mid = 0.5 * (lo + hi)
                    if failure(mid) is None:
                        lo = mid
                    else:
                        hi = mid
                gain, limited_by = lo, reason
                break
    pm = phase_margin(gain, eta, model, lags)
    dm = delay_margin(gain, eta, model, lags)
    gm = boundary / gain if gain > 0.0 else math.inf
    return RobustGain(float(gain), limited_by, pm, float(gm), dm, pm_req, gm_req, dm_req)


__all__ += [
    "DelayMargin",
    "LoopLags",
    "PhaseMargin",
    "PhaseTolerance",
    "RobustGain",
    "delay_margin",
    "gain_crossovers",
    "lagged_closed_loop_matrix",
    "lagged_loop_response",
    "lagged_spectral_abscissa",
    "lagged_stability_boundary",
    "phase_margin",
    "phase_tolerance",
    "robust_gain",
]


# =====================================================================================
# Vectorised margins (issue 15, item 9: the design search judges whole populations).
# A sibling of phase_margin / delay_margin: the functions above are unchanged.
# =====================================================================================


class ArrayMargins(NamedTuple):
    """Margins of many loops (arrays, :func:`margins_array`): ``gain`` (factor; ``inf`` if the
    Nyquist curve never reaches the negative real axis), ``phase_deg`` (deg, ``inf`` without
    a gain crossover), ``delay`` (s, ``inf`` without one) and ``crossover`` (rad/s) the
    crossover of the smallest phase margin (``nan`` without one)."""

    gain: np.ndarray
    phase_deg: np.ndarray
    delay: np.ndarray
    crossover: np.ndarray


def _rate_loop_response(omega, gain, coefficients, passive_stiffness, F1, m_r, C, tuning, lags, rolloff, lag=None):
    """``L H(i w) = F1 G(i w) H(i w) / (K0 - m_r w^2 + i C w)``, rows: loops, columns: ``omega`` (rad/s).

    ``G`` the rate realisation (:func:`controller`, ``realisation="rate"``) of ``gain`` with
    the ``coefficients`` ``(d0, d1)`` (columns (loops, 1)) of :func:`rate_coefficients` at
    ``tuning`` (rad/s): ``d0 + d1 s w_f / (s + w_f)``, ``w_f = rolloff tuning``. ``m_r`` (kg)
    and ``C`` (N s/m): scalars, or columns (loops, 1) of each loop's helicopter. ``lag``: the
    lags' response ``lags.response(omega)`` if already known.
    """
    d0, d1 = coefficients
    s = 1j * omega
    if rolloff == math.inf:
        shape = d0 + d1 * s
    else:
        wf = rolloff * tuning
        shape = d0 + d1 * s * wf / (s + wf)
    plant = passive_stiffness[:, None] - m_r * omega**2 + 1j * C * omega
    lag = lags.response(omega) if lag is None else lag
    return F1[:, None] * gain[:, None] * shape * lag / plant


def _regula_falsi(f, w0, w1, f0, f1, iterations: int = 6):
    """Roots of ``f`` bracketed by ``[w0, w1]`` (arrays, ``f0 f1 <= 0``): Illinois regula falsi."""
    for _ in range(iterations):
        with np.errstate(invalid="ignore", divide="ignore"):
            w = np.where(f0 != f1, w0 + f0 / (f0 - f1) * (w1 - w0), 0.5 * (w0 + w1))
        fw = f(w)
        left = np.sign(fw) == np.sign(f0)
        w0, f0, f1 = np.where(left, w, w0), np.where(left, fw, f0), np.where(left, 0.5 * f1, f1)
        w1, f1 = np.where(left, w1, w), np.where(left, f1, fw)
        f0 = np.where(left, f0, 0.5 * f0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(f0 != f1, w0 + f0 / (f0 - f1) * (w1 - w0), 0.5 * (w0 + w1))


def margins_array(
    gain,
    phase_deg,
    passive_stiffness,
    F1,
    helicopter: Helicopter = Helicopter(),
    omega: float | None = None,
    lags: LoopLags | None = None,
    rolloff: float = 10.0,
) -> ArrayMargins:
    """Gain, phase and delay margins of many lagged loops at once (vectorised :func:`phase_margin`,
    :func:`delay_margin`).

    Each loop is ``m_r s^2 + C s + K0 + F1 G(s) H(s) = 0`` with the rate realisation ``G``
    of ``gain`` |G| (V/V) and ``phase_deg`` eta (deg) tuned at ``omega`` (rad/s), the lags
    ``H`` of ``lags`` and the helicopter's masses and damping; ``passive_stiffness`` K0 =
    K + F^s + F_0 and ``F1`` (N/m) per loop (broadcast). On a frequency grid (300 points
    log-spaced over 10^-3 .. 10^3 times ``omega``, 121 about each loop's resonance
    ``sqrt(K0/m_r)``, and 0), every crossing of the negative real axis and every gain
    crossover ``|L H| = 1`` is refined by Illinois regula falsi. The gain margin is
    ``1 / max(-Re L H)`` over the crossings of the negative real axis (and ``L H(0)``),
    which for an open-loop-stable loop bounds every gain factor that keeps it stable; the
    phase margin is the smallest ``180 - |arg L H|`` over the crossovers (lag or lead, as
    ``PhaseMargin.margin_deg``), the delay margin the smallest ``((arg L H + 180) mod 360)
    / w`` (as ``DelayMargin.delay``).

    Unlike :func:`phase_margin` it does not test the closed loop's poles (an unstable loop
    is not reported with 0 margins): a caller judges stability by the gain margin (> 1).
    The grid can miss a pair of crossovers closer than its spacing; the tests compare it
    with the exact :func:`phase_margin` and :func:`delay_margin` at random loops.

    Parameters
    ----------
    gain, phase_deg : array_like
        |G| (V/V, >= 0) and eta (deg) of the realisation.
    passive_stiffness, F1 : array_like
        K0 (N/m, > 0) and F1 (N/m) per loop.
    helicopter : Helicopter
        Masses (kg) and damping C (N s/m).
    omega : float, optional
        Tuning frequency of the realisation, rad/s; default the helicopter's forcing, else
        the paper's (as :class:`LoopModel`).
    lags : LoopLags, optional
        None: no lags.
    rolloff : float
        The rate filter's corner over ``omega`` (> 1 or ``inf``).

    Returns
    -------
    ArrayMargins

    Raises
    ------
    ValueError
        For a negative gain, a non-positive K0 or an invalid ``rolloff``.

    See Also
    --------
    phase_margin : one loop, exact crossovers and its poles.
    delay_margin : one loop's delay margin.

    Examples
    --------
    >>> from piezoavc.control import margins_array
    >>> m = margins_array([10.0, 20.0], 180.0, 5.0e6, 1.0e5)   # K0 = 5 MN/m, F1 = 0.1 MN/m
    >>> m.gain.round(6).tolist()   # static divergence at |G| = K0 / F1 = 50: factors 5 and 2.5
    [5.0, 2.5]
    """
    g = _validate.finite_array("gain", gain, nonnegative=True)
    eta = _validate.finite_array("phase_deg", phase_deg, unit="deg")
    K0 = _validate.finite_array("passive_stiffness", passive_stiffness, positive_only=True, unit="N/m")
    f1 = _validate.finite_array("F1", F1, unit="N/m")
    gain, phase, K0, F1 = (np.atleast_1d(v).ravel() for v in np.broadcast_arrays(g, eta, K0, f1))
    shape = np.broadcast_shapes(g.shape, eta.shape, K0.shape, f1.shape)
    lags = LoopLags() if lags is None else _check_lags(lags)
    rolloff = float(rolloff)
    if not (rolloff == math.inf or (math.isfinite(rolloff) and rolloff > 1.0)):
        raise ValueError(f"rolloff must be a real number > 1 or inf; got {rolloff!r}")
    _validate.instance("helicopter", helicopter, Helicopter)
    h = helicopter
    if omega is None:
        omega = LoopModel(helicopter=h, feedback="paper").omega
    tuning = _validate.positive("omega", omega, "rad/s")
    m_r = h.M_H * h.M_F / (h.M_H + h.M_F)
    width = min(max(20.0 * h.C / (2.0 * math.sqrt(h.K * m_r)), 0.02), 0.5)
    out = _margins_of_rows(gain, phase, K0, F1, m_r, h.C, width, tuning, lags, rolloff)
    if len(shape) > 1:
        out = ArrayMargins(*(np.reshape(v, shape) for v in out))
    return out


def _margins_of_rows(gain, phase, K0, F1, m_r, C, width, tuning, lags, rolloff) -> ArrayMargins:
    """:func:`margins_array` of checked 1-D rows (loops). ``m_r`` (kg), ``C`` (N s/m) and the
    relative ``width`` of the grid about the resonance: scalars (one helicopter), or one per
    loop (each loop its own helicopter, as :func:`piezoavc.design.evaluate` needs for many
    perturbed systems at once); the same arithmetic either way."""
    per_row = np.ndim(m_r) > 0
    if per_row:
        m_r, C, width = (np.asarray(v, dtype=float) for v in (m_r, C, width))
    base = tuning * np.geomspace(1e-3, 1e3, 300)
    natural = np.sqrt(K0 / m_r)
    spread = (width[:, None] if per_row else width) * np.linspace(-1.0, 1.0, 121)
    local = natural[:, None] * (1.0 + spread if per_row else (1.0 + spread)[None, :])
    zero = np.zeros((gain.size, 1))
    parts = np.concatenate([np.broadcast_to(base, (gain.size, base.size)), local, zero], axis=1)
    order = np.argsort(parts, axis=1)
    w_grid = np.take_along_axis(parts, order, axis=1)  # each row sorted
    # The lags' response on the grid: the common log-spaced part once, sorted as the grid.
    lag = np.concatenate(
        [np.broadcast_to(lags.response(base), (gain.size, base.size)), lags.response(local), lags.response(zero)],
        axis=1,
    )
    lag = np.take_along_axis(lag, order, axis=1)
    # The realisation's coefficients, once per loop (each response below takes its rows).
    d0, d1 = rate_coefficients(phase, tuning, rolloff)
    d0, d1 = np.asarray(d0, dtype=float)[:, None], np.asarray(d1, dtype=float)[:, None]

    def response(rows, w, lag=None):
        if per_row:
            mass, damping = m_r[rows][:, None], C[rows][:, None]
        else:
            mass, damping = m_r, C
        return _rate_loop_response(
            w, gain[rows], (d0[rows], d1[rows]), K0[rows], F1[rows], mass, damping, tuning, lags, rolloff, lag
        )

    L = response(slice(None), w_grid, lag)
    rows = np.arange(gain.size)

    def exact(r_idx, w):
        return response(r_idx, w[:, None])[:, 0]

    with np.errstate(invalid="ignore", divide="ignore"):
        im, re = L.imag, L.real
        change = np.sign(im[:, :-1]) != np.sign(im[:, 1:])
        r_idx, c_idx = np.nonzero(change)
        re_cross = np.zeros(change.shape)
        if r_idx.size:
            w = _regula_falsi(
                lambda ww: exact(r_idx, ww).imag,
                w_grid[r_idx, c_idx],
                w_grid[r_idx, c_idx + 1],
                im[r_idx, c_idx],
                im[r_idx, c_idx + 1],
            )
            re_cross[r_idx, c_idx] = exact(r_idx, w).real
        negative = np.where(change & (re_cross < 0.0), -re_cross, 0.0)
        worst = np.maximum(negative.max(axis=1), np.where(re[:, 0] < 0.0, -re[:, 0], 0.0))
        gain_margin = np.where(worst > 0.0, 1.0 / worst, np.inf)
        mag = np.log(np.abs(L) + 1e-300)
        cross = np.sign(mag[:, :-1]) != np.sign(mag[:, 1:])
        u = np.where(cross, mag[:, :-1] / (mag[:, :-1] - mag[:, 1:]), 0.0)
        wc = w_grid[:, :-1] + u * (w_grid[:, 1:] - w_grid[:, :-1])
        theta = np.zeros(cross.shape)
        r_idx, c_idx = np.nonzero(cross)
        if r_idx.size:
            w = _regula_falsi(
                lambda ww: np.log(np.abs(exact(r_idx, ww))),
                w_grid[r_idx, c_idx],
                w_grid[r_idx, c_idx + 1],
                mag[r_idx, c_idx],
                mag[r_idx, c_idx + 1],
            )
            wc[r_idx, c_idx] = w
            theta[r_idx, c_idx] = np.angle(exact(r_idx, w))
        pm = np.where(cross, np.pi - np.abs(theta), np.inf)
        lag = np.mod(theta + np.pi, 2.0 * np.pi)  # a delay adds lag only
        delay = np.where(cross & (wc > 0.0), lag / np.where(wc > 0.0, wc, 1.0), np.inf)
    k = np.argmin(pm, axis=1)
    out = ArrayMargins(
        gain_margin,
        np.degrees(pm.min(axis=1)),
        delay.min(axis=1),
        np.where(np.isfinite(pm[rows, k]), wc[rows, k], np.nan),
    )
    return out


def phase_margin_array(gain, phase_deg, passive_stiffness, F1, **options) -> np.ndarray:
    """Phase margins (deg) of many loops: ``margins_array(...).phase_deg`` (``options`` as there).

    See Also
    --------
    margins_array : all the margins at once.
    phase_margin : one loop, exact.

    Examples
    --------
    >>> from piezoavc.control import phase_margin_array
    >>> phase_margin_array([10.0, 20.0], 180.0, 5.0e6, 1.0e5).shape
    (2,)
    """
    return margins_array(gain, phase_deg, passive_stiffness, F1, **options).phase_deg


def delay_margin_array(gain, phase_deg, passive_stiffness, F1, **options) -> np.ndarray:
    """Delay margins (s) of many loops: ``margins_array(...).delay`` (``options`` as there).

    See Also
    --------
    margins_array : all the margins at once.
    delay_margin : one loop, exact.

    Examples
    --------
    >>> from piezoavc.control import delay_margin_array
    >>> delay_margin_array([10.0, 20.0], 180.0, 5.0e6, 1.0e5).shape
    (2,)
    """
    return margins_array(gain, phase_deg, passive_stiffness, F1, **options).delay


__all__ += ["ArrayMargins", "delay_margin_array", "margins_array", "phase_margin_array"]
