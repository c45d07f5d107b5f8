"""Local Sphinx extension (``sphinx: local_extensions`` in _config.yml): the theme's icons
drawn from its icon font, without its 1.5 MB icon script.

pydata-sphinx-theme styles its Font Awesome icons (``<i class="fa-solid fa-bars">``: the
menu, search, dark-mode, download and full-screen buttons) with its own style sheet and
the Font Awesome web fonts it ships, and every page also loads
``_static/scripts/fontawesome.js`` (1.5 MB), which parses the icon set, replaces each
``<i>`` by an inline SVG of the same glyph and watches every later change of the page
(MathJax's typesetting, BokehJS's figures) for new icons. The book uses only the theme's
own icons, every one of which the style sheet defines (``tests/test_sphinx_icons.py``), so
the pages load without the script: in a paired measurement of six pages (three loads
each, Chromium, 2026-12-25) 12.7 s -> 11.0 s in all, about 0.3 s a page. The glyphs are
the same font's; they are text rather than SVG.

Done by a template that overrides the theme's ``static/webpack-macros.html`` (put first
on ``templates_path`` here): it imports the theme's file and drops the one line that
names ``fontawesome.js``. A theme whose macros change is used as it is written; if that
line is no longer there, nothing is dropped and the test of the built pages fails.
"""

from __future__ import annotations

from pathlib import Path

from sphinx.application import Sphinx

TEMPLATES = Path(__file__).resolve().parent / "sphinx_icons_templates"


def _templates_first(app: Sphinx, config) -> None:
    config.templates_path = [str(TEMPLATES), *config.templates_path]


def setup(app: Sphinx) -> dict:
    app.connect("config-inited", _templates_first)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
