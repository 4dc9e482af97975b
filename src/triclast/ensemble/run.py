"""Running an ensemble: one task into its folder, many with an executor, the combined table."""

from __future__ import annotations

import csv
import functools
import io
import json
import math
import os
import sys
import tempfile
import time
import traceback
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeAlias

import numpy as np
import numpy.typing as npt

from triclast.ensemble.executors import Executor, TaskFunction, make_executor
from triclast.ensemble.tasks import EXTRAS, Row, Task
from triclast.errors import SceneError
from triclast.io import make_folder, save_state, state_hash, write_atomic, write_json
from triclast.progress import Lines, bar_for
from triclast.runfolder import RunFolder, output_path, read_status

if TYPE_CHECKING:
    from tqdm import tqdm

    from triclast.reporters import (
        BoundaryFlow,
        GradingHistory,
        LoadShares,
        Settlement,
        SubsampleFractures,
        VoidRatioReadings,
    )
    from triclast.scene import Scene
    from triclast.simulation import Simulation

    #: a reporter of one of the extra measures (:data:`EXTRAS`)
    ExtraReporter: TypeAlias = VoidRatioReadings | BoundaryFlow | GradingHistory | Settlement | SubsampleFractures | LoadShares

#: a place in the file system, as the functions here take it
PathArg: TypeAlias = str | Path

__all__ = [
    "COLUMNS",
    "EXTRAS",
    "run_task",
    "run_task_files",
    "receive_task_files",
    "run_ensemble",
    "EnsembleResult",
    "completed_row",
    "table_columns",
    "read_table",
    "read_task_csv",
    "band",
    "defined",
    "csv_text",
    "PathArg",
]


def _example_tasks(seeds: Sequence[int] = (1, 2)) -> list[Task]:
    """The examples' tasks: a 2 x 2 sample, 2 iterations and 2 passes, at each of *seeds*."""
    from triclast.ensemble.tasks import make_tasks
    from triclast.scene import Scene

    return make_tasks(Scene(nx=2, ny=2, iterations=2, passes=2), list(seeds))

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


def _extra_reporters(task: Task, scene: Scene) -> dict[str, ExtraReporter]:
    from triclast import reporters as rp

    def make(x: str) -> ExtraReporter:
        if x == "settlement":
            return rp.Settlement()
        if x == "fractures":
            return rp.SubsampleFractures(scene.subsample)
        if x == "loads":
            return rp.LoadShares()
        kinds: dict[str, type[VoidRatioReadings | BoundaryFlow | GradingHistory]] = {
            "readings": rp.VoidRatioReadings, "flow": rp.BoundaryFlow, "grading": rp.GradingHistory}
        return kinds[x](scene.subsample)

    # the settlement before the readings, which reuse its surface height of the same state
    return {x: make(x) for x in sorted(task.extras, key=lambda x: x != "settlement")}


def _f(v: Fraction | float | None) -> float | None:
    """A number for a table: exact Fractions as floats, None stays None."""
    if v is None:
        return None
    if isinstance(v, Fraction):
        return float(v)
    return v


def _frac_text(v: Fraction | None) -> str | None:
    return None if v is None else f"{v.numerator}/{v.denominator}"


