"""A verdict points at the cause (issue 25).

- the earliest divergent record comes first: a draw is taken before the
  event that carries out its decision (tests/test_check_divergence.py);
- the seed hint appears only when nothing the candidate gives can tell the
  stream from the engine (an event log without a tape, parting at the first
  decision taken on a draw), never when its tape or state says the stream is
  golden's;
- triangles taken in another order get an order hint naming the rules
  that fix the order (R10, R11, R17);
- every report lists what was compared and what was not: a candidate of
  snapshots only, a bare state, a tape of ``b`` only, curves with the
  grading only each say what they leave out;
- the picture draws the candidate where its own log puts it, and its
  caption names only what is drawn;
- exact numbers are reduced fractions and states list their triangles in
  ascending id: a candidate writing ``"2/2"`` or descending ids is told so
  (exit 2), in exact mode; ``--tolerance`` reads any spelling of a number.
"""

import json
from fractions import Fraction

import pytest

from triclast import golden
from triclast.cli import main
from triclast.golden import check, suite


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


def events_of(g):
    return [dict(e) for e in g.events]


def tape_of(g):
    return [dict(r) for r in g.draws.rows]


def compare(g, cand):
    return check.compare(g, check.load_candidate(cand))


# ------------------------------------------------------------ the seed hint
def test_r14_the_seed_hint_appears_only_when_nothing_tells_the_stream_from_the_engine(tmp_path, paper20):
    g = paper20
    ev = events_of(g)
    assert ev[0]["k"] == "remove" and g.draws.rows[0]["event"] == 0
    ev[0]["id"] = next(t for t in g.start.triangles if t != ev[0]["id"])
    # the tape agrees: the stream is golden's, whatever the engine did with it
    rep = compare(g, folder(tmp_path, "with-tape", {"events.jsonl": lines(ev), "tape.jsonl": lines(tape_of(g))}))
    assert rep.first.where == "events" and rep.first.event == 0 and "hint" not in rep.first.context
    assert "seed" not in rep.text()
    # a state whose rng names golden's PCG64 start says the same
    rep = compare(g, folder(tmp_path, "with-state", {"events.jsonl": lines(ev), "state.json": g.final.data}))
    assert rep.first.where == "events" and "hint" not in rep.first.context
    # an event log alone: another seed would part here too, and the report says so
    rep = compare(g, folder(tmp_path, "alone", {"events.jsonl": lines(ev)}))
    assert "another seed" in rep.first.context["hint"] and "hint: " in rep.text()
    # later in the run, a divergence of an event log alone is the engine's: no seed hint
    ev = events_of(g)
    k = next(i for i, e in enumerate(ev) if e["k"] == "move" and i > 20)
    ev[k]["drop"] = golden.frac(Fraction(ev[k]["drop"]) * 2)
    rep = compare(g, folder(tmp_path, "later", {"events.jsonl": lines(ev)}))
    assert rep.first.event == k and "hint" not in rep.first.context


def test_r05_an_event_of_a_triangle_the_golden_run_does_not_hold_says_so(tmp_path, paper20):
    ev = events_of(paper20)
    ev[0]["id"] = 500
    rep = compare(paper20, folder(tmp_path, "c", {"events.jsonl": lines(ev), "tape.jsonl": lines(tape_of(paper20))}))
    assert "triangle 500, which does not exist" in rep.first.context["hint"] and "another scene" in rep.first.context["hint"]


