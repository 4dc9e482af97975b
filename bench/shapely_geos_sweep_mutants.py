"""Mutation run on the GEOS sweeps of kernel/shapely_kernel.py (``sweeps="geos"``): do the tests kill each mutant?

With ``sweeps="geos"`` the certified Shapely kernel decides a fall (R7) by
GEOS's ``relate_pattern(swept, candidates, "T********")`` on the region the
falling triangle sweeps, then computes each blocker's entry drop in float64
from the vertices (:func:`~triclast.kernel.shapely_kernel.entry_float`),
trusted only where the pair's bits (the swept region's far end included)
certify that float64 and GEOS's predicates are exact; every other pair goes
to the exact sweep, counted.  Each mutant here is one textual change to a
copy of the package that breaks one piece of that path: the candidates'
whole-set profile (``ShapelyCandidates.geos``), the swept region
(``_swept``), the certificate and its fallback (``_prepare``), the box
filter and the lower bounds that order and cut the scan (``_prepare``,
``_scan``), the predicate, the entry drop and its defensive checks
(``_entry``, ``entry_float``), and the choice at equal drops and the
contacts at a drop (``_scan``, ``_first_contact_geos``,
``_contacts_at_geos``).

A mutant is run against three stages in turn, each only if the ones before
did not kill it:

1. ``tests``: the Shapely kernel's tests (tests/test_shapely_kernel.py,
   test_shapely_contacts.py; their sweep tests run in both sweep modes);
2. ``golden``: every built-in golden suite scene run in the mutated
   Shapely kernel with ``sweeps="geos"``, its R20 hash and event log
   against the exact kernel's;
3. ``geos``: tests/test_shapely_geos_sweeps.py, written against the
   mutants the first two stages let through (so a kill here is one no
   earlier test made).

The script prints one line per mutant (the stage that killed it) and the
totals, and exits 1 if a mutant not marked equivalent survives.  A mutant
whose text no longer occurs exactly once in the kernel is reported STALE
(the kernel changed: update the mutant).  Equivalent mutants carry the
reason in the table (docs/robustness.md classifies them).

Usage::

    nice -n 10 python3 bench/shapely_geos_sweep_mutants.py [--only NAME ...] [--why]
"""

from __future__ import annotations

import argparse
import sys

import mutation
from mutation import Mutant, Sandbox

KERNEL = "triclast/kernel/shapely_kernel.py"

TESTS = ["tests/test_shapely_kernel.py", "tests/test_shapely_contacts.py"]
#: the tests written against this run's survivors (their own stage, last: a kill there is one nothing before made)
GEOS = ["tests/test_shapely_geos_sweeps.py"]

SCAN_TIE = ("                cid = ids[i]\n"
            "                if best is None or lo < best or (lo == best and cid < bid):")
EXACT_TIE = ("        for lo, cid, _ in pre[0]:\n"
             "            if best is None or lo < best or (lo == best and cid < bid):")
SET_SPAN = "if not (max(cands.span, cands.blmax - tz, bl - cands.tzmin, bl - tz) <= SPAN_BITS"

_PAIRS_WITHIN = ("the whole set's bound is the largest of the pairs' own (max(span, blmax - tz, bl - tzmin, bl - tz) is"
                 " the max over the candidates of max(bl_i, bl) - min(tz_i, tz)): when the set's bound refuses a sweep"
                 " at exactly 50, every pair passes its own test, so the same answers and counts, only slower")
_BOXES_TOUCH = ("a candidate whose box only touches the swept region's box (one shared side) cannot meet the region's"
                " interior, and one that passes the filter is asked GEOS, which says no: more questions, the same"
                " answers (no count depends on the filter)")
_WEAKER_BOUND = ("the bounds only get lower where a candidate can be met: moving L the diagonal bound is left out (the"
                 " vertical one alone is lower), moving R it becomes tx0 - bx1, above 0 only for a candidate wholly left"
                 " of T, which a move to the right never meets; the scan cuts only on lb > bound and breaks ties by id,"
                 " so every blocker is still asked, perhaps in another order")

