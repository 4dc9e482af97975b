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

from fractions import Fraction

from triclast.effects.ramp import decode_point, encode_point
from triclast.kernel.area import band_areas
from triclast.simulation import Reporter

__all__ = ["LayerProfile"]


class LayerProfile(Reporter):
    """Porosity of *n* horizontal layers and the sub-sample void ratio after every iteration (R13).

    Rows hold exact Fractions: ``{"iteration", "triangles", "subsample_e", "layers": [...]}``;
    iteration 0 is the state before the first iteration.
    """

    needs = ("layers", "subsample")

    def __init__(self, n=20, subsample=(Fraction(1, 10), Fraction(6, 10)), every=1):
        self.n = n
        self.subsample = subsample
        self.every = every
        self.rows = []

    def _row(self, sim):
        st = sim.state.exact()
        h = st.H
        bounds = [Fraction(h * k, self.n) for k in range(self.n + 1)]
        lo, hi = (Fraction(v) * h for v in self.subsample)
        areas = band_areas([t.c for t in st], st.scale, bounds)
        sub = band_areas((t.c for t in st), st.scale, [lo, hi])[0]
        layer = Fraction(st.W * h, self.n)
        region = st.W * (hi - lo)
        e = (region - sub) / sub if sub else None
        return {
            "iteration": sim.iteration,
            "triangles": len(st),
            "subsample_e": e,
            "layers": [1 - a / layer for a in areas],
        }

    def on_start(self, sim):
        self.rows.append(self._row(sim))

    def on_iteration(self, sim):
        if sim.iteration % self.every == 0:
            self.rows.append(self._row(sim))

    def mean_profile(self, start, stop):
        """Mean porosity of each layer over iterations start < i <= stop (the paper's figure 4)."""
        sel = [r["layers"] for r in self.rows if start < r["iteration"] <= stop]
        if not sel:
            return None
        return [sum(col, Fraction(0)) / len(sel) for col in zip(*sel)]

    def to_csv(self):
        """The rows as CSV text: iteration, triangles, subsample_void_ratio, layer_01 ... (floats that round-trip)."""
        rows = self.rows
        n = len(rows[0]["layers"]) if rows else 0
        head = ["iteration", "triangles", "subsample_void_ratio"] + [f"layer_{k + 1:02d}" for k in range(n)]
        out = [",".join(head)]
        for r in rows:
            e = r["subsample_e"]
            out.append(",".join([str(r["iteration"]), str(r["triangles"]), "inf" if e is None else repr(float(e))]
                                + [repr(float(p)) for p in r["layers"]]))
        return "\n".join(out) + "\n"


def _bands(st, bounds):
    """Exact covered areas of full-width bands of *st* between *bounds* (real units), and the top bound used."""
    return band_areas([t.c for t in st], st.scale, bounds)


def _at_scale(c, scale, target):
    """Coordinates *c* at *scale* rewritten at the finer or equal scale *target*."""
    return c if scale == target else tuple(v << (target - scale) for v in c)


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

    KEYS = ("in_top_whole", "in_top_fragments", "out_bottom_whole", "out_bottom_fragments")

    def __init__(self, subsample=(Fraction(1, 10), Fraction(6, 10))):
        self.subsample = tuple(Fraction(v) for v in subsample)
        self.rows = []
        #: the window's state before the first pass this reporter saw
        self.start = None
        self._before = None

    def _measure(self, st):
        lo, hi = (v * st.H for v in self.subsample)
        top = max(hi, Fraction(st.top(), st.one)) + 1
        below_lo, window, above_hi = _bands(st, [Fraction(0), lo, hi, top])
        whole = {t.id: t.c for t in st if t.r == 0}
        return {"scale": st.scale, "lo": lo, "hi": hi, "below_lo": below_lo, "window": window,
                "above_hi": above_hi, "whole": whole}

    def on_pass_start(self, sim):
        if self._before is None:  # the first pass, or the first after a resume (restore keeps the start)
            st = sim.state.exact()
            self._before = self._measure(st)
            if self.start is None:
                w = st.W * (self._before["hi"] - self._before["lo"])
                s = self._before["window"]
                self.start = {"solid": s, "void_ratio": (w - s) / s if s else None}

    def on_pass(self, sim, summary):
        from triclast.kernel.area import area_below

        st = sim.state.exact()
        b = self._before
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

    def progress(self):
        """The rows and the start as JSON-ready data, for a checkpoint (:meth:`restore` reads it back).

        The state at the end of the last pass is not kept: a resumed run
        measures it again from the state it continues from.
        """
        return {"rows": [encode_point(r) for r in self.rows],
                "start": encode_point(self.start) if self.start is not None else None}

    def restore(self, progress):
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        self.rows = [decode_point(r) for r in progress["rows"]]
        self.start = decode_point(progress["start"]) if progress["start"] is not None else None
        self._before = None

    def by_level(self):
        """The rows summed over each completed level (one dict per level, the flows and the last pass's numbers)."""
        out, acc = [], None
        for r in self.rows:
            if acc is None:
                acc = {k: Fraction(0) for k in self.KEYS}
                acc["passes"] = 0
            for k in self.KEYS:
                acc[k] += r[k]
            acc["passes"] += 1
            if r["level_complete"]:
                acc.update({k: r[k] for k in ("pass", "level", "stress", "solid", "void_ratio")})
                out.append(acc)
                acc = None
        return out

    HEADER = ["pass", "level", "stress", "fractures", "level_complete"] + list(KEYS) + ["solid", "void_ratio"]

    def to_csv(self):
        """The rows as CSV text (areas in d0^2 as floats that round-trip; the exact sums stay in ``rows``)."""
        out = [",".join(self.HEADER)]
        for r in self.rows:
            cells = []
            for k in self.HEADER:
                v = r[k]
                if isinstance(v, bool):
                    v = "true" if v else "false"
                elif isinstance(v, (Fraction, float)):
                    v = repr(float(v))
                elif v is None:
                    v = ""
                cells.append(str(v))
            out.append(",".join(cells))
        return "\n".join(out) + "\n"


