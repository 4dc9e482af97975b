"""Ensembles: many independent runs (seeds x parameters), on local processes or Dask.

A :class:`Task` is one scene with one seed and one choice of parameters;
:func:`run_task` is a pure function of it: it writes the task's result
folder (``tasks/<name>/``) and returns the task's summary row.  Nothing
in a result depends on which process, machine or executor ran it (only
the ``seconds`` column, the run time, does), so an ensemble gives the same
combined table on one core, on a laptop's processes and on a Dask cluster.

:func:`run_ensemble` runs a list of tasks with an executor
(:class:`SerialExecutor`, :class:`LocalExecutor` (``concurrent.futures``
processes) or :class:`DaskExecutor` (``dask.distributed``)), skips every
task whose folder is already complete (resuming an interrupted ensemble),
reports failed tasks without stopping the others, and writes the combined
table ``ensemble.csv``.

Layout of an ensemble folder::

    DIR/ensemble.json          status running/complete/interrupted/failed, the grid, the failures
    DIR/ensemble.csv           one row per task, in grid order (see COLUMNS)
    DIR/tasks/<name>/          one RunFolder per task: run.json, scene.json,
                               summary.json, state.json, curve.csv, history.csv, grading.csv,
                               curves.json (the golden-set layout: ``triclast check --ensemble``
                               compares DIR/tasks with another engine's run folders)

Examples
--------
>>> from triclast.scene import Scene
>>> base = Scene(nx=3, ny=3, iterations=5, fracture=False)
>>> tasks = make_tasks(base, parse_seeds("0:2"), [parse_param("iterations=5,8")])
>>> [t.name for t in tasks]
['iterations5_seed0000', 'iterations5_seed0001', 'iterations8_seed0000', 'iterations8_seed0001']
>>> tasks[3].params, tasks[3].scene().iterations, tasks[3].scene().seed
((('iterations', 8),), 8, 1)
"""

from __future__ import annotations

import csv
import functools
import hashlib
import io
import json
import math
import os
import sys
import time
import traceback
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from triclast.errors import SceneError
from triclast.io import save_state, state_hash, write_atomic, write_json
from triclast.output import RunFolder, read_status
from triclast.scene import Scene

__all__ = [
    "Task",
    "COLUMNS",
    "parse_seeds",
    "parse_param",
    "make_tasks",
    "run_task",
    "run_ensemble",
    "EnsembleResult",
    "SerialExecutor",
    "LocalExecutor",
    "DaskExecutor",
    "make_executor",
    "grading",
    "fractal_dimension",
    "read_table",
    "read_task_csv",
    "band",
    "default_jobs",
]

#: the measures of a task's row, in table order (parameter columns come after ``seed``)
COLUMNS = (
    "task",
    "seed",
    "status",
    "iterations",
    "triangles_initial",
    "void_ratio_initial",
    "triangles",
    "passes",
    "levels",
    "stress",
    "stop",
    "void_ratio",
    "fractal_dimension",
    "generations",
    "sha256",
    "seconds",
    "error",
)

# the scene fields a --param may vary, with the type of their values
_PARAM_TYPES = {
    "nx": int,
    "ny": int,
    "pattern": str,
    "iterations": int,
    "removal": bool,
    "falling": bool,
    "replenishment": bool,
    "fracture": bool,
    "m": float,
    "a": float,
    "s0": float,
    "eps": str,
    "passes": int,
    "max_stress": float,
    "max_triangles": int,
    "layers": int,
    "slices": int,
}


