"""Import modules of the repository's scripts/ folder (not a package) in a test."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

SCRIPTS = Path(__file__).resolve().parents[1] / "scripts"


def import_scripts(*names: str) -> list:
    """The modules ``names`` of scripts/, imported with scripts/ on ``sys.path`` only meanwhile."""
    sys.path.insert(0, str(SCRIPTS))
    try:
        return [importlib.import_module(name) for name in names]
    finally:
        sys.path.remove(str(SCRIPTS))
