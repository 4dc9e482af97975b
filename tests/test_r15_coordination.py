"""R15: coordination numbers, exact distances and the contact tolerance."""

from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st_
from shapely.geometry import Polygon

from triclast.effects import Falling, Removal, Replenishment
from triclast.effects.coordination import Coordination
from triclast.effects.fracture import Fracture
from triclast.kernel import dyadic
from triclast.kernel.contact import EPS, contact_kind, margin, sqdist, within
from triclast.kernel.sweep import overlaps
from triclast.kernel.triangle import generation, shape_error, supports
from triclast.simulation import Simulation
from triclast.state import State

F = Fraction


def place(st, p, q, r):
    """Add the triangle with vertices p, q, r (exact reals) to *st*; returns it."""
    c = tuple(dyadic.to_scaled(F(v), st.scale) for pt in (p, q, r) for v in pt)
    assert shape_error(c) is None
    return st.add(c)


def numbers(st, eps=EPS):
    return Coordination(st, eps, incremental=False).update()


# ------------------------------------------------------------------ contact kinds
def test_edge_edge_contact_counted():
    st = State(4, 3)
    a = place(st, (1, 1), (1, 2), (0, 1))          # lower "/" half of [0,1] x [1,2]
    b = place(st, (0, 2), (0, 1), (1, 2))          # its upper half: shares the diagonal
    c = numbers(st)
    assert c == {a.id: 1, b.id: 1}
    assert contact_kind(a.c, b.c, 0, a.r, b.r, st.scale) == "edge-edge"


def test_edge_corner_contact_counted():
    st = State(4, 3, scale=1)
    big = place(st, (1, 1), (1, 2), (0, 1))                       # vertical leg x = 1, y in [1, 2]
    small = place(st, (F(3, 2), F(3, 2)), (F(3, 2), 2), (1, F(3, 2)))  # its corner R = (1, 3/2)
    assert small.r == 2
    c = numbers(st)
    assert c == {big.id: 1, small.id: 1}
    assert contact_kind(big.c, small.c, 0, big.r, small.r, st.scale) == "edge-corner"
    assert contact_kind(small.c, big.c, 0, small.r, big.r, st.scale) == "edge-corner"


def test_corner_corner_contact_counted():
    st = State(4, 3)
    a = place(st, (1, 1), (1, 2), (0, 1))          # Q = (1, 2)
    b = place(st, (2, 2), (2, 3), (1, 2))          # R = (1, 2): one point in common
    c = numbers(st)
    assert c == {a.id: 1, b.id: 1}
    assert contact_kind(a.c, b.c, 0, 0, 0, st.scale) == "corner-corner"


def test_parallel_edges_meeting_end_to_end_are_corner_corner():
    # both vertical legs lie on x = 1 but overlap in a single point only
    st = State(4, 3)
    a = place(st, (1, 1), (1, 2), (0, 1))          # x = 1, y in [1, 2]
    b = place(st, (1, 2), (2, 2), (1, 3))          # x = 1, y in [2, 3]
    assert contact_kind(a.c, b.c, 0, 0, 0, st.scale) == "corner-corner"
    assert numbers(st) == {a.id: 1, b.id: 1}


def test_floor_and_far_triangles_not_counted():
    st = State(6, 3)
    a = place(st, (1, 0), (1, 1), (0, 0))          # on the floor
    b = place(st, (4, 0), (4, 1), (3, 0))          # two units away
    assert numbers(st) == {a.id: 0, b.id: 0}
    assert contact_kind(a.c, b.c, 0, 0, 0, 0) is None


