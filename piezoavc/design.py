"""Designing the actuator for the job: the design vector, its constraints and the search.

This module owns only three things: the design vector (:class:`Design`), the
constraints a design must meet (:class:`Requirements`, :data:`CONSTRAINTS`,
:data:`HHC_CONSTRAINTS`) and the search (:func:`optimise`, :func:`pareto_front`). The
device it judges is composed from the package's pieces; no device data or physics
lives here:

- the ceramic and its ratings: :class:`piezoavc.material.Material` (density, AC and DC
  field ratings, loss tangent; ``Requirements.material``);
- the stack: the stack constants of :func:`piezoavc.stack.stack_constants_symbolic`
  (reduced law), evaluated for whole populations at once (:func:`design_model_symbolic`);
- the rhombus: :func:`piezoavc.mechanism.kinematics_symbolic`,
  :func:`piezoavc.mechanism.feedback_stiffness_symbolic` and the links' compliance in
  series with the stack (:func:`piezoavc.mechanism.compliant_feedback_stiffness_symbolic`),
  their mass, stress and buckling, the pins' free play;
- the load path: the stacks' stiffness share of the fuselage weight at a manoeuvre
  load factor, the preload that keeps the ceramic in compression, the compressive
  stress limit (:class:`LoadPath`);
- the drive: current and reactive power at the forcing, the amplifier's mass from its
  rating per kilogram (:class:`Electrical`);
- the loop: the rate realisation of :mod:`piezoavc.control` with the amplifier, sensor
  and sampling lags, its gain, phase and delay margins (:func:`loop_margins`).

A *design* is the pair of identical devices of the paper's loop (Fig. 2): a sensor stack
and an actuator stack, each in its own rhombus. Its vector is

- ``n_piezo`` piezo layers (integer; the stack is M P M ... M, ``2 n_piezo + 1`` layers),
  ``t_piezo`` and ``t_metal`` (m), the stack ``diameter`` (m);
- the rhombus links ``a`` and diagonal ``b`` (m), eq. (13), and the links' cross-section
  ``link_width`` x ``link_thickness`` (m);
- the paper's controller: ``gain`` |G| (V/V) and ``phase_deg`` eta (deg), eq. (21), the
  loop's gain at the forcing including its lags.

Mass (:attr:`Evaluation.mass`): per device the stack (its layers' volumes times the
ceramic's and the spacers' densities), the four links, and the preload frame (steel tie
rods that carry the preload at their allowed stress over the stack's length); plus one
amplifier per actuator, its apparent power over a rating per kilogram. Not counted:
end fittings, pins, leads, the sensor's charge amplifier, the controller.

Constraints (:data:`CONSTRAINTS`, each ``g <= 0`` when met, dimensionless):

``actuator_field``
    the actuator layers' field amplitude ``E = |V_pa| / t_piezo`` within the window of
    the ceramic's ratings about the bias ``E_b`` (the bias of ``Requirements`` plus the
    loop's DC field): ``E <= min(E_ac + E_b, E_dc - E_b)`` -- the negative peak against
    the poling at most the manufacturer's AC rating, the positive peak at most its DC
    (unipolar) rating (:attr:`Requirements.field_amplitude_limit`).
``sensor_field``
    the open sensor layers, ``|phi| / t_piezo`` within the AC rating.
``stability``
    the loop with its lags is stable for every gain up to ``gain_margin`` times the
    design's: no frequency at which ``L(i w)`` reaches the real axis at or left of
    ``-1 / gain_margin`` (Nyquist for the open-loop-stable loop, :func:`loop_margins`).
``phase_margin``, ``delay_margin``
    at every gain crossover the phase margin at least ``phase_margin_deg`` and the
    extra delay the loop tolerates at least ``delay_margin`` (s).
``no_stiffening``
    ``|K + F-tilde| / K - 1 <= 0`` at the forcing: the device may soften the support,
    not stiffen it (otherwise a stiff strut "reduces" the response by detuning the
    resonance, at most :func:`rigid_reduction_db`).
``rhombus_closing``, ``stack_length``, ``stack_in_diagonal``, ``stack_in_rhombus``
    ``b < 2a``; the stack within ``length_limit`` and within ``b``; the height AC clears
    the stack's diameter.
``small_motion``
    the second-order term of the rhombus closure at most ``small_motion`` times the
    first-order one at the hover static deflection plus the dynamic amplitude.
``compressive_stress``
    the stack's largest compressive stress (preload + static share at the largest load
    factor + dynamic amplitude) within the compressive stress limit.
``link_stress``, ``link_buckling``
    the links' largest axial force within the yield strength over ``link_safety``, and
    their compression within the Euler load of a pinned bar over ``link_safety``.
``joint_stress``
    the joints (:func:`scaled_joints`: pins, or flexure notch hinges, proportioned to the
    link) within the yield strength over ``link_safety``: pins in shear and bearing, a
    flexure's neck in tension and bending under the hinge rotation (``_joint_check``).
``free_play``
    pins only: their clearance's lost motion within ``small_motion`` of the amplitude when
    a link force reverses in hover.
``reduction``
    fuselage reduction at the forcing, ``20 log10(|a2| baseline / |a2|)`` (dB), at least
    ``target_db``: ``(target_db - reduction_db) / 20``.

:func:`optimise` minimises the mass with :func:`scipy.optimize.differential_evolution`
(integral ``n_piezo``), then refines the continuous variables with SLSQP; it reports
the violated constraints by name when no design is feasible (:class:`DesignResult`).

Robustness is a constraint when ``Requirements.perturbations`` is set (e.g. to
:func:`robustness_cases`, the 256 corners of the +-5 % box of the book's robustness study
on :data:`PERTURBED_PARAMETERS`): the design, with its controller as tuned nominally, must
meet every constraint of :data:`ROBUST_CONSTRAINTS` in each perturbed system too (the
frame sized for the largest preload, the amplifier for the largest apparent power);
:func:`optimise` then runs a cutting-plane scenario search. :func:`robustness_study` puts
a design in the draws of :func:`piezoavc.uncertainty.study`, beside the study's tuned ARIS.

Higher-harmonic controller (``controller="hhc"``, :func:`evaluate_hhc`): the design is
the stack, the rhombus and the links (no gain); the T-matrix loop of :mod:`piezoavc.hhc`
drives the actuator with the lightest converged command that meets the target, the
stacks' passive stiffness in the plant. ``no_stiffening`` is replaced by requiring the
target both against the baseline and against the undriven stacks, and the loop margins
by the T-matrix loop's convergence (:data:`HHC_CONSTRAINTS`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cache, lru_cache
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from . import _validate
from . import electrical as _electrical
from . import loadpath as _loadpath
from . import materials as _materials
from ._lambdify import derived_function
from .control import LoopLags
from .dynamics import Helicopter, excitation_ratio
from .feasibility import HUB_LOAD_NOMINAL
from .material import PZT5H, Material, material_values
from .mechanism import Joints, Links, Mechanism
from .stack import Stack
from .uncertainty import PARAMETERS as _STUDY_PARAMETERS
from .uncertainty import SPREAD as _STUDY_SPREAD

#: The links moved to :class:`piezoavc.mechanism.Links` (issue 15); the old name stays importable.
LinkModel = Links
# The catalogue stacks moved to piezoavc.catalogue (its data file); the old names stay importable.

__all__ = [
    "CONSTRAINTS",
    "CONTROLLERS",
    "Design",
    "DesignArrays",
    "DesignResult",
    "DesignSensitivity",
    "Electrical",
    "Evaluation",
    "HHCEvaluation",
    "HHC_CONSTRAINTS",
    "HHC_SEARCH_BOUNDS",
    "LoadPath",
    "LoopLags",
    "METALS",
    "Metal",
    "ParetoFront",
    "PERTURBED_PARAMETERS",
    "JOINT_REFERENCE_THICKNESS",
    "ROBUST_CONSTRAINTS",
    "Requirements",
    "RobustCheck",
    "SEARCH_BOUNDS",
    "SENSITIVITY_PARAMETERS",
    "STANDARD_GRAVITY",
    "aris_mass_for_reduction",
    "assumptions",
    "controller_setting",
    "design_model_symbolic",
    "field_window",
    "design_sensitivity",
    "DesignStudy",
    "robustness_study",
    "evaluate",
    "evaluate_for",
    "evaluate_hhc",
    "hhc_search_designs",
    "link_compliance",
    "loop_margins",
    "Margins",
    "optimise",
    "pareto_front",
    "perturbed_requirements",
    "rigid_reduction_db",
    "robustness_cases",
    "scaled_joints",
    "search_designs",
]

#: Standard gravity, m/s^2 (:data:`piezoavc.loadpath.GRAVITY`).
STANDARD_GRAVITY = _loadpath.GRAVITY


def _default_lags() -> LoopLags:
    """The book's loop hardware (assumed, stated in the assumptions table): a 2 kHz power
    amplifier, a 10 kHz sensor chain, a 10 kHz digital controller (1.5 samples of delay)
    and a 0.5 Hz DC-blocking corner of the sensor amplifier."""
    return LoopLags(
        amplifier_bandwidth=2000.0, sensor_bandwidth=10000.0, sample_time=1.0e-4, sample_delays=1.5, sensor_highpass=0.5
    )


class Metal(NamedTuple):
    """A structural metal: density (kg/m^3), Young's modulus (Pa), yield strength (Pa), sources (bib keys)."""

    name: str
    density: float
    modulus: float
    yield_strength: float
    source: str


#: The structural metals of the device that no other module holds (links, preload frame,
#: spacers): densities from Gere's table (``gere2001``), moduli and yield strengths from
#: Philpot's Table D.1b (``philpot2017``). The spacers' modulus is the paper's 70 GPa.
METALS = MappingProxyType(
    {
        "steel": Metal("structural steel (ASTM A36)", 7850.0, 200.0e9, 250.0e6, "gere2001, philpot2017"),
        "aluminium": Metal("aluminium alloy 6061-T6", 2700.0, 70.0e9, 276.0e6, "gere2001, philpot2017"),
    }
)


@dataclass(frozen=True)
class LoadPath:
    """The static load the stacks carry and how they are kept in compression (SI units).

    The support and the devices, in parallel, carry the fuselage weight ``M_F g``
    (:func:`piezoavc.loadpath.support_load`) times a load factor between
    ``load_factor_min`` and ``load_factor_max`` (14 CFR 27.337: +3.5 to -1.0,
    ``far27_337``); the sensor amplifier blocks DC, so both stacks are short-circuited
    at rest and take the static stiffness share ``tan^2(Psi) / (c1 + c_l)`` each
    (:func:`piezoavc.loadpath.static_state` with ``dc_blocking=True``). The preload
    (:func:`piezoavc.loadpath.preload`) keeps ``preload_margin`` (Pa) of compression at
    the most negative load factor with the dynamic amplitude on top; the largest
    compression, at the largest load factor, must stay within
    ``compressive_stress_limit`` (Pa; PI's depolarisation onset,
    :data:`piezoavc.loadpath.COMPRESSIVE_STRESS_LIMIT`). ``frame`` (a :data:`METALS` key)
    carries the preload at its yield strength over ``frame_safety`` over the stack's
    length. ``link_safety`` is the factor on the links' yield and Euler loads.
    """

    load_factor_max: float = 3.5
    load_factor_min: float = -1.0
    preload_margin: float = _loadpath.PRELOAD_MARGIN
    compressive_stress_limit: float = _loadpath.COMPRESSIVE_STRESS_LIMIT
    frame: str = "steel"
    frame_safety: float = 2.0
    link_safety: float = 2.0

    def __post_init__(self):
        top = _validate.positive("load_factor_max", self.load_factor_max)
        low = _validate.finite("load_factor_min", self.load_factor_min)
        if low > top:
            raise ValueError(f"load_factor_min must be <= load_factor_max = {top!r}; got {low!r}")
        object.__setattr__(self, "load_factor_max", top)
        object.__setattr__(self, "load_factor_min", low)
        object.__setattr__(self, "preload_margin", _validate.nonnegative("preload_margin", self.preload_margin, "Pa"))
        limit = _validate.positive("compressive_stress_limit", self.compressive_stress_limit, "Pa")
        if limit <= self.preload_margin:
            raise ValueError(
                f"compressive_stress_limit must be > preload_margin = {self.preload_margin!r} Pa; got {limit!r}"
            )
        object.__setattr__(self, "compressive_stress_limit", limit)
        _validate.choice("frame", self.frame, tuple(METALS))
        for name in ("frame_safety", "link_safety"):
            value = _validate.finite(name, getattr(self, name))
            if value < 1.0:
                raise ValueError(f"{name} must be a factor >= 1; got {value!r}")
            object.__setattr__(self, name, value)


@dataclass(frozen=True)
class Electrical:
    """The drive's data (SI units).

    ``specific_power`` the amplifier's rated output per kilogram (VA/kg,
    :data:`piezoavc.electrical.AMPLIFIER_SPECIFIC_POWER`); ``loss_tangent`` the
    ceramic's loss tangent (None: the material's, required then); ``heat_transfer_coefficient`` (W/(m^2 K),
    :data:`piezoavc.electrical.NATURAL_CONVECTION`) and ``temperature_rise_limit`` (K)
    of the stack's steady temperature rise.
    """

    specific_power: float = _electrical.AMPLIFIER_SPECIFIC_POWER.value
    loss_tangent: float | None = None
    heat_transfer_coefficient: float = _electrical.NATURAL_CONVECTION.value
    temperature_rise_limit: float = 40.0

    def __post_init__(self):
        object.__setattr__(self, "specific_power", _validate.positive("specific_power", self.specific_power, "VA/kg"))
        if self.loss_tangent is not None:
            object.__setattr__(self, "loss_tangent", _validate.in_range("loss_tangent", self.loss_tangent, 0.0, 0.999))
        object.__setattr__(
            self,
            "heat_transfer_coefficient",
            _validate.positive("heat_transfer_coefficient", self.heat_transfer_coefficient, "W/(m^2 K)"),
        )
        object.__setattr__(
            self,
            "temperature_rise_limit",
            _validate.positive("temperature_rise_limit", self.temperature_rise_limit, "K"),
        )


@dataclass(frozen=True)
class Design:
    """One design (SI units, see the module docstring). ``b < 2a`` is a constraint, not checked here."""

    n_piezo: int = 50
    t_piezo: float = 1.5e-3
    t_metal: float = 0.5e-3
    diameter: float = 2.0e-3
    a: float = 58.74e-3
    b: float = 101.0e-3
    gain: float = 0.0
    phase_deg: float = 180.0
    link_width: float = 10.0e-3
    link_thickness: float = 5.0e-3

    def __post_init__(self):
        object.__setattr__(self, "n_piezo", _validate.integer_at_least("n_piezo", self.n_piezo, 1))
        for name in ("t_piezo", "t_metal", "diameter", "a", "b", "link_width", "link_thickness"):
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name), "m"))
        gain = _validate.finite("gain", self.gain)
        if gain < 0.0:
            raise ValueError(f"gain must be a finite real number >= 0 (|G|, V/V); got {gain!r}")
        object.__setattr__(self, "gain", gain)
        object.__setattr__(self, "phase_deg", _validate.finite("phase_deg", self.phase_deg, "deg"))

    @classmethod
    def paper(cls, gain=0.0, phase_deg=180.0) -> Design:
        """The paper's stack and rhombus (Table 2) with a gain (and today's 10 x 5 mm links)."""
        stack, mech = Stack(), Mechanism()
        return cls(stack.n_piezo, stack.t_piezo, stack.t_metal, stack.diameter, mech.a, mech.b, gain, phase_deg)

    def stack(self, material: Material = PZT5H, E_metal: float = 70.0e9, rho_metal: float = 2700.0) -> Stack:
        """The :class:`~piezoavc.stack.Stack` of this design (M P M ... M), spacers of ``E_metal``
        (Pa) and ``rho_metal`` (kg/m^3)."""
        return Stack(
            diameter=self.diameter,
            n_layers=2 * self.n_piezo + 1,
            t_metal=self.t_metal,
            t_piezo=self.t_piezo,
            E_metal=E_metal,
            rho_metal=rho_metal,
            material=material,
        )

    def mechanism(self, links: Links | None = None, joints: Joints | None = None) -> Mechanism:
        """The :class:`~piezoavc.mechanism.Mechanism` of this design (raises ValueError unless b < 2a).

        Without arguments the paper's rigid, pin-jointed rhombus (as before this round).
        With ``links`` (their material: modulus, density, yield strength) the rhombus as
        the design builds it: links of the design's section ``link_width`` x
        ``link_thickness``, and ``joints``.
        """
        if links is None and joints is None:
            return Mechanism(a=self.a, b=self.b)
        material = Links() if links is None else links
        built = Links(
            width=self.link_width,
            thickness=self.link_thickness,
            modulus=material.modulus,
            density=material.density,
            yield_strength=material.yield_strength,
        )
        return Mechanism(a=self.a, b=self.b, links=built, joints=joints)

    @property
    def length(self) -> float:
        """Stack length, m."""
        return self.n_piezo * self.t_piezo + (self.n_piezo + 1) * self.t_metal


