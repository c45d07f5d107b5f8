"""The live figures' changes to BokehJS's per-paint work, run by Node against stand-ins.

:mod:`piezoavc.live.bokeh_figure` installs, from its CustomJS, versions of four BokehJS 3.9
methods that keep what they computed while its inputs are unchanged: the axis size check
(``AxisView.get_size``), a grid's tick lines (``GridView.grid_coords``), a marker glyph's
visible points (``MarkerView._mask_data``) and style-sheet writes
(``InlineStyleSheet._update``). What the reader sees is checked in the browser
(``tests_browser``); here, with stand-in classes of the same shape, each kept value must be
computed again whenever one of its inputs changes (a range, a model change event, a label
that finished typesetting, a rebuilt spatial index, the frame), and the installation must
be done once however often the callback runs. The slider's own DOM update
(``AbstractSliderView._update_slider`` / ``_update_title``: the handle by noUiSlider's
``setHandle``, the value's text in its ``<span>``) and the read-out's text (``set_text``) are
written in the next animation frame, once for all the values set before it, and fall back to
BokehJS's own methods whenever anything but the value changed: checked here against stand-ins
of the same shape too.
"""

from __future__ import annotations

import json
import shutil
import subprocess

import pytest

from piezoavc.live.bokeh_figure import _AXIS_SIZE, _KEPT_GEOMETRY, _QUIET_STYLES

NODE = shutil.which("node")
pytestmark = pytest.mark.skipif(NODE is None, reason="node is not installed (needed to run the generated JavaScript)")

STAND_INS = """
class Signal { constructor() { this.slots = []; } emit() { for (const slot of this.slots) slot(); } }
class Model { constructor(props) { Object.assign(this, props); this.change = new Signal(); } }
class Range { constructor(start, end) { this.start = start; this.end = end; }
  get min() { return Math.min(this.start, this.end); } get max() { return Math.max(this.start, this.end); } }
class View { connect(signal, slot) { signal.slots.push(slot); } }
class AxisView extends View {
  constructor() {
    super();
    this.model = new Model({visible: true, fixed_location: null, ticker: new Model({}), formatter: new Model({}), height: 30});
    this.range = new Range(0, 1); this.cross = new Range(0, 10);
    this.panel = {side: "left"}; this._axis_label_view = null; this._major_label_views = new Map(); this.measured = 0;
  }
  get ranges() { return [this.range, this.cross]; }
  get loc() { return this.cross.start; }
  get_size() { this.measured++; return {width: 0, height: this.model.height}; }
}
class GridView extends View {
  constructor() {
    super();
    this.ticker = new Model({});
    this.model = new Model({bounds: "auto", cross_bounds: "auto", get_ticker: () => this.ticker});
    this.range = new Range(0, 1); this.cross = new Range(0, 10); this.computed = 0;
  }
  ranges() { return [this.range, this.cross]; }
  computed_bounds() { return [this.range.min, this.range.max]; }
  grid_coords(location, exclude_ends = true) { this.computed++; return [[location, exclude_ends, this.range.end], []]; }
}
class MarkerView extends View {
  constructor() {
    super();
    const scale = () => ({source_range: new Range(0, 1), target_range: new Range(0, 100)});
    this.renderer = {plot_view: {frame: {x_target: new Range(0, 100), y_target: new Range(0, 50)}},
                     xscale: scale(), yscale: scale()};
    this.index = {}; this.max_size = 12; this.masked = 0;
  }
  _mask_data() { this.masked++; return {indices: this.masked}; }
}
class InlineStyleSheet { constructor() { this.el = {textContent: ""}; this.writes = 0; }
  _update(css) { this.writes++; this.el.textContent = css; } }
const MODULES = {"models/axes/axis": {AxisView}, "models/grids/grid": {GridView},
                 "models/glyphs/marker": {MarkerView}, "core/dom": {InlineStyleSheet}};
globalThis.Bokeh = {require: (name) => MODULES[name]};
"""