def csv_text(header: Sequence[str], rows: Iterable[Mapping[str, Any]]) -> str:
    """CSV text of dict rows under *header* (None as an empty cell, floats that round-trip).

    Parameters
    ----------
    header : sequence of str
        The columns.
    rows : iterable of mapping
        The rows; a column a row lacks is an empty cell.

    Returns
    -------
    str
        The CSV, one line a row; booleans as ``true``/``false``, floats and Fractions by ``repr`` of the float.

    Examples
    --------
    >>> print(csv_text(["level", "stress", "done"], [{"level": 1, "stress": 0.1, "done": True}, {"level": 2}]), end="")
    level,stress,done
    1,0.1,true
    2,,
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow(["" if r.get(h) is None else _cell(r.get(h)) for h in header])
    return buf.getvalue()


def _cell(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, Fraction):
        return repr(float(v))
    return str(v)


def _compute(task: Task) -> tuple[Simulation, Row, list[Row], list[Row], list[Row], dict[str, ExtraReporter]]:
    """Run the task's scene; returns (simulation, summary dict, curve rows, history rows, grading rows, {extra: reporter})."""
    from triclast import measures

    scene = task.scene()
    t0 = time.perf_counter()
    extra = _extra_reporters(task, scene)
    sim = scene.build_simulation(reporters=list(extra.values()))
    sim.initialise(scene.iterations)
    st = sim.state
    sub = measures.subsample(st, *scene.subsample)
    e0 = measures.void_ratio(st, sub)
    row: Row = {
        "iterations": sim.iteration,
        "triangles_initial": len(st),
        "void_ratio_initial": e0,
    }
    curve: list[Row] = []
    history: list[Row] = []
    fr = None
    if scene.fracture:
        fr = sim.effect("fracture")
        assert fr is not None  # a scene with fracture on builds the effect
        row["stop"] = sim.compress()
        history = [dict(h) for h in fr.history]
        curve = [dict(p) for p in fr.curve]
        row["passes"] = fr.passes
        row["levels"] = fr.level
        row["stress"] = history[-1]["stress"] if history else None
    e = measures.void_ratio(st, sub)
    rows = measures.grading(st, sub)
    grades = [{"generation": g.generation, "size": g.size, "count": g.count_sample, "count_subsample": g.count,
               "percent_finer": g.percent_finer} for g in rows]
    row.update({
        "triangles": len(st),
        "void_ratio": e,
        "fractal_dimension": measures.fractal_dimension(rows)[0],
        "generations": max((t.r for t in st), default=None),
        "sha256": state_hash(st),
    })
    row["seconds"] = round(time.perf_counter() - t0, 3)
    return sim, row, curve, history, grades, extra


def _row_base(task: Task) -> Row:
    row: Row = {"task": task.name, "seed": task.seed}
    for k, v in task.params:
        row[_param_column(k)] = v
    return row


def _param_column(key: str) -> str:
    return f"param_{key}" if key in COLUMNS else key


def run_task(task: Task, root: PathArg) -> Row:
    """Run one task into ``root/tasks/<name>/`` and return its summary row (a dict).

    Never raises for a failure of the task itself: the row then has
    ``status = "failed"`` and ``error`` (the folder's run.json says the
    same).  Only an interrupt (Ctrl-C) propagates.

    Parameters
    ----------
    task : Task
        The task.
    root : str or pathlib.Path
        The ensemble folder.

    Returns
    -------
    Row
        The task's row: :data:`COLUMNS` and its parameters.

    Examples
    --------
    >>> with tempfile.TemporaryDirectory() as d:
    ...     row = run_task(_example_tasks()[0], d)
    ...     files = sorted(p.name for p in (Path(d) / "tasks" / "seed0001").iterdir())
    >>> row["status"], row["passes"], files[:4]
    ('complete', 2, ['curve.csv', 'curves.json', 'grading.csv', 'history.csv'])
    """
    folder = Path(root) / "tasks" / task.name
    row = _row_base(task)
    try:
        with RunFolder(folder, force=True, command="ensemble task", info={"task": task.name, "key": task.key}) as rf:
            write_atomic(rf.file("scene.json"), json.dumps(json.loads(task.scene_dict), indent=1) + "\n")
            sim, meas, curve, history, grades, extra = _compute(task)
            row.update(meas)
            row["status"] = "complete"
            save_state(rf.file("state.json"), sim.state, sim.stream)
            write_atomic(rf.file("curve.csv"), csv_text(
                ["level", "pass", "stress", "void_ratio", "triangles", "fractures", "passes"], curve))
            write_atomic(rf.file("history.csv"), csv_text(
                ["pass", "level", "stress", "n", "fractures", "triangles", "level_complete"], history))
            write_atomic(rf.file("grading.csv"), csv_text(
                ["generation", "size", "count", "count_subsample", "percent_finer"], grades))
            write_json(rf.file("curves.json"), _curves_json(row, curve, history, grades))
            for x, rep in extra.items():
                write_atomic(rf.file(EXTRAS[x]), rep.to_csv())
            exact = dict(row)
            exact["void_ratio_initial"] = _frac_text(row["void_ratio_initial"])
            exact["void_ratio"] = _frac_text(row["void_ratio"])
            write_json(rf.file("summary.json"), {"key": task.key, "row": _json_row(row), "exact": _json_row(exact)})
    except Exception as exc:  # a failed task is a row, not the end of the ensemble
        row["status"] = "failed"
        row["error"] = f"{type(exc).__name__}: {exc}"
        row["traceback"] = traceback.format_exc()
    return _json_row(row)


