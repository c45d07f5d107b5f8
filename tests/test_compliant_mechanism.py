"""The mechanism as built (issue 15, item 5): compliant links and joints of the rhombus.

References are independent of the package's derivation: a direct stiffness-matrix solve
of the four-link truss with the stack on its diagonal (nodes A B C D in the plane, bar
elements, corner blocks with hinge springs), the rigid closed forms typed in
(F^s = tan^2/a1, F_0 = tan^2/c1, F_1 = -tan^2 b1 c2/(a1 c1), eqs. 16, 20), series springs by
hand, Paros and Weisbord's thin-neck hinge formula and SciPy quadrature of the notch.
"""

import math

import numpy as np
import pytest
from scipy import integrate

import piezoavc
from piezoavc import mechanism as mz
from piezoavc.mechanism import Joints, Links, Mechanism

CONSTANTS = piezoavc.StackConstants(4.18e-7, 7.9, 5.66e-7, -1.87e-8)  # the paper's, rounded


# ------------------------------------------------------------------ the independent truss


def truss(
    mech: Mechanism,
    stack_compliance: float,
    link_stiffness: float,
    hinge: float,
    delta: float,
    free_stroke: float = 0.0,
):
    """Planar truss ABCD, A fixed (hub), C moving along AC by ``delta`` (fuselage).

    Nodes carry (x, y, block rotation). Links are bars of stiffness ``link_stiffness``
    (inf: rigid, a large penalty); a link's rotation is the transverse displacement
    difference over its length, tied to each end's block by a spring ``hinge``. The stack is
    a bar B-D of compliance ``stack_compliance`` with a free elongation ``free_stroke``.
    Returns (force at C along AC that holds ``delta``, stack tension).
    """
    a, b = mech.a, mech.b
    h, w = math.sqrt(a**2 - (b / 2) ** 2), b / 2
    nodes = {"A": (0.0, -h), "B": (-w, 0.0), "C": (0.0, h), "D": (w, 0.0)}
    index = {name: 3 * i for i, name in enumerate(nodes)}
    K = np.zeros((12, 12))
    big = 1e6 * max(1.0 / stack_compliance, 1.0)
    k_link = big if math.isinf(link_stiffness) else link_stiffness

    def add(vector, k):
        K[:, :] += k * np.outer(vector, vector)

    def bar_vector(i, j):
        (xi, yi), (xj, yj) = nodes[i], nodes[j]
        length = math.hypot(xj - xi, yj - yi)
        n = np.array([xj - xi, yj - yi]) / length
        g = np.zeros(12)
        g[index[i] : index[i] + 2] = -n
        g[index[j] : index[j] + 2] = n
        return g, n, length

    for i, j in (("A", "B"), ("B", "C"), ("C", "D"), ("D", "A")):
        g, n, length = bar_vector(i, j)
        add(g, k_link)
        if hinge > 0.0:
            perp = np.array([-n[1], n[0]])
            rotation = np.zeros(12)
            rotation[index[i] : index[i] + 2] = -perp / length
            rotation[index[j] : index[j] + 2] = perp / length
            for end in (i, j):
                spring = rotation.copy()
                spring[index[end] + 2] -= 1.0
                add(spring, hinge)
    g_stack, _, _ = bar_vector("B", "D")
    add(g_stack, 1.0 / stack_compliance)
    # The stack's free elongation acts as a pair of forces k_s * e0 pushing B and D apart.
    F = g_stack * free_stroke / stack_compliance
    fixed = [index["A"], index["A"] + 1, index["A"] + 2, index["C"], index["C"] + 2]
    if hinge == 0.0:
        fixed += [index["B"] + 2, index["D"] + 2]
    prescribed = index["C"] + 1
    q = np.zeros(12)
    q[prescribed] = delta
    free = [k for k in range(12) if k not in fixed and k != prescribed]
    q[free] = np.linalg.solve(K[np.ix_(free, free)], F[free] - K[np.ix_(free, [prescribed])] @ [delta])
    reaction = K[prescribed] @ q - F[prescribed]
    tension = (g_stack @ q - free_stroke) / stack_compliance
    return reaction, tension


