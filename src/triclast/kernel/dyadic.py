"""Exact dyadic coordinates: integers over a shared power of two.

A state keeps every coordinate as an integer ``n`` that stands for
``n / 2**S``; ``S`` (the state's *scale*) grows by one whenever an operation
needs one more bit (a split of an odd sum, a diagonal drop of half an odd
difference).  This module is the one place that converts between that
representation, exact fractions, text and float64.

Examples
--------
>>> parse("3/4"), parse(0.5), parse("-2")
(Fraction(3, 4), Fraction(1, 2), Fraction(-2, 1))
>>> to_scaled(parse("3/4"), 2)
3
>>> fmt(3, 2), fmt(4, 2), fmt(0, 5)
('3/4', '1/1', '0/1')
>>> float64_exact(3, 2), float64_exact((1 << 60) + 1, 0)
(True, False)
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

__all__ = [
    "parse",
    "is_dyadic",
    "denominator_bits",
    "to_scaled",
    "to_fraction",
    "fmt",
    "float64_exact",
    "to_float",
]


def is_dyadic(value: Fraction) -> bool:
    """True when the reduced denominator of *value* is a power of two.

    Parameters
    ----------
    value : fractions.Fraction
        A rational.

    Returns
    -------
    bool
        Whether *value* is n / 2**k for integers n and k >= 0.

    Examples
    --------
    >>> is_dyadic(Fraction(3, 8)), is_dyadic(Fraction(1, 10))
    (True, False)
    """
    den = value.denominator
    return den & (den - 1) == 0


def denominator_bits(value: Fraction) -> int:
    """The k in ``value = n / 2**k`` (reduced); *value* must be dyadic.

    Parameters
    ----------
    value : fractions.Fraction
        A dyadic rational (:func:`is_dyadic`).

    Returns
    -------
    int
        The bits its reduced denominator needs.

    Examples
    --------
    >>> denominator_bits(Fraction(3, 8)), denominator_bits(Fraction(6, 8)), denominator_bits(Fraction(5))
    (3, 2, 0)
    """
    return value.denominator.bit_length() - 1


# A coordinate string longer than this, or a decimal exponent beyond it, is
# refused before Fraction expands it: "1e2000000" would otherwise build a
# two-million-digit integer only to be rejected later with an error about
# int-to-string conversion limits.  2**-1100 (beyond any float64) written
# out in decimal needs about 1100 digits, so nothing a scene can use is lost.
_MAX_TEXT = 4000
_MAX_EXPONENT = 2000
_EXPONENT = re.compile(r"[eE]([+-]?\d+)\s*$")


def _refuse_huge(value: object, text: str) -> None:
    if len(text) > _MAX_TEXT:
        raise ValueError(f"a coordinate of {len(text)} characters is too long (at most {_MAX_TEXT})")
    match = _EXPONENT.search(text)
    if match and abs(int(match.group(1))) > _MAX_EXPONENT:
        raise ValueError(
            f"{value!r} has a decimal exponent beyond +-{_MAX_EXPONENT}: far outside any sample"
        )


def parse(value: object) -> Fraction:
    """Read one coordinate exactly, refusing anything that is not dyadic.

    Parameters
    ----------
    value : int, fractions.Fraction, str or float
        An ``int``, a ``Fraction``, a string ``"num/den"`` or a decimal
        string (``"0.75"``), or a finite float whose shortest decimal form is a
        dyadic rational (so ``0.5`` is accepted and ``0.1``, which a user means
        as one tenth, is refused).

    Returns
    -------
    fractions.Fraction
        The exact value.

    Raises
    ------
    ValueError
        With the reason: not a number, not finite, not dyadic, a boolean, or a text too long.

    Examples
    --------
    >>> parse("3/4"), parse(0.5), parse("-2")
    (Fraction(3, 4), Fraction(1, 2), Fraction(-2, 1))
    >>> parse(0.1)
    Traceback (most recent call last):
    ...
    ValueError: 0.1 is not a dyadic rational (its denominator 10 is not a power of two)
    """
    if isinstance(value, bool):
        raise ValueError(f"{value!r} is a boolean, not a coordinate")
    if isinstance(value, int):
        return Fraction(value)
    if isinstance(value, Fraction):
        result = value
    elif isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{value!r} is not a finite number")
        result = Fraction(repr(value))
    elif isinstance(value, str):
        text = value.strip()
        _refuse_huge(value, text)
        try:
            result = Fraction(text)
        except (ValueError, ZeroDivisionError):
            raise ValueError(f"{value!r} is not a number (write an integer, 'num/den' or a decimal)") from None
        if text.lower().lstrip("+-") in ("nan", "inf", "infinity"):
            raise ValueError(f"{value!r} is not a finite number")
    else:
        raise ValueError(f"{value!r} ({type(value).__name__}) is not a coordinate")
    if not is_dyadic(result):
        raise ValueError(
            f"{value!r} is not a dyadic rational (its denominator {result.denominator} is not a power of two)"
        )
    return result


def to_scaled(value: Fraction, scale: int) -> int:
    """The integer numerator of *value* over ``2**scale`` (must divide exactly).

    Parameters
    ----------
    value : fractions.Fraction
        A dyadic rational.
    scale : int
        The scale S.

    Returns
    -------
    int
        n with value = n / 2**S.

    Raises
    ------
    ValueError
        *value* needs more than *scale* fractional bits.

    Examples
    --------
    >>> to_scaled(Fraction(3, 4), 2), to_scaled(Fraction(3, 4), 4)
    (3, 12)
    """
    num = value.numerator << scale
    q, rem = divmod(num, value.denominator)
    if rem:
        raise ValueError(f"{value} needs more than {scale} fractional bits")
    return q


def to_fraction(n: int, scale: int) -> Fraction:
    """``n / 2**scale`` as a reduced Fraction.

    Parameters
    ----------
    n : int
        The integer at the scale.
    scale : int
        The scale S (non-negative).

    Returns
    -------
    fractions.Fraction
        n / 2**S.

    Examples
    --------
    >>> to_fraction(12, 4)
    Fraction(3, 4)
    """
    return Fraction(n, 1 << scale)


def fmt(n: int, scale: int) -> str:
    """``n / 2**scale`` as the reduced text ``num/den`` (denominator always written).

    Parameters
    ----------
    n : int
        The integer at the scale.
    scale : int
        The scale S (non-negative).

    Returns
    -------
    str
        ``"num/den"``, reduced; the form :func:`parse` reads back.

    Examples
    --------
    >>> fmt(3, 2), fmt(4, 2), fmt(-6, 3), fmt(0, 5)
    ('3/4', '1/1', '-3/4', '0/1')
    """
    if n == 0:
        return "0/1"
    tz = (n & -n).bit_length() - 1
    k = min(tz, scale)
    return f"{n >> k}/{1 << (scale - k)}"


def float64_exact(n: int, scale: int) -> bool:
    """True when ``n / 2**scale`` is exactly a float64 (53-bit significand, in range).

    Parameters
    ----------
    n : int
        The integer at the scale.
    scale : int
        The scale S.

    Returns
    -------
    bool
        Whether a float64 holds the value without rounding.

    Examples
    --------
    >>> float64_exact(3, 2), float64_exact((1 << 60) + 1, 0), float64_exact(1, 1075)
    (True, False, False)
    """
    if n == 0:
        return True
    m = abs(n)
    tz = (m & -m).bit_length() - 1
    odd = m >> tz
    exp = tz - scale  # value = odd * 2**exp
    if odd.bit_length() > 53:
        return False
    top = exp + odd.bit_length()  # value < 2**top
    return -1074 <= exp and top <= 1024


def to_float(n: int, scale: int) -> float:
    """``n / 2**scale`` correctly rounded to float64 (exact when :func:`float64_exact`).

    Parameters
    ----------
    n : int
        The integer at the scale.
    scale : int
        The scale S.

    Returns
    -------
    float
        The nearest float64.

    Examples
    --------
    >>> to_float(3, 2), to_float(3, -2), to_float((1 << 60) + 1, 0) == 2.0 ** 60
    (0.75, 12.0, True)
    """
    return n / (1 << scale) if scale >= 0 else float(n << -scale)
