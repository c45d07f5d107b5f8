"""``python -m piezoavc`` for the command-line tests: in a real process, or in this one.

Each real process costs a cold start (Python, NumPy, SciPy and the package imported again:
about half a second of CPU). The tests of what a command prints for its options run it in
this process (``run_here``: ``main``, as ``__main__`` calls it, with its own stdout and
stderr); a few tests per file run a real process (``run``): the entry point, its exit
status and what reaches a terminal's stderr.
"""

import contextlib
import io
import subprocess
import sys
from types import SimpleNamespace


def run(*args, timeout=300):
    """``python -m piezoavc *args`` in a new process."""
    return subprocess.run([sys.executable, "-m", "piezoavc", *args], capture_output=True, text=True, timeout=timeout)


def run_here(*args):
    """``python -m piezoavc *args`` in this process (``main``, as ``__main__`` calls it): its exit
    status and output, without a cold start per case. ``main`` shows its own warnings on its
    stderr (``warnings.showwarning``) as it does in a process. An exception that would end a
    process with a traceback propagates and fails the test."""
    from piezoavc.__main__ import main

    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        try:
            status = main(list(args))
        except SystemExit as exit_:  # argparse's own refusals (and --help)
            status = exit_.code
    return SimpleNamespace(returncode=status, stdout=stdout.getvalue(), stderr=stderr.getvalue())
