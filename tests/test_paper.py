"""`triclast paper`: every figure and the report are written; interruption is marked."""

import json

import pytest

from triclast.cli import main
from triclast.measures import fractal_dimension, grading

SMALL = ["--nx", "4", "--ny", "4", "--iterations", "20", "--passes", "12", "--m", "3", "--a", "3",
         "--fig4-iterations", "200", "--fig4-period", "100", "--quiet"]


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper") / "paper"
    assert main(["paper", *SMALL, "--out", str(out), "--snapshots", "5"]) == 0
    return out


def test_paper_writes_eleven_figures_and_report(small_run):
    out = small_run
    names = {p.name for p in out.iterdir()}
    figs = sorted(n for n in names if n.startswith("fig") and n.endswith(".png"))
    assert sorted({f[:5] for f in figs}) == [f"fig{k:02d}" for k in range(1, 12)]
    assert {"fig07b_work_equation.png", "fig09b_readings.png", "fig09c_from_yield.png", "fig10b_fractal.png",
            "fig10c_fractal_vs_stress.png", "fig11b_porosity_by_height.png"} <= set(figs)
    for f in ("report.md", "compression.csv", "grading.csv", "slices.csv", "summary.json", "state_final.json",
              "flow.csv", "readings.csv", "grading_history.csv", "work_equation.csv", "fractal_history.csv",
              "slices_full.csv", "slices_1d0.csv", "settlement.csv", "subsample_fractures.csv",
              "implicit_grading.csv", "implicit_grading_history.csv"):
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


def test_paper_refuses_a_hand_made_scene_before_writing(tmp_path, capsys):
    # figure 1 is the solid array and the implicit model divides its nx x ny squares: a hand-made sample has
    # neither (the report said "10 x 10 solid array, 200 triangles" of a one-triangle sample)
    scene = tmp_path / "hand.toml"
    scene.write_text("[sample]\nwidth = 4\nheight = 4\ntriangles = [{ p = [1, 0], q = [1, 1], r = [0, 0] }]\n")
    assert main(["paper", str(scene), "--out", str(tmp_path / "p"), "--quiet"]) == 2
    assert "hand-made sample (sample.triangles) runs with triclast init" in capsys.readouterr().err
    assert not (tmp_path / "p").exists()
    from triclast import paper
    from triclast.errors import SceneError
    from triclast.scene import load_scene

    with pytest.raises(SceneError, match="solid array"):
        paper.run.check_scene(load_scene(scene))


def test_grading_percent_finer_and_fractal_dimension():
    from triclast.state import State

    st = State.solid(4, 10)
    rows = grading(st)
    assert rows == [(0, 1.0, 40, 100.0, 80)]  # the sub-sample [1, 6] holds half of the 80
    assert (rows[0].count, rows[0].count_sample, rows[0].percent_finer) == (40, 80, 100.0)
    # a synthetic fractal population: N(size >= d) = d**-1.5 (sizes d_r = 2**(-r/2), N = 2**(0.75 r)), rounded
    N = [round(1000 * 2 ** (0.75 * r)) for r in range(12)]
    n = {r: N[r] - (N[r - 1] if r else 0) for r in range(12)}
    total = sum(n.values())
    finer, syn = total, []
    for r in range(12):
        syn.append((r, 2 ** (-r / 2), n[r], 100 * finer / total))
        finer -= n[r]
    D, (lo, hi), _ = fractal_dimension(syn)
    assert D == pytest.approx(1.5, abs=1e-3)
    assert (lo, hi) == (2 ** (-11 / 2), 2 ** -0.5)  # the unbroken size is left out of the fit


def test_every_figure_is_a_pdf_beside_a_300_dpi_png_without_its_caption(small_run):
    from PIL import Image

    pngs = {p.stem for p in small_run.glob("fig*.png")}
    assert pngs == {p.stem for p in small_run.glob("fig*.pdf")} and len(pngs) == 18
    assert not list(small_run.glob("fig*.svg"))  # on request only
    for stem in pngs:
        assert (small_run / f"{stem}.pdf").read_bytes().startswith(b"%PDF")
        assert Image.open(small_run / f"{stem}.png").info["dpi"] == pytest.approx((300, 300), abs=0.01)
    # figure 3 is the same drawing whatever the scene: the captioned run's (below) is taller by its caption
    run = json.loads((small_run / "run.json").read_text())
    assert {f"{stem}.pdf" for stem in pngs} <= set(run["files"])  # listed, so that --force may replace them


