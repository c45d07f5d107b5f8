"""The actuator design: constraints and optimiser checked against independent references.

The central check (:func:`recheck`, :func:`recheck_hhc`) recomputes every constraint of a
design without piezoavc.design: the stack constants of the full 1D finite-element
assembly (piezoavc.fe_stack_constants), the compliant rhombus of
piezoavc.mechanism.compliant_response, a direct complex solve (numpy.linalg.solve) of the
2x2 harmonic system of Fig. 2, the loop margins of piezoavc.control (exact crossovers,
closed-loop poles with the lags by Pade: a different method from the design's frequency
grid), the static load and preload of piezoavc.loadpath, the link checks and free play of
piezoavc.mechanism, the drive, heating and amplifier rating of piezoavc.electrical, and the
masses of piezoavc.stack.Stack.mass and piezoavc.mechanism.link_mass. The optimised designs
(the paper's loop and the higher-harmonic controller) must meet every one of them.
"""

import dataclasses
import itertools
import json
import math
import shutil
import subprocess

import numpy as np
import pytest

import piezoavc
from piezoavc import control, electrical, hhc, loadpath, mechanism
from piezoavc import design as dz

SMALL = dict(popsize=10, maxiter=80)  # enough to find a feasible design in these cases

#: A relaxed task in which the paper's loop has feasible designs (hover loads only, a
#: higher compressive limit), so that the re-check of the loop's constraints has a design.
LOOP_TASK = dict(
    hub_load=250.0,
    target_db=6.0,
    zeta=0.02,
    phase_margin_deg=30.0,
    length_limit=1.0,
    load_path=dz.LoadPath(load_factor_max=1.0, load_factor_min=1.0, compressive_stress_limit=100e6),
)


@pytest.fixture(scope="module")
def optimised():
    return dz.optimise(dz.Requirements(**LOOP_TASK), seed=3, **SMALL)


@pytest.fixture(scope="module")
def optimised_hhc_flexure():
    # A thick neck (half the link's thickness): with the default 0.1 the neck cannot carry the load.
    joints = mechanism.Joints(kind="flexure", neck=2.5e-3, notch_radius=1.25e-3)
    req = dz.Requirements(hub_load=1000.0, target_db=10.0, zeta=0.02, length_limit=1.0, joints=joints)
    return dz.optimise(req, seed=1, controller="hhc", **SMALL)


@pytest.fixture(scope="module")
def optimised_hhc():
    return dz.optimise(
        dz.Requirements(hub_load=1000.0, target_db=10.0, zeta=0.02, length_limit=1.0), seed=1, controller="hhc", **SMALL
    )


# ----------------------------------------------------------------------- the re-checks


def _hardware(design, req):
    """Stack, FE constants and the compliant rhombus of ``design``, from the package's own modules."""
    stack = design.stack(req.material, req.E_metal, dz.METALS[req.spacer].density)
    # The stack module's own closed form (the FE assembly agrees with it to roundoff, checked
    # below on small stacks; a dense FE solve of a 1000-layer stack takes a minute).
    constants = piezoavc.stack_constants(stack)
    links = mechanism.Links(
        width=design.link_width,
        thickness=design.link_thickness,
        modulus=req.links.modulus,
        density=req.links.density,
        yield_strength=req.links.yield_strength,
    )
    # The joints proportioned to the link: the given ones are drawn for 5 mm links.
    factor = design.link_thickness / 5.0e-3
    j = req.joints
    joints = mechanism.Joints(
        kind=j.kind,
        radial_clearance=j.radial_clearance,
        pin_diameter=j.pin_diameter * factor,
        notch_radius=j.notch_radius * factor,
        neck=j.neck * factor,
    )
    mech = mechanism.Mechanism(a=design.a, b=design.b, links=links, joints=joints)
    return stack, constants, mech, mechanism.compliant_response(constants, mech)


def _joint(mech, link_force, displacement, hover, req):
    """mechanism.joint_stress over the allowed stress, the flexure's notches fitted in the link."""
    lp = req.load_path
    n = max(abs(lp.load_factor_min), abs(lp.load_factor_max))
    js = mechanism.joint_stress(mech, -link_force, abs(displacement) + n * hover)
    fit = 2 * mech.joints.notch_radius / (mech.a / 4) if mech.joints.kind == "flexure" else 0.0
    return max(js.yield_ratio * lp.link_safety, fit)


def _solve(req, stiffness, hub_force, fuselage_force=0.0):
    h, w = req.helicopter, req.omega
    k = h.K + stiffness + 1j * w * h.C
    Z = np.array([[-h.M_H * w**2 + k, -k], [-k, -h.M_F * w**2 + k]])
    return np.linalg.solve(Z, np.array([hub_force, fuselage_force]))


def _load_path(
    req, stack, constants, mech, rhombus, per_g_static, dynamic_stack, device_static, device_dynamic, forces=None
):
    """Preload (loadpath.preload at the two load factors; ``forces`` given per stack: the frame's
    preload), largest stress, frame mass, link checks, and the preload forces (N)."""
    lp = req.load_path
    stresses, frame_mass, link_force, used = [], 0.0, 0.0, []
    steel = dz.METALS[lp.frame]
    for k, (F1g, Fd, P1g, Pd) in enumerate(zip(per_g_static, dynamic_stack, device_static, device_dynamic)):
        ends = (lp.load_factor_min * F1g, lp.load_factor_max * F1g)
        p = loadpath.preload(
            max(ends),
            Fd,
            stack.area,
            1.0 / constants.c1,
            force=None if forces is None else forces[k],
            margin=lp.preload_margin,
            stress_limit=lp.compressive_stress_limit,
        )
        used.append(p.force)
        q = loadpath.preload(
            min(ends),
            Fd,
            stack.area,
            1.0 / constants.c1,
            force=p.force,
            margin=lp.preload_margin,
            stress_limit=lp.compressive_stress_limit,
        )
        stresses.append(max(p.maximum_stress, q.maximum_stress))
        assert p.minimum_stress >= lp.preload_margin * (1 - 1e-9)  # kept in compression at the worst tension
        frame_mass += steel.density * stack.length * p.force / (steel.yield_strength / lp.frame_safety)
        n = max(abs(lp.load_factor_min), abs(lp.load_factor_max))
        link_force = max(link_force, n * abs(P1g) + Pd)
    ls = mechanism.link_stress(mech, -link_force)  # compression: yield and Euler
    return max(stresses), frame_mass, ls, used, link_force


