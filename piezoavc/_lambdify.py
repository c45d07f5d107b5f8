"""One place where SymPy expressions become numeric functions, and where they are kept.

:func:`numeric_function` is ``sympy.lambdify`` with the package's options. NumPy's
complex power is several times slower than a division or a product, and SymPy prints
``x**(-1)`` and ``x**2`` as powers; with ``fast_powers`` the printer writes them as
``1/x`` and ``x*x`` so that a 10⁵-point frequency response stays a few milliseconds.

:func:`derived_function` decorates the package's builders (functions of no argument
that derive ``(arguments, expressions)`` with SymPy). The first call in a process
returns the lambdified function and keeps it for the process (like
``functools.cache``). It also keeps the Python source that ``lambdify`` printed in a
cache on disk, so that the next process executes that source instead of deriving
again: a warm first call imports no SymPy at all.

The disk cache is keyed on

- the builder's qualified name (one file per builder),
- a SHA-256 of every ``*.py`` file of the package (any edit of the package, of an
  expression, a builder or this printer, gives a new key: nothing stale is served),
- the SymPy, NumPy and Python versions (the printed code depends on SymPy's printers).

It lives in ``$PIEZOAVC_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/piezoavc``, else
``~/.cache/piezoavc``, one folder per key. ``PIEZOAVC_NO_CACHE=1`` turns it off (every
process derives again). Files are written to a temporary name and renamed into place
(``os.replace``, atomic on POSIX and Windows), so concurrent processes never read a
half-written file; a file that does not load (corrupt, or naming a function NumPy no
longer has) is derived again and rewritten. Deleting the folder is always safe.
"""

from __future__ import annotations

import builtins
import functools
import hashlib
import os
import sys
import warnings
from pathlib import Path

__all__ = [
    "CACHE_DIR_ENV",
    "NO_CACHE_ENV",
    "cache_directory",
    "derived_function",
    "numeric_function",
    "sources_fingerprint",
]

#: Environment variable naming the folder of the disk cache.
CACHE_DIR_ENV = "PIEZOAVC_CACHE_DIR"
#: Set to ``1`` to turn the disk cache off.
NO_CACHE_ENV = "PIEZOAVC_NO_CACHE"
#: Bumped when the layout or the format of the cached files changes.
_FORMAT = "1"
#: Key folders kept; older ones (by modification time) are removed when a new one is made.
_KEPT_KEYS = 16
#: What ``sympy.lambdify`` puts in the namespace of a function, for each ``modules``
#: value (``sympy.utilities.lambdify.MODULES``): its default names, the modules it
#: imports by name, those it star-imports (later ones win), and its translations of
#: SymPy names. A loaded file's function gets the same objects for the names it uses.
_MODULE_NAMESPACES = {
    "numpy": ({"I": 1j}, ("numpy",), ("numpy", "numpy.linalg"), {"Heaviside": "heaviside"}),
    "math": ({}, (), ("math",), {"ceiling": "ceil", "E": "e", "ln": "log"}),
}
_MISSING = object()
_GENERATED_NAME = "_lambdifygenerated"


def _printer_class():
    from sympy.printing.numpy import NumPyPrinter

    class FastPowerPrinter(NumPyPrinter):
        def _print_Pow(self, expr, rational=False):
            if expr.exp == -1:
                return f"1/({self._print(expr.base)})"
            if expr.exp == 2:
                # Outer parentheses: the Mul printer does not parenthesise a Pow, so
                # a/b**2 would otherwise print as a/(b)*(b) = a.
                base = self._print(expr.base)
                return f"(({base})*({base}))"
            return super()._print_Pow(expr, rational=rational)

    return FastPowerPrinter


def _check_modules(modules):
    if modules not in _MODULE_NAMESPACES:
        raise ValueError(f"modules must be one of {sorted(_MODULE_NAMESPACES)}; got {modules!r}")
    return modules


