"""The fractal dimension as the field fits it (docs/paper.md, "The fractal fit").

The rule: the range runs from the largest size but one to the most numerous size (finer sizes are still being
produced); the grading is a power law, with a D, only when that range spans a decade of sizes or more, its
log-log line has R² >= 0.99 and 0 < D < 2 (a grading of a plane).  Anything else is "no power law", never a D.
"""

import math

import numpy as np
import pytest

from triclast.measures import (
    D_RANGE,
    FIT_MIN_DECADES,
    FIT_MIN_R2,
    fit_range,
    fractal_bootstrap,
    fractal_dimension,
    fractal_fit,
    grading_points,
)


def power_law(D, sizes, scale=1000):
    """Counts per generation with N(size >= d) = scale * d**-D (d = 2**(-r/2)), rounded to whole triangles."""
    N = [round(scale * (2 ** (r / 2)) ** D) for r in range(sizes)]
    return [(r, 2 ** (-r / 2), N[r] - (N[r - 1] if r else 0)) for r in range(sizes)]


#: the sub-sample grading of `triclast paper` (seed 0, m = a = 3) at its 2083-triangle stop: generation, count
SEED0 = [21, 49, 69, 61, 89, 131, 154, 140, 96, 63, 28, 4]


def test_the_rule_is_the_one_docs_paper_md_states():
    assert (FIT_MIN_DECADES, FIT_MIN_R2, D_RANGE) == (1.0, 0.99, (0.0, 2.0))


def test_an_exact_power_law_over_more_than_a_decade_gives_its_D():
    fit = fractal_fit(power_law(1.5, 14))
    assert fit.power_law and fit.reason == ""
    assert fit.D == pytest.approx(1.5, abs=1e-3) and fit.r2 > 0.9999
    assert fit.d_max == 2 ** -0.5 and fit.d_min == 2 ** (-13 / 2) and fit.sizes == 13
    assert fit.decades == pytest.approx(math.log10(2 ** 6))


def test_less_than_a_decade_of_sizes_is_no_power_law_however_straight():
    # seven sizes below the largest: a factor 2**3 = 8 in d, 0.90 decade; a perfect line all the same
    fit = fractal_fit(power_law(1.5, 8))
    assert fit.r2 > 0.9999 and fit.decades < 1
    assert fit.D is None and not fit.power_law and "decade" in fit.reason
    assert fit.slope == pytest.approx(-1.5, abs=1e-2)  # the slope is kept, as a slope, not a D
    assert fractal_dimension(power_law(1.5, 8))[0] is None


def test_a_D_outside_0_to_2_is_no_power_law():
    # N(>= d) ~ d**-3 over 1.5 decades: a straight line, but no fractal grading of a plane
    fit = fractal_fit(power_law(3.0, 12, scale=10))
    assert fit.r2 > 0.999 and fit.decades > 1
    assert fit.D is None and not fit.power_law and "outside" in fit.reason
    assert fit.slope == pytest.approx(-3.0, abs=0.02)


def test_a_mass_form_with_the_area_growing_towards_the_fine_end_is_no_D_above_2():
    # three times as many triangles a generation: the area per class grows as d**-1.17 towards the fine end,
    # which would read D = 3.17
    rows = [(r, 2 ** (-r / 2), 3 ** r) for r in range(12)]
    fit = fractal_fit(rows, "mass")
    assert fit is not None and fit.decades > 1 and fit.r2 > 0.999 and fit.slope == pytest.approx(2 - 2 * math.log2(3))
    assert fit.D is None and "outside" in fit.reason


def test_the_fine_end_still_being_produced_is_left_out():
    # D = 1.5 down to generation 11, then the finest sizes are depleted (as a crushing front leaves them)
    rows = power_law(1.5, 12) + [(12, 2 ** -6, 900), (13, 2 ** -6.5, 40), (14, 2 ** -7, 2)]
    assert fit_range(rows) == (1, 11)  # the most numerous size is generation 11
    fit = fractal_fit(rows)
    assert fit.power_law and fit.D == pytest.approx(1.5, abs=0.01)
    assert fit.d_min == 2 ** -5.5


def test_the_coarse_end_leaves_out_the_largest_size_present():
    rows = [(2, 0.5, 10)] + [(r, 2 ** (-r / 2), n) for r, _, n in power_law(1.5, 14)[3:]]
    assert fit_range(rows)[0] == 3


