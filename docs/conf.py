"""Sphinx configuration of mgc's documentation: the API reference from the docstrings
(autosummary over the whole package, numpydoc for the sections), the command line from the
parser itself, and the report's figures as a gallery.

Build: ``python -m sphinx --keep-going -b html docs docs/_build/html``
(``tests/test_docs_site.py`` runs it; the docstrings' remaining warnings are counted there,
and ``-W`` is the aim once they are fixed).
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import mgc  # noqa: E402

project = "mgc"
author = "mgc developers"
release = version = mgc.__version__
copyright = "mgc developers (MIT licence)"

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.viewcode",
    "sphinx.ext.mathjax",
    "numpydoc",
    "mgc_docs",  # docs/mgc_docs.py: the CLI reference, the vocabulary and the figure gallery
]

autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True, "show-inheritance": True}
# Annotations in the signature: numpydoc already writes each docstring's "Parameters" list
# (with the types the docstring states); "description" added a second "Parameters" list of
# the annotations under it, and each of its types was a reference Sphinx resolved by a
# search over every object (a build's CPU time 44.4 s -> 42.8 s in one comparison).
autodoc_typehints = "signature"
# Annotations printed with their module: ``Objective`` is a class of mgc.search.objective and
# of mgc.sim.objectives, and a short name would be a reference with two targets.
autodoc_typehints_format = "fully-qualified"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()
numpydoc_xref_param_type = False


templates_path = ["_templates"]
exclude_patterns = ["_build"]
html_theme = "alabaster"
html_static_path: list[str] = []
html_title = f"mgc {version}"
nitpicky = False
# A short name in a docstring that two modules define (``Objective``: mgc.search.objective and
# mgc.sim.objectives) links to neither rather than warning on every page that names it.
suppress_warnings = ["ref.python"]
