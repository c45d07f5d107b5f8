"""Every page of the built book, over a localhost HTTP server and over file://.

(a) equations render: each Sphinx math element holds MathJax output, and no raw ``$$``
    (nor ``\\(``/``\\[``) is left in the text a reader sees;
(b) nothing is requested outside localhost / the build folder (every request is listed;
    Chromium runs with every other host unreachable, :func:`browsing.offline_args`, and
    ``test_a_request_leaving_the_machine_fails_the_check`` shows such a request both
    failing and reported), no request fails, and the console shows no error;
(d) a full-page screenshot of each page (over http; JPEG: a PNG of the 100 000-pixel API
    pages took 20 s each to encode) goes to ``_build/screenshots/``;
(e) at 1280x900, 768x1024 and 390x844 (the loaded page resized, not reloaded) no display
    equation, output, table or code block scrolls sideways or sticks out of the content
    column and the page does not scroll sideways, and no ipywidgets control is enabled on a page
    that has no kernel (the kernel renderer is not used in the book build).
Also: every JavaScript library comes from one shared file in ``_static/`` (MathJax,
the ipywidgets HTML manager, BokehJS), and no page inlines one.
"""

from __future__ import annotations

import re

import pytest
from browsing import LAYOUT_PROBE
from conftest import LIVE_MARKER, SCREENSHOTS, book_pages, page_check

PAGES = book_pages()
SCHEMES = ("http", "file")

# Text a reader sees: the page without code, scripts and MathJax's own output.
VISIBLE_TEXT = """() => {
  const body = document.body.cloneNode(true);
  body.querySelectorAll("pre, code, script, style, mjx-container, .highlight").forEach(e => e.remove());
  return body.textContent;
}"""
MATH_STATE = """() => {
  const math = [...document.querySelectorAll(".math")];
  return {math: math.length, typeset: math.filter(e => e.querySelector("mjx-container")).length,
          containers: document.querySelectorAll("mjx-container").length};
}"""


def _screenshot_name(page: str) -> str:
    return page.removesuffix(".html").replace("/", "__") + ".jpg"


def test_the_book_has_pages(book):
    assert PAGES, f"no HTML pages found in {book}"


@page_check("render")
def check_render(visit):
    """(a), (b), (d) on the page as loaded over ``visit.scheme``."""
    page, log, source = visit.page, visit.log, visit.source
    # (a) equations
    state = page.evaluate(MATH_STATE)
    assert state["typeset"] == state["math"], f"{state['math'] - state['typeset']} math element(s) not typeset"
    if 'class="math' in source:
        assert state["containers"] > 0
    text = page.evaluate(VISIBLE_TEXT)
    for raw in ("$$", "\\[", "\\("):
        assert raw not in text, f"raw {raw!r} in the rendered text: ...{_around(text, raw)}..."
    # (b) offline, clean console
    problems = log.problems()
    assert not problems, "; ".join(problems)
    if 'class="math' in source:
        assert any("/_static/mathjax/" in url for url in log.requests)
    if visit.n_live:
        assert any("/_static/bokeh/bokeh-" in url for url in log.requests)
        assert page.evaluate("Bokeh.documents.length") == visit.n_live
    # (d) screenshot for review, once per page (the file:// load shows the same page)
    if visit.scheme == "http":
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(
            path=str(SCREENSHOTS / _screenshot_name(visit.page_path)),
            full_page=True,
            type="jpeg",
            quality=85,
            timeout=120_000,
        )  # the API pages are tall: a busy machine needs more than 30 s


#: The load's viewport first, then a tablet and a phone (issue 17: any screen). The same
#: loaded page is resized, not reloaded, and set back before the other checks.
VIEWPORTS = ((1280, 900), (768, 1024), (390, 844))
# Two animation frames: the resize's layout (and BokehJS's resize of its canvases) is done.
SETTLE = "() => new Promise(done => requestAnimationFrame(() => requestAnimationFrame(done)))"
SIDEWAYS = "() => document.documentElement.scrollWidth - document.documentElement.clientWidth"


