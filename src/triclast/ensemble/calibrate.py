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
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from triclast import ensemble as ens
from triclast.ensemble.run import PathArg, csv_text
from triclast.ensemble.tasks import Row, Task
from triclast.errors import SceneError
from triclast.io import write_atomic
from triclast.scene import Scene

__all__ = [
    "TARGET_TRIANGLES",
    "TARGET_ITERATIONS",
    "READINGS",
    "iterations",
    "crossing",
    "curve_shape",
    "shape_from",
    "compression_error",
    "calibration_tasks",
    "analyse",
    "summarise",
    "Study",
    "SHAPE_READINGS",
    "shape_tasks",
    "flow_totals",
    "analyse_shape",
    "shape_verdict",
    "summarise_shape",
    "write_shape_tables",
]

#: the paper's figure 8: 2083 triangles after 1193 iterations
TARGET_TRIANGLES = 2083
#: the paper's figure 8: the iterations at which the sample holds :data:`TARGET_TRIANGLES`
TARGET_ITERATIONS = 1193
#: the readings of the paper's word "iteration" (see the module docstring)
READINGS = ("pass", "level", "init+pass", "init+level", "fracture")


def _example_ensemble(folder: Path, shape: bool = False) -> tuple[list[Task], list[Row]]:
    """The examples' study in *folder*: 3 x 3 samples, seeds 1 and 2, m = 3 and a in (1, 3), to 24 triangles or 40 passes.

    With *shape*, the curve-shape study's tasks (a = 1 only), which also record the readings and the flow.
    """
    base = Scene(nx=3, ny=3, iterations=3)
    tasks = (shape_tasks(base, [1, 2], [3.0], [1.0], target=24, max_passes=40) if shape else
             calibration_tasks(base, [1, 2], [3.0], [1.0, 3.0], target=24, max_passes=40))
    return tasks, ens.run_ensemble(tasks, folder, ens.SerialExecutor(), progress=False).rows


def iterations(history: Iterable[Mapping[str, Any]], init_iterations: int) -> list[dict[str, int]]:
    """Per pass, the iteration count reached under every reading (a list of dicts).

    Parameters
    ----------
    history : iterable of mapping
        A task's history.csv rows, one a pass: ``pass``, ``level``,
        ``level_complete``, ``fractures``, ``triangles``.
    init_iterations : int
        The initialisation's iterations (the ``init+`` readings count on from them).

    Returns
    -------
    list of dict of str to int
        Per pass, each of :data:`READINGS` and ``triangles`` after it.

    Examples
    --------
    >>> hist = [{"pass": 1, "level": 0, "fractures": 1, "triangles": 11, "level_complete": True},
    ...         {"pass": 2, "level": 1, "fractures": 4, "triangles": 15, "level_complete": False}]
    >>> iterations(hist, 100)[1]
    {'pass': 2, 'level': 1, 'init+pass': 102, 'init+level': 101, 'fracture': 5, 'triangles': 15}
    """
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


def crossing(history: Iterable[Mapping[str, Any]], init_iterations: int, target: int) -> dict[str, int] | None:
    """The iteration, under every reading, after which the count first reaches *target*; None if never.

    Parameters
    ----------
    history : iterable of mapping
        A task's history.csv rows.
    init_iterations : int
        The initialisation's iterations.
    target : int
        The triangle count (the paper's 2083).

    Returns
    -------
    dict of str to int or None
        I under each of :data:`READINGS`; None when the count never reaches *target* (a censored run).

    Examples
    --------
    >>> hist = [{"pass": 1, "level": 0, "fractures": 1, "triangles": 11, "level_complete": True},
    ...         {"pass": 2, "level": 1, "fractures": 4, "triangles": 15, "level_complete": False}]
    >>> crossing(hist, 100, 12), crossing(hist, 100, 16)
    ({'pass': 2, 'level': 1, 'init+pass': 102, 'init+level': 101, 'fracture': 5}, None)
    """
    for r in iterations(history, init_iterations):
        if r["triangles"] >= target:
            return {k: r[k] for k in READINGS}
    return None


