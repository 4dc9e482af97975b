"""The accuracy benchmark's machinery on a tiny configuration (the study itself lives in bench/)."""

import pytest

from triclast.commands.bench import bench_dir, load

pytest.importorskip("triclast.effects.fracture")


def test_bench_rows_report_what_the_runs_did():
    acc = load("accuracy")
    cfg = dict(seeds=(0, 1), iterations=30, passes=25, repeats=2)
    settings = [("exact", {}), ("rational", {}), ("stepping", {"h": 1 / 4})]
    rows = acc.run_scene(4, 4, cfg, settings, log=lambda s: None)
    by = {r["label"]: r for r in rows}
    assert set(by) == {"exact", "rational", "stepping h=1/4"}
    ex, ra, st = by["exact"], by["rational"], by["stepping h=1/4"]
    assert ex["diverged"] == 0 and ex["de_max"] == 0 and ex["overlaps"] == 0
    assert all(run["agrees_with_exact"] for run in ra["runs"]) and ra["diverged"] == 0
    assert ex["init_per_1000"]["n"] == 2 and ex["init_per_1000"]["min"] <= ex["init_per_1000"]["median"]
    # the compression splits to half units and below: a quarter step cannot follow
    assert st["diverged"] >= 1
    assert st["first_median"] is not None and st["first_median"] < max(r["ref_events"] for r in st["runs"])
    text = acc.table(rows)
    assert text.count("\n") == len(rows) + 1 and "stepping h=1/4" in text


def test_bench_command_finds_the_studies():
    assert (bench_dir() / "accuracy.py").is_file() and (bench_dir() / "speed.py").is_file()
    from triclast.cli import build_parser

    parser, _ = build_parser()
    args = parser.parse_args(["bench", "accuracy", "--out", "x", "--quick"])
    assert args.bench == "accuracy" and args.quick and args.docs is None
    args = parser.parse_args(["bench", "speed", "--out", "x", "--docs"])
    assert args.docs == "docs"


def test_bench_shapely_studies_report_fallbacks_and_divergence():
    acc = load("accuracy")
    rows = acc.run_scene(4, 4, dict(seeds=(0,), iterations=20, passes=10, repeats=1),
                         [("exact", {}), ("shapely", {}), ("shapely-float", {})], log=lambda s: None)
    by = {r["label"]: r for r in rows}
    assert by["exact"]["kernel"] is None and by["shapely"]["kernel"]["decisions"]["sweep"] > 0
    assert by["shapely"]["diverged"] == 0 and "of" in acc.table(rows).splitlines()[-2]
    # deep fragments: the certified kernel hands them to exact and agrees; plain float64 cannot
    div = acc.divergence(seeds=range(1), quick=True, log=lambda s: None)
    deep = div["deep"]
    assert deep["shapely"]["diverged"] == 0 and deep["shapely"]["same_hash"] == 1
    assert sum(deep["shapely"]["kernel"]["fallbacks"].values()) > 0
    assert deep["shapely-float"]["diverged"] == 1
    assert div["sample"]["shapely"]["diverged"] == 0
    costs = acc.kernel_costs(sizes=(4,), quick=True, log=lambda s: None)
    assert len({c["contacts"] for c in costs}) == 1  # every kernel counts the same contacts
    assert "shapely-float" in acc.divergence_table(div) and "maxfall" in acc.costs_table(costs)


def test_bench_figures_are_a_pdf_beside_a_300_dpi_png_with_their_captions_in_the_page(tmp_path):
    # docs/accuracy.md's two figures: vector beside raster, no title over them (the captions are the page's), axes in units
    from PIL import Image

    acc = load("accuracy")
    rows = acc.run_scene(4, 4, dict(seeds=(0,), iterations=10, passes=4, repeats=1), [("exact", {}), ("float-eps", {"eps": 1e-9})],
                         log=lambda s: None)
    grow = acc.growth(sizes=(4, 6), quick=True, log=lambda s: None, modes=("exact",))
    written = acc.plot(rows, grow, tmp_path)
    assert [p.name for p in written] == ["accuracy.pdf", "accuracy.png", "accuracy_growth.pdf", "accuracy_growth.png"]
    for p in written:
        if p.suffix == ".pdf":
            assert p.read_bytes().startswith(b"%PDF")
        else:
            assert Image.open(p).info["dpi"] == pytest.approx((300, 300), abs=0.01)
    assert set(acc.CAPTIONS) == {"accuracy", "accuracy_growth"}


