"""The kernel-free renderer: a :class:`~piezoavc.live.spec.LiveFigure` as Bokeh + ``CustomJS``.

The curves are recomputed in the reader's browser by one JavaScript function generated
from the figure's SymPy model (:func:`js_model`); the glue written here only passes the
slider values to it, masks the curves where the model is not valid, moves the read-out
markers and evaluates the declared limits, exactly as :func:`piezoavc.live.spec.evaluate`
and :func:`~piezoavc.live.spec.limit_status` do in Python.

Model names (``name=``) are stable, for the browser tests: ``<key>-figure`` (root),
``<key>-curves`` (plotted source), ``<key>-marker``, ``<key>-<parameter>`` (sliders),
``<key>-readout``, ``<key>-status``, ``<key>-shade``, ``<key>-band<i>`` (the shaded
part of the axis where limit i holds along it); the root's ``tags`` hold the
figure key, the initial slider values, the model builder's import path and the fixed
inputs as JSON.
"""

from __future__ import annotations

import json
import math
from functools import cache

from ..style import COLORS
from .spec import LiveFigure, MarginLimit, TableLimit, evaluate

__all__ = ["js_model", "render"]

TOOLS = "pan,box_zoom,wheel_zoom,reset,save"
_DASH = {"solid": "solid", "dashed": "dashed", "dotted": "dotted", "dashdot": "dashdot"}

# Shared JavaScript helpers: number formats of spec.format_number, np.interp's semantics.
_HELPERS = """
const SUPERSCRIPT = {"-": "⁻", "0": "⁰", "1": "¹", "2": "²", "3": "³", "4": "⁴", "5": "⁵", "6": "⁶", "7": "⁷", "8": "⁸", "9": "⁹"};
const power = (v, digits) => {
  if (v === 0) return "0";
  let e = Math.floor(Math.log10(Math.abs(v)));
  let m = Number((v / Math.pow(10, e)).toFixed(digits - 1));
  if (Math.abs(m) >= 10) { m /= 10; e += 1; }
  if (e >= -3 && e <= 4) return v.toFixed(Math.max(digits - 1 - e, 0));
  return m.toFixed(digits - 1) + " × 10" + String(e).split("").map(c => SUPERSCRIPT[c]).join("");
};
const fmt = (v, style) => {
  if (!isFinite(v)) return "–";
  const kind = style[0], digits = parseInt(style.slice(1));
  return kind === "f" ? v.toFixed(digits) : kind === "e" ? v.toExponential(digits)
    : kind === "p" ? power(v, digits) : v.toPrecision(digits);
};
const interp = (x, xs, ys) => {
  const n = xs.length;
  if (x <= xs[0]) return ys[0];
  if (x >= xs[n - 1]) return ys[n - 1];
  let i = 0;
  while (xs[i + 1] < x) i++;
  if (x === xs[i]) return ys[i];
  if (x === xs[i + 1]) return ys[i + 1];
  return ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i]);
};
"""

