"""Tests that kill the mutants of the exact kernel (docs/robustness.md, "Mutation testing").

A first mutation run on kernel/contact.py, kernel/triangle.py,
kernel/exact.py and effects/falling.py left mutants alive where no test
looked: wrap images shifted in y (oy) in the contact code, non-default
tolerances and image shifts in contact_kind, ties between a vertex and an
edge at the same distance, edge-edge contacts, the supports' fast path, the
tolerance tables, the R8 move guard at its exact boundary, the u = 0.5
draw boundary, the sweep's full answer and the overlap report.  Each test
here states the rule from the geometry itself, against an oracle written
independently of the kernel (Fractions, vertex-to-segment distances), on a
deterministic lattice of pairs that holds each of those situations.
"""

from fractions import Fraction as F
from itertools import product

import pytest

from conftest import falling_sim
from triclast.effects.falling import Falling
from triclast.errors import InvariantError, RunawayError
from triclast.kernel import contact
from triclast.kernel.contact import (
    EPS,
    Tolerance,
    contact_kind,
    in_contact,
    margin,
    shares_edge,
    sqdist,
    sqdist_ratio,
    support_test,
    within,
)
from triclast.kernel.exact import EXACT, ExactKernel
from triclast.kernel.sweep import D, L, R, overlaps
from triclast.kernel.triangle import shape_error, split, supports, vertices
from triclast.rng import ReplayStream
from triclast.scene import Scene, build_hand_made
from triclast.simulation import Simulation
from triclast.state import FLOOR, State


# ------------------------------------------------------------------ oracle
def _pts(c, ox=0, oy=0):
    return [(F(c[0] + ox), F(c[1] + oy)), (F(c[2] + ox), F(c[3] + oy)), (F(c[4] + ox), F(c[5] + oy))]


