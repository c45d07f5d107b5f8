"""Where a slider move's time goes in JupyterLab: time stamps at every hop of each move.

``tests_browser/test_jupyterlab.py`` prints one figure, the time from a pointer move on the
gain slider of chapter 4's figure to the figure's new ``<img>`` ``src``. This benchmark
makes the same drag (20 moves 60 ms apart, the test's notebook and JupyterLab options) and
times each move on one clock (the wall clock; ``performance.timeOrigin + now()`` in the page):

- in the page (an init script): the pointer event, the slider's ``comm_msg`` on
  ``WebSocket.send``, every message's ``message`` event (the binary protocol
  ``v1.kernel.websocket.jupyter.org`` decoded for its header), the ``<img>``'s ``src``
  setter and the test's ``MutationObserver``;
- in the Jupyter server (a config file given with ``--config``, wrapping the methods of
  ``ZMQChannelsWebsocketConnection``): its receive of each websocket message and its
  forward of each kernel message;
- the kernel: its messages' ``date`` headers ("busy", the image, "idle").

Prints the median of every hop over the moves (with their count), the pointer-to-image
medians as the test prints them, the CPU time per move of every process (``/proc``:
Chromium's processes by type, the server, the kernel, Playwright's driver) and the load
average; asserts nothing. Run: ``.venv/bin/python benchmarks/bench_lab_hops.py [--rounds N]
[--trace trace.json]`` (``--trace``: a Chromium performance trace of the first drag, with
the hops as ``performance.mark``s). The server uses this environment's Jupyter
configuration (so ``piezoavc_jupyter``'s ``TCP_NODELAY`` if it is installed); its
instrumentation adds ~0.1 ms per message.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

from bench_live_redraw import test_strings

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
# The browser test's Chromium flags and notebook, read from its source (not copied).
CHROMIUM_ARGS = test_strings(("CHROMIUM_ARGS",), ROOT / "tests_browser" / "conftest.py")["CHROMIUM_ARGS"]
NOTEBOOK = test_strings(("NOTEBOOK",), ROOT / "tests_browser" / "test_jupyterlab.py")["NOTEBOOK"]

# Jupyter server configuration (a Python file): logs every kernel websocket message.
SERVER_HOOKS = r"""
import json, os, time
from jupyter_server.services.kernels.connection import channels
from jupyter_server.services.kernels.connection.base import deserialize_msg_from_ws_v1

_LOG = open(os.environ["PIEZOAVC_HOPS_LOG"], "a", buffering=1)
_C = channels.ZMQChannelsWebsocketConnection
_incoming, _outgoing = _C.handle_incoming_message, _C.handle_outgoing_message

def handle_incoming_message(self, ws_msg):
    t = time.time() * 1e3
    try:
        header = json.loads(deserialize_msg_from_ws_v1(ws_msg)[1][0])
    except Exception:
        header = {}
    _LOG.write(json.dumps({"ev": "srv_in", "t": t, "id": header.get("msg_id"), "proto": self.subprotocol}) + "\n")
    return _incoming(self, ws_msg)

def handle_outgoing_message(self, stream, msg_list):
    t = time.time() * 1e3
    result = _outgoing(self, stream, msg_list)
    try:
        _, parts = self.session.feed_identities(msg_list)
        header, parent = json.loads(parts[1]), json.loads(parts[2])
    except Exception:
        header, parent = {}, {}
    _LOG.write(json.dumps({"ev": "srv_out", "t": t, "type": header.get("msg_type"), "id": header.get("msg_id"),
                           "parent": parent.get("msg_id"), "date": header.get("date"),
                           "n": sum(len(x) for x in msg_list)}) + "\n")
    return result

