"""docs/formats.md's JSON Schemas validate real files (state, manifest, draws, events, curves), and refuse broken ones.

The candidate schemas (candidate-event, candidate-draw) say what triclast
check requires of a candidate, key for key the same as the checker's
tables; the report schema is checked against real reports in
tests/test_check_report.py.
"""

import json
import re
from pathlib import Path

import pytest

from triclast import golden
from triclast.errors import StateFormatError
from triclast.golden import check, suite
from triclast.golden.format import (
    CANDIDATE_DRAW_KEYS,
    CANDIDATE_EVENT_KEYS,
    DRAW_KEYS,
    EVENT_ALL_KEYS,
    EVENT_KEYS,
    check_draws,
    check_events,
)

jsonschema = pytest.importorskip("jsonschema")

DOC = Path(__file__).parents[1] / "docs" / "formats.md"


def schemas():
    text = DOC.read_text()
    found = re.findall(r"<!-- schema: ([\w-]+) -->\s*```json\n(.*?)```", text, re.S)
    return {name: json.loads(body) for name, body in found}


@pytest.fixture(scope="module")
def gset(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "cascade"
    golden.generate(suite.scene("fragment-cascade"), out)
    return out


def test_docs_have_every_schema():
    assert set(schemas()) == {"state", "golden", "draw", "event", "curves", "candidate-event", "candidate-draw", "report"}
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


def _per_kind(schema):
    """{kind: (required keys, property keys)} of an event schema's oneOf."""
    out = {}
    for alt in schema["oneOf"]:
        kind = alt["properties"]["k"]["const"]
        out[kind] = (tuple(alt["required"]), set(alt["properties"]) - {"k"})
    return out


def test_event_schemas_require_what_the_readers_require():
    sc = schemas()
    golden_kinds, cand_kinds = _per_kind(sc["event"]), _per_kind(sc["candidate-event"])
    assert set(golden_kinds) == set(cand_kinds) == set(EVENT_KEYS) == set(CANDIDATE_EVENT_KEYS)
    for kind in EVENT_KEYS:
        assert golden_kinds[kind][0] == EVENT_KEYS[kind], kind
        assert cand_kinds[kind][0] == CANDIDATE_EVENT_KEYS[kind], kind
        # both schemas describe every key the checker compares, and no other
        assert golden_kinds[kind][1] == cand_kinds[kind][1] == set(EVENT_ALL_KEYS[kind]), kind
    assert tuple(sc["draw"]["required"]) == DRAW_KEYS
    assert tuple(sc["candidate-draw"]["required"]) == CANDIDATE_DRAW_KEYS
    assert set(sc["candidate-draw"]["properties"]) == set(check.DRAW_KEYS_COMPARED) | {"i", check.LOAD_KEY}


def test_a_minimal_candidate_log_passes_schema_and_reader_and_a_golden_one_must_be_whole(gset):
    sc = schemas()
    v = jsonschema.Draft202012Validator(sc["candidate-event"])
    events = [json.loads(line) for line in (gset / "events.jsonl").read_text().splitlines()]
    thin = [{"k": e["k"], **{k: e[k] for k in CANDIDATE_EVENT_KEYS[e["k"]]}} for e in events]
    for e in thin + events:
        v.validate(e)
    check_events(thin, "log", candidate=True)
    thin_pass = next(e for e in thin if e["k"] == "pass")
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(thin_pass, sc["event"])  # a golden set's log is whole
    with pytest.raises(StateFormatError, match="missing key 'stress'"):
        check_events([thin_pass], "log")
    for bad in ({"k": "move", "dir": "L"}, {"k": "pass", "stress": 1.0}, {"k": "rest", "id": 1, "cons": [1, 2]}):
        with pytest.raises(jsonschema.ValidationError):
            v.validate(bad)
        with pytest.raises(StateFormatError):
            check_events([bad], "log", candidate=True)
    draws = [json.loads(line) for line in (gset / "tape.jsonl").read_text().splitlines()]
    vd = jsonschema.Draft202012Validator(sc["candidate-draw"])
    for r in [{"b": d["b"]} for d in draws[:20]]:
        vd.validate(r)
    check_draws([{"b": d["b"]} for d in draws], "tape", candidate=True)
    with pytest.raises(StateFormatError, match="missing key 'subject'"):
        check_draws([{k: v for k, v in draws[0].items() if k != "subject"}], "tape")
