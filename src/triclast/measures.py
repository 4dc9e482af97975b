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
from typing import Any, NamedTuple, TypeAlias, cast

from triclast.errors import SceneError
from triclast.kernel.area import band_areas, clip_area
from triclast.kernel.triangle import Coords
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
    "fractal_bootstrap",
    "fit_range",
    "D_RANGE",
    "FIT_MIN_DECADES",
    "FIT_MIN_R2",
    "centroid_height",
    "surface_height",
    "settlement",
    "solid_below",
    "solid_below_each",
    "void_ratio_below",
    "YIELD_SHARES",
    "yield_point",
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

    Parameters
    ----------
    x0, y0 : Bound
        The lower left corner (d0).
    x1, y1 : Bound
        The upper right corner (d0); x1 > x0 and y1 > y0.

    Raises
    ------
    triclast.errors.SceneError
        A bound that is no number, or an empty rectangle.

    Examples
    --------
    >>> r = Region(0, "1/10", 2, 0.5)
    >>> r.y0, r.area
    (Fraction(1, 10), Fraction(4, 5))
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
    """Sum of the exact triangle areas.

    Parameters
    ----------
    state : State
        The sample.

    Returns
    -------
    fractions.Fraction
        The solid area, d0².

    Examples
    --------
    >>> from triclast.state import State
    >>> total_area(State.solid(2, 3))
    Fraction(6, 1)
    """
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
    """Exact area of the region covered by triangles (every image counted).

    Parameters
    ----------
    state : State
        The sample.
    region : Region
        The rectangle; x wraps with the period W.

    Returns
    -------
    fractions.Fraction
        The solid area inside *region*, d0².

    Raises
    ------
    triclast.errors.SceneError
        *region* is no :class:`Region`.

    Examples
    --------
    >>> from triclast.state import State
    >>> covered_area(State.solid(2, 2), Region("1/2", 0, 3, 1))   # x wraps: [1/2, 2] and [0, 1]
    Fraction(5, 2)
    """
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
    """1 - covered / area of the region (R13).

    Parameters
    ----------
    state : State
        The sample.
    region : Region
        The rectangle measured.

    Returns
    -------
    fractions.Fraction
        The porosity, 0 for a region full of solid, 1 for an empty one.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> st.remove(0) and None
    >>> porosity(st, Region(0, 0, 2, 2))
    Fraction(1, 8)
    """
    return 1 - covered_area(state, region) / region.area


def void_ratio(state: State, region: Region) -> Fraction | float:
    """Void area / covered area (R13); infinite (``math.inf``) for an empty region.

    Parameters
    ----------
    state : State
        The sample.
    region : Region
        The rectangle measured.

    Returns
    -------
    fractions.Fraction or float
        The exact void ratio, or ``math.inf`` when no solid covers *region*.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> st.remove(0) and None
    >>> void_ratio(st, Region(0, 0, 2, 2)), void_ratio(st, Region(0, 5, 2, 6))
    (Fraction(1, 7), inf)
    """
    cov = covered_area(state, region)
    if cov == 0:
        return math.inf
    return (region.area - cov) / cov


def layer_porosities(state: State, n: int = 20, height: int | Fraction | None = None) -> list[Fraction]:
    """Porosity of *n* equal horizontal layers over [0, W] x [0, H] (R13).

    Parameters
    ----------
    state : State
        The sample.
    n : int
        How many layers (positive).
    height : int or fractions.Fraction, optional
        The height the layers divide; default the sample's height H.

    Returns
    -------
    list of fractions.Fraction
        The layers' porosities, the lowest first.

    Raises
    ------
    triclast.errors.SceneError
        *n* is no positive integer.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> st.remove(0) and None
    >>> [str(p) for p in layer_porosities(st, 2)], [str(p) for p in layer_porosities(st, 1, 4)]
    (['1/4', '0'], ['9/16'])
    """
    _count("the number of layers n", n)
    h = state.H if height is None else height
    bounds = [Fraction(h * k, n) for k in range(n + 1)]
    areas = band_areas((t.c for t in state), state.scale, bounds)
    layer = Fraction(state.W * h, n)
    return [1 - a / layer for a in areas]


def subsample(state: State, lo: Bound = Fraction(1, 10), hi: Bound = Fraction(6, 10)) -> Region:
    """The sub-sample region [0, W] x [lo H, hi H] (R13 default 10 % to 60 %).

    Parameters
    ----------
    state : State
        The sample (its width W and height H).
    lo, hi : Bound
        The region's bottom and top as shares of H.

    Returns
    -------
    Region
        The sub-sample.

    Examples
    --------
    >>> from triclast.state import State
    >>> r = subsample(State.solid(2, 10))
    >>> r.x0, r.y0, r.x1, r.y1
    (Fraction(0, 1), Fraction(1, 1), Fraction(2, 1), Fraction(6, 1))
    """
    return Region(0, Fraction(lo) * state.H, state.W, Fraction(hi) * state.H)


