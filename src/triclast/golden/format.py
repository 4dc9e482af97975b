"""The golden-set format (``triclast-golden``, version 1): names, exact encodings, line checks.

See docs/formats.md for every field and its JSON Schema.  Exact numbers
are exact in the files: coordinates and drops are reduced fractions
``"num/den"``, every draw is its 53-bit integer ``b`` (``u = b / 2**53``),
the 128-bit PCG64 state is a decimal string, and a float64 (the stress) is
written as the shortest decimal that reads back to the same double, with
``float.hex`` beside it.
"""

from __future__ import annotations

import hashlib
import json
import math
from fractions import Fraction
from pathlib import Path

from triclast.errors import SceneError, StateFormatError
from triclast.io import parse_json, read_text
from triclast.kernel.sweep import DIRECTION_NAMES

__all__ = [
    "GOLDEN_FORMAT",
    "GOLDEN_VERSION",
    "U_RULE",
    "frac",
    "frac_int",
    "unfrac",
    "step_label",
    "parse_step",
    "default_steps",
    "encode_event",
    "encode_point",
    "read_jsonl",
    "check_events",
    "check_draws",
    "triangles_of",
    "EVENT_KEYS",
    "dumps",
    "dumps_line",
    "sha256_text",
    "float_pair",
]

GOLDEN_FORMAT = "triclast-golden"
GOLDEN_VERSION = 1

#: the u rule of R14, written into every manifest
U_RULE = "u = (raw >> 11) * 2**-53 for the next 64-bit PCG64 output raw"

_DIR = {name: d for d, name in enumerate(DIRECTION_NAMES)}


# --------------------------------------------------------------- encodings
def frac(value):
    """An exact rational as ``"num/den"`` (denominator always written); None stays None.

    >>> frac(Fraction(-3, 4)), frac(2), frac(None)
    ('-3/4', '2/1', None)
    """
    if value is None:
        return None
    value = Fraction(value)
    return f"{value.numerator}/{value.denominator}"


def frac_int(v):
    """A big integer as a decimal string (JSON readers may round big numbers); None stays None."""
    return None if v is None else str(int(v))


def unfrac(text, where):
    """Inverse of :func:`frac`, with StateFormatError naming *where* on bad input."""
    if text is None:
        return None
    if isinstance(text, bool) or not isinstance(text, (str, int)):
        raise StateFormatError(f"{where}: {text!r} is not an exact number 'num/den'")
    try:
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise StateFormatError(f"{where}: {text!r} is not an exact number 'num/den'") from None


def float_pair(x):
    """A float64 as (shortest round-trip decimal, hex); inf/nan as None."""
    if x is None or not math.isfinite(x):
        return None, None
    return x, float.hex(x)


def step_label(kind, n):
    """The name of a snapshot step: ``i`` (after initialisation iteration n) or ``p`` (after pass n).

    >>> step_label("i", 10), step_label("p", 3)
    ('i0010', 'p0003')
    """
    return f"{kind}{n:04d}"


def parse_step(text):
    """``"i10"`` / ``"p0003"`` -> ("i", 10); SceneError otherwise.

    >>> parse_step("i10"), parse_step("p0003")
    (('i', 10), ('p', 3))
    """
    if not isinstance(text, str) or len(text) < 2 or text[0] not in "ip" or not text[1:].isdigit():
        raise SceneError(f"snapshot step {text!r} must be i<iteration> or p<pass>, e.g. i10 or p3")
    return text[0], int(text[1:])


def default_steps(iterations, passes=None):
    """Iterations 0, 1, 2, 4, 8, ... and the last; passes 1, 2, 4, 8, ... (early divergences matter most).

    >>> default_steps(10, 5)
    ['i0000', 'i0001', 'i0002', 'i0004', 'i0008', 'i0010', 'p0001', 'p0002', 'p0004', 'p0005']
    """
    its = {0, iterations}
    k = 1
    while k < iterations:
        its.add(k)
        k *= 2
    out = [step_label("i", n) for n in sorted(its)]
    ps = set()
    last = 4096 if passes is None else passes
    k = 1
    while k < last:
        ps.add(k)
        k *= 2
    if last:
        ps.add(last)
    return out + [step_label("p", n) for n in sorted(ps)]


def encode_event(ev):
    """One engine event tuple (``sim.events``) as the JSON object of the event log.

    >>> encode_event(("move", 7, 1, 3, 1))
    {'k': 'move', 'id': 7, 'dir': 'L', 'drop': '3/2'}
    >>> encode_event(("rest", 7, (-1, -1, -1)))
    {'k': 'rest', 'id': 7, 'cons': [-1, -1, -1]}
    """
    kind = ev[0]
    if kind == "move":
        _, tid, d, drop, scale = ev
        return {"k": "move", "id": tid, "dir": DIRECTION_NAMES[d], "drop": frac(Fraction(drop, 1 << scale))}
    if kind == "rest":
        return {"k": "rest", "id": ev[1], "cons": list(ev[2])}
    if kind == "remove":
        return {"k": "remove", "id": ev[1]}
    if kind == "add":
        return {"k": "add", "ids": list(ev[1])}
    if kind == "split":
        return {"k": "split", "id": ev[1], "children": [ev[2], ev[3]]}
    if kind == "iteration":
        return {"k": "iteration", "n": ev[1]}
    if kind == "pass":
        s = ev[1]
        stress, hx = float_pair(s["stress"])
        return {"k": "pass", "pass": s["pass"], "level": s["level"], "stress": stress, "stress_hex": hx,
                "n": s["n"], "fractures": s["fractures"], "triangles": s["triangles"],
                "level_complete": s["level_complete"], "first": s["first"]}
    if kind == "level":
        return {"k": "level", **encode_point(ev[1])}
    raise ValueError(f"unknown event {ev!r}")


