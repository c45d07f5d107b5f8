"""The kernel renderer: a :class:`~piezoavc.live.spec.LiveFigure` as ipywidgets + matplotlib.

A slider move must show its new image within 50 ms (``benchmarks/bench_sliders.py``).
So nothing static is drawn twice: the axes, ticks, labels, legend and reference curves
are rendered once into an Agg buffer, and a move only restores that buffer, draws the
live artists (curves, markers, shading) onto it (blitting) and encodes the pixels as a
PNG (``_png``: NumPy's "Sub" row filter and zlib at level 1: about 5 ms of CPU, against
8-10 ms for Pillow's encoder at its fastest level, for files 5-10 % larger),
shown by an ``ipywidgets.Image``. The text read-out and
the limit badge are HTML widgets, not pixels. Sliders send values while dragging
(``continuous_update``), so the figure follows the drag, and the kernel does not echo
those values back (``_slider_class``): one message less per move.
"""

from __future__ import annotations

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


def _png(rgba: np.ndarray) -> bytes:
    """An 8-bit RGB PNG of ``rgba`` (height x width x 4, uint8; alpha dropped: the canvas is opaque).

    Every row uses the PNG "Sub" filter (each byte minus the byte of the pixel to its
    left, modulo 256), computed with NumPy, and the rows are deflated at level 1: the
    plots are mostly flat colour, which the filter turns into runs of zeros.
    """
    height, width = rgba.shape[:2]
    row = np.ascontiguousarray(rgba[:, :, :3]).reshape(height, 3 * width)
    raw = np.empty((height, 3 * width + 1), dtype=np.uint8)
    raw[:, 0] = 1  # filter type 1: Sub
    raw[:, 1:4] = row[:, :3]
    np.subtract(row[:, 3:], row[:, :-3], out=raw[:, 4:])
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8 bits, RGB, no interlace
    return (
        _PNG_SIGNATURE
        + _png_chunk(b"IHDR", header)
        + _png_chunk(b"IDAT", zlib.compress(raw, 1))  # the array's buffer: no copy to bytes
        + _png_chunk(b"IEND", b"")
    )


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
        return _png(np.asarray(self.canvas.buffer_rgba()))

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
            self._image.value = self.png()
            self._badge.value = self._status_html()
            self._readout.value = readout_text(self.declaration, **self.values)

    def widget(self):
        """The figure with its sliders as one ipywidgets box (created once)."""
        import ipywidgets as widgets

        if self._image is not None:
            return self._box
        figure = self.declaration
        self._image = widgets.Image(format="png", layout=widgets.Layout(width=f"{self.figure.bbox.width:.0f}px"))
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