# ------------------------------------------------------------------ the grid
def parse_seeds(text):
    """Seeds from ``START:STOP[:STEP]`` (STOP excluded, as in Python), ``N`` or ``A,B,C``.

    >>> parse_seeds("0:4"), parse_seeds("7"), parse_seeds("3,1,2"), parse_seeds("0:10:4")
    ([0, 1, 2, 3], [7], [3, 1, 2], [0, 4, 8])
    >>> parse_seeds("4:2")
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --seeds 4:2 is empty (START:STOP excludes STOP)
    """
    s = str(text).strip()
    try:
        if ":" in s:
            parts = [int(p, 10) for p in s.split(":")]
            if len(parts) not in (2, 3) or (len(parts) == 3 and parts[2] <= 0):
                raise ValueError
            seeds = list(range(*parts))
        else:
            seeds = [int(p, 10) for p in s.split(",")]
    except ValueError:
        raise SceneError(f"--seeds must be START:STOP[:STEP], N or A,B,C with non-negative integers, got {text!r}") from None
    if not seeds:
        raise SceneError(f"--seeds {text} is empty (START:STOP excludes STOP)")
    if min(seeds) < 0:
        raise SceneError(f"--seeds must be non-negative, got {text!r}")
    if len(set(seeds)) != len(seeds):
        raise SceneError(f"--seeds {text} names a seed twice")
    return seeds


def _cast(key, kind, text):
    t = text.strip()
    try:
        if kind is bool:
            if t.lower() in ("true", "1", "yes", "on"):
                return True
            if t.lower() in ("false", "0", "no", "off"):
                return False
            raise ValueError
        if kind is int:
            return int(t, 10)
        if kind is float:
            return float(t)
        return t
    except ValueError:
        raise SceneError(f"--param {key}: {text!r} is not a valid {kind.__name__}") from None


def parse_param(text):
    """``KEY=V1,V2,...`` -> (key, [values]); KEY is a scene field (m, a, s0, iterations, ...).

    >>> parse_param("m=1,2.5,3"), parse_param("fracture=false")
    (('m', [1.0, 2.5, 3.0]), ('fracture', [False]))
    >>> parse_param("seed=1")
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --param seed: not a parameter that can vary (use --seeds for seeds); known: a, eps, falling, fracture, iterations, layers, m, max_stress, max_triangles, nx, ny, passes, pattern, removal, replenishment, s0, slices
    """
    if "=" not in text:
        raise SceneError(f"--param must be KEY=V1,V2,..., got {text!r}")
    key, _, vals = text.partition("=")
    key = key.strip()
    if key not in _PARAM_TYPES:
        hint = " (use --seeds for seeds)" if key == "seed" else ""
        raise SceneError(f"--param {key}: not a parameter that can vary{hint}; known: {', '.join(sorted(_PARAM_TYPES))}")
    values = [_cast(key, _PARAM_TYPES[key], v) for v in vals.split(",") if v.strip()]
    if not values:
        raise SceneError(f"--param {key}: no values")
    if len(set(map(repr, values))) != len(values):
        raise SceneError(f"--param {key}: a value appears twice")
    return key, values


def _fmt_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        r = repr(v)
        return r[:-2] if r.endswith(".0") else r
    return str(v).replace("/", "over").replace("\\", "bs")


@dataclass(frozen=True)
class Task:
    """One run of an ensemble: a whole scene (seed and parameters applied) and its name.

    Attributes
    ----------
    name : str
        The result folder's name, from the parameters and the seed.
    scene_dict : str
        The full scene as canonical JSON (sorted keys); :meth:`scene` rebuilds it.
    seed : int
    params : tuple of (key, value)
        The parameters this task varies, in the grid's order.
    """

    name: str
    scene_dict: str
    seed: int
    params: tuple = ()

    @property
    def key(self):
        """SHA-256 of the scene JSON: two tasks with the same key compute the same thing."""
        return hashlib.sha256(self.scene_dict.encode()).hexdigest()

    def scene(self):
        return Scene.from_dict(json.loads(self.scene_dict))


