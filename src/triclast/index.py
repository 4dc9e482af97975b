"""The spatial index: candidates for exact tests, never answers.

A multi-level grid on the state's own exact numbers (no float boxes, no
rounding).  A triangle of *level* L is one whose box is at most 2^-L on
each side (for a model triangle of generation r, L = floor(r / 2): the box
of an even generation is its legs, of an odd one its hypotenuse).  It is
filed in the one cell of side 2^-L that holds the lower left corner of its
box, so a query box meets it only if that cell lies in the query's cells
or one to the left or below.  Cells are found by a floor division of the
exact coordinates (a shift for integers at the shared scale), so an index
never loses a candidate, at any scale and any size of number.

Each triangle is filed with the box of its stored position (right-angle
vertex in [0, W)); a query box is looked up at every shift ``j W`` that
can reach a stored box, and each hit is returned as ``(Tri, ox)``, ox =
``j W`` in the state's numbers: the image ``B + j W`` of triangle B meets
the query box.  The box test is exact and closed (touching boxes are
candidates), on the triangles' current supports.

Why a grid and not an R-tree: the initialisation files thousands of equal
unit triangles and updates one after every application of the kinematic
rule; a dictionary cell lookup costs a fraction of a microsecond, an R-tree
query through ctypes about 20 and an R*-tree delete over a hundred.  For
the fragments of a compression every level keeps coarser copies of its
grid (every second level down to unit cells), and a query reads, for each
level, the finest copy that needs few cells, or scans the level's members
when that is cheaper still.

Examples
--------
>>> from triclast.state import State
>>> st = State.solid(3, 2)
>>> sorted((t.id, ox) for t, ox in st.neighbours((0, 0, 1, 1)))   # boxes meeting the unit square at the origin
[(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (5, -3), (6, 0), (7, 0), (8, 0), (9, 0), (10, 0), (11, -3)]
>>> len(st.index), st.index.levels()
(12, {0: 12})
"""

from __future__ import annotations

import math
from fractions import Fraction

__all__ = ["SpatialIndex", "LIMIT"]

#: a query reads a level through the finest of its grids that needs at most this many cells
LIMIT = 48


def _ceil_log2(e):
    """The smallest integer k with e <= 2**k, exactly, for a positive int, float or Fraction."""
    if isinstance(e, int):
        return (e - 1).bit_length()
    f = Fraction(e)
    n, d = f.numerator, f.denominator
    k = n.bit_length() - d.bit_length()
    # now 2**(k-1) < n/d < 2**(k+1)
    if (n << max(0, -k)) > (d << max(0, k)):
        k += 1
    return k


def _floor_at(v, level):
    """floor(v * 2**level) for a kernel number v (int, float or Fraction), exactly."""
    if level >= 0:
        return math.floor(v * (1 << level))
    return math.floor(v / (1 << -level))