_FIELDS = ("n_piezo", "t_piezo", "t_metal", "diameter", "a", "b", "gain", "phase_deg", "link_width", "link_thickness")


class DesignArrays(NamedTuple):
    """Many designs as broadcastable arrays, fields as :class:`Design`."""

    n_piezo: np.ndarray
    t_piezo: np.ndarray
    t_metal: np.ndarray
    diameter: np.ndarray
    a: np.ndarray
    b: np.ndarray
    gain: np.ndarray
    phase_deg: np.ndarray
    link_width: np.ndarray
    link_thickness: np.ndarray

    @classmethod
    def of(cls, designs) -> DesignArrays:
        """From a :class:`Design`, a sequence of them, or a DesignArrays (returned checked)."""
        if isinstance(designs, Design):
            designs = [designs]
        if isinstance(designs, DesignArrays):
            arrays = [np.asarray(v, dtype=float) for v in designs]
        else:
            designs = list(designs)
            if not designs or not all(isinstance(d, Design) for d in designs):
                raise ValueError("designs must be a Design, a non-empty sequence of Design or a DesignArrays")
            arrays = [np.array([getattr(d, name) for d in designs], dtype=float) for name in cls._fields]
        arrays = np.broadcast_arrays(*arrays)
        for name, value in zip(cls._fields, arrays):
            _validate.finite_array(
                name, value, nonnegative=name in ("gain",), positive_only=name not in ("gain", "phase_deg")
            )
        if np.any(arrays[0] != np.round(arrays[0])) or np.any(arrays[0] < 1):
            raise ValueError("n_piezo must be integers >= 1")
        return cls(*arrays)

    def design(self, index) -> Design:
        """The :class:`Design` at ``index``."""
        values = [np.asarray(v)[index] for v in self]
        return Design(int(values[0]), *(float(v) for v in values[1:]))

    @property
    def length(self) -> np.ndarray:
        return self.n_piezo * self.t_piezo + (self.n_piezo + 1) * self.t_metal


@dataclass(frozen=True)
class Requirements:
    """What the design must do, and every assumption it is judged with (SI units).

    Task: ``hub_load`` P_0 (N), ``target_db`` (dB), ``helicopter``, ``zeta`` the support's
    damping ratio ``C / (2 M_F omega_ref)`` (None: the helicopter's own ``C``, the
    paper's 3.7 × 10⁻⁴), ``omega`` the forcing (rad/s; default ``helicopter.forcing``, else the
    paper's).
    Ceramic: ``material`` (default :data:`piezoavc.materials.PZT5H`, the datasheet set) with
    ``ac_field_rating`` and ``dc_field_rating`` (V/m; None: the material's, ValueError if
    it has none), ``bias_field`` (V/m, >= 0, along the poling),
    spacers of ``spacer`` metal with modulus ``E_metal`` (Pa).
    Loop: ``gain_margin`` (factor >= 1), ``phase_margin_deg`` (deg), ``delay_margin`` (s),
    ``lags`` (:class:`LoopLags`), ``rolloff`` of the rate realisation.
    Geometry: ``length_limit`` (m, default the paper's b), ``small_motion`` (fraction).
    Mechanism: ``links`` (:class:`piezoavc.mechanism.Links`: the links' modulus, density
    and yield strength; their section is the design's) and ``joints``
    (:class:`piezoavc.mechanism.Joints`, scaled with each design's link thickness by
    :func:`scaled_joints`): pins (their clearance's free play and their shear and bearing
    are checked) or flexure notch hinges (their rotational stiffness and axial compliance
    enter the rhombus, their neck's stress is checked).
    Load path and drive: ``load_path`` (:class:`LoadPath`), ``electrical``
    (:class:`Electrical`).
    Higher-harmonic controller only: ``sensor_stack`` (keep the open sensor stack),
    ``estimate_error`` (largest ``|T^/T - 1|`` of the T-matrix estimate).
    Robustness: ``perturbations``, rows of factors on :data:`PERTURBED_PARAMETERS` (e.g.
    :func:`robustness_cases`, the corners of the book's uncertainty box): each is a real
    system the nominal design and its nominal controller must also meet the device's
    constraints in (:func:`evaluate`, :func:`evaluate_hhc`); empty: the nominal system only.
    """

    hub_load: float = HUB_LOAD_NOMINAL
    target_db: float = 20.0
    helicopter: Helicopter = field(default_factory=Helicopter)
    zeta: float | None = None
    omega: float | None = None
    material: Material = field(default_factory=lambda: _materials.by_name("PZT-5H"))
    ac_field_rating: float | None = None
    dc_field_rating: float | None = None
    bias_field: float = 0.0
    spacer: str = "aluminium"
    E_metal: float = 70.0e9
    gain_margin: float = 2.0
    phase_margin_deg: float = 45.0
    delay_margin: float = 1.0e-3
    lags: LoopLags = field(default_factory=_default_lags)
    rolloff: float = 10.0
    length_limit: float = Mechanism().b
    small_motion: float = 0.05
    links: Links = field(default_factory=Links)
    joints: Joints = field(default_factory=Joints)
    load_path: LoadPath = field(default_factory=LoadPath)
    electrical: Electrical = field(default_factory=Electrical)
    sensor_stack: bool = True
    estimate_error: float = 0.3
    perturbations: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "hub_load", _validate.positive("hub_load", self.hub_load, "N"))
        object.__setattr__(self, "target_db", _validate.finite("target_db", self.target_db, "dB"))
        _validate.instance("helicopter", self.helicopter, Helicopter)
        if self.zeta is not None:
            zeta = _validate.positive("zeta", self.zeta)
            object.__setattr__(self, "zeta", zeta)
            object.__setattr__(self, "helicopter", dataclasses.replace(self.helicopter, C=zeta * self.helicopter.C_ref))
        omega = self.omega
        if omega is None:  # the helicopter's forcing, else the paper's (sensor-only resonance)
            omega = getattr(self.helicopter, "forcing", None)
        if omega is None:
            omega = excitation_ratio("fe", self.helicopter) * self.helicopter.omega_ref
        object.__setattr__(self, "omega", _validate.positive("omega", omega, "rad/s"))
        _validate.instance("material", self.material, Material)
        for name in ("ac_field_rating", "dc_field_rating"):
            value = getattr(self, name)
            if value is None:
                value = getattr(self.material, name, None)
            if value is None:
                raise ValueError(f"{name} must be given (V/m): material {self.material.name!r} carries none")
            object.__setattr__(self, name, _validate.positive(name, value, "V/m"))
        bias = _validate.finite("bias_field", self.bias_field, "V/m")
        if not 0.0 <= bias < self.dc_field_rating:
            raise ValueError(f"bias_field must be in [0, dc_field_rating = {self.dc_field_rating!r}) V/m; got {bias!r}")
        object.__setattr__(self, "bias_field", bias)
        _validate.choice("spacer", self.spacer, tuple(METALS))
        object.__setattr__(self, "E_metal", _validate.positive("E_metal", self.E_metal, "Pa"))
        margin = _validate.finite("gain_margin", self.gain_margin)
        if margin < 1.0:
            raise ValueError(f"gain_margin must be a factor >= 1; got {margin!r}")
        object.__setattr__(self, "gain_margin", margin)
        object.__setattr__(
            self, "phase_margin_deg", _validate.in_range("phase_margin_deg", self.phase_margin_deg, 0.0, 180.0, "deg")
        )
        object.__setattr__(self, "delay_margin", _validate.nonnegative("delay_margin", self.delay_margin, "s"))
        _validate.instance("lags", self.lags, LoopLags)
        rolloff = float(self.rolloff)
        if not (rolloff == math.inf or (math.isfinite(rolloff) and rolloff > 1.0)):
            raise ValueError(f"rolloff must be a real number > 1 or inf; got {self.rolloff!r}")
        object.__setattr__(self, "rolloff", rolloff)
        object.__setattr__(self, "length_limit", _validate.positive("length_limit", self.length_limit, "m"))
        object.__setattr__(self, "small_motion", _validate.positive("small_motion", self.small_motion))
        _validate.instance("links", self.links, Links)
        _validate.instance("joints", self.joints, Joints)
        _validate.instance("load_path", self.load_path, LoadPath)
        _validate.instance("electrical", self.electrical, Electrical)
        if not isinstance(self.sensor_stack, bool):
            raise ValueError(f"sensor_stack must be True or False; got {self.sensor_stack!r}")
        error = _validate.finite("estimate_error", self.estimate_error)
        if error < 0.0:
            raise ValueError(f"estimate_error must be a relative error >= 0; got {error!r}")
        object.__setattr__(self, "estimate_error", error)
        object.__setattr__(self, "perturbations", _checked_perturbations(self.perturbations))
        if self.material.density is None:
            raise ValueError(f"material {self.material.name!r} has no density: the design needs it for the mass")
        if self.electrical.loss_tangent is None and self.material.loss_tangent is None:
            raise ValueError(f"electrical.loss_tangent must be given: material {self.material.name!r} carries none")

    @property
    def field_amplitude_limit(self) -> float:
        """Largest field amplitude (V/m) about the bias alone: ``min(E_ac + E_b, E_dc - E_b)``."""
        return field_window(self.ac_field_rating, self.dc_field_rating, self.bias_field)

    @property
    def r(self) -> float:
        """The forcing as ``omega / omega_ref``."""
        return self.omega / self.helicopter.omega_ref

    @property
    def loss_tangent(self) -> float:
        """The ceramic's loss tangent: the electrical data's, else the material's."""
        if self.electrical.loss_tangent is not None:
            return self.electrical.loss_tangent
        return float(self.material.loss_tangent)

    def with_(self, **changes) -> Requirements:
        """A copy with some fields changed (``zeta`` re-applied to the helicopter's damping)."""
        return dataclasses.replace(self, **changes)


def field_window(ac_rating, dc_rating, bias):
    """Largest AC amplitude (V/m) about a DC ``bias`` (V/m, along the poling), broadcast.

    The field swings ``E_b +- E``: its negative peak ``E - E_b`` against the poling within
    the AC rating, its positive peak ``E_b + E`` within the DC rating:
    ``min(E_ac + E_b, E_dc - E_b)``; a bias against the poling (``E_b < 0``) narrows it.

    See Also
    --------
    Requirements : the task, whose ``field_amplitude_limit`` is this window.
    piezoavc.hhc.field_amplitude_limit : the same window for the HHC chapter.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> float(dz.field_window(1e6, 2e6, 0.5e6))  # V/m
    1500000.0
    """
    bias = np.asarray(bias, dtype=float)
    out = np.minimum(ac_rating + bias, dc_rating - bias)
    return float(out) if out.ndim == 0 else out


#: The parameters of the real system a robust design is checked against: those of the book's
#: robustness study (:data:`piezoavc.uncertainty.PARAMETERS`) that the device sees (the ARIS's
#: absorber mass ``M_A`` is not part of it), then the forcing frequency ``omega``.
PERTURBED_PARAMETERS = tuple(p for p in _STUDY_PARAMETERS if p != "M_A") + ("omega",)


def _checked_perturbations(rows) -> tuple:
    """``rows`` as a tuple of tuples of positive factors, one per :data:`PERTURBED_PARAMETERS`."""
    if rows is None or (isinstance(rows, (tuple, list)) and len(rows) == 0):
        return ()
    array = _validate.finite_array("perturbations", rows, positive_only=True)
    if array.ndim != 2 or array.shape[1] != len(PERTURBED_PARAMETERS):
        raise ValueError(
            f"perturbations must be rows of {len(PERTURBED_PARAMETERS)} factors on {PERTURBED_PARAMETERS}; "
            f"got shape {array.shape}"
        )
    return tuple(tuple(float(v) for v in row) for row in array)


def robustness_cases(spread: float | None = None) -> tuple:
    """The corners of the book's uncertainty box on :data:`PERTURBED_PARAMETERS`: ``2^8`` rows of ``1 +- spread``.

    ``spread`` defaults to the robustness study's :data:`piezoavc.uncertainty.SPREAD` (5 %),
    the half-width of its uniform distribution: every draw of
    :func:`piezoavc.uncertainty.study` lies inside the box these corners span.

    Raises
    ------
    ValueError
        unless ``0 < spread <= 0.5``.

    See Also
    --------
    Requirements : its ``perturbations`` take these rows.
    perturbed_requirements : one row as a real system.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> cases = dz.robustness_cases()
    >>> len(cases), min(map(min, cases)), max(map(max, cases))
    (256, 0.95, 1.05)
    """
    import itertools

    spread = _STUDY_SPREAD if spread is None else _validate.in_range("spread", spread, 1e-9, 0.5)
    levels = (1.0 - spread, 1.0 + spread)
    return tuple(itertools.product(levels, repeat=len(PERTURBED_PARAMETERS)))


def perturbed_requirements(requirements: Requirements, factors) -> Requirements:
    """The real system of one row of factors on :data:`PERTURBED_PARAMETERS` (no perturbations of its own).

    The helicopter's ``K``, ``C``, ``M_H``, ``M_F`` are multiplied by their factors, the
    ceramic's ``c33``, ``e33``, ``eps33`` together *as one material* (the stack constants
    follow from the perturbed material through the design's stack model, as in
    :func:`piezoavc.uncertainty.material_ratio`), and the forcing by the last factor.

    Raises
    ------
    ValueError
        for a row of the wrong length or a non-positive factor.

    See Also
    --------
    robustness_cases : the rows of the uncertainty box's corners.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> req = dz.Requirements()
    >>> real = dz.perturbed_requirements(req, (1.05, 1, 1, 1, 1, 1, 1, 0.95))
    >>> round(real.helicopter.K / req.helicopter.K, 12), round(real.omega / req.omega, 12)
    (1.05, 0.95)
    """
    row = _checked_perturbations([factors])[0]
    values = dict(zip(PERTURBED_PARAMETERS, row))
    req = requirements
    h = req.helicopter
    helicopter = dataclasses.replace(h, **{name: getattr(h, name) * values[name] for name in ("K", "C", "M_H", "M_F")})
    material = _perturbed_material(req.material, tuple(values[name] for name in _MATERIAL_PERTURBED))
    return dataclasses.replace(
        req, helicopter=helicopter, zeta=None, omega=req.omega * values["omega"], material=material, perturbations=()
    )


#: The ceramic's constants a perturbation multiplies (together, as one material).
_MATERIAL_PERTURBED = ("c33", "e33", "eps33")


@lru_cache(maxsize=4096)
def _perturbed_material(material: Material, factors: tuple) -> Material:
    """``material`` with ``c33``, ``e33``, ``eps33`` multiplied by ``factors`` (kept per process: the
    robust evaluation asks for the same few materials at every step of a search)."""
    return dataclasses.replace(
        material, **{name: getattr(material, name) * f for name, f in zip(_MATERIAL_PERTURBED, factors)}
    )


class RobustCheck(NamedTuple):
    """The perturbed systems of a robust evaluation: ``cases`` (n, 8) factors on
    :data:`PERTURBED_PARAMETERS`; ``constraints`` (n, constraints, designs), each case's
    constraint values (the rows judged nominally only are copied from the nominal system);
    ``reduction_db`` (n, designs) the reduction in each (nan where the loop is unstable)."""

    cases: np.ndarray
    constraints: np.ndarray
    reduction_db: np.ndarray


#: Names of the constraints, in the order of :attr:`Evaluation.constraints`.
CONSTRAINTS = (
    "actuator_field",
    "sensor_field",
    "stability",
    "phase_margin",
    "delay_margin",
    "no_stiffening",
    "rhombus_closing",
    "stack_length",
    "stack_in_diagonal",
    "stack_in_rhombus",
    "small_motion",
    "compressive_stress",
    "link_stress",
    "link_buckling",
    "joint_stress",
    "free_play",
    "heating",
    "reduction",
)


# ----------------------------------------------------------------------------- model


def link_compliance(a, width, thickness, modulus):
    """Axial compliance of one link, ``a / (E w t)`` (m/N): :attr:`piezoavc.mechanism.Mechanism.link_compliance`
    of pinned :class:`~piezoavc.mechanism.Links` for whole arrays (broadcast).

    See Also
    --------
    piezoavc.mechanism.Mechanism : the rhombus whose links these are.
    evaluate : where the links' compliance enters.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> round(float(dz.link_compliance(0.05, 0.01, 0.002, 70e9)) * 1e9, 4)  # nm/N
    35.7143
    """
    return np.asarray(a, dtype=float) / (modulus * np.asarray(width) * np.asarray(thickness))


