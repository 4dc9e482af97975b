"""The figures of `triclast calibrate --study shape` obey the house rules (issue 26), as the paper's do.

Each is a PDF beside a 300 dpi PNG; no title or caption in the picture (the
caption is in ``plots/shape.md``, and in docs/calibration.md for the copies
in docs/img); every formula in mathtext (the patterns of
tests/test_figure_notation.py); an x and a y label for every panel (its
own, its column's or row's, or the grid's), lengths and areas in $d_0$;
one legend, outside every panel, so that it crosses no curve.  Drawn on a
tiny study: a 2 x 2 grid of (m, a), two seeds each.
"""

import matplotlib
import matplotlib.transforms

matplotlib.use("Agg")

import pytest

import figure_rules
from triclast.cli import main

#: the grids of panels (rows m, columns a) and the maps
GRIDS = ("shape_curves_fixed", "shape_curves_moving", "shape_curves_whole", "shape_normalised", "shape_flow")
FIGURES = (*GRIDS, "shape_map")


@pytest.fixture(scope="module")
def shape_study(tmp_path_factory):
    import triclast.ensemble.plots as plots

    seen = {}
    keep = plots._save

    def collect(fig, root, name, caption, captions):
        seen[name] = {**figure_rules.seen(fig), "caption": caption}
        return keep(fig, root, name, caption, captions)

    tmp = tmp_path_factory.mktemp("shape-figures")
    scene = tmp / "s.toml"
    scene.write_text("[sample]\nnx = 4\nny = 4\n[run]\niterations = 30\n")
    out = tmp / "shape"
    mp = pytest.MonkeyPatch()
    mp.setattr(plots, "_save", collect)
    try:
        assert main(["calibrate", str(scene), "--study", "shape", "--seeds", "0:2", "--m", "2,3", "--a", "0,3",
                     "--target-triangles", "120", "--jobs", "1", "--out", str(out), "--quiet"]) == 0
    finally:
        mp.undo()
    return out, seen


def test_every_figure_is_a_pdf_beside_a_300_dpi_png(shape_study):
    out, seen = shape_study
    figure_rules.assert_pdf_beside_a_300_dpi_png(out / "plots", FIGURES, seen)


def test_no_caption_or_title_in_the_picture_but_in_the_page(shape_study):
    out, seen = shape_study
    figure_rules.assert_captions_in_the_page((out / "plots" / "shape.md").read_text(), seen)


def test_no_figure_writes_a_formula_in_ascii(shape_study):
    _, seen = shape_study
    bad = figure_rules.ascii_maths(seen)
    assert not bad, f"ASCII maths in the shape study's figures or captions (write it as mathtext, $...$): {bad}"


def _labelled(fig, which):
    """Every panel has an x (y) label: its own, one of its column's (row's), or the grid's."""
    own = "xlabel" if which == "x" else "ylabel"
    grid = fig["supxlabel"] if which == "x" else fig["supylabel"]
    if grid:
        return True
    for p in fig["panels"]:
        line = [q for q in fig["panels"] if (abs(q["box"].x0 - p["box"].x0) if which == "x" else abs(q["box"].y0 - p["box"].y0)) < 1e-6]
        if not any(q[own] for q in line):
            return False
    return True


def test_every_panel_has_labelled_axes_with_their_units(shape_study):
    _, seen = shape_study
    for name, fig in seen.items():
        assert _labelled(fig, "x") and _labelled(fig, "y"), f"{name}: a panel without an x or a y label"
    for name in GRIDS:
        fig = seen[name]
        assert len(fig["panels"]) == 4 and fig["supxlabel"] and fig["supylabel"]
        assert r"\sigma" in fig["supxlabel"]
    # an area is in d0^2; the void ratio and the stress ratios have no unit
    assert "$A/d_0^2$" in seen["shape_flow"]["supylabel"]
    assert "$e - e_0$" in seen["shape_normalised"]["supylabel"]


def test_one_legend_outside_every_panel(shape_study):
    _, seen = shape_study
    for name in GRIDS:
        fig = seen[name]
        assert len(fig["legends"]) == 1 and not any(p["legend"] for p in fig["panels"]), name
        box = fig["legends"][0]
        over = [p for p in fig["panels"] if box.overlaps(p["extent"])]
        assert not over, f"{name}: the legend lies over {len(over)} panels"
        assert any("median" in t for t in fig["legend_texts"]) and any("5-95 %" in t for t in fig["legend_texts"])
    # the band's seeds are counted in the legend, the readings named as the captions name them
    assert "5-95 % of the 2 seeds" in seen["shape_curves_fixed"]["legend_texts"]
    assert {"moving window: median", "whole sample: median"} <= set(seen["shape_normalised"]["legend_texts"])


def test_the_captions_name_the_stop_rule_of_the_runs(shape_study):
    _, seen = shape_study
    for name in GRIDS:
        assert "120 triangles" in seen[name]["caption"] and "2083" not in seen[name]["caption"], name
    assert "at 120 triangles" in seen["shape_map"]["caption"]


def test_the_checks_see_a_caption_and_an_unlabelled_panel():
    # what the figures burnt in before (a title over the grid, a caption under it) is caught
    for old in ("Change of the void ratio against the position in each run's log-stress range: median of the seeds, "
                "band 5-95 % (fixed window)",
                r"$x = \log(\sigma/\sigma_1) / \log(\sigma_\mathrm{end}/\sigma_1)$ for each run ($\sigma_1$: its first "
                r"pass; $\sigma_\mathrm{end}$: its last level). A 'steep, then level' curve falls left of the grey line "
                "at 1/2 and is flat right of it."):
        assert figure_rules.words(old) > figure_rules.MAX_WORDS
    panel = {"box": matplotlib.transforms.Bbox([[0, 0], [1, 1]]), "xlabel": "", "ylabel": "$e$"}
    fig = {"supxlabel": "", "supylabel": "", "panels": [panel]}
    assert not _labelled(fig, "x") and _labelled(fig, "y")
