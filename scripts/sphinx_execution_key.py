"""Sphinx extension (``sphinx: local_extensions`` in _config.yml): the notebook execution
cache is keyed on the package too.

With ``execute_notebooks: cache`` myst-nb reuses a chapter's outputs from jupyter-cache
(``_build/.jupyter_cache``) while the chapter's code cells are unchanged, and executes
only the chapters whose code changed. jupyter-cache looks at the notebook alone, but the
outputs also follow from ``piezoavc``, the locked dependencies and the Python. This
extension stores a fingerprint of those (every file of the imported ``piezoavc``, its
data included, ``requirements.txt``, the files the chapters read, the Python version) beside the cache, and empties the cache when it
differs, before any notebook is read: a cached output never outlives the code that made
it. The outputs are always those of the book build (the kernels run in this process,
where :mod:`piezoavc.live.sphinx` has set its environment variable).
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import importlib.util
import shutil
import sys
from pathlib import Path

from sphinx.application import Sphinx
from sphinx.util import logging

from piezoavc._lambdify import sources_fingerprint

LOGGER = logging.getLogger(__name__)
STAMP = "piezoavc-fingerprint.txt"


#: Files of the repository that chapters read when they run (chapter 11 turns the
#: bibliography's keys into citations), relative to the source folder.
READ_BY_CHAPTERS = ("references.bib",)


def fingerprint(srcdir: Path) -> str:
    """SHA-256 of piezoavc's files (sources and data, e.g. the stacks' CSV that
    ``piezoavc.catalogue`` reads), the lock, the files of :data:`READ_BY_CHAPTERS` and the
    Python version."""
    package = Path(importlib.util.find_spec("piezoavc").submodule_search_locations[0])
    digest = hashlib.sha256()
    digest.update(sources_fingerprint(package).encode() + b"\0")
    for path in sorted(package.rglob("*")):
        if path.is_file() and path.suffix not in (".py", ".pyc") and "__pycache__" not in path.parts:
            digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    for name in READ_BY_CHAPTERS:
        read = Path(srcdir) / name
        digest.update(name.encode() + b"\0" + (read.read_bytes() if read.is_file() else b"missing") + b"\0")
    lock = srcdir / "requirements.txt"
    digest.update(lock.read_bytes() if lock.is_file() else b"no lock")
    digest.update(b"\0" + sys.version.encode())
    return digest.hexdigest()


def cache_path(app: Sphinx) -> Path:
    """The folder myst-nb gives jupyter-cache (its default: ``<outdir>/../.jupyter_cache``)."""
    configured = app.config.nb_execution_cache_path
    return Path(configured).resolve() if configured else (Path(app.outdir).parent / ".jupyter_cache").resolve()


@contextlib.contextmanager
def locked(cache: Path):
    """Held while a process checks or writes the cache folder ``cache``: nbval's processes
    (``conftest.py``) and ``scripts/execute_book.py`` may run side by side in ``make test``."""
    cache = Path(cache)
    cache.parent.mkdir(parents=True, exist_ok=True)
    with open(cache.parent / (cache.name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def _invalidate_stale_cache(app: Sphinx) -> None:
    if app.config.nb_execution_mode != "cache":
        return
    cache = cache_path(app)
    stamp = cache / STAMP
    current = fingerprint(Path(app.srcdir))
    if cache.exists():
        previous = stamp.read_text().strip() if stamp.is_file() else None
        if previous == current:
            LOGGER.info(f"execution cache {cache}: piezoavc, lock and Python unchanged, kept")
            return
        LOGGER.info(f"execution cache {cache}: piezoavc, the lock or Python changed, emptied")
        shutil.rmtree(cache)
    cache.mkdir(parents=True, exist_ok=True)
    stamp.write_text(current + "\n")


def setup(app: Sphinx) -> dict:
    # builder-inited: after the configuration is final, before any document is read.
    app.connect("builder-inited", _invalidate_stale_cache, priority=100)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
