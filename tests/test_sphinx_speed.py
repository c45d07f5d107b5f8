"""scripts/sphinx_speed.py and scripts/jupyter_book_build.py: the book build's parallel jobs and
shared navigation (the built book itself is compared by `make book`'s checks)."""

from __future__ import annotations

from importlib.metadata import version
from pathlib import Path
from types import SimpleNamespace

import pytest
from scripts_import import import_scripts

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def scripts():
    pytest.importorskip("sphinx")
    sphinx_speed, jupyter_book_build = import_scripts("sphinx_speed", "jupyter_book_build")
    return SimpleNamespace(speed=sphinx_speed, build=jupyter_book_build)


def _extension(parallel_read_safe):
    return SimpleNamespace(parallel_read_safe=parallel_read_safe)


def test_only_the_reviewed_versions_are_declared_parallel_safe(scripts):
    reviewed = scripts.speed.REVIEWED
    for module, (distribution, pinned) in reviewed.items():
        # requirements.txt pins the reviewed versions: an upgrade must be reviewed again
        assert version(distribution) == pinned, (module, version(distribution))
    app = SimpleNamespace(
        extensions={
            "sphinx_multitoc_numbering": _extension(None),
            "sphinx_jupyterbook_latex": _extension(False),  # declares itself unsafe: left so
            "other_extension": _extension(None),  # not reviewed: left undeclared
        }
    )
    assert scripts.speed.declare_reviewed(app) == ["sphinx_multitoc_numbering"]
    assert app.extensions["sphinx_multitoc_numbering"].parallel_read_safe is True
    assert app.extensions["sphinx_jupyterbook_latex"].parallel_read_safe is False
    assert app.extensions["other_extension"].parallel_read_safe is None


def test_another_version_is_not_declared(scripts, monkeypatch):
    monkeypatch.setattr(scripts.speed, "version", lambda distribution: "99.0")
    app = SimpleNamespace(extensions={"sphinx_multitoc_numbering": _extension(None)})
    assert scripts.speed.declare_reviewed(app) == []
    assert app.extensions["sphinx_multitoc_numbering"].parallel_read_safe is None


def test_viewcode_modules_without_documented_names_are_dropped(scripts):
    env = SimpleNamespace(
        _viewcode_modules={
            "piezoavc.stack": ("code", {"Stack": ()}, {"Stack": "book/api/stack"}, "piezoavc.stack"),
            "pathlib": ("code", {"Path": ()}, {}, "piezoavc.live.embed"),
            "broken": False,  # no source: kept as viewcode records it
        }
    )
    assert scripts.speed._drop_unused_viewcode_modules(None, env) == []
    assert sorted(env._viewcode_modules) == ["broken", "piezoavc.stack"]


def _page(speed, app, pagename, calls):
    def toctree(**kwargs):
        calls.append((pagename, kwargs))
        return f"<ul>{pagename}:{sorted(kwargs.items())}</ul>"

    context = {"toctree": toctree}
    speed._share_toctree(app, pagename, "page.html", context, None)
    return context["toctree"]


def test_the_navigation_is_shared_by_folder_for_pages_outside_the_toc(scripts):
    app = SimpleNamespace(
        env=SimpleNamespace(all_docs={"book/intro": 0, "notebooks/02_stack": 0}),
        builder=SimpleNamespace(_piezoavc_shared_toctrees={}, get_target_uri=lambda name: name + ".html"),
    )
    calls = []
    first = _page(scripts.speed, app, "_modules/piezoavc/stack", calls)(maxdepth=4, collapse=False)
    second = _page(scripts.speed, app, "_modules/piezoavc/design", calls)(maxdepth=4, collapse=False)
    assert first == second and len(calls) == 1  # same folder, same arguments: made once
    _page(scripts.speed, app, "_modules/piezoavc/design", calls)(maxdepth=2, collapse=False)
    _page(scripts.speed, app, "_modules/piezoavc/live/kernel", calls)(maxdepth=4, collapse=False)
    assert len(calls) == 3  # other arguments, another folder: made again
    # a page of the book has its own "current" entry: never shared
    _page(scripts.speed, app, "notebooks/02_stack", calls)(maxdepth=4, collapse=False)
    _page(scripts.speed, app, "notebooks/02_stack", calls)(maxdepth=4, collapse=False)
    assert len(calls) == 5