def _worker_directory() -> str | None:
    """A folder of this worker's own: a Dask worker's local_directory, else None (the system's temporary folder)."""
    try:
        from distributed import get_worker
    except ImportError:
        return None
    try:
        return get_worker().local_directory
    except ValueError:  # not inside a Dask worker
        return None


def run_task_files(task: Task) -> Row:
    """Run one task in a temporary folder of the worker's own; return its row and its files as bytes.

    For workers that share no file system with the client (a Dask cluster
    of separate machines): the task's folder is made exactly as
    :func:`run_task` makes it, but under the worker's local directory, read
    back, and removed; the client writes it into the ensemble folder with
    :func:`receive_task_files`.

    Parameters
    ----------
    task : Task
        The task.

    Returns
    -------
    dict
        ``{"row": row, "files": {name: bytes}, "ran_in": the temporary folder}`` (removed by then).

    Examples
    --------
    >>> res = run_task_files(_example_tasks()[0])
    >>> res["row"]["status"], "state.json" in res["files"], Path(res["ran_in"]).exists()
    ('complete', True, False)
    """
    import shutil

    tmp = tempfile.mkdtemp(prefix="triclast-task-", dir=_worker_directory())
    try:
        row = run_task(task, tmp)
        folder = Path(tmp) / "tasks" / task.name
        files: dict[str, bytes] = {}
        if folder.is_dir():
            for p in sorted(folder.rglob("*")):
                if p.is_file():
                    files[p.relative_to(folder).as_posix()] = p.read_bytes()
        return {"row": row, "files": files, "ran_in": tmp}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def receive_task_files(root: PathArg, task: Task, result: Mapping[str, Any]) -> Row:
    """Write the files a worker sent back (:func:`run_task_files`) as ``root/tasks/<name>/``; returns the row.

    The folder is assembled beside its place and renamed into it, so it
    is never seen half-written: an earlier folder of the task (cut short,
    failed, or complete and rerun with --force) is replaced at once.  A
    folder that cannot be written makes the row a failure, as it would
    have been on the worker.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder.
    task : Task
        The task the files are of.
    result : mapping
        :func:`run_task_files`'s result.

    Returns
    -------
    Row
        The task's row; ``status`` ``"failed"`` when the folder cannot be written.

    Examples
    --------
    >>> task = _example_tasks()[0]
    >>> with tempfile.TemporaryDirectory() as d:
    ...     row = receive_task_files(d, task, run_task_files(task))
    ...     again = completed_row(task, d)   # the folder is the task's, complete
    >>> row["status"], again == row
    ('complete', True)
    """
    import shutil

    row = dict(result["row"])
    tasks = Path(root) / "tasks"
    final = tasks / task.name
    try:
        if final.exists() and not final.is_dir():
            raise OSError(f"{final} is not a folder")
        tasks.mkdir(parents=True, exist_ok=True)
        part = Path(tempfile.mkdtemp(prefix=f".{task.name}.", suffix=".partial", dir=tasks))
        try:
            for name, data in result["files"].items():
                dest = part / name
                dest.parent.mkdir(parents=True, exist_ok=True)
                dest.write_bytes(data)
            if final.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{task.name}.", suffix=".old", dir=tasks))
                os.replace(final, old / "x")
                os.replace(part, final)
                shutil.rmtree(old, ignore_errors=True)
            else:
                os.replace(part, final)
        finally:
            if part.exists():
                shutil.rmtree(part, ignore_errors=True)
    except OSError as exc:
        row["status"] = "failed"
        row["error"] = f"{type(exc).__name__}: {exc}"
    return row