class SpatialIndex:
    """The multi-level grid of one state's triangles (see the module docstring).

    Parameters
    ----------
    state : triclast.state.State
        The state whose numbers (scale, W) the index reads.

    Notes
    -----
    ``insert``/``update`` read the triangle's current supports; between
    two updates of a moving triangle its entry still holds the old cell
    (the falling effect updates it once, when the triangle rests).
    """

    def __init__(self, state):
        self._state = state
        self._native = state.kernel.native
        self._where = {}  # id -> (level, {pyramid level: (cx, cy)})
        self._grids = {}  # (level, pyramid level) -> {cx: {cy: {id: Tri}}}
        self._members = {}  # level -> {id: Tri}
        self._pyr = {}  # level -> the pyramid levels it is filed at, finest first
        self._rows = {}  # level -> {cy: {id: Tri}} at the level's own cells (for reaches_above)
        self._top = {}  # level -> highest cy ever filed
        self._lmin = None  # coarsest level ever filed: how far a stored box may stick out of [0, W]
        self._reach_key = self._reach_val = None

    def __len__(self):
        return len(self._where)

    def __contains__(self, tid):
        return tid in self._where

    def levels(self):
        """{level: number of triangles filed at it}."""
        return {lv: len(m) for lv, m in sorted(self._members.items()) if m}

    # ------------------------------------------------------------ numbers
    def _level(self, s):
        e = s[1] - s[0]
        h = s[3] - s[2]
        if h > e:
            e = h
        if self._native:
            return self._state.scale - (e - 1).bit_length()
        return -_ceil_log2(e)

    def _cell(self, s, level, pl):
        if self._native:
            sh = self._state.scale - pl
            return s[0] >> sh, s[2] >> sh
        return _floor_at(s[0], pl), _floor_at(s[2], pl)

    # ------------------------------------------------------------ changes
    def insert(self, t):
        """File triangle *t* by its current supports."""
        tid = t.id
        if tid in self._where:
            raise KeyError(f"triangle {tid} is already indexed")
        self._file(t, self._level(t.s))

    def _file(self, t, level):
        pyr = self._pyr.get(level)
        if pyr is None:
            # the level itself, then every second level down to unit cells
            pyr = self._pyr[level] = (level,) + tuple(range(level - 1 - (level - 1) % 2, -1, -2)) if level > 0 else (level,)
            self._members[level] = {}
            self._rows[level] = {}
            if self._lmin is None or level < self._lmin:
                self._lmin = level
        s = t.s
        cells = []
        grids = self._grids
        for pl in pyr:
            cx, cy = self._cell(s, level, pl)
            cells.append((cx, cy))
            g = grids.get((level, pl))
            if g is None:
                g = grids[(level, pl)] = {}
            row = g.get(cy)
            if row is None:
                row = g[cy] = {}
            c = row.get(cx)
            if c is None:
                row[cx] = [t]
            else:
                c.append(t)
        cy = cells[0][1]
        if cy > self._top.get(level, cy - 1):
            self._top[level] = cy
        row = self._rows[level].get(cy)
        if row is None:
            self._rows[level][cy] = {t.id: t}
        else:
            row[t.id] = t
        self._members[level][t.id] = t
        # (level, the cell at each of its grids, finest first): a tuple, the smallest record per triangle
        self._where[t.id] = (level, tuple(cells))

    def delete(self, tid):
        """Forget triangle *tid*."""
        level, cells = self._where.pop(tid)
        t = self._members[level].pop(tid)
        grids = self._grids
        for pl, (cx, cy) in zip(self._pyr[level], cells):
            g = grids[(level, pl)]
            row = g[cy]
            c = row[cx]
            if len(c) == 1:
                del row[cx]
                if not row:
                    del g[cy]
            else:
                c.remove(t)
        rows = self._rows[level]
        cy = cells[0][1]
        row = rows[cy]
        del row[tid]
        if not row:
            del rows[cy]

    def update(self, t):
        """Re-file *t* after it moved (nothing to do when it stays in its cells)."""
        level, cells = self._where[t.id]
        # the coarser cells are floors of the level's own cell: unchanged with it
        if self._native:
            if self._cell(t.s, level, level) == cells[0]:
                return
        else:
            new = self._level(t.s)  # a rounded translation may change a float box's size
            if new == level and self._cell(t.s, level, level) == cells[0]:
                return
            level = new
        self.delete(t.id)
        self._file(t, level)

    # ------------------------------------------------------------ queries
    def _reach(self):
        """How far a stored box may stick out of [0, W], in the state's numbers (cached per scale)."""
        st = self._state
        key = (st.scale, self._lmin)
        if self._reach_key != key:
            lmin = self._lmin
            sc = st.scale if self._native else 0
            self._reach_val = 1 << (sc - lmin) if sc >= lmin else Fraction(1, 1 << (lmin - sc))
            self._reach_key = key
        return self._reach_val

    def query(self, x0, y0, x1, y1, exclude=None, below=False):
        """Every ``(Tri, ox)`` whose box, shifted by ox = j W, meets the closed box [x0, x1] x [y0, y1].

        With *below*, a box that starts at or above y1 (touching the query
        box's top edge from above) is left out: it cannot meet anything
        inside the box that moves downwards.  Rows of cells are read from
        the top down, so the hits come roughly from the highest to the
        lowest.  *exclude*, a triangle, is left out.
        """
        if not self._where:
            return []
        st = self._state
        native = self._native
        W = st.Wsc
        sc = st.scale
        reach = self._reach()
        # the shifts j for which [x0 - jW, x1 - jW] can meet [-reach, W + reach]
        jlo = -int((W + reach - x0) // W)
        jhi = int((x1 + reach) // W)
        # "starts at or below the top": y0 <= y1, or strictly below it
        if not below:
            yb = y1
        elif native or isinstance(y1, int):
            yb = y1 - 1
        else:
            yb = math.nextafter(y1, -math.inf) if isinstance(y1, float) else None
        if yb is None:  # a Fraction: no next number below; filter exactly
            return [(t, ox) for t, ox in self.query(x0, y0, x1, y1, exclude) if t.s[2] < y1]
        out = []
        add = out.append
        grids = self._grids
        for level, members in self._members.items():
            if not members:
                continue
            pyr = self._pyr[level]
            for j in range(jlo, jhi + 1):
                ox = j * W
                qx0 = x0 - ox
                qx1 = x1 - ox
                for pl in pyr:
                    # the cells of the box, one more to the left and below; columns clipped to where
                    # lower left corners are filed (from -reach to W: P.x lies in [0, W))
                    if native:
                        sh = sc - pl
                        cx0 = (qx0 >> sh) - 1
                        cx1 = qx1 >> sh
                        cy0 = (y0 >> sh) - 1
                        cy1 = yb >> sh
                        lo = -reach >> sh
                        hi = (W - 1) >> sh
                    else:
                        cx0, cx1 = _floor_at(qx0, pl) - 1, _floor_at(qx1, pl)
                        cy0, cy1 = _floor_at(y0, pl) - 1, _floor_at(yb, pl)
                        lo, hi = _floor_at(-reach, pl), _floor_at(W, pl)
                    if cx0 < lo:
                        cx0 = lo
                    if cx1 > hi:
                        cx1 = hi
                    n = (cx1 - cx0 + 1) * (cy1 - cy0 + 1)
                    if n <= LIMIT:
                        break
                if cx1 < cx0:
                    continue
                if n > len(members):
                    # fewer members than cells (a box far taller or wider than the sample): scan them
                    for t in members.values():
                        s = t.s
                        if s[0] <= qx1 and s[1] >= qx0 and s[2] <= yb and s[3] >= y0 and t is not exclude:
                            add((t, ox))
                    continue
                get = grids[(level, pl)].get
                xs = range(cx0, cx1 + 1)
                for cy in range(cy1, cy0 - 1, -1):
                    row = get(cy)
                    if row is None:
                        continue
                    rget = row.get
                    for cx in xs:
                        c = rget(cx)
                        if c is None:
                            continue
                        for t in c:
                            s = t.s
                            if s[0] <= qx1 and s[1] >= qx0 and s[2] <= yb and s[3] >= y0 and t is not exclude:
                                add((t, ox))
        return out

    def shifts(self, x0, x1):
        """The shifts j for which [x0 - j W, x1 - j W] (real units, floats) can meet a filed box.

        For tools that query a float structure of their own image by image
        (the Shapely kernel); :meth:`query` finds the shifts itself, exactly.
        """
        w = float(self._state.W)
        reach = 2.0 ** -self._lmin if self._lmin is not None else 1.0
        return range(math.ceil((x0 - w - reach) / w), math.floor((x1 + reach) / w) + 1)

    def reaches_above(self, y):
        """True when the top of some filed triangle lies strictly above *y* (state numbers).

        Reads only the rows of cells that can hold such a triangle (its box
        is at most one cell high, so its lower corner lies at most one row
        below *y*'s).
        """
        native = self._native
        sc = self._state.scale
        for level, rows in self._rows.items():
            if not rows:
                continue
            if native:
                sh = sc - level
                cy = (y >> sh) - 1
            else:
                cy = _floor_at(y, level) - 1
            top = self._top[level]
            if top - cy > len(rows):
                # a level with few rows far above y: read the rows it has
                cands = [r for k, r in rows.items() if k >= cy]
            else:
                cands = [rows[k] for k in range(cy, top + 1) if k in rows]
            for row in cands:
                for t in row.values():
                    if t.s[3] > y:
                        return True
        return False
