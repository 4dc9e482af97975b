"""R8-R11: the kinematic rule, constraints, vacating and the FIFO unstable list."""

from conftest import falling_sim
from triclast.state import FLOOR

SUPPORT = ((2, 0), (2, 1), (1, 0))       # lower "/" of square (1, 0): hypotenuse (1,0)-(2,1)
ON_CORNER = ((2, 1), (2, 2), (1, 1))     # same shape, its right angle on the support's top corner


def diagonal_draws(sim):
    return [row for row in sim.stream.tape if row[2] == "diagonal"]


def test_r8_slide_full_length_of_hypotenuse_left_first():
    sim = falling_sim(4, 4, [SUPPORT, ON_CORNER], draws=[0.25])
    sim.state.push(1)
    sim.settle()
    assert sim.state[1].vertices() == ((1, 0), (1, 1), (0, 0))
    assert [(r[3], r[4]) for r in diagonal_draws(sim)] == [(1, 1)]  # subject 1, moved L (= 1)
    assert sim.state[1].cons == (FLOOR, FLOOR, FLOOR)


def test_r8_right_blocked_then_left_taken():
    sim = falling_sim(4, 4, [SUPPORT, ON_CORNER], draws=[0.75])
    sim.state.push(1)
    sim.settle()
    assert sim.state[1].vertices() == ((1, 0), (1, 1), (0, 0))
    assert [r[4] for r in diagonal_draws(sim)] == [1]  # R chosen first, blocked; L moved


def test_r8_both_diagonals_blocked_stops_after_one_draw():
    # falls onto the flat top of the upper half of square (0, 0), then is stuck
    tris = [((1, 0), (1, 1), (0, 0)), ((0, 1), (0, 0), (1, 1)), ((1, 3), (1, 4), (0, 3))]
    sim = falling_sim(4, 6, tris, draws=[0.125])
    sim.state.push(2)
    sim.settle()
    assert sim.state[2].vertices() == ((1, 1), (1, 2), (0, 1))
    assert [r[4] for r in diagonal_draws(sim)] == [None]
    assert sim.state[2].cons == (0, 1, 0)
    moves = [e for e in sim.events if e[0] == "move"]
    assert moves == [("move", 2, 0, 2, 0)]


def test_r11_blocked_triangle_records_without_drawing():
    tris = [((1, 0), (1, 1), (0, 0)), ((0, 1), (0, 0), (1, 1)), ((1, 1), (1, 2), (0, 1))]
    sim = falling_sim(4, 4, tris)
    sim.state.push(2)
    sim.settle()
    assert sim.stream.drawn == 0
    assert sim.state[2].cons == (0, 1, 0)
    assert sim.state.dependents[0] == {2} and sim.state.dependents[1] == {2}


def test_r10_vacating_cascades_in_fifo_order():
    tris = [
        ((0, 1), (0, 0), (1, 1)),   # 0: upper "/" of (0,0): flat top, on the floor
        ((1, 1), (1, 0), (2, 1)),   # 1: upper "/" of (1,0)
        ((2, 1), (2, 2), (1, 1)),   # 2: lower "/" of (1,1), on 1's flat top
        ((1, 2), (1, 1), (2, 2)),   # 3: upper "/" of (1,1), on 2's hypotenuse, held by 0 on the left
    ]
    sim = falling_sim(4, 6, tris)
    sim.start()
    assert sim.state[2].cons == (1, 1, 1)
    assert sim.state[3].cons == (1, 0, 1)  # 1 also blocks R: the smaller id is recorded
    sim.state.vacate(1)
    sim.state.remove(1)
    assert list(sim.state.unstable) == [2, 3]
    sim.settle()
    # 2 falls first; vacating it before its rule does not list 3 twice; 3 then falls into its place
    assert [e[:2] for e in sim.events] == [("move", 2), ("rest", 2), ("move", 3), ("rest", 3)]
    assert sim.state[2].vertices() == ((2, 0), (2, 1), (1, 0))
    assert sim.state[3].vertices() == ((1, 1), (1, 0), (2, 1))
    assert sim.stream.drawn == 0
    sim.check()


def test_r10_only_unlisted_dependents_are_appended_in_id_order():
    from triclast.state import State

    st = State.solid(3, 1)
    st.record(st[3], (0, 0, 0))
    st.record(st[5], (0, 0, 0))
    st.record(st[1], (0, 0, 0))
    st.push(5)
    st.vacate(0)
    assert list(st.unstable) == [5, 1, 3]


def test_r8_guard_raises_not_silent():
    import pytest

    from triclast.errors import RunawayError

    sim = falling_sim(4, 4, [SUPPORT, ON_CORNER], draws=[0.25])
    sim.effect("falling").max_moves = 0
    sim.state.push(1)
    with pytest.raises(RunawayError, match="triangle 1"):
        sim.settle()


def test_r11_a_check_that_takes_over_its_neighbours_query_sees_what_a_fresh_query_sees():
    # settling lets the next resting check take over the candidates of the one before when the two lie
    # side by side; in between only the first triangle can have moved (it falls when its support is gone)
    from conftest import init_sim
    from triclast.effects import Falling
    from triclast.kernel.sweep import D, L, R
    from triclast.simulation import Simulation

    base = init_sim(6, 6, seed=4)
    base.initialise(60)
    st = base.state
    tris = sorted(st, key=lambda t: t.id)
    one = st.one
    pairs = [(a, b) for a in tris for b in tris if a is not b and b.s[2] > 0
             and abs(a.s[0] - b.s[0]) <= one and abs(a.s[2] - b.s[2]) <= one][::7][:40]
    assert len(pairs) >= 20
    moved = 0
    for a, b in pairs:
        c = st.copy()
        ta, tb = c[a.id], c[b.id]
        if ta.cons and ta.cons[0] != FLOOR and ta.cons[0] != tb.id:
            c.remove(ta.cons[0])  # take away what holds it: it falls (or slides) before tb is checked
        sim = Simulation(c, seed=a.id, effects=[Falling()])
        f = sim.effect("falling")
        before = ta.c
        f.step(ta, after=tb)
        moved += ta.c != before
        fresh = Falling.detached(c)
        assert f.blocked(tb) == fresh.blocked(tb)
        for d in (D, L, R):
            assert f.maxfall(tb, d) == Falling.detached(c).maxfall(tb, d), (a.id, b.id, d)
    assert moved >= 5  # the case that matters: the candidates taken over after the first one fell
