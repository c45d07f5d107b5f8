"""``--nbval-reuse-book-cache`` (conftest.py): a notebook whose execution of this same
source is in the book's cache is judged from it, and executed when anything differs.

The notebook below raises in its second cell if it is run. The cache is given, by hand, an
"execution" of it with clean outputs: judged from the cache it passes (so it was not run),
an error output stored in a cell fails that cell's test, and without the option, or with a
cache made from other sources, it is not judged from the cache.
"""

import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

CELLS = ["x = 2", "1 / 0  # raises if the notebook is executed", "x * 21"]


@pytest.fixture
def folder():
    """A folder under the repository's git-ignored ``_build/`` (the root conftest.py, which
    holds the plugin, applies to notebooks under the repository only)."""
    (ROOT / "_build").mkdir(exist_ok=True)
    path = Path(tempfile.mkdtemp(prefix="test-nbval-reuse-", dir=ROOT / "_build"))
    yield path
    shutil.rmtree(path, ignore_errors=True)


def _notebooks(folder: Path, error_in: dict[str, int | None]):
    """Notebooks on disk (clean), and one cache folder holding an 'execution' of each
    (with an error output in cell ``error_in[name]``, if not None)."""
    nbformat = pytest.importorskip("nbformat")
    jupyter_cache = pytest.importorskip("jupyter_cache")
    import sphinx_execution_key
    from jupyter_cache.base import CacheBundleIn

    cache = folder / "_build" / ".jupyter_cache"
    cache.mkdir(parents=True)
    (cache / sphinx_execution_key.STAMP).write_text(sphinx_execution_key.fingerprint(ROOT) + "\n")
    store = jupyter_cache.get_cache(str(cache))
    paths = []
    for name, error in error_in.items():
        notebook = nbformat.v4.new_notebook()
        # (a cell of its own: jupyter-cache keys an execution on the code cells' sources)
        notebook.cells = [nbformat.v4.new_code_cell(source) for source in (f"name = {name!r}", *CELLS)]
        notebook.metadata.kernelspec = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
        path = folder / f"{name}.ipynb"
        nbformat.write(notebook, path)
        executed = nbformat.read(path, as_version=4)
        for count, cell in enumerate(executed.cells, start=1):
            cell.execution_count = count
            if count - 1 == error:
                cell.outputs = [nbformat.v4.new_output("error", ename="ZeroDivisionError", evalue="division by zero")]
        executed.cells[3].outputs = [nbformat.v4.new_output("execute_result", {"text/plain": "42"}, execution_count=4)]
        record = store.add_nb_to_project(str(path))
        store.cache_notebook_bundle(CacheBundleIn(executed, record.uri), check_validity=False, overwrite=True)
        paths.append(path)
    return paths, cache


def _nbval(forked_pytest, paths, cache: Path, *options: str):
    """An nbval process (``python -m pytest --nbval-lax ...``), forked from the session's
    server (tests/pytest_forkserver.py: the third-party imports are done once)."""
    pytest.importorskip("nbval")
    env = {k: v for k, v in os.environ.items() if k != "PIEZOAVC_LIVE_BOOK_BUILD"}
    return forked_pytest.run(
        ["-q", "-rA", "-p", "no:cacheprovider", "--nbval-lax", "--nbval-current-env",
         f"--rootdir={ROOT}", "-c", str(ROOT / "pyproject.toml"), f"--nbval-book-cache={cache}", *options,
         *map(str, paths)],
        cwd=ROOT, env=env, timeout=300,
    )  # fmt: skip


def test_notebooks_in_the_cache_are_judged_from_their_stored_execution(folder, forked_pytest):
    """One nbval process (each costs seconds): a clean stored execution passes every cell,
    though its second cell raises when run (so nothing was executed); an error stored in a
    cell fails that cell's test alone."""
    (clean, failing), cache = _notebooks(folder, {"clean": None, "failing": 2})
    run = _nbval(forked_pytest, [clean, failing], cache, "--nbval-reuse-book-cache")
    assert run.returncode == 1, run.stdout + run.stderr
    assert "1 failed, 7 passed" in run.stdout, run.stdout
    for cell in range(4):
        assert f"PASSED {clean.relative_to(ROOT)}::Cell {cell}" in run.stdout, run.stdout
    assert f"FAILED {failing.relative_to(ROOT)}::Cell 2" in run.stdout, run.stdout
    assert "ZeroDivisionError" in run.stdout, run.stdout
    assert "2 notebook(s) not executed again" in run.stdout and "clean.ipynb" in run.stdout, run.stdout


# Whether a notebook is judged from the cache is decided when nbval collects it; the
# collection alone (no kernel started) shows the two cases where it must not be.
def test_without_the_option_the_notebook_is_not_judged_from_the_cache(folder, forked_pytest):
    paths, cache = _notebooks(folder, {"clean": None})
    run = _nbval(forked_pytest, paths, cache, "--collect-only")
    assert run.returncode == 0, run.stdout + run.stderr
    assert "4 tests collected" in run.stdout and "not executed again" not in run.stdout, run.stdout


def test_a_cache_made_from_other_sources_is_not_reused(folder, forked_pytest):
    import sphinx_execution_key

    paths, cache = _notebooks(folder, {"clean": None})
    (cache / sphinx_execution_key.STAMP).write_text("0" * 64 + "\n")  # another package, lock or Python
    run = _nbval(forked_pytest, paths, cache, "--nbval-reuse-book-cache", "--collect-only")
    assert run.returncode == 0, run.stdout + run.stderr
    assert "4 tests collected" in run.stdout and "not executed again" not in run.stdout, run.stdout


def test_the_execution_key_follows_the_package_data_and_the_bibliography(tmp_path, monkeypatch):
    """The chapters read piezoavc/data/*.csv (through the package) and references.bib: a
    change in either must make the cached executions stale (a copy of both is changed)."""
    import importlib.util
    from types import SimpleNamespace

    import sphinx_execution_key

    package = Path(importlib.util.find_spec("piezoavc").submodule_search_locations[0])
    copy = tmp_path / "piezoavc"
    shutil.copytree(package, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name: SimpleNamespace(submodule_search_locations=[str(copy)])
    )
    for name in (*sphinx_execution_key.READ_BY_CHAPTERS, "requirements.txt"):
        shutil.copy(ROOT / name, tmp_path / name)
    before = sphinx_execution_key.fingerprint(tmp_path)
    assert sphinx_execution_key.fingerprint(tmp_path) == before

    bib = tmp_path / "references.bib"
    bib.write_text(bib.read_text() + "\n% changed\n")
    after_bib = sphinx_execution_key.fingerprint(tmp_path)
    assert after_bib != before

    (data,) = sorted(copy.glob("data/*.csv"))[:1] or pytest.fail("the package's data file moved")
    data.write_text(data.read_text() + "\n")
    assert sphinx_execution_key.fingerprint(tmp_path) != after_bib
