"""R8-R11: the kinematic rule, constraints, vacating and the FIFO unstable list."""

from triclast.state import FLOOR

from conftest import falling_sim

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
