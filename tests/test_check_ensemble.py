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
    for name, runs in (("ref", reference[:6]), ("cand", curves(range(50, 56), a=1.5))):
        for k, c in enumerate(runs):
            d = tmp_path / name / f"run-{k}"
            d.mkdir(parents=True)
            (d / "curves.json").write_text(json.dumps(c))
    code = main(["check", "--ensemble", str(tmp_path / "ref"), str(tmp_path / "cand"), "--out", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert code in (0, 1) and "Kolmogorov-Smirnov" in out
    assert json.loads((tmp_path / "o" / "ensemble.json").read_text())["n_ref"] == 6
    (tmp_path / "empty").mkdir()
    assert main(["check", "--ensemble", str(tmp_path / "ref"), str(tmp_path / "empty"), "--out", str(tmp_path / "o")]) == 2
    assert "at least 2 run folders" in capsys.readouterr().err
