"""scripts/sphinx_overlap.py, scripts/build_book.py and execute_book's progress file: the book
build reads the pages beside the notebooks' execution, a notebook page only once it is
stored, and never executes one itself (the built book is compared by `make book`'s checks)."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from pathlib import Path
from types import SimpleNamespace

import pytest
from scripts_import import import_scripts

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def overlap():
    pytest.importorskip("sphinx")
    sphinx_overlap, build_book = import_scripts("sphinx_overlap", "build_book")
    return SimpleNamespace(ext=sphinx_overlap, driver=build_book)


def _dead_pid():
    process = subprocess.Popen([sys.executable, "-c", "pass"])
    process.wait()
    return process.pid


def test_the_progress_file_is_read_line_by_line(overlap, tmp_path):
    path = tmp_path / "progress"
    write = overlap.ext.write_event
    write(path, "pid", os.getpid())
    write(path, "todo", "/a.ipynb")
    write(path, "todo", "/b.md")
    write(path, "start")
    write(path, "done", "/b.md")
    progress = overlap.ext.Progress.read(path)
    assert progress.pid == os.getpid()
    assert progress.todo == ["/a.ipynb", "/b.md"] and progress.started and progress.done == ["/b.md"]
    assert not progress.ended and progress.failed == []
    assert progress.pending("/a.ipynb") and not progress.pending("/b.md")
    assert not progress.pending("/c.md")  # not executed by execute_book: read at once
    assert progress.broken("/a.ipynb") is None  # still running
    # A line still being written (no newline yet) is not read.
    with open(path, "a") as stream:
        stream.write("done /a.ip")
    assert overlap.ext.Progress.read(path).done == ["/b.md"]
    assert overlap.ext.Progress.read(tmp_path / "missing") == overlap.ext.Progress()


def test_bad_progress_lines_and_values_raise(overlap, tmp_path):
    with pytest.raises(ValueError, match="unknown event"):
        overlap.ext.Progress.parse("pid 1\nstarted\n")
    with pytest.raises(ValueError, match="value"):
        overlap.ext.write_event(tmp_path / "p", "todo", "/a\n/b")


def test_a_notebook_that_will_never_be_stored_is_broken(overlap):
    parse = overlap.ext.Progress.parse
    failed = parse(f"pid {os.getpid()}\ntodo /a\nstart\nfailed /a\n")
    assert "failed on /a" in failed.broken("/a")
    ended = parse(f"pid {os.getpid()}\ntodo /a\ntodo /b\nstart\ndone /b\nend\n")
    assert "ended without storing /a" in ended.broken("/a") and ended.broken("/b") is None
    died = parse(f"pid {_dead_pid()}\ntodo /a\nstart\n")
    assert "died without storing /a" in died.broken("/a")


def test_pages_not_executed_are_read_first_then_notebooks_as_stored(overlap):
    progress = overlap.ext.Progress.parse("pid 1\ntodo /n3\ntodo /n2\ntodo /n1\nstart\ndone /n3\n")
    docs = ["api", "n1", "n2", "n3", "z"]
    sources = {name: f"/{name}" for name in docs}
    now, later = overlap.ext.read_order(docs, sources, progress)
    # n3, stored before the build reads: in the name order of the others
    assert now == ["api", "n3", "z"] and later == ["n1", "n2"]
    assert overlap.ext.next_stored(later, sources, progress) is None
    progress = overlap.ext.Progress.parse("pid 1\ntodo /n3\ntodo /n2\ntodo /n1\nstart\ndone /n3\ndone /n2\n")
    assert overlap.ext.next_stored(later, sources, progress) == "n2"
    progress = overlap.ext.Progress.parse("pid 1\ntodo /n2\ntodo /n1\nstart\ndone /n2\nfailed /n1\n")
    with pytest.raises(overlap.ext.ExtensionError, match="failed on /n1"):
        overlap.ext.next_stored(["n1"], sources, progress)


class _Builder:
    """What _read_serial_beside_execution uses of Sphinx's builder; records each read."""

    def __init__(self, tmp_path, progress_path, docnames):
        self.read = []
        self.progress_path = progress_path
        self.states = {}
        self.env = SimpleNamespace(doc2path=lambda name: str(tmp_path / name), clear_doc=lambda name: None)
        self.events = SimpleNamespace(emit=lambda *args: None)

    def read_doc(self, docname):
        # The state of the progress file when the page is read.
        self.states[docname] = Path(self.progress_path).read_text()
        self.read.append(docname)


