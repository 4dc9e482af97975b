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
