"""Mutation run on the contact side of kernel/shapely_kernel.py: does tests/test_shapely_contacts.py kill each mutant?

Each mutant is one textual change to a copy of the package (the wrong
answers issue 27 lists, written against the kernel as it now is, and the
documented numbers' neighbours); the test file runs against each copy and a
mutant is *killed* when a test fails.  The script prints one line per mutant
and the totals, and exits 1 if any mutant that is not marked equivalent
survives.  A mutant whose text no longer occurs in the kernel is reported
as such (the kernel changed: update the mutant).

Usage::

    nice -n 10 python3 bench/shapely_contact_mutants.py [--tests tests/test_shapely_contacts.py ...]

About a second of CPU per mutant; the whole run is well under a minute.
"""

from __future__ import annotations

import argparse
import sys

import mutation
from mutation import Mutant

KERNEL = "triclast/kernel/shapely_kernel.py"

# (name, what it breaks, text in the kernel, its replacement, why it is equivalent or None)
MUTANTS = [Mutant(*m) for m in [
    ("reach-finer", "the query's reach of the next generation's tolerance (too short)",
     "g = EXACT.reach(state, r, eps)", "g = EXACT.reach(state, r + 1, eps)", None),
    ("reach-largest-generation", "the query's reach at the state's largest generation, not the triangle's own",
     "g = EXACT.reach(state, r, eps)", "g = EXACT.reach(state, max(x.r for x in tris.values()), eps)", None),
    ("reach-none", "the query's boxes not grown at all",
     "g = EXACT.reach(state, r, eps)", "g = 0", None),
    ("tolerance-no-sqrt-half", "odd generations' sqrt(1/2) dropped from the tolerance",
     "np.where(rmax & 1, _SQRT_HALF, 1.0)", "1.0", None),
    ("tolerance-half-bit", "the tolerance's power of two off by one",
     "tol = np.ldexp(float(eps), -(rmax >> 1))", "tol = np.ldexp(float(eps), -((rmax + 1) >> 1))", None),
    ("tolerance-coarser-generation", "the tolerance of the pair's coarser triangle (np.minimum)",
     "rmax = np.maximum(rl, rr)", "rmax = np.minimum(rl, rr)", None),
    ("margin-inverted-yes", "the 2**-40 margin inverted on the 'in contact' side",
     "yes = dist <= tol * (1 - DISTANCE_MARGIN)", "yes = dist <= tol * (1 + DISTANCE_MARGIN)", None),
    ("margin-inverted-no", "the 2**-40 margin inverted on the 'no contact' side",
     "no = dist > tol * (1 + DISTANCE_MARGIN)", "no = dist > tol * (1 - DISTANCE_MARGIN)", None),
    ("margin-none", "no margin: every certified distance trusted",
     "sure = cert & (yes | no)", "sure = cert", None),
    ("span-looser", "the 50-bit span one bit looser",
     "cert = (bl - tz <= SPAN_BITS) &", "cert = (bl - tz <= SPAN_BITS + 1) &", None),
    ("range-10x-looser", "the 500-bit range guard ten times looser",
     "(scale - tz <= RANGE_BITS) & (bl - scale <= RANGE_BITS)", "(scale - tz <= 10 * RANGE_BITS) & (bl - scale <= RANGE_BITS)", None),
    ("range-one-looser", "the 500-bit range guard one bit looser",
     "(scale - tz <= RANGE_BITS) & (bl - scale <= RANGE_BITS)", "(scale - tz <= RANGE_BITS + 1) & (bl - scale <= RANGE_BITS)", None),
    ("fallback-no-image-shift", "the exact fallback across the seam drops the image shift",
     "out[i] = in_contact(a.c, b.c, oxs[i], lhs, rhs, a.s, b.s)", "out[i] = in_contact(a.c, b.c, 0, lhs, rhs, a.s, b.s)", None),
    ("fallback-coarser-bounds", "the exact fallback with the coarser triangle's bounds",
     "lhs, rhs = bounds(max(a.r, b.r), scale)", "lhs, rhs = bounds(min(a.r, b.r), scale)", None),
    ("fallback-kinds-swapped", "'beyond float64' and 'arithmetic not exact' counted the wrong way round",
     "self.fallbacks[CONTACT_BITS if fe else CONTACT_COORD] += 1", "self.fallbacks[CONTACT_COORD if fe else CONTACT_BITS] += 1", None),
    ("fallback-tolerance-uncounted", "the near-tolerance fallback not counted",
     "self.fallbacks[CONTACT_TOL] += 1", "pass", None),
    ("decisions-per-call", "contact decisions counted per call, not per pair",
     'self.decisions["contact"] += n', 'self.decisions["contact"] += 1', None),
    ("pairs-twice", "a pair between two updated triangles decided from both sides",
     "if b is not a and b.id not in done]", "if b is not a]", None),
    # the one-query path of a large update (64 triangles or more, a sixteenth of the state)
    ("set-reach-finer", "the one query's reach of the next generation's tolerance (too short)",
     "g = reach[a.r] = EXACT.reach(state, a.r, eps)", "g = reach[a.r] = EXACT.reach(state, a.r + 1, eps)", None),
    ("set-reach-none", "the one query's boxes not grown at all",
     "g = reach[a.r] = EXACT.reach(state, a.r, eps)", "g = reach[a.r] = 0", None),
    ("set-pairs-twice", "the one query's pair between two updated triangles decided from both sides",
     "(b_ord[ti] >= a_ord[qi])", "(b_ord[ti] >= 0)", None),
    ("set-shift-sign", "the one query's image shift of the wrong sign",
     "qbox.append((x0 - ox, y0, x1 - ox, y1))", "qbox.append((x0 + ox, y0, x1 + ox, y1))", None),
    ("set-no-shift", "the one query never looks across the seam",
     "for j in range(-((hi - x0) // wsc), (x1 - lo) // wsc + 1):", "for j in range(0, 1):", None),
    ("set-no-self-check", "the one query's hit of a triangle's own box kept (a pair of it with itself)",
     "(a_pos[qi] != ti) & ", "", None),
    ("set-box-filter-float", "the one query's float hits taken without the exact box test",
     "(Sb[:, 0] <= Qa[:, 2]) & (Sb[:, 1] >= Qa[:, 0])", "True", None),
    ("polygon-ignores-ox", "polygon(state, t, ox) ignores ox",
     "im = self._image(self._cache(state), state, t, ox)\n        self._polygons([im])",
     "im = self._image(self._cache(state), state, t, 0)\n        self._polygons([im])", None),
    ("overlap-clamped", "a GEOS sweep's overlap clamped to drop 0 instead of raising Overlap",
     "        if s < 0:\n            raise Overlap()", "        if s < 0:\n            s = 0.0", None),
    ("event-uncounted", "a GEOS hit without a contact event not counted",
     "self.fallbacks[SWEEP_EVENT] += 1", "pass", None),
    ("event-trusts-geos", "a GEOS hit without a contact event taken as a drop of 0",
     "            self.fallbacks[SWEEP_EVENT] += 1\n            return enter2(t.s, cands.sups[i], cands.oxs[i], d)",
     "            self.fallbacks[SWEEP_EVENT] += 1\n            return 0", None),
    ("grid-trusted", "a certified drop off the grid rounded instead of handed to the exact sweep",
     "raise _OffGrid()", "return round(w)", None),
    ("nan-as-no", "a NaN distance taken as 'no contact' where certified",
     "no = dist > tol * (1 + DISTANCE_MARGIN)", "no = ~(dist <= tol * (1 + DISTANCE_MARGIN))",
     "a NaN distance is neither <= nor > a tolerance, so it never is 'sure'; inside the certified range GEOS gives"
     " none, so treating it as 'no' there changes nothing (the range guard is what sends NaNs on)"),
]]


def run(tests: list[str]) -> int:
    return mutation.run(MUTANTS, lambda box: [("tests", lambda: box.pytest(tests))], KERNEL)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tests", nargs="+", default=["tests/test_shapely_contacts.py"])
    return run(ap.parse_args().tests)


if __name__ == "__main__":
    sys.exit(main())
