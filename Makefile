# piezoavc: build and test entry points.
#
# The user-facing commands (see README.md, and `make help`):
#   make venv   - .venv/ with the exact pins of requirements.txt and piezoavc (editable):
#                 the environment for running the notebooks (no npm needed)
#   make book   - venv + offline JS assets, then build the HTML book
#                 (notebooks executed unless their cached outputs are current, warnings are errors)
#   make test   - lint, unit tests and notebook tests (nbval) side by side (two cores), the
#                 book built from nbval's executions, the browser tests beside the unit tests,
#                 then (same session) the browser timings alone
#
# Everything else below is an internal step of those.

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help
.DELETE_ON_ERROR:
# `make test` orders its steps itself (sub-makes: the browser tests read the built book);
# the independent ones run side by side there (TEST_JOBS).

PYTHON ?= python3
VENV   ?= .venv
VPY    := $(VENV)/bin/python
# Stamps: requirements installed / piezoavc installed in editable mode.
DEPS_STAMP := $(VENV)/.stamp-requirements
PKG_STAMP  := $(VENV)/.stamp-editable

# Offline JavaScript assets, fetched with npm (see scripts/fetch_assets.sh).
ASSETS_STAMP := .assets/stamp

BOOK_HTML  := _build/html
# --all: re-read every page so that warnings of unchanged pages are raised again.
BOOK_FLAGS ?= -W -n --keep-going --all

# Processes in which Sphinx reads and writes the pages (Jupyter Book v1's CLI has no -j:
# scripts/jupyter_book_build.py runs `jupyter-book build` with Sphinx's parallel jobs;
# 1 is the plain `jupyter-book build`). 1 by default: on this 2-core machine 2 cost ~25%
# more CPU (pickled doctrees and environments, the main process still resolving every
# page) and was not faster in any measurement (the API pages, most of the reading,
# must be read by one process; see scripts/sphinx_speed.py).
BOOK_SPHINX_JOBS ?= 1

# Notebooks executed at a time by `make book` (scripts/execute_book.py), and steps of
# `make test` run side by side (lint, unit tests, nbval, book build).
BOOK_JOBS ?= 2
TEST_JOBS ?= 4

# Browser used by tests_browser/ (via playwright's executable_path); never `playwright install`.
CHROMIUM ?= /usr/bin/chromium

# Resolved before PATH is changed below, so that `python3` is never the venv's.
PYTHON := $(shell command -v $(PYTHON))
# Rebuild the venv if its interpreter is missing or differs from $(PYTHON).
HOST_PY_VERSION := $(shell $(PYTHON) -c 'import sys; print(sys.version.split()[0])' 2>/dev/null)
VENV_PY_VERSION := $(shell $(VPY) -c 'import sys; print(sys.version.split()[0])' 2>/dev/null)
ifneq ($(HOST_PY_VERSION),$(VENV_PY_VERSION))
VENV_FORCE := venv-stale
endif
ifeq ($(PYTHON),)
$(error python3 not found (set PYTHON=/path/to/python3.11))
endif

# Run tools from the venv; the `python3` Jupyter kernel spec that ipykernel
# installs into the venv runs `python` from PATH, so the venv must come first.
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)
export VIRTUAL_ENV := $(CURDIR)/$(VENV)
export JUPYTER_PLATFORM_DIRS := 1
# matplotlib's font cache per venv: a cache built by another install (or by a half-installed
# venv) lists no bundled fonts, and every figure cell then prints 'findfont' warnings on stderr.
export MPLCONFIGDIR := $(CURDIR)/$(VENV)/mplconfig
export PYDEVD_DISABLE_FILE_VALIDATION := 1
# Bytecode: where PYTHONDONTWRITEBYTECODE is set (some containers set it), no process keeps
# the bytecode of what it imports (uv installs none, see below), and every one (each
# notebook's kernel, pytest, Sphinx) compiles SymPy, SciPy, matplotlib, Bokeh, IPython...
# from source again: ~5 s of CPU per kernel. Here the first process writes it, into the
# venv's own folder (PYTHONPYCACHEPREFIX), so that the tree still gets no __pycache__.
ifneq ($(PYTHONDONTWRITEBYTECODE),)
unexport PYTHONDONTWRITEBYTECODE
export PYTHONPYCACHEPREFIX ?= $(CURDIR)/$(VENV)/pycache
endif
export PIP_DISABLE_PIP_VERSION_CHECK := 1
export CHROMIUM
export BOOK_HTML

