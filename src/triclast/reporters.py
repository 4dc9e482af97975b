"""Reporters: consumers that say what they need, computed only for them.

Examples
--------
>>> from triclast.scene import Scene
>>> prof = LayerProfile(n=4)
>>> sim = Scene(nx=4, ny=4, iterations=3, fracture=False).build_simulation(reporters=[prof])
>>> sim.initialise(3)
>>> len(prof.rows), prof.rows[0]["iteration"], len(prof.rows[0]["layers"])
(4, 0, 4)
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from fractions import Fraction
from math import lcm
from typing import TYPE_CHECKING, Any, Literal, TypeAlias, TypedDict, cast

from triclast.effects.ramp import PassSummary, decode_point, encode_point
from triclast.kernel.area import band_areas, band_parts
from triclast.simulation import Reporter
from triclast.state import State

if TYPE_CHECKING:
    from triclast.simulation import Simulation
    from triclast.state import Tri

__all__ = ["LayerProfile", "ProfileRow", "BandTracker", "Subsample", "Coords", "FlowRow", "FlowStart", "FlowLevel",
           "FlowKey", "Readings", "ReadingRow", "GradingRow", "RowsProgress", "FlowProgress", "FracturesProgress"]

#: the sub-sample's bounds (lo, hi) as fractions of the height (anything Fraction() reads)
Subsample = Sequence[Fraction | int | str]

#: a triangle's coordinates (px, py, qx, qy, rx, ry): integers at the state's scale
Coords: TypeAlias = "tuple[int, int, int, int, int, int]"

FlowRow = TypedDict("FlowRow", {
    "pass": int, "level": int, "stress": float | None, "fractures": int, "level_complete": bool,
    "in_top_whole": Fraction, "in_top_fragments": Fraction, "out_bottom_whole": Fraction,
    "out_bottom_fragments": Fraction, "solid": Fraction, "void_ratio": Fraction | None,
})
FlowRow.__doc__ = """A row of :class:`BoundaryFlow`: one pass, exact Fractions in real units (d0**2).

The window is the sub-sample [lo H, hi H] of R13 over the whole width.

Attributes
----------
pass, level : int
    The pass's number (from 1) and its level's (from 0).
stress : float or None
    The stress the pass ran at, in the scene's units (those of ``s0``);
    None only for a first pass over no triangle.
fractures : int
    The triangles the pass fractured (in the whole sample).
level_complete : bool
    Whether the pass completed its level (R18).
