"""`triclast study`: the figure-9 studies (sample size, looseness) on the ensemble mechanism."""

import csv
from fractions import Fraction

import pytest

from triclast.cli import main
from triclast.ensemble import study as st
from triclast.ensemble.calibrate import shape_from
from triclast.errors import SceneError
from triclast.measures import yield_point
from triclast.scene import Scene


def test_the_size_rule_scales_the_stop_and_the_initialisation_with_the_area():
    assert (st.size_scene(Scene(), 10).max_triangles, st.size_scene(Scene(), 10).iterations) == (2083, 1000)  # the paper's
    s = st.size_scene(Scene(), 20)
    assert (s.nx, s.ny, s.max_triangles, s.iterations, s.subsample) == (20, 20, 8332, 4000, Scene().subsample)
    assert st.size_scene(Scene(iterations=700), 20, scale_iterations=False).iterations == 700


def test_size_tasks_carry_the_scene_and_every_further_axis():
    base = Scene(m=2.0, a=0.5, s0=2.0)
    tasks = st.size_tasks(base, [4, 6], {4: [0, 1], 6: [5]}, [("a", [0.0, 3.0])])
    assert [(t.scene().nx, dict(t.params)["a"], t.seed) for t in tasks] == [
        (4, 0.0, 0), (4, 0.0, 1), (4, 3.0, 0), (4, 3.0, 1), (6, 0.0, 5), (6, 3.0, 5)]
    # what the scene file sets reaches every run (a future option, a stress model, would too)
    assert {(t.scene().m, t.scene().s0) for t in tasks} == {(2.0, 2.0)}
    assert all(set(t.extras) == set(st.EXTRAS) and t.scene().max_triangles == round(Fraction(2083, 200) * 2 * t.scene().nx ** 2)
               for t in tasks)
    with pytest.raises(SceneError):
        st.size_tasks(base, [1], {1: [0]})
    loose = st.looseness_tasks(Scene(nx=4, ny=4), [50, 200], [0, 1])
    assert [(t.scene().iterations, t.seed, t.scene().max_triangles) for t in loose] == [
        (50, 0, 333), (50, 1, 333), (200, 0, 333), (200, 1, 333)]


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "size"
    args = ["study", "size", "--sizes", "3,4", "--seeds", "0:3", "--seeds-for", "4=0:2", "--param", "a=0,3",
            "--jobs", "1", "--quiet", "--out", str(out)]
    assert main(args) == 0
    return out


def test_the_study_writes_a_row_a_run_and_a_table_by_size_and_axis(study):
    with open(study / "size_runs.csv") as fh:
        runs = list(csv.DictReader(fh))
    assert sorted((r["nx"], r["a"]) for r in runs) == sorted([("3", "0.0")] * 3 + [("3", "3.0")] * 3 + [("4", "0.0")] * 2
                                                             + [("4", "3.0")] * 2)
    with open(study / "size.csv") as fh:
        table = list(csv.DictReader(fh))
    cell = next(r for r in table if (r["nx"], r["a"], r["measure"]) == ("4", "3.0", "e0"))
    assert cell["seeds"] == "2" and cell["n"] == "2"
    assert float(cell["ci_lo"]) <= float(cell["median"]) <= float(cell["ci_hi"])
    assert (study / "size_correlations.csv").exists()
    assert {p.name for p in (study / "plots").iterdir()} >= {"size_curves.png", "size_measures.png", "size_e0.png"}


def test_a_runs_measures_are_those_of_its_files(study):
    from triclast import ensemble as ens

    with open(study / "size_runs.csv") as fh:
        run = next(r for r in csv.DictReader(fh) if r["task"] == "nx4_a3_seed0001")
    rd = ens.read_task_csv(study, "nx4_a3_seed0001", "readings")
    hist = ens.read_task_csv(study, "nx4_a3_seed0001", "history")
    assert float(run["e0"]) == rd[0]["fixed"]
    pts = [{"stress": r["stress"], "void_ratio": r["fixed"]} for r in rd[1:]]
    y = yield_point(hist, Fraction(5, 100))
    if y is None:
        assert run["early_y5"] == ""
    else:
        early = shape_from(rd[0]["fixed"], y["stress"], pts)["early"]
        assert run["early_y5"] == ("" if early is None else repr(early))
    assert float(run["net_fall"]) == rd[0]["fixed"] - rd[-1]["fixed"]


