"""The venv's start-up hook that defers rfc3987_syntax's parsers (scripts/lazy_rfc3987_syntax.py).

Run in fresh processes that load the hook from the repository's file (as the venv's
``.pth`` line does), so that what is tested is the file make installs.
"""

from __future__ import annotations

import json
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HOOK = ROOT / "scripts" / "lazy_rfc3987_syntax.py"
INSTALLED = "_piezoavc_lazy_rfc3987_syntax"

pytest.importorskip("rfc3987_syntax")

# IRIs by RFC 3987's grammar, judged by hand: non-ASCII letters are allowed in an IRI (not in
# a URI); a space, a bare "%" or two "#" are not; a relative reference is an IRI reference
# but not an IRI.
CASES = [
    ("iri", "http://example.com/ä?x=1#frag", True),
    ("iri", "urn:isbn:0451450523", True),
    ("iri", "http://exa mple.com/", False),
    ("iri", "http://example.com/%zz", False),
    ("iri", "http://example.com/a#b#c", False),
    ("iri", "//example.com/path", False),
    ("iri_reference", "//example.com/path", True),
    ("iri_reference", "../ä/b", True),
    ("iri_reference", "a b", False),
]

# (the copy the venv's .pth installed is taken off sys.meta_path: the repository's file alone
# is tested)
ISOLATE = "import sys; sys.meta_path[:] = [f for f in sys.meta_path if type(f).__module__ != {installed!r}]\n"
PROBE = (
    ISOLATE
    + """
import json, runpy, sys, time
hook = runpy.run_path(sys.argv[1], run_name="{name}")
import nbformat, jsonschema
helpers_at_import = "rfc3987_syntax.syntax_helpers" in sys.modules
checker = jsonschema.FormatChecker()
formats = {{"iri": "iri", "iri_reference": "iri-reference"}}
through_jsonschema = [checker.conforms(value, formats[term]) for term, value, _ in json.loads(sys.argv[2])]
import rfc3987_syntax
through_module = [rfc3987_syntax.is_valid_syntax(term, value) for term, value, _ in json.loads(sys.argv[2])]
print(json.dumps({{"helpers_at_import": helpers_at_import, "jsonschema": through_jsonschema,
                  "module": through_module, "real": not getattr(sys.modules["rfc3987_syntax"], "_piezoavc_stand_in", False),
                  "iri_function": rfc3987_syntax.is_valid_syntax_iri("http://a/ü")}}))
"""
)


def _probe(code: str) -> dict:
    result = subprocess.run(
        [sys.executable, "-c", code, str(HOOK), json.dumps(CASES)], capture_output=True, text=True, check=True
    )
    return json.loads(result.stdout.strip().splitlines()[-1])


def test_nbformat_no_longer_builds_the_parsers_and_the_answers_are_rfc_3987s():
    found = _probe(PROBE.format(name="lazy_hook", installed=INSTALLED))
    assert found["helpers_at_import"] is False, "importing nbformat still built rfc3987_syntax's parsers"
    expected = [valid for _, _, valid in CASES]
    assert found["jsonschema"] == expected
    assert found["module"] == expected
    assert found["real"], "after first use sys.modules must hold the real module"
    assert found["iri_function"] is True


def test_a_submodule_imported_by_name_still_works():
    code = ISOLATE.format(installed=INSTALLED) + (
        "import runpy, sys; runpy.run_path(sys.argv[1]);"
        "from rfc3987_syntax.syntax_helpers import is_valid_syntax;"
        "import rfc3987_syntax;"
        "print('{\"a\": %s, \"b\": %s}' % (str(is_valid_syntax('iri', 'http://x/y')).lower(),"
        " str(rfc3987_syntax.is_valid_syntax('iri', 'no pe')).lower()))"
    )
    assert _probe(code) == {"a": True, "b": False}


def test_the_venv_made_by_make_has_the_current_hook():
    site = Path(sysconfig.get_path("purelib"))
    if Path(sys.prefix).resolve() != (ROOT / ".venv").resolve():
        pytest.skip("not the project's .venv (make venv installs the hook there)")
    assert (site / f"{INSTALLED}.pth").read_text().strip() == f"import {INSTALLED}"
    assert (site / f"{INSTALLED}.py").read_bytes() == HOOK.read_bytes(), "the venv's copy is stale: run make venv"
    assert any(type(finder).__name__ == "_Finder" for finder in sys.meta_path)
