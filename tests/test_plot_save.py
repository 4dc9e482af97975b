"""plot.save: the picture cropped as matplotlib's "tight" crops it, the caption wrapped inside the figure and kept."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.font_manager import FontProperties
from PIL import Image

from triclast import plot

CAPTION = ("Fig. 9 - Compression curve calculated from area (sub-sample void ratio against log stress), its change "
           "magnified, and the flow of solid area across the sub-sample's bounds that alone changes it (splitting "
           "conserves area). Shaded: 5-95 % of 8 seeds, thick line: their median.")


def _figure(legend=True):
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.5))
    for k, ax in enumerate(axes):
        ax.semilogx(np.logspace(-2, 0, 12), np.linspace(0, 1, 12) ** (k + 1), "o-", label=f"seed {k}")
        ax.set_xlabel("size d / d0 (leg length, log scale)")
        ax.set_ylabel("percentage finer (by number)")
        ax.set_title(f"({'ab'[k]}) panel")
        if legend:
            ax.legend(loc="best")
    return fig


def _ink_rows(path):
    """Indices of the image rows that hold anything darker than near-white."""
    a = np.asarray(Image.open(path).convert("L"))
    return np.nonzero((a < 200).any(axis=1))[0], a.shape


@pytest.mark.parametrize("dpi", [100, 150, 300])
def test_the_crop_is_matplotlibs_tight_crop(tmp_path, dpi):
    ours = plot.save(_figure(), tmp_path / "ours.png", dpi=dpi)
    fig = _figure()
    fig.savefig(tmp_path / "tight.png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    w1, h1 = Image.open(ours).size
    w2, h2 = Image.open(tmp_path / "tight.png").size
    assert abs(w1 - w2) <= 2 and abs(h1 - h2) <= 2, ((w1, h1), (w2, h2))


@pytest.mark.parametrize("layout", ["constrained", "tight"])
def test_a_figure_with_a_layout_engine_is_cropped_as_it_is_drawn(tmp_path, layout):
    # the engine places the axes only when the figure is drawn: a crop measured before would cut them off
    def grid():
        fig, axes = plt.subplots(2, 6, figsize=(7.2, 3.6), layout=layout)
        for ax in axes.flat:
            ax.plot([0, 1], [0, 1], label="a line")
        fig.supxlabel("position in the run's range")
        fig.legend(*axes[0][0].get_legend_handles_labels(), loc="outside upper center" if layout == "constrained" else "upper center")
        return fig

    ours = plot.save(grid(), tmp_path / "ours.png", dpi=100)
    fig = grid()
    fig.savefig(tmp_path / "tight.png", dpi=100, bbox_inches="tight")
    plt.close(fig)
    (w1, h1), (w2, h2) = Image.open(ours).size, Image.open(tmp_path / "tight.png").size
    assert abs(w1 - w2) <= 2 and abs(h1 - h2) <= 2, ((w1, h1), (w2, h2))


def test_the_caption_is_below_the_plot_inside_the_picture_and_no_wider_than_the_figure(tmp_path):
    bare = plot.save(_figure(), tmp_path / "bare.png", dpi=150)
    cap = plot.save(_figure(), tmp_path / "cap.png", caption=CAPTION, dpi=150)
    (_, h0), (w1, h1) = Image.open(bare).size, Image.open(cap).size
    assert w1 <= 8 * 150 + 2 * 0.1 * 150 + 2  # the figure's width and the padding: wrapped, not widened
    assert h1 > h0 + 2 * 8 / 72 * 150  # at least two lines of 8-point text more
    rows, (h, _w) = _ink_rows(cap)
    pad = int(0.1 * 150)
    # the last line ends at the padding (less the descent of letters it may not have): nothing cut off
    assert rows[-1] >= h - pad - 3 - 8 / 72 * 150 * 0.25 and rows[-1] < h - 1


def test_the_caption_wraps_greedily_at_words_within_the_width():
    fig = _figure(legend=False)
    fig.set_dpi(150)
    renderer = fig.canvas.get_renderer()
    width = fig.bbox.width
    text = plot._wrap(CAPTION, renderer, width, plot.CAPTION_SIZE)
    plt.close(fig)
    lines = text.split("\n")
    assert len(lines) >= 2 and " ".join(lines).split() == CAPTION.split()
    prop = FontProperties(size=plot.CAPTION_SIZE)

    def wide(s):
        return renderer.get_text_width_height_descent(s, prop, ismath=False)[0]

    for line, nxt in zip(lines, lines[1:] + [None]):
        assert wide(line) <= width + 1
        if nxt is not None:  # greedy: the next line's first word would not have fitted
            assert wide(line + " " + nxt.split()[0]) > width - 1


def test_a_caption_of_several_paragraphs_keeps_its_line_breaks():
    fig = _figure(legend=False)
    fig.set_dpi(100)
    renderer = fig.canvas.get_renderer()
    text = plot._wrap("first part\nsecond part", renderer, fig.bbox.width, plot.CAPTION_SIZE)
    plt.close(fig)
    assert text == "first part\nsecond part"


def test_a_figure_kept_open_gets_its_resolution_back(tmp_path):
    fig = _figure(legend=False)
    fig.set_dpi(72)
    plot.save(fig, tmp_path / "a.svg", caption="kept open", close=False)
    assert fig.dpi == 72 and plt.fignum_exists(fig.number)
    plot.save(fig, tmp_path / "a.png", dpi=150)
    assert not plt.fignum_exists(fig.number)


def test_save_all_writes_each_format_from_one_crop_and_the_caption_in_the_png_alone(tmp_path):
    pdf, png, svg = plot.save_all(_figure(), [tmp_path / "f.pdf", tmp_path / "f.png", tmp_path / "f.svg"], caption=CAPTION)
    assert pdf.read_bytes().startswith(b"%PDF") and b"<svg" in svg.read_bytes()[:2000]
    bare = plot.save(_figure(), tmp_path / "bare.png")
    assert Image.open(png).size[1] > Image.open(bare).size[1] + 2 * 8 / 72 * 300  # the caption, under the picture
    assert b"Compression" not in svg.read_bytes()  # SVG text is paths: a caption would show as glyphs, not as text
    # the vector files hold no caption: the same bytes as a figure saved without one
    again = plot.save_all(_figure(), [tmp_path / "g.pdf", tmp_path / "g.svg"])
    assert again[0].read_bytes() == pdf.read_bytes() and again[1].read_bytes() == svg.read_bytes()


def test_a_figure_kept_open_is_given_back_without_the_caption(tmp_path):
    fig = _figure(legend=False)
    n = len(fig.texts)
    plot.save_all(fig, [tmp_path / "a.png"], caption="kept open", close=False)
    assert len(fig.texts) == n and plt.fignum_exists(fig.number)
    plt.close(fig)


def test_vector_files_are_the_same_bytes_every_time(tmp_path):
    for k in (1, 2):
        plot.save_all(_figure(), [tmp_path / f"{k}.pdf", tmp_path / f"{k}.svg"])
    for ext in ("pdf", "svg"):
        assert (tmp_path / f"1.{ext}").read_bytes() == (tmp_path / f"2.{ext}").read_bytes(), ext
    assert b"CreationDate" not in (tmp_path / "1.pdf").read_bytes()


def test_a_formula_in_a_caption_is_never_broken_across_lines():
    fig = _figure(legend=False)
    fig.set_dpi(100)
    renderer = fig.canvas.get_renderer()
    words = "word " * 12
    text = plot._wrap(words + r"the law $P_s = \exp(-(\sigma/\sigma_0)^m)$ " + words, renderer, 250, plot.CAPTION_SIZE)
    plt.close(fig)
    assert all(line.count("$") % 2 == 0 for line in text.split("\n"))
    assert r"$P_s = \exp(-(\sigma/\sigma_0)^m)$" in text


def test_generations_get_one_distinct_colour_each():
    from matplotlib.colors import to_rgba

    cmap, norm = plot.generation_colors(11)
    colours = [cmap(norm(r)) for r in range(12)]
    assert colours[0] == to_rgba(plot.GENERATION_0) and len(set(colours)) == 12
    # neighbours are told apart (no two closer than 5 % of the RGB cube's diagonal), the unbroken triangles from their
    # halves above all (a continuous viridis scale put generations 0 and 1 at 0.18 apart, two dark purples)
    rgb = np.array(colours)[:, :3]
    steps = [float(np.linalg.norm(rgb[i + 1] - rgb[i])) for i in range(11)]
    assert min(steps) > 0.05 * np.sqrt(3) and steps[0] > 0.5
    assert norm(0.4) == norm(0) and norm(0.6) == norm(1)  # a block each, not a continuous scale


def test_a_sample_shaded_by_generation_has_a_colour_bar_of_whole_generations():
    from triclast.state import State

    st = State.solid(2, 2)
    st.split(0)
    ax = plot.draw_sample(st, colorbar=True, top_generation=3)
    cb = ax.figure.axes[-1]
    assert [t.get_text() for t in cb.get_yticklabels()] == ["0", "1", "2", "3"]
    assert cb.get_ylabel() == plot.GENERATION_LABEL
    plt.close(ax.figure)


@pytest.mark.parametrize("lo, hi, least", [(0.13, 0.9, 4), (0.46, 3.1, 4), (0.02, 1.0, 5), (1e-4, 1.0, 4)])
def test_a_log_axis_has_several_labelled_ticks_whatever_its_span(lo, hi, least):
    fig, ax = plt.subplots(figsize=(4.5, 3))
    ax.semilogx([lo, hi], [0, 1])
    plot.log_ticks(ax)
    fig.canvas.draw()
    a, b = ax.get_xlim()
    labels = [t.get_text() for t in ax.get_xticklabels() if a <= t.get_position()[0] <= b and t.get_text()]
    plt.close(fig)
    assert len(labels) >= least, labels
    assert all("$" not in t and "10^" not in t for t in labels)  # plain numbers: 0.2, 0.5, 1, ...


def test_a_log_axis_over_many_decades_labels_powers_of_ten_never_1e_plus_06():
    fig, ax = plt.subplots(figsize=(4.5, 3))
    ax.semilogx([1, 2e6], [0, 1])
    plot.log_ticks(ax)
    fig.canvas.draw()
    a, b = ax.get_xlim()
    labels = [t.get_text() for t in ax.get_xticklabels() if a <= t.get_position()[0] <= b and t.get_text()]
    plt.close(fig)
    assert labels == [f"$10^{{{k}}}$" for k in range(7)], labels
