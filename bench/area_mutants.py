"""Mutation run on kernel/area.py, the exact areas behind R13's measures: do the tests kill each mutant?

R13's porosity profiles, void ratios and the reporters' band tables are
sums of triangle areas inside horizontal bands and rectangles, computed by
:mod:`triclast.kernel.area`: ``area_below`` and ``clip_area`` in
Fractions, ``band_areas`` and ``band_parts`` in integers over one common
denominator (a Fraction only where a division is not exact).  Each mutant
here is one textual change to a copy of the package that breaks one piece
of that: a comparison at a vertex height or a band boundary (``<`` against
``<=``), the sorting of the three heights, the formulas' squares and
denominators, the common denominator of the bounds, the exact remainder
(a truncated division), the clipping's crossing points and the band walk's
first band.

A mutant is run against three stages in turn, each only if the ones before
did not kill it:

1. ``doctests``: the examples of kernel/area.py;
2. ``tests``: tests/test_r13_r14_measures_and_stream.py and
   test_r13_subsample_flow.py (the measures that use these areas);
3. ``areas``: tests/test_r13_exact_areas.py, every function against an
   independent polygon clipper in Fractions (tests/bruteforce.py), written
   with this run (a kill there is one no earlier test made).

Usage::

    nice -n 10 python3 bench/area_mutants.py [--only NAME ...] [--why]
"""

from __future__ import annotations

import argparse
import sys

import mutation
from mutation import Mutant, Sandbox

AREA = "triclast/kernel/area.py"

TESTS = ["tests/test_r13_r14_measures_and_stream.py", "tests/test_r13_subsample_flow.py"]
AREAS = ["tests/test_r13_exact_areas.py"]

SORT_BANDS = ("        if y2 > y3:\n            y2, y3 = y3, y2\n            if y1 > y2:\n                y1, y2 = y2, y1\n"
              "        ya, yb, yc = y1 * m, y2 * m, y3 * m\n        if yc <= lo_b")
_CONTINUOUS = ("at the middle vertex both formulas give the same area (the part below is a triangle similar to the lower"
               " part, the rest the whole minus one similar to the upper part, and they meet there); the other formula"
               " divides by (yc - ya)(yc - yb), which is 0 only when yb == yc, and then y >= yc is taken first")
_CCW = ("every model triangle is stored counter-clockwise (R2), and clipping keeps the orientation, so the signed"
        " sum is never negative")

