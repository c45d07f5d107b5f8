"""The disk cache of the lambdified model (piezoavc._lambdify.derived_function).

A warm cache must give the very functions a derivation gives (bit for bit), without
importing SymPy; a change of any package source must be derived again, never served
stale; a damaged file, concurrent writers and a disabled cache must all still give the
derived results.
"""

import builtins
import inspect
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import piezoavc
from piezoavc import _lambdify, material

PACKAGE = Path(piezoavc.__file__).resolve().parent

# Every decorated builder of the package is called once; values printed as float.hex,
# so that "identical" means the same bits.
EVERY_FUNCTION = r"""
import json, sys
import numpy as np
import piezoavc
from piezoavc import element

def bits(values):
    array = np.asarray(values, dtype=complex).ravel()
    return [(float(v.real).hex(), float(v.imag).hex()) for v in array]

r = np.linspace(0.05, 6.0, 301)
out = {
    "active": bits(piezoavc.active_response(r, 24.8, 180.0, constants="paper")),
    "passive": bits(piezoavc.passive_response(r, 1.3, 12.5)),
    "stack": bits(piezoavc.stack_constants()),
    "feedback": bits(piezoavc.feedback_stiffness(piezoavc.stack_constants(), piezoavc.Mechanism())),
    "height": bits(piezoavc.Mechanism().height),
    "gain": bits(piezoavc.optimum_gain()),
    "rn_active": bits(piezoavc.active_natural_frequency(np.linspace(0, 40, 9), 180.0)),
    "rn_passive": bits(piezoavc.passive_natural_frequency(np.linspace(0, 3, 7))),
    "piezo": bits(element.piezo_element_matrix(1.5e-3, 3.1e-6, 1.1e11, 23.0, 8e-9)),
    "metal": bits(element.metal_element_matrix(0.5e-3, 3.1e-6, 7e10)),
}
print(json.dumps({"values": out, "sympy": "sympy" in sys.modules, "file": piezoavc.__file__}))
"""

REDUCED_LAW = r"""
import json, sys, piezoavc
print(json.dumps({"values": [float(v).hex() for v in piezoavc.reduced_coefficients()],
                  "sympy": "sympy" in sys.modules, "file": piezoavc.__file__}))
"""


def _environment(cache, **extra):
    env = {k: v for k, v in os.environ.items() if k not in (_lambdify.CACHE_DIR_ENV, _lambdify.NO_CACHE_ENV)}
    env[_lambdify.CACHE_DIR_ENV] = str(cache)
    env.update(extra)
    return env


def _run(code, env, cwd=None):
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=cwd, check=True)
    return json.loads(result.stdout)


def _key_folders(cache):
    return sorted(p for p in Path(cache).iterdir() if p.is_dir()) if Path(cache).is_dir() else []


def test_warm_cache_gives_the_derived_functions_without_sympy(tmp_path):
    cache = tmp_path / "cache"
    cold = _run(EVERY_FUNCTION, _environment(cache))  # derives, lambdify's own functions
    warm = _run(EVERY_FUNCTION, _environment(cache))  # executes the stored source
    assert cold["sympy"] and not warm["sympy"]
    assert warm["values"] == cold["values"]
    (folder,) = _key_folders(cache)
    stored = sorted(p.name for p in folder.glob("*.py"))
    assert stored == sorted(
        [
            "piezoavc.dynamics._active_numeric.py",
            "piezoavc.dynamics._passive_numeric.py",
            "piezoavc.dynamics._active_rn2_numeric.py",
            "piezoavc.dynamics._passive_rn2_numeric.py",
            "piezoavc.dynamics._optimum_gain_numeric.py",
            "piezoavc.material._reduced_numeric.py",
            "piezoavc.stack._stack_constants_numeric.py",
            "piezoavc.mechanism._tan_psi_numeric.py",
            "piezoavc.mechanism._height_numeric.py",
            "piezoavc.mechanism._feedback_numeric.py",
            "piezoavc.element._piezo_numeric.py",
            "piezoavc.element._metal_numeric.py",
        ]
    )


