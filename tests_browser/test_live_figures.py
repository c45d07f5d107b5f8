"""The live figures of the built book, in Chromium, with no kernel and no network.

(c) every chapter of the book has a working live figure: dragging a slider with the
    mouse changes the plotted data (and, on release, the read-out), and the plotted
    values, computed by the generated JavaScript, equal the figure's model evaluated in
    Python (:func:`piezoavc.live.evaluate`, which ``tests/test_live.py`` holds against the
    package's own functions) at the same slider values to 1e-9 relative; where the
    setting passes a declared limit the page says which, as Python's
    :func:`~piezoavc.live.spec.limit_status` does, and shades the plot;
(4) a slider move redraws in under 16 ms for the 600-point frequency responses:
    measured in the page with ``performance.now()`` from setting the slider value to
    the end of a synchronous repaint of the figure's plots (callback, data update and
    canvas drawing; no wait for an animation frame), one move per animation frame as
    when a reader drags a handle. The times are printed at the end of the session,
    with the time to BokehJS's own next painted frame.

A page is loaded once (per scheme) for these checks and those of ``test_pages.py``
(``conftest.Visits``): the checks here run after the page's own, on the same load.
"""

from __future__ import annotations

import json
import math
import statistics
import threading

import numpy as np
import pytest
from conftest import TIMINGS, live_figures, page_check

from piezoavc import live
from piezoavc.live import spec

RTOL = 1e-9
BUDGET_MS = 16.0
FIGURES = live_figures()
#: figure key -> its declaration, as the chapters build it (default arguments).
DECLARATIONS = {}


def _build_declarations():
    """Every chapter's declaration and its lambdified model (seconds of SymPy and NumPy
    work): done in a thread from the start of the session, while Chromium loads pages."""
    try:
        for factory in live.FIGURES.values():
            figure = factory()
            spec.numeric_model(figure.model)
            DECLARATIONS[figure.key] = figure
    except BaseException as error:  # raised again by declaration()
        _DECLARED["error"] = error
    finally:
        _DECLARED["done"].set()


_DECLARED = {"done": threading.Event(), "error": None, "started": False}


def _start_declarations():
    if _DECLARED["started"]:
        return
    _DECLARED["started"] = True
    if FIGURES:
        threading.Thread(target=_build_declarations, name="live-declarations", daemon=True).start()
    else:
        _DECLARED["done"].set()


@pytest.fixture(scope="session", autouse=True)
def declarations_in_background(request):
    """Start building the declarations at the session's first test here, if a sliders check
    is selected: the timings alone (``-m quiet``) need none, and no SymPy work then runs
    beside what they measure."""
    if any(
        (marker := item.get_closest_marker("visit")) is not None and marker.args[0] == "sliders"
        for item in request.session.items
    ):
        _start_declarations()


def declaration(kind):
    """The chapter's declaration, or None for a figure built from computed data (chapter 11's
    Pareto fronts): that one is checked through the model named in its tag."""
    _start_declarations()
    _DECLARED["done"].wait()
    if _DECLARED["error"] is not None:
        raise _DECLARED["error"]
    return DECLARATIONS.get(kind)


def tagged_model(tag, x, values):
    """The figure's model evaluated in Python from what its tag names (builder, fixed inputs)."""
    import importlib

    module, name = tag["model"].split(":")
    builder = getattr(importlib.import_module(module), name)
    return spec.evaluate_model(builder, x, values, tag["fixed"], tag["valid"], tag["curves"])


SLIDERS = """() => {
  const out = [];
  for (const name of Object.keys(__live.tag.values)) {
    const s = __live.model(name);
    out.push({name, low: s.start, high: s.end, step: s.step});
  }
  return out;
}"""