def test_report_embeds_every_figure_with_its_caption_and_links_the_docs(small_run):
    from triclast.paper.report import docs_folder, link_docs

    report = (small_run / "report.md").read_text()
    summary = json.loads((small_run / "summary.json").read_text())
    docs = docs_folder(small_run)
    assert docs is not None  # the tests run from a checkout
    assert list(summary["captions"]) == list(summary["figures"]) and len(summary["figures"]) == 18
    for n, png in summary["figures"].items():
        stem = png[:-4]
        caption = summary["captions"][n]
        assert "](" + png + ")" in report and report.count(f"![Fig. {n}. ") == 1  # the picture, with alternative text
        assert f"*Fig. {n}.* " in report and f"([PDF]({stem}.pdf))" in report
        assert link_docs(caption, docs) in report  # whole, a page of the docs it cites as a link
    assert "$P_s = \\exp(-(\\sigma/\\sigma_0)^m)$" in report  # formulas as maths, not ASCII
    assert "MODEL.md" not in report and "exp(-(σ/σ0)^m)" not in report
    # the docs it cites are links that resolve from the run folder (this checkout's docs)
    import re

    links = re.findall(r"\]\(([^)]*docs/[\w-]+\.md)\)", report)
    assert any(link.endswith("docs/model.md") for link in links) and any(link.endswith("calibration.md") for link in links)
    for link in links:
        assert (small_run / link).resolve().is_file(), link


def test_paper_svg_and_captions_on_request(tmp_path, small_run):
    from PIL import Image

    out = tmp_path / "svg"
    assert main(["paper", *SMALL, "--no-fig4", "--svg", "--png-captions", "--out", str(out)]) == 0
    pngs = {p.stem for p in out.glob("fig*.png")}
    svgs = {p.stem for p in out.glob("fig*.svg")}
    assert pngs == svgs == {p.stem for p in out.glob("fig*.pdf")} and len(pngs) == 17  # figure 4's study switched off
    report = (out / "report.md").read_text()
    assert "### Figure 4:" in report and "[SVG](fig03_directions.svg)" in report
    # the caption burnt into the PNG only: the same drawing, taller by its caption; the PDF without it
    bare, captioned = (Image.open(d / "fig03_directions.png").size for d in (small_run, out))
    assert captioned[0] == bare[0] and captioned[1] > bare[1] + 2 * 8 / 72 * 300
    assert (out / "fig03_directions.pdf").read_bytes() == (small_run / "fig03_directions.pdf").read_bytes()


def test_report_explains_figure_9_by_the_flow_and_names_no_unset_stop_rule(small_run):
    out = small_run
    report = (out / "report.md").read_text()
    summary = json.loads((out / "summary.json").read_text())
    assert "stress None" not in report and "stop after 12 passes" in report
    flow = summary["analysis"]["this"]["flow"]
    assert f"{flow['in_top']:.3f} d0² came in at the top" in report
    assert "- Why:" in report and "Figure 7b" in report
    from triclast.paper.report import fit_text

    fit = summary["final"]["fractal"]["number"]
    if fit:
        assert fit_text(fit) in report
    # every statement of the form "Paper: ..." is a quotation
    assert all(line.startswith('- Paper: "') for line in report.splitlines() if line.startswith("- Paper:"))


def test_the_work_equation_is_eq4_on_the_subsamples_own_fractures_with_K_fitted_to_the_area_total(small_run):
    import math

    from triclast.paper.analysis import read_run

    run = read_run(small_run)
    we, sf, curve = run["work_equation"], run["subsample_fractures"], run["curve"]
    e0 = run["readings"][0]["fixed"]
    assert len(we) == len(sf) == len(curve)
    W = 0.0
    for w, f, p in zip(we, sf, curve):
        assert w["e_area"] == pytest.approx(p["void_ratio"], abs=1e-15)
        assert w["fractures"] == f["fractures"] <= p["fractures"]  # the sub-sample's own, not the sample's
        W += math.fsum(n * 2 ** (-r / 2) for r, n in f["by_generation"].items()) / p["stress"]
    K = json.loads((small_run / "summary.json").read_text())["analysis"]["this"]["work"]["K"]
    if we[-1]["e_area"] < e0:
        # equation 4 integrated: ln((1 + e) / (1 + e0)) = -K W, and K makes the totals agree
        assert K > 0 and we[-1]["e_work"] == pytest.approx(we[-1]["e_area"], abs=1e-12)
        assert math.log((1 + we[-1]["e_work"]) / (1 + e0)) == pytest.approx(-K * W, rel=1e-9)
    else:
        assert K is None and all(w["e_work"] is None for w in we)


