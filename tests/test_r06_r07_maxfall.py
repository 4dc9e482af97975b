"""R6-R7: exact maxfall; sliding and corners do not block, the smallest overlap does."""

from fractions import Fraction as F

from conftest import falling_sim
from triclast.kernel.sweep import D, L, R

BELOW = ((1, 0), (1, 1), (0, 0))  # lower "/" of square (0, 0): hypotenuse from (0,0) to (1,1)


def drop(sim, tid, d):
    f = sim.effect("falling")
    d2, blocker = f.maxfall(sim.state[tid], d)
    return F(d2, 2 * sim.state.one), blocker


def test_lone_triangle_falls_to_the_floor():
    sim = falling_sim(4, 6, [((2, 3), (2, 4), (1, 3))])
    assert drop(sim, 0, D) == (3, -1)
    sim.state.push(0)
    sim.settle()
    assert sim.state[0].vertices() == ((2, 0), (2, 1), (1, 0))
    assert sim.stream.drawn == 0  # on the floor after the vertical drop: no diagonal draw


def test_slide_along_a_hypotenuse_is_free():
    # same shape resting with its right-angle corner P on the top corner of BELOW's hypotenuse... shifted right
    sim = falling_sim(4, 4, [((2, 0), (2, 1), (1, 0)), ((2, 1), (2, 2), (1, 1))])
    assert drop(sim, 1, D) == (0, 0)
    assert drop(sim, 1, R) == (0, 0)
    assert drop(sim, 1, L) == (1, -1)  # slides the full length of the hypotenuse to the floor


def test_corner_on_corner_falls_past():
    # upper "/" of square (1,1) touches BELOW's top corner (1,1) with its lowest vertex only
    sim = falling_sim(4, 4, [BELOW, ((1, 2), (1, 1), (2, 2))])
    assert drop(sim, 1, D) == (1, -1)


def test_resting_on_a_flat_top_is_blocked_everywhere():
    # upper "/" of (0,0) has a flat top at y=1; a lower "/" sits on it
    sim = falling_sim(4, 4, [BELOW, ((0, 1), (0, 0), (1, 1)), ((1, 1), (1, 2), (0, 1))])
    assert [drop(sim, 2, d)[0] for d in (D, L, R)] == [0, 0, 0]
    # BELOW's top corner (1, 1) also blocks the vertical fall; the smaller id is named (R9)
    assert [drop(sim, 2, d)[1] for d in (D, L, R)] == [0, 1, 0]


def test_smallest_overlap_decides_and_smallest_id_is_recorded():
    # two supports at the same height under one falling triangle: both block; the smaller id is named
    # the upper and lower halves of square (1, 0) both stop a triangle falling onto them
    upper, lower, falling = ((1, 1), (1, 0), (2, 1)), ((2, 0), (2, 1), (1, 0)), ((2, 3), (2, 4), (1, 3))
    sim = falling_sim(4, 6, [upper, lower, falling], ids=[5, 3, 9])
    assert drop(sim, 9, D) == (2, 3)
    sim = falling_sim(4, 6, [upper, lower, falling], ids=[3, 5, 9])
    assert drop(sim, 9, D) == (2, 3)


def test_half_unit_diagonal_drop_adds_a_bit():
    # a falling triangle stopping head-on against a 45-degree edge: the drop is half a difference
    # upper "/" of square (1, 2) moving R meets the hypotenuse of lower "/" of (3, 1) head-on:
    # the gap in x - y is 3, so the drop is 3/2
    sim = falling_sim(6, 6, [((4, 1), (4, 2), (3, 1)), ((1, 3), (1, 2), (2, 3))])
    fall = sim.effect("falling")
    t = sim.state[1]
    d2, who = fall.maxfall(t, R)
    assert (d2, who) == (3, 0)
    assert sim.state.scale == 0
    fall.move(t, R, d2)
    assert sim.state.scale == 1  # one more bit, nothing rounded
    assert t.vertices() == ((F(5, 2), F(3, 2)), (F(5, 2), F(1, 2)), (F(7, 2), F(3, 2)))
    assert fall.maxfall(t, R)[0] == 0


def test_fall_across_the_seam_uses_the_image():
    # support in the first column; the falling triangle sits in the last column, one row up, and falls R
    w = 4
    support = ((1, 0), (1, 1), (0, 0))  # lower "/" square 0: hypotenuse (0,0)-(1,1)
    top = ((4, 2), (4, 3), (3, 2))       # lower "/" of square (3, 2), P.x = 4 -> 0
    sim = falling_sim(w, 6, [support, top])
    # vertical: the column under square 3 is empty down to the floor
    assert drop(sim, 1, D) == (2, -1)
    # R: moving right-down it crosses x = W and meets the support's image... or the floor
    d, who = drop(sim, 1, R)
    assert (d, who) == (1, 0)
