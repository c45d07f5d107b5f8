"""The SymPy models of the book's interactive figures, composed from the package's expressions.

Each builder returns a :class:`~piezoavc.live.spec.SymbolicModel` (cached: SymPy runs
once per process), whose expressions come from the physics modules and are never typed
here: this module only converts slider units (mm, degrees, kg) inside the expressions,
splits complex outputs into real parts (JavaScript has no complex numbers) and names
the outputs. Both renderers, and :func:`piezoavc.live.spec.evaluate`, use these models.

=================  ============================================================
model              SymPy source
=================  ============================================================
material           :func:`piezoavc.material.reduced_law_symbolic`,
                   :func:`piezoavc.stack.stack_constants_symbolic` (one layer)
stack              :func:`piezoavc.stack.stack_constants_symbolic`,
                   :func:`piezoavc.stack.layer_counts_symbolic`
mechanism          :func:`piezoavc.mechanism.kinematics_symbolic`,
                   :func:`piezoavc.mechanism.feedback_stiffness_symbolic`
active             :func:`piezoavc.dynamics.active_transfer_functions`,
                   :func:`piezoavc.dynamics.added_stiffness_symbolic`
passive            :func:`piezoavc.dynamics.passive_transfer_functions`
=================  ============================================================
"""

from __future__ import annotations

from functools import cache

from .. import dynamics, hhc
from ..element import reduced_symbols
from ..material import MATERIAL_SYMBOL_NAMES, material_symbols, reduced_law_symbolic
from ..mechanism import feedback_stiffness_symbolic, kinematics_symbolic, mechanism_symbols
from ..stack import layer_counts_symbolic, stack_constants_symbolic, stack_symbols
from ._cache import cached_model
from .codegen import split_complex
from .spec import SymbolicModel

__all__ = [
    "active_gain_model",
    "active_model",
    "comparison_model",
    "field_model",
    "hhc_model",
    "log10_abs",
    "material_model",
    "mechanism_model",
    "passive_model",
    "stack_model",
]


def log10_abs(re_part, im_part):
    """log10 |z| of a complex value given by its real parts (the figures' y axis).

    See Also
    --------
    active_model, passive_model : the models whose outputs it forms.

    Examples
    --------
    >>> from piezoavc.live.models import log10_abs
    >>> round(float(log10_abs(3, 4)), 6)  # log10 5
    0.69897
    """
    import sympy as sp

    return sp.log(sp.sqrt(re_part**2 + im_part**2), 10)


def _modulus(re_part, im_part):
    import sympy as sp

    return sp.sqrt(re_part**2 + im_part**2)


@cache
def _active_parts():
    """Real and imaginary parts of x1, x2, a1, a2 and of beta = F-tilde / K (eqs. 20-25).

    The transfer functions are split in beta first (they are polynomials in it), then
    the parts of beta are put in: they do not depend on r, so ``cse`` hoists them.
    """
    import sympy as sp

    r, mu, zeta, _, _, _, beta = dynamics.dimensionless_symbols()
    K = dynamics.dimensional_symbols()[3]
    Fs, F0, F1, gain, eta = dynamics.feedback_symbols()
    phase_deg = sp.Symbol("phase_deg", real=True)
    beta_value = (dynamics.added_stiffness_symbolic("sensor+actuator") / K).subs(eta, phase_deg * sp.pi / 180)
    beta_re, beta_im = sp.symbols("beta_re beta_im", real=True)
    beta_parts = {beta_re: sp.re(sp.expand_complex(beta_value)), beta_im: sp.im(sp.expand_complex(beta_value))}
    x1, x2, a1, a2 = dynamics.active_transfer_functions()
    parts = {}
    for name, expression in (("x1", x1), ("x2", x2), ("a1", a1), ("a2", a2), ("x12", x1 - x2)):
        re_part, im_part = split_complex(expression, {beta: (beta_re, beta_im)})
        parts[name] = (re_part.xreplace(beta_parts), im_part.xreplace(beta_parts))
    symbols = dict(r=r, mu=mu, zeta=zeta, K=K, Fs=Fs, F0=F0, F1=F1, gain=gain, phase_deg=phase_deg)
    # K + Re F-tilde (N/m): <= 0 is static divergence; the boundary gain at this phase.
    static_margin = K * (1 + beta_parts[beta_re])
    divergence_gain = sp.Piecewise(
        (-(K + Fs + F0) / (F1 * sp.cos(phase_deg * sp.pi / 180)), sp.cos(phase_deg * sp.pi / 180) < 0), (sp.nan, True)
    )
    return parts, symbols, static_margin, divergence_gain


