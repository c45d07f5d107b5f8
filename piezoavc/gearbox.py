"""A main gearbox on four struts over an elastic fuselage: the plant of multi-actuator control.

The paper's model (Fig. 2) is one spring between a hub mass and a fuselage mass. The
systems that flew (ACSR) put an actuator in parallel with each of the main-gearbox
support struts and measured the vibration at several fuselage stations. This module is
that plant, kept as small as the question allows:

Coordinates (SI: m and rad), ``q`` = :data:`COORDINATES`
    the rigid gearbox (with the rotor hub): heave ``z_g``, roll ``phi_g``, pitch
    ``theta_g``; the rigid fuselage: ``z_f``, ``phi_f``, ``theta_f``; three elastic
    fuselage modes ``eta_1..eta_3`` (modal coordinates, m). Axes: x forward, y to port,
    z up, right-handed rotations; a point (x, y) of a body moves vertically by
    ``w = z + y phi - x theta`` (:func:`vertical_displacement_symbolic`), a fuselage point
    also by ``sum_m psi_m(x, y) eta_m``.
Struts
    four struts, strut i attached at (x_i, y_i) to both bodies and inclined by beta_i
    from the vertical; its elongation is ``delta_i = cos(beta_i) (w_g - w_f)`` at its
    attachment. The in-plane (surge, sway, yaw) motions are not in the model: an inclined
    strut acts here only through its vertical component (its stiffness counts with
    ``cos^2 beta``).
Devices, one per strut, in parallel with it (the paper's rhombus units)
    ``"loop"``: the paper's position feedback, the complex stiffness
    ``F-tilde = F^s + F_0 + F_1 |G| e^{i eta}`` (eqs. 20-21) added to the strut;
    ``"hhc"``: the actuator stack driven by a commanded voltage, the passive stiffness
    ``F^s + F_0`` and the force ``f_V V`` extending the strut
    (:func:`piezoavc.mechanism.actuator_force_per_volt`); ``"aris"``: an ARIS/DAVI
    absorber on each strut (mass ``M_A`` on a lever of ratio ``Lbar``, moving along the
    strut as ``cos(beta) ((1 + Lbar) w_f - Lbar w_g)``, eqs. 26-27); ``"none"``.
Loads
    the hub forces and moments ``(F_x, F_y, F_z, M_x, M_y)`` at the hub, a height ``h``
    above the gearbox reference point, act on the gearbox as ``F_z``,
    ``M_x - h F_y`` and ``M_y + h F_x`` (the yaw moment has no coordinate here).

Lagrange's equations (:func:`lagrangian_parts`, :func:`equations_of_motion`) give
``M q'' + C q' + K q = B_load p + B_act f`` with ``f`` the actuator forces (N);
:func:`matrices` evaluates the lambdified matrices. With one vertical strut at the
origin, a rigid fuselage and the paper's masses this is the paper's 2-DOF model exactly
(``tests/test_gearbox.py``).

The parameters (:func:`medium_helicopter`) are a stated estimate for a helicopter of
the paper's size, not the data of a flown aircraft: the masses of Table 3, four struts
sharing the paper's support stiffness, and elastic modes placed near the blade-passage
frequency (see the chapter "A gearbox on four struts" for the reasons).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cache
from typing import NamedTuple

import numpy as np

from . import _validate
from ._lambdify import derived_function

#: Generalised coordinates, in order.
COORDINATES = ("z_g", "phi_g", "theta_g", "z_f", "phi_f", "theta_f", "eta_1", "eta_2", "eta_3")
#: Struts and elastic-mode slots of the derived model.
N_STRUTS = 4
N_MODES = 3
#: Hub load components, in the order of ``HubLoad.vector``.
LOAD_COMPONENTS = ("F_x", "F_y", "F_z", "M_x", "M_y")
#: What a strut carries beside its own spring and damper.
DEVICES = ("none", "loop", "hhc", "aris")
#: The state of a failed actuator's stack: short-circuited, or open-circuited.
FAILURES = ("shorted", "open")
#: Standard gravity, m/s^2.
GRAVITY = 9.80665

__all__ = [
    "COORDINATES",
    "DEVICES",
    "FAILURES",
    "GRAVITY",
    "LOAD_COMPONENTS",
    "N_MODES",
    "N_STRUTS",
    "Airframe",
    "Devices",
    "FlightCondition",
    "FuselageMode",
    "HubLoad",
    "PlantMatrices",
    "Station",
    "Strut",
    "Compared",
    "Flight",
    "HHCSettings",
    "HarmonicProblem",
    "Schedule",
    "actuator_demand",
    "beam_mode_shape",
    "compare",
    "divergence_gain",
    "equations_of_motion",
    "forcing",
    "gearbox_symbols",
    "harmonic_problem",
    "limited_command",
    "matrices_symbolic",
    "perturbed",
    "simulate",
    "tuned_absorber_mass",
    "voltage_limit",
    "worst",
    "flight_conditions",
    "frequency_response",
    "lagrangian_parts",
    "matrices",
    "medium_helicopter",
    "paper_two_dof",
    "sensor_response",
    "transfer_matrix",
    "uncontrolled_response",
    "vertical_displacement_symbolic",
]


# ---------------------------------------------------------------------------- symbolic


def gearbox_symbols() -> dict:
    """The symbols of the derived model (all real; ``Ftilde_i`` complex), by name.

    Masses ``m_g, m_f`` (kg), inertias ``I_gx, I_gy, I_fx, I_fy`` (kg m^2, roll and
    pitch), modal masses ``mu_m`` (kg), circular frequencies ``omega_m`` (rad/s) and damping
    ratios ``zeta_m``; per strut ``x_i, y_i`` (m), ``cos_i = cos(beta_i)``, axial stiffness
    ``k_i`` (N/m) and damping ``d_i`` (N s/m), the device's complex stiffness ``Ftilde_i``
    (N/m), absorber mass ``MA_i`` (kg) and lever ratio ``L_i``; mode shapes at the struts
    ``psi_m_i`` (m/m); hub height ``h`` (m); loads and actuator forces ``F_x ... M_y``,
    ``f_i`` (N, N m).

    See Also
    --------
    matrices_symbolic : the expressions in these symbols.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> gearbox.gearbox_symbols()["k_1"]
    k_1
    """
    import sympy as sp

    names = {}
    for name in ("m_g", "m_f", "I_gx", "I_gy", "I_fx", "I_fy", "h"):
        names[name] = sp.Symbol(name, positive=True)
    for m in range(1, N_MODES + 1):
        names[f"mu_{m}"] = sp.Symbol(f"mu_{m}", positive=True)
        names[f"omega_{m}"] = sp.Symbol(f"omega_{m}", positive=True)
        names[f"zeta_{m}"] = sp.Symbol(f"zeta_{m}", nonnegative=True)
    for i in range(1, N_STRUTS + 1):
        for name in ("x", "y", "cos"):
            names[f"{name}_{i}"] = sp.Symbol(f"{name}_{i}", real=True)
        for name in ("k", "d", "MA", "L"):
            names[f"{name}_{i}"] = sp.Symbol(f"{name}_{i}", nonnegative=True)
        names[f"Ftilde_{i}"] = sp.Symbol(f"Ftilde_{i}")
        names[f"f_{i}"] = sp.Symbol(f"f_{i}", real=True)
        for m in range(1, N_MODES + 1):
            names[f"psi_{m}_{i}"] = sp.Symbol(f"psi_{m}_{i}", real=True)
    for name in LOAD_COMPONENTS:
        names[name] = sp.Symbol(name, real=True)
    return names


def _coordinates():
    import sympy as sp

    t = sp.Symbol("t", real=True)
    return t, [sp.Function(name)(t) for name in COORDINATES]


def vertical_displacement_symbolic(body: str, x, y, shapes=()):
    """Vertical displacement (m) of the point (x, y) of ``body`` (``"gearbox"`` or ``"fuselage"``).

    ``w = z + y phi - x theta`` (small rotations, x forward, y to port), plus
    ``sum_m shapes[m] eta_m`` for the fuselage. A SymPy expression in the coordinates.

    See Also
    --------
    lagrangian_parts : uses it for every strut.
    matrices_symbolic : the matrices it leads to.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> gearbox.vertical_displacement_symbolic("gearbox", 2, 1)  # x = 2 m forward, y = 1 m to port
    phi_g(t) - 2*theta_g(t) + z_g(t)
    """
    _validate.choice("body", body, ("gearbox", "fuselage"))
    _, q = _coordinates()
    z, phi, theta = q[0:3] if body == "gearbox" else q[3:6]
    w = z + y * phi - x * theta
    if body == "fuselage":
        w = w + sum(psi * eta for psi, eta in zip(shapes, q[6:]))
    return w


@cache
def _quadratic_terms():
    """The energies as sums of squares of linear forms in plain symbols ``q_j`` (coordinates).

    Returns ``(kinetic, potential, dissipation, work)``: the first three lists of
    ``(coefficient, linear form)`` with energy ``sum coefficient form^2 / 2`` (the form
    read in velocities for ``T`` and ``R``), ``work`` the virtual work ``sum Q_j q_j``.
    """
    import sympy as sp

    s = gearbox_symbols()
    q = sp.symbols(" ".join(f"q_{j}" for j in range(len(COORDINATES))), real=True)
    kinetic = [
        (s["m_g"], q[0]),
        (s["I_gx"], q[1]),
        (s["I_gy"], q[2]),
        (s["m_f"], q[3]),
        (s["I_fx"], q[4]),
        (s["I_fy"], q[5]),
    ]
    potential, dissipation = [], []
    for m in range(1, N_MODES + 1):
        mu, om, ze = s[f"mu_{m}"], s[f"omega_{m}"], s[f"zeta_{m}"]
        kinetic.append((mu, q[5 + m]))
        potential.append((mu * om**2, q[5 + m]))
        dissipation.append((2 * ze * om * mu, q[5 + m]))
    work = sp.Integer(0)
    for i in range(1, N_STRUTS + 1):
        x, y, c = s[f"x_{i}"], s[f"y_{i}"], s[f"cos_{i}"]
        shapes = [s[f"psi_{m}_{i}"] for m in range(1, N_MODES + 1)]
        w_g = q[0] + y * q[1] - x * q[2]
        w_f = q[3] + y * q[4] - x * q[5] + sum(psi * eta for psi, eta in zip(shapes, q[6:]))
        delta = c * (w_g - w_f)
        potential.append((s[f"k_{i}"] + s[f"Ftilde_{i}"], delta))
        dissipation.append((s[f"d_{i}"], delta))
        kinetic.append((s[f"MA_{i}"], c * ((1 + s[f"L_{i}"]) * w_f - s[f"L_{i}"] * w_g)))
        work += s[f"f_{i}"] * delta
    h = s["h"]
    work += s["F_z"] * q[0] + (s["M_x"] - h * s["F_y"]) * q[1] + (s["M_y"] + h * s["F_x"]) * q[2]
    return q, kinetic, potential, dissipation, work


@cache
def lagrangian_parts():
    """``(T, V, R, Q)``: kinetic and potential energy (J), Rayleigh dissipation (W) and the
    generalised forces (N, N m) of the plant, SymPy expressions in :data:`COORDINATES` (of t).

    The devices enter as the complex stiffness ``Ftilde_i`` in parallel with strut i
    (``V`` then holds ``(k_i + Ftilde_i) delta_i^2 / 2``: a harmonic, frequency-domain
    stiffness, as in eqs. (22)-(23)), the actuator force ``f_i`` doing work on
    ``delta_i``, and the absorber's kinetic energy.

    See Also
    --------
    equations_of_motion : Lagrange's equations from these parts.
    matrices_symbolic : the assembled matrices.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> T, V, R, Q = gearbox.lagrangian_parts()
    >>> len(Q)
    9
    """
    import sympy as sp

    t, coordinates = _coordinates()
    plain, kinetic, potential, dissipation, work = _quadratic_terms()
    position = dict(zip(plain, coordinates))
    velocity = dict(zip(plain, [sp.diff(c, t) for c in coordinates]))

    def energy(terms, values):
        return sum(coefficient * form.subs(values) ** 2 for coefficient, form in terms) / 2

    forces = [sp.diff(work, q).subs(position) for q in plain]
    return energy(kinetic, velocity), energy(potential, position), energy(dissipation, velocity), forces


@cache
def equations_of_motion():
    """Lagrange's equations (= 0) of the plant, one per coordinate (SymPy; slow to expand,
    for display: the numbers come from ``_matrix_expressions``).

    See Also
    --------
    lagrangian_parts : the energies.
    matrices : the numeric matrices.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> len(gearbox.equations_of_motion())
    9
    """
    from .dynamics import _lagrange

    _, q = _coordinates()
    kinetic, potential, dissipation, forces = lagrangian_parts()
    return _lagrange(kinetic, potential, dissipation, q, forces)


@cache
def matrices_symbolic():
    """``(M, C, K, B_load, B_act)``: the matrices of Lagrange's equations, SymPy, in
    :func:`gearbox_symbols` (see ``_matrix_expressions``).

    See Also
    --------
    matrices : the same, evaluated.
    lagrangian_parts : where they come from.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> M, C, K, B_load, B_act = gearbox.matrices_symbolic()
    >>> M.shape, B_act.shape
    ((9, 9), (9, 4))
    """
    return _matrix_expressions()


def _matrix_expressions():
    """``M, C, K, B_load, B_act`` of Lagrange's equations ``M q'' + C q' + K q = Q``.

    For ``T = sum m_k (b_k . q')^2 / 2`` (and ``V``, ``R`` alike in ``q``, ``q'``) the
    Lagrange terms ``d/dt dT/dq'``, ``dV/dq``, ``dR/dq'`` are ``M q''``, ``K q``, ``C q'``
    with ``M = sum m_k b_k b_k^T``: each matrix is assembled from the gradients ``b_k`` of
    the linear forms (the Hessian of the energy, without expanding the squares);
    ``B`` are the Jacobians of the generalised forces in the loads and actuator forces.
    """
    import sympy as sp

    s = gearbox_symbols()
    plain, kinetic, potential, dissipation, work = _quadratic_terms()

    def assemble(terms):
        total = sp.zeros(len(plain), len(plain))
        for coefficient, form in terms:
            b = sp.Matrix([sp.diff(form, q) for q in plain])
            total += coefficient * (b * b.T)
        return total

    Q = sp.Matrix([sp.diff(work, q) for q in plain])
    B_load = Q.jacobian([s[name] for name in LOAD_COMPONENTS])
    B_act = Q.jacobian([s[f"f_{i}"] for i in range(1, N_STRUTS + 1)])
    return assemble(kinetic), assemble(dissipation), assemble(potential), B_load, B_act


def _argument_names():
    names = ["m_g", "m_f", "I_gx", "I_gy", "I_fx", "I_fy", "h"]
    for m in range(1, N_MODES + 1):
        names += [f"mu_{m}", f"omega_{m}", f"zeta_{m}"]
    for i in range(1, N_STRUTS + 1):
        names += [f"x_{i}", f"y_{i}", f"cos_{i}", f"k_{i}", f"d_{i}", f"Ftilde_{i}", f"MA_{i}", f"L_{i}"]
        names += [f"psi_{m}_{i}" for m in range(1, N_MODES + 1)]
    return names


@derived_function(modules="numpy", cse=True)
def _matrices_numeric():
    s = gearbox_symbols()
    M, C, K, B_load, B_act = matrices_symbolic()
    return [s[name] for name in _argument_names()], [M, C, K, B_load, B_act]


# ---------------------------------------------------------------------------- the airframe


@dataclass(frozen=True)
class Strut:
    """One gearbox support strut (SI): attachment ``(x, y)`` (m; x forward, y to port),
    inclination from the vertical ``inclination_deg`` (deg, in [0, 80]), axial
    ``stiffness`` (N/m, >= 0) and ``damping`` (N s/m, >= 0)."""

    x: float
    y: float
    inclination_deg: float
    stiffness: float
    damping: float

    def __post_init__(self):
        _validate.finite("x", self.x, "m")
        _validate.finite("y", self.y, "m")
        _validate.in_range("inclination_deg", self.inclination_deg, 0.0, 80.0)
        for name, unit in (("stiffness", "N/m"), ("damping", "N s/m")):
            if _validate.finite(name, getattr(self, name), unit) < 0.0:
                raise ValueError(f"{name} must be a finite real number >= 0 {unit}; got {getattr(self, name)!r}")

    @property
    def cos(self) -> float:
        return math.cos(math.radians(self.inclination_deg))


@dataclass(frozen=True)
class Station:
    """A fuselage point (m) where the vertical acceleration is measured (``sensed``) or only looked at."""

    name: str
    x: float
    y: float
    sensed: bool = True


@dataclass(frozen=True)
class FuselageMode:
    """An elastic fuselage mode: ``kind`` ``"bending"`` (vertical bending of a free-free
    uniform beam, ``order`` 1 or 2) or ``"torsion"`` (free-free uniform shaft, order 1),
    circular ``frequency`` (rad/s) and ``damping_ratio``."""

    name: str
    kind: str
    order: int
    frequency: float
    damping_ratio: float

    def __post_init__(self):
        _validate.choice("kind", self.kind, ("bending", "torsion"))
        _validate.integer_at_least("order", self.order, 1)
        _validate.positive("frequency", self.frequency, "rad/s")
        _validate.in_range("damping_ratio", self.damping_ratio, 0.0, 1.0)


def _free_free_eigenvalue(order: int) -> float:
    """``lambda_n`` of ``cos(lambda) cosh(lambda) = 1`` (free-free beam), n = 1, 2, ..."""
    from scipy.optimize import brentq

    # The n-th root lies within pi/2 of (n + 1/2) pi.
    centre = (order + 0.5) * math.pi
    return brentq(
        lambda lam: math.cos(lam) * math.cosh(lam) - 1.0,
        centre - 0.5 * math.pi + 1e-9,
        centre + 0.5 * math.pi - 1e-9,
        xtol=1e-14,
    )


def beam_mode_shape(kind: str, order: int, xi, eta=None):
    """Vertical displacement shape of a free-free mode of a uniform fuselage, at ``xi`` in [0, 1].

    ``"bending"``: ``phi(xi) = cosh + cos - sigma (sinh + sin)`` of ``lambda_n xi``
    (``lambda_n`` root of ``cos cosh = 1``), scaled to 1 at the ends; ``"torsion"``: the
    twist ``cos(n pi xi)`` (rad per unit modal coordinate and metre), times the lateral
    offset ``eta`` (m) of the point to give a displacement. Dimensionless shapes.

    See Also
    --------
    Airframe.shapes : the shapes at the struts and stations.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> round(float(gearbox.beam_mode_shape("bending", 1, 0.0)), 6)  # scaled to 1 at the ends
    1.0
    >>> round(float(gearbox.beam_mode_shape("torsion", 1, 0.5, 0.7)), 6)  # the twist's node at mid-length
    0.0
    """
    _validate.choice("kind", kind, ("bending", "torsion"))
    order = _validate.integer_at_least("order", order, 1)
    xi = np.asarray(xi, dtype=float)
    if kind == "torsion":
        if eta is None:
            raise ValueError("eta (the lateral offset, m) is required for a torsion mode")
        return np.asarray(eta, dtype=float) * np.cos(order * math.pi * xi)
    lam = _free_free_eigenvalue(order)
    sigma = (math.cosh(lam) - math.cos(lam)) / (math.sinh(lam) - math.sin(lam))
    arg = lam * xi
    shape = np.cosh(arg) + np.cos(arg) - sigma * (np.sinh(arg) + np.sin(arg))
    return shape / 2.0  # |phi| = 2 at the free ends of the standard form


@dataclass(frozen=True)
class Airframe:
    """Gearbox, struts and fuselage (SI units).

    ``gearbox_mass`` (kg, the rotor and gearbox on the struts: the paper's M_H),
    ``gearbox_inertia`` (roll, pitch; kg m^2), ``fuselage_mass`` (kg, M_F),
    ``fuselage_inertia`` (roll, pitch; kg m^2) of the rigid fuselage about the gearbox
    reference point, ``fuselage_length`` (m) and ``fuselage_tail`` (x of its aft end, m)
    for the mode shapes, ``modes`` (at most :data:`N_MODES`, their modal masses derived from
    the uniform fuselage: ``M_F`` times the mean square of the bending shape, the roll
    inertia times that of the twist), ``struts`` (exactly :data:`N_STRUTS`), ``stations``,
    ``hub_height`` (m above the gearbox reference point).
    """

    gearbox_mass: float
    gearbox_inertia: tuple
    fuselage_mass: float
    fuselage_inertia: tuple
    fuselage_length: float
    fuselage_tail: float
    struts: tuple
    stations: tuple
    modes: tuple = ()
    hub_height: float = 1.0

    def __post_init__(self):
        _validate.positive("gearbox_mass", self.gearbox_mass, "kg")
        _validate.positive("fuselage_mass", self.fuselage_mass, "kg")
        for name in ("gearbox_inertia", "fuselage_inertia"):
            value = tuple(getattr(self, name))
            if len(value) != 2:
                raise ValueError(f"{name} must be (roll, pitch) in kg m^2; got {value!r}")
            object.__setattr__(self, name, tuple(_validate.positive(name, v, "kg m^2") for v in value))
        _validate.positive("fuselage_length", self.fuselage_length, "m")
        _validate.finite("fuselage_tail", self.fuselage_tail, "m")
        _validate.positive("hub_height", self.hub_height, "m")
        struts, stations, modes = tuple(self.struts), tuple(self.stations), tuple(self.modes)
        if len(struts) != N_STRUTS or not all(isinstance(s, Strut) for s in struts):
            raise ValueError(f"struts must be {N_STRUTS} piezoavc.gearbox.Strut; got {len(struts)}")
        if not stations or not all(isinstance(s, Station) for s in stations):
            raise ValueError("stations must be one or more piezoavc.gearbox.Station")
        if len(modes) > N_MODES or not all(isinstance(m, FuselageMode) for m in modes):
            raise ValueError(f"modes must be at most {N_MODES} piezoavc.gearbox.FuselageMode; got {len(modes)}")
        object.__setattr__(self, "struts", struts)
        object.__setattr__(self, "stations", stations)
        object.__setattr__(self, "modes", modes)

    def xi(self, x):
        """Position along the fuselage, 0 at the tail and 1 at the nose."""
        return (np.asarray(x, dtype=float) - self.fuselage_tail) / self.fuselage_length

    def shapes(self, x, y) -> np.ndarray:
        """Mode shapes (m/m) at the points (x, y): shape (N_MODES, n); unused slots are 0."""
        x, y = np.atleast_1d(np.asarray(x, dtype=float)), np.atleast_1d(np.asarray(y, dtype=float))
        out = np.zeros((N_MODES, x.size))
        for m, mode in enumerate(self.modes):
            out[m] = beam_mode_shape(mode.kind, mode.order, self.xi(x), y)
        return out

    def modal_masses(self) -> np.ndarray:
        """Modal masses (kg) of the modes: the uniform fuselage's mass (bending) or roll inertia per
        unit length (torsion) integrated against the shape squared; unused slots 1 kg."""
        xi = np.linspace(0.0, 1.0, 4001)
        masses = np.ones(N_MODES)
        for m, mode in enumerate(self.modes):
            if mode.kind == "bending":
                masses[m] = self.fuselage_mass * np.trapezoid(beam_mode_shape("bending", mode.order, xi) ** 2, xi)
            else:
                twist = beam_mode_shape("torsion", mode.order, xi, 1.0)
                masses[m] = self.fuselage_inertia[0] * np.trapezoid(twist**2, xi)
        return masses

    def sensed(self) -> tuple:
        return tuple(s for s in self.stations if s.sensed)

    def station_matrix(self, stations=None) -> np.ndarray:
        """Rows ``dw_f/dq`` (m/m, m/rad) of the fuselage's vertical displacement at ``stations``."""
        stations = self.stations if stations is None else tuple(stations)
        x = np.array([s.x for s in stations])
        y = np.array([s.y for s in stations])
        rows = np.zeros((len(stations), len(COORDINATES)))
        rows[:, 3], rows[:, 4], rows[:, 5] = 1.0, y, -x
        rows[:, 6:] = self.shapes(x, y).T
        return rows

    def with_(self, **changes) -> Airframe:
        return replace(self, **changes)

    @property
    def weight(self) -> float:
        """Weight carried by the rotor, N: ``(gearbox + fuselage mass) g``."""
        return (self.gearbox_mass + self.fuselage_mass) * GRAVITY


@dataclass(frozen=True)
class Devices:
    """What each strut carries (SI units).

    ``kind`` one of :data:`DEVICES`; for ``"loop"``: ``gain`` |G| (V/V, one value or one
    per strut) and ``phase_deg``; for ``"hhc"``: the commanded voltages are inputs
    (:func:`transfer_matrix`); for ``"aris"``: ``absorber_mass`` (kg) and ``lever_ratio``.
    ``feedback`` (F^s, F_0, F_1 in N/m) and ``force_per_volt`` (f_V, N/V) of the rhombus
    unit (default: the package's stack and rhombus, :func:`piezoavc.feedback_constants`);
    ``active`` which struts have their device (others: the bare strut); ``failed`` a
    tuple of ``(strut index, "shorted" | "open")``: a failed actuator gives no force; its
    stiffness is ``F_0`` shorted, or that of the open-circuit stack (``F^s``) open.
    """

    kind: str = "none"
    gain: object = 0.0
    phase_deg: float = 180.0
    absorber_mass: float = 1.3
    lever_ratio: float = 12.5
    feedback: object = None
    force_per_volt: float | None = None
    active: tuple = (True,) * N_STRUTS
    failed: tuple = ()

    def __post_init__(self):
        _validate.choice("kind", self.kind, DEVICES)
        gains = np.broadcast_to(np.asarray(self.gain, dtype=float), (N_STRUTS,))
        if not np.all(np.isfinite(gains)) or np.any(gains < 0.0):
            raise ValueError(f"gain must be finite and >= 0 (V/V), one or {N_STRUTS} values; got {self.gain!r}")
        object.__setattr__(self, "gain", tuple(float(g) for g in gains))
        _validate.finite("phase_deg", self.phase_deg, "deg")
        _validate.positive("absorber_mass", self.absorber_mass, "kg")
        _validate.positive("lever_ratio", self.lever_ratio)
        active = tuple(bool(a) for a in self.active)
        if len(active) != N_STRUTS:
            raise ValueError(f"active must hold {N_STRUTS} booleans; got {self.active!r}")
        object.__setattr__(self, "active", active)
        failed = tuple((int(i), str(state)) for i, state in self.failed)
        for i, state in failed:
            if not 0 <= i < N_STRUTS:
                raise ValueError(f"failed strut index must be in [0, {N_STRUTS - 1}]; got {i}")
            _validate.choice("failed state", state, FAILURES)
        object.__setattr__(self, "failed", failed)
        if self.feedback is None or self.force_per_volt is None:
            from .dynamics import feedback_constants
            from .mechanism import Mechanism, actuator_force_per_volt
            from .stack import Stack, stack_constants

            if self.feedback is None:
                object.__setattr__(self, "feedback", feedback_constants(stack=Stack()))
            if self.force_per_volt is None:
                object.__setattr__(
                    self, "force_per_volt", float(actuator_force_per_volt(stack_constants(Stack()), Mechanism()))
                )

    def failure(self, strut: int):
        return dict(self.failed).get(strut)


class PlantMatrices(NamedTuple):
    """``M q'' + C q' + K(omega) q = B_load p + B_act f`` (SI), ``S`` the sensed stations'
    rows and ``S_all`` every station's, ``force_per_volt`` (N/V) per strut (0 where no
    working actuator)."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    B_load: np.ndarray
    B_act: np.ndarray
    S: np.ndarray
    S_all: np.ndarray
    force_per_volt: np.ndarray


def matrices(airframe: Airframe, devices: Devices = Devices()) -> PlantMatrices:
    """The lambdified matrices of Lagrange's equations for ``airframe`` with ``devices``.

    See Also
    --------
    frequency_response : the receptance from these matrices.
    transfer_matrix : T per volt.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> plant = gearbox.matrices(gearbox.medium_helicopter(), gearbox.Devices("none"))
    >>> plant.M.shape, plant.S.shape
    ((9, 9), (5, 9))
    """
    _validate.instance("airframe", airframe, Airframe)
    _validate.instance("devices", devices, Devices)
    fb = devices.feedback
    values = {
        "m_g": airframe.gearbox_mass,
        "m_f": airframe.fuselage_mass,
        "I_gx": airframe.gearbox_inertia[0],
        "I_gy": airframe.gearbox_inertia[1],
        "I_fx": airframe.fuselage_inertia[0],
        "I_fy": airframe.fuselage_inertia[1],
        "h": airframe.hub_height,
    }
    masses = airframe.modal_masses()
    for m in range(N_MODES):
        mode = airframe.modes[m] if m < len(airframe.modes) else None
        values[f"mu_{m + 1}"] = masses[m]
        values[f"omega_{m + 1}"] = mode.frequency if mode else 1.0
        values[f"zeta_{m + 1}"] = mode.damping_ratio if mode else 0.0
    shapes = airframe.shapes([s.x for s in airframe.struts], [s.y for s in airframe.struts])
    force_per_volt = np.zeros(N_STRUTS)
    for i, strut in enumerate(airframe.struts):
        n = i + 1
        values.update(
            {
                f"x_{n}": strut.x,
                f"y_{n}": strut.y,
                f"cos_{n}": strut.cos,
                f"k_{n}": strut.stiffness,
                f"d_{n}": strut.damping,
                f"MA_{n}": 0.0,
                f"L_{n}": 0.0,
            }
        )
        for m in range(N_MODES):
            values[f"psi_{m + 1}_{n}"] = shapes[m, i]
        added = 0.0
        if devices.active[i] and devices.kind in ("loop", "hhc"):
            state = devices.failure(i)
            if state == "open":
                added = fb.Fs + fb.Fs
            elif state == "shorted":
                added = fb.Fs + fb.F0
            elif devices.kind == "loop":
                added = fb.Fs + fb.F0 + fb.F1 * devices.gain[i] * np.exp(1j * math.radians(devices.phase_deg))
            else:
                added = fb.Fs + fb.F0
                force_per_volt[i] = devices.force_per_volt
        elif devices.active[i] and devices.kind == "aris":
            values[f"MA_{n}"], values[f"L_{n}"] = devices.absorber_mass, devices.lever_ratio
        values[f"Ftilde_{n}"] = added
    M, C, K, B_load, B_act = (
        np.asarray(a, dtype=complex) for a in _matrices_numeric()(*(values[name] for name in _argument_names()))
    )
    S_all = airframe.station_matrix()
    S = airframe.station_matrix(airframe.sensed())
    return PlantMatrices(M.real, C.real, K, B_load.real, B_act.real, S, S_all, force_per_volt)


def paper_two_dof(helicopter=None, feedback=None) -> Airframe:
    """The paper's 2-DOF model as an :class:`Airframe`: one vertical strut (K, C of
    ``helicopter``) at the origin, the other three of zero stiffness, a rigid fuselage.

    See Also
    --------
    matrices : evaluates it.
    piezoavc.active_response : the paper's model it reproduces.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame = gearbox.paper_two_dof()
    >>> frame.struts[1].stiffness  # one strut carries the support
    0.0
    """
    from .dynamics import Helicopter

    h = Helicopter() if helicopter is None else helicopter
    zero = Strut(1.0, 1.0, 0.0, 0.0, 0.0)
    return Airframe(
        gearbox_mass=h.M_H,
        gearbox_inertia=(1.0, 1.0),
        fuselage_mass=h.M_F,
        fuselage_inertia=(1.0, 1.0),
        fuselage_length=10.0,
        fuselage_tail=-5.0,
        struts=(Strut(0.0, 0.0, 0.0, h.K, h.C), zero, zero, zero),
        stations=(Station("fuselage", 0.0, 0.0),),
        modes=(),
    )


# ---------------------------------------------------------------------------- the estimate


def medium_helicopter(blades: int = 4, rotor_speed: float = 32.0, support_damping_ratio: float = 0.02) -> Airframe:
    """A stated estimate of a medium helicopter of the paper's size (SI units).

    - masses of Table 3: gearbox and rotor 300 kg, fuselage 2,200 kg;
    - inertias: gearbox and rotor head as a 300 kg body of radius of gyration 0.6 m;
      fuselage as a uniform 10 m beam (pitch ``M_F L^2 / 12``) of 1.6 m x 1.6 m section
      (roll ``M_F (b^2 + h^2) / 12``);
    - four struts at (+-0.45 m, +-0.45 m), inclined 20 deg, sharing the paper's support
      stiffness: each of axial stiffness ``K / (4 cos^2 20 deg)``, so that the vertical
      stiffness is the paper's K; the support's damping is ``support_damping_ratio`` of
      critical for the gearbox-fuselage heave mode, ``C = 2 zeta sqrt(K m_r)`` with the
      reduced mass ``m_r = M_H M_F / (M_H + M_F)``, shared alike (2 % by default: the
      paper's C is 3.7 × 10⁻⁴ of ``C_ref``, which leaves the support mode ringing for
      hundreds of periods after every change of the command);
    - three elastic modes placed near the blade-passage frequency ``N Omega`` (the case the
      active systems were built for): first vertical bending at 0.85 N Omega, first
      torsion at 1.15 N Omega, second vertical bending at 1.9 N Omega, 2 % damping each;
    - five sensors (pilot's and co-pilot's seats, cabin port and starboard, tail boom),
      and an unsensed station (aft cabin) for spill-over.

    See Also
    --------
    flight_conditions : its loads.
    matrices : its equations.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame = gearbox.medium_helicopter()
    >>> len(frame.struts), [s.name for s in frame.stations if not s.sensed]
    (4, ['aft cabin'])
    """
    from .dynamics import Helicopter

    blades = _validate.integer_at_least("blades", blades, 2)
    rotor_speed = _validate.positive("rotor_speed", rotor_speed, "rad/s")
    zeta = _validate.in_range("support_damping_ratio", support_damping_ratio, 0.0, 1.0)
    h = Helicopter()
    damping = 2.0 * zeta * math.sqrt(h.K * h.M_H * h.M_F / (h.M_H + h.M_F))
    passage = blades * rotor_speed
    length, tail = 10.0, -4.0
    inclination = 20.0
    share = 4.0 * math.cos(math.radians(inclination)) ** 2
    struts = tuple(
        Strut(sx * 0.45, sy * 0.45, inclination, h.K / share, damping / share)
        for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1))
    )
    stations = (
        Station("pilot", 3.5, -0.5),
        Station("co-pilot", 3.5, 0.5),
        Station("cabin port", 1.0, 0.7),
        Station("cabin starboard", 1.0, -0.7),
        Station("tail boom", -3.8, 0.0),
        Station("aft cabin", -1.5, -0.7, sensed=False),
    )
    modes = (
        FuselageMode("1st vertical bending", "bending", 1, 0.85 * passage, 0.02),
        FuselageMode("1st torsion", "torsion", 1, 1.15 * passage, 0.02),
        FuselageMode("2nd vertical bending", "bending", 2, 1.9 * passage, 0.02),
    )
    return Airframe(
        gearbox_mass=h.M_H,
        gearbox_inertia=(h.M_H * 0.6**2, h.M_H * 0.6**2),
        fuselage_mass=h.M_F,
        fuselage_inertia=(h.M_F * (1.6**2 + 1.6**2) / 12.0, h.M_F * length**2 / 12.0),
        fuselage_length=length,
        fuselage_tail=tail,
        struts=struts,
        stations=stations,
        modes=modes,
        hub_height=1.0,
    )


@dataclass(frozen=True)
class HubLoad:
    """Hub forces (N) and moments (N m) at one harmonic, complex amplitudes (``e^{i omega t}``)."""

    F_x: complex = 0.0
    F_y: complex = 0.0
    F_z: complex = 0.0
    M_x: complex = 0.0
    M_y: complex = 0.0

    @property
    def vector(self) -> np.ndarray:
        return np.array([self.F_x, self.F_y, self.F_z, self.M_x, self.M_y], dtype=complex)

    def scaled(self, factor) -> HubLoad:
        return HubLoad(*(factor * v for v in self.vector))


@dataclass(frozen=True)
class FlightCondition:
    """A flight condition: hub loads at N/rev and 2N/rev and the rotor speed factor (1 = nominal)."""

    name: str
    n_per_rev: HubLoad
    two_n_per_rev: HubLoad = field(default_factory=HubLoad)
    rotor_speed_factor: float = 1.0


def _load(weight, fz, fx, fy, mx, my, phases_deg):
    """Complex amplitudes from fractions of the weight (moments per metre of 1 m arm)."""
    phases = np.radians(phases_deg)
    amplitudes = np.array([fx, fy, fz, mx, my]) * weight
    return HubLoad(*(a * np.exp(1j * p) for a, p in zip(amplitudes, phases)))


def flight_conditions(airframe: Airframe | None = None) -> dict:
    """Hover, transition and cruise: the stated estimate of the N/rev and 2N/rev hub loads.

    Amplitudes as fractions of the weight (moments in N m for a 1 m arm): vertical N/rev
    force 2 % (hover), 6 % (transition, the blade-vortex interaction peak at low speed),
    4 % (cruise); in-plane forces and moments half to two thirds of it; 2N/rev a quarter of
    N/rev. The phases differ between conditions (the T-matrix controller has to track
    them). Cruise is flown at a rotor speed 3 % below nominal. These are a stated
    engineering estimate (the order of magnitude of N/rev hub loads of a few percent of
    the thrust), not measured data.

    See Also
    --------
    medium_helicopter : the airframe they act on.
    compare : the devices under them.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> sorted(gearbox.flight_conditions())
    ['cruise', 'hover', 'transition']
    """
    airframe = medium_helicopter() if airframe is None else airframe
    W = airframe.weight
    hover = FlightCondition(
        "hover",
        _load(W, 0.02, 0.010, 0.010, 0.010, 0.010, (0, 90, 0, 45, 135)),
        _load(W, 0.005, 0.0025, 0.0025, 0.0025, 0.0025, (30, 60, 10, 0, 90)),
    )
    transition = FlightCondition(
        "transition",
        _load(W, 0.06, 0.04, 0.03, 0.03, 0.04, (40, 170, 70, 120, 10)),
        _load(W, 0.015, 0.01, 0.008, 0.008, 0.01, (90, 0, 45, 30, 60)),
    )
    cruise = FlightCondition(
        "cruise",
        _load(W, 0.04, 0.025, 0.02, 0.02, 0.03, (120, 240, 150, 60, 300)),
        _load(W, 0.01, 0.006, 0.005, 0.005, 0.008, (0, 45, 90, 135, 180)),
        rotor_speed_factor=0.97,
    )
    return {c.name: c for c in (hover, transition, cruise)}


# ---------------------------------------------------------------------------- responses


def frequency_response(plant: PlantMatrices, omega) -> np.ndarray:
    """Receptance ``(K - omega^2 M + i omega C)^{-1}`` (m/N, ...) at ``omega`` (rad/s > 0).

    See Also
    --------
    sensor_response : the accelerations at the stations.
    matrices : the plant.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> plant = gearbox.matrices(gearbox.medium_helicopter(), gearbox.Devices("none"))
    >>> gearbox.frequency_response(plant, 128.0).shape
    (9, 9)
    """
    omega = _validate.positive("omega", omega, "rad/s")
    Z = plant.K - omega**2 * plant.M + 1j * omega * plant.C
    return np.linalg.inv(Z)


def sensor_response(plant: PlantMatrices, omega, load: HubLoad, all_stations: bool = False) -> np.ndarray:
    """Vertical acceleration harmonics (m/s^2) at the sensed stations (or all) for ``load``.

    See Also
    --------
    uncontrolled_response : without devices.
    transfer_matrix : per volt.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> plant = gearbox.matrices(gearbox.medium_helicopter(), gearbox.Devices("none"))
    >>> gearbox.sensor_response(plant, 128.0, gearbox.HubLoad(F_z=100.0)).shape
    (5,)
    """
    omega = _validate.positive("omega", omega, "rad/s")
    S = plant.S_all if all_stations else plant.S
    return -(omega**2) * S @ frequency_response(plant, omega) @ plant.B_load @ load.vector


def uncontrolled_response(airframe: Airframe, omega, load: HubLoad, all_stations: bool = False) -> np.ndarray:
    """The baseline: struts alone, no device (m/s^2).

    See Also
    --------
    sensor_response : with devices.
    compare : the devices against it.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame = gearbox.medium_helicopter()
    >>> z = gearbox.uncontrolled_response(frame, 128.0, gearbox.HubLoad(F_z=100.0), all_stations=True)
    >>> z.shape
    (6,)
    """
    return sensor_response(matrices(airframe, Devices("none")), omega, load, all_stations)


def transfer_matrix(plant: PlantMatrices, omega, all_stations: bool = False) -> np.ndarray:
    """``T``: acceleration harmonic at each sensed station per volt on each actuator, (m/s^2)/V.

    Shape ``(n_sensors, N_STRUTS)``; a strut without a working actuator has a zero column
    (drop it with ``T[:, plant.force_per_volt != 0]``).

    See Also
    --------
    harmonic_problem : z0 and T together.
    piezoavc.hhc.converged_command : the command from them.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> plant = gearbox.matrices(gearbox.medium_helicopter(), gearbox.Devices("hhc"))
    >>> gearbox.transfer_matrix(plant, 128.0).shape  # 5 sensors x 4 actuators
    (5, 4)
    """
    omega = _validate.positive("omega", omega, "rad/s")
    S = plant.S_all if all_stations else plant.S
    return -(omega**2) * S @ frequency_response(plant, omega) @ plant.B_act * plant.force_per_volt


def forcing(airframe_rotor_speed: float, blades: int, harmonic: int = 1, rotor_speed_factor: float = 1.0) -> float:
    """Circular frequency (rad/s) of the ``harmonic``-th multiple of the blade passage ``N Omega``.

    See Also
    --------
    flight_conditions : the rotor-speed factors.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> gearbox.forcing(32.0, 4)  # 4/rev at 32 rad/s
    128.0
    >>> gearbox.forcing(32.0, 4, harmonic=2, rotor_speed_factor=0.97)
    248.32
    """
    blades = _validate.integer_at_least("blades", blades, 1)
    harmonic = _validate.integer_at_least("harmonic", harmonic, 1)
    return (
        harmonic
        * blades
        * _validate.positive("rotor_speed", airframe_rotor_speed, "rad/s")
        * _validate.positive("rotor_speed_factor", rotor_speed_factor)
    )


class HarmonicProblem(NamedTuple):
    """The quasi-static HHC problem at one harmonic: ``z = z0 + T u`` (sensed stations).

    ``omega`` (rad/s), ``z0`` (m/s^2) and ``T`` ((m/s^2)/V, the working actuators'
    columns only, listed in ``actuators``); ``z0_all``, ``T_all`` at every station.
    """

    omega: float
    z0: np.ndarray
    T: np.ndarray
    z0_all: np.ndarray
    T_all: np.ndarray
    actuators: tuple


def harmonic_problem(airframe: Airframe, load: HubLoad, omega, devices: Devices | None = None) -> HarmonicProblem:
    """``z0`` and ``T`` of the HHC plant (devices ``"hhc"`` by default) at ``omega`` (rad/s).

    See Also
    --------
    piezoavc.hhc.converged_command : its fixed point.
    limited_command : within a voltage limit.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame = gearbox.medium_helicopter()
    >>> p = gearbox.harmonic_problem(frame, gearbox.HubLoad(F_z=100.0), 128.0)
    >>> p.T.shape, p.actuators
    ((5, 4), (0, 1, 2, 3))
    """
    devices = Devices("hhc") if devices is None else devices
    if devices.kind != "hhc":
        raise ValueError(f"devices.kind must be 'hhc' for a harmonic HHC problem; got {devices.kind!r}")
    plant = matrices(airframe, devices)
    working = tuple(i for i in range(N_STRUTS) if plant.force_per_volt[i] != 0.0)
    T_all = transfer_matrix(plant, omega, all_stations=True)[:, list(working)]
    z0_all = sensor_response(plant, omega, load, all_stations=True)
    sensed = np.array([s.sensed for s in airframe.stations])
    return HarmonicProblem(float(omega), z0_all[sensed], T_all[sensed], z0_all, T_all, working)


# ---------------------------------------------------------------------------- time domain


@dataclass(frozen=True)
class Schedule:
    """A flight: ``segments`` of ``(update blocks, FlightCondition)`` flown one after the other
    (a block is ``HHCSettings.revolutions_per_update`` revolutions)."""

    segments: tuple

    def __post_init__(self):
        segments = tuple((int(n), c) for n, c in self.segments)
        if not segments or any(n < 1 or not isinstance(c, FlightCondition) for n, c in segments):
            raise ValueError("segments must be one or more (revolutions >= 1, FlightCondition) pairs")
        object.__setattr__(self, "segments", segments)

    @property
    def revolutions(self) -> int:
        return sum(n for n, _ in self.segments)


@dataclass(frozen=True)
class HHCSettings:
    """The MIMO T-matrix controller, one update per revolution (SI units).

    ``harmonics`` controlled (1: N/rev, 2: 2N/rev), ``alpha`` step, ``W`` (m/s^2)^-2 and
    ``R`` V^-2 weightings (scalars: times the identity), ``law`` (see :mod:`piezoavc.hhc`),
    ``revolutions_per_update`` (the command is held, and the plant settles, for that many
    revolutions; the harmonics are measured over the last forcing period),
    ``identification`` ``"known"`` (the nominal T of each harmonic, kept) or ``"kalman"``
    (on line from ``dz = T du + v``, random-walk ``process_noise``, ``dither`` V amplitude,
    random phases, ``measurement_noise`` the variance of ``v`` the filter assumes, in
    (m/s^2)^2: the sensor noise and what the free modes' transients leave in the measured
    harmonic after a change of command), ``noise`` the standard deviation of the measured harmonics (m/s^2,
    complex Gaussian), ``limit`` the largest voltage amplitude per actuator (V; the
    harmonics' amplitudes add), ``switch_on`` the first revolution with control, ``seed``.
    """

    harmonics: tuple = (1,)
    alpha: float = 0.5
    W: float = 1.0
    R: float = 0.0
    law: str = "weighted"
    revolutions_per_update: int = 1
    identification: str = "known"
    process_noise: float = 0.0
    initial_variance: float = 1e-2
    measurement_noise: float = 1e-2
    dither: float = 0.0
    noise: float = 0.0
    limit: float = math.inf
    switch_on: int = 4
    seed: int = 0

    def __post_init__(self):
        harmonics = tuple(_validate.integer_at_least("harmonics", h, 1) for h in self.harmonics)
        if not harmonics:
            raise ValueError("harmonics must name at least one harmonic (1 = N/rev)")
        object.__setattr__(self, "harmonics", harmonics)
        _validate.positive("alpha", self.alpha)
        _validate.positive("W", self.W, "(m/s^2)^-2")
        if _validate.finite("R", self.R, "V^-2") < 0.0:
            raise ValueError(f"R must be >= 0 V^-2; got {self.R!r}")
        from .hhc import IDENTIFICATIONS, LAWS

        _validate.choice("law", self.law, LAWS)
        _validate.choice("identification", self.identification, IDENTIFICATIONS)
        _validate.integer_at_least("revolutions_per_update", self.revolutions_per_update, 1)
        for name in ("process_noise", "dither", "noise"):
            if _validate.finite(name, getattr(self, name)) < 0.0:
                raise ValueError(f"{name} must be >= 0; got {getattr(self, name)!r}")
        _validate.positive("initial_variance", self.initial_variance, "(m/s^2/V)^2")
        _validate.positive("measurement_noise", self.measurement_noise, "(m/s^2)^2")
        if not (self.limit == math.inf or _validate.positive("limit", self.limit, "V")):
            raise ValueError(f"limit must be > 0 V or inf; got {self.limit!r}")
        _validate.integer_at_least("switch_on", self.switch_on, 1)
        _validate.integer_at_least("seed", self.seed, 0)


class Flight(NamedTuple):
    """A simulated flight: per update block ``k`` (``revolutions_per_update`` revolutions) the measured harmonics ``z[h][k]`` (sensed
    stations, m/s^2, noise included), the true harmonics at every station ``z_all[h][k]``,
    the commands ``u[h][k]`` (V, working actuators, applied in revolution k), the estimates'
    relative error ``T_error[h][k]`` (Frobenius), the condition's name ``condition[k]`` and
    ``omega[k]`` (rad/s, N/rev), and ``status``: ``"converged"``, ``"diverged"`` (a measured
    harmonic grew 10-fold over its value at switch-on, or at the start of the current
    flight condition, or became non-finite; the flight stops there) or
    ``"not converged"``."""

    z: dict
    z_all: dict
    u: dict
    T_error: dict
    condition: tuple
    omega: np.ndarray
    status: str


def _state_space(plant: PlantMatrices):
    n = plant.M.shape[0]
    Minv = np.linalg.inv(plant.M)
    K = plant.K.real
    if np.abs(plant.K.imag).max() > 0.0:
        raise ValueError("the time-domain plant needs real stiffnesses (devices 'hhc', 'aris' or 'none')")
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ plant.C]])
    B = np.vstack(
        [
            np.zeros((n, plant.B_load.shape[1] + N_STRUTS)),
            Minv @ np.hstack([plant.B_load, plant.B_act * plant.force_per_volt]),
        ]
    )
    return A, B


def simulate(
    airframe: Airframe,
    schedule: Schedule,
    settings: HHCSettings = HHCSettings(),
    devices: Devices | None = None,
    blades: int = 4,
    rotor_speed: float = 32.0,
    samples_per_period: int = 24,
    tolerance: float = 1e-3,
    model: Airframe | None = None,
) -> Flight:
    """Fly ``schedule`` with the MIMO T-matrix controller, integrating the full plant in time.

    The state ``x = (q, q')`` of the 18-state plant obeys ``x' = A x + B (p(t), V(t))``
    with the hub load ``p(t) = Re sum_h P_h e^{i h omega t}`` of the current condition
    and the voltages ``V(t) = Re sum_h u_h e^{i h omega t}``, both held over a revolution
    (``N`` forcing periods). Integrated exactly: ``x = x_p + e`` with ``x_p`` the harmonic
    particular solution and ``e' = A e`` advanced by ``expm(A dt)``; ``e`` jumps when the
    inputs change at a revolution boundary, so the free modes' transients are all there.
    The harmonics are measured by the Fourier projection over the last forcing period of
    each revolution; then each harmonic's command is updated by
    :func:`piezoavc.hhc.update_command` (one code path with the SISO controller) with
    the estimate ``T^`` (nominal, or identified by a Kalman filter on each harmonic).
    ``model`` is the airframe the controller's initial estimate comes from (default: the
    real one), at the first condition's rotor speed.

    See Also
    --------
    HHCSettings : the controller.
    harmonic_problem : the quasi-static prediction it converges to.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame = gearbox.medium_helicopter()
    >>> hover = gearbox.flight_conditions(frame)["hover"]
    >>> flight = gearbox.simulate(frame, gearbox.Schedule(((30, hover),)),
    ...                           gearbox.HHCSettings(revolutions_per_update=4))
    >>> flight.status, bool(abs(flight.z[1][-1]).max() < 1e-3 * abs(flight.z[1][0]).max())
    ('converged', True)
    """
    from scipy.linalg import expm

    from . import hhc

    _validate.instance("airframe", airframe, Airframe)
    _validate.instance("schedule", schedule, Schedule)
    _validate.instance("settings", settings, HHCSettings)
    devices = Devices("hhc") if devices is None else devices
    samples = _validate.integer_at_least("samples_per_period", samples_per_period, 8)
    plant = matrices(airframe, devices)
    working = [i for i in range(N_STRUTS) if plant.force_per_volt[i] != 0.0]
    if not working:
        raise ValueError("devices leave no working actuator: nothing to control")
    A, B = _state_space(plant)
    n = plant.M.shape[0]
    sensed = np.array([s.sensed for s in airframe.stations])
    S_all = plant.S_all
    Minv = np.linalg.inv(plant.M)
    st = settings
    rng = np.random.default_rng(st.seed)
    harmonics = st.harmonics
    first_condition = schedule.segments[0][1]

    model_plant = plant if model is None else matrices(_validate.instance("model", model, Airframe), devices)

    def nominal_T(h, condition):
        omega = forcing(rotor_speed, blades, h, condition.rotor_speed_factor)
        return transfer_matrix(model_plant, omega)[:, working]

    # The estimate starts from the model at the first condition's rotor speed.
    T_hat = {h: nominal_T(h, first_condition) for h in harmonics}
    P = {h: st.initial_variance * np.eye(len(working)) for h in harmonics}
    u = {h: np.zeros(len(working), dtype=complex) for h in harmonics}
    applied = {h: u[h].copy() for h in harmonics}
    last = {h: None for h in harmonics}
    out_z = {h: [] for h in harmonics}
    out_all = {h: [] for h in harmonics}
    out_u = {h: [] for h in harmonics}
    out_err = {h: [] for h in harmonics}
    names, omegas = [], []
    # The flight starts in the steady state of its first condition, uncontrolled.
    omega0 = forcing(rotor_speed, blades, 1, first_condition.rotor_speed_factor)
    start = {1: first_condition.n_per_rev.vector, 2: first_condition.two_n_per_rev.vector}
    x = sum(
        np.linalg.solve(1j * h * omega0 * np.eye(2 * n) - A, B @ np.concatenate([start[h], np.zeros(N_STRUTS)])).real
        for h in (1, 2)
    )
    t = 0.0
    cache = {}
    status = "not converged"
    reference = None
    revolution = 0
    for count, condition in schedule.segments:
        omega = forcing(rotor_speed, blades, 1, condition.rotor_speed_factor)
        period = 2.0 * math.pi / omega
        dt = period / samples
        key = round(dt, 15)
        if key not in cache:
            cache[key] = expm(A * dt)
        E = cache[key]
        loads = {1: condition.n_per_rev.vector, 2: condition.two_n_per_rev.vector}
        true_T = {h: transfer_matrix(plant, h * omega)[:, working] for h in harmonics}
        first_of_segment = True
        for _ in range(count):
            # The harmonic amplitudes of the inputs during this revolution (load, voltage).
            inputs = {}
            for h in (1, 2):
                voltage = np.zeros(N_STRUTS, dtype=complex)
                if h in applied:
                    voltage[working] = applied[h]
                inputs[h] = np.concatenate([loads[h], voltage])
            X = {h: np.linalg.solve(1j * h * omega * np.eye(2 * n) - A, B @ inputs[h]) for h in (1, 2)}

            def particular(time):
                return sum((X[h] * np.exp(1j * h * omega * time)).real for h in (1, 2))

            e = x - particular(t)
            steps = blades * samples * st.revolutions_per_update
            window = []
            for k in range(steps):
                e = E @ e
                if k >= steps - samples - 1 and k < steps - 1:
                    window.append((t + (k + 1) * dt, e.copy()))
            t_end = t + steps * dt
            times = np.array([w[0] for w in window])
            states = np.array([particular(tw) + ew for tw, ew in window])
            x = particular(t_end) + e
            # Accelerations at every station: S q'' with q'' from the equations of motion.
            qdd = (-(plant.K.real @ states[:, :n].T) - plant.C @ states[:, n:].T).T
            forcing_terms = sum((np.outer(np.exp(1j * h * omega * times), B[n:] @ inputs[h])).real for h in (1, 2))
            accelerations = (qdd @ Minv.T + forcing_terms) @ S_all.T
            t = t_end
            names.append(condition.name)
            omegas.append(omega)
            for h in harmonics:
                phasor = 2.0 / times.size * (np.exp(-1j * h * omega * times) @ accelerations)
                measured = phasor[sensed] + st.noise * (
                    rng.standard_normal(sensed.sum()) + 1j * rng.standard_normal(sensed.sum())
                ) / math.sqrt(2)
                out_z[h].append(measured)
                out_all[h].append(phasor)
                out_u[h].append(applied[h].copy())
                out_err[h].append(np.linalg.norm(T_hat[h] - true_T[h]) / np.linalg.norm(true_T[h]))
                if not np.all(np.isfinite(measured)):
                    status = "diverged"
                if st.identification == "kalman" and last[h] is not None:
                    dz, du = measured - last[h][0], applied[h] - last[h][1]
                    if np.linalg.norm(du) > 0.0:
                        # Kalman filter on the rows of T: dz_r = du^T t_r + v, t_r a random walk.
                        P[h] = P[h] + st.process_noise * np.eye(len(working))
                        hrow = du[None, :]
                        gain = P[h] @ hrow.conj().T / (np.real(hrow @ P[h] @ hrow.conj().T) + st.measurement_noise)
                        T_hat[h] = T_hat[h] + np.outer(dz - T_hat[h] @ du, gain[:, 0])
                        P[h] = (np.eye(len(working)) - gain @ hrow) @ P[h]
                last[h] = (measured, applied[h].copy())
            revolution += 1
            if revolution == st.switch_on or (revolution > st.switch_on and first_of_segment):
                # The level a diverging loop is measured against: at switch-on, and again
                # at the first block of every new flight condition (the loads change there).
                reference = max(np.abs(out_z[h][-1]).max() for h in harmonics)
            first_of_segment = False
            if revolution >= st.switch_on:
                change = 0.0
                for h in harmonics:
                    new = hhc.update_command(u[h], out_z[h][-1], T_hat[h], st.alpha, st.W, st.R, st.law)
                    change = max(change, np.linalg.norm(new - u[h]) / max(np.linalg.norm(new), 1e-300))
                    u[h] = new
                total = sum(np.abs(u[h]) for h in harmonics)
                scale = np.where(total > st.limit, st.limit / np.maximum(total, 1e-300), 1.0)
                for h in harmonics:
                    u[h] = u[h] * scale
                    dither = st.dither * np.exp(2j * np.pi * rng.random(len(working))) if st.dither else 0.0
                    applied[h] = u[h] + dither
                worst = max(np.abs(out_z[h][-1]).max() for h in harmonics)
                if not np.isfinite(worst) or (reference and worst > 10.0 * reference):
                    status = "diverged"
                    break
                status = "converged" if change < tolerance else "not converged"
        if status == "diverged":
            break
    return Flight(
        {h: np.array(out_z[h]) for h in harmonics},
        {h: np.array(out_all[h]) for h in harmonics},
        {h: np.array(out_u[h]) for h in harmonics},
        {h: np.array(out_err[h]) for h in harmonics},
        tuple(names),
        np.array(omegas),
        status,
    )


# ---------------------------------------------------------------------------- designs compared


def divergence_gain(airframe: Airframe, devices: Devices | None = None) -> float:
    """Smallest |G| (V/V) at 180 deg that makes a strut's net stiffness ``k + F^s + F_0 - F_1 |G|`` zero.

    Past it the strut is statically divergent (negative stiffness): the decentralised
    loops' counterpart of the paper's optimum ``|G*|`` (chapter 7).

    See Also
    --------
    compare : backs the loops off from it.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> round(gearbox.divergence_gain(gearbox.medium_helicopter()), 2)
    11.75
    """
    fb = (Devices("loop") if devices is None else devices).feedback
    return float(min((s.stiffness + fb.Fs + fb.F0) / fb.F1 for s in airframe.struts))


def worst(z) -> float:
    """Largest acceleration amplitude (m/s^2) of a set of station harmonics.

    See Also
    --------
    compare : the devices by their worst station.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> gearbox.worst([1.0, -3.0j, 2.0])
    3.0
    """
    return float(np.max(np.abs(z)))


class Compared(NamedTuple):
    """One flight condition, N/rev, at every station (m/s^2): the baseline and each device.

    ``loop_gain`` (V/V) of the decentralised loops (backed off by ``margin`` from
    :func:`divergence_gain`), ``absorber_mass`` (kg) of the tuned ARIS units; ``hhc_u`` (V)
    the converged MIMO command within the voltage limit and ``hhc_R`` the control
    weighting (V^-2) that keeps it there (0 if the limit does not bind); ``units`` the
    actuator units installed and not commanded (their stiffness ``F^s + F_0`` in parallel
    with every strut).
    """

    omega: float
    baseline: np.ndarray
    units: np.ndarray
    loop: np.ndarray
    aris: np.ndarray
    hhc: np.ndarray
    loop_gain: float
    absorber_mass: float
    hhc_u: np.ndarray
    hhc_R: float


def tuned_absorber_mass(
    airframe: Airframe, condition: FlightCondition, omega, lever_ratio: float = 12.5, bounds=(0.05, 10.0)
) -> float:
    """The ARIS absorber mass (kg, the same on every strut) that minimises the worst station.

    See Also
    --------
    compare : uses it for the ARIS units.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame = gearbox.medium_helicopter()
    >>> hover = gearbox.flight_conditions(frame)["hover"]
    >>> round(gearbox.tuned_absorber_mass(frame, hover, 128.0), 2)
    0.41
    """
    from scipy.optimize import minimize_scalar

    def cost(mass):
        plant = matrices(airframe, Devices("aris", absorber_mass=mass, lever_ratio=lever_ratio))
        return worst(sensor_response(plant, omega, condition.n_per_rev, all_stations=True))

    # A coarse scan first: the worst-station curve has several local minima.
    masses = np.geomspace(bounds[0], bounds[1], 60)
    costs = [cost(m) for m in masses]
    k = int(np.argmin(costs))
    lo, hi = masses[max(k - 1, 0)], masses[min(k + 1, masses.size - 1)]
    return float(minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-4}).x)


def limited_command(problem: HarmonicProblem, limit, W=1.0):
    """``(u, R)``: the weighted least-squares command with the smallest ``R = r I`` (V^-2) that keeps
    every ``|u_i| <= limit`` (V); ``R = 0`` when the exact command fits.

    See Also
    --------
    voltage_limit : the limit of the book's stack.
    piezoavc.hhc.converged_command : without the limit.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame = gearbox.medium_helicopter()
    >>> p = gearbox.harmonic_problem(frame, gearbox.flight_conditions(frame)["hover"].n_per_rev, 128.0)
    >>> u, R = gearbox.limited_command(p, 1200.0)
    >>> bool(abs(u).max() <= 1200.0 + 1e-6) and R > 0
    True
    """
    from . import hhc

    limit = _validate.positive("limit", limit, "V")
    u = hhc.converged_command(problem.z0, problem.T, problem.T, W=W, R=0.0)
    if np.abs(u).max() <= limit:
        return u, 0.0
    scale = np.linalg.norm(problem.T, 2) ** 2
    lo, hi = 0.0, scale
    while np.abs(hhc.converged_command(problem.z0, problem.T, problem.T, W=W, R=hi)).max() > limit:
        hi *= 10.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if np.abs(hhc.converged_command(problem.z0, problem.T, problem.T, W=W, R=mid)).max() > limit:
            lo = mid
        else:
            hi = mid
    return hhc.converged_command(problem.z0, problem.T, problem.T, W=W, R=hi), float(hi)


def voltage_limit(stack=None) -> float:
    """Largest voltage amplitude (V) on an actuator layer: the field limit of
    :func:`piezoavc.hhc.field_amplitude_limit` times the layer thickness.

    See Also
    --------
    limited_command : keeps the command within it.
    piezoavc.hhc.field_amplitude_limit : the field behind it.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> gearbox.voltage_limit()  # 0.8 kV/mm on a 1.5 mm layer
    1200.0
    """
    from . import hhc
    from .stack import Stack

    stack = Stack() if stack is None else stack
    return hhc.field_amplitude_limit() * stack.t_piezo


def compare(
    airframe: Airframe,
    condition: FlightCondition,
    blades: int = 4,
    rotor_speed: float = 32.0,
    margin: float = 0.2,
    limit=None,
    devices: Devices | None = None,
) -> Compared:
    """The three devices on the same plant and loads, at N/rev (see :class:`Compared`).

    See Also
    --------
    Compared : what it returns.
    piezoavc.plots.gearbox.plot_stations : draws it.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame = gearbox.medium_helicopter()
    >>> c = gearbox.compare(frame, gearbox.flight_conditions(frame)["hover"])
    >>> gearbox.worst(c.aris) < gearbox.worst(c.baseline)
    True
    """
    margin = _validate.in_range("margin", margin, 0.0, 1.0)
    omega = forcing(rotor_speed, blades, 1, condition.rotor_speed_factor)
    baseline = uncontrolled_response(airframe, omega, condition.n_per_rev, all_stations=True)
    gain = (1.0 - margin) * divergence_gain(airframe)
    loop = sensor_response(
        matrices(airframe, Devices("loop", gain=gain, phase_deg=180.0)), omega, condition.n_per_rev, all_stations=True
    )
    mass = tuned_absorber_mass(airframe, condition, omega)
    aris = sensor_response(
        matrices(airframe, Devices("aris", absorber_mass=mass)), omega, condition.n_per_rev, all_stations=True
    )
    problem = harmonic_problem(airframe, condition.n_per_rev, omega, devices)
    u, R = limited_command(problem, voltage_limit() if limit is None else limit)
    controlled = problem.z0_all + problem.T_all @ u
    return Compared(omega, baseline, problem.z0_all, loop, aris, controlled, gain, mass, u, R)


class Demand(NamedTuple):
    """What a command asks of each working actuator (SI): ``voltage`` amplitude (V), ``field``
    (V/m) and its ratio to the limit ``field_ratio``, the stack's ``stroke`` amplitude
    (m, ``tan(Psi)`` times the strut's elongation) and the strut's ``elongation`` (m)."""

    voltage: np.ndarray
    field: np.ndarray
    field_ratio: np.ndarray
    stroke: np.ndarray
    elongation: np.ndarray


def actuator_demand(
    airframe: Airframe,
    condition: FlightCondition,
    u,
    devices: Devices | None = None,
    blades: int = 4,
    rotor_speed: float = 32.0,
    stack=None,
    mechanism=None,
) -> Demand:
    """Voltage, field, stroke of each working actuator for the N/rev command ``u`` (V).

    See Also
    --------
    limited_command : a command within the field limit.
    voltage_limit : the limit.

    Examples
    --------
    >>> import numpy as np
    >>> from piezoavc import gearbox
    >>> frame = gearbox.medium_helicopter()
    >>> hover = gearbox.flight_conditions(frame)["hover"]
    >>> d = gearbox.actuator_demand(frame, hover, np.full(4, 600.0 + 0j))
    >>> d.field_ratio.round(2).tolist()
    [0.5, 0.5, 0.5, 0.5]
    """
    from . import hhc
    from .mechanism import Mechanism
    from .stack import Stack

    devices = Devices("hhc") if devices is None else devices
    stack = Stack() if stack is None else stack
    mechanism = Mechanism() if mechanism is None else mechanism
    plant = matrices(airframe, devices)
    working = [i for i in range(N_STRUTS) if plant.force_per_volt[i] != 0.0]
    u = np.asarray(u, dtype=complex)
    if u.shape != (len(working),):
        raise ValueError(f"u must hold one command per working actuator ({len(working)}); got shape {u.shape}")
    omega = forcing(rotor_speed, blades, 1, condition.rotor_speed_factor)
    voltages = np.zeros(N_STRUTS, dtype=complex)
    voltages[working] = u
    f = plant.B_load @ condition.n_per_rev.vector + plant.B_act @ (plant.force_per_volt * voltages)
    q = frequency_response(plant, omega) @ f
    elongation = np.abs(plant.B_act.T @ q)[working]
    field = np.abs(u) / stack.t_piezo
    return Demand(np.abs(u), field, field / hhc.field_amplitude_limit(), mechanism.tan_psi * elongation, elongation)


@cache
def _nominal_stack_constants():
    """The paper's stack's constants (:func:`piezoavc.stack.stack_constants`), kept per process:
    :func:`perturbed` scales them for every draw of a study."""
    from .stack import Stack, stack_constants

    return stack_constants(Stack())


def perturbed(airframe: Airframe, factors: dict, devices: Devices | None = None):
    """``(airframe, devices)`` with factors on the shared uncertain parameters of
    :data:`piezoavc.uncertainty.PARAMETERS` (``K``, ``C``: strut stiffness and damping;
    ``M_H``: gearbox mass and inertias; ``M_F``: fuselage mass and inertias (the modal
    masses follow); ``M_A``: the absorber mass; ``a1 b1 c1 c2`` or the ceramic's
    ``c33 e33 eps33``: the rhombus units' stack, through
    :func:`piezoavc.uncertainty.material_ratio` where the study perturbs the material).
    Unknown names raise ``ValueError``.

    See Also
    --------
    piezoavc.uncertainty.monte_carlo : the factors.
    harmonic_problem : the perturbed plant's z0 and T.

    Examples
    --------
    >>> from piezoavc import gearbox
    >>> frame, devices = gearbox.perturbed(gearbox.medium_helicopter(), {"K": 1.05})
    >>> round(frame.struts[0].stiffness / gearbox.medium_helicopter().struts[0].stiffness, 12)
    1.05
    """
    from . import uncertainty
    from .mechanism import Mechanism, actuator_force_per_volt, feedback_stiffness
    from .stack import StackConstants

    devices = Devices("hhc") if devices is None else devices
    factors = dict(factors)
    unknown = set(factors) - set(uncertainty.PARAMETERS)
    if unknown:
        raise ValueError(f"factors must name parameters of {uncertainty.PARAMETERS}; got {sorted(unknown)}")
    f = {name: float(factors.get(name, 1.0)) for name in uncertainty.PARAMETERS}
    struts = tuple(
        Strut(s.x, s.y, s.inclination_deg, s.stiffness * f["K"], s.damping * f["C"]) for s in airframe.struts
    )
    frame = airframe.with_(
        struts=struts,
        gearbox_mass=airframe.gearbox_mass * f["M_H"],
        gearbox_inertia=tuple(i * f["M_H"] for i in airframe.gearbox_inertia),
        fuselage_mass=airframe.fuselage_mass * f["M_F"],
        fuselage_inertia=tuple(i * f["M_F"] for i in airframe.fuselage_inertia),
    )
    nominal = _nominal_stack_constants()
    if "a1" in f:
        ratio = np.array([f[name] for name in StackConstants._fields])
    else:
        ratio = np.asarray(uncertainty.material_ratio(**{name: f[name] for name in uncertainty.MATERIAL_PARAMETERS}))
    constants = StackConstants(*(np.array(nominal) * ratio))
    units = replace(
        devices,
        absorber_mass=devices.absorber_mass * f["M_A"],
        feedback=feedback_stiffness(constants, Mechanism()),
        force_per_volt=float(actuator_force_per_volt(constants, Mechanism())),
    )
    return frame, units