def _curves_json(row: Mapping[str, Any], curve: Sequence[Mapping[str, Any]], history: Sequence[Mapping[str, Any]],
                 grades: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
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


def _json_row(row: Mapping[str, Any]) -> Row:
    out: Row = {}
    for k, v in row.items():
        if isinstance(v, Fraction):
            v = float(v)
        if isinstance(v, float) and not math.isfinite(v):
            v = None
        out[k] = v
    return out


def completed_row(task: Task, root: PathArg) -> Row | None:
    """The row of a task whose folder is complete and holds this very task; else None.

    Parameters
    ----------
    task : Task
        The task.
    root : str or pathlib.Path
        The ensemble folder.

    Returns
    -------
    Row or None
        The row its summary.json holds; None when the folder is missing or not complete.

    Raises
    ------
    triclast.errors.SceneError
        The folder holds another task (its key differs).

    Examples
    --------
    >>> one, two = _example_tasks()
    >>> with tempfile.TemporaryDirectory() as d:
    ...     before = completed_row(one, d)
    ...     row = run_task(one, d)
    ...     after = completed_row(one, d)
    >>> before, after == row
    (None, True)
    """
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
    row: Row = summary["row"]
    return row


# ----------------------------------------------------------------- progress
class _Progress:
    """One bar for the ensemble: done, failed, running (a tqdm bar on a terminal, a line every few seconds in a log)."""

    def __init__(self, total: int, workers: int, skipped: int, enabled: bool = True, desc: str = "ensemble") -> None:
        self.total, self.workers = total, workers
        self.done = skipped
        self.failed = 0
        self.bar: tqdm[Any] | Lines | None = None
        if enabled:
            self.bar = bar_for(total, desc, unit="task", initial=skipped)
            self._post()

    def _post(self) -> None:
        assert self.bar is not None  # only a bar is posted to
        running = min(self.workers, self.total - self.done - self.failed)
        self.bar.set_postfix_str(f"done {self.done}, failed {self.failed}, running {running}", refresh=False)

    def update(self, ok: bool, message: str | None = None) -> None:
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

    def close(self) -> None:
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
    seconds : float
        The ensemble's wall time.

    Parameters
    ----------
    rows : list of Row
        One a task.
    ran : int
        Tasks computed now.
    skipped : int
        Tasks found complete.
    failed : list of (str, str or None)
        The failed tasks and their errors.
    table : pathlib.Path
        ensemble.csv.
    seconds : float
        The run's wall time.

    Examples
    --------
    >>> from triclast.ensemble.executors import SerialExecutor
    >>> with tempfile.TemporaryDirectory() as d:
    ...     res = run_ensemble(_example_tasks(), d, SerialExecutor(), progress=False)
    ...     table = res.table.name
    >>> res.ran, res.skipped, res.failed, table, [r["seed"] for r in res.rows]
    (2, 0, [], 'ensemble.csv', [1, 2])
    """

    rows: list[Row]
    ran: int
    skipped: int
    failed: list[tuple[str, str | None]]
    table: Path
    seconds: float = 0.0


def table_columns(tasks: Sequence[Task]) -> list[str]:
    """The columns of ensemble.csv: task, seed, the grid's parameters, then the measures of :data:`COLUMNS`.

    Parameters
    ----------
    tasks : sequence of Task
        The ensemble's tasks (the first one's parameters name the columns).

    Returns
    -------
    list of str
        The columns; a parameter named like a measure is ``param_<name>``.

    Examples
    --------
    >>> from triclast.ensemble.tasks import make_tasks
    >>> from triclast.scene import Scene
    >>> table_columns(make_tasks(Scene(nx=2, ny=2), [0], [("m", [3.0]), ("passes", [2])]))[:5]
    ['task', 'seed', 'm', 'param_passes', 'status']
    """
    cols = ["task", "seed"] + [_param_column(k) for k, _ in (tasks[0].params if tasks else ())]
    return cols + [c for c in COLUMNS if c not in ("task", "seed")]


def run_ensemble(tasks: Sequence[Task], out: PathArg, executor: Executor | None = None, *, force: bool = False,
                 progress: bool = True, fn: TaskFunction | None = None, info: Mapping[str, Any] | None = None) -> EnsembleResult:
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
        into *out*; on an executor that ``ships_files``, Dask, the worker
        runs :func:`run_task_files` and this process writes the files it
        sends back into *out*); it must be picklable for processes and Dask.
    info : dict, optional
        Extra entries for ``ensemble.json`` (the command, the grid).

    Returns
    -------
    EnsembleResult
        The rows in grid order, what ran, what was skipped and what failed, the table.

    Raises
    ------
    triclast.errors.SceneError
        *out* is a file or a folder of something else, two tasks share a
        name, or a task's folder holds another task.

    Examples
    --------
    A second call resumes: the complete tasks are not run again.

    >>> from triclast.ensemble.executors import SerialExecutor
    >>> with tempfile.TemporaryDirectory() as d:
    ...     first = run_ensemble(_example_tasks([1]), d, SerialExecutor(), progress=False)
    ...     second = run_ensemble(_example_tasks([1, 2]), d, SerialExecutor(), progress=False)
    >>> (first.ran, first.skipped), (second.ran, second.skipped), second.rows[0] == first.rows[0]
    ((1, 0), (1, 1), True)
    """
    folder: Path = output_path(out)
    if folder.exists() and not folder.is_dir():
        raise SceneError(f"output path {folder} exists and is not a folder")
    if (folder.is_dir() and any(p.name not in ("ensemble.json", "tasks") for p in folder.iterdir())
            and not (folder / "ensemble.json").exists()):
        raise SceneError(f"output folder {folder} is not empty and holds no ensemble; choose another --out")
    names = [t.name for t in tasks]
    if len(set(names)) != len(names):
        raise SceneError("two tasks have the same name")
    make_folder(folder)
    executor = executor if executor is not None else make_executor()
    receive: Callable[[Task, Row], Row] | None = None
    if fn is None:
        if getattr(executor, "ships_files", False):
            # workers that may share no disk with us: they send each task's folder back as bytes
            fn, receive = run_task_files, functools.partial(receive_task_files, folder)
        else:
            fn = functools.partial(run_task, root=str(folder))
    rows: dict[str, Row] = {}
    todo: list[Task] = []
    for t in tasks:
        row = None if force else completed_row(t, folder)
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

    import os
    import socket

    def status(s: str, failed: Iterable[tuple[str, str | None]] = ()) -> None:
        write_json(folder / "ensemble.json", {"status": s, **manifest, "skipped": skipped, "pid": os.getpid(),
                                           "host": socket.gethostname(),
                                           "seconds": round(time.perf_counter() - t0, 3),
                                           "failed": [{"task": n, "error": e} for n, e in failed]})

    status("running")
    failed: list[tuple[str, str | None]] = []
    bar: _Progress | None = None
    try:
        with executor as ex:
            assert ex.workers is not None  # set when entered
            bar = _Progress(len(tasks), ex.workers, skipped, progress)
            for t, res in ex.run(fn, todo):
                if isinstance(res, BaseException):
                    res = dict(_row_base(t), status="failed", error=f"{type(res).__name__}: {res}")
                elif receive is not None:
                    res = receive(t, res)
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
    table = folder / "ensemble.csv"
    write_atomic(table, csv_text(table_columns(tasks), ordered))
    status("complete", failed)
    return EnsembleResult(ordered, len(todo), skipped, failed, table, round(time.perf_counter() - t0, 3))


