"""The calibration study (R18a) on the ensemble mechanism."""

import importlib.util
import math

import pytest

from triclast import ensemble as ens
from triclast.cli import main
from triclast.ensemble import calibrate as cal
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
    page = (out / "plots" / "calibration.md").read_text()
    for name in ("calibration", "calibration_curves"):
        assert (out / "plots" / f"{name}.png").stat().st_size > 0
        assert (out / "plots" / f"{name}.pdf").read_bytes().startswith(b"%PDF")
        assert f"]({name}.png)" in page and f"[PDF]({name}.pdf)" in page


def test_shape_study_readings_verdicts_and_plots_R13(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text("[sample]\nnx = 4\nny = 4\n[run]\niterations = 30\n")
    out = tmp_path / "shape"
    rc = main(["calibrate", str(scene), "--study", "shape", "--seeds", "0:2", "--m", "2", "--a", "0,3",
               "--target-triangles", "150", "--jobs", "1", "--out", str(out), "--quiet"])
    assert rc == 0
    table = ens.read_table(out / "shape.csv")
    assert len(table) == 2 * len(cal.SHAPE_READINGS)
    assert {r["verdict"] for r in table} <= {"steep, then level", "no compression", "dilates", "steepening", "about straight"}
    runs = ens.read_table(out / "shape_runs.csv")
    assert len(runs) == 4 * len(cal.SHAPE_READINGS)
    page = (out / "plots" / "shape.md").read_text()
    for name in ("shape_map", "shape_curves_fixed", "shape_curves_moving", "shape_curves_whole", "shape_flow"):
        assert (out / "plots" / f"{name}.png").exists() and (out / "plots" / f"{name}.pdf").exists()
        assert f"]({name}.png)" in page
    # the fixed reading's fall is the plain run's change of the sub-sample's void ratio (R13)
    sc = Scene.from_toml(scene).replace(seed=1, m=2.0, a=3.0, fracture=True, max_triangles=150, passes=5000)
    sim = sc.build_simulation()
    sim.initialise(30)
    from triclast import measures

    e0 = measures.subsample_void_ratio(sim.state)
    sim.compress()
    curve = sim.effect("fracture").curve
    (row,) = [r for r in runs if r["task"] == "m2_a3_seed0001" and r["reading"] == "fixed"]
    assert float(row["fall"]) == float(e0 - curve[-1]["void_ratio"])
    # from yield: the curve from the stress at which 5 % of the initial triangles have broken (triclast.measures.yield_point)
    from fractions import Fraction

    y = measures.yield_point(sim.effect("fracture").history, Fraction(5, 100))
    pts = [{"stress": p["stress"], "void_ratio": float(p["void_ratio"])} for p in curve]
    assert float(row["stress_yield"]) == y["stress"]
    early = cal.shape_from(float(e0), y["stress"], pts)["early"]
    assert (row["early_yield"] == "") if early is None else float(row["early_yield"]) == pytest.approx(early)
    assert {r["verdict_yield"] for r in table} <= {"steep, then level", "no compression", "dilates", "steepening",
                                                    "about straight"}
    # the flow totals explain the fall: in - out is the solid the window gained
    flow = ens.read_task_csv(out, "m2_a3_seed0001", "flow")
    assert float(row["in_top"]) - float(row["out_bottom"]) == pytest.approx(flow[-1]["solid"] - flow[0]["solid"]
                                                                            + flow[0]["in_top_whole"] + flow[0]["in_top_fragments"]
                                                                            - flow[0]["out_bottom_whole"] - flow[0]["out_bottom_fragments"])


def test_task_key_covers_extras_and_options():
    base = Scene(nx=3, ny=3, iterations=5, fracture=False)
    plain, = ens.make_tasks(base, [0])
    flow, = ens.make_tasks(base, [0], extras=("flow",))
    opt, = ens.make_tasks(base, [0], options={"paper": {"fig4": False}})
    assert len({plain.key, flow.key, opt.key}) == 3
    assert plain.key == ens.make_tasks(base, [0])[0].key  # a plain task's key is what it always was
    with pytest.raises(Exception, match="unknown extra measure"):
        ens.make_tasks(base, [0], extras=("volume",))


def test_the_compression_error_is_on_the_passes_the_reading_leaves_for_the_compression():
    run = {"I_pass": 230, "I_init+pass": 1230}
    # 1000 + 230 is 3 % off 1193, but 230 passes are 19 % more than the 193 the reading leaves
    assert abs(math.log(1230 / 1193)) < 0.04
    assert cal.compression_error(1230.0, "init+pass", run) == pytest.approx(math.log(230 / 193))
    assert cal.compression_error(1150.0, "init+level", run) == pytest.approx(abs(math.log(150 / 193)))
    assert cal.compression_error(600.0, "pass", run) == pytest.approx(abs(math.log(600 / 1193)))


def test_shape_verdict_thresholds():
    assert cal.shape_verdict(0.7, 0.03, 0.8) == "steep, then level"
    assert cal.shape_verdict(0.7, 0.03, 0.5) == "about straight"  # too few seeds agree
    assert cal.shape_verdict(0.9, 0.015, 1.0) == "about straight"  # a fall too small to call a shape
    assert cal.shape_verdict(None, -0.05, 0.0) == "dilates"
