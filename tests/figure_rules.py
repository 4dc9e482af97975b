"""The house rules of a saved figure, read once for the studies' figure tests.

tests/test_shape_figures.py and tests/test_study_figures.py record every
figure a study saves (:func:`seen`, taken as it is saved, since the figure
is closed afterwards) and check it against the same rules: a PDF beside a
300 dpi PNG, no title over it and no caption in it (the caption is in the
study's page, with links to both files), every formula in mathtext.
"""

import re

import pytest
from PIL import Image

from test_figure_notation import ASCII, outside_maths, texts

#: the most words (outside maths) of a label or a panel's title; a caption has more
MAX_WORDS = 14


def words(text):
    return len(outside_maths(text).split())


def seen(fig):
    """What the tests read of a figure, taken as it is saved (the figure is closed afterwards)."""
    fig.draw_without_rendering()
    panels = [ax for ax in fig.axes if ax.get_visible() and not hasattr(ax, "_colorbar")]
    return {
        "inches": tuple(float(v) for v in fig.get_size_inches()),
        "texts": texts(fig),
        "suptitle": fig.get_suptitle(),
        "supxlabel": fig.get_supxlabel(),
        "supylabel": fig.get_supylabel(),
        "panels": [{"box": ax.get_position().frozen(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
                    "extent": ax.get_window_extent().frozen(), "legend": ax.get_legend() is not None}
                   for ax in panels],
        "legends": [lg.get_window_extent().frozen() for lg in fig.legends],
        "legend_texts": [t.get_text() for lg in fig.legends for t in lg.get_texts()],
    }


def assert_pdf_beside_a_300_dpi_png(plots, figures, saved):
    """Every figure of ``figures`` was saved, as a PDF beside a 300 dpi PNG in the folder ``plots``."""
    assert set(saved) == set(figures)
    for name in figures:
        assert (plots / f"{name}.pdf").read_bytes().startswith(b"%PDF")
        assert Image.open(plots / f"{name}.png").info["dpi"] == pytest.approx((300, 300), abs=0.01)


def assert_captions_in_the_page(page, saved):
    """No title over a figure and no sentence in it; its caption in ``page`` with links to its PNG and PDF."""
    for name, fig in saved.items():
        assert fig["suptitle"] == "", f"{name}: a title over the figure ({fig['suptitle']!r}); it belongs in the caption"
        # no sentence in the picture: the longest text is an axis label or a panel's title
        wordy = [t for t in fig["texts"] if words(t) > MAX_WORDS]
        assert not wordy, f"{name}: {wordy} reads as a caption"
        assert fig["caption"] not in fig["texts"] and f"*{name}*: {fig['caption']}" in page
        assert f"]({name}.png)" in page and f"[PDF]({name}.pdf)" in page


def ascii_maths(saved):
    """The (figure, text) pairs of the figures' texts and captions that write a formula in ASCII."""
    return [(name, t) for name, fig in saved.items() for t in [*fig["texts"], fig["caption"]]
            if any(re.search(p, outside_maths(t)) for p in ASCII)]
