"""Showing a live figure: in the built book (no kernel) and in a running notebook.

The book's pages load BokehJS once, from the build's ``_static/bokeh/`` (added to the
pages that hold a live figure by :mod:`piezoavc.live.sphinx`); a figure is then just
its ``<div>`` and the ``<script>`` holding its document (:func:`to_html`).

:func:`show` always displays that HTML. Anywhere but in the book build (a kernel in
JupyterLab, nbval, nbconvert) it first sends BokehJS to the page, from the installed
``bokeh`` (``bokeh.io.output_notebook`` with inline resources, no network), as a
JavaScript output that it replaces at once by an empty one (``update_display_data``):
the browser has run the script (JupyterLab evaluates a JavaScript output as it
arrives), and the saved notebook keeps a few bytes instead of ~8 MB of BokehJS. The
script loads BokehJS only into a page that does not hold this version yet; a notebook
reopened later shows the figure once its cell runs again. (:func:`explore`, which the
chapters call, shows ipywidgets in a kernel and needs no BokehJS there.) The book build
is recognised by the environment variable :data:`BOOK_BUILD_ENV`, which
:mod:`piezoavc.live.sphinx` sets in the process that starts the kernels.
"""

from __future__ import annotations

import html
import json
import os
from pathlib import Path

__all__ = [
    "BOOK_BUILD_ENV",
    "MARKER",
    "PAINTED",
    "STATIC_DIR",
    "bokehjs_files",
    "explore",
    "in_book_build",
    "save_html",
    "show",
    "to_html",
]

#: Set to "1" by the Sphinx extension in the process that executes the book's notebooks.
BOOK_BUILD_ENV = "PIEZOAVC_LIVE_BOOK_BUILD"
#: Folder of the build's ``_static/`` that holds the shared BokehJS files.
STATIC_DIR = "bokeh"
#: Marker attribute of a live figure's wrapper; the extension looks for it in a page.
MARKER = "data-piezoavc-live"
#: A JavaScript function of ``n``, true once BokehJS has built and painted the ``n`` live
#: figures of a page (their roots are named ``<kind>-figure``), at once when ``n`` is 0: what
#: the PDF build and the browser tests wait for.
PAINTED = """(n) => {
  if (n === 0) return true;
  if (!window.Bokeh || !Bokeh.index) return false;
  const roots = Bokeh.index.roots.filter(v => (v.model.name || "").endsWith("-figure"));
  return roots.length === n && roots.every(v => v.has_finished());
}"""


def bokehjs_files() -> dict[str, Path]:
    """``{name in _static/bokeh/: path in the installed bokeh}``: core and widgets bundles.

    The names carry Bokeh's version, so that a browser never mixes a cached BokehJS with
    documents of another version.

    See Also
    --------
    save_html : a page that loads these files (``static_prefix``).
    to_html : the HTML of a figure for a page that loads them.

    Examples
    --------
    >>> from piezoavc.live.embed import bokehjs_files
    >>> sorted(bokehjs_files())
    ['bokeh-....min.js', 'bokeh-widgets-....min.js']
    >>> all(path.is_file() for path in bokehjs_files().values())
    True
    """
    import bokeh
    from bokeh.util.paths import bokehjs_path

    js = Path(bokehjs_path()) / "js"
    version = bokeh.__version__
    return {
        f"bokeh-{version}.min.js": js / "bokeh.min.js",
        f"bokeh-widgets-{version}.min.js": js / "bokeh-widgets.min.js",
    }


def _kind(layout) -> str:
    name = getattr(layout, "name", None) or "figure"
    return name.removesuffix("-figure")


def to_html(layout) -> str:
    """The figure as HTML for a page that already loads BokehJS (no resources inside).

    ``bokeh.embed.components``: a ``<div>`` placeholder and a ``<script>`` holding the
    document, wrapped in ``<div class="piezoavc-live" data-piezoavc-live=kind>``.

    See Also
    --------
    show : displays this HTML in a notebook.
    save_html : a standalone page of such figures.

    Examples
    --------
    >>> from piezoavc.live import stack_figure
    >>> from piezoavc.live.bokeh_figure import render
    >>> from piezoavc.live.embed import to_html
    >>> first = to_html(render(stack_figure())).splitlines()[0]
    >>> first.startswith('<div class="piezoavc-live"'), first.endswith('"stack">')  # the figure's kind
    (True, True)
    """
    from bokeh.embed import components

    code, div = components(layout, wrap_script=False)
    kind = html.escape(_kind(layout), quote=True)
    # Run Bokeh's embedding code once BokehJS is there: at once on a book page (loaded in
    # <head>), after output_notebook's asynchronous load in a notebook.
    script = (
        '<script type="text/javascript">\n(function () {\n  let tries = 0;\n'
        "  const embed = function () {\n"
        "    if (window.Bokeh && window.Bokeh.embed) {\n" + code + "\n    }"
        " else if (++tries < 500) { setTimeout(embed, 20); }\n"
        '    else { console.error("piezoavc.live: BokehJS did not load"); }\n  };\n'
        "  embed();\n})();\n</script>"
    )
    return (
        f'<div class="piezoavc-live" {MARKER}="{kind}">\n{div}\n{script}\n'
        "<noscript>This interactive figure needs JavaScript (it runs in your browser, "
        "offline).</noscript>\n</div>"
    )


