"""The calibration study (R18a) on the ensemble mechanism."""

import importlib.util

import pytest

from triclast.ensemble import calibrate as cal
from triclast import ensemble as ens
from triclast.cli import main
from triclast.scene import Scene

pytestmark = pytest.mark.skipif(importlib.util.find_spec("triclast.effects.fracture") is None,
                                reason="the fracture effect has not landed")


def test_readings_of_iteration_match_a_direct_run_R17_R18a(tmp_path):
    base = Scene(nx=4, ny=4, iterations=40)
    tasks = cal.calibration_tasks(base, [0, 1], [1.0, 3.0], [3.0], target=70, max_passes=400)
    res = ens.run_ensemble(tasks, tmp_path / "c", ens.SerialExecutor(), progress=False)
    runs = cal.analyse(tmp_path / "c", tasks, res.rows, target=70, target_iterations=50)
    assert len(runs) == len(tasks)
    for t, run in zip(tasks, runs):
        sc = t.scene()
        sim = sc.build_simulation()
        sim.initialise(sc.iterations)
        n0 = len(sim.state)
        sim.compress()
        hist = sim.effect("fracture").history
        first = next(h for h in hist if h["triangles"] >= 70)
        levels = sum(1 for h in hist[: first["pass"]] if h["level_complete"])
        assert run["I_pass"] == first["pass"]
        assert run["I_level"] == levels
        assert run["I_init+pass"] == 40 + first["pass"]
        # every fracture replaces one triangle by two (R4, R17), nothing else changes the count
        assert run["I_fracture"] == first["triangles"] - n0
        assert run["censored"] is False
    table = cal.summarise(runs, 50)
    assert {r["reading"] for r in table} == set(cal.READINGS)
    assert len(table) == 2 * len(cal.READINGS)


def test_censored_runs_are_lower_bounds(tmp_path):
    tasks = cal.calibration_tasks(Scene(nx=4, ny=4, iterations=40), [0], [3.0], [3.0], target=10**6, max_passes=5)
    res = ens.run_ensemble(tasks, tmp_path / "c", ens.SerialExecutor(), progress=False)
    (run,) = cal.analyse(tmp_path / "c", tasks, res.rows, target=10**6)
    assert run["censored"] and run["I_pass"] == 5
    assert all(r["lower_bound"] for r in cal.summarise([run]))
    assert cal.best(cal.summarise([run])) == []


def test_cli_calibrate_writes_tables_and_plots(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("[sample]\nnx = 4\nny = 4\n[run]\niterations = 30\n")
    out = tmp_path / "c"
    rc = main(["calibrate", str(scene), "--seeds", "0:2", "--m", "1,3", "--a", "3", "--target-triangles", "60",
               "--target-iterations", "40", "--jobs", "1", "--out", str(out), "--quiet"])
    assert rc == 0
    rows = ens.read_table(out / "calibration.csv")
    assert len(rows) == 2 * len(cal.READINGS)
    assert len(ens.read_table(out / "calibration_runs.csv")) == 4
    assert (out / "plots" / "calibration.png").stat().st_size > 0
    assert (out / "plots" / "calibration_curves.png").stat().st_size > 0
