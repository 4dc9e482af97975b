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

#: a row of :class:`BoundaryFlow` (one pass; exact Fractions in real units)
FlowRow = TypedDict("FlowRow", {
    "pass": int, "level": int, "stress": float | None, "fractures": int, "level_complete": bool,
    "in_top_whole": Fraction, "in_top_fragments": Fraction, "out_bottom_whole": Fraction,
    "out_bottom_fragments": Fraction, "solid": Fraction, "void_ratio": Fraction | None,
})

#: a column of a :class:`BoundaryFlow` row (its ``HEADER``)
FlowKey = Literal["pass", "level", "stress", "fractures", "level_complete", "in_top_whole", "in_top_fragments",
                  "out_bottom_whole", "out_bottom_fragments", "solid", "void_ratio"]

#: one of the four flows of :attr:`BoundaryFlow.KEYS`
_Flow = Literal["in_top_whole", "in_top_fragments", "out_bottom_whole", "out_bottom_fragments"]

#: the rows of :class:`BoundaryFlow` summed over a completed level (:meth:`BoundaryFlow.by_level`)
FlowLevel = TypedDict("FlowLevel", {
    "in_top_whole": Fraction, "in_top_fragments": Fraction, "out_bottom_whole": Fraction,
    "out_bottom_fragments": Fraction, "passes": int,
    "pass": int, "level": int, "stress": float | None, "solid": Fraction, "void_ratio": Fraction | None,
})


class FlowStart(TypedDict):
    """The window before the first pass (:attr:`BoundaryFlow.start`)."""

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
    """The three readings of the void ratio of a state, its top and its surface (:meth:`VoidRatioReadings.measure`)."""

    top: Fraction
    surface: Fraction
    fixed: Fraction | None
    moving: Fraction | None
    whole: Fraction | None


#: a row of :class:`VoidRatioReadings`
ReadingRow = TypedDict("ReadingRow", {
    "level": int | None, "pass": int, "stress": float | None,
    "top": Fraction, "surface": Fraction, "fixed": Fraction | None, "moving": Fraction | None, "whole": Fraction | None,
})

#: a row of :class:`Settlement` (one pass; the first row, pass 0, before the first pass)
SettlementRow = TypedDict("SettlementRow", {
    "pass": int, "level": int | None, "stress": float | None, "level_complete": bool,
    "top": Fraction, "surface": Fraction, "centroid": Fraction, "whole": Fraction | None,
})

#: a row of :class:`SubsampleFractures` (one completed level)
FractureRow = TypedDict("FractureRow", {"level": int, "pass": int, "stress": float | None, "fractures": int,
                                        "by_generation": dict[int, int]})

#: a row of :class:`GradingHistory`
GradingRow = TypedDict("GradingRow", {"level": int | None, "pass": int, "stress": float | None,
                                      "counts": dict[int, int]})


class RowsProgress(TypedDict):
    """What a reporter's ``progress()`` gives a checkpoint (JSON-ready rows) and its ``restore()`` reads back."""

    rows: list[dict[str, object]]


class FracturesProgress(RowsProgress):
    """:class:`RowsProgress` with the fractures of the level under way (:class:`SubsampleFractures`)."""

    pending: list[list[int]]


class FlowProgress(RowsProgress):
    """:class:`RowsProgress` with :attr:`BoundaryFlow.start`."""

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
        """Stop following the state."""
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
        """Bring the totals up to date with the state; returns them."""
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
        """The covered area of each band as exact Fractions (real units)."""
        tot = self.update()
        den = 2 * self.m * self.m * self.state.one * self.state.one
        return [Fraction(a) / den for a in tot]


class ProfileRow(Mapping[str, int | Fraction | list[Fraction] | None]):
    """One row of a :class:`LayerProfile`: ``iteration``, ``triangles``, ``subsample_e``, ``layers``.

    A read-only mapping that holds integers and makes the exact Fractions
    (porosity of each layer, the sub-sample void ratio, or None for an
    empty sub-sample) only when they are read.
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
        """Each layer's porosity as the float nearest to it."""
        return [n / d for n, d in self._layers]

    def subsample_e_float(self) -> float:
        """The sub-sample void ratio as the float nearest to it (inf for an empty sub-sample)."""
        return float("inf") if self._e is None else self._e[0] / self._e[1]


