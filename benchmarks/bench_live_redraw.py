"""The browser redraw of every live figure, without building the book.

Each :class:`~piezoavc.live.spec.LiveFigure` of :data:`piezoavc.live.FIGURES` is rendered
as the book's pages embed it (:func:`piezoavc.live.bokeh_figure.render`, then
:func:`piezoavc.live.embed.save_html` with BokehJS served from a ``bokeh/`` folder beside
the page: the installed ``bokeh``'s files, as :mod:`piezoavc.live.sphinx` copies them),
served over http from a temporary folder and opened in Debian's Chromium through
Playwright. The timing is the browser test's own: the JavaScript strings ``INSTALL``,
``SET_AND_READ``, ``SLIDERS`` and ``TIME_MOVES`` are read from
``tests_browser/test_live_figures.py`` (by parsing it, so that its module-level work is not
run) and the 40 moves of the first slider are chosen as its ``check_redraw`` chooses them.

Run: ``.venv/bin/python benchmarks/bench_live_redraw.py [--repeat N] [--book _build/html]
[--profile KIND] [KIND ...]``. ``--book`` times the built book's pages instead of
standalone pages (the book's theme and CSS around the figure); ``--profile KIND`` records
a Chrome CPU profile of the timed moves of that figure and prints the functions with the
most self time. Prints, per figure, the median and 90th percentile of the redraw and the
CPU time of the run; asserts nothing.
"""

from __future__ import annotations

import argparse
import ast
import functools
import http.server
import math
import os
import re
import shutil
import statistics
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
TEST = ROOT / "tests_browser" / "test_live_figures.py"
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
BUDGET_MS = 16.0


def test_strings(names=("INSTALL", "SET_AND_READ", "SLIDERS", "TIME_MOVES"), source: Path = TEST) -> dict:
    """The browser test's JavaScript (or other literal constants), read from its source."""
    tree = ast.parse(source.read_text(encoding="utf-8"))
    found = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            if node.targets[0].id in names:
                found[node.targets[0].id] = ast.literal_eval(node.value)
    missing = set(names) - set(found)
    if missing:
        raise RuntimeError(f"{source} no longer defines {sorted(missing)}")
    return found


#: Chromium's flags as tests_browser/conftest.py launches it (read from there).
CHROMIUM_ARGS = test_strings(("CHROMIUM_ARGS",), ROOT / "tests_browser" / "conftest.py")["CHROMIUM_ARGS"]


def moves_of(first: dict) -> list[float]:
    """The 40 moves of ``check_redraw`` (tests_browser/test_live_figures.py)."""
    span = first["high"] - first["low"]
    grid = [
        float(round(v / first["step"]) * first["step"])
        for v in np.linspace(first["low"] + 0.1 * span, first["high"] - 0.1 * span, 40)
    ]
    distinct = sorted(set(grid))
    if len(distinct) < 10:
        distinct = sorted({first["low"], *distinct, first["high"]})
        grid = [distinct[i % len(distinct)] for i in range(40)]
    return grid


def standalone_pages(folder: Path, kinds, unminified: bool = False) -> list[tuple[str, str]]:
    """One page per figure in ``folder`` (BokehJS in ``folder/bokeh``): ``(page, kind)``."""
    from piezoavc import live
    from piezoavc.live.bokeh_figure import render
    from piezoavc.live.embed import bokehjs_files, save_html

    static = folder / "bokeh"
    static.mkdir(parents=True, exist_ok=True)
    for name, source in bokehjs_files().items():
        if unminified:  # readable profiles: the same BokehJS, not minified, under the same name
            source = source.with_name(source.name.replace(".min.js", ".js"))
        shutil.copyfile(source, static / name)
    pages = []
    for chapter, factory in live.FIGURES.items():
        figure = factory()
        if kinds and figure.key not in kinds:
            continue
        name = f"{chapter:02d}_{figure.key}.html"
        save_html(render(figure), folder / name, title=figure.title, static_prefix="bokeh")
        pages.append((name, figure.key))
    return pages


def book_pages(book: Path, kinds) -> list[tuple[str, str]]:
    marker = re.compile(r'data-piezoavc-live="([^"]+)"')
    pages = []
    for path in sorted(book.rglob("*.html")):
        relative = path.relative_to(book)
        if relative.parts[0].startswith("_"):
            continue
        for kind in dict.fromkeys(marker.findall(path.read_text(encoding="utf-8", errors="replace"))):
            if not kinds or kind in kinds:
                pages.append((relative.as_posix(), kind))
    return pages


