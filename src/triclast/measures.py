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
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import NamedTuple, TypeAlias

from triclast.errors import SceneError
from triclast.kernel.area import band_areas, clip_area
from triclast.state import State, Tri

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
    "generation_counts",
    "GradingRow",
    "grading",
    "fractal_dimension",
    "FractalFit",
    "grading_points",
    "fractal_fit",
    "Bound",
]

#: A bound of a region as a caller may give it: any rational (a Fraction, an int, a float or a text such as
#: ``"1/10"``); a :class:`Region` holds it as a Fraction.
Bound: TypeAlias = Fraction | int | float | str
#: One size of a grading as :func:`fractal_dimension`, :func:`grading_points` and :func:`fractal_fit` read it:
#: ``(generation, size, count, ...)``, e.g. a :class:`GradingRow` or a triple ``(r, 2**(-r/2), n)``.
SizeRow: TypeAlias = tuple[int, float, int, *tuple[object, ...]]


@dataclass(frozen=True, init=False)
class Region:
    """An axis-aligned rectangle [x0, x1] x [y0, y1] (real units, any rationals).

    x wraps with the period of the state; a region as wide as the period
    (or wider) covers every x.  The bounds may be given as any rationals
    (:data:`Bound`); they are held as Fractions.
    """

    x0: Fraction
    y0: Fraction
    x1: Fraction
    y1: Fraction

    def __init__(self, x0: Bound, y0: Bound, x1: Bound, y1: Bound) -> None:
        # what the dataclass's own __init__ did, with parameters that say what they accept
        object.__setattr__(self, "x0", x0)
        object.__setattr__(self, "y0", y0)
        object.__setattr__(self, "x1", x1)
        object.__setattr__(self, "y1", y1)
        self.__post_init__()

    def __post_init__(self) -> None:
        for k in ("x0", "y0", "x1", "y1"):
            try:
                object.__setattr__(self, k, Fraction(getattr(self, k)))
            except (TypeError, ValueError, ZeroDivisionError, OverflowError):
                raise SceneError(f"region {k} must be a number, got {getattr(self, k)!r}") from None
        if not (self.x1 > self.x0 and self.y1 > self.y0):
            raise SceneError(f"region [{self.x0}, {self.x1}] x [{self.y0}, {self.y1}] is empty (need x0 < x1 and y0 < y1)")

    @property
    def area(self) -> Fraction:
        """The exact area (x1 - x0) (y1 - y0)."""
        return (self.x1 - self.x0) * (self.y1 - self.y0)


def total_area(state: State) -> Fraction:
    """Sum of the exact triangle areas."""
    return sum((t.area for t in state), Fraction(0))


def _region(region: object) -> Region:
    if not isinstance(region, Region):
        raise SceneError(f"a region must be a triclast.measures.Region, got {type(region).__name__}")
    return region


def _count(name: str, n: object) -> int:
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise SceneError(f"{name} must be a positive integer, got {n!r}")
    return n


def covered_area(state: State, region: Region) -> Fraction:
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


def porosity(state: State, region: Region) -> Fraction:
    """1 - covered / area of the region (R13)."""
    return 1 - covered_area(state, region) / region.area


def void_ratio(state: State, region: Region) -> Fraction | float:
    """Void area / covered area (R13); infinite (``math.inf``) for an empty region."""
    cov = covered_area(state, region)
    if cov == 0:
        return math.inf
    return (region.area - cov) / cov


def layer_porosities(state: State, n: int = 20, height: int | Fraction | None = None) -> list[Fraction]:
    """Porosity of *n* equal horizontal layers over [0, W] x [0, H] (R13)."""
    _count("the number of layers n", n)
    h = state.H if height is None else height
    bounds = [Fraction(h * k, n) for k in range(n + 1)]
    areas = band_areas((t.c for t in state), state.scale, bounds)
    layer = Fraction(state.W * h, n)
    return [1 - a / layer for a in areas]


def subsample(state: State, lo: Bound = Fraction(1, 10), hi: Bound = Fraction(6, 10)) -> Region:
    """The sub-sample region [0, W] x [lo H, hi H] (R13 default 10 % to 60 %)."""
    return Region(0, Fraction(lo) * state.H, state.W, Fraction(hi) * state.H)


def subsample_void_ratio(state: State) -> Fraction | float:
    """Void ratio of the default sub-sample."""
    return void_ratio(state, subsample(state))


def vertical_slices(state: State, n: int = 20, y0: Bound | None = None, y1: Bound | None = None) -> list[Region]:
    """*n* equal vertical slices over [0, W] of the sub-sample's height (R13)."""
    _count("the number of slices n", n)
    sub = subsample(state)
    y0 = sub.y0 if y0 is None else Fraction(y0)
    y1 = sub.y1 if y1 is None else Fraction(y1)
    return [Region(Fraction(state.W * k, n), y0, Fraction(state.W * (k + 1), n), y1) for k in range(n)]


def slice_porosities(state: State, n: int = 20) -> list[Fraction]:
    """Porosity of the *n* vertical slices of :func:`vertical_slices`."""
    return [porosity(state, r) for r in vertical_slices(state, n)]


