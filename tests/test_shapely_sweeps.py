"""The certified Shapely kernel's sweep side (R7, ``sweeps="filter"``) trusts float64 exactly where its certificate says.

The float filter runs the exact kernel's sweep on float64 supports; one
comparison of the state's bit bounds certifies a whole sweep, else the
bounds of the sweep's own triangles, else each pair's own profile decides, and every other pair goes to the exact sweep,
counted by kind.  Each test here is built, with exact dyadic coordinates,
around one piece of that certificate that a mutant of
kernel/shapely_kernel.py broke without any earlier test noticing
(``bench/shapely_sweep_mutants.py``, docs/robustness.md): the documented
bounds at their exact boundary (a span of 50 bits certified, 51 not; a
finest unit of 2**-500 certified, 2**-501 not), the image shift's carry
bit at the seam, the bounds' upkeep while other triangles move and the
scale refines, the choice between a float and an exact candidate at the
same drop, and the contacts at a drop float64 cannot tell from its
neighbours.  Every answer is checked against the exact kernel.
"""

from __future__ import annotations

from fractions import Fraction as F

import pytest

from triclast.build import build_hand_made
from triclast.effects import Falling
from triclast.kernel.exact import EXACT
from triclast.kernel.shapely_kernel import RANGE_BITS, SPAN_BITS, SWEEP_BITS, SWEEP_COORD, ShapelyKernel
from triclast.kernel.sweep import D, L, R

HALF = F(1, 2)


def flat_top(x: F, y: F, leg: F = F(1)) -> tuple:
    """An axis-aligned triangle with its flat top at height *y* from *x* to *x* + *leg* (right angle top left)."""
    return (x, y), (x, y - leg), (x + leg, y)


def flat_bottom(x: F, y: F, leg: F = F(1)) -> tuple:
    """An axis-aligned triangle with its flat bottom at height *y* from *x* to *x* + *leg* (right angle bottom left)."""
    return (x, y), (x + leg, y), (x, y + leg)


def maxfall(width: int, tris: list, who: int, d: int = D):
    """(maxfall, blocker, fallbacks) of triangle *who* by the Shapely kernel, checked equal to the exact kernel's."""
    got = []
    for kernel in (EXACT, ShapelyKernel()):
        st = build_hand_made(width, 4, tris).copy(kernel)
        d2, blocker = Falling.detached(st).maxfall(st[who], d)
        got.append((F(d2, 2 * st.one), blocker))
    assert got[1] == got[0], f"shapely {got[1]} against the exact {got[0]}"
    return (*got[1], kernel.fallbacks)


@pytest.mark.parametrize("elsewhere", [[], [flat_bottom(12 + F(1, 2**60), F(0))]])
def test_r07_the_certified_span_is_50_bits(elsewhere):
    assert SPAN_BITS == 50
    # 2**-k above a flat top at height 1: the largest coordinate is below 4 (bit length k + 2 at the scale 2**-k)
    # and the finest bit is the gap's, so the span is k + 2: 48 is certified, 49 is counted, by the state's
    # bounds (which certify the whole sweep at once) and, with a triangle stored at 12 + 2**-60 far away (the
    # state's bounds then certify nothing), by the pair's own
    for k, certified in ((48, True), (49, False)):
        gap = F(1, 2**k)
        drop, blocker, fallbacks = maxfall(16, [flat_top(F(2), F(1)), flat_bottom(F(2), 1 + gap), *elsewhere], 1)
        assert (drop, blocker) == (gap, 0)
        assert dict(fallbacks) == ({} if certified else {SWEEP_BITS: 1}), (k, fallbacks)


def test_r07_the_certified_range_is_500_bits():
    assert RANGE_BITS == 500
    # two fragments of leg 2**-460 near the origin, 2**-k apart: a span of 43 bits, but the finest unit 2**-k
    # is k bits from 1: 500 is certified, 501 is counted (as a span the sweep may not trust)
    u = F(1, 2**460)
    for k, certified in ((500, True), (501, False)):
        gap = F(1, 2**k)
        drop, blocker, fallbacks = maxfall(8, [flat_top(4 * u, u, u), flat_bottom(4 * u, u + gap, u)], 1)
        assert (drop, blocker) == (gap, 0)
        assert dict(fallbacks) == ({} if certified else {SWEEP_BITS: 1}), (k, fallbacks)


@pytest.mark.parametrize("m", [1040, 1100])
def test_r07_fragments_below_float64s_smallest_number_fall_exactly(m):
    # legs 2**-m and a gap of 2**-(m + 40): a narrow span, but no float64 holds these numbers
    # (the smallest subnormal is 2**-1074): the range guard, not the span, sends the pair to the exact sweep
    u, gap = F(1, 2**m), F(1, 2 ** (m + 40))
    drop, blocker, fallbacks = maxfall(8, [flat_top(4 * u, u, u), flat_bottom(4 * u, u + gap, u)], 1)
    assert (drop, blocker) == (gap, 0)
    assert dict(fallbacks) == {SWEEP_COORD: 1}


