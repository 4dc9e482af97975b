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
- A short name is linked too, as a reader takes it: ```Simulation```,
  ```Scene.from_dict```, ```plot.draw_sample``` (under ``triclast``),
  ```sim.compress()``` and ```state.copy(kernel)``` (an instance named as
  ``triclast_xref_instances`` says), ```protocol``` in the row or paragraph
  of ```triclast.kernel``` and ```maxfall(t, d)``` in that of
  ```triclast.effects.Falling``` (the triclast names before it in the same
  paragraph, list item or table row), ```make_effect``` (a name with a
  capital or an underscore that only one module defines).  A short literal
  that names nothing documented (a parameter, a file, a value) stays a
  literal, silently.
- A link to another page whose text is the page's file name
  (``[model.md](model.md)``, ``[cli.md](cli.md#scene-files)``: what reads
  well on GitHub) shows the page's title on the site, and the section's
  title after it for a link to a section ("The command line: Scene files").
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
import posixpath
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
        # an instance attribute (set in __init__, documented by a doc comment there): its class's canonical name and
        # its own; whether it has an entry is the Python domain's to say
        owner = canonical(".".join(parts[:-1])) if len(parts) > 1 and inspect.isclass(lookup(".".join(parts[:-1]))) else None
        return f"{owner}.{parts[-1]}" if owner else None
    if inspect.ismodule(obj):
        return obj.__name__
    if isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    module, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
    if (inspect.isclass(obj) or inspect.isfunction(obj)) and module and qualname and "<" not in qualname:
        return f"{module}.{qualname}"
    # a property, a constant or an attribute: its owner's canonical name and its own (a constant a package
    # re-exports: the module that assigns it)
    owner = canonical(".".join(parts[:-1])) if len(parts) > 1 else None
    if owner is not None and inspect.ismodule(lookup(owner)):
        home = _data_home(parts[-1], obj)
        if home is not None:
            return home
    return f"{owner}.{parts[-1]}" if owner else None


def resolve_reexported(app, env, node, contnode):
    """missing-reference: resolve ``triclast.X`` through the name it is defined under."""
    candidates = node.get("triclast_candidates")
    if candidates:
        # a short name (LinkLiterals): the first reading of it that has an entry, else the literal as it was
        for target in candidates:
            node["reftarget"] = target
            found = _resolve(app, env, node, contnode) or _resolve_as_is(env, app, node, contnode, target)
            if found is not None:
                return found
        return contnode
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


def _resolve_as_is(env, app, node, contnode, target):
    py = env.get_domain("py")
    if not py.find_obj(env, None, None, target, None, 0):
        return None
    return py.resolve_xref(env, node["refdoc"], app.builder, "obj", target, node, contnode)


SHORT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)(?:\(.*\))?$", re.S)
_DEFINED = {}


def defined_names():
    """{name: {canonical names}} of every public function, class and constant a triclast module defines."""
    if not _DEFINED:
        import triclast

        mods = [triclast] + [importlib.import_module(m.name) for m in
                             pkgutil.walk_packages(triclast.__path__, "triclast.") if m.name != "triclast.__main__"]
        for mod in mods:
            for name in getattr(mod, "__all__", ()):
                where = canonical(f"{mod.__name__}.{name}")
                if where is not None and not inspect.ismodule(lookup(where)):
                    _DEFINED.setdefault(name, set()).add(where)
    return _DEFINED


def _documentable(name):
    """A name that may have an entry: it imports, or it is an attribute of a class (an instance attribute)."""
    if lookup(name) is not None:
        return True
    owner = name.rpartition(".")[0]
    return bool(owner) and inspect.isclass(lookup(owner))


def short_candidates(name, contexts, instances):
    """The triclast names a short literal *name* may mean, the likeliest first (see the module's docstring)."""
    out = []
    head, _, rest = name.partition(".")
    if head in instances:
        out.append(instances[head] + ("." + rest if rest else ""))
    for ctx in reversed(contexts):
        out.append(f"{ctx}.{name}")
        parent = ctx.rpartition(".")[0]
        if parent and parent != "triclast":
            out.append(f"{parent}.{name}")
    top = f"triclast.{name}"
    if "." in name or not inspect.ismodule(lookup(top)):
        out.append(top)
    if "." not in name and ("_" in name.strip("_") or name[:1].isupper()):
        where = defined_names().get(name, set())
        if len(where) == 1:
            out.extend(where)
    elif head[:1].isupper():  # Ramp.to_dict(): a class only one module defines, and its member
        where = defined_names().get(head, set())
        if len(where) == 1:
            out.append(f"{next(iter(where))}.{rest}")
    seen, keep = set(), []
    for c in out:
        if c not in seen and c.startswith("triclast.") and _documentable(c):
            seen.add(c)
            keep.append(c)
    return keep


def _block(node):
    """The table row, list item or paragraph a literal sits in (the scope of its context): the row of a cell."""
    near = None
    while node is not None and not isinstance(node, (nodes.section, nodes.document)):
        if isinstance(node, (nodes.row, nodes.list_item)):
            return node
        if near is None and isinstance(node, (nodes.paragraph, nodes.term, nodes.title)):
            near = node
        node = node.parent
    return near if near is not None else node


