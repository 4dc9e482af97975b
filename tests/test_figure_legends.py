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


def test_figure_7b_a_sub_sample_whose_e_never_changes_draws_no_empty_legend(tmp_path):
    """A run whose one completed level leaves the sub-sample's e as it was: panel (b) has nothing to normalise.

    It says so, and draws no legend without entries (matplotlib warned of one).
    """
    import warnings

    from triclast.paper import PaperOptions, reproduce
    from triclast.paper.analysis import analyse, read_run
    from triclast.paper.figures import draw_all
    from triclast.runfolder import RunFolder
    from triclast.scene import Scene

    scene, opt = Scene(nx=2, ny=2, iterations=2, passes=2, seed=1), PaperOptions(fig4=False, figures=False, implicit_passes=2)
    with RunFolder(tmp_path / "p", command="paper") as rf:
        reproduce(scene, rf, opt, log=None)
        me = read_run(tmp_path / "p")
        assert len(me["curve"]) == 1 and me["work_equation"][-1]["e_area"] == me["readings"][0]["fixed"]
        drawn = {}
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            draw_all(scene, opt, lambda n, ax, name, caption, dpi=None: drawn.setdefault(name, ax.figure), rf, me, [me],
                     analyse(scene, opt, me, [me]))
    try:
        assert not [w for w in seen if "legend" in str(w.message)], [str(w.message) for w in seen]
        panel_b = drawn["fig07b_work_equation"].axes[1]
        assert panel_b.get_legend() is None
        assert [t.get_text() for t in panel_b.texts] == ["e does not change: no shape to normalise"]
    finally:
        for f in drawn.values():
            plt.close(f)