# Print the wall time of each step: $(call timed,label,command)
# (CPU time of the step's processes beside it, and the load average at its start: the
# machine may be shared.)
timed = TIMEFORMAT='[time] $(1): %1R s wall (%1U s user + %1S s sys)'; \
  echo "[step] $(1) (start $$(date +%T), load $$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null))"; time { $(2); }

.PHONY: pdf help book book-build test venv venv-stale assets assets-missing chromium lint \
        test-unit test-notebooks test-notebooks-1 test-notebooks-2 book-after-nbval book-myst-pages test-book test-browser \
        test-side-by-side browser-checks-after-book browser-tests clean distclean

help:
	@echo "make venv       $(VENV)/ from requirements.txt + piezoavc (editable): enough for"
	@echo "                '$(VENV)/bin/jupyter lab notebooks/' (no npm needed)"
	@echo "make book       build the executable book into $(BOOK_HTML)/ (offline, -W)"
	@echo "make test       lint, unit tests, nbval notebooks, book build, browser tests"
	@echo "make lint       ruff check + ruff format --check (also run by make test)"
	@echo "make clean      remove _build/ and the test caches"
	@echo "make distclean  also remove $(VENV)/ and the fetched JS assets"

# ---------------------------------------------------------------- environment
# The derivation cache (piezoavc._lambdify) is filled on this machine by deriving every
# SymPy expression once (python -m piezoavc._warm); a second run only loads it (~1 s).
# (WARMED=1: a sub-make of a target that has just done it.)
venv: $(PKG_STAMP)
	@$(if $(WARMED),:,$(call timed,derivation cache,$(VPY) -m piezoavc._warm))

venv-stale:
	@echo "venv: '$(VENV)' missing or built with another Python ($(VENV_PY_VERSION) != $(HOST_PY_VERSION)): recreating"

# Recreated from scratch whenever requirements.txt changes, so that the venv
# holds exactly the lock and nothing left over from an older one. The lock's last
# line, `-e .` (for `pip install -r requirements.txt` on its own), is left to the
# next step, which reinstalls the package alone when pyproject.toml changes.
# The pins are installed by uv (pinned in the lock itself, installed first by pip):
# `uv pip sync` installs exactly the lock in seconds where pip takes a minute, most of
# which is compiling bytecode (uv leaves that to the first import, which writes it under
# .venv/pycache, see PYTHONPYCACHEPREFIX above; the derivation cache step below imports the
# heavy packages once, before anything runs side by side). If uv
# fails (no wheel for the platform, an index it cannot reach), pip installs the lock.
$(DEPS_STAMP): requirements.txt $(VENV_FORCE)
	@$(call timed,venv creation + pinned install,\
	  rm -rf $(VENV) && \
	  $(PYTHON) -m venv $(VENV) && \
	  grep -v '^-e ' requirements.txt > $(VENV)/requirements-pins.txt && \
	  $(VPY) -m pip install -q $$(grep -E '^uv==' requirements.txt) && \
	  { $(VENV)/bin/uv pip sync -q --python $(VPY) $(VENV)/requirements-pins.txt || \
	    { echo "venv: uv pip sync failed: installing the lock with pip"; \
	      $(VPY) -m pip install -q $$(grep -E '^(pip|setuptools|wheel)==' requirements.txt) && \
	      $(VPY) -m pip install -q -r $(VENV)/requirements-pins.txt; }; } && \
	  $(VPY) -m pip check && \
	  touch $@)