#: Outputs of :func:`design_model_symbolic`, in order.
MODEL_OUTPUTS = (
    "a1",
    "b1",
    "c1",
    "c2",
    "tan_psi",
    "height",
    "Fs",
    "F0",
    "F1",
    "potential_per_displacement",
    "force_per_volt",
    "sensor_load_per_displacement",
    "actuator_load_per_displacement",
    "actuator_load_per_volt",
    "nonlinearity",
    "capacitance_free",
)


@cache
def design_model_symbolic():
    """The chain from the design to the loop's stiffnesses, as SymPy expressions.

    Returns ``(arguments, outputs)``: arguments ``(n_m, n_p, L_m, L_p, A, E, *material,
    a, b, f_l, k_r)`` (``f_l`` the axial compliance of one link with its joints, m/N, ``k_r``
    the rotational stiffness at each of the eight link ends, N m/rad: 0 for pins); outputs named by
    ``MODEL_OUTPUTS``: the stack constants ``a1, b1, c1, c2`` (10)-(12) of
    :func:`piezoavc.stack.stack_constants_symbolic` with the reduced law, ``tan_psi``
    and the height AC (13), and the compliant rhombus of
    :func:`piezoavc.mechanism.compliant_feedback_stiffness_symbolic`:
    ``F^s, F_0, F_1`` (N/m), ``phi / (X1 - X2)`` (V/m), ``f_V`` (N/V), the
    stack loads per displacement and per volt; and the kinematic non-linearity
    ``|BD''(AC) / (2 BD'(AC))`` (1/m) of the closure.
    """
    import sympy as sp

    from .element import reduced_symbols
    from .material import material_symbols, reduced_law_symbolic
    from .mechanism import compliant_feedback_stiffness_symbolic, kinematics_symbolic
    from .stack import capacitance_symbolic, stack_constants_symbolic, stack_symbols

    cbar, ebar, epsbar, E = reduced_symbols()
    n_m, n_p, L_m, L_p, A = stack_symbols()
    reduced = dict(zip((cbar, ebar, epsbar), reduced_law_symbolic()))
    constants = [expr.subs(reduced) for expr in stack_constants_symbolic()]
    capacitance = capacitance_symbolic()[0].subs(reduced)
    forms = compliant_feedback_stiffness_symbolic()
    a1, b1, c1, c2, a, b, f_l, k_r = forms["symbols"]
    tan_psi, height = kinematics_symbolic()
    chain = {a1: constants[0], b1: constants[1], c1: constants[2], c2: constants[3]}
    names = (
        "Fs",
        "F0",
        "F1",
        "potential_per_displacement",
        "force_per_volt",
        "sensor_load_per_displacement",
        "actuator_load_per_displacement",
        "actuator_load_per_volt",
    )
    rhombus = [forms[name].subs(chain) for name in names]
    ac = sp.Symbol("AC", positive=True)
    bd = 2 * sp.sqrt(a**2 - ac**2 / 4)
    nonlinearity = sp.simplify(sp.Abs(sp.diff(bd, ac, 2) / (2 * sp.diff(bd, ac))).subs(ac, height))
    arguments = (n_m, n_p, L_m, L_p, A, E, *material_symbols(), a, b, f_l, k_r)
    return arguments, (*constants, tan_psi, height, *rhombus, nonlinearity, capacitance)


@derived_function(modules="numpy", cse=True, fast_powers=True)
def _design_numeric():
    arguments, outputs = design_model_symbolic()
    return arguments, list(outputs)


@derived_function(modules="numpy", cse=True, fast_powers=True)
def _response_numeric():
    from .dynamics import active_transfer_functions, dimensionless_symbols

    r, mu, zeta, _, _, _, beta = dimensionless_symbols()
    x1, x2, _, a2 = active_transfer_functions()
    return (r, mu, zeta, beta), [x1, x2, a2]


class _Hardware(NamedTuple):
    """The device part of an evaluation (arrays): stack, compliant rhombus, masses."""

    a1: np.ndarray
    b1: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    tan_psi: np.ndarray
    height: np.ndarray
    Fs: np.ndarray
    F0: np.ndarray
    F1: np.ndarray
    phi_per_delta: np.ndarray
    force_per_volt: np.ndarray
    sensor_load_per_delta: np.ndarray
    actuator_load_per_delta: np.ndarray
    actuator_load_per_volt: np.ndarray
    nonlinearity: np.ndarray
    capacitance: np.ndarray
    link_compliance: np.ndarray
    closes: np.ndarray
    area: np.ndarray
    stack_mass: np.ndarray
    link_mass: np.ndarray
    joint_rotational_stiffness: np.ndarray


#: The links' thickness (m) the given :class:`~piezoavc.mechanism.Joints` are proportioned to:
#: a design's joints are scaled by its link thickness over this (:func:`scaled_joints`).
JOINT_REFERENCE_THICKNESS = Links().thickness


def scaled_joints(joints: Joints, link_thickness: float) -> Joints:
    """The joints of a design with links ``link_thickness`` (m) thick: ``joints`` scaled with the link.

    The pin diameter, the flexure's neck and notch radius are multiplied by
    ``link_thickness / JOINT_REFERENCE_THICKNESS`` (the default joints are drawn for the
    default 5 mm links: a 6 mm pin, a 0.5 mm neck in 2 mm notches); the pins' radial
    clearance (a fit's tolerance) is kept.

    See Also
    --------
    Requirements : its ``joints`` are the ones scaled.
    piezoavc.mechanism.Joints : the joints.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> from piezoavc.mechanism import Joints
    >>> j = dz.scaled_joints(Joints(kind="flexure"), 0.02)   # 20 mm links
    >>> round(j.neck * 1e3, 3), round(j.notch_radius * 1e3, 3)   # mm
    (2.0, 8.0)
    """
    _validate.instance("joints", joints, Joints)
    factor = _validate.positive("link_thickness", link_thickness, "m") / JOINT_REFERENCE_THICKNESS
    return dataclasses.replace(
        joints,
        pin_diameter=joints.pin_diameter * factor,
        neck=joints.neck * factor,
        notch_radius=joints.notch_radius * factor,
    )


@cache
def _unit_hinge(joints: Joints):
    """The notch hinge of ``joints`` scaled to unit link thickness, modulus and width:
    ``(k_theta / (E w T^2), C_x E w)`` (:func:`piezoavc.mechanism.notch_hinge` is exact in this
    scaling: the section is ``T`` times a fixed shape)."""
    from .mechanism import notch_hinge

    unit = scaled_joints(joints, 1.0)
    hinge = notch_hinge(1.0, 1.0, unit.neck, unit.notch_radius)
    return hinge.rotational_stiffness, hinge.axial_compliance


def _hardware(d: DesignArrays, req: Requirements, material: Material | None = None) -> _Hardware:
    """The designs' hardware in ``req`` (with ``material`` instead of ``req.material`` if given)."""
    material = req.material if material is None else material
    area = np.pi * d.diameter**2 / 4.0
    closes = d.b < 2.0 * d.a
    # Where the rhombus does not close, evaluate a closing stand-in (flagged by its constraint).
    a_eval = np.where(closes, d.a, 0.5 * d.b * 1.001)
    links = req.links
    f_l = link_compliance(a_eval, d.link_width, d.link_thickness, links.modulus)
    k_r = np.zeros(d.a.shape)
    if req.joints.kind == "flexure":
        rotation_unit, axial_unit = _unit_hinge(req.joints)
        T, w, E = d.link_thickness, d.link_width, links.modulus
        f_l = f_l + 2.0 * axial_unit / (E * w)  # mechanism.Mechanism.link_compliance
        hinge = rotation_unit * E * w * T**2
        k_r = 1.0 / (1.0 / hinge + a_eval / (6.0 * E * w * T**3 / 12.0))  # Mechanism.joint_rotational_stiffness
    values = _design_numeric()(
        d.n_piezo + 1,
        d.n_piezo,
        d.t_metal,
        d.t_piezo,
        area,
        req.E_metal,
        *material_values(material),
        a_eval,
        d.b,
        f_l,
        k_r,
    )
    values = [np.asarray(v, dtype=float) * np.ones(d.a.shape) for v in values]
    spacer = METALS[req.spacer]
    stack_mass = area * (d.n_piezo * d.t_piezo * material.density + (d.n_piezo + 1) * d.t_metal * spacer.density)
    link_mass = 4.0 * d.a * d.link_width * d.link_thickness * links.density  # mechanism.link_mass
    return _Hardware(*values, f_l, closes, area, stack_mass, link_mass, k_r)


class _Loads(NamedTuple):
    hover_deflection: np.ndarray  # m, support static deflection at n = 1
    static_force: np.ndarray  # N, per stack (rows actuator, sensor), the largest |F| over the load factors
    preload: np.ndarray  # N, per stack (rows actuator, sensor)
    maximum_stress: np.ndarray  # Pa, the larger of the stacks' largest compression
    link_force: np.ndarray  # N, largest axial force in a link
    frame_mass: np.ndarray  # kg, the preload frames of all stacks
    ends: tuple  # per stack: static force at the most tensile and most compressive load factor, |F_dyn| (N)


def _static_forces(hw: _Hardware, d: DesignArrays, req: Requirements, G0, sensor_open: bool):
    """Static stiffness (N/m), hover deflection (m), and per unit load factor the stack forces
    (N, tension positive) and the devices' forces along AC (N), and the DC voltage (V).

    :func:`piezoavc.loadpath.static_state` for whole arrays, with the compliant rhombus:
    ``K_s = K + k_sensor + F_0 + F_1 |G| g0`` with the sensor shorted (``k_sensor = F_0``
    of a short-circuited stack, no DC voltage: ``G0 = 0``) or open (``F^s``, DC voltage
    ``G0 phi``); the stacks' loads from the rhombus's load per displacement and per volt.
    ``G0`` is the loop's static gain times ``|G|`` (0 for the higher-harmonic controller).
    """
    h = req.helicopter
    weight = _weight(h)
    k_sensor = hw.Fs if sensor_open else hw.F0
    Ks = h.K + k_sensor + hw.F0 + hw.F1 * G0
    z = weight / Ks
    V = G0 * hw.phi_per_delta * z if sensor_open else np.zeros(d.a.shape)
    sensor = (hw.sensor_load_per_delta if sensor_open else hw.actuator_load_per_delta) * z
    actuator = hw.actuator_load_per_delta * z + hw.actuator_load_per_volt * V
    device = (k_sensor * z, hw.F0 * z - hw.force_per_volt * V)
    return Ks, z, (actuator, sensor), device, V


def _loads(
    hw: _Hardware,
    d: DesignArrays,
    req: Requirements,
    dynamic,
    per_g,
    device_dynamic,
    device_per_g,
    hover,
    sensor_stack: bool,
    fixed_preload=None,
) -> _Loads:
    """Preload, largest compression, link force and frame mass from the forces per unit load factor.

    For each stack the static force at the load factors ``n_min`` and ``n_max`` is ``n``
    times its force per g; :func:`piezoavc.loadpath.preload` sizes the preload for the
    more tensile one with the dynamic amplitude, and the largest compressive stress is
    that of the more compressive one with the same preload. Each link carries
    ``P / (2 sin(Psi))`` of its device's load ``P`` along AC (:func:`piezoavc.mechanism.link_stress`).
    ``fixed_preload`` (N, rows actuator and sensor): the frame's preload given (the largest a
    robust design needs over its perturbed systems) instead of sized for this system.
    """
    lp = req.load_path
    count = 2 if sensor_stack else 1
    preloads, stresses, statics, link, spans = [], [], [], np.zeros(d.a.shape), []
    n_extreme = max(abs(lp.load_factor_min), abs(lp.load_factor_max))
    sin_psi = hw.height / (2.0 * np.where(hw.closes, d.a, 0.5 * d.b * 1.001))
    for k in range(count):
        Fd, F1g = dynamic[k], per_g[k]
        ends = np.stack([lp.load_factor_min * F1g, lp.load_factor_max * F1g])
        tension, compression = ends.max(axis=0), ends.min(axis=0)
        held = _loadpath.preload_array(
            tension,
            Fd,
            hw.area,
            force=None if fixed_preload is None else fixed_preload[k],
            margin=lp.preload_margin,
            stress_limit=lp.compressive_stress_limit,
            check=False,  # the design's arrays are checked
        )
        force = held.force
        squeezed = _loadpath.preload_array(
            compression,
            Fd,
            hw.area,
            force=force,
            margin=lp.preload_margin,
            stress_limit=lp.compressive_stress_limit,
            check=False,
        )
        spans.append((tension, compression, np.abs(Fd)))
        stress = np.maximum(held.maximum_stress, squeezed.maximum_stress)
        preloads.append(force)
        stresses.append(stress)
        statics.append(np.abs(ends).max(axis=0))
        link = np.maximum(link, (n_extreme * np.abs(device_per_g[k]) + device_dynamic[k]) / (2.0 * sin_psi))
    frame = METALS[lp.frame]
    frame_mass = sum(frame.density * d.length * f / (frame.yield_strength / lp.frame_safety) for f in preloads)
    return _Loads(
        hover, np.stack(statics), np.stack(preloads), np.max(np.stack(stresses), axis=0), link, frame_mass, tuple(spans)
    )


def _restressed(loads: _Loads, preload, d: DesignArrays, req: Requirements):
    """``(largest compression (Pa), frame mass (kg))`` of ``loads`` with the frames' ``preload``
    (N, rows per stack) instead of the preload sized for them (:func:`piezoavc.loadpath.preload_array`)."""
    lp = req.load_path
    area = np.pi * d.diameter**2 / 4.0
    stress = np.zeros(d.a.shape)
    for k, (tension, compression, Fd) in enumerate(loads.ends):
        stress = np.maximum(stress, (preload[k] - np.minimum(tension, compression) + Fd) / area)
    frame = METALS[lp.frame]
    frame_mass = sum(frame.density * d.length * f / (frame.yield_strength / lp.frame_safety) for f in preload)
    return stress, frame_mass


def _link_checks(loads: _Loads, d: DesignArrays, req: Requirements):
    """Links' axial stress over yield / safety and compression over Euler / safety, minus one
    (:func:`piezoavc.mechanism.link_stress`: pinned ends, the weak axis)."""
    lp = req.load_path
    links = req.links
    area = d.link_width * d.link_thickness
    stress = loads.link_force / area / (links.yield_strength / lp.link_safety) - 1.0
    least = area * np.minimum(d.link_width, d.link_thickness) ** 2 / 12.0
    euler = math.pi**2 * links.modulus * least / d.a**2
    buckling = loads.link_force / (euler / lp.link_safety) - 1.0
    return stress, buckling


class _Drive(NamedTuple):
    current: np.ndarray  # A, amplitude
    apparent_power: np.ndarray  # VA, V_peak I_peak of the amplifier's output stage
    dissipated_power: np.ndarray  # W
    temperature_rise: np.ndarray  # K
    amplifier_mass: np.ndarray  # kg


def _plainly_valid(C, V, w, t, surface) -> bool:
    """Whether :func:`piezoavc.electrical.drive` and ``temperature_rise`` would accept these arrays."""
    return bool(
        np.all(np.isfinite(C))
        and np.all(C > 0.0)
        and np.all(np.isfinite(V))
        and np.all(V >= 0.0)
        and np.all(np.isfinite(w))
        and np.all(w > 0.0)
        and np.all(np.isfinite(t))
        and np.all((t >= 0.0) & (t < 1.0))
        and np.all(np.isfinite(surface))
        and np.all(surface > 0.0)
    )


def _drive(voltage, dc_voltage, d: DesignArrays, hw: _Hardware, req: Requirements) -> _Drive:
    """The actuator stack's drive (:func:`piezoavc.electrical.drive`), heating
    (:func:`piezoavc.electrical.temperature_rise` over ``pi D L``) and the amplifier's
    peak ``(V_bias + V) I`` over its rating per kilogram (as
    :func:`piezoavc.electrical.amplifier_rating`)."""
    capacitance = hw.capacitance  # piezoavc.stack.capacitance_free
    V = np.abs(voltage)
    C, w, t = (np.asarray(v, dtype=float) for v in (capacitance, req.omega, req.loss_tangent))
    surface = math.pi * d.diameter * d.length
    h_s = req.electrical.heat_transfer_coefficient
    if _plainly_valid(C, V, w, t, surface):
        # electrical.drive and electrical.temperature_rise without their checks (met): the same arithmetic.
        C_, V_, w_, t_ = np.broadcast_arrays(C, V, w, t)
        values = _electrical._drive_numeric()(C_, V_, w_, t_)
        current = np.asarray(values[0], dtype=float) * np.ones(C_.shape) * np.ones(d.a.shape)
        dissipated = np.asarray(values[2], dtype=float) * np.ones(C_.shape) * np.ones(d.a.shape)
        if not (np.all(np.isfinite(dissipated)) and h_s > 0.0):
            _electrical.temperature_rise(dissipated, surface, h_s)  # raises, saying what is wrong
        heat = np.asarray(dissipated / (np.asarray(h_s, dtype=float) * surface)) * np.ones(d.a.shape)
    else:  # the checked functions say what is wrong
        drive = _electrical.drive(capacitance, V, req.omega, req.loss_tangent)
        current = np.asarray(drive.current) * np.ones(d.a.shape)
        dissipated = np.asarray(drive.dissipated_power) * np.ones(d.a.shape)
        heat = np.asarray(_electrical.temperature_rise(dissipated, surface, h_s)) * np.ones(d.a.shape)
    peak = req.bias_field * d.t_piezo + np.abs(dc_voltage) + V
    apparent = peak * current
    return _Drive(current, apparent, dissipated, heat, apparent / req.electrical.specific_power)