@cached_model
def active_model() -> SymbolicModel:
    """log10 |a1|, log10 |a2| of the sensor + actuator system against r (Figs. 8-11 of the paper).

    Sliders ``gain`` |G| (V/V) and ``phase_deg`` eta (deg); fixed ``mu``, ``zeta``, ``K``
    (N/m) and the feedback stiffnesses ``Fs``, ``F0``, ``F1`` (N/m). Scalars
    ``static_margin`` = K + Re F-tilde (N/m) and ``divergence_gain`` (V/V).

    See Also
    --------
    piezoavc.dynamics.active_response : the same response from the package.
    active_gain_model : the same against the gain.
    piezoavc.live.figures.active_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import active_model
    >>> m = active_model()
    >>> str(m.sampled), list(m.parameters), list(m.outputs)
    ('r', ['gain', 'phase_deg'], ['log10_a1', 'log10_a2', 'static_margin', 'divergence_gain'])
    """
    parts, s, static_margin, divergence_gain = _active_parts()
    outputs = {
        "log10_a1": log10_abs(*parts["a1"]),
        "log10_a2": log10_abs(*parts["a2"]),
        "static_margin": static_margin,
        "divergence_gain": divergence_gain,
    }
    return SymbolicModel(
        "active",
        s["r"],
        {"gain": s["gain"], "phase_deg": s["phase_deg"]},
        {k: s[k] for k in ("mu", "zeta", "K", "Fs", "F0", "F1")},
        outputs,
    )


@cached_model
def active_gain_model() -> SymbolicModel:
    """log10 |a1|, log10 |a2| at a fixed frequency ratio ``r`` against the gain |G| (chapter 7).

    Sampled: ``gain`` (V/V); slider ``phase_deg``; fixed as :func:`active_model`, plus ``r``.

    See Also
    --------
    active_model : the same against r.
    piezoavc.live.figures.stability_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import active_gain_model
    >>> m = active_gain_model()
    >>> str(m.sampled), list(m.parameters), list(m.fixed)
    ('|G|', ['phase_deg'], ['r', 'mu', 'zeta', 'K', 'Fs', 'F0', 'F1'])
    """
    parts, s, static_margin, divergence_gain = _active_parts()
    outputs = {
        "log10_a1": log10_abs(*parts["a1"]),
        "log10_a2": log10_abs(*parts["a2"]),
        "static_margin": static_margin,
        "divergence_gain": divergence_gain,
    }
    return SymbolicModel(
        "active_gain",
        s["gain"],
        {"phase_deg": s["phase_deg"]},
        {k: s[k] for k in ("r", "mu", "zeta", "K", "Fs", "F0", "F1")},
        outputs,
    )


@cached_model
def field_model() -> SymbolicModel:
    """Actuator field |V_pa| / t_p (kV/mm) against the hub load amplitude P_0 (N), chapter 8.

    V_pa = G phi (21), phi = (phi / Delta) Delta (17), Delta = (x1 - x2) P_0 / K (22)-(23)
    at the forcing ``r``. Sliders ``gain``, ``phase_deg``; fixed: the active model's, plus
    ``r``, ``potential_per_displacement`` (V/m, eq. 17), ``t_piezo`` (m) and
    ``coercive_field`` (kV/mm); ``field_margin`` = coercive field - actuator field (kV/mm),
    ``sensor_field_margin`` = coercive field - sensor field (kV/mm): the sensor's layers
    carry their induced potential, and the same depolarisation limit applies to them.

    See Also
    --------
    active_gain_model : the response it scales.
    piezoavc.live.figures.field_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import field_model
    >>> m = field_model()
    >>> str(m.sampled), list(m.parameters), list(m.outputs)[:3]
    ('P_0', ['gain', 'phase_deg'], ['actuator_field', 'sensor_field', 'log10_a2'])
    """
    import sympy as sp

    parts, s, static_margin, divergence_gain = _active_parts()
    load = sp.Symbol("P_0", positive=True)
    phi_per_delta = sp.Symbol("phi_per_delta", real=True)
    t_piezo, coercive = sp.symbols("t_piezo coercive_field", positive=True)
    delta = _modulus(*parts["x12"]) * load / s["K"]
    sensor_field = sp.Abs(phi_per_delta) * delta / t_piezo
    field = s["gain"] * sensor_field
    outputs = {
        "actuator_field": field / 1e6,
        "sensor_field": sensor_field / 1e6,
        "log10_a2": log10_abs(*parts["a2"]),
        "field_margin": coercive - field / 1e6,
        "sensor_field_margin": coercive - sensor_field / 1e6,
        "static_margin": static_margin,
        "divergence_gain": divergence_gain,
    }
    fixed = {k: s[k] for k in ("r", "mu", "zeta", "K", "Fs", "F0", "F1")}
    fixed.update(potential_per_displacement=phi_per_delta, t_piezo=t_piezo, coercive_field=coercive)
    return SymbolicModel("field", load, {"gain": s["gain"], "phase_deg": s["phase_deg"]}, fixed, outputs)