def _copy_package(tmp_path):
    root = tmp_path / "src"
    shutil.copytree(PACKAGE, root / "piezoavc", ignore=shutil.ignore_patterns("__pycache__"))
    return root


@pytest.fixture(scope="module")
def cold_copies(tmp_path_factory):
    """A copy of the package and an empty cache: three processes derive the reduced law at
    once (cold, concurrent writers), then a fourth reads it (warm). The runs are shared by
    the two tests below, which check different facts of them; the listing of the cache is
    taken before either test changes it."""
    tmp_path = tmp_path_factory.mktemp("cold-copies")
    root = _copy_package(tmp_path)
    cache = tmp_path / "cache"
    env = _environment(cache, PYTHONPATH=str(root))
    processes = [
        subprocess.Popen([sys.executable, "-c", REDUCED_LAW], stdout=subprocess.PIPE, text=True, env=env, cwd=tmp_path)
        for _ in range(3)
    ]
    outputs = [json.loads(p.communicate(timeout=120)[0]) for p in processes]
    listing = [(folder, sorted(p.name for p in folder.iterdir())) for folder in _key_folders(cache)]
    warm = _run(REDUCED_LAW, env, cwd=tmp_path)
    return SimpleNamespace(
        root=root, cache=cache, env=env, cwd=tmp_path, processes=processes, outputs=outputs, listing=listing, warm=warm
    )


def test_changed_expression_is_derived_again(cold_copies):
    """Edit an expression in a copy of the package: the next process must derive it again."""
    root, cache, env = cold_copies.root, cold_copies.cache, cold_copies.env
    outputs, again = cold_copies.outputs, cold_copies.warm
    first = outputs[0]  # the three cold processes gave the same values (test below)
    assert all(Path(o["file"]).resolve().is_relative_to(root.resolve()) for o in outputs)
    # the cache was filled by a derivation (the first process to look found it empty) and is used
    assert any(o["sympy"] for o in outputs) and not again["sympy"]

    source = root / "piezoavc" / "material.py"
    text = source.read_text()
    assert text.count("    epsbar = D_z.coeff(E_z)\n") == 1
    source.write_text(text.replace("    epsbar = D_z.coeff(E_z)\n", "    epsbar = 2 * D_z.coeff(E_z)\n"))
    try:
        changed = _run(REDUCED_LAW, env, cwd=cold_copies.cwd)
    finally:
        source.write_text(text)
    assert changed["sympy"]
    cbar, ebar, epsbar = (float.fromhex(v) for v in first["values"])
    assert [float.fromhex(v) for v in changed["values"]] == [cbar, ebar, 2 * epsbar]
    assert len(_key_folders(cache)) == 2


