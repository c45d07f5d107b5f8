"""The rhombus amplifying mechanism between hub and fuselage, eqs. (13)-(21), Fig. 7.

Four rigid, pin-jointed links of length ``a`` form the rhombus ABCD. The stack spans
the diagonal BD of length ``b``; A is attached to the hub, C to the fuselage, so the
diagonal AC changes by ``X1 - X2``. Small-motion kinematics give
``u_tip = -tan(Psi) (X1 - X2)`` with ``tan(Psi) = sqrt(4a^2 - b^2) / b`` (13), and
virtual work gives the force on hub and fuselage ``F_S = F_ps tan(Psi)`` (14)-(15).

With the stack constants of :mod:`piezoavc.stack` the sensor and the actuator become
stiffnesses between hub and fuselage:

- sensor (16):   F_S = -F^s (X1 - X2),
- actuator (20): F_A = -F (X1 - X2), F = F_0 + F_1 G with V_pa = G phi_induced (21).

The mechanism as built (:class:`Links`, :class:`Joints`): with ``Mechanism(a, b,
links=..., joints=...)`` the four links have an axial compliance (their own, in series
with that of the joints) and, with flexure hinges, each link end a rotational
stiffness (the notch hinge in series with the link's bending). The rhombus then has
two degrees of freedom for a given ``X1 - X2`` (the stack's elongation is no longer
slaved to it), and :func:`compliant_feedback_stiffness_symbolic` derives F^s, F_0,
F_1 by energy from the exact geometry and condenses the stack's diagonal out.
``links=None`` and ``joints=None`` is the paper's rigid, pin-jointed rhombus: the
closed forms above, unchanged. What the compliant model leaves out is listed in
:func:`compliant_feedback_stiffness_symbolic`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from typing import NamedTuple

from . import _validate
from ._lambdify import derived_function
from .stack import StackConstants

#: Structural steel (ASTM A36) the links are made of by default: Young's modulus (Pa),
#: density (kg/m^3) and yield strength (Pa), from a data sheet of ASTM A36 plate
#: (``astm_a36``); the density is also Gere's (``gere2001``).
STEEL_MODULUS = 200.0e9
STEEL_DENSITY = 7850.0
STEEL_YIELD = 250.0e6


@dataclass(frozen=True)
class Links:
    """The rhombus's four links: rectangular bars of ``width`` x ``thickness`` (m), length ``a``.

    ``thickness`` is the dimension in the plane of the rhombus (the links bend in that
    plane, second moment ``width thickness^3 / 12``), ``width`` the one across it.
    Defaults: 10 x 5 mm bars of structural steel (ASTM A36: E = 200 GPa,
    7850 kg/m^3, yield 250 MPa, ``astm_a36``), the links chapter 11 weighed.

    Parameters
    ----------
    width, thickness : float
        Cross-section, m (> 0).
    modulus : float
        Young's modulus, Pa (> 0).
    density : float
        kg/m^3 (> 0).
    yield_strength : float
        Pa (> 0), for :func:`link_stress`.

    Raises
    ------
    ValueError
        For a non-positive or non-finite value.

    Examples
    --------
    >>> from piezoavc.mechanism import Links
    >>> Links().area
    5e-05

    See also
    --------
    Joints, Mechanism, link_mass, link_stress
    """

    width: float = 10.0e-3
    thickness: float = 5.0e-3
    modulus: float = STEEL_MODULUS
    density: float = STEEL_DENSITY
    yield_strength: float = STEEL_YIELD

    def __post_init__(self):
        for name, unit in (
            ("width", "m"),
            ("thickness", "m"),
            ("modulus", "Pa"),
            ("density", "kg/m^3"),
            ("yield_strength", "Pa"),
        ):
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name), unit))

    #: The rhombus has four links (kept as an attribute for :func:`piezoavc.mechanism.link_mass`).
    n_links = 4

    @property
    def area(self) -> float:
        """Cross-section of one link, m^2."""
        return self.width * self.thickness

    @property
    def second_moment(self) -> float:
        """Second moment of area for bending in the rhombus's plane, ``w t^3 / 12``, m^4."""
        return self.width * self.thickness**3 / 12.0

    @property
    def least_second_moment(self) -> float:
        """The smaller second moment of the section (about its weak axis), m^4, for buckling."""
        return self.area * min(self.width, self.thickness) ** 2 / 12.0

    def axial_stiffness(self, length: float) -> float:
        """``E A / L`` of one link of ``length`` (m), N/m."""
        return self.modulus * self.area / _validate.positive("length", length, "m")


#: Joint kinds of :class:`Joints`.
JOINT_KINDS = ("pin", "flexure")


@dataclass(frozen=True)
class Joints:
    """The rhombus's joints: pins with a radial clearance, or circular notch flexure hinges.

    ``kind="pin"``: one pin of ``pin_diameter`` (m) at each corner through the eyes of
    the two links (and of the stack's end block at B and D), with a radial clearance
    ``radial_clearance`` (m) in each eye. A pin joint is free to rotate: it adds no
    stiffness, and its compliance (pin bending, contact) is not modelled. Its clearance
    is free play (:func:`free_play`): over one load reversal the stack's diagonal moves
    ``8 c_r / cos(Psi)`` before the links take load, the hub-fuselage diagonal
    ``8 c_r / sin(Psi)``. Default ``c_r`` = 6 um: half the largest diametral clearance of an
    H7/g6 running fit on a 6 mm pin, 4-24 um (ISO 286, from memory): the play is then
    48 um at the stack, more than a 10-20 um stroke.

    ``kind="flexure"``: a circular notch hinge (radius ``notch_radius``, neck thickness
    ``neck``, m) at each end of each link, cut in the link's material (modulus of the
    :class:`Links`), across its full width; the corners are rigid blocks. Its
    rotational stiffness and axial compliance are the Euler-Bernoulli integrals over
    the notch (:func:`notch_hinge`; Paros and Weisbord's closed forms, ``paros1965``,
    are their thin-neck limit, checked in the tests).

    Parameters
    ----------
    kind : {"pin", "flexure"}
    radial_clearance : float
        Pins: radial clearance per eye, m (>= 0).
    pin_diameter : float
        Pins: diameter, m (> 0), for the shear and bearing stresses of :func:`joint_stress`.
    notch_radius, neck : float
        Flexures: notch radius and neck thickness, m (> 0); ``neck`` must be below
        the links' thickness (checked by :class:`Mechanism`).

    Raises
    ------
    ValueError
        For an unknown kind or an out-of-range dimension.

    See also
    --------
    Links, Mechanism, notch_hinge, joint_stress, free_play
    """

    kind: str = "pin"
    radial_clearance: float = 6.0e-6
    pin_diameter: float = 6.0e-3
    notch_radius: float = 2.0e-3
    neck: float = 0.5e-3

    def __post_init__(self):
        _validate.choice("kind", self.kind, JOINT_KINDS)
        object.__setattr__(
            self, "radial_clearance", _validate.nonnegative("radial_clearance", self.radial_clearance, "m")
        )
        for name in ("pin_diameter", "notch_radius", "neck"):
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name), "m"))


