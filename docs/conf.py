"""Sphinx configuration of triclast's documentation site.

Build it (the same command ``.ci/run`` runs; warnings are errors)::

    python3 -m pip install '.[docs]'
    sphinx-build -W --keep-going -b html docs docs/_build/html

The pages are the markdown files of this folder, read by MyST so that they
read the same on GitHub; the API reference (``reference/``) is generated
from the docstrings by autodoc and numpydoc; the notebooks are the jupytext
files ``examples/0*.py``, copied into ``notebooks/`` (generated, not kept in
git) and executed by myst-nb at build time.  The site's table of contents is
appended to ``index.md`` here, at build time, so that the page itself stays
plain markdown.
"""

import os
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
SRC = ROOT / "src"

# document (and execute the notebooks against) this checkout's source tree, not an installed copy
sys.path.insert(0, str(SRC))
sys.path.insert(0, str(HERE / "_ext"))
os.environ["PYTHONPATH"] = str(SRC) + os.pathsep + os.environ.get("PYTHONPATH", "")
# the notebook kernels draw inline; an Agg backend inherited from a test environment would hide every figure
os.environ.pop("MPLBACKEND", None)

import triclast  # noqa: E402  (after the path above)

project = "triclast"
author = "the triclast authors"
copyright = "the triclast authors"
version = release = triclast.__version__

extensions = [
    "sphinx.ext.autodoc",
    "numpydoc",
    "myst_nb",  # MyST markdown pages and the executed notebooks
    "triclast_xref",  # docs/_ext: re-exported names resolve; `triclast.x.y` in a page links to the reference
]

root_doc = "index"
exclude_patterns = ["_build", "_ext", "conf.py", "vectors", "Thumbs.db", ".DS_Store"]

# -------------------------------------------------------------- checking
# every cross-reference must resolve (a renamed function fails the build).  Names of other packages have no
# inventory to resolve against (the build runs without network, so no intersphinx): a dotted name in one of
# these packages is taken as it is (today: fractions.Fraction and pathlib.Path, in signatures)
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(fractions|pathlib|collections|typing|argparse|concurrent|numpy|matplotlib|shapely|rtree|dask"
               r"|distributed|vtk)\..+"),
]
# autodoc shows an attribute's annotation as written, unevaluated: a type alias (which cannot have an entry of
# its own, see docs/api.md) or a private class named there has nothing to link to
nitpick_ignore = [("py:class", "Vertices"), ("py:class", "triclast.kernel.shapely_kernel._Img"),
                  # tqdm's bar class, named as tqdm exports it (progress.bar_for's return)
                  ("py:class", "tqdm")]
# `triclast.cli` and `triclast.commands...` in a page stay literals: argparse only, documented by cli.md
triclast_xref_unlisted = ("triclast.cli", "triclast.commands")
# a schematic JSON example ("...") is highlighted in Sphinx's relaxed mode: that is no broken page
suppress_warnings = ["misc.highlighting_failure"]

# -------------------------------------------------------------- MyST pages
myst_enable_extensions = ["colon_fence", "dollarmath"]
# GitHub's anchors (`cli.md#triclast-paper`): the pages link to headings that way
myst_heading_anchors = 4
# a fence without a language (commands, --help texts) is shown as it is, not guessed to be Python
highlight_language = "text"
source_suffix = {".md": "myst-nb", ".rst": "restructuredtext", ".py": "myst-nb"}

# -------------------------------------------------------------- notebooks
NOTEBOOKS = sorted((ROOT / "examples").glob("0*.py"))
nb_custom_formats = {".py": ["jupytext.reads", {"fmt": "py:percent"}]}
nb_execution_mode = "cache"  # executed once per change of the notebook (cache under _build/)
nb_execution_cache_path = str(HERE / "_build" / ".jupyter_cache")
nb_execution_in_temp = True  # a notebook that writes files writes them into a temporary folder, as the tests run them
nb_execution_timeout = 300
nb_execution_raise_on_error = True  # a failing notebook fails the build
nb_merge_streams = True


def _copy_notebooks():
    """examples/0*.py -> docs/notebooks/ (only what changed, so the cache and incremental builds hold)."""
    out = HERE / "notebooks"
    out.mkdir(exist_ok=True)
    names = {p.name for p in NOTEBOOKS}
    for old in out.glob("*.py"):
        if old.name not in names:
            old.unlink()
    for p in NOTEBOOKS:
        dst = out / p.name
        if not dst.exists() or dst.read_bytes() != p.read_bytes():
            shutil.copyfile(p, dst)
    index = ("# Notebooks\n\n"
             "The notebooks of `examples/`, executed when this site was built (jupytext percent files: open them\n"
             "in Jupyter with jupytext, or run them as plain scripts).\n\n"
             "```{toctree}\n:maxdepth: 1\n\n" + "".join(f"{p.stem}\n" for p in NOTEBOOKS) + "```\n")
    if not (out / "index.md").exists() or (out / "index.md").read_text() != index:
        (out / "index.md").write_text(index)


_copy_notebooks()

# -------------------------------------------------------------- site map
# appended to index.md when Sphinx reads it (the page on GitHub keeps its own table of links)
SITE_TOC = {
    "User guide": ["Tutorial <tutorial>", "Python API <api>", "Command line <cli>", "Notebooks <notebooks/index>"],
    "The model": ["Model <model>", "Fracture <fracture>"],
    "Engine authors": ["Checking an engine <checking-an-engine>", "File formats <formats>",
                       "Event viewer <debugging>"],
    "Studies": ["The paper reproduced <paper>", "Ensembles <ensembles>", "Calibration <calibration>",
                "Robustness <robustness>", "Accuracy <accuracy>", "Performance <performance>"],
    "Developers": ["Developing triclast <development>"],
    "Reference": ["API reference <reference/index>"],
}

# -------------------------------------------------------------- API reference
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
numpydoc_show_class_members = False  # autodoc's :members: lists them once
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks = set()

# -------------------------------------------------------------- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"triclast {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 6,
}
html_static_path = []
# a page with no pages under it shows no (empty) section navigation
html_sidebars = {doc: [] for pages in SITE_TOC.values() for doc in
                 ["index"] + [e.split("<")[-1].rstrip(">") for e in pages] if not doc.endswith("/index")}
html_show_sourcelink = False


def _site_toc(app, docname, source):
    if docname != root_doc:
        return
    toc = "".join(f"\n```{{toctree}}\n:hidden:\n:caption: {caption}\n\n" + "\n".join(pages) + "\n```\n"
                  for caption, pages in SITE_TOC.items())
    source[0] += "\n" + toc


def setup(app):
    app.connect("source-read", _site_toc)
