"""R2's coordinates are dyadic and kept exact: kernel/dyadic.py reads, writes and converts them without loss.

Every coordinate a user writes is read by ``parse`` (a dyadic rational or a
one-line refusal naming why); the state keeps ``n / 2**S`` and converts
with ``to_scaled`` (exact or refused, never truncated), ``to_fraction``,
``fmt`` (the reduced text that ``parse`` reads back) and ``to_float``
(correctly rounded, one rounding); ``float64_exact`` says exactly where a
float64 holds the value.  Each test is written against a mutant of
bench/dyadic_mutants.py that the earlier tests let through
(docs/robustness.md), every answer against Fractions.
"""

from __future__ import annotations

from fractions import Fraction as F

import pytest
from hypothesis import given
from hypothesis import strategies as st

from triclast.kernel import dyadic


@given(st.integers(-(2**80), 2**80), st.integers(0, 1200))
def test_r2_fmt_is_the_reduced_text_that_parse_reads_back(n, scale):
    text = dyadic.fmt(n, scale)
    num, den = (int(v) for v in text.split("/"))
    assert F(num, den) == F(n, 2**scale) and F(num, den).denominator == den  # reduced, denominator written
    assert dyadic.parse(text) == dyadic.to_fraction(n, scale)


def test_r2_fmt_of_an_integer_at_any_scale():
    # a value whose lowest set bit lies above the scale is an integer: its denominator is 1
    assert dyadic.fmt(8, 2) == "2/1" and dyadic.fmt(-12, 0) == "-12/1" and dyadic.fmt(3 << 70, 5) == f"{3 << 65}/1"


def test_r2_to_scaled_is_exact_or_refused():
    assert dyadic.to_scaled(F(3, 4), 2) == 3 and dyadic.to_scaled(F(-3, 4), 4) == -12
    with pytest.raises(ValueError, match="needs more than 2 fractional bits"):
        dyadic.to_scaled(F(3, 8), 2)


@given(st.integers(-(2**70), 2**70), st.integers(0, 1200))
def test_r2_to_float_is_correctly_rounded(n, scale):
    # the float nearest to n / 2**S (ties to even), as Fraction's own conversion gives it: one rounding
    assert dyadic.to_float(n, scale) == float(F(n, 2**scale))


def test_r2_to_float_of_the_smallest_subnormals_and_beyond_53_bits():
    assert dyadic.to_float(1, 1074) == 5e-324 and dyadic.to_float(1, 1075) == 0.0
    assert dyadic.to_float(3, 1075) == 1e-323  # 1.5 units of the smallest subnormal: rounded to 2 (even)
    n = (1 << 60) + (1 << 7) + 1  # just above half an ulp at 2**60: rounds up, once
    assert dyadic.to_float(n, 1100) == float(F(n, 2**1100))


def test_r2_float64_holds_zero_at_any_scale():
    assert dyadic.float64_exact(0, 0) and dyadic.float64_exact(0, 2000)


def test_r2_a_coordinate_text_of_4000_characters_is_read_and_one_more_is_refused():
    long = "0." + "0" * 3997 + "5"  # 4000 characters, 5 * 10**-3998: not dyadic, so refused for that
    assert len(long) == 4000
    with pytest.raises(ValueError, match="not a dyadic rational"):
        dyadic.parse(long)
    with pytest.raises(ValueError, match="too long"):
        dyadic.parse(long + "0")
    padded = "1" + " " * 3999  # surrounding blanks do not count
    assert dyadic.parse(padded) == 1


def test_r2_a_decimal_exponent_of_2000_is_read_and_one_more_is_refused():
    assert dyadic.parse("1e2000") == 10**2000
    assert dyadic.parse("5e-1") == F(1, 2)
    with pytest.raises(ValueError, match="decimal exponent"):
        dyadic.parse("1e2001")
    with pytest.raises(ValueError, match="decimal exponent"):
        dyadic.parse("1e-2001")  # refused for its exponent before it is expanded, not as a non-dyadic number


@pytest.mark.parametrize("bad", [True, False])
def test_r2_a_boolean_is_no_coordinate(bad):
    with pytest.raises(ValueError, match="boolean"):
        dyadic.parse(bad)


def test_r2_a_float_is_read_as_the_decimal_it_prints():
    # 0.1 is stored as a dyadic number near 1/10, but a user who writes 0.1 means one tenth: refused
    with pytest.raises(ValueError, match="not a dyadic rational"):
        dyadic.parse(0.1)
    assert dyadic.parse(0.375) == F(3, 8)