in_top_whole, in_top_fragments : Fraction
    The solid area, in d0**2, that crossed the window's top bound hi H
    downwards during the pass: of generation-0 triangles that moved whole,
    and of everything else (fragments that moved, and the children of the
    pass's splits).
out_bottom_whole, out_bottom_fragments : Fraction
    The same for the area that left through its bottom bound lo H.
solid : Fraction
    The window's solid area after the pass, in d0**2.
void_ratio : Fraction or None
    The window's void ratio after the pass (R13); None when it holds no
    solid.

Examples
--------
>>> list(FlowRow.__annotations__) == BoundaryFlow.HEADER
True
"""

#: a column of a :class:`BoundaryFlow` row (its ``HEADER``)
FlowKey = Literal["pass", "level", "stress", "fractures", "level_complete", "in_top_whole", "in_top_fragments",
                  "out_bottom_whole", "out_bottom_fragments", "solid", "void_ratio"]

#: one of the four flows of :attr:`BoundaryFlow.KEYS`
_Flow = Literal["in_top_whole", "in_top_fragments", "out_bottom_whole", "out_bottom_fragments"]

FlowLevel = TypedDict("FlowLevel", {
    "in_top_whole": Fraction, "in_top_fragments": Fraction, "out_bottom_whole": Fraction,
    "out_bottom_fragments": Fraction, "passes": int,
    "pass": int, "level": int, "stress": float | None, "solid": Fraction, "void_ratio": Fraction | None,
})
FlowLevel.__doc__ = """The rows of :class:`BoundaryFlow` summed over a completed level (:meth:`BoundaryFlow.by_level`).

Attributes
----------
in_top_whole, in_top_fragments, out_bottom_whole, out_bottom_fragments : Fraction
    The four flows of :class:`FlowRow`, in d0**2, summed over the level's
    passes.
passes : int
    The number of the level's passes.
pass, level : int
    The number of the level's last pass, and the level's (from 0).
stress : float or None
    The level's stress (that of its last pass), in the scene's units.
solid, void_ratio : Fraction or None
    The window's solid area (d0**2) and void ratio after the level's last
    pass, as in :class:`FlowRow`.

Examples
--------
>>> set(BoundaryFlow.KEYS) < set(FlowLevel.__annotations__)
True
"""


class FlowStart(TypedDict):
    """The window before the first pass (:attr:`BoundaryFlow.start`): its solid area and void ratio (None when empty).

    Attributes
    ----------
    solid : Fraction
        The window's solid area, in d0**2.
    void_ratio : Fraction or None
        Its void ratio (R13); None when it holds no solid.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> flow = BoundaryFlow()
    >>> flow.on_pass_start(Scene(nx=2, ny=2).build_simulation())
    >>> flow.start == FlowStart(solid=Fraction(2), void_ratio=Fraction(0))
    True
    """

    solid: Fraction
    void_ratio: Fraction | None


class _Window(TypedDict):
    # what BoundaryFlow measures of a state: the areas about the window, and the whole triangles
    scale: int
    lo: Fraction
    hi: Fraction
    below_lo: Fraction
    window: Fraction
    above_hi: Fraction
    whole: dict[int, Coords]


class Readings(TypedDict):
    """The three readings of the void ratio of a state, its top and its surface (:meth:`VoidRatioReadings.measure`).

    Each reading is exact, and None when its region holds no solid.

    Attributes
    ----------
    top : Fraction
        The sample's highest point, in d0.
    surface : Fraction
        Its surface height h in d0, the mean over x of the highest solid
        (:func:`triclast.measures.surface_height`).
    fixed : Fraction or None
        The void ratio of [0, W] x [lo H, hi H], the window fixed at
        initialisation (R13: the compression curve's ``void_ratio``).
    moving : Fraction or None
        The void ratio of [0, W] x [lo h, hi h], the window that follows the
        surface; None for an empty sample.
    whole : Fraction or None
        The void ratio of [0, W] x [0, h], the whole sample below its
        surface; None for an empty sample.

    Examples
    --------
    >>> from triclast.state import State
    >>> list(VoidRatioReadings().measure(State.solid(2, 2))) == list(Readings.__annotations__)
    True
    """

    top: Fraction
    surface: Fraction
    fixed: Fraction | None
    moving: Fraction | None
    whole: Fraction | None


ReadingRow = TypedDict("ReadingRow", {
    "level": int | None, "pass": int, "stress": float | None,
    "top": Fraction, "surface": Fraction, "fixed": Fraction | None, "moving": Fraction | None, "whole": Fraction | None,
})
ReadingRow.__doc__ = """A row of :class:`VoidRatioReadings`: the :class:`Readings` of a level's state, with its level, pass and stress.

Attributes
----------
level : int or None
    The completed level (from 0); None for the state before the first pass.
pass : int
    The level's last pass; 0 for the state before the first pass.
stress : float or None
    The level's stress, in the scene's units; None before the first pass.
top, surface, fixed, moving, whole : Fraction or None
    The state's :class:`Readings` after that pass: heights in d0 and exact
    void ratios (a reading of an empty region None).

Examples
--------
>>> list(ReadingRow.__annotations__) == VoidRatioReadings.HEADER
True
"""

SettlementRow = TypedDict("SettlementRow", {
    "pass": int, "level": int | None, "stress": float | None, "level_complete": bool,
    "top": Fraction, "surface": Fraction, "centroid": Fraction, "whole": Fraction | None,
})
SettlementRow.__doc__ = """A row of :class:`Settlement`: one pass (the first row, pass 0, before the first pass).

Attributes
----------
pass : int
    The pass's number (from 1); 0 for the state before the first pass.
level : int or None
    Its level (from 0); None before the first pass.
stress : float or None
    The stress it ran at, in the scene's units; None before the first pass.
level_complete : bool
    Whether it completed its level (R18); False before the first pass.
top : Fraction
    The sample's highest point after the pass, in d0.
surface : Fraction
    Its mean surface height, in d0 (:func:`triclast.measures.surface_height`).
centroid : Fraction
    The height of the centroid of all the solid, in d0
    (:func:`triclast.measures.centroid_height`).
whole : Fraction or None
    The void ratio of [0, W] x [0, surface]; None for an empty sample.

Examples
--------
>>> list(SettlementRow.__annotations__) == Settlement.HEADER
True
"""

FractureRow = TypedDict("FractureRow", {"level": int, "pass": int, "stress": float | None, "fractures": int,
                                        "by_generation": dict[int, int]})
FractureRow.__doc__ = """A row of :class:`SubsampleFractures`: one completed level.

Attributes
----------
level : int
    The completed level (from 0).
pass : int
    Its last pass.
stress : float or None
    The level's stress, in the scene's units.
fractures : int
    The fractures of the sub-sample's triangles during the level (a
    triangle belongs to it when its centroid lies in [lo H, hi H) at the
    start of the pass in which it breaks).
by_generation : dict of int to int
    Those fractures by the broken triangle's generation r (R1).

Examples
--------
>>> sorted(FractureRow.__annotations__)
['by_generation', 'fractures', 'level', 'pass', 'stress']
"""

GradingRow = TypedDict("GradingRow", {"level": int | None, "pass": int, "stress": float | None,
                                      "counts": dict[int, int]})
GradingRow.__doc__ = """A row of :class:`GradingHistory`: the sub-sample's count of each generation at a level.

Attributes
----------
level : int or None
    The completed level (from 0); None for the state before the first pass.
pass : int
    The level's last pass; 0 before the first pass.
stress : float or None
    The level's stress, in the scene's units; None before the first pass.
counts : dict of int to int
    Generation r (R1) to the number of triangles of that generation whose
    centroid lies in the sub-sample [lo H, hi H) (R13).

Examples
--------
>>> sorted(GradingRow.__annotations__)
['counts', 'level', 'pass', 'stress']
"""


class RowsProgress(TypedDict):
    """What a reporter's ``progress()`` gives a checkpoint (JSON-ready rows) and its ``restore()`` reads back.

    Kept in a checkpoint's ``stages.reporters`` (:doc:`/formats`, "Checkpoints").

    Attributes
    ----------
    rows : list of dict
        The reporter's rows so far, exact fractions and ``{int: int}`` maps
        encoded as :func:`triclast.effects.ramp.encode_point` writes them.

    Examples
    --------
    >>> rep = Settlement()
    >>> rep.restore(RowsProgress(rows=[]))
    >>> rep.progress() == RowsProgress(rows=[])
    True
    """

    rows: list[dict[str, object]]


class FracturesProgress(RowsProgress):
    """:class:`RowsProgress` with the fractures of the level under way (:class:`SubsampleFractures`).

    Attributes
    ----------
    rows : list of dict
        As in :class:`RowsProgress`.
    pending : list of [int, int]
        The sub-sample's fractures of the level under way so far, by
        generation: ``[r, count]`` pairs.

    Examples
    --------
    >>> sf = SubsampleFractures()
    >>> sf.restore(FracturesProgress(rows=[], pending=[[1, 2]]))
    >>> sf.progress()["pending"]
    [[1, 2]]
    """

    pending: list[list[int]]


class FlowProgress(RowsProgress):
    """:class:`RowsProgress` with :attr:`BoundaryFlow.start`.

    Attributes
    ----------
    rows : list of dict
        As in :class:`RowsProgress`.
    start : dict or None
        :attr:`BoundaryFlow.start` (a :class:`FlowStart`), encoded the same
        way; None before the first pass.

    Examples
    --------
    >>> flow = BoundaryFlow()
    >>> flow.restore(FlowProgress(rows=[], start={"solid": {"fraction": "3/2"}, "void_ratio": None}))
    >>> flow.start
    {'solid': Fraction(3, 2), 'void_ratio': None}
    """

    start: dict[str, object] | None


class BandTracker:
    """Covered area of fixed horizontal bands over the whole period, kept up to date from the state's changes.

    Each triangle's parts (:func:`~triclast.kernel.area.band_parts`, integers
    for model triangles) are kept; after a change only the triangles the
    state reports as added, removed or moved (:meth:`~triclast.state.State.watch`)
    are recomputed, so a profile after every iteration costs what the
    iteration moved, not the whole sample.  A change of scale recomputes
    everything (the integers' unit changed).  Native (exact-kernel) states only.

    Parameters
    ----------
    state : State
    bounds : sequence of Fraction
        Increasing band boundaries in real units.

    Attributes
    ----------
    totals : list of int
        Covered area of each band in units of ``1 / (2 m**2 4**S)``.
    widths : list of int
        The area of each band (W times its height) in the same units.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 2)
    >>> bt = BandTracker(st, [Fraction(0), Fraction(1, 2), Fraction(2)])
    >>> bt.areas()
    [Fraction(1, 1), Fraction(3, 1)]
    >>> _ = st.remove(0); bt.areas()
    [Fraction(5, 8), Fraction(23, 8)]
    """

    def __init__(self, state: State, bounds: Iterable[Fraction]) -> None:
        self.state = state
        self.bounds = [Fraction(b) for b in bounds]
        self._seen = state.watch()
        self.rebuilds = 0
        self._rebuild()

    def close(self) -> None:
        """Stop following the state: its later changes no longer reach this tracker.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> bt = BandTracker(st, [Fraction(0), Fraction(2)])
        >>> bt.close(); _ = st.remove(0)
        >>> bt.totals == bt.widths           # still the solid array's: the removal was not seen
        True
        """
        self.state.unwatch(self._seen)

    def _rebuild(self) -> None:
        st = self.state
        one = st.one
        scaled = [b * one for b in self.bounds]
        m = 1
        for b in scaled:
            m = lcm(m, b.denominator)
        self.m = m
        self.big = big = [int(b * m) for b in scaled]
        self.widths = [2 * m * st.Wsc * (big[k + 1] - big[k]) for k in range(len(big) - 1)]
        self.totals = [0] * (len(big) - 1)
        self.parts: dict[int, list[tuple[int, int]]] = {}
        self._cache: dict[tuple[int, int, int, int, int], list[tuple[int, int]]] = {}
        self._seen.clear()
        for t in st:
            self._add(t)
        self.epoch = st.epoch
        self.rebuilds += 1

    def _add(self, t: Tri) -> None:
        c = t.c
        # the parts depend only on the three heights and the area: an initialisation's triangles
        # sit at a few heights, so most are looked up
        key = (c[1], c[3], c[5], c[0] - c[2], c[0] - c[4])
        parts = self._cache.get(key)
        if parts is None:
            if len(self._cache) > 65536:
                self._cache.clear()
            # a state holds model triangles only (R2, checked when a scene is built), and band_parts gives
            # their parts as integers; a Fraction is for triangles of any other shape
            parts = self._cache[key] = cast(list[tuple[int, int]], band_parts(c, self.big, self.m))
        if parts:
            totals = self.totals
            for k, v in parts:
                totals[k] += v
            self.parts[t.id] = parts

    def update(self) -> list[int]:
        """Bring the totals up to date with the state: recompute the triangles it changed since the last call.

        Only the triangles the state reports as added, removed or moved are
        recomputed; a change of the state's scale (its epoch) rebuilds all.

        Returns
        -------
        list of int
            ``totals`` itself (not a copy), the covered area of each band in
            units of ``1 / (2 m**2 4**S)``.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(2, 2)
        >>> bt = BandTracker(st, [Fraction(0), Fraction(1), Fraction(2)])
        >>> bt.update() == bt.widths                     # the solid array covers both bands
        True
        >>> _ = st.remove(0); [w - a for a, w in zip(bt.update(), bt.widths)]   # half a unit square gone below y = 1
        [1, 0]
        """
        st = self.state
        if st.epoch != self.epoch:
            self._rebuild()
            return self.totals
        seen = self._seen
        if seen:
            tris = st.tris
            parts = self.parts
            totals = self.totals
            for tid in seen:
                old = parts.pop(tid, None)
                if old:
                    for k, v in old:
                        totals[k] -= v
                t = tris.get(tid)
                if t is not None:
                    self._add(t)
            seen.clear()
        return self.totals

    def areas(self) -> list[Fraction]:
        """The covered area of each band, exact (after :meth:`update`).

        Returns
        -------
        list of fractions.Fraction
            Covered area of each band between consecutive bounds, in d0**2.

        Examples
        --------
        >>> from triclast.state import State
        >>> st = State.solid(3, 2)
        >>> BandTracker(st, [Fraction(0), Fraction(1, 2), Fraction(2)]).areas()
        [Fraction(3, 2), Fraction(9, 2)]
        """
        tot = self.update()
        den = 2 * self.m * self.m * self.state.one * self.state.one
        return [Fraction(a) / den for a in tot]


class ProfileRow(Mapping[str, int | Fraction | list[Fraction] | None]):
    """One row of a :class:`LayerProfile`: ``iteration``, ``triangles``, ``subsample_e``, ``layers``.

    A read-only mapping that holds integers and makes the exact Fractions
    (porosity of each layer, the sub-sample void ratio, or None for an
    empty sub-sample) only when they are read.

    Parameters
    ----------
    iteration : int
        The initialisation iteration of the row (0: before the first).
    triangles : int
        The number of triangles then.
    layers : list of (int, int) or None
        Each layer's porosity as ``(numerator, denominator)``; None when
        *covered* and *areas* are given instead.
    e : (int, int) or None
        The sub-sample void ratio as ``(numerator, denominator)``; None for
        an empty sub-sample.
    covered : list of int, optional
        Covered area of each layer, in the unit of *areas* (with *areas*,
        when *layers* is None).
    areas : list of int, optional
        The area of each layer.

    Examples
    --------
    >>> row = ProfileRow(3, 10, None, (1, 2), covered=[3, 4], areas=[4, 4])
    >>> row["layers"], row["subsample_e"], dict(row)["triangles"]
    ([Fraction(1, 4), Fraction(0, 1)], Fraction(1, 2), 10)
    >>> ProfileRow(0, 0, [(1, 1)], None)["subsample_e"] is None
    True
    """

    __slots__ = ("iteration", "triangles", "_cov", "_area", "_pairs", "_e", "_cache")

    _KEYS = ("iteration", "triangles", "subsample_e", "layers")

    def __init__(self, iteration: int, triangles: int, layers: list[tuple[int, int]] | None, e: tuple[int, int] | None,
                 covered: list[int] | None = None, areas: list[int] | None = None) -> None:
        self.iteration = iteration
        self.triangles = triangles
        self._pairs = layers  # [(num, den)] of each layer's porosity, or None: made from covered and areas
        self._cov = covered  # covered area of each layer, integers in the unit of areas
        self._area = areas  # area of each layer
        self._e = e  # (num, den) of the sub-sample void ratio, or None
        self._cache: list[Fraction] | None = None

    @property
    def _layers(self) -> list[tuple[int, int]]:
        if self._pairs is None:
            # a row made without its layers' pairs has the covered areas and the layer areas instead
            assert self._cov is not None and self._area is not None
            self._pairs = [(w - a, w) for a, w in zip(self._cov, self._area)]
            self._cov = self._area = None
        return self._pairs

    def __getitem__(self, key: str) -> int | Fraction | list[Fraction] | None:
        if key == "iteration":
            return self.iteration
        if key == "triangles":
            return self.triangles
        if key == "subsample_e":
            return None if self._e is None else Fraction(*self._e)
        if key == "layers":
            if self._cache is None:
                self._cache = [Fraction(n, d) for n, d in self._layers]
            return list(self._cache)
        raise KeyError(key)

    def __iter__(self) -> Iterator[str]:
        return iter(self._KEYS)

    def __len__(self) -> int:
        return 4

    def __repr__(self) -> str:
        return f"ProfileRow({dict(self)!r})"

    def layer_floats(self) -> list[float]:
        """Each layer's porosity as the float nearest to it (no Fraction made).

        Returns
        -------
        list of float
            The porosity of each layer, bottom first.

        Examples
        --------
        >>> ProfileRow(1, 4, [(1, 4), (3, 4)], (1, 3)).layer_floats()
        [0.25, 0.75]
        """
        return [n / d for n, d in self._layers]

    def subsample_e_float(self) -> float:
        """The sub-sample void ratio as the float nearest to it.

        Returns
        -------
        float
            The void ratio; ``inf`` for an empty sub-sample (nothing covered).

        Examples
        --------
        >>> ProfileRow(1, 4, [(1, 4)], (1, 3)).subsample_e_float() == 1 / 3
        True
        >>> ProfileRow(1, 0, [(1, 1)], None).subsample_e_float()
        inf
        """
        return float("inf") if self._e is None else self._e[0] / self._e[1]


class LayerProfile(Reporter):
    """Porosity of *n* horizontal layers and the sub-sample void ratio after every iteration (R13).

    Rows (:class:`ProfileRow`) read like dicts of exact Fractions:
    ``{"iteration", "triangles", "subsample_e", "layers": [...]}``;
    iteration 0 is the state before the first iteration.  On an exact
    state the areas are kept up to date incrementally in integers
    (:class:`BandTracker`), so a row costs what the iteration moved.

    Parameters
    ----------
    n : int
        The number of layers of equal height over [0, W] x [0, H] (R13: 20).
    subsample : sequence of Fraction
        The sub-sample's bounds (lo, hi) as fractions of H (R13: 1/10, 6/10).
    every : int
        A row every *every* iterations (and always the start's).

    Attributes
    ----------
    rows : list of ProfileRow
        The rows so far, in iteration order.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> prof = LayerProfile(n=3, every=2)
    >>> sim = Scene(nx=3, ny=3, iterations=4).build_simulation(reporters=[prof])
    >>> sim.initialise(4)
    >>> [r["iteration"] for r in prof.rows], prof.rows[0]["layers"]
    ([0, 2, 4], [Fraction(0, 1), Fraction(0, 1), Fraction(0, 1)])
    """

    #: the measures this reporter asks the simulation for (:attr:`triclast.simulation.Reporter.needs`)
    needs = ("layers", "subsample")

    def __init__(self, n: int = 20, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10)), every: int = 1) -> None:
        self.n = n
        self.subsample = subsample
        self.every = every
        self.rows: list[ProfileRow] = []
        self._tracker: BandTracker | None = None
        self._text: dict[tuple[int, int], str] = {}

    def close(self) -> None:
        """Stop following the simulation's state (when the profile is no longer wanted); the rows stay.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> prof = LayerProfile(n=2)
        >>> sim = Scene(nx=3, ny=3, iterations=2).build_simulation(reporters=[prof])
        >>> sim.initialise(2); prof.close()
        >>> len(prof.rows), prof.rows[-1]["iteration"]
        (3, 2)
        """
        if self._tracker is not None:
            self._tracker.close()
            self._tracker = None

    def _bands(self, st: State) -> BandTracker:
        """The tracker of *st* and, per layer and for the sub-sample, the elementary bands it sums."""
        tr = self._tracker
        if tr is not None and tr.state is st:
            return tr
        self.close()
        h = st.H
        layers = [Fraction(h * k, self.n) for k in range(self.n + 1)]
        lo, hi = (Fraction(v) * h for v in self.subsample)
        bounds = sorted(set(layers) | {lo, hi})
        tr = self._tracker = BandTracker(st, bounds)
        at = {b: i for i, b in enumerate(bounds)}
        self._layer_bands = [range(at[layers[k]], at[layers[k + 1]]) for k in range(self.n)]
        # the usual case: the sub-sample's bounds are layer bounds, every layer one band
        self._one_to_one = len(bounds) == self.n + 1
        self._sub_bands = range(at[lo], at[hi]) if lo <= hi else None
        return tr

    def _row(self, sim: Simulation) -> ProfileRow:
        st = sim.state
        if not st.kernel.native:
            return self._row_full(sim, st.exact())
        tr = self._bands(st)
        tot = tr.update()
        wid = tr.widths
        layers: list[tuple[int, int]] | None
        if self._one_to_one:
            layers = None  # made when read, from a copy of the totals
        else:
            layers = []
            for bands in self._layer_bands:
                a = sum(tot[k] for k in bands)
                w = sum(wid[k] for k in bands)
                layers.append((w - a, w))
        sb = self._sub_bands
        if sb is None:
            return self._row_full(sim, st)
        sub = sum(tot[sb.start:sb.stop])
        region = sum(wid[sb.start:sb.stop])
        return ProfileRow(sim.iteration, len(st), layers, (region - sub, sub) if sub else None,
                          covered=tot[:] if layers is None else None, areas=wid)

    def _row_full(self, sim: Simulation, st: State) -> ProfileRow:
        # the whole sample each time: states in a kernel's own numbers (the accuracy modes)
        h = st.H
        bounds = [Fraction(h * k, self.n) for k in range(self.n + 1)]
        lo, hi = (Fraction(v) * h for v in self.subsample)
        areas = band_areas([t.c for t in st], st.scale, bounds)
        sub = band_areas((t.c for t in st), st.scale, [lo, hi])[0]
        layer = Fraction(st.W * h, self.n)
        region = st.W * (hi - lo)
        e = (region - sub) / sub if sub else None
        ps = [1 - a / layer for a in areas]
        return ProfileRow(sim.iteration, len(st), [(p.numerator, p.denominator) for p in ps],
                          None if e is None else (e.numerator, e.denominator))

    def progress(self) -> list[list[object]]:
        """The rows so far as JSON-ready integers (what a checkpoint keeps); :meth:`restore` reads them back.

        Returns
        -------
        list of list
            One ``[iteration, triangles, [num, den] or None, [[num, den], ...]]``
            per row: the sub-sample void ratio and the layers' porosities exactly.

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> prof = LayerProfile(4)
        >>> sim = Scene(nx=3, ny=2, iterations=2).build_simulation(reporters=[prof])
        >>> sim.initialise(2)
        >>> prof.progress()[0]                     # not reduced: the areas' own integers
        [0, 12, [0, 600], [[0, 300], [0, 300], [0, 300], [0, 300]]]
        >>> again = LayerProfile(4)
        >>> again.restore(prof.progress())
        >>> again.to_csv() == prof.to_csv() and [dict(r) for r in again.rows] == [dict(r) for r in prof.rows]
        True
        """
        return [[r.iteration, r.triangles, None if r._e is None else list(r._e), [list(p) for p in r._layers]]
                for r in self.rows]

    def restore(self, rows: Iterable[Sequence[Any]]) -> None:
        """Take the rows of :meth:`progress`: a resumed run's profile goes on from them.

        Parameters
        ----------
        rows : iterable of sequence
            What :meth:`progress` gave (read back from a checkpoint's JSON).

        Returns
        -------
        None

        Raises
        ------
        ValueError
            When a row is malformed: not four items, a denominator <= 0, or not
            ``n`` layers.

        Examples
        --------
        >>> prof = LayerProfile(n=2)
        >>> prof.restore([[0, 12, [0, 1], [[0, 1], [1, 4]]]])
        >>> prof.rows[0]["layers"]
        [Fraction(0, 1), Fraction(1, 4)]
        >>> prof.restore([[0, 12, None, [[0, 1]]]])
        Traceback (most recent call last):
            ...
        ValueError: malformed layer profile rows (a denominator <= 0 or a row of the wrong width)
        """
        out = []
        try:
            for it, n, e, layers in rows:
                pairs = [(int(a), int(b)) for a, b in layers]
                sub = None if e is None else (int(e[0]), int(e[1]))
                if any(b <= 0 for _, b in pairs) or (sub is not None and sub[1] <= 0) or len(pairs) != self.n:
                    raise ValueError("a denominator <= 0 or a row of the wrong width")
                out.append(ProfileRow(int(it), int(n), pairs, sub))
        except (TypeError, ValueError, IndexError) as exc:
            raise ValueError(f"malformed layer profile rows ({exc})") from None
        self.rows = out

    def on_start(self, sim: Simulation) -> None:
        """Record the row of iteration 0: the state before the first iteration.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> prof = LayerProfile(n=2)
        >>> sim = Scene(nx=3, ny=3).build_simulation(reporters=[prof])
        >>> sim.start()                              # calls on_start
        >>> len(prof.rows), prof.rows[0]["iteration"], prof.rows[0]["triangles"]
        (1, 0, 18)
        """
        self.rows.append(self._row(sim))

    def on_iteration(self, sim: Simulation) -> None:
        """Record a row after the iteration when its number is a multiple of ``every``.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports (``sim.iteration`` the iteration just ended).

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> prof = LayerProfile(n=2, every=3)
        >>> sim = Scene(nx=3, ny=3, iterations=7).build_simulation(reporters=[prof])
        >>> sim.initialise(7)
        >>> [r["iteration"] for r in prof.rows]
        [0, 3, 6]
        """
        if sim.iteration % self.every == 0:
            self.rows.append(self._row(sim))

    def _select(self, start: int, stop: int) -> list[ProfileRow]:
        return [r for r in self.rows if start < r.iteration <= stop]

    def mean_profile(self, start: int, stop: int) -> list[Fraction] | None:
        """Mean porosity of each layer over iterations start < i <= stop (the paper's figure 4), exact.

        Parameters
        ----------
        start : int
            The iteration after which the mean begins (excluded).
        stop : int
            The last iteration of the mean (included).

        Returns
        -------
        list of fractions.Fraction or None
            Each layer's mean porosity, bottom first; None when no row falls in
            the range.

        Examples
        --------
        >>> prof = LayerProfile(n=2)
        >>> prof.restore([[0, 8, [0, 1], [[0, 1], [0, 1]]], [1, 7, [1, 7], [[0, 1], [1, 8]]],
        ...               [2, 6, [2, 6], [[1, 8], [3, 8]]]])
        >>> prof.mean_profile(0, 2)
        [Fraction(1, 16), Fraction(1, 4)]
        >>> prof.mean_profile(2, 5) is None
        True
        """
        sel = self._select(start, stop)
        if not sel:
            return None
        out = []
        for k in range(len(sel[0]._layers)):
            col = [r._layers[k] for r in sel]
            den = col[0][1]
            if all(d == den for _, d in col):
                out.append(Fraction(sum(n for n, _ in col), den * len(sel)))
            else:
                out.append(sum((Fraction(n, d) for n, d in col), Fraction(0)) / len(sel))
        return out

    def subsample_porosity_sum(self, start: int, stop: int) -> Fraction:
        """The sum of the sub-sample porosity e / (1 + e) over iterations start < i <= stop, exact.

        With e = (R - s) / s (R the sub-sample's area, s its covered area),
        e / (1 + e) = (R - s) / R; an empty sub-sample counts as porosity 1.

        Parameters
        ----------
        start : int
            The iteration after which the sum begins (excluded).
        stop : int
            The last iteration of the sum (included).

        Returns
        -------
        fractions.Fraction
            The sum (0 when no row falls in the range).

        Examples
        --------
        >>> prof = LayerProfile(n=1)
        >>> prof.restore([[0, 8, [0, 1], [[0, 1]]], [1, 7, [1, 3], [[1, 4]]], [2, 0, None, [[1, 1]]]])
        >>> prof.subsample_porosity_sum(0, 2)                # 1/4 (e = 1/3) + 1 (empty)
        Fraction(5, 4)
        """
        total = Fraction(0)
        for r in self._select(start, stop):
            total += 1 if r._e is None else Fraction(r._e[0], r._e[0] + r._e[1])
        return total

    def csv_head(self) -> str:
        """The CSV header line of :meth:`to_csv`.

        Returns
        -------
        str
            ``iteration,triangles,subsample_void_ratio,layer_01,...``, one column
            per layer (no newline).

        Examples
        --------
        >>> LayerProfile(n=2).csv_head()
        'iteration,triangles,subsample_void_ratio,layer_01,layer_02'
        """
        n = len(self.rows[0]._layers) if self.rows else self.n
        return ",".join(["iteration", "triangles", "subsample_void_ratio"] + [f"layer_{k + 1:02d}" for k in range(n)])

    def csv_lines(self, start: int = 0) -> list[str]:
        """The CSV lines of the rows from *start* on (floats that round-trip), as :meth:`to_csv` writes them.

        A run that writes its profile as it goes (``triclast init``) appends
        these, so that its file is :meth:`to_csv`'s, byte for byte.

        Parameters
        ----------
        start : int
            The index in ``rows`` of the first row to write.

        Returns
        -------
        list of str
            One line per row (no newlines); an empty sub-sample's void ratio is
            ``inf``.

        Examples
        --------
        >>> prof = LayerProfile(n=2)
        >>> prof.restore([[0, 8, [0, 1], [[0, 1], [0, 1]]], [1, 0, None, [[1, 1], [1, 4]]]])
        >>> prof.csv_lines(1)
        ['1,0,inf,1.0,0.25']
        """
        text = self._text  # (num, den) -> its float's text: a profile repeats few values, and repr is the cost

        def fmt(n: int, d: int) -> str:
            t = text.get((n, d))
            if t is None:
                t = text[(n, d)] = repr(n / d)
            return t

        out = []
        for r in self.rows[start:]:
            e = r._e
            out.append(",".join([str(r.iteration), str(r.triangles), "inf" if e is None else fmt(*e)]
                                + [fmt(n, d) for n, d in r._layers]))
        return out

    def to_csv(self) -> str:
        """The rows as CSV text: iteration, triangles, subsample_void_ratio, layer_01 ... (floats that round-trip).

        Returns
        -------
        str
            :meth:`csv_head` and :meth:`csv_lines`, each line ended by a newline.

        Examples
        --------
        >>> prof = LayerProfile(n=1)
        >>> prof.restore([[0, 8, [1, 2], [[1, 8]]]])
        >>> print(prof.to_csv(), end="")
        iteration,triangles,subsample_void_ratio,layer_01
        0,8,0.5,0.125
        """
        return "\n".join([self.csv_head(), *self.csv_lines()]) + "\n"


def _bands(st: State, bounds: list[Fraction]) -> list[Fraction]:
    """Exact covered areas of full-width bands of *st* between *bounds* (real units), and the top bound used."""
    return band_areas([t.c for t in st], st.scale, bounds)


def _at_scale(c: Coords, scale: int, target: int) -> Coords:
    """Coordinates *c* at *scale* rewritten at the finer or equal scale *target*."""
    if scale == target:
        return c
    k = target - scale
    return (c[0] << k, c[1] << k, c[2] << k, c[3] << k, c[4] << k, c[5] << k)


class BoundaryFlow(Reporter):
    """Solid area that crosses the sub-sample's bounds in every compression pass (exact, R13).

    Splitting conserves area (R4) and nothing is removed during a
    compression, so the solid area of the window [lo H, hi H] changes only
    when material crosses its two bounds.  Every move lowers a triangle
    (R6) and a translation does not change how much of a triangle lies
    above a horizontal line except through its height, so over a pass

    - ``in_top`` = area above hi H at the pass start - area above it at the end,
    - ``out_bottom`` = area below lo H at the end - area below it at the start,

    are both >= 0 and exact, and the window's solid area changes by
    ``in_top - out_bottom``.  Each is split into ``whole`` (triangles of
    generation 0 that moved whole) and ``fragments`` (everything else:
    fragments that moved, and the children of the pass's splits, which
    start where their parent was).

    Rows (:class:`FlowRow`, one per pass, exact Fractions in real units):
    ``{"pass", "level", "stress", "fractures", "in_top_whole", "in_top_fragments",
    "out_bottom_whole", "out_bottom_fragments", "solid", "void_ratio", "level_complete"}``,
    ``solid`` the window's covered area after the pass.

    Parameters
    ----------
    subsample : sequence of Fraction
        The window's bounds (lo, hi) as fractions of H (R13: 1/10, 6/10).

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> flow = BoundaryFlow()
    >>> sim = Scene(nx=4, ny=4, iterations=30, m=3, a=3, passes=12).build_simulation(reporters=[flow])
    >>> sim.initialise(30); sim.compress()
    'passes'
    >>> len(flow.rows), all(r["in_top_whole"] >= 0 and r["out_bottom_fragments"] >= 0 for r in flow.rows)
    (12, True)
    >>> r0 = flow.start["solid"]                       # the window's solid area before the first pass
    >>> r0 + sum(r["in_top_whole"] + r["in_top_fragments"] - r["out_bottom_whole"] - r["out_bottom_fragments"]
    ...          for r in flow.rows) == flow.rows[-1]["solid"]
    True
    """

    #: the measures this reporter asks the simulation for (:attr:`triclast.simulation.Reporter.needs`)
    needs = ("flow",)

    #: the four flows of a row, in :attr:`HEADER`'s order
    KEYS: tuple[_Flow, ...] = ("in_top_whole", "in_top_fragments", "out_bottom_whole", "out_bottom_fragments")

    def __init__(self, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10))) -> None:
        self.subsample = tuple(Fraction(v) for v in subsample)
        #: one row per pass (:class:`FlowRow`), in order
        self.rows: list[FlowRow] = []
        #: the window's state before the first pass this reporter saw
        self.start: FlowStart | None = None
        self._before: _Window | None = None

    def _measure(self, st: State) -> _Window:
        lo, hi = (v * st.H for v in self.subsample)
        top = max(hi, Fraction(st.top(), st.one)) + 1
        below_lo, window, above_hi = _bands(st, [Fraction(0), lo, hi, top])
        whole = {t.id: t.c for t in st if t.r == 0}
        return {"scale": st.scale, "lo": lo, "hi": hi, "below_lo": below_lo, "window": window,
                "above_hi": above_hi, "whole": whole}

    def on_pass_start(self, sim: Simulation) -> None:
        """Measure the window before the pass (the first pass after a start or a resume; later ones reuse the last pass's end).

        The first time, :attr:`start` is set too: the window's solid area and
        void ratio before the first pass.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> flow = BoundaryFlow()
        >>> sim = Scene(nx=3, ny=3).build_simulation()
        >>> flow.on_pass_start(sim)
        >>> flow.start["solid"], flow.start["void_ratio"]          # the solid array fills [0.3, 1.8] x [0, 3]
        (Fraction(9, 2), Fraction(0, 1))
        """
        if self._before is None:  # the first pass, or the first after a resume (restore keeps the start)
            st = sim.state.exact()
            self._before = self._measure(st)
            if self.start is None:
                w = st.W * (self._before["hi"] - self._before["lo"])
                s = self._before["window"]
                self.start = {"solid": s, "void_ratio": (w - s) / s if s else None}

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        """Add the pass's row: the flows through both bounds, split into whole triangles and fragments.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports; its state is measured after the pass.
        summary : PassSummary
            The pass's number, level, stress, fractures and whether it completed
            its level (R18).

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> flow = BoundaryFlow()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[flow])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> [(r["pass"], r["fractures"], r["level_complete"]) for r in flow.rows]
        [(1, 1, False), (2, 0, True)]
        """
        from triclast.kernel.area import area_below

        st = sim.state.exact()
        b = self._before
        assert b is not None  # on_pass_start measured it
        a = self._measure(st)
        in_top = b["above_hi"] - a["above_hi"]
        out_bottom = a["below_lo"] - b["below_lo"]
        sc = max(a["scale"], b["scale"])
        one = 1 << sc
        lo, hi = a["lo"] * one, a["hi"] * one
        in_w = out_w = Fraction(0)
        for tid, c_after in a["whole"].items():
            c_before = b["whole"].get(tid)
            if c_before is None:  # cannot happen in a compression (no whole triangle is created)
                continue
            c0 = _at_scale(c_before, b["scale"], sc)
            c1 = _at_scale(c_after, a["scale"], sc)
            if c0 != c1:
                in_w += area_below(c1, hi) - area_below(c0, hi)
                out_w += area_below(c1, lo) - area_below(c0, lo)
        in_w /= one * one
        out_w /= one * one
        region = st.W * (a["hi"] - a["lo"])
        s = a["window"]
        self.rows.append({
            "pass": summary["pass"], "level": summary["level"], "stress": summary["stress"],
            "fractures": summary["fractures"], "level_complete": summary["level_complete"],
            "in_top_whole": in_w, "in_top_fragments": in_top - in_w,
            "out_bottom_whole": out_w, "out_bottom_fragments": out_bottom - out_w,
            "solid": s, "void_ratio": (region - s) / s if s else None,
        })
        self._before = a

    def progress(self) -> FlowProgress:
        """The rows and the start as JSON-ready data, for a checkpoint (:meth:`restore` reads it back).

        The state at the end of the last pass is not kept: a resumed run
        measures it again from the state it continues from.

        Returns
        -------
        FlowProgress
            ``{"rows": [...], "start": {...} or None}``, Fractions encoded as
            :func:`triclast.effects.ramp.encode_point` writes them.

        Examples
        --------
        >>> import json
        >>> from triclast.scene import Scene
        >>> flow = BoundaryFlow()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[flow])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> again = BoundaryFlow()
        >>> again.restore(json.loads(json.dumps(flow.progress())))
        >>> again.rows == flow.rows and again.start == flow.start
        True
        """
        return {"rows": [encode_point(r) for r in self.rows],
                "start": encode_point(self.start) if self.start is not None else None}

    def restore(self, progress: FlowProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint).

        Parameters
        ----------
        progress : FlowProgress
            What :meth:`progress` gave, read back.

        Returns
        -------
        None

        Examples
        --------
        >>> flow = BoundaryFlow()
        >>> flow.restore({"rows": [], "start": None})
        >>> flow.rows, flow.start
        ([], None)
        """
        # what progress() wrote of FlowRows and the FlowStart (the checkpoint's hash vouches for it)
        self.rows = [cast(FlowRow, decode_point(r)) for r in progress["rows"]]
        self.start = cast(FlowStart, decode_point(progress["start"])) if progress["start"] is not None else None
        self._before = None

    def by_level(self) -> list[FlowLevel]:
        """The rows summed over each completed level (R18): the flows, and the last pass's numbers.

        Passes after the last completed level (a level under way) are left out.

        Returns
        -------
        list of FlowLevel
            One dict per completed level: the four flows summed over its
            passes, ``passes``, and ``pass``, ``level``, ``stress``, ``solid``,
            ``void_ratio`` of its last pass.

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> flow = BoundaryFlow()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[flow])
        >>> sim.initialise(6); sim.compress(3)
        'passes'
        >>> [(lv["level"], lv["pass"], lv["passes"]) for lv in flow.by_level()]
        [(0, 2, 2), (1, 3, 1)]
        """
        out: list[FlowLevel] = []
        acc: dict[_Flow, Fraction] | None = None
        passes = 0
        for r in self.rows:
            if acc is None:
                acc = {k: Fraction(0) for k in self.KEYS}
                passes = 0
            for k in self.KEYS:
                acc[k] += r[k]
            passes += 1
            if r["level_complete"]:
                out.append({"in_top_whole": acc["in_top_whole"], "in_top_fragments": acc["in_top_fragments"],
                            "out_bottom_whole": acc["out_bottom_whole"],
                            "out_bottom_fragments": acc["out_bottom_fragments"], "passes": passes,
                            "pass": r["pass"], "level": r["level"], "stress": r["stress"], "solid": r["solid"],
                            "void_ratio": r["void_ratio"]})
                acc = None
        return out

    #: the columns of :meth:`to_csv`, in order
    HEADER: list[FlowKey] = ["pass", "level", "stress", "fractures", "level_complete", *KEYS, "solid", "void_ratio"]

    def to_csv(self) -> str:
        """The rows as CSV text (areas in d0^2 as floats that round-trip; the exact sums stay in ``rows``).

        Returns
        -------
        str
            A header line (:attr:`HEADER`) and one line per pass; booleans
            ``true``/``false``, an empty cell for None.

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> flow = BoundaryFlow()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[flow])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> lines = flow.to_csv().splitlines()
        >>> lines[0].split(",")[:5], lines[2].split(",")[:5]
        (['pass', 'level', 'stress', 'fractures', 'level_complete'], ['2', '0', '0.41991103837834776', '0', 'true'])
        """
        out = [",".join(self.HEADER)]
        for r in self.rows:
            cells = []
            for k in self.HEADER:
                v = r[k]
                cell: object
                if isinstance(v, bool):
                    cell = "true" if v else "false"
                elif isinstance(v, (Fraction, float)):
                    cell = repr(float(v))
                elif v is None:
                    cell = ""
                else:
                    cell = v
                cells.append(str(cell))
            out.append(",".join(cells))
        return "\n".join(out) + "\n"


class VoidRatioReadings(Reporter):
    """The sub-sample's void ratio under three readings of the paper's text, before the first pass and at every level.

    ``fixed``
        [0, W] x [lo H, hi H], H the height of the sample space (the
        window fixed at initialisation: MODEL.md R13, the contract's
        measure and the compression curve's ``void_ratio``);
    ``moving``
        [0, W] x [lo h, hi h], h the sample's surface
        (:func:`triclast.measures.surface_height`, the mean over x of the
        highest solid: one triangle on top barely moves it);
    ``whole``
        [0, W] x [0, h]: the whole sample below its surface.

    Rows (:class:`ReadingRow`): ``{"level", "pass", "stress", "top", "surface",
    "fixed", "moving", "whole"}``, exact Fractions (``top`` the highest point
    of all); the first row (level None, pass 0) is the state before the
    first pass.

    Parameters
    ----------
    subsample : sequence of Fraction
        The bounds (lo, hi) as fractions of the height (R13: 1/10, 6/10).

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> rd = VoidRatioReadings()
    >>> sim = Scene(nx=4, ny=4, iterations=30, m=3, a=3, passes=20).build_simulation(reporters=[rd])
    >>> sim.initialise(30); sim.compress()
    'passes'
    >>> rd.rows[0]["pass"], rd.rows[1]["fixed"] == sim.effect("fracture").curve[0]["void_ratio"]
    (0, True)
    """

    #: the measures this reporter asks the simulation for (:attr:`triclast.simulation.Reporter.needs`)
    needs = ("readings",)

    def __init__(self, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10))) -> None:
        self.subsample = tuple(Fraction(v) for v in subsample)
        #: the state before the first pass, then one row per completed level (:class:`ReadingRow`)
        self.rows: list[ReadingRow] = []

    def measure(self, st: State, surface: Fraction | None = None) -> Readings:
        """The three readings of the state *st*, its highest point and its surface, exact.

        Parameters
        ----------
        st : State
            The state to measure (an exact copy is measured when its kernel's
            numbers are not exact).
        surface : fractions.Fraction, optional
            Its surface height when known already (a :class:`Settlement`
            measured it); None measures it.

        Returns
        -------
        Readings
            ``{"top", "surface", "fixed", "moving", "whole"}``; a reading whose
            region holds no solid is None.

        Examples
        --------
        >>> from triclast.state import State
        >>> VoidRatioReadings().measure(State.solid(3, 2))
        {'top': Fraction(2, 1), 'surface': Fraction(2, 1), 'fixed': Fraction(0, 1), 'moving': Fraction(0, 1), 'whole': Fraction(0, 1)}
        """
        from triclast.measures import solid_below_each, surface_height

        st = st.exact()
        lo, hi = self.subsample
        H, W = Fraction(st.H), st.W
        top = Fraction(st.top(), st.one)
        h = surface_height(st) if surface is None else surface
        heights = sorted({lo * H, hi * H, lo * h, hi * h, h})
        below = dict(zip(heights, solid_below_each(st, heights)))
        below[Fraction(0)] = Fraction(0)

        def e(y0: Fraction, y1: Fraction) -> Fraction | None:
            cov = below[y1] - below[y0]
            return (W * (y1 - y0) - cov) / cov if cov else None

        return {"top": top, "surface": h, "fixed": e(lo * H, hi * H), "moving": e(lo * h, hi * h) if h > 0 else None,
                "whole": e(Fraction(0), h) if h > 0 else None}

    @staticmethod
    def _known_surface(sim: Simulation, pas: int) -> Fraction | None:
        # a Settlement reporter ahead of this one has measured the same state's surface already
        for r in sim.reporters:
            if isinstance(r, Settlement) and r.rows and r.rows[-1]["pass"] == pas:
                return r.rows[-1]["surface"]
        return None

    def on_pass_start(self, sim: Simulation) -> None:
        """Record the first row (level None, pass 0) before the first pass; later passes record nothing here.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> rd = VoidRatioReadings()
        >>> sim = Scene(nx=3, ny=3).build_simulation()
        >>> rd.on_pass_start(sim); rd.on_pass_start(sim)
        >>> len(rd.rows), rd.rows[0]["level"], rd.rows[0]["fixed"]
        (1, None, Fraction(0, 1))
        """
        if not self.rows:
            self.rows.append({"level": None, "pass": 0, "stress": None,
                              **self.measure(sim.state, self._known_surface(sim, 0))})

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        # the state of a completed level's point (recorded here, not in on_level, so that a
        # checkpoint written after this pass holds it)
        """Record a row when the pass completed a level (R18), from the state after it.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.
        summary : PassSummary
            The pass's number, level, stress and whether it completed its level.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> rd = VoidRatioReadings()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[rd])
        >>> sim.initialise(6); sim.compress(3)
        'passes'
        >>> [(r["level"], r["pass"]) for r in rd.rows]       # pass 1 completed no level
        [(None, 0), (0, 2), (1, 3)]
        """
        if summary["level_complete"]:
            self.rows.append({"level": summary["level"], "pass": summary["pass"], "stress": summary["stress"],
                              **self.measure(sim.state, self._known_surface(sim, summary["pass"]))})

    def progress(self) -> RowsProgress:
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back).

        Returns
        -------
        RowsProgress
            ``{"rows": [...]}``, Fractions encoded by :func:`triclast.effects.ramp.encode_point`.

        Examples
        --------
        >>> import json
        >>> from triclast.scene import Scene
        >>> rd = VoidRatioReadings()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[rd])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> again = VoidRatioReadings()
        >>> again.restore(json.loads(json.dumps(rd.progress())))
        >>> again.rows == rd.rows
        True
        """
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress: RowsProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint).

        Parameters
        ----------
        progress : RowsProgress
            What :meth:`progress` gave, read back.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.state import State
        >>> rd = VoidRatioReadings()
        >>> row = {"level": None, "pass": 0, "stress": None, **rd.measure(State.solid(3, 2))}
        >>> rd.restore({"rows": [encode_point(row)]})
        >>> rd.rows == [row]
        True
        """
        # what progress() wrote of ReadingRows (the checkpoint's hash vouches for it)
        self.rows = [cast(ReadingRow, decode_point(r)) for r in progress["rows"]]

    #: the columns of :meth:`to_csv`, in order
    HEADER: list[Literal["level", "pass", "stress", "top", "surface", "fixed", "moving", "whole"]] = [
        "level", "pass", "stress", "top", "surface", "fixed", "moving", "whole"]

    def to_csv(self) -> str:
        """The rows as CSV text (floats that round-trip; empty cells for None).

        Returns
        -------
        str
            A header line (:attr:`HEADER`) and one line per row.

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> rd = VoidRatioReadings()
        >>> rd.on_pass_start(Scene(nx=3, ny=3).build_simulation())
        >>> print(rd.to_csv(), end="")
        level,pass,stress,top,surface,fixed,moving,whole
        ,0,,3.0,3.0,0.0,0.0,0.0
        """
        out = [",".join(self.HEADER)]
        for r in self.rows:
            out.append(",".join(_cell(r[k]) for k in self.HEADER))
        return "\n".join(out) + "\n"