def recheck(design: dz.Design, req: dz.Requirements, gain_max_factor: float = 3.0) -> dict:
    """Every constraint of the paper's loop as ``{name: (value, limit)}``, value <= limit when met."""
    stack, constants, mech, cr = _hardware(design, req)
    h, w = req.helicopter, req.omega
    G = design.gain * np.exp(1j * np.deg2rad(design.phase_deg))
    Ft = cr.Fs + cr.F0 + cr.F1 * G
    X_base, X = _solve(req, 0.0, req.hub_load), _solve(req, Ft, req.hub_load)
    delta = X[0] - X[1]
    phi = cr.potential_per_displacement * delta
    V = G * phi
    E_ac, E_dc, E_b = req.ac_field_rating, req.dc_field_rating, req.bias_field
    # The loop with its lags: the controller compensates the lags at the forcing.
    lags = req.lags
    Gc = G / complex(lags.response(w))
    gc, etac = abs(Gc), math.degrees(math.atan2(Gc.imag, Gc.real))
    model = control.LoopModel(
        helicopter=h, feedback=piezoavc.FeedbackStiffness(cr.Fs, cr.F0, cr.F1), omega=w, rolloff=req.rolloff
    )
    pm = control.phase_margin(gc, etac, model, lags)
    dm = control.delay_margin(gc, etac, model, lags)
    boundary = control.lagged_stability_boundary(
        etac, model, lags, gain_max=gain_max_factor * req.gain_margin * gc, samples=61
    )
    # Static load: the sensor amplifier blocks DC (both stacks shorted), loadpath's static stiffness.
    assert lags.sensor_highpass > 0.0
    weight = loadpath.support_load(h, 1.0)
    z1 = weight / (h.K + 2 * cr.F0)
    stack_1g = cr.actuator_load_per_displacement * z1
    Fa = abs(cr.actuator_load_per_displacement * delta + cr.actuator_load_per_volt * V)
    Fsn = abs(cr.sensor_load_per_displacement * delta)
    stress, frame_mass, ls, _, link_force = _load_path(
        req,
        stack,
        constants,
        mech,
        cr,
        (stack_1g, stack_1g),
        (Fa, Fsn),
        (cr.F0 * z1, cr.F0 * z1),
        (abs((cr.F0 + cr.F1 * G) * delta), abs(cr.Fs * delta)),
    )
    # Pins: free play matters only if a link force reverses in hover.
    play = mechanism.free_play(mech).hub_fuselage
    reverses = max(abs((cr.F0 + cr.F1 * G) * delta), abs(cr.Fs * delta)) > abs(cr.F0 * z1)
    # Drive, heating, amplifier.
    drive = electrical.drive_stack(stack, abs(V), w, req.loss_tangent)
    heat = electrical.temperature_rise(
        drive.dissipated_power, electrical.stack_surface_area(stack), req.electrical.heat_transfer_coefficient
    )
    amp = electrical.amplifier_rating(drive, req.electrical.specific_power, bias_voltage=E_b * design.t_piezo)
    mass = 2 * (stack.mass + mechanism.link_mass(mech)) + frame_mass + amp.mass
    return dict(
        mass=(mass, None),
        actuator_field=(abs(V) / design.t_piezo, min(E_ac + E_b, E_dc - E_b)),
        sensor_field=(abs(phi) / design.t_piezo, E_ac),
        stability=(req.gain_margin * gc, boundary),
        phase_margin=(-pm.margin_deg, -req.phase_margin_deg),
        delay_margin=(-dm.delay, -req.delay_margin),
        no_stiffening=(abs(h.K + Ft), h.K),
        rhombus_closing=(design.b, 2 * design.a),
        stack_length=(stack.length, req.length_limit),
        stack_in_diagonal=(stack.length, design.b),
        stack_in_rhombus=(design.diameter, mech.height),
        small_motion=(
            loadpath.small_motion_ratio(mechanism.Mechanism(design.a, design.b), abs(delta), z1),
            req.small_motion,
        ),
        compressive_stress=(stress, req.load_path.compressive_stress_limit),
        link_stress=(ls.yield_ratio, 1 / req.load_path.link_safety),
        link_buckling=(ls.buckling_ratio, 1 / req.load_path.link_safety),
        joint_stress=(_joint(mech, link_force, delta, z1, req), 1.0),
        free_play=(play if reverses else 0.0, req.small_motion * abs(delta)),
        heating=(heat, req.electrical.temperature_rise_limit),
        reduction=(-20 * math.log10(abs(X_base[1]) / abs(X[1])), -req.target_db),
        stable=(pm.stable, True),
    )


def hhc_plant(design: dz.Design, req: dz.Requirements):
    """``(z0, T)``: the fuselage acceleration harmonic (m/s^2) of the hub load and per volt of the
    actuator ((m/s^2)/V), by direct solves of the 2x2 harmonic system with the stacks' passive stiffness."""
    _, _, _, cr = _hardware(design, req)
    passive = cr.F0 + (cr.Fs if req.sensor_stack else 0.0)
    w2 = req.omega**2
    z0 = -w2 * _solve(req, passive, req.hub_load)[1]
    T = -w2 * _solve(req, passive, cr.force_per_volt, -cr.force_per_volt)[1]
    return complex(z0), complex(T)


