"""The certified Shapely kernel's GEOS sweeps (R7, ``sweeps="geos"``) trust float64 exactly where the certificate says.

With ``sweeps="geos"`` a fall is decided by GEOS's ``relate_pattern`` on
the region the falling triangle sweeps, and each blocker's entry drop is
computed in float64 from the vertices; a pair is trusted only when its
bits, the swept region's far end included, span at most 50 and stay within
500 of 1, and every other pair goes to the exact sweep, counted by kind.
Each test here is built, with exact dyadic coordinates, around one piece of
that path that a mutant of kernel/shapely_kernel.py broke without any
earlier test noticing (``bench/shapely_geos_sweep_mutants.py``,
docs/robustness.md).  Every answer is checked against the exact kernel.
"""

from __future__ import annotations

import math
from fractions import Fraction as F

import pytest

from triclast.build import build_hand_made
from triclast.effects import Falling
from triclast.kernel.exact import EXACT
from triclast.kernel.shapely_kernel import RANGE_BITS, SPAN_BITS, SWEEP_BITS, SWEEP_COORD, SWEEP_GRID, ShapelyKernel
from triclast.kernel.sweep import D, L, R
from triclast.state import FLOOR

HALF = F(1, 2)
E60 = F(1, 2**60)


def flat_top(x: F, y: F, leg: F = F(1)) -> tuple:
    """An axis-aligned triangle with its flat top at height *y* from *x* to *x* + *leg* (right angle top left)."""
    return (x, y), (x, y - leg), (x + leg, y)


def flat_bottom(x: F, y: F, leg: F = F(1)) -> tuple:
    """An axis-aligned triangle with its flat bottom at height *y* from *x* to *x* + *leg* (right angle bottom left)."""
    return (x, y), (x + leg, y), (x, y + leg)


def maxfall(width: int, tris: list, who: int, d: int = D, height: int = 4):
    """(maxfall, blocker, fallbacks) of triangle *who* by the GEOS sweeps, checked equal to the exact kernel's.

    The fallbacks are the maxfall's; the sweep's contacts at that drop (every image met there, which the
    kernel decides once more) are checked equal too.
    """
    got = []
    for kernel in (EXACT, ShapelyKernel(sweeps="geos")):
        st = build_hand_made(width, height, tris).copy(kernel)
        fall = Falling.detached(st)
        d2, blocker = fall.maxfall(st[who], d)
        fallbacks = {} if kernel is EXACT else dict(kernel.fallbacks)
        got.append((F(d2, 2 * st.one), blocker, fall.sweep(st[who], d).blockers))
    assert got[1] == got[0], f"shapely sweeps=geos {got[1]} against the exact {got[0]}"
    return (*got[1][:2], fallbacks)



def first_contact(width: int, tris: list, who: int, d: int = D):
    """(drop, blocker, fallbacks) of one sweep of *who* against every other stored triangle (no image) by the GEOS
    sweeps, checked equal to the exact kernel's."""
    got = []
    for kernel in (EXACT, ShapelyKernel(sweeps="geos")):
        st = build_hand_made(width, 4, tris).copy(kernel)
        t = st[who]
        pairs = [(b, 0) for b in st if b is not t]
        d2, blocker = kernel.first_contact(st, t, d, kernel.candidates(st, t, pairs))
        got.append((F(d2, 2 * st.one), blocker))
    assert got[1] == got[0], f"shapely sweeps=geos {got[1]} against the exact {got[0]}"
    return (*got[1], dict(kernel.fallbacks))

# ------------------------------------------------------------------------------ the certificate's span
def test_r07_the_swept_regions_far_end_counts_in_the_50_bit_span():
    assert SPAN_BITS == 50
    # 2**-k above a flat top at height 1 (x from 2 to 3): the swept region reaches 2 + 2**-k down, so its far end
    # has coordinates up to 3 + 2 + 2**-k, bit length k + 3 at the scale 2**-k: 47 is certified, 48 is counted
    # (one bit earlier than the float filter, whose supports never leave the stored triangles)
    for k, certified in ((47, True), (48, False)):
        gap = F(1, 2**k)
        drop, blocker, fallbacks = maxfall(16, [flat_top(F(2), F(1)), flat_bottom(F(2), 1 + gap)], 1)
        assert (drop, blocker) == (gap, 0)
        assert fallbacks == ({} if certified else {SWEEP_BITS: 1}), (k, fallbacks)


