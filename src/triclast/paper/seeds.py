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
from typing import Any, Protocol

from triclast.ensemble.executors import Executor
from triclast.ensemble.tasks import Row, Task
from triclast.paper.files import Say
from triclast.paper.options import PaperOptions
from triclast.runfolder import RunFolder
from triclast.scene import Scene

__all__ = ["run", "tasks_for", "SeedTask", "SEEDS_DIR"]

#: the seeds' ensemble folder inside a paper run's folder
SEEDS_DIR = "seeds"



class SeedTask(Protocol):
    """What runs one seed: writes ``root/tasks/<name>/`` and returns the seed's row, never raising but for Ctrl-C.

    :func:`triclast.paper.run.seed_task` is the one; the driver hands it in, so that this stage never imports the driver.
    A structural type (:class:`typing.Protocol`).

    Parameters
    ----------
    *args, **kwargs
        Not taken: a protocol is not instantiated.

    Examples
    --------
    >>> from triclast.paper.run import seed_task
    >>> runs_one_seed: SeedTask = seed_task
    >>> callable(runs_one_seed)
    True
    """

    def __call__(self, task: Task, root: str) -> Row: ...


def _task_options(opt: PaperOptions) -> dict[str, Any]:
    """The options of a seed's run: the main run's, data files only, no further seeds, no snapshots."""
    d = opt.as_dict()
    # a seed is a task of its own on a worker: no second process of its own for figure 4
    d.update(figures=False, seeds=[], snapshots=[], svg=False, parallel=False)
    return PaperOptions.from_dict(d).as_dict()


def tasks_for(scene: Scene, opt: PaperOptions) -> list[Task]:
    """The ensemble tasks of the further seeds: *scene* at each seed of ``opt.seeds``, data files only.

    Parameters
    ----------
    scene : triclast.scene.Scene
        The main run's scene (seed A's).
    opt : PaperOptions
        The main run's options; each task runs them without figures, further seeds or snapshots.

    Returns
    -------
    list of triclast.ensemble.tasks.Task
        One task a seed, named ``seedNNNN``, in the order of ``opt.seeds``.

    Examples
    --------
    >>> import json
    >>> ts = tasks_for(Scene(nx=2, ny=2, iterations=2, passes=2), PaperOptions(fig4=False, seeds=(3, 4)))
    >>> [(t.name, t.seed) for t in ts], json.loads(ts[0].options)["paper"]["figures"]
    ([('seed0003', 3), ('seed0004', 4)], False)
    """
    from triclast import ensemble as ens

    return ens.make_tasks(scene, list(opt.seeds), options={"paper": _task_options(opt)})


def run(scene: Scene, opt: PaperOptions, folder: RunFolder, seed_task: SeedTask, executor: Executor | None = None,
        say: Say | None = None, progress: bool = True) -> list[dict[str, Any]]:
    """Run the further seeds into ``folder/seeds``, each by *seed_task*.

    Complete seeds of an earlier, stopped run are not run again
    (:func:`triclast.ensemble.run_ensemble`).

    Parameters
    ----------
    scene : triclast.scene.Scene
        The main run's scene.
    opt : PaperOptions
        The main run's options (``opt.seeds`` the further seeds).
    folder : triclast.runfolder.RunFolder
        The main run's open folder; the seeds go in its ``seeds/``.
    seed_task : SeedTask
        What runs one seed.
    executor : triclast.ensemble.executors.Executor or None
        Where the seeds run; None: this process, one after the other.
    say : callable or None
        Where the stage's one-line message goes; None: nowhere.
    progress : bool
        Show the ensemble's progress bar.

    Returns
    -------
    list of dict
        The seeds' data, a :func:`~triclast.paper.analysis.read_run` dict a seed, in the order of ``opt.seeds``.

    Raises
    ------
    triclast.errors.SceneError
        A seed failed (the message names the first and its error).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from triclast.paper.run import seed_task
    >>> scene, opt = Scene(nx=2, ny=2, iterations=2, passes=2), PaperOptions(fig4=False, seeds=(3, 4))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "paper", command="paper") as rf:
    ...         data = run(scene, opt, rf, seed_task, say=print, progress=False)  # doctest: +ELLIPSIS
    seeds: 2 further seeds (2 run now, 0 already complete) in ... s
    >>> [(d["seed"], d["final_triangles"] > 0) for d in data]
    [(3, True), (4, True)]
    """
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