def _before_table(block):
    """The paragraph just before the table a row belongs to, or None."""
    if not isinstance(block, nodes.row):
        return None
    table = block
    while table is not None and not isinstance(table, nodes.table):
        table = table.parent
    if table is None or table.parent is None:
        return None
    at = table.parent.index(table)
    prev = table.parent[at - 1] if at > 0 else None
    return prev if isinstance(prev, nodes.paragraph) else None


_HOMES = {}


def _data_home(name, value):
    """The module that assigns the constant *name* (a package re-exports it under its own name too)."""
    key = (name, id(value))
    if key not in _HOMES:
        _HOMES[key] = _find_data_home(name, value)
    return _HOMES[key]


def _find_data_home(name, value):
    import triclast

    for m in pkgutil.walk_packages(triclast.__path__, "triclast."):
        if m.name == "triclast.__main__":
            continue
        mod = importlib.import_module(m.name)
        if name in getattr(mod, "__all__", ()) and vars(mod).get(name) is value:
            if re.search(rf"^{re.escape(name)}\s*(:[^=\n]*)?=", inspect.getsource(mod), re.M):
                return f"{m.name}.{name}"
    return None


class LinkLiterals(SphinxTransform):
    """In the markdown pages, literals that name triclast objects become references to the API reference."""

    default_priority = 400

    def apply(self):
        if str(self.env.doc2path(self.env.docname)).endswith(".rst"):
            return  # the API reference itself: its references are explicit
        instances = self.config.triclast_xref_instances
        contexts = {}  # block -> the triclast names met in it so far, in order
        for lit in list(self.document.findall(nodes.literal)):
            if isinstance(lit.parent, (nodes.reference, addnodes.pending_xref, nodes.literal_block)):
                continue
            text = lit.astext()
            block = _block(lit)
            if id(block) not in contexts:
                # a table's rows start from what the paragraph just before the table names ("the interface
                # `triclast.kernel.protocol.Kernel`:" over a table of its methods)
                contexts[id(block)] = list(contexts.get(id(_before_table(block)), []))
            ctx = contexts[id(block)]
            m = NAME.match(text)
            if m:
                name = m.group(1)
                if lookup(name) is None:
                    logger.warning("the page names %s, which triclast does not have (renamed or removed?)", name,
                                   location=lit, type="triclast", subtype="name")
                    continue
                ctx.append(name)
                ref = addnodes.pending_xref("", refdomain="py", reftype="obj", reftarget=name, refexplicit=True,
                                            refwarn=False, refdoc=self.env.docname, triclast_literal=True)
            else:
                m = SHORT.match(text)
                if not m:
                    continue
                candidates = short_candidates(m.group(1), ctx, instances)
                if not candidates:
                    continue
                ctx.append(candidates[0])
                ref = addnodes.pending_xref("", refdomain="py", reftype="obj", reftarget=candidates[0],
                                            refexplicit=True, refwarn=False, refdoc=self.env.docname,
                                            triclast_candidates=candidates)
            lit.replace_self(ref)
            ref += lit


_PAGE_FILE = re.compile(r"(?:docs/)?((?:[\w-]+/)*[\w-]+)\.md")


def page_titles(app, doctree, docname):
    """doctree-resolved: a link whose text is a page's file name shows the page's title (and its section's)."""
    env = app.env
    sections = {}

    def section_title(target, anchor):
        if target not in sections:
            found = {}
            for sec in env.get_doctree(target).findall(nodes.section):
                title = sec[0].astext() if len(sec) and isinstance(sec[0], nodes.title) else None
                for key in list(sec["ids"]) + [sec.get("slug")]:
                    if key and title:
                        found.setdefault(key, title)
            sections[target] = found
        return sections[target].get(anchor)

    here = posixpath.dirname(docname)
    for ref in list(doctree.findall(nodes.reference)):
        m = _PAGE_FILE.fullmatch(ref.astext())
        if not m or "://" in ref.get("refuri", "://"):
            continue
        target = m.group(1) if ref.astext().startswith("docs/") else posixpath.normpath(posixpath.join(here, m.group(1)))
        if target not in env.titles:
            continue
        title = env.titles[target].astext()
        anchor = ref.get("refuri", "").partition("#")[2]
        sub = section_title(target, anchor) if anchor else None
        text = f"{title}: {sub}" if sub and sub != title else title
        for t in list(ref.findall(nodes.Text)):
            t.parent.replace(t, nodes.Text(text))
            break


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


def reference_modules(srcdir):
    """{module: ignores __all__} of the ``automodule`` directives of the API reference (``reference/*.rst``)."""
    import pathlib

    out = {}
    for rst in sorted(pathlib.Path(srcdir, "reference").glob("*.rst")):
        for m in re.finditer(r"^\.\. automodule:: (\S+)\n((?:   :\S+:.*\n)*)", rst.read_text(), re.M):
            out[m.group(1)] = "ignore-module-all" in m.group(2)
    return out


