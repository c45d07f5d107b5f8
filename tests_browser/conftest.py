"""Fixtures of the browser tests: the built book, a localhost server, Debian's Chromium.

Each page of the book is loaded once per scheme (http, file) for all the checks made on
it (:class:`Visits`): the checks are declared with :func:`page_check` and run, in the
order of :data:`ORDER`, on that one load; each test reports the outcome of its check.
Only the checks of the tests selected (``-k``, node ids) are run.

The book must have been built (``make book``; ``BOOK_HTML`` overrides ``_build/html``).
Chromium is Debian's ``/usr/bin/chromium`` (``CHROMIUM`` overrides it), driven by
Playwright through ``executable_path``; Playwright's own browser download is never
used. Without the browser or the book the tests are skipped with the reason, except
when ``CI=true``: there they fail.
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]
BOOK = Path(os.environ.get("BOOK_HTML", ROOT / "_build" / "html"))
if not BOOK.is_absolute():
    BOOK = ROOT / BOOK
SCREENSHOTS = BOOK.parent / "screenshots"
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-gpu",
    "--no-first-run",
    "--disable-component-update",
    "--disable-sync",
]
IN_CI = os.environ.get("CI", "").lower() == "true"
#: Pages of the build that are not pages of the book.
NOT_PAGES = {"genindex.html", "search.html", "index.html"}
LIVE_MARKER = re.compile(r'data-piezoavc-live="([^"]+)"')

#: Redraw timings collected by the tests, printed at the end of the session.
TIMINGS: list[str] = []
#: (seconds, page, scheme, step) of every page load and check, printed at the end.
STEP_TIMES: list[tuple[float, str, str, str]] = []


def missing(reason: str):
    """Fail under CI, skip elsewhere."""
    if IN_CI:
        pytest.fail(f"{reason} (CI=true: the browser tests must run)", pytrace=False)
    pytest.skip(reason)


def book_pages() -> list[str]:
    """Paths (relative to the build, POSIX) of the book's HTML pages."""
    if not (BOOK / "index.html").is_file():
        return []
    pages = []
    for path in sorted(BOOK.rglob("*.html")):
        relative = path.relative_to(BOOK)
        if relative.parts[0].startswith("_") or relative.as_posix() in NOT_PAGES:
            continue
        pages.append(relative.as_posix())
    return pages


def live_figures() -> list[tuple[str, str]]:
    """``(page, kind)`` of every live figure in the book."""
    found = []
    for page in book_pages():
        text = (BOOK / page).read_text(encoding="utf-8", errors="replace")
        found += [(page, kind) for kind in dict.fromkeys(LIVE_MARKER.findall(text))]
    return found


@pytest.fixture(scope="session")
def book() -> Path:
    if not (BOOK / "index.html").is_file():
        missing(f"the book is not built: {BOOK}/index.html not found (run `make book`)")
    return BOOK


