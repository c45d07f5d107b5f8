"""Execute the book's notebooks into its execution cache, several at a time (``make book``).

Jupyter Book (myst-nb, ``execute_notebooks: cache``) executes a notebook whose outputs
are not in jupyter-cache (``_build/.jupyter_cache``) while Sphinx reads it, one page after
the other: one core works, the other waits. This script does that execution beforehand,
``--jobs`` notebooks at a time, exactly as myst-nb would (jupyter-cache's
``single_nb_execution`` in the notebook's folder, with the timeout and ``allow_errors`` of
``_config.yml``, in a kernel whose environment says "book build" as
:mod:`piezoavc.live.sphinx` does), and stores each executed notebook in the cache as
myst-nb does. The build then finds every notebook in the cache and executes none.
The kernels are forked from one process that has imported their libraries
(``scripts/kernel_fork.py``: the same kernels, without each one's three seconds of
imports); ``BOOK_FORK_KERNELS=0`` starts each one from scratch.

First the cache is checked against piezoavc's sources, the lock and the Python
(``scripts/sphinx_execution_key.py``, the same function the build runs), so that a stale
cache is emptied before anything is looked up. A notebook already in the cache is not
executed again. A notebook that raises fails the script with its traceback (the build
would fail on it too).

Besides the ``.ipynb`` notebooks, a page of ``book/`` written as a MyST Markdown notebook
(a ``.md`` file whose front matter has ``jupytext`` or ``file_format: mystnb``, which the
build executes too) is read as myst-nb reads it and executed the same way.

In ``make test`` the notebooks come from nbval (``--nbval-book-cache``, see
``conftest.py``), which stores every notebook it ran in this cache: this script then
executes only the MyST pages (and a notebook whose nbval run failed or was skipped).

In ``make book`` the book build runs beside this script (``scripts/build_book.py``):
``--progress FILE`` appends to FILE the notebooks it will execute (once the cache is
checked), then each one's ``done`` once it is stored (``failed`` if it raised), so that
the build reads each notebook page only once it is in the cache
(``scripts/sphinx_overlap.py``).

Usage: ``python scripts/execute_book.py [--jobs N] [--progress FILE] [notebook ...]`` (default: every
``notebooks/*.ipynb``, ``book/*.ipynb`` and MyST notebook ``book/*.md``).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from types import SimpleNamespace

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

import kernel_fork  # noqa: E402  (scripts/, on the path just above)


def _config() -> dict:
    import yaml

    return yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8")).get("execute", {})


#: jupyter-cache's "read_data" of a MyST Markdown notebook (what myst-nb records).
MYST_READ_DATA = {"name": "myst_nb_md", "type": "plugin"}


def is_myst_notebook(path: Path) -> bool:
    """A ``.md`` page that myst-nb reads (and executes) as a notebook."""
    from myst_nb.core.read import is_myst_markdown_notebook

    return path.suffix == ".md" and is_myst_markdown_notebook(path.read_text(encoding="utf-8"))


def read_notebook(path: Path):
    """The notebook as myst-nb reads it: nbformat for ``.ipynb``, myst-nb's own reader for
    a MyST Markdown page (with the build's MyST extensions, and its source map)."""
    import nbformat

    path = Path(path)
    if path.suffix != ".md":
        return nbformat.read(path, as_version=4)
    import yaml
    from myst_nb.core.read import read_myst_markdown_notebook
    from myst_parser.config.main import MdParserConfig

    sphinx = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8")).get("sphinx", {})
    extensions = set(sphinx.get("config", {}).get("myst_enable_extensions", []))
    config = MdParserConfig(enable_extensions=extensions)
    return read_myst_markdown_notebook(
        path.read_text(encoding="utf-8"), config=config, add_source_map=True, path=str(path)
    )


def _execute(path: str, timeout: int, allow_errors: bool) -> tuple[str, object, float, str | None]:
    """Run in a worker process: the notebook executed as myst-nb executes it."""
    from jupyter_cache.executors.utils import single_nb_execution

    from piezoavc.live.embed import BOOK_BUILD_ENV

    os.environ[BOOK_BUILD_ENV] = "1"  # what piezoavc.live.sphinx sets in the build's process
    notebook = read_notebook(Path(path))
    result = single_nb_execution(
        notebook, cwd=str(Path(path).parent), allow_errors=allow_errors, timeout=timeout, meta_override=True
    )
    return path, notebook, result.time, (result.exc_string if result.err is not None else None)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="notebooks at a time")
    parser.add_argument("--cache", default=str(ROOT / "_build" / ".jupyter_cache"), help="jupyter-cache folder")
    parser.add_argument(
        "--myst-only", action="store_true", help="only the MyST Markdown pages (nbval runs the .ipynb in make test)"
    )
    parser.add_argument(
        "--progress",
        help="append what is executed and stored to this file (scripts/sphinx_overlap.py reads it: "
        "the book build beside the execution, scripts/build_book.py)",
    )
    parser.add_argument("notebooks", nargs="*")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs must be >= 1, got {args.jobs}")
    if args.progress is None:
        return _main(args, lambda event, value="": None)
    from sphinx_overlap import write_event

    progress = Path(args.progress)  # appended to (scripts/build_book.py empties it first)
    progress.parent.mkdir(parents=True, exist_ok=True)
    write_event(progress, "pid", os.getpid())
    try:
        return _main(args, lambda event, value="": write_event(progress, event, value))
    finally:
        write_event(progress, "end")


