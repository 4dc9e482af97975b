"""Inspection and the step API: sweeps, blockers, contact points, contacts, by-hand steps (R4, R7-R11, R15).

Each answer of :mod:`triclast.diagnostics` is checked against a second,
independent computation: brute force over every triangle and image with
the exact predicates, the engine's own records, or the fracture effect's
incremental contact graph.
"""

from fractions import Fraction as F

import pytest

import triclast
from conftest import init_sim
from triclast import diagnostics
from triclast.effects import Falling, Removal
from triclast.effects.coordination import Coordination
from triclast.io import state_hash
from triclast.kernel.contact import sqdist_ratio
from triclast.kernel.sweep import DISPLACEMENT, overlaps
from triclast.kernel.triangle import supports
from triclast.rng import ReplayStream
from triclast.simulation import Simulation
from triclast.state import FLOOR


@pytest.fixture(scope="module")
def loose():
    sim = init_sim(8, 8, seed=5)
    sim.initialise(150)
    return sim


def _images(state, b):
    """Every image shift (scaled) of *b* that could matter in a sample of width W (|k| <= 2)."""
    return [k * state.Wsc for k in (-2, -1, 0, 1, 2)]


def _moved(c, d, num2, one2):
    """Coordinates of c (scaled by 2*one... ) moved by a doubled drop num2 at doubled scale."""
    dx, dy = DISPLACEMENT[d]
    c2 = tuple(2 * v for v in c)
    return (c2[0] + dx * num2, c2[1] + dy * num2, c2[2] + dx * num2, c2[3] + dy * num2,
            c2[4] + dx * num2, c2[5] + dy * num2)


def _in_closed(p, tri):
    """Point p inside or on the closed counter-clockwise triangle (exact)."""
    (ax, ay), (bx, by), (cx, cy) = tri
    for (x0, y0), (x1, y1) in (((ax, ay), (bx, by)), ((bx, by), (cx, cy)), ((cx, cy), (ax, ay))):
        if (x1 - x0) * (p[1] - y0) - (y1 - y0) * (p[0] - x0) < 0:
            return False
    return True


def test_r07_sweep_lists_exactly_the_obstacles_just_beyond_the_drop(loose):
    # brute force: move the triangle a quarter of the finest unit beyond its maxfall; the obstacles
    # whose interiors it then overlaps (every triangle, every image) are exactly the listed blockers
    st = loose.state
    checked = 0
    for t in list(st)[::3]:
        for d in "DLR":
            sw = diagnostics.sweep(st, t.id, d)
            k = 4 * 2 * st.one                      # work at scale + 3 bits: 2 for "a quarter", 1 for halves
            drop_units = sw.drop * k                # doubled-scale units times 4
            assert drop_units.denominator == 1
            beyond = _moved(tuple(4 * v for v in t.c), "DLR".index(d), int(drop_units) + 1, None)
            sb = supports(beyond)
            hit = set()
            if min(beyond[1], beyond[3], beyond[5]) < 0:
                hit.add(FLOOR)
            for b in st:
                if b is t:
                    continue
                bc = supports(tuple(8 * v for v in b.c))
                for ox in _images(st, b):
                    if overlaps(sb, bc, 8 * ox):
                        hit.add(b.id)
            assert set(sw.blockers) == hit, (t.id, d, sw)
            assert sw.blocker == (FLOOR if FLOOR in hit else min(hit))
            checked += 1
    assert checked >= 80


def test_r07_contact_points_lie_on_both_shapes_at_the_end_of_the_fall(loose):
    st = loose.state
    w = st.W
    for t in list(st)[:60]:
        for sw in diagnostics.sweeps(st, t.id):
            assert sw.contacts, sw
            for bid, k, pts in sw.contacts:
                assert 1 <= len(pts) <= 2
                for p in pts:
                    assert _in_closed(p, sw.end)
                    if bid == FLOOR:
                        assert p[1] == 0
                    else:
                        bv = [(x + k * w, y) for x, y in st[bid].vertices()]
                        assert _in_closed(p, bv)


def test_r09_recorded_constraints_still_block(loose):
    # a record is made when the triangle comes to rest; a smaller id may arrive later and block it
    # too (nothing re-records then, R10 only reacts to a constraint leaving), but the recorded one
    # still blocks
    st = loose.state
    stale = 0
    for t in st:
        assert t.cons is not None
        sws = diagnostics.sweeps(st, t.id)
        assert all(s.blocked for s in sws)
        for s, c in zip(sws, t.cons):
            assert c in s.blockers, (t.id, s, c)
            stale += s.blocker != c
    assert stale < len(st)