def subsample_void_ratio(state: State) -> Fraction | float:
    """Void ratio of the default sub-sample (:func:`subsample`, R13).

    Parameters
    ----------
    state : State
        The sample.

    Returns
    -------
    fractions.Fraction or float
        :func:`void_ratio` of the sub-sample (``math.inf`` when it holds no solid).

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 10)
    >>> subsample_void_ratio(st)
    Fraction(0, 1)
    >>> st.remove(8) and None          # half of the square [0, 1] x [2, 3]
    >>> subsample_void_ratio(st)
    Fraction(1, 19)
    """
    return void_ratio(state, subsample(state))


def vertical_slices(state: State, n: int = 20, y0: Bound | None = None, y1: Bound | None = None) -> list[Region]:
    """*n* equal vertical slices over [0, W] of the sub-sample's height (R13).

    Parameters
    ----------
    state : State
        The sample.
    n : int
        How many slices (positive).
    y0, y1 : Bound, optional
        The slices' bottom and top; default the sub-sample's (:func:`subsample`).

    Returns
    -------
    list of Region
        The slices, from x = 0 on.

    Raises
    ------
    triclast.errors.SceneError
        *n* is no positive integer.

    Examples
    --------
    >>> from triclast.state import State
    >>> [(s.x0, s.x1) for s in vertical_slices(State.solid(2, 10), 2, 0, 1)]
    [(Fraction(0, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(2, 1))]
    """
    _count("the number of slices n", n)
    sub = subsample(state)
    y0 = sub.y0 if y0 is None else Fraction(y0)
    y1 = sub.y1 if y1 is None else Fraction(y1)
    return [Region(Fraction(state.W * k, n), y0, Fraction(state.W * (k + 1), n), y1) for k in range(n)]


def slice_porosities(state: State, n: int = 20) -> list[Fraction]:
    """Porosity of the *n* vertical slices of :func:`vertical_slices` (R13).

    Parameters
    ----------
    state : State
        The sample.
    n : int
        How many slices.

    Returns
    -------
    list of fractions.Fraction
        The slices' porosities, from x = 0 on.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 10)
    >>> st.remove(4) and None          # the lower half of the square [0, 1] x [1, 2]
    >>> [str(p) for p in slice_porosities(st, 2)]
    ['1/10', '0']
    """
    return [porosity(state, r) for r in vertical_slices(state, n)]


def in_region_by_centroid(state: State, region: Region) -> list[Tri]:
    """Triangles whose exact centroid lies in *region*, half-open: [x0, x1) x [y0, y1), x taken modulo W.

    A region across the seam (x0 < 0 or x1 > W) holds the centroids of its
    part on either side; one as wide as the period holds every centroid
    between its heights, each triangle once.

    Parameters
    ----------
    state : State
        The sample.
    region : Region
        The region, half-open: [x0, x1) x [y0, y1).

    Returns
    -------
    list of Tri
        The triangles, in the state's order.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> [t.id for t in in_region_by_centroid(st, Region(1, 0, 2, 1))]
    [2, 3]
    >>> [t.id for t in in_region_by_centroid(st, Region(-1, 0, 0, 1))]       # the same, one period to the left
    [2, 3]
    """
    out: list[Tri] = []
    one3 = 3 * state.one
    w = state.W
    x0, x1 = region.x0, region.x1
    every_x = x1 - x0 >= w
    for t in state:
        c = t.c
        cy = Fraction(c[1] + c[3] + c[5], one3)
        if not region.y0 <= cy < region.y1:
            continue
        # x wraps (R3): the centroid's image in [x0, x0 + W) decides, so that a region across the seam (x0 < 0 or
        # x1 > W) counts as it covers
        cx = Fraction(c[0] + c[2] + c[4], one3)
        if every_x or x0 + (cx - x0) % w < x1:
            out.append(t)
    return out


