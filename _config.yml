# Jupyter Book v1 configuration of piezoavc (https://jupyterbook.org/en/stable/customize/config.html).
# The book must build and render with NO network: every script, style sheet and
# font comes from the build itself (see scripts/fetch_assets.sh and
# scripts/check_offline.py, both run by `make book`).

title: "Piezo stack actuators in helicopter active vibration control"
author: piezoavc developers
copyright: "2026"

# Everything that is not a page of the book. README.md is not in the toc;
# ".*" and "**/.*" drop hidden folders (editor and note directories).
exclude_patterns:
  - ".*"
  - "**/.*"
  - .venv
  - _build
  - .pytest_cache
  - .hypothesis
  - "**.ipynb_checkpoints"
  - tests
  - tests_browser
  - benchmarks
  - README.md
  - .assets
  - node_modules
  - scripts
  - .github
  - .ci
  - "*.egg-info"
  - piezoavc
  - jupyter-config

# A page that exists but is missing from _toc.yml is a warning, hence an error.
only_build_toc_files: false

execute:
  # A chapter is executed when its code cells changed, or when piezoavc, the lock
  # or the Python changed (scripts/sphinx_execution_key.py empties the cache then);
  # otherwise its outputs come from jupyter-cache in _build/.jupyter_cache.
  # `make test` still runs every notebook with nbval.
  execute_notebooks: cache
  timeout: 300
  allow_errors: false
  exclude_patterns: []

# Citations: sphinxcontrib-bibtex (added by Jupyter Book when bibtex_bibfiles is set).
bibtex_bibfiles:
  - references.bib

latex:
  latex_documents:
    targetname: piezoavc.tex

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_download_button: true
  use_multitoc_numbering: true
  home_page_in_navbar: true
  # No comment services: they load third-party scripts (no analytics either).
  comments:
    hypothesis: false
    utterances: false

# No Binder/JupyterHub/Colab/Thebe: they need a server and load JS from a CDN.
launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  colab_url: ""
  deepnote_url: ""
  thebe: false