CHECKS = """
const out = {};
{
  const axis = new AxisView();
  const sizes = [];
  const size = () => { sizes.push(axis.get_size().height); return axis.measured; };
  out.axis = [size(), size()];                       // measured once, then kept
  axis.range.end = 2; out.axis.push(size());          // a zoom: measured again
  axis.cross.start = 1; out.axis.push(size());        // the location moves
  axis.model.height = 40; out.axis.push(size());      // no event: kept (BokehJS always emits one)
  axis.model.change.emit(); out.axis.push(size());    // a property change: measured again
  axis.model.ticker.change.emit(); out.axis.push(size());
  const label = {done: false, has_finished() { return this.done; }};
  axis._axis_label_view = label; out.axis.push(size());
  out.axis.push(size());
  label.done = true; out.axis.push(size());           // a TeX label typeset: measured again
  axis.range.end = NaN; out.axis.push(size(), size()); // NaN equals NaN in the key
  out.axis_sizes = sizes;
  const other = new AxisView(); other.get_size(); out.axis_other = other.measured;
}
{
  const grid = new GridView();
  const first = grid.grid_coords("major");
  out.grid = [grid.computed, grid.grid_coords("major") === first ? 1 : 0];
  grid.grid_coords("minor"); grid.grid_coords("major", false); out.grid.push(grid.computed);
  grid.grid_coords("minor"); out.grid.push(grid.computed);
  grid.range.start = -1; grid.grid_coords("major"); out.grid.push(grid.computed);
  grid.model.change.emit(); grid.grid_coords("major"); out.grid.push(grid.computed);
  grid.ticker.change.emit(); grid.grid_coords("major"); out.grid.push(grid.computed);
  grid.ticker = new Model({}); grid.grid_coords("major"); out.grid.push(grid.computed);
}
{
  const marker = new MarkerView();
  marker._mask_data(); marker._mask_data(); out.marker = [marker.masked];
  marker.index = {}; marker._mask_data(); out.marker.push(marker.masked);       // new data
  marker.renderer.plot_view.frame.x_target.end = 120; marker._mask_data(); out.marker.push(marker.masked);
  marker.renderer.yscale.source_range.start = -5; marker._mask_data(); out.marker.push(marker.masked);
  marker.max_size = 20; marker._mask_data(); out.marker.push(marker.masked);
  marker._mask_data(); out.marker.push(marker.masked);
}
{
  const sheet = new InlineStyleSheet();
  sheet._update("a"); sheet._update("a"); out.styles = [sheet.writes];
  sheet._update("b"); out.styles.push(sheet.writes, sheet.el.textContent);
}
out.installed = [AxisView.prototype.get_size.piezoavc_kept, GridView.prototype.grid_coords.piezoavc_kept,
                 MarkerView.prototype._mask_data.piezoavc_kept, InlineStyleSheet.prototype._update.piezoavc_unchanged_skipped];
process.stdout.write(JSON.stringify(out));
"""


def run_node(script: str) -> dict:
    completed = subprocess.run([NODE, "-e", script], capture_output=True, text=True, check=True, timeout=60)
    return json.loads(completed.stdout)


@pytest.fixture(scope="module")
def results():
    patches = _QUIET_STYLES + _AXIS_SIZE + _KEPT_GEOMETRY
    # installed twice, as each slider move's callback runs the code again
    return run_node("{" + STAND_INS + "{" + patches + "}{" + patches + "}" + CHECKS + "}")


def test_axis_size_is_measured_again_when_an_input_changes(results):
    assert results["axis"] == [1, 1, 2, 3, 3, 4, 5, 6, 6, 7, 8, 8]
    # the kept size is the measured one; after the change event the new height is seen
    assert results["axis_sizes"] == [30, 30, 30, 30, 30, 40, 40, 40, 40, 40, 40, 40]
    assert results["axis_other"] == 1  # kept per view


def test_grid_lines_are_computed_again_when_an_input_changes(results):
    assert results["grid"] == [1, 1, 3, 3, 4, 5, 6, 7]


def test_marker_mask_is_computed_again_when_an_input_changes(results):
    assert results["marker"] == [1, 2, 3, 4, 5, 5]


def test_unchanged_style_sheet_text_is_not_written_again(results):
    assert results["styles"] == [1, 2, "b"]


def test_installed_once(results):
    assert results["installed"] == [True, True, True, True]


def test_without_bokehjs_nothing_is_installed():
    out = run_node(
        "{" + _QUIET_STYLES + _AXIS_SIZE + _KEPT_GEOMETRY + "process.stdout.write(JSON.stringify(typeof Bokeh));}"
    )
    assert out == "undefined"


# ---------------------------------------------------------------- the slider's and the texts' DOM
# (``_QUIET_SLIDERS``, ``_SET_TEXT``): written in the next animation frame, once for all the
# values set before it; BokehJS's own method wherever the shortcut does not apply.