def recheck_hhc(design: dz.Design, req: dz.Requirements, command, forces=None, estimate=None) -> dict:
    """Every constraint of the HHC design, with its command ``u`` (V), as ``{name: (value, limit)}``.

    ``forces``: the frame's preload per stack (N), else sized for this system; ``estimate``
    ``(T^, R)``: the loop's convergence in this system with that estimate (step 1), else the
    stated worst case of an estimate off by ``estimate_error``."""
    stack, constants, mech, cr = _hardware(design, req)
    h, w = req.helicopter, req.omega
    f_V = cr.force_per_volt
    passive = cr.F0 + (cr.Fs if req.sensor_stack else 0.0)
    X_base = _solve(req, 0.0, req.hub_load)
    X_passive = _solve(req, passive, req.hub_load)
    X = _solve(req, passive, req.hub_load + f_V * command, -f_V * command)
    delta = X[0] - X[1]
    phi = cr.potential_per_displacement * delta
    E_ac, E_dc, E_b = req.ac_field_rating, req.dc_field_rating, req.bias_field
    weight = loadpath.support_load(h, 1.0)
    count = 2 if req.sensor_stack else 1
    z1 = weight / (h.K + count * cr.F0)
    stack_1g = cr.actuator_load_per_displacement * z1
    Fa = abs(cr.actuator_load_per_displacement * delta + cr.actuator_load_per_volt * command)
    Fsn = abs(cr.sensor_load_per_displacement * delta)
    device_dyn = (abs(cr.F0 * delta - f_V * command), abs(cr.Fs * delta))[:count]
    stress, frame_mass, ls, used, link_force = _load_path(
        req,
        stack,
        constants,
        mech,
        cr,
        (stack_1g, stack_1g)[:count],
        (Fa, Fsn)[:count],
        (cr.F0 * z1, cr.F0 * z1)[:count],
        device_dyn,
        forces,
    )
    play = mechanism.free_play(mech).hub_fuselage
    reverses = max(device_dyn) > abs(cr.F0 * z1)
    drive = electrical.drive_stack(stack, abs(command), w, req.loss_tangent)
    heat = electrical.temperature_rise(
        drive.dissipated_power, electrical.stack_surface_area(stack), req.electrical.heat_transfer_coefficient
    )
    amp = electrical.amplifier_rating(drive, req.electrical.specific_power, bias_voltage=E_b * design.t_piezo)
    e = req.estimate_error
    if estimate is None:
        lam = np.abs(hhc.eigenvalue(1.0, 1.0 + e * np.exp(1j * np.linspace(0, 2 * np.pi, 721)))).max()
    else:
        lam = abs(complex(hhc.eigenvalue(hhc_plant(design, req)[1], estimate[0], R=estimate[1])))
    mass = count * (stack.mass + mechanism.link_mass(mech)) + frame_mass + amp.mass
    return dict(
        mass=(mass, None),
        preload=(used, None),
        frame_mass=(frame_mass, None),
        apparent_power=(amp.apparent_power, None),
        actuator_field=(abs(command) / design.t_piezo, min(E_ac + E_b, E_dc - E_b)),
        sensor_field=(abs(phi) / design.t_piezo if req.sensor_stack else 0.0, E_ac),
        convergence=(lam, 1.0),
        rhombus_closing=(design.b, 2 * design.a),
        stack_length=(stack.length, req.length_limit),
        stack_in_diagonal=(stack.length, design.b),
        stack_in_rhombus=(design.diameter, mech.height),
        small_motion=(
            loadpath.small_motion_ratio(mechanism.Mechanism(design.a, design.b), abs(delta), z1),
            req.small_motion,
        ),
        compressive_stress=(stress, req.load_path.compressive_stress_limit),
        link_stress=(ls.yield_ratio, 1 / req.load_path.link_safety),
        link_buckling=(ls.buckling_ratio, 1 / req.load_path.link_safety),
        joint_stress=(_joint(mech, link_force, delta, z1, req), 1.0),
        free_play=(play if reverses else 0.0, req.small_motion * abs(delta)),
        heating=(heat, req.electrical.temperature_rise_limit),
        reduction=(-20 * math.log10(abs(X_base[1]) / abs(X[1])), -req.target_db),
        control_reduction=(-20 * math.log10(abs(X_passive[1]) / abs(X[1])), -req.target_db),
    )


# The exact closure (third-order terms) and the margins' grid leave a small relative slack.
_SLACK = {"small_motion": 4 * 0.05, "phase_margin": 1e-4, "delay_margin": 1e-4, "stability": 1e-3}


def _assert_all_met(check, names):
    assert set(names) <= set(check), set(names) - set(check)  # every constraint re-checked
    for name in names:
        value, limit = check[name]
        assert value <= limit + abs(limit) * _SLACK.get(name, 1e-6) + 1e-12, (name, value, limit)


def test_optimised_loop_design_meets_every_constraint_independently(optimised):
    assert optimised.feasible and optimised.violations == {}
    check = recheck(optimised.design, optimised.requirements)
    _assert_all_met(check, dz.CONSTRAINTS)
    assert check["stable"][0]
    assert check["mass"][0] == pytest.approx(optimised.mass, rel=1e-6)


def test_optimised_hhc_design_meets_every_constraint_independently(optimised_hhc):
    r = optimised_hhc
    assert r.feasible and r.violations == {}
    check = recheck_hhc(r.design, r.requirements, complex(r.evaluation.command[0]))
    _assert_all_met(check, dz.HHC_CONSTRAINTS)
    assert check["mass"][0] == pytest.approx(r.mass, rel=1e-6)
    # The command is the fixed point of the chapter-10 weighted T-matrix law with the stated R.
    ev = r.evaluation
    T, z0, u = complex(ev.T[0]), complex(ev.z0[0]), complex(ev.command[0])
    z_t = abs(z0 + T * u)
    assert np.isclose(hhc.converged_command(z0, T, T, R=abs(T) ** 2 * z_t / (abs(z0) - z_t)), u, rtol=1e-9)


# ------------------------------------------------------------- robustness as a constraint

#: The book's uncertainty box (piezoavc.uncertainty: +-5 %, uniform), on the parameters the
#: device sees, typed here in this order: the support's K and C, the masses M_H and M_F, the
#: ceramic's c33, e33, eps33 (one material) and the forcing frequency.
CORNERS = list(itertools.product((0.95, 1.05), repeat=8))


@pytest.fixture(scope="module")
def robust_hhc():
    req = dz.Requirements(hub_load=1000.0, target_db=10.0, zeta=0.02, length_limit=1.0, perturbations=CORNERS)
    return dz.optimise(req, seed=1, controller="hhc", **SMALL)


def _real_system(req, row):
    """The perturbed system of one corner, built here (not by piezoavc.design)."""
    K, C, M_H, M_F, c33, e33, eps33, w = row
    h, m = req.helicopter, req.material
    helicopter = dataclasses.replace(h, K=h.K * K, C=h.C * C, M_H=h.M_H * M_H, M_F=h.M_F * M_F)
    material = dataclasses.replace(m, c33=m.c33 * c33, e33=m.e33 * e33, eps33=m.eps33 * eps33)
    return dataclasses.replace(req, helicopter=helicopter, zeta=None, omega=req.omega * w, material=material)


def _robust_recheck(design, req, command):
    """Every system (nominal first, then the corners) re-checked with the nominal controller:
    its estimate T^ and weight R, whose fixed point is the nominal ``command`` (V), converge
    to a new command in each corner (piezoavc.hhc.converged_command); the frame carries the
    largest preload any system needs."""
    nominal = dataclasses.replace(req, perturbations=())
    z0, T = hhc_plant(design, nominal)
    z_t = abs(z0 + T * command)
    R = abs(T) ** 2 * z_t / (abs(z0) - z_t)
    systems = [nominal] + [_real_system(nominal, row) for row in CORNERS]
    commands = [command]
    for real in systems[1:]:
        z0_c, T_c = hhc_plant(design, real)
        commands.append(complex(hhc.converged_command(z0_c, T_c, T, R=R)))
    estimates = [None] + [(T, R)] * len(CORNERS)
    first = [recheck_hhc(design, s, u, estimate=e) for s, u, e in zip(systems, commands, estimates)]
    forces = np.max([c["preload"][0] for c in first], axis=0)
    return [recheck_hhc(design, s, u, forces, e) for s, u, e in zip(systems, commands, estimates)], (z0, T)