def numeric_function(arguments, expressions, modules="numpy", cse=True, fast_powers=True):
    """``sympy.lambdify`` of ``expressions`` in ``arguments`` with the package's options.

    Parameters
    ----------
    arguments : sequence of sympy.Symbol
        Positional arguments of the generated function.
    expressions : sympy expression, sequence or Matrix
        What the function returns.
    modules : {"numpy", "math"}
        Namespace of the generated code.
    cse : bool
        Common-subexpression elimination.
    fast_powers : bool
        Print ``x**-1`` as ``1/x`` and ``x**2`` as ``x*x`` (``modules="numpy"`` only).

    Returns
    -------
    callable
        The function that ``sympy.lambdify`` generated.

    Raises
    ------
    ValueError
        For ``modules`` other than ``"numpy"`` and ``"math"``, or ``fast_powers`` with
        ``"math"``.
    """
    import sympy as sp

    _check_modules(modules)
    if fast_powers and modules != "numpy":
        raise ValueError(f"fast_powers needs modules='numpy'; got modules={modules!r}")
    printer = _printer_class() if fast_powers else None
    return sp.lambdify(arguments, expressions, modules=modules, cse=cse, printer=printer)


# ------------------------------------------------------------------ the disk cache


def sources_fingerprint(package_root: Path | str | None = None) -> str:
    """SHA-256 (hex) of the relative paths and contents of every ``*.py`` under ``package_root``.

    ``package_root`` defaults to the installed ``piezoavc`` folder.
    """
    root = Path(package_root) if package_root is not None else Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


@functools.cache
def _package_fingerprint() -> str:
    return sources_fingerprint()


@functools.cache
def _versions() -> tuple[str, ...]:
    import numpy

    return (_FORMAT, sys.implementation.name, sys.version, _sympy_version(), numpy.__version__)


def _sympy_version() -> str:
    """The version of the SymPy that ``import sympy`` would load, without importing it (~0.5 s).

    Read from its ``release.py``; the installed metadata (slower to find) otherwise.
    """
    import importlib.util
    import re

    spec = importlib.util.find_spec("sympy")
    if spec is None:
        raise ImportError("piezoavc needs SymPy: pip install sympy")
    if spec.submodule_search_locations:
        release = Path(next(iter(spec.submodule_search_locations))) / "release.py"
        try:
            match = re.search(
                r"^__version__\s*=\s*[\"']([^\"']+)[\"']", release.read_text(encoding="utf-8"), re.MULTILINE
            )
        except OSError:
            match = None
        if match:
            return match.group(1)
    from importlib.metadata import version

    return version("sympy")


def _cache_key() -> str:
    parts = (*_versions(), _package_fingerprint())
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()[:24]


def cache_directory() -> Path | None:
    """Folder of the disk cache for this package, SymPy and Python (``None`` when turned off).

    See the module docstring for the environment variables.
    """
    if os.environ.get(NO_CACHE_ENV, "") not in ("", "0"):
        return None
    root = os.environ.get(CACHE_DIR_ENV)
    if not root:
        xdg = os.environ.get("XDG_CACHE_HOME")
        root = Path(xdg) / "piezoavc" if xdg else Path.home() / ".cache" / "piezoavc"
    return Path(root) / _cache_key()


def _global_names(code) -> set[str]:
    """Global names that ``code``, or a code object inside it, reads."""
    import dis

    names = set()
    stack = [code]
    while stack:
        current = stack.pop()
        for instruction in dis.get_instructions(current):
            if instruction.opname in ("LOAD_GLOBAL", "LOAD_NAME") and isinstance(instruction.argval, str):
                names.add(instruction.argval)
        stack.extend(c for c in current.co_consts if hasattr(c, "co_code"))
    return names


def _exported(module, name: str) -> bool:
    public = getattr(module, "__all__", None)
    return (name in public) if public is not None else not name.startswith("_")


def _namespace(modules: str, names) -> dict:
    """The entries of lambdify's namespace for ``names``, in lambdify's order of precedence.

    Resolved name by name: ``from numpy import *`` itself would also import submodules
    such as ``numpy.f2py`` (~0.2 s) that no generated code uses.
    """
    import importlib

    defaults, imported, star_imported, translations = _MODULE_NAMESPACES[modules]

    def lookup(name):
        value = defaults.get(name, _MISSING)
        if name in imported:
            value = importlib.import_module(name)
        for module_name in star_imported:
            module = importlib.import_module(module_name)
            if _exported(module, name) and hasattr(module, name):
                value = getattr(module, name)
        return value

    namespace = {"builtins": builtins, "range": range}
    for name in names:
        if name in namespace:
            continue
        value = lookup(translations[name]) if name in translations else lookup(name)
        if value is _MISSING and name == "Abs":
            value = abs
        if value is not _MISSING:
            namespace[name] = value
    return namespace