def generation_counts(state: State, region: Region | None = None) -> tuple[dict[int, int], dict[int, int]]:
    """({r: triangles of generation r whose centroid lies in *region*}, {r: triangles of generation r in the sample}).

    The region rule is :func:`in_region_by_centroid`'s (default region: the
    sub-sample); a region spanning the whole period is decided in integers.

    Parameters
    ----------
    state : State
        The sample.
    region : Region, optional
        The region; default :func:`subsample`.

    Returns
    -------
    (dict of int to int, dict of int to int)
        The counts by generation r (R1) inside *region* and in the sample, by increasing r.

    Examples
    --------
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
    """One size of a grading (see :func:`grading`).

    Parameters
    ----------
    generation : int
        r: the leg is 2**(-r/2) (R1).
    size : float
        The leg length d = 2**(-r/2).
    count : int
        Triangles of this size whose centroid lies in the region.
    percent_finer : float or None
        Percentage by number, among the region's triangles, of those of size <= d; None for an empty region.
    count_sample : int
        Triangles of this size in the whole sample.

    Examples
    --------
    >>> row = GradingRow(1, 2 ** -0.5, 3, 50.0, 4)
    >>> row.count, round(row.size, 3)
    (3, 0.707)
    """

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

    Parameters
    ----------
    state : State
        The sample.
    region : Region, optional
        The region; default :func:`subsample`.

    Returns
    -------
    list of GradingRow
        One row per generation, the coarsest first; empty for an empty sample.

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


def fractal_dimension(rows: Iterable[SizeRow]) -> tuple[float | None, tuple[float, float] | None, list[tuple[float, int]]]:
    """(D, (d_min, d_max), points) of the number form under :func:`fractal_fit`'s rule.

    (None, None, points) when the rule finds no power law; *points* are
    ``(d, N(>= d))`` below the largest size.  Earlier versions fitted a
    line through every size but the largest, which gives a number whether
    or not the grading is a power law; this function now reports the
    fit of :func:`fractal_fit` or none.

    Parameters
    ----------
    rows : iterable of SizeRow
        ``(generation, size, count, ...)`` per size (e.g. :func:`grading` rows).

    Returns
    -------
    D : float or None
        The fractal dimension, or None when no power law.
    span : (float, float) or None
        The fit range of sizes (d_min, d_max), or None.
    points : list of (float, int)
        ``(d, N(>= d))`` below the largest size.

    Examples
    --------
    >>> N = [round(1000 * 2 ** (0.75 * r)) for r in range(12)]   # N(>= d) = 1000 d**-1.5
    >>> D, span, pts = fractal_dimension([(r, 2 ** (-r / 2), b - a) for r, (a, b) in enumerate(zip([0] + N, N))])
    >>> round(D, 4), len(pts)
    (1.5, 11)
    """
    rows = list(rows)
    pts = [(d, int(y)) for d, y in grading_points(rows, "number")[1:]]
    fit = fractal_fit(rows, "number")
    if fit is None or fit.D is None:
        return None, None, pts
    return fit.D, (fit.d_min, fit.d_max), pts


class FractalFit(NamedTuple):
    """A power-law fit of a grading (see :func:`fractal_fit`); ``D`` is None when the grading is no power law.

    Parameters
    ----------
    D : float or None
        The fractal dimension, or None unless *power_law*.
    slope : float
        The least-squares slope in log-log (number form: -D; mass form: 2 - D).
    r2 : float
        R^2 of the line.
    d_min, d_max : float
        The fit range of sizes (leg lengths, d0).
    sizes : int
        How many sizes the range holds.
    decades : float
        How many decades of size it spans, log10(d_max / d_min).
    form : str
        ``"number"`` or ``"mass"``.
    power_law : bool
        Whether the range is a power law by the rule of :func:`fractal_fit`.
    reason : str
        Why it is not (empty when it is).
    points : tuple of (float, float)
        Every point of the form, the largest size included.

    Examples
    --------
    >>> fit = fractal_fit([(0, 1.0, 1), (1, 2 ** -0.5, 2), (2, 0.5, 4), (3, 2 ** -1.5, 8)])
    >>> fit.sizes, fit.power_law, fit.reason
    (3, False, 'spans 0.30 decade of sizes (< 1); D = 2.32 outside 0 < D < 2')
    """

    #: the fractal dimension, N(>= d) ~ d^-D (number form) or A_d / A ~ d^(2 - D) (mass form, 2D: the area per size class);
    #: None unless the rule's range is a power law (``power_law``)
    D: float | None
    #: the slope of the least-squares line in log-log (number form: -D; mass form: 2 - D), whatever it is
    slope: float
    #: R^2 of the line
    r2: float
    #: the fit range of sizes (leg lengths, d0): from the largest size but one to the most numerous size
    d_min: float
    d_max: float
    #: how many sizes the range holds, and how many decades of size it spans (log10 d_max / d_min)
    sizes: int
    decades: float
    #: "number" or "mass"
    form: str
    #: whether the range is a power law: at least FIT_MIN_DECADES decades, R^2 >= FIT_MIN_R2, 0 < D < 2
    power_law: bool
    #: why it is not a power law (empty when it is)
    reason: str
    #: every point of the form, (d, y), the largest size included (y = N(>= d), or the area share of the size class d)
    points: tuple[tuple[float, float], ...]


#: the rule of :func:`fractal_fit`: a power law spans this many decades of sizes at least
FIT_MIN_DECADES = 1.0
#: the rule of :func:`fractal_fit`: a power law's line has at least this R^2
FIT_MIN_R2 = 0.99
#: the dimension of a 2D grading lies strictly between these (a D outside is no fractal grading of a plane)
D_RANGE = (0.0, 2.0)


def grading_points(rows: Iterable[SizeRow], form: str = "number") -> tuple[tuple[float, float], ...]:
    """The points of a grading's log-log plot, largest size first: (d, N(>= d)) or (d, A_d / A).

    *rows*: ``(generation, size, count, ...)`` (e.g. :func:`grading` rows,
    or ``(r, 2**(-r/2), n)`` triples); sizes with no triangle are left out.
    Number form: N(>= d), the triangles at least as large as d.  Mass
    form: A_d / A, the share of the area in the size class d (a triangle
    of generation r has area 2**-r / 2); for a power law N(>= d) ~ d^-D
    the classes' counts go as d^-D and their areas as d^(2 - D).  (The
    cumulative A(< d) / A goes as d^(2 - D) only for a grading complete
    down to d -> 0: with its fine end still being produced it falls short
    at every size, and for D near 2, where the area is spread over all
    sizes, by far: docs/paper.md.)

    Parameters
    ----------
    rows : iterable of SizeRow
        ``(generation, size, count, ...)`` per size.
    form : {"number", "mass"}
        Which form.

    Returns
    -------
    tuple of (float, float)
        ``(d, y)``, the largest size first.

    Raises
    ------
    ValueError
        *form* is neither.

    Examples
    --------
    >>> grading_points([(0, 1.0, 1), (1, 2 ** -0.5, 2), (2, 0.5, 4)])
    ((1.0, 1), (0.7071067811865476, 3), (0.5, 7))
    >>> grading_points([(0, 1.0, 1), (1, 2 ** -0.5, 2), (2, 0.5, 4)], "mass")
    ((1.0, 0.3333333333333333), (0.7071067811865476, 0.3333333333333333), (0.5, 0.3333333333333333))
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
    return tuple((d, area[r] / total) for r, d, _n, *_ in present)