@pytest.mark.parametrize("elsewhere", [[], [flat_bottom(3 + F(1, 2**60), F(0))]])
def test_r03_r07_across_the_seam_the_image_shift_carries_a_bit(elsewhere):
    # W = 7: a faller sticking out over the seam (x from 6.5 to 7.5) lands 2**-k onto the image of a triangle
    # stored at x 0..1, shifted by 7 to x 7..8: the image's 8 has one bit more than W or any stored coordinate
    # (k + 4 at the scale 2**-k), so the span is k + 4 only with that carry: 46 is certified, 47 is counted,
    # by the state's bounds and, with a fragment of fine bits stored at x 3 + 2**-60, by the sweep's own
    for k, certified in ((46, True), (47, False)):
        gap = F(1, 2**k)
        drop, blocker, fallbacks = maxfall(7, [flat_top(F(0), F(1)), flat_bottom(F(13, 2), 1 + gap), *elsewhere], 1)
        assert (drop, blocker) == (gap, 0)
        assert dict(fallbacks) == ({} if certified else {SWEEP_BITS: 1}), (k, fallbacks)


def test_r07_far_from_a_fragment_of_fine_bits_a_sweep_is_certified_by_its_own_bounds():
    # the fragment stored at 12 + 2**-60 (no float64) widens the state's bounds past 50 bits, so they certify
    # no sweep; a faller 2**-k above a flat top far from it (a span of k + 2, as above) is then certified
    # whole by the bounds of its own sweep, which hold every pair's profile: at 48, not at 49, and never
    # with the fragment among the candidates (each pair's own profile then decides, and the exact sweep)
    for k, certified in ((48, True), (49, False)):
        kernel = ShapelyKernel()
        st = build_hand_made(16, 4, [flat_top(F(2), F(1)), flat_bottom(F(2), 1 + F(1, 2**k)),
                                     flat_bottom(12 + F(1, 2**60), F(0))]).copy(kernel)
        t = st[1]
        near = kernel.candidates(st, t, [(st[0], 0), (t, 0)])
        store = kernel._floats(st)
        assert not store.ok
        assert store.certifies(store.sups[t.id], near.floats) is certified, k
        assert not store.certifies(store.sups[t.id], kernel.candidates(st, t, [(st[0], 0), (st[2], 0)]).floats)
        assert kernel.first_contact(st, t, D, near) == EXACT.first_contact(st, t, D, EXACT.candidates(st, t, [(st[0], 0)]))
        assert dict(kernel.fallbacks) == ({} if certified else {SWEEP_BITS: 1}), (k, kernel.fallbacks)


def test_r03_r07_the_exact_fallback_across_the_seam_takes_the_image_shift():
    # the same landing 2**-60 above the image: no float64 holds 1 + 2**-60, so the exact sweep decides,
    # on the image (shifted by W), not on the stored triangle, which lies 6 units away
    gap = F(1, 2**60)
    drop, blocker, fallbacks = maxfall(7, [flat_top(F(0), F(1)), flat_bottom(F(13, 2), 1 + gap)], 1)
    assert (drop, blocker) == (gap, 0)
    assert dict(fallbacks) == {SWEEP_COORD: 1}


def test_r03_r07_the_fallback_kind_is_the_images():
    # a fragment (leg 2**-8) stored at x = 2**-60: every coordinate it stores is a float64 (53 bits at most),
    # but its image across the seam, at 7 + 2**-60, is none: 'beyond float64', not 'arithmetic not exact'
    e, leg = F(1, 2**60), F(1, 2**8)
    drop, blocker, fallbacks = maxfall(7, [flat_top(e, leg, leg), flat_bottom(F(13, 2), HALF)], 1)
    assert (drop, blocker) == (HALF - leg, 0)
    assert dict(fallbacks) == {SWEEP_COORD: 1}


def test_r07_a_fine_fragment_at_rest_stays_uncertified_while_others_move():
    # A stores 2 + 2**-60 (no float64); the faller's corner at x = 3 meets A's hypotenuse 2**-60 above the
    # floor.  A third triangle moves first: the state's bounds must still hold A's bits afterwards, or the
    # float sweep (A's 3 + 2**-60 rounded to 3, no overlap in x) lets the faller through to the floor
    e = F(1, 2**60)
    tris = [flat_bottom(2 + e, F(0)), flat_bottom(F(3), F(1)), flat_bottom(F(6), F(2))]
    got = []
    for kernel in (EXACT, ShapelyKernel()):
        st = build_hand_made(8, 4, tris).copy(kernel)
        fall = Falling.detached(st)
        fall.move(st[2], D, fall.maxfall(st[2], D)[0])
        d2, blocker = fall.maxfall(st[1], D)
        got.append((F(d2, 2 * st.one), blocker))
    assert got[1] == got[0] == (1 - e, 0)
    assert dict(kernel.fallbacks) == {SWEEP_COORD: 1}


