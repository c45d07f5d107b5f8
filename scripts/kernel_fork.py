"""Notebook kernels forked from one process that has imported their libraries (``make book``).

Each of the book's notebooks runs in a kernel of its own, and each kernel spends about
three seconds of CPU importing the same libraries (NumPy, SciPy, SymPy, matplotlib,
Bokeh, ipywidgets, IPython and ipykernel) before its first cell: some forty seconds of
the two cores for the fourteen notebooks. Here one *fork server* imports those libraries
once; a kernel is a fork of it, which then starts ipykernel exactly as
``python -m ipykernel_launcher -f CONNECTION_FILE`` does, in the notebook's folder and
environment, with the launcher's standard streams. piezoavc itself and everything a
notebook imports besides are imported by the kernel, as before.

Two parts, one file:

* the server, ``python scripts/kernel_fork.py --serve SOCKET MODULE...`` (started and
  stopped by :func:`fork_server`, in ``scripts/execute_book.py``): imports the modules
  given (:data:`PRELOADED`), listens
  on a Unix socket, forks a kernel for each request, tells the requester when its
  kernel ends, and kills the kernel if the requester goes away first;
* the client, ``python scripts/kernel_fork.py -f CONNECTION_FILE``: the command of the
  ``python3`` kernel spec that :func:`fork_server` puts first on ``JUPYTER_PATH``, so
  that jupyter_client (nbclient, myst-nb, jupyter-cache) starts it as the kernel. It asks
  the server for a kernel, forwards the signals it is sent (an interrupt, a terminate)
  to it and exits with the kernel's status: to jupyter_client it is the kernel.

Nothing is forked that would differ from a fresh kernel: the server refuses a request
whose environment differs from its own in anything but jupyter_client's own variables
(``JPY_*``), since the preloaded libraries read theirs at import; the client then, like
every client that finds no server (``PIEZOAVC_KERNEL_FORKSERVER`` unset, the socket
gone, an error), replaces itself with the ordinary ``python -m ipykernel_launcher``.
The server holds no thread and no ZeroMQ context when it forks (imports only).
"""

from __future__ import annotations

import json
import os
import select
import signal
import socket
import sys

#: The environment variable that gives the client the server's socket.
SOCKET_ENV = "PIEZOAVC_KERNEL_FORKSERVER"
#: What the server imports before it forks: the libraries every chapter's kernel imports
#: and ipykernel's modules, never piezoavc; none that hooks itself into a running IPython
#: at import (``matplotlib.pyplot`` and its inline backend, ipywidgets: in the server
#: there is none, so the kernel imports them), nor ``ipykernel.kernelapp``, which reads
#: jupyter_client's variables (:data:`KERNEL_ONLY`) at import.
PRELOADED = (
    "numpy",
    "scipy.linalg",
    "scipy.optimize",
    "scipy.integrate",
    "scipy.signal",
    "scipy.sparse",
    "sympy",
    "matplotlib",
    "matplotlib.figure",
    "bokeh.models",
    "bokeh.embed",
    "IPython",
    "jupyter_client",
    "ipykernel.ipkernel",
    "ipykernel.zmqshell",
    "ipykernel.iostream",
    "ipykernel.heartbeat",
    "ipykernel.parentpoller",
)
#: Variables a kernel's environment may have that the server's has not (or otherwise):
#: jupyter_client's own, which only the kernel reads, at its start.
KERNEL_ONLY = ("JPY_",)
#: The ordinary kernel command (ipykernel's kernel spec), which the client falls back to;
#: jupyter_client runs a spec's ``python`` as its own interpreter, which started this client.
LAUNCHER = ("-m", "ipykernel_launcher")


def _differences(ours: dict, theirs: dict) -> list[str]:
    """Names of the variables whose values differ, besides jupyter_client's own."""
    names = set(ours) | set(theirs)
    return sorted(n for n in names if not n.startswith(KERNEL_ONLY) and ours.get(n) != theirs.get(n))