# A read-out or badge Div's new text, written into the Div's element in the page. Setting
# ``div.text`` makes BokehJS build the Div's element again and lay out the whole figure
# (the column, the sliders, the plot's axes: ``LayoutDOMView.rerender`` ->
# ``compute_layout`` of the root), which took most of a slider move's redraw. Here the
# model's ``text`` is set without the change event (so that it always holds what the page
# shows) and only the text of the Div's element is replaced; the browser lays out that
# element in its next frame, and if its size changes (one more line) BokehJS's resize
# observer lays the figure out again, as before. An unchanged text is not written. Where
# the Div has no view (the document's first callbacks; no BokehJS, as in the tests run by
# Node) or the text holds TeX, which BokehJS typesets, the text is set as usual. The Div's
# view is looked up once (``Bokeh.index.find_one`` walks every view of the page) and kept
# while it lives (a page-wide WeakMap keyed by the Div model). A plain text (no markup, no
# character reference: what ``innerHTML`` would parse into one text node) replaces the data
# of the element's one text node instead, the same DOM without the HTML parser and without
# a new node to style. The element is written in the next animation frame, once for all
# the moves made before it (the model's text is set at once): BokehJS paints the plot in
# that frame too (``request_paint``), so the read-out appears with the curves it
# describes, and the browser lays out the page once for both. (A slider dragged with the
# mouse moves in the frame's input events, before its animation frame callbacks: the text
# appears in the same frame as before.)
_SET_TEXT = """
const DIV_VIEWS = globalThis.piezoavc_div_views || (globalThis.piezoavc_div_views = new WeakMap());
const TEXTS = globalThis.piezoavc_texts || (globalThis.piezoavc_texts = {pending: new Map(), scheduled: false});
const div_view = (div) => {
  let view = DIV_VIEWS.get(div);
  if (view == null || view.is_destroyed || view.model !== div) {
    view = typeof Bokeh === "undefined" || Bokeh.index == null ? null : Bokeh.index.find_one(div);
    if (view != null) DIV_VIEWS.set(div, view);
  }
  return view;
};
const plain_view = (div, view, text) => view != null && view.markup_el != null && !div.render_as_text
  && typeof view.contains_tex_string === "function" && !view.contains_tex_string(text);
const write_text = (view, text) => {
  const el = view.markup_el, node = el.firstChild;
  if (node != null && node === el.lastChild && node.nodeType === 3 && text !== "" && !/[<&\\r\\0]/.test(text)) {
    node.data = text;
  } else {
    el.innerHTML = text;
  }
};
const write_texts = () => {
  TEXTS.scheduled = false;
  const pending = [...TEXTS.pending];
  TEXTS.pending.clear();
  for (const [div, view] of pending) {
    if (!view.is_destroyed && view.model === div && plain_view(div, view, div.text)) write_text(view, div.text);
  }
};
const set_text = (div, text) => {
  if (div.text === text) return;
  const view = div_view(div);
  if (!plain_view(div, view, text)) {
    TEXTS.pending.delete(div);
    div.text = text;
    return;
  }
  div.setv({text}, {silent: true});
  if (typeof requestAnimationFrame !== "function") {
    write_text(view, text);
    return;
  }
  TEXTS.pending.set(div, view);
  if (!TEXTS.scheduled) {
    TEXTS.scheduled = true;
    requestAnimationFrame(write_texts);
  }
};
"""

# New curve values written into the plotted columns, then one change event. Assigning a new
# ``data`` object instead makes BokehJS compare it with the old one, look for models in it
# (and schedule a recount of the document's models), send a document change event and, as
# each renderer's CDSView listens to both the source's ``change`` and its ``data``
# property, compute every renderer's view indices twice. ``src.change.emit()`` after an
# in-place update is BokehJS's documented way to have a source redrawn; the renderers copy
# the columns when they update, so no view keeps the arrays written here. The columns are
# replaced as before when their length or type does not allow that (the first call).
_UPDATE_COLUMNS = """
const update_columns = (source, columns) => {
  const data = source.data;
  let in_place = true;
  for (const k of CURVES) {
    const column = data[k];
    if (!(column instanceof Float64Array) || column.length !== columns[k].length || column === columns[k]) in_place = false;
  }
  if (in_place) {
    for (const k of CURVES) data[k].set(columns[k]);
    source.change.emit();
  } else {
    const fresh = {x: data.x};
    for (const k of CURVES) fresh[k] = columns[k];
    source.data = fresh;
  }
};
const update_marker = (source, x, y, color) => {
  const data = source.data;
  if (Array.isArray(data.x) && Array.isArray(data.y) && data.x.length === x.length && data.y.length === y.length
      && data.color === color) {
    for (let i = 0; i < x.length; i++) { data.x[i] = x[i]; data.y[i] = y[i]; }
    source.change.emit();
  } else {
    source.data = {x, y, color};
  }
};
"""

# BokehJS 3.9 writes the text of every renderer's ``position`` style sheet (and of the
# plot's CSS-variable sheets) at every paint, unchanged or not (``RendererView.update_position``
# -> ``InlineStyleSheet.replace`` -> ``style.textContent = css``). Each write makes the
# browser collect the page's style sheets again, and the next renderer's first CSS lookup
# (``getComputedStyle``, for a ``--bk-*`` variable) recalculates the styles: that was a third
# of a slider move's repaint. Writing a text equal to the sheet's is skipped, which changes
# nothing the page shows; a changed text is written as before. The text last written is
# kept on the sheet (BokehJS writes its element only here), as reading the element's
# ``textContent`` back at every paint cost more than the comparison. Installed once per page (the
# prototype is BokehJS's own, shared by its documents); without BokehJS (Node) it does nothing.
_QUIET_STYLES = """
if (typeof Bokeh !== "undefined" && typeof Bokeh.require === "function") {
  const sheet = Bokeh.require("core/dom").InlineStyleSheet;
  const proto = sheet == null ? null : sheet.prototype;
  if (proto != null && typeof proto._update === "function" && !proto._update.piezoavc_unchanged_skipped) {
    const write = proto._update;
    const update = function (css) {
      if (this.el != null && this.piezoavc_css === css) return;
      write.call(this, css);
      this.piezoavc_css = css;
    };
    update.piezoavc_unchanged_skipped = true;
    proto._update = update;
  }
}
"""