def test_figure_7b_why_says_which_curve_makes_half_its_change_first_here_not_a_fixed_story(small_run):
    from triclast.paper.report import work_equation_why

    later = work_equation_why({"half_area_at": 0.85, "half_work_at": 0.82})
    assert "the area-based curve makes half its change later than the work equation's (85 % against 82 %" in later
    assert "Both make half their change in the second half" in later
    seeds = [{"half_area_at": 0.6, "half_work_at": 0.7}, {"half_area_at": 0.4, "half_work_at": 0.6},
             {"half_area_at": 0.9, "half_work_at": 0.8}, {"half_area_at": None, "half_work_at": None}]
    earlier = work_equation_why(seeds[1], seeds)
    assert "earlier than the work equation's (40 % against 60 %" in earlier
    assert "earlier in 2 of the 3 seeds with a K (1 without)" in earlier and "second half" not in earlier
    assert "no K" in work_equation_why(seeds[3])
    # the report's own figure 7b says what this run's curves do
    work = json.loads((small_run / "summary.json").read_text())["analysis"]["this"]["work"]
    report = (small_run / "report.md").read_text()
    section = report[report.index("### Figure 7b"):report.index("### Figure 8")]
    if work["K"] is None:
        assert "no K" in section
    else:
        order = "earlier than" if work["half_area_at"] < work["half_work_at"] else "later than" \
            if work["half_area_at"] > work["half_work_at"] else "at the same point as"
        assert f"makes half its change {order} the work equation's" in section


def test_paper_seeds_bands_spread_and_a_resume_of_the_seeds(tmp_path, capsys, monkeypatch):
    out = tmp_path / "s"
    args = ["paper", *SMALL, "--no-fig4", "--seeds", "3:6", "--out", str(out)]
    assert main(args) == 0
    tasks = sorted(p.name for p in (out / "seeds" / "tasks").iterdir())
    assert tasks == ["seed0004", "seed0005"]  # seed 3 is the run of --out itself
    for t in tasks:
        run = json.loads((out / "seeds" / "tasks" / t / "run.json").read_text())
        assert run["status"] == "complete"
        assert (out / "seeds" / "tasks" / t / "flow.csv").exists()
        assert not list((out / "seeds" / "tasks" / t).glob("*.png"))  # data only
    summary = json.loads((out / "summary.json").read_text())
    assert summary["seed"] == 3 and summary["analysis"]["seeds"] == [3, 4, 5]
    assert summary["analysis"]["spread"]["triangles"]["n"] == 3
    report = (out / "report.md").read_text()
    assert "## Spread over the seeds" in report and "| triangles at the stop |" in report
    # every spread says over how many seeds (the table's n column, and "(5-95 %: a to b, n seeds)" in the text)
    import re

    table = [line for line in report.splitlines() if line.startswith("| ") and not line.startswith("| measure")]
    assert table and all(re.search(r"\| [1-3] \|$", line) for line in table)
    spreads = re.findall(r"\(5-95 %: [^)]*\)", report)
    assert spreads and all(re.search(r", [1-3] seeds\)$", sp) for sp in spreads)
    # the seeds' data are those of plain single-seed runs (data only: no pictures needed to compare)
    from triclast.paper import PaperOptions, reproduce
    from triclast.runfolder import RunFolder
    from triclast.scene import Scene

    one = tmp_path / "one"
    scene = Scene.from_dict(json.loads((out / "scene.json").read_text())).replace(seed=4)
    with RunFolder(one, command="paper") as rf:
        reproduce(scene, rf, PaperOptions(fig4=False, figures=False), log=None)
    for f in ("compression.csv", "flow.csv", "state_final.json", "grading.csv"):
        assert (out / "seeds" / "tasks" / "seed0004" / f).read_bytes() == (one / f).read_bytes(), f
    # Ctrl-C in the seeds' stage: resumed from the checkpoint written when seed 3's compression ended,
    # the complete seed is not run again and the files are those of the uninterrupted run
    import triclast.paper.run as paper_run

    real, calls = paper_run.seed_task, []

    def stop_at_the_second(task, root):
        calls.append(task.name)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(task, root)

    monkeypatch.setattr(paper_run, "seed_task", stop_at_the_second)
    cut = tmp_path / "cut"
    assert main(["paper", *SMALL, "--no-fig4", "--seeds", "3:6", "--out", str(cut)]) == 130
    assert (cut / "checkpoint.json").exists() and json.loads((cut / "run.json").read_text())["status"] == "interrupted"
    monkeypatch.setattr(paper_run, "seed_task", lambda task, root: calls.append(task.name) or real(task, root))
    assert main(["paper", "--out", str(cut), "--resume", "--quiet"]) == 0
    assert calls == ["seed0004", "seed0005", "seed0005"]
    for f in ("compression.csv", "flow.csv", "seeds/tasks/seed0004/flow.csv", "seeds/tasks/seed0005/state_final.json"):
        assert (cut / f).read_bytes() == (out / f).read_bytes(), f
    assert main(["paper", *SMALL, "--seed", "1", "--seeds", "3:6", "--out", str(tmp_path / "x")]) == 2
    assert "disagree" in capsys.readouterr().err
    assert main(["paper", *SMALL, "--jobs", "2", "--out", str(tmp_path / "y")]) == 2
    assert "--seeds" in capsys.readouterr().err