def serve(folder: Path) -> tuple[str, http.server.ThreadingHTTPServer]:
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(folder)))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return f"http://127.0.0.1:{httpd.server_address[1]}", httpd


def renderer_cpu_seconds(browser_cdp) -> float:
    """User + system CPU time of the browser's renderer processes so far (CDP ``SystemInfo``).

    Unlike the wall time it hardly depends on what else the machine runs: on the shared
    2-core machine it is what compares two versions of the figures."""
    info = browser_cdp.send("SystemInfo.getProcessInfo")["processInfo"]
    return sum(p["cpuTime"] for p in info if p["type"] == "renderer")


def task_seconds(cdp) -> float:
    """The page's renderer main-thread busy time so far (CDP ``Performance`` "TaskDuration")."""
    return {m["name"]: m["value"] for m in cdp.send("Performance.getMetrics")["metrics"]}["TaskDuration"]


def p90(values):
    ordered = sorted(values)
    return ordered[math.ceil(0.9 * len(ordered)) - 1]


def print_profile(profile: dict, top: int = 30) -> None:
    """The functions with the most self and total (inclusive) time in a CDP ``Profiler.stop`` profile."""
    nodes = {node["id"]: node for node in profile["nodes"]}
    parent = {child: node["id"] for node in profile["nodes"] for child in node.get("children", ())}
    interval = Counter()
    samples, deltas = profile.get("samples", []), profile.get("timeDeltas", [])
    for sample, delta in zip(samples, deltas[1:] + [0]):
        interval[sample] += delta

    def where(node_id):
        frame = nodes[node_id]["callFrame"]
        return f"{frame['functionName'] or '(anonymous)'} {Path(frame['url']).name}:{frame['lineNumber'] + 1}"

    self_time, total_time = Counter(), Counter()
    for node_id, micros in interval.items():
        self_time[where(node_id)] += micros
        seen, current = set(), node_id
        while current is not None:
            name = where(current)
            if name not in seen:
                seen.add(name)
                total_time[name] += micros
            current = parent.get(current)
    total = sum(self_time.values()) or 1
    print(f"  profile: {total / 1e3:.1f} ms sampled")
    for title, table in (("self", self_time), ("total", total_time)):
        print(f"  by {title} time:")
        for name, micros in table.most_common(top):
            print(f"    {micros / 1e3:8.1f} ms {100 * micros / total:5.1f} %  {name}")