# ------------------------------------------------------------------ reading
def read_table(path: PathArg) -> list[dict[str, str]]:
    """The combined table as a list of dicts of strings (``csv.DictReader``).

    Parameters
    ----------
    path : str or pathlib.Path
        ensemble.csv.

    Returns
    -------
    list of dict of str to str
        One a row.

    Examples
    --------
    >>> from triclast.ensemble.executors import SerialExecutor
    >>> with tempfile.TemporaryDirectory() as d:
    ...     res = run_ensemble(_example_tasks(), d, SerialExecutor(), progress=False)
    ...     rows = read_table(res.table)
    >>> [(r["task"], r["status"]) for r in rows]
    [('seed0001', 'complete'), ('seed0002', 'complete')]
    """
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def read_task_csv(root: PathArg, name: str, which: str) -> list[Row]:
    """A task's ``curve``, ``history`` or ``grading`` table as dicts of floats (None for empty cells).

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder.
    name : str
        The task's name.
    which : {"curve", "history", "grading"}
        The table.

    Returns
    -------
    list of Row
        Its rows, numbers as ints or floats, ``true``/``false`` as booleans.

    Examples
    --------
    >>> with tempfile.TemporaryDirectory() as d:
    ...     row = run_task(_example_tasks()[0], d)
    ...     history = read_task_csv(d, "seed0001", "history")
    >>> [h["pass"] for h in history], history[-1]["triangles"] == row["triangles"]
    ([1, 2], True)
    """
    path = Path(root) / "tasks" / name / f"{which}.csv"
    out: list[Row] = []
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            out.append({k: _num(v) for k, v in r.items()})
    return out