def test_fingerprint_follows_every_source_file(tmp_path):
    root = _copy_package(tmp_path) / "piezoavc"
    reference = _lambdify.sources_fingerprint(PACKAGE)
    assert _lambdify.sources_fingerprint(root) == reference
    (root / "__pycache__").mkdir()
    (root / "__pycache__" / "junk.py").write_text("x = 1\n")
    assert _lambdify.sources_fingerprint(root) == reference  # bytecode folders do not count
    for path in sorted(root.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        original = path.read_bytes()
        path.write_bytes(original + b"\n")
        assert _lambdify.sources_fingerprint(root) != reference, path
        path.write_bytes(original)
    (root / "live" / "new_module.py").write_text("")
    assert _lambdify.sources_fingerprint(root) != reference


@pytest.fixture
def reduced_numeric(tmp_path, monkeypatch):
    """``material._reduced_numeric`` with this process's copy forgotten and the cache in tmp_path."""
    monkeypatch.setenv(_lambdify.CACHE_DIR_ENV, str(tmp_path / "cache"))
    monkeypatch.delenv(_lambdify.NO_CACHE_ENV, raising=False)
    material._reduced_numeric.cache_clear()
    yield material._reduced_numeric
    material._reduced_numeric.cache_clear()


def _derived_reduced_law():
    """The reduced law (4)-(5) evaluated from the SymPy expressions, without any cache."""
    import sympy as sp

    symbols = material.material_symbols()
    values = dict(zip(symbols, material.material_values(material.PZT5H)))
    return [float(sp.N(expr.subs(values), 17)) for expr in material.reduced_law_symbolic()]


def test_damaged_file_is_derived_again(reduced_numeric):
    path = _lambdify.cache_directory() / "piezoavc.material._reduced_numeric.py"
    reduced_numeric()
    assert path.is_file()
    for damage in (
        "def _lambdifygenerated(c11,\n",
        "x = 1\n",
        "def _lambdifygenerated(*a):\n    return nosuchname(a)\n",
    ):
        path.write_text(damage)
        reduced_numeric.cache_clear()
        values = reduced_numeric()(*material.material_values(material.PZT5H))
        np.testing.assert_allclose(values, _derived_reduced_law(), rtol=1e-14)
        assert "_lambdifygenerated" in path.read_text() and damage not in path.read_text()


def test_stale_file_would_be_served_but_a_new_fingerprint_derives_again(reduced_numeric, monkeypatch):
    """The fingerprint is what keeps a changed package from reading an old file."""
    old_folder = _lambdify.cache_directory()
    reduced_numeric()
    stale = old_folder / "piezoavc.material._reduced_numeric.py"
    stale.write_text(
        "\n".join(
            f"    return tuple(2 * v for v in {line.removeprefix('    return ')})"
            if line.startswith("    return ")
            else line
            for line in stale.read_text().splitlines()
        )
        + "\n"
    )
    reduced_numeric.cache_clear()
    doubled = reduced_numeric()(*material.material_values(material.PZT5H))
    np.testing.assert_allclose(doubled, 2 * np.array(_derived_reduced_law()), rtol=1e-14)

    monkeypatch.setattr(_lambdify, "_package_fingerprint", lambda: "another package")
    assert _lambdify.cache_directory() != old_folder
    reduced_numeric.cache_clear()
    values = reduced_numeric()(*material.material_values(material.PZT5H))
    np.testing.assert_allclose(values, _derived_reduced_law(), rtol=1e-14)


def test_cache_can_be_turned_off(reduced_numeric, monkeypatch, tmp_path):
    monkeypatch.setenv(_lambdify.NO_CACHE_ENV, "1")
    assert _lambdify.cache_directory() is None
    values = reduced_numeric()(*material.material_values(material.PZT5H))
    np.testing.assert_allclose(values, _derived_reduced_law(), rtol=1e-14)
    assert not (tmp_path / "cache").exists()


def test_concurrent_cold_processes(cold_copies):
    processes, outputs = cold_copies.processes, cold_copies.outputs
    assert all(p.returncode == 0 for p in processes)
    assert len({json.dumps(o["values"]) for o in outputs}) == 1
    ((_, names),) = cold_copies.listing
    assert names == ["piezoavc.material._reduced_numeric.py"]  # no temporary left
    warm = cold_copies.warm
    assert not warm["sympy"] and warm["values"] == outputs[0]["values"]


@pytest.mark.parametrize("modules", ["numpy", "math"])
def test_loaded_code_sees_what_lambdify_gave_it(modules):
    """Every global name of the stored code is bound to the very object lambdify bound."""
    import sympy as sp

    x = sp.Symbol("x", positive=True)
    if modules == "numpy":
        expressions = sp.Matrix([[sp.sqrt(x), sp.exp(sp.I * x)], [sp.Abs(x - 2), 1 / x + sp.pi]])
        fast = True
    else:
        expressions = [sp.sqrt(x), sp.log(x), sp.E * x, sp.ceiling(x), sp.Abs(x - 2), sp.pi]
        fast = False
    fresh = _lambdify.numeric_function((x,), expressions, modules=modules, cse=True, fast_powers=fast)
    loaded = _lambdify._function_from_source(inspect.getsource(fresh), modules, "<test>")
    names = _lambdify._global_names(loaded.__code__)
    assert ("numpy" if modules == "numpy" else "sqrt") in names  # the code uses the module
    for name in names:
        assert name in fresh.__globals__ or name in dir(builtins), name
        if name in fresh.__globals__:
            assert loaded.__globals__[name] is fresh.__globals__[name], name
    np.testing.assert_array_equal(np.asarray(loaded(0.7), dtype=complex), np.asarray(fresh(0.7), dtype=complex))