def truss_feedback(mech: Mechanism, constants=CONSTANTS):
    a1, b1, c1, c2 = constants
    k_l = math.inf if mech.link_compliance == 0.0 else 1.0 / mech.link_compliance
    k_r = mech.joint_rotational_stiffness
    Fs, Ts = truss(mech, a1, k_l, k_r, 1.0)
    F0, Ta = truss(mech, c1, k_l, k_r, 1.0)
    P_V, T_V = truss(mech, c1, k_l, k_r, 0.0, free_stroke=c2)  # one volt, C held
    f_V = -P_V  # force on the hub per volt
    F1 = -f_V * b1 * Ts  # V = G phi, phi = b1 T (11), (21)
    return {
        "Fs": Fs,
        "F0": F0,
        "F1": F1,
        "force_per_volt": f_V,
        "sensor_load_per_displacement": Ts,
        "actuator_load_per_displacement": Ta,
        "actuator_load_per_volt": T_V,
        "stroke_per_free_stroke": -P_V / F0 / c2,
    }  # C free: P = F0 Delta + P_V V = 0


MECHANISMS = {
    "paper, steel links": Mechanism(links=Links()),
    "flat, thin links": Mechanism(0.2943, 0.5877, links=Links(width=4e-3, thickness=2e-3)),
    "steep, aluminium": Mechanism(0.05, 0.04, links=Links(modulus=70e9, density=2700.0)),
    "flexure, rigid links": Mechanism(0.06, 0.1, joints=Joints("flexure", notch_radius=3e-3, neck=1e-3)),
    "flexure, steel links": Mechanism(
        0.1, 0.19, links=Links(), joints=Joints("flexure", notch_radius=2e-3, neck=0.8e-3)
    ),
    "pins with play": Mechanism(links=Links(), joints=Joints("pin")),
}


@pytest.mark.parametrize("name", MECHANISMS)
def test_against_a_direct_solve_of_the_truss(name):
    mech = MECHANISMS[name]
    ours = mz.compliant_response(CONSTANTS, mech)._asdict()
    reference = truss_feedback(mech)
    rigid_links = mech.link_compliance == 0.0
    for key, value in reference.items():
        # A penalty of 1e6 x the stack's stiffness stands for rigid links in the truss.
        assert ours[key] == pytest.approx(value, rel=1e-5 if rigid_links else 1e-9), key
    fb = piezoavc.feedback_stiffness(CONSTANTS, mech)
    assert fb == pytest.approx((reference["Fs"], reference["F0"], reference["F1"]), rel=1e-5 if rigid_links else 1e-9)


def test_rigid_limit_is_todays_numbers():
    """links=None, joints=None: the closed forms of eqs. (16), (20) to 1e-9."""
    for mech in (Mechanism(), Mechanism(0.06, 0.1), Mechanism(0.2943, 0.5877)):
        t2 = (4 * mech.a**2 - mech.b**2) / mech.b**2
        a1, b1, c1, c2 = CONSTANTS
        hand = (t2 / a1, t2 / c1, -t2 * b1 * c2 / (a1 * c1))
        assert piezoavc.feedback_stiffness(CONSTANTS, mech) == pytest.approx(hand, rel=1e-9)
        through_compliant = mz.compliant_response(CONSTANTS, mech)
        assert (through_compliant.Fs, through_compliant.F0, through_compliant.F1) == pytest.approx(hand, rel=1e-9)
        assert through_compliant.force_per_volt == pytest.approx(-c2 * math.sqrt(t2) / c1, rel=1e-9)
        assert mz.displacement_amplification(CONSTANTS, mech) == pytest.approx(1 / math.sqrt(t2), rel=1e-9)
    # the paper's mechanism with the FE constants: chapter 3's numbers
    assert piezoavc.feedback_stiffness(piezoavc.stack_constants()).Fs == pytest.approx(846160.45, rel=1e-8)