@pytest.mark.parametrize(
    ("argv", "message"),
    [(["--jobs", "two", "."], "--jobs must be a positive integer"), (["--jobs", "0", "."], "--jobs must be")],
)
def test_jupyter_book_build_rejects_a_bad_jobs_count(scripts, argv, message):
    with pytest.raises(ValueError, match=message):
        scripts.build.main(argv)


@pytest.mark.filterwarnings("ignore:'BaseCommand' is deprecated:DeprecationWarning")
def test_jupyter_book_build_passes_the_jobs_to_sphinx(scripts, monkeypatch):
    import jupyter_book.cli.main
    import jupyter_book.sphinx

    seen = {}

    def fake_cli(args, prog_name):
        seen["args"] = args
        seen["jobs"] = jupyter_book.sphinx.build_sphinx.keywords["jobs"]
        return 0

    monkeypatch.setattr(jupyter_book.cli.main, "main", fake_cli)
    monkeypatch.setattr(jupyter_book.sphinx, "build_sphinx", jupyter_book.sphinx.build_sphinx)
    assert scripts.build.main(["--jobs", "2", ".", "-W"]) == 0
    assert seen == {"args": ["build", ".", "-W"], "jobs": 2}


def test_the_api_pages_are_read_in_one_process(scripts):
    import yaml

    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())

    def files(entries):
        for entry in entries:
            if "file" in entry:
                yield entry["file"]
            yield from files(entry.get("sections", []) + entry.get("chapters", []))

    docnames = sorted([toc["root"], *files(toc["parts"])])
    assert sum(n.startswith(scripts.speed.SERIAL_GROUP) for n in docnames) >= 2
    # the book as it is: its API pages fall in one chunk of Sphinx's 2-process read
    assert scripts.speed.in_one_chunk(docnames, 2)
    # split between chunks (as if they came last): detected, and then read serially
    renamed = sorted(n.replace("book/api/", "zz/api/") for n in docnames)
    assert not scripts.speed.in_one_chunk(renamed, 2, prefix="zz/api/")


def _toc(*items):
    from docutils import nodes

    toc = nodes.bullet_list()
    toc.extend(items)
    return toc


def _entry(ref, anchor, title, *children):
    from docutils import nodes
    from sphinx import addnodes

    reference = nodes.reference("", "", nodes.Text(title), internal=True, refuri=ref, anchorname=anchor)
    item = nodes.list_item("", addnodes.compact_paragraph("", "", reference))
    if children:
        item.append(_toc(*children))
    return item


def _tocs():
    from sphinx import addnodes

    def toctree(*refs, **options):
        return addnodes.toctree(entries=[(None, ref) for ref in refs], **options)

    return {
        # a page with sections, one of them with subsections, and a toctree under its title
        "a": _toc(
            _entry(
                "a",
                "",
                "A",
                _entry("a", "#s1", "S1", _entry("a", "#s11", "S11")),
                _entry("a", "#s2", "S2"),
                toctree("c", "d"),
            ),
        ),
        "b": _toc(_entry("b", "", "B", _entry("b", "#x", "X", _entry("b", "#y", "Y", _entry("b", "#z", "Z"))))),
        "c": _toc(_entry("c", "", "C")),
        # a toctree deeper down (in a section): copied whole, as Sphinx does
        "d": _toc(_entry("d", "", "D", _entry("d", "#t", "T", toctree("e")))),
        "e": _toc(_entry("e", "", "E", _entry("e", "#u", "U"))),
    }