def fit_range(rows: Iterable[SizeRow]) -> tuple[int, int] | None:
    """The generations :func:`fractal_fit` fits over, (coarsest, finest), or None when fewer than two remain.

    The coarse end leaves out the largest size present (the unbroken
    originals, not part of the fragment population).  The fine end is the
    most numerous size of the rest (the coarsest of equals): finer sizes
    are fewer, so they are still being produced (in a power law with
    D > 0 each generation outnumbers the one before it, and a crushing
    front leaves its finest generations short).

    Parameters
    ----------
    rows : iterable of SizeRow
        ``(generation, size, count, ...)`` per size.

    Returns
    -------
    (int, int) or None
        The coarsest and finest generation of the range.

    Examples
    --------
    >>> fit_range([(0, 1.0, 5), (1, 0.7, 3), (2, 0.5, 9), (3, 0.35, 12), (4, 0.25, 4)])
    (1, 3)
    >>> fit_range([(0, 1.0, 5), (1, 0.7, 3)]) is None
    True
    """
    present = sorted((int(row[0]), int(row[2])) for row in rows if row[2] > 0)[1:]
    if len(present) < 2:
        return None
    most = max(n for _, n in present)
    finest = next(r for r, n in present if n == most)
    return present[0][0], finest


def fractal_fit(rows: Iterable[SizeRow], form: str = "number") -> FractalFit | None:
    """The fractal dimension of a grading over the range :func:`fit_range` states, or "no power law".

    The line is least squares over every size of the range (number form:
    log N(>= d) = c - D log d; mass form, 2D, the area of each size class
    (:func:`grading_points`): log A_d / A = c + (2 - D) log d).  It is a power law, and ``D`` is given, only when
    the range spans at least :data:`FIT_MIN_DECADES` decade of sizes, its
    R^2 is at least :data:`FIT_MIN_R2` and 0 < D < 2 (a grading of a plane);
    otherwise ``D`` is None and ``reason`` says which condition failed (the
    slope is kept, as a slope).  None when the range holds fewer than three
    sizes.

    Parameters
    ----------
    rows : iterable of SizeRow
        ``(generation, size, count, ...)`` per size (e.g. :func:`grading` rows).
    form : {"number", "mass"}
        The form fitted (:func:`grading_points`).

    Returns
    -------
    FractalFit or None
        The fit, or None when the range holds fewer than three sizes.

    Examples
    --------
    A population with N(>= d) = d**-1.5, and its finest two sizes depleted:

    >>> n = [round(1000 * 2 ** (0.75 * r)) for r in range(14)]
    >>> counts = [n[0]] + [b - a for a, b in zip(n, n[1:])][:11] + [40, 3]
    >>> fit = fractal_fit([(r, 2 ** (-r / 2), c) for r, c in enumerate(counts)])
    >>> round(fit.D, 2), fit.sizes, fit.power_law, round(fit.decades, 2)
    (1.5, 11, True, 1.51)

    Over less than a decade the same law is no power law:

    >>> short = fractal_fit([(r, 2 ** (-r / 2), c) for r, c in enumerate(counts[:7])])
    >>> short.D, short.power_law, short.reason
    (None, False, 'spans 0.75 decade of sizes (< 1)')
    """
    rows = list(rows)
    span = fit_range(rows)
    pts = grading_points(rows, form)
    if span is None:
        return None
    gens = {int(row[0]): float(row[1]) for row in rows if row[2] > 0}
    sizes = {gens[r] for r in range(span[0], span[1] + 1) if r in gens}
    cand = [(d, y) for d, y in pts if d in sizes and y > 0]
    if len(cand) < 3:
        return None
    b, _, r2 = _lsq([math.log(d) for d, _ in cand], [math.log(v) for _, v in cand])
    D = -b if form == "number" else 2.0 - b
    d_min, d_max = min(d for d, _ in cand), max(d for d, _ in cand)
    decades = math.log10(d_max / d_min)
    why = []
    if decades < FIT_MIN_DECADES - 1e-9:
        why.append(f"spans {decades:.2f} decade of sizes (< {FIT_MIN_DECADES:g})")
    if r2 < FIT_MIN_R2:
        why.append(f"R² {r2:.3f} < {FIT_MIN_R2:g}")
    if not D_RANGE[0] < D < D_RANGE[1]:
        why.append(f"D = {D:.2f} outside {D_RANGE[0]:g} < D < {D_RANGE[1]:g}")
    ok = not why
    return FractalFit(float(D) if ok else None, float(b), float(r2), d_min, d_max, len(cand), decades, form, ok,
                      "; ".join(why), pts)