# BokehJS 3.9 checks at every repaint whether an axis still fits its side panel
# (``PlotView._invalidate_layout_if_needed`` -> ``SideLayout.has_size_changed`` ->
# ``AxisView.get_size``), and again within the paint when a data change has asked for the
# data ranges to be updated: each check computes the ticks, formats every tick label,
# looks up its CSS text properties and measures it. That was half of a slider move's
# repaint, and a slider changes nothing it depends on. The size is kept here while what
# it is computed from is unchanged: the axis's range and cross range (start, end), its
# location, the panel's side, the axis model and its ticker and formatter (any change of
# theirs forgets the size), and whether its label views have finished (a TeX label that
# is typeset later changes the size). A pan, zoom, reset or any property change measures
# as before. (Page CSS that changes the ``--bk-*`` text variables while the ranges stay is
# seen at the next range change or resize, as the axes, on the overlay layer, are
# repainted only then.) Installed once per page; without BokehJS (Node) it does nothing.
_AXIS_SIZE = """
if (typeof Bokeh !== "undefined" && typeof Bokeh.require === "function") {
  const module = Bokeh.require("models/axes/axis");
  const proto = module == null || module.AxisView == null ? null : module.AxisView.prototype;
  if (proto != null && typeof proto.get_size === "function" && !proto.get_size.piezoavc_kept) {
    const measure = proto.get_size;
    const sizes = new WeakMap();
    const finished = (view) => view == null || typeof view.has_finished !== "function" || view.has_finished();
    const get_size = function () {
      const model = this.model;
      let state = sizes.get(this);
      if (state === undefined) {
        state = {key: null, size: null, watched: new Set()};
        sizes.set(this, state);
      }
      for (const watched of [model, model.ticker, model.formatter]) {
        if (watched != null && !state.watched.has(watched)) {
          state.watched.add(watched);
          this.connect(watched.change, () => { state.key = null; });
        }
      }
      const [range, cross] = this.ranges;
      let labels = finished(this._axis_label_view);
      for (const view of this._major_label_views.values()) labels = labels && finished(view);
      const key = [range.start, range.end, cross.start, cross.end, this.loc, this.panel.side, model.visible,
                   model.fixed_location, model.ticker, model.formatter, labels];
      const kept = state.key;
      if (kept !== null && kept.length === key.length && kept.every((v, i) => v === key[i] || (v !== v && key[i] !== key[i]))) {
        return {...state.size};
      }
      const size = measure.call(this);
      state.key = key;
      state.size = {...size};
      return size;
    };
    get_size.piezoavc_kept = true;
    proto.get_size = get_size;
  }
}
"""