# Editable install of the package, with the pinned setuptools (no build isolation).
# Also a start-up hook in the venv's site-packages (scripts/lazy_rfc3987_syntax.py and a
# .pth line importing it): rfc3987_syntax, which jsonschema imports for every process that
# imports nbformat (kernels, pytest, the book build), builds its ~40 parsers when first
# used rather than at import (1.5 s of CPU per process; the same answers).
# And JupyterLab's page configuration (pyproject's data-files, which a wheel installs but
# setuptools' editable install leaves out) is copied into the venv's etc/jupyter, and so is
# the Jupyter server's configuration that enables piezoavc_jupyter (TCP_NODELAY on kernel
# websockets; see jupyter-config/README.md).
LAZY_HOOK := _piezoavc_lazy_rfc3987_syntax
LAB_PAGE_CONFIG := jupyter-config/labconfig/page_config.d/piezoavc.json
SERVER_CONFIG := jupyter-config/jupyter_server_config.d/piezoavc.json
$(PKG_STAMP): $(DEPS_STAMP) pyproject.toml scripts/lazy_rfc3987_syntax.py $(LAB_PAGE_CONFIG) $(SERVER_CONFIG) piezoavc_jupyter/__init__.py
	@$(call timed,editable install,\
	  $(VPY) -m pip install -q --no-build-isolation --no-deps -e . && \
	  site=$$($(VPY) -c 'import sysconfig; print(sysconfig.get_path("purelib"))') && \
	  cp scripts/lazy_rfc3987_syntax.py "$$site/$(LAZY_HOOK).py" && \
	  echo 'import $(LAZY_HOOK)' > "$$site/$(LAZY_HOOK).pth" && \
	  install -D -m 644 $(LAB_PAGE_CONFIG) $(VENV)/etc/jupyter/labconfig/page_config.d/piezoavc.json && \
	  install -D -m 644 $(SERVER_CONFIG) $(VENV)/etc/jupyter/jupyter_server_config.d/piezoavc.json && \
	  $(VPY) -c 'import piezoavc; print("piezoavc imported from " + piezoavc.__file__)' && \
	  touch $@)

# Offline MathJax 3 + ipywidgets HTML manager in .assets/static/, served as
# part of the build's _static/ by scripts/sphinx_offline.py.
assets: $(ASSETS_STAMP)

# Re-fetched if the lock changes or a generated directory was deleted.
ASSETS_FORCE := $(if $(and $(wildcard .assets/static/mathjax/tex-svg-full.js),$(wildcard .assets/static/ipywidgets/embed.js)),,assets-missing)

assets-missing:
	@echo "assets: .assets/static/{mathjax,ipywidgets} missing: fetching"

$(ASSETS_STAMP): scripts/fetch_assets.sh scripts/assets.lock $(ASSETS_FORCE)
	@$(call timed,offline JS assets,bash scripts/fetch_assets.sh)

# Debian's chromium for the browser tests (root: apt-get; otherwise sudo -n).
chromium:
	@if [ -x "$(CHROMIUM)" ]; then \
	  echo "chromium: using $(CHROMIUM) ($$("$(CHROMIUM)" --version 2>/dev/null || echo '?'))"; \
	elif command -v apt-get >/dev/null 2>&1 && \
	     { [ "$$(id -u)" = 0 ] || { command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; }; }; then \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO="sudo -n"; fi; \
	  $(call timed,apt-get install chromium,\
	    $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q && \
	    $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium); \
	  [ -x "$(CHROMIUM)" ] || { echo "chromium: $(CHROMIUM) still missing after apt-get"; exit 1; }; \
	else \
	  echo "chromium: $(CHROMIUM) missing and cannot apt-get install it (set CHROMIUM=/path/to/chromium)"; exit 1; \
	fi