# ------------------------------------------------------------- the order hint
def test_r11_triangles_taken_in_another_order_get_an_order_hint(tmp_path, paper20):
    ev = events_of(paper20)
    i = next(i for i in range(len(ev) - 1) if ev[i]["k"] == ev[i + 1]["k"] == "rest" and ev[i]["id"] != ev[i + 1]["id"])
    ev[i], ev[i + 1] = ev[i + 1], ev[i]
    rep = compare(paper20, folder(tmp_path, "swapped", {"events.jsonl": lines(ev)}))
    a, b = ev[i + 1]["id"], ev[i]["id"]
    assert rep.first.event == i and "id differs" in rep.first.what
    order = rep.first.context["order"]
    assert f"golden takes triangle {a} here and {b} later (golden event {i + 1})" in order and "R11" in order and "R10" in order
    assert "order: the same triangles in another order" in rep.text()
    # a plain wrong id (a triangle golden does not take next) gets none
    ev = events_of(paper20)
    ev[i]["id"] = 999
    rep = compare(paper20, folder(tmp_path, "wrong", {"events.jsonl": lines(ev)}))
    assert rep.first.event == i and "order" not in rep.first.context


def test_r04_children_in_another_order_get_an_order_hint(tmp_path, paper20):
    ev = events_of(paper20)
    k = next(i for i, e in enumerate(ev) if e["k"] == "split")
    a, b = ev[k]["vertices"]
    rule = "R4 gives A = (M, P, Q) the next free id, then B = (M, R, P), the right angle M first"
    # B written first: the first id's triangle is golden's B
    ev[k]["vertices"] = [b, a]
    rep = compare(paper20, folder(tmp_path, "swapped", {"events.jsonl": lines(ev)}))
    assert rep.first.event == k and "vertices differ" in rep.first.what
    assert rep.first.context["order"] == ("the same children in another order: the candidate's first child is golden's "
                                          f"B, its second golden's A; {rule}")
    # A with its vertices from Q: the same triangle, not R4's order
    ev[k]["vertices"] = [a[4:] + a[:4], b]
    rep = compare(paper20, folder(tmp_path, "turned", {"events.jsonl": lines(ev)}))
    assert rep.first.context["order"] == f"the same children, their vertices in another order; {rule}"
    # another midpoint: other triangles, no order hint
    ev[k]["vertices"] = [[golden.frac(Fraction(a[0]) + Fraction(1, 64)), *a[1:]], b]
    rep = compare(paper20, folder(tmp_path, "moved", {"events.jsonl": lines(ev)}))
    assert rep.first.event == k and "order" not in rep.first.context


def test_r11_draws_for_triangles_in_another_order_get_an_order_hint(tmp_path, paper20):
    rows = tape_of(paper20)
    j = next(j for j in range(len(rows) - 1) if rows[j]["purpose"] == rows[j + 1]["purpose"] == "diagonal"
             and rows[j]["subject"] != rows[j + 1]["subject"])
    # the stream is the same, the triangles take its numbers in another order
    rows[j]["subject"], rows[j + 1]["subject"] = rows[j + 1]["subject"], rows[j]["subject"]
    rep = compare(paper20, folder(tmp_path, "swapped", {"tape.jsonl": lines({"b": r["b"], "subject": r["subject"]} for r in rows)}))
    assert rep.first.where == "tape" and rep.first.index == j
    assert f"golden draws for triangle {rows[j + 1]['subject']} here" in rep.first.context["order"]
    assert "subject differs" in rep.first.what


def test_r11_a_draw_for_another_triangle_takes_the_order_its_event_log_shows(tmp_path, paper20):
    # the candidate settles the triangles in another order and its later draws follow its own geometry (no draw for
    # golden's triangle soon after): its event log shows the same triangles in another order, and the draw says so
    g = paper20
    rows, ev = tape_of(g), events_of(g)
    j = next(j for j, r in enumerate(rows) if r["purpose"] == "diagonal")
    e = rows[j]["event"]
    gid = ev[e]["id"]
    k = next(k for k in range(e + 1, len(ev)) if ev[k].get("id") not in (None, gid))
    cid = ev[k]["id"]
    assert all(x["k"] in ("move", "rest") for x in ev[e:k + 1]), "one settling"
    ev[e], ev[k] = ev[k], ev[e]
    rows[j]["subject"] = cid
    rep = compare(g, folder(tmp_path, "c", {"events.jsonl": lines(ev), "tape.jsonl": lines(rows[:j + 1])}))
    assert rep.first.where == "tape" and rep.first.index == j and "subject differs" in rep.first.what
    order = rep.first.context["order"]
    assert order.startswith("in the candidate's event log, the same triangles in another order")
    assert f"golden takes triangle {gid} here and {cid} later" in order and "R11" in order and order in rep.text()


