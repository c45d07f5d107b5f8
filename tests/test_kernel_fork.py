"""Kernels forked from a server that has imported their libraries (scripts/kernel_fork.py).

Each kernel is started the way the book's execution starts one (jupyter_client, the
``python3`` kernel spec found on ``JUPYTER_PATH``) and asked about itself: it must be a
fork of the server, and otherwise be what ``python -m ipykernel_launcher`` gives (the
folder, the environment, jupyter_client's parent pid, inline figures, interrupts), and
an ordinary kernel when no server can give one.
"""

from __future__ import annotations

import json
import os
import signal
import time

import pytest
from scripts_import import import_scripts

(kernel_fork,) = import_scripts("kernel_fork")

pytest.importorskip("ipykernel")
from jupyter_client.manager import start_new_kernel  # noqa: E402

ASK = (
    "import json, os, sys\n"
    "from ipykernel.kernelapp import IPKernelApp\n"
    "print(json.dumps({'pid': os.getpid(), 'ppid': os.getppid(), 'cwd': os.getcwd(),"
    " 'marker': os.environ.get('PIEZOAVC_FORK_TEST'), 'parent_handle': IPKernelApp.instance().parent_handle,"
    " 'jpy_parent': os.environ.get('JPY_PARENT_PID'), 'numpy_loaded': 'numpy' in sys.modules}))"
)


def _run(client, code: str, timeout: float = 60) -> dict:
    """Execute ``code``; its printed text, display data MIME types and error name."""
    text, shown, error = [], [], None

    def hook(message):
        nonlocal error
        kind, content = message["msg_type"], message["content"]
        if kind == "stream":
            text.append(content["text"])
        elif kind in ("display_data", "execute_result"):
            shown.extend(content["data"])
        elif kind == "error":
            error = content["ename"]

    client.execute_interactive(code, timeout=timeout, output_hook=hook)
    return {"text": "".join(text), "shown": shown, "error": error}


def _start(tmp_path, env=None):
    """A kernel started by jupyter_client in ``tmp_path``, as nbclient starts one, in the
    environment ``env`` (the server's, by default: pytest changes its own between tests)."""
    env = SERVER_ENV if env is None else env
    manager, client = start_new_kernel(kernel_name="python3", cwd=str(tmp_path), env=env)
    return manager, client


def _facts(client) -> dict:
    return json.loads(_run(client, ASK)["text"])


#: The environment in which the server of this module was started.
SERVER_ENV: dict[str, str] = {}


@pytest.fixture(scope="module")
def server():
    """One fork server for the module, started with a variable of its own set."""
    saved = os.environ.get("PIEZOAVC_FORK_TEST")
    os.environ["PIEZOAVC_FORK_TEST"] = "set before the server"
    try:
        with kernel_fork.fork_server() as running:
            assert running.process is not None, "the fork server did not start"
            SERVER_ENV.update(os.environ)
            yield running
    finally:
        if saved is None:
            os.environ.pop("PIEZOAVC_FORK_TEST", None)
        else:
            os.environ["PIEZOAVC_FORK_TEST"] = saved


def test_a_kernel_is_a_fork_of_the_server_in_the_notebook_folder_and_environment(server, tmp_path):
    manager, client = _start(tmp_path)
    try:
        facts = _facts(client)
        kernel_pid = facts["pid"]
        launcher = manager.provisioner.process.pid
        assert kernel_pid != launcher, "the kernel is the launcher itself: not forked"
        assert facts["ppid"] == server.process.pid
        assert facts["numpy_loaded"], "the server's imports are not in the kernel"
        assert os.path.samefile(facts["cwd"], tmp_path)
        assert facts["marker"] == "set before the server"
        # ipykernel's own reading of jupyter_client's variable (at the kernel's start)
        assert facts["jpy_parent"] == str(os.getpid())
        assert facts["parent_handle"] == os.getpid()
        # matplotlib's inline backend is hooked into the kernel's IPython: figures are shown
        shown = _run(client, "import matplotlib.pyplot as plt\nplt.plot([0, 1], [1, 0]);")["shown"]
        assert "image/png" in shown, shown
        # an interrupt sent to the launcher reaches the kernel
        sleeping = client.execute("import time; time.sleep(60)")
        time.sleep(1.0)
        start = time.perf_counter()
        manager.interrupt_kernel()
        reply = client.get_shell_msg(timeout=20)
        assert reply["parent_header"]["msg_id"] == sleeping
        assert reply["content"]["status"] == "error" and reply["content"]["ename"] == "KeyboardInterrupt"
        assert time.perf_counter() - start < 20
        while not (  # the interrupted cell's last message
            (message := client.get_iopub_msg(timeout=20))["msg_type"] == "status"
            and message["content"]["execution_state"] == "idle"
            and message["parent_header"].get("msg_id") == sleeping
        ):
            pass
        assert _run(client, "print(6 * 7)")["text"].strip() == "42", "the kernel did not survive the interrupt"
    finally:
        client.stop_channels()
        manager.shutdown_kernel(now=False)
    assert not manager.is_alive()
    _gone(kernel_pid)


