"""No legend covers the curves it names (issue 26): figure 8b's panel (b), on spreads like the paper run's."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from triclast.paper.figures import draw_stress_factors


def drawn_points(ax):
    """Display coordinates along both curves as drawn: the step function with its corners, the exponential."""
    pts = []
    for line in ax.get_lines():
        if str(line.get_label()).startswith("_"):
            continue
        x, y = (np.asarray(v, float) for v in line.get_data())
        if line.get_drawstyle() == "steps-post":
            x, y = np.repeat(x, 2)[1:], np.repeat(y, 2)[:-1]
        # along each segment, evenly in log-log (the axes' own scale): a legend over a long flat step is caught too
        for (x0, y0), (x1, y1) in zip(zip(x[:-1], y[:-1]), zip(x[1:], y[1:])):
            t = np.linspace(0, 1, 30)
            pts.append(np.column_stack([x0 * (x1 / x0) ** t, y0 * (y1 / y0) ** t]))
    return ax.transData.transform(np.concatenate(pts))


def covered(box, pts):
    return int(((pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1) & (pts[:, 1] >= box.y0) & (pts[:, 1] <= box.y1)).sum())


SPREADS = {
    # the paper run's (2120 triangles, 1018 loaded, mean 1.56): exponential-like from 0.1, a tail to 15
    "paper-like": np.concatenate([np.random.default_rng(0).exponential(1.5, 1012) + 0.1, [9, 10, 11, 12.5, 14, 15.3]]),
    # a small loose sample: nearly all at the fair share, a few above
    "small": np.array([0.5] * 3 + [1.0] * 157 + [1.5] * 1 + [2.0] * 3),
    # everything at the fair share but one
    "narrow": np.array([1.0] * 50 + [1.25]),
}


@pytest.mark.parametrize("name", SPREADS)
def panel_b():
    # the geometry of figure 8b: a full page's width, (a) on the left
    fig, (_, ax) = plt.subplots(1, 2, figsize=(7.2, 3.6), gridspec_kw={"wspace": 0.3})
    return fig, ax


@pytest.mark.parametrize("name", SPREADS)
def test_figure_8b_legend_covers_neither_curve(name):
    fig, ax = panel_b()
    draw_stress_factors(SPREADS[name], ax)
    fig.draw_without_rendering()
    box = ax.get_legend().get_window_extent()
    pts = drawn_points(ax)
    assert covered(box, pts) == 0, f"{name}: the legend covers {covered(box, pts)} points of the curves"
    if name == "paper-like":
        # inside the axes (a corner is free); and a legend over the curves is seen: the check can fail
        assert box.x1 <= ax.get_window_extent().x1
        fig2, ax2 = panel_b()
        draw_stress_factors(SPREADS[name], ax2)
        ax2.legend(loc="upper right", fontsize=7)
        fig2.draw_without_rendering()
        assert covered(ax2.get_legend().get_window_extent(), drawn_points(ax2)) > 0
        plt.close(fig2)
    plt.close(fig)
