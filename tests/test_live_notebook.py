"""A live figure shown in a notebook kernel: BokehJS reaches the page but not the saved notebook.

The page needs BokehJS before the figure's script runs; a saved notebook must not carry
it (about 8 MB per figure otherwise). ``piezoavc.live.show`` sends it as a JavaScript
output and replaces that output by an empty one at once.
"""

import copy
import os

import nbformat
import pytest

from piezoavc.live.embed import BOOK_BUILD_ENV, MARKER, bokehjs_files

CODE = "from piezoavc import live\nlive.show(live.stack_figure())\n"


def _bokehjs_sample():
    """A stretch of the installed bokeh.min.js: present in any inlined copy of BokehJS."""
    core = next(iter(bokehjs_files().values())).read_text(encoding="utf-8")
    middle = len(core) // 2
    return core[middle : middle + 200], len(core)


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """One kernel, outside the book build, runs a cell that shows a live figure (as nbclient
    executes a notebook): the cell's IOPub messages as they arrived, and the notebook with
    the outputs nbclient built from them (what a saved notebook holds)."""
    nbclient = pytest.importorskip("nbclient")

    class Recording(nbclient.NotebookClient):
        """nbclient's client, keeping every IOPub message of the cell that it processes."""

        received: list

        def process_message(self, msg, cell, cell_index):
            self.received.append(copy.deepcopy(msg))
            return super().process_message(msg, cell, cell_index)

    notebook = nbformat.v4.new_notebook()
    notebook.cells = [nbformat.v4.new_code_cell(CODE)]
    notebook.metadata.kernelspec = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
    client = Recording(
        notebook,
        timeout=300,
        kernel_name="python3",
        resources={"metadata": {"path": str(tmp_path_factory.mktemp("live-notebook"))}},
    )
    client.received = []
    previous = os.environ.pop(BOOK_BUILD_ENV, None)
    try:
        client.execute()  # raises CellExecutionError if the cell fails
    finally:
        if previous is not None:
            os.environ[BOOK_BUILD_ENV] = previous
    kinds = ("display_data", "update_display_data", "error", "stream")
    return [m for m in client.received if m["msg_type"] in kinds], notebook


def test_bokehjs_is_sent_then_replaced_before_the_figure(executed):
    messages, _ = executed
    sample, _ = _bokehjs_sample()
    kinds = [m["msg_type"] for m in messages]
    assert kinds == ["display_data", "update_display_data", "display_data"], kinds
    loader, update, figure = (m["content"] for m in messages)
    assert sample in loader["data"]["application/javascript"]
    display_id = loader["transient"]["display_id"]
    assert update["transient"]["display_id"] == display_id
    assert update["data"] == {"text/plain": ""}
    assert MARKER in figure["data"]["text/html"]
    assert sample not in figure["data"]["text/html"]


def test_saved_notebook_holds_no_bokehjs(executed):
    _, notebook = executed
    saved = nbformat.writes(notebook)
    sample, core_size = _bokehjs_sample()
    assert sample not in saved
    assert not any("application/javascript" in output.get("data", {}) for output in notebook.cells[0].outputs)
    assert any(MARKER in output.get("data", {}).get("text/html", "") for output in notebook.cells[0].outputs)
    # the figure's own document stays (its data and CustomJS), far below one BokehJS
    print(f"saved notebook: {len(saved.encode()) / 1e3:.0f} kB; bokeh.min.js alone: {core_size / 1e3:.0f} kB")
    assert len(saved.encode()) < core_size / 4
