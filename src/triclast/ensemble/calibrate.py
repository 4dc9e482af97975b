"""The calibration study of MODEL.md R18a, run on the ensemble mechanism.

The paper shows its sample "after 1193 iterations" holding 2083 triangles
and gives neither m nor a.  Over a grid of (m, a) and several seeds, each
task compresses the loose sample until it holds 2083 triangles (or a pass
cap is hit).  Every pass of its ``history.csv`` is then counted under each
reading of the paper's word "iteration":

``pass``
    one compression pass (R17);
``level``
    one completed stress level (R18: the stress rose by 1 %);
``init+pass``, ``init+level``
    the same, counted on from the initialisation's iterations (1000 by
    default: the paper may number its figures from the start of the run);
``fracture``
    one fracture (every fracture adds exactly one triangle, so this reading
    does not depend on m or a at all).

The measure of a run under a reading is I, the iteration at which the
count first reaches 2083; the paper has I = 1193.  Since the count never
falls during a compression, ``I < 1193`` means the sample holds more than
2083 triangles after 1193 iterations and ``I > 1193`` fewer.  A run that
hits the pass cap first gives only a lower bound (censored).

Examples
--------
>>> hist = [{"pass": 1, "level": 0, "fractures": 1, "triangles": 11, "level_complete": True},
...         {"pass": 2, "level": 1, "fractures": 4, "triangles": 15, "level_complete": False},
...         {"pass": 3, "level": 1, "fractures": 0, "triangles": 15, "level_complete": True}]
>>> [r["level"] for r in iterations(hist, 100)]
[1, 1, 2]
>>> crossing(hist, 100, 15), crossing(hist, 100, 99)
({'pass': 2, 'level': 1, 'init+pass': 102, 'init+level': 101, 'fracture': 5}, None)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from triclast import ensemble as ens
from triclast.ensemble.run import csv_text
from triclast.errors import SceneError
from triclast.io import write_atomic

__all__ = [
    "TARGET_TRIANGLES",
    "TARGET_ITERATIONS",
    "READINGS",
    "iterations",
    "crossing",
    "curve_shape",
    "calibration_tasks",
    "analyse",
    "summarise",
    "Study",
]

#: the paper's figure 8: 2083 triangles after 1193 iterations
TARGET_TRIANGLES = 2083
TARGET_ITERATIONS = 1193
READINGS = ("pass", "level", "init+pass", "init+level", "fracture")


def iterations(history, init_iterations):
    """Per pass, the iteration count reached under every reading (a list of dicts)."""
    out = []
    fractures = 0
    for h in history:
        levels = int(h["level"]) + (1 if h["level_complete"] else 0)
        fractures += int(h["fractures"])
        p = int(h["pass"])
        out.append({"pass": p, "level": levels, "init+pass": init_iterations + p,
                    "init+level": init_iterations + levels, "fracture": fractures,
                    "triangles": int(h["triangles"])})
    return out


def crossing(history, init_iterations, target):
    """The iteration, under every reading, after which the count first reaches *target*; None if never."""
    for r in iterations(history, init_iterations):
        if r["triangles"] >= target:
            return {k: r[k] for k in READINGS}
    return None


def count_at(history, init_iterations, target_iterations):
    """Triangles after *target_iterations* iterations under every reading (None when the run stopped first)."""
    rows = iterations(history, init_iterations)
    out = {}
    for k in READINGS:
        hit = [r["triangles"] for r in rows if r[k] <= target_iterations]
        reached = rows and rows[-1][k] >= target_iterations
        out[k] = hit[-1] if hit and reached else None
    return out


def curve_shape(e0, s_first, curve):
    """Numbers for the shape of a compression curve (void ratio against log stress).

    Parameters
    ----------
    e0 : float
        Void ratio of the loose sample (before the first pass).
    s_first : float
        Stress of the first pass.
    curve : list of dict
        Points with ``stress`` and ``void_ratio`` (one per completed level).

    Returns
    -------
    dict
        ``e_end`` (the last point), ``decades`` (log10 of the stress
        range), ``fall1`` and ``fall2`` (the fall of e over the first and
        the second half of the log-stress range) and ``early``, the share
        ``fall1 / (|fall1| + |fall2|)``: near 1 for a curve that falls
        steeply and then levels out (the paper's figure 9), 1/2 for a
        straight line, below for a curve that steepens.

    >>> pts = [{"stress": 10.0, "void_ratio": 0.2}, {"stress": 100.0, "void_ratio": 0.15}]
    >>> sh = curve_shape(0.3, 1.0, pts)
    >>> round(sh["fall1"], 12), round(sh["fall2"], 12), round(sh["early"], 12), sh["decades"]
    (0.1, 0.05, 0.666666666667, 2.0)
    """
    none = {"e_end": None, "decades": None, "fall1": None, "fall2": None, "early": None}
    if not curve or not s_first > 0:
        return none
    s_end = curve[-1]["stress"]
    e_end = curve[-1]["void_ratio"]
    decades = math.log10(s_end / s_first)
    e_mid = e0
    mid = math.sqrt(s_first * s_end)
    for p in curve:
        if p["stress"] <= mid:
            e_mid = p["void_ratio"]
    fall1, fall2 = e0 - e_mid, e_mid - e_end
    tot = abs(fall1) + abs(fall2)
    return {"e_end": e_end, "decades": decades, "fall1": fall1, "fall2": fall2,
            "early": fall1 / tot if tot > 0 else None}


def calibration_tasks(base, seeds, ms, as_, target=TARGET_TRIANGLES, max_passes=5000):
    """The grid: every (m, a) with every seed, compressing until *target* triangles or *max_passes*."""
    if not ms or not as_:
        raise SceneError("the calibration needs at least one m and one a")
    sc = base.replace(fracture=True, max_triangles=target, passes=max_passes, max_stress=None)
    return ens.make_tasks(sc, seeds, [("m", list(ms)), ("a", list(as_))])


@dataclass
class Study:
    """The per-task results (``runs``) and the per-(m, a, reading) table (``table``)."""

    runs: list
    table: list


def analyse(root, tasks, rows, target=TARGET_TRIANGLES, target_iterations=TARGET_ITERATIONS):
    """Per complete task: I under every reading, the count at 1193 iterations, the curve's shape."""
    runs = []
    for t, row in zip(tasks, rows):
        if row.get("status") != "complete":
            continue
        hist = ens.read_task_csv(root, t.name, "history")
        curve = ens.read_task_csv(root, t.name, "curve")
        init = int(row["iterations"])
        cross = crossing(hist, init, target)
        last = iterations(hist, init)[-1] if hist else {k: 0 for k in READINGS}
        at = count_at(hist, init, target_iterations)
        p = dict(t.params)
        shape = curve_shape(row["void_ratio_initial"], hist[0]["stress"], curve) if hist else curve_shape(0, 0, [])
        run = {"task": t.name, "m": p["m"], "a": p["a"], "seed": t.seed,
               "triangles_initial": row["triangles_initial"], "stress_end": row["stress"], "censored": cross is None}
        for k in READINGS:
            run[f"I_{k}"] = cross[k] if cross else last[k]
            run[f"N_{k}"] = at[k]
        run["e0"] = row["void_ratio_initial"]
        run.update(shape)
        runs.append(run)
    return runs


def _median(vals):
    import numpy as np

    vals = [v for v in vals if v is not None]
    return float(np.median(vals)) if vals else None


def _pct(vals, q):
    import numpy as np

    return float(np.percentile(vals, q)) if vals else None


def summarise(runs, target_iterations=TARGET_ITERATIONS):
    """One row per (m, a, reading): median and 5-95 % of I over seeds, censoring, error, curve shape.

    ``error`` is ``|ln(median I / 1193)|`` (a factor, on a log scale: 0.1 is
    about 10 % off); with censored runs the median is a lower bound when
    at least half the seeds are censored, and the row says so.
    """
    import numpy as np

    table = []
    keys = sorted({(r["m"], r["a"]) for r in runs})
    for m, a in keys:
        group = [r for r in runs if (r["m"], r["a"]) == (m, a)]
        cens = sum(r["censored"] for r in group)
        for k in READINGS:
            vals = [r[f"I_{k}"] for r in group]
            med = float(np.median(vals))
            ns = [r[f"N_{k}"] for r in group if r[f"N_{k}"] is not None]
            early = [r["early"] for r in group if r["early"] is not None]
            table.append({
                "m": m, "a": a, "reading": k, "seeds": len(group), "censored": cens,
                "I_median": med, "I_p5": _pct(vals, 5), "I_p95": _pct(vals, 95),
                "lower_bound": cens * 2 >= len(group),
                "error": abs(math.log(med / target_iterations)) if med > 0 else None,
                "N_at_target_median": float(np.median(ns)) if len(ns) * 2 >= len(group) and ns else None,
                "e0_median": _median([r["e0"] for r in group]),
                "e_end_median": _median([r["e_end"] for r in group]),
                "fall1_median": _median([r["fall1"] for r in group]),
                "fall2_median": _median([r["fall2"] for r in group]),
                "early_median": float(np.median(early)) if early else None,
                "decades_median": float(np.median([r["decades"] for r in group if r["decades"] is not None]))
                if any(r["decades"] is not None for r in group) else None,
                "stress_end_median": float(np.median([r["stress_end"] for r in group])),
                "triangles_initial_median": float(np.median([r["triangles_initial"] for r in group])),
            })
    return table


RUN_COLUMNS = ["task", "m", "a", "seed", "triangles_initial", "stress_end", "censored"] + \
    [f"I_{k}" for k in READINGS] + [f"N_{k}" for k in READINGS] + ["e0", "e_end", "fall1", "fall2", "early", "decades"]
TABLE_COLUMNS = ["m", "a", "reading", "seeds", "censored", "I_median", "I_p5", "I_p95", "lower_bound", "error",
                 "N_at_target_median", "e0_median", "e_end_median", "fall1_median", "fall2_median", "early_median", "decades_median",
                 "stress_end_median", "triangles_initial_median"]


def write_tables(root, study):
    """calibration_runs.csv (one row per task) and calibration.csv (one per m, a, reading)."""
    from pathlib import Path

    root = Path(root)
    write_atomic(root / "calibration_runs.csv", csv_text(RUN_COLUMNS, study.runs))
    write_atomic(root / "calibration.csv", csv_text(TABLE_COLUMNS, study.table))
    return root / "calibration.csv"


def best(table, n=5, reading=None):
    """The *n* rows closest to the paper (smallest error), not lower bounds; optionally one reading."""
    rows = [r for r in table if r["error"] is not None and not r["lower_bound"] and (reading is None or r["reading"] == reading)]
    return sorted(rows, key=lambda r: r["error"])[:n]