# ------------------------------------------------------------------------ the server
def _kernel(request: dict, fds: list[int], listener: socket.socket, connections) -> None:
    """In the forked child: become ``python -m ipykernel_launcher ARGS`` and never return."""
    code = 1
    try:
        listener.close()
        for connection in connections:
            connection.close()
        os.setsid()  # as jupyter_client starts a kernel: a session of its own
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
            os.close(fd)
        for number in (signal.SIGINT, signal.SIGTERM, signal.SIGCHLD, signal.SIGPIPE):
            signal.signal(number, signal.default_int_handler if number == signal.SIGINT else signal.SIG_DFL)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        sys.path[0] = request["cwd"]  # what `python -m` puts first
        sys.argv = [request["argv0"], *request["args"]]
        import runpy

        try:
            runpy.run_module("ipykernel_launcher", run_name="__main__", alter_sys=True)
            code = 0
        except SystemExit as exit_:
            code = exit_.code if isinstance(exit_.code, int) else (0 if exit_.code is None else 1)
        import atexit

        atexit._run_exitfuncs()
    except BaseException:  # the traceback on the kernel's stderr, as a failed start shows it
        import traceback

        traceback.print_exc()
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except Exception:
                pass
        os._exit(code)


def serve(path: str, preload: tuple[str, ...] = PRELOADED) -> int:
    """Import ``preload``, then fork a kernel for each request on the socket ``path``.

    Says ``ready`` on its standard output once the imports are done, with what it holds
    then (its threads, every imported module's name: JSON on the same line)."""
    import importlib
    import threading

    ours, parent = dict(os.environ), os.getppid()
    # a terminate (fork_server's exit) ends the loop below: the kernels still running go too
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    # ipykernel sets this at its start when unset; matplotlib reads it at import
    os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    for name in preload:
        importlib.import_module(name)
    os.environ.clear()
    os.environ.update(ours)
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(path)
    listener.listen(16)
    holds = {"threads": threading.active_count(), "modules": sorted(sys.modules)}
    print("ready", json.dumps(holds), flush=True)  # read by fork_server(): the libraries are imported
    kernels: dict[socket.socket, int] = {}  # connection -> its kernel's pid
    try:
        while os.getppid() == parent:  # the one that started the server is gone: stop
            readable, _, _ = select.select([listener, *kernels], [], [], 0.05)
            for ready in readable:
                if ready is listener:
                    connection, _ = listener.accept()
                    _fork(connection, ours, listener, kernels)
                else:  # the client went away (killed): its kernel goes with it
                    _kill(kernels.pop(ready))
                    ready.close()
            _reap(kernels)
    finally:
        for connection, pid in kernels.items():
            _kill(pid)
            connection.close()
        listener.close()
    return 0


def _fork(connection: socket.socket, ours: dict, listener: socket.socket, kernels: dict) -> None:
    message, fds, _, _ = socket.recv_fds(connection, 1 << 20, 3)
    request = json.loads(message)
    different = _differences(ours, request["env"])
    if different or len(fds) != 3:
        for fd in fds:
            os.close(fd)
        reason = f"environment differs in {different}" if different else "three streams expected"
        connection.sendall(json.dumps({"refused": reason}).encode() + b"\n")
        connection.close()
        return
    pid = os.fork()
    if pid == 0:
        _kernel(request, fds, listener, [*kernels, connection])
    for fd in fds:
        os.close(fd)
    connection.sendall(json.dumps({"pid": pid}).encode() + b"\n")
    kernels[connection] = pid


def _kill(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    except (ProcessLookupError, ChildProcessError):
        pass


def _reap(kernels: dict) -> None:
    """Tell the client of each kernel that has ended its exit status."""
    for connection, pid in list(kernels.items()):
        try:
            done, status = os.waitpid(pid, os.WNOHANG)
        except ChildProcessError:
            done, status = pid, 0
        if done:
            try:
                connection.sendall(json.dumps({"exit": os.waitstatus_to_exitcode(status)}).encode() + b"\n")
            except OSError:
                pass
            connection.close()
            del kernels[connection]


# ------------------------------------------------------------------------ the client
def _ordinary_kernel(args: list[str]) -> None:
    os.execv(sys.executable, [sys.executable, *LAUNCHER, *args])


def client(args: list[str]) -> int:
    """Be the kernel that jupyter_client started: a forked one if the server gives one."""
    path = os.environ.get(SOCKET_ENV)
    if not path:
        _ordinary_kernel(args)
    try:
        connection = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        connection.connect(path)
        request = {"cwd": os.getcwd(), "env": dict(os.environ), "argv0": "ipykernel_launcher", "args": args}
        socket.send_fds(connection, [json.dumps(request).encode()], [0, 1, 2])
        lines = connection.makefile()
        reply = json.loads(lines.readline() or "{}")
    except (OSError, ValueError):
        reply = {}
    if "pid" not in reply:
        if "refused" in reply:
            print(f"kernel_fork: an ordinary kernel ({reply['refused']})", file=sys.stderr)
        _ordinary_kernel(args)
    pid = reply["pid"]

    def forward(number, _frame):
        try:
            os.kill(pid, number)
        except ProcessLookupError:
            pass

    for number in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT, signal.SIGUSR1, signal.SIGUSR2):
        signal.signal(number, forward)
    line = lines.readline()  # (PEP 475: a forwarded signal does not interrupt it)
    exit_code = json.loads(line).get("exit", 1) if line else 1
    return exit_code if exit_code >= 0 else 128 - exit_code


