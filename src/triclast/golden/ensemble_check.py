"""Checking a candidate engine statistically: many runs of each against many of the reference.

Where a candidate cannot agree draw for draw (another random stream, float
geometry), its runs are compared with the reference's as distributions:
scalar quantities of each run's curves (void ratio and triangle count at
fixed stresses, the grading), a two-sample Kolmogorov-Smirnov test each.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import TypedDict, cast

from triclast.errors import StateFormatError
from triclast.golden.format import Curves
from triclast.io import read_json

__all__ = ["ensemble_quantities", "ensemble_compare", "ensemble_text", "Quantity", "EnsembleResult"]


class Quantity(TypedDict, total=False):
    """One quantity's test in :func:`ensemble_compare`: the samples' sizes and means, KS D and p, Holm's p."""

    name: str
    n_ref: int
    n_cand: int
    mean_ref: float
    mean_cand: float
    ks: float
    p: float
    p_holm: float
    differs: bool


class EnsembleResult(TypedDict):
    """What :func:`ensemble_compare` returns (``triclast check --ensemble`` writes it as ensemble.json)."""

    alpha: float
    test: str
    n_ref: int
    n_cand: int
    stresses: list[float]
    counts: list[int]
    quantities: list[Quantity]
    differ: list[str]


def _float(v: float | str | None) -> float:
    # float() of a number of curves.json; null raises TypeError, as float(None) does
    if v is None:
        raise TypeError("float() argument must be a string or a real number, not 'NoneType'")
    return float(v)


def ensemble_quantities(curves: Curves, stresses: Sequence[float] | None = None,
                        counts: Sequence[int] | None = None) -> dict[str, float]:
    """Scalar quantities of one run's curves.json for the statistical check.

    ``first_stress`` (the stress of the first pass), ``initial_void_ratio``
    (after initialisation), ``void_ratio@s`` and ``triangles@s`` (at the
    last completed level with stress <= s, for each s of *stresses*; a run
    without such a level gives no value), ``stress@N`` (the stress of the
    first completed level with at least N triangles, for each N of
    *counts*) and ``grading_r`` (fraction of the final triangles of
    generation r).
    """
    q: dict[str, float] = {}
    init = curves.get("initialisation") or []
    e0 = init[-1].get("void_ratio") if init else None
    if e0 is not None:
        q["initial_void_ratio"] = float(Fraction(e0))
    pts = curves.get("compression") or []
    passes = curves.get("passes") or []
    if passes:
        q["first_stress"] = _float(passes[0]["stress"])
    for s in stresses or ():
        sel = [p for p in pts if _float(p["stress"]) <= s]
        if sel:
            p = sel[-1]
            e = p.get("void_ratio")
            if e is not None:
                q[f"void_ratio@{s:.4g}"] = float(Fraction(e))
            q[f"triangles@{s:.4g}"] = float(p["triangles"])
    for n in counts or ():
        sel = [p for p in pts if p["triangles"] >= n]
        if sel:
            q[f"stress@{n}"] = _float(sel[0]["stress"])
    grading = curves.get("grading") or {}
    total = sum(grading.values())
    if total:
        for r, n in grading.items():
            q[f"grading_{r}"] = n / total
    return q


def _read_runs(path: str | Path) -> list[Curves]:
    path = Path(path)
    if not path.is_dir():
        raise StateFormatError(f"{path}: no such ensemble folder")
    runs: list[Curves] = []
    for sub in sorted(p for p in path.iterdir() if p.is_dir()):
        f = sub / "curves.json"
        if f.exists():
            runs.append(cast(Curves, read_json(f)))  # a run folder's curves.json, as triclast writes it
    if len(runs) < 2:
        raise StateFormatError(f"{path}: an ensemble needs at least 2 run folders holding curves.json, found {len(runs)}")
    return runs