def fractal_bootstrap(gradings: Sequence[Iterable[SizeRow]], form: str = "number", resamples: int = 2000,
                      level: float = 0.95, seed: int = 0) -> dict[str, float | int | None]:
    """D of the seeds' pooled grading, with a bootstrap confidence interval over the seeds.

    The gradings of the seeds (one list of ``(generation, size, count)``
    a seed) are summed generation by generation and fitted with
    :func:`fractal_fit`; each of *resamples* resamples draws as many seeds
    with replacement, pools them and fits again.  The resampling draws from a
    numpy Generator seeded with *seed*, not from a run's stream.

    Parameters
    ----------
    gradings : sequence of iterable of SizeRow
        One grading per seed.
    form : {"number", "mass"}
        The form fitted.
    resamples : int
        How many bootstrap resamples.
    level : float
        The confidence level of the interval.
    seed : int
        The seed of the resampling's generator.

    Returns
    -------
    dict
        ``D`` (of all seeds pooled, None when it is no power law), ``lo`` and
        ``hi`` (the percentile interval at *level* of the resamples' D, None
        unless every resample is a power law), ``power_law_share`` (the share
        of resamples that are), ``seeds`` and ``resamples``.

    Examples
    --------
    >>> N = [round(1000 * 2 ** (0.75 * r)) for r in range(12)]   # N(>= d) = 1000 d**-1.5
    >>> law = [(r, 2 ** (-r / 2), b - a) for r, (a, b) in enumerate(zip([0] + N, N))]
    >>> b = fractal_bootstrap([law, law, law], resamples=50)
    >>> round(b["D"], 1), b["power_law_share"], b["seeds"]
    (1.5, 1.0, 3)
    """
    import numpy as np

    seeds = [list(g) for g in gradings]
    if not seeds:
        return {"D": None, "lo": None, "hi": None, "power_law_share": None, "seeds": 0, "resamples": resamples}

    def pooled(idx: Iterable[int]) -> list[tuple[int, float, int]]:
        acc: dict[int, int] = {}
        for i in idx:
            for row in seeds[i]:
                acc[int(row[0])] = acc.get(int(row[0]), 0) + int(row[2])
        return [(r, 2.0 ** (-r / 2), n) for r, n in sorted(acc.items())]

    whole = fractal_fit(pooled(range(len(seeds))), form)
    rng = np.random.default_rng(seed)
    ds: list[float] = []
    for _ in range(resamples):
        fit = fractal_fit(pooled(rng.integers(0, len(seeds), len(seeds)).tolist()), form)
        if fit is not None and fit.D is not None:
            ds.append(fit.D)
    share = len(ds) / resamples if resamples else None
    lo = hi = None
    if ds and len(ds) == resamples:
        q = (1 - level) / 2
        lo, hi = float(np.quantile(ds, q)), float(np.quantile(ds, 1 - q))
    return {"D": whole.D if whole is not None else None, "lo": lo, "hi": hi, "power_law_share": share,
            "seeds": len(seeds), "resamples": resamples}


# ------------------------------------------------------------- settlement
def centroid_height(state: State) -> Fraction:
    """Height of the centroid of all the solid, exactly: Σ area · centroid y / Σ area (0 for an empty sample).

    Splitting conserves area and centroids (R4), so in a compression this
    moves only when triangles fall: it is the solid's potential energy
    per unit area and weight.

    Parameters
    ----------
    state : State
        The sample.

    Returns
    -------
    fractions.Fraction
        The centroid's height, d0.

    Examples
    --------
    >>> from triclast.state import State
    >>> centroid_height(State.solid(2, 3))
    Fraction(3, 2)
    """
    st = state.exact()
    return _centroid(st, _coords(st)) if len(st) else Fraction(0)