def _num(v: str) -> int | float | bool | None:
    if v == "":
        return None
    if v in ("true", "false"):
        return v == "true"
    try:
        return int(v)
    except ValueError:
        return float(v)


def defined(curves: Sequence[tuple[Sequence[float], Sequence[float]]], grid: npt.ArrayLike) -> npt.NDArray[np.int64]:
    """How many of the step curves of :func:`band` are defined at each point of *grid* (from their first x to their last).

    Parameters
    ----------
    curves : sequence of (sequence of float, sequence of float)
        The curves, (xs, ys), xs ascending.
    grid : array_like
        The points.

    Returns
    -------
    numpy.ndarray of int64
        The count at each point.

    Examples
    --------
    >>> defined([([1, 2], [10, 20]), ([1, 3], [30, 40])], [0.5, 1.0, 2.5, 4.0]).tolist()
    [0, 2, 1, 0]
    """
    at = np.asarray(grid, dtype=float)
    n = np.zeros(len(at), dtype=np.int64)
    for x_in, _ in curves:
        xs = np.asarray(x_in, dtype=float)
        if len(xs):
            n += (at >= xs[0]) & (at <= xs[-1])
    return n


def band(curves: Sequence[tuple[Sequence[float], Sequence[float]]], grid: npt.ArrayLike, lo: float = 5,
         hi: float = 95) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Median and (lo, hi) percentiles over curves at the points of *grid*.

    Each curve is (xs, ys) with xs ascending: a step function that holds
    y from each x to the next one, undefined before its first x and after
    its last.  Points where fewer than half of the curves are defined are
    NaN (a band of a few survivors would mislead).

    Parameters
    ----------
    curves : sequence of (sequence of float, sequence of float)
        The curves, (xs, ys), xs ascending.
    grid : array_like
        The points.
    lo, hi : float
        The percentiles of the band.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        The median, the *lo* and the *hi* percentile at each point (float64, NaN where too few curves are defined).

    Examples
    --------
    >>> import numpy as np
    >>> med, a, b = band([([1, 2], [10, 20]), ([1, 3], [30, 40])], np.array([1.0, 2.5]))
    >>> med.tolist(), a.tolist()[0], b.tolist()[1]   # at 2.5 only the second curve is defined
    ([20.0, 30.0], 11.0, 30.0)
    """
    at = np.asarray(grid, dtype=float)
    vals = np.full((len(curves), len(at)), np.nan)
    for i, (x_in, y_in) in enumerate(curves):
        xs = np.asarray(x_in, dtype=float)
        ys = np.asarray(y_in, dtype=float)
        if len(xs) == 0:
            continue
        k = np.searchsorted(xs, at, side="right") - 1
        ok = (k >= 0) & (at <= xs[-1])
        vals[i, ok] = ys[k[ok]]
    enough = np.sum(~np.isnan(vals), axis=0) * 2 >= max(1, len(curves))
    med = np.full(len(at), np.nan)
    plo, phi = med.copy(), med.copy()
    if enough.any():
        sub = vals[:, enough]
        med[enough] = np.nanmedian(sub, axis=0)
        plo[enough] = np.nanpercentile(sub, lo, axis=0)
        phi[enough] = np.nanpercentile(sub, hi, axis=0)
    return med, plo, phi
