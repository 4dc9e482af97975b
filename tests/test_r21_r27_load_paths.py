"""R21-R27: the load-paths stress rule (docs/model.md), on hand-built structures and real runs.

Every hand-built case runs in each kernel of the ``kernel`` fixture (exact,
and Shapely certified against it, sweeping by its float filter and by
GEOS), and the loads are
compared with what the rule gives by hand, exactly.
"""

from fractions import Fraction as F

import pytest

from triclast.effects import Falling, Fracture
from triclast.effects.loads import LoadPaths
from triclast.effects.weibull import first_stress
from triclast.errors import SceneError
from triclast.io import state_hash
from triclast.rng import Stream
from triclast.scene import Scene, build_hand_made
from triclast.simulation import Simulation
from triclast.state import FLOOR, State


def square(x, y, a=1, pattern="/"):
    """The two halves of the square [x, x+a] x [y, y+a] (R5's split), lower first."""
    x, y, a = F(x), F(y), F(a)
    if pattern == "/":
        return [((x + a, y), (x + a, y + a), (x, y)), ((x, y + a), (x, y), (x + a, y + a))]
    return [((x, y), (x + a, y), (x, y + a)), ((x + a, y + a), (x, y + a), (x + a, y))]


def quartered(x, y, a=1):
    """The square split along both diagonals: bottom roof, top 'v', left and right (legs a / sqrt 2)."""
    x, y, a = F(x), F(y), F(a)
    c = (x + a / 2, y + a / 2)
    return [(c, (x, y), (x + a, y)), (c, (x + a, y + a), (x, y + a)), (c, (x, y + a), (x, y)), (c, (x + a, y), (x + a, y + a))]


def shifted(tris, dx):
    return [tuple((p[0] + dx, p[1]) for p in t) for t in tris]


def column(x0=0):
    """A column of width 1 and height 4 standing on the floor: '/', '\\', quartered, '/' squares."""
    tris = square(0, 0) + square(0, 1, pattern="\\") + quartered(0, 2) + square(0, 3)
    return shifted(tris, F(x0))


def loads_of(state):
    lp = LoadPaths(state)
    lp.update()
    return lp


def check_balance(lp, state):
    """Conservation (R25): what enters at the top reaches the floor or hangs, exactly; W is all accounted for."""
    assert lp.balance() == 0
    assert sum(lp.exposed.values(), F(0)) + lp.floor_exposed == state.W
    # and every triangle carries exactly what enters it (the linear system of R25)
    into = {tid: lp.exposed.get(tid, F(0)) for tid in lp.load}
    for tid, shares in lp.shares.items():
        assert sum((q for _, q in shares), F(0)) in (0, 1)
        for bid, q in shares:
            if bid != FLOOR:
                into[bid] += q * lp.load[tid]
    assert into == lp.load


# ----------------------------------------------------------------- R26: the solid array feels sigma
@pytest.mark.parametrize("nx, ny, pattern", [(3, 2, "/"), (10, 10, "/"), (4, 5, "\\"), (2, 1, "\\")])
def test_r26_solid_array_every_triangle_feels_the_macroscopic_stress(nx, ny, pattern, kernel):
    st = State.solid(nx, ny, pattern, kernel=kernel)
    lp = loads_of(st)
    assert set(lp.factors.values()) == {1.0}
    assert all(lp.stress_factor(tid) == 1 for tid in st.tris)
    assert lp.to_floor == nx and lp.hanging == 0
    check_balance(lp, st)


def test_r26_solid_array_first_pass_is_the_fair_shares():
    # same draws, same stress, same triangle: the local stress of every triangle is s itself, bit for bit
    out = []
    for rule in ("fair-share", "load-paths"):
        fr = Fracture(m=3, a=3, stress_rule=rule, max_passes=3)
        sim = Simulation(State.solid(5, 4), seed=11, effects=[fr])
        sim.compress(passes=1)
        out.append((fr.history[0]["stress"], fr.fractured))
    assert out[0] == out[1]


