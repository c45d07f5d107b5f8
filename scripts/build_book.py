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
2. once that list is written (the cache checked: the build never sees a cache being
   emptied), the build command runs with ``PIEZOAVC_EXECUTION_PROGRESS=FILE``:
   ``scripts/sphinx_overlap.py`` has Sphinx read every other page first, then each
   notebook page once it is stored, and fail (never execute it a second time) if one is
   not.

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

from sphinx_overlap import PROGRESS_ENV, Progress, wait_until  # noqa: E402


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
    # The build starts once execute_book has checked the cache and listed its notebooks
    # (or ended: it failed before, and the build is not started).
    listed = wait_until(progress, lambda p: p.started or p.ended or execute.poll() is not None)
    codes = {}
    if not listed.started:
        _, status, usage = os.wait4(execute.pid, 0)
        _report("scripts/execute_book.py", start, usage)
        print("build_book: scripts/execute_book.py ended before listing its notebooks: no build", file=sys.stderr)
        return os.waitstatus_to_exitcode(status) or 1
    build_start = time.perf_counter()
    builder = subprocess.Popen(build, env={**os.environ, PROGRESS_ENV: str(progress)})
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
