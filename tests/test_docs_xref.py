"""docs/_ext/triclast_xref.py: how the site links the names the pages write, and what it finds undocumented."""

import sys
import types
from pathlib import Path

import pytest

pytest.importorskip("sphinx")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs" / "_ext"))
import triclast_xref as xref

INSTANCES = {"sim": "triclast.Simulation", "state": "triclast.State"}


def test_a_short_name_is_read_as_a_reader_reads_it():
    first = lambda name, ctx=(): xref.short_candidates(name, list(ctx), INSTANCES)[0]  # noqa: E731
    assert first("sim.compress") == "triclast.Simulation.compress"            # an instance, as the pages name it
    assert first("Scene.from_dict") == "triclast.Scene.from_dict"            # under triclast
    assert first("plot.draw_sample") == "triclast.plot.draw_sample"
    assert first("protocol", ["triclast.kernel"]) == "triclast.kernel.protocol"  # in the row of triclast.kernel
    assert first("maxfall", ["triclast.effects.Falling"]) == "triclast.effects.Falling.maxfall"
    assert first("make_effect") == "triclast.effects.make_effect"            # defined by one module only
    assert first("Ramp.to_dict") == "triclast.effects.ramp.Ramp.to_dict"


def test_what_names_nothing_stays_a_literal():
    for text in ("tid", "draws", "passes", "plot", "exact", "to_mode_state", "plot.draw_triangle_sweep"):
        assert xref.short_candidates(text, [], INSTANCES) == [], text


def test_a_constant_a_package_re_exports_is_found_where_it_is_assigned():
    assert xref.canonical("triclast.FLOOR") == "triclast.state.FLOOR"
    assert xref.canonical("triclast.CONTRACT_VERSION") == "triclast.contract.CONTRACT_VERSION"


def test_undocumented_objects_are_found(monkeypatch):
    mod = types.ModuleType("triclast_fake")
    exec('''
__all__ = ["documented", "bare", "Thing", "LIMIT", "SHOWN"]

def documented():
    """Has one."""

def bare():
    pass

class Thing:
    """A class."""

    def method(self):
        pass

    @property
    def size(self):
        return 1

LIMIT = 3
#: documented by its doc comment
SHOWN = 4
''', mod.__dict__)
    mod.__file__ = "triclast_fake.py"
    monkeypatch.setitem(sys.modules, "triclast_fake", mod)
    monkeypatch.setattr(xref.inspect, "getsource", lambda m: '''
LIMIT = 3
#: documented by its doc comment
SHOWN = 4
''')

    class Analyzer:
        @staticmethod
        def for_module(name):
            return Analyzer()

        annotations: dict = {}

        def find_attr_docs(self):
            return {("", "SHOWN"): ["documented by its doc comment"]}

    import sphinx.pycode

    monkeypatch.setattr(sphinx.pycode, "ModuleAnalyzer", Analyzer)
    found = set(xref.undocumented({"triclast_fake": False}))
    assert found == {("triclast_fake.bare", "function"), ("triclast_fake.Thing.method", "method"),
                     ("triclast_fake.Thing.size", "property"), ("triclast_fake.LIMIT", "constant")}


def test_a_field_is_documented_by_its_class_attributes_section_or_a_doc_comment(monkeypatch):
    mod = types.ModuleType("triclast_fake")
    exec('''
from typing import NamedTuple, TypedDict

__all__ = ["Row", "Pair"]

class Row(TypedDict):
    """A row.

    Attributes
    ----------
    width, height : int
        Documented together.
    """

    width: int
    height: int
    depth: int
    shown: int

class Pair(NamedTuple):
    """A pair.

    Parameters
    ----------
    first : int
        A constructor's parameter.
    """

    first: int
    second: int
''', mod.__dict__)
    mod.__file__ = "triclast_fake.py"
    monkeypatch.setitem(sys.modules, "triclast_fake", mod)
    monkeypatch.setattr(xref.inspect, "getsource", lambda m: "")

    class Analyzer:
        @staticmethod
        def for_module(name):
            return Analyzer()

        annotations = {("Pair", "total"): "int"}  # self.total: int = ... in a method: an instance attribute

        def find_attr_docs(self):
            return {("Row", "shown"): ["documented by its doc comment"]}

    import sphinx.pycode

    monkeypatch.setattr(sphinx.pycode, "ModuleAnalyzer", Analyzer)
    assert set(xref.undocumented({"triclast_fake": False})) == {
        ("triclast_fake.Row.depth", "attribute"), ("triclast_fake.Pair.second", "attribute"),
        ("triclast_fake.Pair.total", "attribute")}


def test_the_reference_lists_its_modules():
    modules = xref.reference_modules(Path(__file__).resolve().parents[1] / "docs")
    assert {"triclast.state", "triclast.progress", "triclast.kernel.exact"} <= set(modules)
    assert modules["triclast"] is True  # documented with :ignore-module-all:


def test_docstrings_link_the_formats_page_rather_than_name_its_file():
    # the API reference renders docstrings and #: doc comments: "docs/formats.md" there is dead text, :doc:`/formats` a link
    import ast
    import re

    src = Path(__file__).resolve().parents[1] / "src" / "triclast"
    bare = []
    for path in sorted(src.rglob("*.py")):
        text = path.read_text()
        docs = [ast.get_docstring(n, clean=False) or "" for n in ast.walk(ast.parse(text))
                if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))]
        docs += re.findall(r"^\s*#:(.*)$", text, re.M)
        docs += re.findall(r"__doc__ = \"\"\"(.*?)\"\"\"", text, re.S)
        bare += [f"{path.relative_to(src)}: {d.strip()[:80]}" for d in docs if "docs/formats.md" in d]
    assert not bare, f"write :doc:`/formats` (a link on the site) where these name docs/formats.md: {bare}"