def test_a_notebook_page_is_read_only_once_stored(overlap, tmp_path, monkeypatch):
    path = tmp_path / "progress"
    write = overlap.ext.write_event
    monkeypatch.setenv(overlap.ext.PROGRESS_ENV, str(path))
    monkeypatch.setattr(overlap.ext, "_read_serial", lambda builder, names: [builder.read_doc(n) for n in names])
    monkeypatch.setattr(overlap.ext, "POLL_SECONDS", 0.01)
    docs = ["a_nb", "api", "b_nb", "glossary"]
    builder = _Builder(tmp_path, path, docs)
    write(path, "pid", os.getpid())

    def execute():
        time.sleep(0.1)
        write(path, "todo", tmp_path / "a_nb")
        write(path, "todo", tmp_path / "b_nb")
        write(path, "start")
        for name in ("b_nb", "a_nb"):
            time.sleep(0.2)
            write(path, "done", tmp_path / name)
        write(path, "end")

    thread = threading.Thread(target=execute)
    thread.start()
    overlap.ext._read_serial_beside_execution(builder, docs)
    thread.join()
    assert builder.read == ["api", "glossary", "b_nb", "a_nb"]
    assert f"done {tmp_path / 'b_nb'}" not in builder.states["api"]
    assert f"done {tmp_path / 'b_nb'}" in builder.states["b_nb"]
    assert f"done {tmp_path / 'a_nb'}" not in builder.states["b_nb"]
    assert f"done {tmp_path / 'a_nb'}" in builder.states["a_nb"]


def test_the_build_fails_when_execute_book_fails_or_dies(overlap, tmp_path, monkeypatch):
    path = tmp_path / "progress"
    monkeypatch.setenv(overlap.ext.PROGRESS_ENV, str(path))
    monkeypatch.setattr(overlap.ext, "_read_serial", lambda builder, names: [builder.read_doc(n) for n in names])
    builder = _Builder(tmp_path, path, ["nb"])
    path.write_text(f"pid {os.getpid()}\ntodo {tmp_path / 'nb'}\nstart\nfailed {tmp_path / 'nb'}\nend\n")
    with pytest.raises(overlap.ext.ExtensionError, match="failed on"):
        overlap.ext._read_serial_beside_execution(builder, ["nb"])
    path.write_text(f"pid {_dead_pid()}\ntodo {tmp_path / 'nb'}\nstart\n")
    with pytest.raises(overlap.ext.ExtensionError, match="died"):
        overlap.ext._read_serial_beside_execution(builder, ["nb"])
    path.write_text(f"pid {_dead_pid()}\n")  # died before listing its notebooks
    with pytest.raises(overlap.ext.ExtensionError, match="died before its end"):
        overlap.ext._read_serial_beside_execution(builder, ["nb"])
    path.write_text(f"pid {os.getpid()}\nend\n")
    with pytest.raises(overlap.ext.ExtensionError, match="before it listed"):
        overlap.ext._read_serial_beside_execution(builder, ["nb"])
    assert builder.read == []


def test_without_the_variable_sphinx_reads_as_usual(overlap, tmp_path, monkeypatch):
    monkeypatch.delenv(overlap.ext.PROGRESS_ENV, raising=False)
    calls = []
    monkeypatch.setattr(overlap.ext, "_read_serial", lambda builder, names: calls.append(list(names)))
    overlap.ext._read_serial_beside_execution(_Builder(tmp_path, tmp_path / "p", []), ["b", "a"])
    assert calls == [["b", "a"]]