# ---------------------------------------------------------------- loop margins


class Margins(NamedTuple):
    """Margins of many loops (arrays): ``gain`` (factor; inf if the Nyquist curve never
    crosses the negative real axis), ``phase_deg`` (deg, inf without a gain crossover),
    ``delay`` (s), and ``crossover`` the frequency of the smallest phase margin (rad/s)."""

    gain: np.ndarray
    phase_deg: np.ndarray
    delay: np.ndarray
    crossover: np.ndarray


def loop_margins(gain, phase_deg, K0, F1, requirements: Requirements) -> Margins:
    """Gain, phase and delay margins of the paper's loop with its lags, for many loops at once.

    ``gain`` |G| and ``phase_deg`` eta at the forcing, ``K0 = K + F^s + F_0`` and ``F1``
    (N/m) per loop; the loop is ``m_r s^2 + C s + K0 + F1 G_c(s) lags(s) = 0`` with the
    realisation ``G_c`` of :func:`controller_setting` (the controller compensates the lags
    at the forcing). The margins are those of :func:`piezoavc.control.margins_array`, the
    vectorised sibling of :func:`piezoavc.control.phase_margin` and
    :func:`piezoavc.control.delay_margin` (a frequency grid refined at every crossing).

    See Also
    --------
    controller_setting : the realisation behind the lagged loop.
    piezoavc.control.margins_array : the margins it returns.
    piezoavc.control.phase_margin : one loop's phase margin.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> req = dz.Requirements()
    >>> m = dz.loop_margins(20.0, 180.0, 1e6, -1e4, req)
    >>> m._fields
    ('gain', 'phase_deg', 'delay', 'crossover')
    >>> m.gain.shape
    (1,)
    """
    from .control import margins_array

    gain, phase, K0, F1 = (
        np.atleast_1d(np.asarray(v, dtype=float)) for v in np.broadcast_arrays(gain, phase_deg, K0, F1)
    )
    req = requirements
    g_c, eta_c = controller_setting(gain, phase, req)
    if isinstance(req, _Cases):  # each loop in its own perturbed system (arrays of the cases)
        return _case_margins(g_c, eta_c, K0, F1, req)
    m = margins_array(
        g_c,
        eta_c,
        np.maximum(K0, 1.0),
        F1,
        helicopter=req.helicopter,
        omega=req.omega,
        lags=req.lags,
        rolloff=req.rolloff,
    )
    return Margins(*m)


def _violations(constraints, names, index) -> dict:
    """``{name: g}`` of the rows of ``constraints`` (one per name) that design ``index`` violates."""
    values = constraints[(slice(None),) + np.index_exp[index]]
    return {name: float(v) for name, v in zip(names, np.ravel(values)) if v > 0.0}


_COMMON_FIELDS = """Mass (kg): ``mass`` the total, per device ``stack_mass``, ``link_mass``, ``frame_mass``
    (both stacks' preload frames), and ``amplifier_mass``. Load path: ``actuator_force`` and
    ``sensor_force`` (N, dynamic amplitudes in the stacks), ``static_force`` and ``preload``
    (N, rows actuator and sensor), ``maximum_stress`` (Pa, largest compression of the
    stacks), ``hover_deflection`` (m), ``link_force`` (N). Drive: ``current`` (A),
    ``apparent_power`` (VA, the amplifier's peak V I), ``dissipated_power`` (W),
    ``temperature_rise`` (K). ``link_compliance`` (m/N), ``Fs``, ``F0``, ``F1`` (N/m) with
    the links in series. ``robust`` (:class:`RobustCheck`) the perturbed systems of
    ``Requirements.perturbations`` (None without), whose worst case the constraints, the
    preload, the frame and the amplifier already include."""


class Evaluation(NamedTuple):
    """Everything about many designs of the paper's loop at the forcing (arrays, SI units).

    Response: ``reduction_db``, ``displacement`` X_r = X_1 - X_2 (m), ``voltage`` V_pa (V),
    ``actuator_field``, ``sensor_field`` (V/m), ``dc_field`` (V/m, the loop's static field
    in the actuator, 0 with the sensor's DC blocking) and ``field_limit`` (V/m, the
    window of the ratings about the bias and the DC field). Loop: ``margins``
    (:class:`Margins`) and ``controller_gain``, ``controller_phase_deg``, the
    realisation's setting that gives ``|G| e^{i eta}`` at the forcing with the lags.
    ``constraints`` one row per name of :data:`CONSTRAINTS`.
    """

    designs: DesignArrays
    mass: np.ndarray
    stack_mass: np.ndarray
    link_mass: np.ndarray
    frame_mass: np.ndarray
    amplifier_mass: np.ndarray
    reduction_db: np.ndarray
    actuator_field: np.ndarray
    sensor_field: np.ndarray
    dc_field: np.ndarray
    field_limit: np.ndarray
    voltage: np.ndarray
    displacement: np.ndarray
    margins: Margins
    controller_gain: np.ndarray
    controller_phase_deg: np.ndarray
    tan_psi: np.ndarray
    actuator_force: np.ndarray
    sensor_force: np.ndarray
    static_force: np.ndarray
    preload: np.ndarray
    maximum_stress: np.ndarray
    hover_deflection: np.ndarray
    link_force: np.ndarray
    current: np.ndarray
    apparent_power: np.ndarray
    dissipated_power: np.ndarray
    temperature_rise: np.ndarray
    Fs: np.ndarray
    F0: np.ndarray
    F1: np.ndarray
    link_compliance: np.ndarray
    constraints: np.ndarray
    robust: RobustCheck | None = None

    @property
    def feasible(self) -> np.ndarray:
        return np.all(self.constraints <= 0.0, axis=0)

    def violations(self, index=0) -> dict:
        """``{name: g}`` of the constraints that design ``index`` violates (g > 0)."""
        return _violations(self.constraints, CONSTRAINTS, index)


Evaluation.__doc__ += "\n    " + _COMMON_FIELDS + "\n"


def controller_setting(gain, phase_deg, requirements: Requirements):
    """``(|G_c|, eta_c)``: the realisation's gain (V/V) and phase (deg) that, with the lags of
    ``requirements.lags``, give ``|G| e^{i eta}`` at the forcing (the controller compensates
    its hardware's lag there). Broadcast.

    See Also
    --------
    loop_margins : the margins of the lagged loop.
    piezoavc.control.LoopLags : the lags it compensates.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> gain, phase = dz.controller_setting(20.0, 180.0, dz.Requirements())
    >>> bool(abs(gain - 20.0) < 0.1), bool(abs(abs(phase) - 180.0) < 1.0)
    (True, True)
    """
    lag = _lag(requirements.lags, requirements.omega)
    G = np.asarray(gain, dtype=float) * np.exp(1j * np.deg2rad(np.asarray(phase_deg, dtype=float))) / lag
    return np.abs(G), np.degrees(np.angle(G))


def _free_play(hw, d, req, delta, device_dynamic, device_per_g, count):
    """The pins' free play against the motion (-1 when no link force reverses in hover).

    A link whose force reverses over a cycle in hover (its device's dynamic load above
    its static share at 1 g) crosses its pins' clearance: the hub and fuselage then move
    ``8 c_r / sin(Psi)`` (:func:`piezoavc.mechanism.free_play`) without the device. That
    lost motion must be below ``small_motion`` times the dynamic amplitude ``|Delta|``.
    """
    if req.joints.kind != "pin":  # flexures have no clearance
        return -np.ones(d.a.shape)
    sin_psi = hw.height / (2.0 * np.where(hw.closes, d.a, 0.5 * d.b * 1.001))
    play = 8.0 * req.joints.radial_clearance / sin_psi
    reverses = np.zeros(d.a.shape, dtype=bool)
    for k in range(count):
        reverses |= device_dynamic[k] > np.abs(device_per_g[k])
    with np.errstate(divide="ignore"):
        return np.where(reverses, play / (req.small_motion * np.abs(delta)) - 1.0, -1.0)


def _joint_check(loads: _Loads, hw: _Hardware, d: DesignArrays, req: Requirements, displacement) -> np.ndarray:
    """The joints' peak stress over the links' yield strength / ``link_safety``, minus one
    (:func:`piezoavc.mechanism.joint_stress` of the :func:`scaled_joints`).

    Pins in double shear: the larger of the shear ``N / (2 pi d^2/4)`` and the bearing
    ``N / (d w)``. Flexures: the neck's ``N / (w t) + 6 k_r dpsi / (w t^2)`` with the hinge
    rotation ``dpsi = (|X_r| + n z_s) / (2 a cos(Psi))`` of the dynamic amplitude and the
    static deflection at the largest load factor; and the two notches must fit in the link,
    ``2 R <= a / 4`` (the larger of the two ratios counts)."""
    lp, links, joints = req.load_path, req.links, req.joints
    allowed = links.yield_strength / lp.link_safety
    factor = d.link_thickness / JOINT_REFERENCE_THICKNESS
    N = loads.link_force
    if joints.kind == "pin":
        pin = joints.pin_diameter * factor
        peak = np.maximum(N / (2.0 * math.pi * pin**2 / 4.0), N / (pin * d.link_width))
        return peak / allowed - 1.0
    a = np.where(hw.closes, d.a, 0.5 * d.b * 1.001)
    neck, radius = joints.neck * factor, joints.notch_radius * factor
    n_extreme = max(abs(lp.load_factor_min), abs(lp.load_factor_max))
    rotation = (np.abs(displacement) + n_extreme * np.abs(loads.hover_deflection)) / d.b  # 2 a cos(Psi) = b
    peak = N / (d.link_width * neck) + 6.0 * hw.joint_rotational_stiffness * rotation / (d.link_width * neck**2)
    return np.maximum(peak / allowed - 1.0, 2.0 * radius / (a / 4.0) - 1.0)


def _common_rows(hw, d, req, loads, links, heat, motion, play, joint):
    """Constraint rows shared by both controllers (geometry, load path, links, joints, heating)."""
    length = d.length
    return [
        d.b / (2.0 * d.a) - 1.0,
        length / req.length_limit - 1.0,
        length / d.b - 1.0,
        np.where(hw.closes, d.diameter / hw.height - 1.0, 1.0),
        np.where(hw.closes, hw.nonlinearity * motion / req.small_motion - 1.0, 1.0),
        loads.maximum_stress / req.load_path.compressive_stress_limit - 1.0,
        links[0],
        links[1],
        joint,
        play,
        heat / req.electrical.temperature_rise_limit - 1.0,
    ]


def evaluate(designs, requirements: Requirements = Requirements()) -> Evaluation:
    """Evaluate designs (a :class:`Design`, a list or :class:`DesignArrays`) against ``requirements``.

    Vectorised over the designs. The loop's DC behaviour: with the sensor amplifier's
    DC blocking (``requirements.lags.sensor_highpass > 0``) the loop has no static gain,
    no DC field, and both stacks are short-circuited at rest; DC-coupled, the
    realisation's static gain sets the static stiffness and the DC field, which shifts
    the field window like a bias.

    See Also
    --------
    evaluate_hhc : the same designs under the T-matrix controller.
    optimise : the lightest feasible design.
    evaluate_for : either evaluation by name.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> ev = dz.evaluate(dz.Design.paper(gain=20.0), dz.Requirements())
    >>> type(ev).__name__, ev.feasible.shape
    ('Evaluation', (1,))
    """
    d = DesignArrays.of(designs)
    if not requirements.sensor_stack:
        raise ValueError(
            "sensor_stack must be True for the paper's loop (its sensor is the stack); "
            "False is for the higher-harmonic controller (evaluate_hhc)"
        )
    if not requirements.perturbations:
        return _evaluate_loop(d, requirements)
    return _robust(d, requirements, "loop")


def _realised_gain(d: DesignArrays, req: Requirements, omega) -> DesignArrays:
    """The designs with the gain their nominal controller (tuned at ``req.omega``, with its lags)
    realises at the forcing ``omega`` (rad/s): ``G_c(i omega) lags(i omega)``."""
    from .control import rate_coefficients

    g_c, eta_c = controller_setting(d.gain, d.phase_deg, req)
    d0, d1 = rate_coefficients(eta_c, req.omega, req.rolloff)
    s = 1j * omega
    shape = (
        d0 + d1 * s
        if req.rolloff == math.inf
        else d0 + d1 * s * req.rolloff * req.omega / (s + req.rolloff * req.omega)
    )
    G = g_c * shape * _lag(req.lags, omega)
    return d._replace(gain=np.abs(G), phase_deg=np.degrees(np.angle(G)))


def _evaluate_loop(d: DesignArrays, req: Requirements, fixed_preload=None, hw=None, with_loads=False, margins=True):
    """:func:`evaluate` in one system (``fixed_preload`` as in ``_loads``, ``hw`` as in ``_evaluate_hhc``).

    ``margins=False`` skips the loop margins (nan, their constraint rows 1) for a caller that
    replaces those rows (:func:`_robust`: a perturbed system's margins are the plant's at the
    tuning frequency)."""
    h = req.helicopter
    hw = _hardware(d, req) if hw is None else hw
    G = d.gain * np.exp(1j * np.deg2rad(d.phase_deg))
    beta = (hw.Fs + hw.F0 + hw.F1 * G) / h.K
    x1, x2, a2 = (np.asarray(v) * np.ones(d.a.shape) for v in _response_numeric()(req.r, h.mu, h.zeta, beta))
    reduction = 20.0 * np.log10(_baseline_a2(req) / np.abs(a2))
    displacement = (x1 - x2) * req.hub_load / h.K
    potential = hw.phi_per_delta * displacement
    voltage = G * potential
    sensor_field = np.abs(potential) / d.t_piezo
    actuator_field = np.abs(voltage) / d.t_piezo
    K0 = h.K + hw.Fs + hw.F0
    g_c, eta_c = controller_setting(d.gain, d.phase_deg, req)
    sensor_open = req.lags.sensor_highpass == 0.0
    if sensor_open:
        from .control import LoopModel

        def static_gains(real, eta):
            model = LoopModel(helicopter=real.helicopter, omega=real.omega, rolloff=real.rolloff)
            return np.vectorize(lambda e: _loadpath.static_gain(float(e), model))(eta)

        if isinstance(req, _Cases):  # each case its own model (the rows of eta_c)
            g0 = np.stack([static_gains(real, eta) for real, eta in zip(req.systems(), eta_c)])
        else:
            g0 = static_gains(req, eta_c)
        G0 = g_c * g0
    else:
        G0 = np.zeros(d.a.shape)
    Ks, hover, per_g, device_per_g, V_dc = _static_forces(hw, d, req, G0, sensor_open)
    if np.any(Ks <= 0.0):
        hover = np.where(Ks > 0.0, hover, np.nan)  # statically divergent: no equilibrium (flagged)
    dc_field = np.abs(V_dc) * req.load_path.load_factor_max / d.t_piezo
    field_limit = field_window(req.ac_field_rating, req.dc_field_rating, req.bias_field - dc_field)
    actuator_force = np.abs(hw.actuator_load_per_delta * displacement + hw.actuator_load_per_volt * voltage)
    sensor_force = np.abs(hw.sensor_load_per_delta * displacement)
    device_dynamic = (np.abs((hw.F0 + hw.F1 * G) * displacement), np.abs(hw.Fs * displacement))
    loads = _loads(
        hw, d, req, (actuator_force, sensor_force), per_g, device_dynamic, device_per_g, hover, True, fixed_preload
    )
    links = _link_checks(loads, d, req)
    drive = _drive(voltage, V_dc * req.load_path.load_factor_max, d, hw, req)
    if margins:
        margins = loop_margins(d.gain, d.phase_deg, K0, hw.F1, req)
    else:
        margins = Margins(*(np.full(d.a.shape, np.nan) for _ in Margins._fields))
    motion = np.abs(displacement) + hover
    play = _free_play(hw, d, req, displacement, device_dynamic, device_per_g, 2)
    joint = _joint_check(loads, hw, d, req, displacement)
    common = _common_rows(hw, d, req, loads, links, drive.temperature_rise, motion, play, joint)
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.stack(
            [
                actuator_field / field_limit - 1.0,
                sensor_field / req.ac_field_rating - 1.0,
                *_margin_rows(margins, req, d.a.shape),
                np.abs(1.0 + beta) - 1.0,
                *common,
                (req.target_db - reduction) / 20.0,
            ]
        )
    g = np.where(np.isnan(g), 1.0, g)
    per_device = hw.stack_mass + hw.link_mass
    mass = 2.0 * per_device + loads.frame_mass + drive.amplifier_mass
    out = Evaluation(
        d,
        mass,
        hw.stack_mass,
        hw.link_mass,
        loads.frame_mass,
        drive.amplifier_mass,
        reduction,
        actuator_field,
        sensor_field,
        dc_field,
        field_limit,
        voltage,
        displacement,
        margins,
        g_c,
        eta_c,
        hw.tan_psi,
        actuator_force,
        sensor_force,
        loads.static_force,
        loads.preload,
        loads.maximum_stress,
        hover,
        loads.link_force,
        drive.current,
        drive.apparent_power,
        drive.dissipated_power,
        drive.temperature_rise,
        hw.Fs,
        hw.F0,
        hw.F1,
        hw.link_compliance,
        g,
    )
    return (out, loads) if with_loads else out