def test_robust_hhc_design_meets_every_constraint_in_every_perturbed_system_independently(robust_hhc):
    r = robust_hhc
    assert r.feasible and r.violations == {}
    assert dz.PERTURBED_PARAMETERS == ("K", "C", "M_H", "M_F", "c33", "e33", "eps33", "omega")
    assert sorted(r.requirements.perturbations) == sorted(CORNERS) == sorted(dz.robustness_cases())
    ev = r.evaluation
    checks, (z0, T) = _robust_recheck(r.design, r.requirements, complex(ev.command[0]))
    assert T == pytest.approx(complex(ev.T[0]), rel=1e-9) and z0 == pytest.approx(complex(ev.z0[0]), rel=1e-9)
    _assert_all_met(checks[0], dz.HHC_CONSTRAINTS)  # the nominal system: every constraint
    # Each corner: every constraint but the reduction target (the controller is not retuned:
    # its reduction there is reported, not required).
    device = [n for n in dz.HHC_CONSTRAINTS if n not in ("reduction", "control_reduction")]
    for check in checks[1:]:
        _assert_all_met(check, device)
    # The mass: stacks and links, the frame for the largest preload, the amplifier for the
    # largest apparent power over the systems.
    specific = r.requirements.electrical.specific_power
    apparent = max(c["apparent_power"][0] for c in checks)
    mass = checks[0]["mass"][0] - checks[0]["apparent_power"][0] / specific + apparent / specific
    assert mass == pytest.approx(r.mass, rel=1e-6)


def test_the_nominal_optimum_fails_in_a_corner_of_the_box(optimised_hhc):
    """Why robustness is a constraint: the nominal optimum (field on its limit) leaves its AC
    rating window in the worst corner, re-checked independently."""
    r = optimised_hhc
    robust = dz.evaluate_hhc(r.design, r.requirements.with_(perturbations=CORNERS))
    worst = int(np.argmax(robust.robust.constraints[:, 0, 0]))
    real = _real_system(r.requirements, CORNERS[worst])
    z0, T = hhc_plant(r.design, r.requirements)
    u = complex(r.evaluation.command[0])
    z_t = abs(z0 + T * u)
    z0_c, T_c = hhc_plant(r.design, real)
    u_c = complex(hhc.converged_command(z0_c, T_c, T, R=abs(T) ** 2 * z_t / (abs(z0) - z_t)))
    value, limit = recheck_hhc(r.design, real, u_c)["actuator_field"]
    assert value > 1.05 * limit
    assert robust.constraints[0, 0] == pytest.approx(value / limit - 1.0, rel=1e-6)


def test_optimised_flexure_hhc_design_meets_every_constraint_independently(optimised_hhc_flexure):
    r = optimised_hhc_flexure
    assert r.feasible and r.violations == {}
    check = recheck_hhc(r.design, r.requirements, complex(r.evaluation.command[0]))
    _assert_all_met(check, dz.HHC_CONSTRAINTS)
    assert check["mass"][0] == pytest.approx(r.mass, rel=1e-6)
    assert check["free_play"][0] == 0.0  # flexures have no clearance


@pytest.mark.parametrize("kind", ["pin", "flexure"])
def test_random_designs_constraint_values_match_the_recheck(kind):
    """The design's constraint values of random designs equal the independent re-check's
    (as g = value / limit - 1), constraint by constraint: not the package against itself.
    With flexures the hinges' stiffness (piezoavc.mechanism.notch_hinge through Mechanism)
    enters every response value, and their neck stress is re-checked by mechanism.joint_stress."""
    rng = np.random.default_rng(1)
    req = dz.Requirements(zeta=0.02, length_limit=1.0, joints=mechanism.Joints(kind=kind))
    names = {
        "actuator_field",
        "sensor_field",
        "no_stiffening",
        "stack_length",
        "stack_in_rhombus",
        "compressive_stress",
        "link_stress",
        "link_buckling",
        "joint_stress",
        "heating",
    }
    for _ in range(6):
        a = rng.uniform(0.05, 0.3)
        d = dz.Design(
            int(rng.integers(5, 200)),
            rng.uniform(2e-4, 2e-3),
            rng.uniform(5e-5, 1e-3),
            rng.uniform(5e-3, 0.05),
            a,
            a * rng.uniform(1.2, 1.99),
            rng.uniform(0.5, 10.0),
            rng.uniform(90.0, 270.0),
            rng.uniform(5e-3, 3e-2),
            rng.uniform(2e-3, 1e-2),
        )
        ev = dz.evaluate(d, req)
        gm = float(ev.margins.gain[0])
        check = recheck(d, req, gain_max_factor=1.5 * gm / req.gain_margin if math.isfinite(gm) else 3.0)
        for name in names:
            value, limit = check[name]
            g = ev.constraints[dz.CONSTRAINTS.index(name), 0]
            assert g == pytest.approx(value / limit - 1.0, rel=1e-6, abs=1e-9), name
        value, limit = check["reduction"]
        assert ev.reduction_db[0] == pytest.approx(-value, rel=1e-9)
        assert ev.mass[0] == pytest.approx(check["mass"][0], rel=1e-9)
        # stability: the design's Nyquist gain margin against the poles of control's lagged loop
        if math.isfinite(gm) and gm > 1e-3:
            assert check["stability"][1] / (check["stability"][0] / req.gain_margin) == pytest.approx(gm, rel=2e-3)


def test_stack_constants_of_the_recheck_against_the_fe_assembly():
    req = dz.Requirements()
    for n in (3, 17):
        stack = dz.Design(n, 0.8e-3, 0.3e-3, 12e-3).stack(req.material, req.E_metal)
        np.testing.assert_allclose(piezoavc.stack_constants(stack), piezoavc.fe_stack_constants(stack), rtol=1e-9)


def test_link_compliance_against_a_direct_truss_solve():
    # Four pinned bars of axial stiffness EA/a, A and C held, equal and opposite forces at B and
    # D along BD: the stiffness matrix solved directly gives the compliance the links add to the stack.
    a, b, E, w, t = 0.1, 0.17, 200e9, 8e-3, 3e-3
    h = math.sqrt(4 * a * a - b * b)
    nodes = {"A": (0, h / 2), "B": (-b / 2, 0), "C": (0, -h / 2), "D": (b / 2, 0)}
    free = ["B", "D"]
    K = np.zeros((4, 4))
    for i, j in (("A", "B"), ("B", "C"), ("C", "D"), ("D", "A")):
        d = np.subtract(nodes[j], nodes[i])
        L = np.hypot(*d)
        c = d / L
        k = E * w * t / L * np.outer(c, c)
        for p, q, sign in ((i, i, 1), (j, j, 1), (i, j, -1), (j, i, -1)):
            if p in free and q in free:
                P, Q = 2 * free.index(p), 2 * free.index(q)
                K[P : P + 2, Q : Q + 2] += sign * k
    u = np.linalg.solve(K, np.array([-1.0, 0.0, 1.0, 0.0]))  # unit forces pushing B and D apart
    compliance = u[2] - u[0]
    f_l = dz.link_compliance(a, w, t, E)
    cos2 = (b / (2 * a)) ** 2
    assert compliance == pytest.approx(f_l / cos2, rel=1e-9)
    # and the design's model adds it in series with the stack: F_0 = tan^2 / (c1 + f_l / cos^2)
    d = dz.Design(20, 1e-3, 0.2e-3, 10e-3, a, b, link_width=w, link_thickness=t)
    req = dz.Requirements()
    c1 = piezoavc.fe_stack_constants(d.stack(req.material)).c1  # 41 layers: the FE assembly
    tan = h / b
    ev = dz.evaluate(d, req)
    assert ev.F0[0] == pytest.approx(tan**2 / (c1 + compliance), rel=1e-6)


