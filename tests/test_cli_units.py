"""The command line's unit columns, against units typed by hand from the physics (issue 16, item 7).

A swapped unit (m/N for N/m, V/N for m/V) is a wrong number for whoever reads the CSV; these
tests read what ``python -m piezoavc`` prints today and compare every unit with the one
the quantity must have.
"""

import pytest
from cli_run import run_here  # main() in this process (tests/test_cli.py runs real ones)

#: name -> unit of the ``constants`` table: counts and tan(Psi) are pure numbers; a1, c1 are
#: compliances (open and short circuit, eqs. 10, 12), b1 a potential per load (eq. 11), c2 a
#: free stroke per volt (eq. 12), F^s, F_0, F_1 stiffnesses (eqs. 16, 20; F_1 per unit gain V/V).
CONSTANTS_UNITS = {
    "n_metal": "-",
    "n_piezo": "-",
    "length": "m",
    "a1": "m/N",
    "b1": "V/N",
    "c1": "m/N",
    "c2": "m/V",
    "tan_psi": "-",
    "Fs": "N/m",
    "F0": "N/m",
    "F1": "N/m",
}


def test_constants_table_units():
    out = run_here("constants")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == "name,value,unit"
    units = {line.split(",")[0]: line.split(",")[2] for line in lines[1:]}
    for name, unit in CONSTANTS_UNITS.items():
        assert units[name] == unit, name
    # the length column is the stack's length: 51 x 0.5 mm + 50 x 1.5 mm = 100.5 mm
    values = {line.split(",")[0]: float(line.split(",")[1]) for line in lines[1:]}
    assert values["length"] == pytest.approx(51 * 0.5e-3 + 50 * 1.5e-3, rel=1e-12)
    assert values["n_metal"] == 51 and values["n_piezo"] == 50


def test_optimum_table_units():
    out = run_here("optimum")
    assert out.returncode == 0, out.stderr
    header = next(line for line in out.stdout.splitlines() if not line.startswith("#")).split(",")
    units = {name.split(" [")[0]: name.split(" [")[1].rstrip("]") for name in header if " [" in name}
    assert units.get("gain") == "V/V"  # |G| of eq. (21): volts per volt
    assert units.get("spectral_abscissa") == "1/s"  # a real part of a pole
    assert units.get("static_margin") == "N/m"  # K + Re F-tilde