@cache
def _passive_parts():
    import sympy as sp

    r, _, zeta, mu1, mu2, Lbar, _ = dynamics.dimensionless_symbols()
    M_F, M_A = sp.symbols("M_F M_A", positive=True)
    _, _, a1, a2 = (f.subs(mu2, M_A / M_F) for f in dynamics.passive_transfer_functions())
    return dict(r=r, zeta=zeta, mu1=mu1, M_F=M_F, M_A=M_A, Lbar=Lbar), split_complex(a1, {}), split_complex(a2, {})


@cached_model
def passive_model() -> SymbolicModel:
    """log10 |a1|, log10 |a2| with the ARIS against r (Figs. 12-13 of the paper).

    Sliders ``absorber_mass`` M_A (kg) and ``lever_ratio`` L-bar (–); fixed ``mu1``,
    ``zeta`` and ``M_F`` (kg).

    See Also
    --------
    comparison_model : passive against active.
    piezoavc.live.figures.passive_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import passive_model
    >>> m = passive_model()
    >>> str(m.sampled), list(m.parameters), list(m.fixed)
    ('r', ['absorber_mass', 'lever_ratio'], ['mu1', 'zeta', 'M_F'])
    """
    s, a1, a2 = _passive_parts()
    return SymbolicModel(
        "passive",
        s["r"],
        {"absorber_mass": s["M_A"], "lever_ratio": s["Lbar"]},
        {"mu1": s["mu1"], "zeta": s["zeta"], "M_F": s["M_F"]},
        {"log10_a1": log10_abs(*a1), "log10_a2": log10_abs(*a2)},
    )


@cached_model
def comparison_model() -> SymbolicModel:
    """Fuselage log10 |a2|, active and passive, against r near the forcing (chapter 6).

    See Also
    --------
    active_model, passive_model : each system alone.
    piezoavc.live.figures.comparison_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import comparison_model
    >>> m = comparison_model()
    >>> list(m.parameters), list(m.outputs)[:2]
    (['gain', 'phase_deg', 'absorber_mass'], ['active_log10_a2', 'passive_log10_a2'])
    """
    active = active_model()
    s, _, a2 = _passive_parts()
    outputs = {
        "active_log10_a2": active.outputs["log10_a2"],
        "passive_log10_a2": log10_abs(*a2),
        "static_margin": active.outputs["static_margin"],
        "divergence_gain": active.outputs["divergence_gain"],
    }
    parameters = {**active.parameters, "absorber_mass": s["M_A"]}
    fixed = {**active.fixed, "lever_ratio": s["Lbar"], "mu1": s["mu1"], "M_F": s["M_F"]}
    return SymbolicModel("comparison", active.sampled, parameters, fixed, outputs)


@cached_model
def stack_model() -> SymbolicModel:
    """a1, b1, c1, c2 (eqs. 10-12) against the piezo layer thickness t_p (mm), each also
    relative to a reference value (``*_rel``).

    Sliders ``n_layers`` (alternating from a metal layer) and ``t_metal_mm``; fixed the
    area ``A`` (m^2), ``E`` (Pa), the material constants (Pa, C/m^2, F/m) and the
    reference constants ``a1_ref`` ... ``c2_ref``.

    See Also
    --------
    piezoavc.stack.stack_constants : the same constants for one stack.
    piezoavc.live.figures.stack_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import stack_model
    >>> m = stack_model()
    >>> str(m.sampled), list(m.parameters), list(m.outputs)[:4]
    ('t_piezo_mm', ['n_layers', 't_metal_mm'], ['a1', 'a1_rel', 'b1', 'b1_rel'])
    """
    import sympy as sp

    cbar, ebar, epsbar, E = reduced_symbols()
    n_m, n_p, L_m, L_p, A = stack_symbols()
    n_layers = sp.Symbol("n_layers", positive=True)
    t_metal_mm, t_piezo_mm = sp.symbols("t_metal_mm t_piezo_mm", positive=True)
    metal_count, piezo_count = layer_counts_symbolic(n_layers, "metal")
    substitution = dict(zip((cbar, ebar, epsbar), reduced_law_symbolic()))
    substitution.update({L_m: t_metal_mm / 1000, L_p: t_piezo_mm / 1000, n_m: metal_count, n_p: piezo_count})
    constants = stack_constants_symbolic()
    references = {name: sp.Symbol(f"{name}_ref", real=True) for name in constants._fields}
    outputs = {}
    for name, expression in zip(constants._fields, constants):
        outputs[name] = expression.subs(substitution)
        outputs[f"{name}_rel"] = outputs[name] / references[name]
    outputs["n_metal"], outputs["n_piezo"] = metal_count, piezo_count
    fixed = {
        "A": A,
        "E": E,
        **dict(zip(MATERIAL_SYMBOL_NAMES, material_symbols())),
        **{f"{k}_ref": v for k, v in references.items()},
    }
    return SymbolicModel("stack", t_piezo_mm, {"n_layers": n_layers, "t_metal_mm": t_metal_mm}, fixed, outputs)


