"""A slider move through a real IPython kernel: the widget message in, the image message out.

``tests_browser/test_jupyterlab.py`` times a move in JupyterLab from the pointer to the new
image: Chromium, the Jupyter server and the kernel together, on a shared machine mostly
the time spent waiting for a core. This benchmark times the kernel's part alone, as the
page sees it: an ipykernel (started with jupyter_client, as the server starts one) shows
``live.explore(figure)``; the client sends the ``comm_msg`` that ipywidgets' front end
sends for a slider value (``method: update``) and waits for the ``comm_msg`` that carries
the new image, then for the kernel's ``idle`` (which ipywidgets' front end waits for
before it sends the next value). The values jump across the slider's range (the worst
case for the encoder's cached bands; a drag moves less).

Prints the medians and 10th/90th percentiles of both times, and the kernel's CPU time per
move, per thread (``/proc``: the main thread runs the widgets' handlers, another the
IOPub socket): on a busy machine the CPU time is the figure to compare. Asserts nothing.

Run: ``.venv/bin/python benchmarks/bench_kernel_roundtrip.py [FIGURE] [--moves N]``
(FIGURE: a function of ``piezoavc.live``, ``active_figure`` by default).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from jupyter_client.manager import start_new_kernel

SETUP = """\
from piezoavc import live
kernel_figure = live.explore(live.{figure}())
slider = [w for w in kernel_figure.widget().children if hasattr(w, "min")][0]
print(slider.model_id, kernel_figure._image.model_id, slider.min, slider.max)
"""


def _thread_cpu(pid: int) -> dict[str, float]:
    """CPU time (s) of each thread of process ``pid``, by ``name:tid``."""
    ticks = os.sysconf("SC_CLK_TCK")
    out = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            stat = open(f"/proc/{pid}/task/{tid}/stat").read()
        except OSError:
            continue
        name = stat[stat.index("(") + 1 : stat.rindex(")")]
        fields = stat.rsplit(")", 1)[1].split()
        out[f"{name}:{tid}"] = (int(fields[11]) + int(fields[12])) / ticks
    return out


def _run(client, code: str) -> str:
    """Execute ``code`` in the kernel; its printed text."""
    client.execute(code)
    text = ""
    while True:
        message = client.get_iopub_msg(timeout=180)
        kind, content = message["msg_type"], message["content"]
        if kind == "stream":
            text += content["text"]
        elif kind == "error":
            raise RuntimeError("\n".join(content["traceback"]))
        elif kind == "status" and content["execution_state"] == "idle":
            if message["parent_header"].get("msg_type") == "execute_request":
                return text


def main(figure: str = "active_figure", moves: int = 100) -> None:
    if moves < 10:
        raise ValueError(f"moves must be at least 10; got {moves}")
    manager, client = start_new_kernel(kernel_name="python3")
    try:
        slider_id, image_id, low, high = _run(client, SETUP.format(figure=figure)).split()
        low, high = float(low), float(high)
        pid = manager.provisioner.process.pid
        to_image, to_idle = [], []
        before = _thread_cpu(pid)
        for index in range(moves):
            value = low + (high - low) * ((0.37 * index) % 1.0)
            state = {"method": "update", "state": {"value": value}, "buffer_paths": []}
            message = client.session.msg("comm_msg", {"comm_id": slider_id, "data": state})
            start = time.perf_counter()
            client.shell_channel.send(message)
            image = None
            while True:
                reply = client.get_iopub_msg(timeout=30)
                if image is None and reply["msg_type"] == "comm_msg" and reply["content"]["comm_id"] == image_id:
                    image = time.perf_counter() - start
                if (
                    reply["msg_type"] == "status"
                    and reply["content"]["execution_state"] == "idle"
                    and reply["parent_header"].get("msg_id") == message["header"]["msg_id"]
                ):
                    to_idle.append(1e3 * (time.perf_counter() - start))
                    break
            if image is None:
                raise RuntimeError(f"no image for the value {value} of the slider")
            to_image.append(1e3 * image)
            time.sleep(0.03)  # a drag's pace: the kernel idles between moves
        after = _thread_cpu(pid)
    finally:
        client.stop_channels()
        manager.shutdown_kernel(now=True)

    def spread(values):
        ordered = sorted(values)
        return (
            f"median {statistics.median(ordered):5.1f} ms "
            f"(p10 {ordered[len(ordered) // 10]:5.1f}, p90 {ordered[9 * len(ordered) // 10]:5.1f})"
        )

    per_thread = {name: 1e3 * (after[name] - before.get(name, 0.0)) / moves for name in after}
    busy = {name: round(ms, 2) for name, ms in sorted(per_thread.items(), key=lambda kv: -kv[1]) if ms > 0}
    print(f"{figure}, {moves} moves: comm_msg to image {spread(to_image)}; to idle {spread(to_idle)}")
    print(f"kernel CPU per move {sum(per_thread.values()):.1f} ms, by thread: {busy}")
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figure", nargs="?", default="active_figure")
    parser.add_argument("--moves", type=int, default=100)
    arguments = parser.parse_args()
    main(arguments.figure, arguments.moves)
