"""Report hygiene of the seeds' bands: a band stops where fewer than half the seeds remain and says how many do."""

import math

import numpy as np


def curves():
    # four seeds stopping at different stresses (the stop rule is a triangle count)
    return [([1, 2, 4], [0.0, -0.01, -0.02]), ([1, 3, 8], [0.0, -0.02, -0.03]),
            ([1, 2, 16], [0.0, 0.0, -0.05]), ([1, 32], [0.0, -0.04])]


def test_the_band_is_cut_where_fewer_than_half_the_seeds_remain():
    from triclast.ensemble import band, defined

    grid = np.array([1.5, 6.0, 12.0, 20.0, 40.0])
    n = defined(curves(), grid)
    assert n.tolist() == [4, 3, 2, 1, 0]
    med, lo, hi = band(curves(), grid)
    assert [math.isnan(v) for v in med] == [False, False, False, True, True]  # 2 of 4 is half: still drawn
    assert med[1] == np.median([-0.02, 0.0, 0.0])  # only the three seeds still there (step curves hold their value)


def test_the_median_is_dashed_where_some_seeds_have_stopped_and_ends_with_n():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from triclast.paper.figures import _band

    fig, ax = plt.subplots()
    _band(ax, curves())
    styles = {ln.get_linestyle() for ln in ax.get_lines()}
    assert {"-", "--"} <= styles
    solid = next(ln for ln in ax.get_lines() if ln.get_linestyle() == "-")
    x = np.asarray(solid.get_xdata(), dtype=float)
    y = np.asarray(solid.get_ydata(), dtype=float)
    assert np.nanmax(x[~np.isnan(y)]) <= 4.0  # solid only while every seed is there
    notes = [t.get_text() for t in ax.texts]
    assert notes == ["n = 2 of 4"]
    plt.close(fig)
