"""Local Sphinx extension (``sphinx: local_extensions`` in _config.yml): a faster build, the
same book.

1. Parallel reading. Sphinx reads the pages in several processes (``make book
   BOOK_SPHINX_JOBS=2``: scripts/jupyter_book_build.py ``--jobs``; the default is one) only if every loaded extension declares
   ``parallel_read_safe``; otherwise it warns (an error under ``-W``) and reads them one by
   one. Two extensions that Jupyter Book v1 loads declare nothing, and both are safe, for
   these reasons (read from their code, at the versions of requirements.txt):

   - ``sphinx_multitoc_numbering`` 0.1.3 only replaces
     ``TocTreeCollector.assign_section_numbers``, which Sphinx runs in the main process
     once every page is read and merged (``env-get-updated``); it stores nothing per page.
   - ``sphinx_jupyterbook_latex`` 1.0.0 adds transforms that change the doctree of the page
     being read (the root page's toctrees, for the LaTeX builder) and keep no state in the
     environment; its environment attributes are set at ``builder-inited``, in the main
     process, and only for a LaTeX builder.

   They are declared safe for those versions only: another version is left as it
   declares itself (Sphinx then warns and reads serially, and ``-W`` fails the build), so
   that an upgrade is reviewed again.

   One difference of Sphinx's own parallel reading is undone: sphinx.ext.viewcode records
   a module for every documented object (following re-exports to the defining module:
   a constant that is a ``pathlib.Path`` leads it to ``pathlib``), with the names it
   documents there, none in that case. A serial read drops such a module with no name
   when it reads the next page (its ``env-purge-doc`` handler, run before each page);
   a parallel read purges every page before reading any, and would publish the
   highlighted source of ``pathlib`` that no page links to. Those entries are dropped
   once the pages are read (``env-updated``), as the serial read does.

   The API reference (``book/api/*``) documents some objects on two pages (a module's
   page, and the package's re-exports): which of them an object's ``[source]`` page links
   back to, and its entry in ``objects.inv`` and the search index, is the one read last
   in a serial read, and the one merged first in a parallel read. Sphinx reads
   consecutive chunks of the pages in name order, one process each, and the API pages
   come first: while they all fall in the first chunk they are read in one process, in
   the serial order, and the book is the serial build's (compared file by file). If a
   change of the book split them between chunks, the pages are read serially instead
   (the same book, no parallel reading), not silently differently.

2. One navigation tree per folder for the pages that are not in the table of contents.
   The sidebar (sphinx-book-theme's, through pydata-sphinx-theme's
   ``generate_toctree_html``) asks Sphinx for the whole book's navigation on every page
   (the template function ``toctree``): a deep copy of every page's table of contents,
   the API reference's entries included, about a third of a second each. The ~50
   highlighted-source pages of sphinx.ext.viewcode (``_modules/...``), the index and the
   search page are in no toctree, so nothing in their navigation is "current": it differs
   between them only by its links, which are relative to the page's folder. Sphinx's HTML
   of it is made once per folder and reused (the same HTML: the theme then processes it
   for each page as before). The pages of the book, each with its own "current" entry,
   are not concerned.
3. The sidebar's navigation without copying what it drops. The sidebar asks for the
   navigation with ``titles_only``: of each page's table of contents only its title (and
   the toctrees below it) is kept. Sphinx copies each page's whole table of contents first
   (for the pages above the current one, a deep copy), the API reference's hundreds of
   entries included, on every page, and then drops all but the titles. Here, for
   ``titles_only``, it copies a reduced table of contents instead: the top-level titles
   and the toctrees directly under them, which is all that the titles-only step keeps
   (made once per page of the book, checked against Sphinx's own). A table of contents of
   another shape (an ``only`` node, a toctree deeper down) is copied whole, as before.
   The same navigation HTML.

4. Cross-references by number (``{numref}``) resolved without unpickling the target's
   page each time: Sphinx loads the target page's doctree for every reference to read the
   target node's type and ids; it is loaded once per page and only read (kept while the
   page's stored doctree is the same object). The same HTML.

5. pybtex's plugin look-up (a citation style for every citation reference) scans every
   installed distribution's entry points at each call: the installed entry points are
   looked up once per (group, name) (plugins registered at run time, such as
   scripts/sphinx_bibstyle.py's style, still first). The same classes.
"""