def _cell(v: object) -> str:
    """A CSV cell of :meth:`VoidRatioReadings.to_csv`: a float that round-trips, empty for None."""
    return "" if v is None else repr(float(v)) if isinstance(v, (Fraction, float)) else str(v)


class GradingHistory(Reporter):
    """Triangles of each generation in the sub-sample (by centroid, as :func:`triclast.measures.grading`) at every level.

    Rows (:class:`GradingRow`): ``{"level", "pass", "stress", "counts": {r: n}}``;
    the first row (pass 0) is the state before the first pass.

    Parameters
    ----------
    subsample : sequence of Fraction
        The sub-sample's bounds (lo, hi) as fractions of H (R13: 1/10, 6/10).

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> gh = GradingHistory()
    >>> sim = Scene(nx=4, ny=4, iterations=30, m=3, a=3, passes=20).build_simulation(reporters=[gh])
    >>> sim.initialise(30); sim.compress()
    'passes'
    >>> gh.rows[0]["counts"], sum(gh.rows[-1]["counts"].values()) >= sum(gh.rows[0]["counts"].values())
    ({0: 12}, True)
    """

    #: the measures this reporter asks the simulation for (:attr:`triclast.simulation.Reporter.needs`)
    needs = ("grading",)

    def __init__(self, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10))) -> None:
        self.subsample = tuple(Fraction(v) for v in subsample)
        #: the state before the first pass, then one row per completed level (:class:`GradingRow`)
        self.rows: list[GradingRow] = []

    def counts(self, st: State) -> dict[int, int]:
        """The sub-sample's triangles of each generation in the state *st* (:func:`triclast.measures.generation_counts`).

        Parameters
        ----------
        st : State
            The state (an exact copy is counted when its kernel's numbers are not exact).

        Returns
        -------
        dict of int to int
            Generation r -> number of triangles whose centroid lies in the sub-sample.

        Examples
        --------
        >>> from triclast.state import State
        >>> GradingHistory().counts(State.solid(2, 10))           # rows 1 to 5 of 10: 5 x 2 x 2
        {0: 20}
        """
        from triclast import measures

        st = st.exact()
        lo, hi = self.subsample
        return measures.generation_counts(st, measures.subsample(st, lo, hi))[0]

    def on_pass_start(self, sim: Simulation) -> None:
        """Record the first row (pass 0) before the first pass; later passes record nothing here.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> gh = GradingHistory()
        >>> gh.on_pass_start(Scene(nx=3, ny=10).build_simulation())
        >>> gh.rows
        [{'level': None, 'pass': 0, 'stress': None, 'counts': {0: 30}}]
        """
        if not self.rows:
            self.rows.append({"level": None, "pass": 0, "stress": None, "counts": self.counts(sim.state)})

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        """Record a row when the pass completed a level (R18), from the state after it.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.
        summary : PassSummary
            The pass's number, level, stress and whether it completed its level.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> gh = GradingHistory()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[gh])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> [(r["pass"], r["counts"]) for r in gh.rows]    # the first fracture made two fragments
        [(0, {0: 9}), (2, {0: 8, 1: 1})]
        """
        if summary["level_complete"]:
            self.rows.append({"level": summary["level"], "pass": summary["pass"], "stress": summary["stress"],
                              "counts": self.counts(sim.state)})

    def progress(self) -> RowsProgress:
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back).

        Returns
        -------
        RowsProgress
            ``{"rows": [...]}``, encoded by :func:`triclast.effects.ramp.encode_point`.

        Examples
        --------
        >>> import json
        >>> from triclast.scene import Scene
        >>> gh = GradingHistory()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[gh])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> again = GradingHistory()
        >>> again.restore(json.loads(json.dumps(gh.progress())))
        >>> again.rows == gh.rows
        True
        """
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress: RowsProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint).

        Parameters
        ----------
        progress : RowsProgress
            What :meth:`progress` gave, read back.

        Returns
        -------
        None

        Examples
        --------
        >>> gh = GradingHistory()
        >>> row = {"level": 0, "pass": 2, "stress": 0.5, "counts": {0: 8, 1: 2}}
        >>> gh.restore({"rows": [encode_point(row)]})
        >>> gh.rows == [row]
        True
        """
        # what progress() wrote of GradingRows (the checkpoint's hash vouches for it)
        self.rows = [cast(GradingRow, decode_point(r)) for r in progress["rows"]]

    def to_csv(self) -> str:
        """CSV text: level, pass, stress, n_r0, n_r1, ... (the first row, pass 0, before the first pass).

        Returns
        -------
        str
            A header line with one ``n_r`` column per generation up to the
            highest seen, and one line per row (0 for a generation absent).

        Examples
        --------
        >>> gh = GradingHistory()
        >>> gh.restore({"rows": [encode_point({"level": None, "pass": 0, "stress": None, "counts": {0: 9}}),
        ...                      encode_point({"level": 0, "pass": 2, "stress": 0.5, "counts": {0: 8, 1: 2}})]})
        >>> print(gh.to_csv(), end="")
        level,pass,stress,n_r0,n_r1
        ,0,,9,0
        0,2,0.5,8,2
        """
        top = max((r for row in self.rows for r in row["counts"]), default=-1)
        head = ["level", "pass", "stress"] + [f"n_r{r}" for r in range(top + 1)]
        out = [",".join(head)]
        for row in self.rows:
            cells = ["" if row["level"] is None else str(row["level"]), str(row["pass"]),
                     "" if row["stress"] is None else repr(float(row["stress"]))]
            out.append(",".join(cells + [str(row["counts"].get(r, 0)) for r in range(top + 1)]))
        return "\n".join(out) + "\n"