def encode_point(p):
    stress, hx = float_pair(p["stress"])
    e = p.get("void_ratio")
    return {
        "level": p["level"],
        "pass": p["pass"],
        "stress": stress,
        "stress_hex": hx,
        "void_ratio": frac(e) if isinstance(e, (int, Fraction)) else None,
        "triangles": p["triangles"],
        "fractures": p["fractures"],
        "by_generation": {str(r): n for r, n in p["by_generation"].items()},
        "passes": p["passes"],
    }


def dumps_line(obj):
    """One JSON Lines line (compact)."""
    return json.dumps(obj, separators=(",", ":"))


def dumps(obj):
    """A JSON file's text, as triclast writes every one (indent 1, final newline)."""
    return json.dumps(obj, indent=1) + "\n"


def sha256_text(data):
    """SHA-256 (hex) of a text's UTF-8 bytes: the checksums a manifest lists."""
    return hashlib.sha256(data.encode("utf-8")).hexdigest()


def read_jsonl(path, text=None, what="file"):
    """The objects of a JSON Lines file, StateFormatError naming the bad line."""
    path = Path(path)
    if text is None:
        text = read_text(path, what, missing=f"missing {what}")
    out = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        obj = parse_json(line, path, line=n)
        if not isinstance(obj, dict):
            raise StateFormatError(f"{path}: line {n} is not a JSON object")
        out.append(obj)
    if text and not text.endswith("\n"):
        raise StateFormatError(f"{path}: the last line has no newline; the file is truncated")
    return out


EVENT_KEYS = {
    "remove": ("id",),
    "move": ("id", "dir", "drop"),
    "rest": ("id", "cons"),
    "add": ("ids",),
    "split": ("id", "children"),
    "iteration": ("n",),
    "pass": ("pass", "stress", "n", "fractures", "triangles"),
    "level": ("level", "stress", "triangles"),
}

_DRAW_KEYS = ("i", "b", "purpose")


def check_events(events, path, lenient=False):
    """Check every event has a known kind and its keys (StateFormatError naming the line).

    *lenient* accepts drops written as floats or decimals (a candidate checked with a tolerance).
    """
    for n, ev in enumerate(events):
        kind = ev.get("k")
        if kind not in EVENT_KEYS:
            raise StateFormatError(f"{path}: event {n} has unknown kind {kind!r} (known: {', '.join(EVENT_KEYS)})")
        for key in EVENT_KEYS[kind]:
            if key not in ev:
                raise StateFormatError(f"{path}: event {n} ({kind}) is missing key {key!r}")
        if kind == "move" and ev["dir"] not in _DIR:
            raise StateFormatError(f"{path}: event {n}: direction {ev['dir']!r} is not D, L or R")
        if kind == "move":
            drop = ev["drop"]
            if lenient and isinstance(drop, float) and math.isfinite(drop):
                continue
            if isinstance(drop, float) or isinstance(drop, str) and "." in drop and not lenient:
                raise StateFormatError(f"{path}: event {n}: drop {drop!r} is rounded; write exact numbers as 'num/den' (or check with --tolerance)")
            unfrac(drop, f"{path}: event {n} drop")
    return events


def check_draws(rows, path):
    for n, r in enumerate(rows):
        for key in _DRAW_KEYS:
            if key not in r:
                raise StateFormatError(f"{path}: draw on line {n + 1} is missing key {key!r}")
        b = r["b"]
        if isinstance(b, bool) or not isinstance(b, int) or not 0 <= b < 2**53:
            raise StateFormatError(f"{path}: draw {r['i']}: b must be an integer in [0, 2**53), got {b!r}")
    return rows


def triangles_of(d, where):
    """{id: (r, 6 Fractions)} of a state-format dict, checking only the row shapes."""
    rows = d.get("triangles")
    if not isinstance(rows, list):
        raise StateFormatError(f"{where}: missing key 'triangles' (a list of [id, r, Px, Py, Qx, Qy, Rx, Ry])")
    out = {}
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 8 or not all(isinstance(v, int) and not isinstance(v, bool) for v in row[:2]):
            raise StateFormatError(f"{where}: triangles[{i}] must be [id, r, Px, Py, Qx, Qy, Rx, Ry]")
        out[row[0]] = (row[1], tuple(unfrac(v, f"{where}: triangle {row[0]}") for v in row[2:]))
    return dict(sorted(out.items()))


