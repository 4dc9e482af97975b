"""Golden sets of load-path runs (docs/formats.md, tape.jsonl): every triangle's exact load at every pass, checked.

The fair-share sets hold no load (their files are unchanged); a load-paths
set's fracture draws carry ``load`` (R25, an exact reduced fraction) and
``f`` (R26), and ``triclast check`` compares ``load`` exactly, so an
engine is checked on this effect too.
"""

import json
import shutil
from fractions import Fraction
from pathlib import Path

import pytest

from triclast import golden
from triclast.cli import main
from triclast.effects.loads import LoadPaths
from triclast.golden import check, suite
from triclast.scene import Scene

CAVE = Path(__file__).parent.parent / "examples" / "engine-author" / "load-paths-cave.toml"


@pytest.fixture(scope="module")
def cave(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "cave"
    golden.generate(Scene.from_toml(CAVE), out)
    return golden.load(out)


def fracture_rows(g):
    return [r for r in g.draws.rows if r["purpose"] == "fracture"]


def test_every_fracture_draw_of_a_load_paths_set_holds_the_exact_load(cave):
    rows = fracture_rows(cave)
    assert rows and all("load" in r and "f" in r for r in rows)
    for r in rows:
        lam = Fraction(r["load"])
        assert r["load"] == f"{lam.numerator}/{lam.denominator}" and lam >= 0
        if lam == 0:
            assert r["f"] == 0.0 and r["outcome"] is False      # R26: no load, no fracture
    # the first pass's loads are those of the scene's start state, triangle by triangle
    start = Scene.from_toml(CAVE).build_state()
    lp = LoadPaths(start)
    lp.update()
    first = rows[:len(start)]
    assert {r["subject"]: Fraction(r["load"]) for r in first} == lp.load
    assert Fraction(first[18]["load"]) == 0 and Fraction(first[7]["load"]) == Fraction(1, 2)


def test_a_fair_share_set_holds_no_load(tmp_path):
    out = tmp_path / "s0"
    golden.generate(suite.scene("random-4x4-s0"), out)
    g = golden.load(out)
    assert not any("load" in r or "f" in r for r in g.draws.rows)
    assert "stress" not in g.manifest["scene"]["fracture"]


def _candidate(tmp_path, g, edit=None, drop=False):
    cand = tmp_path / "cand"
    cand.mkdir()
    rows = [dict(r) for r in g.draws.rows]
    if drop:
        for r in rows:
            r.pop("load", None)
    if edit is not None:
        edit(rows)
    (cand / "tape.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return cand


def test_check_compares_the_load_exactly(tmp_path, cave):
    (tmp_path / "a").mkdir()
    assert check.compare(cave, check.load_candidate(_candidate(tmp_path / "a", cave))).status == "agree"
    rows = fracture_rows(cave)
    j = next(r["i"] for r in rows if Fraction(r["load"]) > 0 and r["i"] > rows[0]["i"] + 30)

    def wrong(rs):
        lam = Fraction(rs[j]["load"]) + Fraction(1, 3)
        rs[j]["load"] = f"{lam.numerator}/{lam.denominator}"

    (tmp_path / "b").mkdir()
    rep = check.compare(cave, check.load_candidate(_candidate(tmp_path / "b", cave, wrong)))
    assert rep.status == "diverge" and rep.first.index == j and "load differs" in rep.first.what


def test_a_candidate_without_loads_is_told_they_were_not_compared(tmp_path, cave):
    (tmp_path / "c").mkdir()
    cand = _candidate(tmp_path / "c", cave, drop=True)
    code = main(["check", str(cave.path), str(cand), "--out", str(tmp_path / "out"), "--no-picture", "--quiet"])
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert code == 0 and any("load" in item for item in report["not_compared"]), report["not_compared"]


@pytest.mark.parametrize("bad", ["2/4", "-1/2", 0.5, "x"])
def test_a_candidate_load_must_be_a_reduced_fraction(tmp_path, cave, bad, capsys):
    (tmp_path / "d").mkdir()

    def edit(rs):
        k = next(i for i, r in enumerate(rs) if "load" in r)
        rs[k]["load"] = bad

    cand = _candidate(tmp_path / "d", cave, edit)
    code = main(["check", str(cave.path), str(cand), "--out", str(tmp_path / "out"), "--no-picture"])
    assert code == 2 and "load must be a reduced non-negative 'num/den'" in capsys.readouterr().err


def test_golden_stress_option_makes_a_load_paths_set(tmp_path):
    out = tmp_path / "lp"
    assert main(["golden", "random-4x4-s0", "--stress", "load-paths", "--out", str(out), "--quiet"]) == 0
    g = golden.load(out)
    assert g.manifest["scene"]["fracture"]["stress"] == "load-paths"
    assert all("load" in r for r in fracture_rows(g))
    # and naming the default writes the very files the default writes
    a, b = tmp_path / "fs", tmp_path / "default"
    assert main(["golden", "random-4x4-s0", "--stress", "fair-share", "--out", str(a), "--quiet"]) == 0
    assert main(["golden", "random-4x4-s0", "--out", str(b), "--quiet"]) == 0
    for f in sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file()):
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
    shutil.rmtree(out)