def in_region_by_centroid(state: State, region: Region) -> list[Tri]:
    """Triangles whose exact centroid lies in *region* (x taken modulo W); [0, x1) x [y0, y1)."""
    out: list[Tri] = []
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


def generation_counts(state: State, region: Region | None = None) -> tuple[dict[int, int], dict[int, int]]:
    """({r: triangles of generation r whose centroid lies in *region*}, {r: triangles of generation r in the sample}).

    The region rule is :func:`in_region_by_centroid`'s (default region: the
    sub-sample); a region spanning the whole period is decided in integers.

    >>> from triclast.state import State
    >>> generation_counts(State.solid(2, 10))
    ({0: 20}, {0: 40})
    """
    region = subsample(state) if region is None else region
    every: dict[int, int] = {}
    for t in state:
        every[t.r] = every.get(t.r, 0) + 1
    inside: dict[int, int] = {}
    if region.x0 == 0 and region.x1 == state.W:
        # y0 <= (y_P + y_Q + y_R) / (3 one) < y1, multiplied out over the bounds' denominators
        one3 = 3 * state.one
        n0, d0 = region.y0.numerator * one3, region.y0.denominator
        n1, d1 = region.y1.numerator * one3, region.y1.denominator
        for t in state:
            c = t.c
            sy = c[1] + c[3] + c[5]
            if n0 <= sy * d0 and sy * d1 < n1:
                inside[t.r] = inside.get(t.r, 0) + 1
    else:
        for t in in_region_by_centroid(state, region):
            inside[t.r] = inside.get(t.r, 0) + 1
    return dict(sorted(inside.items())), dict(sorted(every.items()))


class GradingRow(NamedTuple):
    """One size of a grading (see :func:`grading`)."""

    #: r: the leg is 2**(-r/2) (R1)
    generation: int
    #: the leg length d = 2**(-r/2)
    size: float
    #: triangles of this size whose centroid lies in the region
    count: int  # type: ignore[assignment]  # the field's name on purpose, shadowing tuple.count
    #: percentage by number, among the region's triangles, of those of size <= d (figure 10); None for an empty region
    percent_finer: float | None
    #: triangles of this size in the whole sample
    count_sample: int


def grading(state: State, region: Region | None = None) -> list[GradingRow]:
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
    inside, counts = generation_counts(state, region)
    if not counts:
        return []
    total = sum(inside.values())
    rows: list[GradingRow] = []
    finer = total
    for r in range(min(0, min(counts)), max(counts) + 1):
        rows.append(GradingRow(r, 2.0 ** (-r / 2), inside.get(r, 0), 100.0 * finer / total if total else None,
                               counts.get(r, 0)))
        finer -= inside.get(r, 0)
    return rows


def _lsq(xs: Sequence[float], ys: Sequence[float]) -> tuple[float, float, float]:
    """Least squares y = a + b x: (b, a, R^2) (R^2 = 1 for a perfect or a flat fit of two or more points)."""
    import numpy as np

    x = np.asarray(xs, dtype=float)
    y = np.asarray(ys, dtype=float)
    b, a = np.polyfit(x, y, 1)
    ss = float(np.sum((y - y.mean()) ** 2))
    res = float(np.sum((y - (a + b * x)) ** 2))
    return float(b), float(a), (1.0 - res / ss) if ss > 0 else 1.0


def fractal_dimension(
    rows: Iterable[SizeRow], min_count: int = 1
) -> tuple[float | None, tuple[float, float] | None, list[tuple[float, int]]]:
    """Fit N(size >= d) ~ d**(-D) over the sizes present; returns (D, (d_small, d_large), points).

    *rows* from :func:`grading` (``(generation, size, count, ...)``).  The
    fit is least squares of log N(>= d) against log d over every size with
    at least *min_count* triangles, excluding the largest size present (the
    unbroken originals, which are not part of the fragment population).
    None when fewer than three sizes remain.

    This is the fit over *every* size, whether or not the grading is a
    power law there; :func:`fractal_fit` chooses the range by a stated rule
    and says how good the fit is (R^2).
    """
    every: list[tuple[float, int, int]] = []
    cum = 0
    present = [row for row in rows if row[2] > 0]
    for _r, d, n, *_ in sorted(present, key=lambda x: x[0]):
        cum += n  # N(size >= d_r): every triangle of generation <= r
        every.append((d, cum, n))
    pts = [(d, nge) for d, nge, n in every[1:] if n >= min_count]
    if len(pts) < 3:
        return None, None, pts
    import numpy as np

    slope = np.polyfit(np.log([p[0] for p in pts]), np.log([p[1] for p in pts]), 1)[0]
    return float(-slope), (min(p[0] for p in pts), max(p[0] for p in pts)), pts