def _seg(p, a, b):
    """(squared distance, closest point is an end point) from p to segment ab, in Fractions."""
    d = (b[0] - a[0], b[1] - a[1])
    t = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / (d[0] ** 2 + d[1] ** 2)
    if t <= 0:
        q, end = a, True
    elif t >= 1:
        q, end = b, True
    else:
        q, end = (a[0] + t * d[0], a[1] + t * d[1]), False
    return (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2, end


def _pairs(c1, c2, ox=0, oy=0):
    a, b = _pts(c1), _pts(c2, ox, oy)
    for pts, other in ((a, b), (b, a)):
        for i, j in ((0, 1), (1, 2), (2, 0)):
            for p in pts:
                yield _seg(p, other[i], other[j])


def dist2(c1, c2, ox=0, oy=0):
    return min(d for d, _ in _pairs(c1, c2, ox, oy))


def tol2(r1, r2, scale, eps):
    """eps**2 * min(d1, d2)**2 in scaled units squared (d**2 = 2**-r)."""
    return F(eps) ** 2 * F(4**scale) / F(2) ** max(r1, r2)


def _collinear_overlap(a, b, c, d, t2):
    """Segments ab and cd parallel, within sqrt(t2) of each other, sharing a positive length (projected)."""
    u = (b[0] - a[0], b[1] - a[1])
    v = (d[0] - c[0], d[1] - c[1])
    if u[0] * v[1] - u[1] * v[0] != 0:
        return False
    n2 = u[0] ** 2 + u[1] ** 2
    cr = u[0] * (c[1] - a[1]) - u[1] * (c[0] - a[0])
    if cr * cr / n2 > t2:
        return False
    tc = ((c[0] - a[0]) * u[0] + (c[1] - a[1]) * u[1]) / n2
    td = ((d[0] - a[0]) * u[0] + (d[1] - a[1]) * u[1]) / n2
    return max(min(tc, td), 0) < min(max(tc, td), 1)


def kind_oracle(c1, c2, ox, r1, r2, scale, eps):
    t2 = tol2(r1, r2, scale, eps)
    found = list(_pairs(c1, c2, ox))
    best = min(d for d, _ in found)
    if best > t2:
        return None
    a, b = _pts(c1), _pts(c2, ox)
    edges = ((0, 1), (1, 2), (2, 0))
    if any(_collinear_overlap(a[i], a[j], b[k], b[m], t2) for i, j in edges for k, m in edges):
        return "edge-edge"
    return "corner-corner" if all(end for d, end in found if d == best) else "edge-corner"


# ------------------------------------------------------------ the lattice
def _shapes(scale=2):
    """Right-isosceles triangles of generations 0-3 in every orientation, at *scale* (units 2**-scale)."""
    one = 1 << scale
    out = []
    for r in range(4):
        # legs (a, 0)/(0, a) for even r, diagonal legs for odd r, a in units of 2**-scale
        if r % 2 == 0:
            a = one >> (r // 2)
            legs = [((a, 0), (0, a)), ((0, a), (-a, 0)), ((-a, 0), (0, -a)), ((0, -a), (a, 0))]
        else:
            a = one >> ((r + 1) // 2)
            legs = [((a, a), (-a, a)), ((-a, a), (-a, -a)), ((-a, -a), (a, -a)), ((a, -a), (a, a))]
        for (qx, qy), (rx, ry) in legs:
            out.append((r, (0, 0, qx, qy, rx, ry)))
    return out


def _lattice_pairs(scale=2, step=1, span=6):
    """Non-overlapping pairs (r1, c1, r2, c2): the second shape moved over a lattice around the first."""
    shapes = _shapes(scale)
    pairs = []
    for (r1, c1), (r2, c2) in product(shapes[::3], shapes[1::2]):
        for dx, dy in product(range(-span, span + 1, step), repeat=2):
            c = (c2[0] + dx, c2[1] + dy, c2[2] + dx, c2[3] + dy, c2[4] + dx, c2[5] + dy)
            if not overlaps(supports(c1), supports(c)):
                pairs.append((r1, c1, r2, c))
    return pairs


PAIRS = _lattice_pairs()
EPSES = [F(0), EPS, F(1, 8), F(1, 2), F(3, 2)]


def test_the_lattice_holds_every_situation_the_kernel_distinguishes():
    kinds = {kind_oracle(c1, c2, 0, r1, r2, 2, F(3, 2)) for r1, c1, r2, c2 in PAIRS}
    assert kinds == {None, "edge-edge", "edge-corner", "corner-corner"}
    ties = 0
    for _r1, c1, _r2, c2 in PAIRS:
        found = list(_pairs(c1, c2))
        best = min(d for d, _ in found)
        ends = {end for d, end in found if d == best}
        ties += ends == {True, False}
    assert ties > 10  # a vertex and an edge's inside at the same smallest distance


# ------------------------------------------------------------- distances
def test_sqdist_is_the_smallest_vertex_to_edge_distance_with_any_image_shift():
    for k, (_r1, c1, _r2, c2) in enumerate(PAIRS[::7]):
        ox, oy = (k % 5) - 2, (k % 3) - 1
        want = dist2(c1, c2, 16 * ox, 16 * oy)
        assert sqdist(c1, c2, 16 * ox, 16 * oy) == want
        num, den = sqdist_ratio(c1, c2, 16 * ox, 16 * oy)
        assert F(num, den) == want and den > 0
        # the defaults: no shift at all
        assert sqdist(c1, c2) == dist2(c1, c2) == F(*sqdist_ratio(c1, c2))


def test_within_and_in_contact_are_r15_exactly():
    for k, (r1, c1, r2, c2) in enumerate(PAIRS[::3]):
        eps = EPSES[k % len(EPSES)]
        want = dist2(c1, c2) <= tol2(r1, r2, 2, eps)
        assert within(c1, c2, 0, r1, r2, 2, eps) == want
        lhs, rhs = Tolerance(eps).bounds(max(r1, r2), 2)
        assert in_contact(c1, c2, 0, lhs, rhs) == want
        assert in_contact(c1, c2, 0, lhs, rhs, supports(c1), supports(c2)) == want


def _axis_gaps(c1, c2, ox=0):
    a, b = _pts(c1), _pts(c2, ox)
    out = []
    for f in (lambda p: p[0], lambda p: p[1], lambda p: p[0] + p[1], lambda p: p[0] - p[1]):
        fa, fb = [f(p) for p in a], [f(p) for p in b]
        out.append(max(min(fb) - max(fa), min(fa) - max(fb)))
    return out


def test_support_test_decides_every_pair_the_supports_alone_decide():
    seen = set()
    for k, (r1, c1, r2, c2) in enumerate(PAIRS):
        ox = 16 * ((k % 3) - 1) if k % 4 == 0 else 0
        eps = EPSES[k % len(EPSES)]
        lhs, rhs = Tolerance(eps).bounds(max(r1, r2), 2)
        gx, gy, gu, gw = _axis_gaps(c1, c2, ox)
        g, gd = max(gx, gy), max(gu, gw)
        t2 = F(rhs, lhs)
        if g <= 0 and gd <= 0:
            want = True  # no axis separates them: the closed triangles meet (distance 0)
        elif (g > 0 and g * g > t2) or (gd > 0 and gd * gd > 2 * t2):
            want = False  # one axis gap alone is larger than the tolerance
        else:
            want = None
        got = support_test(c1, c2, ox, lhs, rhs)
        assert got == want, (c1, c2, ox, eps)
        assert support_test(c1, c2, ox, lhs, rhs, supports(c1), supports(c2)) == want
        if got is not None:  # and it agrees with the exact distance
            assert got == (dist2(c1, c2, ox) <= t2)
        seen.add(got)
    assert seen == {True, False, None}


def test_support_test_at_gaps_of_exactly_one_unit():
    a = (1, 0, 1, 1, 0, 0)  # P=(1,0) Q=(1,1) R=(0,0) at scale 0
    b = (3, 0, 3, 1, 2, 0)  # the same one unit to the right of x = 1: x gap 1, u gap 0
    assert support_test(a, b, 0, 1, 0) is False  # zero tolerance: a gap of 1 is no contact
    assert support_test(a, b, 0, 4, 3) is False  # 1 * 1 * 4 > 3
    assert support_test(a, b, 0, 1, 1) is None   # 1 <= 1: the supports cannot tell, the distance can
    c = (1, 0, 1, 1, 0, 0)
    d = (0, 1, 0, 0, 1, 1)  # shares the hypotenuse: gaps 0 on x and on u
    assert support_test(c, d, 0, 1, 0) is True


# ---------------------------------------------------------- contact kinds
def test_contact_kind_matches_the_geometry_for_every_tolerance_and_image():
    counts = {}
    for k, (r1, c1, r2, c2) in enumerate(PAIRS):
        eps = EPSES[k % len(EPSES)]
        ox = 16 * ((k % 5) - 2) if k % 3 == 0 else 0
        # the image: the second shape put back where the lattice placed it
        c2s = (c2[0] - ox, c2[1], c2[2] - ox, c2[3], c2[4] - ox, c2[5])
        want = kind_oracle(c1, c2s, ox, r1, r2, 2, eps)
        assert contact_kind(c1, c2s, ox, r1, r2, 2, eps) == want, (c1, c2s, ox, eps)
        counts[want] = counts.get(want, 0) + 1
    assert len(counts) == 4 and min(counts.values()) > 20


def test_contact_kind_ties_between_a_corner_and_an_edge():
    # a vertex of B closest to A's vertex and, at the same distance, to the inside of A's edge
    hit = 0
    for r1, c1, r2, c2 in PAIRS:
        found = list(_pairs(c1, c2))
        best = min(d for d, _ in found)
        if best and {end for d, end in found if d == best} == {True, False}:
            assert contact_kind(c1, c2, 0, r1, r2, 2, F(3, 2)) == kind_oracle(c1, c2, 0, r1, r2, 2, F(3, 2))
            hit += 1
    assert hit


def test_shares_edge_is_an_exact_common_piece_of_edge_with_any_image():
    n = 0
    for k, (_r1, c1, _r2, c2) in enumerate(PAIRS[::2]):
        ox, oy = 16 * ((k % 3) - 1), 16 * ((k % 5) - 2)
        c2s = (c2[0] - ox, c2[1] - oy, c2[2] - ox, c2[3] - oy, c2[4] - ox, c2[5] - oy)
        a, b = _pts(c1), _pts(c2s, ox, oy)
        e = ((0, 1), (1, 2), (2, 0))
        want = any(_collinear_overlap(a[i], a[j], b[kk], b[m], 0) for i, j in e for kk, m in e)
        assert shares_edge(c1, c2s, ox, oy) == want
        assert shares_edge(c1, c2) == any(_collinear_overlap(_pts(c1)[i], _pts(c1)[j], _pts(c2)[kk], _pts(c2)[m], 0)
                                          for i, j in e for kk, m in e)
        n += want
    assert n > 20


def test_edge_overlap_needs_a_positive_common_length():
    a, b = (0, 0), (4, 0)
    assert contact._edge_overlap(a, b, (4, 0), (8, 0), 1, 0) is False   # end to end: one point
    assert contact._edge_overlap(a, b, (3, 0), (8, 0), 1, 0) is True
    assert contact._edge_overlap(a, b, (8, 0), (3, 0), 1, 0) is True    # the other way round
    assert contact._edge_overlap(a, b, (1, 0), (2, 0), 1, 0) is True    # inside
    assert contact._edge_overlap(a, b, (-2, 0), (9, 0), 1, 0) is True   # around
    assert contact._edge_overlap(a, b, (1, 1), (2, 1), 1, 0) is False   # parallel, 1 apart, no tolerance
    assert contact._edge_overlap(a, b, (1, 1), (2, 1), 1, 1) is True    # 1 apart, tolerance 1
    assert contact._edge_overlap(a, b, (1, 2), (2, 2), 1, 3) is False   # 2 apart, tolerance sqrt(3)
    assert contact._edge_overlap(a, b, (1, 0), (2, 1), 1, 9) is False   # not parallel
    assert contact._edge_overlap((0, 0), (2, 2), (1, 1), (3, 3), 1, 0) is True  # 45 degrees


# --------------------------------------------------------------- tolerance
@pytest.mark.parametrize("eps", [F(0), EPS, F(1, 3), F(1), F(5, 2)])
def test_margin_is_the_ceiling_of_eps_d_in_state_units(eps):
    for r, scale in product(range(-3, 12), (0, 1, 5, 30, 64)):
        g = margin(r, scale, eps)
        need = eps**2 * F(4**scale) / F(2) ** r  # (eps d 2**S)**2
        assert g >= 1 and g * g >= need
        assert g == 1 or (g - 1) ** 2 < need
        tol = Tolerance(eps)
        assert tol.margin(r, scale) == g == tol.margin(r, scale)
        assert EXACT.reach(State(2, 1, scale=scale), r, eps) == g


@pytest.mark.parametrize("eps", [F(0), EPS, F(1, 3), F(2)])
def test_tolerance_bounds_compare_a_squared_distance_with_eps_min_d_squared(eps):
    tol = Tolerance(eps)
    assert tol.eps == eps and Tolerance(str(eps)).eps == eps
    for rmax, scale in product(range(-2, 9), (0, 3, 20)):
        lhs, rhs = tol.bounds(rmax, scale)
        assert tol.bounds(rmax, scale) == (lhs, rhs)
        assert lhs > 0 and F(rhs, lhs) == eps**2 * F(4**scale) / F(2) ** rmax


def test_a_negative_tolerance_is_refused_with_its_reason():
    with pytest.raises(ValueError, match="the tolerance eps must be >= 0, got -1/2"):
        Tolerance(F(-1, 2))


def test_exact_kernel_keeps_one_tolerance_per_eps():
    k = ExactKernel()
    t = k.tolerance(EPS)
    assert isinstance(t, Tolerance) and t.eps == EPS and k.tolerance(EPS) is t
    assert k.tolerance(F(1, 8)).eps == F(1, 8) and k.tolerance(F(1, 8)) is not t


def test_exact_kernel_touching_uses_the_smaller_triangle():
    # gap 1/8 between a unit triangle (r = 0) and a generation-4 one (leg 1/4):
    # eps = 1 gives tolerances 1 (r = 0) and 1/4 (r = 4): 1/8 is within both; eps = 1/4 gives
    # 1/4 and 1/16: within only the big one's, so not in contact (min(d) is the small one's)
    st = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), (("9/8", 0), ("11/8", 0), ("9/8", "1/4"))])
    big, small = st[0], st[1]
    k = ExactKernel()
    for eps, want in ((F(1), [1]), (F(1, 4), [])):
        assert k.touching(st, big, [(small, 0)], eps) == want
        assert k.touching(st, small, [(big, 0)], eps) == [0] * len(want)


