"""Write docs/vectors/triclast-vectors.json: language-neutral test vectors.

    python examples/engine-author/make_vectors.py            # rewrite the file
    python examples/engine-author/make_vectors.py --check    # exit 1 if it is stale
    python make_vectors.py --out triclast-vectors.json       # write it elsewhere (a copy of this folder)

The vectors are made with triclast's own public functions
(``triclast.rng.Stream``, ``triclast.scene.build_hand_made``,
``triclast.io.canonical_text``, ``triclast.io.state_hash``) and numpy's
PCG64, and the script checks the written-down PCG64 specification (the
multiplier, step-then-output, XSL-RR) against numpy while it runs, so the
file states what the reference engine does.  tests/test_engine_author_kit.py
regenerates them in memory and asserts the committed file is identical.

Sections of the file:

- ``pcg64``: the generator's constants and rules; for a few seeds the
  initial state and increment (as golden.json records them), the state after
  each of the first steps, the first raw 64-bit outputs, and b, u of each;
- ``canonical``: states with their canonical text and SHA-256 (R20);
- ``removal``: (b, n, k) for k = (b n) >> 53 (R12), with floor(u n) in
  float64 beside it, which rounds up in the marked cases.
"""

from __future__ import annotations

import json
import math
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np

from triclast.io import canonical_text, state_hash, state_to_dict
from triclast.rng import Stream
from triclast.scene import build_hand_made

OUT = Path(__file__).resolve().parents[2] / "docs" / "vectors" / "triclast-vectors.json"

MULTIPLIER = 0x2360ED051FC65DA44385DF649FCCF645
MASK128 = (1 << 128) - 1
MASK64 = (1 << 64) - 1
SEEDS = (0, 1, 7, 12345)
N_OUT = 10
N_STATES = 3


def _rotr64(x, r):
    return ((x >> r) | (x << ((64 - r) & 63))) & MASK64


def pcg64_outputs(state, inc, n):
    """The written-down PCG64: step first, then XSL-RR of the new state.  Returns (states, raws)."""
    states, raws = [], []
    for _ in range(n):
        state = (state * MULTIPLIER + inc) & MASK128
        hi, lo = state >> 64, state & MASK64
        states.append(state)
        raws.append(_rotr64(hi ^ lo, hi >> 58))
    return states, raws


def pcg64_case(seed):
    stream = Stream(seed)
    st = stream.initial_state
    states, raws = pcg64_outputs(st["state"], st["inc"], N_OUT)
    # the specification agrees with numpy's bit generator and with triclast's stream
    bg = np.random.PCG64(seed)
    assert bg.state["state"] == {"state": st["state"], "inc": st["inc"]}
    assert st["inc"] % 2 == 1
    assert bg.random_raw(N_OUT).tolist() == raws
    bits = [stream.bits("remove", None) for _ in range(N_OUT)]
    assert bits == [r >> 11 for r in raws]
    us = [b * 2.0**-53 for b in bits]
    assert us == np.random.Generator(np.random.PCG64(seed)).random(N_OUT).tolist()
    return {
        "seed": seed,
        "state": str(st["state"]),
        "inc": str(st["inc"]),
        "states": [str(s) for s in states[:N_STATES]],
        "raw": [str(r) for r in raws],
        "b": bits,
        "u": us,
    }


def _case(name, note, width, height, triangles, ids=None):
    state = build_hand_made(width, height, triangles, ids=ids)
    text = canonical_text(state)
    return {
        "name": name,
        "note": note,
        "width": width,
        "height": height,
        "triangles": state_to_dict(state)["triangles"],
        "text": text,
        "sha256": state_hash(state),
    }


def canonical_cases():
    e = Fraction(1, 2**100)
    h = Fraction(1, 2)

    def pt(x, y):
        return (str(Fraction(x)), str(Fraction(y)))

    return [
        _case("contract example", "MODEL.md R20's example: one generation-0 triangle",
              2, 1, [((1, 0), (1, 1), (0, 0))]),
        _case("empty state", "no triangle: the SHA-256 of the empty text", 2, 1, []),
        _case("negative and fractional",
              "ids with gaps; a generation-2 triangle sticking out left of x = 0 (R = (-1/4, 0)); "
              "a generation-1 triangle; one given with P.x = -3/4, stored shifted by W = 3 (R3)",
              3, 2,
              [(pt("1/4", 0), pt("1/4", "1/2"), pt("-1/4", 0)),
               (pt("3/2", "1/2"), pt(1, 0), pt(2, 0)),
               (pt("-3/4", 1), pt("-1/4", 1), pt("-3/4", "3/2"))],
              ids=[3, 7, 8]),
        _case("beyond float64",
              "coordinates 3 + 2^-100 and 1 + 2^-70: denominators 2^100, numerators above 2^64 "
              "(no float64 holds them; an engine needs big integers or must refuse)",
              4, 3,
              [(pt(3 + e, 1 + Fraction(1, 2**70)), pt(3 + e, 2 + Fraction(1, 2**70)), pt(2 + e, 1 + Fraction(1, 2**70))),
               (pt(h, 0), pt(h, h), pt(0, 0))]),
    ]


