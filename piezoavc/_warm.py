"""Fill the derivation cache: every derived function of the package, derived once.

``python -m piezoavc._warm`` (run by ``make venv``) calls each function decorated with
:func:`piezoavc._lambdify.derived_function` once: SymPy derives and lambdifies what is
not yet in the disk cache (:func:`piezoavc._lambdify.cache_directory`), and stores the
printed code there, so that the first call in any later process (a notebook kernel, the
tests, a reader's script) executes the stored code instead of deriving. The derivation
still runs on this machine; nothing is copied from elsewhere. A second run finds
everything in the cache and only loads it (about a second).

It also fills the live figures' cache (:mod:`piezoavc.live._cache`): every model builder
decorated with :func:`~piezoavc.live._cache.cached_model` is built, lambdified and turned
into JavaScript once, in this one process, where the models share their SymPy
derivations (each chapter's kernel would otherwise derive its model's on its own). No
plotting library is imported for that.

With the cache turned off (``PIEZOAVC_NO_CACHE=1``) or unwritable there is nothing to
fill: the module says so and does nothing.
"""

from __future__ import annotations

import importlib
import pkgutil
import sys
import time

__all__ = ["derived_functions", "live_models", "main", "warm", "warm_live"]

#: Subpackages without derived functions (figures and the live renderers import heavy
#: plotting libraries) and modules that are entry points.
_SKIPPED = ("piezoavc.plots", "piezoavc.live", "piezoavc.__main__", "piezoavc._warm")


def derived_functions() -> dict:
    """``{qualified builder name: derived function}`` of every importable module of the package.

    A module whose optional dependency is missing (``pip install "piezoavc[fem]"``, say)
    is skipped.
    """
    import piezoavc

    found = {}
    for info in pkgutil.walk_packages(piezoavc.__path__, "piezoavc."):
        if info.name.startswith(_SKIPPED):
            continue
        try:
            module = importlib.import_module(info.name)
        except ImportError:
            continue
        for value in vars(module).values():
            builder = getattr(value, "builder", None)
            if builder is not None and callable(value) and hasattr(value, "cache_clear"):
                found[f"{builder.__module__}.{builder.__qualname__}"] = value
    return dict(sorted(found.items()))


def live_models() -> dict:
    """``{qualified builder name: cached model}`` of every module of :mod:`piezoavc.live`."""
    import piezoavc.live

    found = {}
    for info in pkgutil.walk_packages(piezoavc.live.__path__, "piezoavc.live."):
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if callable(value) and getattr(value, "live_model", False):
                found[f"{value.__module__}.{value.__qualname__}"] = value
    return dict(sorted(found.items()))


def warm_live(verbose: bool = False) -> tuple[int, float]:
    """Build every live model, its NumPy function and its JavaScript once; ``(models, seconds)``."""
    from .live.bokeh_figure import js_model
    from .live.spec import numeric_model

    start = time.perf_counter()
    models = live_models()
    for name, model in models.items():
        t0 = time.perf_counter()
        numeric_model(model)
        js_model(model)
        if verbose:
            print(f"  {name}: {time.perf_counter() - t0:.2f} s")
    return len(models), time.perf_counter() - start


def warm(verbose: bool = False) -> tuple[int, int, float]:
    """Call every derived function once; returns ``(functions, derived now, seconds)``."""
    from ._lambdify import cache_directory

    start = time.perf_counter()
    directory = cache_directory()
    functions = derived_functions()
    derived = 0
    for name, function in functions.items():
        stored = directory is not None and (directory / f"{name}.py").is_file()
        t0 = time.perf_counter()
        function()
        derived += not stored
        if verbose:
            print(f"  {name}: {'loaded' if stored else 'derived'} in {time.perf_counter() - t0:.2f} s")
    return len(functions), derived, time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    from ._lambdify import cache_directory

    argv = sys.argv[1:] if argv is None else argv
    directory = cache_directory()
    if directory is None:
        print("piezoavc._warm: the derivation cache is off (PIEZOAVC_NO_CACHE) or unwritable: nothing to fill")
        return 0
    verbose = "-v" in argv or "--verbose" in argv
    n, derived, seconds = warm(verbose=verbose)
    print(
        f"piezoavc._warm: {n} derived functions in {directory} ({derived} derived now, "
        f"{n - derived} already there) in {seconds:.1f} s"
    )
    n, seconds = warm_live(verbose=verbose)
    print(
        f"piezoavc._warm: {n} live figure models (SymPy, NumPy, JavaScript) in {directory / 'live'} in {seconds:.1f} s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
