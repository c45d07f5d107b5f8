"""Open a page of the built book in Chromium and record what it loads and logs."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from piezoavc.live.embed import PAINTED

#: Schemes that never leave the machine (blob:/data: are made by the page itself).
LOCAL_SCHEMES = ("data:", "blob:", "about:")


def offline_args(closed_port: int) -> list[str]:
    """Chromium switches under which no request leaves the machine.

    Every request to a host other than the loopback one goes to a proxy on a local port
    that nothing listens on (``closed_port``), and fails there (``net::ERR_PROXY_CONNECTION_FAILED``):
    an address given as numbers too, which no host-resolver rule sees. Chromium's implicit
    proxy bypass keeps ``127.0.0.1`` / ``localhost`` direct (the book's test server,
    JupyterLab). Host names other than localhost do not resolve either (a second line of
    defence, should the proxy setting be overridden). The pages are not routed through
    Playwright (``page.route`` turns Chromium's HTTP cache off: every load fetched and
    compiled MathJax, BokehJS and the theme's scripts again); each page's requests are
    listed from its ``request`` events, and one outside ``allowed`` is reported by the
    tests as well as failing.
    """
    return [
        f"--proxy-server=http://127.0.0.1:{closed_port}",
        "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1",
    ]


# Resolves once MathJax has typeset the page (or at once on a page without MathJax).
MATHJAX_DONE = """async () => {
  if (!window.MathJax) return 0;
  for (let k = 0; k < 200 && !(MathJax.startup && MathJax.startup.promise); k++)
    await new Promise(r => setTimeout(r, 25));
  await MathJax.startup.promise;
  return document.querySelectorAll("mjx-container").length;
}"""

# True once every live figure of the page has been built and painted by BokehJS.
BOKEH_DONE = PAINTED


@dataclass
class PageLog:
    """Everything a page did that the tests look at."""

    allowed: str
    requests: list[str] = field(default_factory=list)
    #: requests outside ``allowed`` (they fail too: see :func:`offline_args`)
    outside: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    console_errors: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)

    def is_local(self, url: str) -> bool:
        return url.startswith(self.allowed) or url.startswith(LOCAL_SCHEMES)

    def request(self, url: str) -> None:
        self.requests.append(url)
        if not self.is_local(url):
            self.outside.append(url)

    def console(self, kind: str, text: str, location: dict) -> None:
        # Chromium's own probe for ``/favicon.ico`` at the server's root, made for a page
        # that declares no icon (the book declares none), is the browser's request, not the
        # page's (it never appears among the page's requests): its 404 is not the page's
        # error. (Routed through Playwright, the pages never showed it.)
        if kind != "error" or location.get("url") == self.allowed + "favicon.ico":
            return
        self.console_errors.append(f"{text} ({location})")

    def problems(self) -> list[str]:
        """What breaks "offline, no failed request, a clean console" (empty: nothing)."""
        found = []
        if self.outside:
            found.append(f"requests leaving localhost / the build folder: {self.outside}")
        if self.failed:
            found.append(f"failed requests: {self.failed}")
        if self.page_errors:
            found.append(f"uncaught errors: {self.page_errors}")
        if self.console_errors:
            found.append(f"console errors: {self.console_errors}")
        return found


def open_page(context, url: str, allowed: str, n_live: int = 0, width: int = 1280) -> tuple[Any, PageLog]:
    """Load ``url`` in a new page of ``context``, every request listed and checked against
    ``allowed`` (a URL prefix).

    The pages of one context share Chromium's HTTP cache (the book's scripts are fetched
    and compiled once, not at each load); each page's requests, failures and console are
    its own. Waits for the load event, MathJax's typesetting and BokehJS's first paint of
    the ``n_live`` live figures. Returns the Playwright page (closed with ``page.close()``)
    and the :class:`PageLog`.
    """
    page = context.new_page()
    if page.viewport_size is None or page.viewport_size["width"] != width:
        page.set_viewport_size({"width": width, "height": 900})
    log = PageLog(allowed)
    page.on("request", lambda r: log.request(r.url))
    page.on("requestfailed", lambda r: log.failed.append(f"{r.url}: {r.failure}"))
    page.on("console", lambda m: log.console(m.type, m.text, m.location))
    page.on("pageerror", lambda e: log.page_errors.append(str(e)))
    try:
        page.goto(url, wait_until="load")
        page.evaluate(MATHJAX_DONE)
        page.wait_for_function(BOKEH_DONE, arg=n_live, timeout=60_000)
    except BaseException:
        page.close()
        raise
    return page, log


# What a reader meets in the content column (the same measurement as the book reader
# tool): elements that scroll sideways or stick out of the column, by kind, and
# ipywidgets sliders that are enabled on a page without a kernel ("dead" controls).
LAYOUT_PROBE = r"""() => {
  const main = document.querySelector('main, article, .bd-article') || document.body;
  const col = main.getBoundingClientRect();
  const overflow = [];
  const sel = 'div.math, mjx-container[display="true"], pre, table, div.cell_output';
  for (const el of main.querySelectorAll(sel)) {
    const hidden = el.scrollWidth - el.clientWidth;
    const past = Math.max(0, el.getBoundingClientRect().right - col.right);
    if ((hidden > 4 && el.clientWidth > 0) || past > 4) {
      if (overflow.some(o => o.el.contains(el))) continue;
      const code = el.tagName === 'PRE' && el.closest('.cell_input, .highlight-ipython3, .highlight-python');
      const kind = el.tagName === 'PRE' ? (code ? 'code' : 'output') : el.tagName === 'TABLE' ? 'table'
                 : el.classList.contains('cell_output') ? 'output' : 'math';
      overflow.push({el, kind, hidden: Math.max(hidden, past),
                     text: (el.innerText || '').trim().replace(/\s+/g, ' ').slice(0, 60)});
    }
  }
  const dead = [...main.querySelectorAll('.widget-slider, .jupyter-widget-slider, .widget-inline-hbox input')]
    .filter(w => !w.querySelector('[disabled]') && !w.closest('[disabled]') && !w.disabled).length;
  return {overflow: overflow.map(({el, ...rest}) => rest), dead};
}"""