DOM_STAND_INS = """
class Text { constructor(data) { this.nodeType = 3; this.data = data; } }
class Element {
  constructor(...children) { this.nodeType = 1; this.childNodes = children; this.style = {display: ""}; this.html = 0; this.tips = []; }
  get firstChild() { return this.childNodes.length ? this.childNodes[0] : null; }
  get lastChild() { return this.childNodes.length ? this.childNodes[this.childNodes.length - 1] : null; }
  set innerHTML(text) { this.html++; this.childNodes = text === "" ? [] : [new Text(text)]; }
  get text() { return this.childNodes.map(n => n.nodeType === 3 ? n.data : n.text).join(""); }
  querySelectorAll(selector) { return selector === ".noUi-tooltip" ? this.tips : []; }
}
const frames = [];
globalThis.requestAnimationFrame = (callback) => { frames.push(callback); return frames.length; };
const frame = () => { const now = frames.splice(0); for (const callback of now) callback(); return now.length; };
class NoUiSlider {
  constructor() { this.options = 0; this.handles = []; }
  updateOptions(to, fire) { this.options++; this.value = to.start[0]; }
  setHandle(i, value, fire) { this.handles.push([i, value, fire]); this.value = value; }
}
class AbstractSliderView {
  constructor() {
    this.model = {title: "gain g", show_value: true, value: 1, start: 0, end: 10, step: 0.5};
    this._noUiSlider = new NoUiSlider(); this.slider_el = new Element(); this.is_destroyed = false;
    this.original = {slider: 0, title: 0};
    this.title_el = new Element(); this._update_title();
  }
  _calc_to() { const m = this.model; return {range: {min: m.start, max: m.end}, start: [m.value], step: m.step}; }
  pretty(v) { return v.toFixed(2); }
  contains_tex_string(text) { return text.includes("$$"); }
  _update_slider() { this.original.slider++; this._noUiSlider.updateOptions(this._calc_to(), true); }
  _update_title() {   // as BokehJS 3.9: emptied, then "title: " and a new <span> of the value
    this.original.title++;
    this.title_el.childNodes = [];
    if (this.model.title) this.title_el.childNodes.push(new Text(this.model.title + ": "));
    if (this.model.show_value) this.title_el.childNodes.push(new Element(new Text(this.pretty(this.model.value))));
  }
  set(value) { this.model.value = value; this._update_title(); this._update_slider(); }   // on_change(value)
}
class DivView {
  constructor(model) { this.model = model; this.markup_el = new Element(); this.is_destroyed = false; }
  contains_tex_string(text) { return text.includes("$$"); }
}
class Div {
  constructor() { this._text = ""; this.render_as_text = false; this.events = 0; }
  get text() { return this._text; }
  set text(text) { this._text = text; this.events++; }   // BokehJS re-renders the Div on this event
  setv(attrs, options) { this._text = attrs.text; if (!(options && options.silent)) this.events++; }
}
const VIEWS = new Map();
globalThis.Bokeh = {
  require: (name) => { if (name === "models/widgets/sliders/abstract_slider") return {AbstractSliderView};
                       throw new Error("Cannot find module '" + name + "'"); },
  index: {find_one: (model) => VIEWS.get(model) || null},
};
"""

DOM_CHECKS = """
const out = {};
{
  const view = new AbstractSliderView();
  view._update_slider();                                   // the first update: BokehJS's own
  out.first = [view.original.slider, view._noUiSlider.options];
  view.set(2); view.set(3.5);                               // two values before the next frame
  out.before_frame = [view._noUiSlider.handles.length, view.title_el.text, view.original.title, view.original.slider];
  view.slider_el.tips = [{style: {display: "block"}}];      // shown while dragging
  out.frames = frame();
  out.after_frame = [view._noUiSlider.handles.map(h => [...h]), view.title_el.text, view.original.title, view.original.slider,
                     view.slider_el.tips[0].style.display];
  out.no_frame_left = frame();
  view.model.end = 20; view._update_slider();                // a new range: BokehJS's own, at once
  out.new_range = [view.original.slider, view._noUiSlider.options, frames.length];
  view.set(4); frame(); out.after_range = [view._noUiSlider.handles.length, view._noUiSlider.value];
  // a value deferred, then a new range before the frame: updateOptions at once, and the
  // deferred setHandle (stale) not written in the frame
  view.set(4.5); view.model.end = 30; view._update_slider();
  const handles_before_frame = view._noUiSlider.handles.length; frame();
  out.stale_dropped = [view._noUiSlider.handles.length - handles_before_frame, view._noUiSlider.value];
  view.set(4); frame();                                       // back to the value the checks below start from
  view.model.title = "phase"; view._update_title();         // a new title: BokehJS's own, at once
  out.new_title = [view.original.title, view.title_el.text];
  view.model.title = "$$x$$"; view._update_title(); view.set(5); frame();   // TeX: always BokehJS's own
  out.tex = [view.original.title - out.new_title[0], view.title_el.text];
  view.set(6); view.is_destroyed = true; frame();             // a view removed before its frame
  out.destroyed = [view._noUiSlider.value];
  const span = new AbstractSliderView(); span.title_el.childNodes.push(new Text("!"));   // another DOM
  span._update_slider(); span.set(7); frame(); out.other_dom = [span.original.title, span.title_el.text];
}
{
  const div = new Div(), view = new DivView(div); VIEWS.set(div, view);
  set_text(div, "At x = 1: y = 2."); out.text_first = [div.text, view.markup_el.text, frames.length];
  frame(); out.text_written = [view.markup_el.text, view.markup_el.html, div.events];
  const node = view.markup_el.firstChild;
  set_text(div, "At x = 2: y = 3."); set_text(div, "At x = 3: y = 4.");
  out.text_pending = [div.text, view.markup_el.text];
  frame(); out.text_coalesced = [view.markup_el.text, view.markup_el.html, view.markup_el.firstChild === node, div.events];
  set_text(div, "At x = 3: y = 4."); out.unchanged = frames.length;
  set_text(div, '<span class="a">b</span>'); frame(); out.markup = view.markup_el.html;
  set_text(div, "a & b"); frame(); out.reference = view.markup_el.html;
  set_text(div, "plain"); set_text(div, "$$x$$");            // TeX: the model's event, at once; nothing written later
  out.tex_text = [div.events, frames.length];
  frame(); out.tex_left = view.markup_el.text;
  const bare = new Div(); set_text(bare, "no view"); out.no_view = [bare.text, bare.events];
}
out.installed = AbstractSliderView.prototype._update_slider.piezoavc_value_only === true;
process.stdout.write(JSON.stringify(out));
"""


