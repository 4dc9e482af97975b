"""Hypothesis strategies: random valid hand-made scenes.

A scene is a width W and a list of right-isosceles triangles (P, Q, R) of
random generations at random dyadic places that do not overlap (checked
with the brute-force oracle's exact areas, wrap-around images included,
never with triclast).  Placements snap to a coarse dyadic grid so that
contacts, shared edges, slides and corners are common, and some are nudged
by one unit of a much finer scale (down to 2**-64) so that near-contacts
and one-ulp gaps are common too.
"""

from __future__ import annotations

from fractions import Fraction as F

from hypothesis import strategies as st

import bruteforce as bf

# leg PQ directions for even and odd generations; PR is PQ turned +90 degrees (CCW)
_AXIS = ((1, 0), (0, 1), (-1, 0), (0, -1))
_DIAG = ((1, 1), (-1, 1), (-1, -1), (1, -1))


def make_triangle(px, py, r, orient):
    """(P, Q, R) of generation *r* (leg 2**(-r/2)) with right angle at P and leg PQ in *orient* (0..3)."""
    if r % 2 == 0:
        leg = F(1, 2 ** (r // 2))
        ux, uy = _AXIS[orient]
    else:
        leg = F(1, 2 ** ((r + 1) // 2))  # the diagonal step (a, a) has length a sqrt 2
        ux, uy = _DIAG[orient]
    qx, qy = px + ux * leg, py + uy * leg
    rx, ry = px - uy * leg, py + ux * leg
    return ((F(px), F(py)), (qx, qy), (rx, ry))


def lift_to_floor(tri):
    """Shift *tri* up so that its lowest vertex is at y >= 0."""
    low = min(p[1] for p in tri)
    return bf.shift(tri, 0, -low) if low < 0 else tri


@st.composite
def triangle_spec(draw, width, max_gen=6, min_gen=0, height=4, grid_bits=3, nudge=True):
    r = draw(st.integers(min_gen, max_gen))
    orient = draw(st.integers(0, 3))
    g = draw(st.integers(0, grid_bits))
    cells = 2**g
    px = F(draw(st.integers(0, width * cells - 1)), cells)
    py = F(draw(st.integers(0, height * cells)), cells)
    if nudge and draw(st.integers(0, 4)) == 0:
        bits = draw(st.sampled_from([8, 20, 40, 53, 64]))
        px += F(draw(st.integers(-2, 2)), 2**bits)
        py += F(draw(st.integers(0, 2)), 2**bits)
    return lift_to_floor(make_triangle(px, py, r, orient))


def place(width, candidates):
    """Keep the candidates that overlap none kept before (nor their own images)."""
    kept = []
    for tri in candidates:
        ok = not any(bf.overlap_area(tri, bf.shift(tri, k * width)) > 0 for k in (-1, 1))
        if ok:
            for other in kept:
                if any(bf.overlap_area(tri, bf.shift(other, k * width)) > 0 for k in bf._images(tri, other, width, 0)):
                    ok = False
                    break
        if ok:
            kept.append(tri)
    return kept


@st.composite
def scenes(draw, widths=(2, 3, 4), max_tris=7, max_gen=6, min_gen=0, height=4, grid_bits=3, nudge=True):
    """(W, [triangle, ...]): a valid hand-made scene with at least one triangle."""
    width = draw(st.sampled_from(widths))
    cands = draw(
        st.lists(triangle_spec(width, max_gen, min_gen, height, grid_bits, nudge), min_size=1, max_size=max_tris)
    )
    return width, place(width, cands)


def draws(max_size=400):
    """53-bit draws b (u = b / 2**53) for a ReplayStream."""
    return st.lists(st.integers(0, 2**53 - 1), min_size=max_size, max_size=max_size)


def to_points(tri):
    """Vertices as 'num/den' strings, as a scene file would hold them."""
    return tuple((f"{x.numerator}/{x.denominator}", f"{y.numerator}/{y.denominator}") for x, y in tri)