def test_r11_r12_a_triangle_blocked_at_the_start_logged_by_the_candidate_gets_a_start_hint(tmp_path, paper20):
    # paper-20 starts from the solid array: every triangle is blocked at first, recorded without an event (R11, R12)
    ev = [{"k": "rest", "id": 0, "cons": [-1, -1, -1]}, *events_of(paper20)]
    rep = compare(paper20, folder(tmp_path, "c", {"events.jsonl": lines(ev)}))
    assert rep.first.event == 0 and rep.first.what == "expected a remove event, found a rest event"
    hint = rep.first.context["hint"]
    assert hint.startswith("golden logs no event of triangle 0 while it settles the start") and "R11" in hint
    assert hint.endswith("the candidate's rest says it was listed")
    # a move of it: the candidate found a way out where golden found none
    ev[0] = {"k": "move", "id": 0, "dir": "D", "drop": "1/1", "blocker": -1, "p": ["0/1", "0/1"]}
    rep = compare(paper20, folder(tmp_path, "moved", {"events.jsonl": lines(ev)}))
    assert rep.first.context["hint"].endswith("its blocking test finds a way out where golden's finds none (R7, R3)")
    assert "hint: golden logs no event of triangle 0" in rep.text()
    # a rest golden logs too, later in the run, is no start's: no such hint
    k = next(i for i, e in enumerate(paper20.events) if e["k"] == "rest")
    ev = events_of(paper20)
    ev.insert(k, dict(ev[k], id=next(e["id"] for e in ev[k + 1:] if e["k"] == "rest" and e["id"] != ev[k]["id"])))
    rep = compare(paper20, folder(tmp_path, "later", {"events.jsonl": lines(ev)}))
    assert rep.first.event == k and "settles the start" not in rep.first.context.get("hint", "")


def test_a_move_that_ends_on_the_floor_names_the_floor_and_no_vertices(tmp_path, paper20):
    ev = events_of(paper20)
    k = next(i for i, e in enumerate(ev) if e["k"] == "move" and e["blocker"] == -1)
    ev[k]["drop"] = golden.frac(Fraction(ev[k]["drop"]) / 2)
    text = compare(paper20, folder(tmp_path, "c", {"events.jsonl": lines(ev)})).text()
    assert "  blocker: floor" in text and "blocker vertices" not in text


