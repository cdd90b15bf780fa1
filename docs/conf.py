"""Sphinx configuration of swarmc's documentation (built by tests/python/test_docs.py).

The reference pages under reference/generated/ are written at build time from
the engine's tables (_ext/swarmc_reference.py); they are not committed.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "_ext"))

import swarmc  # noqa: E402  (the installed package: the reference is its tables)

project = "swarmc"
author = "the swarmc developers"
copyright = "the swarmc developers"
release = swarmc.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "swarmc_reference",
]

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "**/.ipynb_checkpoints"]
suppress_warnings = []
smartquotes = False  # quotes stay as typed: the reference is compared with the tables' text

autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_google_docstring = True
napoleon_numpy_docstring = True

html_theme = "furo"
html_title = f"swarmc {release}"
html_static_path = []