# ------------------------------------------------------- higher-harmonic controller

#: Names of the constraints of the higher-harmonic controller, in the order of
#: :attr:`HHCEvaluation.constraints` (see :func:`evaluate_hhc`).
HHC_CONSTRAINTS = (
    "actuator_field",
    "sensor_field",
    "convergence",
    "rhombus_closing",
    "stack_length",
    "stack_in_diagonal",
    "stack_in_rhombus",
    "small_motion",
    "compressive_stress",
    "link_stress",
    "link_buckling",
    "joint_stress",
    "free_play",
    "heating",
    "reduction",
    "control_reduction",
)

#: The controllers :func:`optimise` designs for: the paper's loop (eq. 21) and the T-matrix loop of :mod:`piezoavc.hhc`.
CONTROLLERS = ("loop", "hhc")


@derived_function(modules="numpy", cse=True, fast_powers=True)
def _hhc_numeric():
    from .hhc import harmonic_response_symbolic

    T, z0, symbols = harmonic_response_symbolic()
    return symbols, [T, z0]


class HHCEvaluation(NamedTuple):
    """Designs under the higher-harmonic controller at the forcing (arrays, SI units).

    ``T`` ((m/s^2)/V) and ``z0`` (m/s^2) the plant's transfer and uncontrolled fuselage
    harmonic with the stacks' passive stiffness; ``command`` the converged command u (V);
    ``fuselage`` ``z0 + T u`` (m/s^2); ``passive_reduction_db`` what the stacks' passive
    stiffness alone does (u = 0) against the baseline; ``reduction_db`` with the command;
    ``displacement`` X1 - X2 (m); ``field_limit`` (V/m); ``force_per_volt`` f_V (N/V);
    ``constraints`` one row per name of :data:`HHC_CONSTRAINTS`.
    """

    designs: DesignArrays
    mass: np.ndarray
    stack_mass: np.ndarray
    link_mass: np.ndarray
    frame_mass: np.ndarray
    amplifier_mass: np.ndarray
    reduction_db: np.ndarray
    passive_reduction_db: np.ndarray
    actuator_field: np.ndarray
    sensor_field: np.ndarray
    field_limit: np.ndarray
    command: np.ndarray
    T: np.ndarray
    z0: np.ndarray
    fuselage: np.ndarray
    displacement: np.ndarray
    tan_psi: np.ndarray
    force_per_volt: np.ndarray
    actuator_force: np.ndarray
    sensor_force: np.ndarray
    static_force: np.ndarray
    preload: np.ndarray
    maximum_stress: np.ndarray
    hover_deflection: np.ndarray
    link_force: np.ndarray
    current: np.ndarray
    apparent_power: np.ndarray
    dissipated_power: np.ndarray
    temperature_rise: np.ndarray
    Fs: np.ndarray
    F0: np.ndarray
    F1: np.ndarray
    link_compliance: np.ndarray
    constraints: np.ndarray
    robust: RobustCheck | None = None

    @property
    def feasible(self) -> np.ndarray:
        return np.all(self.constraints <= 0.0, axis=0)

    def violations(self, index=0) -> dict:
        """``{name: g}`` of the constraints that design ``index`` violates (g > 0)."""
        return _violations(self.constraints, HHC_CONSTRAINTS, index)


HHCEvaluation.__doc__ += "\n    " + _COMMON_FIELDS + "\n"


def evaluate_hhc(designs, requirements: Requirements = Requirements()) -> HHCEvaluation:
    """Evaluate designs under the higher-harmonic (T-matrix) controller of :mod:`piezoavc.hhc`.

    The design's ``gain`` and ``phase_deg`` are not used (the command is not a feedback
    gain) and must be the defaults 0 and 180.

    The plant is the 2-DOF helicopter with the stacks' passive stiffness in parallel with
    the support, ``K0 = K + F_0`` (+ ``F^s`` with ``sensor_stack``), links in series, and
    the voltage as input, :func:`piezoavc.hhc.harmonic_response_symbolic`. The target is
    required twice: against the baseline helicopter without a device (``reduction``) and
    against the same helicopter with the stacks fitted but not driven
    (``control_reduction``): the passive stiffening earns no decibel.

    The command is the lightest converged command that meets both: the target
    fuselage harmonic is ``z_t = min(|a2_base|, |z0|) 10^(-target/20)``, and
    ``u = -s z0 / T``, ``s = max(0, 1 - z_t/|z0|)``, the fixed point of the weighted
    T-matrix law with ``R = |T|^2 z_t / (|z0| - z_t)``. The two reduction constraints
    are then met by construction; the field binds.

    Constraints (``g <= 0`` met): ``actuator_field`` |u| / t_piezo within the window of
    the ratings about the bias; ``sensor_field`` the open sensor stack within the AC
    rating (-1 without it); ``convergence`` the worst ``|lambda| - 1`` of the
    quasi-static loop with step 1 for every estimate ``|T^/T - 1| <= estimate_error``,
    ``e / (1 - e) - 1``; then the geometry, load-path and link constraints as in
    :func:`evaluate`, ``reduction`` and ``control_reduction``.

    See Also
    --------
    evaluate : the same designs under the feedback loop.
    piezoavc.hhc : the T-matrix controller.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> ev = dz.evaluate_hhc(dz.Design.paper(), dz.Requirements())
    >>> type(ev).__name__, ev.feasible.shape
    ('HHCEvaluation', (1,))
    """
    d = DesignArrays.of(designs)
    if np.any(d.gain != 0.0) or np.any(d.phase_deg != 180.0):
        raise ValueError(
            "designs for the higher-harmonic controller must have gain 0 and phase_deg 180 "
            "(the defaults): the T-matrix command is not a feedback gain"
        )
    if not requirements.perturbations:
        return _evaluate_hhc(d, requirements)
    return _robust(d, requirements, "hhc")


def _hhc_estimate(ev: HHCEvaluation):
    """The nominal controller: its estimate ``T^`` ((m/s^2)/V) and weight ``R`` (V^-2) whose fixed
    point is the nominal command, ``R = |T^|^2 z_t / (|z0| - z_t)`` (inf: no command)."""
    T_hat = ev.T
    z_t = np.abs(ev.fuselage)
    with np.errstate(divide="ignore", invalid="ignore"):
        R = np.where(np.abs(ev.command) > 0.0, np.abs(T_hat) ** 2 * z_t / (np.abs(ev.z0) - z_t), np.inf)
    return T_hat, R


def _evaluate_hhc(d: DesignArrays, req: Requirements, estimate=None, fixed_preload=None, hw=None, with_loads=False):
    """:func:`evaluate_hhc` in one system. ``estimate`` ``(T^, R)``: the command is the fixed
    point of the weighted T-matrix law with this (nominal) estimate in this (perturbed) system
    (:func:`piezoavc.hhc.converged_command`), and ``convergence`` is that loop's ``|lambda| - 1``
    with step 1 (:func:`piezoavc.hhc.eigenvalue`); ``fixed_preload`` as in ``_loads``; ``hw`` the
    designs' hardware in ``req`` if already computed; ``with_loads``: return ``(evaluation, loads)``."""
    h = req.helicopter
    hw = _hardware(d, req) if hw is None else hw
    f_V = hw.force_per_volt  # mechanism: the compliant rhombus's f_V
    K0 = h.K + hw.F0 + (hw.Fs if req.sensor_stack else 0.0)
    w = req.omega
    T, z0_per_newton = (
        np.asarray(v, dtype=complex) * np.ones(d.a.shape) for v in _hhc_numeric()(w, h.M_H, h.M_F, K0, h.C, f_V)
    )
    z0 = z0_per_newton * req.hub_load
    base = _baseline_a2(req) * req.hub_load / h.M_F
    # The target met with a 1e-9 relative margin, so that roundoff cannot miss it.
    if estimate is None:
        z_target = np.minimum(base, np.abs(z0)) * 10.0 ** (-req.target_db / 20.0) * (1.0 - 1e-9)
        scale = np.clip(1.0 - z_target / np.abs(z0), 0.0, 1.0)
        u = -scale * z0 / T
    else:
        T_hat, R = estimate
        finite = np.isfinite(R)
        R_used = np.where(finite, R, 0.0)
        u = np.where(finite, -np.conj(T_hat) * z0 / (np.conj(T_hat) * T + R_used), 0.0)  # hhc.converged_command
        lam = np.where(finite, 1.0 - (np.conj(T_hat) * T + R_used) / (np.abs(T_hat) ** 2 + R_used), 0.0)
    z = z0 + T * u
    with np.errstate(divide="ignore"):
        reduction = 20.0 * np.log10(base / np.abs(z))
    passive = 20.0 * np.log10(base / np.abs(z0))
    delta = (f_V * u + h.M_F * z) / (K0 + 1j * w * h.C)  # second row of the harmonic balance
    actuator_field = np.abs(u) / d.t_piezo
    sensor_field = np.abs(hw.phi_per_delta * delta) / d.t_piezo
    field_limit = field_window(req.ac_field_rating, req.dc_field_rating, np.full(d.a.shape, req.bias_field))
    actuator_force = np.abs(hw.actuator_load_per_delta * delta + hw.actuator_load_per_volt * u)
    sensor_force = np.abs(hw.sensor_load_per_delta * delta) if req.sensor_stack else np.zeros(d.a.shape)
    device_dynamic = (np.abs(hw.F0 * delta - f_V * u), np.abs(hw.Fs * delta))
    # At rest both stacks are short-circuited (the open sensor's charge leaks away), no DC voltage.
    zero = np.zeros(d.a.shape)
    Ks, hover, per_g, device_per_g, _ = _static_forces(hw, d, req, zero, False)
    if not req.sensor_stack:  # the actuator alone: K + F_0
        hover = _weight(h) / (h.K + hw.F0)
        per_g = (hw.actuator_load_per_delta * hover, zero)
        device_per_g = (hw.F0 * hover, zero)
    loads = _loads(
        hw,
        d,
        req,
        (actuator_force, sensor_force),
        per_g,
        device_dynamic,
        device_per_g,
        hover,
        req.sensor_stack,
        fixed_preload,
    )
    links = _link_checks(loads, d, req)
    drive = _drive(u, zero, d, hw, req)
    e = req.estimate_error
    worst = e / (1.0 - e) if e < 1.0 else math.inf
    convergence = np.full(d.a.shape, min(worst, 2.0) - 1.0) if estimate is None else np.abs(lam) - 1.0
    motion = np.abs(delta) + hover
    play = _free_play(hw, d, req, delta, device_dynamic, device_per_g, 2 if req.sensor_stack else 1)
    joint = _joint_check(loads, hw, d, req, delta)
    common = _common_rows(hw, d, req, loads, links, drive.temperature_rise, motion, play, joint)
    g = np.stack(
        [
            actuator_field / field_limit - 1.0,
            sensor_field / req.ac_field_rating - 1.0 if req.sensor_stack else -np.ones(d.a.shape),
            convergence,
            *common,
            (req.target_db - reduction) / 20.0,
            (req.target_db - (reduction - passive)) / 20.0,
        ]
    )
    count = 2.0 if req.sensor_stack else 1.0
    mass = count * (hw.stack_mass + hw.link_mass) + loads.frame_mass + drive.amplifier_mass
    out = HHCEvaluation(
        d,
        mass,
        hw.stack_mass,
        hw.link_mass,
        loads.frame_mass,
        drive.amplifier_mass,
        reduction,
        passive,
        actuator_field,
        sensor_field,
        field_limit,
        u,
        T,
        z0,
        z,
        delta,
        hw.tan_psi,
        f_V,
        actuator_force,
        sensor_force,
        loads.static_force,
        loads.preload,
        loads.maximum_stress,
        hover,
        loads.link_force,
        drive.current,
        drive.apparent_power,
        drive.dissipated_power,
        drive.temperature_rise,
        hw.Fs,
        hw.F0,
        hw.F1,
        hw.link_compliance,
        g,
    )
    return (out, loads) if with_loads else out


# ------------------------------------------------------------------------ robust evaluation

#: Constraints judged in every perturbed system of ``Requirements.perturbations`` (the others,
#: geometry and the reduction target, are the nominal design's): the device must hold in each.
ROBUST_CONSTRAINTS = (
    "actuator_field",
    "sensor_field",
    "stability",
    "phase_margin",
    "delay_margin",
    "no_stiffening",
    "convergence",
    "small_motion",
    "compressive_stress",
    "link_stress",
    "link_buckling",
    "joint_stress",
    "free_play",
    "heating",
)


class _CaseHelicopter(NamedTuple):
    """The helicopters of many perturbed systems at once (arrays, one row per system), read as
    :class:`~piezoavc.dynamics.Helicopter` is: the same derived quantities by the same formulas."""

    M_H: np.ndarray
    M_F: np.ndarray
    K: np.ndarray
    C: np.ndarray

    @property
    def omega_ref(self):
        return np.sqrt(self.K / self.M_F)

    @property
    def C_ref(self):
        return 2.0 * self.M_F * self.omega_ref

    @property
    def zeta(self):
        return self.C / self.C_ref

    @property
    def mu(self):
        return self.M_H / self.M_F


class _Cases:
    """The perturbed systems of ``requirements`` for the rows of ``factors``, all at once (internal).

    Reads as the :class:`Requirements` that :func:`perturbed_requirements` makes of each row,
    stacked: the helicopter's ``K``, ``C``, ``M_H``, ``M_F`` (a :class:`_CaseHelicopter`) and
    the forcing ``omega`` are columns (rows, 1) that broadcast against designs tiled to
    (rows, designs); every other field is ``requirements``'s. The ceramic's constants enter
    through the designs' hardware only, which the caller computes per material
    (:func:`_robust`), so ``material`` is not readable here. Each per-case scalar the
    one-system code computes outside NumPy's arrays (the baseline's response, the lags at the
    forcing) is computed per case with the same scalar code (:func:`_baseline_a2`, :func:`_lag`).
    """

    def __init__(self, requirements: Requirements, factors, omega=None):
        f = np.asarray(factors, dtype=float)
        column = {name: f[:, [i]] for i, name in enumerate(PERTURBED_PARAMETERS)}
        h = requirements.helicopter
        self._base = requirements
        self.factors = f
        self.helicopter = _CaseHelicopter(*(getattr(h, name) * column[name] for name in ("M_H", "M_F", "K", "C")))
        self.omega = requirements.omega * column["omega"] if omega is None else omega
        self._omega_given = omega is not None
        self.perturbations = ()

    def __getattr__(self, name):
        if name.startswith("__") or name == "_base":
            raise AttributeError(name)
        if name == "material":
            raise TypeError("the stacked cases carry no material: their hardware is computed per material")
        return getattr(self._base, name)

    @property
    def r(self):
        return self.omega / self.helicopter.omega_ref

    def systems(self) -> list:
        """Each case as its own :class:`Requirements` (:func:`perturbed_requirements`, at this forcing)."""
        out = [perturbed_requirements(self._base, row) for row in self.factors]
        if self._omega_given:
            out = [real.with_(omega=float(w)) for real, w in zip(out, np.broadcast_to(self.omega, (len(out), 1))[:, 0])]
        return out

    def at_omega(self, omega: float) -> _Cases:
        """The same systems with the forcing ``omega`` (rad/s, one for all)."""
        return _Cases(self._base, self.factors, omega=omega)


