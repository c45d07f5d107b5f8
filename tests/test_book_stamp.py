"""scripts/book_stamp.py: the built book counts as current only for the tree it was built from."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

import book_stamp  # noqa: E402


@pytest.fixture
def tree(tmp_path):
    if subprocess.run(["git", "--version"], capture_output=True).returncode != 0:
        pytest.skip("git not found")
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    (tmp_path / ".gitignore").write_text("_build/\n")
    (tmp_path / "chapter.md").write_text("# one\n")
    subprocess.run(["git", "-C", str(tmp_path), "add", "."], check=True)
    return tmp_path


def test_digest_follows_tracked_and_new_files_not_ignored_ones(tree):
    before = book_stamp.tree_digest(tree)
    assert book_stamp.tree_digest(tree) == before  # read twice, the same tree
    (tree / "_build").mkdir()
    (tree / "_build" / "page.html").write_text("built")  # ignored: a build output
    assert book_stamp.tree_digest(tree) == before
    (tree / "chapter.md").write_text("# two\n")  # an edit, not committed
    edited = book_stamp.tree_digest(tree)
    assert edited != before
    (tree / "new.py").write_text("x = 1\n")  # a new file git would track
    assert book_stamp.tree_digest(tree) != edited
    (tree / "new.py").unlink()
    (tree / "chapter.md").unlink()  # a tracked file deleted
    assert book_stamp.tree_digest(tree) not in (before, edited)


def test_not_a_git_checkout_has_no_digest(tmp_path):
    assert book_stamp.tree_digest(tmp_path / "not-a-repository") is None


def test_check_needs_the_stamp_of_this_tree(tmp_path, monkeypatch):
    html = tmp_path / "html"
    html.mkdir()
    monkeypatch.setattr(book_stamp, "tree_digest", lambda root=None: "a" * 64)
    assert book_stamp.main(["check", str(html)]) == 1  # no stamp
    (html / book_stamp.STAMP).write_text("b" * 64 + "\n")
    assert book_stamp.main(["check", str(html)]) == 1  # another tree's
    (html / book_stamp.STAMP).write_text("a" * 64 + "\n")
    assert book_stamp.main(["check", str(html)]) == 0
    monkeypatch.setattr(book_stamp, "tree_digest", lambda root=None: None)
    assert book_stamp.main(["check", str(html)]) == 1  # no digest: always build
    assert book_stamp.main(["write", str(html)]) == 2  # unknown command
