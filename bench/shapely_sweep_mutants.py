"""Mutation run on the sweep side of kernel/shapely_kernel.py (``sweeps="filter"``): do the tests kill each mutant?

The float filter decides a fall's distance by the exact kernel's own loop
(``first_contact_of``) on float64 supports, trusted only where the state's
bit bounds (or, failing them, the sweep's own, else the pair's own) certify that float64 does
that arithmetic exactly; every other pair goes to the exact sweep, counted.
Each mutant here is one textual change to a copy of the package that
breaks one piece of that certificate: the span and range bounds and their
comparison direction, the image shift's carry bit and its place in the
bounds, the bounds' upkeep as the state moves and rescales, the fallback
trigger and the fallback's own sweep, the choice between a float and an
exact candidate at equal drops, and the contacts at a drop.

A mutant is run against four stages in turn, each only if the ones before
did not kill it:

1. ``tests``: the Shapely kernel's tests (tests/test_shapely_kernel.py,
   test_shapely_contacts.py) and the hard-case corpus in the Shapely
   kernel (tests/test_robust_cases.py ``-k shapely``);
2. ``golden``: every built-in golden suite scene run in the mutated
   Shapely kernel, its R20 hash and event log against the exact kernel's;
3. ``oracle``: the differential and metamorphic tests in the Shapely
   kernel (tests/test_robust_differential.py, test_robust_metamorphic.py);
4. ``sweeps``: tests/test_shapely_sweeps.py, written against the mutants
   the first three stages let through (so a kill here is one no earlier
   test made).

The script prints one line per mutant (the stage that killed it) and the
totals, and exits 1 if a mutant not marked equivalent survives.  A mutant
whose text no longer occurs exactly once in the kernel is reported STALE
(the kernel changed: update the mutant).  Equivalent mutants carry the
reason in the table (docs/robustness.md classifies them).

Usage::

    nice -n 10 python3 bench/shapely_sweep_mutants.py [--only NAME ...]

About 15 to 40 s of CPU a mutant (a survivor runs every stage).
"""

from __future__ import annotations

import argparse
import sys

import mutation
from mutation import Mutant, Sandbox

KERNEL = "triclast/kernel/shapely_kernel.py"

TESTS = ["tests/test_shapely_contacts.py", "tests/test_shapely_kernel.py", "tests/test_robust_cases.py"]
#: the tests written against this run's survivors (their own stage, last: a kill there is one nothing before made)
SWEEPS = ["tests/test_shapely_sweeps.py"]
# why some mutants change nothing a run can observe (answers, fallback counts, decision counts)
_PAIRS_WITHIN = ("when the state's (or the sweep's) bounds refuse a sweep, _split certifies each pair on its own"
                 " profile, which lies within those bounds (the pair's integers are the state's, its image's carry is the +1 the"
                 " bounds add): a sweep of span exactly 50 gets every pair certified there, so the same answers and"
                 " counts, only slower")
_LOWEST_AT_MOST_S = ("implied by the span guard: every model triangle has two coordinates an axis extent 2**-j <= 1"
                     " apart, so its lowest set bit is at most the scale S; with b - g <= 50 and g <= S, b - S <= 50")
ORACLE = ["tests/test_robust_differential.py", "tests/test_robust_metamorphic.py"]

TIE = ("        for lo, cid, _ in exact:\n"
       "            if best is None or lo < best or (lo == best and cid < bid):")

