"""Checking a candidate engine's files against a golden set.

A candidate folder holds any subset of the golden set's files, in the
same formats (docs/formats.md): ``events.jsonl``, ``tape.jsonl``,
``state.json`` (final state), ``snapshots/<step>.json``, ``curves.json``.
:func:`compare` walks each of them against the golden set and reports the
first divergence in run order (the earliest event it touches), with its
context; :func:`picture` draws the neighbourhood at that moment with both
versions overlaid.

Exact mode (the default) asks for the same decisions and the same exact
numbers.  Tolerance mode (``tolerance=x``) is for engines that work in
float: decisions (which triangle, which direction, which constraints,
fractured or not, which ids) must still agree; numbers (drops, vertex
coordinates, void ratios, stresses) may differ by up to *x*, and the
largest deviation of each quantity is reported.

A fracture decision with ``|u - Pf| < 1e-12`` (R16), or a first pass whose
two smallest stresses are that close, is a near-tie: when the first
divergence falls in such a pass the report says so and it is not counted
as a divergence (status ``"near-tie"``).

Examples
--------
>>> import tempfile, pathlib, shutil
>>> from triclast.scene import Scene
>>> from triclast import golden
>>> from triclast.golden.check import compare, load_candidate
>>> tmp = pathlib.Path(tempfile.mkdtemp())
>>> _ = golden.generate(Scene(nx=3, ny=3, iterations=5, seed=1, fracture=False), tmp / "g")
>>> (tmp / "c").mkdir(); _ = shutil.copy(tmp / "g" / "events.jsonl", tmp / "c")
>>> rep = compare(golden.load(tmp / "g"), load_candidate(tmp / "c"))
>>> rep.status, rep.compared
('agree', ['events'])
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from triclast.errors import StateFormatError
from triclast.golden.format import check_draws, check_events, frac, read_jsonl
from triclast.io import parse_json

__all__ = [
    "Candidate",
    "Divergence",
    "Report",
    "load_candidate",
    "compare",
    "picture",
    "hash_triangles",
    "NEAR_TIE",
]

#: R16: a fracture decision this close to Pf is a near-tie, not a divergence
NEAR_TIE = 1e-12

#: numbers that may differ in tolerance mode; everything else is a decision
QUANTITIES = {"drop", "stress", "void_ratio", "coordinates"}

_FIELDS = {
    "remove": ("id",),
    "move": ("id", "dir", "drop", "blocker"),
    "rest": ("id", "cons"),
    "add": ("ids",),
    "split": ("id", "children"),
    "iteration": ("n",),
    "pass": ("pass", "n", "fractures", "triangles", "level_complete", "first", "stress"),
    "level": ("level", "pass", "triangles", "fractures", "passes", "stress", "void_ratio"),
}


# ------------------------------------------------------------ candidates
def _num(v, where, lenient):
    """An exact number from a file: 'num/den' or an int; in *lenient* mode also decimals and JSON floats."""
    if isinstance(v, bool) or v is None:
        raise StateFormatError(f"{where}: {v!r} is not a number")
    if isinstance(v, int):
        return Fraction(v)
    if isinstance(v, float):
        if not lenient or not math.isfinite(v):
            raise StateFormatError(f"{where}: {v!r} is a float; write exact numbers as 'num/den' (or check with --tolerance)")
        return Fraction(v)
    if isinstance(v, str):
        try:
            f = Fraction(v)
        except (ValueError, ZeroDivisionError):
            raise StateFormatError(f"{where}: {v!r} is not a number 'num/den'") from None
        if "/" not in v and not lenient and not v.strip().lstrip("+-").isdigit():
            raise StateFormatError(f"{where}: {v!r} is a decimal; write exact numbers as 'num/den' (or check with --tolerance)")
        return f
    raise StateFormatError(f"{where}: {v!r} is not a number")


def hash_triangles(tris):
    """The canonical hash (R20) of {id: (r, 6 Fractions)}.

    >>> from fractions import Fraction as F
    >>> hash_triangles({0: (0, (F(1), F(0), F(1), F(1), F(0), F(0)))})[:16]
    '7a6c0dc88505ebd3'
    """
    text = "".join(f"{tid} {r} " + " ".join(frac(x) for x in c) + "\n" for tid, (r, c) in sorted(tris.items()))
    return hashlib.sha256(text.encode("ascii")).hexdigest()


def read_state_triangles(path, lenient=False):
    """{id: (r, 6 Fractions)} from a state file, checking only what a comparison needs.

    A candidate's state is not validated as a packing (an overlap is a
    divergence to report, not an unreadable file).  The ``sha256`` field,
    when present, must match the triangles (exact mode).
    """
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise StateFormatError(f"{path}: cannot read ({exc})") from None
    d = parse_json(text, path)
    if not isinstance(d, dict):
        raise StateFormatError(f"{path}: not a JSON object")
    if "format" in d and d["format"] != "triclast-state":
        raise StateFormatError(f"{path}: not a triclast state (format {d['format']!r}, expected 'triclast-state')")
    if "version" in d and d["version"] != 1:
        raise StateFormatError(f"{path}: state format version {d['version']!r} is not supported (this triclast reads version 1)")
    if d.get("contract", 1) != 1:
        raise StateFormatError(f"{path}: written for model contract {d['contract']!r}, this checker follows contract 1")
    rows = d.get("triangles")
    if not isinstance(rows, list):
        raise StateFormatError(f"{path}: missing key 'triangles' (a list of [id, r, Px, Py, Qx, Qy, Rx, Ry])")
    tris = {}
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 8:
            raise StateFormatError(f"{path}: triangles[{i}] must be [id, r, Px, Py, Qx, Qy, Rx, Ry]")
        tid, r = row[0], row[1]
        if isinstance(tid, bool) or not isinstance(tid, int) or isinstance(r, bool) or not isinstance(r, int):
            raise StateFormatError(f"{path}: triangles[{i}] must start with integer id and generation")
        if tid in tris:
            raise StateFormatError(f"{path}: triangle id {tid} appears twice")
        tris[tid] = (r, tuple(_num(v, f"{path}: triangle {tid}", lenient) for v in row[2:]))
    tris = dict(sorted(tris.items()))
    want = d.get("sha256")
    if want is not None and not lenient and want != hash_triangles(tris):
        raise StateFormatError(f"{path}: canonical hash does not match the triangles (file altered or truncated)")
    return tris


@dataclass
class Candidate:
    """The files a candidate folder provides (None where absent)."""

    path: Path
    events: list | None = None
    draws: list | None = None
    final: dict | None = None
    snapshots: dict = field(default_factory=dict)
    curves: dict | None = None

    @property
    def provided(self):
        out = [n for n, v in (("events", self.events), ("tape", self.draws), ("final state", self.final), ("curves", self.curves)) if v is not None]
        return out + [f"snapshot {s}" for s in sorted(self.snapshots)]


def load_candidate(path, lenient=False):
    """Read whichever of the known files a candidate folder holds; StateFormatError if unreadable or empty."""
    path = Path(path)
    if not path.is_dir():
        raise StateFormatError(f"{path}: no such candidate folder")
    cand = Candidate(path)
    p = path / "events.jsonl"
    if p.exists():
        cand.events = check_events(read_jsonl(p, what="event log"), p, lenient)
    p = path / "tape.jsonl"
    if p.exists():
        cand.draws = check_draws(read_jsonl(p, what="tape"), p)
    p = path / "state.json"
    if p.exists():
        cand.final = read_state_triangles(p, lenient)
    snapdir = path / "snapshots"
    if snapdir.is_dir():
        for f in sorted(snapdir.glob("*.json")):
            cand.snapshots[f.stem] = read_state_triangles(f, lenient)
    p = path / "curves.json"
    if p.exists():
        try:
            text = p.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise StateFormatError(f"{p}: cannot read ({exc})") from None
        cand.curves = parse_json(text, p)
        if not isinstance(cand.curves, dict):
            raise StateFormatError(f"{p}: not a JSON object")
    if not cand.provided:
        raise StateFormatError(f"{path}: holds none of events.jsonl, tape.jsonl, state.json, snapshots/*.json, curves.json")
    return cand


# ------------------------------------------------------------ the report
@dataclass
class Divergence:
    """The first place one file of the candidate differs from the golden set.

    ``event`` is the golden event index the difference belongs to (its
    position in the run); ``index`` the entry in that file (event line,
    draw index); ``decision`` False for a number beyond the tolerance.
    """

    where: str
    event: int
    what: str
    index: int | None = None
    triangle: int | None = None
    expected: object = None
    found: object = None
    decision: bool = True
    context: dict = field(default_factory=dict)

    def to_dict(self):
        return {k: _plain(v) for k, v in self.__dict__.items()}


def _plain(v):
    if isinstance(v, Fraction):
        return frac(v)
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


@dataclass
class Report:
    """Result of :func:`compare`.

    status is ``"agree"``, ``"diverge"`` or ``"near-tie"``; ``first`` the
    earliest divergence (None when they agree); ``divergences`` the first
    one of each file; ``deviations`` the largest |difference| of each
    quantity (tolerance mode; exact mode records them too, 0 when equal).
    """

    status: str
    compared: list
    first: Divergence | None = None
    divergences: list = field(default_factory=list)
    deviations: dict = field(default_factory=dict)
    tolerance: float | None = None
    near_tie: dict | None = None
    notes: list = field(default_factory=list)

    @property
    def exit_code(self):
        return 1 if self.status == "diverge" else 0

    def to_dict(self):
        return {
            "status": self.status,
            "tolerance": self.tolerance,
            "compared": self.compared,
            "first": self.first.to_dict() if self.first else None,
            "divergences": [d.to_dict() for d in self.divergences],
            "deviations": self.deviations,
            "near_tie": self.near_tie,
            "notes": self.notes,
        }

    def text(self):
        mode = "exact" if self.tolerance is None else f"tolerance {self.tolerance:g}"
        lines = [f"triclast check ({mode}): {self.status.upper()}; compared {', '.join(self.compared)}"]
        if self.first is not None:
            d = self.first
            lines.append(f"first divergence: {d.where}, {d.what}")
            lines.append(f"  at golden event {d.event}" + (f" ({d.context['during']})" if "during" in d.context else ""))
            if d.index is not None:
                lines.append(f"  entry {d.index} of the candidate's {d.where}")
            if d.triangle is not None:
                lines.append(f"  triangle {d.triangle}")
            lines.append(f"  expected: {_show(d.expected)}")
            lines.append(f"  found:    {_show(d.found)}")
            for key in ("before", "blocker", "blocker_vertices", "expected_vertices", "found_vertices", "deviation"):
                if key in d.context:
                    lines.append(f"  {key.replace('_', ' ')}: {_show(d.context[key])}")
            for ev in d.context.get("previous", []):
                lines.append(f"    previous: {_show(ev)}")
        if self.near_tie:
            nt = self.near_tie
            lines.append(f"near-tie: pass {nt['pass']}, draw {nt['draw']} (triangle {nt['triangle']}, |u - Pf| = {nt['gap']:.3g} < {NEAR_TIE:g});"
                         " R16 functions are not correctly rounded everywhere, so the runs may part here; not a divergence")
        for d in self.divergences:
            if d is not self.first:
                lines.append(f"also: {d.where} differs at golden event {d.event}: {d.what}")
        if self.deviations:
            lines.append("largest deviations: " + ", ".join(f"{k} {v:.3g}" for k, v in sorted(self.deviations.items())))
        lines.extend(self.notes)
        return "\n".join(lines)


def _show(v):
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_show(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_show(x) for x in v) + "]"
    if isinstance(v, Fraction):
        return frac(v)
    return str(v)


# ---------------------------------------------------------- comparisons
class _Dev:
    def __init__(self, tol):
        self.tol = tol
        self.max = {}

    def quantity(self, name, a, b):
        """True when a and b agree (exactly, or within the tolerance); records the deviation."""
        if a is None or b is None:
            return a is None and b is None
        diff = abs(float(Fraction(a) - Fraction(b))) if not isinstance(a, float) and not isinstance(b, float) else abs(float(a) - float(b))
        if name == "stress":
            diff = diff / max(abs(float(a)), 1e-300)
        self.max[name] = max(self.max.get(name, 0.0), diff)
        if self.tol is None:
            return Fraction(a) == Fraction(b) if not isinstance(a, float) else float(a) == float(b)
        return diff <= self.tol


def _exact(v, where):
    if isinstance(v, float):
        return v
    return _num(v, where, True) if v is not None else None


def _event_diff(g, c, dev):
    """None when the events agree, else (field, expected, found, decision)."""
    if g["k"] != c["k"]:
        return "kind", g, c, True
    for key in _FIELDS[g["k"]]:
        if key not in c:
            continue
        a, b = g.get(key), c[key]
        if key in ("drop", "void_ratio"):
            if not dev.quantity(key, _exact(a, "golden"), _exact(b, f"candidate {key}")):
                return key, a, b, False
        elif key == "stress":
            if not dev.quantity("stress", a, b if b is None else float(b)):
                return key, a, b, False
        elif a != b:
            return key, a, b, True
    return None


def _during(golden, i):
    """Which iteration or pass golden event *i* belongs to, in words."""
    its = passes = 0
    for ev in golden.events[:i]:
        if ev["k"] == "iteration":
            its = ev["n"]
        elif ev["k"] == "pass":
            passes = ev["pass"]
    if passes or any(ev["k"] == "pass" for ev in golden.events[i:i + 1]):
        return f"compression pass {passes + 1}"
    if i < len(golden.events) and golden.events[i]["k"] == "iteration":
        return f"end of initialisation iteration {golden.events[i]['n']}"
    if its == 0 and not any(ev["k"] == "remove" for ev in golden.events[:i]):
        return "settling the start (constraints of the initial state, R12)"
    return f"initialisation iteration {its + 1}"


def _vertices(st, tid):
    if tid is None or tid < 0 or tid not in st:
        return None
    p, q, r = st[tid].vertices()
    return {"P": [frac(p[0]), frac(p[1])], "Q": [frac(q[0]), frac(q[1])], "R": [frac(r[0]), frac(r[1])]}


def compare_events(golden, cev, dev):
    kinds = {e["k"] for e in cev}
    gsel = [(i, e) for i, e in enumerate(golden.events) if e["k"] in kinds]
    for j, (i, g) in enumerate(gsel):
        if j >= len(cev):
            return Divergence("events", i, f"the candidate's event log ends after {j} events; golden has {g['k']} next",
                              index=j, triangle=g.get("id"), expected=g, found=None)
        c = cev[j]
        diff = _event_diff(g, c, dev)
        if diff is not None:
            key, a, b, decision = diff
            what = f"{g['k']} of triangle {g.get('id')}: {key} differs" if key != "kind" else f"expected a {g['k']} event, found a {c['k']} event"
            return Divergence("events", i, what, index=j, triangle=g.get("id", c.get("id")), expected=g, found=c, decision=decision)
    if len(cev) > len(gsel):
        i = len(golden.events)
        return Divergence("events", i, f"the candidate logs {len(cev) - len(gsel)} more events than golden", index=len(gsel),
                          triangle=cev[len(gsel)].get("id"), expected=None, found=cev[len(gsel)])
    return None


def compare_draws(golden, cdraws):
    grows = golden.draws.rows
    for j, g in enumerate(grows):
        if j >= len(cdraws):
            return Divergence("tape", g.get("event", 0), f"the candidate's tape ends after {j} draws", index=j, triangle=None, expected=_draw(g), found=None)
        c = cdraws[j]
        for key in ("b", "purpose", "subject", "outcome"):
            if key in c and c[key] != g.get(key):
                tri = g["subject"] if g["purpose"] != "remove" else g.get("outcome")
                return Divergence("tape", g.get("event", 0), f"draw {j} ({g['purpose']}): {key} differs", index=j, triangle=tri,
                                  expected=_draw(g), found=_draw(c))
    if len(cdraws) > len(grows):
        return Divergence("tape", len(golden.events), f"the candidate draws {len(cdraws) - len(grows)} more numbers than golden",
                          index=len(grows), expected=None, found=_draw(cdraws[len(grows)]))
    return None


def _draw(r):
    return {k: r[k] for k in ("i", "b", "purpose", "subject", "outcome", "pf", "s") if k in r}


def compare_triangles(where, event, gtris, ctris, dev, name="coordinates"):
    """First differing triangle (smallest id) of two {id: (r, coords)} maps."""
    gids, cids = set(gtris), set(ctris)
    first = None
    for tid in sorted(gids | cids):
        if tid not in ctris:
            d = Divergence(where, event, f"triangle {tid} is missing from the candidate", triangle=tid, expected=_tri(gtris[tid]), found=None)
        elif tid not in gtris:
            d = Divergence(where, event, f"the candidate has triangle {tid}, golden has not", triangle=tid, expected=None, found=_tri(ctris[tid]))
        else:
            (gr, gc), (cr, cc) = gtris[tid], ctris[tid]
            if gr != cr:
                d = Divergence(where, event, f"triangle {tid}: generation differs", triangle=tid, expected=_tri(gtris[tid]), found=_tri(ctris[tid]))
            else:
                worst = max(abs(float(a - b)) for a, b in zip(gc, cc))
                dev.max[name] = max(dev.max.get(name, 0.0), worst)
                ok = gc == cc if dev.tol is None else worst <= dev.tol
                if ok:
                    continue
                d = Divergence(where, event, f"triangle {tid}: vertices differ", triangle=tid, expected=_tri(gtris[tid]),
                               found=_tri(ctris[tid]), decision=False, context={"deviation": worst})
        if first is None:
            first = d
            if dev.tol is None:
                break
    return first


def _tri(v):
    r, c = v
    return {"r": r, "P": [frac(c[0]), frac(c[1])], "Q": [frac(c[2]), frac(c[3])], "R": [frac(c[4]), frac(c[5])]}


def compare_curves(golden, ccurves, dev):
    # a curve row belongs to the moment it was measured: "events" logged so far
    g = golden.curves
    crow = {r.get("iteration"): r for r in ccurves.get("initialisation", []) if isinstance(r, dict)}
    for row in g.get("initialisation", []):
        c = crow.get(row["iteration"])
        if c is None:
            continue
        ev = max(0, row.get("events", 1) - 1)
        if "triangles" in c and c["triangles"] != row["triangles"]:
            return Divergence("curves", ev, f"initialisation iteration {row['iteration']}: triangle count differs", expected=row, found=c)
        if "void_ratio" in c and not dev.quantity("void_ratio", _exact(row["void_ratio"], "golden"), _exact(c["void_ratio"], "candidate curves")):
            return Divergence("curves", ev, f"initialisation iteration {row['iteration']}: void ratio differs", expected=row, found=c, decision=False)
    cpts = [p for p in ccurves.get("compression", []) if isinstance(p, dict)]
    for k, p in enumerate(g.get("compression", [])):
        ev = max(0, p.get("events", len(golden.events)) - 1)
        if k >= len(cpts):
            if cpts or "compression" in ccurves:
                return Divergence("curves", ev, f"the candidate's compression curve ends after {k} levels", expected=p, found=None)
            break
        c = cpts[k]
        for key in ("level", "pass", "triangles", "fractures", "passes"):
            if key in c and c[key] != p[key]:
                return Divergence("curves", ev, f"compression level {p['level']}: {key} differs", expected=p, found=c)
        if "stress" in c and not dev.quantity("stress", p["stress"], float(c["stress"])):
            return Divergence("curves", ev, f"compression level {p['level']}: stress differs", expected=p, found=c, decision=False)
        if "void_ratio" in c and not dev.quantity("void_ratio", _exact(p["void_ratio"], "golden"), _exact(c["void_ratio"], "candidate curves")):
            return Divergence("curves", ev, f"compression level {p['level']}: void ratio differs", expected=p, found=c, decision=False)
    if "grading" in ccurves and ccurves["grading"] != g.get("grading"):
        return Divergence("curves", len(golden.events), "final grading (triangles by generation) differs", expected=g.get("grading"), found=ccurves["grading"])
    return None


_ORDER = {"events": 0, "tape": 1, "snapshot": 2, "final state": 3, "curves": 4}


def _near_tie(golden, event):
    """The near-tie draw of the pass that golden event *event* belongs to, or None."""
    for p, begin, end in golden.pass_bounds():
        if begin <= event <= end:
            rows = [r for r in golden.draws.rows if r["purpose"] == "fracture" and r.get("event") == begin]
            if rows and "s" in rows[0]:
                ss = sorted((r["s"], r) for r in rows if r.get("s") is not None)
                if len(ss) > 1 and abs(ss[1][0] - ss[0][0]) <= NEAR_TIE * abs(ss[0][0]):
                    r = ss[1][1]
                    return {"pass": p, "draw": r["i"], "triangle": r["subject"], "gap": abs(ss[1][0] - ss[0][0]) / abs(ss[0][0])}
                return None
            best = None
            for r in rows:
                if "pf" in r:
                    gap = abs(r["u"] - r["pf"])
                    if gap < NEAR_TIE and (best is None or gap < best["gap"]):
                        best = {"pass": p, "draw": r["i"], "triangle": r["subject"], "gap": gap}
            return best
    return None


def compare(golden, cand, tolerance=None):
    """Compare a candidate (:func:`load_candidate`) with a golden set (:func:`triclast.golden.load`).

    Returns a :class:`Report`; its ``exit_code`` is 0 (agree or near-tie) or 1 (diverge).
    """
    dev = _Dev(tolerance)
    found = []
    compared = []
    if cand.events is not None:
        compared.append("events")
        d = compare_events(golden, cand.events, dev)
        if d:
            found.append(d)
    if cand.draws is not None:
        compared.append("tape")
        d = compare_draws(golden, cand.draws)
        if d:
            found.append(d)
    notes = []
    for step in sorted(cand.snapshots):
        snap = golden.snapshots.get(step)
        if snap is None:
            notes.append(f"note: the golden set has no snapshot {step}; not compared")
            continue
        compared.append(f"snapshot {step}")
        d = compare_triangles(f"snapshot {step}", snap.event, snap.triangles, cand.snapshots[step], dev)
        if d:
            found.append(d)
    if cand.final is not None:
        compared.append("final state")
        d = compare_triangles("final state", len(golden.events), golden.final.triangles, cand.final, dev)
        if d:
            found.append(d)
    if cand.curves is not None:
        compared.append("curves")
        d = compare_curves(golden, cand.curves, dev)
        if d:
            found.append(d)
    found.sort(key=lambda d: (d.event, _ORDER[d.where.split(" ")[0] if d.where.startswith("snapshot") else d.where]))
    rep = Report("agree" if not found else "diverge", compared, found[0] if found else None, found,
                 {k: v for k, v in dev.max.items()}, tolerance, notes=notes)
    if rep.first is not None:
        _add_context(golden, rep.first)
        nt = _near_tie(golden, rep.first.event)
        if nt is not None:
            rep.status = "near-tie"
            rep.near_tie = nt
    return rep


def _add_context(golden, d):
    ctx = d.context
    ctx["during"] = _during(golden, d.event)
    if d.where == "events" or d.where == "tape":
        i = min(d.event, len(golden.events))
        ctx["previous"] = golden.events[max(0, i - 3):i]
        try:
            st = golden.state_at(i)
        except Exception as exc:  # noqa: BLE001 - context is best effort; the divergence stands
            ctx["replay_error"] = str(exc)
            return
        tid = d.triangle
        if tid is not None and tid in st:
            ctx["before"] = _vertices(st, tid)
        g = d.expected if isinstance(d.expected, dict) else {}
        if g.get("k") == "move":
            ctx["blocker"] = "floor" if g.get("blocker") == -1 else g.get("blocker")
            ctx["blocker_vertices"] = _vertices(st, g.get("blocker"))
    elif d.triangle is not None:
        ctx["expected_vertices"] = d.expected
        ctx["found_vertices"] = d.found


# --------------------------------------------------------------- picture
def _poly(c, shift=(0.0, 0.0)):
    import numpy as np

    return np.array([[float(c[0]), float(c[1])], [float(c[2]), float(c[3])], [float(c[4]), float(c[5])]]) + shift


def _moved(c, ev):
    from triclast.kernel.sweep import DISPLACEMENT

    d = "DLR".index(ev["dir"])
    s = float(Fraction(ev["drop"]))
    dx, dy = DISPLACEMENT[d]
    return _poly(c, (dx * s, dy * s))


def picture(golden, cand, report, path, radius=None):
    """Draw the neighbourhood of the first divergence, golden and candidate overlaid; returns the path.

    Events: the golden state just before the event (grey), the triangle
    (gold), where golden moves it (blue) and where the candidate does (red,
    dashed), the blocker triclast found (hatched red).  States: golden
    triangles grey, the candidate's outlined red.  *radius* (half the
    window) defaults to six legs of the triangle, at least 1.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    from triclast import plot

    d = report.first
    if d is None:
        return None
    fig, ax = plt.subplots(figsize=(7, 7))
    center = None
    if d.where in ("events", "tape"):
        st = golden.state_at(min(d.event, len(golden.events)))
        g = d.expected if isinstance(d.expected, dict) else {}
        c = d.found if isinstance(d.found, dict) else {}
        blocker = g.get("blocker") if g.get("k") == "move" else None
        plot.draw_sample(st, ax=ax, color_by=None, labels=True, highlight={blocker} if blocker is not None and blocker >= 0 else ())
        tid = d.triangle
        if tid is not None and tid in st:
            t = st[tid]
            tc = [Fraction(v, st.one) for v in t.c]
            rests = " (the candidate rests it here)" if c.get("k") == "rest" and c.get("id") == tid else ""
            ax.add_patch(Polygon(_poly(tc), closed=True, fc="gold", ec="k", label=f"triangle {tid} before{rests}"))
            if g.get("k") == "move":
                ax.add_patch(Polygon(_moved(tc, g), closed=True, fill=False, ec="tab:blue", lw=2, label=f"golden: {g['dir']} by {g['drop']}"))
            if c.get("k") == "move" and c.get("id") == tid:
                ax.add_patch(Polygon(_moved(tc, c), closed=True, fill=False, ec="tab:red", lw=2, ls="--",
                                     label=f"candidate: {c['dir']} by {c['drop']}"))
            center = _poly(tc).mean(axis=0)
            leg = 2.0 ** (-t.r / 2)
        title = f"{d.where}: {d.what}\n(golden event {d.event}, {d.context.get('during', '')})"
    else:
        step = d.where.split(" ", 1)[1] if d.where.startswith("snapshot") else None
        snap = golden.snapshots[step] if step else golden.final
        ctris = cand.snapshots[step] if step else cand.final
        st = snap.state()
        plot.draw_sample(st, ax=ax, color_by=None, labels=True, highlight={d.triangle} if d.triangle in st else ())
        for tid, (r, cc) in ctris.items():
            ax.add_patch(Polygon(_poly(cc), closed=True, fill=False, ec="tab:red", lw=1.2, ls="--"))
        src = ctris.get(d.triangle) or snap.triangles.get(d.triangle)
        if src is not None:
            center = _poly(src[1]).mean(axis=0)
            leg = 2.0 ** (-src[0] / 2)
        ax.plot([], [], color="tab:red", ls="--", label="candidate")
        title = f"{d.where}: {d.what}"
    if center is not None:
        if radius is None:
            radius = max(1.0, 6 * leg)
        ax.set_xlim(center[0] - radius, center[0] + radius)
        ax.set_ylim(max(-0.2, center[1] - radius), center[1] + radius)
    for txt in ax.texts:
        txt.set_clip_on(True)
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=7, loc="upper right")
    return plot.save(ax, path, caption="grey: golden state; red dashed: candidate")