def make_tasks(base, seeds, params=()):
    """Every combination of *params* (a list of (key, values)) with every seed, as Tasks.

    The order is the grid's: the first parameter varies slowest, the seed
    fastest.  Every scene is validated here, before anything runs.
    """
    keys = [k for k, _ in params]
    if len(set(keys)) != len(keys):
        raise SceneError("a --param key appears twice")
    combos = [()]
    for key, values in params:
        combos = [c + ((key, v),) for c in combos for v in values]
    tasks = []
    for combo in combos:
        for seed in seeds:
            try:
                sc = base.replace(seed=seed, **dict(combo))
            except SceneError as exc:
                where = ", ".join(f"{k}={_fmt_value(v)}" for k, v in combo)
                raise SceneError(f"{where}: {exc}") from None
            name = "_".join([f"{k}{_fmt_value(v)}" for k, v in combo] + [f"seed{seed:04d}"])
            tasks.append(Task(name, json.dumps(sc.to_dict(), sort_keys=True), seed, combo))
    return tasks


# ------------------------------------------------------------------ measures
def _sub_bounds(state, subsample):
    lo, hi = (Fraction(v) * state.H for v in subsample)
    return lo, hi


def grading(state, subsample=(Fraction(1, 10), Fraction(6, 10))):
    """Triangles by generation, over the sample and the sub-sample (centroid in [lo H, hi H)).

    Returns
    -------
    list of dict
        One row per generation r from 0 to the deepest present: ``generation``,
        ``size`` (the leg 2**(-r/2)), ``count``, ``count_subsample`` and
        ``percent_finer`` (of the sub-sample's triangles, by number, the
        share of size <= this size: the paper's figure 10).

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(2, 10)
    >>> g = grading(st)
    >>> len(g), g[0]["count"], g[0]["count_subsample"], g[0]["percent_finer"]
    (1, 40, 20, 100.0)
    """
    lo, hi = _sub_bounds(state, subsample)
    one = state.one
    lo3, hi3 = 3 * lo * one, 3 * hi * one
    counts, sub = {}, {}
    for t in state:
        r = t.r
        counts[r] = counts.get(r, 0) + 1
        cy = t.c[1] + t.c[3] + t.c[5]  # 3 x centroid height, exact at the state's scale
        if lo3 <= cy < hi3:
            sub[r] = sub.get(r, 0) + 1
    if not counts:
        return []
    total = sum(sub.values())
    rows, finer = [], total
    for r in range(max(counts) + 1):
        rows.append({
            "generation": r,
            "size": 2.0 ** (-r / 2),
            "count": counts.get(r, 0),
            "count_subsample": sub.get(r, 0),
            "percent_finer": 100.0 * finer / total if total else None,
        })
        finer -= sub.get(r, 0)
    return rows


def fractal_dimension(state, subsample=(Fraction(1, 10), Fraction(6, 10))):
    """The sub-sample's fractal dimension from :func:`triclast.measures.fractal_dimension`, if available.

    None when this triclast's measures have no fractal dimension, or when
    the fit has too few sizes to stand on.
    """
    from triclast import measures

    fd = getattr(measures, "fractal_dimension", None)
    gr = getattr(measures, "grading", None)
    if fd is None or gr is None:
        return None
    res = fd(gr(state, measures.subsample(state, *subsample)))
    d = res[0] if isinstance(res, tuple) else res
    return None if d is None else float(d)


def _f(v):
    """A number for a table: exact Fractions as floats, None stays None."""
    if v is None:
        return None
    if isinstance(v, Fraction):
        return float(v)
    return v


def _frac_text(v):
    return None if v is None else f"{v.numerator}/{v.denominator}"


def _csv_text(header, rows):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow(["" if r.get(h) is None else _cell(r.get(h)) for h in header])
    return buf.getvalue()


def _cell(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, Fraction):
        return repr(float(v))
    return str(v)