@cached_model
def mechanism_model() -> SymbolicModel:
    """F^s, F_0, F_1 (N/m, eqs. 16, 20) and tan Psi against the diagonal b (mm), link a (mm).

    ``closing_margin`` = 2a - b (mm): the rhombus closes only where it is > 0 (there the
    stiffnesses are NaN: the square root of 4a^2 - b^2 < 0).

    See Also
    --------
    piezoavc.dynamics.feedback_constants : F^s, F_0, F_1 of one design.
    piezoavc.live.figures.mechanism_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import mechanism_model
    >>> m = mechanism_model()
    >>> str(m.sampled), list(m.parameters), list(m.outputs)
    ('b_mm', ['a_mm'], ['Fs', 'F0', 'F1', 'tan_psi', 'closing_margin'])
    """
    import sympy as sp

    a, b = mechanism_symbols()
    a_mm, b_mm = sp.symbols("a_mm b_mm", positive=True)
    tan_psi_value = kinematics_symbolic()[0].subs({a: a_mm / 1000, b: b_mm / 1000})
    forms = feedback_stiffness_symbolic()
    a1, b1, c1, c2, tan_psi = forms["symbols"]
    outputs = {name: forms[name].subs(tan_psi, tan_psi_value) for name in ("Fs", "F0", "F1")}
    outputs["tan_psi"] = tan_psi_value
    outputs["closing_margin"] = 2 * a_mm - b_mm
    return SymbolicModel("mechanism", b_mm, {"a_mm": a_mm}, {"a1": a1, "b1": b1, "c1": c1, "c2": c2}, outputs)


@cached_model
def material_model() -> SymbolicModel:
    """c̄/c33, ē/e33, ε̄/ε33 (eqs. 4-5) and k₃₃² of one free layer against a factor on c13.

    Sliders: ``e31_factor`` (–); sampled: ``c13_factor`` (–); fixed: the material's
    constants. ``k2`` = 1 - a1/c1 of a single piezo layer (eqs. 10-12): open-circuit over
    short-circuit compliance. ``cbar_margin`` = c̄ (Pa): the reduced law is positive only
    where it is > 0.

    See Also
    --------
    piezoavc.material.reduced_law_symbolic : the reduced law (eqs. 4-5) it evaluates.
    piezoavc.live.figures.material_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import material_model
    >>> m = material_model()
    >>> str(m.sampled), list(m.parameters), list(m.outputs)
    ('c13_factor', ['e31_factor'], ['cbar', 'ebar', 'epsbar', 'k2', 'cbar_margin'])
    """
    import sympy as sp

    c13_factor, e31_factor = sp.symbols("c13_factor e31_factor", nonnegative=True)
    symbols = dict(zip(MATERIAL_SYMBOL_NAMES, material_symbols()))
    scaling = {symbols["c13"]: c13_factor * symbols["c13"], symbols["e31"]: e31_factor * symbols["e31"]}
    cbar_value, ebar_value, epsbar_value = (expr.xreplace(scaling) for expr in reduced_law_symbolic())
    cbar, ebar, epsbar, _ = reduced_symbols()
    n_m, n_p, _, _, _ = stack_symbols()
    one_layer = stack_constants_symbolic()
    k2 = sp.simplify(1 - (one_layer.a1 / one_layer.c1).subs({n_m: 0, n_p: 1}))
    k2 = k2.subs({cbar: cbar_value, ebar: ebar_value, epsbar: epsbar_value})
    outputs = {
        "cbar": cbar_value / symbols["c33"],
        "ebar": ebar_value / symbols["e33"],
        "epsbar": epsbar_value / symbols["eps33"],
        "k2": k2,
        "cbar_margin": cbar_value,
    }
    return SymbolicModel("material", c13_factor, {"e31_factor": e31_factor}, symbols, outputs)