def test_force_per_volt_of_the_rigid_rhombus_is_the_closed_form():
    """f_V = -c2 tan(Psi) / c1 (eqs. 12-15) through the derived function (from the disk cache)."""
    assert callable(getattr(mz._actuator_force_numeric, "builder", None))
    for mech in (Mechanism(), Mechanism(0.06, 0.1), Mechanism(0.2943, 0.5877)):
        _, _, c1, c2 = CONSTANTS
        assert mz.actuator_force_per_volt(CONSTANTS, mech) == pytest.approx(-c2 * mech.tan_psi / c1, rel=1e-14)


def test_stiff_links_converge_to_the_rigid_rhombus():
    rigid = np.array(piezoavc.feedback_stiffness(CONSTANTS, Mechanism()))
    errors = []
    for factor in (1.0, 1e2, 1e4, 1e6):
        mech = Mechanism(links=Links(modulus=factor * mz.STEEL_MODULUS))
        errors.append(np.max(np.abs(np.array(piezoavc.feedback_stiffness(CONSTANTS, mech)) / rigid - 1)))
    assert errors[-1] < 1e-6
    assert all(e1 > 50 * e2 for e1, e2 in zip(errors, errors[1:]))  # ~1/E


def test_links_in_series_with_the_stack_by_hand():
    """Pins: links seen along AC, k_l sin^2(Psi), in series with the stack's tan^2(Psi)/c."""
    mech = Mechanism(0.2943, 0.5877, links=Links())
    k_l = 200e9 * 10e-3 * 5e-3 / 0.2943
    sin2 = 1 - (0.5877 / (2 * 0.2943)) ** 2
    assert mz.link_stiffness_along_ac(mech) == pytest.approx(k_l * sin2, rel=1e-12)
    t2 = sin2 / (1 - sin2)
    a1, b1, c1, c2 = CONSTANTS
    fb = piezoavc.feedback_stiffness(CONSTANTS, mech)
    series = lambda k1, k2: k1 * k2 / (k1 + k2)  # noqa: E731
    assert fb.Fs == pytest.approx(series(k_l * sin2, t2 / a1), rel=1e-12)
    assert fb.F0 == pytest.approx(series(k_l * sin2, t2 / c1), rel=1e-12)


def test_issue_15_check_of_the_loop_design():
    """10 x 5 mm steel links, the loop design of chapter 11 (tan Psi = 0.058):
    links 1.15e5 N/m along AC against the stack's F_0 = 2.84e5 N/m (issue 15)."""
    stack = piezoavc.Stack(diameter=34.204e-3, n_layers=2 * 397 + 1, t_metal=5.0e-5, t_piezo=1.4301e-3)
    a, b = 0.294328, 0.587661
    mech = Mechanism(a, b, links=Links())
    assert mech.tan_psi == pytest.approx(0.0582, abs=5e-5)
    assert mz.link_stiffness_along_ac(mech) == pytest.approx(1.15e5, rel=5e-3)
    constants = piezoavc.stack_constants(stack)
    rigid = piezoavc.feedback_stiffness(constants, Mechanism(a, b))
    assert rigid.F0 == pytest.approx(2.84e5, rel=5e-3)
    compliant = piezoavc.feedback_stiffness(constants, mech)
    k = mz.link_stiffness_along_ac(mech)
    assert compliant.F0 == pytest.approx(k * rigid.F0 / (k + rigid.F0), rel=1e-9)
    assert compliant.F0 < 0.3 * rigid.F0


