"""``python -m piezoavc``: every option honoured or refused; bad input is a one-line error, exit 2."""

import csv
import math

import numpy as np
import pytest
from cli_run import run, run_here  # run: a real process; run_here: main() in this one

USER = ["--hub-mass", "450", "--fuselage-mass", "3800", "--stiffness", "9e6", "--damping", "3000"]
FS, F0, F1 = 8.44e5, 6.238e5, 2.2e5  # N/m, the paper's rounded stiffnesses


def refused(out, *words):
    assert out.returncode == 2, (out.stdout, out.stderr)
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in out.stderr, out.stderr
    assert lines[0].startswith("python -m piezoavc ") and ": error: " in lines[0]
    for word in words:
        assert word in lines[0], lines[0]


def table(text):
    lines = [line for line in text.splitlines() if not line.startswith("#")]
    return next(csv.reader([lines[0]])), np.loadtxt(lines[1:], delimiter=",", ndmin=2, dtype=object)


def test_constants_paper_prints_the_papers_values():
    out = run("constants", "--constants", "paper")
    assert out.returncode == 0, out.stderr
    rows = {
        line.split(",")[0]: float(line.split(",")[1])
        for line in out.stdout.splitlines()
        if not line.startswith(("#", "name"))
    }
    assert rows["Fs"] == 844000.0 and rows["F0"] == 623800.0 and rows["F1"] == 220000.0
    assert rows["c2"] == -1.870e-8


@pytest.mark.parametrize(
    "args, words",
    [
        (["constants", "--constants", "paper", "--layers", "81"], ["--constants paper"]),
        (["constants", "--layers", "1"], ["no piezo layer"]),
        (["optimum", "--layers", "1"], ["no piezo layer"]),
        (["response", "--points", "0"], ["--points"]),
        (["response", "--r-min", "5", "--r-max", "1"], ["--r-max", "--r-min"]),
        (["response", "--r-min", "0"], ["--r-min"]),
        (["response", "--points", "3", "-o", "/nonexistent/x.csv"], ["/nonexistent"]),
        (["response", "--absorber-mass", "1.3", "--gain", "3"], ["--gain"]),
        (["response", "--lever-ratio", "10"], ["--absorber-mass"]),
        (["response", "--forcing-per-rev", "4"], ["--rotor-speed"]),
        (["response", "--axis", "per-rev"], ["--rotor-speed"]),
        (["constants", "--material", "unobtainium"], ["unobtainium"]),
        (["response", "--hub-mass", "-3"], ["M_H"]),
        (["optimum", "--forcing", "-120"], ["forcing"]),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, words):
    refused(run_here(*args), *words)


def test_bad_input_from_a_real_process_is_one_line_and_exit_2():
    refused(run("response", "--r-min", "5", "--r-max", "1"), "--r-max", "--r-min")


def test_options_are_mutually_exclusive_forcings():
    out = run_here("optimum", "--forcing", "120", "--forcing-hz", "19")
    assert out.returncode == 2 and "not allowed with" in out.stderr


def test_optimum_for_another_helicopter_is_judged_at_its_forcing():
    out = run_here("optimum", *USER, "--forcing", "120")
    assert out.returncode == 0, out.stderr
    assert "tuned at 120 rad/s" in out.stdout
    header, data = table(out.stdout)
    assert header[:3] == ["case", "gain [V/V]", "kind"]
    # |G*| = (K + F^s + F_0) / F_1 with the paper's stiffnesses
    assert float(data[1, 1]) == pytest.approx((9e6 + FS + F0) / F1, rel=1e-10)
    assert list(data[:, 2]) == ["stable", "marginally stable", "statically divergent"]


def test_response_in_si_for_a_hub_load_per_rev_and_in_hz():
    out = run_here(
        "response",
        *USER,
        "--rotor-speed",
        "30",
        "--forcing-per-rev",
        "4",
        "--gain",
        "47.5",
        "--phase",
        "182",
        "--axis",
        "Hz",
        "--r-min",
        "10",
        "--r-max",
        "30",
        "--points",
        "3",
        "--hub-load",
        "1000",
    )
    assert out.returncode == 0, out.stderr
    assert "oscillatory unstable" in out.stdout and "tuned at 120 rad/s" in out.stdout  # the verdict at 4/rev
    header, data = table(out.stdout)
    data = data.astype(float)
    assert "X2_re [m]" in header and "A2_re [m/s^2]" in header and "V_pa_re [V]" in header
    assert "f [Hz]" in header
    f = data[:, header.index("f [Hz]")]
    assert f == pytest.approx([10.0, 20.0, 30.0], rel=1e-12)
    w = 2 * math.pi * f
    G = 47.5 * np.exp(1j * math.radians(182.0))
    k = 9e6 + FS + F0 + F1 * G + 1j * w * 3000.0
    X2 = np.array(
        [np.linalg.solve([[kk - 450 * ww**2, -kk], [-kk, kk - 3800 * ww**2]], [1000.0, 0.0])[1] for kk, ww in zip(k, w)]
    )
    got = data[:, header.index("X2_re [m]")] + 1j * data[:, header.index("X2_im [m]")]
    assert got == pytest.approx(X2, rel=1e-9)


def test_material_by_name():
    default = run_here("constants")
    named = run_here("constants", "--material", "paper")
    assert named.returncode == 0, named.stderr
    assert named.stdout == default.stdout
    materials = pytest.importorskip("piezoavc.materials")
    import piezoavc

    other = run_here("constants", "--material", "PZT-4")
    assert other.returncode == 0, other.stderr
    rows = {line.split(",")[0]: float(line.split(",")[1]) for line in other.stdout.splitlines()[1:]}
    expected = piezoavc.stack_constants(piezoavc.Stack(material=materials.by_name("PZT-4")))
    assert rows["a1"] == pytest.approx(expected.a1, rel=1e-11)
    assert rows["c2"] == pytest.approx(expected.c2, rel=1e-11)
    assert rows["a1"] != pytest.approx(float(default.stdout.splitlines()[4].split(",")[1]), rel=1e-3)
    # A datasheet material is honoured, not ignored: PZT-5H's larger d33 stretches the stack more.
    datasheet = run_here("constants", "--material", "PZT-5H")
    assert datasheet.returncode == 0, datasheet.stderr
    c2 = {
        line.split(",")[0]: float(line.split(",")[1])
        for line in datasheet.stdout.splitlines()[1:]
        if not line.startswith("#")
    }["c2"]
    c2_paper = {
        line.split(",")[0]: float(line.split(",")[1])
        for line in default.stdout.splitlines()[1:]
        if not line.startswith("#")
    }["c2"]
    assert abs(c2) > 1.3 * abs(c2_paper)


def test_radians_phase_warns_on_stderr_but_runs():
    out = run("response", "--phase", "3.14159", "--points", "2")
    assert out.returncode == 0
    assert "looks like radians" in out.stderr
