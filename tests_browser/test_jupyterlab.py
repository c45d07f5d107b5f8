"""The kernel renderer in a real JupyterLab: the ipywidgets sliders drive the figure.

A JupyterLab server of the venv runs on a free localhost port with a throw-away
notebook that shows one live figure (``live.explore``, the kernel path); Chromium opens
it, runs the cell, drags the gain slider and waits for the image to change. The time
from each pointer move to the next new image is measured in the page and printed (not
asserted: wall-clock bounds fail on a busy machine); the bar is 50 ms kernel-side
(``benchmarks/bench_sliders.py``).
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from conftest import TIMINGS

NOTEBOOK = {
    "cells": [
        {
            "cell_type": "code",
            "execution_count": None,
            "id": "live",
            "metadata": {},
            "outputs": [],
            "source": ["from piezoavc import live\n", "kernel_figure = live.explore(live.active_figure())"],
        }
    ],
    "metadata": {"kernelspec": {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}},
    "nbformat": 4,
    "nbformat_minor": 5,
}
# Records when the figure's <img> gets a new image (performance.now(), in the page), and
# the time stamp of every pointer event the page receives (the browser's time of the input,
# on the same clock): the pointer moves are timed from the test's side, before Playwright
# sends them (the main figure), and from the page's side (printed beside it).
WATCH = """() => {
  const img = document.querySelector(".jp-OutputArea img");
  window.__images = [];
  window.__pointer = [];
  new MutationObserver(() => window.__images.push(performance.now()))
    .observe(img, {attributes: true, attributeFilter: ["src"]});
  document.addEventListener("pointermove", (e) => window.__pointer.push(e.timeStamp), true);
  return img.getAttribute("src").length;
}"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


#: The JupyterLab server of the session: started by :func:`start` as soon as the test is
#: collected and nothing runs beside the session any more (``conftest.lab_start_due``;
#: the test runs last), so that its 20 s start overlaps with the page checks.
SERVER: dict = {}


def start() -> None:
    """Start JupyterLab on a free port with the throw-away notebook (once per session)."""
    if SERVER:
        return
    root = Path(tempfile.mkdtemp(prefix="piezoavc-lab-"))
    (root / "live.ipynb").write_text(json.dumps(NOTEBOOK), encoding="utf-8")
    port, token = _free_port(), "piezoavc-test"
    jupyter = Path(sys.executable).with_name("jupyter")
    command = [
        str(jupyter),
        "lab",
        "--no-browser",
        f"--port={port}",
        "--ServerApp.ip=127.0.0.1",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={root}",
        "--LabApp.news_url=",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
    ]
    if os.geteuid() == 0:
        command.append("--allow-root")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    env.pop("PIEZOAVC_LIVE_BOOK_BUILD", None)
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    SERVER.update(process=process, root=root, port=port, token=token)


def stop() -> None:
    """Stop the server (if started) and remove its folder."""
    process = SERVER.pop("process", None)
    if process is not None:
        process.terminate()
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
        shutil.rmtree(SERVER.pop("root"), ignore_errors=True)
    SERVER.clear()


def wait_until_up(timeout: float = 90) -> None:
    """Wait until the server started by :func:`start` accepts connections."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        if SERVER["process"].poll() is not None:
            pytest.fail(f"JupyterLab exited with status {SERVER['process'].returncode}")
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", SERVER["port"])) == 0:
                return
        time.sleep(0.5)
    pytest.fail(f"JupyterLab did not start within {timeout:g} s")


@pytest.fixture(scope="module")
def lab():
    start()
    try:
        wait_until_up()
        yield f"http://127.0.0.1:{SERVER['port']}/lab/tree/live.ipynb?token={SERVER['token']}"
    finally:
        stop()


@pytest.mark.quiet
def test_ipywidgets_sliders_drive_the_figure_in_jupyterlab(browser, lab):
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    errors, missing = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("response", lambda r: missing.append(r.url) if r.status == 404 else None)
    try:
        page.goto(lab)
        page.wait_for_selector(".jp-Notebook .jp-Cell .jp-InputArea-editor", timeout=90_000)
        # the kernel must be connected before the cell is run, or the run request is lost
        page.wait_for_selector(".jp-StatusBar-TextItem:has-text('Idle')", timeout=90_000)
        page.click(".jp-Cell .jp-InputArea-editor")
        page.keyboard.press("Shift+Enter")
        page.wait_for_selector(".jp-OutputArea img", timeout=120_000)
        page.wait_for_selector(".jp-OutputArea .noUi-handle", timeout=30_000)
        page.evaluate(WATCH)
        before = page.locator(".jp-OutputArea img").first.get_attribute("src")
        handle = page.locator(".jp-OutputArea .noUi-handle").first.bounding_box()
        x, y = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        moves = []
        for dx in range(8, 168, 8):
            moves.append(page.evaluate("performance.now()"))
            page.mouse.move(x + dx, y)
            page.wait_for_timeout(60)
        page.mouse.up()
        page.wait_for_timeout(1500)
        images = page.evaluate("window.__images")
        pointer = page.evaluate("window.__pointer")
        after = page.locator(".jp-OutputArea img").first.get_attribute("src")
        texts = page.locator(".jp-OutputArea .widget-html-content").all_inner_texts()
    finally:
        context.close()
    assert after != before, "dragging the gain slider did not change the image"
    assert len(images) >= 3, f"only {len(images)} new image(s) while dragging: no feedback during the drag"
    assert any(t.startswith("At r = ") for t in texts), texts
    # JupyterLab itself asks for optional resources that a fresh install does not have
    # (workspace and settings files, language packs): those 404s are its, not ours.
    ours = [e for e in errors if not e.startswith("Failed to load resource")]
    assert not ours, ours
    assert not [url for url in missing if "/files/" in url or "nbextensions" in url], missing
    latencies = [min((t - m for t in images if t > m), default=float("nan")) for m in moves]
    latencies = [v for v in latencies if v == v]
    # the same, from the time stamp of the first pointer event the page got after each move
    events = [min((p for p in pointer if p > m), default=float("nan")) for m in moves]
    in_page = [min((t - p for t in images if t > p), default=float("nan")) for p in events]
    in_page = [v for v in in_page if v == v]
    print("JupyterLab 404s (its optional resources):", missing)
    line = (
        f"JupyterLab: {len(images)} images for {len(moves)} pointer moves; pointer move to new image "
        f"median {statistics.median(latencies):.0f} ms, max {max(latencies):.0f} ms"
    )
    if in_page:
        line += (
            f" (from the pointer event's time stamp in the page: median {statistics.median(in_page):.0f} ms, "
            f"max {max(in_page):.0f} ms)"
        )
    TIMINGS.append(line)
    print(line)