@pytest.mark.parametrize("titles_only", [True, False])
@pytest.mark.parametrize("collapse", [False, True])
@pytest.mark.parametrize("ancestors", [frozenset(), frozenset({"a", "d"})])
@pytest.mark.parametrize("tocdepth", [0, 1, 2])
def test_the_titles_only_navigation_is_sphinxs(scripts, monkeypatch, titles_only, collapse, ancestors, tocdepth):
    import sphinx.environment.adapters.toctree as adapter
    from sphinx import addnodes
    from sphinx.util.matching import Matcher
    from sphinx.util.tags import Tags

    tocs = _tocs()
    env = SimpleNamespace(tocs=tocs, metadata={name: {"tocdepth": tocdepth} for name in tocs}, titles={})
    root = addnodes.toctree(entries=[(None, "a"), (None, "b")], includehidden=True)

    def navigation(entries, standard):
        monkeypatch.setattr(adapter, "_entries_from_toctree", entries)
        monkeypatch.setattr(adapter, "_toctree_standard_entry", standard)
        result = adapter._entries_from_toctree(
            env, True, titles_only, collapse, True, Tags(), ancestors, Matcher([]), Matcher([]), root, []
        )
        return [node.pformat() for node in result]

    before = [toc.pformat() for toc in tocs.values()]
    sphinx_own = navigation(scripts.speed._entries_from_toctree, scripts.speed._toctree_standard_entry)
    reduced = navigation(scripts.speed._entries_titles_aware, scripts.speed._standard_entry_reduced)
    assert reduced == sphinx_own
    assert [toc.pformat() for toc in tocs.values()] == before  # the stored tables of contents untouched
    if titles_only:
        joined = "".join(reduced)
        assert "S11" not in joined and "S1" not in joined and ">\n                A\n" in joined


def test_the_reduced_table_of_contents_keeps_titles_and_toctrees(scripts):
    from sphinx import addnodes

    tocs = _tocs()
    reduced = scripts.speed.reduced_toc(tocs["a"])
    assert reduced.astext().strip() == "A"
    assert [n["entries"] for n in reduced.findall(addnodes.toctree)] == [[(None, "c"), (None, "d")]]
    assert scripts.speed.reduced_toc(tocs["d"]) is None  # toctree in a section
    only = _toc(addnodes.only("", tocs["c"][0].deepcopy(), expr="html"))
    assert scripts.speed.reduced_toc(only) is None


def test_a_numref_target_page_is_unpickled_once(scripts):
    loads = []

    class Env:
        def __init__(self):
            self._pickled_doctree_cache = {"a": b"one"}

        def get_doctree(self, docname):
            loads.append(docname)
            return SimpleNamespace(ids={"x": docname + "-node"}, loaded=len(loads))

    env = Env()
    read_only = scripts.speed._ReadOnlyDoctrees(env)
    assert read_only.get_doctree("a") is read_only.get_doctree("a")
    assert loads == ["a"]
    assert scripts.speed._ReadOnlyDoctrees(env).get_doctree("a").loaded == 1  # kept on the environment
    env._pickled_doctree_cache["a"] = b"two"  # the page read again: loaded again
    assert read_only.get_doctree("a").loaded == 2
    assert read_only._pickled_doctree_cache is env._pickled_doctree_cache  # the rest is env's own


def test_pybtex_plugins_are_the_same_classes(scripts, monkeypatch):
    import pybtex.plugin

    for group, default in pybtex.plugin._DEFAULT_PLUGINS.items():
        assert scripts.speed._load_entry_point_once(group, default) is scripts.speed._load_entry_point(group, default)
    # a plugin registered at run time (scripts/sphinx_bibstyle.py's style) comes first, as in pybtex
    group = "pybtex.style.formatting"
    style = type("Style", (), {})
    monkeypatch.setitem(pybtex.plugin._RUNTIME_PLUGINS, group, {"plain": style})
    assert scripts.speed._load_entry_point_once(group, "plain", True) is style
    assert scripts.speed._load_entry_point(group, "plain", True) is style
    with pytest.raises(pybtex.plugin.PluginNotFound):
        scripts.speed._load_entry_point_once(group, "no-such-style", True)