class NotchHinge(NamedTuple):
    """A circular notch hinge: rotational stiffness (N m/rad) and axial compliance (m/N)."""

    rotational_stiffness: float
    axial_compliance: float


def notch_hinge(modulus: float, width: float, neck: float, radius: float, points: int = 400) -> NotchHinge:
    """Rotational stiffness and axial compliance of a circular notch hinge, Euler-Bernoulli.

    The section's thickness along the notch is ``h(x) = t + 2R - 2 sqrt(R^2 - x^2)``
    for ``-R <= x <= R`` (two opposite circular cuts of radius ``R`` leaving a neck
    ``t``); then ``1/k_theta = int 12 / (E w h^3) dx`` and ``C_x = int 1 / (E w h) dx``.
    Gauss-Legendre quadrature in ``x = R sin(u)`` (smooth integrand), ``points`` nodes.
    For ``t << R`` this tends to Paros and Weisbord's
    ``k_theta = 2 E w t^(5/2) / (9 pi R^(1/2))`` (``paros1965``).

    Parameters
    ----------
    modulus : float
        Pa (> 0).
    width : float
        Hinge width across the rhombus's plane, m (> 0).
    neck, radius : float
        Neck thickness ``t`` and notch radius ``R``, m (> 0).
    points : int
        Quadrature nodes (>= 8).

    Returns
    -------
    NotchHinge
        ``rotational_stiffness`` (N m/rad), ``axial_compliance`` (m/N).

    Raises
    ------
    ValueError
        For non-positive dimensions.

    See Also
    --------
    Joints : the flexure joints whose hinges this gives.
    joint_stress : the stresses in those hinges.

    Examples
    --------
    >>> from piezoavc.mechanism import notch_hinge
    >>> h = notch_hinge(200e9, 10e-3, 0.5e-3, 2e-3)  # steel, 10 mm wide, 0.5 mm neck, R = 2 mm
    >>> round(h.rotational_stiffness, 2)  # N m/rad; Paros-Weisbord's thin-neck form: 17.68
    18.27
    """
    import numpy as np

    E = _validate.positive("modulus", modulus, "Pa")
    w = _validate.positive("width", width, "m")
    t = _validate.positive("neck", neck, "m")
    R = _validate.positive("radius", radius, "m")
    n = _validate.integer_at_least("points", points, 8)
    nodes, weights = _gauss_legendre(n)
    u = nodes * math.pi / 2.0  # x = R sin(u), dx = R cos(u) du
    h = t + 2.0 * R * (1.0 - np.cos(u))
    jac = R * np.cos(u) * math.pi / 2.0
    rotational_compliance = float(np.sum(weights * jac * 12.0 / (E * w * h**3)))
    axial_compliance = float(np.sum(weights * jac / (E * w * h)))
    return NotchHinge(1.0 / rotational_compliance, axial_compliance)


@cache
def _gauss_legendre(points: int):
    import numpy as np

    return np.polynomial.legendre.leggauss(points)