# ---------------------------------------------------------- exact numbers
def test_exact_kernel_numbers_halves_and_splits_without_wasting_bits():
    k = ExactKernel()
    assert k.number(5, 0) == 5 and k.fraction(3) == F(3)
    with pytest.raises(ValueError) as info:
        k.number(5, 3)
    assert str(info.value) == "the exact kernel keeps integers at the state's scale"
    st = State(4, 4)
    assert k.halve(st, 6) == 3 and st.scale == 0       # an even doubled drop: no new bit
    assert k.halve(st, 7) == 7 and st.scale == 1       # odd: one more bit, the drop is 7 halves
    st = State(4, 4, scale=1)
    kids = k.split(st, (2, 0, 2, 2, 0, 0))           # midpoint (1, 1) exact at scale 1
    assert st.scale == 1 and kids == ((1, 1, 2, 0, 2, 2), (1, 1, 0, 0, 2, 0))
    st = State(4, 4)
    kids = k.split(st, (1, 0, 1, 1, 0, 0))           # midpoint (1/2, 1/2): one more bit
    assert st.scale == 1 and kids == ((1, 1, 2, 0, 2, 2), (1, 1, 0, 0, 2, 0))


def test_shape_error_names_each_way_a_triangle_is_wrong():
    assert shape_error((1, 0, 1, 1, 0, 0)) is None
    for c in [(1, 0, 1, 1, 0, 0), (0, 1, 0, 0, 1, 1), (0, 0, 1, 1, -1, 1), (0, 0, 2, 0, 0, 2)]:
        assert shape_error(c) is None
    assert shape_error((0, 0, 0, 0, 1, 1)) == "it has a zero-length leg"
    assert shape_error((0, 0, 1, 1, 0, 0)) == "it has a zero-length leg"  # only one leg of length 0
    assert shape_error((0, 0, 2, 0, 1, 1)) == "the angle at P is not a right angle"
    assert shape_error((0, 0, 2, 0, 0, 1)) == "the legs PQ and PR differ in length (not isosceles)"
    assert shape_error((0, 0, 0, 1, 1, 0)) == "P, Q, R run clockwise (they must run counter-clockwise)"
    assert shape_error((0, 0, 3, 0, 0, 3)) == "the squared leg is not a power of two, so it is no generation of the model (R1)"


