"""Statistical check of an ensemble (R16-R18 in distribution): two-sample KS per quantity, Holm-corrected.

An engine that cannot follow a run step by step is compared through
ensembles of seeds.  triclast against itself on other seeds shows no
difference; an engine with the wrong coordination exponent (a = 1.5 instead of 3)
is told apart, and the quantities that differ are named.
"""

import json

import pytest

from triclast import golden
from triclast.cli import main
from triclast.errors import SceneError
from triclast.golden import ensemble_check
from triclast.scene import Scene

pytest.importorskip("scipy")

BASE = dict(nx=4, ny=4, iterations=10, max_triangles=60)


def curves(seeds, **kw):
    out = []
    for s in seeds:
        files = golden.build_files(Scene(seed=s, **{**BASE, **kw}), steps=[], verify=False)
        out.append(json.loads(files["curves.json"]))
    return out


@pytest.fixture(scope="module")
def reference():
    return curves(range(0, 24))


def test_same_engine_other_seeds_shows_no_difference(reference):
    res = ensemble_check.ensemble_compare(reference, curves(range(100, 124)))
    assert res["differ"] == [], ensemble_check.ensemble_text(res)
    names = {q["name"] for q in res["quantities"]}
    assert {"first_stress", "initial_void_ratio"} <= names and any(n.startswith("void_ratio@") for n in names)
    assert all(0 <= q["p"] <= q["p_holm"] <= 1 for q in res["quantities"])


def test_wrong_coordination_exponent_is_told_apart(reference):
    res = ensemble_check.ensemble_compare(reference, curves(range(100, 124), a=1.5))
    # the compression curve (stress at given triangle counts) moves; so does the grading
    assert res["counts"] and all(f"stress@{c}" in res["differ"] for c in res["counts"]), ensemble_check.ensemble_text(res)
    assert any(n.startswith("grading_") for n in res["differ"])
    # the loose samples are made the same way: initialisation does not differ
    assert "initial_void_ratio" not in res["differ"]


def test_ensemble_command(tmp_path, reference, capsys):
    # 8 runs each: with 6, the smallest p-value a KS test gives (2 / C(12, 6)) times the quantities is above alpha (test_power...)
    for name, runs in (("ref", reference[:8]), ("cand", curves(range(50, 58), a=1.5))):
        for k, c in enumerate(runs):
            d = tmp_path / name / f"run-{k}"
            d.mkdir(parents=True)
            (d / "curves.json").write_text(json.dumps(c))
    code = main(["check", "--ensemble", str(tmp_path / "ref"), str(tmp_path / "cand"), "--out", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert code in (0, 1) and "Kolmogorov-Smirnov" in out
    assert json.loads((tmp_path / "o" / "ensemble.json").read_text())["n_ref"] == 8
    (tmp_path / "empty").mkdir()
    assert main(["check", "--ensemble", str(tmp_path / "ref"), str(tmp_path / "empty"), "--out", str(tmp_path / "o")]) == 2
    assert "at least 2 run folders" in capsys.readouterr().err


@pytest.mark.parametrize("alpha", ["0", "1", "2", "-0.1", "nan", "inf"])
def test_alpha_is_a_level_strictly_between_0_and_1(tmp_path, capsys, alpha):
    # at 0 no test can fail, at 1 every one does: refused before anything is read
    code = main(["check", "--ensemble", str(tmp_path / "ref"), str(tmp_path / "cand"), "--alpha", alpha, "--out", str(tmp_path / "o")])
    assert code == 2 and "strictly between 0 and 1" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
    with pytest.raises(SceneError, match="alpha"):
        ensemble_check.ensemble_compare([], [], alpha=float(alpha))


def _write(root, runs, scene=None):
    for k, c in enumerate(runs):
        d = root / f"run-{k}"
        d.mkdir(parents=True)
        (d / "curves.json").write_text(json.dumps(c))
        if scene is not None:
            (d / "scene.json").write_text(json.dumps(Scene(seed=k, **scene).to_dict()))


def test_runs_of_another_scene_are_refused(tmp_path, reference, capsys):
    _write(tmp_path / "ref", reference[:8], BASE)
    _write(tmp_path / "cand", reference[8:16], {**BASE, "a": 1.5})
    assert main(["check", "--ensemble", str(tmp_path / "ref"), str(tmp_path / "cand"), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "not all of one scene" in err and "fracture.a 3.0 against 1.5" in err


def test_runs_of_one_scene_say_so(tmp_path, reference):
    _write(tmp_path / "ref", reference[:8], BASE)
    _write(tmp_path / "cand", reference[8:16], BASE)
    res = ensemble_check.ensemble_compare(tmp_path / "ref", tmp_path / "cand")
    assert res["scenes"] == "scenes: all 16 runs are of one scene (seeds aside)"
    assert "scenes: all 16" in ensemble_check.ensemble_text(res)


def test_too_few_runs_to_detect_anything_is_refused_not_passed(tmp_path, reference, capsys):
    # 3 against 5: the smallest p-value a KS test can give is 2 / C(8, 3) = 0.036, above alpha 0.01
    _write(tmp_path / "ref", reference[:3])
    _write(tmp_path / "cand", reference[3:8])
    assert main(["check", "--ensemble", str(tmp_path / "ref"), str(tmp_path / "cand"), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "no difference can be detected" in err and "0.0357" in err and "no quantity differs" not in err
    assert not (tmp_path / "o" / "ensemble.json").exists()


def test_power_follows_the_exact_ks_bound():
    from scipy import stats

    for n, m in ((3, 5), (6, 6), (8, 8), (4, 9)):
        # the exact two-sided p-value at D = 1 is the smallest a KS test of these counts gives
        p = stats.ks_2samp(list(range(n)), list(range(n, n + m)), method="exact").pvalue
        assert ensemble_check.power(n, m, 1, 0.01)["p_min"] == pytest.approx(p)
    pw = ensemble_check.power(6, 6, 12, 0.01)
    assert not pw["detectable"] and pw["runs_needed"] == 7  # 2 / C(14, 7) * 12 < 0.01 < 2 / C(12, 6) * 12
    assert ensemble_check.power(8, 8, 12, 0.01)["detectable"]
    assert "differ in size" in ensemble_check.power(20, 30, 12, 0.01)["note"]


def test_without_scipy_one_line_names_the_extra(monkeypatch, reference):
    import sys

    monkeypatch.setitem(sys.modules, "scipy", None)
    with pytest.raises(SceneError, match=r"triclast\[stats\]"):
        ensemble_check.ensemble_compare(reference[:4], reference[4:8])
