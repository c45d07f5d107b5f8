"""The nbval plugin of conftest.py (``--nbval-book-cache``) stores what the book's own
execution stores, and the search extension indexes math as typed words."""

import json
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path
from types import SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

CELLS = [
    "import os\nprint('stream', 1)\nos.environ.get('PIEZOAVC_LIVE_BOOK_BUILD')",
    "from IPython.display import HTML, clear_output, display\n"
    "handle = display(HTML('<b>first</b>'), display_id=True)\nhandle.update(HTML('<b>updated</b>'))",
    "print('gone')\nclear_output(wait=True)\nprint('kept')",
    "",
    "[n * n for n in range(4)]",
    # IPython's history (store_history=True, as nbclient executes): the last result
    "print(_[-1], len(Out))",
]


@pytest.fixture(scope="module")
def folder():
    """A folder inside the repository (git-ignored ``_build/``): the repository's root
    conftest.py, which holds the plugin, applies to the notebooks under it only."""
    (ROOT / "_build").mkdir(exist_ok=True)
    path = Path(tempfile.mkdtemp(prefix="test-nbval-book-cache-", dir=ROOT / "_build"))
    yield path
    shutil.rmtree(path, ignore_errors=True)


def _notebook(path: Path) -> Path:
    nbformat = pytest.importorskip("nbformat")
    notebook = nbformat.v4.new_notebook()
    notebook.cells = [nbformat.v4.new_code_cell(source) for source in CELLS]
    notebook.cells.insert(1, nbformat.v4.new_markdown_cell("text"))
    notebook.metadata.kernelspec = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
    nbformat.write(notebook, path)
    return path


def _failing_notebook(path: Path) -> Path:
    nbformat = pytest.importorskip("nbformat")
    notebook = nbformat.v4.new_notebook()
    notebook.cells = [nbformat.v4.new_code_cell("x = 1"), nbformat.v4.new_code_cell("1 / 0")]
    notebook.metadata.kernelspec = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
    nbformat.write(notebook, path)
    return path


def _outputs(notebook):
    """Code cells' outputs and counts, without the random display ids."""
    cells = []
    for cell in notebook.cells:
        if cell.cell_type != "code":
            continue
        outputs = json.loads(json.dumps(cell.outputs))
        for output in outputs:
            output.get("transient", {}).pop("display_id", None)
        cells.append((cell.execution_count, outputs))
    return cells


@pytest.fixture(scope="module")
def nbval_run(folder, forked_pytest):
    """One nbval process (as ``make test`` runs it) on a notebook that passes and one that
    fails, both stored into one cache if they may be: each test below reads its facts of
    the run (the outcome of every cell from ``-rA``, the plugin's summary, the cache)."""
    pytest.importorskip("nbval")
    passing = _notebook(folder / "tiny.ipynb")
    failing = _failing_notebook(folder / "fails.ipynb")
    cache = folder / "_build" / ".jupyter_cache"
    env = {k: v for k, v in os.environ.items() if k != "PIEZOAVC_LIVE_BOOK_BUILD"}
    run = forked_pytest.run(  # tests/pytest_forkserver.py: the third-party imports are done once
        ["-q", "-rA", "-p", "no:cacheprovider", "--nbval-lax", "--nbval-current-env",
         f"--rootdir={ROOT}", "-c", str(ROOT / "pyproject.toml"), f"--nbval-book-cache={cache}",
         str(passing), str(failing)],
        cwd=ROOT, env=env, timeout=300,
    )  # fmt: skip
    outcomes = {}  # (notebook file name, cell number): PASSED / FAILED / ...
    for line in run.stdout.splitlines():
        match = re.match(r"^(PASSED|FAILED|ERROR|SKIPPED|XFAIL|XPASS) \S*?([\w.-]+\.ipynb)::Cell (\d+)", line)
        if match:
            outcomes[match[2], int(match[3])] = match[1]
    return SimpleNamespace(run=run, outcomes=outcomes, cache=cache, passing=passing, failing=failing)


def test_nbval_stores_what_the_book_execution_stores(nbval_run):
    jupyter_cache = pytest.importorskip("jupyter_cache")
    import nbformat
    from jupyter_cache.executors.utils import single_nb_execution

    run, path, cache = nbval_run.run, nbval_run.passing, nbval_run.cache
    tmp_path = path.parent
    # every code cell of the passing notebook passed (the failing notebook beside it fails)
    cells = [(path.name, n) for n in range(len(CELLS))]
    assert {cell: nbval_run.outcomes.get(cell) for cell in cells} == dict.fromkeys(cells, "PASSED"), run.stdout
    assert "1 notebook(s) stored" in run.stdout, run.stdout
    stored = jupyter_cache.get_cache(str(cache)).merge_match_into_notebook(nbformat.read(path, as_version=4))[1]

    reference = nbformat.read(path, as_version=4)
    os.environ["PIEZOAVC_LIVE_BOOK_BUILD"] = "1"  # as piezoavc.live.sphinx sets it in the build
    try:
        result = single_nb_execution(reference, cwd=str(tmp_path), timeout=120, allow_errors=False)
    finally:
        os.environ.pop("PIEZOAVC_LIVE_BOOK_BUILD")
    assert result.err is None, result.exc_string

    assert _outputs(stored) == _outputs(reference)
    assert stored.metadata["language_info"] == reference.metadata["language_info"]
    # hand values: the book's environment, one updated display, the output after clear_output
    first, display, cleared, empty, result_cell, history = _outputs(stored)
    assert first[1][-1]["data"]["text/plain"] == "'1'"
    assert [o["data"]["text/html"] for o in display[1]] == ["<b>updated</b>"]
    assert [o.get("text") for o in cleared[1]] == ["kept\n"]
    assert empty == (None, [])
    assert result_cell[0] == 4 and result_cell[1][0]["data"]["text/plain"] == "[0, 1, 4, 9]"
    # the results are kept: the cell's value in `_`, and the two results in `Out`
    assert [o.get("text") for o in history[1]] == ["9 2\n"]


def test_a_failing_notebook_is_not_stored(nbval_run):
    jupyter_cache = pytest.importorskip("jupyter_cache")
    import nbformat

    run, path = nbval_run.run, nbval_run.failing
    assert run.returncode != 0
    assert nbval_run.outcomes.get((path.name, 0)) == "PASSED", run.stdout
    assert nbval_run.outcomes.get((path.name, 1)) == "FAILED", run.stdout
    # only the passing notebook was stored; the failing one is named with its failed cell
    assert "1 notebook(s) stored" in run.stdout, run.stdout
    (line,) = [line for line in run.stdout.splitlines() if line.startswith("nbval book cache: not stored:")]
    assert path.name in line and "cell 1 failed" in line, run.stdout
    with pytest.raises(KeyError):
        jupyter_cache.get_cache(str(nbval_run.cache)).merge_match_into_notebook(nbformat.read(path, as_version=4))


def test_math_is_indexed_as_typed_words():
    sphinx_search = pytest.importorskip("sphinx_search")
    assert sphinx_search.math_words(r"k_{33}^2 = d_{33}^2/(s^E_{33}\varepsilon^T_{33})") == [
        "k33", "d33", "sE33", "s33", "εT33", "ε33",
    ]  # fmt: skip
    assert sphinx_search.math_words(r"\bar c_{33} + e_{31}") == ["c33", "e31"]
    assert sphinx_search.math_words(r"x + y") == []
