"""The disk cache of the live figures: their SymPy models, JavaScript and NumPy functions.

A kernel that shows a chapter's live figure builds the figure's SymPy model (a few
seconds of ``expand_complex`` and friends), generates its JavaScript
(:func:`piezoavc.live.codegen.js_function`) and lambdifies it for NumPy
(:func:`piezoavc.live.spec.numeric_model`). All three are pure functions of the package's
sources and of SymPy, so, like the derivations of :mod:`piezoavc._lambdify`, they are kept
on disk, in the same folder (:func:`piezoavc._lambdify.cache_directory`, one folder per
package fingerprint, SymPy, NumPy and Python; ``PIEZOAVC_NO_CACHE=1`` turns it off), under
``live/``:

- :func:`cached_model` decorates a model builder (no parameters): its
  :class:`~piezoavc.live.spec.SymbolicModel` is pickled under the builder's qualified name;
- :func:`js_function` is :func:`~piezoavc.live.codegen.js_function` keyed on the
  expressions themselves (``sympy.srepr`` of the arguments and outputs, with their
  assumptions, and the generator's options): another expression is another file;
- :func:`numeric_function` is :func:`piezoavc._lambdify.numeric_function` (the package's
  options) keyed the same way; the file holds the code ``lambdify`` printed.

Every file names its key and carries a SHA-256 of its content; a file whose key or
digest does not match (damaged, truncated, put under another name), or that does not
load, is computed again and rewritten, never trusted. Files are written to a temporary
name and renamed into place, so concurrent kernels never read a half-written one.
Deleting the folder is always safe.
"""

from __future__ import annotations

import functools
import hashlib
import json
import pickle
from pathlib import Path

__all__ = ["cache_folder", "cached_model", "expression_key", "js_function", "numeric_function"]

#: Bumped when the layout or the format of the files changes.
_FORMAT = "1"
_MAGIC = b"piezoavc-live-cache"


def cache_folder() -> Path | None:
    """``<derivation cache>/live``, or ``None`` when the cache is off (``PIEZOAVC_NO_CACHE=1``)."""
    from .._lambdify import cache_directory

    directory = cache_directory()
    return None if directory is None else directory / "live"


def expression_key(kind: str, *parts) -> str:
    """SHA-256 (hex) of ``kind`` and ``parts``: strings as they are, SymPy objects as ``srepr``
    (which spells out every symbol's assumptions), with SymPy's version."""
    import sympy as sp

    digest = hashlib.sha256(f"{_FORMAT}\0{kind}\0{sp.__version__}\0".encode())
    for part in parts:
        text = f"str:{part}" if isinstance(part, str) else f"sympy:{sp.srepr(part)}"
        digest.update(text.encode() + b"\0")
    return digest.hexdigest()