# (name, what it breaks, text in the kernel, its replacement, why it is equivalent or None)
MUTANTS: list[Mutant] = [Mutant(*m) for m in [
    # --- the candidates' whole-set profile (ShapelyCandidates.geos)
    ("set-y0-highest", "the sweep's length reaches the highest candidate bottom, not the lowest",
     "self.y0 = min((s[2] for s in self.sups), default=0)", "self.y0 = max((s[2] for s in self.sups), default=0)", None),
    ("set-span-narrowest", "the whole set's span taken from its narrowest candidate",
     "self.span = max((y - x for x, y in zip(tz, bl)), default=0)",
     "self.span = min((y - x for x, y in zip(tz, bl)), default=0)", None),
    ("set-blmax-lowest", "the whole set's largest magnitude taken as the smallest candidate's",
     "self.blmax = max(bl, default=0)", "self.blmax = min(bl, default=0)", None),
    # --- the swept region (_swept)
    ("swept-upward", "the region swept moving up, not down",
     "wx, wy = dx * s, -s", "wx, wy = dx * s, s", None),
    ("swept-parallel-front", "an edge parallel to the motion taken as front-facing (>= 0)",
     "front.append((by - ay) * wx - (bx - ax) * wy > 0)", "front.append((by - ay) * wx - (bx - ax) * wy >= 0)",
     "an edge parallel to the motion has both its ends on the swept region's boundary either way: taken as back-facing"
     " its ends stay and the next vertex gives both positions, taken as front-facing the previous vertex gives both and"
     " its ends move; the two outlines differ by collinear points on the same sides, so the region is the same"),
    # --- the certificate and its fallback (_prepare)
    ("sweep-length-from-bottom", "the sweep's length from T's bottom, not its top",
     "su = ts[3] - cands.y0", "su = ts[2] - cands.y0", None),
    ("sweep-none-at-zero-length", "a sweep of length 0 (T's top at the lowest bottom) still asked and counted",
     "        if su <= 0:\n            return None\n        self.decisions", "        if su < 0:\n            return None\n"
     "        self.decisions", None),
    ("decisions-per-call", "sweep decisions counted per call, not per pair",
     'self.decisions["sweep"] += n\n        scale = state.scale\n        dx = DISPLACEMENT[d][0]',
     'self.decisions["sweep"] += 1\n        scale = state.scale\n        dx = DISPLACEMENT[d][0]', None),
    ("cert-dropped", "every GEOS answer trusted, certified or not",
     "        if self.certify:\n            acc, top = su, 0", "        if False:\n            acc, top = su, 0", None),
    ("cert-far-end-magnitude", "the swept region's far end left out of the largest magnitude",
     "tz, bl = _lowbit(acc), (top + su).bit_length()", "tz, bl = _lowbit(acc), top.bit_length()", None),
    ("cert-far-end-lowbit", "the sweep's length left out of the lowest bit",
     "acc, top = su, 0", "acc, top = 0, 0", None),
    ("cert-set-span-looser", "the whole set's 50-bit span one bit looser",
     f"{SET_SPAN}\n", f"{SET_SPAN} + 1\n", None),
    ("cert-set-span-strict", "the whole set's span compared with <",
     f"{SET_SPAN}\n", f"{SET_SPAN.replace('<=', '<')}\n", _PAIRS_WITHIN),
    ("cert-set-range-fine-looser", "the whole set's 500-bit range guard on the finest unit one bit looser",
     "and scale - g <= RANGE_BITS and b - scale <= RANGE_BITS):",
     "and scale - g <= RANGE_BITS + 1 and b - scale <= RANGE_BITS):", None),
    ("cert-pair-span-looser", "a pair's own 50-bit span one bit looser",
     "ok = (bs - gs <= SPAN_BITS) &", "ok = (bs - gs <= SPAN_BITS + 1) &", None),
    ("cert-pair-candidate-only", "a pair's own profile taken from the candidate alone (the faller and the far end left out)",
     "gs = np.minimum(cands.tz, tz)\n                bs = np.maximum(cands.bl, bl)",
     "gs = cands.tz\n                bs = cands.bl", None),
    ("cert-kinds-swapped", "'beyond float64' and 'arithmetic not exact' counted the wrong way round",
     "self.fallbacks[SWEEP_COORD if not (texact and cands.imgs[i].float64_exact(scale)) else SWEEP_BITS] += 1",
     "self.fallbacks[SWEEP_BITS if not (texact and cands.imgs[i].float64_exact(scale)) else SWEEP_COORD] += 1", None),
    ("fallback-unshifted", "the exact fallback of a pair across the seam drops the image shift",
     "lo = enter2(ts, sups[i], oxs[i], d)", "lo = enter2(ts, sups[i], 0, d)", None),
    ("fallback-dropped", "an uncertified pair's exact answer thrown away (it never blocks)",
     "                        exact.append((lo, ids[i], oxs[i]))", "                        pass", None),
    ("uncertified-asked", "uncertified pairs asked GEOS too (beside their exact answer)",
     "                idx = np.flatnonzero(ok)", "                idx = None", None),
    # --- the box filter and the lower bounds (_prepare, _scan)
    ("box-beside-only", "only candidates beside T kept, not those below it",
     "(by1 > ty0 - sf)", "(by1 > ty0)", None),
    ("box-lr-swapped", "the swept region's box grown to the wrong side moving L or R",
     "x0, x1 = (tx0 - sf, tx1) if dx < 0 else", "x0, x1 = (tx0 - sf, tx1) if dx > 0 else", None),
    ("box-closed", "boxes that only touch the swept region's box kept (<=, not <)",
     "near = (bx0 < x1) & (bx1 > x0)", "near = (bx0 <= x1) & (bx1 >= x0)", _BOXES_TOUCH),
    ("bound-from-bottom", "the lower bound of an entry from B's bottom, not its top (too high)",
     "lb = ty0 - by1[idx]", "lb = ty0 - by0[idx]", None),
    ("bound-diagonal-swapped", "the diagonal lower bounds of L and R swapped",
     "        if dx < 0:\n            lb = np.maximum(lb, tx0 - bx1[idx])",
     "        if dx > 0:\n            lb = np.maximum(lb, tx0 - bx1[idx])", _WEAKER_BOUND),
    ("scan-bound-below-exact", "the scan cut one ulp below the exact fallbacks' best drop, not one past it",
     "            bound = _INF if best is None else math.nextafter(dyadic.to_float(best, sh), _INF)",
     "            bound = _INF if best is None else math.nextafter(dyadic.to_float(best, sh), -_INF)", None),
    ("scan-bound-below-best", "the scan cut one ulp below the best GEOS drop so far, not one past it",
     "                    best, bid = lo, cid\n                    bound = math.nextafter(dyadic.to_float(best, sh), _INF)",
     "                    best, bid = lo, cid\n                    bound = math.nextafter(dyadic.to_float(best, sh), -_INF)",
     None),
    # --- the predicate and the entry (_scan, _entry, entry_float)
    ("predicate-intersects", "a candidate whose boundary only touches the swept region taken as blocking",
     "hits = shapely.relate_pattern(sweep, geoms[[i for _, i in chunk]], _II).tolist()",
     "hits = shapely.intersects(sweep, geoms[[i for _, i in chunk]]).tolist()", None),
    ("event-fallback-dropped", "GEOS's 'blocks' without a contact event taken as no contact (not the exact sweep)",
     "            if limit != _INF or not self.certify:\n                return None",
     "            if True:\n                return None", None),
    ("entry-offgrid-trusted", "a certified entry off the grid rounded (not the exact sweep)",
     "        if rem and self.certify:\n            self.fallbacks[SWEEP_GRID] += 1\n            return enter2(",
     "        if False:\n            self.fallbacks[SWEEP_GRID] += 1\n            return enter2(", None),
    ("entry-float-truncated", "shapely-float: an entry off the grid truncated, not rounded to the nearest point",
     "return q + (2 * rem >= den)  # shapely-float", "return q  # shapely-float", None),
    ("events-open-edges", "a vertex meeting an edge at one of its ends not an event (0 < tau < 1)",
     "if 0.0 <= tau <= 1.0:", "if 0.0 < tau < 1.0:", None),
    ("events-one-way", "only T's vertices against B's edges (not B's against T's)",
     "for pts, edg, vx, vy in ((txy, bxy, dx, -1), (bxy, txy, -dx, 1)):",
     "for pts, edg, vx, vy in ((txy, bxy, dx, -1),):", None),
    ("events-reverse-unmirrored", "B's vertices against T's edges moving the same way as T (not the opposite)",
     "for pts, edg, vx, vy in ((txy, bxy, dx, -1), (bxy, txy, -dx, 1)):",
     "for pts, edg, vx, vy in ((txy, bxy, dx, -1), (bxy, txy, dx, -1)):", None),
    ("events-edge-missed", "the last edge of each triangle (third vertex to first) never looked at",
     "k = j + 2 if j < 4 else 0", "k = j + 2 if j < 2 else 0", None),
    # --- equal drops and contacts at a drop (_scan, _first_contact_geos, _contacts_at_geos)
    ("tie-scan-largest-id", "at equal GEOS drops the larger id taken",
     SCAN_TIE, SCAN_TIE.replace("cid < bid", "cid > bid"), None),
    ("tie-exact-largest-id", "at equal drops among the exact fallbacks the larger id taken",
     EXACT_TIE, EXACT_TIE.replace("cid < bid", "cid > bid"), None),
    ("exact-ignored-by-scan", "the scan starts afresh, not from the exact fallbacks' best",
     "        return self._scan(state, t, d, cands, pre, best, bid)",
     "        return self._scan(state, t, d, cands, pre, None, None)", None),
    ("at-exact-dropped", "contacts at a drop: the exact fallbacks' contacts dropped",
     "out = [(cid, ox) for lo, cid, ox in pre[0] if lo == drop2]", "out = []", None),
    ("at-unshifted", "contacts at a drop reported without their image shift",
     "found.append((ids[i], cands.oxs[i]))", "found.append((ids[i], 0))", None),
]]


def stages(box: Sandbox) -> list[mutation.Stage]:
    """The three stages, in order (the module's docstring)."""
    return [("tests", lambda: box.pytest(TESTS)), ("golden", lambda: box.golden_agrees(__file__)), ("geos", lambda: box.pytest(GEOS))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", nargs="+", help="run only these mutants (by name)")
    ap.add_argument("--why", action="store_true", help="print the first test that failed after each kill")
    ap.add_argument("--golden-child", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.golden_child:
        return mutation.golden_differences(a.golden_child, sweeps="geos")
    return mutation.run([m for m in MUTANTS if not a.only or m.name in a.only], stages, KERNEL,
                        prefix="triclast-geos-sweep-mutants-", why=a.why)


if __name__ == "__main__":
    sys.exit(main())