# --------------------------------------------------------------- one task
def _compute(task):
    """Run the task's scene; returns (state, stream, summary dict, curve rows, history rows)."""
    from triclast import measures

    scene = task.scene()
    t0 = time.perf_counter()
    sim = scene.build_simulation()
    sim.initialise(scene.iterations)
    st = sim.state
    sub = measures.subsample(st, *scene.subsample)
    e0 = measures.void_ratio(st, sub)
    row = {
        "iterations": sim.iteration,
        "triangles_initial": len(st),
        "void_ratio_initial": e0,
    }
    curve, history = [], []
    fr = None
    if scene.fracture:
        fr = sim.effect("fracture")
        if fr is None:
            raise SceneError("the scene switches fracture on but this triclast has no fracture effect")
        row["stop"] = sim.compress()
        history = [dict(h) for h in fr.history]
        curve = [dict(p) for p in fr.curve]
        row["passes"] = fr.passes
        row["levels"] = fr.level
        row["stress"] = history[-1]["stress"] if history else None
    e = measures.void_ratio(st, sub)
    grades = grading(st, scene.subsample)
    row.update({
        "triangles": len(st),
        "void_ratio": e,
        "fractal_dimension": fractal_dimension(st, scene.subsample),
        "generations": max((t.r for t in st), default=None),
        "sha256": state_hash(st),
    })
    row["seconds"] = round(time.perf_counter() - t0, 3)
    return sim, row, curve, history, grades


def _row_base(task):
    row = {"task": task.name, "seed": task.seed}
    for k, v in task.params:
        row[_param_column(k)] = v
    return row


def _param_column(key):
    return f"param_{key}" if key in COLUMNS else key


def run_task(task, root):
    """Run one task into ``root/tasks/<name>/`` and return its summary row (a dict).

    Never raises for a failure of the task itself: the row then has
    ``status = "failed"`` and ``error`` (the folder's run.json says the
    same).  Only an interrupt (Ctrl-C) propagates.
    """
    folder = Path(root) / "tasks" / task.name
    row = _row_base(task)
    try:
        with RunFolder(folder, force=True, command="ensemble task", info={"task": task.name, "key": task.key}) as rf:
            write_atomic(rf.file("scene.json"), json.dumps(json.loads(task.scene_dict), indent=1) + "\n")
            sim, meas, curve, history, grades = _compute(task)
            row.update(meas)
            row["status"] = "complete"
            save_state(rf.file("state.json"), sim.state, sim.stream)
            write_atomic(rf.file("curve.csv"), _csv_text(
                ["level", "pass", "stress", "void_ratio", "triangles", "fractures", "passes"], curve))
            write_atomic(rf.file("history.csv"), _csv_text(
                ["pass", "level", "stress", "n", "fractures", "triangles", "level_complete"], history))
            write_atomic(rf.file("grading.csv"), _csv_text(
                ["generation", "size", "count", "count_subsample", "percent_finer"], grades))
            write_json(rf.file("curves.json"), _curves_json(row, curve, history, grades))
            exact = dict(row)
            exact["void_ratio_initial"] = _frac_text(row["void_ratio_initial"])
            exact["void_ratio"] = _frac_text(row["void_ratio"])
            write_json(rf.file("summary.json"), {"key": task.key, "row": _json_row(row), "exact": _json_row(exact)})
    except Exception as exc:  # a failed task is a row, not the end of the ensemble
        row["status"] = "failed"
        row["error"] = f"{type(exc).__name__}: {exc}"
        row["traceback"] = traceback.format_exc()
    return _json_row(row)


def _curves_json(row, curve, history, grades):
    """The curves in the layout of a golden set's curves.json, for ``triclast check --ensemble``."""
    pts = []
    for p in curve:
        q = {k: v for k, v in p.items() if k != "by_generation"}
        q["void_ratio"] = _frac_text(p.get("void_ratio")) if isinstance(p.get("void_ratio"), Fraction) else None
        q["by_generation"] = {str(r): n for r, n in p.get("by_generation", {}).items()}
        pts.append(q)
    return {
        "initialisation": [{"iteration": row["iterations"], "triangles": row["triangles_initial"],
                            "void_ratio": _frac_text(row["void_ratio_initial"])}],
        "passes": history,
        "compression": pts,
        "grading": {str(g["generation"]): g["count"] for g in grades if g["count"]},
    }


