"""docs/formats.md's JSON Schemas validate real files (state, manifest, draws, events, curves), and refuse broken ones."""

import json
import re
from pathlib import Path

import pytest

from triclast import golden
from triclast.golden import suite

jsonschema = pytest.importorskip("jsonschema")

DOC = Path(__file__).parents[1] / "docs" / "formats.md"


def schemas():
    text = DOC.read_text()
    found = re.findall(r"<!-- schema: (\w+) -->\s*```json\n(.*?)```", text, re.S)
    return {name: json.loads(body) for name, body in found}


@pytest.fixture(scope="module")
def gset(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "cascade"
    golden.generate(suite.scene("fragment-cascade"), out)
    return out


def test_docs_have_every_schema():
    assert set(schemas()) == {"state", "golden", "draw", "event", "curves"}
    for s in schemas().values():
        jsonschema.Draft202012Validator.check_schema(s)


def test_golden_files_follow_the_documented_schemas(gset):
    sc = {k: jsonschema.Draft202012Validator(v) for k, v in schemas().items()}
    sc["golden"].validate(json.loads((gset / "golden.json").read_text()))
    sc["curves"].validate(json.loads((gset / "curves.json").read_text()))
    for p in [gset / "state.json", gset / "start.json"] + sorted((gset / "snapshots").glob("*.json")):
        sc["state"].validate(json.loads(p.read_text()))
    kinds = set()
    for line in (gset / "events.jsonl").read_text().splitlines():
        ev = json.loads(line)
        sc["event"].validate(ev)
        kinds.add(ev["k"])
    assert {"remove", "move", "rest", "split", "pass", "level", "iteration"} <= kinds
    for line in (gset / "tape.jsonl").read_text().splitlines():
        sc["draw"].validate(json.loads(line))


def test_schemas_refuse_what_the_reader_refuses(gset):
    sc = schemas()
    st = json.loads((gset / "state.json").read_text())
    for bad in ({**st, "version": 2}, {k: v for k, v in st.items() if k != "triangles"},
                {**st, "triangles": [[0, 0, 0.5, "0/1", "1/1", "1/1", "0/1", "0/1"]]}):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(bad, sc["state"])
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"k": "move", "id": 1, "dir": "X", "drop": "1/2"}, sc["event"])
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"k": "move", "id": 1, "dir": "L", "drop": 0.5}, sc["event"])
