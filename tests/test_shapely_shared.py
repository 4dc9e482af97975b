"""The shared pieces of the Shapely kernel: bit profiles that count every magnitude, floats that never round to 0.

A pair is certified when its integers, from the lowest set bit to the bit
length of the largest magnitude, span at most 50 bits
(``triclast.kernel.shapely_kernel.SPAN_BITS``).  A stored triangle's
largest magnitude is never a negative x (its y reaches at least its leg,
and P.x >= 0, R3), but the image of a triangle stored near x = W, shifted
left by W, lies at negative x, where its most negative coordinate can be
the largest magnitude of the pair; and a pair's lowest bit is its own,
not the state's grid.  A coordinate beyond float64's range is infinite in
the kernel's floats (never certified), not a silent 0.  Each test is
written against a mutant of bench/shapely_shared_mutants.py that the
Shapely kernel's tests let through (docs/robustness.md); every answer
against the exact kernel.
"""

from __future__ import annotations

import math
from fractions import Fraction as F

import pytest

from triclast.build import build_hand_made
from triclast.kernel.exact import EXACT
from triclast.kernel.shapely_kernel import CONTACT_BITS, ShapelyKernel


@pytest.mark.parametrize("k, certified", [(52, True), (53, False)])
def test_r15_an_image_left_of_the_seam_counts_its_negative_coordinates_in_the_span(k, certified):
    # W = 4: a fragment of leg 1/16 stored across the seam, x from -1/16 to 0 on the floor, and one stored at
    # x 3.875..3.9375, 2**-k above the floor, whose image (shifted by -4) ends at x = -1/16 beside the first's
    # corner: in contact.  The pair's largest magnitude is the image's -1/8 (S - 2 bits at the scale 2**-S,
    # one more than any positive coordinate), its finest bit 2**-k: a span of k - 2, 50 certified, 51 counted
    e = F(1, 2**k)
    leg = F(1, 16)
    tris = [((F(0), F(0)), (F(0), leg), (-leg, F(0))), ((4 - 2 * leg, e), (4 - leg, e), (4 - 2 * leg, e + leg))]
    eps = F(1, 4)
    got = []
    for kernel in (EXACT, ShapelyKernel()):
        st = build_hand_made(4, 2, tris).copy(kernel)
        got.append({frozenset((a, b)) for a, bs in kernel.contacts_of(st, sorted(st.tris), eps) for b in bs})
    assert got[1] == got[0] == {frozenset((0, 1))}, got
    assert dict(kernel.fallbacks) == ({} if certified else {CONTACT_BITS: 1}), kernel.fallbacks


def test_r22_a_pairs_lowest_bit_is_its_own_not_the_states_grid():
    # a unit triangle resting flat on another's flat top, in a state whose scale is 2**-60 for a fragment far away: the pair's
    # integers are multiples of 2**60, its span a few bits, so GEOS decides what it rests on (nothing counted)
    far = F(1, 2**60)
    tris = [((F(0), F(1)), (F(0), F(0)), (F(1), F(1))), ((F(0), F(1)), (F(1), F(1)), (F(0), F(2))),
            ((6 + far, F(0)), (6 + far + F(1, 4), F(0)), (6 + far, F(1, 4)))]
    got = []
    for kernel in (EXACT, ShapelyKernel()):
        st = build_hand_made(8, 4, tris).copy(kernel)
        assert st.scale == 60
        got.append(kernel.supports(st, st[1], [(st[0], 0)]))
    assert got[1] == got[0] and [s[:2] for s in got[0]] == [(0, 0)], got
    assert not kernel.fallbacks, kernel.fallbacks


def test_r2_a_coordinate_beyond_float64_is_infinite_in_the_kernels_polygon_not_zero():
    # a triangle whose top is at 2**1100: no float64 holds it, and the kernel's polygon (what a notebook draws
    # and every GEOS question would get) says so with infinities, never by collapsing onto the floor at 0
    y = F(2**1100)
    k = ShapelyKernel()
    st = build_hand_made(4, 2**1100 + 4, [((F(0), y), (F(0), y - 1), (F(1), y))]).copy(k)
    assert k.polygon(st, st[0]).bounds == (0.0, math.inf, 1.0, math.inf)