# Two more of BokehJS 3.9's per-paint computations, kept while their inputs are unchanged:
# a grid's tick lines (``GridView.grid_coords``: the ticker run again at every paint) and a
# marker glyph's visible points (``MarkerView._mask_data``, the reference stars and crosses:
# four Range1d models built and a spatial-index query at every paint). A grid's coordinates
# are kept under its ranges' start, end, min and max, its bounds and cross bounds, its
# ticker and the axes' bounds (its model's and its ticker's change events forget them); the
# marker's points under its spatial index (rebuilt whenever its data change), the frame's
# screen extent, the scales' ranges and the marker size. Callers only read what these
# return. Installed once per page; without BokehJS (Node) it does nothing.
_KEPT_GEOMETRY = """
if (typeof Bokeh !== "undefined" && typeof Bokeh.require === "function") {
  const same = (a, b) => a !== null && a.length === b.length
    && a.every((v, i) => v === b[i] || (v !== v && b[i] !== b[i]));
  const grid_module = Bokeh.require("models/grids/grid");
  const grid = grid_module == null || grid_module.GridView == null ? null : grid_module.GridView.prototype;
  if (grid != null && typeof grid.grid_coords === "function" && !grid.grid_coords.piezoavc_kept) {
    const compute = grid.grid_coords;
    const kept = new WeakMap();
    const grid_coords = function (location, exclude_ends = true) {
      const model = this.model;
      let state = kept.get(this);
      if (state === undefined) {
        state = {entries: new Map(), watched: new Set()};
        kept.set(this, state);
      }
      const ticker = model.get_ticker();
      for (const watched of [model, ticker]) {
        if (watched != null && !state.watched.has(watched)) {
          state.watched.add(watched);
          this.connect(watched.change, () => state.entries.clear());
        }
      }
      const [range, cross] = this.ranges();
      const key = [range.start, range.end, range.min, range.max, cross.start, cross.end, cross.min, cross.max,
                   ...this.computed_bounds(), String(model.bounds), String(model.cross_bounds), ticker];
      const name = location + ":" + exclude_ends;
      const entry = state.entries.get(name);
      if (entry !== undefined && same(entry.key, key)) return entry.coords;
      const coords = compute.call(this, location, exclude_ends);
      state.entries.set(name, {key, coords});
      return coords;
    };
    grid_coords.piezoavc_kept = true;
    grid.grid_coords = grid_coords;
  }
  const marker_module = Bokeh.require("models/glyphs/marker");
  const marker = marker_module == null || marker_module.MarkerView == null ? null : marker_module.MarkerView.prototype;
  if (marker != null && typeof marker._mask_data === "function" && !marker._mask_data.piezoavc_kept) {
    const mask = marker._mask_data;
    const kept = new WeakMap();
    const _mask_data = function () {
      const {x_target, y_target} = this.renderer.plot_view.frame;
      const {xscale, yscale} = this.renderer;
      const key = [this.index, x_target.start, x_target.end, y_target.start, y_target.end, xscale,
                   xscale.source_range.start, xscale.source_range.end, xscale.target_range.start, xscale.target_range.end,
                   yscale, yscale.source_range.start, yscale.source_range.end, yscale.target_range.start,
                   yscale.target_range.end, this.max_size];
      const entry = kept.get(this);
      if (entry !== undefined && same(entry.key, key)) return entry.indices;
      const indices = mask.call(this);
      kept.set(this, {key, indices});
      return indices;
    };
    _mask_data.piezoavc_kept = true;
    marker._mask_data = _mask_data;
  }
}
"""


