"""R13's areas are exact: kernel/area.py against an independent polygon clipper in Fractions.

The porosity profiles, void ratios and grading curves of R13 are sums of
triangle areas inside horizontal bands and rectangles, computed by
:mod:`triclast.kernel.area` in integers (``band_areas``, ``band_parts``)
or Fractions (``area_below``, ``clip_area``).  Each test here compares
them, for model triangles of every orientation and generation, with the
area of the triangle clipped by the region (Sutherland-Hodgman on exact
Fractions, tests/bruteforce.py, which shares no code with the kernel),
at the heights where the formulas change: a band boundary at a vertex, at
the middle vertex, inside, outside, a triangle wholly inside one band or
starting exactly on a boundary, and bounds that are not dyadic (0.1 H).
Written against the mutants of bench/area_mutants.py (docs/robustness.md).
"""

from __future__ import annotations

from fractions import Fraction as F

from hypothesis import assume, given
from hypothesis import strategies as st

import bruteforce as bf
import strategies as sg
from triclast.kernel.area import area_below, band_areas, band_parts, clip_area

S = 8  # every triangle below has its coordinates on the grid 2**-S
ONE = 1 << S


def coords(tri) -> tuple[int, ...]:
    """The six integers of a triangle of Fractions at the scale S."""
    out = tuple(v * ONE for p in tri for v in p)
    assert all(v.denominator == 1 for v in out)
    return tuple(int(v) for v in out)


def rect(x0, y0, x1, y1):
    return ((x0, y0), (x1, y0), (x1, y1), (x0, y1))


def clipped(tri, x0, y0, x1, y1) -> F:
    """The oracle: the area of *tri* inside the rectangle, exactly."""
    poly = bf.clip(tri, rect(F(x0), F(y0), F(x1), F(y1)))
    return bf.area(poly) if len(poly) >= 3 else F(0)


@st.composite
def model_triangle(draw):
    r = draw(st.integers(0, 6))
    px = F(draw(st.integers(0, 4 * 8)), 8)
    py = F(draw(st.integers(0, 4 * 8)), 8)
    return sg.lift_to_floor(sg.make_triangle(px, py, r, draw(st.integers(0, 3))))


def heights(tri, draw):
    """Heights where the formulas change (each vertex) and between and beyond them, some not dyadic."""
    ys = sorted({p[1] for p in tri})
    cands = [*ys, (ys[0] + ys[-1]) / 2, ys[0] - 1, ys[-1] + 1, ys[0] + F(1, 3) * (ys[-1] - ys[0]), F(1, 10)]
    return draw(st.sampled_from(cands))


@given(model_triangle(), st.data())
def test_r13_area_below_a_height_is_the_clipped_area(tri, data):
    y = heights(tri, data.draw)
    c = coords(tri)
    assert area_below(c, y * ONE) / ONE**2 == clipped(tri, -10, -10, 10, y)


@given(model_triangle(), st.data())
def test_r13_area_inside_a_rectangle_is_the_clipped_area(tri, data):
    xs = sorted({p[0] for p in tri})
    x0 = data.draw(st.sampled_from([xs[0] - 1, xs[0], (xs[0] + xs[-1]) / 2, xs[-1]]))
    x1 = data.draw(st.sampled_from([x for x in (xs[0], (xs[0] + xs[-1]) / 2, xs[-1], xs[-1] + 1) if x > x0] or [x0 + 1]))
    y0, y1 = sorted((heights(tri, data.draw), heights(tri, data.draw)))
    if y1 == y0:
        y1 = y0 + 1
    c = coords(tri)
    got = clip_area(c, x0 * ONE, y0 * ONE, x1 * ONE, y1 * ONE) / ONE**2
    assert got == clipped(tri, x0, y0, x1, y1)


@st.composite
def bands(draw, tris):
    """Increasing band bounds: heights at the triangles' vertices, between them, beyond them and not dyadic."""
    pool = {F(0), F(5)} | {p[1] for t in tris for p in t} | {F(k, 10) for k in range(0, 50, 7)} | {F(k, 3) for k in range(12)}
    pick = draw(st.lists(st.sampled_from(sorted(pool)), min_size=2, max_size=7, unique=True))
    return sorted(pick)