def _weight(h):
    """The fuselage's weight across the support in hover (N): :func:`piezoavc.loadpath.support_load`."""
    # support_load(h, 1.0) without its checks: share * n * M_F * g with share = n = 1 (exact).
    return h.M_F * _loadpath.GRAVITY


def _lag(lags: LoopLags, omega):
    """The lags' response at the forcing ``omega`` (rad/s): a complex, or per case (the same scalar code)."""
    if np.ndim(omega) == 0:
        return complex(lags.response(omega))
    omega = np.asarray(omega, dtype=float)
    return np.array([complex(lags.response(float(w))) for w in omega.ravel()]).reshape(omega.shape)


def _baseline_a2(req) -> float | np.ndarray:
    """``|a2|`` of the baseline helicopter (no device) at the forcing, in the paper's units; per case for
    :class:`_Cases` (each by the one-system scalar code)."""
    h = req.helicopter
    response = _response_numeric()
    if not isinstance(req, _Cases):
        return abs(complex(response(req.r, h.mu, h.zeta, 0.0)[2]))
    r, mu, zeta = np.broadcast_arrays(req.r, h.mu, h.zeta)
    values = [
        abs(complex(response(float(a), float(b), float(c), 0.0)[2]))
        for a, b, c in zip(r.ravel(), mu.ravel(), zeta.ravel())
    ]
    return np.array(values).reshape(r.shape)


def _margin_rows(margins: Margins, req, shape) -> list:
    """The constraint rows ``gain_margin``, ``phase_margin``, ``delay_margin`` of :data:`CONSTRAINTS`."""
    return [
        req.gain_margin / margins.gain - 1.0,
        np.where(np.isfinite(margins.phase_deg), 1.0 - margins.phase_deg / req.phase_margin_deg, -1.0)
        if req.phase_margin_deg > 0
        else -np.ones(shape),
        np.where(np.isfinite(margins.delay), req.delay_margin / margins.delay - 1.0, -1.0),
    ]


def _case_margins(g_c, eta_c, K0, F1, req: _Cases) -> Margins:
    """:func:`loop_margins` of loops each in its own system of ``req`` (the realisation tuned at one
    ``req.omega``): :func:`piezoavc.control.margins_array` with the helicopter per loop."""
    from .control import _margins_of_rows

    if np.ndim(req.omega) != 0:
        raise ValueError("the stacked margins need one tuning frequency omega for all cases")
    h = req.helicopter
    shape = np.shape(g_c)
    m_r = h.M_H * h.M_F / (h.M_H + h.M_F)
    width = np.minimum(np.maximum(20.0 * h.C / (2.0 * np.sqrt(h.K * m_r)), 0.02), 0.5)

    def rows(v):
        return np.ascontiguousarray(np.broadcast_to(v, shape), dtype=float).ravel()

    m = _margins_of_rows(
        rows(g_c),
        rows(eta_c),
        rows(np.maximum(K0, 1.0)),
        rows(F1),
        rows(m_r),
        rows(h.C),
        rows(width),
        float(req.omega),
        req.lags,
        req.rolloff,
    )
    return Margins(*(np.reshape(v, shape) for v in m))


def _tiled(d: DesignArrays, count: int) -> DesignArrays:
    """The designs repeated for ``count`` systems: fields of shape (count, designs)."""
    return DesignArrays(*(np.tile(np.asarray(v), (count, 1)) for v in d))


def _nominal_requirements(req: Requirements) -> Requirements:
    """``req`` without its perturbations (kept for the few requirements a search evaluates again and again)."""
    try:
        return _nominal_kept(req)
    except TypeError:  # a field that cannot be hashed: not kept
        return req.with_(perturbations=())


@lru_cache(maxsize=16)
def _nominal_kept(req: Requirements) -> Requirements:
    return req.with_(perturbations=())


#: Above this many perturbed systems :func:`_robust` evaluates them together (:class:`_Cases`).
_STACKED_CASES = 16


@lru_cache(maxsize=4096)
def _case_systems(nominal: Requirements, row: tuple) -> tuple:
    """``(real, real at the nominal forcing)``: the perturbed system of ``row`` (:func:`perturbed_requirements`)
    and the same with the nominal forcing, kept per process (the search asks for the same few at every step)."""
    real = perturbed_requirements(nominal, row)
    return real, real.with_(omega=nominal.omega)


class _CaseRuns(NamedTuple):
    """The fields of per-system evaluations that :func:`_robust` combines, stacked over the systems
    (axis 1 of ``constraints`` and ``preload``, axis 0 of the others)."""

    constraints: np.ndarray
    preload: np.ndarray
    apparent_power: np.ndarray
    reduction_db: np.ndarray


class _CaseEnds(NamedTuple):
    """The stacks' static ends and dynamic amplitudes (``_Loads.ends``), stacked over the systems."""

    ends: tuple


def _stacked_runs(runs) -> tuple:
    """``(evaluation, loads)`` pairs of one system each, as the stacked evaluation's fields."""
    evs, loads = [e for e, _ in runs], [l_ for _, l_ in runs]
    ev = _CaseRuns(
        np.stack([e.constraints for e in evs], axis=1),
        np.stack([e.preload for e in evs], axis=1),
        np.stack([e.apparent_power for e in evs]),
        np.stack([e.reduction_db for e in evs]),
    )
    ends = tuple(
        tuple(np.stack([l_.ends[k][j] for l_ in loads]) for j in range(len(loads[0].ends[k])))
        for k in range(len(loads[0].ends))
    )
    return ev, _CaseEnds(ends)


def _robust(d: DesignArrays, req: Requirements, controller: str):
    """The nominal design, with its nominal controller, in every perturbed system of ``req``.

    Each row of ``req.perturbations`` is a real system (:func:`perturbed_requirements`). The
    higher-harmonic controller keeps its nominal estimate ``T^`` and weight ``R`` and
    converges to a new command there; the paper's loop keeps its realisation, tuned at the
    nominal forcing: at the perturbed forcing it realises another gain (``_realised_gain``),
    and its margins are those of the perturbed plant with the nominal controller. The frame
    carries the largest preload any system needs (each system's compression recomputed
    with it), the amplifier is rated for the largest apparent power; every constraint of
    :data:`ROBUST_CONSTRAINTS` is the worst over the nominal and the perturbed systems.

    The hardware is computed once per perturbed material. More than :data:`_STACKED_CASES`
    systems (the check of a design in all the corners) are evaluated together
    (:class:`_Cases`: the designs tiled over the systems): element by element the same
    arithmetic as one system at a time, except that NumPy's vectorised loops may round a
    complex product of broadcast arrays in the last bit. Fewer (the search's sub-problems,
    whose path a last-bit change could steer) are evaluated one at a time.
    """
    names = HHC_CONSTRAINTS if controller == "hhc" else CONSTRAINTS
    nominal_req = _nominal_requirements(req)
    factors = np.array(req.perturbations)
    count = len(factors)
    columns = [PERTURBED_PARAMETERS.index(name) for name in _MATERIAL_PERTURBED]
    per_material = {}
    for row in factors:
        key = tuple(row[columns])
        if key not in per_material:
            per_material[key] = _hardware(d, req, _perturbed_material(req.material, key))
    case_hw = [per_material[tuple(row[columns])] for row in factors]
    stacked = count > _STACKED_CASES
    if stacked:
        hw = _Hardware(*(np.stack(values) for values in zip(*case_hw)))
        cases = _Cases(req, factors)
        tiled = _tiled(d, count)
    else:
        systems = [_case_systems(nominal_req, tuple(row)) for row in req.perturbations]
    margin_rows = (
        [names.index(n) for n in ("stability", "phase_margin", "delay_margin")] if controller == "loop" else []
    )

    def plant_margins(real_at, hw_, d_):
        # The plant's margins: the nominal controller, tuned at the nominal forcing, in the system.
        K0 = real_at.helicopter.K + hw_.Fs + hw_.F0
        with np.errstate(divide="ignore", invalid="ignore"):
            rows_ = np.stack(
                _margin_rows(loop_margins(d_.gain, d_.phase_deg, K0, hw_.F1, real_at), real_at, d_.a.shape)
            )
        return np.where(np.isnan(rows_), 1.0, rows_)

    if controller == "hhc":
        base = _evaluate_hhc(d, nominal_req, with_loads=True)
        estimate = _hhc_estimate(base[0])
        if stacked:
            ev, loads = _evaluate_hhc(tiled, cases, estimate, hw=hw, with_loads=True)
        else:
            ev, loads = _stacked_runs(
                [_evaluate_hhc(d, real, estimate, hw=h_, with_loads=True) for (real, _), h_ in zip(systems, case_hw)]
            )
    elif not stacked:
        base = _evaluate_loop(d, nominal_req, with_loads=True)
        runs = []
        for (real, real_at), h_ in zip(systems, case_hw):
            e, l_ = _evaluate_loop(_realised_gain(d, req, real.omega), real, hw=h_, with_loads=True, margins=False)
            g = e.constraints.copy()
            g[margin_rows] = plant_margins(real_at, h_, d)
            runs.append((e._replace(constraints=g), l_))
        ev, loads = _stacked_runs(runs)
    else:
        base = _evaluate_loop(d, nominal_req, with_loads=True)
        realised = _realised_gain(tiled, req, cases.omega)
        ev, loads = _evaluate_loop(realised, cases, hw=hw, with_loads=True, margins=False)
        g = ev.constraints.copy()
        g[margin_rows] = plant_margins(cases.at_omega(req.omega), hw, tiled)
        ev = ev._replace(constraints=g)

    nominal, nominal_loads = base
    preload = np.maximum(nominal.preload, ev.preload.max(axis=1))
    stress_row = names.index("compressive_stress")
    limit = req.load_path.compressive_stress_limit
    nominal_g = nominal.constraints.copy()
    nominal_g[stress_row] = _restressed(nominal_loads, preload, d, req)[0] / limit - 1.0
    case_g = ev.constraints.copy()
    case_g[stress_row] = _restressed(loads, preload, tiled if stacked else d, req)[0] / limit - 1.0
    rows = [i for i, n in enumerate(names) if n in ROBUST_CONSTRAINTS]
    fixed = [i for i in range(len(names)) if i not in rows]
    per_case = np.ascontiguousarray(np.moveaxis(case_g, 1, 0))  # (cases, constraints, designs)
    per_case[:, fixed] = nominal_g[fixed]
    g = nominal_g.copy()
    g[rows] = np.maximum(nominal_g[rows], per_case[:, rows].max(axis=0))
    stress, frame_mass = _restressed(nominal_loads, preload, d, req)
    apparent = np.maximum(nominal.apparent_power, ev.apparent_power.max(axis=0))
    amplifier = apparent / req.electrical.specific_power
    reductions = ev.reduction_db
    row = names.index("convergence" if controller == "hhc" else "stability")
    reductions = np.where(
        per_case[:, row] >= 0.0 if controller == "hhc" else per_case[:, row] > 0.0, np.nan, reductions
    )
    return nominal._replace(
        constraints=g,
        mass=nominal.mass - nominal.frame_mass - nominal.amplifier_mass + frame_mass + amplifier,
        frame_mass=frame_mass,
        amplifier_mass=amplifier,
        apparent_power=apparent,
        preload=preload,
        maximum_stress=stress,
        robust=RobustCheck(np.array(req.perturbations), per_case, reductions),
    )


# ------------------------------------------------------------------------- optimiser

#: Bounds of the optimiser's variables: ``n_piezo``, ``t_piezo`` (m), ``t_metal`` (m),
#: ``diameter`` (m), ``log10 tan(Psi)``, ``log10`` of the link thickness (m; the width is
#: twice it), and the closed-loop support stiffness at the forcing
#: ``kappa = (K + F-tilde)/K`` (real and imaginary parts), from which the gain follows,
#: ``G = (K (kappa - 1) - F^s - F_0)/F_1`` (20)-(21). The diagonal is the stack
#: (``b`` = stack length: a longer b only adds link mass) and ``a`` closes the rhombus.
SEARCH_BOUNDS = MappingProxyType(
    {
        "n_piezo": (1, 600),
        "t_piezo": (0.1e-3, 2.0e-3),
        "t_metal": (0.05e-3, 1.0e-3),
        "diameter": (1.0e-3, 0.15),
        "log10_tan_psi": (-2.5, 0.5),
        "log10_link_thickness": (-3.7, -1.3),
        "kappa_real": (0.0, 1.0),
        "kappa_imag": (-1.0, 1.0),
    }
)

#: Bounds for the higher-harmonic controller: the first six of :data:`SEARCH_BOUNDS`.
HHC_SEARCH_BOUNDS = MappingProxyType({k: v for k, v in SEARCH_BOUNDS.items() if not k.startswith("kappa")})


def _geometry(x):
    n = np.round(x[0])
    t_p, t_m, diameter, log_tan, log_link = x[1:6]
    b = n * t_p + (n + 1) * t_m
    a = 0.5 * b * np.sqrt(1.0 + (10.0**log_tan) ** 2)
    thickness = 10.0**log_link
    return n, t_p, t_m, diameter, a, b, 2.0 * thickness, thickness


def hhc_search_designs(x, req: Requirements | None = None) -> DesignArrays:
    """Designs from optimiser variables ``x`` of shape (6, S) (see :data:`HHC_SEARCH_BOUNDS`); b is the stack.

    See Also
    --------
    search_designs : the loop's designs, with gain and phase.
    HHC_SEARCH_BOUNDS : the variables' bounds.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> import numpy as np
    >>> x = np.array([low for low, high in dz.HHC_SEARCH_BOUNDS.values()])[:, None]
    >>> designs = dz.hhc_search_designs(x)
    >>> type(designs).__name__, designs.length.shape
    ('DesignArrays', (1,))
    """
    n, t_p, t_m, diameter, a, b, width, thickness = _geometry(np.asarray(x, dtype=float))
    return DesignArrays(n, t_p, t_m, diameter, a, b, np.zeros_like(b), np.full_like(b, 180.0), width, thickness)


def search_designs(x, req: Requirements) -> DesignArrays:
    """Designs from optimiser variables ``x`` of shape (8, S) (see :data:`SEARCH_BOUNDS`).

    See Also
    --------
    hhc_search_designs : the same without a feedback gain.
    SEARCH_BOUNDS : the variables' bounds.
    optimise : the search that uses it.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> import numpy as np
    >>> x = np.array([low for low, high in dz.SEARCH_BOUNDS.values()])[:, None]
    >>> designs = dz.search_designs(x, dz.Requirements())
    >>> type(designs).__name__, designs.length.shape
    ('DesignArrays', (1,))
    """
    x = np.asarray(x, dtype=float)
    n, t_p, t_m, diameter, a, b, width, thickness = _geometry(x)
    kappa_re, kappa_im = x[6:8]
    zero = np.zeros_like(b)
    hw = _hardware(DesignArrays(n, t_p, t_m, diameter, a, b, zero, zero + 180.0, width, thickness), req)
    K = req.helicopter.K
    G = (K * (kappa_re + 1j * kappa_im - 1.0) - hw.Fs - hw.F0) / hw.F1
    return DesignArrays(n, t_p, t_m, diameter, a, b, np.abs(G), np.degrees(np.angle(G)) % 360.0, width, thickness)


def _encode(design: Design, req: Requirements) -> np.ndarray:
    """Optimiser variables of a design whose diagonal is its stack."""
    ev = evaluate(design, req)
    G = design.gain * np.exp(1j * np.deg2rad(design.phase_deg))
    kappa = 1.0 + (ev.Fs[0] + ev.F0[0] + ev.F1[0] * G) / req.helicopter.K
    return np.array(
        [
            design.n_piezo,
            design.t_piezo,
            design.t_metal,
            design.diameter,
            math.log10(float(ev.tan_psi[0])),
            math.log10(design.link_thickness),
            kappa.real,
            kappa.imag,
        ]
    )


class DesignResult(NamedTuple):
    """Outcome of :func:`optimise`.

    ``design`` is the lightest feasible design found, or the least-violating one when
    ``feasible`` is False; ``evaluation`` its :class:`Evaluation`; ``violations`` maps
    each violated constraint to its value (empty when feasible); ``binding`` names the
    constraints within ``1e-3`` of their limit (except those the search coordinates
    meet by construction); ``evaluations`` counts the constraint evaluations.
    """

    design: Design
    feasible: bool
    mass: float
    evaluation: Evaluation
    violations: dict
    binding: tuple
    requirements: Requirements
    evaluations: int
    message: str


#: Constraints that the optimiser's coordinates meet by construction (b is the stack, a closes the rhombus).
_BY_CONSTRUCTION = ("rhombus_closing", "stack_in_diagonal")
#: The same for the higher-harmonic controller (and its command meets the target).
_HHC_BY_CONSTRUCTION = ("rhombus_closing", "stack_in_diagonal", "reduction", "control_reduction")


