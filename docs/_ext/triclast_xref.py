"""Cross-references for triclast's site: names as users write them resolve, and a stale name fails the build.

Two things, both checked at build time (``nitpicky``, warnings are errors):

- A reference to a name that triclast re-exports (``:class:`triclast.State```,
  ``triclast.effects.Falling``) resolves to where the object is documented,
  its defining module (``triclast.state.State``): the name is imported and
  followed to its ``__module__`` and ``__qualname__``.
- In the markdown pages, an inline literal that names a triclast object
  (```triclast.diagnostics.sweep```, ```triclast.solid(nx=10, ...)```)
  becomes a link to its entry in the API reference.  A name that no longer
  imports (a renamed or removed function) is a warning, so the build fails;
  so is a module, class or function that imports but has no entry (not in
  its module's ``__all__``, or no docstring).  A name that cannot have an
  entry of its own (an instance attribute) stays a literal, and so do the
  names under ``triclast_xref_unlisted`` (the command line's argparse
  modules: the CLI page documents them).  On GitHub the pages show the same
  literals.
- Names a module imports only for the type checker (``if TYPE_CHECKING:``,
  to keep ``triclast.kernel`` below the modules it serves, or to break an
  import cycle) are made importable in that module for the build, so that
  autodoc evaluates the annotations of a signature and links every type in
  it.  At build time every triclast module is loaded, so no cycle is left
  to avoid; at run time nothing changes.
"""

import ast
import importlib
import inspect
import pkgutil
import re

from docutils import nodes
from sphinx import addnodes
from sphinx.transforms import SphinxTransform
from sphinx.util import logging

logger = logging.getLogger(__name__)

NAME = re.compile(r"^(triclast(?:\.[A-Za-z_][A-Za-z0-9_]*)+)(?:\(.*\))?$", re.S)


def lookup(dotted):
    """The object a dotted name imports as, or None (the longest importable module, then attributes)."""
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for attr in parts[k:]:
            try:
                obj = inspect.getattr_static(obj, attr) if inspect.isclass(obj) else getattr(obj, attr)
            except AttributeError:
                return None
        return obj
    return None


def canonical(dotted):
    """Where the object named *dotted* is defined: ``module.qualname`` (a class member keeps its class's)."""
    parts = dotted.split(".")
    obj = lookup(dotted)
    if obj is None:
        return None
    if inspect.ismodule(obj):
        return obj.__name__
    if isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    module, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
    if (inspect.isclass(obj) or inspect.isfunction(obj)) and module and qualname and "<" not in qualname:
        return f"{module}.{qualname}"
    # a property, a constant or an attribute: its owner's canonical name and its own
    owner = canonical(".".join(parts[:-1])) if len(parts) > 1 else None
    return f"{owner}.{parts[-1]}" if owner else None


def resolve_reexported(app, env, node, contnode):
    """missing-reference: resolve ``triclast.X`` through the name it is defined under."""
    found = _resolve(app, env, node, contnode)
    if found is None and node.get("triclast_literal"):
        name = node["reftarget"]
        obj = lookup(name)
        if isinstance(obj, (staticmethod, classmethod)):
            obj = obj.__func__
        unlisted = any(name == u or name.startswith(u + ".") for u in app.config.triclast_xref_unlisted)
        if unlisted or not (inspect.ismodule(obj) or inspect.isclass(obj) or inspect.isfunction(obj)):
            return contnode  # it imports (checked when read) but cannot have an entry of its own
        logger.warning("the page names %s, which the API reference does not document (add it to its module's "
                       "__all__ and give it a docstring)", name, location=node, type="triclast", subtype="name")
        return contnode
    return found


def _resolve(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    if not target.startswith("triclast"):
        modname = node.get("py:module")
        if not modname or not modname.startswith("triclast"):
            return None
        target = f"{modname}.{target.lstrip('.~')}"
    name = canonical(target.lstrip("~"))
    if name is None or name == target:
        return None
    py = env.get_domain("py")
    matches = py.find_obj(env, None, None, name, None, 0)
    if not matches:
        return None
    return py.resolve_xref(env, node["refdoc"], app.builder, "obj", name, node, contnode)


class LinkLiterals(SphinxTransform):
    """In the markdown pages, `triclast.x.y` literals become references to the API reference."""

    default_priority = 400

    def apply(self):
        if str(self.env.doc2path(self.env.docname)).endswith(".rst"):
            return  # the API reference itself: its references are explicit
        for lit in list(self.document.findall(nodes.literal)):
            if isinstance(lit.parent, (nodes.reference, addnodes.pending_xref, nodes.literal_block)):
                continue
            m = NAME.match(lit.astext())
            if not m:
                continue
            name = m.group(1)
            if lookup(name) is None:
                logger.warning("the page names %s, which triclast does not have (renamed or removed?)", name,
                               location=lit, type="triclast", subtype="name")
                continue
            ref = addnodes.pending_xref("", refdomain="py", reftype="obj", reftarget=name, refexplicit=True,
                                        refwarn=False, refdoc=self.env.docname, triclast_literal=True)
            lit.replace_self(ref)
            ref += lit


def _is_type_checking(test):
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def load_type_checking_names(app=None):
    """Execute every triclast module's top-level ``if TYPE_CHECKING:`` imports in that module's namespace.

    Only imports are executed (names already bound are left alone), after
    every module of the package has been imported.
    """
    import triclast

    # not triclast.__main__: importing it runs the command line
    mods = [triclast] + [importlib.import_module(m.name)
                         for m in pkgutil.walk_packages(triclast.__path__, "triclast.") if m.name != "triclast.__main__"]
    for mod in mods:
        src = inspect.getsource(mod)
        for node in ast.parse(src).body:
            if not (isinstance(node, ast.If) and _is_type_checking(node.test)):
                continue
            for stmt in node.body:
                if isinstance(stmt, (ast.Import, ast.ImportFrom)):
                    scratch = {}
                    exec(compile(ast.Module([stmt], []), mod.__file__, "exec"), scratch)
                    for name, value in scratch.items():
                        if name != "__builtins__":
                            mod.__dict__.setdefault(name, value)


def setup(app):
    app.connect("builder-inited", load_type_checking_names)
    app.add_config_value("triclast_xref_unlisted", (), "env")
    app.connect("missing-reference", resolve_reexported)
    app.add_transform(LinkLiterals)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