# ------------------------------------------------------------------- a column carries sigma throughout
def test_r22_r26_column_every_triangle_carries_sigma(kernel):
    st = build_hand_made(3, 5, column()).copy(kernel)
    lp = loads_of(st)
    assert len(st) == 10
    assert all(lp.stress_factor(tid) == 1 for tid in st.tris), {t: lp.stress_factor(t) for t in st.tris}
    # the quartered square's top 'v' passes half to each side piece (extents 1/2 each); the roof gets both
    v, left, right, roof = 5, 6, 7, 4
    assert dict(lp.shares[v]) == {left: F(1, 2), right: F(1, 2)}
    assert lp.load[left] == lp.load[right] == F(1, 2) and lp.load[roof] == 1
    # corners bear nothing: the side pieces' lowest corners touch the square below, their diagonals the roof
    assert lp.rests_on[left] == [(2, 0), (3, 0), (roof, F(1, 2))] and lp.shares[left] == [(roof, 1)]
    assert lp.rests_on[right] == [(3, 0), (roof, F(1, 2))] and lp.shares[right] == [(roof, 1)]
    assert lp.floor_exposed == 2 and lp.to_floor == 1
    check_balance(lp, st)


def test_r24_wrap_around_column_across_the_seam(kernel):
    # the column of [5/2, 7/2] in a sample of width 3: half of it is stored on the other side of the seam (R3)
    st = build_hand_made(3, 5, column(F(5, 2))).copy(kernel)
    assert min(t.s[0] for t in st) < 0 or max(t.s[1] for t in st) > st.Wsc
    stored = {t.id: t.c[0] for t in st}
    assert len({v < st.Wsc // 2 for v in stored.values()}) == 2          # triangles on both sides of the seam
    lp = loads_of(st)
    assert all(lp.stress_factor(tid) == 1 for tid in st.tris)
    assert lp.exposed == {9: 1} and lp.floor_exposed == 2 and lp.to_floor == 1
    check_balance(lp, st)
    # the same loads as the column away from the seam, triangle by triangle
    assert lp.load == loads_of(build_hand_made(3, 5, column())).load


def test_r24_a_small_piece_low_on_a_slope_is_exposed_above_the_higher_block(kernel):
    # the block's top (its diagonal) is higher than the piece's at no x the piece covers, though its peak is
    block = ((F(1), F(0)), (F(1), F(1)), (F(0), F(0)))
    piece = ((F(0), F(1, 2)), (F(0), F(0)), (F(1, 2), F(1, 2)))
    st = build_hand_made(3, 2, [block, piece]).copy(kernel)
    lp = loads_of(st)
    assert lp.exposed == {0: F(1, 2), 1: F(1, 2)} and lp.floor_exposed == 2
    assert lp.rests_on[1] == [(FLOOR, 0), (0, F(1, 2))] and lp.load[0] == 1 and lp.to_floor == 1
    check_balance(lp, st)


def brute_exposure(state):
    """R24 by brute force: each image's x-range in [0, W) minus the x-ranges of every image lying above it."""
    from triclast.kernel.support import lies_above

    wsc = state.Wsc
    imgs = [(t, k * wsc) for t in state for k in (-1, 0, 1)]
    out = {}
    for t, ox in imgs:
        a, b = max(t.s[0] + ox, 0), min(t.s[1] + ox, wsc)
        if b <= a:
            continue
        cover = []
        for u, uo in imgs:
            if u is t:
                continue
            lo, hi = max(a, u.s[0] + uo), min(b, u.s[1] + uo)
            if hi > lo and lies_above(t.s, u.s, uo - ox):
                cover.append((lo, hi))
        cover.sort()
        free, x = 0, a
        for lo, hi in cover:
            if lo > x:
                free += lo - x
            x = max(x, hi)
        free += max(0, b - x)
        if free:
            out[t.id] = out.get(t.id, 0) + F(free, state.one)
    return out


# ------------------------------------------------------------------------- R26: a cave's debris
def cave():
    """Two pillars of width 1/4 carry a unit block over a cave 1/2 wide; a fragment lies on the cave floor.

    Ids: 0-7 the left pillar ("/" squares of 1/4), 8-15 the right one ("\\"
    squares, so that each pillar's upper halves would slide away from the
    cave), 16-17 the block (its bottom edge on both pillar tops), 18 the
    debris, on the floor against the left pillar's vertical face, under the
    block, and 19-22 a wall of two unit squares over [1, 2] that holds the
    pillars and the block in place across the seam (W = 2).  Everything
    rests: the falling effect moves nothing.
    """
    q = F(1, 4)
    tris = []
    for x, pattern in ((0, "/"), (3 * q, "\\")):
        for j in range(4):
            tris += square(x, j * q, q, pattern)
    tris += square(0, 1)
    tris += [((F(1, 2), 0), (F(1, 2), q), (q, 0))]
    tris += square(1, 0) + square(1, 1)
    return tris


def test_the_cave_is_at_rest():
    st = build_hand_made(2, 3, cave())
    sim = Simulation(st, seed=0, effects=[Falling()], events=True)
    before = state_hash(st)
    sim.initialise(0)
    assert state_hash(sim.state) == before and not [e for e in sim.events if e[0] == "move"]


def test_r23_r26_debris_in_a_cave_carries_nothing(kernel):
    st = build_hand_made(2, 3, cave()).copy(kernel)
    lp = loads_of(st)
    debris, block = 18, 16
    assert lp.load[debris] == 0 and lp.factors[debris] == 0.0
    assert lp.rests_on[debris] == [(FLOOR, F(1, 4))]                 # it rests on the floor only: the face is vertical
    assert dict(lp.shares[block]) == {7: F(1, 2), 15: F(1, 2)}       # the block on the two pillar tops, 1/4 each
    assert lp.load[7] == lp.load[15] == F(1, 2)
    assert all(lp.stress_factor(t) == 2 for t in range(16))         # pillars of width 1/4 carrying half the block each
    assert all(lp.stress_factor(t) == 1 for t in (16, 17, 19, 20, 21, 22))
    check_balance(lp, st)


def test_r26_a_triangle_carrying_no_load_never_fractures():
    # fracture only (nothing moves): the ramp climbs for 200 passes; the debris never breaks under load paths,
    # and breaks under the fair share, where it feels the macroscopic stress like every other triangle
    broke = {}
    for rule in ("load-paths", "fair-share"):
        st = build_hand_made(2, 3, cave())
        fr = Fracture(m=3, a=3, stress_rule=rule, max_passes=200)
        sim = Simulation(st, seed=5, effects=[fr], tape=True)
        seen = set()
        for _ in range(200):
            sim.compress(passes=1)
            seen.update(fr.fractured)
            if rule == "load-paths":
                assert fr.loads.load.get(18, F(0)) == 0 if 18 in st else True
        broke[rule] = 18 in seen
    assert broke == {"load-paths": False, "fair-share": True}


def test_r26_zero_load_draws_are_still_taken():
    # R17's draws are unchanged: one per triangle in ascending id, loaded or not
    st = build_hand_made(2, 3, cave())
    fr = Fracture(m=3, a=3, stress_rule="load-paths", max_passes=2)
    sim = Simulation(st, seed=5, effects=[fr], tape=True)
    sim.compress(passes=1)
    rows = [r for r in sim.stream.tape if r[2] == "fracture"]
    assert [r[3] for r in rows] == list(range(23))
    assert rows[18][5]["f"] == 0.0 and rows[18][5]["s"] == float("inf")


# --------------------------------------------------------------------- R23: corners and shares
def test_r23_block_on_two_apexes_splits_its_load_equally(kernel):
    # two roofs of base 1/2 side by side; a unit block's bottom edge lies on their two apexes only
    h = F(1, 4)
    roofs = [((x + h, h), (x, 0), (x + 2 * h, 0)) for x in (F(0), F(1, 2))]
    block = ((F(1), h), (F(1), h + 1), (F(0), h))
    st = build_hand_made(4, 3, roofs + [block]).copy(kernel)
    lp = loads_of(st)
    assert lp.rests_on[2] == [(0, 0), (1, 0)]
    assert lp.shares[2] == [(0, F(1, 2)), (1, F(1, 2))]
    assert lp.load[0] == lp.load[1] == F(1, 2) and lp.stress_factor(0) == 1
    check_balance(lp, st)


def test_r23_positive_extent_takes_all_corner_gets_nothing(kernel):
    # the upper half of a unit square rests on its lower half (diagonal, extent 1) and on the floor at a corner
    st = build_hand_made(3, 2, square(0, 0)).copy(kernel)
    lp = loads_of(st)
    assert lp.rests_on[1] == [(FLOOR, 0), (0, 1)]
    assert lp.shares[1] == [(0, 1)]
    assert lp.load[0] == 1 and lp.to_floor == 1


def test_r23_a_triangle_resting_on_nothing_keeps_its_load():
    # a hand-made triangle in mid-air (no falling effect to drop it): exposed, it carries its width and passes nothing
    st = build_hand_made(3, 3, [(p, q, r) for p, q, r in [((1, 1), (1, 2), (0, 1))]])
    lp = loads_of(st)
    assert lp.rests_on[0] == [] and lp.shares[0] == [] and lp.hanging == 1 and lp.to_floor == 0
    check_balance(lp, st)


# ------------------------------------------------------------------------------- R25: self-weight
def test_r25_self_weight_reaches_the_floor_exactly(kernel):
    st = build_hand_made(3, 5, column()).copy(kernel)
    lp = LoadPaths(st, unit_weight=0.5)
    lp.update()
    assert lp.weight_load is not None
    total = sum((t.area for t in st), F(0))
    assert lp.weight_to_floor == total == 4
    # the bottom triangle carries the whole column's weight and its own width of top load
    assert lp.weight_load[0] == 4 - F(1, 2) + F(1, 2)
    assert lp.weight_terms[9] == 0.5 * float(F(1, 2))      # the top triangle carries only its own half square
    check_balance(lp, st)


# ------------------------------------------------------------------------- real runs, every pass
def run(rule="load-paths", kernel=None, passes=40, seed=3, **kw):
    sc = Scene.from_dict({"sample": {"nx": 6, "ny": 6}, "run": {"iterations": 150, "seed": seed},
                          "fracture": {"stress": rule, "passes": passes, **kw}})
    sim = sc.build_simulation(kernel=kernel)
    sim.initialise(sc.iterations)
    return sim


def test_r25_conservation_and_incremental_equal_full_at_every_pass():
    sim = run()
    fr = sim.effect("fracture")
    mine = LoadPaths(sim.state)           # incremental, between passes, against a fresh one each time
    for k in range(40):
        sim.compress(passes=1)
        # R26: what broke carried load at the pass start; a triangle carrying none never does
        assert all(fr.loads.factors[t] > 0 for t in fr.fractured)
        mine.update()
        if k % 8 == 0:
            assert mine.exposed == brute_exposure(sim.state)
        full = LoadPaths(sim.state, incremental=False)
        full.update()
        assert mine.rests_on == full.rests_on and mine.load == full.load and mine.exposed == full.exposed
        assert mine.to_floor + mine.hanging == sum(mine.exposed.values(), F(0))
        assert mine.hanging == 0                                      # falling is on: everything rests
        assert mine.to_floor + mine.floor_exposed == sim.state.W
    assert fr.loads is not None and mine.saved > mine.computed          # the incremental graph saves work


def test_load_paths_run_is_the_same_in_the_shapely_kernel():
    from triclast.kernel.shapely_kernel import LOAD_KINDS, ShapelyKernel

    k = ShapelyKernel()
    a, b = run(passes=25), run(passes=25, kernel=k)
    a.compress()
    b.compress()
    assert state_hash(a.state.exact()) == state_hash(b.state.exact())
    assert a.effect("fracture").loads.load == b.effect("fracture").loads.load
    assert k.decisions["load"] > 0 and not any(k.fallbacks[kind] for kind in LOAD_KINDS)


def test_load_paths_run_is_the_same_in_the_rational_kernel():
    from triclast.kernel.modes import RationalKernel

    a, b = run(passes=10), run(passes=10, kernel=RationalKernel())
    a.compress()
    b.compress()
    assert state_hash(a.state.exact()) == state_hash(b.state.exact())
    assert a.effect("fracture").loads.load == b.effect("fracture").loads.load


def test_r21_fair_share_is_untouched_by_the_option():
    # naming the default changes nothing: same run, same hash
    a, b = run("fair-share", passes=20), run(passes=20)
    sc = Scene.from_dict({"sample": {"nx": 6, "ny": 6}, "run": {"iterations": 150, "seed": 3}, "fracture": {"passes": 20}})
    c = sc.build_simulation()
    c.initialise(sc.iterations)
    for s in (a, b, c):
        s.compress()
    assert state_hash(a.state) == state_hash(c.state) != state_hash(b.state)
    assert a.effect("fracture").loads is None                         # nothing computed for the fair share


@pytest.mark.parametrize("seed", range(6))
def test_r27_first_pass_picks_the_smallest_macroscopic_stress(seed):
    # the cave's pillars carry half the block each over a width of 1/4 (f = 2): they tend to break first
    st = build_hand_made(2, 3, cave())
    fr = Fracture(m=3, a=3, stress_rule="load-paths", max_passes=1)
    sim = Simulation(st, seed=seed, effects=[fr])
    copy = Stream(seed)
    lp = loads_of(st)
    coord = fr.update_coordination()
    best = fair = None
    for tid, t in st.tris.items():
        u = copy.uniform("fracture", tid)
        f = lp.factors[tid]
        need = first_stress(u, coord[tid], t.r, 3.0, 3.0)
        s = need / f if f else float("inf")
        if best is None or s < best[0]:
            best = (s, tid)
        if fair is None or need < fair[0]:
            fair = (need, tid)
    sim.compress(passes=1)
    assert (fr.history[0]["stress"], fr.fractured) == (best[0], [best[1]])
    assert best != fair or lp.factors[best[1]] == 1.0


def test_the_loose_sample_is_all_columns():
    # R12's loose sample keeps every triangle on the unit lattice, so each rests on one whole edge: the load
    # paths are columns and every triangle feels sigma until fragments appear (the first passes are the fair share's)
    sc = Scene.from_dict({"run": {"iterations": 300, "seed": 1}})
    sim = sc.build_simulation()
    sim.initialise(sc.iterations)
    lp = loads_of(sim.state)
    assert set(lp.factors.values()) == {1.0}
    assert {len(sh) for sh in lp.shares.values()} == {1}


# ----------------------------------------------------------------------------------- the scene
@pytest.mark.parametrize("fracture, message", [
    ({"stress": "fair"}, "fracture.stress must be 'fair-share' or 'load-paths'"),
    ({"unit_weight": 0.5}, "needs fracture.stress = 'load-paths'"),
    ({"stress": "load-paths", "unit_weight": -1}, "fracture.unit_weight must be finite and >= 0"),
    ({"stress": 3}, "fracture.stress must be"),
])
def test_r21_scene_refuses_bad_stress_rules(fracture, message):
    with pytest.raises(SceneError, match=message):
        Scene.from_dict({"fracture": fracture})


def test_r21_default_scene_writes_no_stress_key():
    # the fair-share golden files stay byte-identical: a scene that names no rule writes none
    assert "stress" not in Scene().to_dict()["fracture"]
    assert Scene.from_dict({"fracture": {"stress": "load-paths"}}).to_dict()["fracture"]["stress"] == "load-paths"


def test_falling_keeps_everything_resting_so_nothing_hangs():
    st = build_hand_made(2, 3, cave())
    fr = Fracture(m=3, a=3, stress_rule="load-paths", max_passes=30)
    sim = Simulation(st, seed=2, effects=[Falling(), fr])
    sim.compress()
    assert fr.loads.hanging == 0 and fr.loads.balance() == 0


def test_load_shares_reporter_sees_the_paradox_under_the_fair_share_only():
    # the measure of docs/paper.md's "The paradox": fractures in triangles that carry nothing at the pass start
    from triclast.reporters import LoadShares

    got = {}
    for rule in ("fair-share", "load-paths"):
        rep = LoadShares()
        sc = Scene.from_dict({"run": {"seed": 2}, "fracture": {"stress": rule, "max_triangles": 900}})
        sim = sc.build_simulation(reporters=[rep])
        sim.initialise(sc.iterations)
        sim.compress()
        assert len(rep.rows) == sim.effect("fracture").passes
        assert all(r["fractures"] >= r["fractures_zero_load"] + r["fractures_little_load"] for r in rep.rows)
        got[rule] = sum(r["fractures_zero_load"] for r in rep.rows)
        assert rep.to_csv().splitlines()[0].startswith("pass,level,stress,triangles,fractures,zero_load")
    assert got["load-paths"] == 0 < got["fair-share"]


def test_a_study_of_the_stress_rule_records_the_loads_and_tables_the_paradox(tmp_path):
    # triclast study with --param stress=...: every run records load_shares.csv, the measures and the pass-by-pass table
    import csv

    from triclast.cli import main
    from triclast.ensemble import study as st

    out = tmp_path / "size"
    assert main(["study", "size", "--sizes", "4", "--seeds", "0:2", "--seeds-for", "4=0:2", "--param",
                 "stress=fair-share,load-paths", "--jobs", "1", "--quiet", "--out", str(out)]) == 0
    tasks = st.size_tasks(Scene(), [4], {4: [0, 1]}, [("stress", ["fair-share", "load-paths"])])
    assert all("loads" in t.extras for t in tasks) and not any("loads" in t.extras for t in st.size_tasks(Scene(), [4], {4: [0]}))
    assert all((out / "tasks" / t.name / "load_shares.csv").exists() for t in tasks)
    with open(out / "size_runs.csv") as fh:
        runs = list(csv.DictReader(fh))
    by = {r["stress"]: r for r in runs}
    assert float(by["load-paths"]["zero_load_fractures"]) == 0.0            # R26: what carries nothing never breaks
    with open(out / "size_loads.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert {r["stress"] for r in rows} == {"fair-share", "load-paths"}
    assert all(float(r["zero_load_share"]) == 0 for r in rows if r["stress"] == "load-paths" and r["zero_load_share"])
    assert sum(int(r["fractures"]) for r in rows) > 0
    # and docs/paper.md's "The paradox" is drawn and tabled from such a study by bench/paradox_figures.py
    from triclast.commands.bench import load

    pf = load("paradox_figures")
    docs = tmp_path / "docs"
    texts = pf.main([str(out), "--docs", str(docs), "--size", "4"])
    import re

    from PIL import Image

    from test_figure_notation import ASCII, outside_maths

    for name in ("curves", "zero_load", "grading", "loads"):  # a vector PDF beside a 300 dpi PNG
        assert (docs / "img" / f"paradox_{name}.pdf").read_bytes().startswith(b"%PDF")
        assert Image.open(docs / "img" / f"paradox_{name}.png").info["dpi"] == pytest.approx((300, 300), abs=0.01)
    # the captions are the page's (in mathtext), not burnt into the pictures (in ASCII, as they were)
    assert set(texts) == {"curves", "zero_load", "grading", "loads"} and all(texts.values())
    assert not [(n, s) for n, ts in texts.items() for s in ts
                if len(outside_maths(s).split()) > 14 or any(re.search(a, outside_maths(s)) for a in ASCII)], texts
    # the shaded bands are in the legend, as the median lines are (the caption says what they are, the legend which is which)
    assert all({"median of the seeds", "5-95 % of the seeds"} <= set(texts[n]) for n in ("curves", "grading")), texts
    with open(docs / "paradox" / "curves_from_yield.csv") as fh:
        curves = list(csv.DictReader(fh))
    assert {(r["stress"], r["reading"]) for r in curves} == {(s, k) for s in ("fair-share", "load-paths")
                                                            for k in ("fixed", "moving", "whole")}
    # every run that yields is on its curve at sigma_y, and the curve ends where fewer than half of them still run
    at_yield = [r for r in curves if float(r["sigma_over_sigma_y"]) == 1.0]
    assert len(at_yield) == 6 and all(1 <= int(r["seeds"]) <= 2 and r["median"] for r in at_yield)
    assert all(not r["median"] for r in curves if int(r["seeds"]) * 2 < int(at_yield[0]["seeds"]))
    table = pf.summary_table(docs / "paradox").splitlines()
    lp = next(line for line in table if line.startswith("| load-paths | 4 x 4 |"))
    assert lp.split(" | ")[3].startswith("0.000 ")                     # R26 again, as the table says it


def test_the_paradox_table_in_the_docs_is_the_studys():
    # docs/paper.md's numbers are those of the study tables committed beside it (docs/paradox/, from bench/paradox_figures.py)
    from pathlib import Path

    from triclast.commands.bench import load

    docs = Path(__file__).resolve().parents[1] / "docs"
    text = (docs / "paper.md").read_text()
    section = text[text.index("## The paradox"):]
    section = section[:section.find("\n## ", 3)] if "\n## " in section[3:] else section
    assert load("paradox_figures").summary_table(docs / "paradox") in section, (
        "docs/paper.md 'The paradox': paste the table bench/paradox_figures.py prints")
    for name in ("curves", "zero_load", "grading", "loads"):
        assert f"img/paradox_{name}.png" in section and (docs / "img" / f"paradox_{name}.png").is_file()
        # the vector figure beside it, linked under its caption
        assert f"[PDF](img/paradox_{name}.pdf)" in section and (docs / "img" / f"paradox_{name}.pdf").is_file()


def test_figure_8b_colours_the_sample_by_load(tmp_path):
    # the paper's figure 8b: a log colour scale of the loads, the triangles carrying none masked (drawn pale grey)
    import types

    import matplotlib

    matplotlib.use("Agg")
    from triclast.io import save_state
    from triclast.paper.figures import load_figure
    from triclast.plot import LOAD_LABEL

    st = build_hand_made(2, 3, cave())
    save_state(tmp_path / "state_final.json", st)
    ax = load_figure(Scene.from_dict({"fracture": {"stress": "load-paths"}}), types.SimpleNamespace(path=tmp_path), {})
    arr = ax.collections[0].get_array()
    assert arr.mask.sum() >= 1 and float(arr.max()) == 1.0                 # the debris masked; the block carries 1 d0
    assert ax.figure.axes[-1].get_xlabel() == LOAD_LABEL and "1 (4 %) carry no load" in ax.get_title()