def print_trace(trace: bytes, top: int = 20) -> None:
    """Total duration per event name of a Chrome trace (the renderer main thread's complete events)."""
    import json

    events = json.loads(trace)
    events = events["traceEvents"] if isinstance(events, dict) else events
    main = {
        (e["pid"], e["tid"])
        for e in events
        if e.get("name") == "thread_name" and e.get("args", {}).get("name") == "CrRendererMain"
    }
    by_name, count = Counter(), Counter()
    for e in events:
        if (e.get("pid"), e.get("tid")) in main and e.get("ph") == "X" and "dur" in e:
            by_name[e["name"]] += e["dur"]
            count[e["name"]] += 1
    print("  trace (renderer main thread, inclusive durations):")
    for name, micros in by_name.most_common(top):
        print(f"    {micros / 1e3:8.1f} ms  {count[name]:5d} x  {name}")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kinds", nargs="*", help="figure keys (default: all)")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs of 40 moves per figure")
    parser.add_argument("--book", type=Path, help="a built book (_build/html) to time instead of standalone pages")
    parser.add_argument("--profile", action="append", default=[], help="CPU profile of this figure's moves")
    parser.add_argument("--trace", action="append", default=[], help="timeline trace of this figure's moves")
    parser.add_argument("--unminified", action="store_true", help="serve bokeh.js instead of bokeh.min.js")
    parser.add_argument(
        "--kept",
        action="store_true",
        help="open every page first and time each with the others still open (as the browser tests keep them)",
    )
    args = parser.parse_args(argv)
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        sys.exit(f"Chromium not found at {CHROMIUM} (Debian: apt-get install chromium)")
    js = test_strings()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        if args.book:
            folder = args.book.resolve()
            pages = book_pages(folder, set(args.kinds))
        else:
            folder = Path(tmp)
            pages = standalone_pages(folder, set(args.kinds), args.unminified)
        url, httpd = serve(folder)
        print(f"load average at the start: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
        print(
            f"{'figure':10s} {'median':>7s} {'p90':>7s} {'max':>7s}  (redraw, ms, {args.repeat} x 40 moves; "
            "per move: with the frame waited for after it)"
        )
        worst = []
        try:
            with sync_playwright() as playwright:
                browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
                system = browser.new_browser_cdp_session()
                context = browser.new_context(viewport={"width": 1280, "height": 900})
                context.route(
                    "**/*",
                    lambda route: route.continue_() if route.request.url.startswith(url) else route.abort(),
                )

                def opened(page_path, kind):
                    page = context.new_page()
                    page.goto(f"{url}/{page_path}", wait_until="load", timeout=120_000)
                    page.wait_for_function(
                        "(kind) => window.Bokeh && Bokeh.documents.some(d => d.get_model_by_name(kind + '-figure'))"
                        " && [...Bokeh.index.all_views()].length > 0",
                        arg=kind,
                        timeout=120_000,
                    )
                    return page

                kept = [opened(page_path, kind) for page_path, kind in pages] if args.kept else None
                for index, (page_path, kind) in enumerate(pages):
                    page = kept[index] if kept else opened(page_path, kind)
                    page.bring_to_front()
                    tag = page.evaluate(js["INSTALL"], kind)
                    page.evaluate(js["SET_AND_READ"], [tag["values"], ["x"]])
                    first = page.evaluate(js["SLIDERS"])[0]
                    moves = moves_of(first)
                    page.locator(f'[data-piezoavc-live="{kind}"]').scroll_into_view_if_needed()
                    page.evaluate(js["TIME_MOVES"], [first["name"], moves[:5]])  # warm-up (JIT)
                    redraw, frames = [], []
                    metrics = context.new_cdp_session(page)
                    metrics.send("Performance.enable")
                    task0, cpu0 = task_seconds(metrics), renderer_cpu_seconds(system)
                    wall0 = time.perf_counter()
                    for run in range(args.repeat):
                        profiling = kind in args.profile and run == 0
                        if profiling:
                            cdp = context.new_cdp_session(page)
                            cdp.send("Profiler.enable")
                            cdp.send("Profiler.setSamplingInterval", {"interval": 100})
                            cdp.send("Profiler.start")
                        tracing = kind in args.trace and run == 0
                        if tracing:
                            browser.start_tracing(
                                page=page,
                                categories=[
                                    "devtools.timeline",
                                    "blink",
                                    "v8.execute",
                                    "disabled-by-default-devtools.timeline",
                                ],
                            )
                        result = page.evaluate(js["TIME_MOVES"], [first["name"], moves])
                        if tracing:
                            print_trace(browser.stop_tracing())
                        if profiling:
                            print_profile(cdp.send("Profiler.stop")["profile"])
                            cdp.detach()
                        redraw += result["redraw"]
                        frames += result["frame"]
                    wall = time.perf_counter() - wall0
                    task, cpu = task_seconds(metrics) - task0, renderer_cpu_seconds(system) - cpu0
                    n_moves = args.repeat * len(moves)
                    metrics.detach()
                    median, high = statistics.median(redraw), p90(redraw)
                    worst.append(high)
                    within = "within" if high < BUDGET_MS else "OVER"
                    print(
                        f"{kind:10s} {median:7.2f} {high:7.2f} {max(redraw):7.2f}  "
                        f"{result['n_points']} points, {result['n_plots']} plot(s), paint median "
                        f"{statistics.median(frames) if frames else float('nan'):.1f} ms, renderer CPU {1e3 * cpu / n_moves:.1f} ms/move "
                        f"(main-thread tasks {1e3 * task / n_moves:.1f} ms/move, wall {1e3 * wall / n_moves:.1f} ms/move) "
                        f"[p90 {within} {BUDGET_MS:g} ms]",
                        flush=True,
                    )
                    page.close()
                browser.close()
        finally:
            httpd.shutdown()
            httpd.server_close()
        print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
        if worst:
            under = sum(v < BUDGET_MS for v in worst)
            print(f"{under} of {len(worst)} figures with p90 under {BUDGET_MS:g} ms; worst p90 {max(worst):.2f} ms")


if __name__ == "__main__":
    main()