# A slider's own update at each new value (BokehJS 3.9's ``AbstractSliderView``): on a value
# change it calls noUiSlider's ``updateOptions`` with the whole range, which parses the
# options again and removes and rebuilds the handle's tooltip element, and it empties the
# title and builds its text and value ``<span>`` again, in the middle of the callback; the
# browser then lays out, paints and composites the page for those nodes in the frame of
# the move, and again for the plot that BokehJS paints in the next one. Here, while the
# options other than the value are those last given to the same noUiSlider (range, step:
# compared as JSON, only when they are plain data) and the slider has one handle, the value
# is set with noUiSlider's ``setHandle`` (the same stepping, the same ``update`` and ``set``
# events, which write the tooltip's text and the ARIA values; no animation, as after
# ``updateOptions``) and the tooltip is hidden as the rebuilt one was; while the title and
# ``show_value`` are unchanged and the title holds no TeX, only the value's text in the kept
# ``<span>`` is replaced. Both are written in the next animation frame, once for all the
# values set before it, with the plot's paint and the read-out's text (``_SET_TEXT``); a
# reader's drag moves the handle itself (noUiSlider, in the input event). Any other case
# (a first update, a new range or step, a range slider, another DOM, no animation frames)
# runs BokehJS's own method at once. Installed once per page; without BokehJS (Node) or its
# widgets it does nothing.
_QUIET_SLIDERS = """
if (typeof Bokeh !== "undefined" && typeof Bokeh.require === "function") {
  let module = null;
  try { module = Bokeh.require("models/widgets/sliders/abstract_slider"); } catch (error) { module = null; }
  const proto = module == null || module.AbstractSliderView == null ? null : module.AbstractSliderView.prototype;
  if (proto != null && typeof proto._update_slider === "function" && typeof proto._update_title === "function"
      && !proto._update_slider.piezoavc_value_only) {
    const plain = (v) => v === null || typeof v === "number" || typeof v === "string" || typeof v === "boolean"
      || (Array.isArray(v) && v.every(plain))
      || (typeof v === "object" && Object.getPrototypeOf(v) === Object.prototype && Object.values(v).every(plain));
    const given = new WeakMap(), titles = new WeakMap(), later = new Map();
    let scheduled = false;
    const options_key = (view) => {
      const rest = {...view._calc_to()};
      delete rest.start;
      return view._noUiSlider != null && plain(rest) ? JSON.stringify(rest) : null;
    };
    const handle_settable = (view) => {
      const slider = view._noUiSlider, key = options_key(view);
      return key !== null && given.get(slider) === key && view._calc_to().start.length === 1
        && typeof slider.setHandle === "function" && view.slider_el != null;
    };
    const title_settable = (view) => {
      const el = view.title_el, kept = titles.get(view);
      return kept !== undefined && kept.el === el && kept.title === view.model.title && view.model.show_value === true
        && el.childNodes.length === 2 && el.lastChild === kept.span && kept.span.childNodes.length === 1
        && kept.span.firstChild.nodeType === 3 && el.style.display === "";
    };
    const update_slider_of = proto._update_slider, update_title_of = proto._update_title;
    const update_slider_now = (view) => {
      update_slider_of.call(view);
      const key = options_key(view);
      if (key !== null) given.set(view._noUiSlider, key);
    };
    const update_title_now = (view) => {
      update_title_of.call(view);
      const el = view.title_el, model = view.model, title = model.title, span = el == null ? null : el.lastChild;
      if (span != null && model.show_value === true && typeof title === "string" && title.length > 0
          && !view.contains_tex_string(title) && el.childNodes.length === 2 && span.nodeType === 1
          && span.childNodes.length === 1 && span.firstChild.nodeType === 3) {
        titles.set(view, {el, title, span});
      } else {
        titles.delete(view);
      }
    };
    const write = (view, what) => {
      if (what.handle) {
        if (handle_settable(view)) {
          view._noUiSlider.setHandle(0, view._calc_to().start[0], true);
          for (const tip of view.slider_el.querySelectorAll(".noUi-tooltip")) if (tip.style.display !== "") tip.style.display = "";
        } else {
          update_slider_now(view);
        }
      }
      if (what.title) {
        if (title_settable(view)) {
          const span = titles.get(view).span;
          const pretty = view._calc_to().start.map((v) => view.pretty(v)).join(" .. ");
          if (span.firstChild.data !== pretty) span.firstChild.data = pretty;
        } else {
          update_title_now(view);
        }
      }
    };
    const write_later = () => {
      scheduled = false;
      const pending = [...later];
      later.clear();
      for (const [view, what] of pending) if (!view.is_destroyed) write(view, what);
    };
    const defer = (view, part) => {
      if (typeof requestAnimationFrame !== "function") {
        write(view, {[part]: true});
        return;
      }
      const what = later.get(view) || {handle: false, title: false};
      what[part] = true;
      later.set(view, what);
      if (!scheduled) {
        scheduled = true;
        requestAnimationFrame(write_later);
      }
    };
    // BokehJS's method for `part`: deferred while the shortcut applies, else at once (and a
    // deferred write of that part, now stale, dropped)
    const method = (part, settable, now) => function () {
      if (settable(this)) {
        defer(this, part);
      } else {
        if (later.has(this)) later.get(this)[part] = false;
        now(this);
      }
    };
    const update_slider = method("handle", handle_settable, update_slider_now);
    const update_title = method("title", title_settable, update_title_now);
    update_slider.piezoavc_value_only = true;
    proto._update_slider = update_slider;
    proto._update_title = update_title;
  }
}
"""


@cache
def js_model(builder):
    """The JavaScript function of a figure's model (generated once per process, kept on disk:
    ``piezoavc.live._cache``)."""
    from ._cache import js_function

    model = builder()
    return js_function(f"{model.name}_model", model.arguments, model.outputs, vector_arguments=(model.sampled,))


def _slider(figure: LiveFigure, parameter, value):
    from bokeh.models import Slider

    fmt = "0" if parameter.digits == 0 else "0[.]" + "0" * parameter.digits
    return Slider(
        start=parameter.low,
        end=parameter.high,
        value=value,
        step=parameter.step,
        title=parameter.title,
        format=fmt,
        name=f"{figure.key}-{parameter.name}",
        sizing_mode="stretch_width",
    )


def _legend(items):
    """A static HTML legend of ``(kind, color, label)``, kind line/dashed/dotted/star/x/dot.

    Not a Bokeh ``Legend``: BokehJS rebuilds a legend's DOM at every repaint, which costs
    more than the rest of a slider move's redraw.
    """
    from bokeh.models import Div

    def swatch(kind, color):
        if kind in ("solid", "dashed", "dotted", "dashdot"):
            style = {"solid": "solid", "dashed": "dashed", "dotted": "dotted", "dashdot": "dashed"}[kind]
            return (
                f'<span style="display:inline-block;width:26px;vertical-align:middle;'
                f'border-top:2px {style} {color}"></span>'
            )
        symbol = {"star": "★", "x": "✕"}.get(kind, "●")
        return f'<span style="color:{color};font-size:1.1em;vertical-align:middle">{symbol}</span>'

    html = "&emsp;".join(
        f'<span style="white-space:nowrap">{swatch(k, c)}&nbsp;{label}</span>' for k, c, label in items if label
    )
    return Div(text=f'<div style="font-size:0.85em;line-height:1.7">{html}</div>', sizing_mode="stretch_width")