_C.handle_incoming_message = handle_incoming_message
_C.handle_outgoing_message = handle_outgoing_message
"""

# The page's side (an init script, before JupyterLab's own scripts).
PAGE_HOOKS = r"""(() => {
  const now = () => performance.timeOrigin + performance.now();
  const mark = (name) => window.__mark && performance.mark(name);
  window.__hops = [];
  const text = new TextDecoder();
  function header(buf) {  // the v1 protocol: offsets, then channel, header, parent header, ...
    try {
      const view = new DataView(buf), n = Number(view.getBigUint64(0, true)), at = [];
      for (let i = 0; i < n; i++) at.push(Number(view.getBigUint64(8 * (i + 1), true)));
      const part = (i) => text.decode(new Uint8Array(buf, at[i], at[i + 1] - at[i]));
      const h = JSON.parse(part(1)), p = JSON.parse(part(2) || "{}");
      const state = h.msg_type === "status" ? (part(4).includes('"idle"') ? "idle" : "busy") : null;
      return {type: h.msg_type, id: h.msg_id, parent: p.msg_id, state, n: buf.byteLength};
    } catch (e) { return {}; }
  }
  const Native = window.WebSocket, send = Native.prototype.send;
  Native.prototype.send = function (data) {
    const t = now(), info = data instanceof ArrayBuffer ? header(data) : {};
    window.__hops.push({ev: "send", t, ...info}); mark("send " + info.type);
    return send.call(this, data);
  };
  window.WebSocket = function (...args) {
    const ws = new Native(...args);
    ws.addEventListener("message", (e) => {
      const t = now(), info = e.data instanceof ArrayBuffer ? header(e.data) : {};
      window.__hops.push({ev: "recv", t, ...info}); mark("recv " + info.type + " " + info.n);
    });
    return ws;
  };
  window.WebSocket.prototype = Native.prototype;
  for (const k of ["CONNECTING", "OPEN", "CLOSING", "CLOSED"]) window.WebSocket[k] = Native[k];
  const src = Object.getOwnPropertyDescriptor(HTMLImageElement.prototype, "src");
  Object.defineProperty(HTMLImageElement.prototype, "src", {
    get() { return src.get.call(this); },
    set(v) {
      if (this.closest && this.closest(".jp-OutputArea")) { window.__hops.push({ev: "src", t: now()}); mark("src"); }
      src.set.call(this, v);
    },
    configurable: true,
  });
  document.addEventListener("pointermove", (e) => window.__hops.push({ev: "pointer", t: performance.timeOrigin + e.timeStamp}), true);
})();"""

WATCH = """() => {
  const img = document.querySelector(".jp-OutputArea img");
  window.__images = []; window.__hops.length = 0;
  new MutationObserver(() => window.__images.push(performance.timeOrigin + performance.now()))
    .observe(img, {attributes: true, attributeFilter: ["src"]});
}"""

#: The hops printed, each (label, from, to): keys of :func:`_moves`'s records.
HOPS = [
    ("the test's time stamp -> the page's pointer event (Playwright)", "move", "pointer"),
    ("pointer event -> comm_msg sent (noUiSlider, ipywidgets, JupyterLab)", "pointer", "send"),
    ("sent -> the Jupyter server receives it", "send", "srv_in"),
    ("server -> the kernel's 'busy'", "srv_in", "busy_date"),
    ("kernel: 'busy' -> the image's message", "busy_date", "image_date"),
    ("kernel's image message -> the server forwards it", "image_date", "image_srv"),
    ("server's write -> the page's message event (image)", "image_srv", "image_recv"),
    ("message -> new src (JupyterLab, ipywidgets)", "image_recv", "src"),
    ("src -> MutationObserver (what the test times)", "src", "image"),
    ("pointer event -> new image", "pointer", "image"),
    ("the test's time stamp -> new image (the test's main figure)", "move", "image"),
    ("(server's write -> the page's message event, 'busy')", "busy_srv", "busy_recv"),
    ("(server's write -> the page's message event, 'idle')", "idle_srv", "idle_recv"),
]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _processes(root: int) -> list[int]:
    children: dict[int, list[int]] = {}
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(pid))
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo += children.get(pid, [])
    return out


def _cpu(pids) -> dict[int, tuple[str, float]]:
    """CPU seconds (user + sys) and a name of each process."""
    out = {}
    for pid in pids:
        try:
            fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
            command = open(f"/proc/{pid}/cmdline").read().replace("\0", " ")
        except OSError:
            continue
        if "ipykernel" in command:
            name = "kernel"
        elif "jupyter-lab" in command:
            name = "jupyter server"
        elif "chrom" in command:
            kind = command.split("--type=")[1].split()[0] if "--type=" in command else "browser"
            sub = (
                command.split("--utility-sub-type=")[1].split()[0].split(".")[-1]
                if "--utility-sub-type=" in command
                else ""
            )
            name = f"chromium {kind}" + (f" {sub}" if sub else "")
        elif "node" in command:
            name = "playwright driver"
        else:
            continue
        out[pid] = (name, (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK"))
    return out


def _date(text: str) -> float:
    return datetime.fromisoformat(text.replace("Z", "+00:00")).timestamp() * 1e3


def _moves(moves, images, hops, server) -> list[dict]:
    """One record per pointer move: the time of each hop of its round trip (ms, wall clock)."""
    pointers = [h["t"] for h in hops if h["ev"] == "pointer"]
    sends = [h for h in hops if h["ev"] == "send" and h.get("type") == "comm_msg"]
    received = {h["id"]: h["t"] for h in hops if h["ev"] == "recv" and h.get("id")}
    states = {h["id"]: h.get("state") for h in hops if h["ev"] == "recv" and h.get("id")}
    sources = [h["t"] for h in hops if h["ev"] == "src"]
    server_in = {e["id"]: e["t"] for e in server if e["ev"] == "srv_in"}
    records = []
    for move in moves:
        record = {"move": move}
        pointer = next((t for t in pointers if t > move), None)
        if pointer is None:
            continue
        record["pointer"] = pointer
        record["image"] = next((t for t in images if t > move), float("nan"))
        send = next((h for h in sends if h["t"] > pointer), None)
        if send is not None:
            record["send"] = send["t"]
            if send["id"] in server_in:
                record["srv_in"] = server_in[send["id"]]
            for event in (e for e in server if e["ev"] == "srv_out" and e["parent"] == send["id"]):
                if event["type"] == "status":
                    key = states.get(event["id"]) or "status"
                elif event["type"] == "comm_msg" and event["n"] > 10_000:
                    key = "image"
                else:
                    continue
                record.setdefault(f"{key}_date", _date(event["date"]))
                record.setdefault(f"{key}_srv", event["t"])
                if event["id"] in received:
                    record.setdefault(f"{key}_recv", received[event["id"]])
            if "image_recv" in record:
                record["src"] = next((t for t in sources if t >= record["image_recv"]), float("nan"))
        records.append(record)
    return records


def main(rounds: int = 1, trace: str | None = None) -> None:
    if rounds < 1:
        raise ValueError(f"rounds must be at least 1; got {rounds}")
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        raise SystemExit(f"Chromium not found at {CHROMIUM} (CHROMIUM=... sets it)")
    from playwright.sync_api import sync_playwright

    work = Path(tempfile.mkdtemp(prefix="piezoavc-hops-"))
    (work / "live.ipynb").write_text(json.dumps(NOTEBOOK), encoding="utf-8")
    (work / "hooks.py").write_text(SERVER_HOOKS, encoding="utf-8")
    log = work / "server.jsonl"
    port, token = _free_port(), "piezoavc-hops"
    env = {**os.environ, "PIEZOAVC_HOPS_LOG": str(log)}
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env.pop("PIEZOAVC_LIVE_BOOK_BUILD", None)
    command = [
        str(Path(sys.executable).with_name("jupyter")),
        "lab",
        "--no-browser",
        f"--port={port}",
        "--ServerApp.ip=127.0.0.1",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={work}",
        "--LabApp.news_url=",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        f"--config={work / 'hooks.py'}",
    ]
    if os.geteuid() == 0:
        command.append("--allow-root")
    server = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    records, cpu_lines = [], []
    try:
        for _ in range(180):
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.5)
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
            context = browser.new_context(viewport={"width": 1280, "height": 900})
            context.add_init_script(script=PAGE_HOOKS)
            page = context.new_page()
            page.goto(f"http://127.0.0.1:{port}/lab/tree/live.ipynb?token={token}")
            page.wait_for_selector(".jp-Notebook .jp-Cell .jp-InputArea-editor", timeout=90_000)
            page.wait_for_selector(".jp-StatusBar-TextItem:has-text('Idle')", timeout=90_000)
            page.click(".jp-Cell .jp-InputArea-editor")
            page.keyboard.press("Shift+Enter")
            page.wait_for_selector(".jp-OutputArea img", timeout=120_000)
            page.wait_for_selector(".jp-OutputArea .noUi-handle", timeout=30_000)
            page.wait_for_timeout(1000)
            cdp = context.new_cdp_session(page) if trace else None
            for index in range(rounds):
                page.evaluate(WATCH)
                box = page.locator(".jp-OutputArea .noUi-handle").first.bounding_box()
                x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
                if trace and index == 0:
                    page.evaluate("window.__mark = true")
                    categories = ["devtools.timeline", "disabled-by-default-devtools.timeline", "v8.execute"]
                    categories += ["blink.user_timing", "toplevel", "latencyInfo", "input"]
                    cdp.send(
                        "Tracing.start",
                        {"traceConfig": {"includedCategories": categories}, "transferMode": "ReturnAsStream"},
                    )
                pids = [p for p in _processes(os.getpid()) if p != os.getpid()] + _processes(server.pid)
                before = _cpu(pids)
                page.mouse.move(x, y)
                page.mouse.down()
                moves = []
                sign = 1 if index % 2 == 0 else -1  # back and forth
                for dx in range(8, 168, 8):
                    moves.append(page.evaluate("performance.timeOrigin + performance.now()"))
                    page.mouse.move(x + sign * dx, y)
                    page.wait_for_timeout(60)
                page.mouse.up()
                page.wait_for_timeout(1500)
                after = _cpu(pids)
                per: dict[str, float] = {}
                for pid, (name, seconds) in after.items():
                    if pid in before:
                        per[name] = per.get(name, 0.0) + seconds - before[pid][1]
                cpu_lines.append(
                    ", ".join(
                        f"{name} {1e3 * seconds / len(moves):.1f}" for name, seconds in sorted(per.items()) if seconds
                    )
                )
                if trace and index == 0:
                    page.evaluate("window.__mark = false")
                    done: dict = {}
                    cdp.on("Tracing.tracingComplete", lambda event: done.update(event))
                    cdp.send("Tracing.end")
                    while not done:
                        page.wait_for_timeout(100)
                    chunks = []
                    while True:
                        chunk = cdp.send("IO.read", {"handle": done["stream"], "size": 1 << 20})
                        chunks.append(chunk["data"])
                        if chunk.get("eof"):
                            break
                    Path(trace).write_text("".join(chunks), encoding="utf-8")
                images, hops = page.evaluate("window.__images"), page.evaluate("window.__hops")
                server_log = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
                records += _moves(moves, images, hops, server_log)
            browser.close()
        protocols = {e.get("proto") for e in server_log if e["ev"] == "srv_in"}
    finally:
        server.terminate()
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()
        shutil.rmtree(work, ignore_errors=True)

    print(f"{len(records)} pointer moves in {rounds} drag(s); websocket protocol {', '.join(map(str, protocols))}")
    for label, start, end in HOPS:
        values = [r[end] - r[start] for r in records if start in r and end in r]
        values = [v for v in values if v == v]
        if values:
            print(f"  {label:68s} median {statistics.median(values):6.1f} ms (n={len(values)})")
    for index, line in enumerate(cpu_lines):
        print(f"CPU per move (ms), drag {index + 1}: {line}")
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=1, help="drags of 20 moves (default 1)")
    parser.add_argument("--trace", help="write a Chromium performance trace of the first drag here")
    arguments = parser.parse_args()
    main(arguments.rounds, arguments.trace)
