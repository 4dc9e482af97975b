"""The divergence report says the right moment, measures offsets across the seam, matches its documented schema, and survives a closed pipe.

- "during" at the boundaries: the first split of compression pass 1 is in
  pass 1 (not in an initialisation iteration 101), a final state is "the
  end of the run, after compression pass 40" (not pass 41), a snapshot is
  the step it was taken at, a hand-made start's settling is named;
- the coordinate deviation of a triangle stored across the seam is its
  real offset, modulo W (R3);
- every key of report.json is one docs/formats.md lists (its JSON Schema
  has additionalProperties false);
- ``triclast check ... | head -1`` exits with the verdict's status.
"""

import json
import os
import re
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

from triclast import golden
from triclast.cli import main
from triclast.golden import check, suite

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def paper100(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "paper-100"
    golden.generate(suite.scene("paper-100"), out)
    return golden.load(out)


@pytest.fixture(scope="module")
def slide(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "slide"
    golden.generate(suite.scene("slide-hypotenuse"), out)
    return golden.load(out)


def tape_folder(tmp_path, name, rows):
    d = tmp_path / name
    d.mkdir()
    (d / "tape.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return d


def events_folder(tmp_path, name, events):
    d = tmp_path / name
    d.mkdir()
    (d / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    return d


def state_folder(tmp_path, name, data, step=None):
    d = tmp_path / name
    (d / "snapshots").mkdir(parents=True)
    (d / (f"snapshots/{step}.json" if step else "state.json")).write_text(json.dumps(data))
    return d


# ----------------------------------------------------------- the moment
def test_a_skipped_draw_at_the_start_of_compression_is_in_pass_1(tmp_path, paper100):
    g = paper100
    k = next(i for i, r in enumerate(g.draws.rows) if r["purpose"] == "fracture")
    first = g.draws.rows[k]["event"]
    # the run's structure: iteration 100 ends, then pass 1 splits a triangle
    assert g.events[first - 1] == {"k": "iteration", "n": 100} and g.events[first]["k"] == "split"
    rows = [dict(r) for r in g.draws.rows]
    del rows[k]  # the candidate skips the first fracture draw
    for i, r in enumerate(rows):
        r["i"] = i
    rep = check.compare(g, check.load_candidate(tape_folder(tmp_path, "skip", rows)))
    assert rep.first.event == first and rep.first.context["during"] == "compression pass 1", rep.text()
    assert f"at golden event {first} (compression pass 1)" in rep.text()


def test_events_are_placed_in_their_iteration_or_pass(tmp_path, paper100):
    g = paper100
    kinds = [e["k"] for e in g.events]
    it5 = [i for i, e in enumerate(g.events) if e["k"] == "iteration"][4]          # the marker of iteration 5
    rest_in_5 = max(i for i in range(it5) if kinds[i] == "rest")                     # a rest just before it
    level = next(i for i, e in enumerate(g.events) if e["k"] == "level")
    pass2 = [i for i, e in enumerate(g.events) if e["k"] == "pass"][1]
    split_in_3 = next(i for i in range(pass2, len(kinds)) if kinds[i] == "split")
    want = {
        it5: "the end of initialisation iteration 5",
        rest_in_5: "initialisation iteration 5",
        level: f"compression pass {g.events[level]['pass']}, the end of level {g.events[level]['level']}",
        pass2: "the end of compression pass 2",
        split_in_3: "compression pass 3",
    }
    for i, during in want.items():
        events = [dict(e) for e in g.events if e["k"] == kinds[i]]
        j = sum(1 for k in kinds[:i] if k == kinds[i])
        key = "id" if "id" in events[j] else ("n" if kinds[i] == "iteration" else "level" if kinds[i] == "pass" else "passes")
        events[j][key] += 1
        rep = check.compare(g, check.load_candidate(events_folder(tmp_path, f"e{i}", events)))
        assert rep.first.event == i and rep.first.context["during"] == during, (i, rep.first.context["during"], during)


def test_states_are_placed_at_their_step_and_the_end_of_the_run(tmp_path, paper100):
    g = paper100
    assert g.run["passes"] == 40
    d = json.loads(json.dumps(g.final.data))
    d["triangles"][0][3] = golden.frac(Fraction(d["triangles"][0][3]) + 1)
    d.pop("sha256")
    rep = check.compare(g, check.load_candidate(state_folder(tmp_path, "final", d)))
    assert rep.first.where == "final state" and rep.first.event == len(g.events)
    assert rep.first.context["during"] == "the end of the run, after compression pass 40"
    for step, during in [("p0002", "after compression pass 2"), ("i0004", "after initialisation iteration 4"),
                         ("i0000", "after settling the start (iteration 0)")]:
        d = json.loads(json.dumps(g.snapshots[step].data))
        d["next_id"] += 1
        rep = check.compare(g, check.load_candidate(state_folder(tmp_path, step, d, step)))
        assert rep.first.where == f"snapshot {step}" and rep.first.context["during"] == during
    # more events than golden: after the last one
    extra = g.events + [{"k": "rest", "id": 0}]
    rep = check.compare(g, check.load_candidate(events_folder(tmp_path, "extra", extra)))
    assert rep.first.context["during"] == "after the last golden event: the end of the run, after compression pass 40"


def test_a_hand_made_start_settles_before_any_iteration(tmp_path, slide):
    events = [dict(e) for e in slide.events]
    events[3]["drop"] = golden.frac(Fraction(events[3]["drop"]) * 2)
    rep = check.compare(slide, check.load_candidate(events_folder(tmp_path, "c", events)))
    assert rep.first.event == 3 and rep.first.context["during"].startswith("settling the start")
    assert rep.first.context["previous"] == slide.events[:3]


# ------------------------------------------------------------ the seam
def test_r03_a_triangle_stored_across_the_seam_is_off_by_its_real_offset(tmp_path, paper100):
    g = paper100
    W = g.final.data["width"]
    d = json.loads(json.dumps(g.final.data))
    row = next(r for r in d["triangles"] if Fraction(r[2]) >= W - Fraction(1, 2))
    tid = row[0]
    # a float engine moved it 1/2 further right, across x = W, and normalised it (R3)
    for c in (2, 4, 6):
        row[c] = golden.frac(Fraction(row[c]) + Fraction(1, 2) - W)
    d.pop("sha256")
    cand = state_folder(tmp_path, "seam", d)
    rep = check.compare(g, check.load_candidate(cand))
    assert rep.first.triangle == tid and rep.first.context["deviation"] == 0.5  # not W - 1/2 = 9.5
    assert rep.deviations["coordinates"] == 0.5
    assert check.compare(g, check.load_candidate(cand, lenient=True), tolerance=0.5).status == "agree"
    assert check.compare(g, check.load_candidate(cand, lenient=True), tolerance=0.49).status == "diverge"


def test_r03_a_state_not_normalised_into_the_period_is_named_in_exact_mode(tmp_path, paper100):
    g = paper100
    d = json.loads(json.dumps(g.final.data))
    row = d["triangles"][0]
    for c in (2, 4, 6):
        row[c] = golden.frac(Fraction(row[c]) + d["width"])
    d.pop("sha256")
    rep = check.compare(g, check.load_candidate(state_folder(tmp_path, "shift", d)))
    assert rep.status == "diverge" and "by a whole period" in rep.first.what and "(R3)" in rep.first.what
    # a float engine is allowed to land on the other side of the seam
    assert check.compare(g, check.load_candidate(state_folder(tmp_path, "shift2", d), lenient=True), tolerance=1e-9).status == "agree"


def test_r03_a_move_position_is_compared_modulo_w(tmp_path, paper100):
    g = paper100
    W = g.final.data["width"]
    i = next(i for i, e in enumerate(g.events) if e["k"] == "move" and Fraction(e["p"][0]) >= W - Fraction(1, 2))
    moves = [{k: e[k] for k in ("k", "id", "p")} for e in g.events if e["k"] == "move"]
    j = sum(1 for e in g.events[:i] if e["k"] == "move")
    moves[j]["p"] = [golden.frac(Fraction(moves[j]["p"][0]) + Fraction(1, 2) - W), moves[j]["p"][1]]
    rep = check.compare(g, check.load_candidate(events_folder(tmp_path, "p", moves)))
    assert rep.first.event == i and "p differs" in rep.first.what and rep.deviations["coordinates"] == 0.5


# ------------------------------------------------- report.json's schema
def report_schema():
    text = (ROOT / "docs" / "formats.md").read_text()
    return json.loads(re.search(r"<!-- schema: report -->\s*```json\n(.*?)```", text, re.S).group(1))


def test_report_json_holds_only_documented_keys(tmp_path, paper100, slide, capsys):
    jsonschema = pytest.importorskip("jsonschema")
    v = jsonschema.Draft202012Validator(report_schema())
    g = paper100
    d = json.loads(json.dumps(g.final.data))
    d["triangles"][3][3] = golden.frac(Fraction(d["triangles"][3][3]) + Fraction(1, 4))
    d.pop("sha256")
    moved = [dict(e) for e in g.events]
    k = next(i for i, e in enumerate(moved) if e["k"] == "move")
    moved[k]["drop"] = golden.frac(Fraction(moved[k]["drop"]) / 2)
    curves = json.loads(json.dumps(g.curves))
    curves["compression"][2]["triangles"] += 1
    cases = {
        "agree": g.path,
        "state": state_folder(tmp_path, "state", d),
        "events": events_folder(tmp_path, "events", moved),
        "curves": tmp_path / "curves",
    }
    cases["curves"].mkdir()
    (cases["curves"] / "curves.json").write_text(json.dumps(curves))
    seen = set()
    for name, cand in cases.items():
        out = tmp_path / f"out-{name}"
        code = main(["check", str(g.path), str(cand), "--out", str(out), "--no-picture"])
        capsys.readouterr()
        rep = json.loads((out / "report.json").read_text())
        v.validate(rep)
        assert code == (0 if name == "agree" else 1), name
        for div in rep["divergences"]:
            seen |= set(div["context"])
    # the schema is not vacuous: the context keys it lists are the ones reports use
    assert {"during", "previous", "before", "blocker", "blocker_vertices", "deviation"} <= seen
    with pytest.raises(jsonschema.ValidationError):
        v.validate({**rep, "expected_vertices": {}})


# ------------------------------------------------------- a closed pipe
@pytest.mark.parametrize("which, code", [("agree", 0), ("diverge", 1)])
def test_a_reader_that_stops_early_does_not_change_the_exit_status(tmp_path, paper100, which, code):
    cand = paper100.path
    if which == "diverge":
        events = [dict(e) for e in paper100.events]
        events[0]["id"] += 1
        cand = events_folder(tmp_path, "c", events)
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen([sys.executable, "-m", "triclast", "check", str(paper100.path), str(cand), "--out",
                             str(tmp_path / "out"), "--no-picture"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    proc.stdout.close()  # the reader is gone before the checker prints (as `| head -1` once it has its line)
    err = proc.stderr.read().decode()
    assert proc.wait() == code and "Traceback" not in err and "BrokenPipe" not in err, err
    assert json.loads((tmp_path / "out" / "report.json").read_text())["status"] == which