def _json_row(row):
    out = {}
    for k, v in row.items():
        if isinstance(v, Fraction):
            v = float(v)
        if isinstance(v, float) and not math.isfinite(v):
            v = None
        out[k] = v
    return out


def completed_row(task, root):
    """The row of a task whose folder is complete and holds this very task; else None."""
    folder = Path(root) / "tasks" / task.name
    if read_status(folder) != "complete":
        return None
    try:
        summary = json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    if summary.get("key") != task.key:
        raise SceneError(
            f"{folder} holds a different task (another scene or parameters); use another --out, or --force to rerun it"
        )
    return summary["row"]


# ---------------------------------------------------------------- executors
def default_jobs():
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


class SerialExecutor:
    """Run the tasks one after the other in this process (``--jobs 1``)."""

    workers = 1

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def run(self, fn, tasks):
        """Yield (task, row) as each finishes, or (task, exception) when the machinery failed."""
        for t in tasks:
            yield t, fn(t)


class LocalExecutor:
    """Local processes (``concurrent.futures.ProcessPoolExecutor``), ``jobs`` at a time.

    Workers are forked from a clean server process that already imported
    triclast (the ``forkserver`` start method on POSIX), so they start fast
    and never inherit this process's threads (the progress bar has one).
    """

    def __init__(self, jobs=None):
        self.workers = jobs or default_jobs()
        self.pool = None

    def __enter__(self):
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        methods = multiprocessing.get_all_start_methods()
        ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
        if ctx.get_start_method() == "forkserver":
            # imported once in the server instead of once per worker
            ctx.set_forkserver_preload(["triclast.ensemble", "triclast.effects", "triclast.measures", "matplotlib"])
        self.pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx)
        return self

    def __exit__(self, etype, exc, tb):
        if etype is None:
            self.pool.shutdown(wait=True)
            return False
        # Ctrl-C, SIGTERM or an error: stop now, not after the queued tasks; the folders
        # of the tasks cut short say "running" and are rerun by the next call.  The pool
        # cancels its queued futures itself (cancelling them here races its manager
        # thread, which then fails on a cancelled future: CPython's InvalidStateError),
        # and only then are the running workers terminated.
        processes = list((getattr(self.pool, "_processes", None) or {}).values())
        self.pool.shutdown(wait=False, cancel_futures=True)
        for p in processes:
            p.terminate()
        for p in processes:
            p.join(timeout=10)
        return False

    def run(self, fn, tasks):
        from concurrent.futures import as_completed

        futures = {self.pool.submit(fn, t): t for t in tasks}
        for fut in as_completed(futures):
            t = futures[fut]
            try:
                yield t, fut.result()
            except Exception as exc:  # a worker died (BrokenProcessPool) or could not unpickle
                yield t, exc


class DaskExecutor:
    """``dask.distributed``: a scheduler at *address*, or ``"local"`` / ``"local:N"`` for a LocalCluster.

    The workers must import the same triclast and see the output folder at
    the same path (a shared file system), since each task writes its own
    result folder.
    """

    def __init__(self, address, jobs=None):
        self.address = address
        self.jobs = jobs
        self.client = None
        self.cluster = None
        self.workers = None

    def __enter__(self):
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise SceneError("--scheduler needs dask.distributed: pip install 'triclast[dask]'") from None
        addr = str(self.address)
        if addr == "local" or addr.startswith("local:"):
            import logging

            n = int(addr.split(":", 1)[1]) if ":" in addr else (self.jobs or default_jobs())
            self.cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(addr, timeout="20s")
            except (OSError, TimeoutError) as exc:
                raise SceneError(f"cannot reach the Dask scheduler at {addr}: {exc}") from None
        info = self.client.scheduler_info()
        self.workers = max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))
        return self

    def __exit__(self, *exc):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        return False

    def run(self, fn, tasks):
        from dask.distributed import as_completed

        futures = {}
        for t in tasks:
            futures[self.client.submit(fn, t, pure=False, key=f"triclast-{t.name}-{t.key[:12]}-{time.time_ns()}")] = t
        for fut in as_completed(list(futures)):
            t = futures[fut]
            try:
                yield t, fut.result()
            except Exception as exc:  # KilledWorker, lost scheduler, ...
                yield t, exc
            finally:
                fut.release()