def test_r02_r07_a_move_that_refines_the_scale_rebuilds_the_bounds():
    # a "\\" faller meets a "\\" obstacle head-on after 3/2 + 2**-49 moving L: the move refines the scale from
    # 2**-48 to 2**-49 (R2).  Before it the span is 50 bits (certified); after it the obstacle's 2 has
    # bit length 51 and the faller's finest bit is 2**-49: a span of 51, which the following sweeps count
    e = F(1, 2**48)
    tris = [((0, 1), (1, 1), (0, 2)), ((3 + e, 3), (2 + e, 3), (3 + e, 2))]
    got = []
    for kernel in (EXACT, ShapelyKernel()):
        st = build_hand_made(6, 4, tris).copy(kernel)
        fall = Falling.detached(st)
        d2, blocker = fall.maxfall(st[1], L)
        fall.move(st[1], L, d2)
        assert st.scale == 49
        if kernel is not EXACT:
            assert not kernel.fallbacks  # the first sweep was certified
        got.append([(F(x, 2 * st.one), b) for x, b in (fall.maxfall(st[1], d) for d in (D, L, R))])
    assert got[1] == got[0]
    assert set(kernel.fallbacks) == {SWEEP_BITS}


# ------------------------------------------------------------------ equal drops, and the contacts at a drop
def everything(state, t):
    """Every other triangle image near enough to matter, as the R-tree proposes them."""
    W = state.Wsc
    return [(b, ox) for b, ox in state.neighbours((-W, 0, 2 * W, state.top() + state.one)) if b is not t]


def first_contacts(tris, ids=None):
    """(maxfall, blocker, contacts at it) of triangle 0 moving down, by both kernels (and the Shapely one)."""
    got = []
    for kernel in (EXACT, ShapelyKernel()):
        st = build_hand_made(8, 4, tris, ids=ids).copy(kernel)
        t = st[0]
        cands = kernel.candidates(st, t, everything(st, t))
        d2, blocker = kernel.first_contact(st, t, D, cands)
        got.append((F(d2, 2 * st.one), blocker, kernel.contacts_at(st, t, D, cands, d2)))
    return got, kernel


@pytest.mark.parametrize("ids", [[0, 1, 2], [0, 2, 1]])
def test_r07_at_equal_drops_the_smallest_id_blocks_float_or_exact(ids):
    # the faller's flat bottom (x 2..3, height 2) lands on two flat tops at height 1 at once: A (x 1.5..2.5,
    # certified) and B (x 2.5 + 2**-60.., no float64: the exact sweep's); with either id order the smallest wins
    e = F(1, 2**60)
    tris = [flat_bottom(F(2), F(2)), flat_top(1 + HALF, F(1)), flat_top(2 + HALF + e, F(1))]
    got, kernel = first_contacts(tris, ids)
    assert got[1] == got[0] == (1, 1, [(1, 0), (2, 0)])
    assert kernel.fallbacks[SWEEP_COORD] > 0


def test_r07_a_drop_float64_rounds_onto_another_is_not_a_contact():
    # A's flat top at height 1 blocks after 1; a fragment's flat top at 1 - 2**-60 would block after 1 + 2**-60,
    # which float64 rounds to 1: it is no contact at the drop (its exact answer says so, not its float one)
    e = F(1, 2**60)
    got, kernel = first_contacts([flat_bottom(F(2), F(2)), flat_top(1 + HALF, F(1)), flat_top(2 + HALF, 1 - e, HALF)])
    assert got[1] == got[0] == (1, 1, [(1, 0)])


def test_r07_a_drop_float64_cannot_hold_meets_no_certified_candidate():
    # the fragment's flat top at 1 + 2**-60 blocks first, after 1 - 2**-60; float64 rounds that drop to 1, where
    # A (certified, exact) would meet the faller: A is no contact at the true drop
    e = F(1, 2**60)
    got, kernel = first_contacts([flat_bottom(F(2), F(2)), flat_top(1 + HALF, F(1)), flat_top(2 + HALF, 1 + e, HALF)])
    assert got[1] == got[0] == (1 - e, 2, [(2, 0)])


def test_r07_one_sweep_decision_per_pair():
    st = build_hand_made(8, 4, [flat_bottom(F(2), F(2)), flat_top(1 + HALF, F(1)), flat_top(2 + HALF, F(1))])
    k = ShapelyKernel()
    st = st.copy(k)
    t = st[0]
    pairs = everything(st, t)
    cands = k.candidates(st, t, pairs)
    d2, _ = k.first_contact(st, t, D, cands)
    assert k.decisions["sweep"] == len(pairs)
    k.contacts_at(st, t, D, cands, d2)
    assert k.decisions["sweep"] == 2 * len(pairs)
