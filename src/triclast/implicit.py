"""The implicit-voids model of McDowell, Bolton & Robertson (1996): MODEL.md R19.

The solid array of R5, periodic in x *and* y; nothing moves, nothing falls.
A triangle's coordination number C is the number of triangles that share a
piece of edge of positive length with it (the array has no gaps, so
C >= 3).  Passes and the stress ramp are those of R17-R18, run by the same
helpers as the explicit model (:func:`~triclast.effects.weibull.decide`,
:class:`~triclast.effects.ramp.Ramp`); a fractured triangle is replaced
in place by its two children (R4).  The voids are not in the geometry:
the void ratio starts at e0 and drops at the end of every level by the
work equation

    de = (K / s) * sum_r B_r d_r,

B_r the fractures of triangles of size d_r = 2**(-r/2) during the level,
s the level's stress.

Coordinates are exact integers at a shared scale (see
:mod:`triclast.kernel.dyadic`), and every triangle stays inside its
ancestor's unit square, so the triangles are returned inside
[0, nx] x [0, ny] (no wrap-around normalisation is needed for a picture).

Examples
--------
>>> model = ImplicitModel(4, 4, m=3, a=3, K=0.1, e0=1.0, seed=0)
>>> curve, triangles = model.run(passes=40)
>>> len(triangles) > 32, min(model.coordination().values()) >= 3
(True, True)
>>> e = [p["void_ratio"] for p in curve]
>>> all(b <= a for a, b in zip(e, e[1:])) and e[-1] < e[0]     # a level may break nothing
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import NamedTuple, TypeAlias, cast

from triclast.effects.ramp import LevelMeasure, LevelPoint, PassSummary, Ramp, validate_stops
from triclast.effects.weibull import decide, validate_weibull
from triclast.errors import SceneError
from triclast.kernel import dyadic
from triclast.kernel.contact import shares_edge
from triclast.kernel.triangle import Coords, scale_coords, split
from triclast.rng import Stream
from triclast.state import PATTERNS, Vertices, square_halves

__all__ = ["ImplicitModel", "ImplicitResult", "work_equation_de", "Entry"]

#: The unit square ``(i, j)`` a triangle lies in.
Cell: TypeAlias = tuple[int, int]
#: One triangle of an :class:`ImplicitModel`: the list ``[r, coordinates, cell]`` (coordinates integers at the
#: model's scale).  A list because a rescale replaces the coordinates in place; a type cannot follow its
#: positions, so each read states what it takes from it.
Entry: TypeAlias = "list[int | Coords | Cell]"


def work_equation_de(stress: float, by_generation: Mapping[int, int], K: float) -> float:
    """The void-ratio drop of one level (R19), ``(K / s) * sum_r B_r d_r`` with d_r = 2**(-r/2).

    Parameters
    ----------
    stress : float
        The level's stress s.
    by_generation : mapping of int to int
        B_r, the level's fractures of each generation r.
    K : float
        The work equation's constant.

    Returns
    -------
    float
        de (the sum taken with ``math.fsum``).

    Examples
    --------
    >>> work_equation_de(2.0, {0: 3, 2: 4}, 0.5)       # 0.25 * (3 * 1 + 4 * 0.5)
    1.25
    """
    total = math.fsum(b * 2.0 ** (-r / 2) for r, b in by_generation.items())
    return K / stress * total


class ImplicitResult(NamedTuple):
    """What :meth:`ImplicitModel.run` returns.

    Parameters
    ----------
    curve : list of LevelPoint
        One dict per completed level: level, pass, stress, void_ratio, de,
        triangles, fractures, by_generation, passes.
    triangles : list of (int, int, tuple)
        (id, r, ((Px, Py), (Qx, Qy), (Rx, Ry))) with exact Fractions, ascending id.

    Examples
    --------
    >>> res = ImplicitModel(2, 2, m=3, a=3, K=0.1, e0=1.0).run(passes=3)
    >>> curve, triangles = res
    >>> res.curve is curve, len(triangles) == curve[-1]["triangles"]
    (True, True)
    """

    #: one dict per completed level: level, pass, stress, void_ratio, de,
    #: triangles, fractures, by_generation, passes
    curve: list[LevelPoint]
    #: (id, r, ((Px, Py), (Qx, Qy), (Rx, Ry))) with exact Fractions, ascending id
    triangles: list[tuple[int, int, Vertices]]


class ImplicitModel:
    r"""The solid array under a stress ramp with implicit voids (R19).

    Parameters
    ----------
    nx, ny : int
        Squares across and up (>= 2 each: the array is periodic both ways).
    pattern : {"/", "\\"}
        How each square is split (R5); ids follow R5.
    m, a : float
        Weibull modulus and coordination exponent (R16).
    K : float
        The constant of the work equation (> 0).
    e0 : float
        The initial void ratio.
    s0 : float
        The reference stress (R16).
    seed : int
        Seed of the contract stream (R14), unless *stream* is given.
    stream : triclast.rng.Stream, optional
        The stream to draw from.
    tape : bool
        Record every draw (``model.stream.tape``).

    Examples
    --------
    >>> model = ImplicitModel(2, 2, m=3, a=3, K=0.1, e0=1.0)
    >>> len(model), model.void_ratio, sorted(set(model.coordination().values()))
    (8, 1.0, [3])
    """

    def __init__(self, nx: int = 10, ny: int = 10, pattern: str = "/", *, m: float, a: float, K: float, e0: float,
                 s0: float = 1.0, seed: int = 0, stream: Stream | None = None, tape: bool = False) -> None:
        for name, v in (("nx", nx), ("ny", ny)):
            if isinstance(v, bool) or not isinstance(v, int) or v < 2:
                raise SceneError(f"{name} must be an integer >= 2 (the array is periodic in x and y), got {v!r}")
        if pattern not in PATTERNS:
            raise SceneError(f"pattern must be '/' or '\\\\', not {pattern!r}")
        self.m: float
        self.a: float
        self.s0: float
        self.m, self.a, self.s0 = validate_weibull(m, a, s0)
        for name, x in (("K", K), ("e0", e0)):
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise SceneError(f"{name} must be a finite number, got {x!r}")
        if K <= 0:
            raise SceneError(f"K must be > 0, got {K!r}")
        self.nx, self.ny, self.pattern = nx, ny, pattern
        self.K = float(K)
        self.e0 = float(e0)
        self.void_ratio = self.e0
        self.stream = stream if stream is not None else Stream(seed, tape=tape)
        self.scale = 0
        #: id -> [r, coordinates, (i, j) the unit square it lies in]
        self.tris: dict[int, Entry] = {}
        self.next_id = 0
        self.ramp = Ramp()
        #: the summary of every pass so far, in order (:meth:`run_pass`)
        self.history: list[PassSummary] = []
        for j in range(ny):
            for i in range(nx):
                for c in square_halves(i, j, pattern):
                    self.tris[self.next_id] = [0, c, (i, j)]
                    self.next_id += 1
        #: id -> the ids of the triangles it shares a piece of edge of positive length with (R19): C is its size
        self.adj: dict[int, set[int]] = {tid: set() for tid in self.tris}
        self._initial_contacts()

    def __len__(self) -> int:
        return len(self.tris)

    def __repr__(self) -> str:
        return (f"<ImplicitModel {self.nx}x{self.ny} triangles={len(self)} passes={self.ramp.passes} "
                f"stress={self.ramp.stress} e={self.void_ratio:g}>")

    # ------------------------------------------------------------- contacts
    def _images(self, ci: Cell, cj: Cell) -> list[tuple[int, int]]:
        """(ox, oy) shifts that bring the square cj next to (or onto) the square ci."""
        one = 1 << self.scale
        out: list[tuple[int, int]] = []
        for di in (-1, 0, 1):
            ii = ci[0] + di
            if ii % self.nx != cj[0]:
                continue
            for dj in (-1, 0, 1):
                jj = ci[1] + dj
                if jj % self.ny == cj[1]:
                    out.append(((ii - cj[0]) * one, (jj - cj[1]) * one))
        return out

    def _touch(self, tid: int, bid: int) -> bool:
        c: Coords
        ci: Cell
        cb: Coords
        cj: Cell
        _, c, ci = self.tris[tid]  # type: ignore[assignment]  # [r, coordinates, cell] (see Entry)
        _, cb, cj = self.tris[bid]  # type: ignore[assignment]  # as above
        return any(shares_edge(c, cb, ox, oy) for ox, oy in self._images(ci, cj))

    def _initial_contacts(self) -> None:
        cells: dict[int | Coords | Cell, list[int]] = {}
        for tid, (_, _, cell) in self.tris.items():
            cells.setdefault(cell, []).append(tid)
        i: int
        j: int
        for tid, (_, _, (i, j)) in self.tris.items():  # type: ignore[misc]  # [r, coordinates, cell] (see Entry)
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    for bid in cells.get(((i + di) % self.nx, (j + dj) % self.ny), ()):
                        if bid > tid and self._touch(tid, bid):
                            self.adj[tid].add(bid)
                            self.adj[bid].add(tid)

    def coordination(self) -> dict[int, int]:
        """{id: C}, C the number of triangles sharing a piece of edge of positive length (R19).

        Returns
        -------
        dict of int to int
            C of every triangle (>= 3: the array has no gaps).

        Examples
        --------
        >>> model = ImplicitModel(2, 2, m=3, a=3, K=0.1, e0=1.0)
        >>> _ = model.run_pass(); c = model.coordination()
        >>> len(c), min(c.values()) >= 3
        (9, True)
        """
        return {tid: len(s) for tid, s in self.adj.items()}

    # ---------------------------------------------------------------- split
    def _split(self, tid: int) -> tuple[int, int]:
        r: int
        c: Coords
        cell: Cell
        r, c, cell = self.tris[tid]  # type: ignore[assignment]  # [r, coordinates, cell] (see Entry)
        kids = split(c, self.scale)
        if kids is None:
            self._rescale()
            c = self.tris[tid][1]  # type: ignore[assignment]  # as above
            kids = split(c, self.scale)
            assert kids is not None  # every sum is even one bit finer
        old = self.adj.pop(tid)
        for nb in old:
            self.adj[nb].discard(tid)
        del self.tris[tid]
        a, b = self.next_id, self.next_id + 1
        self.next_id += 2
        self.tris[a] = [r + 1, kids[0], cell]
        self.tris[b] = [r + 1, kids[1], cell]
        self.adj[a] = {b}
        self.adj[b] = {a}
        # the children cover the parent exactly: their edge neighbours are among the parent's
        for kid in (a, b):
            for nb in old:
                if self._touch(kid, nb):
                    self.adj[kid].add(nb)
                    self.adj[nb].add(kid)
        return a, b

    def _rescale(self) -> None:
        self.scale += 1
        for t in self.tris.values():
            t[1] = scale_coords(t[1], 1)  # type: ignore[arg-type]  # t[1]: the coordinates (see Entry)

    # ----------------------------------------------------------------- run
    def run_pass(self) -> tuple[PassSummary, LevelPoint | None]:
        """One pass (R17) and its booking (R18): every triangle draws, the fractured split in place.

        Returns
        -------
        (PassSummary, LevelPoint or None)
            The pass's summary, and the curve point when it completed a level
            (the void ratio dropped by :func:`work_equation_de`).

        Examples
        --------
        >>> model = ImplicitModel(2, 2, m=3, a=3, K=0.1, e0=1.0)
        >>> summary, point = model.run_pass()
        >>> summary["pass"], summary["first"], summary["fractures"], len(model)    # R17: one fracture on the first pass
        (1, True, 1, 9)
        """
        adj = self.adj
        items = [(tid, cast(int, t[0]), len(adj[tid])) for tid, t in self.tris.items()]  # t[0]: r (see Entry)
        first = self.ramp.stress is None
        stress, ids = decide(self.stream, items, self.ramp.stress, self.m, self.a, self.s0)
        gens = [cast(int, self.tris[tid][0]) for tid in ids]
        for tid in ids:
            self._split(tid)
        summary, point = self.ramp.end_pass(stress, len(items), gens, len(self.tris), first, self._measure)
        self.history.append(summary)
        return summary, point

    def _measure(self, stress: float, by_generation: dict[int, int]) -> LevelMeasure:
        de = work_equation_de(stress, by_generation, self.K)
        self.void_ratio -= de
        return {"void_ratio": self.void_ratio, "de": de}

    def run(self, passes: int | None = None, max_stress: float | None = None, max_triangles: int | None = None,
            progress: Callable[[ImplicitModel, PassSummary], object] | None = None) -> ImplicitResult:
        """Run passes until *passes* ran (in this call), or a stop rule holds.

        Parameters
        ----------
        passes : int, optional
            The most passes to run in this call.
        max_stress : float, optional
            Stop when the next pass's stress would exceed it.
        max_triangles : int, optional
            Stop when there are at least this many triangles.
        progress : callable, optional
            ``progress(model, summary)`` after every pass.

        Returns
        -------
        ImplicitResult
            ``(curve, triangles)``: the compression curve so far and the
            final triangles (exact).

        Raises
        ------
        SceneError
            Without any stop rule, or for a bad one.

        Examples
        --------
        >>> model = ImplicitModel(2, 2, m=3, a=3, K=0.1, e0=1.0)
        >>> seen = []; curve, _ = model.run(max_triangles=12, progress=lambda mdl, s: seen.append(s["triangles"]))
        >>> seen[-1] >= 12 > seen[-2], curve[-1]["void_ratio"] < 1.0
        (True, True)
        """
        passes, max_stress, max_triangles = validate_stops(passes, max_stress, max_triangles)
        if passes is None and max_stress is None and max_triangles is None:
            raise SceneError("run() needs passes, max_stress or max_triangles")
        done = 0
        while passes is None or done < passes:
            if self.ramp.stop_reason(len(self.tris), None, max_stress, max_triangles) is not None:
                break
            summary, _ = self.run_pass()
            done += 1
            if progress is not None:
                progress(self, summary)
        return ImplicitResult(self.ramp.curve, self.triangles())

    @property
    def curve(self) -> list[LevelPoint]:
        """The compression curve so far: one dict per completed level (see :class:`ImplicitResult`)."""
        return self.ramp.curve

    def triangles(self) -> list[tuple[int, int, Vertices]]:
        """(id, r, vertices) of every triangle, ascending id, vertices as exact Fractions.

        Returns
        -------
        list of (int, int, tuple)
            ``(id, r, ((Px, Py), (Qx, Qy), (Rx, Ry)))``, inside [0, nx] x [0, ny].

        Examples
        --------
        >>> ImplicitModel(2, 2, m=3, a=3, K=0.1, e0=1.0).triangles()[0]
        (0, 0, ((Fraction(1, 1), Fraction(0, 1)), (Fraction(1, 1), Fraction(1, 1)), (Fraction(0, 1), Fraction(0, 1))))
        """
        f = dyadic.to_fraction
        sc = self.scale
        out: list[tuple[int, int, Vertices]] = []
        r: int
        c: Coords
        for tid, (r, c, _) in self.tris.items():  # type: ignore[assignment]  # [r, coordinates, cell] (see Entry)
            out.append((tid, r, ((f(c[0], sc), f(c[1], sc)), (f(c[2], sc), f(c[3], sc)), (f(c[4], sc), f(c[5], sc)))))
        return out