def test_vertices_and_split_of_every_orientation():
    for _r, c in _shapes(scale=3):
        c = (c[0] + 16, c[1] + 24, c[2] + 16, c[3] + 24, c[4] + 16, c[5] + 24)  # no coordinate equals another
        assert vertices(c) == ((c[0], c[1]), (c[2], c[3]), (c[4], c[5]))
        kids = split(c, 3)
        m = ((c[2] + c[4]) // 2, (c[3] + c[5]) // 2)
        if (c[2] + c[4]) % 2 or (c[3] + c[5]) % 2:
            assert kids is None
        else:
            assert kids == ((*m, c[0], c[1], c[2], c[3]), (*m, c[4], c[5], c[0], c[1]))
    assert split((1, 0, 1, 1, 0, 0), 0) is None


# ------------------------------------------------------------- falling R8
#: a staircase of unit supports: the slider at the top falls D, L, D, L, D (u = 1/4: L first)
STAIRS = [((2, 4), (2, 5), (1, 4)), ((1, 6), (1, 7), (0, 6)), ((3, 2), (3, 3), (2, 2)), ((2, 2), (2, 3), (1, 2)),
          ((5, 0), (5, 1), (4, 0)), ((3, 7), (3, 8), (2, 7)), ((3, 1), (3, 2), (2, 1)), ((3, 11), (3, 12), (2, 11))]


def _stairs(max_moves):
    state = build_hand_made(8, 13, STAIRS)
    sim = Simulation(state, stream=ReplayStream([0.25] * 10), effects=[Falling(max_moves)])
    trace = []
    return sim, lambda: sim.effect("falling").apply_rule(state[7], trace), trace


def test_r08_guard_trips_exactly_one_move_past_max_moves():
    sim, rule, trace = _stairs(5)
    rule()
    assert [d for d, _, _ in trace] == [D, L, D, L, D]  # vertical and diagonal moves both counted
    for limit in (4, 3, 2, 0):
        sim, rule, _ = _stairs(limit)
        with pytest.raises(RunawayError, match=rf"triangle 7 made more than {limit} moves"):
            rule()


def test_r08_guard_counts_every_move_of_a_two_move_fall():
    # D 1 onto the hypotenuse's top corner, then L 1 to the floor: two moves
    tris = [((1, 0), (1, 1), (0, 0)), ((1, 2), (1, 3), (0, 2))]
    for max_moves, ok in ((2, True), (1, False), (0, False)):
        state = build_hand_made(4, 4, tris)
        sim = Simulation(state, stream=ReplayStream([0.25]), effects=[Falling(max_moves)])
        state.push(1)
        if ok:
            sim.settle()
            assert state[1].vertices()[0] == (0, 0)
        else:
            with pytest.raises(RunawayError, match="triangle 1 made more than"):
                sim.settle()


def test_r08_trace_holds_every_move_vertical_ones_too():
    sim = falling_sim(4, 4, [((1, 0), (1, 1), (0, 0)), ((1, 2), (1, 3), (0, 2))], draws=[0.25])
    f = sim.effect("falling")
    trace = []
    cons = f.apply_rule(sim.state[1], trace)
    assert cons == (FLOOR, FLOOR, FLOOR)
    assert trace == [(D, 1, 0), (L, 1, 0)]


@pytest.mark.parametrize("b,first", [(2**52 - 1, L), (2**52, R), (0, L), (2**53 - 1, R)])
def test_r08_u_below_one_half_tries_l_first_and_one_half_tries_r(b, first):
    # a vee standing with its tip on the tip of an upside-down vee: D is blocked (the tip would
    # enter the lower one), both diagonals slide along a leg, so the draw alone picks the
    # direction (u = b / 2**53; u = 1/2 exactly is R)
    h = F(1, 2)
    low = ((1, 1), (1 - h, 1 - h), (1 + h, 1 - h))
    top = ((1, 1), (1 + h, 1 + h), (1 - h, 1 + h))
    sim = falling_sim(4, 4, [low, top], draws=[b, b, b, b])
    f = sim.effect("falling")
    t = sim.state[1]
    assert f.maxfall(t, D)[0] == 0 and f.maxfall(t, L)[0] > 0 and f.maxfall(t, R)[0] > 0
    trace = []
    f.apply_rule(t, trace)
    assert trace[0][0] == first
    assert sim.stream.tape[0][4] == first


# ---------------------------------------------------------------- sweeps
def test_sweep_reports_every_blocker_at_the_drop_and_the_floor():
    # a flat-bottomed slider lands flush on two flat tops at once: both are listed, the
    # smaller id is the one R9 records
    up1, up2 = ((1, 1), (1, 0), (2, 1)), ((2, 1), (2, 0), (3, 1))
    slider = ((F(5, 2), 3), (F(5, 2), 4), (F(3, 2), 3))
    st = build_hand_made(4, 5, [up1, up2, slider])
    f = Falling.detached(st)
    res = f.sweep(st[2], D)
    assert F(res.drop2, 2 * st.one) == 2 and res.blocker == 0 and not res.floor
    assert res.blockers == ((0, 0), (1, 0))
    assert f.maxfall(st[2], D) == (res.drop2, 0)
    res = f.sweep(st[0], D)
    assert res.drop2 == 0 and res.blocker == FLOOR and res.floor and res.blockers == ()
    res = f.sweep(st[2], L)  # down-left: past up1's corner, all the way to the floor
    assert (res.drop2, res.blocker) == f.maxfall(st[2], L) == (2 * 3 * st.one, FLOOR)
    assert res.floor and res.blockers == ()
    # a long diagonal across the seam of W = 2: the blocker is an image four periods away
    upper = ((0, 1), (0, 0), (1, 1))
    b = ((1, F(1, 2)), (1, 0), (F(3, 2), F(1, 2)))
    t = ((1, 8), (1, F(17, 2)), (F(1, 2), 8))
    st = build_hand_made(2, 10, [upper, b, t])
    f = Falling.detached(st)
    res = f.sweep(st[2], L)
    assert F(res.drop2, 2 * st.one) == F(15, 2) and res.blocker == 1 and not res.floor
    assert res.blockers == ((1, -4 * 2 * st.one),)
    res = f.sweep(st[2], D)
    assert F(res.drop2, 2 * st.one) == 7 and res.blocker == 0 and res.blockers == ((0, 0),)
    # the same fall in float64 (a kernel that is not native: its drops are real lengths)
    from triclast.kernel.modes import make_kernel

    fst = st.copy(make_kernel("float-eps"))
    res = Falling.detached(fst).sweep(fst[2], L)
    assert res.drop2 == 15.0 and res.blocker == 1 and [b for b, _ in res.blockers] == [1]


def test_sweep_of_a_detached_effect_leaves_the_state_alone():
    st = State.solid(3, 3)
    f = Falling.detached(st, max_moves=7)
    assert f.max_moves == 7 and f.state is st and f.stream is None and f.kernel is st.kernel
    before = {t.id: t.c for t in st}
    for t in st:
        for d in (D, L, R):
            res = f.sweep(t, d)
            assert res.drop2 == 0 and (res.blocker == FLOOR) == res.floor
            assert all(b != t.id for b, _ in res.blockers)
    assert {t.id: t.c for t in st} == before


def test_invalidate_forgets_candidates_after_another_triangle_moved():
    st = build_hand_made(4, 6, [((1, 0), (1, 1), (0, 0)), ((1, 4), (1, 5), (0, 4))])
    f = Falling.detached(st)
    assert f.maxfall(st[1], D) == (2 * 3, 0)  # onto the support's top corner, 3 below
    st.move(st[0], 0, 2)  # lift the support by 2 by hand (its R-tree box not updated yet)
    f.invalidate()
    assert f.maxfall(st[1], D) == (2 * 1, 0)


def test_overlapping_triangles_are_reported_by_id():
    # 8 lies inside 3, near 3's bottom-left: found by a query of 3's own box, nothing smaller
    big = ((3, 1), (3, 2), (2, 1))
    small = ((F(11, 4), 1), (F(11, 4), F(5, 4)), (F(5, 2), 1))
    st = build_hand_made(4, 4, [big, small], ids=[3, 8], validate=False)
    with pytest.raises(InvariantError, match="triangles 3 and 8 overlap: the state is not a valid packing"):
        Falling.detached(st).maxfall(st[3], D)
    with pytest.raises(InvariantError, match="triangles 8 and 3 overlap"):
        Falling.detached(st).maxfall(st[8], D)
    sc = Scene(nx=3, ny=3, iterations=3, fracture=False)
    assert sc.build_simulation().state.kernel is EXACT


def _compressed():
    """A compressed sample with every other triangle taken out (not settled): room to fall in every direction."""
    sc = Scene(nx=4, ny=6, iterations=30, seed=2, m=3.0, a=3.0, max_triangles=150)
    sim = sc.build_simulation()
    sim.initialise(30)
    sim.compress()
    st = sim.state
    for tid in sorted(st.tris)[::2]:
        st.remove(tid)
    return st


@pytest.mark.parametrize("mode", ["exact", "float-eps"])
def test_sweep_lists_exactly_the_images_met_at_the_drop(mode):
    """Falling.sweep's blockers against every triangle and every image, no R-tree (a compressed state)."""
    from triclast.kernel.modes import make_kernel

    st = _compressed()
    if mode != "exact":
        st = st.copy(make_kernel(mode))
    kernel = st.kernel
    f = Falling.detached(st)
    k = int(st.H // st.W) + 3
    met = far = 0
    for t in st:
        pairs = [(b, j * st.Wsc) for b in st for j in range(-k, k + 1) if b is not t]
        cands = kernel.candidates(st, t, pairs)
        for d in (D, L, R):
            res = f.sweep(t, d)
            assert (res.drop2, res.blocker) == f.maxfall(t, d)
            assert res.floor == (res.drop2 == 2 * t.s[2])
            assert res.blockers == tuple(kernel.contacts_at(st, t, d, cands, res.drop2)), (t.id, d)
            if not res.floor:
                assert res.blocker == min(b for b, _ in res.blockers)
            met += len(res.blockers)
            far += res.drop2 >= 2 * st.one and not res.floor
    assert met > 100 and far > 10  # blockers met after long falls, not only where triangles rest


def _open_overlap(c1, c2, ox=0):
    """Interiors overlap: the open projections meet on x, y, x + y and x - y (every edge normal of the model)."""
    return all(g < 0 for g in _axis_gaps(c1, c2, ox))


def test_overlaps_is_an_open_overlap_on_every_axis_with_any_image():
    n = 0
    for k, (_r1, c1, _r2, c2) in enumerate(PAIRS[::2]):
        for ox in (0, 1, -1, 16 * ((k % 5) - 2)):
            c2s = (c2[0] - ox, c2[1], c2[2] - ox, c2[3], c2[4] - ox, c2[5])  # its image +ox is where the lattice put it
            for dx in (-2, 0, 2):  # and some pairs pushed into each other
                c3 = (c2s[0] + dx, c2s[1], c2s[2] + dx, c2s[3], c2s[4] + dx, c2s[5])
                want = _open_overlap(c1, c3, ox)
                assert overlaps(supports(c1), supports(c3), ox) == want
                n += want
        assert overlaps(supports(c1), supports(c2)) == _open_overlap(c1, c2)  # the default: no shift
    assert n > 100


def test_r08_trace_and_move_count_when_the_first_diagonal_is_blocked():
    # u = 3/4 tries R first: blocked by the support's corner; the other direction, L, slides to the floor
    tris = [((1, 0), (1, 1), (0, 0)), ((1, 2), (1, 3), (0, 2))]
    sim = falling_sim(4, 4, tris, draws=[0.75])
    f = sim.effect("falling")
    trace = []
    assert f.step(sim.state[1], trace) == (FLOOR, FLOOR, FLOOR)
    assert trace == [(D, 1, 0), (L, 1, 0)] and f.moves == 2
    assert sim.stream.tape[0][4] == L
    sim = falling_sim(4, 4, tris, draws=[0.75])
    sim.state.push(1)
    sim.settle()
    assert sim.effect("falling").moves == 2  # what api.settle reports as the moves made


def test_record_all_keeps_what_a_loaded_state_recorded_and_records_the_rest():
    # 0 on the floor with a flat top, 1 flush on it (blocked in all three ways by 0), 2 alone on the floor
    tris = [((1, 1), (1, 0), (2, 1)), ((2, 1), (2, 2), (1, 1)), ((4, 0), (4, 1), (3, 0))]
    st = build_hand_made(4, 4, tris)
    f = Falling.detached(st)
    assert f.blocked(st[1]) == (0, 0, 0)
    st.record(st[0], (FLOOR, FLOOR, FLOOR))
    st.record(st[1], (FLOOR, 2, FLOOR))  # as a file recorded it: kept, not recomputed (R10 depends on it)
    f.record_all()
    assert st[1].cons == (FLOOR, 2, FLOOR) and st[2].cons == (FLOOR, FLOOR, FLOOR)
    st = build_hand_made(4, 4, tris)
    st.push(1)  # waiting on the unstable list: left for settling
    f = Falling.detached(st)
    f.record_all()
    assert st[1].cons is None and st[0].cons == st[2].cons == (FLOOR, FLOOR, FLOOR)