def test_margins_against_python_control():
    """The design's loop margins against python-control's stability_margins of the same loop
    (a state-space model with the delay by Pade): gain and phase margins."""
    ctl = pytest.importorskip("control")
    req = dz.Requirements(zeta=0.02)
    d = dz.Design(60, 1e-3, 0.2e-3, 20e-3, 0.1, 0.19, gain=0.3, phase_deg=150.0)
    ev = dz.evaluate(d, req)
    model = control.LoopModel(
        helicopter=req.helicopter,
        feedback=piezoavc.FeedbackStiffness(ev.Fs[0], ev.F0[0], ev.F1[0]),
        omega=req.omega,
        rolloff=req.rolloff,
    )
    gc, etac = float(ev.controller_gain[0]), float(ev.controller_phase_deg[0])
    w = np.geomspace(1.0, 1e5, 4000)
    L = control.lagged_loop_response(gc, etac, w, model, req.lags)
    gm, pm = ctl.stability_margins(ctl.frd(L, w))[:2]
    assert float(ev.margins.phase_deg[0]) == pytest.approx(abs(pm), abs=0.1)
    if np.isfinite(gm):
        assert float(ev.margins.gain[0]) == pytest.approx(gm, rel=5e-3)


def test_design_beyond_the_field_is_reported_with_its_constraint():
    # Infeasible by construction: a 10 mm strut cannot hold a stack that strokes the support's
    # motion within the AC rating, |c2| V >= tan(Psi) |Delta| with |c2| V <= (ebar/cbar) E_ac L.
    req = dz.Requirements(hub_load=1000.0, target_db=6.0, length_limit=0.01)
    # No design is feasible: a tiny search reports the same facts as a longer one (which only
    # lowers the violations of the design it returns; an infeasible one is not refined).
    result = dz.optimise(req, seed=0, popsize=5, maxiter=10)
    assert not result.feasible and result.binding == ()
    assert set(result.violations) <= set(dz.CONSTRAINTS) and "actuator_field" in result.violations
    # The reported values are those of the returned design, re-evaluated.
    again = dz.evaluate(result.design, req).violations(0)
    assert again.keys() == result.violations.keys()
    assert all(math.isclose(again[k], v, rel_tol=1e-9) for k, v in result.violations.items())