def _gone(pid: int, within: float = 10.0) -> None:
    deadline = time.time() + within
    while time.time() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.1)
    pytest.fail(f"kernel {pid} still runs")


def test_a_killed_launcher_takes_its_kernel_with_it(server, tmp_path):
    manager, client = _start(tmp_path)
    try:
        kernel_pid = _facts(client)["pid"]
    finally:
        client.stop_channels()
    launcher = manager.provisioner.process
    os.kill(launcher.pid, signal.SIGKILL)  # it cannot forward that
    launcher.wait(timeout=10)
    _gone(kernel_pid)
    manager.cleanup_resources()


def test_another_environment_gets_an_ordinary_kernel(server, tmp_path):
    # changed since the server started: the preloaded libraries might have read it at import
    manager, client = _start(tmp_path, {**SERVER_ENV, "PIEZOAVC_FORK_TEST": "changed after the server"})
    try:
        facts = _facts(client)
        assert facts["pid"] == manager.provisioner.process.pid, "forked although the environment differs"
        assert facts["marker"] == "changed after the server"
        assert not facts["numpy_loaded"]
    finally:
        client.stop_channels()
        manager.shutdown_kernel(now=True)


def test_without_a_server_the_client_is_an_ordinary_kernel(server, tmp_path):
    # the kernel spec of the server, with a socket that nothing listens on
    manager, client = _start(tmp_path, {**SERVER_ENV, kernel_fork.SOCKET_ENV: str(tmp_path / "none.sock")})
    try:
        facts = _facts(client)
        assert facts["pid"] == manager.provisioner.process.pid
        assert not facts["numpy_loaded"]
        assert _run(client, "print(6 * 7)")["text"].strip() == "42"
    finally:
        client.stop_channels()
        manager.shutdown_kernel(now=True)


def test_the_context_restores_the_environment(server):
    # (inside the module's server: this one nests, and restores what that one set; it
    # imports one small module, so that its start is quick)
    before = {name: os.environ.get(name) for name in ("JUPYTER_PATH", kernel_fork.SOCKET_ENV)}
    with kernel_fork.fork_server(preload=("colorsys",)) as nested:
        assert os.environ[kernel_fork.SOCKET_ENV] != before[kernel_fork.SOCKET_ENV]
        assert os.environ["JUPYTER_PATH"].endswith(before["JUPYTER_PATH"])
        assert "colorsys" in nested.modules and "numpy" not in nested.modules
        process = nested.process
    assert {name: os.environ.get(name) for name in before} == before
    assert process.poll() is not None, "the server still runs after the context"


def test_the_preloaded_modules_hook_into_nothing_and_start_no_thread(server):
    """What must stay out of the server (it has no IPython at import time, and forks):
    what the module's server held when it began to fork."""
    assert set(kernel_fork.PRELOADED) <= server.modules
    assert server.threads == 1
    hooks = sorted(
        m
        for m in server.modules
        if m.split(".")[0] in ("piezoavc", "ipywidgets", "matplotlib_inline")
        or m in ("matplotlib.pyplot", "ipykernel.kernelapp")
    )
    assert hooks == []


def test_preload_must_be_module_names():
    for bad in ("numpy", ("numpy", ""), (3,)):
        with pytest.raises(ValueError, match="preload"):
            kernel_fork.fork_server(preload=bad)


@pytest.mark.parametrize(
    "theirs, different",
    [
        ({"A": "1", "JPY_PARENT_PID": "7", "JPY_SESSION_NAME": "x"}, []),
        ({"A": "2"}, ["A"]),
        ({}, ["A"]),
        ({"A": "1", "MPLBACKEND": "agg"}, ["MPLBACKEND"]),
    ],
)
def test_only_jupyter_clients_own_variables_may_differ(theirs, different):
    assert kernel_fork._differences({"A": "1"}, theirs) == different