def test_flexure_hinges_add_a_parallel_stiffness():
    """Rigid links, hinges only: the rhombus turns, each of 8 link ends by dpsi = Delta/(2a cos Psi),
    so the hinges add 8 k_r / (2a cos Psi)^2 in parallel with the rigid stack path."""
    mech = Mechanism(0.06, 0.1, joints=Joints("flexure", notch_radius=3e-3, neck=1e-3))
    k_r = mech.joint_rotational_stiffness
    t2 = (4 * 0.06**2 - 0.1**2) / 0.1**2
    cos_psi = 0.1 / 0.12
    # the notches' axial compliance set to zero (rigid links): the derived forms at f_l = 0
    fb = piezoavc.FeedbackStiffness(*mz._compliant_numeric()(*CONSTANTS, 0.06, 0.1, 0.0, k_r)[:3])
    hinge = 8 * k_r / (2 * 0.06 * cos_psi) ** 2
    assert fb.Fs == pytest.approx(t2 / CONSTANTS.a1 + hinge, rel=1e-9)
    assert fb.F0 == pytest.approx(t2 / CONSTANTS.c1 + hinge, rel=1e-9)
    assert fb.F1 == pytest.approx(-t2 * CONSTANTS.b1 * CONSTANTS.c2 / (CONSTANTS.a1 * CONSTANTS.c1), rel=1e-9)


@pytest.mark.parametrize("ratio", [0.3, 0.05, 0.01, 0.002])
def test_notch_hinge_against_quadrature_and_paros_weisbord(ratio):
    E, w, R = 200e9, 10e-3, 2e-3
    t = ratio * R
    hinge = mz.notch_hinge(E, w, t, R)

    def thickness(x):
        return t + 2 * R - 2 * math.sqrt(R**2 - x**2)

    rot = integrate.quad(
        lambda x: 12 / (E * w * thickness(x) ** 3), -R, R, points=[0.0], epsabs=0, epsrel=1e-12, limit=200
    )[0]
    ax = integrate.quad(lambda x: 1 / (E * w * thickness(x)), -R, R, points=[0.0], epsabs=0, epsrel=1e-12, limit=200)[0]
    assert hinge.rotational_stiffness == pytest.approx(1 / rot, rel=1e-7)
    assert hinge.axial_compliance == pytest.approx(ax, rel=1e-7)
    paros = 2 * E * w * t**2.5 / (9 * math.pi * math.sqrt(R))
    assert hinge.rotational_stiffness == pytest.approx(paros, rel=2 * ratio)  # thin-neck limit, O(t/R)


def test_link_bending_in_series_with_the_hinge():
    links = Links()
    mech = Mechanism(0.1, 0.19, links=links, joints=Joints("flexure", notch_radius=2e-3, neck=0.8e-3))
    hinge = mz.notch_hinge(200e9, 10e-3, 0.8e-3, 2e-3).rotational_stiffness
    bending = 6 * 200e9 * (10e-3 * 5e-3**3 / 12) / 0.1  # end moment per end rotation, S-bent beam
    assert mech.joint_rotational_stiffness == pytest.approx(1 / (1 / hinge + 1 / bending), rel=1e-12)
    assert mech.link_compliance == pytest.approx(
        0.1 / (200e9 * 5e-5) + 2 * mz.notch_hinge(200e9, 10e-3, 0.8e-3, 2e-3).axial_compliance, rel=1e-12
    )


def test_mass_stress_buckling_by_hand():
    mech = Mechanism(0.2943, 0.5877, links=Links())
    assert mz.link_mass(mech) == pytest.approx(4 * 0.2943 * 10e-3 * 5e-3 * 7850, rel=1e-12)
    sin_psi = math.sqrt(1 - (0.5877 / (2 * 0.2943)) ** 2)
    s = mz.link_stress(mech, -1000.0)
    assert s.axial_force == pytest.approx(-1000 / (2 * sin_psi), rel=1e-12)
    assert s.stress == pytest.approx(s.axial_force / 50e-6, rel=1e-12)
    euler = math.pi**2 * 200e9 * (10e-3 * 5e-3**3 / 12) / 0.2943**2
    assert s.buckling_load == pytest.approx(euler, rel=1e-12)
    assert s.buckling_ratio == pytest.approx(1000 / (2 * sin_psi) / euler, rel=1e-12)
    assert mz.link_stress(mech, 1000.0).buckling_ratio == 0.0
    assert s.yield_ratio == pytest.approx(abs(s.stress) / 250e6, rel=1e-12)