def _binding(evaluation, tol: float = 1e-3) -> tuple:
    hhc = isinstance(evaluation, HHCEvaluation)
    names, skip = (HHC_CONSTRAINTS, _HHC_BY_CONSTRUCTION) if hhc else (CONSTRAINTS, _BY_CONSTRUCTION)
    g = evaluation.constraints[:, 0]
    return tuple(name for name, value in zip(names, g) if -tol < value <= 0.0 and name not in skip)


def evaluate_for(controller: str, designs, requirements: Requirements = Requirements()):
    """:func:`evaluate` (``controller="loop"``) or :func:`evaluate_hhc` (``"hhc"``).

    See Also
    --------
    evaluate : the feedback loop's evaluation.
    evaluate_hhc : the T-matrix controller's evaluation.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> type(dz.evaluate_for("hhc", dz.Design.paper())).__name__
    'HHCEvaluation'
    """
    controller = _validate.choice("controller", controller, CONTROLLERS)
    return (evaluate if controller == "loop" else evaluate_hhc)(designs, requirements)


def optimise(
    requirements: Requirements = Requirements(),
    seed: int = 0,
    popsize: int = 15,
    maxiter: int = 200,
    tol: float = 1e-3,
    refine: bool = True,
    x0: Design | None = None,
    controller: str = "loop",
    robust_rounds: int = 8,
) -> DesignResult:
    """Lightest design (total mass, kg) meeting ``requirements``.

    :func:`scipy.optimize.differential_evolution` over :data:`SEARCH_BOUNDS` (integral
    ``n_piezo``, vectorised evaluation, Lampinen's constraint handling, ``seed`` for
    reproducibility; ``popsize``, ``maxiter`` and ``tol`` are its own), then, with
    ``refine``, SLSQP on the continuous variables at the same ``n_piezo``; the refined
    design is kept only if it is feasible and lighter. ``controller="hhc"`` designs for
    the higher-harmonic controller instead (:func:`evaluate_hhc`, :data:`HHC_SEARCH_BOUNDS`).

    With ``requirements.perturbations`` the design must meet :data:`ROBUST_CONSTRAINTS` in
    every perturbed system too. The search is the cutting-plane scenario method: it
    optimises against the nominal system and the perturbed systems found binding so far,
    evaluates the optimum in all of them, adds the worst one it violates and repeats, at
    most ``robust_rounds`` times; the result is judged (``feasible``, ``violations``,
    ``evaluation``) against every perturbed system.

    See Also
    --------
    pareto_front : one optimisation per reduction target.
    evaluate_for : the evaluation it minimises the mass under.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> req = dz.Requirements(hub_load=250.0, target_db=6.0, zeta=0.02)
    >>> result = dz.optimise(req, seed=3, popsize=5, maxiter=5, refine=False)  # a tiny search
    >>> type(result).__name__, type(result.design).__name__
    ('DesignResult', 'Design')
    """
    req = requirements
    seed = _validate.integer_at_least("seed", seed, 0)
    popsize = _validate.integer_at_least("popsize", popsize, 5)
    maxiter = _validate.integer_at_least("maxiter", maxiter, 1)
    tol = _validate.positive("tol", tol)
    controller = _validate.choice("controller", controller, CONTROLLERS)
    rounds = _validate.integer_at_least("robust_rounds", robust_rounds, 1)
    options = dict(seed=seed, popsize=popsize, maxiter=maxiter, tol=tol, refine=refine)
    if not req.perturbations:
        return _search(req, x0=x0, hhc=controller == "hhc", **options)
    # Robust: the cutting-plane (active-set) scenario method. Optimise against the nominal
    # system and the perturbed systems found binding so far, check the optimum in every
    # perturbed system, add the worst one that it violates, and repeat.
    cases = np.array(req.perturbations)
    active: list[int] = []
    count, start, result = 0, x0, None
    for round_ in range(rounds):
        sub = req.with_(perturbations=tuple(map(tuple, cases[active])) if active else ())
        result = _search(sub, x0=start, hhc=controller == "hhc", **options)
        count += result.evaluations
        if not result.feasible and not active:
            # No design meets even the nominal system: the perturbed ones cannot change that.
            return result._replace(
                evaluations=count, message=f"{result.message}; infeasible nominally (perturbed systems not checked)"
            )
        full = evaluate_for(controller, result.design, req)
        names = HHC_CONSTRAINTS if controller == "hhc" else CONSTRAINTS
        robust_rows = [i for i, n in enumerate(names) if n in ROBUST_CONSTRAINTS]
        worst = full.robust.constraints[:, robust_rows, 0].max(axis=1)
        worst[active] = -np.inf
        done = bool(full.feasible[0]) or not result.feasible or worst.max() <= 0.0
        result = DesignResult(
            result.design,
            bool(full.feasible[0]),
            float(full.mass[0]),
            full,
            full.violations(0),
            _binding(full) if full.feasible[0] else (),
            req,
            count,
            f"{result.message}; robust round {round_ + 1}: {len(active)} perturbed system(s) in the search, "
            f"{len(cases)} checked",
        )
        if done:
            break
        active.append(int(np.argmax(worst)))
        start = result.design
    return result


def _search(req: Requirements, seed, popsize, maxiter, tol, refine, x0, hhc) -> DesignResult:
    """:func:`_optimise_once`, whose results are kept in the process (:func:`_kept_search`).

    The same search is asked for again: chapter 11's nominal 10 dB design at 1 kN is the
    first round (the nominal system alone) of its robust 10 dB design at 1 kN. A search is
    a deterministic function of its arguments (the seed fixes differential evolution), so
    the kept result is the one the search would give again, bit for bit; each caller gets
    its own copy. Requirements that cannot be hashed are searched every time.
    """
    import copy

    arguments = (req, seed, popsize, maxiter, tol, refine, x0, hhc)
    try:
        hash(arguments)
    except TypeError:
        return _optimise_once(*arguments)
    return copy.deepcopy(_kept_search(*arguments))


@lru_cache(maxsize=64)
def _kept_search(req, seed, popsize, maxiter, tol, refine, x0, hhc) -> DesignResult:
    return _optimise_once(req, seed, popsize, maxiter, tol, refine, x0, hhc)


def _optimise_once(req: Requirements, seed, popsize, maxiter, tol, refine, x0, hhc) -> DesignResult:
    """One search of :func:`optimise` against ``req`` (its perturbations included in every evaluation)."""
    from scipy.optimize import NonlinearConstraint, differential_evolution, minimize

    bounds = list((HHC_SEARCH_BOUNDS if hhc else SEARCH_BOUNDS).values())
    to_designs, judge = (hhc_search_designs, evaluate_hhc) if hhc else (search_designs, evaluate)
    names, skip = (HHC_CONSTRAINTS, _HHC_BY_CONSTRUCTION) if hhc else (CONSTRAINTS, _BY_CONSTRUCTION)
    kept = [i for i, name in enumerate(names) if name not in skip]
    count = [0]
    last = [None]
    # The masses and constraint rows of the latest points: the objective and the constraints
    # ask for the same points (the population, and SLSQP's finite differences of both at the
    # same steps), and differential evolution asks for the masses of the feasible trials after
    # the constraints of all of them: those columns of an evaluated population are taken from
    # it (``columns``, the latest population's), not evaluated again.
    memo = {}
    columns = {}

    def run(x):
        x = np.asarray(x, dtype=float)
        squeeze = x.ndim == 1
        x = x.reshape(len(bounds), -1)
        key = x.tobytes()
        if key != last[0]:  # a new point asked for (counted as one evaluation per design)
            last[0] = key
            count[0] += x.shape[1]
        if key not in memo:
            if len(memo) >= 64:
                del memo[next(iter(memo))]
            column_keys = [x[:, j].tobytes() for j in range(x.shape[1])]
            if x.shape[1] > 1 and all(k in columns for k in column_keys):
                found = [columns[k] for k in column_keys]
                memo[key] = (np.array([m for m, _ in found]), np.stack([g for _, g in found], axis=1))
            else:
                ev = judge(to_designs(x, req), req)
                memo[key] = (ev.mass, np.clip(ev.constraints[kept], -10.0, 10.0))
                if x.shape[1] > 1:
                    mass, rows = memo[key]
                    columns.clear()
                    columns.update((k, (mass[j], rows[:, j])) for j, k in enumerate(column_keys))
        return memo[key], squeeze

    def objective(x):
        (mass, _), squeeze = run(x)
        return mass[0] if squeeze else mass

    def constraint(x):
        (_, rows), squeeze = run(x)
        return rows[:, 0] if squeeze else rows

    integrality = np.array([True] + [False] * (len(bounds) - 1))
    if x0 is None:
        start = None
    else:
        encoded = (
            _encode(x0, req)[: len(bounds)]
            if not hhc
            else np.array(
                [
                    x0.n_piezo,
                    x0.t_piezo,
                    x0.t_metal,
                    x0.diameter,
                    math.log10(float(evaluate_hhc(dataclasses.replace(x0, gain=0.0, phase_deg=180.0), req).tan_psi[0])),
                    math.log10(x0.link_thickness),
                ]
            )
        )
        start = np.clip(encoded, [b[0] for b in bounds], [b[1] for b in bounds])
    result = differential_evolution(
        objective,
        bounds,
        constraints=NonlinearConstraint(constraint, -np.inf, 0.0),
        integrality=integrality,
        vectorized=True,
        updating="deferred",
        rng=seed,
        popsize=popsize,
        maxiter=maxiter,
        polish=False,
        tol=tol,
        x0=start,
    )
    best = result.x
    best_ev = judge(to_designs(best[:, None], req), req)
    message = result.message
    if refine and best_ev.feasible[0]:
        n = best[0]
        lower = np.array([b[0] for b in bounds[1:]])
        upper = np.array([b[1] for b in bounds[1:]])
        scale = upper - lower

        def full(y):
            return np.concatenate([[n], lower + y * scale])

        local = minimize(
            lambda y: float(objective(full(y))),
            (best[1:] - lower) / scale,
            method="SLSQP",
            bounds=[(0.0, 1.0)] * len(lower),
            # Tightened by 1e-8 so that the refined design is strictly feasible.
            constraints={"type": "ineq", "fun": lambda y: -constraint(full(y)) - 1e-8},
            options={"maxiter": 200, "ftol": 1e-10},
        )
        candidate = full(np.clip(local.x, 0.0, 1.0))
        cand_ev = judge(to_designs(candidate[:, None], req), req)
        if cand_ev.feasible[0] and cand_ev.mass[0] < best_ev.mass[0]:
            best, best_ev = candidate, cand_ev
            message = f"{message}; refined by SLSQP ({local.message})"
    design = best_ev.designs.design(0)
    feasible = bool(best_ev.feasible[0])
    return DesignResult(
        design,
        feasible,
        float(best_ev.mass[0]),
        best_ev,
        best_ev.violations(0),
        _binding(best_ev) if feasible else (),
        req,
        count[0],
        str(message),
    )


# ---------------------------------------------------------------------- Pareto front


def aris_mass_for_reduction(
    target_db, requirements: Requirements = Requirements(), lever_ratio: float = 12.5
) -> np.ndarray:
    """Smallest ARIS absorber mass (kg) whose fuselage reduction at the forcing reaches ``target_db``.

    The reduction grows from 0 at ``M_A = 0`` to the anti-resonance mass
    (:func:`piezoavc.robustness.optimum_absorber_mass`); the root below it is found with
    Brent's method. ``nan`` where the target exceeds the anti-resonance's reduction.
    The lever is massless (the paper's model), so this is the absorber alone.

    See Also
    --------
    rigid_reduction_db : the largest reduction any device reaches.
    piezoavc.passive_response : the ARIS model, eqs. (26)-(27).

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> mass = dz.aris_mass_for_reduction([6.0], dz.Requirements())
    >>> mass.shape, bool(0.0 < mass[0] < 1.0)  # kg
    ((1,), True)
    """
    targets = _validate.finite_array("target_db", target_db, unit="dB")
    req = requirements
    out = np.full(targets.shape, np.nan)
    for index, target in np.ndenumerate(targets):
        out[index] = _aris_mass(float(target), float(req.r), req.helicopter, float(lever_ratio))
    return out


@lru_cache(maxsize=256)
def _aris_peak(r: float, h: Helicopter, lever_ratio: float) -> tuple:
    """``(anti-resonance mass (kg), its reduction (dB))`` of :func:`aris_mass_for_reduction`, kept per
    process (the fronts of several hub loads ask for the same: the ARIS does not depend on the load)."""
    from .robustness import optimum_absorber_mass

    best = optimum_absorber_mass(r, h, lever_ratio)
    return best, _aris_reduction(best, r, h, lever_ratio)


def _aris_reduction(mass, r: float, h: Helicopter, lever_ratio: float):
    from .dynamics import passive_response

    base = abs(complex(_response_numeric()(r, h.mu, h.zeta, 0.0)[2]))
    return 20.0 * np.log10(base / abs(complex(passive_response(r, mass, lever_ratio, h).a2)))


@lru_cache(maxsize=1024)
def _aris_mass(target: float, r: float, h: Helicopter, lever_ratio: float) -> float:
    """One target of :func:`aris_mass_for_reduction` (kept per process as :func:`_aris_peak`)."""
    from scipy.optimize import brentq

    if target <= 0.0:
        return 0.0
    best, peak = _aris_peak(r, h, lever_ratio)
    if target > peak:
        return math.nan
    return brentq(lambda m: _aris_reduction(m, r, h, lever_ratio) - target, 0.0, best, xtol=1e-12)


def rigid_reduction_db(requirements: Requirements = Requirements()) -> float:
    """Fuselage reduction (dB) at the forcing when hub and fuselage are joined rigidly.

    The limit ``beta -> inf`` of the active model (eqs. 22-25): the whole helicopter
    moves as one mass, ``|a2| -> 1/(1 + mu)`` in the paper's units.

    See Also
    --------
    aris_mass_for_reduction : the passive mass for a given reduction.
    pareto_front : the reductions a design can be asked for.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> round(dz.rigid_reduction_db(dz.Requirements()), 2)  # dB
    13.48
    """
    req = requirements
    h = req.helicopter
    base = abs(complex(_response_numeric()(req.r, h.mu, h.zeta, 0.0)[2]))
    rigid = abs(complex(_response_numeric()(req.r, h.mu, h.zeta, 1e12)[2]))
    return float(20.0 * np.log10(base / rigid))


class ParetoFront(NamedTuple):
    """Lightest feasible mass (kg, nan if none) against the reduction target (dB)."""

    targets_db: np.ndarray
    mass: np.ndarray
    results: tuple
    aris_mass: np.ndarray
    requirements: Requirements


def pareto_front(targets_db, requirements: Requirements = Requirements(), seed: int = 0, **options) -> ParetoFront:
    """Epsilon-constraint sweep: the lightest design for each reduction target (dB).

    :func:`optimise` runs once per target (``options`` go to it); since a design that
    meets a target meets every lower one, each target then keeps the lightest of its own
    optimum and the feasible optima of the higher targets (re-evaluated), so the front
    cannot rise as the target falls. Results are in increasing order of the target.
    ``options["controller"]`` (default ``"loop"``) picks the controller, as in :func:`optimise`.

    See Also
    --------
    optimise : one point of the front.
    piezoavc.plots.design.plot_pareto : the figure of fronts.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> req = dz.Requirements(hub_load=250.0, target_db=6.0, zeta=0.02)
    >>> front = dz.pareto_front([6.0], req, seed=3, popsize=5, maxiter=5, refine=False)  # a tiny search
    >>> front.targets_db.shape, front.mass.shape
    ((1,), (1,))
    """
    targets = np.sort(_validate.finite_array("targets_db", targets_db, unit="dB").ravel())
    controller = options.get("controller", "loop")
    own = [optimise(requirements.with_(target_db=float(t)), seed=seed, **options) for t in targets]
    results = []
    for i, target in enumerate(targets):
        req = requirements.with_(target_db=float(target))
        best = own[i]
        for other in own[i + 1 :]:
            if other.feasible and (not best.feasible or other.mass < best.mass):
                ev = evaluate_for(controller, other.design, req)
                best = DesignResult(
                    other.design,
                    bool(ev.feasible[0]),
                    float(ev.mass[0]),
                    ev,
                    ev.violations(0),
                    _binding(ev),
                    req,
                    own[i].evaluations,
                    f"optimum of the {other.requirements.target_db:g} dB target",
                )
        results.append(best)
    mass = np.array([r.mass if r.feasible else np.nan for r in results])
    return ParetoFront(targets, mass, tuple(results), aris_mass_for_reduction(targets, requirements), requirements)


# ------------------------------------------------------------------------ robustness

