"""The Shapely adapter: triangles as Shapely polygons, for what Shapely is good at.

Predicates for independent checks, distances, areas, WKB export and
plotting.  Shapely works in float64, so every conversion here is checked:
a coordinate that float64 cannot hold exactly raises
:class:`~triclast.errors.PrecisionError` naming the triangle (never a
silent rounding).  Nothing in the engine depends on this module: the exact
answers come from :mod:`triclast.kernel`.

Examples
--------
>>> from triclast.state import State
>>> st = State.solid(2, 1)
>>> polygon(st[0]).wkt
'POLYGON ((1 0, 1 1, 0 0, 1 0))'
>>> overlapping_pairs(st), round(polygons(st).area, 12)
([], 2.0)
>>> st.rescale(60); t = st[0]; st.move(t, 1, 0)
False
>>> polygon(t)
Traceback (most recent call last):
...
triclast.errors.PrecisionError: triangle 0: coordinate 1152921504606846977/1152921504606846976 is not exactly a float64
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import shapely
from shapely.geometry import Polygon

from triclast.errors import PrecisionError
from triclast.kernel import dyadic

if TYPE_CHECKING:  # the kernel imports nothing of triclast above it at run time
    from triclast.state import State, Tri

__all__ = ["polygon", "polygons", "images", "to_wkb", "overlapping_pairs", "contacts_within"]


def _xy(t: Tri, shift: int = 0) -> list[tuple[float, float]]:
    st = t._state
    sc = st.scale
    out = []
    for i in range(0, 6, 2):
        x, y = t.c[i] + shift, t.c[i + 1]
        for v in (x, y):
            if not dyadic.float64_exact(v, sc):
                raise PrecisionError(f"triangle {t.id}: coordinate {dyadic.fmt(v, sc)} is not exactly a float64")
        out.append((dyadic.to_float(x, sc), dyadic.to_float(y, sc)))
    return out


def polygon(t: Tri, image: int = 0) -> Polygon:
    """The Shapely polygon of triangle *t* (its image shifted by ``image * W``), exact or PrecisionError.

    Parameters
    ----------
    t : Tri
        A triangle of a state.
    image : int
        Which image: the polygon is shifted by ``image * W`` in x (R3).

    Returns
    -------
    shapely.Polygon
        Its vertices P, Q, R in float64, real units.

    Raises
    ------
    triclast.errors.PrecisionError
        A coordinate is not exactly a float64.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 1)
    >>> polygon(st[0]).wkt, polygon(st[0], 1).wkt
    ('POLYGON ((1 0, 1 1, 0 0, 1 0))', 'POLYGON ((3 0, 3 1, 2 0, 3 0))')
    """
    return Polygon(_xy(t, image * t._state.Wsc))


def images(t: Tri, k: Iterable[int] = (-1, 0, 1)) -> list[Polygon]:
    """Polygons of the images of *t* shifted by each k W.

    Parameters
    ----------
    t : Tri
        A triangle of a state.
    k : iterable of int
        The images, as multiples of the period W.

    Returns
    -------
    list of shapely.Polygon
        One polygon per k, in the order of *k*.

    Raises
    ------
    triclast.errors.PrecisionError
        A coordinate is not exactly a float64.

    Examples
    --------
    >>> from triclast.state import State
    >>> [p.bounds for p in images(State.solid(2, 1)[0])]
    [(-2.0, 0.0, -1.0, 1.0), (0.0, 0.0, 1.0, 1.0), (2.0, 0.0, 3.0, 1.0)]
    """
    return [polygon(t, j) for j in k]


def polygons(state: State, ids: Iterable[int] | None = None) -> shapely.MultiPolygon:
    """A MultiPolygon of the stored triangles (or of *ids*), exact or PrecisionError.

    Parameters
    ----------
    state : State
        The state.
    ids : iterable of int, optional
        The triangles; default every one.

    Returns
    -------
    shapely.MultiPolygon
        One polygon per triangle, as stored (not wrapped).

    Raises
    ------
    triclast.errors.PrecisionError
        A coordinate is not exactly a float64.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 1)
    >>> len(polygons(st).geoms), polygons(st, [0, 1]).area
    (4, 1.0)
    """
    sel = state if ids is None else (state[i] for i in ids)
    return shapely.MultiPolygon([polygon(t) for t in sel])


def to_wkb(state: State, hex: bool = False) -> bytes | str:
    """WKB of :func:`polygons` (exact: every coordinate is checked to be a float64).

    Parameters
    ----------
    state : State
        The state.
    hex : bool
        Hexadecimal text instead of bytes.

    Returns
    -------
    bytes or str
        The MultiPolygon's WKB.

    Raises
    ------
    triclast.errors.PrecisionError
        A coordinate is not exactly a float64.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 1)
    >>> shapely.from_wkb(to_wkb(st)).equals(polygons(st)), to_wkb(st, hex=True)[:10]
    (True, '0106000000')
    """
    return shapely.to_wkb(polygons(state), hex=hex)


def overlapping_pairs(state: State) -> list[tuple[int, int]]:
    """Pairs (a, b) whose interiors overlap, by Shapely predicates on all images.

    An independent check of the engine (it uses GEOS, not the kernel):
    ``overlaps`` or ``contains`` or ``within`` in the DE-9IM sense with an
    interior intersection (``relate_pattern 'T********'``).

    Parameters
    ----------
    state : State
        The state checked.

    Returns
    -------
    list of (int, int)
        The pairs of ids, a < b, ascending; empty for a valid packing.

    Raises
    ------
    triclast.errors.PrecisionError
        A coordinate is not exactly a float64.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 1)
    >>> overlapping_pairs(st)
    []
    >>> st.move(st[0], 1, 0) and None        # onto triangle 2
    >>> overlapping_pairs(st)
    [(0, 2)]
    """
    polys: list[Polygon] = []
    owners: list[int] = []
    for t in state:
        for k in (-1, 0, 1):
            polys.append(polygon(t, k))
            owners.append(t.id)
    geoms: npt.NDArray[np.object_] = np.array(polys, dtype=object)
    tree = shapely.STRtree(geoms)
    left, right = tree.query(geoms, predicate="intersects")
    out: set[tuple[int, int]] = set()
    for i, j in zip(left.tolist(), right.tolist()):
        a, b = owners[i], owners[j]
        if a < b and shapely.relate_pattern(geoms[i], geoms[j], "T********"):
            out.add((a, b))
    return sorted(out)


def contacts_within(state: State, eps: float = 1e-6) -> dict[int, set[int]]:
    """{id: set of neighbour ids} at Shapely distance <= eps * min(d) (a float cross-check of R15).

    Parameters
    ----------
    state : State
        The state.
    eps : float
        The relative tolerance of R15, in float64.

    Returns
    -------
    dict of int to set of int
        Every triangle's neighbours in contact (every image considered), symmetric.

    Raises
    ------
    triclast.errors.PrecisionError
        A coordinate is not exactly a float64.

    Examples
    --------
    >>> from triclast.state import State
    >>> {k: sorted(v) for k, v in contacts_within(State.solid(2, 1)).items()}
    {0: [1, 2, 3], 1: [0, 2, 3], 2: [0, 1, 3], 3: [0, 1, 2]}
    """
    polys: list[Polygon] = []
    owners: list[int] = []
    legs: list[float] = []
    for t in state:
        for k in (-1, 0, 1):
            polys.append(polygon(t, k))
            owners.append(t.id)
            legs.append(2.0 ** (-t.r / 2))
    geoms: npt.NDArray[np.object_] = np.array(polys, dtype=object)
    tree = shapely.STRtree(geoms)
    tol = eps * max(legs, default=1.0)
    left, right = tree.query(geoms, predicate="dwithin", distance=tol)
    out: dict[int, set[int]] = {t.id: set() for t in state}
    for i, j in zip(left.tolist(), right.tolist()):
        a, b = owners[i], owners[j]
        if a != b and shapely.distance(geoms[i], geoms[j]) <= eps * min(legs[i], legs[j]):
            out[a].add(b)
            out[b].add(a)
    return out
