"""triclast check: an identical or tape-driven candidate agrees; deliberately defective engines are caught at the right event.

The defective engines are triclast with one rule broken, built here in the
test (never in the library):

- R7 with an epsilon in the blocking test: a triangle that could fall at
  most 1/2 (or 1/8) is taken as blocked;
- R16 with the wrong effective coordination: C_eff = C for C = 2 (instead
  of 10), so loosely held triangles break far too easily.
"""

import json
import shutil
from fractions import Fraction

import pytest

import triclast.effects.weibull as weibull_module
from triclast import golden
from triclast.cli import main
from triclast.errors import StateFormatError
from triclast.golden import check, suite
from triclast.kernel.exact import ExactKernel


class EpsilonKernel(ExactKernel):
    """R7 broken: a fall of at most eps onto another triangle counts as blocked."""

    def __init__(self, eps=Fraction(1, 2)):
        super().__init__()
        self.eps = eps

    def first_contact(self, state, t, d, cands):
        drop2, blocker = super().first_contact(state, t, d, cands)
        if drop2 is not None and 0 < drop2 <= 2 * self.eps * state.one:
            return 0, blocker
        return drop2, blocker


def engine(scene, kernel=None, stream=None):
    """The scene's simulation, its geometry in *kernel* (a defective one), events and tape on."""
    return scene.build_simulation(stream=stream, kernel=kernel, events=True, tape=True)


def candidate(tmp_path, scene, sim, name="cand", keep=("events.jsonl", "tape.jsonl", "state.json", "snapshots", "curves.json")):
    """Record *sim* as a candidate folder holding only *keep*."""
    full = tmp_path / f"{name}-full"
    golden.generate(scene, full, sim=sim, verify=False)
    out = tmp_path / name
    out.mkdir()
    for k in keep:
        src = full / k
        (shutil.copytree if src.is_dir() else shutil.copy)(src, out / k)
    return out


def first_difference(gevents, cevents):
    """Index (in golden's log) of the first differing event, by plain comparison of the common keys."""
    for i, (a, b) in enumerate(zip(gevents, cevents)):
        if a["k"] != b["k"] or any(a.get(k) != v for k, v in b.items()):
            return i
    return min(len(gevents), len(cevents))


@pytest.fixture(scope="module")
def wrap(tmp_path_factory):
    sc = suite.scene("wrap-around")
    out = tmp_path_factory.mktemp("g") / "wrap"
    golden.generate(sc, out)
    return sc, golden.load(out)


@pytest.fixture(scope="module")
def cascade(tmp_path_factory):
    sc = suite.scene("fragment-cascade")
    out = tmp_path_factory.mktemp("g") / "cascade"
    golden.generate(sc, out)
    return sc, golden.load(out)