class FractalFit(NamedTuple):
    """A power-law fit of a grading (see :func:`fractal_fit`)."""

    #: the fractal dimension: N(>= d) ~ d^-D (number form) or A(< d) / A ~ d^(2 - D) (mass form, 2D)
    D: float
    #: R^2 of the least-squares line in log-log
    r2: float
    #: the fit range of sizes (leg lengths, d0)
    d_min: float
    d_max: float
    #: how many sizes the fit spans
    sizes: int
    #: "number" or "mass"
    form: str
    #: whether the rule found a range with R^2 >= the threshold (else: the best range of the shortest length)
    power_law: bool
    #: every point of the form, (d, y), the largest size included (y = N(>= d), or the area fraction finer than d)
    points: tuple[tuple[float, float], ...]


#: the fit-range rule of :func:`fractal_fit`
FIT_MIN_SIZES = 4
FIT_MIN_R2 = 0.99


def grading_points(rows: Iterable[SizeRow], form: str = "number") -> tuple[tuple[float, float], ...]:
    """The points of a grading's log-log plot, largest size first: (d, N(>= d)) or (d, A(< d) / A).

    *rows*: ``(generation, size, count, ...)`` (e.g. :func:`grading` rows,
    or ``(r, 2**(-r/2), n)`` triples); sizes with no triangle are left out.
    In the mass form (areas in 2D: a triangle of generation r has area
    2**-r / 2), A(< d) is the area of the sizes strictly smaller than d,
    so the finest size present has the value 0.

    >>> grading_points([(0, 1.0, 1), (1, 2 ** -0.5, 2), (2, 0.5, 4)])
    ((1.0, 1), (0.7071067811865476, 3), (0.5, 7))
    >>> grading_points([(0, 1.0, 1), (1, 2 ** -0.5, 2), (2, 0.5, 4)], "mass")
    ((1.0, 0.6666666666666666), (0.7071067811865476, 0.3333333333333333), (0.5, 0.0))
    """
    present = sorted((row for row in rows if row[2] > 0), key=lambda x: x[0])
    if form == "number":
        out: list[tuple[float, float]] = []
        cum = 0
        for _r, d, n, *_ in present:
            cum += n
            out.append((d, cum))
        return tuple(out)
    if form != "mass":
        raise ValueError(f"form must be 'number' or 'mass', not {form!r}")
    area = {r: n * 2.0 ** (-r) for r, d, n, *_ in present}
    total = math.fsum(area.values())
    out = []
    for r, d, _n, *_ in present:
        finer = math.fsum(v for q, v in area.items() if q > r)
        out.append((d, finer / total if total else 0.0))
    return tuple(out)


def fractal_fit(
    rows: Iterable[SizeRow], form: str = "number", min_sizes: int = FIT_MIN_SIZES, min_r2: float = FIT_MIN_R2
) -> FractalFit | None:
    """The fractal dimension of a grading, fitted over a range chosen by a stated rule.

    The rule: leave out the largest size present (the unbroken originals,
    not part of the fragment population; in the mass form its point is
    trivially the total) and every size at which the form's value is 0;
    over the remaining sizes, take the widest run of consecutive sizes (at
    least *min_sizes*) whose least-squares line in log-log has R^2 >=
    *min_r2*; among runs equally wide, the one with the highest R^2.  When
    no run qualifies, the best run of *min_sizes* sizes is returned with
    ``power_law = False``.  None when fewer than *min_sizes* sizes remain.

    Number form: log N(>= d) = c - D log d.  Mass form (2D, area): log
    A(< d) / A = c + (2 - D) log d.

    Examples
    --------
    A population with N(>= d) = d**-2 exactly is a power law over every size:

    >>> n = {0: 1, **{r: 2**r - 2 ** (r - 1) for r in range(1, 12)}}
    >>> fit = fractal_fit([(r, 2 ** (-r / 2), n[r]) for r in range(12)])
    >>> round(fit.D, 9), fit.sizes, fit.power_law, fit.d_max == 2 ** -0.5
    (2.0, 11, True, True)
    >>> fractal_fit([(0, 1.0, 5), (1, 0.7, 3)]) is None
    True
    """
    pts = grading_points(rows, form)
    cand = [(d, y) for d, y in pts[1:] if y > 0]
    if len(cand) < min_sizes:
        return None
    x = [math.log(d) for d, _ in cand]
    y = [math.log(v) for _, v in cand]
    best: tuple[tuple[bool, int, float], int, int, float, float] | None = None
    for i in range(len(cand)):
        for j in range(i + min_sizes, len(cand) + 1):
            b, _, r2 = _lsq(x[i:j], y[i:j])
            ok = r2 >= min_r2
            if not ok and j - i > min_sizes:
                continue  # without a qualifying run, only the shortest runs compete
            key = (ok, j - i if ok else 0, r2)
            if best is None or key > best[0]:
                best = (key, i, j, b, r2)
    assert best is not None  # at least one run of min_sizes sizes was fitted
    (ok, _, _), i, j, b, r2 = best
    D = -b if form == "number" else 2.0 - b
    sizes = [d for d, _ in cand[i:j]]
    return FractalFit(float(D), float(r2), min(sizes), max(sizes), j - i, form, bool(ok), pts)
