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
                               compares DIR/tasks with another engine's run folders);
                               readings.csv, flow.csv, grading_history.csv when the task asks
                               for those extra measures (:data:`EXTRAS`)

The package: :mod:`.tasks` (the grid), :mod:`.executors` (where tasks
run), :mod:`.run` (a task's folder, the ensemble, the table, bands over
seeds), :mod:`.calibrate` (the calibration study of R18a).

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

from triclast.ensemble.executors import DaskExecutor, LocalExecutor, SerialExecutor, default_jobs, make_executor
from triclast.ensemble.run import (
    COLUMNS,
    EXTRAS,
    EnsembleResult,
    band,
    completed_row,
    defined,
    read_table,
    read_task_csv,
    run_ensemble,
    run_task,
    table_columns,
)
from triclast.ensemble.tasks import Task, fmt_value, make_tasks, parse_param, parse_seeds, split_values

__all__ = [
    "Task",
    "COLUMNS",
    "EXTRAS",
    "parse_seeds",
    "split_values",
    "parse_param",
    "make_tasks",
    "fmt_value",
    "run_task",
    "run_ensemble",
    "completed_row",
    "table_columns",
    "EnsembleResult",
    "SerialExecutor",
    "LocalExecutor",
    "DaskExecutor",
    "make_executor",
    "read_table",
    "read_task_csv",
    "band",
    "defined",
    "default_jobs",
]