@dataclass(frozen=True)
class Mechanism:
    """Rhombus of links ``a`` (m) with the stack on the diagonal ``b`` (m); requires b < 2a.

    Defaults: the paper's Table 2, a = 58.74 mm, b = 101 mm, rigid pin-jointed links.

    Parameters
    ----------
    a : float
        Link length (pin to pin), m (> 0).
    b : float
        Diagonal BD spanned by the stack, m, ``0 < b < 2a``.
    links : Links or None
        ``None``: rigid links (the paper's model).
    joints : Joints or None
        ``None``: ideal pins (no clearance, no stiffness); with ``links=None`` too, the
        paper's rigid rhombus exactly.

    Raises
    ------
    ValueError
        If ``b >= 2a`` (four links of length ``a`` cannot span it: not a rhombus), for
        non-positive lengths, or for a flexure neck not thinner than the links.

    See also
    --------
    Links, Joints, feedback_stiffness, link_mass, link_stress
    """

    a: float = 58.74e-3
    b: float = 101.0e-3
    links: Links | None = None
    joints: Joints | None = None

    def __post_init__(self):
        a = _validate.positive("a", self.a, "m")
        b = _validate.positive("b", self.b, "m")
        if b >= 2.0 * a:
            raise ValueError(f"b must be < 2a = {2.0 * a:g} m for the rhombus to close (0 < b < 2a), in m; got b={b:g}")
        object.__setattr__(self, "a", a)
        object.__setattr__(self, "b", b)
        if self.links is not None:
            _validate.instance("links", self.links, Links)
        if self.joints is not None:
            _validate.instance("joints", self.joints, Joints)
            if self.joints.kind == "flexure":
                thickness = (self.links or Links()).thickness
                if self.joints.neck >= thickness:
                    raise ValueError(
                        f"joints.neck must be < the links' thickness = {thickness:g} m; got {self.joints.neck:g} m"
                    )
                if 2.0 * self.joints.notch_radius >= a / 2.0:
                    raise ValueError(
                        f"joints.notch_radius must be < a/4 = {a / 4.0:g} m (two notches per link); "
                        f"got {self.joints.notch_radius:g} m"
                    )

    @property
    def tan_psi(self) -> float:
        """Amplification ``tan(Psi)`` of eq. (13) (dimensionless), the geometric one."""
        return float(_tan_psi_numeric()(self.a, self.b))

    @property
    def height(self) -> float:
        """Length of the hub-fuselage diagonal AC in m."""
        return float(_height_numeric()(self.a, self.b))

    @property
    def rigid(self) -> bool:
        """True for the paper's rigid, ideally pin-jointed rhombus (``links`` and ``joints`` None)."""
        return self.links is None and self.joints is None

    @property
    def link_compliance(self) -> float:
        """Axial compliance of one link with its two joints, m/N (0 for rigid links and pins).

        ``a / (E A)`` of the bar (over its full length ``a``: the notches are counted
        as bar too, slightly stiff-side) plus, for flexures, the two notches' axial compliance.
        """
        compliance = 0.0
        if self.links is not None:
            compliance += 1.0 / self.links.axial_stiffness(self.a)
        if self.joints is not None and self.joints.kind == "flexure":
            compliance += 2.0 * self._hinge().axial_compliance
        return compliance

    @property
    def joint_rotational_stiffness(self) -> float:
        """Rotational stiffness (N m/rad) at each of the eight link ends (0 for pins).

        A flexure's notch in series with the link's own bending: a link whose two
        ends turn by the same angle against equal hinge moments is bent in an S, each
        end turning ``M a / (6 E I)`` relative to its chord (rigid links: no bending).
        """
        if self.joints is None or self.joints.kind == "pin":
            return 0.0
        compliance = 1.0 / self._hinge().rotational_stiffness
        if self.links is not None:
            compliance += self.a / (6.0 * self.links.modulus * self.links.second_moment)
        return 1.0 / compliance

    def _hinge(self) -> NotchHinge:
        links = self.links or Links()
        return notch_hinge(links.modulus, links.width, self.joints.neck, self.joints.notch_radius)


class FeedbackStiffness(NamedTuple):
    """Stiffnesses the sensor and actuator add between hub and fuselage, N/m.

    ``Fs`` is the sensor's F^s (16); the actuator's is ``F0 + F1 * G`` (20). The total
    ``Fs + F0 + F1 * G`` is the paper's F-tilde.
    """

    Fs: float
    F0: float
    F1: float

    def total(self, gain):
        """F-tilde = F^s + F_0 + F_1 G in N/m for the complex gain ``G`` (V/V)."""
        return self.Fs + self.F0 + self.F1 * gain


def mechanism_symbols():
    import sympy as sp

    return sp.symbols("a b", positive=True)


@cache
def kinematics_symbolic():
    """``(tan_psi, height)`` of the rhombus from its geometry.

    The half-diagonals ``h = AC/2`` and ``w = BD/2`` satisfy ``h^2 + w^2 = a^2``.
    Differentiating at constant ``a`` gives ``d(BD) = -(h/w) d(AC)``; the amplification
    is ``tan(Psi) = h/w``.
    """
    import sympy as sp

    a, b = mechanism_symbols()
    height = sp.Symbol("H", positive=True)  # AC
    closure = sp.Eq((height / 2) ** 2 + (b / 2) ** 2, a**2)
    (height_of_b,) = sp.solve(closure, height)  # H > 0 leaves one root
    # Differentiate the closure along a motion with a fixed: dH/db, then d(BD)/d(AC).
    dH_db = sp.idiff(closure.lhs - closure.rhs, height, b)
    dBD_dAC = sp.simplify((1 / dH_db).subs(height, height_of_b))
    tan_psi = sp.simplify(-dBD_dAC)
    return tan_psi, height_of_b


@cache
def force_relation_symbolic():
    """Force on the hub per unit stack tension, ``F_hub / T``, by virtual work, eqs. (14)-(15).

    The massless, pin-jointed rhombus has one degree of freedom, the diagonal
    ``AC = H``; the stack's diagonal follows from the closure,
    ``BD(H) = 2 sqrt(a^2 - H^2/4)``. For a virtual change ``dH`` the work of the
    load ``P`` that the hub applies along AC and that of the stack tension ``T``
    (which pulls B and D together, so its work on the rhombus is ``-T d(BD)``)
    vanish together: ``P dH - T (dBD/dH) dH = 0``. The rhombus pushes back on the hub
    with ``F_hub = -P``. Evaluated at ``H = sqrt(4a^2 - b^2)``, the ratio is a function
    of ``a, b``; it equals ``tan(Psi)`` of :func:`kinematics_symbolic`, which
    :func:`feedback_stiffness_symbolic` checks before using it.
    """
    import sympy as sp

    a, b = mechanism_symbols()
    H, T, P = sp.symbols("H T P", positive=True)
    diagonal = 2 * sp.sqrt(a**2 - H**2 / 4)
    virtual_work = P - T * sp.diff(diagonal, H)  # coefficient of dH
    (load,) = sp.solve(sp.Eq(virtual_work, 0), P)
    height = kinematics_symbolic()[1]
    return sp.simplify((-load / T).subs(H, height))


