"""R16: the failure probability (and its inverse, the first-pass stress of R17)."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from triclast.effects.fracture import Fracture
from triclast.effects.weibull import effective_c, failure_probability, first_stress
from triclast.errors import SceneError


@pytest.mark.parametrize(
    "s, c, r, m, a, s0",
    [
        (1.0, 3, 0, 3.0, 3.0, 1.0),
        (2.5, 4, 1, 3.0, 3.0, 1.0),
        (0.7, 6, 5, 2.0, 1.5, 0.5),
        (10.0, 12, 9, 5.0, 0.0, 2.0),
        (1.3, 5, 2, 10.0, 3.0, 1.0),
    ],
)
def test_values_follow_the_formula(s, c, r, m, a, s0):
    d2 = 2.0**-r                                       # (d / d0)**2 = 2**-r (R1)
    expected = 1 - math.exp(-d2 * (s / s0) ** m / (c - 2) ** a)
    pf = failure_probability(s, c, r, m, a, s0)
    assert pf == pytest.approx(expected, rel=1e-12)
    # and bit for bit the contract's float64 expression
    assert pf == -math.expm1(-math.ldexp((s / s0) ** m / (c - 2) ** a, -r))


def test_known_value():
    # x = 2**-1 * 2**3 / 2**3 = 1/2
    assert failure_probability(2.0, 4, 1, 3.0, 3.0) == -math.expm1(-0.5)
    assert failure_probability(2.0, 4, 1, 3.0, 3.0) == pytest.approx(0.3934693402873666, rel=1e-15)


@pytest.mark.parametrize("c", [0, 1, 2])
def test_fewer_than_three_contacts_use_ten(c):
    assert effective_c(c) == 10
    for s in (0.5, 1.0, 3.0):
        assert failure_probability(s, c, 2, 3.0, 3.0) == failure_probability(s, 10, 2, 3.0, 3.0)
        assert failure_probability(s, c, 2, 3.0, 3.0) < failure_probability(s, 3, 2, 3.0, 3.0)
        assert first_stress(0.3, c, 2, 3.0, 3.0) == first_stress(0.3, 10, 2, 3.0, 3.0)


def test_three_or_more_contacts_used_as_they_are():
    assert [effective_c(c) for c in (3, 4, 9, 10, 11)] == [3, 4, 9, 10, 11]
    assert failure_probability(1.0, 11, 0, 3.0, 3.0) < failure_probability(1.0, 10, 0, 3.0, 3.0)


def test_limits():
    assert failure_probability(0.0, 3, 0, 3.0, 3.0) == 0.0
    assert failure_probability(1e-300, 3, 0, 3.0, 3.0) == 0.0
    assert failure_probability(1e300, 3, 0, 3.0, 3.0) == 1.0       # (1e300)**3 overflows
    assert failure_probability(math.inf, 3, 0, 3.0, 3.0) == 1.0
    assert failure_probability(1.0, 10, 0, 3.0, 1000.0) == 0.0      # 8**1000 overflows
    # both powers overflow: the logarithms decide, x = exp(3 ln 1e300 - 1000 ln 8)
    x = math.exp(3 * math.log(1e300) - 1000 * math.log(8))
    assert failure_probability(1e300, 10, 0, 3.0, 1000.0) == pytest.approx(-math.expm1(-x), rel=1e-9)
    assert failure_probability(1e300, 10, 0, 1.0, 1000.0) == 0.0
    assert failure_probability(1e300, 3, 2000, 3.0, 3.0) == 1.0


@settings(max_examples=400, deadline=None)
@given(
    st.floats(0, 1e308),
    st.integers(0, 40),
    st.integers(0, 80),
    st.floats(0.1, 60),
    st.floats(0, 60),
)
def test_always_a_probability(s, c, r, m, a):
    pf = failure_probability(s, c, r, m, a)
    assert not math.isnan(pf)
    assert 0.0 <= pf <= 1.0
    assert failure_probability(s * 2, c, r, m, a) >= pf     # more stress, no less likely
    if r < 80:
        assert failure_probability(s, c, r + 1, m, a) <= pf  # smaller, no more likely


@settings(max_examples=200, deadline=None)
@given(st.floats(1e-9, 0.999), st.integers(0, 20), st.integers(0, 20), st.floats(0.5, 10), st.floats(0, 6))
def test_first_stress_inverts_the_probability(u, c, r, m, a):
    s = first_stress(u, c, r, m, a)
    assert math.isfinite(s) and s > 0
    assert failure_probability(s, c, r, m, a) == pytest.approx(u, rel=1e-9)


@pytest.mark.parametrize(
    "kw",
    [
        {"m": 0, "a": 3},
        {"m": -1, "a": 3},
        {"m": math.nan, "a": 3},
        {"m": 3, "a": -0.5},
        {"m": 3, "a": math.inf},
        {"m": 3, "a": 3, "s0": 0},
        {"m": "3", "a": 3},
        {"m": 3, "a": 3, "eps": -1},
        {"m": 3, "a": 3, "eps": "a millionth"},
        {"m": 3, "a": 3, "max_passes": -1},
        {"m": 3, "a": 3, "max_stress": 0},
        {"m": 3, "a": 3, "max_triangles": 0},
        {"m": 3, "a": 3, "stress": -2.0},
    ],
)
def test_bad_parameters_are_scene_errors(kw):
    with pytest.raises(SceneError):
        Fracture(**kw)