FIND = """(kind) => {
  for (const doc of Bokeh.documents) { if (doc.get_model_by_name(kind + "-figure")) return true; }
  return false;
}"""
# Helpers installed in the page: the figure's document, its models by name, its plots.
INSTALL = """(kind) => {
  let doc = null;
  for (const d of Bokeh.documents) if (d.get_model_by_name(kind + "-figure")) doc = d;
  const model = (name) => doc.get_model_by_name(kind + "-" + name);
  const plots = () => [...Bokeh.index.all_views()].filter(
      v => v.model.document === doc && typeof v.repaint === "function" && v.frame !== undefined);
  const columns = (names) => {
    const data = model("curves").data, out = {};
    for (const k of names) out[k] = Array.from(data[k], v => Number.isFinite(v) ? v : null);
    return out;
  };
  const status = () => {
    let bands = 0;
    for (let i = 0; model("band" + i); i++) if (model("band" + i).visible) bands++;
    return {text: model("status").text, shaded: model("shade").visible, bands};
  };
  window.__live = {doc, model, plots, columns, status,
                   tag: JSON.parse(model("figure").tags[0])};
  return window.__live.tag;
}"""
SET_AND_READ = """async ([values, names]) => {
  for (const [name, value] of Object.entries(values)) {
    const slider = __live.model(name);
    slider.value = value;
    slider.value_throttled = value;   // what a reader's release sends: the read-out follows
  }
  // The CustomJS callbacks run in microtasks; a message-channel round trip waits for them.
  await new Promise(r => { const c = new MessageChannel(); c.port1.onmessage = () => r(); c.port2.postMessage(0); });
  return __live.columns(names);
}"""
TIME_MOVES = """async ([slider, values]) => {
  const s = __live.model(slider), views = __live.plots();
  const channel = new MessageChannel();
  const tick = () => new Promise(r => { channel.port1.onmessage = () => r(); channel.port2.postMessage(0); });
  const nextFrame = () => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  // resolves with the time at which BokehJS next finishes painting one of the figure's plots
  const painted = () => new Promise(resolve => {
    const restore = () => { for (const view of views) delete view.paint; };
    for (const view of views) {
      const original = view.paint;
      view.paint = function (...args) { const out = original.apply(this, args); restore();
                                        resolve(performance.now()); return out; };
    }
  });
  const redraw = [], frame = [];
  for (const v of values) {
    const t0 = performance.now();
    s.value = v;
    await tick();                              // callback + data update
    for (const view of views) view.repaint();   // canvas drawing, synchronous
    redraw.push(performance.now() - t0);
    await nextFrame();                         // a reader's drag moves once per frame at most
  }
  // latency to BokehJS's own paint (frame-aligned); a move that changes nothing paints
  // nothing, so each wait gives up after a second (and is not counted)
  const timeout = () => new Promise(r => setTimeout(() => r(null), 1000));
  let previous = s.value;
  for (const v of values.slice(0, 10)) {
    if (v === previous) continue;
    previous = v;
    const done = painted(), t0 = performance.now();
    s.value = v;
    const t1 = await Promise.race([done, timeout()]);
    if (t1 !== null) frame.push(t1 - t0);
    await nextFrame();
  }
  return {redraw, frame, n_plots: views.length, n_points: __live.model("curves").get_length()};
}"""


def test_every_chapter_has_a_live_figure(book):
    chapters = sorted(p for p in (book / "notebooks").glob("0[1-8]_*.html"))
    assert len(chapters) == 8, chapters
    with_figure = {page for page, _ in FIGURES}
    missing_chapters = [p.name for p in chapters if f"notebooks/{p.name}" not in with_figure]
    assert not missing_chapters, f"chapters without a live figure: {missing_chapters}"


def _cases(figure, rng):
    """Slider settings: the defaults, one at each end, random ones, and (if any) one past a limit."""
    cases = [figure.values()]
    ends = {p.name: (p.low if p.integer else p.low + p.step) for p in figure.parameters}
    cases.append(figure.values(**ends))
    for _ in range(3):
        cases.append(
            figure.values(
                **{
                    p.name: (
                        float(rng.integers(p.low, p.high + 1))
                        if p.integer
                        else float(round(rng.uniform(p.low, p.high) / p.step) * p.step)
                    )
                    for p in figure.parameters
                }
            )
        )
    if figure.limits:
        for _ in range(200):
            values = figure.values(
                **{p.name: float(round(rng.uniform(p.low, p.high) / p.step) * p.step) for p in figure.parameters}
            )
            if spec.limit_status(figure, **values)[0] is not None:
                cases.append(values)
                break
    return cases


def _assert_matches(curves, got, expected):
    for name in curves:
        values = np.array([np.nan if v is None else v for v in got[name]], dtype=float)
        reference = expected[name]
        np.testing.assert_array_equal(np.isnan(values), np.isnan(reference), err_msg=f"{name}: NaN pattern")
        finite = ~np.isnan(reference)
        np.testing.assert_allclose(values[finite], reference[finite], rtol=RTOL, atol=1e-300, err_msg=name)


