"""The Jupyter server extension shipped with the package (``piezoavc_jupyter``, ``jupyter-config/``).

The Jupyter server leaves Nagle's algorithm on for a kernel's websocket (tornado's default):
a message written while the one before it is not yet acknowledged waits for the browser's
delayed acknowledgement (up to 40 ms on Linux). A slider move's image comes a few
milliseconds after the kernel's "busy": held that way, it reached the page up to 38 ms
after the server wrote it (over 25 ms in a third of the moves). The extension sets ``TCP_NODELAY`` on every kernel
websocket when it connects.
"""

import asyncio
import json
import socket
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "jupyter-config" / "jupyter_server_config.d" / "piezoavc.json"
INSTALLED = Path(sys.prefix) / "etc" / "jupyter" / "jupyter_server_config.d" / "piezoavc.json"

pytest.importorskip("jupyter_server")
tornado_websocket = pytest.importorskip("tornado.websocket")

import piezoavc_jupyter  # noqa: E402


def test_the_shipped_configuration_enables_the_extension():
    config = json.loads(SHIPPED.read_text(encoding="utf-8"))
    assert config == {"ServerApp": {"jpserver_extensions": {"piezoavc_jupyter": True}}}
    assert piezoavc_jupyter._jupyter_server_extension_points() == [{"module": "piezoavc_jupyter"}]


def test_a_wheel_installs_the_configuration_and_the_module():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    data_files = project["tool"]["setuptools"]["data-files"]
    assert data_files["etc/jupyter/jupyter_server_config.d"] == [SHIPPED.relative_to(ROOT).as_posix()]
    # a top-level package of the distribution, found by setuptools' package search
    from setuptools import find_packages

    assert "piezoavc_jupyter" in find_packages(
        str(ROOT), include=project["tool"]["setuptools"]["packages"]["find"]["include"]
    )


def test_loading_the_extension_does_not_import_the_package():
    # a Jupyter server imports the extension at start: NumPy and SciPy stay out of it
    import subprocess

    code = "import sys, piezoavc_jupyter; print('piezoavc' in sys.modules, 'numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.split() == ["False", "False"]


class _Handler:
    """A websocket handler's stand-in: records ``set_nodelay``."""

    def __init__(self, connected=True):
        self.ws_connection = object() if connected else None
        self.calls = []

    def set_nodelay(self, value):
        self.calls.append(("set_nodelay", value))


class _Connection:
    def __init__(self, handler):
        self.websocket_handler = handler

    def connect(self):
        self.websocket_handler.calls.append(("connect",))
        return "connected"


def test_the_connection_turns_nagle_off_before_it_connects():
    cls = piezoavc_jupyter.nodelay_connection_class(_Connection)
    assert issubclass(cls, _Connection) and cls is not _Connection
    assert piezoavc_jupyter.nodelay_connection_class(cls) is cls  # not wrapped twice
    handler = _Handler()
    assert cls(handler).connect() == "connected"
    assert handler.calls == [("set_nodelay", True), ("connect",)]
    closed = _Handler(connected=False)  # no websocket (yet): nothing to set
    cls(closed).connect()
    assert closed.calls == [("connect",)]
    with pytest.raises(ValueError, match="base"):
        piezoavc_jupyter.nodelay_connection_class("ZMQChannelsWebsocketConnection")


def test_the_extension_wraps_the_configured_connection_class():
    from types import SimpleNamespace

    from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection

    settings = {"kernel_websocket_connection_class": ZMQChannelsWebsocketConnection}
    app = SimpleNamespace(
        kernel_websocket_connection_class=ZMQChannelsWebsocketConnection,
        web_app=SimpleNamespace(settings=settings),
        log=SimpleNamespace(info=lambda *args: None),
    )
    piezoavc_jupyter._load_jupyter_server_extension(app)
    cls = settings["kernel_websocket_connection_class"]
    assert issubclass(cls, ZMQChannelsWebsocketConnection) and cls is not ZMQChannelsWebsocketConnection
    # what the server's shutdown closes: the base class's set of open sockets, shared
    assert cls._open_sockets is ZMQChannelsWebsocketConnection._open_sockets


def test_a_real_websocket_gets_tcp_nodelay():
    """Over a real localhost websocket (tornado, as the Jupyter server serves it): a
    connection of the extension's class has ``TCP_NODELAY`` on the server's socket, one of
    the plain class has not (tornado's default, the Jupyter server's before)."""
    import tornado.web

    async def nodelay_of(connection_class) -> int:
        result = asyncio.get_running_loop().create_future()

        class Handler(tornado_websocket.WebSocketHandler):
            async def open(self):
                self.connection = connection_class(self)
                self.connection.connect()
                stream = self.ws_connection.stream
                result.set_result(stream.socket.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY))

        app = tornado.web.Application([("/ws", Handler)])
        server = app.listen(0, address="127.0.0.1")
        port = next(iter(server._sockets.values())).getsockname()[1]
        client = await tornado_websocket.websocket_connect(f"ws://127.0.0.1:{port}/ws")
        try:
            return await asyncio.wait_for(result, 10)
        finally:
            client.close()
            server.stop()

    class Plain:
        def __init__(self, handler):
            self.websocket_handler = handler

        def connect(self):
            return None

    assert asyncio.run(nodelay_of(Plain)) == 0
    assert asyncio.run(nodelay_of(piezoavc_jupyter.nodelay_connection_class(Plain))) != 0


def test_a_jupyter_server_of_this_environment_loads_the_extension(tmp_path):
    """`make venv` copies the configuration into the venv (setuptools' editable install
    leaves data files out); a Jupyter server initialised from the environment's config
    folders then uses the extension's connection class for kernel websockets."""
    if not INSTALLED.is_file():
        pytest.skip(f"not installed in this environment: {INSTALLED} (run `make venv`)")
    assert INSTALLED.read_bytes() == SHIPPED.read_bytes()
    import subprocess

    code = (
        "import sys\n"
        "from jupyter_server.serverapp import ServerApp\n"
        "app = ServerApp()\n"
        "app.initialize(argv=['--port=0', '--no-browser', '--ServerApp.root_dir=' + sys.argv[1],"
        ' \'--ServerApp.jpserver_extensions={"jupyterlab": False, "jupyter_lsp": False, '
        '"notebook_shim": False, "jupyter_server_terminals": False}\'])\n'
        "cls = app.web_app.settings['kernel_websocket_connection_class']\n"
        "print(cls.__module__, cls.__name__, [b.__name__ for b in cls.__mro__[1:2]])\n"
    )
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[:2] == ["piezoavc_jupyter", "NoDelayZMQChannelsWebsocketConnection"], out.stdout