@page_check("layout")
def check_layout(visit):
    """(e) at 1280x900, 768x1024 and 390x844, before any slider moves."""
    page, problems = visit.page, []
    try:
        for width, height in VIEWPORTS:
            if width != VIEWPORTS[0][0]:
                page.set_viewport_size({"width": width, "height": height})
                page.evaluate(SETTLE)
            found = page.evaluate(LAYOUT_PROBE)
            problems += [f"at {width} px: {o['kind']} {o['hidden']} px «{o['text']}»" for o in found["overflow"]]
            sideways = page.evaluate(SIDEWAYS)
            if sideways > 4:
                problems.append(f"at {width} px: the page scrolls sideways by {sideways} px")
            if width == VIEWPORTS[0][0]:
                dead = found["dead"]
    finally:
        page.set_viewport_size({"width": VIEWPORTS[0][0], "height": VIEWPORTS[0][1]})
        page.evaluate(SETTLE)
    assert not problems, "wider than the column: " + "; ".join(problems)
    assert dead == 0, f"{dead} ipywidgets control(s) enabled on a page without a kernel"


@pytest.mark.visit("render")
@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("page_path", PAGES)
def test_page_renders_offline(visits, page_path, scheme):
    visits.result("render", page_path, scheme)


@pytest.mark.visit("layout")
@pytest.mark.parametrize("page_path", PAGES)
def test_nothing_sticks_out_of_the_column_and_no_control_is_dead(visits, page_path):
    visits.result("layout", page_path, "http")


def _around(text: str, needle: str, width: int = 60) -> str:
    i = text.find(needle)
    return text[max(0, i - width) : i + width].replace("\n", " ")


SCRIPT_SRC = re.compile(r'<script[^>]*\bsrc="([^"]+)"', re.IGNORECASE)
INLINE_SCRIPT = re.compile(r"<script(?![^>]*\bsrc=)[^>]*>(.*?)</script>", re.IGNORECASE | re.DOTALL)
LIBRARIES = {"mathjax": "_static/mathjax/", "ipywidgets": "_static/ipywidgets/", "bokeh": "_static/bokeh/"}
# Text found in the libraries' bundles, never in a page's own scripts (figure documents,
# widget states, configuration).
SIGNATURES = ("Copyright (c) Anaconda, Inc., and Bokeh Contributors", "__webpack_modules__", "webpackChunk")


@pytest.mark.parametrize("page_path", PAGES)
def test_libraries_come_from_one_shared_copy(book, page_path):
    html = (book / page_path).read_text(encoding="utf-8")
    sources = SCRIPT_SRC.findall(html)
    for src in sources:
        assert not re.match(r"(https?:)?//", src), f"remote script {src}"
    for library, folder in LIBRARIES.items():
        for src in sources:
            if library in src.lower():
                path = src.split("?")[0]
                assert folder in path, f"{library} loaded from {src}, not {folder}"
                assert (book / page_path).parent.joinpath(path).resolve().is_file(), f"{src} missing from the build"
    for body in INLINE_SCRIPT.findall(html):
        assert len(body) < 500_000, f"an inline script of {len(body)} characters (a library inlined?)"
        for signature in SIGNATURES:
            assert signature not in body, f"a library bundle is inlined in {page_path} ({signature!r})"
    n_live = len(LIVE_MARKER.findall(html))
    bokeh = [s for s in sources if "/bokeh/" in s]
    assert len(bokeh) == (2 if n_live else 0), f"BokehJS scripts {bokeh} on a page with {n_live} live figure(s)"


def test_one_bokehjs_in_the_build(book):
    copies = sorted(p.name for p in book.rglob("bokeh*.js"))
    import bokeh

    assert copies == sorted([f"bokeh-{bokeh.__version__}.min.js", f"bokeh-widgets-{bokeh.__version__}.min.js"])


FA_CLASS = re.compile(r"\bfa-[a-z0-9-]+")