def make_executor(jobs=None, scheduler=None):
    """Dask when *scheduler* is given, else local processes (serial for one job)."""
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise SceneError(f"--jobs must be a positive integer, got {jobs!r}")
    if scheduler:
        return DaskExecutor(scheduler, jobs)
    jobs = jobs or default_jobs()
    return SerialExecutor() if jobs == 1 else LocalExecutor(jobs)


# ----------------------------------------------------------------- progress
class _Progress:
    """One bar for the ensemble: done, failed, running (on a terminal only)."""

    def __init__(self, total, workers, skipped, enabled=True, desc="ensemble"):
        self.total, self.workers = total, workers
        self.done = skipped
        self.failed = 0
        self.bar = None
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=skipped, desc=desc, unit="task", dynamic_ncols=True)
            self._post()

    def _post(self):
        running = min(self.workers, self.total - self.done - self.failed)
        self.bar.set_postfix_str(f"done {self.done}, failed {self.failed}, running {running}", refresh=False)

    def update(self, ok, message=None):
        if ok:
            self.done += 1
        else:
            self.failed += 1
        if self.bar is not None:
            self._post()
            self.bar.update(1)
            if message:
                self.bar.write(message, file=sys.stderr)
        elif message:
            print(message, file=sys.stderr)

    def close(self):
        if self.bar is not None:
            self.bar.close()


# --------------------------------------------------------------- ensemble
@dataclass
class EnsembleResult:
    """What an ensemble run produced.

    Attributes
    ----------
    rows : list of dict
        One per task, in grid order.
    ran, skipped : int
        Tasks computed now, and tasks found complete and not rerun.
    failed : list of (task name, error)
    table : Path
        The combined CSV table.
    """

    rows: list
    ran: int
    skipped: int
    failed: list
    table: Path
    seconds: float = 0.0


def table_columns(tasks):
    cols = ["task", "seed"] + [_param_column(k) for k, _ in (tasks[0].params if tasks else ())]
    return cols + [c for c in COLUMNS if c not in ("task", "seed")]


