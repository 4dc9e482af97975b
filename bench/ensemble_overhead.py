"""Ensemble overhead: N short tasks serial, on local processes, and on a Dask LocalCluster.

    PYTHONPATH=src python bench/ensemble_overhead.py [--tasks 64] [--jobs 2] [--iterations 300] [--passes 40]

Each task is the default 10 x 10 scene with a short initialisation and a
short compression.  Reported: wall time of each executor (start-up of the
pool or cluster included, and also shown apart), the sum of the tasks' own
run times, and the ratios parallel / serial (ideal: 1 / jobs) and Dask /
local processes (ideal: 1).  The combined tables are compared too: they
must be identical except for the run-time column.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import shutil
import tempfile
import time
from pathlib import Path

from triclast import ensemble as ens
from triclast.scene import Scene


def table_without_time(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    k = rows[0].index("seconds")
    return [r[:k] + r[k + 1:] for r in rows]


def timed(tasks, root, executor):
    # start-up alone, on a throw-away instance: start the workers and give each a trivial job
    t0 = time.perf_counter()
    with executor as ex:
        list(ex.run(str, tasks[: ex.workers]))
    start = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = ens.run_ensemble(tasks, root, executor_clone(executor), progress=False)
    wall = time.perf_counter() - t0
    assert not res.failed, res.failed
    return {"wall": wall, "startup": start, "task_seconds": sum(r["seconds"] for r in res.rows), "table": res.table}


def _burn(n):
    acc = 0
    for i in range(n):
        acc += i * i
    return acc


def machine_ceiling(jobs, n=3_000_000, k=8):
    """wall(k loops on *jobs* processes) / wall(k loops serial): the best an ensemble can do here."""
    from concurrent.futures import ProcessPoolExecutor

    t0 = time.perf_counter()
    for _ in range(k):
        _burn(n)
    serial = time.perf_counter() - t0
    with ProcessPoolExecutor(jobs) as ex:
        list(ex.map(_burn, [1000] * jobs))  # start the workers first
        t0 = time.perf_counter()
        list(ex.map(_burn, [n] * k))
        par = time.perf_counter() - t0
    return par / serial


def executor_clone(ex):
    if isinstance(ex, ens.SerialExecutor):
        return ens.SerialExecutor()
    if isinstance(ex, ens.LocalExecutor):
        return ens.LocalExecutor(ex.workers)
    return ens.DaskExecutor(ex.address, ex.jobs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", type=int, default=64)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--iterations", type=int, default=300)
    ap.add_argument("--passes", type=int, default=40)
    ap.add_argument("--no-dask", action="store_true")
    ap.add_argument("--json", default=None, help="also write the numbers here")
    args = ap.parse_args()

    base = Scene(iterations=args.iterations, passes=args.passes)
    tasks = ens.make_tasks(base, list(range(args.tasks)))
    tmp = Path(tempfile.mkdtemp(prefix="triclast-bench-ensemble-"))
    runs = [("serial", ens.SerialExecutor()), (f"local processes x{args.jobs}", ens.LocalExecutor(args.jobs))]
    if not args.no_dask:
        try:
            import distributed  # noqa: F401

            runs.append((f"dask LocalCluster x{args.jobs}", ens.DaskExecutor(f"local:{args.jobs}")))
        except ImportError:
            print("dask.distributed not installed: the Dask leg is skipped")
    out = {}
    ceiling = machine_ceiling(args.jobs)
    try:
        for k, (name, ex) in enumerate(runs):
            out[name] = timed(tasks, tmp / f"run{k}", ex)
        ref = table_without_time(out["serial"]["table"])
        same = all(table_without_time(v["table"]) == ref for v in out.values())
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    serial = out["serial"]["wall"]
    local = out[runs[1][0]]["wall"]
    print(f"{args.tasks} tasks (10 x 10, {args.iterations} iterations, {args.passes} passes), "
          f"{platform.processor() or platform.machine()}, {os.cpu_count()} cpus, load {os.getloadavg()[0]:.2f}")
    print("| executor | wall s | start-up s | sum of task s | overhead s | wall / serial | wall / local processes |")
    print("|---|---|---|---|---|---|---|")
    workers = {"serial": 1}
    for name, v in out.items():
        # overhead: what the wall time holds beyond the tasks' own time shared over the workers;
        # unlike the ratios it does not move when other jobs slow the tasks down
        over = v["wall"] - v["task_seconds"] / workers.get(name, args.jobs)
        print(f"| {name} | {v['wall']:.2f} | {v['startup']:.2f} | {v['task_seconds']:.2f} | {over:.2f} | "
              f"{v['wall'] / serial:.3f} | {v['wall'] / local:.3f} |")
    print(f"tables identical except run time: {same}")
    print(f"machine ceiling: a pure-Python loop on {args.jobs} processes takes {ceiling:.3f} of its serial time "
          f"(ideal {1 / args.jobs:.3f}); local processes / serial above should be compared with this")
    if args.json:
        body = {k: {kk: vv for kk, vv in v.items() if kk != "table"} for k, v in out.items()}
        body["machine_ceiling"] = ceiling
        Path(args.json).write_text(json.dumps(body, indent=1))
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
