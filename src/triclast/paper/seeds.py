"""``triclast paper --seeds A:B``: the further seeds A+1 ... B-1, each a paper run of data files only, on the ensemble machinery.

Each seed runs :func:`~triclast.paper.reproduce` with ``figures=False``
into ``DIR/seeds/tasks/seedNNNN/`` (a run folder: run.json, scene.json,
the data files, summary.json), through :func:`triclast.ensemble.run_ensemble`
with any of its executors (this process, local processes, Dask).  A
stopped seeds stage resumes: complete seeds are not run again.  Seed A is
the run of DIR itself; :func:`run` returns the other seeds' data
(:func:`triclast.paper.analysis.read_run`) for the bands of figures 4, 9,
10 and 11 and the spread in report.md.
"""

from __future__ import annotations

import functools
import time
import traceback
from pathlib import Path
from typing import Any

from triclast.ensemble.executors import Executor
from triclast.ensemble.tasks import Row, Task
from triclast.paper.files import Say
from triclast.paper.options import PaperOptions
from triclast.runfolder import RunFolder
from triclast.scene import Scene

__all__ = ["run", "seed_task", "tasks_for", "SEEDS_DIR"]

#: the seeds' ensemble folder inside a paper run's folder
SEEDS_DIR = "seeds"


def _task_options(opt: PaperOptions) -> dict[str, Any]:
    """The options of a seed's run: the main run's, data files only, no further seeds, no snapshots."""
    d = opt.as_dict()
    # a seed is a task of its own on a worker: no second process of its own for figure 4
    d.update(figures=False, seeds=[], snapshots=[], svg=False, parallel=False)
    return PaperOptions.from_dict(d).as_dict()


def tasks_for(scene: Scene, opt: PaperOptions) -> list[Task]:
    from triclast import ensemble as ens

    return ens.make_tasks(scene, list(opt.seeds), options={"paper": _task_options(opt)})


def seed_task(task: Task, root: str | Path) -> Row:
    """Run one seed's paper data into ``root/tasks/<name>/``; returns its ensemble row (never raises but for Ctrl-C)."""
    import json

    from triclast.io import write_json
    from triclast.paper.run import reproduce

    folder = Path(root) / "tasks" / task.name
    row: Row = {"task": task.name, "seed": task.seed}
    t0 = time.perf_counter()
    try:
        opt = PaperOptions.from_dict(json.loads(task.options)["paper"])
        with RunFolder(folder, force=True, command="paper seed", info={"task": task.name, "key": task.key},
                       argv=["paper", "--seed", str(task.seed)]) as rf:
            s = reproduce(task.scene(), rf, opt, log=None)
            f = s["final"]
            row.update(status="complete", triangles=f["triangles"], passes=f["passes"], levels=f["levels"],
                       stress=f["stress"], stop=f["stopped_by"], void_ratio_initial=s["loose"]["float"],
                       void_ratio=f["float"], fractal_dimension=f["fractal_dimension"], generations=max(f["generations"]),
                       sha256=f["sha256"], seconds=round(time.perf_counter() - t0, 3))
            s.update({"key": task.key, "row": row})
            write_json(rf.file("summary.json"), s)
    except Exception as exc:  # a failed seed is a row, not the end of the run
        row.update(status="failed", error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc())
    return row


def run(scene: Scene, opt: PaperOptions, folder: RunFolder, executor: Executor | None = None, say: Say | None = None,
        progress: bool = True) -> list[dict[str, Any]]:
    """Run the further seeds into ``folder/seeds``; returns their data (a :func:`~triclast.paper.analysis.read_run` dict a seed)."""
    from triclast import ensemble as ens
    from triclast.errors import SceneError
    from triclast.paper.analysis import read_run

    say = say or (lambda *a: None)
    root = folder.path / SEEDS_DIR
    tasks = tasks_for(scene, opt)
    info = {"command": "paper --seeds", "seeds": list(opt.seeds)}
    res = ens.run_ensemble(tasks, root, executor if executor is not None else ens.SerialExecutor(), progress=progress,
                           fn=functools.partial(seed_task, root=str(root)), info=info)
    folder.file(f"{SEEDS_DIR}/ensemble.csv")
    if res.failed:
        raise SceneError(f"{len(res.failed)} of the seeds failed ({res.failed[0][0]}: {res.failed[0][1]}); "
                         f"see {root}/tasks/*/run.json")
    say(f"seeds: {len(tasks)} further seeds ({res.ran} run now, {res.skipped} already complete) in {res.seconds:.1f} s")
    return [read_run(root / "tasks" / t.name) for t in tasks]