class Settlement(Reporter):
    """The whole sample's settlement, before the first pass and after every pass (exact).

    ``centroid``
        the height of the centroid of all the solid
        (:func:`triclast.measures.centroid_height`): splitting conserves it,
        so it falls only as triangles fall (the solid's potential energy);
    ``surface``
        the mean surface height (:func:`triclast.measures.surface_height`),
        which one stray triangle on top barely moves, unlike ``top``, the
        highest point of all;
    ``whole``
        the void ratio of the whole sample below its surface, [0, W] x [0, surface].

    Rows: ``{"pass", "level", "stress", "level_complete", "top", "surface",
    "centroid", "whole"}``; the first (pass 0, level None) before the first pass.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> st = Settlement()
    >>> sim = Scene(nx=4, ny=4, iterations=30, m=3, a=3, passes=12).build_simulation(reporters=[st])
    >>> sim.initialise(30); sim.compress()
    'passes'
    >>> len(st.rows), st.rows[0]["pass"], st.rows[-1]["centroid"] <= st.rows[0]["centroid"]
    (13, 0, True)
    """

    #: the measures this reporter asks the simulation for (:attr:`triclast.simulation.Reporter.needs`)
    needs = ("settlement",)

    def __init__(self) -> None:
        #: the state before the first pass, then one row per pass (:class:`SettlementRow`)
        self.rows: list[SettlementRow] = []

    @staticmethod
    def measure(st: State) -> dict[str, Fraction | None]:
        """The settlement measures of the state *st*, exact (:func:`triclast.measures.settlement`).

        Parameters
        ----------
        st : State
            The state to measure.

        Returns
        -------
        dict of str to Fraction or None
            ``{"top", "surface", "centroid", "whole"}``: the highest point, the
            mean surface height, the height of the solid's centroid, and the
            void ratio below the surface (None for an empty sample).

        Examples
        --------
        >>> from triclast.state import State
        >>> m = Settlement.measure(State.solid(3, 2))
        >>> m["top"], m["surface"], m["centroid"], m["whole"]
        (Fraction(2, 1), Fraction(2, 1), Fraction(1, 1), Fraction(0, 1))
        """
        from triclast.measures import settlement

        return settlement(st)

    def _row(self, st: State, pas: int, level: int | None, stress: float | None, complete: bool) -> SettlementRow:
        m = self.measure(st)
        top, surface, centroid = m["top"], m["surface"], m["centroid"]
        assert top is not None and surface is not None and centroid is not None  # measure() gives numbers for these
        return {"pass": pas, "level": level, "stress": stress, "level_complete": complete,
                "top": top, "surface": surface, "centroid": centroid, "whole": m["whole"]}

    def on_pass_start(self, sim: Simulation) -> None:
        """Record the first row (pass 0, level None) before the first pass; later passes record nothing here.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> rep = Settlement()
        >>> sim = Scene(nx=3, ny=3).build_simulation()
        >>> rep.on_pass_start(sim); rep.on_pass_start(sim)
        >>> len(rep.rows), rep.rows[0]["centroid"]
        (1, Fraction(3, 2))
        """
        if not self.rows:
            self.rows.append(self._row(sim.state, 0, None, None, False))

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        """Record the pass's row, from the state after it.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.
        summary : PassSummary
            The pass's number, level, stress and whether it completed its level.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> rep = Settlement()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[rep])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> [(r["pass"], r["level_complete"]) for r in rep.rows]
        [(0, False), (1, False), (2, True)]
        """
        self.rows.append(self._row(sim.state, summary["pass"], summary["level"], summary["stress"],
                                   summary["level_complete"]))

    def progress(self) -> RowsProgress:
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back).

        Returns
        -------
        RowsProgress
            ``{"rows": [...]}``, encoded by :func:`triclast.effects.ramp.encode_point`.

        Examples
        --------
        >>> import json
        >>> from triclast.scene import Scene
        >>> rep = Settlement()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[rep])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> again = Settlement()
        >>> again.restore(json.loads(json.dumps(rep.progress())))
        >>> again.rows == rep.rows
        True
        """
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress: RowsProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint).

        Parameters
        ----------
        progress : RowsProgress
            What :meth:`progress` gave, read back.

        Returns
        -------
        None

        Examples
        --------
        >>> rep = Settlement()
        >>> rep.restore({"rows": []})
        >>> rep.rows
        []
        """
        # what progress() wrote of SettlementRows (the checkpoint's hash vouches for it)
        self.rows = [cast(SettlementRow, decode_point(r)) for r in progress["rows"]]

    #: the columns of :meth:`to_csv`, in order
    HEADER: list[Literal["pass", "level", "stress", "level_complete", "top", "surface", "centroid", "whole"]] = [
        "pass", "level", "stress", "level_complete", "top", "surface", "centroid", "whole"]

    def to_csv(self) -> str:
        """The rows as CSV text (floats that round-trip; empty cells for None).

        Returns
        -------
        str
            A header line (:attr:`HEADER`) and one line per row.

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> rep = Settlement()
        >>> rep.on_pass_start(Scene(nx=3, ny=3).build_simulation())
        >>> print(rep.to_csv(), end="")
        pass,level,stress,level_complete,top,surface,centroid,whole
        0,,,false,3.0,3.0,1.5,0.0
        """
        out = [",".join(self.HEADER)]
        for r in self.rows:
            out.append(",".join("true" if r[k] is True else "false" if r[k] is False else _cell(r[k]) for k in self.HEADER))
        return "\n".join(out) + "\n"