def _centroid(st: State, C: Any) -> Fraction:
    """:func:`centroid_height` of an exact state from its :func:`_coords` (None: Python integers)."""
    if C is None:
        num = den = 0
        for t in st:
            c = t.c
            a2 = abs((c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0]))
            num += a2 * (c[1] + c[3] + c[5])
            den += a2
    else:
        a2 = _twice_areas(C)
        ys = C[:, 1] + C[:, 3] + C[:, 5]
        # both factors fit int64 (_coords), their product need not: twice a unit triangle's area is one**2, its
        # three heights up to 3 H one, so from one = 2**19 on a 20-high sample it wraps.  Where the largest product
        # could pass 2**63 the products are Python integers; the sums always are (a sum of many could overflow)
        if int(a2.max()) * int(ys.max()) < 1 << 63:
            num = sum(map(int, (a2 * ys).tolist()))
        else:
            num = sum(a * y for a, y in zip(a2.tolist(), ys.tolist()))
        den = sum(map(int, a2.tolist()))
    return Fraction(num, 3 * den * st.one) if den else Fraction(0)


def _coords(st: State) -> Any:
    """The triangles' coordinates as an (n, 6) int64 array, or None when they are too large for products in int64."""
    import numpy as np

    if not len(st) or (3 * st.W * st.one + st.top()) >= 1 << 30:
        return None
    return np.array([t.c for t in st], dtype=np.int64)


def _twice_areas(C: Any) -> Any:
    """Twice each triangle's area, in the coordinates' integers (int64 rows of :func:`_coords`)."""
    import numpy as np

    return np.abs((C[:, 2] - C[:, 0]) * (C[:, 5] - C[:, 1]) - (C[:, 3] - C[:, 1]) * (C[:, 4] - C[:, 0]))


def _top_envelope(coords: Any, w1: int, bound: int) -> tuple[list[int], list[int]]:
    """Breakpoints X (0 = X[0] < ... < X[-1] = w1) and, per interval, twice the highest covered y (0 where empty).

    Coordinates are integers of one scale, x periodic with period *w1*.
    The triangles do not overlap, so between two consecutive vertex
    abscissae a single triangle is highest (two upper edges crossing
    there would overlap): the envelope is linear on each interval and its
    value at the interval's midpoint, doubled to stay in integers, gives
    its integral exactly.  Edges have slope 0 or ±1 (R1-R3: no rotation).
    *coords*: a sequence of 6-tuples, or an (n, 6) int64 array.  *bound*
    bounds every |coordinate|: beyond 2**58 the sums run on Python integers
    instead of int64 (an image's abscissa stays within bound + w1 of 0 and
    a doubled midpoint within [0, 2 w1], so the largest value, an edge's
    doubled height at a midpoint, stays under 4 (bound + w1) < 2**61).
    """
    import numpy as np

    big = 8 * (bound + w1) >= 1 << 62
    dt = object if big else np.int64
    C = coords if isinstance(coords, np.ndarray) and not big else np.array(coords, dtype=dt).reshape(-1, 6)
    xs, ys = C[:, 0::2], C[:, 1::2]
    # the images across x = 0 and x = W of the triangles that stick out of [0, W] (R3: x wraps)
    right = xs.max(axis=1) > w1
    left = xs.min(axis=1) < 0
    xs = np.concatenate([xs, xs[right] - w1, xs[left] + w1])
    ys = np.concatenate([ys, ys[right], ys[left]])
    lo = np.clip(xs.min(axis=1), 0, w1)
    hi = np.clip(xs.max(axis=1), 0, w1)
    X_ = np.concatenate([np.clip(xs.ravel(), 0, w1), np.array([0, w1], dtype=dt)])
    X = np.unique(X_) if not big else np.array(sorted({int(v) for v in X_}), dtype=object)
    top = np.zeros(len(X) - 1, dtype=dt)
    # object arrays are searched and sorted by comparing their Python integers, never through floats: past 2**53
    # neighbouring abscissae round to one float64, and a fragment between two of them was given no interval
    i0 = np.searchsorted(X, lo, "left")
    i1 = np.searchsorted(X, hi, "left")
    # the highest triangles first: once every interval's top is at least as high as the next triangle's highest
    # point, nothing below can change it (most of a sample lies under its surface layer)
    ymax = ys.max(axis=1)
    order = np.argsort(-ymax, kind="stable")
    start, size = 0, 64
    while start < len(order):
        chunk = order[start:start + size]
        start += len(chunk)
        size *= 2
        cnt = i1[chunk] - i0[chunk]
        tri = np.repeat(chunk, cnt)
        k = np.repeat(i0[chunk], cnt) + (np.arange(int(cnt.sum())) - np.repeat(np.cumsum(cnt) - cnt, cnt))
        m2 = (X[k] + X[k + 1])[:, None]
        # the three edges of every (triangle, interval) pair at once: P->Q, Q->R, R->P
        x1, y1 = xs[tri], ys[tri]
        x2, y2 = np.roll(x1, -1, axis=1), np.roll(y1, -1, axis=1)
        dx, dy = x2 - x1, y2 - y1
        span = (np.minimum(x1, x2) * 2 < m2) & (m2 < np.maximum(x1, x2) * 2)
        safe = np.where(span, dx, 1)
        slope = dy // safe
        if np.any(span & ((slope * safe != dy) | (abs(slope) > 1))):
            raise ValueError("an edge of slope other than 0 or ±1: not a triangle of the model (R1-R3)")
        best = np.where(span, 2 * y1 + slope * (m2 - 2 * x1), -1).max(axis=1)
        if big:
            _max_at(top, k, best)
        else:
            np.maximum.at(top, k, best)
        if start < len(order) and bool(np.all(top >= 2 * ymax[order[start]])):
            break
    return [int(v) for v in X], [int(v) for v in top]