class VoidRatioReadings(Reporter):
    """The sub-sample's void ratio under three readings of the paper's text, before the first pass and at every level.

    ``fixed``
        [0, W] x [lo H, hi H], H the height of the sample space (the
        window fixed at initialisation: MODEL.md R13, the contract's
        measure and the compression curve's ``void_ratio``);
    ``moving``
        [0, W] x [lo h, hi h], h the sample's current height (its highest
        point);
    ``whole``
        [0, W] x [0, h]: the whole sample below its highest point.

    Rows: ``{"level", "pass", "stress", "top", "fixed", "moving", "whole"}``,
    exact Fractions; the first row (level None, pass 0) is the state
    before the first pass.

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

    def __init__(self, subsample=(Fraction(1, 10), Fraction(6, 10))):
        self.subsample = tuple(Fraction(v) for v in subsample)
        self.rows = []

    def measure(self, st):
        """{"top", "fixed", "moving", "whole"} of the state *st* (exact)."""
        st = st.exact()
        lo, hi = self.subsample
        H, W = Fraction(st.H), st.W
        h = Fraction(st.top(), st.one)
        bounds = sorted({Fraction(0), lo * H, hi * H, lo * h, hi * h, h})
        areas = dict(zip(zip(bounds, bounds[1:]), _bands(st, bounds)))

        def covered(y0, y1):
            return sum((v for (a, b), v in areas.items() if a >= y0 and b <= y1), Fraction(0))

        def e(y0, y1):
            cov = covered(y0, y1)
            return (W * (y1 - y0) - cov) / cov if cov else None

        return {"top": h, "fixed": e(lo * H, hi * H), "moving": e(lo * h, hi * h) if h > 0 else None,
                "whole": e(Fraction(0), h) if h > 0 else None}

    def on_pass_start(self, sim):
        if not self.rows:
            self.rows.append({"level": None, "pass": 0, "stress": None, **self.measure(sim.state)})

    def on_pass(self, sim, summary):
        # the state of a completed level's point (recorded here, not in on_level, so that a
        # checkpoint written after this pass holds it)
        if summary["level_complete"]:
            self.rows.append({"level": summary["level"], "pass": summary["pass"], "stress": summary["stress"],
                              **self.measure(sim.state)})

    def progress(self):
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back)."""
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress):
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        self.rows = [decode_point(r) for r in progress["rows"]]

    HEADER = ["level", "pass", "stress", "top", "fixed", "moving", "whole"]

    def to_csv(self):
        """The rows as CSV text (floats that round-trip; empty cells for None)."""
        out = [",".join(self.HEADER)]
        for r in self.rows:
            out.append(",".join("" if r[k] is None else repr(float(r[k])) if isinstance(r[k], (Fraction, float)) else str(r[k])
                                for k in self.HEADER))
        return "\n".join(out) + "\n"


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

    def __init__(self, subsample=(Fraction(1, 10), Fraction(6, 10))):
        self.subsample = tuple(Fraction(v) for v in subsample)
        self.rows = []

    def counts(self, st):
        from triclast import measures

        st = st.exact()
        lo, hi = self.subsample
        return measures.generation_counts(st, measures.subsample(st, lo, hi))[0]

    def on_pass_start(self, sim):
        if not self.rows:
            self.rows.append({"level": None, "pass": 0, "stress": None, "counts": self.counts(sim.state)})

    def on_pass(self, sim, summary):
        if summary["level_complete"]:
            self.rows.append({"level": summary["level"], "pass": summary["pass"], "stress": summary["stress"],
                              "counts": self.counts(sim.state)})

    def progress(self):
        """The rows as JSON-ready data, for a checkpoint (:meth:`restore` reads it back)."""
        return {"rows": [encode_point(r) for r in self.rows]}

    def restore(self, progress):
        """Continue from what :meth:`progress` wrote (a checkpoint)."""
        self.rows = [decode_point(r) for r in progress["rows"]]

    def to_csv(self):
        """CSV text: level, pass, stress, n_r0, n_r1, ... (the first row, pass 0, before the first pass)."""
        top = max((r for row in self.rows for r in row["counts"]), default=-1)
        head = ["level", "pass", "stress"] + [f"n_r{r}" for r in range(top + 1)]
        out = [",".join(head)]
        for row in self.rows:
            cells = ["" if row["level"] is None else str(row["level"]), str(row["pass"]),
                     "" if row["stress"] is None else repr(float(row["stress"]))]
            out.append(",".join(cells + [str(row["counts"].get(r, 0)) for r in range(top + 1)]))
        return "\n".join(out) + "\n"


__all__ += ["BoundaryFlow", "VoidRatioReadings", "GradingHistory"]
