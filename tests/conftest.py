"""Shared fixtures: the paper's stack, mechanism and helicopter."""

import pytest

import piezoavc


@pytest.fixture(scope="session")
def paper_stack():
    return piezoavc.Stack()


@pytest.fixture(scope="session")
def fe_constants(paper_stack):
    return piezoavc.stack_constants(paper_stack)


@pytest.fixture(scope="session")
def helicopter():
    return piezoavc.Helicopter()


class ForkedPytest:
    """``pytest`` runs in processes forked from one server (tests/pytest_forkserver.py) that
    has imported pytest's, nbval's and Jupyter's modules once: each run is still a process
    and a pytest session of its own, with the repository's conftest.py and the package
    imported by it afresh."""

    def __init__(self, env):
        import subprocess
        import sys
        from pathlib import Path

        self.env = env
        self.process = subprocess.Popen(
            [sys.executable, str(Path(__file__).with_name("pytest_forkserver.py"))],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
        )
        self.ready = None

    def run(self, args, *, cwd, env=None, timeout=300):
        """Like ``subprocess.run([sys.executable, "-m", "pytest", *args], capture_output=True,
        text=True, cwd=cwd, env=env, timeout=timeout)``."""
        import json
        import subprocess

        if self.ready is None:
            self.ready = json.loads(self._reply())
        request = {"args": [str(a) for a in args], "env": dict(self.env if env is None else env), "cwd": str(cwd)}
        request["timeout"] = timeout
        self.process.stdin.write(json.dumps(request) + "\n")
        self.process.stdin.flush()
        reply = json.loads(self._reply())
        return subprocess.CompletedProcess(["pytest", *request["args"]], **reply)

    def _reply(self):
        line = self.process.stdout.readline()
        if not line:
            raise RuntimeError(f"the pytest fork server ended (status {self.process.wait(timeout=60)})")
        return line

    def close(self):
        self.process.stdin.close()
        self.process.wait(timeout=60)


@pytest.fixture(scope="session")
def forked_pytest():
    """One server for the session's pytest runs (tests of the root conftest.py's nbval plugin).
    Started with the environment those runs use (the book build's flag removed)."""
    import os

    server = ForkedPytest({k: v for k, v in os.environ.items() if k != "PIEZOAVC_LIVE_BOOK_BUILD"})
    yield server
    server.close()
