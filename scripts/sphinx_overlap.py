"""Local Sphinx extension (``sphinx: local_extensions`` in _config.yml): the book build
reads its pages while ``scripts/execute_book.py`` is still executing the notebooks.

``make book`` executes the notebooks that are not in the execution cache
(``scripts/execute_book.py``, two at a time) and builds the book (``jupyter-book build``,
one process). One after the other, the build's reading of the pages that need no
execution (the API reference, most of the reading, and the back matter) ran on one core
while the other was idle. ``scripts/build_book.py`` starts both at once: execute_book
writes what it does to a progress file (:func:`write_event`), and this extension, when the
environment variable :data:`PROGRESS_ENV` names that file, makes Sphinx

- read first every page that execute_book is not executing (in Sphinx's own order, by
  name), and then each notebook page once execute_book has stored it in the cache, in the
  order they are stored (their name order among those already stored);
- wait, before each of those pages, until execute_book has stored it; fail the build if
  execute_book failed on it, or ended (or died) without storing it;
- fail rather than execute a notebook itself: with the progress file, a notebook page
  that is not in the cache when myst-nb looks it up (:class:`NotebookClientCache`) is an
  error, never a second execution.

Nothing else changes: the same pages are read by the same code, every warning is raised
(``-W -n``), and the pages are written afterwards as before, in name order. Which
notebook page is read first does not change the HTML (compared file by file with the
build that reads them in name order, once the ``?v=`` hashes of the assets are
removed). Without the environment variable (a plain ``jupyter-book build .``, nbval's
``make test``) the extension does nothing.

The progress file is a text file, one event a line, appended by execute_book (each line
written whole and flushed; scripts/build_book.py writes the first, execute_book's process
id, before it starts the build)::

    pid 1234          execute_book's process id (a dead process ends the wait)
    todo /abs/path    a notebook it will execute (one line each)
    start             the list is complete: the cache was checked, the build may read
    done /abs/path    stored in the cache
    failed /abs/path  raised: not stored
    end               no more events
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path

from sphinx.application import Sphinx
from sphinx.builders import Builder
from sphinx.errors import ExtensionError
from sphinx.util import logging

LOGGER = logging.getLogger(__name__)

#: The environment variable naming execute_book's progress file.
PROGRESS_ENV = "PIEZOAVC_EXECUTION_PROGRESS"

#: Seconds between two looks at the progress file while waiting.
POLL_SECONDS = 0.1


def write_event(path: Path | str, event: str, value: object = "") -> None:
    """Append one event line to the progress file (execute_book's side)."""
    line = f"{event} {value}".rstrip() + "\n"
    if "\n" in line[:-1]:
        raise ValueError(f"value: one line expected, got {value!r}")
    with open(path, "a", encoding="utf-8") as stream:
        stream.write(line)
        stream.flush()


@dataclass
class Progress:
    """What the progress file says so far."""

    pid: int | None = None
    todo: list[str] = field(default_factory=list)
    started: bool = False
    done: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    ended: bool = False

    @classmethod
    def parse(cls, text: str) -> Progress:
        """The events of ``text`` (a last line without its newline is still being written)."""
        progress = cls()
        lines = text.split("\n")
        for line in lines[:-1]:  # only whole lines
            event, _, value = line.partition(" ")
            if event == "pid":
                progress.pid = int(value)
            elif event == "todo":
                progress.todo.append(value)
            elif event == "start":
                progress.started = True
            elif event == "done":
                progress.done.append(value)
            elif event == "failed":
                progress.failed.append(value)
            elif event == "end":
                progress.ended = True
            elif line:
                raise ValueError(f"progress file: unknown event {line!r}")
        return progress

    @classmethod
    def read(cls, path: Path | str) -> Progress:
        try:
            return cls.parse(Path(path).read_text(encoding="utf-8"))
        except FileNotFoundError:
            return cls()

    def pending(self, source: str) -> bool:
        """Whether ``source`` (an absolute path) is a notebook still to be stored."""
        return source in self.todo and source not in self.done

    def broken(self, source: str) -> str | None:
        """Why ``source`` will never be stored (``None`` while it may still be)."""
        if source in self.failed:
            return f"scripts/execute_book.py failed on {source}"
        if self.ended and self.pending(source):
            return f"scripts/execute_book.py ended without storing {source}"
        if self.pid is not None and not self.ended and not _alive(self.pid):
            return f"scripts/execute_book.py (pid {self.pid}) died without storing {source}"
        return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def wait_until(path: Path | str, ready, poll: float = POLL_SECONDS) -> Progress:
    """Read the progress file until ``ready(progress)`` returns true (or raises)."""
    while True:
        progress = Progress.read(path)
        if ready(progress):
            return progress
        if progress.pid is not None and not progress.ended and not _alive(progress.pid):
            # One more look: the process may have written its last lines and exited.
            progress = Progress.read(path)
            if ready(progress):
                return progress
            raise ExtensionError(f"scripts/execute_book.py (pid {progress.pid}) died before its end ({path})")
        time.sleep(poll)


def _started(progress: Progress) -> bool:
    if progress.ended and not progress.started:
        raise ExtensionError("scripts/execute_book.py ended before it listed its notebooks")
    return progress.started


def read_order(docnames: list[str], sources: dict[str, str], progress: Progress) -> tuple[list[str], list[str]]:
    """``(read now, read once stored)``: the pages execute_book is not executing, in the
    given order, and those it is executing, in the given order too."""
    now = [name for name in docnames if not progress.pending(sources[name])]
    later = [name for name in docnames if progress.pending(sources[name])]
    return now, later


def next_stored(later: list[str], sources: dict[str, str], progress: Progress) -> str | None:
    """The first page of ``later`` stored in the order execute_book stored them, or ``None``.
    Raises if one of them will never be stored."""
    for name in later:
        reason = progress.broken(sources[name])
        if reason is not None:
            raise ExtensionError(f"{reason}: page {name!r} cannot be read (see execute_book's output)")
    by_name = {sources[name]: name for name in later}
    for source in progress.done:
        if source in by_name:
            return by_name[source]
    return None


_read_serial = Builder._read_serial


def _read_one(builder: Builder, docname: str) -> None:
    # What Sphinx's _read_serial does for each page.
    builder.events.emit("env-purge-doc", builder.env, docname)
    builder.env.clear_doc(docname)
    builder.read_doc(docname)


def _read_serial_beside_execution(self: Builder, docnames: list[str]) -> None:
    path = os.environ.get(PROGRESS_ENV)
    if not path:
        return _read_serial(self, docnames)
    progress = wait_until(path, _started)
    sources = {name: str(Path(self.env.doc2path(name)).resolve()) for name in docnames}
    now, later = read_order(list(docnames), sources, progress)
    LOGGER.info(
        f"reading {len(now)} page(s), then {len(later)} notebook page(s) as scripts/execute_book.py stores them"
    )
    _read_serial(self, now)
    while later:
        found: list[str | None] = [None]

        def ready(progress: Progress, found=found) -> bool:
            found[0] = next_stored(later, sources, progress)
            return found[0] is not None

        started = time.perf_counter()
        wait_until(path, ready)
        docname = found[0]
        waited = time.perf_counter() - started
        LOGGER.info(f"reading {docname} (stored by execute_book; waited {waited:.1f} s)")
        later.remove(docname)
        _read_one(self, docname)
    return None


def _no_second_execution() -> None:
    """With a progress file, myst-nb must find every notebook in the cache."""
    from myst_nb.core.execute import cache as nb_cache

    start_client = nb_cache.NotebookClientCache.start_client
    if getattr(start_client, "_piezoavc_guarded", False):
        return

    def start_client_guarded(self):
        if os.environ.get(PROGRESS_ENV):
            from jupyter_cache import get_cache

            cache = get_cache(self.nb_config.execution_cache_path or ".jupyter_cache")
            try:
                cache.match_cache_notebook(self.notebook)
            except KeyError:
                raise ExtensionError(
                    f"{self.path}: not in the execution cache although scripts/execute_book.py ran beside the "
                    "build; the build does not execute a notebook a second time"
                ) from None
        return start_client(self)

    start_client_guarded._piezoavc_guarded = True
    nb_cache.NotebookClientCache.start_client = start_client_guarded


def setup(app: Sphinx) -> dict:
    Builder._read_serial = _read_serial_beside_execution
    _no_second_execution()
    return {"parallel_read_safe": True, "parallel_write_safe": True}