def ensemble_compare(reference: str | Path | list[Curves], candidate: str | Path | list[Curves], alpha: float = 0.01,
                     n_stresses: int = 4) -> EnsembleResult:
    """Two-sample Kolmogorov-Smirnov test of each quantity, Holm-corrected at *alpha*.

    Parameters
    ----------
    reference, candidate : path-like or list of dict
        Folders of run folders holding curves.json, or the curves themselves.
    alpha : float
        Family-wise error rate over all quantities (Holm-Bonferroni).
    n_stresses : int
        Stresses at which void ratio and triangle count are compared,
        geometrically spaced between the upper quartile of the reference
        runs' first stresses and the lower quartile of their last level
        stresses; and as many triangle counts N at which the stress is
        compared, evenly spaced between the median count after
        initialisation and the smallest final count.

    Returns
    -------
    dict
        ``{"alpha", "test", "quantities": [{name, n_ref, n_cand, mean_ref,
        mean_cand, ks, p, p_holm, differs}], "differ": [names]}``.
    """
    from scipy import stats  # type: ignore[import-untyped]  # scipy ships no type hints (no scipy-stubs in the venv)

    ref = reference if isinstance(reference, list) else _read_runs(reference)
    cnd = candidate if isinstance(candidate, list) else _read_runs(candidate)
    import numpy as np

    firsts = [_float(r["passes"][0]["stress"]) for r in ref if r.get("passes")]
    lasts = [_float(r["compression"][-1]["stress"]) for r in ref if r.get("compression")]
    stresses: list[float] = []
    counts: list[int] = []
    if firsts and lasts:
        lo, hi = float(np.quantile(firsts, 0.75)), float(np.quantile(lasts, 0.25))
        if hi > lo:
            stresses = [lo * (hi / lo) ** (k / max(1, n_stresses - 1)) for k in range(n_stresses)]
    starts = [r["initialisation"][-1]["triangles"] for r in ref if r.get("initialisation")]
    ends = [r["compression"][-1]["triangles"] for r in ref if r.get("compression")]
    if starts and ends:
        lo, hi = int(np.median(starts)), min(ends)
        if hi > lo:
            counts = sorted({lo + round((hi - lo) * (k + 1) / n_stresses) for k in range(n_stresses)})
    qr = [ensemble_quantities(r, stresses, counts) for r in ref]
    qc = [ensemble_quantities(r, stresses, counts) for r in cnd]
    names = sorted({k for q in qr for k in q} & {k for q in qc for k in q})
    rows: list[Quantity] = []
    for name in names:
        a = [q[name] for q in qr if name in q]
        b = [q[name] for q in qc if name in q]
        if len(a) < 2 or len(b) < 2:
            continue
        res = stats.ks_2samp(a, b)
        rows.append({"name": name, "n_ref": len(a), "n_cand": len(b), "mean_ref": sum(a) / len(a), "mean_cand": sum(b) / len(b),
                     "ks": float(res.statistic), "p": float(res.pvalue)})
    # Holm: the k-th smallest p (0-based) is compared with alpha / (m - k), stopping at the first that passes
    m = len(rows)
    order = sorted(range(m), key=lambda i: rows[i]["p"])
    running = 0.0
    for k, i in enumerate(order):
        running = max(running, min(1.0, rows[i]["p"] * (m - k)))
        rows[i]["p_holm"] = running
        rows[i]["differs"] = running < alpha
    return {"alpha": alpha, "test": "two-sample Kolmogorov-Smirnov per quantity, Holm-Bonferroni over quantities",
            "n_ref": len(ref), "n_cand": len(cnd), "stresses": stresses, "counts": counts, "quantities": rows,
            "differ": [r["name"] for r in rows if r["differs"]]}


def ensemble_text(res: EnsembleResult) -> str:
    """The result of :func:`ensemble_compare` as the lines ``triclast check --ensemble`` prints."""
    lines = [f"ensemble check: {res['test']} at alpha {res['alpha']:g}; {res['n_ref']} reference runs, {res['n_cand']} candidate runs"]
    lines.append(f"{'quantity':28s} {'mean ref':>12s} {'mean cand':>12s} {'KS D':>6s} {'p':>9s} {'p Holm':>9s}")
    for r in res["quantities"]:
        lines.append(f"{r['name']:28s} {r['mean_ref']:12.6g} {r['mean_cand']:12.6g} {r['ks']:6.3f} {r['p']:9.3g} {r['p_holm']:9.3g}"
                     + ("  DIFFERS" if r["differs"] else ""))
    lines.append("DIFFER: " + ", ".join(res["differ"]) if res["differ"] else "no quantity differs")
    return "\n".join(lines)