def test_myst_nb_never_executes_a_notebook_missing_from_the_cache(overlap, tmp_path, monkeypatch):
    pytest.importorskip("myst_nb")
    from myst_nb.core.execute.cache import NotebookClientCache

    overlap.ext._no_second_execution()
    overlap.ext._no_second_execution()  # once only
    assert NotebookClientCache.start_client._piezoavc_guarded
    monkeypatch.setenv(overlap.ext.PROGRESS_ENV, str(tmp_path / "progress"))
    import nbformat

    client = SimpleNamespace(
        nb_config=SimpleNamespace(execution_cache_path=str(tmp_path / "cache")),
        notebook=nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1 + 1")]),
        path=tmp_path / "nb.ipynb",
    )
    with pytest.raises(overlap.ext.ExtensionError, match="not in the execution cache"):
        NotebookClientCache.start_client(client)


@pytest.mark.parametrize(
    ("argv", "message"),
    [(["--jobs", "2"], "usage"), (["--jobs", "0", "--", "true"], "jobs"), (["--jobs", "2", "--"], "build command")],
)
def test_build_book_rejects_bad_arguments(overlap, argv, message):
    with pytest.raises((ValueError, SystemExit), match=message):
        overlap.driver.main(argv)


# The progress file's lines as scripts/sphinx_overlap.py documents them (written here
# without importing Sphinx: the fakes start in a moment).
_FAKE_EXECUTE = """
import os, sys, time
progress = sys.argv[sys.argv.index("--progress") + 1]
def event(line):
    with open(progress, "a") as stream:
        stream.write(line + "\\n")
event(f"pid {{os.getpid()}}")
time.sleep(0.3)
event("todo /nb")
event("start")
time.sleep(0.3)
event("{last} /nb")
event("end")
sys.exit({code})
"""

_FAKE_BUILD = """
import os, sys
lines = open(os.environ["PIEZOAVC_EXECUTION_PROGRESS"]).read().splitlines()
# execute_book's pid is in the file before the build starts (the build's wait ends if it dies)
assert any(line.startswith("pid ") for line in lines), lines
sys.exit({code})
"""


@pytest.mark.parametrize(
    ("last", "execute_code", "build_code", "expected"),
    [("done", 0, 0, 0), ("failed", 1, 2, 1), ("done", 0, 3, 3)],
)
def test_build_book_runs_the_build_beside_the_execution(
    overlap, tmp_path, monkeypatch, capsys, last, execute_code, build_code, expected
):
    assert overlap.ext.PROGRESS_ENV == "PIEZOAVC_EXECUTION_PROGRESS"
    (tmp_path / "scripts").mkdir()
    (tmp_path / "scripts" / "execute_book.py").write_text(_FAKE_EXECUTE.format(last=last, code=execute_code))
    build = tmp_path / "build.py"
    build.write_text(_FAKE_BUILD.format(code=build_code))
    monkeypatch.setattr(overlap.driver, "ROOT", tmp_path)
    progress = tmp_path / "progress"
    assert (
        overlap.driver.main(["--jobs", "2", "--progress", str(progress), "--", sys.executable, str(build)]) == expected
    )
    out = capsys.readouterr()
    assert "scripts/execute_book.py (exit" in out.out and f"build.py (exit {build_code})" in out.out
    assert overlap.ext.Progress.read(progress).ended
    if last == "failed":
        assert "notebooks failed: /nb" in out.err


def test_build_book_stops_the_execution_when_the_build_cannot_start(overlap, tmp_path, monkeypatch):
    (tmp_path / "scripts").mkdir()
    (tmp_path / "scripts" / "execute_book.py").write_text("import time\ntime.sleep(60)\n")
    monkeypatch.setattr(overlap.driver, "ROOT", tmp_path)
    started = time.perf_counter()
    with pytest.raises(FileNotFoundError):
        overlap.driver.main(["--progress", str(tmp_path / "p"), "--", str(tmp_path / "no-such-command")])
    assert time.perf_counter() - started < 30