# (name, what it breaks, text in the kernel, its replacement, why it is equivalent or None)
MUTANTS: list[Mutant] = [Mutant(*m) for m in [
    # --- the state's bounds (_Floats._certify): one comparison certifies a whole sweep
    ("store-span-looser", "the state's 50-bit span one bit looser",
     "self.ok = longest - lowest <= SPAN_BITS and", "self.ok = longest - lowest <= SPAN_BITS + 1 and", None),
    ("store-span-no-slack", "the state's span without its 3 bits of slack (53: sums of supports may round)",
     "self.ok = longest - lowest <= SPAN_BITS and", "self.ok = longest - lowest <= SPAN_BITS + 3 and", None),
    ("store-span-strict", "the state's span compared with < (one bit stricter)",
     "self.ok = longest - lowest <= SPAN_BITS and", "self.ok = longest - lowest < SPAN_BITS and", _PAIRS_WITHIN),
    ("store-range-fine-looser", "the state's 500-bit range guard on the finest unit one bit looser",
     "and scale - lowest <= RANGE_BITS and longest", "and scale - lowest <= RANGE_BITS + 1 and longest", None),
    ("store-range-large-looser", "the state's 500-bit range guard on the largest magnitude one bit looser",
     "and longest - scale <= RANGE_BITS", "and longest - scale <= RANGE_BITS + 1", _LOWEST_AT_MOST_S),
    ("store-range-none", "the state's range guard dropped",
     "and scale - lowest <= RANGE_BITS and longest - scale <= RANGE_BITS", "", None),
    # --- the seam: image shifts in the bounds
    ("store-shift-no-carry", "the carry bit of c + ox dropped from the state's bounds",
     "longest = max(longest, self.sbl) + 1", "longest = max(longest, self.sbl)", None),
    ("store-shifts-ignored", "the image shifts left out of the state's bounds",
     "if self.sbl >= 0:", "if False:", None),
    ("store-shift-lowbit-ignored", "the shifts' lowest bit left out of the state's bounds",
     "lowest = min(lowest, self.stz)", "lowest = lowest",
     "an image shift is a multiple of the integer W, so its lowest set bit is at least S, and the state's lowest bit"
     " is at most S already (see store-range-large-looser): the min is always the triangles'"),
    ("widen-not-recertified", "a new image shift widens the bounds but does not recertify",
     "self.sbl = max(self.sbl, m.bit_length())\n        self._certify()", "self.sbl = max(self.sbl, m.bit_length())", None),
    ("shift-not-widened", "a new image shift never reaches the bounds",
     "self.store.widen(ox)", "pass", None),
    # --- the bounds' upkeep
    ("sync-forgets-rest", "the bounds recomputed from the triangles that changed only",
     "tzmin, blmax = self.tz, self.bl", "tzmin, blmax = 1 << 30, 0", None),
    ("sync-tz-direction", "the lowest bit's bound updated the wrong way (max, not min)",
     "            if tz < tzmin:\n                tzmin = tz", "            if tz > tzmin:\n                tzmin = tz", None),
    ("sync-stale-supports", "a moved triangle's float supports not refreshed",
     "            # the exact supports, each rounded once (exact whenever the pair is certified)\n"
     "            sup.s = cast(Supports, _floats_of(t.s, scale))",
     "                sup.s = cast(Supports, _floats_of(t.s, scale))", None),
    ("rescale-not-rebuilt", "a rescale (new epoch) does not rebuild the bounds",
     "if self.epoch != state.epoch:", "if self.epoch < 0:", None),
    # --- the fallback trigger (first_contact) and the per-pair certificate (_split)
    ("filter-no-fallback", "every sweep trusted in float, certified or not",
     "        if store.ok or (self.certify and store.certifies(me, floats)):", "        if True:", None),
    ("filter-sweep-bounds-trusted", "a sweep the state's bounds refuse trusted whole without its own certificate",
     "if store.ok or (self.certify and store.certifies(me, floats)):", "if store.ok or self.certify:", None),
    ("split-trusts-uncertified", "uncertified pairs swept in float too (beside their exact answer)",
     "[f for f, ok in zip(floats, sure) if ok]", "floats", None),
    ("split-span-looser", "the pair's 50-bit span one bit looser",
     "ok = top - g <= SPAN_BITS and", "ok = top - g <= SPAN_BITS + 1 and", None),
    ("split-span-strict", "the pair's span compared with <",
     "ok = top - g <= SPAN_BITS and", "ok = top - g < SPAN_BITS and", None),
    ("split-range-fine-looser", "the pair's range guard on the finest unit one bit looser",
     "SPAN_BITS and scale - g <= RANGE_BITS and top", "SPAN_BITS and scale - g <= RANGE_BITS + 1 and top", None),
    ("split-range-large-looser", "the pair's range guard on the largest magnitude one bit looser",
     "and top - scale <= RANGE_BITS", "and top - scale <= RANGE_BITS + 1", _LOWEST_AT_MOST_S),
    ("split-candidate-lowbit-ignored", "the pair's lowest bit taken from the faller alone",
     "g = min(tz, gz)", "g = tz", None),
    ("split-candidate-length-ignored", "the pair's largest magnitude taken from the faller alone",
     "top = max(bl, gl)", "top = bl", None),
    ("split-kinds-swapped", "'beyond float64' and 'arithmetic not exact' counted the wrong way round",
     "SWEEP_COORD if not (texact and bexact) else SWEEP_BITS", "SWEEP_BITS if not (texact and bexact) else SWEEP_COORD",
     None),
    ("split-kind-unshifted", "the fallback kind judged on the candidate's stored coordinates, not its image",
     "for v in (c[0] + ox, c[1], c[2] + ox, c[3], c[4] + ox, c[5]))", "for v in c)", None),
    ("split-fallback-no-shift", "the exact fallback of a pair across the seam drops the image shift",
     "lo = enter2(t.s, b.s, ox, d)", "lo = enter2(t.s, b.s, 0, d)", None),
    ("split-profile-unshifted", "a candidate's bit profile taken without its image shift",
     "                gz, gl = _profile((c[0] + ox, c[1], c[2] + ox, c[3], c[4] + ox, c[5]))",
     "                gz, gl = f.tz, f.bl", None),
    # --- the sweep's own bounds (_Floats.certifies), asked when the state's refuse
    ("sweep-bounds-no-carry", "the carry bit of c + ox dropped from a sweep's own bounds",
     "longest = 1 + max(self.sbl, longest)", "longest = max(self.sbl, longest)", None),
    ("sweep-bounds-shifts-ignored", "the image shifts left out of a sweep's own bounds",
     "            if oxf:\n                shifted = True", "            pass", None),
    ("sweep-bounds-shift-lowbit-ignored", "the shifts' lowest bit left out of a sweep's own bounds",
     "lowest = min(self.stz, lowest)", "lowest = lowest",
     "as store-shift-lowbit-ignored: an image shift's lowest set bit is at least S, and a sweep's lowest bit is at"
     " most S already (each triangle's is)"),
    ("sweep-bounds-candidates-lowbit-ignored", "a sweep's lowest bit taken from the faller alone",
     "            if f.tz < lowest:\n                lowest = f.tz", "            pass", None),
    ("sweep-bounds-candidates-length-ignored", "a sweep's largest magnitude taken from the faller alone",
     "            if f.bl > longest:\n                longest = f.bl", "            pass", None),
    ("sweep-bounds-faller-ignored", "a sweep's bounds without the faller's own bits",
     "lowest, longest = me.tz, me.bl", "lowest, longest = 1 << 30, 0", None),
    ("sweep-bounds-span-looser", "a sweep's own 50-bit span one bit looser",
     "return longest - lowest <= SPAN_BITS and", "return longest - lowest <= SPAN_BITS + 1 and", None),
    ("sweep-bounds-range-fine-looser", "a sweep's own 500-bit range guard on the finest unit one bit looser",
     "fine <= RANGE_BITS and large", "fine <= RANGE_BITS + 1 and large", None),
    ("sweep-bounds-range-large-looser", "a sweep's own 500-bit range guard on the largest magnitude one bit looser",
     "and large <= RANGE_BITS", "and large <= RANGE_BITS + 1", _LOWEST_AT_MOST_S),
    ("sweep-bounds-span-strict", "a sweep's own span compared with <",
     "return longest - lowest <= SPAN_BITS and", "return longest - lowest < SPAN_BITS and", None),
    # --- the candidates' float view
    ("filter-shift-dropped", "the float sweep's candidates without their image shift (a fresh query)",
     "self.floats = [(sups[b.id], ox and shifts[ox]) for b, ox in pairs if b is not t]",
     "self.floats = [(sups[b.id], 0) for b, ox in pairs if b is not t]", None),
    ("filter-shift-dropped-shared", "the same for a shared (tuple) query",
     "every = [(sups[b.id], ox and shifts[ox]) for b, ox in pairs]", "every = [(sups[b.id], 0) for b, ox in pairs]", None),
    ("filter-reuses-any-list", "the last candidate list reused for another query",
     "if last is not None and last[0] is pairs:", "if last is not None:", None),
    # --- the grid
    ("ok-grid-unchecked", "a drop of a certified sweep taken without its grid check",
     "            if w.is_integer():\n                return int(w), bid", "            return int(w), bid",
     "a certified drop is a difference of two supports (one of them shifted by the image's ox), doubled or not,"
     " each a multiple of 2**-S held exactly, so v * 2**S is always an integer: the check never fails there"),
    ("offgrid-gives-up", "a certified drop off the grid taken as no contact (not the exact sweep)",
     "            except _OffGrid:\n                return EXACT.first_contact(state, t, d, cands.pairs)",
     "            except _OffGrid:\n                return None, None",
     "reached only when _grid raises, which needs a certified float drop off the grid: none exists (see "
     "ok-grid-unchecked), and a drop of an uncertified pair never reaches _grid in the certified kernel"),
    # --- the choice between equal candidates (float against exact)
    ("tie-float-first", "at equal drops the float candidate kept, whatever the ids",
     TIE, "        for lo, cid, _ in exact:\n            if best is None or lo < best:", None),
    ("tie-exact-first", "at equal drops the exact candidate taken, whatever the ids",
     TIE, "        for lo, cid, _ in exact:\n            if best is None or lo <= best:", None),
    ("tie-largest-id", "at equal drops the larger id taken",
     TIE, "        for lo, cid, _ in exact:\n            if best is None or lo < best or (lo == best and cid > bid):", None),
    # --- the contacts at a drop (contacts_at)
    ("at-no-fallback", "contacts at a drop: uncertified pairs never handed to the exact sweep",
     "            if not store.ok and not store.certifies(me, cands.floats):\n"
     "                sure, exact = self._split(state, t, d, cands, store)",
     "            if False:\n                sure, exact = self._split(state, t, d, cands, store)", None),
    ("at-sweep-bounds-trusted", "contacts at a drop: a sweep the state's bounds refuse trusted without its own certificate",
     "if not store.ok and not store.certifies(me, cands.floats):", "if not store.ok and False:", None),
    ("at-exact-dropped", "contacts at a drop: the exact fallbacks' contacts dropped",
     "out = [(cid, ox) for _, cid, ox in exact if _ == drop2]", "out = []", None),
    ("at-uncertified-trusted", "contacts at a drop: float answers of uncertified pairs kept",
     "if ok and enter2(me.s, f.s, oxf, d) == v]", "if enter2(me.s, f.s, oxf, d) == v]", None),
    ("at-rounded-drop", "contacts at a drop compared with a drop float64 cannot hold (rounded)",
     "if dyadic.float64_exact(drop2, scale):", "if True:", None),
    # --- the counts
    ("sweep-decisions-per-call", "sweep decisions counted per call, not per pair",
     'self.decisions["sweep"] += len(floats)', 'self.decisions["sweep"] += 1', None),
]]


def stages(box: Sandbox) -> list[mutation.Stage]:
    """The four stages, in order (the module's docstring)."""

    shapely_files = [t for t in TESTS if "test_shapely_" in t]
    corpus = [t for t in TESTS if t not in shapely_files]
    return [("tests", lambda: box.pytest(shapely_files) and box.pytest(corpus, "shapely")),
            ("golden", lambda: box.golden_agrees(__file__)),
            ("oracle", lambda: box.pytest(ORACLE, "shapely")), ("sweeps", lambda: box.pytest(SWEEPS))]


def run(only: list[str] | None) -> int:
    return mutation.run([m for m in MUTANTS if not only or m.name in only], stages, KERNEL,
                        prefix="triclast-sweep-mutants-")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", nargs="+", help="run only these mutants (by name)")
    ap.add_argument("--golden-child", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.golden_child:
        return mutation.golden_differences(a.golden_child)
    return run(a.only)


if __name__ == "__main__":
    sys.exit(main())