def test_the_default_runs_grading_is_no_power_law():
    # the earlier rule read D = 0.97 (number) and 0.42 (mass) off this grading, both "power laws"
    rows = [(r, 2 ** (-r / 2), n) for r, n in enumerate(SEED0)]
    assert fit_range(rows) == (1, 6)  # generation 6 is the most numerous: 0.75 decade
    for form in ("number", "mass"):
        fit = fractal_fit(rows, form)
        assert fit.D is None and not fit.power_law and fit.decades == pytest.approx(0.75, abs=0.01)


def test_too_few_sizes_give_no_fit():
    assert fractal_fit([(0, 1.0, 9), (1, 2 ** -0.5, 4), (2, 0.5, 20)]) is None


def test_mass_form_is_the_area_per_size_class_and_gives_2_minus_slope():
    rows = [(0, 1.0, 1), (1, 2 ** -0.5, 2), (2, 0.5, 4), (3, 2 ** -1.5, 8)]
    pts = grading_points(rows, "mass")
    areas = [n * 2.0 ** -r for r, _, n in rows]
    assert [y for _, y in pts] == pytest.approx([a / sum(areas) for a in areas])
    # a power law over 3 decades: both forms give its D, the finest size included (no truncation bias per class)
    rows = power_law(1.5, 24, scale=100)
    n, m = fractal_fit(rows, "number"), fractal_fit(rows, "mass")
    assert n.D == pytest.approx(1.5, abs=0.01) and m.D == pytest.approx(1.5, abs=0.01)
    assert m.D == pytest.approx(2 - m.slope)
    with pytest.raises(ValueError):
        grading_points(rows, "volume")


def test_the_cumulative_mass_form_would_miss_a_truncated_law():
    # why the mass form is per class: A(< d)/A of a D = 1.5 law cut at its finest size is no line at all
    rows = power_law(1.5, 14)
    area = [n * 2.0 ** -r for r, _, n in rows]
    finer = [sum(area[r + 1:]) / sum(area) for r in range(len(rows) - 1)]
    x, y = np.log([d for _, d, _ in rows[1:-1]]), np.log(finer[1:])
    local = np.diff(y) / np.diff(x)  # 2 - D along the range: 0.5 everywhere for the law itself
    assert local[0] < 0.6 and local[-1] > 2.0 and np.all(np.diff(local) > 0)


def test_number_points_are_cumulative_from_the_largest():
    pts = grading_points([(2, 0.5, 4), (0, 1.0, 1), (1, 2 ** -0.5, 0)])
    assert pts == ((1.0, 1), (0.5, 5))  # absent sizes leave no point
    assert all(math.isfinite(d) for d, _ in pts)


def noisy_seeds(D, n_seeds, sizes, scale, rng):
    """Seeds whose gradings are multinomial draws around a power law with dimension D."""
    law = power_law(D, sizes, scale)
    p = np.array([n for _, _, n in law], dtype=float)
    out = []
    for _ in range(n_seeds):
        counts = rng.multinomial(int(p.sum()), p / p.sum())
        out.append([(r, d, int(c)) for (r, d, _), c in zip(law, counts)])
    return out


def test_the_bootstrap_over_seeds_brackets_the_dimension_they_were_drawn_from():
    seeds = noisy_seeds(1.2, 8, 12, 30, np.random.default_rng(4))
    b = fractal_bootstrap(seeds, resamples=400, seed=1)
    assert b["seeds"] == 8 and b["power_law_share"] == 1.0
    assert b["lo"] < 1.2 < b["hi"] and b["hi"] - b["lo"] < 0.2
    assert fractal_bootstrap(seeds, resamples=400, seed=1) == b  # its own generator, seeded: the same interval


def test_no_interval_when_some_resamples_are_no_power_law():
    # half the seeds reach a decade of sizes, half stop short: resamples of short seeds are no power law
    long_ = noisy_seeds(1.2, 4, 12, 30, np.random.default_rng(5))
    short = noisy_seeds(1.2, 4, 7, 30, np.random.default_rng(6))
    b = fractal_bootstrap(long_ + short, resamples=300, seed=2)
    assert 0 < b["power_law_share"] < 1 and b["lo"] is None and b["hi"] is None