class SubsampleFractures(Reporter):
    """Fractures of the sub-sample's own triangles, by generation, at every completed level.

    A triangle belongs to the sub-sample when its centroid lies in
    [lo H, hi H) at the start of the pass in which it breaks (the rule of
    :func:`triclast.measures.generation_counts`); nothing is removed during
    a compression (R17), so the triangles present at a pass's start and
    gone at its end are exactly the pass's fractures.

    Rows (:class:`FractureRow`, one per completed level): ``{"level", "pass",
    "stress", "fractures", "by_generation": {r: count}}``.

    Parameters
    ----------
    subsample : sequence of Fraction
        The sub-sample's bounds (lo, hi) as fractions of H (R13: 1/10, 6/10).

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> sf = SubsampleFractures()
    >>> sim = Scene(nx=4, ny=4, iterations=30, m=3, a=3, passes=20).build_simulation(reporters=[sf])
    >>> sim.initialise(30); sim.compress()
    'passes'
    >>> curve = sim.effect("fracture").curve
    >>> len(sf.rows) == len(curve), all(r["fractures"] <= p["fractures"] for r, p in zip(sf.rows, curve))
    (True, True)
    """

    #: the measures this reporter asks the simulation for (:attr:`triclast.simulation.Reporter.needs`)
    needs = ("subsample_fractures",)

    def __init__(self, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10))) -> None:
        self.subsample = tuple(Fraction(v) for v in subsample)
        #: one row per completed level (:class:`FractureRow`)
        self.rows: list[FractureRow] = []
        self._pending: dict[int, int] = {}
        self._inside: dict[int, int] | None = None

    def on_pass_start(self, sim: Simulation) -> None:
        """Note the sub-sample's triangles (id and generation) at the pass start.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> sf = SubsampleFractures()
        >>> sim = Scene(nx=3, ny=10).build_simulation()
        >>> sf.on_pass_start(sim)
        >>> sf.on_pass(sim, {"pass": 1, "level": 0, "stress": 1.0, "fractures": 0, "triangles": 60,
        ...                  "level_complete": True})                # nothing broke
        >>> sf.rows[0]["fractures"], sf.rows[0]["by_generation"]
        (0, {})
        """
        st = sim.state.exact()
        lo, hi = (v * st.H for v in self.subsample)
        one3 = 3 * st.one
        n0, d0 = lo.numerator * one3, lo.denominator
        n1, d1 = hi.numerator * one3, hi.denominator
        inside = {}
        for t in st:
            c = t.c
            sy = c[1] + c[3] + c[5]
            if n0 <= sy * d0 and sy * d1 < n1:
                inside[t.id] = t.r
        self._inside = inside

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        """Count the pass's fractures among the triangles noted at its start; a row when the pass completed a level (R18).

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.
        summary : PassSummary
            The pass's number, level, stress and whether it completed its level.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> sf = SubsampleFractures()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[sf])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> sf.rows                           # the first pass's fracture, counted at the level's end
        [{'level': 0, 'pass': 2, 'stress': 0.41991103837834776, 'fractures': 1, 'by_generation': {0: 1}}]
        """
        assert self._inside is not None  # on_pass_start recorded it
        st = sim.state
        for tid, r in self._inside.items():
            if tid not in st:
                self._pending[r] = self._pending.get(r, 0) + 1
        self._inside = None
        if summary["level_complete"]:
            by = dict(sorted(self._pending.items()))
            self.rows.append({"level": summary["level"], "pass": summary["pass"], "stress": summary["stress"],
                              "fractures": sum(by.values()), "by_generation": by})
            self._pending = {}

    def progress(self) -> FracturesProgress:
        """The rows and the level under way as JSON-ready data, for a checkpoint (:meth:`restore` reads it back).

        Returns
        -------
        FracturesProgress
            ``{"rows": [...], "pending": [[r, count], ...]}``: the fractures of
            the level under way by generation.

        Examples
        --------
        >>> import json
        >>> from triclast.scene import Scene
        >>> sf = SubsampleFractures()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[sf])
        >>> sim.initialise(6); sim.compress(1)
        'passes'
        >>> sf.progress()                     # the level is under way: its fracture is pending
        {'rows': [], 'pending': [[0, 1]]}
        """
        return {"rows": [encode_point(r) for r in self.rows], "pending": [[r, n] for r, n in self._pending.items()]}

    def restore(self, progress: FracturesProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint).

        Parameters
        ----------
        progress : FracturesProgress
            What :meth:`progress` gave, read back.

        Returns
        -------
        None

        Examples
        --------
        >>> sf = SubsampleFractures()
        >>> sf.restore({"rows": [], "pending": [[0, 1]]})
        >>> sf.progress()
        {'rows': [], 'pending': [[0, 1]]}
        """
        # what progress() wrote of FractureRows (the checkpoint's hash vouches for it)
        self.rows = [cast(FractureRow, decode_point(r)) for r in progress["rows"]]
        self._pending = {int(r): int(n) for r, n in progress["pending"]}

    def to_csv(self) -> str:
        """CSV text: level, pass, stress, fractures, f_r0, f_r1, ... (the sub-sample's fractures of each generation).

        Returns
        -------
        str
            A header line with one ``f_r`` column per generation up to the
            highest seen, and one line per completed level.

        Examples
        --------
        >>> sf = SubsampleFractures()
        >>> sf.restore({"rows": [encode_point({"level": 0, "pass": 2, "stress": 0.5, "fractures": 3,
        ...                                    "by_generation": {0: 1, 2: 2}})], "pending": []})
        >>> print(sf.to_csv(), end="")
        level,pass,stress,fractures,f_r0,f_r1,f_r2
        0,2,0.5,3,1,0,2
        """
        top = max((r for row in self.rows for r in row["by_generation"]), default=-1)
        head = ["level", "pass", "stress", "fractures"] + [f"f_r{r}" for r in range(top + 1)]
        out = [",".join(head)]
        for row in self.rows:
            cells = [str(row["level"]), str(row["pass"]), "" if row["stress"] is None else repr(float(row["stress"])),
                     str(row["fractures"])]
            out.append(",".join(cells + [str(row["by_generation"].get(r, 0)) for r in range(top + 1)]))
        return "\n".join(out) + "\n"


__all__ += ["BoundaryFlow", "VoidRatioReadings", "GradingHistory", "Settlement", "SubsampleFractures", "SettlementRow",
            "FractureRow"]


class LoadShares(Reporter):
    """The load each fractured triangle carried (R22-R26), pass by pass, under either stress rule.

    Rows (one per pass): ``pass``, ``level``, ``stress``; ``triangles`` at
    the pass start and the pass's ``fractures``; ``zero_load`` and
    ``little_load``, the triangles that carried nothing and a little
    (stress factor f of R26 below :data:`LITTLE`) at the pass start;
    ``fractures_zero_load`` and ``fractures_little_load``, the pass's
    fractures among them; ``mean_factor_fractured`` (None when nothing
    broke) and ``max_factor``.

    Asks for the load paths (``needs = ("loads",)``): under the fair share
    they are computed beside the rule, deciding nothing, so that a run
    can say how many of its fractures happened in triangles that carry
    little or no load, the debris on the floor of the paper's caves; under
    load paths they are the rule's own.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> rep = LoadShares()
    >>> sim = Scene(nx=4, ny=4, iterations=30, m=3, a=3, passes=20).build_simulation(reporters=[rep])
    >>> sim.initialise(30); sim.compress()
    'passes'
    >>> len(rep.rows), rep.rows[0]["fractures"], rep.rows[0]["zero_load"]   # the loose sample: every one loaded
    (20, 1, 0)
    >>> sum(r["fractures"] for r in rep.rows) >= sum(r["fractures_zero_load"] for r in rep.rows)
    True
    """

    #: the measures this reporter asks the simulation for (:attr:`triclast.simulation.Reporter.needs`)
    needs = ("loads",)
    #: "little load": a stress factor below a quarter of the fair share
    LITTLE = 0.25
    #: the columns of a row and of :meth:`to_csv`, in order
    HEADER = ("pass", "level", "stress", "triangles", "fractures", "zero_load", "little_load", "fractures_zero_load",
              "fractures_little_load", "mean_factor_fractured", "max_factor")

    def __init__(self) -> None:
        #: one row per pass, its keys :attr:`HEADER` (see the class's docstring)
        self.rows: list[dict[str, object]] = []

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        """Record the pass's row from the fracture effect's load paths (R22-R26) at the pass start.

        Nothing is recorded when the simulation has no fracture effect or it
        kept no load paths.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.
        summary : PassSummary
            The pass's number, level and stress.

        Returns
        -------
        None

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> rep = LoadShares()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[rep])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> [(r["pass"], r["triangles"], r["fractures"]) for r in rep.rows]
        [(1, 12, 1), (2, 13, 0)]
        """
        fr = sim.effect("fracture")
        if fr is None or fr.loads is None:
            return
        f = fr.loads.factors              # from the pass start: the loads the pass's decisions saw
        little = self.LITTLE
        zero = sum(1 for v in f.values() if v == 0)
        small = sum(1 for v in f.values() if 0 < v < little)
        broke = [f[t] for t in fr.fractured]
        self.rows.append({
            "pass": summary["pass"], "level": summary["level"], "stress": summary["stress"], "triangles": len(f),
            "fractures": len(broke), "zero_load": zero, "little_load": small,
            "fractures_zero_load": sum(1 for v in broke if v == 0),
            "fractures_little_load": sum(1 for v in broke if 0 < v < little),
            "mean_factor_fractured": sum(broke) / len(broke) if broke else None,
            "max_factor": max(f.values(), default=0.0),
        })

    def progress(self) -> RowsProgress:
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back).

        Returns
        -------
        RowsProgress
            ``{"rows": [...]}``, encoded by :func:`triclast.effects.ramp.encode_point`.

        Examples
        --------
        >>> import json
        >>> from triclast.scene import Scene
        >>> rep = LoadShares()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[rep])
        >>> sim.initialise(6); sim.compress(2)
        'passes'
        >>> again = LoadShares()
        >>> again.restore(json.loads(json.dumps(rep.progress())))
        >>> again.rows == rep.rows
        True
        """
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress: RowsProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint).

        Parameters
        ----------
        progress : RowsProgress
            What :meth:`progress` gave, read back.

        Returns
        -------
        None

        Examples
        --------
        >>> rep = LoadShares()
        >>> rep.restore({"rows": [{"pass": 1, "fractures": 0}]})
        >>> rep.rows
        [{'pass': 1, 'fractures': 0}]
        """
        self.rows = [dict(decode_point(r)) for r in progress["rows"]]

    def to_csv(self) -> str:
        """CSV text, one row per pass (:attr:`HEADER`).

        Returns
        -------
        str
            A header line and one line per pass; floats that round-trip, an
            empty cell for None.

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> rep = LoadShares()
        >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[rep])
        >>> sim.initialise(6); sim.compress(1)
        'passes'
        >>> rep.to_csv().splitlines()[0] == ",".join(LoadShares.HEADER), len(rep.to_csv().splitlines())
        (True, 2)
        """
        out = [",".join(self.HEADER)]
        for r in self.rows:
            cells = []
            for k in self.HEADER:
                v = r[k]
                cells.append("" if v is None else repr(v) if isinstance(v, float) else str(v))
            out.append(",".join(cells))
        return "\n".join(out) + "\n"


__all__ += ["LoadShares"]
