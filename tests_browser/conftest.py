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
import socket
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

        def end_headers(self):
            # the build does not change during the session: Chromium's HTTP cache may keep
            # every file (the pages' shared scripts are fetched once, not revalidated)
            self.send_header("Cache-Control", "max-age=3600")
            super().end_headers()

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
    """Debian's Chromium, under which no request leaves the machine (:func:`browsing.offline_args`)."""
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        missing(f"Chromium not found at {CHROMIUM} (Debian: apt-get install chromium)")
    from browsing import offline_args
    from playwright.sync_api import sync_playwright

    # a local port bound, never listened on, for the whole session: the proxy that every
    # request to another host is sent to, refused at once
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))
    with closed, sync_playwright() as playwright:
        args = CHROMIUM_ARGS + offline_args(closed.getsockname()[1])
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=args, headless=True)
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.fixture(scope="session")
def book_context(browser):
    """The browser context in which the book's pages are opened, one page each: one HTTP
    cache for the whole session (no service worker: the book has none)."""
    context = browser.new_context(viewport={"width": 1280, "height": 900}, service_workers="block")
    try:
        yield context
    finally:
        context.close()


def url_of(page: str, scheme: str, server: str) -> str:
    return f"{server}/{page}" if scheme == "http" else (BOOK / page).resolve().as_uri()


# ------------------------------------------------------------------ one load per page
#: The order in which the checks run on a loaded page: the page's own checks first (they
#: look at the page as loaded), then each live figure's (they move its sliders).
ORDER = ("layout", "render", "sliders", "redraw")
#: The checks that time something (the ``quiet`` tests): run on the same load, but only
#: when every other check of the session has been made and the machine is otherwise idle
#: (:func:`quiet_gate`); the page stays open until then.
DEFERRED = ("redraw",)
#: check name -> (function, per_figure). A page check is ``function(visit)``, a figure
#: check ``function(visit, kind)``; they raise (assert) like a test.
CHECKS: dict[str, tuple[Callable, bool]] = {}
#: A file that exists while the unit tests run beside the page checks (`make test`): the
#: timings wait until it is gone (unset: they do not wait).
QUIET_WHILE = os.environ.get("PIEZOAVC_QUIET_WHILE", "")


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
    config.addinivalue_line(
        "markers",
        "quiet: a timing measured in the browser (printed, not asserted), made when the machine is "
        "otherwise idle: run after every other test of the session, and under `make test` once the unit "
        "tests beside them have ended (PIEZOAVC_QUIET_WHILE)",
    )


def _lab_module(items):
    lab = [item for item in items if item.nodeid.startswith("tests_browser/test_jupyterlab.py")]
    return lab[0].module if lab else None


#: The JupyterLab test's module if it is selected and its server is to be started (by
#: :func:`lab_start_due`), else None.
LAB: dict[str, Any] = {}


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config, items):
    # The pages without a live figure are visited first (the API reference, the back
    # matter): meanwhile a thread of test_live_figures builds the figures' declarations
    # and models that the first chapter's checks need. The timings (quiet) come after
    # every other test, the JupyterLab test last; its server is started as soon as the
    # unit tests beside this session have ended (or now, if nothing runs beside it), so
    # that its start overlaps the page checks.
    with_figures = {page for page, _ in live_figures()}

    def page_of(item):
        params = getattr(getattr(item, "callspec", None), "params", {})
        return params.get("page_path")

    lab = _lab_module(items)
    items.sort(
        key=lambda item: (
            item.get_closest_marker("quiet") is not None,
            lab is not None and item.module is lab,
            page_of(item) in with_figures,
        )
    )
    if (
        lab is not None
        and not config.option.collectonly
        and (BOOK / "index.html").is_file()
        and os.path.isfile(CHROMIUM)
    ):
        LAB["module"] = lab
        lab_start_due()
    for item in items:
        marker = item.get_closest_marker("visit")
        if marker is None:
            continue
        params = item.callspec.params
        WANTED.add((marker.args[0], params["page_path"], params.get("scheme", "http"), params.get("kind")))


