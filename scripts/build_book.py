"""Execute the notebooks and build the book side by side (``make book``).

    python scripts/build_book.py --jobs N [--progress FILE] -- jupyter-book build . -W -n ...

One after the other, ``scripts/execute_book.py`` (the notebooks that are not in the
execution cache, N at a time) and then ``jupyter-book build`` left a core idle: the build
reads and writes its pages in one process, and about half of its reading is pages that
need no execution (the API reference, the back matter). Here both start together:

1. ``scripts/execute_book.py --jobs N --progress FILE`` checks the cache against the
   package's sources (emptying it when stale), lists the notebooks it will execute in
   FILE, and executes them, writing each one's "done" (or "failed") there once it is
   stored;
2. at the same time the build command runs with ``PIEZOAVC_EXECUTION_PROGRESS=FILE``
   (Sphinx's start-up, a few seconds of imports, beside execute_book's):
   ``scripts/sphinx_overlap.py`` has Sphinx wait for that list before it reads any page,
   then read every other page first, then each notebook page once it is stored, and fail
   (never execute it a second time) if one is not. (The build's own check of the cache,
   ``scripts/sphinx_execution_key.py``, and execute_book's take the same lock and compute
   the same fingerprint: whichever comes second finds the cache current.)

This script writes execute_book's process id into FILE before the build starts, so that
the build stops waiting if execute_book dies before writing anything.

The exit status is the first failure's (execute_book's, else the build's), 0 if both
passed; the wall and CPU time of each (its reaped processes: the kernels included) is
printed when it ends.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

from sphinx_overlap import PROGRESS_ENV, Progress, write_event  # noqa: E402


def _report(label: str, start: float, usage) -> None:
    cpu = usage.ru_utime + usage.ru_stime
    print(f"build_book: {label}: {time.perf_counter() - start:.1f} s wall, {cpu:.1f} s CPU", flush=True)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if "--" not in argv:
        raise SystemExit("usage: build_book.py --jobs N [--progress FILE] -- BUILD COMMAND...")
    split = argv.index("--")
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--jobs", type=int, default=2, help="notebooks executed at a time")
    parser.add_argument("--progress", default=str(ROOT / "_build" / ".execute_progress"), help="progress file")
    args = parser.parse_args(argv[:split])
    build = argv[split + 1 :]
    if args.jobs < 1:
        raise ValueError(f"jobs must be >= 1, got {args.jobs}")
    if not build:
        raise ValueError("build command: missing after --")

    progress = Path(args.progress)
    progress.parent.mkdir(parents=True, exist_ok=True)
    progress.unlink(missing_ok=True)
    start = time.perf_counter()
    execute = subprocess.Popen(
        [
            sys.executable,
            str(ROOT / "scripts" / "execute_book.py"),
            "--jobs",
            str(args.jobs),
            "--progress",
            str(progress),
        ]
    )
    write_event(progress, "pid", execute.pid)
    codes = {}
    build_start = time.perf_counter()
    try:
        builder = subprocess.Popen(build, env={**os.environ, PROGRESS_ENV: str(progress)})
    except OSError:
        execute.terminate()  # the build cannot start (no such command): the execution is not left running
        execute.wait()
        raise
    running = {execute.pid: "scripts/execute_book.py", builder.pid: " ".join(build)}
    starts = {execute.pid: start, builder.pid: build_start}
    while running:
        pid, status, usage = os.wait4(-1, 0)
        if pid not in running:
            continue
        label = running.pop(pid)
        codes[label] = os.waitstatus_to_exitcode(status)
        _report(f"{label} (exit {codes[label]})", starts[pid], usage)
    # Popen objects whose processes were reaped above: no ResourceWarning, no second wait.
    execute.returncode, builder.returncode = codes["scripts/execute_book.py"], codes[" ".join(build)]
    if Progress.read(progress).failed:
        print(f"build_book: notebooks failed: {', '.join(Progress.read(progress).failed)}", file=sys.stderr)
    return execute.returncode or builder.returncode


if __name__ == "__main__":
    sys.exit(main())