@pytest.fixture(scope="module")
def dom_results():
    from piezoavc.live.bokeh_figure import _QUIET_SLIDERS, _SET_TEXT

    # installed twice, as each slider move's callback runs the code again (set_text is the
    # callback's own function; the last definition is used)
    return run_node(
        "{" + DOM_STAND_INS + "{" + _QUIET_SLIDERS + "}{" + _QUIET_SLIDERS + "}" + _SET_TEXT + DOM_CHECKS + "}"
    )


def test_slider_value_is_written_once_in_the_next_frame(dom_results):
    r = dom_results
    assert r["first"] == [1, 1]
    # nothing written during the moves; BokehJS's own methods not called for them
    assert r["before_frame"] == [0, "gain g: 1.00", 1, 1]
    assert r["frames"] == 1  # one animation frame requested for both moves
    # one setHandle with the last value (the stepping and events are noUiSlider's), the value's
    # text replaced in the kept span, the tooltip hidden as BokehJS's rebuilt one was
    assert r["after_frame"] == [[[0, 3.5, True]], "gain g: 3.50", 1, 1, ""]
    assert r["no_frame_left"] == 0


def test_slider_falls_back_to_bokehjs_when_anything_else_changes(dom_results):
    r = dom_results
    assert r["new_range"] == [2, 2, 0]  # a new range: updateOptions at once, no frame requested
    assert r["after_range"] == [2, 4]  # then the shortcut again, under the new range
    # a deferred value overtaken by a new range: written by updateOptions, not again in the frame
    assert r["stale_dropped"] == [0, 4.5]
    assert r["new_title"] == [2, "phase: 4.00"]
    assert r["tex"] == [2, "$$x$$: 5.00"]  # a TeX title: BokehJS's own method at each change
    assert r["destroyed"] == [5]  # a view removed before its frame is not written
    assert r["other_dom"] == [2, "gain g: 7.00"]  # a title of another shape: BokehJS's own method (rebuilt)


def test_read_out_text_is_written_once_in_the_next_frame(dom_results):
    r = dom_results
    assert r["text_first"] == ["At x = 1: y = 2.", "", 1]  # the model at once, the element in the frame
    assert r["text_written"] == ["At x = 1: y = 2.", 1, 0]  # innerHTML for the first text; no change event
    assert r["text_pending"] == ["At x = 3: y = 4.", "At x = 1: y = 2."]
    # the last text, written into the same text node (no innerHTML, no new node)
    assert r["text_coalesced"] == ["At x = 3: y = 4.", 1, True, 0]
    assert r["unchanged"] == 0
    assert r["markup"] == 2 and r["reference"] == 3  # markup or a character reference: innerHTML


def test_read_out_with_tex_or_without_view_is_set_as_usual(dom_results):
    r = dom_results
    assert r["tex_text"] == [1, 1]  # the model's change event (BokehJS typesets it)
    assert r["tex_left"] == "a & b"  # the pending plain text is not written over it later
    assert r["no_view"] == ["no view", 1]


def test_slider_patch_installed_once(dom_results):
    assert dom_results["installed"] is True


def test_slider_patch_without_bokehjs_widgets_does_nothing():
    from piezoavc.live.bokeh_figure import _QUIET_SLIDERS

    out = run_node(
        "{globalThis.Bokeh = {require: (name) => { throw new Error('Cannot find module ' + name); }};"
        + _QUIET_SLIDERS
        + "process.stdout.write(JSON.stringify('ok'));}"
    )
    assert out == "ok"
    assert run_node("{" + _QUIET_SLIDERS + "process.stdout.write(JSON.stringify(typeof Bokeh));}") == "undefined"