def test_joint_stress_and_free_play_by_hand():
    pins = Mechanism(links=Links(), joints=Joints("pin", radial_clearance=5e-6, pin_diameter=6e-3))
    sin_psi = pins.height / (2 * pins.a)
    N = 1000 / (2 * sin_psi)
    js = mz.joint_stress(pins, 1000.0)
    assert js.shear == pytest.approx(N / (2 * math.pi * 9e-6), rel=1e-12)
    assert js.bearing == pytest.approx(N / (6e-3 * 10e-3), rel=1e-12)
    play = mz.free_play(pins)
    cos_psi = pins.b / (2 * pins.a)
    assert play.stack_diagonal == pytest.approx(8 * 5e-6 / cos_psi, rel=1e-12)
    assert play.hub_fuselage == pytest.approx(8 * 5e-6 / sin_psi, rel=1e-12)
    # exact geometry: every link 4 c_r longer, BD held -> AC grows by 2 (h' - h)
    h0 = math.sqrt(pins.a**2 - (pins.b / 2) ** 2)
    h1 = math.sqrt((pins.a + 20e-6) ** 2 - (pins.b / 2) ** 2)
    assert play.hub_fuselage == pytest.approx(2 * (h1 - h0), rel=1e-3)
    flex = Mechanism(0.1, 0.19, links=Links(), joints=Joints("flexure", notch_radius=2e-3, neck=0.8e-3))
    delta = 20e-6
    fs = mz.joint_stress(flex, 0.0, delta)
    rotation = delta / (2 * 0.1 * (0.19 / 0.2))
    assert fs.neck_bending == pytest.approx(
        6 * flex.joint_rotational_stiffness * rotation / (10e-3 * 0.8e-3**2), rel=1e-12
    )
    assert mz.free_play(flex) == (0.0, 0.0)


def test_bad_input_raises():
    with pytest.raises(ValueError, match="b must be < 2a"):
        Mechanism(0.05, 0.1)
    with pytest.raises(ValueError, match="width"):
        Links(width=-1.0)
    with pytest.raises(ValueError, match="kind"):
        Joints("glue")
    with pytest.raises(ValueError, match="neck"):
        Mechanism(joints=Joints("flexure", neck=6e-3))
    with pytest.raises(ValueError, match="links"):
        Mechanism(links=(10e-3, 5e-3))
    with pytest.raises(ValueError, match="joints"):
        mz.joint_stress(Mechanism(), 1.0)


def test_design_link_model_is_the_mechanism_links():
    from piezoavc import design

    assert design.LinkModel is Links
    assert design.LinkModel().n_links == 4


def test_issue_15_gain_and_field_of_the_loop_design_with_steel_links():
    """Same net stiffness (the same 14 dB) with 10 x 5 mm steel links: |G| 219 instead of 17.5,
    2.7 x the actuator voltage (issue 15). kappa K = K + F^s + F_0 - F_1 |G| at eta = 180 deg, and the
    voltage G phi with phi = b1 T_sensor (11), eq. (21)."""
    stack = piezoavc.Stack(diameter=34.204e-3, n_layers=2 * 397 + 1, t_metal=5.0e-5, t_piezo=1.4301e-3)
    constants = piezoavc.stack_constants(stack)
    K = piezoavc.Helicopter().K
    gain = 17.5236
    rigid = piezoavc.feedback_stiffness(constants, Mechanism(0.294328, 0.587661))
    steel = Mechanism(0.294328, 0.587661, links=Links())
    built = piezoavc.feedback_stiffness(constants, steel)
    net = K + rigid.Fs + rigid.F0 - rigid.F1 * gain
    new_gain = (K + built.Fs + built.F0 - net) / built.F1
    assert new_gain == pytest.approx(219, abs=1.0)
    phi_rigid = mz.induced_potential_per_displacement(constants, Mechanism(0.294328, 0.587661))
    phi_built = mz.induced_potential_per_displacement(constants, steel)
    assert new_gain * abs(phi_built) / (gain * abs(phi_rigid)) == pytest.approx(2.7, abs=0.05)