@cache
def feedback_stiffness_symbolic():
    """Closed forms of ``(F^s, F_0, F_1)`` and of ``phi_induced / (X1 - X2)``.

    Uses ``u_tip = -tan(Psi) (X1 - X2)`` (13) and the force on the hub per unit stack
    tension derived by virtual work (:func:`force_relation_symbolic`, (14)-(15)),
    which must equal ``tan(Psi)``. Then the sensor law (10)-(11), the actuator law
    (12) and the feedback ``V_pa = G phi_induced`` (21).
    """
    import sympy as sp

    amplification = sp.simplify(force_relation_symbolic() / kinematics_symbolic()[0])
    if amplification != 1:  # the force relation and the kinematics come from one rhombus
        raise AssertionError(f"virtual work gives F_hub / T = {amplification} tan(Psi)")

    a1, b1, c1, c2 = sp.symbols("a1 b1 c1 c2", real=True)
    tan_psi = sp.Symbol("tan_Psi", positive=True)
    delta, G, F_pa, V = sp.symbols("Delta G F_pa V_pa")  # Delta = X1 - X2
    u_tip = -tan_psi * delta

    F_ps = u_tip / a1  # sensor load from (10)
    phi_induced = b1 * F_ps  # (11) -> (17)
    F_S = F_ps * amplification * tan_psi  # (14), amplification = 1 by virtual work
    Fs = sp.simplify(-F_S / delta)  # (16)

    actuator_load = sp.solve(sp.Eq(u_tip, c1 * F_pa + c2 * V), F_pa)[0]  # (12), (18)
    F_A = (actuator_load * amplification * tan_psi).subs(V, G * phi_induced)  # (15), (19), (21)
    F = sp.expand(sp.simplify(-F_A / delta))  # (20)
    F0 = sp.simplify(F.subs(G, 0))
    F1 = sp.simplify(sp.diff(F, G))
    return {
        "Fs": Fs,
        "F0": F0,
        "F1": F1,
        "potential_per_displacement": sp.simplify(phi_induced / delta),
        "symbols": (a1, b1, c1, c2, tan_psi),
    }


@derived_function(modules="math")
def _tan_psi_numeric():
    return mechanism_symbols(), kinematics_symbolic()[0]


@derived_function(modules="math")
def _height_numeric():
    return mechanism_symbols(), kinematics_symbolic()[1]


@derived_function(modules="math")
def _feedback_numeric():
    forms = feedback_stiffness_symbolic()
    expressions = [forms["Fs"], forms["F0"], forms["F1"], forms["potential_per_displacement"]]
    return forms["symbols"], expressions


def _checked_constants(constants) -> StackConstants:
    if not isinstance(constants, StackConstants):
        if not isinstance(constants, (tuple, list)) or len(constants) != 4:
            raise _validate.ParameterTypeError(
                f"constants must be a piezoavc.StackConstants (or four numbers a1, b1, c1, c2); "
                f"got {_validate.show(constants)} of type {type(constants).__name__}"
            )
        constants = StackConstants(*constants)
    units = {"a1": "m/N", "b1": "V/N", "c1": "m/N", "c2": "m/V"}
    for name, value in zip(StackConstants._fields, constants):
        _validate.finite(name, value, units[name])
    if constants.a1 <= 0.0 or constants.c1 <= 0.0:
        raise ValueError(
            f"a1 and c1 must be compliances > 0, in m/N; got a1={_validate.show(constants.a1)}, "
            f"c1={_validate.show(constants.c1)}"
        )
    return constants


def feedback_stiffness(constants: StackConstants, mechanism: Mechanism = Mechanism()) -> FeedbackStiffness:
    """``(F^s, F_0, F_1)`` in N/m for stack ``constants`` in ``mechanism``, eqs. (16), (20).

    Parameters
    ----------
    constants : StackConstants or sequence of 4 float
        ``a1`` (m/N, > 0), ``b1`` (V/N), ``c1`` (m/N, > 0), ``c2`` (m/V).
    mechanism : Mechanism
        The rhombus (the paper's Table 2 by default).

    Returns
    -------
    FeedbackStiffness
        Rigid mechanism: ``F^s = tan^2(Psi)/a1``, ``F_0 = tan^2(Psi)/c1``,
        ``F_1 = -tan^2(Psi) b1 c2/(a1 c1)``, all in N/m, from the closed forms of
        :func:`feedback_stiffness_symbolic`. With ``links`` or ``joints``: the compliant
        rhombus of :func:`compliant_feedback_stiffness_symbolic` (links' and joints'
        compliance in series with the stack, hinges' rotational stiffness in parallel).

    Raises
    ------
    ValueError
        For non-finite constants or non-positive compliances.
    TypeError
        If ``constants`` or ``mechanism`` is of the wrong type.

    See Also
    --------
    feedback_stiffness_symbolic : the closed forms evaluated here.
    compliant_response : the compliant rhombus's full set of coefficients.
    feedback_stiffness_sweep : the same along a sweep of the diagonal ``b``.

    Examples
    --------
    >>> import piezoavc
    >>> round(piezoavc.feedback_stiffness(piezoavc.stack_constants()).Fs)
    846160
    """
    constants = _checked_constants(constants)
    _validate.instance("mechanism", mechanism, Mechanism)
    if not mechanism.rigid:
        response = compliant_response(constants, mechanism)
        return FeedbackStiffness(response.Fs, response.F0, response.F1)
    Fs, F0, F1, _ = _feedback_numeric()(*constants, mechanism.tan_psi)
    return FeedbackStiffness(float(Fs), float(F0), float(F1))


def induced_potential_per_displacement(constants: StackConstants, mechanism: Mechanism = Mechanism()) -> float:
    """``phi_induced / (X1 - X2)`` in V/m, eq. (17).

    See Also
    --------
    feedback_stiffness : the stiffnesses of the same eqs. (16)-(20).
    actuator_force_per_volt : the actuator's force per volt.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.mechanism import induced_potential_per_displacement
    >>> round(induced_potential_per_displacement(piezoavc.stack_constants()) / 1e6, 3)  # MV/m
    -11.252
    """
    constants = _checked_constants(constants)
    _validate.instance("mechanism", mechanism, Mechanism)
    if not mechanism.rigid:
        return compliant_response(constants, mechanism).potential_per_displacement
    return float(_feedback_numeric()(*constants, mechanism.tan_psi)[3])


