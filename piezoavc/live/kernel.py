"""The kernel renderer: a :class:`~piezoavc.live.spec.LiveFigure` as ipywidgets + matplotlib.

A slider move must show its new image within 50 ms (``benchmarks/bench_sliders.py``).
So nothing static is drawn twice: the axes, ticks, labels, legend and reference curves
are rendered once into an Agg buffer, and a move only restores that buffer, draws the
live artists (curves, markers, shading) onto it (blitting) and encodes the pixels as a
PNG (``_PngEncoder``: zlib at level 1, re-deflating only the bands of rows that the
move changed, so about 1 ms of CPU instead of 3-4 ms for the whole image),
shown by an ``ipywidgets.Image`` as a ``data:`` URL (``_data_url``: the PNG in
base64, decoded by the page itself; a PNG in a binary buffer goes through a ``Blob`` and
an object URL, which in Chromium are held and read back by the browser process). The text read-out and
the limit badge are HTML widgets, not pixels. Sliders send values while dragging
(``continuous_update``), so the figure follows the drag, and the kernel does not echo
those values back (``_slider_class``): one message less per move.
"""

from __future__ import annotations

import base64
import functools
import math
import struct
import zlib

import numpy as np

from ..style import COLORS, COLUMN_WIDTH_IN, DPI
from .spec import LiveFigure, MarginLimit, TableLimit, evaluate, limit_status, readout_text

__all__ = ["KernelFigure"]

_DASH = {"solid": "-", "dashed": "--", "dotted": ":", "dashdot": "-."}
_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _png_chunk(tag: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)


def _adler32_combine(first: int, second: int, second_length: int) -> int:
    """The Adler-32 of two byte strings joined, from theirs (zlib's ``adler32_combine``)."""
    base = 65521
    rem = second_length % base
    low = first & 0xFFFF
    high = (rem * low + (first >> 16) + (second >> 16) + base - rem) % base
    low = (low + (second & 0xFFFF) + base - 1) % base
    return (high << 16) | low


class _PngEncoder:
    """8-bit RGB PNGs of successive canvases, re-deflating only the rows that changed.

    A slider move redraws curves that cover a part of the rows only: the legend, the
    x-axis and most of the plot area stay as they were (60-90 % of the image in the
    chapters' figures). So the rows are deflated in bands of :attr:`BAND` rows, each band
    a deflate stream of its own ended by a sync flush (byte-aligned, no reference to
    another band): the bands join into one valid zlib stream, whose Adler-32 is combined
    from the bands'. A band whose pixels equal the previous canvas's keeps its deflated
    bytes; the others (and every band of the first image) are deflated at zlib's level 1.
    Rows use the PNG filter "None" (type 0): at level 1 it deflates these flat-colour plots
    smaller than "Sub", and costs no arithmetic. The PNG is the same image whatever was
    cached: the bytes of a band depend on its pixels only.
    """

    BAND = 16
    _ZLIB_HEADER = b"\x78\x01"  # deflate, 32 KiB window, level 1 (header check: 0x7801 % 31 == 0)
    _FINAL_BLOCK = b"\x03\x00"  # an empty final block (fixed Huffman codes)

    def __init__(self):
        self._previous = None  # the pixels (uint32 per pixel) of the last image encoded
        self._bands: list = []  # (deflated bytes, Adler-32, length of the band's raw bytes)

    def encode(self, rgba: np.ndarray) -> bytes:
        """The PNG of ``rgba`` (height x width x 4, uint8; alpha dropped: the canvas is opaque)."""
        rgba = np.ascontiguousarray(rgba, dtype=np.uint8)
        if rgba.ndim != 3 or rgba.shape[2] != 4 or 0 in rgba.shape:
            raise ValueError(f"rgba must be a non-empty height x width x 4 array; got shape {rgba.shape}")
        height, width = rgba.shape[:2]
        pixels = rgba.view(np.uint32).reshape(height, width)
        starts = range(0, height, self.BAND)
        if self._previous is None or self._previous.shape != pixels.shape:
            changed = [True] * len(starts)
            self._bands = [None] * len(starts)
            self._previous = pixels.copy()
        else:
            rows = (pixels != self._previous).any(axis=1)
            changed = np.logical_or.reduceat(rows, np.asarray(starts)).tolist()
            np.copyto(self._previous, pixels)
        for index, start in enumerate(starts):
            if changed[index]:
                band = rgba[start : start + self.BAND]
                raw = np.empty((band.shape[0], 3 * width + 1), dtype=np.uint8)
                raw[:, 0] = 0  # filter type 0: None
                rgb = raw[:, 1:].reshape(band.shape[0], width, 3)
                for channel in range(3):  # one channel at a time: faster than one 3-byte strided copy
                    rgb[:, :, channel] = band[:, :, channel]
                deflate = zlib.compressobj(1, zlib.DEFLATED, -15)
                self._bands[index] = (
                    deflate.compress(raw) + deflate.flush(zlib.Z_SYNC_FLUSH),
                    zlib.adler32(raw),
                    raw.size,
                )
        adler = 1  # the Adler-32 of no bytes
        for _, band_adler, length in self._bands:
            adler = _adler32_combine(adler, band_adler, length)
        stream = b"".join(
            [self._ZLIB_HEADER, *(data for data, _, _ in self._bands), self._FINAL_BLOCK, struct.pack(">I", adler)]
        )
        header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8 bits, RGB, no interlace
        return _PNG_SIGNATURE + _png_chunk(b"IHDR", header) + _png_chunk(b"IDAT", stream) + _png_chunk(b"IEND", b"")