@given(st.lists(model_triangle(), min_size=1, max_size=5), st.data())
def test_r13_band_areas_are_the_clipped_areas_summed_over_the_triangles(tris, data):
    bounds = data.draw(bands(tris))
    got = band_areas([coords(t) for t in tris], S, bounds)
    want = [sum((clipped(t, -10, lo, 10, hi) for t in tris), F(0)) for lo, hi in zip(bounds, bounds[1:])]
    assert got == want


@given(model_triangle(), st.data())
def test_r13_band_parts_are_twice_the_clipped_areas_in_integers(tri, data):
    bounds = data.draw(bands([tri]))
    # band_parts takes integer boundaries on a grid m times finer than the coordinates: bounds at 2**-S / m
    m = 1
    for b in bounds:
        m = max(m, (b * ONE).denominator)
    m = data.draw(st.sampled_from([m, 2 * m]))
    big = [int(b * ONE * m) for b in bounds if (b * ONE * m).denominator == 1]
    if len(big) < 2:
        big = [0, 5 * ONE * m]
    listed = band_parts(coords(tri), big, m)
    assert all(part != 0 for _, part in listed)  # only the bands it covers some of
    parts = dict(listed)
    for k, (lo, hi) in enumerate(zip(big, big[1:])):
        want = 2 * m * m * ONE**2 * clipped(tri, -10, F(lo, ONE * m), 10, F(hi, ONE * m))
        assert parts.get(k, 0) == want, (k, lo, hi)
        assert type(parts.get(k, 0)) is int  # a model triangle's part is an integer


def test_r13_the_boundary_cases_by_hand():
    # a unit triangle with its flat bottom at 1 and its right angle bottom left: y from 1 to 2
    tri = ((F(1), F(1)), (F(2), F(1)), (F(1), F(2)))
    c = coords(tri)
    # wholly inside one band, starting exactly on a boundary, ending exactly on one
    assert band_areas([c], S, [F(1), F(2)]) == [F(1, 2)]
    assert band_areas([c], S, [F(0), F(1), F(2), F(3)]) == [0, F(1, 2), 0]
    assert band_areas([c], S, [F(0), F(3, 2), F(3)]) == [F(3, 8), F(1, 8)]
    assert band_parts(c, [0, ONE, 2 * ONE, 3 * ONE]) == [(1, ONE**2)]
    # a generation-1 caret (apex up at 3/2): the middle vertex is both ends of its hypotenuse
    car = ((F(1), F(3, 2)), (F(1, 2), F(1)), (F(3, 2), F(1)))
    assert band_areas([coords(car)], S, [F(1), F(5, 4), F(3, 2)]) == [F(3, 16), F(1, 16)]
    assert area_below(coords(car), F(5, 4) * ONE) / ONE**2 == F(3, 16)
    # bounds that are not dyadic: a third of the way up
    assert band_areas([c], S, [F(0), F(4, 3), F(5)]) == [F(1, 2) - F(1, 2) * F(2, 3) ** 2, F(1, 2) * F(2, 3) ** 2]
    # a rectangle that touches the triangle along an edge only has no area of it
    assert clip_area(c, 0, 0, ONE, 3 * ONE) == 0 and clip_area(c, 2 * ONE, 0, 3 * ONE, 3 * ONE) == 0


@given(st.lists(st.integers(0, 5 * 16), min_size=6, max_size=6), st.data())
def test_r13_the_areas_are_exact_for_any_triangle_not_only_model_ones(ys_xs, data):
    # kernel/area.py's functions take any triangle (band_parts says so: a part that does not divide exactly is a
    # Fraction); a state holds model triangles only (R2), where every division is exact, so only a triangle of
    # any shape reaches the Fractions
    px, py, qx, qy, rx, ry = (F(v, 16) for v in ys_xs)
    assume((qx - px) * (ry - py) - (qy - py) * (rx - px) > 0)  # counter-clockwise, as the oracle's clipper wants
    tri = ((px, py), (qx, qy), (rx, ry))
    bounds = data.draw(bands([tri]))
    got = band_areas([coords(tri)], S, bounds)
    assert got == [clipped(tri, -10, lo, 10, hi) for lo, hi in zip(bounds, bounds[1:])]
    for y in bounds:
        assert area_below(coords(tri), y * ONE) / ONE**2 == clipped(tri, -10, -10, 10, y)
