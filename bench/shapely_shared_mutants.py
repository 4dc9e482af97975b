"""Mutation run on the shared pieces of kernel/shapely_kernel.py: the bit profiles, the float conversions and the image cache.

Every decision of the certified Shapely kernel, in both sweep modes, its
contacts and its load paths, reads the same few pieces: a pair's bit
profile (``_profile``, ``_lowbit``: the lowest set bit and the bit length
of the largest magnitude), the float64 coordinates (``_to_float``,
``_floats_of``, correctly rounded, infinite beyond float64's range, never
certified there), and the per-state cache of images and polygons
(``_image``, ``_images``, ``_polygons``: rebuilt when a triangle's
coordinates or the scale change, shifted images kept with their
triangle).  The other three runs on this file mutate their call sites;
each mutant here is one textual change to one of those pieces.

A mutant is run against four stages in turn, each only if the ones before
did not kill it:

1. ``tests``: the Shapely kernel's tests (tests/test_shapely_kernel.py,
   test_shapely_contacts.py, test_shapely_sweeps.py and
   test_shapely_geos_sweeps.py);
2. ``golden``: every built-in golden suite scene run in the mutated
   Shapely kernel, with ``sweeps="filter"`` and with ``sweeps="geos"``, its
   R20 hash and event log against the exact kernel's;
3. ``loads``: tests/test_load_path_rules.py (the load paths' certificate
   reads the same profiles);
4. ``shared``: tests/test_shapely_shared.py, written against the mutants
   the first three stages let through.

Usage::

    nice -n 10 python3 bench/shapely_shared_mutants.py [--only NAME ...] [--why]
"""

from __future__ import annotations

import argparse
import sys

import mutation
from mutation import Mutant, Sandbox

KERNEL = "triclast/kernel/shapely_kernel.py"

TESTS = ["tests/test_shapely_kernel.py", "tests/test_shapely_contacts.py", "tests/test_shapely_sweeps.py",
         "tests/test_shapely_geos_sweeps.py"]
LOADS = ["tests/test_load_path_rules.py"]
#: the tests written against this run's survivors (their own stage, last: a kill there is one nothing before made)
SHARED = ["tests/test_shapely_shared.py"]