# ----------------------------------------------------------------------- book
# _build/html is removed first so that no page of an older build survives; the execution
# cache _build/.jupyter_cache is kept (scripts/sphinx_execution_key.py empties it when
# piezoavc, requirements.txt or the Python change).
# The notebooks that are not in the cache are executed BOOK_JOBS at a time
# (scripts/execute_book.py: as myst-nb executes them, into its cache; their kernels forked
# from one that has imported their libraries, scripts/kernel_fork.py, unless
# BOOK_FORK_KERNELS=0) while the build reads
# the pages that need no execution, and each notebook page once it is stored
# (scripts/build_book.py, scripts/sphinx_overlap.py): the build executes none. (With
# BOOK_SPHINX_JOBS > 1 or BOOK_OVERLAP=0: the execution first, then the build.)
# (The venv and the JavaScript assets are independent: made side by side.)
# A book built, whole and checked, from the tree as it is now (scripts/book_stamp.py: a
# digest of every file git tracks or would track, and the Python) is not built again, so
# `make test` after `make book` does not rebuild it; BOOK_FORCE=1 builds anyway.
BOOK_FORCE ?= 0
# BOOK_OVERLAP=0: the notebooks executed first, then the build (as with BOOK_SPHINX_JOBS > 1).
BOOK_OVERLAP ?= 1
BOOK_BESIDE := $(and $(filter 1,$(BOOK_OVERLAP)),$(filter 1,$(BOOK_SPHINX_JOBS)))
book:
	@$(MAKE) --no-print-directory -j2 --output-sync=target venv assets
	@if [ "$(BOOK_FORCE)" != 1 ] && $(VPY) scripts/book_stamp.py check $(BOOK_HTML); then \
	  echo "book: $(BOOK_HTML) was built and checked from this same tree (scripts/book_stamp.py): not built again (BOOK_FORCE=1 builds it)"; \
	else \
	  digest=$$($(VPY) scripts/book_stamp.py digest) && \
	  $(MAKE) --no-print-directory book-build && \
	  { [ "$$digest" = none ] || echo "$$digest" > $(BOOK_HTML)/.piezoavc-built-from; }; \
	fi

book-build:
	@rm -rf $(BOOK_HTML)
	@$(if $(BOOK_BESIDE),\
	  $(call timed,notebooks executed into the cache ($(BOOK_JOBS) at a time) beside jupyter-book build,\
	    $(VPY) scripts/build_book.py --jobs $(BOOK_JOBS) -- jupyter-book build . $(BOOK_FLAGS)),\
	  $(call timed,notebooks executed into the cache ($(BOOK_JOBS) at a time),\
	    $(VPY) scripts/execute_book.py --jobs $(BOOK_JOBS)))
	@$(if $(BOOK_BESIDE),:,\
	  $(call timed,jupyter-book build (Sphinx jobs: $(BOOK_SPHINX_JOBS)),\
	    $(VPY) scripts/jupyter_book_build.py --jobs $(BOOK_SPHINX_JOBS) . $(BOOK_FLAGS)))
	@$(call timed,offline check of $(BOOK_HTML),$(VPY) scripts/check_offline.py $(BOOK_HTML))
	@$(call timed,no stderr in chapter outputs,$(VPY) scripts/check_outputs.py $(BOOK_HTML))
	@$(MAKE) --no-print-directory pdf

# The whole book as one PDF, $(BOOK_HTML)/piezoavc-book.pdf (linked from the landing page),
# printed from the built HTML by Debian's chromium (scripts/build_pdf.py; never a download).
pdf: chromium
	@$(call timed,whole-book PDF,$(VPY) scripts/build_pdf.py $(BOOK_HTML))

# ----------------------------------------------------------------------- test
# (No quote in a step's label: it is written inside quotes by `timed`.)
# Lint, unit tests and nbval do not depend on one another: they run side by side (each is
# mostly one process; the output of each is printed whole when it ends). nbval stores every
# notebook it ran in the book's execution cache, and the book is built after it (executing
# none); then the browser tests read the book, still beside the unit tests. The timings
# (live figures' redraw, JupyterLab's slider latency: printed, not asserted; the `quiet`
# tests) are measured last in the same session, alone on the machine: the session waits
# while the file $(UNIT_TESTS_RUNNING) exists (the unit tests' step makes it at its
# start and removes it when it ends, passed or not), then times the redraws on the pages
# its checks loaded (left open for them).
# (Chromium, the venv and the JavaScript assets are independent: made side by side.)
UNIT_TESTS_RUNNING := _build/.unit-tests-running
test:
	@$(MAKE) --no-print-directory -j3 --output-sync=target chromium venv assets
	@rm -f $(UNIT_TESTS_RUNNING)
	@$(call timed,lint + unit tests + (nbval then book build then browser tests) side by side,\
	  $(MAKE) --no-print-directory -j$(TEST_JOBS) --output-sync=target WARMED=1 test-side-by-side)
	@echo "[done] make test: all steps passed"