def _max_at(top: object, k: object, vals: object) -> None:
    """np.maximum.at for object arrays (Python integers)."""
    for i, v in zip(k, vals):  # type: ignore[call-overload]
        if v > top[i]:  # type: ignore[index]
            top[i] = v  # type: ignore[index]


def surface_height(state: State) -> Fraction:
    """The sample's mean surface height h_s = (1/W) ∫ top(x) dx, exactly (d0).

    top(x) is the highest covered point above x (0 over an empty column);
    x wraps with the period W.  Unlike the highest point of all, which one
    triangle sets, h_s moves with the whole surface: one triangle of area
    A resting on the sample raises it by its area plus the void it covers,
    over W, i.e. by A / W when it rests on a flat surface
    (``tests/test_r13_settlement.py``).

    Parameters
    ----------
    state : State
        The sample.

    Returns
    -------
    fractions.Fraction
        h_s, d0 (0 for an empty sample).

    Raises
    ------
    ValueError
        A triangle with an edge of slope other than 0 or ±1 (not of the model, R1-R3).

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(4, 3)
    >>> surface_height(st)
    Fraction(3, 1)
    >>> st.remove(max(st.ids())) and None       # one half-square off the top row
    >>> surface_height(st)
    Fraction(23, 8)
    """
    st = state.exact()
    if not len(st):
        return Fraction(0)
    return _surface(st, _coords(st))


def _surface(st: State, C: Any) -> Fraction:
    """:func:`surface_height` of a non-empty exact state, from its :func:`_coords` (None: Python integers)."""
    w1 = st.W * st.one
    X, top = _top_envelope(C if C is not None else [t.c for t in st], w1, 2 * w1 + st.top())
    acc = sum(w * t for w, t in zip((b - a for a, b in zip(X, X[1:])), top))
    return Fraction(acc, 2 * w1 * st.one)


def settlement(state: State) -> dict[str, Fraction | None]:
    """{"top", "surface", "centroid", "whole"} of a state in one pass over its triangles (exact).

    The highest point, :func:`surface_height`, :func:`centroid_height` and
    :func:`void_ratio_below` the surface, as :class:`triclast.reporters.Settlement`
    records them after every pass.

    Parameters
    ----------
    state : State
        The sample.

    Returns
    -------
    dict of str to fractions.Fraction or None
        ``top`` (d0), ``surface`` (d0), ``centroid`` (d0) and ``whole``, the
        void ratio below the surface (None when no solid lies below it).

    Examples
    --------
    >>> from triclast.state import State
    >>> settlement(State.solid(2, 3))
    {'top': Fraction(3, 1), 'surface': Fraction(3, 1), 'centroid': Fraction(3, 2), 'whole': Fraction(0, 1)}
    """
    st = state.exact()
    if not len(st):
        return {"top": Fraction(0), "surface": Fraction(0), "centroid": Fraction(0), "whole": None}
    C = _coords(st)
    h = _surface(st, C)
    s = _solid_below(st, C, [h])[0] if h > 0 else Fraction(0)
    return {"top": Fraction(st.top(), st.one), "surface": h, "centroid": _centroid(st, C),
            "whole": (st.W * h - s) / s if s else None}


def solid_below(state: State, y: Bound) -> Fraction:
    """Exact solid area of [0, W] x [0, y].

    Parameters
    ----------
    state : State
        The sample.
    y : Bound
        The height (d0).

    Returns
    -------
    fractions.Fraction
        The solid area below *y*, d0².

    Examples
    --------
    >>> from triclast.state import State
    >>> solid_below(State.solid(2, 3), Fraction(5, 2)), solid_below(State.solid(2, 3), 9)
    (Fraction(5, 1), Fraction(6, 1))
    """
    return solid_below_each(state, [y])[0]


