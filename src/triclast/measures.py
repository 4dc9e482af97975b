"""Exact measures of a state: porosity, void ratio, layers, slices (R13).

All areas are exact Fractions; floats appear only when a caller converts
a finished result for a table or a plot.

Examples
--------
>>> from triclast.state import State
>>> st = State.solid(2, 2)
>>> porosity(st, Region(0, 0, 2, 2)), void_ratio(st, Region(0, 0, 2, 2))
(Fraction(0, 1), Fraction(0, 1))
>>> st.remove(0) and None
>>> porosity(st, Region(0, 0, 2, 2))
Fraction(1, 8)
>>> [float(p) for p in layer_porosities(st, 2)]
[0.25, 0.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import NamedTuple

from triclast.errors import SceneError
from triclast.kernel.area import band_areas, clip_area

__all__ = [
    "Region",
    "covered_area",
    "porosity",
    "void_ratio",
    "layer_porosities",
    "subsample",
    "subsample_void_ratio",
    "vertical_slices",
    "slice_porosities",
    "total_area",
    "in_region_by_centroid",
    "GradingRow",
    "grading",
    "fractal_dimension",
]


@dataclass(frozen=True)
class Region:
    """An axis-aligned rectangle [x0, x1] x [y0, y1] (real units, any rationals).

    x wraps with the period of the state; a region as wide as the period
    (or wider) covers every x.
    """

    x0: Fraction
    y0: Fraction
    x1: Fraction
    y1: Fraction

    def __post_init__(self):
        for k in ("x0", "y0", "x1", "y1"):
            try:
                object.__setattr__(self, k, Fraction(getattr(self, k)))
            except (TypeError, ValueError, ZeroDivisionError, OverflowError):
                raise SceneError(f"region {k} must be a number, got {getattr(self, k)!r}") from None
        if not (self.x1 > self.x0 and self.y1 > self.y0):
            raise SceneError(f"region [{self.x0}, {self.x1}] x [{self.y0}, {self.y1}] is empty (need x0 < x1 and y0 < y1)")

    @property
    def area(self):
        return (self.x1 - self.x0) * (self.y1 - self.y0)


def total_area(state):
    """Sum of the exact triangle areas."""
    return sum((t.area for t in state), Fraction(0))


def _region(region):
    if not isinstance(region, Region):
        raise SceneError(f"a region must be a triclast.measures.Region, got {type(region).__name__}")
    return region


def _count(name, n):
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise SceneError(f"{name} must be a positive integer, got {n!r}")
    return n


def covered_area(state, region):
    """Exact area of the region covered by triangles (every image counted)."""
    region = _region(region)
    w = state.W
    if region.x1 - region.x0 >= w and region.x0 == 0 and region.x1 == w:
        return band_areas((t.c for t in state), state.scale, [region.y0, region.y1])[0]
    one = state.one
    sx0, sy0 = region.x0 * one, region.y0 * one
    sx1, sy1 = region.x1 * one, region.y1 * one
    box = (math.floor(sx0), math.floor(sy0), math.ceil(sx1), math.ceil(sy1))
    acc = Fraction(0)
    for t, ox in state.neighbours(box):
        c = t.c
        if ox:
            c = (c[0] + ox, c[1], c[2] + ox, c[3], c[4] + ox, c[5])
        acc += clip_area(c, sx0, sy0, sx1, sy1)
    return acc / (one * one)


def porosity(state, region):
    """1 - covered / area of the region (R13)."""
    return 1 - covered_area(state, region) / region.area


def void_ratio(state, region):
    """Void area / covered area (R13); infinite (``math.inf``) for an empty region."""
    cov = covered_area(state, region)
    if cov == 0:
        return math.inf
    return (region.area - cov) / cov


def layer_porosities(state, n=20, height=None):
    """Porosity of *n* equal horizontal layers over [0, W] x [0, H] (R13)."""
    _count("the number of layers n", n)
    h = state.H if height is None else height
    bounds = [Fraction(h * k, n) for k in range(n + 1)]
    areas = band_areas((t.c for t in state), state.scale, bounds)
    layer = Fraction(state.W * h, n)
    return [1 - a / layer for a in areas]


def subsample(state, lo=Fraction(1, 10), hi=Fraction(6, 10)):
    """The sub-sample region [0, W] x [lo H, hi H] (R13 default 10 % to 60 %)."""
    return Region(0, Fraction(lo) * state.H, state.W, Fraction(hi) * state.H)


def subsample_void_ratio(state):
    """Void ratio of the default sub-sample."""
    return void_ratio(state, subsample(state))


def vertical_slices(state, n=20, y0=None, y1=None):
    """*n* equal vertical slices over [0, W] of the sub-sample's height (R13)."""
    _count("the number of slices n", n)
    sub = subsample(state)
    y0 = sub.y0 if y0 is None else Fraction(y0)
    y1 = sub.y1 if y1 is None else Fraction(y1)
    return [Region(Fraction(state.W * k, n), y0, Fraction(state.W * (k + 1), n), y1) for k in range(n)]