def test_the_study_refuses_what_it_sets_itself_and_unknown_sizes(tmp_path, capsys):
    assert main(["study", "size", "--param", "nx=5", "--out", str(tmp_path / "a")]) == 2
    assert "sets it itself" in capsys.readouterr().err
    assert main(["study", "size", "--sizes", "3,4", "--seeds-for", "7=0:2", "--out", str(tmp_path / "b")]) == 2
    assert "not one of --sizes" in capsys.readouterr().err
    assert main(["study", "looseness", "--iterations", "0,5", "--out", str(tmp_path / "c")]) == 2
    assert not (tmp_path / "a").exists() and not (tmp_path / "c").exists()


def test_the_size_verdict_reads_the_intervals_of_the_smallest_and_largest_size():
    def table(small, large):
        return [{"nx": 10, "measure": "early_y5", "median": small[0], "ci_lo": small[1], "ci_hi": small[2], "n": 16},
                {"nx": 20, "measure": "early_y5", "median": 0.5, "ci_lo": 0.0, "ci_hi": 1.0, "n": 16},
                {"nx": 40, "measure": "early_y5", "median": large[0], "ci_lo": large[1], "ci_hi": large[2], "n": 8}]

    assert st.size_verdict(table((0.05, 0.0, 0.2), (0.1, 0.0, 0.3)))["verdict"] == "not a finite-size effect"
    assert st.size_verdict(table((0.05, 0.0, 0.2), (0.8, 0.7, 0.9)))["verdict"].startswith("finite-size effect")
    assert st.size_verdict(table((0.05, 0.0, 0.1), (0.4, 0.3, 0.5)))["verdict"] == "changes with size, but not to the paper's shape"


def test_rank_correlations_are_spearmans():
    runs = [{"e0": e, "early": e ** 3, "net_fall": -e} for e in (0.1, 0.2, 0.15, 0.3)]
    got = {c["y"]: c for c in st.rank_correlations(runs, ys=("early", "net_fall", "flat_until"))}
    assert got["early"]["rho"] == pytest.approx(1.0) and got["net_fall"]["rho"] == pytest.approx(-1.0)
    assert got["flat_until"]["n"] == 0 and got["flat_until"]["rho"] is None


def test_the_stress_rule_runs_through_the_study_as_a_further_axis(tmp_path):
    # issue 24's comparison: fair-share against load-paths, every table split by the rule
    out = tmp_path / "rules"
    assert main(["study", "size", "--sizes", "3", "--seeds", "0:2", "--param", "stress=fair-share,load-paths",
                 "--jobs", "1", "--quiet", "--out", str(out)]) == 0
    with open(out / "size.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if r["measure"] == "net_fall"]
    assert sorted(r["stress"] for r in rows) == ["fair-share", "load-paths"] and all(r["seeds"] == "2" for r in rows)
    from triclast import ensemble as ens

    scenes = {t.name: t.scene() for t in st.size_tasks(Scene(), [3], {3: [0, 1]}, [("stress", ["fair-share", "load-paths"])])}
    assert {sc.stress_rule for sc in scenes.values()} == {"fair-share", "load-paths"}
    assert {r["task"] for r in ens.read_table(out / "ensemble.csv")} == set(scenes)


def test_a_study_panel_whose_measure_no_run_has_says_so_without_an_empty_legend(tmp_path):
    # a tiny looseness study whose runs stop before any fracture: the e0 figure's panels have no points
    import warnings

    from triclast.ensemble.executors import SerialExecutor
    from triclast.ensemble.plots import plot_study
    from triclast.ensemble.run import run_ensemble

    tasks = st.looseness_tasks(Scene(nx=3, ny=3, m=3.0, a=1.0), [2, 4], [1, 2], max_passes=40, target=24)
    rows = run_ensemble(tasks, tmp_path, SerialExecutor(), progress=False).rows
    runs = st.analyse(tmp_path, tasks, rows)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # matplotlib warns when a legend has nothing to show
        pngs = plot_study(tmp_path, "looseness", tasks, rows, runs, st.summarise(runs, ["iterations"]), "iterations",
                          "iterations")
    assert [p.name for p in pngs] == ["looseness_curves.png", "looseness_measures.png", "looseness_e0.png"]
