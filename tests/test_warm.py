"""``python -m piezoavc._warm`` (run by ``make venv``) finds every derived function of the package."""

import ast
import pathlib

import piezoavc
from piezoavc import _warm

PACKAGE = pathlib.Path(piezoavc.__file__).parent


def _decorated_builders():
    """``module.function`` of every function decorated with ``derived_function``, read from the sources."""
    found = set()
    for path in PACKAGE.rglob("*.py"):
        relative = path.relative_to(PACKAGE.parent).with_suffix("")
        module = ".".join(relative.parts).removesuffix(".__init__")
        if module.startswith(_warm._SKIPPED):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef):
                for decorator in node.decorator_list:
                    target = decorator.func if isinstance(decorator, ast.Call) else decorator
                    if getattr(target, "id", getattr(target, "attr", None)) == "derived_function":
                        found.add(f"{module}.{node.name}")
    return found


def test_every_decorated_builder_is_found():
    expected = _decorated_builders()
    assert "piezoavc.dynamics._active_numeric" in expected  # the reading of the sources works
    assert set(_warm.derived_functions()) == expected


def test_found_functions_are_the_cached_numeric_functions():
    for name, function in _warm.derived_functions().items():
        assert callable(function) and hasattr(function, "cache_clear"), name
        assert f"{function.builder.__module__}.{function.builder.__qualname__}" == name


def test_off_cache_says_so(monkeypatch, capsys):
    monkeypatch.setenv("PIEZOAVC_NO_CACHE", "1")
    assert _warm.main([]) == 0
    assert "nothing to fill" in capsys.readouterr().out


def test_every_live_model_is_found():
    """Every builder decorated with ``cached_model`` (read from the sources) is warmed."""
    found = set()
    for path in (PACKAGE / "live").rglob("*.py"):
        module = "piezoavc.live." + path.stem
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef) and any(
                getattr(d, "id", None) == "cached_model" for d in node.decorator_list
            ):
                found.add(f"{module}.{node.name}")
    assert "piezoavc.live.models.active_model" in found
    assert set(_warm.live_models()) == found
