"""Ensembles: executor independence, resuming, failures (issue 8).

Tasks are pure functions of (scene, seed, parameters), so the combined
table may differ between executors only in the run-time column.
"""

import csv
import importlib.util
import json
import os

import pytest

from triclast import ensemble as ens
from triclast.cli import main
from triclast.errors import SceneError
from triclast.io import state_hash
from triclast.scene import Scene

HAS_DASK = importlib.util.find_spec("distributed") is not None
HAS_FRACTURE = importlib.util.find_spec("triclast.effects.fracture") is not None


def small_tasks(seeds="0:4", fracture=False):
    base = Scene(nx=4, ny=4, iterations=40, fracture=fracture, max_triangles=90 if fracture else None)
    return ens.make_tasks(base, ens.parse_seeds(seeds), [ens.parse_param("iterations=30,40")])


def table_without_time(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    k = rows[0].index("seconds")
    return [r[:k] + r[k + 1:] for r in rows]


def test_rows_are_the_plain_scene_runs_R14_R20(tmp_path):
    # a task is the scene's own run: same seed, same stream (R14), same final state (R20)
    tasks = small_tasks("3:5")
    res = ens.run_ensemble(tasks, tmp_path / "e", ens.SerialExecutor(), progress=False)
    for t, row in zip(tasks, res.rows):
        sc = t.scene()
        sim = sc.build_simulation()
        sim.initialise(sc.iterations)
        assert row["sha256"] == state_hash(sim.state)
        assert row["triangles"] == len(sim.state)
        assert (row["seed"], row["iterations"]) == (sc.seed, sc.iterations)
    # different seeds and parameters really are different runs
    assert len({r["sha256"] for r in res.rows}) == len(res.rows)


def test_table_identical_with_1_and_2_jobs_and_dask(tmp_path):
    tasks = small_tasks(fracture=HAS_FRACTURE)
    tables = []
    executors = [("serial", ens.make_executor(1)), ("local2", ens.make_executor(2))]
    if HAS_DASK:
        executors.append(("dask", ens.make_executor(2, "local:2")))
    for name, ex in executors:
        res = ens.run_ensemble(tasks, tmp_path / name, ex, progress=False)
        assert res.failed == [] and res.ran == len(tasks)
        tables.append(table_without_time(res.table))
    assert len(tables[0]) == len(tasks) + 1
    for t in tables[1:]:
        assert t == tables[0]
    if not HAS_DASK:
        pytest.skip("dask.distributed not installed: the Dask LocalCluster leg was not run")


def test_resume_skips_complete_tasks(tmp_path):
    tasks = small_tasks("0:3")
    out = tmp_path / "e"
    first = ens.run_ensemble(tasks, out, ens.SerialExecutor(), progress=False)
    keep = out / "tasks" / tasks[0].name / "state.json"
    stamp = os.stat(keep).st_mtime_ns
    # an interrupted ensemble: one task was stopped half-way, one never started
    run_json = out / "tasks" / tasks[1].name / "run.json"
    body = json.loads(run_json.read_text())
    body["status"] = "interrupted"
    run_json.write_text(json.dumps(body))
    for p in (out / "tasks" / tasks[2].name).iterdir():
        p.unlink()
    (out / "tasks" / tasks[2].name).rmdir()
    again = ens.run_ensemble(tasks, out, ens.SerialExecutor(), progress=False)
    assert (again.ran, again.skipped) == (2, len(tasks) - 2)
    assert os.stat(keep).st_mtime_ns == stamp
    assert table_without_time(again.table) == table_without_time(first.table)
    assert [r["sha256"] for r in again.rows] == [r["sha256"] for r in first.rows]
    forced = ens.run_ensemble(tasks, out, ens.SerialExecutor(), progress=False, force=True)
    assert (forced.ran, forced.skipped) == (len(tasks), 0)


def test_resume_refuses_a_folder_of_another_task(tmp_path):
    out = tmp_path / "e"
    ens.run_ensemble(small_tasks("0:1"), out, ens.SerialExecutor(), progress=False)
    other = ens.make_tasks(Scene(nx=5, ny=4, iterations=40, fracture=False), [0], [ens.parse_param("iterations=30")])
    assert other[0].name == small_tasks("0:1")[0].name
    with pytest.raises(SceneError, match="holds a different task"):
        ens.run_ensemble(other, out, ens.SerialExecutor(), progress=False)


@pytest.mark.parametrize("jobs", [1, 2])
def test_failing_task_is_reported_and_others_finish(tmp_path, jobs):
    tasks = small_tasks("0:3")
    out = tmp_path / "e"
    bad = tasks[2]
    (out / "tasks").mkdir(parents=True)
    (out / "tasks" / bad.name).write_text("a file where the task's folder should be\n")
    res = ens.run_ensemble(tasks, out, ens.make_executor(jobs), progress=False)
    assert [n for n, _ in res.failed] == [bad.name]
    assert "is not a folder" in res.failed[0][1]
    status = {r["task"]: r["status"] for r in ens.read_table(res.table)}
    assert status.pop(bad.name) == "failed"
    assert set(status.values()) == {"complete"} and len(status) == len(tasks) - 1
    manifest = json.loads((out / "ensemble.json").read_text())
    assert manifest["status"] == "complete" and manifest["failed"][0]["task"] == bad.name
    # fixed, the rerun computes the failed task only
    (out / "tasks" / bad.name).unlink()
    again = ens.run_ensemble(tasks, out, ens.make_executor(jobs), progress=False)
    assert (again.ran, again.failed) == (1, [])


def test_grid_order_names_and_validation():
    tasks = ens.make_tasks(Scene(fracture=False), [0, 1], [ens.parse_param("m=1,2"), ens.parse_param("a=3")])
    assert [t.name for t in tasks] == ["m1_a3_seed0000", "m1_a3_seed0001", "m2_a3_seed0000", "m2_a3_seed0001"]
    assert len({t.key for t in tasks}) == 4
    with pytest.raises(SceneError, match="m=-1"):
        ens.make_tasks(Scene(fracture=False), [0], [ens.parse_param("m=-1")])
    with pytest.raises(SceneError, match="not a valid int"):
        ens.parse_param("iterations=2.5")


@pytest.mark.skipif(not HAS_FRACTURE, reason="the fracture effect has not landed")
def test_cli_ensemble_writes_table_folders_and_plots(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text("[sample]\nnx = 4\nny = 4\n[run]\niterations = 30\n[fracture]\nmax_triangles = 80\n")
    out = tmp_path / "e"
    rc = main(["ensemble", str(scene), "--seeds", "0:2", "--param", "a=3,5", "--jobs", "1", "--out", str(out), "--quiet"])
    assert rc == 0
    rows = ens.read_table(out / "ensemble.csv")
    assert [r["task"] for r in rows] == ["a3_seed0000", "a3_seed0001", "a5_seed0000", "a5_seed0001"]
    assert all(int(r["triangles"]) >= 80 and int(r["passes"]) > 0 for r in rows)
    page = (out / "plots" / "ensemble.md").read_text()
    for name in ("compression", "triangles", "grading", "headline"):
        assert (out / "plots" / f"{name}.png").stat().st_size > 0
        assert (out / "plots" / f"{name}.pdf").read_bytes().startswith(b"%PDF")
        assert f"]({name}.png)" in page and f"[PDF]({name}.pdf)" in page  # each picture with its caption beside it
    curve = ens.read_task_csv(out, "a3_seed0000", "history")
    assert len(curve) == int(rows[0]["passes"])


def test_cli_ensemble_without_stop_rule_is_a_user_error(tmp_path, capsys):
    rc = main(["ensemble", "--seeds", "0:1", "--out", str(tmp_path / "e"), "--quiet"])
    assert rc == 2
    assert "no stop rule" in capsys.readouterr().err


@pytest.mark.skipif(not HAS_FRACTURE or importlib.util.find_spec("scipy") is None, reason="needs fracture and scipy")
def test_statistical_check_reads_ensemble_folders(tmp_path):
    # the golden issue's statistical check runs on ensemble output as it is
    from triclast.golden import ensemble_check

    base = Scene(nx=4, ny=4, iterations=30, max_triangles=70)
    a = ens.run_ensemble(ens.make_tasks(base, range(0, 6)), tmp_path / "a", ens.SerialExecutor(), progress=False)
    b = ens.run_ensemble(ens.make_tasks(base.replace(m=1.0, a=8.0), range(6, 12)), tmp_path / "b",
                         ens.SerialExecutor(), progress=False)
    assert not a.failed and not b.failed
    # runs of two scenes are not two engines' runs of one: refused, naming the difference
    with pytest.raises(SceneError, match=r"not all of one scene.*fracture\.a 3\.0 against 8\.0"):
        ensemble_check.ensemble_compare(tmp_path / "a" / "tasks", tmp_path / "b" / "tasks", alpha=0.05)
    # an engine that breaks as m = 1, a = 8 does while it claims the scene m = a = 3 is a wrong engine: told apart
    for task in (tmp_path / "b" / "tasks").iterdir():
        d = json.loads((task / "scene.json").read_text())
        d["fracture"].update(m=3.0, a=3.0)
        (task / "scene.json").write_text(json.dumps(d))
    res = ensemble_check.ensemble_compare(tmp_path / "a" / "tasks", tmp_path / "b" / "tasks", alpha=0.05)
    assert res["scenes"].startswith("scenes: all 12 runs are of one scene")
    names = {q["name"] for q in res["quantities"]}
    assert {"initial_void_ratio", "first_stress"} <= names
    assert any(n.startswith("grading_") for n in names)
    # m = 1, a = 8 breaks at far higher stresses than m = a = 3 (6 runs each: KS p = 0.002 at best)
    assert "first_stress" in res["differ"] and "initial_void_ratio" not in res["differ"]


@pytest.mark.parametrize("sig", ["SIGTERM", "SIGINT"])
def test_a_signal_stops_local_workers_cleanly_and_a_rerun_finishes(tmp_path, sig):
    # caught: terminating the workers after cancelling their futures by hand raced the pool's manager
    # thread, which printed a traceback (InvalidStateError on a cancelled future) on Ctrl-C and SIGTERM
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    scene = tmp_path / "scene.toml"
    scene.write_text("[sample]\nnx = 6\nny = 6\n[run]\niterations = 300\n[fracture]\nm = 3\na = 3\nmax_triangles = 400\n")
    out = tmp_path / "e"
    args = [sys.executable, "-m", "triclast", "ensemble", str(scene), "--seeds", "0:60", "--out", str(out), "--jobs", "2"]
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1] / "src"))
    child = subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and child.poll() is None:
        done = list((out / "tasks").glob("*/summary.json")) if (out / "tasks").is_dir() else []
        if len(done) >= 4:
            break
        time.sleep(0.02)
    if child.poll() is None:
        os.killpg(child.pid, getattr(signal, sig))  # the whole group, as a terminal's Ctrl-C
    _, err = child.communicate(timeout=60)
    if child.returncode == 0:
        pytest.skip("the ensemble finished before the signal arrived")
    assert child.returncode == 130 and "Traceback" not in err, err
    assert json.loads((out / "ensemble.json").read_text())["status"] == "interrupted"
    code = main(["ensemble", str(scene), "--seeds", "0:60", "--out", str(out), "--jobs", "2"])
    failed = [(r["task"], r.get("error")) for r in ens.read_table(out / "ensemble.csv") if r.get("status") != "complete"]
    assert code == 0, failed[:3]
    assert json.loads((out / "ensemble.json").read_text())["status"] == "complete"
    assert len(ens.read_table(out / "ensemble.csv")) == 60


