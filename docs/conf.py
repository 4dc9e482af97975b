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
# the kernels' IPython profile: one of the build's own, whose kernel config (_ext/ipython_kernel_config.py) keeps
# ipykernel's notice of an unencrypted localhost TCP connection out of the build's output
_profile = HERE / "_build" / "ipython" / "profile_default"
_profile.mkdir(parents=True, exist_ok=True)
shutil.copyfile(HERE / "_ext" / "ipython_kernel_config.py", _profile / "ipython_kernel_config.py")
os.environ["IPYTHONDIR"] = str(_profile.parent)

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
    "triclast_a11y",  # docs/_ext: every picture has alt text
]

root_doc = "index"
exclude_patterns = ["_build", "_ext", "conf.py", "vectors", "Thumbs.db", ".DS_Store"]

# -------------------------------------------------------------- checking
# every cross-reference must resolve (a renamed function fails the build).  Names of other packages have no
# inventory to resolve against (the build runs without network, so no intersphinx): a dotted name in one of
# these packages is taken as it is (today: fractions.Fraction and pathlib.Path, in signatures)
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(fractions|pathlib|collections|contextlib|typing|argparse|concurrent|numpy|matplotlib|shapely|rtree|dask"
               r"|distributed|vtk)\..+"),
]
# autodoc shows an attribute's annotation as written, unevaluated: a type alias (which cannot have an entry of
# its own, see docs/api.md) or a private class named there has nothing to link to
nitpick_ignore = [("py:class", "Vertices"), ("py:class", "triclast.kernel.shapely_kernel._Img"),
                  ("py:class", "triclast.kernel.shapely_kernel._Floats"),
                  # tqdm's bar class, named as tqdm exports it (progress.bar_for's return)
                  ("py:class", "tqdm")]
# `triclast.cli` and `triclast.commands...` in a page stay literals: argparse only, documented by cli.md
triclast_xref_unlisted = ("triclast.cli", "triclast.commands")
# what the pages call an instance: `sim.compress()` links Simulation.compress (docs/_ext/triclast_xref.py)
triclast_xref_instances = {
    "sim": "triclast.Simulation", "ssim": "triclast.Simulation", "scene": "triclast.Scene", "state": "triclast.State",
    "st": "triclast.State", "stream": "triclast.rng.Stream", "fracture": "triclast.effects.Fracture",
    "falling": "triclast.effects.Falling", "kernel": "triclast.kernel.Kernel", "folder": "triclast.runfolder.RunFolder",
}
# a schematic JSON example ("...") is highlighted in Sphinx's relaxed mode: that is no broken page
suppress_warnings = ["misc.highlighting_failure"]

# -------------------------------------------------------------- MyST pages
# $...$ and $$...$$ maths (as GitHub renders them too), and amsmath environments (align, cases) at top level
myst_enable_extensions = ["colon_fence", "dollarmath", "amsmath"]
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
# every public function, class and method has a docstring (GL08) with its Parameters (PR01: none left out, PR02:
# none that it does not take), Returns (RT01) and an example (EX01), or the build fails (-W).  autodoc does not
# show what has no docstring, so numpydoc never sees it: docs/_ext/triclast_xref.py warns of every public
# function, class, method, property and constant of the reference's modules that has none
numpydoc_validation_checks = {"GL08", "PR01", "PR02", "RT01", "EX01"}


def _not_validated():
    """``^name$`` of what numpydoc's checks are not for (functions, classes and methods are).

    - A name a triclast module holds that is defined elsewhere (an import, a re-export): numpydoc sees its
      docstring where autodoc looks at it and then skips it.  It is validated where it is defined
      (``triclast.State`` as ``triclast.state.State``), and an import from another library
      (``collections.abc.Mapping`` in a package) is not triclast's to document.
    - Constants, attributes and properties: a value has no Parameters, Returns or example; that each one has
      its doc comment or docstring is checked by docs/_ext/triclast_xref.py (``triclast_documented``).  An
      instance attribute with a doc comment (``#:`` above ``self.x = ...`` in ``__init__``) is one too.
    """
    import importlib
    import inspect
    import pkgutil
    import re

    from sphinx.pycode import ModuleAnalyzer

    def name(*parts):
        return "^" + re.escape(".".join(parts)) + "$"

    out = set()
    names = ["triclast"] + [m.name for m in pkgutil.walk_packages(triclast.__path__, "triclast.") if m.name != "triclast.__main__"]
    for modname in names:
        mod = importlib.import_module(modname)
        for attr, obj in vars(mod).items():
            if inspect.isclass(obj) or inspect.isfunction(obj) or inspect.ismodule(obj):
                if getattr(obj, "__module__", None) != modname:
                    out.add(name(modname, attr))
                elif inspect.isclass(obj):
                    members = dict(vars(obj))
                    members.update({k: None for k in getattr(obj, "__annotations__", {}) if k not in members})
                    for k, v in members.items():
                        if not (inspect.isfunction(v) or isinstance(v, (staticmethod, classmethod))):
                            out.add(name(modname, attr, k))
            else:
                out.add(name(modname, attr))
        try:
            attr_docs = ModuleAnalyzer.for_module(modname).find_attr_docs()
        except Exception:  # a module without source: nothing documented by comments
            attr_docs = {}
        out.update(name(modname, cls, attr) for cls, attr in attr_docs if cls)
    return out


# Modules whose docstrings are being completed (issue 26): numpydoc's checks and the check for undocumented
# objects skip them until they leave this list, one module at a time
REFERENCE_TO_DO = (
)


def _to_do():
    import importlib
    import re

    out = set()
    for modname in REFERENCE_TO_DO:
        for attr in vars(importlib.import_module(modname)):
            out.add("^" + re.escape(f"{modname}.{attr}") + r"(\..*)?$")
    return out


numpydoc_validation_exclude = _not_validated() | _to_do()
triclast_reference_to_do = REFERENCE_TO_DO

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


class _NoConfigDump:
    """A logging filter: myst-parser and myst-nb print their whole configuration at every build; the build's output
    is for what needs reading (what it executed, what is wrong)."""

    @staticmethod
    def filter(record):
        return "ParserConfig(" not in record.getMessage()


def setup(app):
    import logging

    for name in ("sphinx.myst_parser.sphinx_ext.main", "sphinx.myst_nb.sphinx_ext"):
        logging.getLogger(name).addFilter(_NoConfigDump())
    app.connect("source-read", _site_toc)
