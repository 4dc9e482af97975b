"""The figures of `triclast study` obey the house rules, as the shape study's do (tests/test_shape_figures.py).

Each is a PDF beside a 300 dpi PNG (docs/paper.md shows the copies in
docs/img and links the PDFs); no title over the figure and no caption in
it (the caption is in ``plots/<study>.md``); every formula in mathtext, a
study's parameters as the docs write them (``10 x 10``, ``$a$ = 3``); an x and a y
label on every panel; a legend wherever a figure holds more than one
series, one for all the panels of a figure, outside them (the bands
keyed as the lines are); at most a page's width (7.2 in), where the
print sizes of the text are the style's.  Drawn on a tiny size study: 3 x 3 and 4 x 4 samples, a = 0 and 3,
two or three seeds each.
"""

import re

import matplotlib

matplotlib.use("Agg")

import pytest

import figure_rules
from triclast.cli import main

FIGURES = ("size_curves", "size_measures", "size_e0")


@pytest.fixture(scope="module")
def size_study(tmp_path_factory):
    import triclast.ensemble.plots as plots

    seen = {}
    keep = plots._save

    def collect(fig, root, name, caption, captions):
        seen[name] = {**figure_rules.seen(fig), "caption": caption}
        return keep(fig, root, name, caption, captions)

    out = tmp_path_factory.mktemp("study-figures") / "size"
    mp = pytest.MonkeyPatch()
    mp.setattr(plots, "_save", collect)
    try:
        assert main(["study", "size", "--sizes", "3,4", "--seeds", "0:3", "--seeds-for", "4=0:2", "--param", "a=0,3",
                     "--jobs", "1", "--quiet", "--out", str(out)]) == 0
    finally:
        mp.undo()
    return out, seen


def test_every_figure_is_a_pdf_beside_a_300_dpi_png(size_study):
    out, seen = size_study
    figure_rules.assert_pdf_beside_a_300_dpi_png(out / "plots", FIGURES, seen)


def test_no_caption_or_title_over_the_figure_but_in_the_page(size_study):
    out, seen = size_study
    figure_rules.assert_captions_in_the_page((out / "plots" / "size.md").read_text(), seen)


def test_no_figure_writes_a_formula_in_ascii(size_study):
    _, seen = size_study
    bad = figure_rules.ascii_maths(seen)
    assert not bad, f"ASCII maths in the study's figures or captions (write it as mathtext, $...$): {bad}"
    # the parameters in the docs' symbols, never the column names of the tables
    texts = [t for fig in seen.values() for t in fig["texts"] + fig["legend_texts"]]
    assert not [t for t in texts if re.search(r"\bnx\s*=|\ba=\d|size n\b", t)], texts
    assert "3 x 3, $a$ = 0 (n=3)" in seen["size_curves"]["texts"]  # a size as the docs' tables write it


def test_every_panel_has_an_x_and_a_y_label(size_study):
    _, seen = size_study
    for name, fig in seen.items():
        unlabelled = [i for i, p in enumerate(fig["panels"]) if not (p["xlabel"] and p["ylabel"])]
        assert not unlabelled, f"{name}: panels {unlabelled} without an x or a y label"
    assert all("$n_x$" in p["xlabel"] for p in seen["size_measures"]["panels"])
    assert all(r"\sigma_y" in p["xlabel"] and r"$e - e(\sigma_y)$" == p["ylabel"] for p in seen["size_curves"]["panels"])


def test_a_legend_for_every_figure_of_more_than_one_series(size_study):
    _, seen = size_study
    # every figure: one legend for all its panels, above them (it crosses no dot and no curve)
    for name in FIGURES:
        fig = seen[name]
        assert len(fig["legends"]) == 1 and not any(p["legend"] for p in fig["panels"]), name
        over = [i for i, p in enumerate(fig["panels"]) if fig["legends"][0].overlaps(p["extent"])]
        assert not over, f"{name}: the legend lies over panels {over}"
    legend = seen["size_measures"]["legend_texts"]
    assert "median and its 95 % bootstrap interval (n seeds)" in legend
    assert legend[:2] == ["one run (a seed), $a$ = 0", "one run (a seed), $a$ = 3"], legend
    assert seen["size_e0"]["legend_texts"] == ["3 x 3 (n=6)", "4 x 4 (n=4)"]  # n as the curves' legend writes it
    # the curves: a group a line over its band, and keys for what a line and a band are
    assert {"median of the seeds", "5-95 % of the seeds"} <= set(seen["size_curves"]["legend_texts"])


def test_a_figure_is_at_most_a_page_wide(size_study):
    # the style's 8-point text is sized for a figure printed at most 7.2 in wide: a wider one prints it smaller
    _, seen = size_study
    wide = {name: fig["inches"] for name, fig in seen.items() if fig["inches"][0] > 7.2 + 1e-9}
    assert not wide, f"figures wider than a page (7.2 in): {wide}"
