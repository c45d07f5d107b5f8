"""JupyterLab's page configuration shipped with the package (``jupyter-config/``).

A slider move is one ``comm_msg`` to the kernel, which answers with "busy", the widgets'
updates and "idle". JupyterLab shows the kernel's status from every status message whose
request is not in its ``untracked_message_types``; the file adds ``comm_msg`` to that list,
so that a widget message no longer flips the kernel indicators, the notebook toolbar and
the favicon (two requests to the server per move). Executing a cell still does. The status
messages themselves are unchanged: ipywidgets' front end still waits for each "idle".
"""

import json
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "jupyter-config" / "labconfig" / "page_config.d" / "piezoavc.json"
INSTALLED = Path(sys.prefix) / "etc" / "jupyter" / "labconfig" / "page_config.d" / "piezoavc.json"

jupyter_server = pytest.importorskip("jupyter_server")


def _server_default() -> list[str]:
    """The Jupyter server's own list of message types that are not kernel activity."""
    from jupyter_server.services.kernels.kernelmanager import MappingKernelManager

    return list(MappingKernelManager.class_traits()["untracked_message_types"].default())


def test_the_shipped_list_is_the_servers_with_comm_msg_added():
    # the page's list replaces the server's: it must keep every type the server leaves out
    untracked = json.loads(SHIPPED.read_text(encoding="utf-8"))["untracked_message_types"]
    default = _server_default()
    assert "comm_msg" not in default
    assert sorted(untracked) == sorted([*default, "comm_msg"])
    assert len(untracked) == len(set(untracked))
    # the requests whose busy/idle the user must still see
    for tracked in ("execute_request", "complete_request", "inspect_request"):
        assert tracked not in untracked


def test_a_wheel_installs_the_file_where_jupyterlab_reads_it():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    data_files = project["tool"]["setuptools"]["data-files"]
    assert data_files["etc/jupyter/labconfig/page_config.d"] == [SHIPPED.relative_to(ROOT).as_posix()]


def test_jupyterlab_in_this_environment_gets_the_list():
    """`make venv` copies the file into the venv (setuptools' editable install leaves data
    files out); JupyterLab's page configuration, read from the environment's config
    folders as its page handler reads them, then carries ``comm_msg`` as untracked."""
    if not INSTALLED.is_file():
        pytest.skip(f"not installed in this environment: {INSTALLED} (run `make venv`)")
    assert INSTALLED.read_bytes() == SHIPPED.read_bytes()
    from jupyterlab_server.config import get_page_config

    page_config = get_page_config([], None)
    assert "comm_msg" in page_config["untracked_message_types"]
    assert set(_server_default()) <= set(page_config["untracked_message_types"])
    assert "execute_request" not in page_config["untracked_message_types"]