# (name, what it breaks, text in the file, its replacement, why it is equivalent or None)
MUTANTS: list[Mutant] = [Mutant(*m) for m in [
    # --- area_below
    ("below-bottom-strict", "area_below: a height at the lowest vertex not taken as 'nothing below'",
     "    if y <= ya:\n        return Fraction(0)", "    if y < ya:\n        return Fraction(0)", None),
    ("below-top-strict", "area_below: a height at the highest vertex not taken as 'everything below'",
     "    if y >= yc:\n        return Fraction(a2, 2)", "    if y > yc:\n        return Fraction(a2, 2)",
     "at y == yc the formulas give the whole area too: (yc - ya)**2 / ((yc - ya)(yb - ya)) = 1 when yb == yc (a flat"
     " top), 1 - 0 / ((yc - ya)(yc - yb)) otherwise"),
    ("below-middle-strict", "area_below: the middle vertex's height taken by the upper formula (< for <=)",
     "    if y <= yb:\n        # below the middle vertex", "    if y < yb:\n        # below the middle vertex", _CONTINUOUS),
    ("below-linear", "area_below: the lower part linear in the height, not quadratic",
     "return Fraction(a2, 2) * (y - ya) ** 2 / ((yc - ya) * (yb - ya))",
     "return Fraction(a2, 2) * (y - ya) / (yc - ya)", None),
    ("below-upper-denominator", "area_below: the upper part's denominator (yc - ya)**2, not (yc - ya)(yc - yb)",
     "(1 - Fraction((yc - y) ** 2) / ((yc - ya) * (yc - yb)))", "(1 - Fraction((yc - y) ** 2) / ((yc - ya) ** 2))", None),
    # --- clip_area
    ("clip-entry-dropped", "clipping: the crossing point where the outline enters the region dropped",
     "            if not pin:\n                out.append(cross(prev, cur))", "            if not pin:\n                pass",
     None),
    ("clip-x1-as-x0", "clip_area: the right side clipped at x0",
     "poly = _clip(poly, lambda p: p[0] <= x1, _xcut(x1))", "poly = _clip(poly, lambda p: p[0] <= x1, _xcut(x0))", None),
    ("clip-ycut-wrong-end", "clipping: a horizontal cut's crossing interpolated from the wrong end",
     "        return (p[0] + t * (q[0] - p[0]), c)", "        return (q[0] + t * (q[0] - p[0]), c)", None),
    ("clip-closed-outside", "clip_area: a point on the left side counted outside (> for >=)",
     "poly = _clip(poly, lambda p: p[0] >= x0, _xcut(x0))", "poly = _clip(poly, lambda p: p[0] > x0, _xcut(x0))",
     "a vertex on the clipping line taken as outside is replaced by the crossing of its edges with the line, which"
     " is the vertex itself (t = 0 or 1), and an edge lying on the line adds no area: the same polygon up to repeated"
     " points, the same area"),
    ("clip-no-abs", "clip_area: the signed area, not its absolute value", "    return abs(Fraction(s)) / 2",
     "    return Fraction(s) / 2", _CCW),
    ("clip-early-exit-strict", "clip_area: a triangle touching the region's left side not skipped at once",
     "if max(px, qx, rx) <= x0 or", "if max(px, qx, rx) < x0 or",
     "a triangle whose rightmost point is on x0 has no area right of it: the clip leaves a segment or a point (fewer"
     " than 3 points, area 0) or a degenerate polygon of area 0"),
    # --- band_areas
    ("bands-lcm-max", "band_areas: the bounds' common denominator the largest one, not their lcm",
     "        m = lcm(m, b.denominator)", "        m = max(m, b.denominator)", None),
    ("bands-sort-incomplete", "band_areas: the three heights not fully sorted (the last swap dropped)",
     SORT_BANDS, SORT_BANDS.replace("            if y1 > y2:\n                y1, y2 = y2, y1\n", "", 1), None),
    ("bands-first-band-bisect-left", "band_areas: a triangle starting on a boundary put in the band below it",
     "    from bisect import bisect_right\n    from math import lcm",
     "    from bisect import bisect_left as bisect_right\n    from math import lcm",
     "the triangle then takes the partial path from the band below, where its area is 0 (prev and cur both 0 there),"
     " and adds the same parts to the same bands from there on"),
    ("bands-full-strict", "band_areas: a triangle ending exactly on a boundary not taken whole (< for <=)",
     "if k >= 0 and k < nb and yc <= big[k + 1]:", "if k >= 0 and k < nb and yc < big[k + 1]:",
     "it takes the partial path instead, whose parts in that one band add up to the whole area (the other bands get"
     " 0): the same sums"),
    ("bands-start-unclamped", "band_areas: a triangle starting below the first bound walked from the last bound",
     "        kk = max(k, 0)", "        kk = k", None),
    ("bands-truncated", "band_areas: a division that is not exact truncated (no Fraction)",
     "        q, rem = divmod(num, p1)\n        return q if not rem else Fraction(num, p1)\n    num = a2 * (yc - y) ** 2 * unit",
     "        q, rem = divmod(num, p1)\n        return q\n    num = a2 * (yc - y) ** 2 * unit", None),
    ("bands-bottom-strict", "band_areas: a boundary at the lowest vertex not taken as 'nothing below'",
     "    if y <= ya:\n        return 0\n    if y >= yc:\n        return a2 * m2u",
     "    if y < ya:\n        return 0\n    if y >= yc:\n        return a2 * m2u", None),
    ("bands-top-strict", "band_areas: a boundary at the highest vertex not taken as 'everything below'",
     "    if y >= yc:\n        return a2 * m2u", "    if y > yc:\n        return a2 * m2u",
     "at y == yc the formulas give the whole area too: a2 (yc - ya)**2 unit / p1 = a2 m**2 unit when yb == yc (a flat"
     " top: p1 = (y3 - y1)**2 and yc - ya = m (y3 - y1)), and the whole minus 0 otherwise"),
    ("bands-den-single", "band_areas: the areas twice too large (the common denominator without its 2)",
     "    den = 2 * m2u * one * one", "    den = m2u * one * one", None),
    ("bands-unit-smaller", "band_areas: the integer unit 2**(2S), not 2**(2S + 4)",
     "    k2 = 2 * scale + 4", "    k2 = 2 * scale",
     "the unit only decides how often a division is exact in integers; a remainder makes the part a Fraction of the"
     " same value, so the sums are the same, only slower"),
    # --- band_parts
    ("parts-zero-listed", "band_parts: bands the triangle does not cover listed with a part of 0",
     "        if cur != prev:\n            out.append((k, cur - prev))", "        if True:\n            out.append((k, cur - prev))",
     "every band the walk visits lies across (ya, yc): it starts at the band holding the lowest vertex (or the first"
     " band, when that vertex is below it) and stops at the first boundary at or above the highest vertex, so the"
     " triangle has a part > 0 in each and cur != prev always"),
    ("parts-unclamped", "band_parts: a triangle starting below the first bound walked from the last bound",
     "    if k < 0:\n        k = 0\n    prev = below(big[k])", "    prev = below(big[k])", None),
    ("parts-full-m-once", "band_parts: the whole triangle's part m times, not m**2 times, twice its area",
     "    full = a2 * m * m", "    full = a2 * m", None),
    ("parts-upper-from-bottom", "band_parts: the upper part measured from the lowest vertex",
     "        num = a2 * (yc - y) ** 2\n        q, rem = divmod(num, p2)",
     "        num = a2 * (y - ya) ** 2\n        q, rem = divmod(num, p2)", None),
]]


def stages(box: Sandbox) -> list[mutation.Stage]:
    """The three stages, in order (the module's docstring)."""
    return [("doctests", lambda: box.pytest([f"src/{AREA}"], doctests=True)), ("tests", lambda: box.pytest(TESTS)),
            ("areas", lambda: box.pytest(AREAS))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", nargs="+", help="run only these mutants (by name)")
    ap.add_argument("--why", action="store_true", help="print the first test that failed after each kill")
    a = ap.parse_args()
    return mutation.run([m for m in MUTANTS if not a.only or m.name in a.only], stages, AREA,
                        prefix="triclast-area-mutants-", why=a.why)


if __name__ == "__main__":
    sys.exit(main())