@cache
def actuator_force_symbolic():
    """Force on the hub of the actuator stack driven by a voltage, eqs. (12)-(15).

    With the tip held by the rhombus, ``u_tip = -tan(Psi) (X1 - X2)`` (13), the
    actuator law ``u_tip = c1 F_pa + c2 V_pa`` (12) gives the stack load, and the
    rhombus the force on the hub ``F_A = F_pa tan(Psi)`` (15), an affine function of
    ``Delta = X1 - X2`` and ``V_pa``::

        F_A = -F_0 Delta + f_V V_pa .

    Returns ``{"F0": ..., "force_per_volt": f_V, "symbols": (c1, c2, tan_Psi)}``;
    ``F0`` is the same stiffness as in :func:`feedback_stiffness_symbolic`.
    """
    import sympy as sp

    c1, c2 = sp.symbols("c1 c2", real=True)
    tan_psi = sp.Symbol("tan_Psi", positive=True)
    delta, F_pa, V = sp.symbols("Delta F_pa V_pa")
    actuator_load = sp.solve(sp.Eq(-tan_psi * delta, c1 * F_pa + c2 * V), F_pa)[0]
    # (15): force on the hub per unit stack load, by virtual work (force_relation_symbolic)
    amplification = sp.simplify(force_relation_symbolic() / kinematics_symbolic()[0])
    F_A = sp.expand(actuator_load * amplification * tan_psi)
    return {
        "F0": sp.simplify(-sp.diff(F_A, delta)),
        "force_per_volt": sp.simplify(sp.diff(F_A, V)),
        "symbols": (c1, c2, tan_psi),
    }


@derived_function(modules="math")
def _actuator_force_numeric():
    forms = actuator_force_symbolic()
    return forms["symbols"], forms["force_per_volt"]


def actuator_force_per_volt(constants: StackConstants, mechanism: Mechanism = Mechanism()) -> float:
    """``f_V = dF_A / dV_pa`` in N/V: force on the hub per volt on every actuator layer.

    ``f_V = -c2 tan(Psi) / c1`` (:func:`actuator_force_symbolic`); the fuselage gets
    ``-f_V V_pa``. Positive for the paper's stack (c2 < 0): a positive voltage
    shortens the stack on the diagonal BD and pushes hub and fuselage apart.

    See Also
    --------
    actuator_force_symbolic : the derivation of ``f_V``.
    feedback_stiffness : the feedback stiffnesses of the same rhombus.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.mechanism import Mechanism, actuator_force_per_volt
    >>> c = piezoavc.stack_constants()
    >>> round(actuator_force_per_volt(c), 4)  # N/V
    0.0197
    >>> round(-c.c2 * Mechanism().tan_psi / c.c1, 4)  # the closed form
    0.0197
    """
    constants = _checked_constants(constants)
    _validate.instance("mechanism", mechanism, Mechanism)
    if not mechanism.rigid:
        return compliant_response(constants, mechanism).force_per_volt
    return float(_actuator_force_numeric()(constants.c1, constants.c2, mechanism.tan_psi))


# ------------------------------------------------------------------ the mechanism as built


def compliant_symbols():
    """``(f_l, k_r)``: axial compliance of one link with its joints (m/N) and the
    rotational stiffness at each of the eight link ends (N m/rad)."""
    import sympy as sp

    return sp.symbols("f_l k_r", nonnegative=True)


@cache
def link_kinematics_symbolic():
    """First-order change of a link's length and angle for changes of the diagonals.

    A link joins the half-diagonals ``AC/2`` and ``BD/2`` at right angles, so its length
    is ``l = sqrt((AC/2)^2 + (BD/2)^2)`` and its angle from BD is
    ``psi = atan(AC / BD)``. For ``d(AC) = Delta``, ``d(BD) = e`` about the rhombus
    ``(a, b)``, returns ``(dl, dpsi)`` as linear forms in ``Delta, e`` and the symbols
    ``(Delta, e)``. Rigid links (``dl = 0``) give back ``e = -tan(Psi) Delta`` (13).
    """
    import sympy as sp

    a, b = mechanism_symbols()
    H, B, delta, e = sp.symbols("H B Delta e", real=True)
    length = sp.sqrt((H / 2) ** 2 + (B / 2) ** 2)
    angle = sp.atan(H / B)
    at = {H: kinematics_symbolic()[1], B: b}
    dl = (sp.diff(length, H) * delta + sp.diff(length, B) * e).subs(at)
    dpsi = (sp.diff(angle, H) * delta + sp.diff(angle, B) * e).subs(at)
    return sp.simplify(dl), sp.simplify(dpsi), (delta, e)