# ---------------------------------------------------------- for scripts/execute_book.py
class fork_server:
    """``with fork_server():`` a fork server running (its socket and kernel spec in a
    temporary folder), and this process's environment set so that the kernels jupyter_client starts from it (or
    from its children) are forked: ``JUPYTER_PATH`` first gives the ``python3`` kernel
    spec whose command is the client, and :data:`SOCKET_ENV` the socket. Restores the
    environment and stops the server on exit. If the server does not start, says so and
    leaves the environment as it was (ordinary kernels).

    ``preload``: the modules the server imports (:data:`PRELOADED`). Once started,
    :attr:`threads` and :attr:`modules` are what the server held when it began to fork
    (its thread count, the names of its imported modules)."""

    def __init__(self, preload: tuple[str, ...] = PRELOADED):
        if isinstance(preload, str) or not all(isinstance(name, str) and name for name in preload):
            raise ValueError(f"preload must be a sequence of module names; got {preload!r}")
        self.preload = tuple(preload)
        self.folder = None
        self.process = None
        self.threads: int | None = None
        self.modules: frozenset[str] = frozenset()
        self.saved: dict[str, str | None] = {}

    def __enter__(self):
        import subprocess
        import tempfile
        from pathlib import Path

        from jupyter_client.kernelspec import KernelSpecManager

        # (a short path: a Unix socket's is limited to about a hundred characters)
        self.folder = tempfile.TemporaryDirectory(prefix="piezoavc-kernels-")
        folder = Path(self.folder.name)
        path = folder / "kernel-fork.sock"
        spec = KernelSpecManager().get_kernel_spec("python3").to_dict()
        spec["argv"] = ["python", str(os.path.abspath(__file__)), "-f", "{connection_file}"]
        spec_dir = folder / "jupyter" / "kernels" / "python3"
        spec_dir.mkdir(parents=True, exist_ok=True)
        (spec_dir / "kernel.json").write_text(json.dumps(spec, indent=1), encoding="utf-8")
        jupyter_path = os.environ.get("JUPYTER_PATH")
        self.saved = {"JUPYTER_PATH": jupyter_path, SOCKET_ENV: os.environ.get(SOCKET_ENV)}
        os.environ["JUPYTER_PATH"] = os.pathsep.join(filter(None, [str(folder / "jupyter"), jupyter_path]))
        os.environ[SOCKET_ENV] = str(path)
        # The server's environment is the kernels': set before it starts, and given as
        # Python's os.environ (which jupyter_client gives its kernels), not the C library's,
        # which readline, once imported, extends with LINES and COLUMNS.
        self.process = subprocess.Popen(
            [sys.executable, os.path.abspath(__file__), "--serve", str(path), *self.preload],
            stdout=subprocess.PIPE,
            text=True,
            env=dict(os.environ),
        )
        said, _, holds = self.process.stdout.readline().strip().partition(" ")
        if said == "ready":
            holds = json.loads(holds)
            self.threads, self.modules = holds["threads"], frozenset(holds["modules"])
        else:
            print("kernel_fork: the fork server did not start: ordinary kernels", file=sys.stderr)
            self.process.wait()
            self.process = None
            self._restore()
        return self

    def _restore(self) -> None:
        for name, value in self.saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
        self.saved = {}

    def __exit__(self, *exc):
        self._restore()
        if self.process is not None:
            self.process.terminate()
            self.process.wait(timeout=30)
        self.folder.cleanup()
        return False


if __name__ == "__main__":
    if sys.argv[1:2] == ["--serve"]:
        sys.exit(serve(sys.argv[2], tuple(sys.argv[3:])))
    sys.exit(client(sys.argv[1:]))