sphinx:
  # merge `config` below into Jupyter Book's defaults instead of replacing them
  # (needed for html_theme_options, which Jupyter Book fills from `html:`).
  recursive_update: true
  # scripts/sphinx_offline.py: serves the vendored JS, strips sphinx-thebe's
  # CDN reference, refuses intersphinx (all for a book that needs no network).
  # scripts/sphinx_api.py: the API reference (book/api/*.md) renders the docstrings
  # written for help() (|G| magnitudes, one-line #: comments) and lists what a
  # package re-exports (the `reexports` directive).
  local_extensions:
    sphinx_offline: scripts
    sphinx_api: scripts
    # scripts/sphinx_execution_key.py: the execution cache is emptied when the
    # package's sources, requirements.txt or the Python change.
    sphinx_execution_key: scripts
    # scripts/sphinx_bibstyle.py: the pybtex style "authoryear" (author-year labels,
    # a bibliography sorted by author with braces ignored).
    sphinx_bibstyle: scripts
    # scripts/sphinx_search.py: the search indexes math as typed words ("k33"), ranks the
    # chapters before the API reference and shows no raw TeX in its summaries.
    sphinx_search: scripts
    # scripts/sphinx_speed.py: builds the sidebar of the pages outside the toc (viewcode's
    # sources) once per folder, and declares the two extensions that Jupyter Book loads
    # and that declare nothing parallel-read safe (reviewed versions), so that
    # `make book BOOK_SPHINX_JOBS=2` can read the pages in two processes.
    sphinx_speed: scripts
    # scripts/sphinx_overlap.py: with scripts/build_book.py (make book), the pages that
    # need no execution are read while scripts/execute_book.py executes the notebooks,
    # and each notebook page once it is in the cache (never executed a second time).
    sphinx_overlap: scripts
    # scripts/sphinx_icons.py: the theme's icons from its icon font, without its 1.5 MB
    # fontawesome.js on every page.
    sphinx_icons: scripts
  # piezoavc.live.sphinx: one shared BokehJS in _static/bokeh/ for the live
  # (kernel-free) figures, loaded only by the pages that hold one.
  # sphinx.ext.autodoc + napoleon: book/api/*.md, from the numpydoc docstrings;
  # sphinx.ext.viewcode: a [source] link on every entry (highlighted module pages).
  extra_extensions:
    - piezoavc.live.sphinx
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    - sphinx.ext.viewcode
  config:
    # Markdown that a cell prints (a table built from computed numbers) is read as MyST, so a
    # ```{table} with a :name: can be numbered and referenced like any other table.
    nb_render_markdown_format: myst
    # API reference: types are in the docstrings' sections, not cross-referenced
    # from annotations (no intersphinx offline: numpy.ndarray could not resolve).
    autodoc_typehints: none
    # Defaults as written in the source (``material=PZT5H``), not their repr (a
    # 300-character Material).
    autodoc_preserve_defaults: true
    autodoc_member_order: bysource
    napoleon_google_docstring: false
    napoleon_use_param: false
    napoleon_use_rtype: false
    # Nitpicky (-n) exceptions: other libraries' names (intersphinx is refused,
    # so they cannot resolve), and four references in piezoavc.live and
    # piezoavc.plots docstrings to names those modules do not document (to be
    # qualified there: LiveFigure -> piezoavc.live.spec.LiveFigure, the
    # KernelFigure.status attribute, the private numeric_function, LATEX_NAMES).
    nitpick_ignore_regex:
      - ["py:.*", "(numpy|matplotlib|bokeh|control|sympy|scipy|ipywidgets|IPython|sphinx|docutils)(\\..*)?"]
      - ["py:class", "LiveFigure"]
      - ["py:attr", "status"]
      - ["py:func", "piezoavc\\._lambdify\\.numeric_function"]
      - ["py:data", "LATEX_NAMES"]
    # Numbered figures, tables and equations (per top-level chapter).
    numfig: true
    math_numfig: true
    numfig_secnum_depth: 1
    myst_enable_extensions:
      - dollarmath
      - amsmath
      - colon_fence
      - deflist
    # One citation style: "(Desjardins and Hooper, 1978)" in the text, and the
    # bibliography labelled and sorted the same way (scripts/sphinx_bibstyle.py).
    bibtex_reference_style: author_year
    bibtex_default_style: authoryear
    # Numbered references read "Fig. 4.2", "Table 6.1", "Section 10.7", "eq. (4.3)"
    # and never print a whole title.
    numfig_format:
      figure: "Fig. %s"
      table: "Table %s"
      code-block: "Listing %s"
      section: "Section %s"
    math_eqref_format: "({number})"
    # html_static_path is not set here: Jupyter Book adds _static/ by itself
    # when the folder exists (setting it too would copy it twice, and a missing
    # folder would be a warning), and scripts/sphinx_offline.py adds the
    # vendored .assets/static/ (MathJax, ipywidgets) to it.
    # MathJax 3 (SVG output: no web fonts needed), relative to _static/.
    mathjax_path: mathjax/tex-svg-full.js
    # ipywidgets state embedded by myst-nb is rendered by the standalone
    # @jupyter-widgets/html-manager bundle (built-in widgets need no RequireJS
    # and no CDN). Replaces myst-nb's default cdnjs require.js + jsdelivr embed-amd.js.
    nb_ipywidgets_js:
      ipywidgets/embed.js: {}
    html_theme_options:
      # sphinx-book-theme 1.3 with pydata-sphinx-theme 0.17 would show a second
      # search field in a top navbar: the sidebar already has one.
      navbar_persistent: []
    # pydata-sphinx-theme reads its colour mode from this template variable;
    # without it, a reader's first visit logs a console error ("Got invalid
    # theme mode"), and the browser tests fail on console errors.
    html_context:
      default_mode: light
    # A notebook cell that raises fails the build at once, with its traceback.
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    # intersphinx would fetch objects.inv over the network: not used
    # (sphinx_offline refuses an intersphinx_mapping).
