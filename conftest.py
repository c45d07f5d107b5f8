"""pytest plugin of the repository: nbval's executions stored as the book's (``make test``).

``pytest --nbval-lax ... --nbval-book-cache=_build/.jupyter_cache notebooks/*.ipynb``:

nbval stays the notebook test (every code cell runs in a fresh kernel per notebook and
must not raise; cells marked ``# NBVAL_CHECK_OUTPUT`` are compared), and each notebook
that passes whole is stored in the book's execution cache (jupyter-cache, the folder
``execute_notebooks: cache`` of ``_config.yml`` reads), so that the book build that
follows (``scripts/execute_book.py``, then ``jupyter-book build``) executes none of them:
each notebook is executed once per ``make test``.

For the stored outputs to be the book's, the kernels run as the book build runs them:

- with :data:`piezoavc.live.embed.BOOK_BUILD_ENV` set (what ``piezoavc.live.sphinx``
  sets in the build's process), so that each chapter's live figure is the kernel-free
  Bokeh figure of the page. The reader's path of those cells (``live.explore`` returning
  ipywidgets sliders over a matplotlib figure) is tested for every chapter's figure by
  ``tests/test_live.py`` (``test_kernel_figure_draws_the_model``) and in a real
  JupyterLab by ``tests_browser/test_jupyterlab.py``;
- with the cells executed with ``store_history=True``, as nbclient (which myst-nb and
  jupyter-cache use) executes them (nbval's own default is ``False``);
- in the notebook's folder (nbval's and nbclient's default alike).

The outputs are rebuilt from the kernel's messages by nbclient's own
``NotebookClient.process_message`` (display updates, ``clear_output``, widget state),
so the stored notebook is what ``jupyter_cache.executors.utils.single_nb_execution``
would have stored: its outputs, execution counts, ``language_info`` from the kernel and
the ipywidgets state in ``metadata.widgets``. The cache is first checked (and emptied if
stale) by ``scripts/sphinx_execution_key.py``, the same check the book build makes, and
a notebook is stored only if the package's sources did not change during the run. A
notebook with a failed or skipped cell, or run only in part (``-k``), is not stored: the
book build then executes it itself. Without ``--nbval-book-cache`` nothing here acts.

With ``--nbval-reuse-book-cache`` too (``make test``, unless ``NBVAL_FRESH=1``), a
notebook that the cache already holds an execution of, made from this same source, is
not executed a second time: ``make book`` followed by ``make test`` executes each
notebook once. "The same source" is the cache's own test: the notebook's code cells
(jupyter-cache's hash) and the fingerprint of the package (every file of ``piezoavc``),
the lock, the Python and the files the chapters read (``scripts/sphinx_execution_key.py``);
whatever differs, the notebook is executed. A stored execution exists only for a run in
which every code cell ran without raising (``allow_errors: false`` in the book's own
execution, a whole pass here), which is what nbval's lax mode asks of each cell; each
cell's test still runs and fails if its stored outputs hold an error, or if the cell was
not executed. The summary names every notebook judged this way. On a fresh clone (CI)
the cache is empty and every notebook is executed.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parent
OPTION = "--nbval-book-cache"


REUSE_OPTION = "--nbval-reuse-book-cache"


def pytest_addoption(parser):
    group = parser.getgroup("nbval")
    group.addoption(
        OPTION,
        dest="nbval_book_cache",
        metavar="DIR",
        default=None,
        help="run the kernels as the book build does and store every notebook that passes "
        "in the book's jupyter-cache folder DIR (see the repository's conftest.py)",
    )
    group.addoption(
        REUSE_OPTION,
        dest="nbval_reuse_book_cache",
        action="store_true",
        default=False,
        help=f"with {OPTION}: a notebook whose execution of this same source is already in the "
        "cache (by `make book` or an earlier nbval run) is judged from that execution instead "
        "of being executed again (see the repository's conftest.py)",
    )


def pytest_configure(config):
    folder = config.getoption("nbval_book_cache", None)
    if folder:
        config.pluginmanager.register(BookCache(config, Path(folder).resolve()), "piezoavc-nbval-book-cache")


@dataclass
class _Notebook:
    """One notebook being run by nbval: its copy that receives the outputs."""

    path: Path
    notebook: object
    client: object
    code_cells: list[int]
    counter: int = 0
    passed: set = field(default_factory=set)
    problem: str | None = None
    seconds: float = 0.0


class BookCache:
    def __init__(self, config, folder: Path):
        sys.path.insert(0, str(ROOT / "scripts"))
        import sphinx_execution_key
        from nbval import kernel as nbval_kernel

        from piezoavc.live.embed import BOOK_BUILD_ENV

        self.config = config
        self.folder = folder
        self.key = sphinx_execution_key
        self.fingerprint = sphinx_execution_key.fingerprint(ROOT)
        self.notebooks: dict[str, _Notebook] = {}
        self.stored: list[str] = []
        self.not_stored: list[str] = []
        self.reuse = bool(config.getoption("nbval_reuse_book_cache", False))
        self.reused: list[str] = []
        # the kernels inherit this process's environment: they run as the book build's
        os.environ[BOOK_BUILD_ENV] = "1"
        self._patch(nbval_kernel.RunningKernel)

    # -- recording the kernel's messages ------------------------------------------------
    def _patch(self, running_kernel):
        self._running_kernel = running_kernel
        self._originals = (running_kernel.get_message, running_kernel.execute_cell_input)
        get_message, execute_cell_input = self._originals

        def recording_get_message(kernel, stream, timeout=None):
            msg = get_message(kernel, stream, timeout=timeout)
            if stream == "iopub":
                kernel.__dict__.setdefault("_book_messages", []).append(msg)
            elif msg.get("msg_type") == "kernel_info_reply" and "language_info" in msg["content"]:
                kernel.__dict__["_book_language_info"] = msg["content"]["language_info"]
            return msg

        def execute_with_history(kernel, cell_input, allow_stdin=None):
            kernel.__dict__["_book_messages"] = []
            msg_id = kernel.kc.execute(cell_input, store_history=True, allow_stdin=allow_stdin, stop_on_error=False)
            kernel.__dict__["_book_msg_id"] = msg_id
            return msg_id

        running_kernel.get_message = recording_get_message
        running_kernel.execute_cell_input = execute_with_history

    def pytest_unconfigure(self, config):
        self._running_kernel.get_message, self._running_kernel.execute_cell_input = self._originals

    # -- a notebook whose execution of this source is in the cache ---------------------------
    @pytest.hookimpl(trylast=True)
    def pytest_collection_modifyitems(self, session, config, items):
        if not self.reuse:
            return
        import nbformat
        from jupyter_cache import get_cache
        from nbval.plugin import IPyNbCell

        by_file: dict = {}
        for item in items:
            if isinstance(item, IPyNbCell):
                by_file.setdefault(item.parent, []).append(item)
        if not by_file:
            return
        with self.key.locked(self.folder):
            self._check_staleness()
            cache = get_cache(str(self.folder))
            for node, cells in by_file.items():
                path = Path(str(node.fspath)).resolve()
                try:
                    record = cache.match_cache_notebook(nbformat.read(path, as_version=4))
                except KeyError:
                    continue
                executed = cache.get_cache_bundle(record.pk).nb
                self._judge_from_cache(node, cells, executed, record)
                name = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
                when = record.created.strftime("%H:%M:%S") if record.created else "?"
                by = (record.data or {}).get("by", "the book's execution")
                self.reused.append(f"{name} (stored {when} by {by})")

    @staticmethod
    def _judge_from_cache(node, cells, executed, record) -> None:
        """Every cell of ``node`` tested on its stored execution; no kernel is started."""
        code = [cell for cell in executed.cells if cell.cell_type == "code"]
        node.judged_from_cache = True
        node.setup = lambda: None
        node.teardown = lambda: None

        def runtest(item):
            if item.cell_num >= len(code) or code[item.cell_num].source != item.cell.source:
                raise AssertionError(
                    f"the stored execution (cache record {record.pk}) does not hold this cell: "
                    f"run with NBVAL_FRESH=1 (or remove {OPTION}'s folder)"
                )
            stored = code[item.cell_num]
            errors = [o for o in stored.get("outputs", []) if o.get("output_type") == "error"]
            if errors:
                error = errors[0]
                raise AssertionError(
                    f"the stored execution of cell {item.cell_num} raised {error.get('ename')}: {error.get('evalue')}"
                )
            if stored.source.strip() and stored.get("execution_count") is None:
                raise AssertionError(f"cell {item.cell_num} was not executed in the stored execution")

        for item in cells:
            item.runtest = runtest.__get__(item)

    def _check_staleness(self) -> None:
        """The build's staleness check: a cache made from other sources is emptied."""
        app = SimpleNamespace(
            config=SimpleNamespace(nb_execution_mode="cache", nb_execution_cache_path=str(self.folder)),
            outdir=str(self.folder.parent / "html"),
            srcdir=str(ROOT),
        )
        self.key.LOGGER = SimpleNamespace(info=lambda message: None)
        self.key._invalidate_stale_cache(app)

    # -- one notebook's copy --------------------------------------------------------------
    def _state(self, item) -> _Notebook:
        key = item.parent.nodeid
        if key not in self.notebooks:
            import nbformat
            from nbclient import NotebookClient

            path = Path(str(item.parent.fspath)).resolve()
            notebook = nbformat.read(path, as_version=4)
            code = [i for i, cell in enumerate(notebook.cells) if cell.cell_type == "code"]
            self.notebooks[key] = _Notebook(path, notebook, NotebookClient(notebook, record_timing=False), code)
        return self.notebooks[key]

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_makereport(self, item, call):
        outcome = yield
        from nbval.plugin import IPyNbCell

        if not isinstance(item, IPyNbCell) or getattr(item.parent, "judged_from_cache", False):
            return
        report = outcome.get_result()
        state = self._state(item)
        if report.when == "call":
            state.seconds += report.duration
        if report.skipped:
            state.problem = state.problem or f"cell {item.cell_num} skipped"
        elif report.failed:
            state.problem = state.problem or f"cell {item.cell_num} failed ({report.when})"
        elif report.when == "call" and state.problem is None:
            self._replay(item, state)
            state.passed.add(item.cell_num)
            if len(state.passed) == len(state.code_cells):
                self._store(state)

    def _replay(self, item, state: _Notebook) -> None:
        """The cell's outputs, as nbclient builds them from the same messages."""
        from nbclient.exceptions import CellExecutionComplete

        index = state.code_cells[item.cell_num]
        cell = state.notebook.cells[index]
        if not cell.source.strip():  # nbclient does not execute an empty cell
            return
        kernel = item.parent.kernel
        msg_id = kernel.__dict__.get("_book_msg_id")
        client = state.client
        cell.outputs = []
        client.clear_before_next_output = False
        for msg in kernel.__dict__.get("_book_messages", []):
            if msg["parent_header"].get("msg_id") != msg_id:
                continue
            try:
                client.process_message(msg, cell, index)
            except CellExecutionComplete:
                break
        state.counter += 1
        cell.execution_count = state.counter
        for output in cell.outputs:
            if output.get("output_type") == "execute_result":
                output["execution_count"] = state.counter
        if "_book_language_info" in kernel.__dict__:
            state.notebook.metadata["language_info"] = kernel.__dict__["_book_language_info"]

    def _store(self, state: _Notebook) -> None:
        name = state.path.relative_to(ROOT) if state.path.is_relative_to(ROOT) else state.path
        if self.key.fingerprint(ROOT) != self.fingerprint:
            self.not_stored.append(f"{name} (piezoavc's sources changed during the run)")
            return
        from jupyter_cache import get_cache
        from jupyter_cache.base import CacheBundleIn

        state.client.set_widgets_metadata()
        # one writer at a time (two nbval processes and execute_book.py may run side by side)
        with self.key.locked(self.folder):
            self._check_staleness()
            cache = get_cache(str(self.folder))
            record = cache.add_nb_to_project(str(state.path))
            cache.cache_notebook_bundle(
                CacheBundleIn(state.notebook, record.uri, data={"execution_seconds": state.seconds, "by": "nbval"}),
                check_validity=False,
                overwrite=True,
            )
        self.stored.append(str(name))

    def pytest_terminal_summary(self, terminalreporter):
        for key, state in self.notebooks.items():
            if state.problem is not None:
                self.not_stored.append(f"{key} ({state.problem})")
            elif len(state.passed) != len(state.code_cells) and str(key) not in self.stored:
                self.not_stored.append(f"{key} (run in part)")
        terminalreporter.write_line(
            f"nbval book cache: {len(self.stored)} notebook(s) stored in {self.folder} "
            f"for the book build ({time.strftime('%H:%M:%S')})"
        )
        for line in self.not_stored:
            terminalreporter.write_line(f"nbval book cache: not stored: {line}")
        if self.reused:
            terminalreporter.write_line(
                f"nbval book cache: {len(self.reused)} notebook(s) not executed again, each cell judged "
                "from the stored execution of this same source (NBVAL_FRESH=1 executes them):"
            )
            for line in self.reused:
                terminalreporter.write_line(f"  {line}")