def _attribute_names(doc):
    """The names an ``Attributes`` or ``Parameters`` section of a numpydoc docstring documents."""
    from numpydoc.docscrape import NumpyDocString

    try:
        parsed = NumpyDocString(doc or "")
    except Exception:  # a docstring numpydoc cannot read: numpydoc's own check says so
        return set()
    names = set()
    for section in ("Attributes", "Parameters", "Other Parameters"):
        for item in parsed[section]:
            names.update(n.strip().lstrip("*") for n in item.name.split(","))
    return names


def undocumented(modules):
    """(name, what) of every public object of *modules* (see :func:`reference_modules`) without documentation.

    Functions, classes, methods and properties need a docstring; a module's
    constants a doc comment (``#:``) or a docstring after them; a class's
    attributes (dataclass, NamedTuple and TypedDict fields, annotated or
    assigned class attributes, instance attributes annotated in its methods)
    a doc comment or an entry in the class's ``Attributes`` (or
    ``Parameters``) section.  Names autodoc leaves out (private ones, and
    what a module imports) are left out here too.
    """
    from sphinx.pycode import ModuleAnalyzer

    out = []
    for modname, ignore_all in modules.items():
        mod = importlib.import_module(modname)
        try:
            analyzer = ModuleAnalyzer.for_module(modname)
            attr_docs = analyzer.find_attr_docs()
            annotated = set(analyzer.annotations)
        except Exception:
            attr_docs, annotated = {}, set()
        public = getattr(mod, "__all__", None)
        if public is None or ignore_all:
            public = [n for n in vars(mod) if not n.startswith("_")]
        for name in public:
            obj = getattr(mod, name, None)
            if inspect.ismodule(obj):
                continue
            if inspect.isclass(obj) or inspect.isfunction(obj):
                if obj.__module__ != modname:
                    continue  # documented where it is defined
                if not inspect.getdoc(obj) or (inspect.isclass(obj) and obj.__doc__ is None):
                    out.append((f"{modname}.{name}", "class" if inspect.isclass(obj) else "function"))
                if inspect.isclass(obj):
                    instance = [k for c, k in annotated if c == name]
                    out.extend(_undocumented_members(modname, name, obj, attr_docs, instance))
            elif ("", name) not in attr_docs and re.search(rf"^{re.escape(name)}\s*(:[^=\n]*)?=",
                                                           inspect.getsource(mod), re.M):
                out.append((f"{modname}.{name}", "constant"))  # assigned here (a re-export is checked at home)
    return out


def _undocumented_members(modname, clsname, cls, attr_docs, instance=()):
    fields = _attribute_names(cls.__doc__)
    members = {k: v for k, v in vars(cls).items() if not k.startswith("_")}
    # the instance attributes annotated in its methods (``self.rows: list[Row] = []``) too: autodoc adds them to
    # the class's __annotations__ as it documents the module, so the answer must not depend on the build's order
    for k in [*getattr(cls, "__annotations__", {}), *instance]:
        if not k.startswith("_"):
            members.setdefault(k, None)
    for k in getattr(cls, "_fields", ()):  # a NamedTuple's fields
        members.setdefault(k, None)
    for k, v in members.items():
        name = f"{modname}.{clsname}.{k}"
        if isinstance(v, (staticmethod, classmethod)):
            v = v.__func__
        if inspect.isfunction(v) or isinstance(v, property):
            # inherited docstrings count, as autodoc shows them (a subclass's override of a documented method)
            if not (v.__doc__ or "").strip() and not _inherited_doc(cls, k):
                yield name, "property" if isinstance(v, property) else "method"
        elif inspect.isclass(v):
            continue
        elif k not in fields and (clsname, k) not in attr_docs:
            yield name, "attribute"


def _inherited_doc(cls, name):
    for base in cls.__mro__[1:]:
        v = vars(base).get(name)
        if v is not None:
            if isinstance(v, (staticmethod, classmethod)):
                v = v.__func__
            return bool((getattr(v, "__doc__", None) or "").strip())
    return False


def check_documented(app, env):
    """env-check-consistency: a warning for every undocumented public object of the reference's modules."""
    modules = {m: v for m, v in reference_modules(app.srcdir).items() if m not in app.config.triclast_reference_to_do}
    for name, what in undocumented(modules):
        logger.warning("the API reference has no documentation for the %s %s (give it a docstring, a doc comment "
                       "'#:', or an entry in its class's Attributes section)", what, name,
                       type="triclast", subtype="undocumented")


def setup(app):
    app.connect("builder-inited", load_type_checking_names)
    app.add_config_value("triclast_xref_unlisted", (), "env")
    app.add_config_value("triclast_xref_instances", {}, "env")
    app.add_config_value("triclast_reference_to_do", (), "env")
    app.connect("missing-reference", resolve_reexported)
    app.add_transform(LinkLiterals)
    app.connect("doctree-resolved", page_titles)
    app.connect("env-check-consistency", check_documented)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
