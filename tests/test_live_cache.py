"""The disk cache of the live figures (piezoavc.live._cache).

What is served from the cache must be what computing gives (the same JavaScript text,
the same NumPy bits, the same SymPy model); another expression must give another entry,
never the stored one; a damaged entry, or one put under another key, must be computed
again and never trusted; a changed package must not read the old folder.
"""

import numpy as np
import pytest
import sympy as sp

from piezoavc import _lambdify
from piezoavc.live import _cache, codegen, models


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """The cache in tmp_path (on)."""
    monkeypatch.setenv(_lambdify.CACHE_DIR_ENV, str(tmp_path / "cache"))
    monkeypatch.delenv(_lambdify.NO_CACHE_ENV, raising=False)
    return _cache.cache_folder()


X = sp.Symbol("x", real=True)
A = sp.Symbol("a", real=True)


def _entries(folder, prefix):
    return sorted(folder.glob(f"{prefix}-*")) if folder.is_dir() else []


def _js(expression):
    return _cache.js_function("f", (X, A), {"y": expression}, vector_arguments=(X,))


def test_js_function_from_the_cache_is_the_generated_one(folder):
    expected = codegen.js_function("f", (X, A), {"y": A * X**2}, vector_arguments=(X,))
    first = _js(A * X**2)  # generated and stored
    assert first == expected and len(_entries(folder, "js")) == 1
    second = _js(A * X**2)  # read back
    assert second == expected and len(_entries(folder, "js")) == 1


def test_a_changed_expression_gives_a_changed_function(folder):
    square, cube = _js(A * X**2), _js(A * X**3)
    assert square != cube and square.source != cube.source
    assert cube == codegen.js_function("f", (X, A), {"y": A * X**3}, vector_arguments=(X,))
    assert len(_entries(folder, "js")) == 2
    # Assumptions are part of the expression: an x not known to be real is another entry.
    plain = sp.Symbol("x")
    assert _cache.expression_key("js", A * X**2) != _cache.expression_key("js", A * plain**2)
    _cache.js_function("f", (plain, A), {"y": A * plain**2}, (plain,))
    assert len(_entries(folder, "js")) == 3
    # So are the output names and the sampled arguments.
    assert _cache.js_function("f", (X, A), {"z": A * X**2}, (X,)).outputs == ("z",)
    assert _cache.js_function("f", (X, A), {"y": A * X**2}, (X, A)).vector_arguments == ("x", "a")
    assert len(_entries(folder, "js")) == 5


def _tampered_source(path):
    """``path``'s payload changed (the JavaScript returns twice y), its header kept."""
    data = path.read_bytes()
    return data.replace(b"y[i] = ", b"y[i] = 2*")


@pytest.mark.parametrize(
    "damage",
    [
        lambda path, other: _tampered_source(path),  # content changed, digest not
        lambda path, other: other.read_bytes(),  # a valid entry of another expression
        lambda path, other: path.read_bytes()[:40],  # truncated
        lambda path, other: b"not a cache file",
        lambda path, other: b"",
    ],
)
def test_a_damaged_js_entry_is_generated_again(folder, damage):
    expected = codegen.js_function("f", (X, A), {"y": A * X**2}, vector_arguments=(X,))
    _js(A * X**3)
    (other,) = _entries(folder, "js")
    _js(A * X**2)
    (path,) = [p for p in _entries(folder, "js") if p != other]
    path.write_bytes(damage(path, other))
    assert _js(A * X**2) == expected
    assert _cache._read(path, path.stem.removeprefix("js-")) is not None  # rewritten, whole


def test_numeric_function_from_the_cache_gives_the_same_bits(folder):
    r = np.linspace(0.05, 6.0, 301)
    expressions = [A / (1 - X**2 + sp.I * X), sp.sqrt(A) * X**2]
    reference = _lambdify.numeric_function((X, A), expressions)(r, 1.7)
    first = _cache.numeric_function((X, A), expressions)(r, 1.7)
    second = _cache.numeric_function((X, A), expressions)(r, 1.7)  # read back
    (path,) = _entries(folder, "numpy")
    for values in (first, second):
        for got, want in zip(values, reference):
            assert np.array_equal(np.asarray(got), np.asarray(want))
    changed = _cache.numeric_function((X, A), [A / (1 - X**2 + sp.I * X), sp.sqrt(A) * X**3])(r, 1.7)
    assert not np.array_equal(changed[1], reference[1]) and len(_entries(folder, "numpy")) == 2
    # A damaged entry (code changed, digest not) is lambdified again.
    path.write_bytes(path.read_bytes().replace(b"return", b"return 2*", 1))
    again = _cache.numeric_function((X, A), expressions)(r, 1.7)
    assert all(np.array_equal(np.asarray(g), np.asarray(w)) for g, w in zip(again, reference))


def test_cached_model_is_built_once_and_read_back(folder, monkeypatch):
    calls = []

    def builder():
        calls.append(1)
        return {"y": A * X**2, "x": X}

    model = _cache.cached_model(builder)
    first = model()
    assert model() is first and len(calls) == 1  # this process's copy
    model.cache_clear()
    assert model() == first and len(calls) == 1  # from disk: not built again
    (path,) = folder.glob("*.pickle")
    path.write_bytes(path.read_bytes()[:-3] + b"xyz")  # damaged
    model.cache_clear()
    assert model() == first and len(calls) == 2
    # Another package (any edit of a source) has another folder: built again.
    monkeypatch.setattr(_lambdify, "_package_fingerprint", lambda: "another package")
    assert _cache.cache_folder() != folder
    model.cache_clear()
    assert model() == first and len(calls) == 3


def test_a_figure_model_read_back_is_the_built_one(folder):
    """The mechanism's model (a small one) and its JavaScript, from the cache and built afresh."""
    built = models.mechanism_model.__wrapped__()
    models.mechanism_model.cache_clear()
    try:
        stored = models.mechanism_model()  # built, stored
        models.mechanism_model.cache_clear()
        loaded = models.mechanism_model()  # read back
    finally:
        models.mechanism_model.cache_clear()
    for model in (stored, loaded):
        assert model.arguments == built.arguments and list(model.outputs) == list(built.outputs)
        assert all(sp.srepr(model.outputs[k]) == sp.srepr(built.outputs[k]) for k in built.outputs)
    arguments = (built.name + "_model", built.arguments, built.outputs, (built.sampled,))
    assert _cache.js_function(*arguments) == _cache.js_function(*arguments) == codegen.js_function(*arguments)


def test_cache_off_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv(_lambdify.CACHE_DIR_ENV, str(tmp_path / "cache"))
    monkeypatch.setenv(_lambdify.NO_CACHE_ENV, "1")
    assert _cache.cache_folder() is None
    assert _js(A * X**2) == codegen.js_function("f", (X, A), {"y": A * X**2}, vector_arguments=(X,))
    _cache.numeric_function((X, A), [A * X])
    model = _cache.cached_model(lambda: {"y": X})
    assert model() == {"y": X}
    assert not (tmp_path / "cache").exists()