_DATA_URL_PREFIX = b"data:image/png;base64,"


def _data_url(png: bytes) -> bytes:
    """``png`` as a ``data:`` URL (ASCII bytes), the value of an ``ipywidgets.Image`` of format "url".

    ipywidgets' front end shows an image of format "png" through ``URL.createObjectURL`` of a
    ``Blob``: in Chromium both ask the browser process (which holds the blob's bytes) and the
    ``<img>`` then loads them back from it, about 10-15 ms from the message to the new
    ``src`` on a busy 2-core machine and 40 ms more to the loaded image. A ``data:`` URL is
    set as the ``src`` at once and decoded in the page: the same PNG, the same pixels, a
    third more bytes on the websocket (64 kB instead of 48 kB for chapter 4's figure).
    """
    if not png.startswith(_PNG_SIGNATURE):
        raise ValueError("png must be the bytes of a PNG image (they start with the PNG signature)")
    return _DATA_URL_PREFIX + base64.b64encode(png)


def _png(rgba: np.ndarray) -> bytes:
    """An 8-bit RGB PNG of ``rgba`` (height x width x 4, uint8), encoded afresh (no cached bands)."""
    return _PngEncoder().encode(rgba)


@functools.cache
def _slider_class(integer: bool):
    """ipywidgets' IntSlider or FloatSlider whose ``value`` the kernel does not echo back.

    ipywidgets 8 answers every value a slider sends with an ``echo_update`` message, which
    reconciles several front ends showing the same widget. Dragging one slider, the page
    already has its value: the echo is one more message per move through the server and the
    websocket, and a redundant re-render of the slider in the page, queued before the new
    image. ``echo_update=False`` (ipywidgets' own trait metadata) leaves it out; values set
    from Python are still sent as ordinary updates.
    """
    import ipywidgets as widgets

    kind = widgets.IntSlider if integer else widgets.FloatSlider
    trait = kind.class_traits()["value"]
    metadata = {key: item for key, item in trait.metadata.items() if key != "help"}
    value = type(trait)(trait.default_value, help=trait.help).tag(**metadata, echo_update=False)
    return type(kind.__name__, (kind,), {"value": value, "__doc__": kind.__doc__, "__module__": __name__})


