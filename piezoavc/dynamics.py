"""Two-degree-of-freedom helicopter model, active (Fig. 2) and passive ARIS (Fig. 1).

Hub ``M_H`` (coordinate X1) and fuselage ``M_F`` (X2) are joined by the gearbox
support (stiffness K, damping C). Active control adds the sensor and actuator
stiffness F-tilde of :mod:`piezoavc.mechanism` in parallel with K; the passive ARIS
adds an absorber mass ``M_A`` on a massless lever of ratio ``Lbar = L2/L1`` moving as
``x_A = (1 + Lbar) X2 - Lbar X1``. A harmonic hub load ``P_0 e^{i omega t}`` (N) drives both.

Equations of motion are derived from Lagrange's equations (:func:`active_equations`,
:func:`passive_equations`, eqs. (22)-(27)); harmonic substitution and a symbolic 2x2
solve give the transfer functions in the non-dimensional variables of the paper::

    x = X / (P_0 / K),   a = -omega^2 X M_F / P_0 = -r^2 x,
    r = omega / omega_ref,   mu = M_H / M_F,   zeta = C / (2 M_F omega_ref),
    beta = F-tilde / K,   mu1 = M_H / M_F,  mu2 = M_A / M_F.

The paper prints the acceleration ratio without the minus sign; magnitudes agree.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from functools import cache
from typing import NamedTuple

import numpy as np

from . import _validate
from ._lambdify import derived_function
from .mechanism import FeedbackStiffness, Mechanism, feedback_stiffness
from .stack import Stack, stack_constants

#: The active systems of Figs. 8-11 (no device, sensor only, sensor and actuator).
ACTIVE_SYSTEMS = ("baseline", "sensor", "sensor+actuator")
#: The named sources of the feedback stiffnesses (see :func:`feedback_constants`).
CONSTANT_SOURCES = ("paper", "fe")

_BLADE_MASS = 65.0  # kg, Table 3 reference blade mass M_b
_ROTOR_SPEED = 32.0  # rad/s, Table 3 rotor speed Omega


_PAPER_M_H, _PAPER_M_F = 300.0, 2200.0
_PAPER_K = 60.01 * _BLADE_MASS * _ROTOR_SPEED**2
_PAPER_C = 0.033 * _BLADE_MASS * _ROTOR_SPEED


@dataclass(frozen=True)
class Helicopter:
    """Masses (kg), support stiffness ``K`` (N/m), damping ``C`` (N s/m) and forcing of the 2-DOF model.

    Defaults are Table 3: ``M_H = 300``, ``M_F = 2200``, ``K = 60.01 M_b Omega^2`` and
    ``C = 0.033 M_b Omega`` with ``M_b = 65 kg``, ``Omega = 32 rad/s``
    (see :meth:`from_rotor`).

    Parameters
    ----------
    M_H, M_F : float
        Hub and fuselage masses, kg (> 0).
    K : float
        Support (gearbox strut) stiffness, N/m (> 0).
    C : float
        Support damping, N s/m (>= 0).
    forcing : float, optional
        The forcing (blade-passage) frequency in rad/s at which the controller is tuned
        and every verdict (stability, margins, feasibility's demand) is judged. ``None``
        (the default) is the paper's definition of its forcing: the natural frequency of
        the sensor-only system (r = 3.17 for Table 3 with the paper's F^s), derived for
        this helicopter and the stiffnesses in use. For a helicopter that is not the
        paper's, give it (``forcing=120.0``, :meth:`forcing_from_hz`,
        :meth:`from_rotor` with ``blades``, :meth:`with_forcing`): a verdict computed
        without it warns with :class:`piezoavc._validate.ForcingWarning` and says which
        frequency it used.
    rotor_speed : float, optional
        Rotor speed Omega in rad/s; needed only to give frequencies per rev
        (``per_rev=``). :meth:`from_rotor` sets it.

    Examples
    --------
    >>> import piezoavc
    >>> h = piezoavc.Helicopter(M_H=450.0, M_F=3800.0, K=9.0e6, C=3000.0, forcing=120.0)
    >>> round(h.forcing_ratio, 3)
    2.466
    >>> round(piezoavc.Helicopter().forcing_ratio, 3)   # the paper's r = 3.17
    3.177
    >>> piezoavc.Helicopter.from_rotor(rotor_speed=30.0, blades=4, M_H=450.0, M_F=3800.0).forcing
    120.0

    See Also
    --------
    piezoavc.control.active_stability : the verdict at the forcing.
    """

    M_H: float = _PAPER_M_H
    M_F: float = _PAPER_M_F
    K: float = _PAPER_K
    C: float = _PAPER_C
    forcing: float | None = None
    rotor_speed: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "M_H", _validate.positive("M_H", self.M_H, "kg"))
        object.__setattr__(self, "M_F", _validate.positive("M_F", self.M_F, "kg"))
        object.__setattr__(self, "K", _validate.positive("K", self.K, "N/m"))
        object.__setattr__(self, "C", _validate.nonnegative("C", self.C, "N s/m"))
        if self.forcing is not None:
            object.__setattr__(self, "forcing", _validate.positive("forcing", self.forcing, "rad/s"))
        if self.rotor_speed is not None:
            object.__setattr__(self, "rotor_speed", _validate.positive("rotor_speed", self.rotor_speed, "rad/s"))
        for name in ("M_H", "M_F", "K") + (("forcing",) if self.forcing is not None else ()):
            _validate.plausible(name, getattr(self, name), stacklevel=4)

    @classmethod
    def from_rotor(
        cls,
        blade_mass: float = _BLADE_MASS,
        rotor_speed: float = _ROTOR_SPEED,
        stiffness_factor: float = 60.01,
        damping_factor: float = 0.033,
        M_H: float = _PAPER_M_H,
        M_F: float = _PAPER_M_F,
        blades: int | None = None,
    ) -> Helicopter:
        """Table 3's scaling: ``K = k M_b Omega^2``, ``C = c M_b Omega`` (kg, rad/s).

        ``blades`` (an integer >= 1), given, sets the forcing to the blade-passage
        frequency ``blades * rotor_speed`` (rad/s, the N/rev hub load of an N-bladed
        rotor); the rotor speed is kept for frequencies per rev.

        Examples
        --------
        >>> import piezoavc
        >>> h = piezoavc.Helicopter.from_rotor(blades=4)
        >>> h.forcing, h.rotor_speed
        (128.0, 32.0)
        """
        blade_mass = _validate.positive("blade_mass", blade_mass, "kg")
        rotor_speed = _validate.positive("rotor_speed", rotor_speed, "rad/s")
        stiffness_factor = _validate.positive("stiffness_factor", stiffness_factor)
        damping_factor = _validate.nonnegative("damping_factor", damping_factor)
        forcing = None if blades is None else _validate.integer_at_least("blades", blades, 1) * rotor_speed
        return cls(
            M_H=M_H,
            M_F=M_F,
            K=stiffness_factor * blade_mass * rotor_speed**2,
            C=damping_factor * blade_mass * rotor_speed,
            forcing=forcing,
            rotor_speed=rotor_speed,
        )

    @classmethod
    def forcing_from_hz(cls, frequency_hz: float, **fields) -> Helicopter:
        """A helicopter (``fields`` as for the constructor) forced at ``frequency_hz`` (Hz).

        Examples
        --------
        >>> import math, piezoavc
        >>> h = piezoavc.Helicopter.forcing_from_hz(120.0 / (2 * math.pi), M_F=3800.0)
        >>> round(h.forcing, 9)
        120.0
        """
        return cls(**fields, forcing=2.0 * math.pi * _validate.positive("frequency_hz", frequency_hz, "Hz"))

    def with_forcing(
        self, omega: float | None = None, *, frequency_hz: float | None = None, per_rev: float | None = None
    ) -> Helicopter:
        """A copy forced at ``omega`` (rad/s), ``frequency_hz`` (Hz) or ``per_rev`` (x rotor speed).

        Exactly one must be given; ``per_rev`` needs ``rotor_speed``.

        Raises
        ------
        ValueError
            For none or several of them, a value <= 0, or ``per_rev`` without a rotor speed.
        """
        import dataclasses

        return dataclasses.replace(self, forcing=self.omega_of(omega=omega, frequency_hz=frequency_hz, per_rev=per_rev))

    def with_forcing_hz(self, frequency_hz: float) -> Helicopter:
        """A copy forced at ``frequency_hz`` (Hz); see :meth:`with_forcing`."""
        return self.with_forcing(frequency_hz=frequency_hz)

    def omega_of(self, *, r=None, omega=None, frequency_hz=None, per_rev=None):
        """A frequency given one way (exactly one of the four) in rad/s.

        ``r`` (the ratio to :attr:`omega_ref`), ``omega`` (rad/s), ``frequency_hz`` (Hz)
        or ``per_rev`` (multiples of ``rotor_speed``); arrays are accepted.

        Raises
        ------
        ValueError
            For none or several given, values <= 0, or ``per_rev`` without a rotor speed.
        """
        given = {
            name: value
            for name, value in (("r", r), ("omega", omega), ("frequency_hz", frequency_hz), ("per_rev", per_rev))
            if value is not None
        }
        if not given:
            raise _validate.ParameterTypeError(
                "r must be finite real numbers > 0 (the ratio omega / omega_ref), or give the frequency as "
                "omega (rad/s), frequency_hz (Hz) or per_rev (x rotor speed); got None"
            )
        if len(given) != 1:
            raise ValueError(
                "give the frequency exactly one way, as r (omega / omega_ref), omega (rad/s), "
                f"frequency_hz (Hz) or per_rev (x rotor speed); got {sorted(given) or 'none'}"
            )
        ((name, value),) = given.items()
        unit = {"r": "", "omega": "rad/s", "frequency_hz": "Hz", "per_rev": "/rev"}[name]
        array = _validate.finite_array(name, value, positive_only=True, unit=unit)
        if array.size == 0:
            raise ValueError(f"{name} must hold at least one frequency; got an empty array")
        if name == "per_rev" and self.rotor_speed is None:
            raise ValueError(
                "per_rev needs the helicopter's rotor_speed (rad/s): build it with "
                "Helicopter(..., rotor_speed=...) or Helicopter.from_rotor(...)"
            )
        factor = {"r": self.omega_ref, "omega": 1.0, "frequency_hz": 2.0 * math.pi, "per_rev": self.rotor_speed}[name]
        result = array * factor
        return float(result) if result.ndim == 0 else result

    def ratio_of(self, *, r=None, omega=None, frequency_hz=None, per_rev=None):
        """:meth:`omega_of` as the paper's ratio ``r = omega / omega_ref`` (-)."""
        result = self.omega_of(r=r, omega=omega, frequency_hz=frequency_hz, per_rev=per_rev)
        return result / self.omega_ref

    @property
    def is_paper(self) -> bool:
        """True for Table 3's masses, stiffness and damping."""
        return (self.M_H, self.M_F, self.K, self.C) == (_PAPER_M_H, _PAPER_M_F, _PAPER_K, _PAPER_C)

    def tuning(self, feedback=None) -> tuple[float, str]:
        """``(omega, source)``: the frequency (rad/s) at which a verdict is computed, and where from.

        ``forcing`` if given (``"helicopter forcing"``), else the paper's definition,
        the natural frequency of the sensor-only system with the sensor stiffness of
        ``feedback`` (``constants`` by the rule of :func:`feedback_constants`; default
        the paper's), ``"sensor-only natural frequency"``.
        """
        if self.forcing is not None:
            return self.forcing, "helicopter forcing"
        return excitation_ratio(feedback, self) * self.omega_ref, "sensor-only natural frequency"

    @property
    def forcing_ratio(self) -> float:
        """``r`` of the forcing, ``omega / omega_ref`` (the paper's 3.177 by default).

        Without ``forcing``, the sensor-only natural frequency with the paper's F^s
        (use :meth:`tuning` for other stiffnesses).
        """
        return self.tuning()[0] / self.omega_ref

    @property
    def forcing_hz(self) -> float:
        """The forcing frequency in Hz (see :attr:`forcing_ratio`)."""
        return self.tuning()[0] / (2.0 * math.pi)

    @property
    def omega_ref(self) -> float:
        """Reference frequency sqrt(K / M_F) in rad/s."""
        return math.sqrt(self.K / self.M_F)

    @property
    def C_ref(self) -> float:
        """Reference damping 2 M_F omega_ref in N s/m."""
        return 2.0 * self.M_F * self.omega_ref

    @property
    def zeta(self) -> float:
        """Damping ratio C / C_ref."""
        return self.C / self.C_ref

    @property
    def mu(self) -> float:
        """Mass ratio M_H / M_F."""
        return self.M_H / self.M_F


def tuning_frequency(
    helicopter: Helicopter,
    feedback=None,
    omega=None,
    frequency_hz=None,
    context: str = "the verdict",
    stacklevel: int = 3,
) -> tuple[float, str]:
    """``(omega in rad/s, source)`` of a verdict: an explicit frequency, else the helicopter's.

    ``omega`` (rad/s) or ``frequency_hz`` (Hz), at most one; without either,
    :meth:`Helicopter.tuning`. A helicopter that is not the paper's and has no
    forcing gets a :class:`~piezoavc._validate.ForcingWarning` naming the frequency used.

    Parameters
    ----------
    helicopter : Helicopter
        Its :meth:`Helicopter.tuning` gives the frequency when none is passed.
    feedback : optional
        ``constants`` for the sensor stiffness of the sensor-only natural frequency
        (the rule of :func:`feedback_constants`).
    omega, frequency_hz : float, optional
        An explicit frequency, in rad/s or Hz (> 0; at most one).
    context : str
        What the warning says is computed at that frequency.
    stacklevel : int
        Passed to ``warnings.warn``.

    Returns
    -------
    tuple of (float, str)
        ``omega`` in rad/s and its source: ``"given"``, ``"helicopter forcing"`` or
        ``"sensor-only natural frequency"``.

    Raises
    ------
    ValueError
        If both ``omega`` and ``frequency_hz`` are given or either is not positive.

    See Also
    --------
    piezoavc.dynamics.Helicopter.tuning : the helicopter's own tuning frequency.
    excitation_ratio : the sensor-only ratio ``r`` used without a forcing.

    Examples
    --------
    The paper's helicopter: ``r = 3.177`` times ``omega_ref = 42.61`` rad/s.

    >>> import piezoavc
    >>> from piezoavc.dynamics import tuning_frequency
    >>> omega, source = tuning_frequency(piezoavc.Helicopter())
    >>> round(omega, 2), source
    (135.38, 'sensor-only natural frequency')
    >>> round(tuning_frequency(piezoavc.Helicopter(), frequency_hz=20.0)[0], 4)  # 2 pi 20
    125.6637
    """
    if omega is not None and frequency_hz is not None:
        raise ValueError("give the tuning frequency as omega (rad/s) or frequency_hz (Hz), not both")
    if omega is not None:
        return _validate.positive("omega", omega, "rad/s"), "given"
    if frequency_hz is not None:
        return 2.0 * math.pi * _validate.positive("frequency_hz", frequency_hz, "Hz"), "given"
    value, source = helicopter.tuning(feedback)
    if source != "helicopter forcing" and not helicopter.is_paper:
        import warnings

        warnings.warn(
            f"{context} is computed for the controller tuned at the sensor-only natural frequency of this "
            f"helicopter, omega = {value:.4g} rad/s ({value / (2 * math.pi):.4g} Hz, r = "
            f"{value / helicopter.omega_ref:.4g}), the paper's definition of its forcing, because the "
            "helicopter gives no forcing; pass Helicopter(..., forcing=<rad/s>) (or omega=) for yours",
            _validate.ForcingWarning,
            stacklevel=stacklevel,
        )
    return value, source


class Response(NamedTuple):
    """Complex non-dimensional response: displacements ``x1, x2`` and accelerations ``a1, a2``.

    ``x = X / (P_0/K)``; ``a = -omega^2 X M_F / P_0``. Index 1 is the hub, 2 the fuselage.
    """

    x1: np.ndarray
    x2: np.ndarray
    a1: np.ndarray
    a2: np.ndarray


# --------------------------------------------------------------------------- symbolic


def _time_symbols():
    import sympy as sp

    t = sp.Symbol("t", real=True)
    x1, x2 = sp.Function("x_1")(t), sp.Function("x_2")(t)
    return t, x1, x2


def dimensional_symbols():
    """``M_H, M_F, M_A, K, C, P_0, omega, Lbar`` (positive) and the complex ``Ftilde``.

    ``P_0`` is the hub load amplitude (N); the actuator's zero-gain stiffness is ``F_0^A``.
    """
    import sympy as sp

    M_H, M_F, M_A, K, C, P_0, omega, Lbar = sp.symbols("M_H M_F M_A K C P_0 omega Lbar", positive=True)
    Ftilde = sp.Symbol("Ftilde")
    return M_H, M_F, M_A, K, C, P_0, omega, Lbar, Ftilde


def dimensionless_symbols():
    """``r, mu, zeta, mu1, mu2, Lbar`` (positive) and the complex ``beta = Ftilde / K``."""
    import sympy as sp

    r, mu, zeta, mu1, mu2 = sp.symbols("r mu zeta mu1 mu2", positive=True)
    Lbar = sp.Symbol("Lbar", positive=True)
    beta = sp.Symbol("beta")
    return r, mu, zeta, mu1, mu2, Lbar, beta


def _lagrange(kinetic, potential, dissipation, coordinates, forces):
    """Lagrange's equations with Rayleigh dissipation: ``d/dt dT/dq' - dL/dq + dD/dq' - Q``."""
    import sympy as sp

    t = coordinates[0].args[0]
    lagrangian = kinetic - potential
    equations = []
    for q, Q in zip(coordinates, forces):
        qd = sp.diff(q, t)
        equations.append(
            sp.expand(sp.diff(sp.diff(lagrangian, qd), t) - sp.diff(lagrangian, q) + sp.diff(dissipation, qd) - Q)
        )
    return equations


def _active_parts(Ftilde):
    """``(T, V, R, Q)`` of hub and fuselage joined by K + ``Ftilde`` and C."""
    import sympy as sp

    M_H, M_F, _, K, C, P_0, omega, _, _ = dimensional_symbols()
    t, x1, x2 = _time_symbols()
    kinetic = (M_H * sp.diff(x1, t) ** 2 + M_F * sp.diff(x2, t) ** 2) / 2
    potential = (K + Ftilde) * (x1 - x2) ** 2 / 2
    dissipation = C * (sp.diff(x1, t) - sp.diff(x2, t)) ** 2 / 2
    return kinetic, potential, dissipation, (P_0 * sp.exp(sp.I * omega * t), sp.S.Zero)


def _passive_parts():
    """``(T, V, R, Q)`` of the ARIS model; the absorber moves as ``(1 + Lbar) x2 - Lbar x1``."""
    import sympy as sp

    M_H, M_F, M_A, K, C, P_0, omega, Lbar, _ = dimensional_symbols()
    t, x1, x2 = _time_symbols()
    xA = (1 + Lbar) * x2 - Lbar * x1
    kinetic = (M_H * sp.diff(x1, t) ** 2 + M_F * sp.diff(x2, t) ** 2 + M_A * sp.diff(xA, t) ** 2) / 2
    potential = K * (x1 - x2) ** 2 / 2
    dissipation = C * (sp.diff(x1, t) - sp.diff(x2, t)) ** 2 / 2
    return kinetic, potential, dissipation, (P_0 * sp.exp(sp.I * omega * t), sp.S.Zero)


MODELS = ("active", "passive")


def lagrangian_parts(model: str = "active", system: str = "sensor+actuator"):
    """Kinetic energy T, potential energy V, Rayleigh dissipation R and generalised forces Q.

    The ingredients of Lagrange's equations
    ``d/dt dL/dq_j' - dL/dq_j + dR/dq_j' = Q_j`` with ``L = T - V`` and ``q = (x_1, x_2)``,
    from which :func:`active_equations` and :func:`passive_equations` (eqs. (22)-(27))
    are derived.

    Parameters
    ----------
    model : {"active", "passive"}
        The ACSR model of Fig. 2 or the ARIS model of Fig. 1.
    system : {"baseline", "sensor", "sensor+actuator"}
        Active model only: what the stacks add to the support stiffness K.

    Returns
    -------
    tuple
        ``(T, V, R, (Q_1, Q_2))`` as SymPy expressions in ``x_1(t), x_2(t)`` (m), in J,
        J, W and N.

    Raises
    ------
    ValueError
        For an unknown ``model`` or ``system``, or a ``system`` given for the passive model.
    """
    _validate.choice("model", model, MODELS)
    if model == "passive":
        if system != "sensor+actuator":
            raise ValueError(f"system applies to the active model only; got system={system!r} for model='passive'")
        return _passive_parts()
    return _active_parts(added_stiffness_symbolic(system))


def _active_model(Ftilde):
    """Lagrange's equations of hub and fuselage joined by K + ``Ftilde`` and C."""
    t, x1, x2 = _time_symbols()
    kinetic, potential, dissipation, forces = _active_parts(Ftilde)
    return _lagrange(kinetic, potential, dissipation, [x1, x2], list(forces))


@cache
def active_equations(system: str = "sensor+actuator"):
    """Equations of motion (= 0) of the ACSR model, Fig. 2, from Lagrange's equations.

    ``system``: ``"baseline"`` (F-tilde = 0), ``"sensor"`` (F-tilde = F^s) or
    ``"sensor+actuator"`` (F-tilde = F^s + F_0 + F_1 |G| e^{i eta}, eqs. 20-21).
    """
    return _active_model(added_stiffness_symbolic(system))


def feedback_symbols():
    """``F^s, F_0^A, F_1^A`` (N/m), ``|G|`` (V/V) and ``eta`` (rad), all real."""
    import sympy as sp

    return sp.symbols("F^s F_0^A F_1^A |G| eta", real=True)


def added_stiffness_symbolic(system: str = "sensor+actuator"):
    """F-tilde (N/m), the stiffness the stacks add in parallel with K, eqs. (16), (20)-(21).

    ``"baseline"``: 0; ``"sensor"``: F^s; ``"sensor+actuator"``:
    F^s + F_0 + F_1 |G| e^{i eta}, in the symbols of :func:`feedback_symbols`.
    """
    import sympy as sp

    _validate.choice("system", system, ACTIVE_SYSTEMS)
    Fs, F0a, F1a, gain, eta = feedback_symbols()
    return {"baseline": sp.Integer(0), "sensor": Fs, "sensor+actuator": Fs + F0a + F1a * gain * sp.exp(sp.I * eta)}[
        system
    ]


@cache
def passive_equations():
    """Equations of motion (= 0) of the ARIS model, Fig. 1, eqs. (26)-(27).

    The absorber mass on the massless lever moves as ``x_A = (1 + Lbar) x2 - Lbar x1``.
    """
    t, x1, x2 = _time_symbols()
    kinetic, potential, dissipation, forces = _passive_parts()
    return _lagrange(kinetic, potential, dissipation, [x1, x2], list(forces))


def second_order_form(equations):
    """Matrices ``(M, D, S, f)`` of ``M x'' + D x' + S x = f(t)`` from equations of motion (= 0).

    Each entry is the derivative of an equation with respect to an acceleration, a
    velocity or a coordinate; what no coordinate multiplies is the load.
    """
    import sympy as sp

    t, x1, x2 = _time_symbols()
    coordinates = [x1, x2]
    velocities = [sp.diff(q, t) for q in coordinates]
    accelerations = [sp.diff(q, t, 2) for q in coordinates]

    def coefficients(variables):
        return sp.Matrix([[sp.expand(sp.diff(eq, v)) for v in variables] for eq in equations])

    M, D, S = coefficients(accelerations), coefficients(velocities), coefficients(coordinates)
    state = sp.Matrix(accelerations + velocities + coordinates)
    linear = (M.row_join(D).row_join(S)) * state
    load = sp.Matrix([sp.simplify(-(eq - linear[i])) for i, eq in enumerate(equations)])
    return M, D, S, load


def matrix_form(model: str = "active", system: str = "sensor+actuator"):
    """``(M, C, K, f)`` of ``M x'' + C x' + K x = f(t)``: Lagrange's equations collected.

    The mass, damping and stiffness matrices of :func:`lagrangian_parts` (via
    :func:`active_equations` or :func:`passive_equations` and :func:`second_order_form`),
    each entry written in a short factored or collected form.

    Parameters
    ----------
    model : {"active", "passive"}
    system : {"baseline", "sensor", "sensor+actuator"}
        Active model only (see :func:`lagrangian_parts`).

    Returns
    -------
    tuple of sympy.Matrix
        ``M`` (kg), ``C`` (N s/m), ``K`` (N/m), 2x2, and the load ``f`` (N), 2x1.

    Raises
    ------
    ValueError
        For an unknown ``model`` or ``system``, or a ``system`` given for the passive model.
    """
    lagrangian_parts(model, system)  # validates model and system
    motion = active_equations(system) if model == "active" else passive_equations()
    M, C, K, f = second_order_form(motion)
    return tuple(m.applyfunc(lambda e: _tidy(e) if e.free_symbols else e) for m in (M, C, K)) + (f,)


def harmonic_system(equations):
    """Dynamic stiffness ``Z`` and load ``P`` with ``Z [X1, X2] = P`` for ``x_i = X_i e^{i omega t}``."""
    import sympy as sp

    t, x1, x2 = _time_symbols()
    omega = dimensional_symbols()[6]
    X1, X2 = sp.symbols("X_1 X_2")
    phasor = sp.exp(sp.I * omega * t)
    substituted = [
        sp.expand(sp.simplify(eq.subs({x1: X1 * phasor, x2: X2 * phasor}).doit() / phasor)) for eq in equations
    ]
    Z, P = sp.linear_eq_to_matrix(substituted, [X1, X2])
    return sp.simplify(Z), sp.simplify(P)


def _solve_and_scale(Z, P, substitutions):
    """Solve ``Z X = P`` and express ``x = X K / P_0`` and ``a = -omega^2 X M_F / P_0``.

    ``Z / K`` and ``P / P_0`` are made non-dimensional first; Cramer's rule then gives
    ``x`` as a ratio of two polynomials, each factored on its own.
    """
    import sympy as sp

    M_H, M_F, M_A, K, C, P_0, omega, Lbar, Ftilde = dimensional_symbols()
    Z_nd = (Z / K).subs(substitutions).applyfunc(lambda e: sp.expand(sp.powsimp(e, force=True)))
    P_nd = (P / P_0).subs(substitutions)
    det = sp.factor(Z_nd.det())
    displacements = []
    for i in range(2):
        numerator_matrix = sp.Matrix(Z_nd)
        numerator_matrix[:, i] = P_nd
        displacements.append(sp.expand(numerator_matrix.det()) / det)
    scale = sp.expand(sp.powsimp((-(omega**2) * M_F / K).subs(substitutions), force=True))
    accelerations = [sp.factor(sp.cancel(scale * x)) for x in displacements]
    return (*displacements, *accelerations)


@cache
def _active_harmonic():
    """``(Z, P)`` of the active model with a general added stiffness ``Ftilde``."""
    return harmonic_system(_active_model(dimensional_symbols()[8]))


@cache
def _passive_harmonic():
    return harmonic_system(passive_equations())


def _active_substitutions():
    """Dimensional to non-dimensional: F-tilde = beta K, M_H = mu M_F, C = 2 zeta M_F omega_ref."""
    import sympy as sp

    M_H, M_F, _, K, C, _, omega, _, Ftilde = dimensional_symbols()
    r, mu, zeta, _, _, _, beta = dimensionless_symbols()
    omega_ref = sp.sqrt(K / M_F)
    return {Ftilde: beta * K, M_H: mu * M_F, C: 2 * zeta * M_F * omega_ref, omega: r * omega_ref}


def _passive_substitutions():
    """Dimensional to non-dimensional: M_H = mu1 M_F, M_A = mu2 M_F, C = 2 zeta M_F omega_ref."""
    import sympy as sp

    M_H, M_F, M_A, K, C, _, omega, Lbar, _ = dimensional_symbols()
    r, _, zeta, mu1, mu2, Lbar_nd, _ = dimensionless_symbols()
    omega_ref = sp.sqrt(K / M_F)
    return {M_H: mu1 * M_F, M_A: mu2 * M_F, C: 2 * zeta * M_F * omega_ref, omega: r * omega_ref, Lbar: Lbar_nd}


@cache
def active_transfer_functions():
    """``(x1, x2, a1, a2)`` of the active model in ``r, mu, zeta, beta``, eqs. (22)-(25).

    Derived with a general added stiffness ``F-tilde = beta K``, which covers all three
    systems: baseline beta = 0, sensor beta = F^s/K, sensor + actuator
    beta = (F^s + F_0 + F_1 G)/K.
    """
    return _solve_and_scale(*_active_harmonic(), _active_substitutions())


@cache
def passive_transfer_functions():
    """``(x1, x2, a1, a2)`` of the ARIS model in ``r, mu1, mu2, zeta, Lbar``."""
    return _solve_and_scale(*_passive_harmonic(), _passive_substitutions())


def _undamped_natural_frequency_squared(Z, substitutions):
    """The non-zero root r^2 of det Z = 0 with C = 0 (the elastic mode; the other is rigid)."""
    import sympy as sp

    C = dimensional_symbols()[4]
    r = dimensionless_symbols()[0]
    r2 = sp.Symbol("r2", positive=True)
    det = sp.simplify(Z.subs(C, 0).det().subs(substitutions))
    det = sp.expand(det.subs(r, sp.sqrt(r2)))
    (root,) = [root for root in sp.solve(det, r2) if root != 0]
    return sp.factor(sp.simplify(root))


@cache
def active_natural_frequency_squared():
    """``r_n^2 = (1 + beta)(1 + mu)/mu``: the elastic mode of the undamped active model."""
    return _undamped_natural_frequency_squared(_active_harmonic()[0], _active_substitutions())


@cache
def passive_natural_frequency_squared():
    """Elastic-mode ``r_n^2`` of the undamped ARIS model."""
    return _undamped_natural_frequency_squared(_passive_harmonic()[0], _passive_substitutions())


def _tidy(coefficient, depth: int = 2):
    """A short equivalent of a polynomial coefficient: factored, or collected in one symbol."""
    import sympy as sp

    coefficient = sp.expand(coefficient)
    candidates = [sp.factor(coefficient)]
    if depth > 0:
        for symbol in sorted(coefficient.free_symbols, key=lambda s: s.name):
            collected = sp.collect(coefficient, symbol, evaluate=False)
            if len(collected) > 1 or next(iter(collected)) != 1:
                candidates.append(sp.Add(*(_tidy(c, depth - 1) * k for k, c in collected.items())))
    return min(candidates, key=lambda e: (sp.count_ops(e), len(str(e))))


@cache
def transfer_function_coefficients(model: str = "active") -> dict:
    """Numerator and denominator polynomials in r of the transfer functions, named coefficients.

    Both models' responses (eqs. (22)-(25) and the ARIS responses after (27)) share one
    form: ``x_j = N_j(r) / (r^2 Delta(r))`` and ``a_j = -r^2 x_j = -N_j(r) / Delta(r)``
    (the r^2 is the rigid-body mode of the free pair of masses), with quadratics
    ``Delta(r) = d_0 + d_1 r + d_2 r^2`` and ``N_j(r) = n_j0 + n_j1 r + n_j2 r^2``.

    Parameters
    ----------
    model : {"active", "passive"}
        The active model (in ``r, mu, zeta, beta``) or the ARIS model (``r, mu1, mu2,
        zeta, Lbar``).

    Returns
    -------
    dict
        ``"denominator"``, ``"x1"``, ``"x2"``: tuples of SymPy coefficients in ascending
        powers of r (each factored or collected to a short form, dimensionless).

    Raises
    ------
    ValueError
        For an unknown ``model``.
    """
    import sympy as sp

    _validate.choice("model", model, MODELS)
    x1, x2, a1, a2 = active_transfer_functions() if model == "active" else passive_transfer_functions()
    r = dimensionless_symbols()[0]
    result = {}
    delta = None
    for name, acceleration in (("x1", a1), ("x2", a2)):
        numerator, denominator = sp.fraction(sp.together(acceleration))
        numerator, denominator = sp.Poly(sp.expand(-numerator), r), sp.Poly(sp.expand(denominator), r)
        # Normalise so that Delta has the leading coefficient of the first response.
        if delta is None:
            delta = denominator
        scale = sp.cancel(delta.LC() / denominator.LC())
        numerator, denominator = numerator * scale, denominator * scale
        if sp.expand(denominator.as_expr() - delta.as_expr()) != 0:
            raise RuntimeError(f"the {model} responses do not share one denominator")
        result[name] = tuple(_tidy(c) for c in reversed(numerator.all_coeffs()))
    result["denominator"] = tuple(_tidy(c) for c in reversed(delta.all_coeffs()))
    return {"denominator": result["denominator"], "x1": result["x1"], "x2": result["x2"]}


@cache
def optimum_gain_symbolic():
    """Gain magnitude at eta = 180 deg where the net stiffness K + F-tilde vanishes."""
    import sympy as sp

    K = dimensional_symbols()[3]
    Fs, F0a, F1a, gain = sp.symbols("F^s F_0^A F_1^A |G|", positive=True)
    (root,) = sp.solve(sp.Eq(K + Fs + F0a + F1a * gain * sp.exp(sp.I * sp.pi), 0), gain)
    return root, (K, Fs, F0a, F1a)


def paper_active_closed_forms():
    """Eqs. (22)-(25) as printed (acceleration ratios without the minus sign)."""
    import sympy as sp

    r, mu, zeta, _, _, _, beta = dimensionless_symbols()
    kappa = 1 + beta
    denominator = mu * r**4 - kappa * (1 + mu) * r**2 - 2 * sp.I * zeta * r**3 * (1 + mu)
    x1 = (kappa - r**2 + 2 * sp.I * zeta * r) / denominator
    x2 = (kappa + 2 * sp.I * zeta * r) / denominator
    acc_denominator = mu * r**2 - kappa * (1 + mu) - 2 * sp.I * zeta * r * (1 + mu)
    a1 = (kappa - r**2 + 2 * sp.I * zeta * r) / acc_denominator
    a2 = (kappa + 2 * sp.I * zeta * r) / acc_denominator
    return x1, x2, a1, a2


def paper_passive_closed_forms():
    """The ARIS frequency responses printed after eq. (27) (acceleration without minus sign)."""
    import sympy as sp

    r, _, zeta, mu1, mu2, Lbar, _ = dimensionless_symbols()
    inertia = mu1 + mu2 * Lbar**2 + mu1 * mu2 * (1 + Lbar) ** 2
    total = 1 + mu1 + mu2
    denominator = r**4 * inertia - total * r**2 - 2 * sp.I * zeta * r**3 * total
    n1 = 1 - r**2 * (1 + mu2 * (1 + Lbar) ** 2) + 2 * sp.I * zeta * r
    n2 = 1 - r**2 * mu2 * Lbar * (1 + Lbar) + 2 * sp.I * zeta * r
    acc_denominator = r**2 * inertia - total - 2 * sp.I * zeta * r * total
    return n1 / denominator, n2 / denominator, n1 / acc_denominator, n2 / acc_denominator


# ---------------------------------------------------------------------------- numeric


def _horner_in_r(expression):
    """``expression`` as a ratio of polynomials in ``r`` in Horner form, ``r^2`` factors as ``r2``.

    NumPy evaluates the result in about half the array operations of the factored
    form when only ``r`` is an array: each coefficient is a scalar computed once, and
    each power of ``r`` costs one product. A common factor ``r^2`` becomes the
    argument ``r2`` (passed as ``r * r``), so that no power of an array is printed.
    """
    import sympy as sp

    r = dimensionless_symbols()[0]
    r2 = sp.Symbol("r2", positive=True)

    def horner(polynomial):
        polynomial = sp.expand(polynomial)
        lowest = min(sp.Poly(polynomial, r).monoms())[0]
        inner = sp.horner(sp.expand(polynomial / r**lowest), wrt=r)
        return r2 ** (lowest // 2) * r ** (lowest % 2) * inner

    numerator, denominator = sp.fraction(expression)  # already a ratio of polynomials in r
    return horner(numerator) / horner(denominator), r2


@derived_function(modules="numpy", cse=True, fast_powers=True)
def _active_numeric():
    """``f(r, r*r, mu, zeta, beta) -> (x1, x2, a1, a2)`` from :func:`active_transfer_functions`."""
    r, mu, zeta, _, _, _, beta = dimensionless_symbols()
    pairs = [_horner_in_r(e) for e in active_transfer_functions()]
    return (r, pairs[0][1], mu, zeta, beta), [e for e, _ in pairs]


@derived_function(modules="numpy", cse=True, fast_powers=True)
def _passive_numeric():
    """``f(r, r*r, mu1, mu2, zeta, Lbar) -> (x1, x2, a1, a2)`` from :func:`passive_transfer_functions`."""
    r, _, zeta, mu1, mu2, Lbar, _ = dimensionless_symbols()
    pairs = [_horner_in_r(e) for e in passive_transfer_functions()]
    return (r, pairs[0][1], mu1, mu2, zeta, Lbar), [e for e, _ in pairs]


@derived_function(modules="numpy")
def _active_rn2_numeric():
    _, mu, _, _, _, _, beta = dimensionless_symbols()
    return (mu, beta), active_natural_frequency_squared()


@derived_function(modules="numpy")
def _passive_rn2_numeric():
    _, _, _, mu1, mu2, Lbar, _ = dimensionless_symbols()
    return (mu1, mu2, Lbar), passive_natural_frequency_squared()


@derived_function(modules="math")
def _optimum_gain_numeric():
    root, arguments = optimum_gain_symbolic()
    return arguments, root


CONSTANTS_RULE = """\
Which feedback stiffnesses are used (the same rule for every function that takes
``constants``, ``stack`` and ``mechanism``):

- ``constants=None`` (the default): derived from ``stack`` and ``mechanism`` (as
  ``"fe"``) when either is given, otherwise the paper's rounded values (``"paper"``);
- ``"paper"``: the paper's F^s = 8.44 × 10⁵ N/m and F = 6.238 × 10⁵ + 2.2 × 10⁵ G N/m
  (:data:`piezoavc.paper.PAPER_FEEDBACK`); they belong to the paper's own stack and
  mechanism, so passing ``stack`` or ``mechanism`` with them raises ``ValueError``;
- ``"fe"``: derived from ``stack`` and ``mechanism`` (the paper's Table 2 where not given);
- a :class:`~piezoavc.mechanism.FeedbackStiffness` (N/m): used as given; passing
  ``stack`` or ``mechanism`` with it raises ``ValueError``.
"""


def _check_stack(stack: Stack) -> None:
    """Warn (PhysicalRangeWarning) about stack dimensions that look like a unit slip."""
    for name in ("t_piezo", "t_metal", "diameter", "width", "depth"):
        value = getattr(stack, name, None)
        if value is not None and (name != "t_metal" or getattr(stack, "metal_spacers", True)):
            _validate.plausible(
                f"stack.{name}", value, "m", key="diameter" if name in ("width", "depth") else name, stacklevel=5
            )


def feedback_constants(
    constants=None, stack: Stack | None = None, mechanism: Mechanism | None = None
) -> FeedbackStiffness:
    """The feedback stiffnesses ``(F^s, F_0, F_1)`` in N/m, eqs. (16), (20).

    Parameters
    ----------
    constants : None, {"paper", "fe"} or FeedbackStiffness
        Source of the stiffnesses, see the rule below.
    stack : Stack, optional
        The piezo stack (default: the paper's Table 2).
    mechanism : Mechanism, optional
        The rhombus (default: the paper's Table 2).

    Returns
    -------
    FeedbackStiffness
        ``Fs, F0, F1`` in N/m.

    Raises
    ------
    ValueError
        For an unknown ``constants``, non-finite stiffnesses, or a ``stack`` or
        ``mechanism`` passed together with constants that would ignore them.
    TypeError
        If ``stack`` or ``mechanism`` is not a :class:`~piezoavc.stack.Stack` /
        :class:`~piezoavc.mechanism.Mechanism`.

    Notes
    -----
    {rule}
    See Also
    --------
    added_stiffness : the stiffness these constants add for a gain.
    piezoavc.stack.stack_constants : the stack constants they are built from.
    optimum_gain : the gain that cancels ``K`` with them.

    Examples
    --------
    >>> import piezoavc
    >>> piezoavc.feedback_constants().Fs
    844000.0
    >>> stack = piezoavc.Stack(n_layers=81)
    >>> round(piezoavc.feedback_constants(stack=stack).Fs)  # "fe"
    1056261
    """
    if stack is not None:
        _validate.instance("stack", stack, Stack)
        _check_stack(stack)
    if mechanism is not None:
        _validate.instance("mechanism", mechanism, Mechanism)
    given = [name for name, value in (("stack", stack), ("mechanism", mechanism)) if value is not None]
    if isinstance(constants, FeedbackStiffness):
        if given:
            raise ValueError(
                f"{' and '.join(given)} cannot be combined with constants given as a FeedbackStiffness: "
                "those stiffnesses are used as given and the "
                f"{' and '.join(given)} would be ignored; pass one or the other"
            )
        for name, value in zip(FeedbackStiffness._fields, constants):
            _validate.finite(name, value, "N/m")
        return constants
    if constants is None:
        constants = "fe" if given else "paper"
    _validate.choice("constants", constants, CONSTANT_SOURCES)
    if constants == "paper":
        if given:
            raise ValueError(
                f"constants='paper' are the paper's rounded stiffnesses of its own stack and mechanism, so "
                f"the {' and '.join(given)} passed would be ignored; omit constants (or pass "
                f"constants='fe') to derive the stiffnesses from the {' and '.join(given)}"
            )
        from .paper import PAPER_FEEDBACK

        return PAPER_FEEDBACK
    return feedback_stiffness(
        stack_constants(Stack() if stack is None else stack), Mechanism() if mechanism is None else mechanism
    )


feedback_constants.__doc__ = feedback_constants.__doc__.replace(
    "    {rule}\n", textwrap.indent(CONSTANTS_RULE, "    ") + "\n"
)


def complex_gain(gain, phase_deg):
    """The complex gain ``G = |G| e^{i eta}`` of eq. (21), broadcast over its arguments.

    Parameters
    ----------
    gain : array_like
        ``|G|`` (V/V), finite and >= 0.
    phase_deg : array_like
        ``eta`` in degrees, finite.

    Returns
    -------
    numpy.ndarray
        Complex ``G`` (V/V).

    Raises
    ------
    ValueError
        For a negative or non-finite gain or a non-finite phase.

    See Also
    --------
    added_stiffness : the stiffness that depends on this gain.

    Examples
    --------
    >>> import piezoavc
    >>> complex(piezoavc.complex_gain(2.0, 90.0)).imag
    2.0
    """
    gain = _gain_array(gain)
    phase = _validate.nonempty("phase_deg", _validate.finite_array("phase_deg", phase_deg, unit="deg"))
    return gain * np.exp(1j * np.deg2rad(phase))


def added_stiffness(
    gain=0.0,
    phase_deg=0.0,
    system="sensor+actuator",
    constants=None,
    stack: Stack | None = None,
    mechanism: Mechanism | None = None,
) -> np.ndarray:
    """The stiffness F-tilde (N/m, complex) that sensor and actuator add in parallel with K.

    Parameters
    ----------
    gain, phase_deg : array_like
        ``|G|`` (V/V, >= 0) and ``eta`` (degrees) of eq. (21); broadcast together.
    system : {"baseline", "sensor", "sensor+actuator"}
        ``0``, ``F^s`` (16) or ``F^s + F_0 + F_1 G`` (20).
    constants, stack, mechanism
        Source of the stiffnesses: see :func:`feedback_constants` (``None``: the
        paper's unless a stack or mechanism is given).

    Returns
    -------
    numpy.ndarray
        Complex F-tilde in N/m, of the broadcast shape of ``gain`` and ``phase_deg``.

    Raises
    ------
    ValueError
        For bad gains, phases or options, or conflicting ``constants`` and ``stack``.

    See Also
    --------
    feedback_constants : the stiffnesses ``F^s``, ``F_0``, ``F_1`` it combines.
    complex_gain : the complex gain ``G`` of eq. (21).
    added_stiffness_symbolic : its symbolic form, eqs. (16) and (20).

    Examples
    --------
    >>> import piezoavc
    >>> F = piezoavc.added_stiffness(10.0, 180.0)
    >>> complex(F).real  # 8.44e5 + 6.238e5 - 10 * 2.2e5
    -732200.0
    """
    _validate.choice("system", system, ACTIVE_SYSTEMS)
    feedback = feedback_constants(constants, stack, mechanism)
    _validate.phase_in_degrees("phase_deg", _phase_array(phase_deg, warn=False))
    return _added_stiffness(gain, phase_deg, system, feedback)


def _added_stiffness(gain, phase_deg, system, feedback: FeedbackStiffness) -> np.ndarray:
    return _added_stiffness_of_gain(complex_gain(gain, phase_deg), system, feedback)


def _added_stiffness_of_gain(G, system, feedback: FeedbackStiffness) -> np.ndarray:
    """:func:`_added_stiffness` for the complex gain ``G`` of :func:`complex_gain`."""
    if system == "baseline":
        return np.zeros_like(G)
    if system == "sensor":
        return np.full_like(G, feedback.Fs)
    return feedback.total(G)


def _as_complex(value, shape):
    """A complex array of ``shape`` (a read-only broadcast view only where shapes differ)."""
    value = np.asarray(value, dtype=complex)
    return value if value.shape == shape else np.broadcast_to(value, shape)


def _scalar_or_array(array: np.ndarray):
    """A 0-d array as a Python number, so that NumPy loops only over the arrays that vary."""
    return array.item() if array.ndim == 0 else array


def _frequency_ratio(r, helicopter=None, omega=None, frequency_hz=None, per_rev=None):
    """``r`` as a float array, from exactly one of ``r``, ``omega``, ``frequency_hz``, ``per_rev``."""
    if r is not None and omega is None and frequency_hz is None and per_rev is None:
        return _validate.nonempty("r", _validate.finite_array("r", r, positive_only=True))
    if helicopter is None:
        helicopter = Helicopter()
    return np.asarray(helicopter.ratio_of(r=r, omega=omega, frequency_hz=frequency_hz, per_rev=per_rev), dtype=float)


def _gain_array(gain):
    return _validate.nonempty("gain", _validate.finite_array("gain", gain, nonnegative=True, unit="V/V"))


def _phase_array(phase_deg, warn: bool = True):
    phase = _validate.nonempty("phase_deg", _validate.finite_array("phase_deg", phase_deg, unit="deg"))
    if warn:
        _validate.phase_in_degrees("phase_deg", phase, stacklevel=4)
    return phase


def _helicopter(helicopter) -> Helicopter:
    return _validate.instance("helicopter", helicopter, Helicopter)


class ActiveResponse(Response):
    """A :class:`Response` of the active model that also knows its loop's stability.

    It unpacks, indexes and compares like a :class:`Response` (four fields);
    :attr:`stability` is computed on first access; :meth:`to_si` gives the SI amplitudes.
    """

    @property
    def stability(self):
        """Stability of the closed loop that this response describes, at the helicopter's forcing.

        A :class:`piezoavc.control.Stability` (kind ``"stable"``, ``"marginally stable"``,
        ``"statically divergent"`` or ``"oscillatory unstable"``, spectral abscissa in
        1/s, static margin K + Re F-tilde in N/m, and the tuning frequency ``omega`` in
        rad/s it was judged at) with the same gain, phase, system, feedback stiffnesses
        and helicopter as the response, broadcast over ``gain`` and ``phase_deg``: that
        of :func:`piezoavc.control.active_stability` with the rate realisation
        (rolloff 10). The controller is tuned at ``helicopter.forcing`` when the
        helicopter has one, else at the sensor-only natural frequency (the paper's
        definition of its forcing; a :class:`~piezoavc._validate.ForcingWarning` says so
        for a helicopter that is not the paper's). ``.stability.tuning`` names the source.
        The frequency response is a steady state only where the kind is ``"stable"``.
        """
        cached = self.__dict__.get("_stability")
        if cached is None:
            from . import _loop

            gain, phase, system, feedback, helicopter = self.__dict__["_loop"]
            omega, source = tuning_frequency(helicopter, feedback, context="ActiveResponse.stability")
            cached = _loop.stability(
                gain, phase, helicopter, _loop.feedback_for_system(system, feedback), omega, tuning=source
            )
            self.__dict__["_stability"] = cached
        return cached

    def to_si(self, hub_load, stack: Stack | None = None, mechanism: Mechanism | None = None) -> SIResponse:
        """The response in SI units for a hub load amplitude ``hub_load`` (N).

        See :class:`SIResponse`. The sensor potential, actuator voltage and fields use
        ``stack`` and ``mechanism`` (default: those given to :func:`active_response`,
        else the paper's Table 2).

        Examples
        --------
        >>> import piezoavc
        >>> h = piezoavc.Helicopter(M_H=450.0, M_F=3800.0, K=9.0e6, C=3000.0, forcing=120.0)
        >>> si = piezoavc.active_response(omega=120.0, gain=10.0, phase_deg=180.0, helicopter=h).to_si(1000.0)
        >>> si.A2.unit, si.actuator_field.unit
        ('m/s^2', 'kV/mm')
        """
        return _to_si(self, hub_load, stack, mechanism)


class PassiveResponse(Response):
    """A :class:`Response` of the ARIS model; :meth:`to_si` gives the SI amplitudes."""

    def to_si(self, hub_load) -> SIResponse:
        """The response in SI units for a hub load amplitude ``hub_load`` (N); see :class:`SIResponse`."""
        return _to_si(self, hub_load, None, None)


class Quantity(NamedTuple):
    """A named array with its unit (``values`` complex phasors or real magnitudes)."""

    name: str
    unit: str
    values: np.ndarray


class SIResponse(NamedTuple):
    """A response in SI units for a stated hub load ``P_0`` (N), complex phasors of ``e^{i omega t}``.

    ``omega`` (rad/s) and ``frequency_hz`` (Hz) of each point; hub and fuselage
    displacements ``X1, X2`` (m) and accelerations ``A1, A2`` (m/s^2); the relative
    displacement across the support ``Z = X1 - X2`` (m); ``support_force`` (N), the force
    the support and devices pass into the fuselage, ``M_F A2`` (N); for the active model
    the sensor potential ``phi`` across one layer (V), the actuator voltage
    ``V_pa = G phi`` (V) and the field magnitudes ``sensor_field``, ``actuator_field``
    in kV/mm (``None`` for the passive model). Each field is a :class:`Quantity`.
    """

    hub_load: float
    omega: Quantity
    frequency_hz: Quantity
    X1: Quantity
    X2: Quantity
    A1: Quantity
    A2: Quantity
    Z: Quantity
    support_force: Quantity
    phi: Quantity | None
    V_pa: Quantity | None
    sensor_field: Quantity | None
    actuator_field: Quantity | None


def _to_si(response, hub_load, stack, mechanism) -> SIResponse:
    load = _validate.nonnegative("hub_load", hub_load, "N")
    _validate.plausible("hub_load", load, "N", key="load_amplitude")
    context = response.__dict__.get("_si")
    if context is None:
        raise ValueError("this response carries no frequencies; build it with active_response or passive_response")
    r, helicopter, loop, own_stack, own_mechanism = context
    complex_gain_ = None if loop is None else complex_gain(loop[0], loop[1]) * (loop[2] == "sensor+actuator")
    stack = own_stack if stack is None else stack
    mechanism = own_mechanism if mechanism is None else mechanism
    omega = np.broadcast_to(r * helicopter.omega_ref, np.shape(response.x1))
    displacement = load / helicopter.K
    acceleration = load / helicopter.M_F
    X1, X2 = response.x1 * displacement, response.x2 * displacement
    A1, A2 = response.a1 * acceleration, response.a2 * acceleration
    Z = X1 - X2
    phi = V = Es = Ea = None
    if complex_gain_ is not None:
        from .mechanism import induced_potential_per_displacement

        stack = Stack() if stack is None else _validate.instance("stack", stack, Stack)
        mechanism = Mechanism() if mechanism is None else _validate.instance("mechanism", mechanism, Mechanism)
        potential = induced_potential_per_displacement(stack_constants(stack), mechanism) * Z
        voltage = complex_gain_ * potential
        phi = Quantity("sensor potential phi", "V", potential)
        V = Quantity("actuator voltage V_pa", "V", voltage)
        Es = Quantity("sensor field |phi|/t_piezo", "kV/mm", np.abs(potential) / stack.t_piezo / 1.0e6)
        Ea = Quantity("actuator field |V_pa|/t_piezo", "kV/mm", np.abs(voltage) / stack.t_piezo / 1.0e6)
    return SIResponse(
        load,
        Quantity("angular frequency omega", "rad/s", omega),
        Quantity("frequency f", "Hz", omega / (2.0 * math.pi)),
        Quantity("hub displacement X1", "m", X1),
        Quantity("fuselage displacement X2", "m", X2),
        Quantity("hub acceleration X1''", "m/s^2", A1),
        Quantity("fuselage acceleration X2''", "m/s^2", A2),
        Quantity("relative displacement X1 - X2", "m", Z),
        Quantity("force into the fuselage M_F X2''", "N", helicopter.M_F * A2),
        phi,
        V,
        Es,
        Ea,
    )


def active_response(
    r=None,
    gain=0.0,
    phase_deg=0.0,
    system="sensor+actuator",
    constants=None,
    helicopter: Helicopter = Helicopter(),
    stack: Stack | None = None,
    mechanism: Mechanism | None = None,
    *,
    omega=None,
    frequency_hz=None,
    per_rev=None,
) -> ActiveResponse:
    """Non-dimensional steady-state response of the ACSR model (Fig. 2), eqs. (22)-(25).

    Parameters
    ----------
    r : array_like
        Frequency ratio ``omega / omega_ref`` (> 0), or give the frequency as one of
        ``omega`` (rad/s), ``frequency_hz`` (Hz) or ``per_rev`` (multiples of
        ``helicopter.rotor_speed``): exactly one of the four.
    gain : array_like, default 0
        ``|G|`` in V/V (>= 0), eq. (21).
    phase_deg : array_like, default 0
        ``eta`` in degrees. ``r``, ``gain`` and ``phase_deg`` broadcast together.
    system : {"baseline", "sensor", "sensor+actuator"}
        Which devices are fitted.
    constants : None, {"paper", "fe"} or FeedbackStiffness
        The feedback stiffnesses; with ``stack`` and ``mechanism``, see the rule below.
    helicopter : Helicopter
        Masses, support stiffness and damping (Table 3 by default).
    stack : Stack, optional
        A piezo stack; given, the stiffnesses are derived from it.
    mechanism : Mechanism, optional
        A rhombus; given, the stiffnesses are derived from it.

    Returns
    -------
    ActiveResponse
        Complex ``x1, x2`` (``X / (P_0/K)``) and ``a1, a2`` (``-omega^2 X M_F / P_0``),
        index 1 the hub, 2 the fuselage, of the broadcast shape; and
        ``.stability``, the stability of the closed loop (see Notes).

    Raises
    ------
    ValueError
        For ``r <= 0``, a negative gain, non-finite numbers, an unknown ``system`` or
        ``constants``, or a ``stack``/``mechanism`` passed with ``constants="paper"``.
    TypeError
        If ``helicopter``, ``stack`` or ``mechanism`` is not of its class (the error is
        a ``ParameterTypeError``, also a ``ValueError``).

    Warns
    -----
    piezoavc._validate.RadiansWarning
        If a phase looks like radians (``1e-3 <= |eta| <= 2 pi`` and not a whole number
        of degrees): ``phase_deg=math.pi`` is almost certainly meant as 180 deg.
    piezoavc._validate.PhysicalRangeWarning
        For stack dimensions far outside their physical range (layers over 10 mm,
        diameters over 0.5 m: a unit slip), naming the range.
    piezoavc._validate.ForcingWarning
        From ``.stability``, for a helicopter that is not the paper's and has no forcing.

    Notes
    -----
    The response is the steady state of eqs. (22)-(25), which exists only if the
    closed loop is stable. The frequency-independent complex gain is not causal, so
    stability is judged on the causal realisation of :mod:`piezoavc.control`
    (``"rate"``, equal to ``|G| e^{i eta}`` at the paper's forcing frequency; at
    eta = 0 and 180 deg every realisation is the pure gain and the loop diverges
    statically once K + Re F-tilde < 0). The realisation is tuned at
    ``helicopter.forcing`` (or, for a helicopter without one, at the paper's
    definition of the forcing, the sensor-only natural frequency, with a warning
    unless it is the paper's helicopter); ``response.stability.omega`` is the
    frequency used. ``response.to_si(hub_load)`` gives metres, m/s^2, N, V and
    kV/mm. ``response.stability.kind`` says
    ``"stable"``, ``"marginally stable"``, ``"statically divergent"`` or
    ``"oscillatory unstable"``, with the spectral abscissa in 1/s; a gain search
    should stop where it is not ``"stable"``
    (:func:`piezoavc.control.active_stability` gives the same without a response).

    {rule}
    See Also
    --------
    passive_response : the passive ARIS model's response.
    optimum_gain : the gain at which the fuselage response vanishes.
    piezoavc.control.active_stability : whether the loop at that gain is stable.

    Examples
    --------
    >>> import numpy as np, piezoavc
    >>> r = np.linspace(0.05, 6, 600)
    >>> response = piezoavc.active_response(r, 24.8, 180, constants="fe")
    >>> response.stability.kind
    'statically divergent'
    >>> piezoavc.active_response(r, 20.0, 180).stability.kind
    'stable'
    """
    helicopter = _helicopter(helicopter)
    r = _frequency_ratio(r, helicopter, omega, frequency_hz, per_rev)
    feedback = feedback_constants(constants, stack, mechanism)
    gain = _gain_array(gain)
    phase = _phase_array(phase_deg)
    _validate.choice("system", system, ACTIVE_SYSTEMS)
    beta = _added_stiffness(gain, phase, system, feedback) / helicopter.K
    shape = np.broadcast_shapes(r.shape, beta.shape)
    r = _scalar_or_array(r)
    values = _active_numeric()(r, r * r, helicopter.mu, helicopter.zeta, _scalar_or_array(beta))
    response = ActiveResponse(*(_as_complex(v, shape) for v in values))
    response.__dict__["_loop"] = (_scalar_or_array(gain), _scalar_or_array(phase), system, feedback, helicopter)
    response.__dict__["_si"] = (
        r,
        helicopter,
        None if system == "baseline" else (gain, phase, system),
        stack,
        mechanism,
    )
    return response


active_response.__doc__ = active_response.__doc__.replace(
    "    {rule}\n", textwrap.indent(CONSTANTS_RULE, "    ") + "\n"
)


def passive_response(
    r=None,
    absorber_mass=None,
    lever_ratio=12.5,
    helicopter: Helicopter = Helicopter(),
    *,
    omega=None,
    frequency_hz=None,
    per_rev=None,
) -> PassiveResponse:
    """Non-dimensional steady-state response of the ARIS model (Fig. 1, after eq. 27).

    Parameters
    ----------
    r : array_like
        Frequency ratio ``omega / omega_ref`` (> 0), or one of ``omega`` (rad/s),
        ``frequency_hz`` (Hz), ``per_rev`` (x ``helicopter.rotor_speed``): exactly one.
    absorber_mass : array_like
        ``M_A`` in kg (>= 0; 0 is the baseline); required.
    lever_ratio : array_like, default 12.5
        ``Lbar = L2 / L1`` (> 0). ``r``, ``absorber_mass`` and ``lever_ratio``
        broadcast together.
    helicopter : Helicopter
        Masses, support stiffness and damping (Table 3 by default).

    Returns
    -------
    Response
        Complex ``x1, x2, a1, a2`` as for :func:`active_response` (a passive system
        with C > 0 is always stable).

    Raises
    ------
    ValueError
        For ``r <= 0``, a negative mass, ``lever_ratio <= 0`` or non-finite numbers.
    TypeError
        If ``helicopter`` is not a :class:`Helicopter`.

    See Also
    --------
    active_response : the response with the piezo stack.
    passive_natural_frequency : the natural frequency of the elastic mode.

    Examples
    --------
    >>> import piezoavc
    >>> with_aris = piezoavc.passive_response(3.0, 1.3).a2
    >>> baseline = piezoavc.passive_response(3.0, 0.0).a2
    >>> bool(abs(with_aris) < abs(baseline))
    True
    """
    helicopter = _helicopter(helicopter)
    r = _frequency_ratio(r, helicopter, omega, frequency_hz, per_rev)
    if absorber_mass is None:
        raise _validate.ParameterTypeError(
            "absorber_mass must be finite real numbers >= 0, in kg (0 is the baseline); got None"
        )
    mass = _validate.nonempty(
        "absorber_mass", _validate.finite_array("absorber_mass", absorber_mass, nonnegative=True, unit="kg")
    )
    lever = _validate.nonempty("lever_ratio", _validate.finite_array("lever_ratio", lever_ratio, positive_only=True))
    shape = np.broadcast_shapes(r.shape, mass.shape, lever.shape)
    mu2 = mass / helicopter.M_F
    r = _scalar_or_array(r)
    values = _passive_numeric()(
        r, r * r, helicopter.mu, _scalar_or_array(mu2), helicopter.zeta, _scalar_or_array(lever)
    )
    response = PassiveResponse(*(_as_complex(v, shape) for v in values))
    response.__dict__["_si"] = (r, helicopter, None, None, None)
    return response


def _root_or_nan(r2):
    r2 = np.asarray(np.real(r2), dtype=float)
    return np.where(r2 > 0.0, np.sqrt(np.abs(r2)), np.nan)


def active_natural_frequency(
    gain=0.0,
    phase_deg=0.0,
    system="sensor+actuator",
    constants=None,
    helicopter: Helicopter = Helicopter(),
    stack: Stack | None = None,
    mechanism: Mechanism | None = None,
) -> np.ndarray:
    """Undamped natural frequency ratio ``r_n`` of the active model's elastic mode.

    Parameters
    ----------
    gain, phase_deg : array_like
        ``|G|`` (V/V) and ``eta`` (degrees), broadcast together.
    system : {"baseline", "sensor", "sensor+actuator"}
    constants, stack, mechanism
        Source of the stiffnesses, as for :func:`active_response`.
    helicopter : Helicopter

    Returns
    -------
    numpy.ndarray
        ``r_n = sqrt((1 + Re beta)(1 + mu)/mu)`` with ``beta = F-tilde / K``; ``nan``
        where the net stiffness K + Re F-tilde is <= 0 (no oscillatory mode: the loop
        diverges statically).

    Raises
    ------
    ValueError, TypeError
        As :func:`active_response`.

    See Also
    --------
    active_response : the forced response whose peak sits near this frequency.
    passive_natural_frequency : the same for the passive ARIS model.
    excitation_ratio : this frequency of the sensor-only system.

    Examples
    --------
    >>> import piezoavc
    >>> rn = piezoavc.active_natural_frequency(0.0, 180.0)  # G = 0
    >>> round(float(rn), 3)
    3.376
    """
    helicopter = _helicopter(helicopter)
    beta = added_stiffness(gain, phase_deg, system, constants, stack, mechanism) / helicopter.K
    return _root_or_nan(_active_rn2_numeric()(helicopter.mu, np.real(beta)))


def passive_natural_frequency(absorber_mass, lever_ratio=12.5, helicopter: Helicopter = Helicopter()) -> np.ndarray:
    """Undamped natural frequency ratio ``r_n`` of the ARIS model's elastic mode.

    Parameters
    ----------
    absorber_mass : array_like
        ``M_A`` in kg (>= 0).
    lever_ratio : array_like, default 12.5
        ``L2 / L1`` (> 0).
    helicopter : Helicopter

    Returns
    -------
    numpy.ndarray
        ``r_n`` (dimensionless), broadcast over the arguments.

    Raises
    ------
    ValueError, TypeError
        For bad masses or lever ratios, or a ``helicopter`` of the wrong type.

    See Also
    --------
    passive_response : the forced response of the passive model.
    active_natural_frequency : the same for the active system.

    Examples
    --------
    >>> import piezoavc
    >>> round(float(piezoavc.passive_natural_frequency(1.3)), 3)
    2.161
    """
    helicopter = _helicopter(helicopter)
    mass = _validate.finite_array("absorber_mass", absorber_mass, nonnegative=True, unit="kg")
    lever = _validate.finite_array("lever_ratio", lever_ratio, positive_only=True)
    return _root_or_nan(_passive_rn2_numeric()(helicopter.mu, mass / helicopter.M_F, lever))


def excitation_ratio(
    constants=None,
    helicopter: Helicopter = Helicopter(),
    stack: Stack | None = None,
    mechanism: Mechanism | None = None,
) -> float:
    """The forcing frequency ratio of Figs. 9 and 12: the sensor-only natural frequency.

    Parameters
    ----------
    constants, stack, mechanism
        Source of the sensor stiffness F^s, as for :func:`active_response`.
    helicopter : Helicopter

    Returns
    -------
    float
        ``r = sqrt((1 + F^s/K)(1 + mu)/mu)`` (the paper's 3.17 with its constants).

    Raises
    ------
    ValueError, TypeError
        As :func:`feedback_constants`.

    See Also
    --------
    active_natural_frequency : the natural frequency for any gain and system.
    tuning_frequency : the frequency a verdict is computed at.

    Examples
    --------
    >>> import piezoavc
    >>> round(piezoavc.excitation_ratio(), 3)
    3.177
    """
    return float(
        active_natural_frequency(
            system="sensor", constants=constants, helicopter=helicopter, stack=stack, mechanism=mechanism
        )
    )


def optimum_gain(
    constants=None,
    helicopter: Helicopter = Helicopter(),
    stack: Stack | None = None,
    mechanism: Mechanism | None = None,
) -> float:
    """``|G|`` at eta = 180 deg where the net stiffness K + F-tilde vanishes (the fuselage minimum).

    Parameters
    ----------
    constants, stack, mechanism
        Source of the stiffnesses, as for :func:`active_response`.
    helicopter : Helicopter

    Returns
    -------
    float
        ``|G*| = (K + F^s + F_0) / F_1`` (V/V). It is also the static-divergence
        boundary: at it the loop is marginally stable (a pole at s = 0), above it
        statically divergent (:func:`piezoavc.control.active_stability`).

    Raises
    ------
    ValueError, TypeError
        As :func:`feedback_constants`; ValueError if ``F_1 <= 0`` (a stack without a
        piezo layer: no gain moves the stiffness).

    Notes
    -----
    At eta = 180 deg every causal realisation is the pure gain ``-|G|``, so the
    optimum does not depend on the forcing frequency; its stability
    (:func:`piezoavc.control.active_stability`) is judged at ``helicopter.forcing``.

    See Also
    --------
    optimum_gain_symbolic : its symbolic form.
    active_response : the response at this gain.
    piezoavc.control.active_stability : the stability at this gain.

    Examples
    --------
    >>> import piezoavc
    >>> round(piezoavc.optimum_gain(), 2)
    24.83
    """
    helicopter = _helicopter(helicopter)
    feedback = feedback_constants(constants, stack, mechanism)
    if not feedback.F1 > 0.0:
        raise ValueError(
            f"optimum_gain needs an actuator whose stiffness grows with the gain, F_1 > 0 N/m; got "
            f"F_1 = {_validate.show(feedback.F1)} N/m"
            + (f" (the stack has {stack.n_piezo} piezo layers)" if stack is not None else "")
        )
    return float(_optimum_gain_numeric()(helicopter.K, feedback.Fs, feedback.F0, feedback.F1))


__all__ = [
    "ACTIVE_SYSTEMS",
    "CONSTANTS_RULE",
    "CONSTANT_SOURCES",
    "ActiveResponse",
    "Helicopter",
    "PassiveResponse",
    "Quantity",
    "Response",
    "SIResponse",
    "tuning_frequency",
    "active_equations",
    "active_natural_frequency",
    "active_natural_frequency_squared",
    "active_response",
    "active_transfer_functions",
    "added_stiffness",
    "added_stiffness_symbolic",
    "complex_gain",
    "dimensional_symbols",
    "feedback_symbols",
    "dimensionless_symbols",
    "excitation_ratio",
    "feedback_constants",
    "harmonic_system",
    "optimum_gain",
    "optimum_gain_symbolic",
    "paper_active_closed_forms",
    "paper_passive_closed_forms",
    "passive_equations",
    "passive_natural_frequency",
    "passive_natural_frequency_squared",
    "passive_response",
    "passive_transfer_functions",
    "second_order_form",
    "lagrangian_parts",
    "matrix_form",
    "transfer_function_coefficients",
]
