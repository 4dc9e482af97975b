"""The fractal dimension as the field fits it: number and mass forms, a fit range chosen by a stated rule, R^2."""

import math

import pytest

from triclast.measures import FIT_MIN_R2, FIT_MIN_SIZES, fractal_dimension, fractal_fit, grading_points


def power_law(D, sizes, scale=1000):
    """Counts per generation with N(size >= d) = scale * d**-D (d = 2**(-r/2)), rounded to whole triangles."""
    N = [scale * (2 ** (r / 2)) ** D for r in range(sizes)]
    return [(r, 2 ** (-r / 2), round(N[r] - (N[r - 1] if r else 0))) for r in range(sizes)]


def test_an_exact_power_law_is_fitted_over_every_size_but_the_largest():
    fit = fractal_fit(power_law(1.5, 14))
    assert fit.D == pytest.approx(1.5, abs=1e-3)
    assert fit.sizes == 13 and fit.power_law and fit.r2 > 0.9999
    assert fit.d_max == 2 ** -0.5 and fit.d_min == 2 ** (-13 / 2)


def test_the_rule_leaves_out_a_range_that_is_no_power_law():
    # D = 2 down to generation 8, then the finest sizes are depleted (as a crushing front leaves them)
    rows = power_law(2.0, 9) + [(9, 2 ** -4.5, 3), (10, 2 ** -5, 1), (11, 2 ** -5.5, 1)]
    fit = fractal_fit(rows)
    assert fit.power_law and fit.D == pytest.approx(2.0, abs=0.02)
    assert fit.d_min >= 2 ** -4  # the depleted generations 9-11 are outside the range
    everything = fractal_dimension(rows)[0]  # a line through every size is pulled well below
    assert everything < 1.6


def test_no_range_reaches_the_threshold_then_the_best_shortest_run_is_flagged():
    # local slopes alternate 3 and 0.2: no four consecutive sizes lie on a line
    counts = [10, 30, 2, 60, 3, 150, 4, 300]
    rows = [(r, 2 ** (-r / 2), n) for r, n in enumerate(counts)]
    fit = fractal_fit(rows)
    assert fit is not None and not fit.power_law and fit.sizes == FIT_MIN_SIZES and fit.r2 < FIT_MIN_R2


def test_too_few_sizes_give_no_fit():
    assert fractal_fit([(0, 1.0, 9), (1, 2 ** -0.5, 4), (2, 0.5, 2), (3, 2 ** -1.5, 1)]) is None


def test_mass_form_is_the_area_finer_and_gives_2_minus_slope():
    rows = [(0, 1.0, 1), (1, 2 ** -0.5, 2), (2, 0.5, 4), (3, 2 ** -1.5, 8)]
    pts = grading_points(rows, "mass")
    areas = [n * 2.0 ** -r for r, _, n in rows]
    assert pts[0][1] == pytest.approx(sum(areas[1:]) / sum(areas)) and pts[-1][1] == 0.0
    # a long power law: the mass form's D approaches the number form's (finite range biases it low)
    rows = power_law(1.5, 24, scale=100)
    n, m = fractal_fit(rows, "number"), fractal_fit(rows, "mass")
    assert n.D == pytest.approx(1.5, abs=0.01) and m.D == pytest.approx(1.5, abs=0.2) and m.D < n.D
    with pytest.raises(ValueError):
        grading_points(rows, "volume")


def test_number_points_are_cumulative_from_the_largest():
    pts = grading_points([(2, 0.5, 4), (0, 1.0, 1), (1, 2 ** -0.5, 0)])
    assert pts == ((1.0, 1), (0.5, 5))  # absent sizes leave no point
    assert all(math.isfinite(d) for d, _ in pts)
