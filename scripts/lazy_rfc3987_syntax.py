"""Defer ``rfc3987_syntax``'s parsers to their first use (installed into the venv by make).

Every process that imports ``nbformat`` (each notebook's kernel through ``myst_nb.glue``,
pytest with the nbval plugin, the book build, the Jupyter server) imports ``jsonschema``,
whose format checkers import ``rfc3987_syntax`` when it is installed (jupyter-events
requires it). That module builds about forty Earley parsers of RFC 3987's grammar when it
is imported: 1.5 s of CPU per process, in a run of `make book` and `make test` that
starts some thirty such processes, none of which checks an IRI.

``make venv`` copies this file into the venv's ``site-packages`` with a ``.pth`` line that
imports it at start-up; it puts :class:`_Finder` first on ``sys.meta_path``. Importing
``rfc3987_syntax`` then gives a stand-in module; the real one is imported (and its
parsers built) the first time anything is called or read from it, and from then on
``sys.modules`` holds the real module. Nothing else changes: the same functions give the
same answers (``tests/test_lazy_rfc3987_syntax.py``).
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import sys
import threading
import types

NAME = "rfc3987_syntax"
_lock = threading.RLock()


def _real():
    """The real module, imported on first need (once, whichever thread asks first)."""
    with _lock:
        module = sys.modules.get(NAME)
        if isinstance(module, types.ModuleType) and not getattr(module, "_piezoavc_stand_in", False):
            return module
        spec = importlib.machinery.PathFinder.find_spec(NAME)
        if spec is None:
            raise ImportError(f"No module named {NAME!r}", name=NAME)
        real = importlib.util.module_from_spec(spec)
        stand_in = sys.modules.get(NAME)
        sys.modules[NAME] = real
        try:
            spec.loader.exec_module(real)
        except BaseException:
            if stand_in is not None:
                sys.modules[NAME] = stand_in
            else:
                sys.modules.pop(NAME, None)
            raise
        return real


def _forward(name):
    def call(*args, **kwargs):
        return getattr(_real(), name)(*args, **kwargs)

    call.__name__ = call.__qualname__ = name
    return call


class _Loader(importlib.abc.Loader):
    def create_module(self, spec):
        return None

    def exec_module(self, module):
        module._piezoavc_stand_in = True
        # The names other packages import with `from rfc3987_syntax import ...` (jsonschema:
        # is_valid_syntax) are functions that import the real module when called; any
        # other attribute imports it at once (module __getattr__).
        module.is_valid_syntax = _forward("is_valid_syntax")
        module.parse = _forward("parse")
        module.__getattr__ = lambda attribute: getattr(_real(), attribute)


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if fullname != NAME:
            return None
        real = importlib.machinery.PathFinder.find_spec(NAME)
        if real is None:
            return None
        spec = importlib.util.spec_from_loader(NAME, _Loader(), is_package=True)
        # (its submodules, imported by name, are found where the real package's are)
        spec.submodule_search_locations = real.submodule_search_locations
        return spec


def install() -> None:
    """Put the finder first on ``sys.meta_path`` (once)."""
    if not any(isinstance(finder, _Finder) for finder in sys.meta_path):
        sys.meta_path.insert(0, _Finder())


install()