def count_at(history: Iterable[Mapping[str, Any]], init_iterations: int, target_iterations: int) -> dict[str, int | None]:
    """Triangles after *target_iterations* iterations under every reading (None when the run stopped first).

    Parameters
    ----------
    history : iterable of mapping
        A task's history.csv rows.
    init_iterations : int
        The initialisation's iterations.
    target_iterations : int
        The iterations (the paper's 1193).

    Returns
    -------
    dict of str to int or None
        The count after the last pass at or before *target_iterations*, under each of :data:`READINGS`.

    Examples
    --------
    >>> hist = [{"pass": p, "level": p // 2, "fractures": 1, "triangles": 10 + p, "level_complete": p % 2 == 1}
    ...         for p in range(1, 5)]
    >>> count_at(hist, 0, 3)
    {'pass': 13, 'level': None, 'init+pass': 13, 'init+level': None, 'fracture': 13}
    """
    rows = iterations(history, init_iterations)
    out: dict[str, int | None] = {}
    for k in READINGS:
        hit = [r["triangles"] for r in rows if r[k] <= target_iterations]
        reached = rows and rows[-1][k] >= target_iterations
        out[k] = hit[-1] if hit and reached else None
    return out


def curve_shape(e0: float, s_first: float, curve: Sequence[Mapping[str, Any]]) -> dict[str, float | None]:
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

    Examples
    --------
    >>> pts = [{"stress": 10.0, "void_ratio": 0.2}, {"stress": 100.0, "void_ratio": 0.15}]
    >>> sh = curve_shape(0.3, 1.0, pts)
    >>> round(sh["fall1"], 12), round(sh["fall2"], 12), round(sh["early"], 12), sh["decades"]
    (0.1, 0.05, 0.666666666667, 2.0)
    """
    none: dict[str, float | None] = {"e_end": None, "decades": None, "fall1": None, "fall2": None, "early": None}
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


def shape_from(e0: float, s_from: float, curve: Sequence[Mapping[str, Any]]) -> dict[str, float | None]:
    """:func:`curve_shape` of the part of a curve from the stress *s_from* on (e.g. a yield stress).

    The curve then starts at *s_from* with ``e_from``, the void ratio of the
    last point below it (e0 when none is): the points at or above
    *s_from* are its points.  Adds ``e_from``, ``fall`` (e_from - e_end) and
    ``fall_per_decade`` (the fall over the decades of stress from
    *s_from*).

    Parameters
    ----------
    e0 : float
        The loose sample's void ratio.
    s_from : float
        The stress the part starts at.
    curve : sequence of mapping
        The level points (``stress``, ``void_ratio``).

    Returns
    -------
    dict
        :func:`curve_shape`'s numbers with ``e_from``, ``fall`` and ``fall_per_decade``.

    Examples
    --------
    >>> pts = [{"stress": 1.0, "void_ratio": 0.3}, {"stress": 10.0, "void_ratio": 0.2}, {"stress": 100.0, "void_ratio": 0.19}]
    >>> sh = shape_from(0.3, 10.0, pts)
    >>> sh["e_from"], round(sh["fall"], 12), sh["decades"], round(sh["early"], 12)
    (0.3, 0.11, 1.0, 0.909090909091)
    """
    e_from = e0
    rest = []
    for p in curve:
        if p["stress"] < s_from:
            e_from = p["void_ratio"]
        else:
            rest.append(p)
    sh = curve_shape(e_from, s_from, rest)
    fall = e_from - sh["e_end"] if sh["e_end"] is not None else None
    dec = sh["decades"]
    return {**sh, "e_from": e_from, "fall": fall,
            "fall_per_decade": fall / dec if fall is not None and dec else None}


def calibration_tasks(base: Scene, seeds: Sequence[int], ms: Sequence[float], as_: Sequence[float], target: int = TARGET_TRIANGLES,
                      max_passes: int = 5000) -> list[Task]:
    """The grid: every (m, a) with every seed, compressing until *target* triangles or *max_passes*.

    Parameters
    ----------
    base : triclast.scene.Scene
        The scene every task starts from (its fracture on, its stop rules replaced).
    seeds : sequence of int
        The seeds.
    ms, as_ : sequence of float
        The Weibull moduli m and the size exponents a (R16).
    target : int
        The triangle count a task compresses to.
    max_passes : int
        The pass cap (a run that reaches it is censored).

    Returns
    -------
    list of triclast.ensemble.tasks.Task
        One task a (m, a, seed), m slowest.

    Raises
    ------
    triclast.errors.SceneError
        No m or no a.

    Examples
    --------
    >>> ts = calibration_tasks(Scene(nx=3, ny=3), [1], [3.0], [1.0, 3.0], target=24, max_passes=40)
    >>> [t.name for t in ts], ts[0].scene().max_triangles, ts[0].scene().passes
    (['m3_a1_seed0001', 'm3_a3_seed0001'], 24, 40)
    """
    if not ms or not as_:
        raise SceneError("the calibration needs at least one m and one a")
    sc = base.replace(fracture=True, max_triangles=target, passes=max_passes, max_stress=None)
    return ens.make_tasks(sc, seeds, [("m", list(ms)), ("a", list(as_))])


@dataclass
class Study:
    """The per-task results (``runs``) and the per-(m, a, reading) table (``table``).

    Parameters
    ----------
    runs : list of Row
        :func:`analyse`'s rows.
    table : list of Row
        :func:`summarise`'s rows.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     runs = analyse(d, tasks, rows, target=24, target_iterations=10)
    ...     study = Study(runs, summarise(runs, target_iterations=10))
    ...     written = write_tables(d, study).name
    >>> len(study.runs), len(study.table), written
    (4, 10, 'calibration.csv')
    """

    runs: list[Row]
    table: list[Row]


def analyse(root: PathArg, tasks: Sequence[Task], rows: Sequence[Mapping[str, Any]], target: int = TARGET_TRIANGLES,
            target_iterations: int = TARGET_ITERATIONS) -> list[Row]:
    """Per complete task: I under every reading, the count at 1193 iterations, the curve's shape.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder.
    tasks : sequence of Task
        Its tasks (:func:`calibration_tasks`).
    rows : sequence of mapping
        Their rows (:func:`triclast.ensemble.run_ensemble`), in the same order.
    target : int
        The triangle count.
    target_iterations : int
        The iterations the count is read at.

    Returns
    -------
    list of Row
        One a complete task: m, a, seed, ``censored``, ``I_<reading>``
        (the last iteration reached when censored), ``N_<reading>``, e0 and
        :func:`curve_shape`'s numbers.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     runs = analyse(d, tasks, rows, target=24, target_iterations=10)
    >>> [(r["task"], r["censored"], r["I_pass"], r["I_fracture"]) for r in runs][:2]
    [('m3_a1_seed0001', False, 11, 9), ('m3_a1_seed0002', False, 11, 9)]
    """
    runs: list[Row] = []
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
        run: Row = {"task": t.name, "m": p["m"], "a": p["a"], "seed": t.seed,
                    "triangles_initial": row["triangles_initial"], "stress_end": row["stress"], "censored": cross is None}
        for k in READINGS:
            run[f"I_{k}"] = cross[k] if cross else last[k]
            run[f"N_{k}"] = at[k]
        run["e0"] = row["void_ratio_initial"]
        run.update(shape)
        runs.append(run)
    return runs


def _median(vals: Iterable[float | None]) -> float | None:
    import numpy as np

    known = [v for v in vals if v is not None]
    return float(np.median(known)) if known else None


def _pct(vals: Sequence[float], q: float) -> float | None:
    import numpy as np

    return float(np.percentile(vals, q)) if vals else None


def compression_error(I_median: float, reading: str, run: Mapping[str, Any], target_iterations: int = TARGET_ITERATIONS
                      ) -> float | None:
    """The error of a reading on the compression's own count: ``|ln((I - init) / (1193 - init))|``.

    Under the ``init+`` readings I counts the initialisation's iterations
    too, and an error on I (1000 + passes) against 1193 is diluted by them:
    150-310 passes all fall within 10 % of 1193.  This is the error on the
    passes (or levels) against the 193 the reading leaves for the
    compression; for the other readings it is the error on I.

    Parameters
    ----------
    I_median : float
        The median I of a cell.
    reading : str
        One of :data:`READINGS`.
    run : mapping
        A run of the cell (its ``I_pass`` and ``I_init+pass`` give the initialisation's length).
    target_iterations : int
        The paper's 1193.

    Returns
    -------
    float or None
        The error; None when the compression's own count is not positive.

    Examples
    --------
    >>> round(compression_error(1230.0, "init+pass", {"I_pass": 230, "I_init+pass": 1230}), 4)  # 230 passes against 193
    0.1754
    """
    if not reading.startswith("init+"):
        return abs(math.log(I_median / target_iterations)) if I_median > 0 else None
    init = run["I_init+pass"] - run["I_pass"]
    done, target = I_median - init, target_iterations - init
    return abs(math.log(done / target)) if done > 0 and target > 0 else None


def summarise(runs: Sequence[Mapping[str, Any]], target_iterations: int = TARGET_ITERATIONS) -> list[Row]:
    """One row per (m, a, reading): median and 5-95 % of I over seeds, censoring, error, curve shape.

    ``error`` is ``|ln(median I / 1193)|`` (a factor, on a log scale: 0.1 is
    about 10 % off), ``error_compression`` the same on the compression's
    own passes or levels (:func:`compression_error`); with censored runs
    the median is a lower bound when at least half the seeds are censored,
    and the row says so.

    Parameters
    ----------
    runs : sequence of mapping
        :func:`analyse`'s rows.
    target_iterations : int
        The paper's 1193.

    Returns
    -------
    list of Row
        One a (m, a, reading), m and a ascending, the readings in the order of :data:`READINGS`.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     table = summarise(analyse(d, tasks, rows, target=24), target_iterations=10)
    >>> [(r["a"], r["reading"], r["I_median"], r["lower_bound"]) for r in table][:2]
    [(1.0, 'pass', 11.0, False), (1.0, 'level', 5.0, False)]
    >>> round(table[0]["error"], 4)   # |ln(11 / 10)|
    0.0953
    """
    import numpy as np

    table: list[Row] = []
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
                "error_compression": compression_error(med, k, group[0], target_iterations),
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
TABLE_COLUMNS = ["m", "a", "reading", "seeds", "censored", "I_median", "I_p5", "I_p95", "lower_bound", "error", "error_compression",
                 "N_at_target_median", "e0_median", "e_end_median", "fall1_median", "fall2_median", "early_median", "decades_median",
                 "stress_end_median", "triangles_initial_median"]


def write_tables(root: PathArg, study: Study) -> Path:
    """calibration_runs.csv (one row per task) and calibration.csv (one per m, a, reading).

    Parameters
    ----------
    root : str or pathlib.Path
        The folder.
    study : Study
        The study.

    Returns
    -------
    pathlib.Path
        calibration.csv.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     path = write_tables(d, Study([], []))
    ...     header = path.read_text().splitlines()[0]
    >>> path.name, header.split(",")[:4]
    ('calibration.csv', ['m', 'a', 'reading', 'seeds'])
    """
    folder = Path(root)
    write_atomic(folder / "calibration_runs.csv", csv_text(RUN_COLUMNS, study.runs))
    write_atomic(folder / "calibration.csv", csv_text(TABLE_COLUMNS, study.table))
    return folder / "calibration.csv"


def best(table: Sequence[Row], n: int = 5, reading: str | None = None) -> list[Row]:
    """The *n* rows closest to the paper (smallest error on the compression's own count), not lower bounds; optionally one reading.

    Parameters
    ----------
    table : sequence of Row
        :func:`summarise`'s rows.
    n : int
        How many.
    reading : str or None
        Only the rows of this reading; None: all.

    Returns
    -------
    list of Row
        The rows, the smallest ``error_compression`` first.

    Examples
    --------
    >>> table = [{"reading": "pass", "error_compression": 0.3, "lower_bound": False},
    ...          {"reading": "level", "error_compression": 0.1, "lower_bound": False},
    ...          {"reading": "pass", "error_compression": 0.05, "lower_bound": True}]
    >>> [r["error_compression"] for r in best(table, 2)], best(table, 5, "pass")[0]["error_compression"]
    ([0.1, 0.3], 0.3)
    """
    rows = [r for r in table if r["error_compression"] is not None and not r["lower_bound"]
            and (reading is None or r["reading"] == reading)]
    return sorted(rows, key=lambda r: r["error_compression"])[:n]


# ------------------------------------------------------------ curve shape
#: the readings of "void ratio of the sub-sample" (see triclast.reporters.VoidRatioReadings)
SHAPE_READINGS = ("fixed", "moving", "whole")
SHAPE_M = (1.0, 2.0, 3.0, 5.0)
SHAPE_A = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0)
#: the yield rule the shape study measures from (5 % of the initial triangles broken: triclast.measures.yield_point)
YIELD_SHARE = 5
#: thresholds of :func:`shape_verdict`
STEEP_EARLY = 2 / 3
MIN_FALL = 0.02
NO_FALL = 0.01


def shape_tasks(base: Scene, seeds: Sequence[int], ms: Sequence[float] = SHAPE_M, as_: Sequence[float] = SHAPE_A,
                target: int = TARGET_TRIANGLES, max_passes: int = 5000) -> list[Task]:
    """The curve-shape grid: every (m, a) with every seed, to *target* triangles, recording the readings and the flow.

    Parameters
    ----------
    base : triclast.scene.Scene
        The scene every task starts from.
    seeds : sequence of int
        The seeds.
    ms, as_ : sequence of float
        The Weibull moduli and size exponents (default the study's grid).
    target : int
        The triangle count a task compresses to.
    max_passes : int
        The pass cap.

    Returns
    -------
    list of triclast.ensemble.tasks.Task
        One a (m, a, seed), each recording the ``readings`` and ``flow`` extras.

    Raises
    ------
    triclast.errors.SceneError
        No m or no a.

    Examples
    --------
    >>> ts = shape_tasks(Scene(nx=3, ny=3), [1, 2], [3.0], [1.0])
    >>> [t.name for t in ts], ts[0].extras
    (['m3_a1_seed0001', 'm3_a1_seed0002'], ('readings', 'flow'))
    """
    if not ms or not as_:
        raise SceneError("the shape study needs at least one m and one a")
    sc = base.replace(fracture=True, max_triangles=target, passes=max_passes, max_stress=None)
    return ens.make_tasks(sc, seeds, [("m", list(ms)), ("a", list(as_))], extras=("readings", "flow"))


def flow_totals(flow: Sequence[Mapping[str, Any]], s_first: float | None = None, s_end: float | None = None) -> dict[str, float]:
    """Sums of a run's flow rows (areas in d0^2), over the run and over the first half of its log-stress range.

    Parameters
    ----------
    flow : sequence of mapping
        flow.csv's rows (:class:`triclast.reporters.BoundaryFlow`).
    s_first, s_end : float or None
        The log-stress range; None: the first and the last row's stress.

    Returns
    -------
    dict of str to float
        Each flow's total, ``in_top``, ``out_bottom``, and both over the range's first half.

    Examples
    --------
    >>> rows = [{"stress": 1.0, "in_top_whole": 0.0, "in_top_fragments": 0.5, "out_bottom_whole": 1.0,
    ...          "out_bottom_fragments": 0.25}, {"stress": 100.0, "in_top_whole": 0.0, "in_top_fragments": 0.5,
    ...          "out_bottom_whole": 0.0, "out_bottom_fragments": 0.25}]
    >>> t = flow_totals(rows); t["in_top"], t["out_bottom"], t["out_bottom_first_half"]
    (1.0, 1.5, 1.25)
    """
    keys = ("in_top_whole", "in_top_fragments", "out_bottom_whole", "out_bottom_fragments")
    out = {k: math.fsum(r[k] for r in flow) for k in keys}
    out["in_top"] = out["in_top_whole"] + out["in_top_fragments"]
    out["out_bottom"] = out["out_bottom_whole"] + out["out_bottom_fragments"]
    if flow:
        s_first = flow[0]["stress"] if s_first is None else s_first
        s_end = flow[-1]["stress"] if s_end is None else s_end
        mid = math.sqrt(s_first * s_end)
        first = [r for r in flow if r["stress"] <= mid]
        out["in_top_first_half"] = math.fsum(r["in_top_whole"] + r["in_top_fragments"] for r in first)
        out["out_bottom_first_half"] = math.fsum(r["out_bottom_whole"] + r["out_bottom_fragments"] for r in first)
    else:
        out["in_top_first_half"] = out["out_bottom_first_half"] = 0.0
    return out


def analyse_shape(root: PathArg, tasks: Sequence[Task], rows: Sequence[Mapping[str, Any]]) -> list[Row]:
    """Per complete task and reading: e0, e_end, the total fall, fall1, fall2, early; and the run's flow totals.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder.
    tasks : sequence of Task
        Its tasks (:func:`shape_tasks`).
    rows : sequence of mapping
        Their rows, in the same order.

    Returns
    -------
    list of Row
        One a complete task and reading of :data:`SHAPE_READINGS`: the
        curve's shape, from the first pass and from the yield (5 % broken),
        with the flow totals on the ``fixed`` reading's row.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d), shape=True)
    ...     runs = analyse_shape(d, tasks, rows)
    >>> [(r["seed"], r["reading"]) for r in runs][:3], "in_top" in runs[0], "in_top" in runs[1]
    ([(1, 'fixed'), (1, 'moving'), (1, 'whole')], True, False)
    """
    runs: list[Row] = []
    for t, row in zip(tasks, rows):
        if row.get("status") != "complete":
            continue
        hist = ens.read_task_csv(root, t.name, "history")
        readings = ens.read_task_csv(root, t.name, "readings")
        flow = ens.read_task_csv(root, t.name, "flow")
        if not hist or not readings:
            continue
        p = dict(t.params)
        s_first = hist[0]["stress"]
        fl = flow_totals(flow, s_first, readings[-1]["stress"] if len(readings) > 1 else None)
        from fractions import Fraction

        from triclast.measures import yield_point

        y5 = yield_point(hist, Fraction(YIELD_SHARE, 100))
        for k in SHAPE_READINGS:
            e0 = readings[0][k]
            pts = [{"stress": r["stress"], "void_ratio": r[k]} for r in readings[1:] if r[k] is not None]
            sh = curve_shape(e0, s_first, pts)
            fy = shape_from(e0, y5["stress"], pts) if y5 is not None and e0 is not None else None
            run: Row = {"task": t.name, "m": p["m"], "a": p["a"], "seed": t.seed, "reading": k, "e0": e0,
                   "fall": (e0 - sh["e_end"]) if sh["e_end"] is not None else None,
                   "top_end": readings[-1]["top"], "triangles": row["triangles"], "passes": row["passes"], **sh,
                   "stress_yield": y5["stress"] if y5 else None, "early_yield": fy["early"] if fy else None,
                   "fall_yield": fy["fall"] if fy else None, "decades_yield": fy["decades"] if fy else None}
            if k == "fixed":
                run.update(fl)
            runs.append(run)
    return runs


def shape_verdict(early_median: float | None, fall_median: float | None, early_over_half: float) -> str:
    """The verdict of a cell from the medians over its seeds and the share of seeds whose ``early`` exceeds 1/2.

    - ``steep, then level``: median early >= 2/3, median fall >= 0.02 and
      at least 3/4 of the seeds with early > 1/2;
    - ``no compression``: ``|median fall| < 0.01``;
    - ``dilates``: median fall <= -0.01 (e grows);
    - ``steepening``: median early < 1/3 (the fall comes late);
    - ``about straight``: the rest (a fall spread over the log-stress range).

    Parameters
    ----------
    early_median : float or None
        The median of the seeds' ``early``.
    fall_median : float or None
        The median of their total fall of e.
    early_over_half : float
        The share of the seeds whose ``early`` exceeds 1/2.

    Returns
    -------
    str
        One of the five verdicts above.

    Examples
    --------
    >>> shape_verdict(0.8, 0.05, 1.0), shape_verdict(0.8, 0.005, 1.0), shape_verdict(0.2, 0.05, 0.0)
    ('steep, then level', 'no compression', 'steepening')
    >>> shape_verdict(0.55, 0.05, 0.6)
    'about straight'
    """
    if fall_median is None or abs(fall_median) < NO_FALL:
        return "no compression"
    if fall_median < 0:
        return "dilates"
    if early_median is not None and early_median >= STEEP_EARLY and fall_median >= MIN_FALL and early_over_half >= 0.75:
        return "steep, then level"
    if early_median is not None and early_median < 1 / 3:
        return "steepening"
    return "about straight"


def summarise_shape(runs: Sequence[Mapping[str, Any]]) -> list[Row]:
    """One row per (m, a, reading): medians and 5-95 % of the fall and of early over the seeds, the verdict.

    Parameters
    ----------
    runs : sequence of mapping
        :func:`analyse_shape`'s rows.

    Returns
    -------
    list of Row
        One a (m, a, reading), with :func:`shape_verdict`'s ``verdict`` from
        the first pass and ``verdict_yield`` from the yield.

    Examples
    --------
    >>> runs = [{"m": 3.0, "a": 1.0, "reading": "fixed", "seed": s, "e0": 0.3, "fall": fall, "fall1": fall * 0.8,
    ...          "fall2": fall * 0.2, "early": 0.8, "decades": 2.0, "passes": 50} for s, fall in ((1, 0.05), (2, 0.07))]
    >>> row, = summarise_shape(runs)
    >>> row["seeds"], round(row["fall_median"], 6), row["verdict"], row["verdict_yield"]
    (2, 0.06, 'steep, then level', 'no compression')
    """
    table: list[Row] = []
    for m, a, k in sorted({(r["m"], r["a"], r["reading"]) for r in runs}, key=lambda x: (x[0], x[1], SHAPE_READINGS.index(x[2]))):
        group = [r for r in runs if (r["m"], r["a"], r["reading"]) == (m, a, k)]
        falls = [r["fall"] for r in group if r["fall"] is not None]
        early = [r["early"] for r in group if r["early"] is not None]
        over = sum(1 for v in early if v > 0.5) / len(group) if group else 0.0
        row: Row = {"m": m, "a": a, "reading": k, "seeds": len(group),
               "e0_median": _median([r["e0"] for r in group]),
               "fall_median": _median(falls), "fall_p5": _pct(falls, 5), "fall_p95": _pct(falls, 95),
               "fall1_median": _median([r["fall1"] for r in group]), "fall2_median": _median([r["fall2"] for r in group]),
               "early_median": _median(early), "early_p5": _pct(early, 5), "early_p95": _pct(early, 95),
               "early_over_half": over, "decades_median": _median([r["decades"] for r in group]),
               "passes_median": _median([r["passes"] for r in group])}
        for f in ("in_top", "out_bottom", "in_top_fragments", "out_bottom_whole", "out_bottom_fragments", "out_bottom_first_half"):
            vals = [r[f] for r in group if r.get(f) is not None]
            row[f + "_median"] = _median(vals) if vals else None
        row["verdict"] = shape_verdict(row["early_median"], row["fall_median"], over)
        ey = [r["early_yield"] for r in group if r.get("early_yield") is not None]
        fy = [r["fall_yield"] for r in group if r.get("fall_yield") is not None]
        over_y = sum(1 for v in ey if v > 0.5) / len(group) if group else 0.0
        row.update({"early_yield_median": _median(ey), "early_yield_p5": _pct(ey, 5), "early_yield_p95": _pct(ey, 95),
                    "early_yield_over_half": over_y, "fall_yield_median": _median(fy),
                    "decades_yield_median": _median([r.get("decades_yield") for r in group]),
                    "yield_seeds": len(ey)})
        row["verdict_yield"] = shape_verdict(row["early_yield_median"], row["fall_yield_median"], over_y)
        table.append(row)
    return table


SHAPE_RUN_COLUMNS = ["task", "m", "a", "seed", "reading", "e0", "e_end", "fall", "fall1", "fall2", "early", "decades",
                     "top_end", "triangles", "passes", "in_top_whole", "in_top_fragments", "out_bottom_whole",
                     "out_bottom_fragments", "in_top", "out_bottom", "in_top_first_half", "out_bottom_first_half",
                     "stress_yield", "early_yield", "fall_yield", "decades_yield"]
SHAPE_COLUMNS = ["m", "a", "reading", "seeds", "e0_median", "fall_median", "fall_p5", "fall_p95", "fall1_median",
                 "fall2_median", "early_median", "early_p5", "early_p95", "early_over_half", "decades_median",
                 "passes_median", "in_top_median", "out_bottom_median", "in_top_fragments_median",
                 "out_bottom_whole_median", "out_bottom_fragments_median", "out_bottom_first_half_median", "verdict",
                 "yield_seeds", "early_yield_median", "early_yield_p5", "early_yield_p95", "early_yield_over_half",
                 "fall_yield_median", "decades_yield_median", "verdict_yield"]


def write_shape_tables(root: PathArg, runs: Sequence[Mapping[str, Any]], table: Sequence[Mapping[str, Any]]) -> Path:
    """shape_runs.csv (one row per run and reading) and shape.csv (one per m, a, reading).

    Parameters
    ----------
    root : str or pathlib.Path
        The folder.
    runs : sequence of mapping
        :func:`analyse_shape`'s rows.
    table : sequence of mapping
        :func:`summarise_shape`'s rows.

    Returns
    -------
    pathlib.Path
        shape.csv.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d), shape=True)
    ...     runs = analyse_shape(d, tasks, rows)
    ...     path = write_shape_tables(d, runs, summarise_shape(runs))
    ...     lines = path.read_text().splitlines()
    >>> path.name, len(lines), lines[1].split(",")[:3]
    ('shape.csv', 4, ['3.0', '1.0', 'fixed'])
    """
    folder = Path(root)
    write_atomic(folder / "shape_runs.csv", csv_text(SHAPE_RUN_COLUMNS, runs))
    write_atomic(folder / "shape.csv", csv_text(SHAPE_COLUMNS, table))
    return folder / "shape.csv"