@cache
def compliant_feedback_stiffness_symbolic():
    """``(F^s, F_0, F_1)`` and the stack's load of the compliant rhombus, by energy.

    For ``d(AC) = Delta`` imposed by hub and fuselage, the stack's diagonal ``e`` is a
    second degree of freedom. With the link kinematics of
    :func:`link_kinematics_symbolic`, each of the four links carries the tension
    ``N = dl / f_l`` (written as the compatibility ``dl = f_l N``, so that rigid links
    are ``f_l = 0``), and each of the eight link ends a moment ``k_r dpsi``. The
    stack has the law ``e = c T + d V`` (sensor (10): ``c = a1, d = 0``; actuator
    (12): ``c = c1, d = c2``). Stationarity of the total potential in ``e`` gives
    ``4 N dl_e + 8 k_r dpsi dpsi_e + T = 0``, and the load the hub applies along AC is
    ``P = 4 N dl_Delta + 8 k_r dpsi dpsi_Delta``; the device pushes back with
    ``F_hub = -P``. Then, as in :func:`feedback_stiffness_symbolic`,
    ``F^s = P_sensor / Delta``, ``phi = b1 T_sensor`` (11), ``F_0 = P_actuator / Delta``
    at ``V = 0``, ``f_V = dF_hub / dV`` and ``F_1 = -f_V phi / Delta`` (21).

    ``f_l = k_r = 0`` is the rigid, pin-jointed rhombus (the tests check the closed
    forms of :func:`feedback_stiffness_symbolic`). Left out: the links' mass and
    inertia (their first bending mode must stay well above the forcing), geometric
    stiffness of a loaded link (small while the link force is far below its Euler load,
    :func:`link_stress`), shear deformation of the links, the joints' compliance other
    than the notch hinges' (pin bending and contact: pins are rigid here), and the
    clearance of pins (:func:`free_play`, a non-linearity, not a stiffness).

    Returns
    -------
    dict
        ``Fs, F0, F1`` (N/m), ``potential_per_displacement`` (V/m),
        ``force_per_volt`` (N/V), ``sensor_load_per_displacement`` and
        ``actuator_load_per_displacement`` (stack tension per ``X1 - X2``, N/m, at
        ``V = 0``), ``actuator_load_per_volt`` (N/V at ``Delta = 0``),
        ``stroke_per_free_stroke`` (``Delta / (c2 V)`` with no load along AC: the
        displacement amplification, ``-1/tan(Psi)`` when rigid), and ``symbols``
        ``(a1, b1, c1, c2, a, b, f_l, k_r)``.
    """
    import sympy as sp

    a, b = mechanism_symbols()
    f_l, k_r = compliant_symbols()
    a1, b1, c1, c2 = sp.symbols("a1 b1 c1 c2", real=True)
    dl, dpsi, (delta, e) = link_kinematics_symbolic()
    # The rational algebra is done with the height AC as a symbol (fast, exact), and
    # AC = sqrt(4a^2 - b^2) put back at the end.
    H = sp.Symbol("H_AC", positive=True)
    height = kinematics_symbolic()[1]
    dl, dpsi = (sp.cancel(x.subs(height, H)) for x in (dl, dpsi))
    N, T, V = sp.symbols("N T V_pa", real=True)

    def solve(compliance, coupling):
        equations = [
            dl - f_l * N,
            4 * N * sp.diff(dl, e) + 8 * k_r * dpsi * sp.diff(dpsi, e) + T,
            e - compliance * T - coupling * V,
        ]
        matrix, rhs = sp.linear_eq_to_matrix(equations, (e, N, T))
        solution = dict(zip((e, N, T), (sp.cancel(x) for x in matrix.LUsolve(rhs))))
        load = (4 * N * sp.diff(dl, delta) + 8 * k_r * dpsi * sp.diff(dpsi, delta)).subs(solution)
        return sp.cancel(load), solution[T]

    def done(expression):
        return sp.factor(sp.cancel(expression).subs(H, height))

    sensor_load, sensor_T = solve(a1, 0)
    actuator_load, actuator_T = solve(c1, c2)
    Fs = sp.diff(sensor_load, delta)
    sensor_T_per = sp.diff(sensor_T, delta)
    potential = b1 * sensor_T_per
    F0 = sp.diff(actuator_load, delta).subs(V, 0)
    force_per_volt = -sp.diff(actuator_load, V)
    F1 = -force_per_volt * potential
    # Unloaded along AC: P = F0 Delta - f_V V = 0, Delta per volt over the free stroke c2 per volt.
    stroke = force_per_volt / F0 / c2
    return {
        "Fs": done(Fs),
        "F0": done(F0),
        "F1": done(F1),
        "potential_per_displacement": done(potential),
        "force_per_volt": done(force_per_volt),
        "sensor_load_per_displacement": done(sensor_T_per),
        "actuator_load_per_displacement": done(sp.diff(actuator_T, delta).subs(V, 0)),
        "actuator_load_per_volt": done(sp.diff(actuator_T, V).subs(delta, 0)),
        "stroke_per_free_stroke": done(stroke),
        "symbols": (a1, b1, c1, c2, a, b, f_l, k_r),
    }


_COMPLIANT_OUTPUTS = (
    "Fs",
    "F0",
    "F1",
    "potential_per_displacement",
    "force_per_volt",
    "sensor_load_per_displacement",
    "actuator_load_per_displacement",
    "actuator_load_per_volt",
    "stroke_per_free_stroke",
)


@derived_function(modules="numpy")
def _compliant_numeric():
    forms = compliant_feedback_stiffness_symbolic()
    return forms["symbols"], [forms[name] for name in _COMPLIANT_OUTPUTS]


class CompliantResponse(NamedTuple):
    """The compliant rhombus's stiffnesses and loads, SI (see :func:`compliant_response`)."""

    Fs: float
    F0: float
    F1: float
    potential_per_displacement: float
    force_per_volt: float
    sensor_load_per_displacement: float
    actuator_load_per_displacement: float
    actuator_load_per_volt: float
    stroke_per_free_stroke: float


def compliant_response(constants, mechanism: Mechanism) -> CompliantResponse:
    """Everything :func:`compliant_feedback_stiffness_symbolic` derives, for one mechanism.

    Parameters
    ----------
    constants : StackConstants or sequence of 4 float
        ``a1`` (m/N), ``b1`` (V/N), ``c1`` (m/N), ``c2`` (m/V).
    mechanism : Mechanism
        Any mechanism; a rigid one gives the rigid closed forms (``f_l = k_r = 0``).

    Returns
    -------
    CompliantResponse
        ``Fs, F0, F1`` (N/m), ``potential_per_displacement`` (V/m), ``force_per_volt``
        (N/V), ``sensor_load_per_displacement``, ``actuator_load_per_displacement``
        (N/m), ``actuator_load_per_volt`` (N/V), ``stroke_per_free_stroke`` (1).

    See Also
    --------
    compliant_feedback_stiffness_symbolic : the derivation evaluated here.
    feedback_stiffness : the three stiffnesses alone.
    displacement_amplification : the stroke amplification it implies.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.mechanism import Links, Mechanism, compliant_response
    >>> r = compliant_response(piezoavc.stack_constants(), Mechanism(links=Links()))
    >>> round(r.Fs)
    830341
    """
    constants = _checked_constants(constants)
    _validate.instance("mechanism", mechanism, Mechanism)
    values = _compliant_numeric()(
        *constants, mechanism.a, mechanism.b, mechanism.link_compliance, mechanism.joint_rotational_stiffness
    )
    return CompliantResponse(*(float(v) for v in values))


