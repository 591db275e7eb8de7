"""Sphinx configuration of the fsilib book: the notebooks rendered from their stored outputs
(myst-nb, no re-execution), the design and errata pages, the API reference (autodoc + numpydoc)
and the equation → code index (built from the docstrings by equation_index.py).

    python -m sphinx -W -b html docs docs/_build/html
"""
import os
import re
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

import fsilib  # noqa: E402
import equation_index  # noqa: E402

project = "fsilib"
author = "the fsilib developers"
release = version = fsilib.__version__
extensions = ["myst_nb", "sphinx.ext.autodoc", "numpydoc", "sphinx.ext.mathjax"]
exclude_patterns = ["_build", "**.ipynb_checkpoints", "README.md"]
nb_execution_mode = "off"          # the notebooks are stored with their outputs
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
numpydoc_show_class_members = False
numpydoc_validation_checks = set()
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False}
suppress_warnings = ["myst.header", "mystnb.unknown_mime_type"]
html_theme = "alabaster"
# the notebooks' code lines run to ~120 characters: a page wide enough to show them unwrapped
html_theme_options = {"page_width": "1320px", "sidebar_width": "240px", "body_max_width": "none"}
# MathJax is loaded from its CDN unless FSILIB_MATHJAX names a local tex-mml-chtml.js (offline builds)
if os.environ.get("FSILIB_MATHJAX"):
    html_static_path = [os.path.dirname(os.environ["FSILIB_MATHJAX"])]
    mathjax_path = os.path.basename(os.environ["FSILIB_MATHJAX"])
html_title = f"fsilib {release}"


def _prepare(app):
    """Copy the notebooks into the source tree and write the equation index (both generated, not kept)."""
    target = HERE / "notebooks"
    target.mkdir(exist_ok=True)
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        shutil.copyfile(nb, target / nb.name)
    (HERE / "equations.md").write_text(equation_index.markdown(ROOT), encoding="utf-8")


def _escape_bars(app, what, name, obj, options, lines):
    """Docstrings write |x(1, t)| for an absolute value; RST reads |...| as a substitution."""
    for i, line in enumerate(lines):
        table_row = line.strip().startswith("|") and line.strip().endswith("|") and line.count("|") > 2
        if "|" in line and not table_row and not line.lstrip().startswith("+"):
            lines[i] = re.sub(r"(?<!\\)\|", r"\\|", line)


def setup(app):
    app.connect("builder-inited", _prepare)
    app.connect("autodoc-process-docstring", _escape_bars, priority=600)