def _floor_float(b, n):
    return math.floor((b * 2.0**-53) * n)


def removal_cases():
    pairs = [(0, 200), (2**53 - 1, 200), (2**52, 200), (2**52 - 1, 200), (2**53 - 1, 1), (1234567890123456, 7)]
    # cases where u * n in float64 rounds up to the next integer: b n just below a multiple of 2^53
    for n in (3, 7, 100, 199, 1000, 12345):
        for j in range(1, n):
            b = -(-(j << 53) // n) - 1
            if _floor_float(b, n) != (b * n) >> 53:
                pairs.append((b, n))
                break
    cases = []
    for b, n in pairs:
        k = (b * n) >> 53
        f = _floor_float(b, n)
        cases.append({"b": b, "n": n, "k": k, "floor_u_n_float64": f, "float64_rounds_up": f != k})
    return cases


def build():
    """The vectors file's text."""
    doc = {
        "format": "triclast-vectors",
        "version": 1,
        "contract": 1,
        "about": "Test vectors for engines reproducing triclast (docs/checking-an-engine.md). "
                 "Generated by examples/engine-author/make_vectors.py; do not edit by hand.",
        "pcg64": {
            "about": "numpy's PCG64 (PCG XSL RR 128/64). Start from golden.json's pcg64.state and pcg64.inc "
                     "(decimal strings; inc is already the odd increment, use it as it is). "
                     "Each draw: state = (state * multiplier + inc) mod 2^128, then raw = output(new state).",
            "multiplier": "0x2360ED051FC65DA44385DF649FCCF645",
            "multiplier_decimal": str(MULTIPLIER),
            "output": "XSL-RR: hi = state >> 64, lo = state mod 2^64, rot = hi >> 58, raw = rotr64(hi xor lo, rot)",
            "draw": "b = raw >> 11 (53 bits), u = b * 2^-53",
            "cases_about": "seed: the seed numpy.random.PCG64(seed) was given (through numpy's SeedSequence; an engine "
                           "does not need it). states: the state after steps 1, 2, 3. raw: the first outputs (decimal).",
            "cases": [pcg64_case(s) for s in SEEDS],
        },
        "canonical": {
            "about": "R20: one line per triangle in ascending id, '<id> <r> Px Py Qx Qy Rx Ry' and '\\n', "
                     "coordinates as reduced num/den with the denominator always written; sha256 of that text. "
                     "triangles: the rows as a state file stores them (after R3's normalisation).",
            "cases": canonical_cases(),
        },
        "removal": {
            "about": "R12: k = (b * n) >> 53 in integers, the position in the ascending-id list of the n triangles. "
                     "floor_u_n_float64 is floor(u * n) computed in float64: it differs from k where float64_rounds_up.",
            "cases": removal_cases(),
        },
    }
    return _dump(doc) + "\n"


def _dump(obj, indent=0):
    """JSON with lists of scalars on one line (deterministic, readable)."""
    pad = " " * indent
    if isinstance(obj, dict) and obj and all(not isinstance(v, (dict, list)) for v in obj.values()):
        line = pad + "{" + ", ".join(f"{json.dumps(k)}: {json.dumps(v)}" for k, v in obj.items()) + "}"
        if len(line) <= 110:
            return line
    if isinstance(obj, dict):
        items = [f'{pad} {json.dumps(k)}: {_dump(v, indent + 1).lstrip()}' for k, v in obj.items()]
        return pad + "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(obj, list):
        if all(not isinstance(v, (dict, list)) for v in obj):
            return pad + "[" + ", ".join(json.dumps(v) for v in obj) + "]"
        return pad + "[\n" + ",\n".join(_dump(v, indent + 1) for v in obj) + "\n" + pad + "]"
    return pad + json.dumps(obj)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    out = OUT
    if "--out" in argv:
        k = argv.index("--out")
        if k + 1 >= len(argv):
            print("--out needs a file name", file=sys.stderr)
            return 2
        out = Path(argv[k + 1])
    text = build()
    if "--check" in argv:
        if not out.exists() or out.read_text() != text:
            print(f"{out} is stale: run python {Path(__file__).name}", file=sys.stderr)
            return 1
        print(f"{out} is up to date")
        return 0
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