def run_ensemble(tasks, out, executor=None, *, force=False, progress=True, fn=None, info=None):
    """Run *tasks* into the folder *out*; returns an :class:`EnsembleResult`.

    Parameters
    ----------
    tasks : list of Task
    out : path-like
        The ensemble folder (created).  A folder of an earlier run is
        resumed: complete tasks are not rerun.
    executor : SerialExecutor, LocalExecutor or DaskExecutor, optional
        Default: local processes on every core.
    force : bool
        Rerun complete tasks too.
    progress : bool
        A progress bar on a terminal.
    fn : callable, optional
        The task function ``fn(task) -> row`` (default :func:`run_task`
        into *out*); it must be picklable for processes and Dask.
    info : dict, optional
        Extra entries for ``ensemble.json`` (the command, the grid).
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise SceneError(f"output path {out} exists and is not a folder")
    if out.is_dir() and any(p.name not in ("ensemble.json", "tasks") for p in out.iterdir()) and not (out / "ensemble.json").exists():
        raise SceneError(f"output folder {out} is not empty and holds no ensemble; choose another --out")
    names = [t.name for t in tasks]
    if len(set(names)) != len(names):
        raise SceneError("two tasks have the same name")
    out.mkdir(parents=True, exist_ok=True)
    executor = executor if executor is not None else make_executor()
    fn = fn if fn is not None else functools.partial(run_task, root=str(out))
    rows = {}
    todo = []
    for t in tasks:
        row = None if force else completed_row(t, out)
        if row is None:
            todo.append(t)
        else:
            rows[t.name] = row
    skipped = len(tasks) - len(todo)
    manifest = {
        "format": "triclast-ensemble",
        "version": 1,
        "tasks": len(tasks),
        "names": names,
        **(info or {}),
    }
    t0 = time.perf_counter()

    def status(s, failed=()):
        write_json(out / "ensemble.json", {"status": s, **manifest, "skipped": skipped,
                                           "seconds": round(time.perf_counter() - t0, 3),
                                           "failed": [{"task": n, "error": e} for n, e in failed]})

    status("running")
    failed = []
    bar = None
    try:
        with executor as ex:
            bar = _Progress(len(tasks), ex.workers, skipped, progress)
            for t, res in ex.run(fn, todo):
                if isinstance(res, BaseException):
                    res = dict(_row_base(t), status="failed", error=f"{type(res).__name__}: {res}")
                rows[t.name] = res
                ok = res.get("status") == "complete"
                if not ok:
                    failed.append((t.name, res.get("error")))
                bar.update(ok, None if ok else f"task {t.name} failed: {res.get('error')}")
    except KeyboardInterrupt:
        status("interrupted", failed)
        raise
    except BaseException:
        status("failed", failed)
        raise
    finally:
        if bar is not None:
            bar.close()
    ordered = [rows[n] for n in names]
    table = out / "ensemble.csv"
    write_atomic(table, _csv_text(table_columns(tasks), ordered))
    status("complete", failed)
    return EnsembleResult(ordered, len(todo), skipped, failed, table, round(time.perf_counter() - t0, 3))


# ------------------------------------------------------------------ reading
def read_table(path):
    """The combined table as a list of dicts of strings (``csv.DictReader``)."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def read_task_csv(root, name, which):
    """A task's ``curve``, ``history`` or ``grading`` table as dicts of floats (None for empty cells)."""
    path = Path(root) / "tasks" / name / f"{which}.csv"
    out = []
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            out.append({k: _num(v) for k, v in r.items()})
    return out


def _num(v):
    if v == "":
        return None
    if v in ("true", "false"):
        return v == "true"
    try:
        return int(v)
    except ValueError:
        return float(v)


def band(curves, grid, lo=5, hi=95):
    """Median and (lo, hi) percentiles over curves at the points of *grid*.

    Each curve is (xs, ys) with xs ascending: a step function that holds
    y from each x to the next one, undefined before its first x and after
    its last.  Points where fewer than half of the curves are defined are
    NaN (a band of a few survivors would mislead).

    >>> import numpy as np
    >>> med, a, b = band([([1, 2], [10, 20]), ([1, 3], [30, 40])], np.array([1.0, 2.5]))
    >>> med.tolist(), a.tolist()[0], b.tolist()[1]   # at 2.5 only the second curve is defined
    ([20.0, 30.0], 11.0, 30.0)
    """
    import numpy as np

    grid = np.asarray(grid, dtype=float)
    vals = np.full((len(curves), len(grid)), np.nan)
    for i, (xs, ys) in enumerate(curves):
        xs = np.asarray(xs, dtype=float)
        ys = np.asarray(ys, dtype=float)
        if len(xs) == 0:
            continue
        k = np.searchsorted(xs, grid, side="right") - 1
        ok = (k >= 0) & (grid <= xs[-1])
        vals[i, ok] = ys[k[ok]]
    enough = np.sum(~np.isnan(vals), axis=0) * 2 >= max(1, len(curves))
    med = np.full(len(grid), np.nan)
    plo, phi = med.copy(), med.copy()
    if enough.any():
        sub = vals[:, enough]
        med[enough] = np.nanmedian(sub, axis=0)
        plo[enough] = np.nanpercentile(sub, lo, axis=0)
        phi[enough] = np.nanpercentile(sub, hi, axis=0)
    return med, plo, phi
