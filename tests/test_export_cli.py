"""CSV export of figure curves and the command line ``python -m piezoavc`` (item 7 of issue 9)."""

import csv
import io
import math

import matplotlib

matplotlib.use("Agg")
import hand_references as ref
import matplotlib.pyplot as plt
import numpy as np
import pytest
from cli_run import run, run_here  # run: a real process; run_here: main() in this one

from piezoavc import export


def read_csv(path_or_text):
    text = open(path_or_text).read() if not isinstance(path_or_text, io.StringIO) else path_or_text.getvalue()
    lines = [line for line in text.splitlines() if not line.startswith("#")]
    header = next(csv.reader([lines[0]]))
    data = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    return header, data, [line for line in text.splitlines() if line.startswith("#")]


def test_figure_curves_by_gid(tmp_path):
    fig, (ax1, ax2) = plt.subplots(1, 2)
    ax1.plot([0.1, 0.2, 0.3], [1.0, 2.0, 3.0], gid="hub")
    ax1.set_xlabel(r"$r = \omega/\omega_{ref}$ (-)")
    ax1.set_ylabel(r"$\log_{10}|a_1|$ (-)")
    ax2.plot([1.0, 2.0], [5.0, 6.0], gid="fuselage")
    ax2.set_ylabel("field (V/m)")
    ax2.plot([0, 1], [0, 1])  # no gid: not exported
    path = tmp_path / "curves.csv"
    table = export.figure_to_csv(fig, path, comment="test figure")
    header, data, comments = read_csv(path)
    assert header == ["hub:x [-]", "hub:y [-]", "fuselage:x", "fuselage:y [V/m]"]  # plain-text units
    assert comments == [
        "# test figure",
        "# quantities: hub:x = r = omega/omega_ref; hub:y = log10|a_1|; fuselage:y = field",
    ]
    assert data[:, 1] == pytest.approx([1.0, 2.0, 3.0])
    assert data[:2, 3] == pytest.approx([5.0, 6.0]) and math.isnan(data[2, 3])  # padded
    assert table.names == ("hub:x", "hub:y", "fuselage:x", "fuselage:y")
    only = export.figure_table(fig, ["fuselage"])
    assert only.names == ("fuselage:x", "fuselage:y")
    with pytest.raises(ValueError, match="not curves of the figure"):
        export.figure_table(fig, ["nope"])
    plt.close(fig)


def test_a_book_figure_round_trips(tmp_path):
    from piezoavc import plots

    fig = plots.plot_mass_sweep(samples=41)
    path = tmp_path / "mass.csv"
    table = export.figure_to_csv(fig, path, gids=["a1"])
    header, data, _ = read_csv(path)
    line = next(line for ax in fig.axes for line in ax.get_lines() if line.get_gid() == "a1")
    assert data[:, 0] == pytest.approx(line.get_xdata()) and data[:, 1] == pytest.approx(line.get_ydata())
    assert all("[" in name for name in header)  # every column has its axis label as unit
    assert table.data.shape == (len(line.get_xdata()), 2)
    plt.close(fig)


def test_bokeh_source_and_plain_columns(tmp_path):
    bokeh_models = pytest.importorskip("bokeh.models")
    source = bokeh_models.ColumnDataSource({"r": [1.0, 2.0], "a2": [0.5, 0.25]})
    path = tmp_path / "live.csv"
    export.source_to_csv(source, path, units={"r": "-", "a2": "-"})
    header, data, _ = read_csv(path)
    assert header == ["r [-]", "a2 [-]"] and data[:, 1] == pytest.approx([0.5, 0.25])
    with pytest.raises(ValueError, match="complex"):
        export.write_csv(tmp_path / "c.csv", {"x": np.array([1j])})
    with pytest.raises(ValueError, match="not in the source"):
        export.source_to_csv(source, path, columns=["x"])


@pytest.mark.parametrize("command", [[], ["constants"], ["response"], ["optimum"]])
def test_help(command):
    # the top-level help from a real process (the entry point); the commands' in this one
    out = (run if not command else run_here)(*command, "--help")
    assert out.returncode == 0 and "usage: python -m piezoavc" in out.stdout


def test_constants_command():
    out = run_here("constants", "--layers", "81", "--t-metal", "0.4e-3")
    assert out.returncode == 0, out.stderr
    rows = {line.split(",")[0]: float(line.split(",")[1]) for line in out.stdout.splitlines()[1:]}
    a1, b1, c1, c2 = ref.stack_constants(n_m=41, n_p=40, L_m=0.4e-3)
    assert rows["a1"] == pytest.approx(a1, rel=1e-11) and rows["b1"] == pytest.approx(b1, rel=1e-11)
    assert rows["c1"] == pytest.approx(c1, rel=1e-11) and rows["c2"] == pytest.approx(c2, rel=1e-11)
    Fs, F0, F1 = ref.feedback((a1, b1, c1, c2))
    assert rows["Fs"] == pytest.approx(Fs, rel=1e-11) and rows["F1"] == pytest.approx(F1, rel=1e-11)


def test_response_command_to_csv(tmp_path):
    path = tmp_path / "sweep.csv"
    out = run_here(
        "response", "--gain", "24.8", "--phase", "180", "--constants", "fe", "--points", "7", "-o", str(path)
    )
    assert out.returncode == 0, out.stderr
    assert "statically divergent" in out.stderr  # the warning
    header, data, comments = read_csv(path)
    assert any("stability: statically divergent" in c for c in comments)
    assert header[0] == "r [-]" and header[7:9] == ["a2_re [-]", "a2_im [-]"]
    r = np.linspace(0.05, 6.0, 7)
    Fs, F0, F1 = ref.feedback()
    x1, x2 = ref.active_x(r, Fs + F0 - 24.8 * F1)
    assert data[:, 3] + 1j * data[:, 4] == pytest.approx(x2, rel=1e-9)
    assert data[:, 7] + 1j * data[:, 8] == pytest.approx(-(r**2) * x2, rel=1e-9)


def test_passive_response_command_on_stdout():
    out = run_here("response", "--absorber-mass", "1.3", "--points", "5", "--r-min", "1", "--r-max", "5")
    assert out.returncode == 0, out.stderr
    header, data, _ = read_csv(io.StringIO(out.stdout))
    r = np.linspace(1.0, 5.0, 5)
    assert data[:, 3] + 1j * data[:, 4] == pytest.approx(ref.passive_x2(r, 1.3), rel=1e-9)


def test_optimum_command():
    out = run_here("optimum")
    assert out.returncode == 0, out.stderr
    lines = [line.split(",") for line in out.stdout.splitlines() if not line.startswith("#")][1:]
    Fs, F0, F1 = 8.44e5, 6.238e5, 2.2e5
    assert float(lines[1][1]) == pytest.approx((ref.K + Fs + F0) / F1, rel=1e-11)
    assert [line[2] for line in lines] == ["stable", "marginally stable", "statically divergent"]


def test_bad_input_is_one_line_and_status_2():
    out = run_here("optimum", "--constants", "paper", "--layers", "81")
    assert out.returncode == 2
    assert "would be ignored" in out.stderr and "Traceback" not in out.stderr
    out = run_here("constants", "--layers", "0")
    assert out.returncode == 2 and "n_layers must be an integer >= 1" in out.stderr