def test_progress_bar_total_follows_the_stop_rule_and_ends_full():
    from triclast.commands.paper import StopRuleBar

    class Bar:
        def __init__(self):
            self.n, self.total, self.unit = 0, None, ""

        def set_description_str(self, s):
            self.desc = s

        def set_postfix(self, **kw):
            pass

        def refresh(self):
            pass

    bar = StopRuleBar(Bar(), passes=1193, triangles=2083)
    bar.update(1, 161, 0.5)
    assert (bar.bar.n, bar.bar.total) == (161, 2083) and "2083 triangles" in bar.bar.desc
    bar.update(230, 2120, 3.0)  # the triangle rule stopped the run: full, not 230/1193
    assert bar.bar.n == bar.bar.total == 2083
    bar = StopRuleBar(Bar(), passes=10, triangles=10**6)
    bar.update(10, 300, 1.0)
    assert (bar.bar.n, bar.bar.total) == (10, 10) and "10 passes" in bar.bar.desc
    bar = StopRuleBar(Bar(), stress=8.0)
    bar.update(1, 100, 1.0)
    bar.update(50, 900, 4.0)
    assert (bar.bar.n, bar.bar.total) == (67, 100)
    bar.finish()
    assert bar.bar.n == 100


def test_paper_figure4_study_in_a_second_process_gives_the_serial_bytes(tmp_path):
    outs = {}
    for name, extra in (("par", []), ("ser", ["--serial"])):
        outs[name] = tmp_path / name
        assert main(["paper", *SMALL, *extra, "--out", str(outs[name])]) == 0
    names = sorted(p.name for p in outs["par"].iterdir())
    assert names == sorted(p.name for p in outs["ser"].iterdir()) and "fig04_average_porosity.png" in names
    # every data file and every picture the same bytes (figure 4 is drawn last either way); the timings aside
    for f in set(names) - {"run.json", "summary.json", "report.md"}:
        assert (outs["par"] / f).read_bytes() == (outs["ser"] / f).read_bytes(), f
    a, b = (json.loads((outs[k] / "summary.json").read_text()) for k in ("par", "ser"))
    for s in (a, b):
        s.pop("seconds"), s["fig4"].pop("seconds")
    assert json.dumps(a) == json.dumps(b)  # the same keys in the same order
    assert a["fig4"]["periods"] == 2 and len(a["fig4"]["subsample_e_first_100"]) == 100
    assert list(a["figures"])[:5] == ["1", "2", "3", "4", "5"]  # the paper's order, whenever figure 4 was drawn


def test_paper_background_study_is_stopped_when_the_run_is(tmp_path, monkeypatch):
    import triclast.paper.fig4 as paper

    started = []
    real = paper.Background.start

    def start(scene, opt):
        bg = real(scene, opt)
        started.append(bg)
        return bg

    def boom(*a, **k):
        raise KeyboardInterrupt

    import triclast.plot

    monkeypatch.setattr(paper.Background, "start", staticmethod(start))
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


def test_the_report_of_a_sample_without_voids_says_so_instead_of_dividing_by_its_e0(small_run):
    # `paper --iterations 0` compresses the solid array itself (R5, R12 with no iteration): e0 = 0, and figure 9's
    # paragraph gave the excursion of e as a share of e0 (a ZeroDivisionError traceback after the whole run)
    from triclast.paper.options import PaperOptions
    from triclast.paper.report import report
    from triclast.scene import Scene

    summary = json.loads((small_run / "summary.json").read_text())
    scene = Scene.from_dict(json.loads((small_run / "scene.json").read_text()))
    story = summary["analysis"]["this"]["story"]
    assert "% of e0: panel (a) shows e" in report(scene, PaperOptions(), summary)
    story.update(e0=0.0, e_end=0.0, net=0.0, e_max=0.0, e_min=0.0, range=0.0, fall1=0.0, fall2=0.0)
    assert "The whole excursion is 0.0000, with e0 = 0 (a sample without voids): panel (a)" in report(
        scene, PaperOptions(), summary)
