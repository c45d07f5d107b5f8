"""``jupyter-book build`` with Sphinx's parallel jobs: ``jupyter_book_build.py --jobs N ARGS``.

Jupyter Book v1's ``build`` command has no ``-j``: its ``build_sphinx`` takes ``jobs`` but the
command line never passes one, so Sphinx reads and writes every page in one process. This
runs the same ``jupyter-book build ARGS`` (the same _config.yml and _toc.yml, read by Jupyter
Book) with ``jobs=N`` given to Sphinx (``sphinx-build -j N``): pages read and written in N
processes (scripts/sphinx_parallel.py declares the two extensions that declare nothing).
``--jobs 1`` is the plain ``jupyter-book build``.
"""

from __future__ import annotations

import functools
import sys


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if len(argv) < 2 or argv[0] != "--jobs":
        raise SystemExit("usage: jupyter_book_build.py --jobs N [jupyter-book build arguments]")
    try:
        jobs = int(argv[1])
    except ValueError:
        raise ValueError(f"--jobs must be a positive integer, not {argv[1]!r}") from None
    if jobs < 1:
        raise ValueError(f"--jobs must be a positive integer, not {jobs}")

    import jupyter_book.sphinx as jb_sphinx
    from jupyter_book.cli.main import main as cli

    # jupyter_book.cli.main.build imports build_sphinx from jupyter_book.sphinx when it runs.
    jb_sphinx.build_sphinx = functools.partial(jb_sphinx.build_sphinx, jobs=jobs)
    return cli(["build", *argv[2:]], prog_name="jupyter-book")


if __name__ == "__main__":
    sys.exit(main())
