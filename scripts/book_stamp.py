"""Was the built book made, whole and checked, from the tree as it is now?

``make book`` writes a stamp into the built HTML folder after every step of the build has
passed (notebooks executed, ``jupyter-book build -W -n``, the offline and no-stderr checks,
the PDF): a digest of every file of the working tree that git tracks or would track (its
``.gitignore`` leaves out builds, caches and the venv), whose names and contents are read
now, and of the Python. When the stamp matches, the book in that folder is what building
again would make, and ``make book`` (so ``make test`` after ``make book``) does not build it
again. Any change to a file of the tree (a chapter, the package, the lock, a script, a
test) makes it build again; so does a tree that is not a git checkout (no digest).

    python scripts/book_stamp.py digest              # the tree's digest (``none`` if not git)
    python scripts/book_stamp.py check _build/html   # exit 0: current; 1: build again

``make book`` takes the digest before it builds and writes it to ``_build/html/.piezoavc-built-from`` once
every step has passed, so that a file edited during the build makes the next one build.
"""

from __future__ import annotations

import hashlib
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STAMP = ".piezoavc-built-from"


def tree_digest(root: Path = ROOT) -> str | None:
    """SHA-256 of the tree's tracked and trackable files (names and contents) and the Python."""
    try:
        listed = subprocess.run(
            ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
            cwd=root,
            capture_output=True,
            check=True,
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    digest = hashlib.sha256(sys.version.encode() + b"\0")
    for name in sorted(set(listed.split(b"\0")) - {b""}):
        path = root / name.decode()
        if path.is_file():  # a tracked file deleted in the tree is left out (and changes the digest)
            digest.update(name + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


def main(argv: list[str]) -> int:
    if len(argv) == 1 and argv[0] == "digest":
        print(tree_digest() or "none")
        return 0
    if len(argv) == 2 and argv[0] == "check":
        digest, stamp = tree_digest(), Path(argv[1]) / STAMP
        return 0 if digest is not None and stamp.is_file() and stamp.read_text().strip() == digest else 1
    print("usage: python scripts/book_stamp.py digest | check FOLDER", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