def _folder_bytes(folder):
    """Every file of a task folder but the times (run.json, the row's seconds)."""
    out = {}
    for p in sorted(folder.rglob("*")):
        if p.is_file() and p.name != "run.json":
            data = p.read_bytes()
            if p.name == "summary.json":
                d = json.loads(data)
                for part in ("row", "exact"):
                    d[part].pop("seconds", None)
                data = json.dumps(d, sort_keys=True).encode()
            out[p.relative_to(folder).as_posix()] = data
    return out


@pytest.mark.skipif(not HAS_DASK, reason="dask.distributed not installed")
def test_dask_workers_need_no_shared_disk_results_travel_as_values(tmp_path):
    # workers with temporary folders of their own; each task runs under its worker's local
    # directory and sends its folder back as bytes; the client alone writes the ensemble folder
    import logging

    from dask.distributed import Client, LocalCluster

    from triclast.ensemble.run import run_task_files

    tasks = small_tasks("0:2", fracture=HAS_FRACTURE)
    serial = ens.run_ensemble(tasks, tmp_path / "serial", ens.SerialExecutor(), progress=False)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      local_directory=str(tmp_path / "workers"), silence_logs=logging.ERROR) as cluster:
        with Client(cluster) as client:
            dirs = client.run(lambda dask_worker: dask_worker.local_directory)
            assert len(set(dirs.values())) == 2  # one folder per worker
            res = client.submit(run_task_files, tasks[0], pure=False).result()
            assert any(res["ran_in"].startswith(d) for d in dirs.values())
            assert not os.path.exists(res["ran_in"])  # the worker's temporary folder is gone
            assert res["row"]["status"] == "complete" and "state.json" in res["files"]
        out = tmp_path / "dask"
        got = ens.run_ensemble(tasks, out, ens.DaskExecutor(cluster.scheduler_address), progress=False)
    assert got.failed == [] and table_without_time(got.table) == table_without_time(serial.table)
    for t in tasks:
        assert _folder_bytes(out / "tasks" / t.name) == _folder_bytes(tmp_path / "serial" / "tasks" / t.name)
        assert json.loads((out / "tasks" / t.name / "run.json").read_text())["status"] == "complete"
    assert not list((out / "tasks").glob(".*"))  # no partial folders left behind
    # resumed: complete folders written by the client count as done
    again = ens.run_ensemble(tasks, out, ens.SerialExecutor(), progress=False)
    assert (again.ran, again.skipped) == (0, len(tasks))


def test_received_task_folder_replaces_an_old_one_at_once(tmp_path):
    from triclast.ensemble.run import receive_task_files, run_task_files

    t = small_tasks("0:1")[0]
    old = tmp_path / "tasks" / t.name
    old.mkdir(parents=True)
    (old / "stale.txt").write_text("from a run cut short\n")
    row = receive_task_files(tmp_path, t, run_task_files(t))
    assert row["status"] == "complete"
    assert not (old / "stale.txt").exists() and (old / "state.json").is_file()
    assert sorted(p.name for p in (tmp_path / "tasks").iterdir()) == [t.name]
    (tmp_path / "tasks" / "x").mkdir()
    bad = tmp_path / "tasks" / t.name
    import shutil

    shutil.rmtree(bad)
    bad.write_text("a file where the folder goes\n")
    row = receive_task_files(tmp_path, t, run_task_files(t))
    assert row["status"] == "failed" and "is not a folder" in row["error"]