# ------------------------------------------------------------------ the tolerance
def side_by_side(scale, gap, r_small=0):
    """A unit triangle and one of generation r_small, their vertical legs *gap* (scaled units) apart."""
    st = State(4, 3, scale=scale)
    one = st.one
    a = st.add((one, one, one, 2 * one, 0, one))                   # vertical leg x = 1, y in [1, 2]
    leg = one >> (r_small // 2)
    x = one + gap
    b = st.add((x, one, x + leg, one, x, one + leg))               # vertical leg x = 1 + gap
    assert b.r == r_small
    return st, a, b


def test_gap_exactly_at_tolerance_counted_just_above_not():
    # eps = 10**-6 is not dyadic, so no dyadic gap equals it; an exact
    # dyadic eps puts the gap exactly on the tolerance
    eps = F(1, 2**20)
    st, a, b = side_by_side(21, 2)                # gap 2 / 2**21 = 2**-20 = eps * d
    assert numbers(st, eps) == {a.id: 1, b.id: 1}
    assert within(a.c, b.c, 0, 0, 0, 21, eps)
    st, a, b = side_by_side(21, 3)                # 1.5 * 2**-20
    assert numbers(st, eps) == {a.id: 0, b.id: 0}
    st, a, b = side_by_side(40, 2**20 + 1)        # (1 + 2**-20) * eps: just above
    assert numbers(st, eps) == {a.id: 0, b.id: 0}


def test_default_tolerance_around_one_millionth():
    scale = 50
    at = F(2**scale, 10**6)                       # the tolerance in units of 2**-50 (not an integer)
    below, above = int(at), int(at) + 1
    assert below < at < above
    st, a, b = side_by_side(scale, below)
    assert numbers(st) == {a.id: 1, b.id: 1}
    st, a, b = side_by_side(scale, above)
    assert numbers(st) == {a.id: 0, b.id: 0}


def test_different_sizes_use_the_smaller_size():
    # leg 1 against leg 1/16: the tolerance is 10**-6 / 16, not 10**-6
    st, a, b = side_by_side(30, 2**30 // 2**21, r_small=8)        # gap 2**-21 ~ 4.8e-7
    assert 10**-6 / 16 < 2**-21 < 10**-6
    assert numbers(st) == {a.id: 0, b.id: 0}
    assert not within(a.c, b.c, 0, a.r, b.r, 30) and not within(b.c, a.c, 0, b.r, a.r, 30)
    st, a, b = side_by_side(30, 2**30 // 2**25, r_small=8)        # gap 2**-25 ~ 3.0e-8
    assert numbers(st) == {a.id: 1, b.id: 1}


def test_corner_gap_is_a_euclidean_distance():
    # corners (1, 2) and (1 + 2g, 2 + g) are g * sqrt(5) apart, while no
    # axis gap exceeds the tolerance (x: 2g, u: 3g / sqrt(2)): only the
    # exact vertex distance decides
    scale = 40
    eps = F(1, 2**20)                                               # tolerance 2**20 units at r = 0
    tol = 2**20

    def corner_pair(g):
        st = State(4, 4, scale=scale)
        one = st.one
        a = st.add((one, one, one, 2 * one, 0, one))               # Q = (1, 2)
        b = st.add((one + 2 * g, 2 * one + g, 2 * one + 2 * g, 2 * one + g, one + 2 * g, 3 * one + g))
        return st, a, b

    g = tol * 46 // 100                                             # 5 g**2 = 1.058 tol**2
    st, a, b = corner_pair(g)
    assert 2 * g < tol and 9 * g * g < 2 * tol * tol
    assert sqdist(a.c, b.c) == 5 * g * g
    assert numbers(st, eps) == {a.id: 0, b.id: 0}
    g = tol * 44 // 100                                             # 5 g**2 = 0.968 tol**2
    st, a, b = corner_pair(g)
    assert numbers(st, eps) == {a.id: 1, b.id: 1}
    assert contact_kind(a.c, b.c, 0, 0, 0, scale, eps) == "corner-corner"


# ------------------------------------------------------------------ wrap-around
def test_contact_across_x0_counted():
    st = State(4, 2)
    a = place(st, (4, 0), (4, 1), (3, 0))          # stored as P=(0,0), R=(-1,0): sticks out left
    assert a.c[0] == 0 and a.c[4] == -1
    b = place(st, (3, 1), (3, 0), (4, 1))          # upper half of [3,4] x [0,1]
    assert numbers(st) == {a.id: 1, b.id: 1}


def test_neighbour_met_through_two_images_counted_once():
    # W = 2: the lower halves of both squares touch at x = 0 and, through
    # the next image, at x = 1 (two corners): one neighbour
    st = State(2, 1)
    a = place(st, (1, 0), (1, 1), (0, 0))
    b = place(st, (2, 0), (2, 1), (1, 0))          # stored as P=(0,0), Q=(0,1), R=(-1,0)
    assert numbers(st) == {a.id: 1, b.id: 1}


# ------------------------------------------------------------------ margins, kernel
def test_margin_rounds_outward():
    for r in range(0, 12):
        for scale in (0, 10, 25, 40):
            g = margin(r, scale)
            exact = EPS * EPS * F(4**scale, 2**r)  # (eps * d * 2**S)**2
            assert g * g >= exact
            assert g == 1 or (g - 1) ** 2 < exact


POOL_COORDS = st_.integers(-8, 8)


@st_.composite
def model_triangle(draw):
    """A model triangle with coordinates in units of 1/4 (scale 2)."""
    px, py = draw(POOL_COORDS), draw(POOL_COORDS)
    k = draw(st_.sampled_from((1, 2, 4)))
    orient = draw(st_.integers(0, 7))
    # the eight orientations of a right-isosceles triangle on the grid
    dirs = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]
    ax, ay = dirs[orient]
    bx, by = -ay, ax                              # 90 degrees counter-clockwise
    return (px, py, px + k * ax, py + k * ay, px + k * bx, py + k * by)


@settings(max_examples=300, deadline=None)
@given(model_triangle(), model_triangle(), st_.sampled_from((0, 40, -40)))
def test_sqdist_matches_shapely(c1, c2, ox):
    assert shape_error(c1) is None and shape_error(c2) is None
    if overlaps(supports(c1), supports(c2), ox):
        return
    d2 = sqdist(c1, c2, ox)
    p1 = Polygon([(c1[0], c1[1]), (c1[2], c1[3]), (c1[4], c1[5])])
    p2 = Polygon([(c2[0] + ox, c2[1]), (c2[2] + ox, c2[3]), (c2[4] + ox, c2[5])])
    assert float(d2) == pytest.approx(p1.distance(p2) ** 2, rel=1e-9, abs=1e-12)
    assert sqdist(c2, c1, -ox) == d2
    r1, r2 = generation(c1, 2), generation(c2, 2)
    assert within(c1, c2, ox, r1, r2, 2) == (d2 == 0)
    assert within(c1, c2, ox, r1, r2, 2, eps=1) == (d2 <= 16 / F(2) ** max(r1, r2))
    kind = contact_kind(c1, c2, ox, r1, r2, 2)
    assert (kind is None) == (d2 != 0)


# ------------------------------------------------------------------ incremental cache
def brute_force(st, eps=EPS):
    """C by testing every pair at every image shift within reach (no R-tree, no cache)."""
    out = {}
    tris = list(st)
    for t in tris:
        n = 0
        for b in tris:
            if b is t:
                continue
            if any(within(t.c, b.c, k * st.Wsc, t.r, b.r, st.scale, eps) for k in (-2, -1, 0, 1, 2)):
                n += 1
        out[t.id] = n
    return out


def test_state_records_what_changed():
    st = State.solid(3, 2)
    st.remove(0)
    assert st.changed is None  # nobody asked: nothing is kept (a run without fracture stays small)
    st.track_changes()
    t = st[7]
    st.move(t, 0, 1)
    st.remove(3)
    new = st.add((0, 5, 0, 4, 1, 5), 0)
    assert st.changed == {7, 3, new.id}


def test_incremental_coordination_equals_full_recomputation():
    sim = Simulation(
        State.solid(6, 6),
        seed=4,
        effects=[Removal(), Falling(), Replenishment("/"), Fracture(m=3, a=3)],
    )
    sim.initialise(60)
    fr = sim.effect("fracture")
    for _ in range(6):
        sim.compress(passes=4)
        fresh = fr.contacts.update()
        assert fresh == numbers(sim.state)
    assert fresh == brute_force(sim.state)
    assert fr.c_saved > fr.c_computed        # the cache really is used
    assert max(fresh.values()) >= 3