def _main(args: argparse.Namespace, event) -> int:
    """The execution; ``event(name, value)`` is told what is to execute and what is stored."""

    import sphinx_execution_key
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    config = _config()
    if config.get("execute_notebooks", "auto") != "cache":
        print("execute_book: _config.yml does not use the execution cache; nothing to do")
        event("start")
        return 0
    cache_dir = Path(args.cache).resolve()
    # The build's own staleness check (it empties a cache made by other sources).
    app = SimpleNamespace(
        config=SimpleNamespace(nb_execution_mode="cache", nb_execution_cache_path=str(cache_dir)),
        outdir=str(cache_dir.parent / "html"),
        srcdir=str(ROOT),
    )
    sphinx_execution_key.LOGGER = SimpleNamespace(info=lambda message: print(f"execute_book: {message}"))
    with sphinx_execution_key.locked(cache_dir):
        sphinx_execution_key._invalidate_stale_cache(app)
    cache = get_cache(str(cache_dir))

    paths = [Path(p).resolve() for p in args.notebooks] or sorted(
        [
            *ROOT.glob("notebooks/*.ipynb"),
            *ROOT.glob("book/*.ipynb"),
            *(p for p in ROOT.glob("book/*.md") if is_myst_notebook(p)),
        ]
    )
    if args.myst_only:
        paths = [p for p in paths if p.suffix == ".md"]
    todo = []
    for path in paths:
        try:
            cache.match_cache_notebook(read_notebook(path))
        except KeyError:
            todo.append(path)
    print(
        f"execute_book: {len(paths) - len(todo)} notebook(s) in the cache, {len(todo)} to execute "
        f"({args.jobs} at a time)"
    )
    for path in todo:
        event("todo", path)
    event("start")
    if not todo:
        return 0
    timeout, allow_errors = int(config.get("timeout", 30)), bool(config.get("allow_errors", False))
    failed = []
    start = time.perf_counter()
    # Longest first (by size, a rough proxy): the last notebook to finish is a short one.
    todo.sort(key=lambda p: p.stat().st_size, reverse=True)
    # The kernels forked from one process that has imported their libraries
    # (scripts/kernel_fork.py), unless BOOK_FORK_KERNELS=0; in the environment the
    # workers give them (the fork server's must be the same).
    from piezoavc.live.embed import BOOK_BUILD_ENV

    os.environ[BOOK_BUILD_ENV] = "1"
    kernels = contextlib.nullcontext() if os.environ.get("BOOK_FORK_KERNELS") == "0" else kernel_fork.fork_server()
    with kernels, ProcessPoolExecutor(max_workers=min(args.jobs, len(todo))) as pool:
        futures = [pool.submit(_execute, str(p), timeout, allow_errors) for p in todo]
        for future in as_completed(futures):
            path, notebook, seconds, error = future.result()
            name = Path(path).relative_to(ROOT)
            if error is not None:
                failed.append(name)
                print(f"execute_book: {name} FAILED after {seconds:.1f} s\n{error}", file=sys.stderr)
                event("failed", path)
                continue
            with sphinx_execution_key.locked(cache_dir):
                if path.endswith(".md"):
                    record = cache.add_nb_to_project(path, read_data=MYST_READ_DATA)
                else:
                    record = cache.add_nb_to_project(path)
                cache.cache_notebook_bundle(
                    CacheBundleIn(notebook, record.uri, data={"execution_seconds": seconds}),
                    check_validity=False,
                    overwrite=True,
                )
            event("done", path)
            print(f"execute_book: {name} executed in {seconds:.1f} s, cached")
    print(f"execute_book: {len(todo) - len(failed)} executed in {time.perf_counter() - start:.1f} s wall")
    if failed:
        print(f"execute_book: failed: {', '.join(map(str, failed))}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