def _plot(figure: LiveFigure):
    from bokeh.plotting import figure as bokeh_figure

    plot = bokeh_figure(
        height=340,
        sizing_mode="stretch_width",
        tools=TOOLS,
        x_axis_label=figure.x.title,
        y_axis_label=figure.y.title,
        x_range=(figure.x.low, figure.x.high),
        y_range=(figure.y.low, figure.y.high),
        x_axis_type="log" if figure.x.log else "linear",
        y_axis_type="log" if figure.y.log else "linear",
    )
    plot.toolbar.logo = None
    plot.axis.axis_label_text_font_size = "12px"
    plot.axis.major_label_text_font_size = "11px"
    # The axes on the canvas's overlay layer, above the plot (as at their default "guide"
    # level, which is drawn after the glyphs): a slider move changes only glyph data, and
    # BokehJS then repaints only the primary layer (grid, glyphs, annotations), leaving the
    # axes' ticks and labels as painted, instead of laying out and measuring every tick
    # label again at each move. A change of range (pan, zoom, reset) or of size repaints
    # both layers, as before. Axes lie outside the frame (no clipping, as at "guide").
    plot.axis.level = "overlay"
    # Likewise the plot's (empty) title, which is painted at every repaint of its layer.
    if plot.title is not None:
        plot.title.level = "overlay"
    return plot


def _draw_references(plot, figure: LiveFigure):
    from bokeh.models import ColumnDataSource, Span

    items = []
    for reference in figure.references:
        color = COLORS.get(reference.color, reference.color)
        dash = _DASH.get(reference.dash, "dashed")
        if isinstance(reference.x, tuple) and isinstance(reference.y, tuple):
            source = ColumnDataSource({"x": list(reference.x), "y": list(reference.y)})
            if reference.marker:
                plot.scatter(
                    "x",
                    "y",
                    source=source,
                    marker="star" if reference.marker == "star" else "x",
                    size=12,
                    color=color,
                    line_color="black" if reference.marker == "star" else color,
                )
                items.append((reference.marker, color, reference.label))
            else:
                plot.line("x", "y", source=source, color=color, line_dash=dash, alpha=0.55, line_width=1.3)
                items.append((reference.dash, color, reference.label))
        else:
            vertical = reference.y is None
            plot.add_layout(
                Span(
                    location=float(reference.x if vertical else reference.y),
                    dimension="height" if vertical else "width",
                    line_color=color,
                    line_dash=dash,
                    line_width=1.2,
                )
            )
            items.append((reference.dash, color, reference.label))
    return items


def _limit_code(figure: LiveFigure, index: int, limit) -> tuple[str, dict]:
    """JavaScript that sets ``reached``/``text`` like :func:`spec.limit_status`, and band ``index``."""
    on_x = figure.x.name
    args = {}
    if isinstance(limit, MarginLimit):
        boundary = f"at.{limit.boundary}[0]" if limit.boundary else "NaN"
        symbol = figure.parameter(limit.boundary_parameter).symbol if limit.boundary else ""
        unit = figure.parameter(limit.boundary_parameter).unit if limit.boundary else ""
        code = f"""
{{
  const m = at.{limit.margin}[0], b = {boundary};
  if (reached === null && m <= 0) {{
    reached = {json.dumps(limit.message)};
    text = reached + ": " + {json.dumps(limit.margin_label)} + " = " + fmt(m, "g4") + " {limit.unit} ≤ 0";
    if (isFinite(b)) text += " (boundary {symbol} = " + fmt(b, "g4") + " {unit})";
  }}
  {
            f"bands[{index}].left = isFinite(b) ? b : 0; bands[{index}].visible = isFinite(b);"
            if limit.boundary and limit.boundary_parameter == on_x
            else ""
        }
}}"""
        return code, args
    if isinstance(limit, TableLimit):
        table = f"table{index}"
        args[table] = {"xs": list(limit.values), "ys": [None if not math.isfinite(v) else v for v in limit.boundaries]}
        parameter = figure.parameter(limit.compared)
        code = f"""
{{
  const ys = {table}.ys.map(v => v === null ? NaN : v);
  const b = interp(v.{limit.along}, {table}.xs, ys);
  if (reached === null && isFinite(b) && v.{limit.compared} >= b) {{
    reached = {json.dumps(limit.message)};
    text = reached + ": {parameter.symbol} = " + fmt(v.{limit.compared}, "g4") + " ≥ " + fmt(b, "g4") + " {
            parameter.unit
        }";
  }}
  {
            f"bands[{index}].left = isFinite(b) ? b : 0; bands[{index}].visible = isFinite(b);"
            if limit.compared == on_x
            else ""
        }
}}"""
        return code, args
    raise ValueError(f"unknown limit {limit!r}")