def test_r07_a_pair_is_certified_on_its_own_span_when_the_set_is_not():
    # the same landing with a fragment (leg 1/4) stored 2**-60 above the floor under the flat top's hypotenuse,
    # in the faller's shadow (a candidate no float64 holds): the whole set is refused at once, and each pair
    # decides on its own bits, the faller's and the far end's included: the landing pair is certified at 47 and
    # counted at 48, the fragment counted as beyond float64
    e = F(1, 2**60)
    for k, certified in ((47, True), (48, False)):
        gap = F(1, 2**k)
        tris = [flat_top(F(2), F(1)), flat_bottom(F(2), 1 + gap), ((F(3), e), (F(3), e + F(1, 4)), (F(11, 4), e))]
        drop, blocker, fallbacks = maxfall(16, tris, 1)
        assert (drop, blocker) == (gap, 0)
        assert fallbacks == ({SWEEP_COORD: 1} if certified else {SWEEP_COORD: 1, SWEEP_BITS: 1}), (k, fallbacks)



def lower_slash(x: F, y: F, leg: F = F(1)) -> tuple:
    """A triangle with its flat bottom at height *y* from *x* to *x* + *leg* and its vertical leg on the right."""
    return (x + leg, y), (x + leg, y + leg), (x, y)


@pytest.mark.parametrize("fine", ["candidate", "faller"])
def test_r07_the_whole_sets_span_counts_each_candidates_own_bits_and_the_largest_magnitude(fine):
    # a fragment (leg 1/16, flat bottom at 1/2 over x 3.25..3.3125) falls onto the hypotenuse of a unit triangle
    # over x 3..4, with a narrow fragment at rest beside it among the candidates; at the scale 2**-48 the faller's coordinates and the swept
    # region's far end stay below 4 (50 bits), the unit triangle's right leg is at 4 (51 bits).  Put 2**-48 in
    # the unit triangle and it spans 51 bits alone; put it in the faller and the pair spans the faller's finest
    # bit to the triangle's largest magnitude: either way that pair is counted, however narrow the fragment at rest
    e, leg = F(1, 2**48), F(1, 16)
    big, faller = (lower_slash(3 + e, F(0)), flat_bottom(F(13, 4), HALF, leg)) if fine == "candidate" else \
        (lower_slash(F(3), F(0)), flat_bottom(F(13, 4) + e, HALF, leg))
    drop, blocker, fallbacks = first_contact(8, [big, faller, flat_top(F(3), F(1, 4), leg)], 1)
    assert (drop, blocker) == (F(3, 16) + (e if fine == "candidate" else -e), 0)
    assert fallbacks == {SWEEP_BITS: 1}


@pytest.mark.parametrize("k, certified", [(47, True), (48, False)])
def test_r07_the_swept_regions_far_end_brings_its_finest_bit_into_the_span(k, certified):
    # a fragment (leg 1/16, flat bottom at 7/2 over x 0.75..0.8125) under the hypotenuse of a unit triangle
    # whose flat top is at 17/4 falls onto a piece whose bottom, at 25/8 + 2**-k, is the lowest of the
    # candidates: the swept region reaches down there, so its far end has the bit 2**-k that no coordinate of
    # the faller has.  At the scale 2**-48 the faller and the far end stay below 4 (50 bits), the unit
    # triangle's top is at 17/4 (51 bits): with the far end's 2**-48 that pair spans 51 bits and is counted
    gap = F(1, 2**k)
    tris = [flat_top(F(0), F(17, 4)), flat_bottom(F(3, 4), F(7, 2), F(1, 16)), flat_top(F(3, 4), F(27, 8) + gap, F(1, 4))]
    drop, blocker, fallbacks = maxfall(8, tris, 1, height=6)
    assert (drop, blocker) == (F(1, 8) - gap, 2)
    assert fallbacks == ({} if certified else {SWEEP_BITS: 1})

def test_r07_the_certified_range_is_500_bits():
    assert RANGE_BITS == 500
    # two fragments of leg 2**-460 near the origin, 2**-k apart: a span of 43 bits, but the finest unit 2**-k is
    # k bits from 1: 500 is certified, 501 is counted (as a span the sweep may not trust)
    u = F(1, 2**460)
    for k, certified in ((500, True), (501, False)):
        gap = F(1, 2**k)
        drop, blocker, fallbacks = maxfall(8, [flat_top(4 * u, u, u), flat_bottom(4 * u, u + gap, u)], 1)
        assert (drop, blocker) == (gap, 0)
        assert fallbacks == ({} if certified else {SWEEP_BITS: 1}), (k, fallbacks)