# (name, what it breaks, text in the kernel, its replacement, why it is equivalent or None)
MUTANTS: list[Mutant] = [Mutant(*m) for m in [
    # --- the bit profiles
    ("profile-negatives-ignored", "_profile: the largest magnitude taken from the largest value (negatives left out)",
     "max(max(c), -min(c)).bit_length()", "max(c).bit_length()", None),
    ("profile-lowbit-of-first", "_profile: the lowest set bit of the first coordinate only",
     "    acc = c[0] | c[1] | c[2] | c[3] | c[4] | c[5]", "    acc = c[0]", None),
    ("profile-lowbit-off-by-one", "_profile: the lowest set bit one too high",
     "    return ((acc & -acc).bit_length() - 1 if acc else", "    return ((acc & -acc).bit_length() if acc else", None),
    ("lowbit-off-by-one", "_lowbit: the lowest set bit one too high",
     "    return (n & -n).bit_length() - 1 if n else 1 << 30", "    return (n & -n).bit_length() if n else 1 << 30",
     None),
    ("lowbit-zero-constrains", "_lowbit: 0 taken as having its lowest bit at 0 (it constrains everything)",
     "    return (n & -n).bit_length() - 1 if n else 1 << 30", "    return (n & -n).bit_length() - 1 if n else 0", None),
    # --- the float conversions
    ("to-float-overflow-zero", "_to_float: beyond float64's range taken as 0, not infinite",
     "        return _INF if n > 0 else -_INF", "        return 0.0", None),
    ("to-float-overflow-unsigned", "_to_float: beyond float64's range taken as +inf whatever the sign",
     "        return _INF if n > 0 else -_INF", "        return _INF",
     "no coordinate the kernel converts is below -2**1024: a state's x lie within a unit of [0, W) and its y are"
     " at least 0, and an image shift is a multiple of W within a sweep's reach; only a huge negative ox handed to"
     " polygon() by hand would reach it"),
    ("floats-truncated", "_floats_of: each coordinate truncated to an integer multiple of 2**-S by //, not divided",
     "        return tuple([n / one for n in ns])", "        return tuple([float(n // one) for n in ns])", None),
    ("img-exact-any", "_Img.float64_exact: one coordinate a float64 taken for all six",
     "        return all(dyadic.float64_exact(v, scale) for v in self.c)",
     "        return any(dyadic.float64_exact(v, scale) for v in self.c)", None),
    ("img-box-from-two", "_Img.box: the box of the first two vertices only",
     "return min(xy[0], xy[2], xy[4]), max(xy[0], xy[2], xy[4]), min(xy[1], xy[3], xy[5]), max(xy[1], xy[3], xy[5])",
     "return min(xy[0], xy[2]), max(xy[0], xy[2]), min(xy[1], xy[3]), max(xy[1], xy[3])", None),
    # --- the image cache
    ("cache-ignores-scale", "_image: a cached image kept after a rescale",
     "if im is None or im.c is not c or im.scale != state.scale:", "if im is None or im.c is not c:",
     "a rescale gives every triangle a new coordinate tuple (State.rescale, through scale_coords), so the identity"
     " test rebuilds every image already; the scale check guards only a scale changed without the coordinates,"
     " which a state never does"),
    ("cache-ignores-move", "_image: a cached image kept after its triangle moved",
     "if im is None or im.c is not c or im.scale != state.scale:", "if im is None or im.scale != state.scale:", None),
    ("images-inline-stale", "_images: the cached image taken without checking that its triangle did not move",
     "out.append(im if im is not None and not ox and im.c is b.c and im.scale == scale else",
     "out.append(im if im is not None and not ox and im.scale == scale else", None),
    ("images-inline-shifted", "_images: a pair's own (unshifted) image taken for its shifted one",
     "out.append(im if im is not None and not ox and im.c is b.c", "out.append(im if im is not None and im.c is b.c",
     None),
    ("shifted-cache-any-shift", "_image: the first shifted image cached taken for every shift",
     "        img = shifted.get(ox)\n", "        img = next(iter(shifted.values()), None)\n", None),
    ("cache-evicts-live", "_image: the cache's eviction drops every entry, the live ones too",
     "                for tid in [tid for tid in cache if tid not in state.tris]:",
     "                for tid in list(cache):",
     "only a cache of more than 2 n + 64 entries is cleared, and an entry dropped is rebuilt from the triangle's"
     " exact integers when next asked: the same images, only rebuilt"),
    ("polygons-one-per-image", "_polygons: an image listed twice built twice (no de-duplication)",
     "            todo = list(dict.fromkeys(todo))", "            pass",
     "the same image built twice gets a polygon of the same coordinates both times, the last one kept: the"
     " same polygons, only built twice"),
]]


def stages(box: Sandbox) -> list[mutation.Stage]:
    """The four stages, in order (the module's docstring)."""
    return [("tests", lambda: box.pytest(TESTS)),
            ("golden", lambda: all(box.golden_agrees(__file__, sweeps) for sweeps in ("filter", "geos"))),
            ("loads", lambda: box.pytest(LOADS)),
            ("shared", lambda: box.pytest(SHARED))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", nargs="+", help="run only these mutants (by name)")
    ap.add_argument("--why", action="store_true", help="print the first test that failed after each kill")
    ap.add_argument("--golden-child", nargs=2, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.golden_child:
        return mutation.golden_differences(a.golden_child[0], sweeps=a.golden_child[1])
    return mutation.run([m for m in MUTANTS if not a.only or m.name in a.only], stages, KERNEL,
                        prefix="triclast-shapely-shared-mutants-", why=a.why)


if __name__ == "__main__":
    sys.exit(main())