@pytest.fixture(scope="session")
def server(book):
    """``http://127.0.0.1:<free port>`` serving the built book (stopped at the end)."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    handler = functools.partial(Quiet, directory=str(book))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}"
    finally:
        httpd.shutdown()
        httpd.server_close()


@pytest.fixture(scope="session")
def browser():
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        missing(f"Chromium not found at {CHROMIUM} (Debian: apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        try:
            yield chromium
        finally:
            chromium.close()


def url_of(page: str, scheme: str, server: str) -> str:
    return f"{server}/{page}" if scheme == "http" else (BOOK / page).resolve().as_uri()


# ------------------------------------------------------------------ one load per page
#: The order in which the checks run on a loaded page: the page's own checks first (they
#: look at the page as loaded), then each live figure's (they move its sliders).
ORDER = ("layout", "render", "sliders", "redraw")
#: check name -> (function, per_figure). A page check is ``function(visit)``, a figure
#: check ``function(visit, kind)``; they raise (assert) like a test.
CHECKS: dict[str, tuple[Callable, bool]] = {}


def page_check(name: str, *, per_figure: bool = False):
    """Register ``function`` as the check ``name`` (one of :data:`ORDER`)."""
    if name not in ORDER:
        raise ValueError(f"check {name!r} is not in ORDER {ORDER}")

    def register(function):
        CHECKS[name] = (function, per_figure)
        return function

    return register


@dataclass
class Visit:
    """A page of the book loaded in Chromium, shared by every check made on it."""

    page_path: str
    scheme: str
    server: str
    source: str
    n_live: int
    page: Any = None
    log: Any = None

    @property
    def allowed(self) -> str:
        return self.server + "/" if self.scheme == "http" else "file://"


#: (check, page, scheme, kind) of the selected tests; filled after collection.
WANTED: set[tuple[str, str, str, str | None]] = set()


def pytest_configure(config):
    config.addinivalue_line("markers", "visit(check): the test reports check `check` of a shared page load")


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config, items):
    # The order of the page loads is Visits's own. The JupyterLab test runs last, its server
    # started now: its start overlaps the page loads.
    lab = [item for item in items if item.nodeid.startswith("tests_browser/test_jupyterlab.py")]
    if lab and not config.option.collectonly and (BOOK / "index.html").is_file() and os.path.isfile(CHROMIUM):
        items[:] = [item for item in items if item not in lab] + lab
        lab[0].module.start()
    for item in items:
        marker = item.get_closest_marker("visit")
        if marker is None:
            continue
        params = item.callspec.params
        WANTED.add((marker.args[0], params["page_path"], params.get("scheme", "http"), params.get("kind")))


#: Checks that time something (printed performance numbers): run after every other check,
#: one page at a time with nothing else loading (:meth:`Visits._run_quiet`).
QUIET = ("redraw",)
#: How many pages load ahead while the checks of the current page run (two cores: the
#: page being checked and the next ones loading keep both busy).
AHEAD = int(os.environ.get("PIEZOAVC_BROWSER_AHEAD", "2"))


class Visits:
    """Loads each (page, scheme) once, runs every wanted check on it, keeps the outcomes.

    At the first outcome asked for, every wanted page is loaded and checked (all but the
    :data:`QUIET` checks), :data:`AHEAD` pages loading while the current one is checked;
    the pages with a quiet check wanted stay open. At the first quiet outcome asked for,
    those checks run, one page at a time, once JupyterLab's start (its server is started
    at collection) is over; each page is closed after its checks.
    """

    def __init__(self, browser, server: str, book: Path):
        self.browser, self.server, self.book = browser, server, book
        self.outcomes: dict[tuple[str, str], dict[tuple[str, str | None], Any]] = {}
        self.kept: list[tuple[Visit, list[tuple[str, str | None]]]] = []
        self.done = {"pages": False, "quiet": False}

    def result(self, check: str, page_path: str, scheme: str, kind: str | None = None):
        """The outcome of ``check`` on the page (its return value), or its exception raised."""
        self._run_pages()
        if check in QUIET:
            self._run_quiet()
        outcome = self.outcomes.get((page_path, scheme), {}).get((check, kind), KeyError)
        if outcome is KeyError:
            pytest.fail(f"check {check!r} ({kind}) was not run on {page_path} over {scheme}", pytrace=False)
        if isinstance(outcome, BaseException):
            raise outcome
        return outcome

    def _wanted(self, page_path: str, scheme: str) -> tuple[Visit, list[tuple[str, str | None]]]:
        source = (self.book / page_path).read_text(encoding="utf-8")
        visit = Visit(page_path, scheme, self.server, source, len(LIVE_MARKER.findall(source)))
        kinds = list(dict.fromkeys(LIVE_MARKER.findall(source)))
        # (a check's module may not be collected: `pytest tests_browser/test_live_figures.py`
        # alone registers no page check of test_pages.py)
        wanted = [
            (name, kind)
            for name in ORDER
            if name in CHECKS
            for kind in (kinds if CHECKS[name][1] else [None])
            if (name, page_path, scheme, kind) in WANTED
        ]
        return visit, wanted

    def _run_pages(self) -> None:
        """Every wanted page loaded and checked (but for the quiet checks), pipelined."""
        if self.done["pages"]:
            return
        self.done["pages"] = True
        from browsing import finish_page, start_page

        # The pages without a live figure first: meanwhile a thread of test_live_figures
        # builds the declarations that the figures' checks need.
        keys = sorted(
            dict.fromkeys((page, scheme) for _, page, scheme, _ in WANTED),
            key=lambda key: (bool(LIVE_MARKER.search((self.book / key[0]).read_text(encoding="utf-8"))), key),
        )
        queue = [self._wanted(*key) for key in keys]
        queue.reverse()
        loading: list[tuple[Visit, list, float, BaseException | None]] = []
        phase = time.perf_counter()

        def load_next(n: int) -> None:  # until n pages are loading
            while queue and len(loading) < n:
                visit, wanted = queue.pop()
                error, start = None, time.perf_counter()
                if wanted:
                    try:
                        visit.page, visit.log = start_page(
                            self.browser, url_of(visit.page_path, visit.scheme, self.server), visit.allowed
                        )
                    except Exception as raised:
                        error = raised
                loading.append((visit, wanted, start, error))

        while True:
            load_next(1)
            if not loading:
                break
            visit, wanted, start, error = loading.pop(0)
            key = (visit.page_path, visit.scheme)
            self.outcomes[key] = outcomes = {}
            if not wanted:
                continue
            waited = time.perf_counter()
            if error is None:
                try:
                    finish_page(visit.page, visit.n_live)
                except Exception as raised:
                    error = raised
            now = time.perf_counter()
            load_next(AHEAD)  # the next pages load while this one is checked
            if error is not None:  # every check of the page fails with the load's error
                outcomes.update(dict.fromkeys(wanted, error))
                if visit.page is not None:
                    visit.page.context.close()
                continue
            STEP_TIMES.append((now - start, visit.page_path, visit.scheme, "load"))
            STEP_TIMES.append((now - waited, visit.page_path, visit.scheme, "load-wait"))
            quiet = [(name, kind) for name, kind in wanted if name in QUIET]
            self._check(visit, [item for item in wanted if item not in quiet], outcomes, close=not quiet)
            if quiet:
                self.kept.append((visit, quiet))
        STEP_TIMES.append((time.perf_counter() - phase, "(all pages)", f"{AHEAD} ahead", "phase-pages"))

    def _run_quiet(self) -> None:
        """The quiet checks of the pages kept open, one page at a time, nothing else running."""
        if self.done["quiet"]:
            return
        self.done["quiet"] = True
        import sys

        module = sys.modules.get("test_jupyterlab")
        if module is not None:
            module.wait_started()  # its start (seconds of CPU) would disturb the timings
        phase = time.perf_counter()
        while self.kept:
            visit, quiet = self.kept.pop(0)
            self._check(visit, quiet, self.outcomes[(visit.page_path, visit.scheme)], close=True)
        STEP_TIMES.append((time.perf_counter() - phase, "(kept pages)", "one at a time", "phase-quiet"))

    def _check(self, visit: Visit, wanted, outcomes: dict, close: bool) -> None:
        try:
            for name, kind in wanted:
                function, per_figure = CHECKS[name]
                start = time.perf_counter()
                try:
                    outcomes[(name, kind)] = function(visit, kind) if per_figure else function(visit)
                except (Exception, pytest.fail.Exception, pytest.skip.Exception) as error:
                    outcomes[(name, kind)] = error
                STEP_TIMES.append(
                    (time.perf_counter() - start, visit.page_path, visit.scheme, name + (f" {kind}" if kind else ""))
                )
        finally:
            if close:
                visit.page.context.close()


@pytest.fixture(scope="session")
def visits(browser, server, book) -> Visits:
    return Visits(browser, server, book)


def pytest_sessionfinish(session):
    import sys

    module = sys.modules.get("test_jupyterlab")
    if module is not None:
        module.stop()  # if its test did not run (a failure before it, -x)


def pytest_terminal_summary(terminalreporter):
    if STEP_TIMES:
        terminalreporter.section("page loads and checks: wall time (slowest 25, and total per step)")
        for seconds, page, scheme, step in sorted(STEP_TIMES, reverse=True)[:25]:
            terminalreporter.write_line(f"{seconds:7.2f} s  {step:18s} {page} ({scheme})")
        totals: dict[str, float] = {}
        for seconds, _, _, step in STEP_TIMES:
            totals[step.split()[0]] = totals.get(step.split()[0], 0.0) + seconds
        terminalreporter.write_line(
            "total: " + ", ".join(f"{step} {seconds:.1f} s" for step, seconds in sorted(totals.items()))
        )
    if TIMINGS:
        terminalreporter.section("live figure redraw times (in Chromium)")
        for line in TIMINGS:
            terminalreporter.write_line(line)