# ------------------------------------------------------------------------------ the exact fallback
def test_r03_r07_the_exact_fallback_across_the_seam_takes_the_image_shift():
    # W = 7: a faller sticking out over the seam (x from 6.5 to 7.5) lands 2**-60 onto the image of a triangle
    # stored at x 0..1; no float64 holds 1 + 2**-60, so the exact sweep decides, on the image (shifted by W),
    # not on the stored triangle, which lies 6 units away (without the shift the faller would reach the floor)
    gap = F(1, 2**60)
    drop, blocker, fallbacks = maxfall(7, [flat_top(F(0), F(1)), flat_bottom(F(13, 2), 1 + gap)], 1)
    assert (drop, blocker) == (gap, 0)
    assert fallbacks == {SWEEP_COORD: 1}


# ------------------------------------------------------------------------------ R7's tie: the smallest id
@pytest.mark.parametrize("order", [0, 1])
def test_r07_at_equal_drops_the_smallest_id_blocks_among_geos_answers(order):
    # a unit flat bottom over x 1.5..2.5 lands 1/2 down on two flat tops at once (x 1..2 and 2..3), both certified
    tops = [flat_top(F(1), F(1)), flat_top(F(2), F(1))]
    drop, blocker, fallbacks = maxfall(8, [*tops[::1 - 2 * order], flat_bottom(F(3, 2), F(3, 2))], 2)
    assert (drop, blocker, fallbacks) == (HALF, 0, {})



@pytest.mark.parametrize("order", [0, 1])
def test_r07_at_equal_drops_the_smallest_id_blocks_whichever_geos_meets_first(order):
    # the same flat bottom lands 1/2 down on a flat top (x 1..2) and, with its corner, on the hypotenuse of a
    # triangle over x 2..3 whose top is 1/2 higher: that one's lower bound is 0, the flat top's 1/2, so GEOS
    # is asked about it first; found at 1/2, the scan must still reach the flat top at the same drop
    pair = [flat_top(F(1), F(1)), lower_slash(F(2), HALF)]
    drop, blocker, fallbacks = maxfall(8, [*pair[::1 - 2 * order], flat_bottom(F(3, 2), F(3, 2))], 2)
    assert (drop, blocker, fallbacks) == (HALF, 0, {})

@pytest.mark.parametrize("order", [0, 1])
def test_r07_at_equal_drops_the_smallest_id_blocks_among_exact_fallbacks(order):
    # the same landing 2**-60 higher: no coordinate there is a float64, both pairs go to the exact sweep
    tops = [flat_top(F(1), 1 + E60), flat_top(F(2), 1 + E60)]
    drop, blocker, fallbacks = maxfall(8, [*tops[::1 - 2 * order], flat_bottom(F(3, 2), 1 + E60 + HALF)], 2)
    assert (drop, blocker, fallbacks) == (HALF, 0, {SWEEP_COORD: 2})


@pytest.mark.parametrize("order", [0, 1])
def test_r07_at_equal_drops_the_smallest_id_blocks_whichever_side_decided_it(order):
    # one flat top certified (x 1..2), the other stored at 2 + 2**-60 (the exact sweep's): both met 1/2 down,
    # the smallest id blocks whether GEOS or the exact sweep found it (the scan must start from the exact best,
    # and reach as far as that drop, its own float included)
    tops = [flat_top(F(1), F(1)), flat_top(2 + E60, F(1))]
    drop, blocker, fallbacks = maxfall(8, [*tops[::1 - 2 * order], flat_bottom(F(3, 2), F(3, 2))], 2)
    assert (drop, blocker, fallbacks) == (HALF, 0, {SWEEP_COORD: 1})


# ------------------------------------------------------------------------------ the count
def test_one_sweep_decision_per_pair_and_none_when_nothing_lies_below():
    k = ShapelyKernel(sweeps="geos")
    st = build_hand_made(8, 4, [flat_top(F(1), F(1)), flat_top(F(2), F(1)), flat_bottom(F(3, 2), F(3, 2))]).copy(k)
    t, pairs = st[2], [(st[0], 0), (st[1], 0)]
    assert k.first_contact(st, t, D, k.candidates(st, t, pairs)) == (st.one, 0)   # doubled: 1/2 down
    assert k.decisions["sweep"] == 2
    assert k.contacts_at(st, t, D, k.candidates(st, t, pairs), st.one) == [(0, 0), (1, 0)]
    assert k.decisions["sweep"] == 4
    # a triangle resting on the faller (its bottom at the faller's top) can never be met: nothing to decide
    k = ShapelyKernel(sweeps="geos")
    st = build_hand_made(8, 4, [flat_top(F(1), F(1)), flat_bottom(F(1), F(1))]).copy(k)
    assert k.first_contact(st, st[0], D, k.candidates(st, st[0], [(st[1], 0)])) == (None, None)
    assert k.decisions["sweep"] == 0 and not k.fallbacks


