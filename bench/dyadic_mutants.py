"""Mutation run on kernel/dyadic.py, where a coordinate becomes a dyadic integer, text or float64: do the tests kill each?

Every coordinate a user writes is read by :func:`~triclast.kernel.dyadic.parse`
(refusing what is not dyadic, and text too long to expand); the state keeps
``n / 2**S`` and converts with ``to_scaled``, ``to_fraction``, ``fmt`` and
``to_float``; and ``float64_exact`` says where float64 holds a coordinate
without rounding, which the Shapely kernel's certificate and
``State.float64_exact`` rest on.  Each mutant here is one textual change to
a copy of the package that breaks one piece of that: float64's 53-bit
significand and its exponent range at their edges, the sign, zero, the
reduced text, the exact division, the dyadic test, the refusals of
booleans, floats meant as decimals and text too long.

A mutant is run against three stages in turn, each only if the ones before
did not kill it:

1. ``doctests``: the examples of kernel/dyadic.py;
2. ``tests``: tests/test_robust_precision.py (float64_exact against a round
   trip through float, and at its edges) and test_robust_inputs.py (the
   bad-input fuzzing);
3. ``dyadic``: tests/test_dyadic_rules.py, written with this run (a kill
   there is one no earlier test made).

Usage::

    nice -n 10 python3 bench/dyadic_mutants.py [--only NAME ...] [--why]
"""

from __future__ import annotations

import argparse
import sys

import mutation
from mutation import Mutant, Sandbox

DYADIC = "triclast/kernel/dyadic.py"

TESTS = ["tests/test_robust_precision.py", "tests/test_robust_inputs.py"]
RULES = ["tests/test_dyadic_rules.py"]

# (name, what it breaks, text in the file, its replacement, why it is equivalent or None)
MUTANTS: list[Mutant] = [Mutant(*m) for m in [
    ("exact-54-bits", "float64_exact: a 54-bit significand taken as a float64",
     "    if odd.bit_length() > 53:", "    if odd.bit_length() > 54:", None),
    ("exact-52-bits", "float64_exact: a 53-bit significand refused",
     "    if odd.bit_length() > 53:", "    if odd.bit_length() >= 53:", None),
    ("exact-below-subnormal", "float64_exact: 2**-1075 taken as a float64 (below the smallest subnormal)",
     "    return -1074 <= exp and top <= 1024", "    return -1075 <= exp and top <= 1024", None),
    ("exact-smallest-refused", "float64_exact: the smallest subnormal 2**-1074 refused",
     "    return -1074 <= exp and top <= 1024", "    return -1074 < exp and top <= 1024", None),
    ("exact-overflow", "float64_exact: 2**1024 taken as a float64 (it overflows)",
     "    return -1074 <= exp and top <= 1024", "    return -1074 <= exp and top <= 1025", None),
    ("exact-largest-refused", "float64_exact: values just below 2**1024 refused",
     "    return -1074 <= exp and top <= 1024", "    return -1074 <= exp and top < 1024", None),
    ("exact-sign-kept", "float64_exact: the magnitude taken without abs (a negative n as it is)",
     "    m = abs(n)\n", "    m = n\n",
     "Python's integers are two's complement without end: -m & m is the lowest set bit of m either way, and"
     " (-m) >> tz is -(m >> tz), whose bit_length is that of m >> tz: the same tz, significand length and exponent"),
    ("exact-zero-refused", "float64_exact: 0 not a float64",
     "    if n == 0:\n        return True\n    m = abs(n)", "    if n == 0:\n        return False\n    m = abs(n)", None),
    ("to-float-by-power", "to_float: n times 2.0**-S (two roundings, and 0 past S = 1074), not one division",
     "    return n / (1 << scale) if scale >= 0 else", "    return n * 2.0**-scale if scale >= 0 else", None),
    ("fmt-not-reduced-past-scale", "fmt: the reduction stops at the lowest set bit even past the scale",
     "    k = min(tz, scale)", "    k = tz", None),
    ("fmt-unreduced", "fmt: the text not reduced (n over 2**S as it is)",
     "    k = min(tz, scale)", "    k = 0", None),
    ("to-scaled-truncates", "to_scaled: a value needing more bits than the scale truncated, not refused",
     "    if rem:\n        raise ValueError(f\"{value} needs more than",
     "    if False:\n        raise ValueError(f\"{value} needs more than", None),
    ("dyadic-test-odd", "is_dyadic: the test of a power of two made with den + 1",
     "    return den & (den - 1) == 0", "    return den & (den + 1) == 0", None),
    ("parse-bool-accepted", "parse: True and False read as 1 and 0",
     "    if isinstance(value, bool):\n        raise", "    if False:\n        raise", None),
    ("parse-float-binary", "parse: a float read as its binary value (0.1 accepted as a dyadic number near 1/10)",
     "        result = Fraction(repr(value))", "        result = Fraction(value)", None),
    ("parse-text-limit-off-by-one", "parse: a text of exactly 4000 characters refused",
     "    if len(text) > _MAX_TEXT:", "    if len(text) >= _MAX_TEXT:", None),
    ("parse-exponent-limit-off-by-one", "parse: a decimal exponent of exactly 2000 refused",
     "    if match and abs(int(match.group(1))) > _MAX_EXPONENT:",
     "    if match and abs(int(match.group(1))) >= _MAX_EXPONENT:", None),
    ("parse-negative-exponent-expanded", "parse: a huge negative decimal exponent expanded, not refused at once",
     "    if match and abs(int(match.group(1))) > _MAX_EXPONENT:",
     "    if match and int(match.group(1)) > _MAX_EXPONENT:", None),
]]


def stages(box: Sandbox) -> list[mutation.Stage]:
    """The three stages, in order (the module's docstring)."""
    return [("doctests", lambda: box.pytest([f"src/{DYADIC}"], doctests=True)), ("tests", lambda: box.pytest(TESTS)),
            ("dyadic", lambda: box.pytest(RULES))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", nargs="+", help="run only these mutants (by name)")
    ap.add_argument("--why", action="store_true", help="print the first test that failed after each kill")
    a = ap.parse_args()
    return mutation.run([m for m in MUTANTS if not a.only or m.name in a.only], stages, DYADIC,
                        prefix="triclast-dyadic-mutants-", why=a.why)


if __name__ == "__main__":
    sys.exit(main())