@cached_model
def hhc_model() -> SymbolicModel:
    """Converged fuselage reduction and convergence rate of the T-matrix loop (chapter 10).

    Sampled: ``speed_pct``, the rotor-speed change in %, which moves the forcing to
    ``omega = omega0 (1 + speed_pct / 100)``. Sliders: ``log10_R`` (R / |T^|^2 in
    decades), the estimate error ``g`` (|T^| / |T0|) and ``phi_deg`` (deg), the step
    ``alpha``. Fixed: ``M_H``, ``M_F`` (kg), ``K``, ``K0`` (N/m), ``C`` (N s/m), ``f_V``
    (N/V), ``omega0`` (rad/s) and the parts ``T0_re``, ``T0_im`` of the nominal transfer
    ((m/s^2)/V). T and z0 come from :func:`piezoavc.hhc.harmonic_response_symbolic`, the
    baseline helicopter is the same harmonic balance with ``K0 -> K``; with the weighted
    law and W = 1 the fixed point is ``z = z0 R / (T^* T + R)`` and the eigenvalue
    ``lambda = 1 - alpha (T^* T + R) / (|T^|^2 + R)`` (:func:`piezoavc.hhc.eigenvalue`).
    Outputs: ``reduction_db`` against the baseline, ``rate_db`` = -20 log10 |lambda| (dB
    of command error removed per update), ``lambda_abs`` and ``margin`` = 1 - |lambda| - 10⁻⁹
    (not positive for |lambda| = 1 to rounding: such a loop does not converge).

    See Also
    --------
    piezoavc.uncertainty.evaluate : the same loop from the package.
    piezoavc.live.figures.hhc_figure : its figure.

    Examples
    --------
    >>> from piezoavc.live.models import hhc_model
    >>> m = hhc_model()
    >>> str(m.sampled), list(m.parameters), list(m.outputs)
    ('speed_pct', ['log10_R', 'g', 'phi_deg', 'alpha'], ['reduction_db', 'rate_db', 'lambda_abs', 'margin'])
    """
    import sympy as sp

    T_expr, z0_expr, (omega, M_H, M_F, K0, C, f_V) = hhc.harmonic_response_symbolic()
    K = sp.Symbol("K", positive=True)
    speed, log10_R, g, phi_deg, alpha = sp.symbols("speed_pct log10_R g phi_deg alpha", real=True)
    omega0, T0_re, T0_im = sp.Symbol("omega0", positive=True), *sp.symbols("T0_re T0_im", real=True)
    at_speed = {omega: omega0 * (1 + speed / 100)}
    T_re, T_im = (part.subs(at_speed) for part in split_complex(T_expr, {}))
    z_re, z_im = (part.subs(at_speed) for part in split_complex(z0_expr, {}))
    b_re, b_im = (part.subs(at_speed) for part in split_complex(z0_expr.subs(K0, K), {}))
    phi = phi_deg * sp.pi / 180
    hat_re = g * (sp.cos(phi) * T0_re - sp.sin(phi) * T0_im)
    hat_im = g * (sp.sin(phi) * T0_re + sp.cos(phi) * T0_im)
    hat2 = g**2 * (T0_re**2 + T0_im**2)
    R = 10**log10_R * hat2
    n_re = hat_re * T_re + hat_im * T_im + R  # T^* T + R
    n_im = hat_re * T_im - hat_im * T_re
    lambda2 = (1 - alpha * n_re / (hat2 + R)) ** 2 + (alpha * n_im / (hat2 + R)) ** 2
    reduction = 10 * sp.log((b_re**2 + b_im**2) * (n_re**2 + n_im**2) / ((z_re**2 + z_im**2) * R**2), 10)
    # |lambda| = 1 does not converge either: within 1e-9 of 1 the margin is not positive
    # (rounding would otherwise call alpha = 2 with an exact estimate "within limits").
    outputs = {
        "reduction_db": reduction,
        "rate_db": -10 * sp.log(lambda2, 10),
        "lambda_abs": sp.sqrt(lambda2),
        "margin": 1 - sp.sqrt(lambda2) - sp.Rational(1, 10**9),
    }
    fixed = {
        "M_H": M_H,
        "M_F": M_F,
        "K": K,
        "K0": K0,
        "C": C,
        "f_V": f_V,
        "omega0": omega0,
        "T0_re": T0_re,
        "T0_im": T0_im,
    }
    return SymbolicModel("hhc", speed, {"log10_R": log10_R, "g": g, "phi_deg": phi_deg, "alpha": alpha}, fixed, outputs)