def render(figure: LiveFigure, **given):
    """The Bokeh layout of ``figure`` at the initial slider values ``given`` (else defaults)."""
    from bokeh.document import Document
    from bokeh.events import DocumentReady
    from bokeh.layouts import column
    from bokeh.models import BoxAnnotation, ColumnDataSource, CustomJS, Div, GlyphRenderer

    if not isinstance(figure, LiveFigure):
        raise ValueError(f"figure must be a piezoavc.live.LiveFigure; got {type(figure).__name__}")
    values = figure.values(**given)
    model = figure.model()
    function = js_model(figure.model)
    key = figure.key
    grid = figure.grid()
    out = evaluate(figure, grid, **values)
    source = ColumnDataSource({"x": grid, **{c.output: out[c.output] for c in figure.curves}}, name=f"{key}-curves")

    plot = _plot(figure)
    shade = BoxAnnotation(
        fill_color=COLORS["unstable"], fill_alpha=0.7, visible=False, level="underlay", name=f"{key}-shade"
    )
    plot.add_layout(shade)
    bands = []
    for index, _ in enumerate(figure.limits):
        band = BoxAnnotation(
            left=figure.x.low,
            fill_color=COLORS["unstable"],
            fill_alpha=0.7,
            visible=False,
            level="underlay",
            line_color=COLORS["limit"],
            line_width=1,
            name=f"{key}-band{index}",
        )
        plot.add_layout(band)
        bands.append(band)
    items = _draw_references(plot, figure)
    for curve in figure.curves:
        plot.line(
            "x",
            curve.output,
            source=source,
            color=COLORS.get(curve.color, curve.color),
            line_width=2,
            line_dash=_DASH.get(curve.dash, "solid"),
        )
    items = [(c.dash, COLORS.get(c.color, c.color), c.label) for c in figure.curves] + items
    marker = None
    colors = [COLORS.get(c.color, c.color) for c in figure.curves]
    if figure.readout:
        at = evaluate(figure, [values[figure.readout.name]], **values)
        marker = ColumnDataSource(
            {
                "x": [values[figure.readout.name]] * len(colors),
                "y": [float(at[c.output][0]) for c in figure.curves],
                "color": colors,
            },
            name=f"{key}-marker",
        )
        # Dots of 9 px drawn as ellipses of 9 screen pixels, which look as Scatter's circles
        # of size 9: BokehJS's Scatter (and Circle) look up the visible points in a spatial
        # index at every paint, building four Range1d models to do so, which cost more than
        # the rest of painting the read-out markers; an ellipse is drawn without that.
        plot.ellipse(
            "x",
            "y",
            source=marker,
            width=9,
            height=9,
            width_units="screen",
            height_units="screen",
            fill_color="color",
            line_color="black",
        )
        items.append(("dot", "#444444", f"read-out {figure.readout.symbol}"))

    parameters = list(figure.parameters) + ([figure.readout] if figure.readout else [])
    sliders = {p.name: _slider(figure, p, values[p.name]) for p in parameters}
    readout = Div(text="", name=f"{key}-readout", sizing_mode="stretch_width")
    status = Div(text="", name=f"{key}-status", sizing_mode="stretch_width")

    slider_args = {f"s_{name}": slider for name, slider in sliders.items()}
    gather = "const v = {" + ", ".join(f"{name}: s_{name}.value" for name in sliders) + "};"
    fixed = ", ".join(repr(float(figure.fixed[name])) for name in model.fixed)
    call_arguments = ", ".join([*(f"v.{name}" for name in model.parameters), *([fixed] if fixed else [])])
    readout_x = f"v.{figure.readout.name}" if figure.readout else repr(float(grid[0]))
    curves = json.dumps([c.output for c in figure.curves])
    mask = (
        "for (let i = 0; i < n; i++) if (!(valid[i] > 0)) for (const k of CURVES) out[k][i] = NaN;"
        if figure.valid
        else ""
    )
    compute = f"""
{_HELPERS}
{_SET_TEXT}
{_QUIET_STYLES}
{_AXIS_SIZE}
{_KEPT_GEOMETRY}
{_QUIET_SLIDERS}
{_UPDATE_COLUMNS}
{function.source}
{gather}
const CURVES = {curves};
const call = xs => {function.name}(xs, {call_arguments});
const at = call([{readout_x}]);
"""
    limits_code, limit_args = [], {}
    for index, limit in enumerate(figure.limits):
        code, args = _limit_code(figure, index, limit)
        limits_code.append(code)
        limit_args.update(args)
    limits_js = 'let reached = null, text = "";\n' + "\n".join(limits_code)
    fast = (
        compute
        + f"""
const xs = src.data.x, n = xs.length, out = call(xs);
{"const valid = out." + figure.valid + ";" if figure.valid else ""}
{mask}
update_columns(src, out);
{limits_js}
const ok = {"at." + figure.valid + "[0] > 0" if figure.valid else "true"};
if (marker !== null) update_marker(marker, ok ? CURVES.map(() => {readout_x}) : [], ok ? CURVES.map(k => at[k][0]) : [],
  ok ? colors : []);
shade.visible = reached !== null && !bands.some(b => b.visible);
"""
    )
    unit = "" if not figure.readout or figure.readout.unit == "–" else " " + figure.readout.unit
    parts = (
        ' + ", " + '.join(
            f'"{label} = " + fmt(at.{output}[0], "{style}") + "{(" " + u) if u else ""}"'
            for output, label, u, style in figure.readout_outputs
        )
        or '""'
    )
    head = (
        f'"At {figure.readout.symbol} = " + {readout_x}.toFixed({figure.readout.digits}) + "{unit}: "'
        if figure.readout
        else '""'
    )
    # Outside the model's validity the read-out shows "–", as spec.readout_text does (a rhombus
    # with b >= 2a, say, has no stiffness: its closed form would print a negative F^s).
    invalid = (
        f"if (!(at.{figure.valid}[0] > 0)) for (const k of Object.keys(at)) at[k] = [NaN];" if figure.valid else ""
    )
    texts = (
        invalid
        + f"""
set_text(readout, {head} + {parts} + ".");
set_text(status, reached === null ? '<span class="piezoavc-ok">within the model\\'s limits</span>'
  : '<span class="piezoavc-limit" style="background:{COLORS["unstable"]};border-left:4px solid {COLORS["limit"]};padding:2px 6px">⚠ ' + text + '</span>');
"""
    )
    # The read-out and the limit badge follow the drag (issue 17): the fast callback, which
    # already has ``at`` and ``reached``, sets them too; the slow one keeps them right on release.
    fast += texts
    slow = compute + limits_js + texts
    args = dict(
        src=source,
        marker=marker,
        readout=readout,
        status=status,
        shade=shade,
        bands=bands,
        colors=colors,
        **slider_args,
        **limit_args,
    )
    fast_callback, slow_callback = CustomJS(args=args, code=fast), CustomJS(args=args, code=slow)
    for slider in sliders.values():
        slider.js_on_change("value", fast_callback)
        slider.js_on_change("value_throttled", slow_callback)

    title = Div(text=f"<b>{figure.title}</b>", sizing_mode="stretch_width")
    controls = column(*sliders.values(), status, readout, sizing_mode="stretch_width")
    layout = column(
        title, _legend(items), plot, controls, name=f"{key}-figure", sizing_mode="stretch_width", max_width=900
    )
    # No selection, hover or mute: without those glyph variants BokehJS maps each new
    # column once instead of five times at every slider move.
    for renderer in layout.select({"type": GlyphRenderer}):
        renderer.selection_glyph = renderer.nonselection_glyph = None
        renderer.hover_glyph = renderer.muted_glyph = None
    # What a test needs to evaluate the same model in Python (spec.evaluate_model).
    builder = f"{figure.model.__module__}:{figure.model.__qualname__}"
    layout.tags = [
        json.dumps(
            {
                "piezoavc_live": key,
                "values": values,
                "model": builder,
                "fixed": dict(figure.fixed),
                "valid": figure.valid,
                "curves": [c.output for c in figure.curves],
            }
        )
    ]
    document = Document()
    document.add_root(layout)
    document.js_on_event(DocumentReady, fast_callback)
    document.js_on_event(DocumentReady, slow_callback)
    return layout