class LayerProfile(Reporter):
    """Porosity of *n* horizontal layers and the sub-sample void ratio after every iteration (R13).

    Rows (:class:`ProfileRow`) read like dicts of exact Fractions:
    ``{"iteration", "triangles", "subsample_e", "layers": [...]}``;
    iteration 0 is the state before the first iteration.  On an exact
    state the areas are kept up to date incrementally in integers
    (:class:`BandTracker`), so a row costs what the iteration moved.
    """

    needs = ("layers", "subsample")

    def __init__(self, n: int = 20, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10)), every: int = 1) -> None:
        self.n = n
        self.subsample = subsample
        self.every = every
        self.rows: list[ProfileRow] = []
        self._tracker: BandTracker | None = None
        self._text: dict[tuple[int, int], str] = {}

    def close(self) -> None:
        """Stop following the simulation's state (when the profile is no longer wanted)."""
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

        Each row is ``[iteration, triangles, [num, den] or None, [[num, den], ...]]``:
        the sub-sample void ratio and the layers' porosities exactly.

        >>> from triclast.scene import Scene
        >>> prof = LayerProfile(4)
        >>> sim = Scene(nx=3, ny=2, iterations=2).build_simulation(reporters=[prof])
        >>> sim.initialise(2)
        >>> again = LayerProfile(4)
        >>> again.restore(prof.progress())
        >>> again.to_csv() == prof.to_csv() and [dict(r) for r in again.rows] == [dict(r) for r in prof.rows]
        True
        """
        return [[r.iteration, r.triangles, None if r._e is None else list(r._e), [list(p) for p in r._layers]]
                for r in self.rows]

    def restore(self, rows: Iterable[Sequence[Any]]) -> None:
        """Take the rows of :meth:`progress` (a resumed run's profile goes on from them); ValueError if malformed."""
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
        self.rows.append(self._row(sim))

    def on_iteration(self, sim: Simulation) -> None:
        if sim.iteration % self.every == 0:
            self.rows.append(self._row(sim))

    def _select(self, start: int, stop: int) -> list[ProfileRow]:
        return [r for r in self.rows if start < r.iteration <= stop]

    def mean_profile(self, start: int, stop: int) -> list[Fraction] | None:
        """Mean porosity of each layer over iterations start < i <= stop (the paper's figure 4), exact."""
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

        (e = (R - s) / s, so e / (1 + e) = (R - s) / R; an empty sub-sample counts as porosity 1.)
        """
        total = Fraction(0)
        for r in self._select(start, stop):
            total += 1 if r._e is None else Fraction(r._e[0], r._e[0] + r._e[1])
        return total

    def csv_head(self) -> str:
        """The CSV header line of :meth:`to_csv`: iteration, triangles, subsample_void_ratio, layer_01 ..."""
        n = len(self.rows[0]._layers) if self.rows else self.n
        return ",".join(["iteration", "triangles", "subsample_void_ratio"] + [f"layer_{k + 1:02d}" for k in range(n)])

    def csv_lines(self, start: int = 0) -> list[str]:
        """The CSV lines of the rows from *start* on (floats that round-trip), as :meth:`to_csv` writes them.

        A run that writes its profile as it goes (``triclast init``) appends
        these, so that its file is :meth:`to_csv`'s, byte for byte.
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
        """The rows as CSV text: iteration, triangles, subsample_void_ratio, layer_01 ... (floats that round-trip)."""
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

    Rows (one per pass, exact Fractions in real units):
    ``{"pass", "level", "stress", "fractures", "in_top_whole", "in_top_fragments",
    "out_bottom_whole", "out_bottom_fragments", "solid", "void_ratio", "level_complete"}``,
    ``solid`` the window's covered area after the pass.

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

    needs = ("flow",)

    KEYS: tuple[_Flow, ...] = ("in_top_whole", "in_top_fragments", "out_bottom_whole", "out_bottom_fragments")

    def __init__(self, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10))) -> None:
        self.subsample = tuple(Fraction(v) for v in subsample)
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
        if self._before is None:  # the first pass, or the first after a resume (restore keeps the start)
            st = sim.state.exact()
            self._before = self._measure(st)
            if self.start is None:
                w = st.W * (self._before["hi"] - self._before["lo"])
                s = self._before["window"]
                self.start = {"solid": s, "void_ratio": (w - s) / s if s else None}

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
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
        """
        return {"rows": [encode_point(r) for r in self.rows],
                "start": encode_point(self.start) if self.start is not None else None}

    def restore(self, progress: FlowProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        # what progress() wrote of FlowRows and the FlowStart (the checkpoint's hash vouches for it)
        self.rows = [cast(FlowRow, decode_point(r)) for r in progress["rows"]]
        self.start = cast(FlowStart, decode_point(progress["start"])) if progress["start"] is not None else None
        self._before = None

    def by_level(self) -> list[FlowLevel]:
        """The rows summed over each completed level (one dict per level, the flows and the last pass's numbers)."""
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

    HEADER: list[FlowKey] = ["pass", "level", "stress", "fractures", "level_complete", *KEYS, "solid", "void_ratio"]

    def to_csv(self) -> str:
        """The rows as CSV text (areas in d0^2 as floats that round-trip; the exact sums stay in ``rows``)."""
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

    Rows: ``{"level", "pass", "stress", "top", "surface", "fixed", "moving",
    "whole"}``, exact Fractions (``top`` the highest point of all); the
    first row (level None, pass 0) is the state before the first pass.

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

    needs = ("readings",)

    def __init__(self, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10))) -> None:
        self.subsample = tuple(Fraction(v) for v in subsample)
        self.rows: list[ReadingRow] = []

    def measure(self, st: State, surface: Fraction | None = None) -> Readings:
        """{"top", "surface", "fixed", "moving", "whole"} of the state *st* (exact; *surface*: its surface height, when known)."""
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
        if not self.rows:
            self.rows.append({"level": None, "pass": 0, "stress": None,
                              **self.measure(sim.state, self._known_surface(sim, 0))})

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        # the state of a completed level's point (recorded here, not in on_level, so that a
        # checkpoint written after this pass holds it)
        if summary["level_complete"]:
            self.rows.append({"level": summary["level"], "pass": summary["pass"], "stress": summary["stress"],
                              **self.measure(sim.state, self._known_surface(sim, summary["pass"]))})

    def progress(self) -> RowsProgress:
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back)."""
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress: RowsProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        # what progress() wrote of ReadingRows (the checkpoint's hash vouches for it)
        self.rows = [cast(ReadingRow, decode_point(r)) for r in progress["rows"]]

    HEADER: list[Literal["level", "pass", "stress", "top", "surface", "fixed", "moving", "whole"]] = [
        "level", "pass", "stress", "top", "surface", "fixed", "moving", "whole"]

    def to_csv(self) -> str:
        """The rows as CSV text (floats that round-trip; empty cells for None)."""
        out = [",".join(self.HEADER)]
        for r in self.rows:
            out.append(",".join(_cell(r[k]) for k in self.HEADER))
        return "\n".join(out) + "\n"


def _cell(v: object) -> str:
    """A CSV cell of :meth:`VoidRatioReadings.to_csv`: a float that round-trips, empty for None."""
    return "" if v is None else repr(float(v)) if isinstance(v, (Fraction, float)) else str(v)


class GradingHistory(Reporter):
    """Triangles of each generation in the sub-sample (by centroid, as :func:`triclast.measures.grading`) at every level.

    Rows: ``{"level", "pass", "stress", "counts": {r: n}}``; the first row
    (pass 0) is the state before the first pass.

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

    needs = ("grading",)

    def __init__(self, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10))) -> None:
        self.subsample = tuple(Fraction(v) for v in subsample)
        self.rows: list[GradingRow] = []

    def counts(self, st: State) -> dict[int, int]:
        from triclast import measures

        st = st.exact()
        lo, hi = self.subsample
        return measures.generation_counts(st, measures.subsample(st, lo, hi))[0]

    def on_pass_start(self, sim: Simulation) -> None:
        if not self.rows:
            self.rows.append({"level": None, "pass": 0, "stress": None, "counts": self.counts(sim.state)})

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        if summary["level_complete"]:
            self.rows.append({"level": summary["level"], "pass": summary["pass"], "stress": summary["stress"],
                              "counts": self.counts(sim.state)})

    def progress(self) -> RowsProgress:
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back)."""
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress: RowsProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        # what progress() wrote of GradingRows (the checkpoint's hash vouches for it)
        self.rows = [cast(GradingRow, decode_point(r)) for r in progress["rows"]]

    def to_csv(self) -> str:
        """CSV text: level, pass, stress, n_r0, n_r1, ... (the first row, pass 0, before the first pass)."""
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

    needs = ("settlement",)

    def __init__(self) -> None:
        self.rows: list[SettlementRow] = []

    @staticmethod
    def measure(st: State) -> dict[str, Fraction | None]:
        """{"top", "surface", "centroid", "whole"} of the state *st* (exact: :func:`triclast.measures.settlement`)."""
        from triclast.measures import settlement

        return settlement(st)

    def _row(self, st: State, pas: int, level: int | None, stress: float | None, complete: bool) -> SettlementRow:
        m = self.measure(st)
        top, surface, centroid = m["top"], m["surface"], m["centroid"]
        assert top is not None and surface is not None and centroid is not None  # measure() gives numbers for these
        return {"pass": pas, "level": level, "stress": stress, "level_complete": complete,
                "top": top, "surface": surface, "centroid": centroid, "whole": m["whole"]}

    def on_pass_start(self, sim: Simulation) -> None:
        if not self.rows:
            self.rows.append(self._row(sim.state, 0, None, None, False))

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
        self.rows.append(self._row(sim.state, summary["pass"], summary["level"], summary["stress"],
                                   summary["level_complete"]))

    def progress(self) -> RowsProgress:
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back)."""
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress: RowsProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        # what progress() wrote of SettlementRows (the checkpoint's hash vouches for it)
        self.rows = [cast(SettlementRow, decode_point(r)) for r in progress["rows"]]

    HEADER: list[Literal["pass", "level", "stress", "level_complete", "top", "surface", "centroid", "whole"]] = [
        "pass", "level", "stress", "level_complete", "top", "surface", "centroid", "whole"]

    def to_csv(self) -> str:
        """The rows as CSV text (floats that round-trip; empty cells for None)."""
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

    Rows (one per completed level): ``{"level", "pass", "stress",
    "fractures", "by_generation": {r: count}}``.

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

    needs = ("subsample_fractures",)

    def __init__(self, subsample: Subsample = (Fraction(1, 10), Fraction(6, 10))) -> None:
        self.subsample = tuple(Fraction(v) for v in subsample)
        self.rows: list[FractureRow] = []
        self._pending: dict[int, int] = {}
        self._inside: dict[int, int] | None = None

    def on_pass_start(self, sim: Simulation) -> None:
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
        """The rows and the level under way as JSON-ready data, for a checkpoint (:meth:`restore` reads it back)."""
        return {"rows": [encode_point(r) for r in self.rows], "pending": [[r, n] for r, n in self._pending.items()]}

    def restore(self, progress: FracturesProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        # what progress() wrote of FractureRows (the checkpoint's hash vouches for it)
        self.rows = [cast(FractureRow, decode_point(r)) for r in progress["rows"]]
        self._pending = {int(r): int(n) for r, n in progress["pending"]}

    def to_csv(self) -> str:
        """CSV text: level, pass, stress, fractures, f_r0, f_r1, ... (the sub-sample's fractures of each generation)."""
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

    needs = ("loads",)
    #: "little load": a stress factor below a quarter of the fair share
    LITTLE = 0.25
    HEADER = ("pass", "level", "stress", "triangles", "fractures", "zero_load", "little_load", "fractures_zero_load",
              "fractures_little_load", "mean_factor_fractured", "max_factor")

    def __init__(self) -> None:
        self.rows: list[dict[str, object]] = []

    def on_pass(self, sim: Simulation, summary: PassSummary) -> None:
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
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back)."""
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress: RowsProgress) -> None:
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        self.rows = [dict(decode_point(r)) for r in progress["rows"]]

    def to_csv(self) -> str:
        """CSV text, one row per pass (``HEADER``)."""
        out = [",".join(self.HEADER)]
        for r in self.rows:
            cells = []
            for k in self.HEADER:
                v = r[k]
                cells.append("" if v is None else repr(v) if isinstance(v, float) else str(v))
            out.append(",".join(cells))
        return "\n".join(out) + "\n"


__all__ += ["LoadShares"]