@page_check("sliders", per_figure=True)
def check_sliders(visit, kind):
    """(c) on the loaded page: drag, then the model's numbers and limits at several settings."""
    figure = declaration(kind)
    page, log = visit.page, visit.log
    tag = page.evaluate(INSTALL, kind)
    curves = tag["curves"]
    names = ["x", *curves]
    before = page.evaluate("(names) => __live.columns(names)", names)
    readout_before = page.evaluate("__live.model('readout').text")
    assert readout_before.startswith("At "), f"the read-out after loading: {readout_before!r}"

    # (c) a reader drags the first slider: the value, the curves and the read-out change
    sliders = page.evaluate(SLIDERS)
    drag = sliders[0]["name"]
    page.locator(f'[data-piezoavc-live="{kind}"]').scroll_into_view_if_needed()
    value_before = page.evaluate(f"__live.model('{drag}').value")
    box = _slider_handle(page, kind, drag).bounding_box()
    assert box is not None, "slider handle not visible"
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    # a third of the track towards the far end (an integer slider of three values moves too)
    first = sliders[0]
    towards_low = value_before - first["low"] > first["high"] - value_before
    page.mouse.move(box["x"] + box["width"] / 2 + (-220 if towards_low else 220), box["y"] + box["height"] / 2, steps=6)
    page.mouse.up()
    page.wait_for_function(f"__live.model('{drag}').value !== {value_before!r}", timeout=5000)
    page.wait_for_function(f"__live.model('readout').text !== {json.dumps(readout_before)}", timeout=5000)
    after = page.evaluate("(names) => __live.columns(names)", names)
    assert after["x"] == before["x"]
    assert any(after[c] != before[c] for c in curves), "dragging changed no curve"

    # (c) the browser's numbers and limits are the model's
    rng = np.random.default_rng(sum(map(ord, kind + visit.scheme)))
    cases = (
        _cases(figure, rng)
        if figure
        else [
            {
                **tag["values"],
                **{s["name"]: float(round(rng.uniform(s["low"], s["high"]) / s["step"]) * s["step"]) for s in sliders},
            }
            for _ in range(4)
        ]
    )
    for values in cases:
        got = page.evaluate(SET_AND_READ, [values, names])
        x = np.array(got["x"], dtype=float)
        _assert_matches(curves, got, tagged_model(tag, x, values))
        if figure is None:
            continue  # its limits are checked by its own unit tests
        message, _ = spec.limit_status(figure, **values)
        status = page.evaluate("__live.status()")
        if message is None:
            assert "within the model" in status["text"], (values, status)
        else:
            assert message in status["text"], (values, message, status)
            assert status["shaded"] or status["bands"], f"{message} but nothing shaded"
    assert tag["piezoavc_live"] == kind
    problems = log.problems()
    assert not problems, "; ".join(problems)


@pytest.mark.visit("sliders")
@pytest.mark.parametrize("scheme", ["http", "file"])
@pytest.mark.parametrize("page_path,kind", FIGURES)
def test_sliders_recompute_the_model(visits, page_path, kind, scheme):
    visits.result("sliders", page_path, scheme, kind)


def _median(values):
    return statistics.median(values) if values else float("nan")


def _slider_handle(page, kind, parameter):
    """The noUiSlider handle of slider ``<kind>-<parameter>`` (drawn in the view's shadow root)."""
    handle = page.evaluate_handle(
        """(name) => {
          const slider = __live.doc.get_model_by_name(name);
          const view = Bokeh.index.find_one(slider);
          return view ? view.shadow_el.querySelector(".noUi-handle") : null;
        }""",
        f"{kind}-{parameter}",
    ).as_element()
    assert handle is not None, f"slider {kind}-{parameter} has no handle on the page"
    return handle


@page_check("redraw", per_figure=True)
def check_redraw(visit, kind):
    """(4) on the loaded page (over http), after the sliders check."""
    page, page_path = visit.page, visit.page_path
    tag = page.evaluate(INSTALL, kind)
    # From the figure's initial setting, as a reader starts (the sliders check leaves it at
    # its last case, which may be past a limit where the curves are blank and no move
    # paints: each of the paint waits below then ran into its one-second timeout).
    page.evaluate(SET_AND_READ, [tag["values"], ["x"]])
    first = page.evaluate(SLIDERS)[0]
    span = first["high"] - first["low"]
    # 40 moves that each change the value (a three-position slider goes back and forth)
    grid = [
        float(round(v / first["step"]) * first["step"])
        for v in np.linspace(first["low"] + 0.1 * span, first["high"] - 0.1 * span, 40)
    ]
    distinct = sorted(set(grid))
    if len(distinct) < 10:
        distinct = sorted({first["low"], *distinct, first["high"]})
        grid = [distinct[i % len(distinct)] for i in range(40)]
    moves = grid
    drag = first["name"]
    page.locator(f'[data-piezoavc-live="{kind}"]').scroll_into_view_if_needed()
    page.evaluate(TIME_MOVES, [drag, moves[:5]])  # warm-up (JIT)
    result = page.evaluate(TIME_MOVES, [drag, moves])
    redraw = sorted(result["redraw"])
    p90 = redraw[math.ceil(0.9 * len(redraw)) - 1]
    line = (
        f"{kind:9s} {page_path}: {result['n_points']} points, {result['n_plots']} plot(s): redraw "
        f"median {statistics.median(redraw):.2f} ms, p90 {p90:.2f} ms, max {redraw[-1]:.2f} ms; "
        f"to BokehJS's own paint (frame-aligned) median {_median(result['frame']):.1f} ms"
    )
    TIMINGS.append(line)
    print(line)
    assert result["n_points"] > 1
    # Speed is measured and printed (issue: "measure it in the browser test and print
    # it"), not asserted: a wall-clock bound fails on a busy 2-core CI machine. The
    # budget is reported beside the measurement instead.
    within = "within" if p90 < BUDGET_MS else "OVER"
    TIMINGS[-1] = f"{line} [p90 {within} the {BUDGET_MS:g} ms budget]"


@pytest.mark.quiet
@pytest.mark.visit("redraw")
@pytest.mark.parametrize("page_path,kind", FIGURES)
def test_slider_redraw_time(visits, page_path, kind):
    visits.result("redraw", page_path, "http", kind)
