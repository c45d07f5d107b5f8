"""The unit tests (``tests/test_*.py``) in two halves of about equal CPU time, for two
``pytest`` processes side by side on two cores.

    .venv/bin/python scripts/unit_halves.py 1    # the files of half 1, one per line
    .venv/bin/python scripts/unit_halves.py 2    # the files of half 2
    .venv/bin/python scripts/unit_halves.py      # both halves, with their weights

Every test file is in exactly one half: the files of ``tests/`` are listed afresh each time,
and one not in :data:`CPU_SECONDS` counts :data:`UNKNOWN` seconds. The halves are made by
the longest-first rule (each file, heaviest first, goes to the lighter half); the files of
one group of :data:`TOGETHER` go to one half together (they share a session fixture whose
setup is expensive: ``forked_pytest``, the server of tests/pytest_forkserver.py).

:data:`CPU_SECONDS` is user + system time per file (its tests, their subprocesses and
kernels included), measured with the whole suite in one process (2026-12-25, branch unit2,
PYTHONDONTWRITEBYTECODE=1, load average 8-10; the forking server's CPU, reaped at the end of the
session, shared out to the two files that use it); each process also spends about 16 s of CPU
collecting (importing SymPy, nbformat, the package), which both halves pay.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CPU_SECONDS: dict[str, float] = {
    "test_00_quick_physics.py": 2.74,
    "test_api_docs.py": 22.07,
    "test_axisymmetric.py": 2.52,
    "test_bad_input.py": 0.07,
    "test_book_cache.py": 0.04,
    "test_book_stamp.py": 0.04,
    "test_catalogue.py": 0.15,
    "test_catalogue_annular.py": 0.04,
    "test_cli.py": 1.53,
    "test_cli_units.py": 0.01,
    "test_compliant_mechanism.py": 0.04,
    "test_constants_rule.py": 0.04,
    "test_control.py": 0.38,
    "test_damping.py": 0.35,
    "test_datasheet.py": 0.77,
    "test_derivation_cache.py": 17.00,
    "test_design.py": 9.66,
    "test_docstring_prose.py": 1.65,
    "test_dynamics.py": 3.01,
    "test_electrical.py": 0.05,
    "test_element.py": 0.20,
    "test_export_cli.py": 0.53,
    "test_feasibility.py": 0.12,
    "test_forcing.py": 0.03,
    "test_gearbox.py": 0.89,
    "test_glue_format.py": 0.05,
    "test_hhc.py": 2.76,
    "test_import.py": 0.44,
    "test_kernel_png.py": 0.22,
    "test_layer_colours.py": 0.13,
    "test_live.py": 11.00,
    "test_live_hhc.py": 0.10,
    "test_live_notebook.py": 6.12,
    "test_live_stackcheck.py": 0.37,
    "test_loadpath.py": 0.05,
    "test_margins.py": 0.88,
    "test_material.py": 0.01,
    "test_materials.py": 0.08,
    "test_mechanism.py": 0.91,
    "test_modes.py": 0.16,
    "test_nbval_book_cache.py": 10.40,
    "test_nbval_reuse.py": 4.97,
    "test_notation.py": 0.05,
    "test_notebooks_clean.py": 0.14,
    "test_plots_hhc.py": 0.17,
    "test_plots_material.py": 0.03,
    "test_plots_response.py": 0.82,
    "test_plots_structure.py": 2.36,
    "test_reproduction.py": 0.08,
    "test_robustness.py": 0.57,
    "test_rough_edges.py": 0.59,
    "test_schematics.py": 3.54,
    "test_schematics_section.py": 1.27,
    "test_si_units.py": 0.07,
    "test_stability_api.py": 0.07,
    "test_stack.py": 1.53,
    "test_statespace.py": 0.09,
    "test_timedomain.py": 2.23,
    "test_uncertainty.py": 0.46,
    "test_uncertainty_damping.py": 0.30,
    "test_validation.py": 0.26,
    "test_warm.py": 0.40,
}
UNKNOWN = 1.0
TOGETHER = [("test_nbval_reuse.py", "test_nbval_book_cache.py")]


def halves(files: list[str]) -> tuple[list[str], list[str]]:
    """The two halves (each sorted by name) of ``files`` (names in ``tests/``)."""
    units: list[tuple[str, ...]] = []
    grouped = {name for group in TOGETHER for name in group}
    for group in TOGETHER:
        present = tuple(name for name in group if name in files)
        if present:
            units.append(present)
    units += [(name,) for name in files if name not in grouped]
    weight = {unit: sum(CPU_SECONDS.get(name, UNKNOWN) for name in unit) for unit in units}
    parts: tuple[list[str], list[str]] = ([], [])
    loads = [0.0, 0.0]
    for unit in sorted(units, key=lambda u: (-weight[u], u)):
        lighter = 0 if loads[0] <= loads[1] else 1
        parts[lighter].extend(unit)
        loads[lighter] += weight[unit]
    return sorted(parts[0]), sorted(parts[1])


def main(argv: list[str]) -> int:
    files = sorted(path.name for path in (ROOT / "tests").glob("test_*.py"))
    first, second = halves(files)
    if argv and argv[0] in ("1", "2"):
        for name in first if argv[0] == "1" else second:
            print(f"tests/{name}")
        return 0
    if argv:
        print("usage: unit_halves.py [1|2]", file=sys.stderr)
        return 2
    for number, part in enumerate((first, second), start=1):
        total = sum(CPU_SECONDS.get(name, UNKNOWN) for name in part)
        print(f"half {number}: {len(part)} files, {total:.1f} s of CPU: {' '.join(part)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