from __future__ import annotations

import functools
import posixpath
import threading
from importlib.metadata import version

import pybtex.plugin as pybtex_plugin
import sphinx.environment.adapters.toctree as toctree_adapter
from docutils import nodes
from sphinx import addnodes
from sphinx.application import Sphinx
from sphinx.builders import Builder
from sphinx.domains.std import StandardDomain
from sphinx.util.parallel import make_chunks

#: ``{extension module: (distribution, version reviewed)}``
REVIEWED = {
    "sphinx_multitoc_numbering": ("sphinx-multitoc-numbering", "0.1.3"),
    "sphinx_jupyterbook_latex": ("sphinx-jupyterbook-latex", "1.0.0"),
}

#: Before pydata-sphinx-theme's handlers (the default priority, 500), which render the
#: sidebar while they check which templates are empty.
_TOCTREE_PRIORITY = 400


def declare_reviewed(app: Sphinx) -> list[str]:
    """Mark the reviewed extensions (when loaded, at the reviewed version) parallel-read safe."""
    declared = []
    for name, (distribution, reviewed) in REVIEWED.items():
        extension = app.extensions.get(name)
        if extension is None or extension.parallel_read_safe is not None:
            continue
        if version(distribution) == reviewed:
            extension.parallel_read_safe = True
            declared.append(name)
    return declared


def _on_builder_inited(app: Sphinx) -> None:
    # builder-inited: every extension of the configuration is loaded, none has read a page.
    declare_reviewed(app)
    app.builder._piezoavc_shared_toctrees = {}


#: Pages that must be read in one process, in name order (see 1. above).
SERIAL_GROUP = "book/api/"


def in_one_chunk(docnames: list[str], nproc: int, prefix: str = SERIAL_GROUP) -> bool:
    """Whether Sphinx's parallel read puts every page under ``prefix`` in the same chunk."""
    chunks = make_chunks(list(docnames), nproc)
    holding = {i for i, chunk in enumerate(chunks) for name in chunk if name.startswith(prefix)}
    return len(holding) <= 1


_read_parallel = Builder._read_parallel


def _read_parallel_if_identical(self, docnames, nproc):
    if in_one_chunk(docnames, nproc):
        return _read_parallel(self, docnames, nproc)
    return self._read_serial(docnames)


def _drop_unused_viewcode_modules(app: Sphinx, env) -> list[str]:
    """Drop sphinx.ext.viewcode's modules in which no documented object is (see above)."""
    modules = getattr(env, "_viewcode_modules", None)
    if modules:
        for name, entry in list(modules.items()):
            if entry and not entry[2]:  # (code, tags, used names, refname)
                del modules[name]
    return []


def _share_toctree(app: Sphinx, pagename, templatename, context, doctree) -> None:
    """Reuse Sphinx's navigation HTML between the pages of one folder that are not documents."""
    toctree = context.get("toctree")
    shared = getattr(app.builder, "_piezoavc_shared_toctrees", None)
    if toctree is None or shared is None or pagename in app.env.all_docs:
        return
    folder = posixpath.dirname(app.builder.get_target_uri(pagename))

    def shared_toctree(**kwargs):
        key = (folder, tuple(sorted(kwargs.items())))
        if key not in shared:
            shared[key] = toctree(**kwargs)
        return shared[key]

    context["toctree"] = shared_toctree


class _TitlesOnly(threading.local):
    active = False


_TITLES_ONLY = _TitlesOnly()
_toctree_standard_entry = toctree_adapter._toctree_standard_entry
_entries_from_toctree = toctree_adapter._entries_from_toctree
#: ``{id(table of contents): (the table of contents, its reduced form or None)}``
_REDUCED: dict[int, tuple] = {}


