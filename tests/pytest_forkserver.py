"""Pytest processes for the tests of the repository's nbval plugin, forked from one that has
imported the third-party modules once.

Each ``python -m pytest --nbval-lax ...`` process spends seconds importing pytest's plugins,
nbformat (jsonschema's IRI grammar alone is over a second), jupyter_client, jupyter-cache,
SQLAlchemy and Sphinx before it does anything. This server imports them once; each run is
then a child forked from it, a process of its own in which ``pytest.main`` runs a fresh
session with the given arguments, environment and folder, its stdout and stderr captured,
and its status returned. Nothing of the project (``piezoavc``, the root ``conftest.py``,
``scripts/``) is imported before the fork: the child imports and configures those itself,
as a cold ``python -m pytest`` would; only the import of modules that hold no state of the
run is shared. (POSIX ``fork``: the server imports, nothing else, so that no thread, event
loop or ZeroMQ context exists at the fork.)

Protocol: one JSON request per line on stdin, ``{"args", "env", "cwd", "timeout"}``, one
JSON reply per line on stdout, ``{"returncode", "stdout", "stderr"}``; EOF ends the server.
Used by ``tests/conftest.py`` (the ``forked_pytest`` fixture).
"""

import json
import os
import sys
import tempfile
import time

PRELOADED = (
    "pytest",
    "_pytest.assertion.rewrite",
    "_pytest.python",
    "_pytest.terminal",
    "_pytest.capture",
    "_pytest.doctest",
    "hypothesis",
    "_hypothesis_pytestplugin",
    "anyio.pytest_plugin",
    "nbval.plugin",
    "nbval.kernel",
    "nbformat",
    "nbclient",
    "jupyter_client",
    "jupyter_cache",
    "jupyter_cache.base",
    "jupyter_cache.cache.main",
    "sqlalchemy",
    "sphinx.application",
    "sphinx.util.logging",
    "numpy",
)


def _preload():
    import importlib

    for name in PRELOADED:
        try:
            importlib.import_module(name)
        except ImportError:  # a missing optional module is imported (or skipped) by the child
            pass


def _child(request, out_path, err_path):
    """In the forked child: the run, then ``os._exit`` with its status."""
    status = 70
    try:
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        for fd, path in ((1, out_path), (2, err_path)):
            file_fd = os.open(path, os.O_WRONLY | os.O_TRUNC)
            os.dup2(file_fd, fd)
            os.close(file_fd)
        sys.stdin = open(os.devnull)
        os.dup2(sys.stdin.fileno(), 0)
        sys.argv = [sys.executable, *request["args"]]
        import pytest

        status = int(pytest.main(request["args"]))
    except SystemExit as exit_:
        status = exit_.code if isinstance(exit_.code, int) else 1
    except BaseException:
        import traceback

        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(status)


def _run(request):
    with tempfile.TemporaryDirectory(prefix="pytest-forkserver-") as folder:
        out_path, err_path = os.path.join(folder, "stdout"), os.path.join(folder, "stderr")
        for path in (out_path, err_path):
            open(path, "w").close()
        pid = os.fork()
        if pid == 0:
            _child(request, out_path, err_path)
        deadline = time.monotonic() + float(request.get("timeout", 300))
        while True:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                break
            if time.monotonic() > deadline:
                os.kill(pid, 9)
                _, status = os.waitpid(pid, 0)
                break
            time.sleep(0.02)
        returncode = os.waitstatus_to_exitcode(status)
        with open(out_path, errors="replace") as out, open(err_path, errors="replace") as err:
            return {"returncode": returncode, "stdout": out.read(), "stderr": err.read()}


def main():
    _preload()
    replies = sys.stdout
    print(json.dumps({"ready": os.getpid()}), file=replies, flush=True)
    for line in sys.stdin:
        if line.strip():
            print(json.dumps(_run(json.loads(line))), file=replies, flush=True)


if __name__ == "__main__":
    main()