def in_book_build() -> bool:
    """True in a kernel started by the book build (see :data:`BOOK_BUILD_ENV`).

    See Also
    --------
    explore : shows the Bokeh figure when this is true, ipywidgets otherwise.

    Examples
    --------
    >>> import os
    >>> from piezoavc.live.embed import BOOK_BUILD_ENV, in_book_build
    >>> in_book_build() == (os.environ.get(BOOK_BUILD_ENV) == "1")
    True
    """
    return os.environ.get(BOOK_BUILD_ENV) == "1"


def show(layout) -> None:
    """Display a Bokeh layout in the notebook (and in the built book page, kernel-free).

    A :class:`~piezoavc.live.spec.LiveFigure` is rendered with
    :func:`piezoavc.live.bokeh_figure.render` first.

    Raises ``RuntimeError`` outside a Jupyter kernel: use :func:`to_html` or
    :func:`save_html` there.

    See Also
    --------
    explore : the call a chapter makes (Bokeh in the book, ipywidgets in a kernel).
    to_html : the HTML it displays.

    Examples
    --------
    Outside a Jupyter kernel (here) it says so:

    >>> from piezoavc.live import show, stack_figure
    >>> show(stack_figure())
    Traceback (most recent call last):
    ...
    RuntimeError: piezoavc.live.show needs a Jupyter kernel; use to_html() or save_html()
    """
    from IPython import get_ipython

    shell = get_ipython()
    if shell is None or not hasattr(shell, "kernel"):
        raise RuntimeError("piezoavc.live.show needs a Jupyter kernel; use to_html() or save_html()")
    from IPython.display import display

    from .spec import LiveFigure

    if isinstance(layout, LiveFigure):
        from .bokeh_figure import render

        layout = render(layout)
    if not in_book_build():
        _send_bokehjs()
    display({"text/html": to_html(layout), "text/plain": f"<piezoavc live figure: {_kind(layout)}>"}, raw=True)


def _send_bokehjs() -> None:
    """Run BokehJS in the notebook's page without keeping it in the notebook (see the module doc)."""
    import bokeh
    from bokeh.io import output_notebook
    from bokeh.resources import INLINE
    from IPython.display import display
    from IPython.utils.capture import capture_output

    with capture_output(stdout=False, stderr=False, display=True) as captured:
        output_notebook(resources=INLINE, hide_banner=True)
    data = {}
    for output in captured.outputs:
        data.update(output.data)
    script = data.get("application/javascript")
    if script is None:
        raise RuntimeError("bokeh.io.output_notebook published no JavaScript to load BokehJS")
    version = json.dumps(bokeh.__version__)
    data["application/javascript"] = f"if (!(window.Bokeh && window.Bokeh.version === {version})) {{\n{script}\n}}"
    handle = display(data, raw=True, display_id=True)
    handle.update({"text/plain": ""}, raw=True)


def explore(figure, **values):
    """Show a :class:`~piezoavc.live.spec.LiveFigure` with working sliders, wherever it runs.

    In the book build: the kernel-free Bokeh figure (:func:`show`); the kernel's
    ipywidgets would not work in a static page, so none are shown there. In a running
    kernel (JupyterLab, nbval): ipywidgets sliders driving a matplotlib figure
    (:class:`~piezoavc.live.kernel.KernelFigure`), which is returned. ``values``: initial
    slider values (checked against their ranges).

    See Also
    --------
    show : the Bokeh figure alone.
    piezoavc.live.kernel.KernelFigure : the figure of a running kernel.

    Examples
    --------
    In a notebook (needs a kernel, so not run here):

    >>> from piezoavc import live
    >>> live.explore(live.active_figure(), gain=20.0)  # doctest: +SKIP

    The values are checked first:

    >>> live.explore(live.active_figure(), gain=100.0)
    Traceback (most recent call last):
    ...
    ValueError: gain ...
    """
    if in_book_build():
        from .bokeh_figure import render

        show(render(figure, **values))
        return None
    from .kernel import KernelFigure

    kernel_figure = KernelFigure(figure, **values)
    kernel_figure.show()
    return kernel_figure


def save_html(layouts, path, title: str = "piezoavc live figures", static_prefix: str | None = None) -> Path:
    """Write a standalone page with ``layouts`` (a layout or a list) to ``path``.

    With ``static_prefix`` (a URL such as ``"_static/bokeh"``) the page loads BokehJS
    from there (the files of :func:`bokehjs_files` must be copied there); without it,
    BokehJS is inlined into the page.

    See Also
    --------
    to_html : the HTML of each figure.
    bokehjs_files : the files ``static_prefix`` must serve.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from piezoavc.live import save_html, stack_figure
    >>> from piezoavc.live.bokeh_figure import render
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     page = save_html(render(stack_figure()), pathlib.Path(folder) / "stack.html", static_prefix="_static/bokeh")
    ...     text = page.read_text(encoding="utf-8")
    >>> text.startswith("<!DOCTYPE html>"), 'src="_static/bokeh/bokeh-' in text, f'{MARKER}="stack"' in text
    (True, True, True)
    """
    layouts = layouts if isinstance(layouts, (list, tuple)) else [layouts]
    if static_prefix is None:
        head = "\n".join(f"<script>{p.read_text(encoding='utf-8')}</script>" for p in bokehjs_files().values())
    else:
        head = "\n".join(f'<script src="{static_prefix}/{name}"></script>' for name in bokehjs_files())
    body = "\n".join(to_html(layout) for layout in layouts)
    path = Path(path)
    path.write_text(
        f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(title)}</title>\n{head}\n</head>\n<body>\n{body}\n</body>\n</html>\n",
        encoding="utf-8",
    )
    return path