#: Parameters of the real system changed one at a time (as in :mod:`piezoavc.robustness`).
SENSITIVITY_PARAMETERS = ("K", "M_H", "M_F", "c33", "e33", "eps33", "omega")


class DesignSensitivity(NamedTuple):
    """A design kept while one parameter of the real system changes by ``delta`` (relative).

    ``reduction_db`` (nan where unstable), ``stable`` (the loop with its lags at the
    design gain; for the HHC, the T-matrix loop's convergence with the nominal estimate),
    ``field_ratio`` (actuator field over its allowed amplitude).
    """

    parameter: str
    delta: np.ndarray
    reduction_db: np.ndarray
    stable: np.ndarray
    field_ratio: np.ndarray


def design_sensitivity(
    design: Design, parameter: str, deltas, requirements: Requirements = Requirements(), controller: str = "loop"
) -> DesignSensitivity:
    """Reduction, stability and field of ``design`` when ``parameter`` is off by ``deltas``.

    ``K``, ``M_H``, ``M_F`` change the helicopter, ``c33``, ``e33``, ``eps33`` the ceramic
    of both stacks (through the derived stack constants), ``omega`` the forcing (rotor
    speed). The paper's loop (``controller="loop"``) keeps its controller tuned to the
    design frequency, so at another forcing the rate realisation's gain there applies;
    its stability is the Nyquist test of :func:`loop_margins` at the design gain. The
    higher-harmonic controller (``"hhc"``) keeps its nominal estimate ``T^`` and weight
    ``R`` and converges to a new command (:func:`piezoavc.hhc.converged_command`);
    "stable" is then ``|lambda| < 1``. Each reduction is against the perturbed helicopter
    without a device.

    See Also
    --------
    evaluate_for : the evaluation it repeats.
    piezoavc.plots.design.plot_design_robustness : the figure.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> s = dz.design_sensitivity(dz.Design.paper(gain=20.0), "K", [-0.01, 0.0, 0.01])
    >>> s.parameter, s.delta.shape, s.stable.shape
    ('K', (3,), (3,))
    """
    from .control import LoopModel
    from .control import controller as realise

    _validate.choice("parameter", parameter, SENSITIVITY_PARAMETERS)
    hhc = _validate.choice("controller", controller, CONTROLLERS) == "hhc"
    if not isinstance(design, Design):
        raise ValueError(f"design must be a piezoavc.design.Design; got {design!r}")
    deltas = _validate.finite_array("deltas", deltas)
    if np.any(deltas <= -1.0):
        raise ValueError("deltas must be > -1 (relative changes)")
    req = requirements.with_(perturbations=())  # one parameter at a time: no corners of its own
    nominal = evaluate_hhc(design, req) if hhc else None
    reduction, stable, field_ratio = (np.empty(deltas.shape) for _ in range(3))
    for index, delta in np.ndenumerate(deltas):
        changed, current = req, design
        if parameter in ("K", "M_H", "M_F"):
            h = req.helicopter
            changed = req.with_(
                helicopter=dataclasses.replace(h, **{parameter: getattr(h, parameter) * (1 + delta)}),
                zeta=None,
                omega=req.omega,
            )
        elif parameter in ("c33", "e33", "eps33"):
            m = req.material
            changed = req.with_(material=dataclasses.replace(m, **{parameter: getattr(m, parameter) * (1 + delta)}))
        else:
            changed = req.with_(omega=req.omega * (1 + delta))
            if not hhc:
                loop = LoopModel(helicopter=req.helicopter, omega=req.omega, rolloff=req.rolloff)
                g_c, eta_c = controller_setting(design.gain, design.phase_deg, req)
                G = (
                    float(g_c)
                    * complex(realise(float(eta_c), loop).response(changed.omega))
                    * complex(req.lags.response(changed.omega))
                )
                current = dataclasses.replace(design, gain=abs(G), phase_deg=math.degrees(math.atan2(G.imag, G.real)))
        if hhc:
            from . import hhc as hhc_module

            ev = evaluate_hhc(design, changed.with_(target_db=0.0))
            T_hat, z0_hat = complex(nominal.T[0]), complex(nominal.z0[0])
            u_hat = complex(nominal.command[0])
            z_t = abs(z0_hat + T_hat * u_hat)
            R = abs(T_hat) ** 2 * z_t / max(abs(z0_hat) - z_t, 1e-300)
            T, z0 = complex(ev.T[0]), complex(ev.z0[0])
            u = complex(hhc_module.converged_command(z0, T, T_hat, R=R))
            lam = abs(complex(hhc_module.eigenvalue(T, T_hat, R=R)))
            stable[index] = lam < 1.0
            h = changed.helicopter
            base = abs(complex(_response_numeric()(changed.r, h.mu, h.zeta, 0.0)[2])) * changed.hub_load / h.M_F
            reduction[index] = 20.0 * np.log10(base / abs(z0 + T * u)) if lam < 1.0 else np.nan
            field_ratio[index] = abs(u) / design.t_piezo / float(ev.field_limit[0])
            continue
        ev = evaluate(current, changed)
        # Stability at the design gain (margin 1): the controller is the nominal one.
        judged = evaluate(design, changed.with_(omega=req.omega)) if parameter == "omega" else ev
        ok = bool(judged.margins.gain[0] > 1.0)
        stable[index] = ok
        reduction[index] = ev.reduction_db[0] if ok else np.nan
        field_ratio[index] = ev.actuator_field[0] / ev.field_limit[0]
    return DesignSensitivity(parameter, deltas, reduction, stable.astype(bool), field_ratio)


# ------------------------------------------------------------- the book's robustness study


class DesignStudy(NamedTuple):
    """A design in the draws of the book's robustness study (:func:`robustness_study`).

    ``study`` (:class:`piezoavc.uncertainty.Study`): the study itself, in the same draws,
    with its tuned ARIS and its paper's loop; per draw (arrays of ``draws``):
    ``reduction_db`` the design's fuselage reduction against the perturbed baseline (nan
    where its controller diverges or is unstable), ``field_ratio`` the actuator field
    over its window, ``stress_ratio`` the largest compression over the limit, ``met``
    every constraint of :data:`ROBUST_CONSTRAINTS` met; ``nominal_db`` the design's
    reduction in the nominal system.
    """

    study: object
    reduction_db: np.ndarray
    field_ratio: np.ndarray
    stress_ratio: np.ndarray
    met: np.ndarray
    nominal_db: float

    def percentile(self, q: float) -> float:
        """The ``q``-th percentile (0-100) of the design's reduction (dB), a diverging draw
        counting as the worst (as :meth:`piezoavc.uncertainty.Study.percentile`)."""
        q = _validate.in_range("q", q, 0.0, 100.0)
        return float(np.percentile(np.nan_to_num(self.reduction_db, nan=-np.inf), q, method="lower"))

    @property
    def beyond_field(self):
        """Draws in which the field leaves its window (:class:`piezoavc.uncertainty.Share`)."""
        from .uncertainty import share

        return share(self.field_ratio > 1.0)

    @property
    def violated(self):
        """Draws in which some constraint of :data:`ROBUST_CONSTRAINTS` is violated."""
        from .uncertainty import share

        return share(~self.met)


def robustness_study(
    design: Design, requirements: Requirements, controller: str = "hhc", draws: int | None = None, seed: int = 0
) -> DesignStudy:
    """``design`` in the draws of the book's one robustness study, :func:`piezoavc.uncertainty.study`.

    The study draws its nine factors (:data:`piezoavc.uncertainty.PARAMETERS` and the
    forcing, uniform in ``1 +- SPREAD``) with ``seed``; its designs are set up in the
    requirements' helicopter (so its ARIS is *tuned* at this damping and its loop backed
    off to ``(1 - GAIN_MARGIN) |G*|``, as in every chapter). The same draws, without the
    ARIS's ``M_A``, are the perturbed systems of :func:`evaluate_for` for ``design``: its
    nominal controller (the HHC's nominal estimate and weight, the loop's realisation) in
    each, the ceramic perturbed as one material. The frame carries the largest preload of
    the draws (inside the box of :func:`robustness_cases`, whose corners size it).

    Raises
    ------
    ValueError
        for an unknown controller or fewer than 10 draws.

    See Also
    --------
    piezoavc.uncertainty.study : the study whose draws it uses.
    robustness_cases : the corners a robust design is searched against.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> req = dz.Requirements(hub_load=250.0, target_db=6.0, length_limit=1.0)
    >>> s = dz.robustness_study(dz.Design.paper(), req, draws=20)
    >>> s.reduction_db.shape, s.study.draws
    ((20,), 20)
    """
    from . import hhc as hhc_module
    from . import uncertainty

    controller = _validate.choice("controller", controller, CONTROLLERS)
    draws = uncertainty.STUDY_DRAWS if draws is None else _validate.integer_at_least("draws", draws, 10)
    req = requirements.with_(perturbations=())
    plant = hhc_module.Plant(helicopter=req.helicopter, omega=req.omega)
    study = uncertainty.study(draws=draws, seed=seed, design=uncertainty.design(plant=plant))
    columns = [uncertainty.PARAMETERS.index(p) for p in PERTURBED_PARAMETERS[:-1]]
    rows = np.column_stack([study.factors[:, columns], study.omega_factor])
    nominal = evaluate_for(controller, design, req)
    ev = evaluate_for(controller, design, req.with_(perturbations=tuple(map(tuple, rows))))
    names = HHC_CONSTRAINTS if controller == "hhc" else CONSTRAINTS
    per_draw = ev.robust.constraints[:, :, 0]
    robust_rows = [i for i, n in enumerate(names) if n in ROBUST_CONSTRAINTS]
    return DesignStudy(
        study,
        ev.robust.reduction_db[:, 0],
        per_draw[:, names.index("actuator_field")] + 1.0,
        per_draw[:, names.index("compressive_stress")] + 1.0,
        np.all(per_draw[:, robust_rows] <= 0.0, axis=1),
        float(nominal.reduction_db[0]),
    )


# ------------------------------------------------------------------------ assumptions


def _material_source(material: Material, attribute: str, given: bool = False) -> str:
    """The bib key (first word of :data:`piezoavc.materials.PROVENANCE`) of a material's attribute."""
    if given:
        return "given in the requirements"
    entry = _materials.PROVENANCE.get(material.name, {}).get(attribute)
    if entry:
        return entry.split()[0]
    return material.source or "material"


def assumptions(requirements: Requirements = Requirements()) -> tuple:
    """Every assumption the evaluation uses, as ``(quantity, value, unit, source)`` rows (strings).

    For the assumptions table of chapter 11: the task, the ceramic, the metals, the loop's
    margins and lags, the load path and the drive. A source is a key in references.bib
    or a plain description ("design choice", "assumed", ...).

    See Also
    --------
    Requirements : the task whose values it lists.
    evaluate : the evaluation that uses them.

    Examples
    --------
    >>> from piezoavc import design as dz
    >>> rows = dz.assumptions()
    >>> rows[0]
    ('hub load amplitude P₀', '1000', 'N', 'engineering estimate (Chapter 8)')
    """
    from .damping import modal_damping_ratio

    req = requirements
    lp, lags, h = req.load_path, req.lags, req.helicopter
    m = req.material
    rows = [
        ("hub load amplitude P₀", f"{req.hub_load:g}", "N", "engineering estimate (Chapter 8)"),
        ("forcing frequency", f"{req.omega / (2 * math.pi):.2f}", "Hz", "paper (sensor-only resonance)"),
        (
            "support damping C (modal damping ratio of the bare support)",
            f"{h.C:.4g} N s/m ({100 * modal_damping_ratio(h):.3g} %)",
            "-",
            "paper, Table 3" if h.C == Helicopter().C else "stated parameter (piezoavc.damping)",
        ),
        ("ceramic", m.name, "-", _material_source(m, "constants")),
        ("ceramic density", f"{m.density:g}", "kg/m^3", _material_source(m, "constants")),
        (
            "AC field rating (amplitude)",
            f"{req.ac_field_rating / 1e6:.3f}",
            "kV/mm",
            _material_source(
                m, "ac_field_rating", m.ac_field_rating is None or m.ac_field_rating != req.ac_field_rating
            ),
        ),
        (
            "DC field rating",
            f"{req.dc_field_rating / 1e6:.3f}",
            "kV/mm",
            _material_source(
                m, "dc_field_rating", m.dc_field_rating is None or m.dc_field_rating != req.dc_field_rating
            ),
        ),
        (
            "coercive field (not a limit: for comparison)",
            f"{m.coercive_field / 1e6:.2f}" if m.coercive_field else "-",
            "kV/mm",
            _material_source(m, "coercive_field"),
        ),
        ("bias field", f"{req.bias_field / 1e6:.3f}", "kV/mm", "design choice"),
        (
            "loss tangent",
            f"{req.loss_tangent:.3g}",
            "-",
            _material_source(m, "loss_tangent", req.electrical.loss_tangent is not None),
        ),
        ("spacers", METALS[req.spacer].name + f", E = {req.E_metal / 1e9:g} GPa", "-", METALS[req.spacer].source),
        (
            "links' modulus, density, yield strength",
            f"{req.links.modulus / 1e9:g} GPa, {req.links.density:g} kg/m^3, {req.links.yield_strength / 1e6:g} MPa",
            "-",
            "astm_a36 (piezoavc.mechanism.Links)",
        ),
        (
            "joints",
            (
                f"pins {req.joints.pin_diameter * 1e3:g} mm, radial clearance {req.joints.radial_clearance * 1e6:g} µm"
                if req.joints.kind == "pin"
                else f"flexure notch hinges, neck {req.joints.neck * 1e3:g} mm, radius {req.joints.notch_radius * 1e3:g} mm"
            )
            + f" for {JOINT_REFERENCE_THICKNESS * 1e3:g} mm links, scaled with the link",
            "-",
            "H7/g6 fit, ISO 286 from memory (piezoavc.mechanism.Joints)"
            if req.joints.kind == "pin"
            else "design choice",
        ),
        (
            "robustness: perturbed systems every constraint must hold in",
            f"{len(req.perturbations)}" + (" (corners of the ±5 % box)" if len(req.perturbations) == 256 else ""),
            "-",
            "piezoavc.uncertainty (PARAMETERS, SPREAD)",
        ),
        ("link safety factor (yield, Euler)", f"{lp.link_safety:g}", "-", "design choice"),
        ("preload frame", METALS[lp.frame].name + f", at yield / {lp.frame_safety:g}", "-", METALS[lp.frame].source),
        ("load factor range", f"{lp.load_factor_min:g} to {lp.load_factor_max:g}", "g", "far27_337"),
        (
            "compression kept at the largest tension (preload margin)",
            f"{lp.preload_margin / 1e6:g}",
            "MPa",
            "stated (loadpath.PRELOAD_MARGIN)",
        ),
        ("compressive stress limit", f"{lp.compressive_stress_limit / 1e6:g}", "MPa", "pi_forces"),
        ("gain margin", f"{20 * math.log10(req.gain_margin):.1f}", "dB", "design choice"),
        ("phase margin", f"{req.phase_margin_deg:g}", "deg", "design choice"),
        ("delay margin", f"{req.delay_margin * 1e3:g}", "ms", "design choice"),
        ("amplifier bandwidth", f"{lags.amplifier_bandwidth / 1e3:g}", "kHz", "assumed"),
        ("sensor bandwidth", f"{lags.sensor_bandwidth / 1e3:g}", "kHz", "assumed"),
        ("sample time", f"{lags.sample_time * 1e3:g}", "ms", "assumed"),
        ("loop delay", f"{lags.sample_delays:g}", "samples", "hold + computation"),
        ("sensor amplifier high-pass corner", f"{lags.sensor_highpass:g}", "Hz", "assumed"),
        ("rate filter corner over the forcing", f"{req.rolloff:g}", "-", "chapter 7"),
        (
            "amplifier rating per kilogram (peak V I)",
            f"{req.electrical.specific_power:g}",
            "VA/kg",
            _electrical.AMPLIFIER_SPECIFIC_POWER.source
            + (" (mass from memory)" if _electrical.AMPLIFIER_SPECIFIC_POWER.from_memory else ""),
        ),
        (
            "convection coefficient",
            f"{req.electrical.heat_transfer_coefficient:g}",
            "W/(m^2 K)",
            _electrical.NATURAL_CONVECTION.source,
        ),
        ("temperature rise limit", f"{req.electrical.temperature_rise_limit:g}", "K", "design choice"),
        ("small-motion limit", f"{100 * req.small_motion:g}", "%", "design choice"),
        ("strut length limit", f"{req.length_limit * 1e3:g}", "mm", "design choice"),
    ]
    return tuple(rows)


def __getattr__(name):
    # The commercial stacks moved to piezoavc.catalogue (one data file); the old names stay.
    if name in ("COMMERCIAL_STACKS", "CommercialStack"):
        from . import catalogue

        return getattr(catalogue, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
