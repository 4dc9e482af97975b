"""`triclast paper`: every figure and the report are written; interruption is marked."""

import json

import pytest

from triclast.cli import main
from triclast.measures import fractal_dimension, grading

SMALL = ["--nx", "4", "--ny", "4", "--iterations", "20", "--passes", "12", "--m", "3", "--a", "3",
         "--fig4-iterations", "200", "--fig4-period", "100", "--quiet"]


def test_paper_writes_eleven_figures_and_report(tmp_path):
    out = tmp_path / "paper"
    assert main(["paper", *SMALL, "--out", str(out), "--snapshots", "5"]) == 0
    names = {p.name for p in out.iterdir()}
    figs = sorted(n for n in names if n.startswith("fig") and n.endswith(".png"))
    assert [f[:5] for f in figs] == [f"fig{k:02d}" for k in range(1, 12)]
    for f in ("report.md", "compression.csv", "grading.csv", "slices.csv", "summary.json", "state_final.json"):
        assert f in names
    assert (out / "snapshots" / "pass_00005.json").exists()
    report = (out / "report.md").read_text()
    for k in range(1, 12):
        assert f"### Figure {k}:" in report
    assert "m = 3, a = 3" in report
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "complete"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["final"]["passes"] == 12
    rows = (out / "compression.csv").read_text().splitlines()
    assert rows[0].startswith("level,pass,stress,void_ratio")
    assert len(rows) - 1 == summary["final"]["levels"]


def test_paper_interrupted_is_marked_incomplete(tmp_path, monkeypatch):
    from triclast.simulation import Simulation

    def boom(self, *a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(Simulation, "compress", boom)
    out = tmp_path / "p"
    assert main(["paper", *SMALL, "--no-fig4", "--out", str(out)]) == 130
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted"
    assert not (out / "report.md").exists()


def test_paper_bad_option_exit_2(tmp_path, capsys):
    assert main(["paper", "--m", "-1", "--out", str(tmp_path / "x"), "--quiet"]) == 2
    assert "m" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_grading_percent_finer_and_fractal_dimension():
    from triclast.state import State

    st = State.solid(4, 10)
    rows = grading(st)
    assert rows == [(0, 1.0, 40, 100.0, 80)]  # the sub-sample [1, 6] holds half of the 80
    assert (rows[0].count, rows[0].count_sample, rows[0].percent_finer) == (40, 80, 100.0)
    # a synthetic fractal population: N(size >= d) = d**-2 exactly (sizes d_r = 2**(-r/2), N = 2**r)
    n = {0: 1, **{r: 2**r - 2 ** (r - 1) for r in range(1, 12)}}
    total = sum(n.values())
    finer, syn = total, []
    for r in range(12):
        syn.append((r, 2 ** (-r / 2), n[r], 100 * finer / total))
        finer -= n[r]
    D, (lo, hi), _ = fractal_dimension(syn)
    assert D == pytest.approx(2.0, abs=1e-9)
    assert (lo, hi) == (2 ** (-11 / 2), 2 ** -0.5)  # the unbroken size is left out of the fit


def test_paper_svg_on_request(tmp_path):
    out = tmp_path / "svg"
    assert main(["paper", *SMALL, "--no-fig4", "--svg", "--out", str(out)]) == 0
    pngs = {p.stem for p in out.glob("fig*.png")}
    svgs = {p.stem for p in out.glob("fig*.svg")}
    assert pngs == svgs and len(pngs) == 10  # figure 4's study switched off
    assert "### Figure 4:" in (out / "report.md").read_text()


def test_paper_figure4_study_in_a_second_process_gives_the_serial_bytes(tmp_path):
    outs = {}
    for name, extra in (("par", []), ("ser", ["--serial"])):
        outs[name] = tmp_path / name
        assert main(["paper", *SMALL, *extra, "--out", str(outs[name])]) == 0
    for f in ("fig04_periods.csv", "layers.csv", "compression.csv", "state_final.json"):
        assert (outs["par"] / f).read_bytes() == (outs["ser"] / f).read_bytes(), f
    a, b = (json.loads((outs[k] / "summary.json").read_text())["fig4"] for k in ("par", "ser"))
    a.pop("seconds"), b.pop("seconds")
    assert a == b and a["periods"] == 2 and len(a["subsample_e_first_100"]) == 100


def test_paper_background_study_is_stopped_when_the_run_is(tmp_path, monkeypatch):
    import triclast.paper as paper

    started = []
    real = paper._Background.start

    def start(scene, opt):
        bg = real(scene, opt)
        started.append(bg)
        return bg

    def boom(*a, **k):
        raise KeyboardInterrupt

    import triclast.plot

    monkeypatch.setattr(paper._Background, "start", staticmethod(start))
    monkeypatch.setattr(triclast.plot, "draw_directions", boom)  # figure 3: after the start, before the study is awaited
    big = [a if a != "200" else "100000" for a in SMALL]  # a study far longer than the run before the interrupt
    assert main(["paper", *big, "--out", str(tmp_path / "p")]) == 130
    if started and started[0] is not None:  # a machine with one CPU runs no second process
        assert started[0].proc.poll() is not None  # ended, not left running


def test_paper_runs_the_study_itself_when_the_second_process_fails(tmp_path, monkeypatch):
    import shutil
    import sys

    false = shutil.which("false")
    if false is None:
        pytest.skip("no `false` program to stand in for a Python that cannot start")
    ref = tmp_path / "ser"
    assert main(["paper", *SMALL, "--serial", "--out", str(ref)]) == 0
    monkeypatch.setattr(sys, "executable", false)  # the child exits at once, with status 1
    out = tmp_path / "failed-child"
    assert main(["paper", *SMALL, "--out", str(out)]) == 0
    assert (out / "fig04_periods.csv").read_bytes() == (ref / "fig04_periods.csv").read_bytes()