def test_identical_candidate_agrees(tmp_path, cascade, capsys):
    sc, g = cascade
    assert main(["check", str(g.path), str(g.path), "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    assert "AGREE" in out and "events, tape" in out
    rep = json.loads((tmp_path / "o" / "report.json").read_text())
    assert rep["status"] == "agree" and rep["first"] is None and not (tmp_path / "o" / "divergence.png").exists()


def test_r14_a_candidate_driven_by_the_tape_follows_the_run(tmp_path, cascade):
    sc, g = cascade
    sim = engine(sc, stream=g.replay_stream())
    cand = candidate(tmp_path, sc, sim)
    rep = check.compare(g, check.load_candidate(cand))
    assert rep.status == "agree", rep.text()
    assert sim.stream.drawn == len(g.draws)
    assert {"events", "tape", "final state", "curves"} <= set(rep.compared)


def test_r07_epsilon_in_the_blocking_test_is_caught_at_the_first_wrong_event(tmp_path, wrap, capsys):
    sc, g = wrap
    sim = engine(sc, kernel=EpsilonKernel())
    cand = candidate(tmp_path, sc, sim, keep=("events.jsonl", "state.json", "snapshots", "curves.json"))
    cevents = [json.loads(line) for line in (cand / "events.jsonl").read_text().splitlines()]
    want = first_difference(g.events, cevents)
    # the golden event there is a fall of at most 1/2, which the defect refuses
    assert g.events[want]["k"] == "move" and Fraction(g.events[want]["drop"]) <= Fraction(1, 2)
    code = main(["check", str(g.path), str(cand), "--out", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert code == 1
    rep = json.loads((tmp_path / "o" / "report.json").read_text())
    first = rep["first"]
    assert first["where"] == "events" and first["event"] == want and first["index"] == want
    assert first["triangle"] == g.events[want]["id"]
    assert first["expected"]["drop"] == g.events[want]["drop"] and first["found"] == cevents[want]
    # context: the blocker triclast found, the triangle's exact vertices before the event
    assert first["context"]["blocker"] == g.events[want]["blocker"]
    before = g.state_at(want)[g.events[want]["id"]].vertices()
    assert first["context"]["before"]["P"] == [golden.frac(before[0][0]), golden.frac(before[0][1])]
    assert f"golden event {want}" in out and "expected:" in out and "found:" in out
    png = tmp_path / "o" / "divergence.png"
    assert png.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_draw_a_decision_takes_is_reported_before_the_event_it_decides(tmp_path, wrap):
    """A draw with ``event`` E is taken before event E: when both differ at E, the draw is the first divergence."""
    sc, g = wrap
    cand = candidate(tmp_path, sc, engine(sc, kernel=EpsilonKernel()))
    rep = check.compare(g, check.load_candidate(cand))
    tape, events = (next(d for d in rep.divergences if d.where == w) for w in ("tape", "events"))
    assert tape.event == events.event and rep.first is tape, rep.text()
    # the refused fall is a diagonal one: golden's draw moved the triangle, the candidate's moved nothing
    assert g.draws.rows[tape.index]["event"] == events.event and "outcome differs" in tape.what
    text = rep.text()
    assert text.index("first divergence: tape") < text.index(f"also: events differs at golden event {events.event}")


def test_r07_defect_in_a_random_sample_found_from_the_final_state_alone(tmp_path, cascade):
    sc, g = cascade
    cand = candidate(tmp_path, sc, engine(sc, kernel=EpsilonKernel(Fraction(1, 8))), keep=("state.json",))
    rep = check.compare(g, check.load_candidate(cand))
    assert rep.status == "diverge" and rep.first.where == "final state" and rep.compared == ["final state"]
    assert rep.first.triangle is not None
    check.picture(g, check.load_candidate(cand), rep, tmp_path / "final.png")
    assert (tmp_path / "final.png").exists()


def test_r16_wrong_effective_coordination_is_caught_at_the_fracture_draw(tmp_path, cascade, monkeypatch):
    sc, g = cascade
    real = weibull_module.failure_probability

    def wrong(s, c, r, m, a, s0=1.0):
        return real(s, 3 if c == 2 else c, r, m, a, s0)

    monkeypatch.setattr(weibull_module, "failure_probability", wrong)
    cand = candidate(tmp_path, sc, engine(sc))
    monkeypatch.undo()
    # the first fracture decision the defect changes: a triangle of C = 2 that golden kept
    want = next(r for r in g.draws.rows if r["purpose"] == "fracture" and r.get("c") == 2 and "pf" in r
                and r["u"] < real(next(p["stress"] for p in g.curves["passes"] if p["pass"] == _pass_of(g, r)), 3, r["r"], 3.0, 3.0))
    rep = check.compare(g, check.load_candidate(cand))
    assert rep.status == "diverge"
    assert rep.first.where == "tape" and rep.first.index == want["i"] and rep.first.triangle == want["subject"]
    assert rep.first.expected["outcome"] is False and rep.first.found["outcome"] is True
    assert "compression pass" in rep.first.context["during"]


def _pass_of(g, draw):
    for p, begin, _end in g.pass_bounds():
        if begin == draw["event"]:
            return p
    raise AssertionError("draw outside every pass")


def test_near_tie_is_reported_not_counted(tmp_path, cascade):
    sc, g = cascade
    # make one later-pass decision a near-tie in the golden tape: Pf within 1e-13 of u
    rows = [dict(r) for r in g.draws.rows]
    k = next(i for i, r in enumerate(rows) if "pf" in r and not r["outcome"])
    rows[k]["pf"] = rows[k]["u"] - 1e-13
    g.draws = golden.Draws(rows)
    cand = tmp_path / "c"
    cand.mkdir()
    flipped = [dict(r) for r in rows]
    flipped[k]["outcome"] = True
    (cand / "tape.jsonl").write_text("".join(json.dumps(r) + "\n" for r in flipped))
    rep = check.compare(g, check.load_candidate(cand))
    assert rep.status == "near-tie" and rep.exit_code == 0
    assert rep.near_tie["draw"] == rows[k]["i"] and "near-tie" in rep.text()


def test_tolerance_mode_accepts_small_float_errors_and_catches_decisions(tmp_path, cascade):
    sc, g = cascade
    cand = tmp_path / "c"
    (cand / "snapshots").mkdir(parents=True)
    # a float engine: every vertex off by 2**-40, drops off by 2**-45
    for snap, rel in [(g.final, "state.json")] + [(s, f"snapshots/{n}.json") for n, s in g.snapshots.items()]:
        d = dict(snap.data)
        d["triangles"] = [row[:2] + [float(Fraction(v) + Fraction(1, 2**40)) for v in row[2:]] for row in d["triangles"]]
        (cand / rel).write_text(json.dumps(d))
    events = [dict(e) for e in g.events]
    for e in events:
        if e["k"] == "move":
            e["drop"] = float(Fraction(e["drop"]) - Fraction(1, 2**45))
    (cand / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    with pytest.raises(StateFormatError, match="rounded; write exact numbers"):
        check.load_candidate(cand)  # exact mode refuses rounded numbers outright
    rep = check.compare(g, check.load_candidate(cand, lenient=True), tolerance=1e-9)
    assert rep.status == "agree", rep.text()
    assert rep.deviations["coordinates"] == pytest.approx(2.0**-40) and rep.deviations["drop"] == pytest.approx(2.0**-45)
    # the same numbers are a divergence without tolerance
    rep = check.compare(g, check.load_candidate(cand, lenient=True))
    assert rep.status == "diverge" and rep.first.decision is False
    # a decision differs: one diagonal goes the other way
    i = next(k for k, e in enumerate(events) if e["k"] == "move" and e["dir"] == "L")
    events[i]["dir"] = "R"
    (cand / "events.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    rep = check.compare(g, check.load_candidate(cand, lenient=True), tolerance=1e-9)
    assert rep.status == "diverge" and rep.first.where == "events" and rep.first.event == i and rep.first.decision


def test_bad_candidate_files_are_exit_2(tmp_path, wrap, capsys):
    sc, g = wrap
    cases = {
        "empty": {},
        "truncated-state": {"state.json": g.final.data and json.dumps(g.final.data)[:80]},
        "wrong-version": {"state.json": json.dumps({**g.final.data, "version": 7})},
        "missing-triangles": {"state.json": json.dumps({k: v for k, v in g.final.data.items() if k != "triangles"})},
        "event-missing-key": {"events.jsonl": json.dumps({"k": "move", "dir": "L"}) + "\n"},
        "event-bad-value": {"events.jsonl": json.dumps({"k": "pass", "pass": 1, "stress": "high"}) + "\n"},
        "tape-bad-b": {"tape.jsonl": json.dumps({"i": 0, "b": -4, "purpose": "diagonal"}) + "\n"},
    }
    expect = {
        "empty": "holds none of",
        "truncated-state": "not valid JSON",
        "wrong-version": "state format version 7 is not supported",
        "missing-triangles": "missing key 'triangles'",
        "event-missing-key": "missing key 'id'",
        "event-bad-value": "stress must be a number",
        "tape-bad-b": "b must be an integer",
    }
    for name, files in cases.items():
        d = tmp_path / name
        d.mkdir()
        for rel, text in files.items():
            (d / rel).write_text(text)
        assert main(["check", str(g.path), str(d), "--out", str(tmp_path / "o")]) == 2, name
        err = capsys.readouterr().err
        assert expect[name] in err and err.startswith("triclast: error:"), (name, err)