def _read(path: Path, key: str) -> bytes | None:
    """The payload of ``path`` if its header names ``key`` and its digest matches, else ``None``."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    header, newline, payload = data.partition(b"\n")
    if not newline:
        return None
    fields = header.split(b" ")
    if len(fields) != 4 or fields[0] != _MAGIC or fields[1] != _FORMAT.encode() or fields[2] != key.encode():
        return None
    if hashlib.sha256(payload).hexdigest().encode() != fields[3]:
        return None
    return payload


def _write(path: Path, key: str, payload: bytes) -> None:
    from .._lambdify import _warn_unwritable, write_atomically

    header = b" ".join([_MAGIC, _FORMAT.encode(), key.encode(), hashlib.sha256(payload).hexdigest().encode()])
    directory = path.parent
    try:
        directory.mkdir(parents=True, exist_ok=True)
        write_atomically(path, header + b"\n" + payload)
    except OSError as error:
        _warn_unwritable(str(directory), error.strerror or type(error).__name__)


def cached_model(builder):
    """Decorate a model builder (no parameters): its result kept in the process and on disk.

    The first call in a process unpickles the model from ``live/<module>.<name>.pickle``
    (the folder is specific to the package's sources, so a changed builder or expression
    is never served), else calls ``builder`` and stores what it returns. Like
    ``functools.cache``: later calls return the same object; ``cache_clear()`` forgets
    this process's copy (the disk copy stays).
    """
    name = f"{builder.__module__}.{builder.__qualname__}"

    @functools.cache
    def model():
        folder = cache_folder()
        path = folder / f"{name}.pickle" if folder is not None else None
        if path is not None:
            payload = _read(path, name)
            if payload is not None:
                try:
                    return pickle.loads(payload)
                except Exception:  # a file that does not unpickle is built again, never trusted
                    pass
        result = builder()
        if path is not None:
            try:
                payload = pickle.dumps(result, protocol=pickle.HIGHEST_PROTOCOL)
            except Exception:  # not picklable: kept in this process only
                return result
            _write(path, name, payload)
        return result

    functools.update_wrapper(model, builder)
    model.live_model = True  # found by piezoavc._warm, which fills the cache
    return model


def js_function(name: str, arguments, outputs, vector_arguments=()):
    """:func:`piezoavc.live.codegen.js_function`, kept on disk under a key of its inputs.

    The key is :func:`expression_key` of the name, the arguments, the output names and
    expressions and the sampled arguments; the file holds the fields of the
    :class:`~piezoavc.live.codegen.JsFunction` as JSON.
    """
    import sympy as sp

    from . import codegen

    arguments, vector_arguments = tuple(arguments), tuple(vector_arguments)
    folder = cache_folder()
    if folder is None:
        return codegen.js_function(name, arguments, outputs, vector_arguments)
    try:
        key = expression_key(
            "js",
            name,
            sp.Tuple(*arguments),
            json.dumps([str(k) for k in outputs]),
            sp.Tuple(*(sp.sympify(v) for v in outputs.values())),
            sp.Tuple(*vector_arguments),
        )
    except (TypeError, ValueError, sp.SympifyError):  # not SymPy objects: codegen says why
        return codegen.js_function(name, arguments, outputs, vector_arguments)
    path = folder / f"js-{key}.json"
    payload = _read(path, key)
    if payload is not None:
        try:
            fields = json.loads(payload.decode("utf-8"))
            return codegen.JsFunction(
                str(fields["name"]),
                tuple(map(str, fields["arguments"])),
                tuple(map(str, fields["vector_arguments"])),
                tuple(map(str, fields["outputs"])),
                str(fields["source"]),
            )
        except (ValueError, KeyError, TypeError):
            pass
    function = codegen.js_function(name, arguments, outputs, vector_arguments)
    fields = {
        "name": function.name,
        "arguments": list(function.arguments),
        "vector_arguments": list(function.vector_arguments),
        "outputs": list(function.outputs),
        "source": function.source,
    }
    _write(path, key, json.dumps(fields).encode("utf-8"))
    return function


def numeric_function(arguments, expressions):
    """:func:`piezoavc._lambdify.numeric_function` (``modules="numpy"``, its defaults), kept on disk.

    The file holds the code ``lambdify`` printed, keyed by :func:`expression_key` of the
    arguments and expressions; it is executed in lambdify's namespace as
    :mod:`piezoavc._lambdify` does.
    """
    import inspect

    import sympy as sp

    from .. import _lambdify

    function = None
    folder = cache_folder()
    arguments, expressions = tuple(arguments), list(expressions)
    key = expression_key("numpy", sp.Tuple(*arguments), sp.Tuple(*(sp.sympify(e) for e in expressions)))
    path = folder / f"numpy-{key}.py" if folder is not None else None
    if path is not None:
        payload = _read(path, key)
        if payload is not None:
            try:
                function = _lambdify._function_from_source(payload.decode("utf-8"), "numpy", str(path))
            except Exception:  # a file that does not load is lambdified again, never trusted
                function = None
            if function is not None:
                return function
    function = _lambdify.numeric_function(arguments, expressions)
    if path is not None:
        source = inspect.getsource(function)
        # Only what reloads to a function is kept (as piezoavc._lambdify does).
        if _lambdify._function_from_source(source, "numpy", str(path)) is not None:
            _write(path, key, source.encode("utf-8"))
    return function
