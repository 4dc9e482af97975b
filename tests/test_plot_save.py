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


def test_the_caption_is_below_the_plot_inside_the_picture_and_no_wider_than_the_figure(tmp_path):
    bare = plot.save(_figure(), tmp_path / "bare.png", dpi=150)
    cap = plot.save(_figure(), tmp_path / "cap.png", caption=CAPTION, dpi=150)
    (_, h0), (w1, h1) = Image.open(bare).size, Image.open(cap).size
    assert w1 <= 8 * 150 + 2 * 0.1 * 150 + 2  # the figure's width and the padding: wrapped, not widened
    assert h1 > h0 + 2 * 8 / 72 * 150  # at least two lines of 8-point text more
    rows, (h, _w) = _ink_rows(cap)
    pad = int(0.1 * 150)
    assert rows[-1] >= h - pad - 3 and rows[-1] < h - 1  # the last line ends at the padding: nothing cut off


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