def test_icons_come_from_the_theme_font_without_its_script(book):
    """scripts/sphinx_icons.py: no page loads the theme's fontawesome.js, and every Font
    Awesome class a page uses is one the theme's style sheet draws (a glyph or a style),
    so that each icon still shows without the script."""
    css = (book / "_static" / "styles" / "pydata-sphinx-theme.css").read_text(encoding="utf-8")
    assert "fa-solid-900.woff2" in css and (book / "_static/vendor/fontawesome/webfonts/fa-solid-900.woff2").is_file()
    defined = set(re.findall(r"\.(fa-[a-z0-9-]+)(?=[:,.{\s])", css))
    used, loading = set(), []
    for page_path in PAGES:
        html = (book / page_path).read_text(encoding="utf-8")
        loading += [page_path for src in SCRIPT_SRC.findall(html) if "fontawesome" in src.lower()]
        for classes in re.findall(r'class="([^"]*)"', html):
            used.update(FA_CLASS.findall(classes))
    assert not loading, f"pages that load fontawesome.js: {loading[:5]}"
    assert "fa-bars" in used, "no theme icon found on the pages (the test would check nothing)"
    assert used <= defined, f"icons that the theme's style sheet does not draw: {sorted(used - defined)}"


# A page that asks for things outside the machine: by a host name, by a numeric address,
# from a script (fetch), and (over file://) the localhost server, which a page of the
# build folder must not need either.
OUTSIDE_PAGE = """<!doctype html><html><head><title>outside</title></head><body>
<p>A page with requests that leave the machine.</p>
<img src="http://example.com/piezoavc-test.png">
<img src="http://192.0.2.7/piezoavc-test.png">
<script src="https://cdn.jsdelivr.net/npm/piezoavc-test.js"></script>
<script>fetch("https://example.org/piezoavc-test.json").catch(() => {});</script>
{local}
</body></html>"""
OUTSIDE = (
    "http://example.com/piezoavc-test.png",
    "http://192.0.2.7/piezoavc-test.png",
    "https://cdn.jsdelivr.net/npm/piezoavc-test.js",
    "https://example.org/piezoavc-test.json",
)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_a_request_leaving_the_machine_fails_the_check(book_context, server, tmp_path, scheme):
    """The offline check (b) on a tiny page of its own: each outside request is listed
    and fails (Chromium cannot reach another host), and the render check fails with it."""
    from browsing import open_page
    from conftest import Visit

    local = f'<img src="{server}/_static/piezoavc-missing.png">' if scheme == "file" else ""
    (tmp_path / "outside.html").write_text(OUTSIDE_PAGE.replace("{local}", local), encoding="utf-8")
    if scheme == "file":
        url, allowed = (tmp_path / "outside.html").as_uri(), "file://"
    else:
        import functools
        import http.server
        import threading

        class Quiet(http.server.SimpleHTTPRequestHandler):
            def log_message(self, *args):
                pass

        handler = functools.partial(Quiet, directory=str(tmp_path))
        httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
        threading.Thread(target=httpd.serve_forever, daemon=True).start()
        origin = f"http://127.0.0.1:{httpd.server_address[1]}"
        url, allowed = f"{origin}/outside.html", origin + "/"
    try:
        page, log = open_page(book_context, url, allowed)
        try:
            page.wait_for_function("() => performance.getEntriesByType('resource').length >= 4", timeout=10_000)
            page.wait_for_timeout(200)  # the last failure event
            visit = Visit("outside.html", scheme, server, OUTSIDE_PAGE, 0, page, log)
            with pytest.raises(AssertionError, match="requests leaving localhost") as raised:
                check_render(visit)
        finally:
            page.close()
    finally:
        if scheme == "http":
            httpd.shutdown()
            httpd.server_close()
    expected = set(OUTSIDE) | ({f"{server}/_static/piezoavc-missing.png"} if scheme == "file" else set())
    assert set(log.outside) == expected, log.outside
    # every request to another host failed in Chromium, none reached the network
    failed = {entry.split(": ")[0]: entry for entry in log.failed}
    for outside_url in OUTSIDE:
        assert outside_url in failed, (outside_url, log.failed)
        assert "net::ERR_" in failed[outside_url], failed[outside_url]
    assert all(outside_url in str(raised.value) for outside_url in OUTSIDE), raised.value