def reduced_toc(toc):
    """The part of a page's table of contents that Sphinx's ``titles_only`` keeps, or
    ``None`` when its shape is not the one handled (then it is copied whole)."""
    if any(True for _ in toc.findall(addnodes.only)):
        return None
    kept = 0
    reduced = toc.copy()
    for top_level in toc.children:
        if not isinstance(top_level, nodes.list_item) or not 1 <= len(top_level) <= 2:
            return None
        if not isinstance(top_level[0], addnodes.compact_paragraph):
            return None
        if any(True for _ in top_level[0].findall(addnodes.toctree)):
            return None
        item = top_level.copy()
        item.append(top_level[0].deepcopy())
        if len(top_level) == 2:
            sub = top_level[1]
            if not isinstance(sub, nodes.bullet_list):
                return None
            direct = [child for child in sub.children if isinstance(child, addnodes.toctree)]
            kept += len(direct)
            reduced_sub = sub.copy()
            reduced_sub.extend(child.copy() for child in direct)
            item.append(reduced_sub)
        reduced.append(item)
    if kept != sum(1 for _ in toc.findall(addnodes.toctree)):
        return None  # a toctree deeper down: Sphinx's depth pruning may drop it
    return reduced


def _reduced(toc):
    entry = _REDUCED.get(id(toc))
    if entry is None or entry[0] is not toc:
        entry = _REDUCED[id(toc)] = (toc, reduced_toc(toc))
    return entry[1]


def _entries_titles_aware(env, prune, titles_only, *args, **kwargs):
    previous = _TITLES_ONLY.active
    _TITLES_ONLY.active = bool(titles_only)
    try:
        return _entries_from_toctree(env, prune, titles_only, *args, **kwargs)
    finally:
        _TITLES_ONLY.active = previous


def _standard_entry_reduced(title, ref, maxdepth, toc, *args, **kwargs):
    if _TITLES_ONLY.active:
        reduced = _reduced(toc)
        if reduced is not None:
            toc = reduced
    return _toctree_standard_entry(title, ref, maxdepth, toc, *args, **kwargs)


_resolve_numref_xref = StandardDomain._resolve_numref_xref


class _ReadOnlyDoctrees:
    """``env`` as _resolve_numref_xref sees it: ``get_doctree`` unpickles a page once."""

    def __init__(self, env):
        self._env = env

    def __getattr__(self, name):
        return getattr(self._env, name)

    def get_doctree(self, docname):
        cache = self._env.__dict__.setdefault("_piezoavc_read_only_doctrees", {})
        pickled = self._env._pickled_doctree_cache.get(docname)
        entry = cache.get(docname)
        if entry is None or pickled is None or entry[0] is not pickled:
            doctree = self._env.get_doctree(docname)
            cache[docname] = entry = (self._env._pickled_doctree_cache.get(docname), doctree)
        return entry[1]


def _resolve_numref_read_only(self, env, *args, **kwargs):
    return _resolve_numref_xref(self, _ReadOnlyDoctrees(env), *args, **kwargs)


_load_entry_point = pybtex_plugin._load_entry_point


@functools.cache
def _installed_entry_point(group, name):
    for entry_point in pybtex_plugin.entry_points(group=group, name=name):
        return entry_point.load()
    return None


def _load_entry_point_once(group, name, use_aliases=False):
    groups = [group, group + ".aliases"] if use_aliases else [group]
    for search_group in groups:
        klass = pybtex_plugin._RUNTIME_PLUGINS.get(search_group, {}).get(name)
        if klass is not None:
            return klass
        klass = _installed_entry_point(search_group, name)
        if klass is not None:
            return klass
    raise pybtex_plugin.PluginNotFound(group, name)


def setup(app: Sphinx) -> dict:
    toctree_adapter._entries_from_toctree = _entries_titles_aware
    toctree_adapter._toctree_standard_entry = _standard_entry_reduced
    StandardDomain._resolve_numref_xref = _resolve_numref_read_only
    pybtex_plugin._load_entry_point = _load_entry_point_once
    Builder._read_parallel = _read_parallel_if_identical
    app.connect("builder-inited", _on_builder_inited)
    app.connect("env-updated", _drop_unused_viewcode_modules)
    app.connect("html-page-context", _share_toctree, priority=_TOCTREE_PRIORITY)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