@pytest.fixture(scope="module")
def rounding(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "rounding-removals"
    suite.generate("rounding-removals", out)
    return golden.load(out)


def test_r12_a_removal_at_the_float64_index_says_floor_u_n_rounded(tmp_path, rounding):
    g = rounding
    rows = tape_of(g)
    # the set is made of draws where float64 rounds u n up to the next integer
    j, r = next((j, r) for j, r in enumerate(rows) if r["purpose"] == "remove" and r["subject"] & (r["subject"] - 1))
    b, n = r["b"], r["subject"]
    k, fk = (b * n) >> 53, int(b * 2.0**-53 * n)
    assert fk == k + 1
    ids = sorted(t.id for t in g.state_at(r["event"]))
    rows[j]["outcome"] = ids[fk]
    rep = compare(g, folder(tmp_path, "float", {"tape.jsonl": lines(rows[: j + 1])}))
    assert rep.first.where == "tape" and rep.first.index == j and "outcome differs" in rep.first.what
    assert rep.first.context["hint"] == (
        f"the candidate removes the triangle at k = {fk}, floor(u n) computed in float64, where u n rounds up; "
        f"R12's k = (b n) >> 53 = {k}, exact, is triangle {ids[k]} (the k-th of the {n} ascending ids)")


def test_r12_a_removal_of_the_id_k_says_the_kth_of_the_ascending_ids(tmp_path, paper20):
    g = paper20
    rows = tape_of(g)
    def at(r):  # R12's k and the ascending ids it counts in
        return (r["b"] * r["subject"]) >> 53, sorted(t.id for t in g.state_at(r["event"]))

    j = next(j for j, r in enumerate(rows) if r["purpose"] == "remove" and (k := at(r)[0]) != at(r)[1][k] and k in at(r)[1])
    r = rows[j]
    k, ids = at(r)
    rows[j]["outcome"] = k
    rep = compare(g, folder(tmp_path, "byid", {"tape.jsonl": lines(rows[: j + 1])}))
    assert rep.first.index == j and rep.first.context["hint"] == (
        f"the candidate removes triangle {k}, the id k = {k}; R12 removes the k-th of the {r['subject']} ascending ids, "
        f"triangle {ids[k]}")


# ------------------------------------------------------------- the words
def test_an_event_kind_takes_its_article(tmp_path, paper20):
    ev = events_of(paper20)
    k = next(i for i, e in enumerate(ev) if e["k"] == "iteration")
    ev[k] = {"k": "add", "ids": [1000]}
    rep = compare(paper20, folder(tmp_path, "c", {"events.jsonl": lines(ev)}))
    assert rep.first.what == "expected an iteration event, found an add event"


# --------------------------------------------- what was compared, what was not
def test_a_whole_candidate_leaves_nothing_uncompared(paper20):
    rep = check.compare(paper20, check.load_candidate(paper20.path))
    assert rep.status == "agree" and rep.not_compared == []
    assert "not compared: nothing" in rep.text()


def test_snapshots_alone_say_everything_else_was_not_compared(tmp_path, paper20):
    steps = ["i0000", "i0001", "i0002", "i0004", "i0008"]
    cand = folder(tmp_path, "c", {f"snapshots/{s}.json": paper20.snapshots[s].data for s in steps})
    rep = compare(paper20, cand)
    assert rep.status == "agree" and rep.compared == [f"snapshot {s}" for s in steps]
    rest = sorted(set(paper20.snapshots) - set(steps))
    assert rep.not_compared[:4] == ["events (no events.jsonl)", "tape (no tape.jsonl)", "final state (no state.json)",
                                    "curves (no curves.json)"]
    assert f"snapshots {', '.join(rest)} (not given)" in rep.not_compared
    text = rep.text()
    assert text.splitlines()[0].startswith("triclast check (exact): AGREE; compared snapshot i0000")
    assert "not compared: events (no events.jsonl); tape (no tape.jsonl)" in text


def test_a_bare_state_says_its_bookkeeping_was_not_compared(tmp_path, paper20):
    rep = compare(paper20, folder(tmp_path, "c", {"state.json": {"triangles": paper20.final.data["triangles"]}}))
    assert rep.status == "agree"
    assert "final state next_id, constraints, unstable, rng.drawn (not in state.json)" in rep.not_compared
    assert "snapshots (no snapshots/)" in rep.not_compared


def test_a_tape_of_b_alone_says_its_other_keys_were_not_compared(tmp_path, paper20):
    rep = compare(paper20, folder(tmp_path, "c", {"tape.jsonl": lines({"b": r["b"]} for r in paper20.draws.rows)}))
    assert rep.status == "agree" and rep.compared == ["tape"]
    assert "draw keys purpose, subject, outcome, c, r (no candidate draw gives them)" in rep.not_compared


def test_curves_of_the_grading_alone_say_the_other_curves_were_not_compared(tmp_path, paper20):
    rep = compare(paper20, folder(tmp_path, "c", {"curves.json": {"grading": paper20.curves["grading"]}}))
    assert rep.status == "agree" and rep.compared == ["curves"]
    assert "curves initialisation, passes, compression (not in curves.json)" in rep.not_compared


def test_a_thin_event_log_names_the_kinds_and_keys_it_leaves_out(tmp_path, paper20):
    thin = [{"k": e["k"], "id": e["id"]} for e in paper20.events if e["k"] in ("move", "rest")]
    rep = compare(paper20, folder(tmp_path, "c", {"events.jsonl": lines(thin)}))
    assert rep.status == "agree"
    assert "events of kind remove, split, iteration, pass, level (the candidate logs none)" in rep.not_compared
    assert "event keys move dir, drop, blocker, p; rest cons (no candidate event gives them)" in rep.not_compared


def test_report_json_lists_what_was_not_compared(tmp_path, paper20, capsys):
    cand = folder(tmp_path, "c", {"tape.jsonl": lines({"b": r["b"]} for r in paper20.draws.rows)})
    assert main(["check", str(paper20.path), str(cand), "--out", str(tmp_path / "o"), "--no-picture"]) == 0
    rep = json.loads((tmp_path / "o" / "report.json").read_text())
    assert "events (no events.jsonl)" in rep["not_compared"] and "not compared: events" in capsys.readouterr().out


# ------------------------------------------------------------- the picture
def test_the_picture_draws_the_candidate_where_its_own_log_puts_it(tmp_path, paper20):
    g = paper20
    ev = events_of(g)
    k = next(i for i, e in enumerate(ev) if e["k"] == "move" and e["dir"] == "D")
    # the candidate logs the same drop but another position: the picture follows its p, not golden's position
    p = [golden.frac(Fraction(ev[k]["p"][0]) + Fraction(1, 2)), ev[k]["p"][1]]
    ev[k]["p"] = p
    cand = check.load_candidate(folder(tmp_path, "p", {"events.jsonl": lines(ev)}))
    rep = check.compare(g, cand)
    assert rep.first.event == k and "p differs" in rep.first.what
    ov = check.overlay(g, cand, rep)
    (mine,) = [xy for style, xy, _ in ov.outlines if style == "candidate"]
    assert tuple(mine[0]) == (float(Fraction(p[0])), float(Fraction(p[1])))
    assert "red dashed: where the candidate's move puts it (its logged p)" in ov.caption
    assert check.picture(g, cand, rep, tmp_path / "p.png").exists()
    # without p, the candidate's drop from golden's position, and the legend says so
    ev = [{key: v for key, v in e.items() if key not in ("p", "blocker")} for e in events_of(g)]
    ev[k]["drop"] = golden.frac(Fraction(ev[k]["drop"]) / 2)
    cand = check.load_candidate(folder(tmp_path, "drop", {"events.jsonl": lines(ev)}))
    rep = check.compare(g, cand)
    ov = check.overlay(g, cand, rep)
    ((label, xy),) = [(lab, xy) for style, xy, lab in ov.outlines if style == "candidate"]
    assert "from golden's position (its log gives no p)" in label and "its log gives no p" in ov.caption
    before = g.state_at(k)[ev[k]["id"]].vertices()[0]
    assert tuple(xy[0]) == (float(before[0]), float(before[1] - Fraction(ev[k]["drop"])))


def test_r04_the_picture_draws_the_candidates_children_where_its_split_puts_them(tmp_path, paper20):
    g = paper20
    ev = events_of(g)
    k = next(i for i, e in enumerate(ev) if e["k"] == "split")
    # the candidate's midpoint M off by 1/64 in x: both children carry it (their first vertex)
    vs = [list(v) for v in ev[k]["vertices"]]
    for v in vs:
        v[0] = golden.frac(Fraction(v[0]) + Fraction(1, 64))
    ev[k]["vertices"] = vs
    cand = check.load_candidate(folder(tmp_path, "c", {"events.jsonl": lines(ev)}))
    rep = check.compare(g, cand)
    assert rep.first.event == k and "vertices differ" in rep.first.what
    ov = check.overlay(g, cand, rep)
    mine = [xy for style, xy, _ in ov.outlines if style == "candidate"]
    gold = [xy for style, xy, _ in ov.outlines if style == "golden"]
    assert [[tuple(p) for p in xy] for xy in mine] == [[(float(Fraction(v[n])), float(Fraction(v[n + 1]))) for n in (0, 2, 4)]
                                                       for v in vs]
    assert len(gold) == 2 and mine[0][0][0] - gold[0][0][0] == 1 / 64
    assert "blue: golden's children" in ov.caption and "red dashed: the candidate's children" in ov.caption


def test_the_caption_names_only_what_is_drawn(tmp_path, paper20):
    g = paper20
    # a rest where golden moves: no candidate outline, no red dashes in the caption
    ev = events_of(g)
    k = next(i for i, e in enumerate(ev) if e["k"] == "move")
    ev[k] = {"k": "rest", "id": ev[k]["id"], "cons": [-1, -1, -1]}
    cand = check.load_candidate(folder(tmp_path, "rest", {"events.jsonl": lines(ev)}))
    ov = check.overlay(g, cand, check.compare(g, cand))
    assert not any(style.startswith("candidate") for style, _, _ in ov.outlines) and "red dashed" not in ov.caption
    assert "blue: where golden's move puts it" in ov.caption
    # a draw: no candidate geometry either
    rows = tape_of(g)
    rows[3]["b"] ^= 1
    cand = check.load_candidate(folder(tmp_path, "tape", {"tape.jsonl": lines(rows)}))
    ov = check.overlay(g, cand, check.compare(g, cand))
    assert not any(style.startswith("candidate") for style, _, _ in ov.outlines) and "red" not in ov.caption
    # a state: the candidate's triangles are drawn, and said to be
    d = json.loads(json.dumps(g.final.data))
    d["triangles"][5][3] = golden.frac(Fraction(d["triangles"][5][3]) + 1)
    d.pop("sha256")
    cand = check.load_candidate(folder(tmp_path, "state", {"state.json": d}))
    ov = check.overlay(g, cand, check.compare(g, cand))
    assert any(style == "candidate" for style, _, _ in ov.outlines) and "red dashed: the candidate's triangles" in ov.caption


# ------------------------------------------------- what an exact number is
def test_r20_an_unreduced_fraction_is_refused_in_exact_mode(tmp_path, paper20, capsys):
    d = json.loads(json.dumps(paper20.final.data))
    d.pop("sha256")
    row = next(r for r in d["triangles"] if r[3] == "1/1")
    row[3] = "2/2"
    cand = folder(tmp_path, "c", {"state.json": d})
    code = main(["check", str(paper20.path), str(cand), "--out", str(tmp_path / "o"), "--no-picture"])
    err = capsys.readouterr().err
    assert code == 2 and f"triangle {row[0]}: '2/2' is not reduced; write '1/1'" in err
    # --tolerance reads the value
    assert main(["check", str(paper20.path), str(cand), "--out", str(tmp_path / "o"), "--no-picture", "--tolerance", "0"]) == 0
    capsys.readouterr()
    ev = events_of(paper20)
    k = next(i for i, e in enumerate(ev) if e["k"] == "move" and e["drop"] == "1/1")
    ev[k]["drop"] = "4/4"
    cand = folder(tmp_path, "e", {"events.jsonl": lines(ev)})
    code = main(["check", str(paper20.path), str(cand), "--out", str(tmp_path / "o2"), "--no-picture"])
    assert code == 2 and f"event {k} drop: '4/4' is not reduced" in capsys.readouterr().err


def test_r20_a_state_listed_in_descending_id_is_refused(tmp_path, paper20, capsys):
    d = json.loads(json.dumps(paper20.final.data))
    d["triangles"].reverse()
    d.pop("sha256")
    cand = folder(tmp_path, "c", {"state.json": d})
    for extra in ((), ("--tolerance", "0")):
        code = main(["check", str(paper20.path), str(cand), "--out", str(tmp_path / "o"), "--no-picture", *extra])
        assert code == 2 and "triangles must be listed in ascending id (R20's order)" in capsys.readouterr().err