class KernelFigure:
    """ipywidgets sliders driving a matplotlib figure of ``figure`` (a LiveFigure).

    ``values``: the initial slider values. :meth:`update` moves sliders in Python (and is
    what the widgets call); :attr:`status` is ``(message, text)`` of the limit reached,
    :meth:`png` the current image.
    """

    def __init__(self, figure: LiveFigure, **values):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        if not isinstance(figure, LiveFigure):
            raise ValueError(f"figure must be a piezoavc.live.LiveFigure; got {type(figure).__name__}")
        self.declaration = figure
        self.values = figure.values(**values)
        self.grid = figure.grid()
        self.figure = Figure(figsize=(COLUMN_WIDTH_IN, 3.9), dpi=DPI, layout="constrained")
        self.canvas = FigureCanvasAgg(self.figure)
        ax = self.ax = self.figure.add_subplot()
        ax.set_xlim(figure.x.low, figure.x.high)
        ax.set_ylim(figure.y.low, figure.y.high)
        if figure.x.log:
            ax.set_xscale("log")
        if figure.y.log:
            ax.set_yscale("log")
        ax.set_xlabel(figure.x.title)
        ax.set_ylabel(figure.y.title)
        ax.grid(alpha=0.3)
        for reference in figure.references:
            self._draw_reference(reference)
        # Live artists: animated, so that the background render leaves them out.
        self.shade = ax.axvspan(
            figure.x.low, figure.x.high, color=COLORS["unstable"], alpha=0.7, animated=True, visible=False, zorder=0
        )
        self.bands = [
            ax.axvspan(
                figure.x.low, figure.x.high, color=COLORS["unstable"], alpha=0.7, animated=True, visible=False, zorder=0
            )
            for _ in figure.limits
        ]
        self.lines = {
            curve.output: ax.plot(
                self.grid,
                np.full(self.grid.shape, np.nan),
                color=COLORS.get(curve.color, curve.color),
                ls=_DASH.get(curve.dash, "-"),
                lw=1.8,
                label=curve.label,
                animated=True,
                gid=curve.output,
            )[0]
            for curve in figure.curves
        }
        self.markers = {
            curve.output: ax.plot(
                [],
                [],
                ls="none",
                marker="o",
                ms=6,
                mec="black",
                color=COLORS.get(curve.color, curve.color),
                animated=True,
            )[0]
            for curve in figure.curves
        }
        handles, labels = ax.get_legend_handles_labels()
        self.figure.legend(
            handles, labels, loc="outside upper center", ncols=3 if len(labels) <= 6 else 2, fontsize=8.5, frameon=False
        )
        self.canvas.draw()
        # The layout is final: a move only blits, so nothing may move the axes again.
        self.figure.set_layout_engine(None)
        self.background = self.canvas.copy_from_bbox(self.figure.bbox)
        self._encoder = _PngEncoder()
        self.status = (None, "")
        self._image = self._readout = self._badge = None
        self.update()

    def _draw_reference(self, reference):
        color = COLORS.get(reference.color, reference.color)
        style = _DASH.get(reference.dash, "--")
        if isinstance(reference.x, tuple) and isinstance(reference.y, tuple):
            if reference.marker:
                self.ax.plot(
                    reference.x,
                    reference.y,
                    ls="none",
                    marker="*" if reference.marker == "star" else "x",
                    ms=10,
                    color=color,
                    mec="black" if reference.marker == "star" else color,
                    label=reference.label,
                )
            else:
                self.ax.plot(reference.x, reference.y, ls=style, color=color, alpha=0.55, lw=1.1, label=reference.label)
        elif reference.y is None:
            self.ax.axvline(reference.x, ls=style, color=color, lw=1.0, label=reference.label or None)
        else:
            self.ax.axhline(reference.y, ls=style, color=color, lw=1.0, label=reference.label or None)

    def update(self, **changes) -> dict[str, np.ndarray]:
        """Move sliders (``name=value``, checked), recompute and redraw; returns the outputs."""
        figure = self.declaration
        values = figure.values(**{**self.values, **changes})
        out = evaluate(figure, self.grid, **values)
        for curve in figure.curves:
            self.lines[curve.output].set_ydata(out[curve.output])
        bands_visible = False
        for band, limit in zip(self.bands, figure.limits):
            boundary = self._band_boundary(limit, values)
            band.set_visible(boundary is not None)
            if boundary is not None:
                band.set_x(boundary)
                band.set_width(figure.x.high - boundary)
                bands_visible = True
        self.status = limit_status(figure, **values)
        self.shade.set_visible(self.status[0] is not None and not bands_visible)
        if figure.readout:
            x = values[figure.readout.name]
            at = evaluate(figure, [x], **values)
            for curve in figure.curves:
                y = float(at[curve.output][0])
                self.markers[curve.output].set_data([x], [y] if math.isfinite(y) else [np.nan])
        self.values = values
        self._refresh()
        return out

    def _band_boundary(self, limit, values):
        """The x from which a limit on the sampled variable holds, or None."""
        name = self.declaration.x.name
        if isinstance(limit, MarginLimit) and limit.boundary and limit.boundary_parameter == name:
            boundary = float(evaluate(self.declaration, [self.grid[0]], **values)[limit.boundary][0])
        elif isinstance(limit, TableLimit) and limit.compared == name:
            boundary = float(np.interp(values[limit.along], limit.values, limit.boundaries))
        else:
            return None
        return boundary if math.isfinite(boundary) else None

    def png(self) -> bytes:
        """The current image (PNG): the cached background with the live artists drawn on it."""
        self.canvas.restore_region(self.background)
        for artist in (self.shade, *self.bands, *self.lines.values(), *self.markers.values()):
            if artist.get_visible():
                self.ax.draw_artist(artist)
        return self._encoder.encode(np.asarray(self.canvas.buffer_rgba()))

    def _status_html(self) -> str:
        message, text = self.status
        if message is None:
            return '<span style="color:#2c7a2c">within the model\'s limits</span>'
        return (
            f'<span style="background:{COLORS["unstable"]};border-left:4px solid {COLORS["limit"]};'
            f'padding:2px 6px">⚠ {text}</span>'
        )

    def _refresh(self):
        if self._image is not None:
            self._image.value = _data_url(self.png())
            self._badge.value = self._status_html()
            self._readout.value = readout_text(self.declaration, **self.values)

    def widget(self):
        """The figure with its sliders as one ipywidgets box (created once)."""
        import ipywidgets as widgets

        if self._image is not None:
            return self._box
        figure = self.declaration
        self._image = widgets.Image(format="url", layout=widgets.Layout(width=f"{self.figure.bbox.width:.0f}px"))
        self._badge = widgets.HTML()
        title = widgets.HTML(f"<b>{figure.title}</b>")
        self._readout = widgets.HTML()
        sliders = []
        parameters = list(figure.parameters) + ([figure.readout] if figure.readout else [])
        for parameter in parameters:
            kind = _slider_class(parameter.integer)
            options = {} if parameter.integer else {"readout_format": f".{parameter.digits}f"}
            slider = kind(
                value=self.values[parameter.name],
                min=parameter.low,
                max=parameter.high,
                step=parameter.step,
                description=parameter.title,
                continuous_update=True,
                style={"description_width": "16em"},
                layout=widgets.Layout(width="40em"),
                **options,
            )
            slider.observe(lambda change, name=parameter.name: self.update(**{name: change["new"]}), names="value")
            sliders.append(slider)
        self._refresh()
        self._box = widgets.VBox([title, self._image, self._badge, self._readout, *sliders])
        return self._box

    def show(self):
        """Display the figure and its sliders in the notebook."""
        from IPython.display import display

        display(self.widget())