def test_bench_legend_writes_the_settings_in_maths():
    acc = load("accuracy")
    assert acc.setting_text("float-eps", {"eps": 1e-9}) == r"float-eps, $\varepsilon = 10^{-9}$"
    assert acc.setting_text("stepping", {"h": 1 / 64}) == "stepping, $h = 1/64$"
    assert acc.setting_text("stepping", {"h": 0.1}) == "stepping, $h = 0.1$"  # not a power of two: as given
    assert acc.setting_text("shapely", {}) == "shapely"
    # one marker a setting within a mode, one colour a mode
    rows = [{"label": acc.label(m, s), "mode": m, "setting": s} for m, s in acc.SETTINGS]
    styles = acc.setting_styles(rows)
    eps = [v for k, v in styles.items() if k.startswith("float-eps")]
    assert len({m for _, m, _ in eps}) == len(eps) == 4 and len({c for c, _, _ in eps}) == 1


def test_bench_redraws_the_figures_and_the_page_from_its_results_json(tmp_path):
    # the study's results.json is kept beside the page: the figures and the results section come back without the study
    import json

    from PIL import Image

    acc = load("accuracy")
    rows = acc.run_scene(4, 4, dict(seeds=(0,), iterations=10, passes=4, repeats=1), [("exact", {}), ("stepping", {"h": 1 / 4})],
                         log=lambda s: None)
    grow = acc.growth(sizes=(4, 6), quick=True, log=lambda s: None, modes=("exact",))
    paper = acc.paper_default(settings=[("exact", {})], quick=True, log=lambda s: None)
    none = dict(runs=1, diverged=0, share=0.0, first_median=None, first_min=None, events_median=10, same_hash=1, failures=0,
                kernel=None)
    div = {"sample": {"scene": "4x4", "iterations": 10, "passes": 4, "shapely": none, "shapely-float": none},
           "deep": {"scene": "deep", "shapely": none, "shapely-float": none}}
    info = dict(acc.machine(), seconds=1.0, cpu_seconds=1.0, quick=True,
                load={"min": 1.0, "median": 2.0, "max": 3.0, "samples": 3, "period_s": 30.0})
    results = {"machine": info, "config": {"4x4": dict(seeds=[0], iterations=10, passes=4, repeats=1)}, "fracture": acc.FRACTURE,
               "rows": rows, "growth": grow, "paper": paper, "costs": [], "divergence": div}
    saved = tmp_path / "results.json"
    saved.write_text(json.dumps(results, indent=1, default=str) + "\n")
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "accuracy.md").write_text("# Accuracy\n\n<!-- results: old -->\nold numbers\n<!-- end of results -->\n\nafter\n")
    acc.redraw(saved, tmp_path / "out", docs=docs, log=lambda s: None)
    for name in ("accuracy", "accuracy_growth"):
        assert Image.open(docs / f"{name}.png").info["dpi"] == pytest.approx((300, 300), abs=0.01)
        assert (docs / f"{name}.pdf").read_bytes().startswith(b"%PDF")
    assert (docs / "accuracy" / "results.json").read_text() == saved.read_text()
    page = (docs / "accuracy.md").read_text()
    assert "old numbers" not in page and page.endswith("after\n") and "[PDF](accuracy.pdf)" in page
    assert "load average 1.0-3.0 (median 2.0)" in page and "Times are CPU time of the process" in page