def displacement_amplification(constants, mechanism: Mechanism = Mechanism()) -> float:
    """Hub-fuselage displacement per free stack elongation, unloaded along AC (dimensionless).

    ``|Delta / (c2 V)|`` with no load between hub and fuselage: ``1/tan(Psi)`` for the
    rigid rhombus (13); less with compliant links, since the stack then also stretches
    the links and the hinges resist the rhombus's rotation.

    See Also
    --------
    compliant_response : the coefficients it is taken from.
    link_stiffness_along_ac : the links' stiffness that lowers it.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.mechanism import Mechanism, displacement_amplification
    >>> round(displacement_amplification(piezoavc.stack_constants()), 4)  # rigid Table 2 rhombus
    1.6832
    >>> round(1 / Mechanism().tan_psi, 4)
    1.6832
    """
    return abs(compliant_response(constants, mechanism).stroke_per_free_stroke)


def link_mass(mechanism: Mechanism) -> float:
    """Mass (kg) of the four links of ``mechanism``: ``4 a w t rho``.

    A rigid mechanism (``links=None``) is weighed with the default :class:`Links`
    (10 x 5 mm steel), as chapter 11 does. Pins, eyes, corner blocks and the notches'
    removed material are not counted.

    See Also
    --------
    Links : the links' cross-section and density.
    link_stress : the load the links carry.

    Examples
    --------
    >>> from piezoavc.mechanism import Mechanism, link_mass
    >>> round(link_mass(Mechanism()), 4)  # kg: 4 x 58.74 mm x 10 mm x 5 mm of steel
    0.0922
    """
    _validate.instance("mechanism", mechanism, Mechanism)
    links = mechanism.links or Links()
    return 4.0 * mechanism.a * links.area * links.density


class LinkStress(NamedTuple):
    """Load in one link for a hub-fuselage load (SI): see :func:`link_stress`."""

    axial_force: float
    stress: float
    yield_ratio: float
    buckling_load: float
    buckling_ratio: float


def link_stress(mechanism: Mechanism, force: float) -> LinkStress:
    """Axial force, stress and Euler buckling check of a link for a load along AC.

    Statics of the pin-jointed rhombus: a load ``P`` (N) pulling A and C apart puts
    each link in tension ``N = P / (2 sin(Psi))`` and the stack in compression
    ``P / tan(Psi)`` (a near-flat rhombus multiplies both). Flexure hinges carry a
    share of ``P`` by their moments, neglected here (on the safe side).

    Parameters
    ----------
    mechanism : Mechanism
        Its ``links`` (default :class:`Links` when ``None``).
    force : float
        Load along AC, N (positive pulls hub and fuselage apart; negative pushes
        them together and compresses the links).

    Returns
    -------
    LinkStress
        ``axial_force`` N (tension > 0), ``stress`` Pa (signed), ``yield_ratio``
        ``|stress| / yield_strength``, ``buckling_load`` ``pi^2 E I_min / a^2`` (N,
        pinned ends, the weak axis), ``buckling_ratio`` (compression over the Euler load,
        0 in tension; >= 1 buckles).

    See Also
    --------
    joint_stress : the stresses in the joints for the same load.
    link_mass : the mass of the same links.

    Examples
    --------
    >>> from piezoavc.mechanism import Mechanism, link_stress
    >>> round(link_stress(Mechanism(), 1000.0).axial_force, 1)
    978.9
    """
    _validate.instance("mechanism", mechanism, Mechanism)
    P = _validate.finite("force", force, "N")
    links = mechanism.links or Links()
    sin_psi = mechanism.height / (2.0 * mechanism.a)
    N = P / (2.0 * sin_psi)
    stress = N / links.area
    euler = math.pi**2 * links.modulus * links.least_second_moment / mechanism.a**2
    return LinkStress(N, stress, abs(stress) / links.yield_strength, euler, max(-N, 0.0) / euler)


class JointStress(NamedTuple):
    """Stresses in a joint (Pa): see :func:`joint_stress`."""

    kind: str
    shear: float
    bearing: float
    neck_axial: float
    neck_bending: float
    peak: float
    yield_ratio: float


def joint_stress(mechanism: Mechanism, force: float, displacement: float = 0.0) -> JointStress:
    """Stresses in the joints for a load ``force`` (N) along AC and a change ``displacement`` (m) of AC.

    Pins (double shear, the link's eye between two plates): shear ``|N| / (2 pi d^2/4)``,
    bearing ``|N| / (d w)``, with the link force ``N`` of :func:`link_stress`. Flexures:
    the neck's axial stress ``|N| / (w t)`` plus its bending stress ``6 M / (w t^2)`` with
    ``M = k_r dpsi`` and the hinge rotation ``dpsi = Delta / (2 a cos(Psi))`` of the
    rhombus (rigid kinematics); no stress concentration factor. ``peak`` is the larger
    of shear and bearing (pins) or the sum (flexures); ``yield_ratio`` is ``peak`` over
    the links' yield strength (shear compared with yield, on the unsafe side by the
    factor between yield in shear and in tension, about 0.58, von Mises).

    Raises
    ------
    ValueError
        Unless ``mechanism.joints`` is given (the paper's ideal pins carry no stress model).

    See Also
    --------
    link_stress : the link force it starts from.
    notch_hinge : the flexure hinges' stiffness.
    free_play : the pins' clearance.

    Examples
    --------
    >>> from piezoavc.mechanism import Joints, Mechanism, joint_stress
    >>> s = joint_stress(Mechanism(joints=Joints()), 1000.0)  # 6 mm pins, 1 kN along AC
    >>> s.kind, round(s.shear / 1e6, 2)  # MPa: 978.9 N / (2 pi (3 mm)^2)
    ('pin', 17.31)
    """
    _validate.instance("mechanism", mechanism, Mechanism)
    if mechanism.joints is None:
        raise ValueError("mechanism.joints must be a piezoavc.mechanism.Joints for joint_stress; got None")
    links = mechanism.links or Links()
    joints = mechanism.joints
    delta = _validate.finite("displacement", displacement, "m")
    N = abs(link_stress(mechanism, force).axial_force)
    if joints.kind == "pin":
        shear = N / (2.0 * math.pi * joints.pin_diameter**2 / 4.0)
        bearing = N / (joints.pin_diameter * links.width)
        peak = max(shear, bearing)
        return JointStress("pin", shear, bearing, 0.0, 0.0, peak, peak / links.yield_strength)
    cos_psi = mechanism.b / (2.0 * mechanism.a)
    rotation = abs(delta) / (2.0 * mechanism.a * cos_psi)
    moment = mechanism.joint_rotational_stiffness * rotation
    axial = N / (links.width * joints.neck)
    bending = 6.0 * moment / (links.width * joints.neck**2)
    peak = axial + bending
    return JointStress("flexure", 0.0, 0.0, axial, bending, peak, peak / links.yield_strength)


