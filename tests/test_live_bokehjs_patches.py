"""The live figures' changes to BokehJS's per-paint work, run by Node against stand-ins.

:mod:`piezoavc.live.bokeh_figure` installs, from its CustomJS, versions of four BokehJS 3.9
methods that keep what they computed while its inputs are unchanged: the axis size check
(``AxisView.get_size``), a grid's tick lines (``GridView.grid_coords``), a marker glyph's
visible points (``MarkerView._mask_data``) and style-sheet writes
(``InlineStyleSheet._update``). What the reader sees is checked in the browser
(``tests_browser``); here, with stand-in classes of the same shape, each kept value must be
computed again whenever one of its inputs changes (a range, a model change event, a label
that finished typesetting, a rebuilt spatial index, the frame), and the installation must
be done once however often the callback runs.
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
