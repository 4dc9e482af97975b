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

import numpy as np
import shapely
from shapely.geometry import Polygon

from triclast.errors import PrecisionError
from triclast.kernel import dyadic

__all__ = ["polygon", "polygons", "images", "to_wkb", "overlapping_pairs", "contacts_within"]


def _xy(t, shift=0):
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


def polygon(t, image=0):
    """The Shapely polygon of triangle *t* (its image shifted by ``image * W``), exact or PrecisionError."""
    return Polygon(_xy(t, image * t._state.Wsc))


def images(t, k=(-1, 0, 1)):
    """Polygons of the images of *t* shifted by each k W."""
    return [polygon(t, j) for j in k]


def polygons(state, ids=None):
    """A MultiPolygon of the stored triangles (or of *ids*), exact or PrecisionError."""
    sel = state if ids is None else (state[i] for i in ids)
    return shapely.MultiPolygon([polygon(t) for t in sel])


def to_wkb(state, hex=False):
    """WKB of :func:`polygons` (exact: every coordinate is checked to be a float64)."""
    return shapely.to_wkb(polygons(state), hex=hex)


def overlapping_pairs(state):
    """Pairs (a, b) whose interiors overlap, by Shapely predicates on all images.

    An independent check of the engine (it uses GEOS, not the kernel):
    ``overlaps`` or ``contains`` or ``within`` in the DE-9IM sense with an
    interior intersection (``relate_pattern 'T********'``).
    """
    geoms, owners = [], []
    for t in state:
        for k in (-1, 0, 1):
            geoms.append(polygon(t, k))
            owners.append(t.id)
    geoms = np.array(geoms, dtype=object)
    tree = shapely.STRtree(geoms)
    left, right = tree.query(geoms, predicate="intersects")
    out = set()
    for i, j in zip(left.tolist(), right.tolist()):
        a, b = owners[i], owners[j]
        if a < b and shapely.relate_pattern(geoms[i], geoms[j], "T********"):
            out.add((a, b))
    return sorted(out)


def contacts_within(state, eps=1e-6):
    """{id: set of neighbour ids} at Shapely distance <= eps * min(d) (a float cross-check of R15)."""
    geoms, owners, legs = [], [], []
    for t in state:
        for k in (-1, 0, 1):
            geoms.append(polygon(t, k))
            owners.append(t.id)
            legs.append(2.0 ** (-t.r / 2))
    geoms = np.array(geoms, dtype=object)
    tree = shapely.STRtree(geoms)
    tol = eps * max(legs, default=1.0)
    left, right = tree.query(geoms, predicate="dwithin", distance=tol)
    out = {t.id: set() for t in state}
    for i, j in zip(left.tolist(), right.tolist()):
        a, b = owners[i], owners[j]
        if a != b and shapely.distance(geoms[i], geoms[j]) <= eps * min(legs[i], legs[j]):
            out[a].add(b)
            out[b].add(a)
    return out