class FreePlay(NamedTuple):
    """Free play of pin clearances (m): along the stack's diagonal BD and the hub-fuselage AC."""

    stack_diagonal: float
    hub_fuselage: float


def free_play(mechanism: Mechanism) -> FreePlay:
    """Lost motion of the pins' clearance over one load reversal, m.

    Each link has two eyes, each of radial clearance ``c_r``: on reversal of its force
    a link's pin-to-pin length jumps by ``4 c_r``. All four links together: with AC
    held, BD moves ``2 (4 c_r) / cos(Psi)`` before a link takes load (the stack's stroke
    lost), and with BD held AC moves ``2 (4 c_r) / sin(Psi)`` (the hub and fuselage
    free to rattle). Zero for flexures and for ``joints=None``.

    See Also
    --------
    Joints : the pins' radial clearance.
    joint_stress : the stresses in the same pins.

    Examples
    --------
    >>> from piezoavc.mechanism import Joints, Mechanism, free_play
    >>> play = free_play(Mechanism(joints=Joints()))  # c_r = 6 um
    >>> round(play.stack_diagonal * 1e6, 1)  # um: 8 c_r / cos(Psi)
    55.8
    """
    _validate.instance("mechanism", mechanism, Mechanism)
    joints = mechanism.joints
    if joints is None or joints.kind != "pin":
        return FreePlay(0.0, 0.0)
    jump = 4.0 * joints.radial_clearance
    cos_psi = mechanism.b / (2.0 * mechanism.a)
    sin_psi = mechanism.height / (2.0 * mechanism.a)
    return FreePlay(2.0 * jump / cos_psi, 2.0 * jump / sin_psi)


def link_stiffness_along_ac(mechanism: Mechanism) -> float:
    """Stiffness (N/m) of the four links alone seen between A and C with BD held, ``k_l sin^2(Psi)``.

    In series with the stack's ``tan^2(Psi)/c`` (the rigid F_0 or F^s) when the joints
    are pins: the check of issue 15 (10 x 5 mm steel links against the stack).
    ``inf`` for rigid links.

    See Also
    --------
    Links : the links' cross-section and modulus.
    feedback_stiffness : the stack's stiffness it is in series with.

    Examples
    --------
    >>> from piezoavc.mechanism import Links, Mechanism, link_stiffness_along_ac
    >>> round(link_stiffness_along_ac(Mechanism(links=Links())) / 1e6, 1)  # MN/m
    44.4
    """
    _validate.instance("mechanism", mechanism, Mechanism)
    compliance = mechanism.link_compliance
    sin2 = (mechanism.height / (2.0 * mechanism.a)) ** 2
    return math.inf if compliance == 0.0 else sin2 / compliance


def feedback_stiffness_sweep(constants: StackConstants, a: float, b_values) -> dict:
    """``tan(Psi)`` and ``F^s, F_0, F_1`` of the rhombus with links ``a`` for each diagonal ``b``.

    Eqs. (13), (16), (20) evaluated along a sweep of the mounting diagonal.

    Parameters
    ----------
    constants : StackConstants
        Stack constants ``(a1, b1, c1, c2)`` (m/N, V/N, m/N, m/V), held fixed.
    a : float
        Link length, m (> 0).
    b_values : array_like
        Diagonals, m; each must satisfy 0 < b < 2a.

    Returns
    -------
    dict
        ``b`` (m), ``tan_psi`` (1), ``Fs``, ``F0``, ``F1`` (N/m), arrays of the length of ``b_values``.

    Raises
    ------
    ValueError
        For an impossible rhombus (from :class:`Mechanism`) or non-physical constants.

    See Also
    --------
    feedback_stiffness : one diagonal at a time.
    Mechanism : the rhombus each ``b`` builds.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.mechanism import Mechanism, feedback_stiffness_sweep
    >>> m = Mechanism()
    >>> sweep = feedback_stiffness_sweep(piezoavc.stack_constants(), m.a, [m.b])
    >>> round(float(sweep["Fs"][0]))  # N/m, as feedback_stiffness at Table 2
    846160
    """
    import numpy as np

    mechanisms = [Mechanism(a, float(b)) for b in np.atleast_1d(b_values)]
    stiffness = np.array([feedback_stiffness(constants, m) for m in mechanisms]).reshape(-1, 3)
    return {
        "b": np.array([m.b for m in mechanisms]),
        "tan_psi": np.array([m.tan_psi for m in mechanisms]),
        **{name: stiffness[:, i] for i, name in enumerate(FeedbackStiffness._fields)},
    }


__all__ = [
    "CompliantResponse",
    "FeedbackStiffness",
    "FreePlay",
    "JOINT_KINDS",
    "JointStress",
    "Joints",
    "LinkStress",
    "Links",
    "Mechanism",
    "NotchHinge",
    "STEEL_DENSITY",
    "STEEL_MODULUS",
    "STEEL_YIELD",
    "actuator_force_per_volt",
    "actuator_force_symbolic",
    "compliant_feedback_stiffness_symbolic",
    "compliant_response",
    "compliant_symbols",
    "displacement_amplification",
    "feedback_stiffness",
    "feedback_stiffness_sweep",
    "feedback_stiffness_symbolic",
    "force_relation_symbolic",
    "free_play",
    "induced_potential_per_displacement",
    "joint_stress",
    "kinematics_symbolic",
    "link_kinematics_symbolic",
    "link_mass",
    "link_stiffness_along_ac",
    "link_stress",
    "mechanism_symbols",
    "notch_hinge",
]