def slice_porosities(state, n=20):
    """Porosity of the *n* vertical slices of :func:`vertical_slices`."""
    return [porosity(state, r) for r in vertical_slices(state, n)]


def in_region_by_centroid(state, region):
    """Triangles whose exact centroid lies in *region* (x taken modulo W); [0, x1) x [y0, y1)."""
    out = []
    one3 = 3 * state.one
    w = state.W
    for t in state:
        c = t.c
        cx = Fraction(c[0] + c[2] + c[4], one3)
        cy = Fraction(c[1] + c[3] + c[5], one3)
        cx = cx - w * math.floor(cx / w)
        if region.y0 <= cy < region.y1 and region.x0 <= cx < region.x1:
            out.append(t)
    return out


class GradingRow(NamedTuple):
    """One size of a grading (see :func:`grading`)."""

    #: r: the leg is 2**(-r/2) (R1)
    generation: int
    #: the leg length d = 2**(-r/2)
    size: float
    #: triangles of this size whose centroid lies in the region
    count: int
    #: percentage by number, among the region's triangles, of those of size <= d (figure 10); None for an empty region
    percent_finer: float | None
    #: triangles of this size in the whole sample
    count_sample: int


def grading(state, region=None):
    """Grading by number: one :class:`GradingRow` per generation from 0 to the deepest in the sample.

    *percent_finer* is the percentage (by number) of triangles with size
    <= d among those whose centroid lies in *region* (default: the
    sub-sample; x taken modulo W, the region half-open [x0, x1) x [y0, y1)).
    Sizes are legs d = 2**(-r/2).

    Examples
    --------
    >>> from triclast.state import State
    >>> grading(State.solid(2, 10))
    [GradingRow(generation=0, size=1.0, count=20, percent_finer=100.0, count_sample=40)]
    """
    region = subsample(state) if region is None else _region(region)
    counts = {}
    for t in state:
        counts[t.r] = counts.get(t.r, 0) + 1
    if not counts:
        return []
    inside = {}
    for t in in_region_by_centroid(state, region):
        inside[t.r] = inside.get(t.r, 0) + 1
    total = sum(inside.values())
    rows = []
    finer = total
    for r in range(min(0, min(counts)), max(counts) + 1):
        rows.append(GradingRow(r, 2.0 ** (-r / 2), inside.get(r, 0), 100.0 * finer / total if total else None,
                               counts.get(r, 0)))
        finer -= inside.get(r, 0)
    return rows


def fractal_dimension(rows, min_count=1):
    """Fit N(size >= d) ~ d**(-D) over the sizes present; returns (D, (d_small, d_large), points).

    *rows* from :func:`grading` (``(generation, size, count, ...)``).  The
    fit is least squares of log N(>= d) against log d over every size with
    at least *min_count* triangles, excluding the largest size present (the
    unbroken originals, which are not part of the fragment population).
    None when fewer than three sizes remain.
    """
    import numpy as np

    pts = []
    cum = 0
    present = [row for row in rows if row[2] > 0]
    for r, d, n, *_ in sorted(present, key=lambda x: x[0]):
        cum += n  # N(size >= d_r): every triangle of generation <= r
        pts.append((d, cum, n))
    pts = [(d, nge) for d, nge, n in pts[1:] if n >= min_count]
    if len(pts) < 3:
        return None, None, pts
    x = np.log([p[0] for p in pts])
    y = np.log([p[1] for p in pts])
    slope = np.polyfit(x, y, 1)[0]
    return float(-slope), (min(p[0] for p in pts), max(p[0] for p in pts)), pts