def solid_below_each(state: State, heights: Sequence[Bound]) -> list[Fraction]:
    """Exact solid area of [0, W] x [0, y] for every y of *heights* (any rationals), in one pass over the triangles.

    Only the triangles that a height cuts are clipped (:func:`~triclast.kernel.area.band_areas`);
    those wholly below it count whole.

    Parameters
    ----------
    state : State
        The sample.
    heights : sequence of Bound
        The heights (d0).

    Returns
    -------
    list of fractions.Fraction
        The solid area below each height, d0², in the order of *heights*.

    Examples
    --------
    >>> from triclast.state import State
    >>> solid_below_each(State.solid(2, 3), [0, Fraction(1, 10), 3])
    [Fraction(0, 1), Fraction(1, 5), Fraction(6, 1)]
    """
    st = state.exact()
    ys = [Fraction(y) for y in heights]
    if not len(st):
        return [Fraction(0) for _ in ys]
    return _solid_below(st, _coords(st), ys)


def _solid_below(st: State, C: Any, ys: Sequence[Fraction]) -> list[Fraction]:
    """:func:`solid_below_each` of a non-empty exact state from its :func:`_coords` (None: Python integers)."""
    one2 = 2 * st.one * st.one
    out: list[Fraction] = []
    if C is None:
        tris = [t.c for t in st]
        for y in ys:
            s1 = y * st.one
            whole = sum(abs((c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0])) for c in tris
                        if max(c[1], c[3], c[5]) <= s1)
            cut = [c for c in tris if min(c[1], c[3], c[5]) < s1 < max(c[1], c[3], c[5])]
            out.append(Fraction(whole, one2) + (band_areas(cut, st.scale, [Fraction(0), y])[0] if cut and y > 0 else 0))
        return out
    a2 = _twice_areas(C)
    ymin, ymax = C[:, 1::2].min(axis=1), C[:, 1::2].max(axis=1)
    for y in ys:
        if y <= 0:
            out.append(Fraction(0))
            continue
        s1 = y * st.one
        # integers against a rational: v <= s1 exactly when v <= floor(s1), v < s1 when v < ceil(s1)
        below = ymax <= math.floor(s1)
        cut = ~below & (ymin < math.ceil(s1))
        whole = sum(map(int, a2[below].tolist()))
        rows = [cast(Coords, tuple(int(v) for v in row)) for row in C[cut]]
        out.append(Fraction(whole, one2) + (band_areas(rows, st.scale, [Fraction(0), y])[0] if rows else 0))
    return out


def void_ratio_below(state: State, y: Bound) -> Fraction | None:
    """Void ratio of the whole sample below the height *y*: (W y - solid below y) / solid below y.

    Parameters
    ----------
    state : State
        The sample.
    y : Bound
        The height (d0).

    Returns
    -------
    fractions.Fraction or None
        The void ratio, or None when no solid lies below *y*.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> st.remove(0) and None
    >>> void_ratio_below(st, 1), void_ratio_below(st, 0)
    (Fraction(1, 3), None)
    """
    y = Fraction(y)
    s = solid_below(state, y)
    return (state.W * y - s) / s if s else None


# ----------------------------------------------------------- yield stress
#: the yield rules :func:`yield_point` is read with: cumulative fractures reaching 1, 5 and 25 % of the initial triangles
YIELD_SHARES = (Fraction(1, 100), Fraction(5, 100), Fraction(25, 100))


def yield_point(passes: Iterable[dict[str, object]] | Iterable[object], share: Bound = Fraction(5, 100),
                n0: int | None = None) -> dict[str, int | float] | None:
    """The compression's yield by a stated rule: the first pass after which the fractures so far reach *share* of n0.

    The test is exact (fractures >= share n0).

    Parameters
    ----------
    passes : iterable of dict
        The compression's pass summaries in order (``Fracture.history`` or
        ``history.csv`` rows: ``pass``, ``stress``, ``fractures`` and ``n``,
        the triangles at the pass's start).
    share : Bound
        The share of n0 the cumulative fractures must reach (:data:`YIELD_SHARES`).
    n0 : int, optional
        The initial triangles; default ``n`` of the first pass, the loose sample's count.

    Returns
    -------
    dict or None
        ``{"pass", "stress", "fractures"}`` of that pass (fractures cumulative),
        or None when the run never gets there.

    Examples
    --------
    >>> hist = [{"pass": 1, "stress": 1.0, "fractures": 1, "n": 100}, {"pass": 2, "stress": 1.01, "fractures": 3, "n": 101},
    ...         {"pass": 3, "stress": 1.0201, "fractures": 2, "n": 104}]
    >>> yield_point(hist, Fraction(1, 100)), yield_point(hist, Fraction(5, 100))["pass"], yield_point(hist, Fraction(1, 10))
    ({'pass': 1, 'stress': 1.0, 'fractures': 1}, 3, None)
    """
    share = Fraction(share)
    cum = 0
    for h in passes:
        row = h if isinstance(h, dict) else dict(h)  # type: ignore[call-overload]
        if n0 is None:
            n0 = int(row["n"])
        cum += int(row["fractures"])
        if cum >= share * n0:
            return {"pass": int(row["pass"]), "stress": float(row["stress"]), "fractures": cum}
    return None