# The book is built after nbval, from the executions nbval stored (it executes none).
test-side-by-side: lint test-unit browser-checks-after-book

browser-checks-after-book: book-after-nbval chromium
	@$(call timed,pytest tests_browser: the checks beside the unit tests then the timings once they have ended,\
	  PIEZOAVC_QUIET_WHILE=$(UNIT_TESTS_RUNNING) timeout 1800 $(VPY) -m pytest tests_browser)

# (The book's MyST Markdown notebook pages, which nbval does not read, are executed into
# the cache beside nbval.)
book-after-nbval: test-notebooks-1 test-notebooks-2 book-myst-pages
	@$(MAKE) --no-print-directory WARMED=1 book

book-myst-pages: venv
	@$(call timed,MyST notebook pages executed into the cache,$(VPY) scripts/execute_book.py --myst-only)

# ruff (pinned in requirements.txt; rules in pyproject.toml): lint and formatting.
lint: venv
	@$(call timed,ruff check + ruff format --check,$(VPY) -m ruff check . && $(VPY) -m ruff format --check .)

# At a lower priority (nice): when they share the cores with nbval, nbval is the longer
# chain (nbval, then the book build and the PDF), and the unit tests fill what it leaves.
test-unit: venv
	@mkdir -p _build && touch $(UNIT_TESTS_RUNNING)
	@$(call timed,pytest tests,status=0; nice -n 10 $(VPY) -m pytest tests || status=$$?; \
	  rm -f $(UNIT_TESTS_RUNNING); (exit $$status))

# nbval in lax mode: every cell must run without error; outputs are compared
# only for cells marked `# NBVAL_CHECK_OUTPUT`. Every notebook of the book: the
# chapters and the book's own notebook pages, in two halves side by side (each notebook
# is one kernel, one core). The kernels run as the book build's do (live figures as
# Bokeh; their ipywidgets form is tested for every chapter's figure by tests/test_live.py),
# and every notebook that passes is stored in the book's execution cache
# (--nbval-book-cache, see conftest.py): `make book` after it executes none of them.
# A notebook whose execution of this same source `make book` (or an earlier nbval run) has
# already stored is judged from that execution, not executed again (conftest.py,
# --nbval-reuse-book-cache): `make book` then `make test` executes each notebook once. On a
# fresh clone (CI) the cache is empty and every notebook is executed; NBVAL_FRESH=1 forces it.
NBVAL_FRESH ?= 0
NBVAL := $(VPY) -m pytest --nbval-lax --nbval-current-env --nbval-cell-timeout=300 -p no:cacheprovider \
  --nbval-book-cache=_build/.jupyter_cache $(if $(filter 1,$(NBVAL_FRESH)),,--nbval-reuse-book-cache)
NOTEBOOKS := $(sort $(wildcard notebooks/*.ipynb)) $(sort $(wildcard book/*.ipynb))
# alternate notebooks to each half (their run times are alike: 10-30 s each)
NOTEBOOKS_1 := $(foreach i,$(shell seq 1 2 $(words $(NOTEBOOKS))),$(word $(i),$(NOTEBOOKS)))
NOTEBOOKS_2 := $(filter-out $(NOTEBOOKS_1),$(NOTEBOOKS))

test-notebooks: test-notebooks-1 test-notebooks-2

test-notebooks-1 test-notebooks-2: test-notebooks-%: venv
	@$(call timed,pytest --nbval-lax notebooks (half $*),$(NBVAL) $(NOTEBOOKS_$*))

test-book: book

test-browser: chromium test-book
	@$(MAKE) --no-print-directory WARMED=1 browser-tests

browser-tests: chromium
	@$(call timed,pytest tests_browser,timeout 1800 $(VPY) -m pytest tests_browser)

# -------------------------------------------------------------------- cleanup
clean:
	rm -rf _build .pytest_cache .hypothesis

distclean: clean
	rm -rf $(VENV) .assets *.egg-info
