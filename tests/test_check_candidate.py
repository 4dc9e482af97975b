"""triclast check reads what a candidate gives and compares all of it, and nothing it leaves out (issue 16, issue 13).

- an event needs only its kind and the key that names it; every other key
  is optional, and each key given is compared (a changed value of any key
  of any kind is a divergence naming that key);
- a candidate state's bookkeeping is compared when given: next_id (R5),
  constraints (R9), the unstable list (R11), the draws taken (R14);
- a file that holds nothing to compare is exit 2, never AGREE; a candidate
  of another scene or seed says so; a file where a folder belongs says so.
"""

import json
import shutil
from fractions import Fraction

import pytest

from triclast import golden
from triclast.cli import main
from triclast.golden import check, suite
from triclast.golden.format import CANDIDATE_EVENT_KEYS, EVENT_ALL_KEYS


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    # the smallest suite set that logs every kind of event (an add among them)
    out = tmp_path_factory.mktemp("g") / "random-4x4-s0"
    golden.generate(suite.scene("random-4x4-s0"), out)
    return golden.load(out)


@pytest.fixture(scope="module")
def paper20(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "paper-20"
    golden.generate(suite.scene("paper-20"), out)
    return golden.load(out)


def lines(rows):
    return "".join(json.dumps(r) + "\n" for r in rows)


def folder(tmp_path, name, files):
    d = tmp_path / name
    d.mkdir()
    for rel, text in files.items():
        (d / rel).parent.mkdir(parents=True, exist_ok=True)
        (d / rel).write_text(text if isinstance(text, str) else json.dumps(text))
    return d


def exit_code_and_error(golden_dir, cand, capsys, *extra):
    code = main(["check", str(golden_dir), str(cand), "--out", str(cand.parent / f"{cand.name}-out"), "--no-picture", *extra])
    return code, capsys.readouterr()


# ------------------------------------------------- what an event must give
def test_every_kind_needs_only_the_key_that_names_it(tmp_path, small, capsys):
    # a geometry-only engine: no stress law, no constraints, no drops
    thin = [{"k": e["k"], **{key: e[key] for key in CANDIDATE_EVENT_KEYS[e["k"]]}} for e in small.events]
    assert {e["k"] for e in thin} == {"remove", "move", "rest", "add", "split", "iteration", "pass", "level"}
    cand = folder(tmp_path, "thin", {"events.jsonl": lines(thin)})
    code, out = exit_code_and_error(small.path, cand, capsys)
    assert code == 0, out
    assert "AGREE" in out.out
    # the report says what it could not compare
    assert "move dir, drop, blocker, p" in out.out and "pass level, stress" in out.out


def test_an_event_without_its_naming_key_is_exit_2(tmp_path, small, capsys):
    for kind, (key,) in CANDIDATE_EVENT_KEYS.items():
        ev = next(e for e in small.events if e["k"] == kind)
        bad = {k: v for k, v in ev.items() if k != key}
        cand = folder(tmp_path, f"no-{kind}", {"events.jsonl": lines([bad])})
        code, out = exit_code_and_error(small.path, cand, capsys)
        assert code == 2 and f"missing key {key!r}" in out.err and out.err.startswith("triclast: error:"), (kind, out.err)


def _changed(key, v, W):
    """Another valid value for key *key* (the golden value *v*)."""
    if key == "dir":
        return {"D": "L", "L": "R", "R": "D"}[v]
    if key in ("drop", "void_ratio"):
        return golden.frac(Fraction(v) + Fraction(1, 2))
    if key == "p":
        return [golden.frac((Fraction(v[0]) + Fraction(1, 4)) % W), v[1]]
    if key == "vertices":
        return [v[0], [v[1][0], golden.frac(Fraction(v[1][1]) + Fraction(1, 4))] + v[1][2:]]
    if key == "stress":
        return v * 2
    if key == "stress_hex":
        return float.hex(float.fromhex(v) * 2)
    if key == "by_generation":
        return {**v, "99": 1}
    if isinstance(v, bool):
        return not v
    if isinstance(v, int):
        return v + 1
    if isinstance(v, list):
        return v[:-1] + [v[-1] + 1]
    raise AssertionError(key)


def test_every_key_a_candidate_gives_is_compared(small):
    """One changed value of any key of any kind is the first divergence, at that event, naming the key."""
    W = small.final.data["width"]
    tried = 0
    for kind, keys in EVENT_ALL_KEYS.items():
        for key in keys:
            i = next(i for i, e in enumerate(small.events) if e["k"] == kind and key in e)
            events = [dict(e) for e in small.events if e["k"] == kind]
            j = sum(1 for e in small.events[:i] if e["k"] == kind)
            events[j][key] = _changed(key, events[j][key], W)
            cand = check.Candidate(small.path, events=check.check_events(events, "log", candidate=True))
            rep = check.compare(small, cand)
            assert rep.status == "diverge" and rep.first.event == i and rep.first.index == j, (kind, key, rep.text())
            assert f"{key} differs" in rep.first.what or f"{key} differ" in rep.first.what, (kind, key, rep.first.what)
            tried += 1
    assert tried == sum(len(k) for k in EVENT_ALL_KEYS.values())


def test_a_key_of_the_wrong_type_is_exit_2_and_an_unknown_key_is_named(tmp_path, small, capsys):
    mv = next(e for e in small.events if e["k"] == "move")
    cand = folder(tmp_path, "bad-cons", {"events.jsonl": lines([{"k": "rest", "id": 1, "cons": [1, 2]}])})
    code, out = exit_code_and_error(small.path, cand, capsys)
    assert code == 2 and "cons must be a list of 3 integers" in out.err
    moves = [{"k": "move", "id": e["id"], "drp": e["drop"]} for e in small.events if e["k"] == "move"]
    cand = folder(tmp_path, "typo", {"events.jsonl": lines(moves)})
    code, out = exit_code_and_error(small.path, cand, capsys)
    assert code == 0 and "move.drp" in out.out and mv["id"] == moves[0]["id"]


# ------------------------------------------------- a state's bookkeeping
@pytest.mark.parametrize("edit, what", [
    (lambda d: d.update(next_id=999), "next_id differs"),
    (lambda d: d["constraints"].update({"5": [-1, 7, 7]}), "triangle 5: constraints differ (R9)"),
    (lambda d: d["constraints"].pop("5"), "triangle 5: constraints recorded only by golden"),
    (lambda d: d.update(unstable=[3]), "the unstable list differs (R11)"),
    (lambda d: d["rng"].update(drawn=1), "the number of draws taken differs"),
])
def test_r05_r09_r11_r14_state_bookkeeping_is_compared_when_given(tmp_path, paper20, edit, what):
    d = json.loads(json.dumps(paper20.final.data))
    assert d["constraints"]["5"] != [-1, 7, 7]
    edit(d)
    cand = folder(tmp_path, "c", {"state.json": d})
    rep = check.compare(paper20, check.load_candidate(cand))
    assert rep.status == "diverge" and rep.first.where == "final state" and what in rep.first.what, rep.text()
    assert rep.first.context["during"] == "the end of the run, after compression pass 10"


def test_a_state_with_only_its_triangles_compares_the_triangles(tmp_path, paper20):
    d = {"triangles": paper20.final.data["triangles"]}
    rep = check.compare(paper20, check.load_candidate(folder(tmp_path, "c", {"state.json": d})))
    assert rep.status == "agree" and rep.compared == ["final state"]
    # and the whole golden state file agrees with itself, bookkeeping included
    rep = check.compare(paper20, check.load_candidate(folder(tmp_path, "full", {"state.json": paper20.final.data})))
    assert rep.status == "agree"


def test_bad_bookkeeping_is_exit_2(tmp_path, paper20, capsys):
    for name, edit, msg in [("nid", {"next_id": "7"}, "next_id must be an integer"),
                            ("cons", {"constraints": {"x": [1, 2, 3]}}, "constraints['x'] must be [D, L, R]"),
                            ("uns", {"unstable": [-2]}, "unstable must be a list of ids"),
                            ("rng", {"rng": {"drawn": -1}}, "rng.drawn must be an integer >= 0")]:
        cand = folder(tmp_path, name, {"state.json": {**paper20.final.data, **edit}})
        code, out = exit_code_and_error(paper20.path, cand, capsys)
        assert code == 2 and msg in out.err, (name, out.err)


# ------------------------------------------- nothing to compare (issue 13)
@pytest.mark.parametrize("files, msg", [
    ({"curves.json": {}}, "curves.json: holds none of initialisation, passes, compression, grading: nothing to compare"),
    ({"curves.json": []}, "curves.json: not a JSON object"),
    ({"curves.json": {"compression": [{"level": "one"}]}}, "level must be a non-negative integer"),
    ({"snapshots/later.json": "{}"}, "holds none of events.jsonl"),
    ({}, "holds none of events.jsonl"),
])
def test_a_candidate_file_holding_nothing_to_compare_is_never_agree(tmp_path, small, capsys, files, msg):
    cand = folder(tmp_path, "c", files)
    code, out = exit_code_and_error(small.path, cand, capsys)
    assert code == 2 and msg in out.err and "AGREE" not in out.out, out


@pytest.mark.parametrize("name, what", [("events.jsonl", "the candidate's event log is empty; golden has"),
                                        ("tape.jsonl", "the candidate's tape ends after 0 draws")])
def test_an_empty_event_log_or_tape_is_a_divergence_not_an_agreement(tmp_path, small, name, what):
    # compared by kind, a log of no event would agree with anything: against a golden set that has events (draws),
    # it diverges at the first
    rep = check.compare(small, check.load_candidate(folder(tmp_path, "c", {name: ""})))
    assert rep.status == "diverge" and rep.first.what.startswith(what), rep.first.what


def test_a_golden_set_of_no_event_and_no_draw_agrees_with_its_own_files(tmp_path, capsys):
    # R12 with 0 iterations and no pass: the right engine logs nothing and draws nothing, and must pass
    scene = tmp_path / "still.toml"
    scene.write_text("[sample]\nnx = 3\nny = 3\n[run]\niterations = 0\n[fracture]\npasses = 0\n")
    gold = tmp_path / "still"
    assert main(["golden", str(scene), "--out", str(gold)]) == 0
    assert (gold / "events.jsonl").read_text() == "" and (gold / "tape.jsonl").read_text() == ""
    capsys.readouterr()
    assert main(["check", str(gold), str(gold)]) == 0
    out = capsys.readouterr().out
    assert "AGREE" in out and "compared events, tape" in out, out


def test_an_empty_curve_list_is_a_divergence_not_an_agreement(tmp_path, small):
    for key in ("initialisation", "passes", "compression"):
        rep = check.compare(small, check.load_candidate(folder(tmp_path, key, {"curves.json": {key: []}})))
        assert rep.status == "diverge" and f"{key} curve ends after 0 rows" in rep.first.what


def test_curves_are_compared_whole_row_by_row(tmp_path, small):
    c = json.loads(json.dumps(small.curves))
    assert check.compare(small, check.load_candidate(folder(tmp_path, "same", {"curves.json": c}))).status == "agree"
    c["passes"][3]["n"] += 1
    rep = check.compare(small, check.load_candidate(folder(tmp_path, "pass", {"curves.json": c})))
    assert rep.first.what == f"passes row 3 (pass {c['passes'][3]['pass']}): n differs"
    assert rep.first.context["during"] == f"the end of compression pass {c['passes'][3]['pass']}"
    c = json.loads(json.dumps(small.curves))
    c["compression"].append(dict(c["compression"][-1]))
    rep = check.compare(small, check.load_candidate(folder(tmp_path, "extra", {"curves.json": c})))
    assert "compression curve has 1 more rows than golden" in rep.first.what


# --------------------------------------- a candidate of another run (issue 13)
def test_a_candidate_of_another_scene_or_seed_says_so(tmp_path, paper20, capsys):
    other = tmp_path / "other-scene"
    golden.generate(suite.scene("random-4x4-s0"), other)
    code, out = exit_code_and_error(paper20.path, other, capsys)
    assert code == 2 and "4 x 4 (width x height)" in out.err and "10 x 10: a run of another scene" in out.err
    seed = tmp_path / "other-seed"
    golden.generate(suite.scene("paper-20").replace(seed=1), seed)
    code, out = exit_code_and_error(paper20.path, seed, capsys)
    assert code == 2 and "another PCG64 state" in out.err and "a run of another seed" in out.err
    # a tape alone cannot say which scene it ran, but its first draw says the stream is another one
    tape_only = tmp_path / "tape-only"
    tape_only.mkdir()
    shutil.copy(seed / "tape.jsonl", tape_only)
    rep = check.compare(paper20, check.load_candidate(tape_only))
    assert rep.first.index == 0 and "the very first draw, so the stream itself differs" in rep.first.what
    events_only = tmp_path / "events-only"
    events_only.mkdir()
    shutil.copy(seed / "events.jsonl", events_only)
    rep = check.compare(paper20, check.load_candidate(events_only))
    # an event log alone cannot say which seed it ran: the first removal differs, and the report says a seed could be why
    assert rep.first.index == 0 and "a run of another seed does this too" in rep.first.context["hint"]


def test_a_file_where_a_folder_belongs_says_what_it_is(tmp_path, paper20, capsys):
    f = tmp_path / "state.json"
    f.write_text(json.dumps(paper20.final.data))
    code, out = exit_code_and_error(paper20.path, f, capsys)
    assert code == 2 and "is a file, not a candidate folder" in out.err and "CANDIDATE/state.json" in out.err
    code, out = exit_code_and_error(f, paper20.path, capsys)
    assert code == 2 and "is a file, not a golden set folder" in out.err
    code, out = exit_code_and_error(paper20.path, tmp_path / "nowhere", capsys)
    assert code == 2 and "no such candidate folder" in out.err


def test_snapshot_files_may_use_short_step_names(tmp_path, paper20):
    snap = paper20.snapshots["i0004"].data
    cand = folder(tmp_path, "c", {"snapshots/i4.json": snap, "snapshots/notes.json": "{}"})
    rep = check.compare(paper20, check.load_candidate(cand))
    assert rep.status == "agree" and rep.compared == ["snapshot i0004"]
    assert any("notes.json is not named after a snapshot step" in n for n in rep.notes)
