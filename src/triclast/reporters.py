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