# ------------------------------------------------------------------------------ the contact events
def vee(px: F, py: F, a: F) -> tuple:
    """An odd-generation triangle standing on its right-angle vertex P (legs (a, a) and (-a, a))."""
    return (px, py), (px + a, py + a), (px - a, py + a)


def caret(px: F, py: F, a: F) -> tuple:
    """An odd-generation triangle with its right-angle vertex P on top (legs (-a, -a) and (a, -a))."""
    return (px, py), (px - a, py - a), (px + a, py - a)


def test_r07_a_vertex_on_a_vertex_is_a_contact_event():
    # a vee standing with its apex on a caret's apex: falling D the two wedges cut into each other at once
    # (blocked by 0), moving L or R the vee's leg slides along the caret's (boundaries only) down to the floor.
    # The first contact is a vertex on the end of an edge, both ways: GEOS's "blocks" must find it as an event
    # (never counted as GEOS without a contact event)
    tris = [caret(HALF, F(1), HALF), vee(HALF, F(1), HALF)]
    assert maxfall(4, tris, 1, D) == (0, 0, {})
    assert maxfall(4, tris, 1, L) == (1, FLOOR, {})
    assert maxfall(4, tris, 1, R) == (1, FLOOR, {})


def test_r07_a_vertex_at_the_end_of_an_edge_is_a_contact_event():
    # the vee's apex on the corner (1, 1) of a flat top over x 0..1: D and L cut into it at once; moving R its
    # leg lies on the line through the corner and it passes to the floor
    tris = [flat_top(F(0), F(1)), vee(F(1), F(1), HALF)]
    assert maxfall(4, tris, 1, D) == (0, 0, {})
    assert maxfall(4, tris, 1, L) == (0, 0, {})
    assert maxfall(4, tris, 1, R) == (1, FLOOR, {})


# ------------------------------------------------------------------------------ the grid
def _entry_with_faller_nudged(certify: bool, nudge: F):
    """The kernel's entry of a unit flat bottom 1/2 above a flat top, its float vertices moved up by *nudge*."""
    k = ShapelyKernel(certify=certify, sweeps="geos")
    st = build_hand_made(8, 4, [flat_top(F(1), F(1)), flat_bottom(F(1), F(3, 2))]).copy(k)
    t = st[1]
    cands = k.candidates(st, t, [(st[0], 0)])
    xy = k.polygon(st, t).exterior.coords
    txy = tuple(v + (float(nudge) if i % 2 else 0.0) for p in list(xy)[:3] for i, v in enumerate(p))
    return k, st, k._entry(st, t, D, cands, 0, txy, 0, math.inf)


def test_r07_a_certified_entry_off_the_grid_goes_to_the_exact_sweep_and_is_counted():
    # never seen in a run (a certified entry is a difference of exact coordinates), so asked directly: the float
    # vertices a quarter of the grid's unit off, the entry 1/2 + 2**-(S+2) is no doubled drop at the scale S
    k, st, lo = _entry_with_faller_nudged(True, F(1, 2 ** (1 + 2)))
    assert st.scale == 1
    assert lo == st.one and dict(k.fallbacks) == {SWEEP_GRID: 1}   # the exact sweep's doubled 1/2


def test_shapely_float_rounds_an_entry_to_the_nearest_point_of_the_grid():
    # uncertified, the same entry is rounded to the nearest doubled drop (a unit of 1/4 at S = 1), up as well as
    # down, and never counted: 1/2 + 1/16 is 2.25 units, 1/2 + 3/16 is 2.75, 1/2 - 3/16 is 1.25
    for nudge, want in ((F(1, 16), 2), (F(3, 16), 3), (-F(3, 16), 1)):
        k, st, lo = _entry_with_faller_nudged(False, nudge)
        assert (lo, dict(k.fallbacks)) == (want, {}), nudge