def _same_bits(a, b) -> bool:
    """``a`` and ``b`` (results, their evaluations, designs) equal field by field, arrays bit for bit."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
    if type(a) is not type(b):
        return False
    if isinstance(a, tuple) and hasattr(a, "_fields"):
        return all(_same_bits(getattr(a, f), getattr(b, f)) for f in a._fields)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_same_bits(u, v) for u, v in zip(a, b))
    if isinstance(a, dict):
        return list(a) == list(b) and all(_same_bits(a[k], b[k]) for k in a)
    if isinstance(a, float):
        return a.hex() == b.hex() or (math.isnan(a) and math.isnan(b))
    return a == b


def test_a_search_asked_again_is_the_search_run_again():
    """A nominal search and the first round of the robust one are the same search: it is run once,
    and the kept result is, bit for bit, what running it again gives (each caller its own copy)."""
    req = dz.Requirements(hub_load=250.0, target_db=6.0, zeta=0.02)
    options = dict(seed=1, popsize=5, maxiter=4, tol=1e-3, refine=True)
    dz._kept_search.cache_clear()
    first = dz.optimise(req, controller="hhc", **options)
    second = dz.optimise(req, controller="hhc", **options)
    assert dz._kept_search.cache_info().hits == 1 and dz._kept_search.cache_info().misses == 1
    fresh = dz._optimise_once(req, x0=None, hhc=True, **options)
    assert _same_bits(first, fresh) and _same_bits(second, fresh)
    assert second.evaluation.constraints is not first.evaluation.constraints  # a copy
    # The robust search's first round is that same nominal search.
    robust = dz.optimise(
        req.with_(perturbations=dz.robustness_cases()[:3]), controller="hhc", robust_rounds=1, **options
    )
    assert dz._kept_search.cache_info().hits == 2
    assert robust.design == fresh.design and robust.evaluations >= fresh.evaluations
    # Another seed is another search.
    dz.optimise(req, controller="hhc", **{**options, "seed": 2})
    assert dz._kept_search.cache_info().misses == 2


@pytest.mark.parametrize("robust", [False, True], ids=["nominal", "two perturbed systems"])
def test_the_search_sees_the_evaluations_of_the_points_it_asks_for(monkeypatch, robust):
    """Differential evolution asks for the constraints of a population and then for the masses
    of its feasible trials: those come from the population's evaluation, and must be, bit for
    bit, the masses and constraint rows of a fresh evaluation of the points asked for."""
    import scipy.optimize

    real = scipy.optimize.differential_evolution
    asked = []

    def recording(func, bounds, constraints, **options):
        def objective(x):
            value = func(x)
            asked.append(("mass", np.array(x, copy=True), np.array(value, copy=True)))
            return value

        def rows(x):
            value = constraints.fun(x)
            asked.append(("rows", np.array(x, copy=True), np.array(value, copy=True)))
            return value

        nonlinear = scipy.optimize.NonlinearConstraint(rows, constraints.lb, constraints.ub)
        return real(objective, bounds, constraints=nonlinear, **options)

    monkeypatch.setattr(scipy.optimize, "differential_evolution", recording)
    req = dz.Requirements(hub_load=250.0, target_db=6.0, zeta=0.02, length_limit=1.0)
    req = req.with_(perturbations=dz.robustness_cases()[:2]) if robust else req
    dz._optimise_once(req, seed=2, popsize=5, maxiter=8, tol=1e-3, refine=False, x0=None, hhc=True)
    kept = [i for i, name in enumerate(dz.HHC_CONSTRAINTS) if name not in dz._HHC_BY_CONSTRUCTION]
    variables = len(dz.HHC_SEARCH_BOUNDS)
    subsets = 0
    for kind, x, value in asked:
        x = x.reshape(variables, -1)
        fresh = dz.evaluate_hhc(dz.hhc_search_designs(x, req), req)
        expected = fresh.mass if kind == "mass" else np.clip(fresh.constraints[kept], -10.0, 10.0)
        assert np.array_equal(value, expected.reshape(value.shape), equal_nan=True), kind
        subsets += kind == "mass" and 1 < x.shape[1] < 5 * variables
    assert subsets > 0  # the masses of feasible trials only were asked for


@pytest.mark.parametrize("controller", ["hhc", "loop"])
@pytest.mark.parametrize("cases", [0, 3])
def test_a_design_s_evaluation_does_not_depend_on_the_others_evaluated_with_it(controller, cases):
    """What the search's reuse of a population's columns rests on: a design evaluated among
    others, or among a subset of them, gets the same masses and constraints, bit for bit
    (nominal, and a sub-problem with fewer perturbed systems than are stacked)."""
    rng = np.random.default_rng(7)
    hhc_ = controller == "hhc"
    bounds = list((dz.HHC_SEARCH_BOUNDS if hhc_ else dz.SEARCH_BOUNDS).values())
    to_designs, judge = (dz.hhc_search_designs, dz.evaluate_hhc) if hhc_ else (dz.search_designs, dz.evaluate)
    req = dz.Requirements(hub_load=1000.0, target_db=10.0, zeta=0.02, length_limit=1.0)
    req = req.with_(perturbations=tuple(dz.robustness_cases()[i] for i in (3, 100, 200)[:cases]))
    lower, upper = np.array(bounds).T
    for _ in range(3):
        x = lower[:, None] + rng.random((len(bounds), 40)) * (upper - lower)[:, None]
        x[0] = np.round(x[0])
        every = judge(to_designs(x, req), req)
        some = np.sort(rng.choice(40, size=int(rng.integers(2, 30)), replace=False))
        part = judge(to_designs(x[:, some], req), req)
        assert np.array_equal(every.mass[some], part.mass, equal_nan=True)
        assert np.array_equal(every.constraints[:, some], part.constraints, equal_nan=True)


def test_mass_model_against_a_hand_computation():
    req = dz.Requirements()
    d = dz.Design(n_piezo=10, t_piezo=1e-3, t_metal=0.2e-3, diameter=10e-3, a=60e-3, b=0.1, gain=1.0)
    ev = dz.evaluate(d, req)
    area = math.pi * 0.005**2
    stack = area * (10 * 1e-3 * 7500.0 + 11 * 0.2e-3 * 2700.0)  # datasheet PZT-5H (7500), Al 6061-T6
    links = 4 * 0.06 * (10e-3 * 5e-3) * 7850.0  # four steel links 10 x 5 mm
    assert ev.stack_mass[0] == pytest.approx(stack, rel=1e-12)
    assert ev.link_mass[0] == pytest.approx(links, rel=1e-12)
    frame = sum(7850.0 * d.length * f / (250e6 / 2.0) for f in ev.preload[:, 0])  # steel tie rods at yield / 2
    assert ev.frame_mass[0] == pytest.approx(frame, rel=1e-12)
    assert ev.amplifier_mass[0] == pytest.approx(ev.apparent_power[0] / 60.0, rel=1e-12)  # 60 VA/kg
    assert ev.mass[0] == pytest.approx(2 * (stack + links) + frame + ev.amplifier_mass[0], rel=1e-12)


def test_same_seed_same_design():
    req = dz.Requirements(hub_load=250.0, target_db=10.0, length_limit=1.0)
    first = dz.optimise(req, seed=5, popsize=6, maxiter=15, refine=False, controller="hhc")
    second = dz.optimise(req, seed=5, popsize=6, maxiter=15, refine=False, controller="hhc")
    assert first.design == second.design


def test_aris_mass_reaches_the_target():
    req = dz.Requirements()
    mass = dz.aris_mass_for_reduction([6.0, 12.0, 200.0], req)
    for target, m in zip((6.0, 12.0), mass[:2]):
        base = piezoavc.active_response(req.r, system="baseline").a2
        with_absorber = piezoavc.passive_response(req.r, m).a2
        assert 20 * np.log10(abs(base) / abs(with_absorber)) == pytest.approx(target, abs=1e-6)
    assert np.isnan(mass[2])


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(bias_field=-1.0),
        dict(bias_field=4e6),
        dict(gain_margin=0.5),
        dict(hub_load=0.0),
        dict(length_limit=-1.0),
        dict(rolloff=0.5),
        dict(zeta=-0.1),
        dict(phase_margin_deg=200.0),
        dict(material=piezoavc.materials.by_name("PZT-4")),
    ],
)
def test_bad_requirements_raise(kwargs):
    with pytest.raises(ValueError):
        dz.Requirements(**kwargs)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(n_piezo=0),
        dict(t_piezo=0.0),
        dict(diameter=-1e-3),
        dict(gain=-1.0),
        dict(phase_deg=math.nan),
        dict(link_width=0.0),
    ],
)
def test_bad_designs_raise(kwargs):
    with pytest.raises(ValueError):
        dz.Design(**kwargs)


def test_bias_window_both_branches():
    # APC's Navy VI ratings: 5 V/mil AC, 10 V/mil DC (196.85 and 393.70 kV/m).
    ac, dc = 5.0 / 25.4e-6, 10.0 / 25.4e-6
    none = dz.Requirements()
    assert none.field_amplitude_limit == pytest.approx(196850.3937, rel=1e-9)  # E_ac
    low = dz.Requirements(bias_field=50e3)  # reverse branch: E_ac + E_b = 246.85 kV/m < E_dc - E_b
    assert low.field_amplitude_limit == pytest.approx(246850.3937, rel=1e-9)
    high = dz.Requirements(bias_field=150e3)  # forward branch binds: E_dc - E_b = 243.70 kV/m < E_ac + E_b
    assert high.field_amplitude_limit == pytest.approx(243700.7874, rel=1e-9)
    assert ac + 150e3 > dc - 150e3 and ac + 50e3 < dc - 50e3
    # The evaluation's field constraint uses the forward branch: g = E / (E_dc - E_b) - 1.
    d = dz.Design(n_piezo=10, t_piezo=1e-3, t_metal=0.2e-3, diameter=10e-3, a=60e-3, b=0.1, gain=1.0)
    ev = dz.evaluate(d, high)
    assert ev.constraints[0, 0] == pytest.approx(ev.actuator_field[0] / (dc - 150e3) - 1.0, rel=1e-12)
    hhc_ev = dz.evaluate_hhc(dataclasses.replace(d, gain=0.0), high.with_(target_db=6.0))
    assert hhc_ev.constraints[0, 0] == pytest.approx(hhc_ev.actuator_field[0] / (dc - 150e3) - 1.0, rel=1e-12)


def test_damping_is_a_stated_parameter():
    h = piezoavc.Helicopter()
    req = dz.Requirements(zeta=0.02)
    assert req.helicopter.C == pytest.approx(0.02 * 2 * h.M_F * math.sqrt(h.K / h.M_F), rel=1e-12)
    assert dz.Requirements().helicopter.C == h.C
    assert req.with_(target_db=3.0).helicopter.C == pytest.approx(req.helicopter.C, rel=1e-12)


def test_static_gain_of_a_dc_coupled_loop_against_loadpath():
    # Without the sensor's DC blocking the rate realisation's static gain sets the static
    # stiffness: the DC field equals loadpath.static_state's at the largest load factor.
    lags = control.LoopLags(2000.0, 10000.0, 1e-4, 1.5, 0.0)
    req = dz.Requirements(lags=lags, zeta=0.02)
    d = dz.Design.paper(gain=0.3, phase_deg=180.0)
    ev = dz.evaluate(d, req)
    stack, constants, mech, cr = _hardware(d, req)
    Gc = d.gain * np.exp(1j * np.deg2rad(d.phase_deg)) / complex(lags.response(req.omega))
    g0 = loadpath.static_gain(
        math.degrees(math.atan2(Gc.imag, Gc.real)),
        control.LoopModel(helicopter=req.helicopter, omega=req.omega, rolloff=req.rolloff),
    )
    Ks = req.helicopter.K + cr.Fs + cr.F0 + cr.F1 * abs(Gc) * g0
    z = loadpath.support_load(req.helicopter, req.load_path.load_factor_max) / Ks
    field = abs(abs(Gc) * g0 * cr.potential_per_displacement * z) / d.t_piezo
    assert ev.dc_field[0] == pytest.approx(field, rel=1e-9)
    assert ev.field_limit[0] == pytest.approx(min(req.ac_field_rating - field, req.dc_field_rating + field), rel=1e-9)


def test_pareto_front_is_monotone_and_hhc_rejects_a_gain():
    req = dz.Requirements(hub_load=250.0, length_limit=1.0, zeta=0.02)
    front = dz.pareto_front([6.0, 10.0], req, seed=0, controller="hhc", popsize=6, maxiter=30)
    ok = np.isfinite(front.mass)
    assert np.all(np.diff(front.mass[ok]) >= 0)
    with pytest.raises(ValueError, match="gain 0"):
        dz.evaluate_hhc(dz.Design(gain=1.0))
    with pytest.raises(ValueError, match="controller"):
        dz.optimise(dz.Requirements(), controller="pid")
    from piezoavc.plots import design as dp

    with pytest.raises(ValueError, match="markers"):
        dp.plot_pareto({"f": front}, markers={"g": "s"})


def test_assumptions_table_covers_the_requirements():
    from piezoavc import damping

    h = damping.helicopter_with_damping_ratio(piezoavc.Helicopter(), 0.02)
    rows = dz.assumptions(dz.Requirements(helicopter=h, perturbations=dz.robustness_cases()))
    quantities = {r[0]: r[1] for r in rows}
    # the damping as its C and its modal ratio (piezoavc.damping), 2 % by construction
    assert quantities["support damping C (modal damping ratio of the bare support)"].endswith("(2 %)")
    assert quantities["robustness: perturbed systems every constraint must hold in"].startswith("256")
    assert {
        "AC field rating (amplitude)",
        "DC field rating",
        "joints",
        "phase margin",
        "compressive stress limit",
        "amplifier rating per kilogram (peak V I)",
        "load factor range",
    } <= set(quantities)
    assert all(len(r) == 4 and all(isinstance(x, str) for x in r) for r in rows)


def test_drawing_is_to_scale():
    import matplotlib

    matplotlib.use("Agg")
    from piezoavc.plots import schematics

    d = dz.Design(n_piezo=20, t_piezo=1e-3, t_metal=0.1e-3, diameter=8e-3, a=0.0125, b=0.0221)
    figure = schematics.draw_designs(
        [("paper", piezoavc.Stack(), piezoavc.Mechanism()), ("d", d.stack(), d.mechanism())]
    )
    patches = {p.get_gid(): p for p in figure.axes[0].patches if p.get_gid()}
    xy = patches["design-1:rhombus"].get_xy()[:4]  # mm
    assert np.ptp(xy[:, 0]) == pytest.approx(d.b * 1e3) and np.ptp(xy[:, 1]) == pytest.approx(
        math.sqrt(4 * d.a**2 - d.b**2) * 1e3
    )
    assert np.hypot(*(xy[0] - xy[1])) == pytest.approx(d.a * 1e3)
    stack = patches["design-1:stack"]
    assert stack.get_width() == pytest.approx(d.length * 1e3) and stack.get_height() == pytest.approx(8.0)


def test_design_plots_draw_their_data(optimised):
    import matplotlib

    matplotlib.use("Agg")
    from piezoavc.plots import design as dp

    req, d = optimised.requirements, optimised.design
    figure = dp.plot_design_response(d, req, r=np.linspace(2.0, 4.0, 201))
    lines = {line.get_gid(): line for line in figure.axes[0].lines if line.get_gid()}
    x = lines["design"].get_xdata()
    k = np.argmin(np.abs(x - req.r))
    # At the forcing the lagged causal loop equals the complex gain: a direct 2x2 solve there.
    ev = optimised.evaluation
    G = d.gain * np.exp(1j * np.deg2rad(d.phase_deg))
    X = _solve(req.with_(omega=x[k] * req.helicopter.omega_ref), ev.Fs[0] + ev.F0[0] + ev.F1[0] * G, 1.0)
    a2 = abs(X[1]) * (x[k] * req.helicopter.omega_ref) ** 2 * req.helicopter.M_F
    assert lines["design"].get_ydata()[k] == pytest.approx(a2, rel=0.05)
    front = dz.ParetoFront(
        np.array([6.0]), np.array([optimised.mass]), (optimised,), dz.aris_mass_for_reduction([6.0], req), req
    )
    pareto = dp.plot_pareto({"f": front}, requirements=req)
    assert {line.get_gid() for line in pareto.axes[0].lines} >= {"front:f", "aris"}
    assert pareto.axes[0].lines[0].get_ydata()[0] == pytest.approx(optimised.mass)
    with pytest.raises(ValueError):
        dp.plot_pareto({})


def test_live_front_interpolates_the_optimised_designs(optimised_hhc):
    import matplotlib

    matplotlib.use("Agg")
    from piezoavc import live
    from piezoavc.live import design_front, spec
    from piezoavc.live.bokeh_figure import render
    from piezoavc.live.kernel import KernelFigure

    r = optimised_hhc
    req = r.requirements
    targets = np.array([8.0, 9.0, 10.0, 11.0])
    infeasible = dz.optimise(req.with_(target_db=80.0), seed=0, popsize=5, maxiter=3, refine=False, controller="hhc")
    assert not infeasible.feasible
    results = (r, r, r, infeasible)
    fronts = [
        dz.ParetoFront(
            targets,
            np.array([x.mass if x.feasible else np.nan for x in results]),
            results,
            dz.aris_mass_for_reduction(targets, req),
            req.with_(hub_load=load),
        )
        for load in (250.0, 500.0, 1000.0)
    ]
    figure = design_front.front_figure(fronts)
    out = spec.evaluate(figure, targets, front=1)
    np.testing.assert_allclose(out["mass"][:3], r.mass, rtol=1e-12)
    np.testing.assert_allclose(out["aris"][:3], fronts[0].aris_mass[:3], rtol=1e-12)
    assert np.isnan(out["mass"][3]) and np.isnan(out["aris"][3])  # beyond the last feasible target
    ev = r.evaluation
    assert out["field_ratio"][0] == pytest.approx(ev.actuator_field[0] / ev.field_limit[0])
    assert out["stress_ratio"][0] == pytest.approx(ev.maximum_stress[0] / req.load_path.compressive_stress_limit)
    message, _ = spec.limit_status(figure, front=0, target=10.5)
    assert message == "no feasible design found above this target"
    assert spec.limit_status(figure, front=0, target=9.0) == (None, "")
    kernel = KernelFigure(figure)
    kernel.update(front=0)
    assert "data-piezoavc-live=" in live.to_html(render(figure)) and kernel.png()[:4] == b"\x89PNG"
    with pytest.raises(ValueError):
        design_front.front_figure(fronts[:2])
    node = shutil.which("node")
    if node:  # the generated JavaScript (the book's kernel-free figure) equals the NumPy model
        from piezoavc.live.bokeh_figure import js_model

        function = js_model(figure.model)
        xs = list(np.linspace(8.0, 11.0, 13))
        args = [xs, 1.0] + [figure.fixed[n] for n in figure.model().fixed]
        script = (
            function.source + f"\nconst out = {function.name}(...JSON.parse(process.argv[1]));\n"
            "const plain = {}; for (const k in out) plain[k] = Array.from(out[k], v => Number.isFinite(v) ? v : null);\n"
            "process.stdout.write(JSON.stringify(plain));"
        )
        got = json.loads(
            subprocess.run(
                [node, "-e", script, json.dumps(args)], capture_output=True, text=True, check=True, timeout=60
            ).stdout
        )
        expected = spec.evaluate(figure, xs, front=1)
        for name in ("mass", "length", "aris"):
            js = np.array([np.nan if v is None else v for v in got[name]], dtype=float)
            if name in {c.output for c in figure.curves}:  # curves stop where not valid
                js = np.where(np.array(got["feasible"], dtype=float) > 0, js, np.nan)
            np.testing.assert_allclose(js, expected[name], rtol=1e-12, err_msg=name)


@pytest.mark.parametrize("parameter", ["K", "omega", "c33"])
def test_sensitivity_without_a_change_is_the_nominal_design(optimised, optimised_hhc, parameter):
    for result, controller in ((optimised, "loop"), (optimised_hhc, "hhc")):
        s = dz.design_sensitivity(result.design, parameter, [0.0], result.requirements, controller=controller)
        ev = result.evaluation
        assert s.stable[0]
        assert s.reduction_db[0] == pytest.approx(ev.reduction_db[0], rel=1e-9)
        assert s.field_ratio[0] == pytest.approx(ev.actuator_field[0] / ev.field_limit[0], rel=1e-9)


def test_loop_in_a_perturbed_system_against_the_recheck(optimised):
    """The loop's robust evaluation in one corner: the field at the perturbed forcing with the
    gain the nominal realisation gives there (piezoavc.control.controller, with the lags), and
    the gain margin of the perturbed plant with the nominal controller, both re-checked."""
    r = optimised
    row = (1.05, 0.95, 0.95, 1.05, 1.05, 0.95, 1.05, 0.95)
    ev = dz.evaluate(r.design, r.requirements.with_(perturbations=[row]))
    g_case = ev.robust.constraints[0, :, 0]
    req = r.requirements
    real = _real_system(req, row)
    G = r.design.gain * np.exp(1j * np.deg2rad(r.design.phase_deg)) / complex(req.lags.response(req.omega))
    model = control.LoopModel(helicopter=req.helicopter, omega=req.omega, rolloff=req.rolloff)
    G_real = abs(G) * complex(control.controller(math.degrees(np.angle(G)), model).response(real.omega))
    G_real *= complex(req.lags.response(real.omega))
    at_forcing = dataclasses.replace(r.design, gain=abs(G_real), phase_deg=math.degrees(np.angle(G_real)))
    value, limit = recheck(at_forcing, real)["actuator_field"]
    assert g_case[dz.CONSTRAINTS.index("actuator_field")] == pytest.approx(value / limit - 1.0, rel=1e-6)
    tuned = dataclasses.replace(real, omega=req.omega)
    gm = float(dz.evaluate(r.design, tuned).margins.gain[0])
    check = recheck(r.design, tuned, gain_max_factor=1.5 * gm / req.gain_margin)
    assert check["stability"][1] / (check["stability"][0] / req.gain_margin) == pytest.approx(gm, rel=2e-3)
    assert g_case[dz.CONSTRAINTS.index("stability")] == pytest.approx(req.gain_margin / gm - 1.0, rel=1e-9)


def test_robustness_study_uses_the_book_study_and_its_tuned_aris(robust_hhc):
    """dz.robustness_study: the draws are uncertainty.study's (same seed, same nine factors),
    the ARIS is tuned at the requirements' damping, and a draw's field and reduction are
    re-checked in the real system built here from the study's factors by name."""
    from piezoavc import robustness, uncertainty

    r = robust_hhc
    req = dataclasses.replace(r.requirements, perturbations=())
    s = dz.robustness_study(r.design, req, draws=12, seed=4)
    plant = hhc.Plant(helicopter=req.helicopter, omega=req.omega)
    book = uncertainty.study(draws=12, seed=4, design=uncertainty.design(plant=plant))
    np.testing.assert_array_equal(s.study.factors, book.factors)
    np.testing.assert_array_equal(s.study.omega_factor, book.omega_factor)
    assert s.study.design.absorber_mass == pytest.approx(
        robustness.optimum_absorber_mass(req.r, req.helicopter, 12.5), rel=1e-12
    )
    np.testing.assert_array_equal(s.study.result.aris_db, book.result.aris_db)
    z0, T = hhc_plant(r.design, req)
    u = complex(r.evaluation.command[0])
    z_t = abs(z0 + T * u)
    R = abs(T) ** 2 * z_t / (abs(z0) - z_t)
    names = uncertainty.PARAMETERS
    for i in (0, 7):
        f = dict(zip(names, book.factors[i]))
        row = (f["K"], f["C"], f["M_H"], f["M_F"], f["c33"], f["e33"], f["eps33"], book.omega_factor[i])
        real = _real_system(req, row)
        z0_c, T_c = hhc_plant(r.design, real)
        u_c = complex(hhc.converged_command(z0_c, T_c, T, R=R))
        value, limit = recheck_hhc(r.design, real, u_c, estimate=(T, R))["actuator_field"]
        assert s.field_ratio[i] == pytest.approx(value / limit, rel=1e-6)
        base = _solve(real, 0.0, real.hub_load)[1] * -(real.omega**2)
        assert s.reduction_db[i] == pytest.approx(20 * math.log10(abs(base) / abs(z0_c + T_c * u_c)), rel=1e-9)
