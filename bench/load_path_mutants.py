"""Mutation run on the load paths (R21-R26): effects/loads.py and what it asks the kernel (``supports``, ``above``).

The local-stress effect builds the support graph from the kernel's
``supports`` (R22: who rests on whom, along how much x;
kernel/support.py's exact tests, the Shapely kernel's GEOS answers), passes
each triangle's load down in shares of that x-extent (R23), lets the load
enter at the upper envelope that ``above`` decides (R24), pulls each load
from what rests on it in Kahn's order (R25), and divides by the width
(R26).  Each mutant here is one textual change to a copy of the package
that breaks one of those rules: the support relation's three tests and the
floor's, the x-extent and its image shift, the shares (corners, ratios,
the single support), the order of the traversal (the envelope's descending
tops and its early stop, Kahn's queue), the periodic seam (images in the
envelope, in the incremental fix, in the relative shift of ``above``), a
boundary comparison ``<`` against ``<=``, and the incremental bookkeeping
(what is asked again, which loads are recomputed).

A mutant is run against these stages in turn, each only if the ones before
did not kill it (the cheap ones first):

1. ``doctests``: the doctested examples of effects/loads.py and
   kernel/support.py;
2. ``tests``: tests/test_r21_r27_load_paths.py (the rules R21-R27, the
   exact, Shapely and rational kernels, incremental against full updates),
   but its study of the stress rule;
3. ``golden``: the load-path golden sets (the engine authors' cave of
   examples/engine-author/load-paths-cave.toml, and every built-in suite
   scene that compresses, run with ``stress = "load-paths"``; paper-300
   left out for its cost), each written by the exact kernel and by the
   certified Shapely kernel, every file's bytes against the unmutated
   code's (no load-path set is stored in the repository: the reference is
   the unmutated copy, computed at the start of the run; the Shapely
   kernel's files equal the exact kernel's there);
4. ``golden-tests``: tests/test_golden_loads.py and
   tests/test_golden_load_mutants.py (the loads recorded in a golden set,
   the catalogue of engine authors' mistakes);
5. ``study``: the study of the stress rule in test_r21_r27_load_paths.py
   (30 s);
6. ``rules``: tests/test_load_path_rules.py, written against the mutants
   the first five stages let through (so a kill here is one no earlier
   test made).

The script prints one line per mutant (the stage that killed it) and the
totals, and exits 1 if a mutant not marked equivalent survives.  Equivalent
mutants carry the reason (docs/robustness.md lists them).

Usage::

    nice -n 15 python3 bench/load_path_mutants.py [--only NAME ...] [--why] [--tests FILE ...]

``--why`` names the first failing test of each kill; ``--tests`` runs the
mutants against the given test files alone (to show that a new test kills
its mutant).

A killed mutant costs a few seconds of CPU, a survivor about a minute and a
half (it runs every stage).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

import mutation
from mutation import Mutant, Sandbox

LOADS = "triclast/effects/loads.py"
SUPPORT = "triclast/kernel/support.py"
PROTOCOL = "triclast/kernel/protocol.py"
SHAPELY = "triclast/kernel/shapely_kernel.py"

TESTS = ["tests/test_r21_r27_load_paths.py"]
#: its one slow test (a study of the stress rule, 30 s), run as a stage of its own after the golden sets
STUDY = "test_a_study_of_the_stress_rule_records_the_loads_and_tables_the_paradox"
DOCTESTS = ["src/" + LOADS, "src/" + SUPPORT]
GOLDEN_TESTS = ["tests/test_golden_loads.py", "tests/test_golden_load_mutants.py"]
#: the tests written against this run's survivors (their own stage, last)
RULES = ["tests/test_load_path_rules.py"]
CAVE = Path("examples/engine-author/load-paths-cave.toml")
#: suite scenes left out of the golden stage (paper-300's 80 passes under load paths take minutes)
SLOW = ("paper-300",)

_MORE_ASKED = ("only more candidates are asked: a triangle whose bottom is at or above t's top never rests on t"
               " and never blocks t at drop 0, so the kernel's supports() answer leaves it out")
_ZERO_SAME = "the general formula gives 0.0 for a load of 0 too: the branch is a shortcut"

MUTANTS: list[Mutant] = [
    # --- R22: the support relation's tests (kernel/support.py) and the floor
    Mutant("extent-flat-never", "a flat face (t.y0 == b.y1) never bears: its contact has no extent",
           "    if ts[2] == bs[3]:\n        e = _overlap(", "    if ts[2] < bs[3]:\n        e = _overlap(", None, SUPPORT),
    Mutant("extent-backslash-unshifted", "a '\\' face across the seam compared without the image shift",
           "if ts[4] == bs[5] + ox:", "if ts[4] == bs[5]:", None, SUPPORT),
    Mutant("extent-slash-unshifted", "a '/' face across the seam compared without the image shift",
           "if ts[7] == bs[6] + ox:", "if ts[7] == bs[6]:", None, SUPPORT),
    Mutant("extent-flat-face-unshifted", "the bearer's flat face taken without its image shift",
           "face_x(bc, 1, bs[3], ox)", "face_x(bc, 1, bs[3])", None, SUPPORT),
    Mutant("overlap-union", "the contact's extent from the union of the faces' x-ranges, not their intersection",
           "lo = a[0] if a[0] > b[0] else b[0]", "lo = a[0] if a[0] < b[0] else b[0]", None, SUPPORT),
    Mutant("overlap-closed", "the extent's overlap test with >= (a point overlap)",
           "return hi - lo if hi > lo else 0", "return hi - lo if hi >= lo else 0",
           "where hi == lo both give 0", SUPPORT),
    Mutant("face-lowest-le", "the face's least x updated on <= (ties)",
           "if lo is None or x < lo:", "if lo is None or x <= lo:", "an equal x replaces an equal x", SUPPORT),
    Mutant("floor-any-height", "every triangle rests on the floor (its lowest face at any height)",
           "    if s[2] != 0:\n        return None", "    if s[2] < 0:\n        return None", None, SUPPORT),
    Mutant("floor-corner-not-a-support", "a corner on the floor is no support (only a face is)",
           "        if fe is not None:\n            ext[FLOOR] = fe", "        if fe:\n            ext[FLOOR] = fe", None),
    Mutant("supports-left-blockers", "the supports are the blockers to the left (direction L), not below (D)",
           "self.contacts_at(state, t, 0, self.candidates(state, t, pairs), 0)",
           "self.contacts_at(state, t, 1, self.candidates(state, t, pairs), 0)", None, PROTOCOL),
    Mutant("supports-extent-unshifted", "the exact kernel's extent of an image contact taken without its shift",
           "out.append((bid, ox, contact_extent(t.c, t.s, b.c, b.s, ox)))",
           "out.append((bid, ox, contact_extent(t.c, t.s, b.c, b.s, 0)))", None, PROTOCOL),
    # --- R24's order: which of two triangles lies above (kernel/support.py lies_above)
    Mutant("above-flat-strict", "b above t only when b.y0 > t.y1 (a flat contact not a separation)",
           "return bs[2] >= ts[3] or", "return bs[2] > ts[3] or", None, SUPPORT),
    Mutant("above-backslash-strict", "the '\\' separation compared with > ",
           "bs[4] + ox >= ts[5]", "bs[4] + ox > ts[5]", None, SUPPORT),
    Mutant("above-slash-strict", "the '/' separation compared with <",
           "bs[7] + ox <= ts[6]", "bs[7] + ox < ts[6]", None, SUPPORT),
    Mutant("above-backslash-unshifted", "the '\\' separation without the image shift",
           "bs[4] + ox >= ts[5]", "bs[4] >= ts[5]", None, SUPPORT),
    Mutant("above-slash-unshifted", "the '/' separation without the image shift",
           "bs[7] + ox <= ts[6]", "bs[7] <= ts[6]", None, SUPPORT),
    Mutant("above-no-flat", "the flat separation left out of 'above'",
           "return bs[2] >= ts[3] or", "return", None, SUPPORT),
    Mutant("above-exact-unshifted", "the exact kernel's above() drops the image shift",
           "return lies_above(t.s, b.s, ox)", "return lies_above(t.s, b.s, 0)", None, PROTOCOL),
    # --- R23: the shares of the load passed down
    Mutant("shares-single-shortcut", "no shortcut for a single support (the ratio m / m or 1/1)",
           "    if len(rests) == 1:\n        return [(rests[0][0], _ONE)]", "",
           "one support of extent m gets m / m = 1, one of extent 0 the equal share 1/1: the same list", None),
    Mutant("shares-corners-listed", "corner contacts listed with a share of 0 beside the faces",
           "return [(bid, Fraction(m, total)) for bid, m in rests if m]",
           "return [(bid, Fraction(m, total)) for bid, m in rests]", None, None),
    Mutant("shares-corner-fraction", "corners-only shares of 1/(k+1) (a part of the load lost)",
           "q = Fraction(1, len(rests))", "q = Fraction(1, len(rests) + 1)", None, None),
    Mutant("shares-largest-ratio", "face shares m / max m, not m / sum m (more load passed down than carried)",
           "total = sum(m for _, m in rests)", "total = max(m for _, m in rests)", None, None),
    Mutant("pass-ignores-shares", "each supporter receives the whole load of what rests on it",
           "lam += v if q == 1 else v * q", "lam += v", None, None),
    Mutant("floor-ignores-shares", "the floor's receipt counted without the shares",
           "total += v if q == 1 else v * q", "total += v", None, None),
    Mutant("nothing-enters", "the exposed width left out of the load (only what rests on it)",
           "lam = exposed.get(tid, _ZERO)", "lam = _ZERO", None, None),
    # --- R25's order: Kahn's traversal
    Mutant("kahn-one-early", "a triangle taken when one of those resting on it is still waiting",
           "                    if n == 0:\n                        queue.append(bid)",
           "                    if n <= 1 and bid not in queue:\n                        queue.append(bid)", None, None),
    # --- R24's order: the envelope
    Mutant("envelope-ascending", "the envelope built from the lowest tops up",
           "for t in sorted(st.tris.values(), key=_top, reverse=True):", "for t in sorted(st.tris.values(), key=_top):",
           None, None),
    Mutant("envelope-stop-strict", "the envelope's early stop only below the lowest holder's bottom (<, not <=)",
           "if not bare and low is not None and t.s[3] <= low:", "if not bare and low is not None and t.s[3] < low:",
           None, None),
    Mutant("envelope-stop-early", "the envelope's early stop one unit above the lowest holder's bottom",
           "if not bare and low is not None and t.s[3] <= low:", "if not bare and low is not None and t.s[3] <= low + 1:",
           None, None),
    Mutant("envelope-low-highest", "the early stop's bound is the highest bottom of a holder, not the lowest",
           "if took and (low is None or t.s[2] < low):", "if took and (low is None or t.s[2] > low):", None, None),
    Mutant("envelope-not-merged", "the envelope's equal neighbours never merged",
           "        if held[k] == held[k - 1]:\n            del xs[k]", "        if False:\n            del xs[k]",
           "the exposed widths are summed over the pieces of each holder: split pieces give the same sums", None),
    Mutant("envelope-last-piece", "the piece ending at W taken as an inner one (<= W)",
           "hi = bisect_right(xs, b) - 1 if b < wsc else len(xs)", "hi = bisect_right(xs, b) - 1 if b <= wsc else len(xs)",
           None, None),
    Mutant("envelope-clip-ge", "an image's left end clipped to 0 with >= ",
           "a = x0 + ox if x0 + ox > 0 else 0", "a = x0 + ox if x0 + ox >= 0 else 0", "at x0 + ox == 0 both give 0", None),
    # --- the periodic seam
    Mutant("envelope-no-left-image", "the envelope starts at the stored image (k = 0): no image shifted left by W",
           "k = _first_image(x1, wsc)", "k = 0", None, None),
    Mutant("envelope-one-image", "one image of each triangle in the envelope (the first that meets (0, W))",
           "                k += 1\n", "                break\n", None, None),
    Mutant("envelope-relative-shift", "the holder's image shift left out of above()'s relative shift",
           "above(h[0], t, ox - h[1])", "above(h[0], t, ox)", None, None),
    Mutant("envelope-shift-sign", "above()'s relative shift with the wrong sign",
           "above(h[0], t, ox - h[1])", "above(h[0], t, h[1] - ox)", None, None),
    Mutant("fix-no-images", "the incremental fix asks the changed triangle in the plane only",
           "pairs = [(b, ox) for ox in (0, -wsc, wsc) if", "pairs = [(b, ox) for ox in (0,) if", None, None),
    Mutant("touching-no-images", "the contact graph's candidates in the plane only",
           "            for ox in (0, -wsc, wsc):\n                if bs[0] + ox <= x1",
           "            for ox in (0,):\n                if bs[0] + ox <= x1", None, None),
    # --- boundaries of the incremental bookkeeping
    Mutant("refresh-flat-strict", "after a change, a triangle whose bottom is at the changed one's top not asked again",
           "if b.s[2] <= top:", "if b.s[2] < top:", None, None),
    Mutant("fix-bearer-ge", "the fix asks a bearer whose bottom is at the borne one's top (> not >=)",
           "if b is None or b.s[2] >= xs[3]:", "if b is None or b.s[2] > xs[3]:", _MORE_ASKED, None),
    Mutant("touching-below-gt", "the candidates below keep one whose bottom is at t's top (> not >=)",
           "if below and bs[2] >= top:", "if below and bs[2] > top:", _MORE_ASKED, None),
    Mutant("fix-supporters-not-seeded", "a fixed triangle's supporters not recomputed (their share of it changed)",
           "seeds.update(rests)         # every supporter's share changes with the total", "pass", None, None),
    Mutant("exposure-change-not-seeded", "a triangle whose exposed width changed not recomputed",
           "seeds.update(tid for tid, e in exposed.items() if old.get(tid) != e)", "pass", None, None),
    Mutant("forget-not-seeded", "a removed triangle's supporters not recomputed",
           "                seeds.add(bid)     # it no longer receives what tid carried", "                pass", None,
           None),
    # --- R26: the local stress, and the weight of R25
    Mutant("factor-height", "the stress factor over the triangle's height, not its width",
           "(lam.denominator * (t.s[1] - t.s[0]))", "(lam.denominator * (t.s[3] - t.s[2]))", None, None),
    Mutant("factor-zero-shortcut", "no shortcut for a zero load",
           "            if not lam:\n                factors[tid] = 0.0\n            elif native:",
           "            if native:", _ZERO_SAME, None),
    Mutant("weight-area-doubled", "the self-weight of a triangle twice its area",
           "one2 = 2 * st.one * st.one", "one2 = st.one * st.one", None, None),
    # --- the Shapely kernel's answers (kernel/shapely_kernel.py supports, above)
    Mutant("shapely-extent-any-ends", "a GEOS contact's extent trusted whatever its ends (not two vertices)",
           "if xy and all((p[0], p[1]) in verts for p in xy):", "if xy:", None, SHAPELY),
    Mutant("shapely-extent-fallback-unshifted", "the exact fallback of an extent across the seam without the shift",
           "                e = contact_extent(t.c, t.s, b.c, b.s, ox)", "                e = contact_extent(t.c, t.s, b.c, b.s, 0)",
           None, SHAPELY),
    Mutant("shapely-above-reach-short", "above()'s upward sweep one unit short (to b's top, not past it)",
           "reach = b.s[3] - t.s[2] + 1", "reach = b.s[3] - t.s[2]", None, SHAPELY),
    Mutant("shapely-above-unshifted", "above() sweeps against b's stored image, not b + ox",
           "        im = self._image(cache, state, b, ox)\n        reach", "        im = self._image(cache, state, b, 0)\n        reach",
           None, SHAPELY),
    Mutant("shapely-above-uncertified", "above() trusts GEOS where the floats are not certified",
           "            if why is not None:\n                self.fallbacks[why] += 1\n                return lies_above",
           "            if False:\n                self.fallbacks[why] += 1\n                return lies_above", None, SHAPELY),
    Mutant("shapely-above-no-reach-bits", "above()'s certificate leaves out the reach's bits",
           "why = self._certified(state, (me, im), reach)", "why = self._certified(state, (me, im))", None, SHAPELY),
    Mutant("shapely-load-no-carry", "the load certificate without the carry bit of the extra integer",
           "extra.bit_length()) + (1 if extra else 0)", "extra.bit_length())", None, SHAPELY),
]


def _sets() -> list[str]:
    from triclast.golden import suite

    return ["load-paths-cave", *(n for n in suite.names() if suite.scene(n).fracture and n not in SLOW)]


def _golden_child(out: str) -> int:
    """Write the JSON list of the (set, kernel) whose files differ from the unmutated copy's (a crash counts).

    No load-path set is stored in the repository, so the reference is the copy's first answer, the unmutated
    code's (:func:`mutation.run` asks every stage of it before any mutant): kept beside *out* as one SHA-256 of
    every set's files per (set, kernel), and written only when nothing crashed and the Shapely kernel's files are
    the exact kernel's; that first answer lists what broke either.
    """
    from triclast.effects.loads import LOAD_PATHS
    from triclast.golden import suite
    from triclast.golden.record import build_files
    from triclast.kernel.modes import make_kernel
    from triclast.scene import Scene

    got = {}
    for name in _sets():
        for mode in ("exact", "shapely"):
            try:
                if name == "load-paths-cave":
                    sc, stream = Scene.from_toml(mutation.ROOT / CAVE), None
                else:
                    s = suite.SUITE[name]
                    sc = suite.scene(name).replace(stress=LOAD_PATHS)
                    stream = s.stream(sc) if s.stream else None
                sim = sc.build_simulation(events=True, tape=True, kernel=make_kernel(mode),
                                          **({"stream": stream} if stream is not None else {}))
                files = build_files(sc, name=name, sim=sim)
                got[f"{name} {mode}"] = hashlib.sha256(json.dumps(files, sort_keys=True).encode()).hexdigest()
            except Exception as e:  # a mutant may crash a run: that is a kill too
                got[f"{name} {mode}"] = f"crash: {type(e).__name__}"
    ref = Path(out).with_name("golden-loads-reference.json")
    if ref.exists():
        want = json.loads(ref.read_text())
        bad = sorted(k for k in want.keys() | got.keys() if got.get(k) != want.get(k))
    else:
        bad = sorted(k for k, v in got.items() if v.startswith("crash")
                     or (k.endswith(" shapely") and v != got[k.replace(" shapely", " exact")]))
        if not bad:
            ref.write_text(json.dumps(got, sort_keys=True))
    Path(out).write_text(json.dumps(bad))
    return 0


def stages(box: Sandbox) -> list[mutation.Stage]:
    """The stages, in order (the module's docstring); the golden stage's reference is its first answer."""
    rules = [f for f in RULES if (box.root / f).exists()]
    return [("doctests", lambda: box.pytest(DOCTESTS, doctests=True)), ("tests", lambda: box.pytest(TESTS, f"not {STUDY}")),
            ("golden", lambda: box.golden_agrees(__file__)), ("golden-tests", lambda: box.pytest(GOLDEN_TESTS)),
            ("study", lambda: box.pytest(TESTS, STUDY)), *([("rules", lambda: box.pytest(rules))] if rules else [])]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--only", nargs="+", help="run only these mutants (by name)")
    ap.add_argument("--why", action="store_true", help="name the first failing test of each kill")
    ap.add_argument("--tests", nargs="+", help="run the mutants against these test files alone (one stage)")
    ap.add_argument("--golden-child", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.golden_child:
        return _golden_child(a.golden_child)
    chosen = stages if not a.tests else lambda box: [("tests", lambda: box.pytest(a.tests))]
    return mutation.run([m for m in MUTANTS if not a.only or m.name in a.only], chosen, LOADS,
                        prefix="triclast-load-mutants-", why=a.why)


if __name__ == "__main__":
    sys.exit(main())
