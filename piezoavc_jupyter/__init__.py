"""A Jupyter server extension shipped with piezoavc: kernel websockets send at once (TCP_NODELAY).

A slider move of a live figure (``piezoavc.live.explore`` in JupyterLab) is answered by the
kernel with "busy", the new image, the read-out's and the limit badge's updates and "idle",
within a few milliseconds. The Jupyter server writes each of them to the page's websocket
as it comes; tornado leaves Nagle's algorithm on for a websocket unless the handler calls
``set_nodelay(True)``, which the Jupyter server does not. So the image, written while the
segment of "busy" is not yet acknowledged, waits in the server's socket until the browser
acknowledges it, and the browser delays its acknowledgement (Linux: up to 40 ms): measured
in JupyterLab's slider test (``benchmarks/bench_lab_hops.py``), the image reached the page
2-38 ms after the server wrote it, over 25 ms in a third of the moves (medians
10.5 and 17.8 ms in two runs at load 4-7), 2.9 and 7.7 ms with this extension (see
``jupyter-config/README.md``).

The extension is enabled by ``jupyter-config/jupyter_server_config.d/piezoavc.json``
(installed into the environment's ``etc/jupyter`` by a wheel or ``make venv``). It replaces
the server's kernel websocket connection class (whichever is configured: the ZMQ one, or
the gateway's) by a subclass that turns Nagle's algorithm off on the websocket when it
connects; nothing else changes. It is a module of its own, not of ``piezoavc``, so that
loading it does not import the package (NumPy, SciPy) into every Jupyter server.
"""

from __future__ import annotations

__all__ = ["nodelay_connection_class"]

_MARK = "_piezoavc_nodelay"


def _jupyter_server_extension_points():
    return [{"module": "piezoavc_jupyter"}]


def nodelay_connection_class(base: type) -> type:
    """``base`` (a kernel websocket connection class) whose websocket sends each message at once.

    The subclass's ``connect`` sets ``TCP_NODELAY`` on the websocket's socket (tornado's
    ``WebSocketHandler.set_nodelay``) and then connects as ``base`` does. A class made by
    this function is returned as it is.
    """
    if not isinstance(base, type):
        raise ValueError(f"base must be a kernel websocket connection class; got {base!r}")
    if getattr(base, _MARK, False):
        return base

    def connect(self):
        handler = self.websocket_handler
        if getattr(handler, "ws_connection", None) is not None:
            handler.set_nodelay(True)
        return super(cls, self).connect()

    cls = type(
        f"NoDelay{base.__name__}",
        (base,),
        {"connect": connect, _MARK: True, "__module__": __name__, "__doc__": nodelay_connection_class.__doc__},
    )
    return cls


def _load_jupyter_server_extension(serverapp) -> None:
    settings = serverapp.web_app.settings
    base = settings.get("kernel_websocket_connection_class") or serverapp.kernel_websocket_connection_class
    settings["kernel_websocket_connection_class"] = nodelay_connection_class(base)
    serverapp.log.info("piezoavc_jupyter: kernel websockets send each message at once (TCP_NODELAY)")
