"""Open a page of the built book in Chromium and record what it loads and logs."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

#: Schemes that never leave the machine (blob:/data: are made by the page itself).
LOCAL_SCHEMES = ("data:", "blob:", "about:")

# Resolves once MathJax has typeset the page (or at once on a page without MathJax).
MATHJAX_DONE = """async () => {
  if (!window.MathJax) return 0;
  for (let k = 0; k < 200 && !(MathJax.startup && MathJax.startup.promise); k++)
    await new Promise(r => setTimeout(r, 25));
  await MathJax.startup.promise;
  return document.querySelectorAll("mjx-container").length;
}"""

# True once every live figure of the page has been built and painted by BokehJS.
BOKEH_DONE = """(n) => {
  if (n === 0) return true;
  if (!window.Bokeh || !Bokeh.index) return false;
  const roots = Bokeh.index.roots.filter(v => (v.model.name || "").endsWith("-figure"));
  return roots.length === n && roots.every(v => v.has_finished());
}"""


@dataclass
class PageLog:
    """Everything a page did that the tests look at."""

    allowed: str
    requests: list[str] = field(default_factory=list)
    blocked: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    console_errors: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)

    def is_local(self, url: str) -> bool:
        return url.startswith(self.allowed) or url.startswith(LOCAL_SCHEMES)


def open_page(browser, url: str, allowed: str, n_live: int = 0, width: int = 1280) -> tuple[Any, PageLog]:
    """Load ``url`` with every request outside ``allowed`` (a URL prefix) aborted.

    Waits for the load event, MathJax's typesetting and BokehJS's first paint of the
    ``n_live`` live figures. Returns the Playwright page (its context is closed with
    ``page.context.close()``) and the :class:`PageLog`.
    """
    context = browser.new_context(viewport={"width": width, "height": 900}, service_workers="block")
    page = context.new_page()
    log = PageLog(allowed)

    def route(route_, request):
        log.requests.append(request.url)
        if log.is_local(request.url):
            route_.continue_()
        else:
            log.blocked.append(request.url)
            route_.abort()

    page.route("**/*", route)
    page.on("requestfailed", lambda r: log.failed.append(f"{r.url}: {r.failure}"))
    page.on("console", lambda m: log.console_errors.append(f"{m.text} ({m.location})") if m.type == "error" else None)
    page.on("pageerror", lambda e: log.page_errors.append(str(e)))
    page.goto(url, wait_until="load")
    page.evaluate(MATHJAX_DONE)
    page.wait_for_function(BOKEH_DONE, arg=n_live, timeout=60_000)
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
