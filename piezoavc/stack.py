"""The layered piezo stack, its static condensation and its constants, eqs. (9)-(12).

One end of the stack (z = 0) is fixed, the axial load acts on the other (tension
positive). In every piezo layer the lower face is grounded; the upper face is either
open (sensing: no free charge) or held at the actuation voltage ``V_pa`` (actuation).

Sensing (10)-(11):   u_tip = a1 F_ps,          phi_induced = b1 F_ps
Actuation (12):      u_tip = c1 F_pa + c2 V_pa

Each layer is condensed to its end nodes (:func:`condensed_piezo_layer`); the layers
then act in series, so the constants are sums over the layers
(:func:`stack_constants_symbolic`). :mod:`piezoavc.fem` checks these closed forms
against a full finite-element assembly of the whole stack.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from functools import cache
from typing import NamedTuple

from . import _validate
from ._lambdify import derived_function
from .material import PZT5H, Material, material_symbols, material_values, reduced_law_symbolic

#: The kinds of layer of the paper's alternating stack.
LAYER_KINDS = ("metal", "piezo")
#: Cross-sections of a stack ("annular": a ring stack, outer ``diameter``, bore ``inner_diameter``).
SECTIONS = ("round", "square", "rectangular", "annular")
#: The two constructions: a co-fired stack (ceramic layers sintered with their internal
#: electrodes, no glue) or a glued one (discs with their own electrodes, bonded).
CONSTRUCTIONS = ("glued", "co-fired")
#: Every kind of layer of :meth:`Stack.layers`, from the z = 0 end.
ALL_LAYER_KINDS = ("cap", "bond", "electrode", "metal", "piezo")

#: Defaults of the passive layers (typical values, from memory, marked as such):
#: fired silver electrodes, E about 71 GPa and 10490 kg/m^3 (pure silver); epoxy bond,
#: E about 3 GPa and 1200 kg/m^3. They matter only when a thickness is set.
ELECTRODE_DEFAULTS = (71.0e9, 10490.0)
BOND_DEFAULTS = (3.0e9, 1200.0)


class Layer(NamedTuple):
    """One layer of a stack: its kind (:data:`ALL_LAYER_KINDS`), thickness (m), axial
    modulus at short circuit (Pa; a piezo layer's is its reduced ``cbar``) and density
    (kg/m^3, None if the material has none)."""

    kind: str
    thickness: float
    modulus: float
    density: float | None


@cache
def _layer_kinds(metal_spacers: bool, first_layer: str, n_layers: int) -> tuple[str, ...]:
    """:meth:`Stack.layer_kinds`, cached on the three fields it depends on (a pure function
    of them; the robustness study builds thousands of stacks of the same geometry)."""
    if not metal_spacers:
        return ("piezo",) * n_layers
    other = "piezo" if first_layer == "metal" else "metal"
    return tuple(first_layer if i % 2 == 0 else other for i in range(n_layers))


@dataclass(frozen=True)
class Stack:
    """Geometry and materials of a piezo stack (SI units).

    Defaults are the paper's Table 2: diameter 2 mm, 101 layers M P M ... M, metal
    layers 0.5 mm of aluminium (E = 70 GPa), piezo layers 1.5 mm of the paper's
    material (:data:`piezoavc.material.PAPER_MATERIAL`).

    ``nu_metal`` (Poisson ratio of the metal, in (-1, 0.5)) and ``rho_metal`` (its
    density, kg/m^3) are not used by the paper's 1D model, which has no lateral strain
    and no inertia; the axisymmetric check (:mod:`piezoavc.axisymmetric`) and the axial
    modes (:mod:`piezoavc.modes`) use them. Defaults: aluminium, 0.33 and 2700 kg/m^3
    (6061 alloy, ASM Handbook Vol. 2).

    The stack as built (all optional; the defaults give the paper's stack exactly):

    ``section``
        ``"round"`` (``diameter``), ``"square"`` (side ``width``), ``"rectangular"``
        (``width`` x ``depth``) or ``"annular"`` (a ring stack: outer ``diameter``, bore
        ``inner_diameter`` < ``diameter``; area ``pi (D^2 - d^2) / 4``), m. The 1D model
        needs only the area; the axisymmetric check (:mod:`piezoavc.axisymmetric`) takes
        round sections only.
    ``metal_spacers``
        True: the paper's stack, ``n_layers`` alternating metal and piezo layers from
        ``first_layer``. False: ``n_layers`` piezo layers and no metal spacers (then
        ``t_metal, E_metal, nu_metal, rho_metal`` and ``first_layer`` are unused and
        must keep their defaults).
    ``construction``
        ``"glued"``: every piezo layer is a disc with its own two electrodes
        (``2 n_piezo`` electrode layers) and a bond layer joins every pair of adjacent
        parts (``n_layers - 1`` bonds, plus one per end cap); see ``layers_per_chip``. ``"co-fired"``: adjacent
        piezo layers share an internal electrode (``n_piezo + 1`` electrode layers), no
        bond (``t_bond`` must be 0) and no metal spacers.
    ``layers_per_chip``
        Glued stacks without metal spacers: the piezo layers are co-fired in chips of
        this many layers (sharing internal electrodes, ``layers_per_chip + 1`` per chip)
        and the chips are glued (a "discrete" stack of multilayer chips). 1 (default):
        every layer is a disc of its own. ``n_layers`` must be a multiple of it.
    ``t_electrode, E_electrode, rho_electrode``
        Thickness (m), modulus (Pa) and density (kg/m^3) of each electrode layer.
    ``t_bond, E_bond, rho_bond``
        The same for each bond (glue) layer.
    ``t_cap, E_cap, rho_cap``
        Each of the two inactive end caps (one at each end): thickness (m), modulus (Pa;
        None = the piezo material's ``cbar``, inactive ceramic of the same grade) and
        density (kg/m^3; None = the piezo material's).

    Electrode, bond and cap layers are passive: they add their series compliance
    ``t / (E A)`` to ``a1`` and ``c1`` and nothing to ``b1`` and ``c2``
    (:func:`built_stack_constants_symbolic`).

    See Also
    --------
    stack_constants, datasheet, capacitance_free, capacitance_blocked
    """

    diameter: float | None = 2.0e-3
    n_layers: int = 101
    t_metal: float = 0.5e-3
    t_piezo: float = 1.5e-3
    E_metal: float = 70.0e9
    first_layer: str = "metal"
    material: Material = field(default=PZT5H)
    nu_metal: float = 0.33
    rho_metal: float = 2700.0
    section: str = "round"
    width: float | None = None
    depth: float | None = None
    inner_diameter: float | None = None
    metal_spacers: bool = True
    construction: str = "glued"
    layers_per_chip: int = 1
    t_electrode: float = 0.0
    E_electrode: float = ELECTRODE_DEFAULTS[0]
    rho_electrode: float = ELECTRODE_DEFAULTS[1]
    t_bond: float = 0.0
    E_bond: float = BOND_DEFAULTS[0]
    rho_bond: float = BOND_DEFAULTS[1]
    t_cap: float = 0.0
    E_cap: float | None = None
    rho_cap: float | None = None

    def __post_init__(self):
        _validate.choice("section", self.section, SECTIONS)
        if self.section in ("round", "annular"):
            object.__setattr__(self, "diameter", _validate.positive("diameter", self.diameter, "m"))
        if self.section == "annular":
            inner = _validate.positive("inner_diameter", self.inner_diameter, "m")
            if not inner < self.diameter:
                raise ValueError(
                    f"inner_diameter must be < diameter={self.diameter!r} m for an annular section; got {inner!r} m"
                )
            object.__setattr__(self, "inner_diameter", inner)
        elif self.inner_diameter is not None:
            raise ValueError(
                f"inner_diameter is for annular sections (section='annular'); got "
                f"inner_diameter={self.inner_diameter!r} with section={self.section!r}"
            )
        if self.section in ("round", "annular"):
            for name in ("width", "depth"):
                if getattr(self, name) is not None:
                    raise ValueError(
                        f"{name} is for square and rectangular sections; a {self.section} stack "
                        f"takes diameter (m); got {name}={getattr(self, name)!r}"
                    )
        else:
            if self.diameter not in (None, _DEFAULT_DIAMETER):
                raise ValueError(
                    f"diameter is for round and annular sections; a {self.section} stack takes width"
                    f"{' and depth' if self.section == 'rectangular' else ''} (m); "
                    f"got diameter={self.diameter!r}"
                )
            object.__setattr__(self, "diameter", None)
            object.__setattr__(self, "width", _validate.positive("width", self.width, "m"))
            if self.section == "rectangular":
                object.__setattr__(self, "depth", _validate.positive("depth", self.depth, "m"))
            elif self.depth is not None:
                raise ValueError(
                    f"depth is for rectangular sections; a square stack has side width; got depth={self.depth!r}"
                )
        object.__setattr__(self, "n_layers", _validate.integer_at_least("n_layers", self.n_layers, 1))
        object.__setattr__(self, "t_metal", _validate.positive("t_metal", self.t_metal, "m"))
        object.__setattr__(self, "t_piezo", _validate.positive("t_piezo", self.t_piezo, "m"))
        object.__setattr__(self, "E_metal", _validate.positive("E_metal", self.E_metal, "Pa"))
        _validate.choice("first_layer", self.first_layer, LAYER_KINDS)
        nu = _validate.finite("nu_metal", self.nu_metal)
        if not -1.0 < nu < 0.5:
            raise ValueError(f"nu_metal must be a Poisson ratio in (-1, 0.5); got {self.nu_metal!r}")
        object.__setattr__(self, "nu_metal", nu)
        object.__setattr__(self, "rho_metal", _validate.positive("rho_metal", self.rho_metal, "kg/m^3"))
        _validate.instance("material", self.material, Material)
        if not isinstance(self.metal_spacers, (bool,)):
            raise _validate.ParameterTypeError(
                f"metal_spacers must be True or False; got {_validate.show(self.metal_spacers)}"
            )
        if not self.metal_spacers:
            for name in ("t_metal", "E_metal", "nu_metal", "rho_metal"):
                if getattr(self, name) != _FIELD_DEFAULTS[name]:
                    raise ValueError(
                        f"{name} is for metal spacers and the stack has none "
                        f"(metal_spacers=False); got {name}={getattr(self, name)!r}"
                    )
            if self.first_layer == "metal" and self.n_layers >= 1:
                object.__setattr__(self, "first_layer", "piezo")
        _validate.choice("construction", self.construction, CONSTRUCTIONS)
        if self.construction == "co-fired" and self.metal_spacers:
            raise ValueError("a co-fired stack has no metal spacers: set metal_spacers=False (or construction='glued')")
        object.__setattr__(
            self, "layers_per_chip", _validate.integer_at_least("layers_per_chip", self.layers_per_chip, 1)
        )
        if self.layers_per_chip > 1:
            if self.construction != "glued" or self.metal_spacers:
                raise ValueError(
                    "layers_per_chip > 1 is for glued stacks of multilayer chips without metal "
                    "spacers (construction='glued', metal_spacers=False); got "
                    f"layers_per_chip={self.layers_per_chip!r}"
                )
            if self.n_layers % self.layers_per_chip:
                raise ValueError(
                    f"n_layers must be a multiple of layers_per_chip={self.layers_per_chip}; "
                    f"got n_layers={self.n_layers!r}"
                )
        for name, unit in (("t_electrode", "m"), ("t_bond", "m"), ("t_cap", "m")):
            object.__setattr__(self, name, _validate.nonnegative(name, getattr(self, name), unit))
        if self.construction == "co-fired" and self.t_bond != 0.0:
            raise ValueError(f"t_bond must be 0 m for a co-fired stack (no glue); got {self.t_bond!r}")
        for name, unit in (
            ("E_electrode", "Pa"),
            ("rho_electrode", "kg/m^3"),
            ("E_bond", "Pa"),
            ("rho_bond", "kg/m^3"),
        ):
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name), unit))
        for name, unit in (("E_cap", "Pa"), ("rho_cap", "kg/m^3")):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _validate.positive(name, getattr(self, name), unit))

    @property
    def area(self) -> float:
        """Cross-section area in m^2."""
        import math

        if self.section == "round":
            return math.pi * self.diameter**2 / 4.0
        if self.section == "annular":
            return math.pi * (self.diameter**2 - self.inner_diameter**2) / 4.0
        if self.section == "square":
            return self.width**2
        return self.width * self.depth

    @property
    def perimeter(self) -> float:
        """Perimeter of the cross-section in m (the lateral surface is ``perimeter * length``);
        an annular section counts its outer and its bore circumference, ``pi (D + d)``."""
        import math

        if self.section == "round":
            return math.pi * self.diameter
        if self.section == "annular":
            return math.pi * (self.diameter + self.inner_diameter)
        if self.section == "square":
            return 4.0 * self.width
        return 2.0 * (self.width + self.depth)

    def layer_kinds(self) -> tuple[str, ...]:
        """Kind of each of the ``n_layers`` metal and piezo layers from z = 0 upwards,
        alternating from ``first_layer`` (all piezo without metal spacers)."""
        return _layer_kinds(self.metal_spacers, self.first_layer, self.n_layers)

    @property
    def n_metal(self) -> int:
        return self.layer_kinds().count("metal")

    @property
    def n_piezo(self) -> int:
        return self.layer_kinds().count("piezo")

    @property
    def n_parts(self) -> int:
        """Glued parts: metal spacers and piezo discs, or the multilayer chips (1 co-fired)."""
        if self.construction == "co-fired":
            return 1
        return self.n_metal + self.n_piezo // self.layers_per_chip

    @property
    def n_electrodes(self) -> int:
        """Electrode layers: ``n_piezo + 1`` co-fired (shared); glued, each disc's own two
        (``2 n_piezo``), or ``layers_per_chip + 1`` per chip."""
        if self.construction == "co-fired":
            return self.n_piezo + 1
        return self.n_piezo + self.n_piezo // self.layers_per_chip

    @property
    def n_bonds(self) -> int:
        """Bond layers: none co-fired; glued, one between adjacent parts (and one per end cap)."""
        if self.construction == "co-fired":
            return 0
        return self.n_parts - 1 + (2 if self.t_cap > 0.0 else 0)

    @property
    def n_caps(self) -> int:
        """Inactive end caps: 2 when ``t_cap > 0``, else 0."""
        return 2 if self.t_cap > 0.0 else 0

    @property
    def cap_modulus(self) -> float:
        """Modulus of the end caps, Pa (``E_cap``, or the piezo material's ``cbar``)."""
        from .material import reduced_coefficients

        return self.E_cap if self.E_cap is not None else reduced_coefficients(self.material)[0]

    @property
    def cap_density(self) -> float | None:
        """Density of the end caps, kg/m^3 (``rho_cap``, or the piezo material's)."""
        return self.rho_cap if self.rho_cap is not None else self.material.density

    @property
    def active_length(self) -> float:
        """Length of the piezo layers alone, ``n_piezo t_piezo`` (m)."""
        return self.n_piezo * self.t_piezo

    @property
    def passive_length(self) -> float:
        """Length of the electrode, bond and cap layers (m; 0 for the paper's stack)."""
        return self.n_electrodes * self.t_electrode + self.n_bonds * self.t_bond + self.n_caps * self.t_cap

    @property
    def length(self) -> float:
        """Total length in m (the paper's 101 layers give 100.5 mm; it quotes 101 mm)."""
        return self.n_metal * self.t_metal + self.n_piezo * self.t_piezo + self.passive_length

    def layers(self) -> tuple[Layer, ...]:
        """Every layer from z = 0 upwards (caps, bonds, electrodes, metal, piezo), zero-thickness
        passive layers left out. A piezo layer's modulus is its reduced ``cbar`` (short circuit).

        Glued: cap, bond, then for each part (a piezo disc between its two electrodes, a
        metal spacer, or a chip of ``layers_per_chip`` layers and their electrodes) the
        part and a bond to the next, ..., bond, cap. Co-fired:
        cap, electrode, piezo, electrode, piezo, ..., electrode, cap.
        """
        from .material import reduced_coefficients

        cbar = reduced_coefficients(self.material)[0]
        rho_p = self.material.density
        cap = Layer("cap", self.t_cap, self.cap_modulus, self.cap_density)
        bond = Layer("bond", self.t_bond, self.E_bond, self.rho_bond)
        electrode = Layer("electrode", self.t_electrode, self.E_electrode, self.rho_electrode)
        piezo = Layer("piezo", self.t_piezo, cbar, rho_p)
        metal = Layer("metal", self.t_metal, self.E_metal, self.rho_metal)
        sequence = [cap]
        if self.construction == "co-fired":
            sequence.append(electrode)
            for _ in range(self.n_piezo):
                sequence += [piezo, electrode]
        else:
            if self.n_caps:
                sequence.append(bond)
            if self.metal_spacers:
                parts = [[electrode, piezo, electrode] if kind == "piezo" else [metal] for kind in self.layer_kinds()]
            else:
                parts = [
                    [electrode] + [piezo, electrode] * self.layers_per_chip
                    for _ in range(self.n_piezo // self.layers_per_chip)
                ]
            for i, part in enumerate(parts):
                sequence += part
                if i < len(parts) - 1:
                    sequence.append(bond)
            if self.n_caps:
                sequence.append(bond)
        sequence.append(cap)
        return tuple(layer for layer in sequence if layer.thickness > 0.0)

    @property
    def mass(self) -> float:
        """Mass of the stack, kg: the sum over :meth:`layers` of ``thickness * area * density``.

        Raises ValueError if a layer present has no density (the material's is None)."""
        total = 0.0
        for layer in self.layers():
            if layer.density is None:
                raise ValueError(
                    f"stack.material.density must be set (kg/m^3) for the mass; material "
                    f"{self.material.name!r} has none"
                )
            total += layer.thickness * layer.density
        return total * self.area


_FIELD_DEFAULTS = {f.name: f.default for f in fields(Stack)}
_DEFAULT_DIAMETER = 2.0e-3


class StackConstants(NamedTuple):
    """Sensor and actuator constants of a stack, eqs. (10)-(12), SI units.

    Sign conventions: one end of the stack is fixed and the axial load acts at the
    other, **tension positive** (a positive load lengthens the stack, so ``a1 > 0``
    and ``c1 > 0``); ``u_tip`` is positive when the stack lengthens. The poling is
    along +z and the applied voltage ``V_pa`` drives the field along -z, so a positive
    voltage *shortens* the stack: **c2 < 0** (the paper's -1.870 × 10⁻⁸ m/V). ``b1 > 0``:
    a tensile sensor load induces a positive potential across each layer.

    Examples
    --------
    >>> import piezoavc
    >>> c = piezoavc.stack_constants()
    >>> c.a1 > 0 and c.c1 > 0 and c.c2 < 0
    True
    """

    a1: float  #: tip deflection per sensor load, m/N
    b1: float  #: induced potential across one piezo layer per sensor load, V/N
    c1: float  #: tip deflection per actuator load at zero voltage, m/N
    c2: float  #: tip deflection per actuation voltage at zero load, m/V


def stack_symbols():
    """Symbols of the stack: layer counts, layer lengths, area."""
    import sympy as sp

    n_m, n_p = sp.symbols("n_m n_p", nonnegative=True, integer=True)
    L_m, L_p, A = sp.symbols("L_m L_p A", positive=True)
    return n_m, n_p, L_m, L_p, A


def condense(matrix, keep, eliminate):
    """Static condensation ``K_kk - K_ke K_ee^-1 K_ek`` of a SymPy matrix."""
    import sympy as sp

    K_kk = matrix.extract(keep, keep)
    K_ke = matrix.extract(keep, eliminate)
    K_ee = matrix.extract(eliminate, eliminate)
    K_ek = matrix.extract(eliminate, keep)
    return sp.simplify(K_kk - K_ke * K_ee.inv() * K_ek)


@cache
def condensed_piezo_layer():
    """Piezo element condensed to its end nodes: 4x4 in ``(u_bottom, u_top, phi_bottom, phi_top)``.

    The mid-node displacement and potential carry no load and no free charge, so they
    are eliminated exactly.
    """
    from .element import piezo_element_matrix_symbolic

    return condense(piezo_element_matrix_symbolic(), [0, 2, 3, 5], [1, 4])


@cache
def condensed_metal_layer():
    """Metal element condensed to its end nodes: 2x2 in ``(u_bottom, u_top)``."""
    from .element import metal_element_matrix_symbolic

    return condense(metal_element_matrix_symbolic(), [0, 2], [1])


@cache
def layer_responses_symbolic():
    """Response of one layer, lower end fixed and lower face grounded, to an end load F.

    Returns a dict of SymPy expressions in ``L, A, cbar, ebar, epsbar, E``:

    - ``metal_compliance``: extension per load, ``u_top / F``;
    - ``open_compliance``, ``open_potential``: piezo layer with the upper face open
      (zero charge), extension and potential of the upper face per load;
    - ``short_compliance``, ``voltage_extension``: piezo layer with the upper face held
      at V: ``u_top = short_compliance F + voltage_extension V``.
    """
    import sympy as sp

    F, V, u_top, phi_top = sp.symbols("F V u_top phi_top", real=True)
    metal = condensed_metal_layer()
    # Lower node fixed: row of the upper node, u_bottom = 0.
    metal_compliance = sp.solve(sp.Eq(metal[1, 1] * u_top, F), u_top)[0]

    piezo = condensed_piezo_layer()  # order (u_bottom, u_top, phi_bottom, phi_top)
    force_row = piezo[1, 1] * u_top + piezo[1, 3] * phi_top
    charge_row = piezo[3, 1] * u_top + piezo[3, 3] * phi_top
    open_solution = sp.solve([sp.Eq(force_row, F), sp.Eq(charge_row, 0)], [u_top, phi_top], dict=True)[0]
    actuated = sp.solve(sp.Eq(force_row.subs(phi_top, V), F), u_top)[0]
    return {
        "metal_compliance": sp.simplify(metal_compliance / F),
        "open_compliance": sp.simplify(open_solution[u_top] / F),
        "open_potential": sp.simplify(open_solution[phi_top] / F),
        "short_compliance": sp.simplify(sp.diff(actuated, F)),
        "voltage_extension": sp.simplify(sp.diff(actuated, V)),
    }


@cache
def stack_constants_symbolic():
    """Closed forms of ``(a1, b1, c1, c2)`` in the stack and reduced-law symbols.

    Layers in series carry the same load and their extensions add, so each constant is
    ``n_m`` times the metal-layer value plus ``n_p`` times the piezo-layer value.
    The induced potential ``b1`` is that across one piezo layer.
    """
    import sympy as sp

    from .element import element_symbols

    _, L, A_layer = element_symbols()
    n_m, n_p, L_m, L_p, A = stack_symbols()
    layer = layer_responses_symbolic()

    def metal(expr):
        return expr.subs({L: L_m, A_layer: A})

    def piezo(expr):
        return expr.subs({L: L_p, A_layer: A})

    a1 = n_m * metal(layer["metal_compliance"]) + n_p * piezo(layer["open_compliance"])
    b1 = piezo(layer["open_potential"])
    c1 = n_m * metal(layer["metal_compliance"]) + n_p * piezo(layer["short_compliance"])
    c2 = n_p * piezo(layer["voltage_extension"])
    return StackConstants(*(sp.simplify(expr) for expr in (a1, b1, c1, c2)))


@derived_function(modules="math", cse=True)
def _stack_constants_numeric():
    from .element import reduced_symbols

    cbar, ebar, epsbar, E = reduced_symbols()
    n_m, n_p, L_m, L_p, A = stack_symbols()
    reduced = dict(zip((cbar, ebar, epsbar), reduced_law_symbolic()))
    expressions = [expr.subs(reduced) for expr in stack_constants_symbolic()]
    arguments = (n_m, n_p, L_m, L_p, A, E, *material_symbols())
    return arguments, expressions


#: Kinds of passive (electrically inactive) layer, in the order of :func:`passive_symbols`.
PASSIVE_KINDS = ("electrode", "bond", "cap")


def passive_symbols():
    """Symbols of the passive layers: ``(n, L, E)`` for each of :data:`PASSIVE_KINDS`."""
    import sympy as sp

    out = []
    for kind in PASSIVE_KINDS:
        n = sp.Symbol(f"n_{kind}", nonnegative=True, integer=True)
        L, E = sp.symbols(f"L_{kind} E_{kind}", positive=True)
        out.append((n, L, E))
    return tuple(out)


@cache
def passive_compliance_symbolic():
    """Series compliance (m/N) of the passive layers: each kind is ``n`` elastic bars
    (the condensed metal element of :func:`condensed_metal_layer` with its own length and
    modulus) in series with the rest, ``sum n L / (E A)``."""
    import sympy as sp

    from .element import element_symbols, reduced_symbols

    _, L, A_layer = element_symbols()
    E = reduced_symbols()[3]
    A = stack_symbols()[4]
    bar = layer_responses_symbolic()["metal_compliance"]
    return sp.Add(*(n * bar.subs({L: L_k, E: E_k, A_layer: A}) for n, L_k, E_k in passive_symbols()))


@cache
def built_stack_constants_symbolic():
    """``(a1, b1, c1, c2)`` of the stack as built: :func:`stack_constants_symbolic` with the
    passive layers' compliance (:func:`passive_compliance_symbolic`) added to ``a1`` and
    ``c1``; ``b1`` (potential per load across one piezo layer) and ``c2`` (extension per
    volt) do not change, because a passive layer carries no field."""
    passive = passive_compliance_symbolic()
    a1, b1, c1, c2 = stack_constants_symbolic()
    return StackConstants(a1 + passive, b1, c1 + passive, c2)


@derived_function(modules="math")
def _passive_numeric():
    arguments = [symbol for triple in passive_symbols() for symbol in triple] + [stack_symbols()[4]]
    return arguments, passive_compliance_symbolic()


def passive_compliance(stack: Stack) -> float:
    """Series compliance of the electrode, bond and cap layers of ``stack``, m/N (0 for the paper's).

    The sum of ``n t / (E A)`` over the electrode, bond and cap layers; it adds to ``a1``
    and ``c1`` in :func:`stack_constants`.

    Parameters
    ----------
    stack : Stack
        Geometry and materials.

    Returns
    -------
    float
        Compliance in m/N (0 when the stack has no electrode, bond or cap thickness).

    Raises
    ------
    TypeError
        If ``stack`` is not a :class:`Stack`.

    See Also
    --------
    stack_constants : the constants this compliance is added to.
    passive_compliance_symbolic : the symbolic series sum.

    Examples
    --------
    100 electrodes of 5 um at 71 GPa on the 2 mm rod, ``100 * 5e-6 / (71e9 * pi * 1e-6)``:

    >>> import piezoavc
    >>> from piezoavc.stack import passive_compliance
    >>> passive_compliance(piezoavc.Stack())
    0.0
    >>> round(passive_compliance(piezoavc.Stack(t_electrode=5e-6)) * 1e9, 4)  # nm/N
    2.2416
    """
    _validate.instance("stack", stack, Stack)
    if stack.passive_length == 0.0:
        return 0.0
    return float(
        _passive_numeric()(
            stack.n_electrodes,
            stack.t_electrode,
            stack.E_electrode,
            stack.n_bonds,
            stack.t_bond,
            stack.E_bond,
            stack.n_caps,
            stack.t_cap,
            stack.cap_modulus,
            stack.area,
        )
    )


def stack_constants(stack: Stack = Stack()) -> StackConstants:
    """Sensor and actuator constants ``(a1 [m/N], b1 [V/N], c1 [m/N], c2 [m/V])`` of ``stack``.

    Evaluates the closed forms of :func:`built_stack_constants_symbolic`: the paper's
    eqs. (10)-(12) (:func:`stack_constants_symbolic`) plus the series compliance of the
    electrode, bond and cap layers in ``a1`` and ``c1``.

    Parameters
    ----------
    stack : Stack
        Geometry and materials (the paper's Table 2 by default).

    Returns
    -------
    StackConstants
        ``a1`` (m/N) and ``b1`` (V/N) of sensing, ``c1`` (m/N) and ``c2`` (m/V) of
        actuation; ``b1 = 0`` for a stack without piezo layers.

    Raises
    ------
    ValueError
        If the material gives a non-positive reduced law
        (:func:`piezoavc.material.reduced_coefficients`).
    TypeError
        If ``stack`` is not a :class:`Stack`.

    See Also
    --------
    stack_constants_sweep : the same constants over a range of layer counts.
    stack_constants_symbolic : the paper's closed forms (10)-(12).
    piezoavc.dynamics.feedback_constants : the feedback stiffness built on them.

    Examples
    --------
    >>> import piezoavc
    >>> constants = piezoavc.stack_constants(piezoavc.Stack(n_layers=81))
    >>> round(constants.a1 * 1e7, 4), round(constants.b1, 4)
    (3.3416, 7.9)
    """
    from .material import reduced_coefficients

    _validate.instance("stack", stack, Stack)
    reduced_coefficients(stack.material)  # raises for a non-physical reduced law
    values = _stack_constants_numeric()(
        stack.n_metal,
        stack.n_piezo,
        stack.t_metal,
        stack.t_piezo,
        stack.area,
        stack.E_metal,
        *material_values(stack.material),
    )
    constants = StackConstants(*(float(v) for v in values))
    passive = passive_compliance(stack)
    if passive != 0.0:  # the paper's stack has none: its constants stay bit-identical
        constants = constants._replace(a1=constants.a1 + passive, c1=constants.c1 + passive)
    if stack.n_piezo == 0:
        # No piezo layer: there is no induced potential to measure.
        constants = constants._replace(b1=0.0)
    return constants


def stack_constants_sweep(stack: Stack, layers) -> StackConstants:
    """Closed-form constants (10)-(12) of ``stack`` with ``n_layers`` set to each entry of ``layers``.

    Parameters
    ----------
    stack : Stack
        The stack whose every other parameter is kept.
    layers : iterable of int
        Numbers of layers, each >= 1.

    Returns
    -------
    StackConstants
        Arrays ``a1`` (m/N), ``b1`` (V/N), ``c1`` (m/N), ``c2`` (m/V), one entry per layer count.

    Raises
    ------
    ValueError
        If ``stack`` is not a :class:`Stack`, ``layers`` is empty or holds a count < 1.

    See Also
    --------
    stack_constants : the constants of one stack.
    piezoavc.plots.structure.plot_constants_vs_layers : plots this sweep.

    Examples
    --------
    ``a1`` grows with the number of layers in series, ``b1`` stays the same:

    >>> import piezoavc
    >>> from piezoavc.stack import stack_constants_sweep
    >>> sweep = stack_constants_sweep(piezoavc.Stack(), [41, 81])
    >>> [round(float(a) * 1e7, 4) for a in sweep.a1], [round(float(b), 4) for b in sweep.b1]
    ([1.6822, 3.3416], [7.9, 7.9])
    """
    import dataclasses

    import numpy as np

    if not isinstance(stack, Stack):
        raise ValueError(f"stack must be a piezoavc.Stack; got {stack!r}")
    counts = [_validate.integer_at_least("layers", n, 1) for n in np.atleast_1d(layers)]
    if not counts:
        raise ValueError("layers must hold at least one integer >= 1; got none")
    values = np.array([stack_constants(dataclasses.replace(stack, n_layers=n)) for n in counts])
    return StackConstants(*values.T)


@cache
def capacitance_symbolic():
    """Capacitance of the stack's piezo layers wired in parallel, derived from the element's
    charge equation (the condensed layer of :func:`condensed_piezo_layer`).

    One piezo layer, lower face grounded and at ``u = 0``, upper face at ``V``: the force
    row gives ``F(u, V)``, the charge row ``-Q(u, V)``. Returns ``(free, blocked)``:

    - ``free``: no load (``F = 0``) on every layer, ``C = n_p (A/L) (epsbar + ebar^2/cbar)``;
    - ``blocked``: the stack's ends held (total extension zero), the layers in series with
      a passive compliance ``C_s`` (metal, electrodes, bonds, caps) that still lets them
      strain; with ``C_s = 0`` this is ``n_p A epsbar / L``.

    With the laterally free reduced law, ``epsbar + ebar^2/cbar = eps33T`` and
    ``epsbar = eps33T - d33^2/s33E``: the free capacitance uses the datasheet's
    constant-stress permittivity, the blocked one the laterally free, axially clamped
    permittivity ``eps33T (1 - k33^2)`` (not the fully clamped ``eps33S``).
    """
    import sympy as sp

    from .element import element_symbols

    _, L, A_layer = element_symbols()
    n_m, n_p, L_m, L_p, A = stack_symbols()
    C_s = sp.Symbol("C_s", nonnegative=True)
    F, V, u = sp.symbols("F V u", real=True)
    piezo = condensed_piezo_layer().subs({L: L_p, A_layer: A})  # (u_bottom, u_top, phi_bottom, phi_top)
    force = piezo[1, 1] * u + piezo[1, 3] * V
    charge = -(piezo[3, 1] * u + piezo[3, 3] * V)
    u_free = sp.solve(sp.Eq(force, 0), u)[0]
    free = sp.simplify(n_p * charge.subs(u, u_free) / V)
    blocked_solution = sp.solve([sp.Eq(force, F), sp.Eq(n_p * u + C_s * F, 0)], [u, F], dict=True)[0]
    blocked = sp.simplify(n_p * charge.subs(u, blocked_solution[u]) / V)
    return free, blocked


@derived_function(modules="math")
def _capacitance_numeric():
    import sympy as sp

    from .element import reduced_symbols

    cbar, ebar, epsbar, _ = reduced_symbols()
    n_m, n_p, L_m, L_p, A = stack_symbols()
    C_s = sp.Symbol("C_s", nonnegative=True)
    reduced = dict(zip((cbar, ebar, epsbar), reduced_law_symbolic()))
    expressions = [expr.subs(reduced) for expr in capacitance_symbolic()]
    return (n_p, L_p, A, C_s, *material_symbols()), expressions


def _capacitances(stack: Stack) -> tuple[float, float]:
    from .material import reduced_coefficients

    _validate.instance("stack", stack, Stack)
    reduced_coefficients(stack.material)
    series = stack.n_metal * stack.t_metal / (stack.E_metal * stack.area) + passive_compliance(stack)
    free, blocked = _capacitance_numeric()(
        stack.n_piezo, stack.t_piezo, stack.area, series, *material_values(stack.material)
    )
    return float(free), float(blocked)


def capacitance_free(stack: Stack = Stack()) -> float:
    """Free (unloaded, ``F = 0``) capacitance of the stack's piezo layers in parallel, F.

    ``n_piezo eps33T A / t_piezo`` for a laterally free reduced law
    (:func:`capacitance_symbolic`): what a datasheet's small-signal capacitance measures.

    Parameters
    ----------
    stack : Stack

    Returns
    -------
    float
        Capacitance in F (0 for a stack without piezo layers).

    Raises
    ------
    ValueError
        If ``stack`` is not a :class:`Stack` or its material gives a non-physical reduced law.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.stack import capacitance_free
    >>> round(capacitance_free(piezoavc.Stack()) * 1e9, 3)
    2.368

    See Also
    --------
    capacitance_blocked, datasheet
    """
    return _capacitances(stack)[0]


def capacitance_blocked(stack: Stack = Stack()) -> float:
    """Blocked capacitance of the stack (its two ends held, total extension zero), F.

    ``n_piezo epsbar A / t_piezo`` with ``epsbar = eps33T - d33^2/s33E`` when the stack has
    no passive compliance; the metal, electrode, bond and cap layers let the piezo layers
    strain a little and raise it towards the free value (:func:`capacitance_symbolic`).

    Parameters
    ----------
    stack : Stack

    Returns
    -------
    float
        Capacitance in F.

    Raises
    ------
    ValueError
        If ``stack`` is not a :class:`Stack` or its material gives a non-physical reduced law.

    See Also
    --------
    capacitance_free : the unloaded capacitance (larger: the layers strain freely).
    datasheet : both capacitances with the stroke, force and stiffness.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.stack import capacitance_blocked, capacitance_free
    >>> round(capacitance_blocked(piezoavc.Stack()) * 1e9, 3)  # nF
    1.748
    >>> capacitance_blocked(piezoavc.Stack()) < capacitance_free(piezoavc.Stack())
    True
    """
    return _capacitances(stack)[1]


class StackDatasheet(NamedTuple):
    """What a stack's datasheet prints, computed from the model (SI units).

    Fields: ``free_stroke`` (m, at the voltage, no load), ``blocking_force`` (N, at the
    voltage, ends held), ``stiffness_short`` (N/m, electrodes shorted: ``1/c1``),
    ``stiffness_open`` (N/m, electrodes open: ``1/a1``), ``capacitance_free`` and
    ``capacitance_blocked`` (F), ``resonance_fixed_free`` (Hz, one end fixed, short
    circuit: the quarter-wave rod of the stack's stiffness and mass,
    ``sqrt(stiffness_short / mass) / 4``), ``mass`` (kg).
    """

    free_stroke: float
    blocking_force: float
    stiffness_short: float
    stiffness_open: float
    capacitance_free: float
    capacitance_blocked: float
    resonance_fixed_free: float
    mass: float


def datasheet(stack: Stack, voltage: float) -> StackDatasheet:
    """The datasheet values of ``stack`` driven at ``voltage`` (V), in SI units.

    ``free_stroke = |c2| V``, ``blocking_force = free_stroke / c1`` (the force that holds
    the actuated stack at zero extension), ``stiffness_short = 1/c1``, ``stiffness_open =
    1/a1`` (eqs. 10-12 with the passive layers), the capacitances of
    :func:`capacitance_free` and :func:`capacitance_blocked`, the mass
    (:attr:`Stack.mass`) and the first fixed-free axial resonance of a uniform rod with
    the stack's short-circuit stiffness and mass, ``f = sqrt(k / m) / 4`` (for a uniform
    rod ``c / (4 L)`` exactly; the layering changes it by a fraction of a percent, see
    :func:`piezoavc.modes.axial_frequencies_1d`). A datasheet measured free-free
    (both ends free, as PI's) is twice this.

    Parameters
    ----------
    stack : Stack
        The stack (its material must have a density, for the mass and the resonance).
    voltage : float
        Drive voltage across each piezo layer, V (> 0; a datasheet's nominal voltage).

    Returns
    -------
    StackDatasheet

    Raises
    ------
    ValueError
        If ``voltage`` is not > 0, the stack has no piezo layer, or its material has no density.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.stack import datasheet
    >>> sheet = datasheet(piezoavc.Stack(), 100.0)
    >>> round(sheet.free_stroke * 1e6, 3), round(sheet.stiffness_short / 1e6, 4)
    (1.871, 1.7702)

    See Also
    --------
    capacitance_free, capacitance_blocked, piezoavc.catalogue.validation_table
    """
    import math

    _validate.instance("stack", stack, Stack)
    voltage = _validate.positive("voltage", voltage, "V")
    if stack.n_piezo == 0:
        raise ValueError("stack must have at least one piezo layer for a datasheet; it has none")
    a1, _, c1, c2 = stack_constants(stack)
    free_stroke = abs(c2) * voltage
    stiffness_short, stiffness_open = 1.0 / c1, 1.0 / a1
    free, blocked = _capacitances(stack)
    mass = stack.mass
    return StackDatasheet(
        free_stroke=free_stroke,
        blocking_force=free_stroke * stiffness_short,
        stiffness_short=stiffness_short,
        stiffness_open=stiffness_open,
        capacitance_free=free,
        capacitance_blocked=blocked,
        resonance_fixed_free=math.sqrt(stiffness_short / mass) / 4.0,
        mass=mass,
    )


def layer_counts_symbolic(n_layers, first_layer: str = "metal"):
    """``(n_m, n_p)`` of a stack of ``n_layers`` alternating layers, as SymPy expressions.

    The layer of index i (from z = 0) is ``first_layer`` when i is even
    (:meth:`Stack.layer_kinds`), so the first kind counts ``floor((n + 1) / 2)`` layers and
    the other ``floor(n / 2)``. ``n_layers`` may be a symbol (a live figure's slider).
    """
    import sympy as sp

    _validate.choice("first_layer", first_layer, LAYER_KINDS)
    first, other = sp.floor((n_layers + 1) / sp.Integer(2)), sp.floor(n_layers / sp.Integer(2))
    return (first, other) if first_layer == "metal" else (other, first)


__all__ = [
    "ALL_LAYER_KINDS",
    "BOND_DEFAULTS",
    "CONSTRUCTIONS",
    "ELECTRODE_DEFAULTS",
    "LAYER_KINDS",
    "Layer",
    "PASSIVE_KINDS",
    "SECTIONS",
    "Stack",
    "StackConstants",
    "StackDatasheet",
    "built_stack_constants_symbolic",
    "capacitance_blocked",
    "capacitance_free",
    "capacitance_symbolic",
    "condense",
    "condensed_metal_layer",
    "condensed_piezo_layer",
    "datasheet",
    "layer_counts_symbolic",
    "layer_responses_symbolic",
    "passive_compliance",
    "passive_compliance_symbolic",
    "passive_symbols",
    "stack_constants",
    "stack_constants_symbolic",
    "stack_symbols",
    "stack_constants_sweep",
]