def _others_done() -> bool:
    return not (QUIET_WHILE and os.path.exists(QUIET_WHILE))


def lab_start_due() -> None:
    """Start JupyterLab's server (once) if its test is selected and nothing runs beside
    this session any more."""
    if "module" in LAB and "started" not in LAB and _others_done():
        LAB["started"] = time.perf_counter()
        LAB["module"].start()


def quiet_gate() -> None:
    """Wait until the unit tests beside this session have ended (``PIEZOAVC_QUIET_WHILE``)
    and JupyterLab's server, if started, is up: what is timed next runs alone."""
    if LAB.get("gate_passed"):
        return
    start = time.perf_counter()
    while not _others_done():
        time.sleep(0.2)
    lab_start_due()
    if "started" in LAB:
        try:
            LAB["module"].wait_until_up()
        except pytest.fail.Exception:
            pass  # reported by the JupyterLab test itself
    LAB["gate_passed"] = True
    STEP_TIMES.append((time.perf_counter() - start, "(all)", "-", "wait for the machine"))


class Visits:
    """Loads each (page, scheme) once, runs every wanted check on it, keeps the outcomes."""

    def __init__(self, context, server: str, book: Path):
        self.context, self.server, self.book = context, server, book
        self.outcomes: dict[tuple[str, str], dict[tuple[str, str | None], Any]] = {}
        #: pages left open for their deferred checks
        self.kept: dict[tuple[str, str], tuple[Visit, list]] = {}

    def result(self, check: str, page_path: str, scheme: str, kind: str | None = None):
        """The outcome of ``check`` on the page (its return value), or its exception raised."""
        key = (page_path, scheme)
        if key not in self.outcomes:
            self.outcomes[key] = self._visit(page_path, scheme)
        if check in DEFERRED and key in self.kept:
            quiet_gate()
            visit, deferred = self.kept.pop(key)
            # a page left open behind newer ones is a background tab: Chromium runs no
            # animation frame there (the redraw timing waits for frames)
            visit.page.bring_to_front()
            try:
                self._run(visit, deferred, self.outcomes[key])
            finally:
                visit.page.close()
        outcome = self.outcomes[key].get((check, kind), KeyError)
        if outcome is KeyError:
            pytest.fail(f"check {check!r} ({kind}) was not run on {page_path} over {scheme}", pytrace=False)
        if isinstance(outcome, BaseException):
            raise outcome
        return outcome

    def _run(self, visit: Visit, checks: list, outcomes: dict) -> None:
        for name, kind in checks:
            function, per_figure = CHECKS[name]
            start = time.perf_counter()
            try:
                outcomes[(name, kind)] = function(visit, kind) if per_figure else function(visit)
            except (Exception, pytest.fail.Exception, pytest.skip.Exception) as error:
                outcomes[(name, kind)] = error
            STEP_TIMES.append(
                (time.perf_counter() - start, visit.page_path, visit.scheme, name + (f" {kind}" if kind else ""))
            )

    def _visit(self, page_path: str, scheme: str) -> dict:
        from browsing import open_page

        lab_start_due()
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
        outcomes: dict[tuple[str, str | None], Any] = {}
        if not wanted:
            return outcomes
        now = [check for check in wanted if check[0] not in DEFERRED]
        deferred = [check for check in wanted if check[0] in DEFERRED]
        if not now:
            quiet_gate()  # (a session of timings alone: nothing to wait for but the machine)
        start = time.perf_counter()
        try:
            visit.page, visit.log = open_page(
                self.context, url_of(page_path, scheme, self.server), visit.allowed, n_live=visit.n_live
            )
        except Exception as error:  # every check of the page fails with the load's error
            return dict.fromkeys(wanted, error)
        STEP_TIMES.append((time.perf_counter() - start, page_path, scheme, "load"))
        keep = False
        try:
            self._run(visit, now, outcomes)
            if deferred:
                self.kept[(page_path, scheme)] = (visit, deferred)
                keep = True
        finally:
            if not keep:
                visit.page.close()
        return outcomes


@pytest.fixture(scope="session")
def visits(book_context, server, book) -> Visits:
    return Visits(book_context, server, book)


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