def test_r10_dependents_are_the_triangles_that_recorded_it(loose):
    st = loose.state
    for t in list(st)[:80]:
        brute = tuple(sorted(b.id for b in st if b.cons is not None and t.id in b.cons))
        assert diagnostics.dependents(st, t.id) == brute


def test_neighbours_match_brute_force_distances(loose):
    st = loose.state
    lim = F(1, 2)
    for t in list(st)[:40]:
        brute = []
        for b in st:
            if b is t:
                continue
            for ox in _images(st, b):
                num, den = sqdist_ratio(t.c, b.c, ox)
                d2 = F(num, den * st.one * st.one)
                if d2 <= lim * lim:
                    brute.append((b.id, ox // st.Wsc, d2))
        got = [(n.id, n.image, n.sqdist) for n in diagnostics.neighbours(st, t.id, within=lim)]
        assert sorted(got) == sorted(brute)


def test_r15_coordination_matches_the_fracture_effects_contact_graph(loose):
    st = loose.state
    st.track_changes().add(0)              # as if a simulation's incremental cache had a change pending
    before = set(st.changed)
    mine = diagnostics.coordination_numbers(st)
    assert st.changed == before            # a simulation's incremental cache is left alone
    theirs = Coordination(st, incremental=False).update()
    assert mine == theirs
    assert all(diagnostics.coordination(st, tid) == c for tid, c in list(mine.items())[:50])
    edges = diagnostics.contact_graph(st)
    degree = {}
    for a, b, _, _ in {(a, b, 0, 0) for a, b, _, _ in edges}:
        degree[a] = degree.get(a, 0) + 1
        degree[b] = degree.get(b, 0) + 1
    assert all(degree.get(tid, 0) == c for tid, c in mine.items())


def test_r15_contact_kinds_in_a_hand_made_scene():
    # the scene of examples/03: kinds worked out by hand from the geometry
    g, h = F(1, 2**21), F(1, 2**19)
    st = triclast.hand_made(6, 3, [
        ((1, 0), (1, 1), (0, 0)), ((0, 1), (0, 0), (1, 1)), ((1, 1), (1, 2), (0, 1)),
        ((4, 0), (4, 1), (3, 0)), ((F(7, 2), F(1, 2)), (F(7, 2), 1), (3, F(1, 2))), ((3, 0), (3, 1), (2, 0)),
        ((4 + g, 1), (4 + g, 0), (5 + g, 1)), ((5 + g + h, 0), (5 + g + h, 1), (4 + g + h, 0)),
    ])
    kinds = {t.id: [(c.id, c.kind) for c in diagnostics.contacts(st, t.id)] for t in st}
    assert kinds[0] == [(1, "edge-edge"), (2, "corner-corner")]
    assert kinds[4] == [(3, "edge-corner"), (5, "edge-corner")]   # P on 3's hypotenuse, R on 5's leg
    assert kinds[3] == [(4, "edge-corner"), (5, "corner-corner"), (6, "edge-edge")]
    assert diagnostics.contacts(st, 6)[0].sqdist == g * g               # within eps: 2**-21 < 1e-6
    assert kinds[7] == []                                           # h / sqrt(2) > 1e-6
    # a larger tolerance takes in the second gap (6, at h / sqrt(2)) and 3's corner (4, 0), g + h away
    assert [c.id for c in diagnostics.contacts(st, 7, eps=F(1, 10**5))] == [3, 6]


def test_r15_tolerance_is_exact_at_its_boundary():
    # two unit triangles side by side at a horizontal gap of exactly eps = 2**-20
    gap = F(1, 2**20)
    st = triclast.hand_made(4, 2, [((1, 0), (1, 1), (0, 0)), ((1 + gap, 1), (1 + gap, 0), (2 + gap, 1))])
    assert diagnostics.coordination(st, 0, eps=gap) == 1
    assert diagnostics.coordination(st, 0, eps=gap - F(1, 2**40)) == 0


def test_r11_fall_one_steps_reproduce_settle():
    # same seed: one simulation settles with the engine, the other entry by entry
    a = Simulation(triclast.solid(6, 6), seed=11, effects=[Removal(), Falling()])
    b = Simulation(triclast.solid(6, 6), seed=11, effects=[Removal(), Falling()])
    moved = 0
    for _ in range(40):
        a.initialise(1)
        triclast.remove_one(b)
        while (step := triclast.fall_one(b)) is not None:
            moved += len(step.moves)
            # R9 at the moment of resting: the floor, else the smallest id that blocks
            assert step.constraints == tuple(s.blocker for s in diagnostics.sweeps(b, step.id))
        assert state_hash(a.state) == state_hash(b.state)
        assert a.stream.drawn == b.stream.drawn
    assert moved > 0


def test_r08_walk_by_hand_matches_the_engine():
    scene = [((3, 0), (3, 1), (2, 0)), ((2, 1), (2, 0), (3, 1)), ((2, 0), (2, 1), (1, 0)), ((1, 1), (1, 0), (2, 1)),
             ((3, 1), (3, 2), (2, 1)), (("7/4", 1), ("7/4", "3/2"), ("5/4", 1)), ((3, 3), (3, 4), (2, 3))]
    hand = triclast.new_simulation(triclast.hand_made(5, 5, scene), effects=["falling"])
    assert diagnostics.sweep(hand, 6, "D").drop == 1
    triclast.move_one(hand, 6, "D")
    sw = diagnostics.sweep(hand, 6, "L")
    assert (sw.drop, sw.blocker) == (F(1, 2), 5)
    triclast.move_one(hand, 6, "L")
    assert all(s.blocked for s in diagnostics.sweeps(hand, 6))
    engine = triclast.new_simulation(triclast.hand_made(5, 5, scene), effects=["falling"], draws=[0.25, 0.75])
    engine.state.push(6)
    step = triclast.fall_one(engine)
    assert step.end == hand.state[6].vertices()
    assert step.constraints == (4, 5, 4) and step.draws == 2


def test_r04_r17_split_one_matches_a_fracture_pass():
    # a pass of the fracture effect, then the same splits by hand on a copy with the same diagonal draws
    sa = init_sim(5, 5, seed=2)
    sa.initialise(30)
    from triclast.io import state_from_dict, state_to_dict

    copy = state_from_dict(state_to_dict(sa.state))
    run = triclast.new_simulation(sa.state, seed=9, effects=["falling", "fracture"], tape=True, events=True,
                                  fracture={"m": 3.0, "a": 3.0, "stress": 1.5})
    triclast.one_pass(run)
    split = [e[1] for e in run.events if e[0] == "split"]
    assert split
    diag = [row[1] for row in run.stream.tape if row[2] == "diagonal"]
    hand = Simulation(copy, stream=ReplayStream(diag), effects=[Falling()])
    for tid in split:
        triclast.split_one(hand, tid)
    triclast.settle(hand)
    assert state_hash(hand.state) == state_hash(run.state)


def test_inspect_refuses_unknown_ids_and_directions():
    st = triclast.solid(2, 1)
    with pytest.raises(KeyError, match="no triangle 9"):
        diagnostics.triangle(st, 9)
    with pytest.raises(ValueError, match="direction"):
        diagnostics.sweep(st, 0, "U")


def test_new_simulation_from_a_state_a_scene_file_and_a_dict(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text("[sample]\nnx = 3\nny = 2\n[run]\nseed = 4\n[effects]\nfracture = false\n")
    from_file = triclast.new_simulation(path)
    from_dict = triclast.new_simulation({"sample": {"nx": 3, "ny": 2}, "run": {"seed": 4},
                                        "effects": {"fracture": False}})
    by_hand = triclast.new_simulation(triclast.solid(3, 2), seed=4)
    for sim in (from_file, from_dict, by_hand):
        triclast.iterate(sim, 5)
    assert state_hash(from_file.state) == state_hash(from_dict.state) == state_hash(by_hand.state)
    assert [e.name for e in by_hand.effects] == ["removal", "falling", "replenishment"]


def test_step_functions_name_what_is_missing():
    sim = triclast.new_simulation(triclast.solid(2, 1), effects=["removal"])
    with pytest.raises(triclast.SceneError, match="no falling effect"):
        triclast.fall_one(sim)
    with pytest.raises(triclast.SceneError, match="unknown effect 'gravity'"):
        triclast.new_simulation(triclast.solid(2, 1), effects=["gravity"])
    with pytest.raises(triclast.SceneError, match="no removal effect"):
        triclast.remove_one(triclast.new_simulation(triclast.solid(2, 1), effects=["falling"]))