def _function_from_source(source: str, modules: str, filename: str):
    """Execute lambdify's printed ``source`` in lambdify's namespace; ``None`` if it does not resolve."""
    code = compile(source, filename, "exec")
    names = _global_names(code)
    namespace = _namespace(modules, names)
    definitions: dict = {}
    exec(code, namespace, definitions)
    function = definitions.get(_GENERATED_NAME)
    if function is None or any(n not in namespace and n != _GENERATED_NAME and not hasattr(builtins, n) for n in names):
        return None
    return function


def _load(path: Path, modules: str):
    try:
        source = path.read_text(encoding="utf-8")
    except OSError:
        return None
    try:
        return _function_from_source(source, modules, str(path))
    except Exception:  # a damaged file is derived again, never trusted
        return None


@functools.cache
def _warn_unwritable(directory: str, reason: str) -> None:
    warnings.warn(
        f"piezoavc: cannot write the derivation cache in {directory} ({reason}); "
        f"every process derives again (set {CACHE_DIR_ENV} to a writable folder, "
        f"or {NO_CACHE_ENV}=1)",
        RuntimeWarning,
        stacklevel=4,
    )


def _prune(root: Path, keep: Path) -> None:
    """Remove all but the newest key folders of ``root`` (other versions of the package)."""
    import shutil

    try:
        folders = [p for p in root.iterdir() if p.is_dir() and p != keep]
        folders.sort(key=lambda p: p.stat().st_mtime, reverse=True)
    except OSError:
        return
    for old in folders[_KEPT_KEYS - 1 :]:
        shutil.rmtree(old, ignore_errors=True)


def _store(path: Path, name: str, function, modules: str) -> None:
    import inspect

    import sympy

    source = inspect.getsource(function)
    # Only what reloads to the same code is kept (a name outside lambdify's modules
    # namespace, say, would not resolve in another process).
    if _function_from_source(source, modules, str(path)) is None:
        return
    header = (
        f"# Generated by sympy.lambdify (SymPy {sympy.__version__}) for {name}\n"
        f"# (modules={modules!r}); a cache of piezoavc, safe to delete.\n"
    )
    directory = path.parent
    try:
        new_folder = not directory.is_dir()
        directory.mkdir(parents=True, exist_ok=True)
        if new_folder:
            _prune(directory.parent, directory)
        write_atomically(path, (header + source).encode("utf-8"))
    except OSError as error:
        _warn_unwritable(str(directory), error.strerror or type(error).__name__)


def write_atomically(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file renamed into place, so that a
    concurrent reader sees the old file or the whole new one (raises ``OSError``)."""
    import tempfile

    descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(descriptor, "wb") as handle:
            handle.write(data)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def derived_function(modules="numpy", cse=False, fast_powers=False):
    """Decorate a builder of ``(arguments, expressions)``: it becomes a cached numeric function.

    The builder (no parameters) does the SymPy work and returns what
    :func:`numeric_function` takes. Calling the decorated name returns the lambdified
    function: from this process's memory, else from the disk cache (no SymPy work), else
    by calling the builder and lambdifying (then stored on disk).

    Parameters
    ----------
    modules, cse, fast_powers
        Passed to :func:`numeric_function`.

    Returns
    -------
    callable
        A function of no argument returning the numeric function; ``cache_clear()``
        forgets this process's copy (the disk copy stays).
    """
    _check_modules(modules)

    def decorate(builder):
        name = f"{builder.__module__}.{builder.__qualname__}"

        @functools.cache
        def numeric():
            directory = cache_directory()
            path = directory / f"{name}.py" if directory is not None else None
            if path is not None and path.is_file():
                function = _load(path, modules)
                if function is not None:
                    return function
            arguments, expressions = builder()
            function = numeric_function(arguments, expressions, modules=modules, cse=cse, fast_powers=fast_powers)
            if path is not None:
                _store(path, name, function, modules)
            return function

        functools.update_wrapper(numeric, builder)
        numeric.builder = builder
        return numeric

    return decorate
