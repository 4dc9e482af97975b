"""The page: one self-contained HTML file (inline script, style and data; nothing fetched).

The data is compact and columnar: the start as integers over one power of
two, the events as one character per event plus the arrays each kind
needs, the draws as columns.  The page rebuilds every frame from them in
exact arithmetic (``viewer.js``).
"""

from __future__ import annotations

import html as _html
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from importlib import resources

from triclast.view.source import JSONObject, RunData, StartTriangle

__all__ = ["encode_run", "build", "VIEW_FORMAT", "VIEW_VERSION"]

#: the ``format`` of the page's data (the JSON inside it)
VIEW_FORMAT = "triclast-view"
#: the version of that data's layout
VIEW_VERSION = 1

_CODE = {"remove": "r", "rest": "s", "add": "a", "split": "b", "iteration": "i", "pass": "p", "level": "l"}
_SAFE = 2**53


def _int(v: int) -> int | str:
    """An integer for JSON: a number when JavaScript reads it exactly, else a decimal string (BigInt reads both)."""
    return v if -_SAFE < v < _SAFE else str(v)


def _finite(x: object) -> int | float | None:
    """A float for JSON (inf and nan have no JSON spelling: None)."""
    return x if isinstance(x, (int, float)) and math.isfinite(x) else None


def _frac(f: Fraction | int | str) -> str:
    f = Fraction(f)
    return f"{f.numerator}/{f.denominator}"


def _numbers(v: object, n: int) -> list[str] | None:
    """*n* exact numbers as "num/den" (floats and decimal strings as the fractions they are), or None.

    For the event's own claims the page checks against its replay (a move's
    ``p``, a split's ``vertices``): what cannot be read is not claimed (the
    checker reports an unreadable value).
    """
    if not isinstance(v, (list, tuple)) or len(v) != n or any(
            isinstance(x, bool) or not isinstance(x, (int, float, str)) for x in v):
        return None
    try:
        return [_frac(Fraction(x)) for x in v]
    except (ValueError, ZeroDivisionError, OverflowError):
        return None


def _plain(v: object) -> object:
    if isinstance(v, Fraction):
        return _frac(v)
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def encode_start(start: Mapping[int, StartTriangle], constraints: Mapping[int, Iterable[int]]) -> JSONObject:
    """{"scale", "triangles": [[id, r, px, py, qx, qy, rx, ry] as integers over 2**scale], "constraints"}.

    Parameters
    ----------
    start : mapping of int to StartTriangle
        id -> (r, (Px, Py, Qx, Qy, Rx, Ry)) exact Fractions.
    constraints : mapping of int to iterable of int
        id -> (D, L, R) recorded at the start (may be empty).

    Returns
    -------
    JSONObject
        The start at the one scale that holds every coordinate exactly (an
        integer beyond 2**53 written as a decimal string, for BigInt).

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> start = {0: (0, (F(1), F(0), F(1), F(1), F(0), F(0))), 1: (1, (F(1, 2), F(1, 2), F(0), F(0), F(1), F(0)))}
    >>> encode_start(start, {0: [-1, -1, -1]})
    {'scale': 1, 'triangles': [[0, 0, 2, 0, 2, 2, 0, 0], [1, 1, 1, 1, 0, 0, 2, 0]], 'constraints': {'0': [-1, -1, -1]}}
    """
    scale = 0
    for _r, c in start.values():
        for x in c:
            d = Fraction(x).denominator
            scale = max(scale, d.bit_length() - 1)
    one = 1 << scale
    rows: list[list[int | str]] = []
    for tid, (r, c) in sorted(start.items()):
        rows.append([tid, r, *[_int(int(Fraction(x) * one)) for x in c]])
    return {"scale": scale, "triangles": rows, "constraints": {str(k): list(v) for k, v in constraints.items()}}


def encode_events(events: Iterable[JSONObject], claims: bool = True) -> JSONObject:
    """The event log as columns: one character per event (``k``) and the arrays each kind needs.

    Parameters
    ----------
    events : iterable of JSONObject
        The events (:doc:`/formats`), checked by :func:`~triclast.view.source.check_events`.
    claims : bool
        Keep what the events say of their own results (a move's ``p``, a
        split's ``vertices``) for the page to check; False for a log whose
        claims were checked when it was written.

    Returns
    -------
    JSONObject
        ``k`` (D, L, R for moves; r, s, a, b, i, p, l for remove, rest, add,
        split, iteration, pass, level), ``id``, ``drop`` (the moves' drops,
        "num/den"), ``cons``, ``kids``, ``add``, ``info`` (markers' facts by
        event index), and ``blocker``, ``p``, ``vertices`` when any event has one.

    Examples
    --------
    >>> ev = [{"k": "remove", "id": 1}, {"k": "move", "id": 0, "dir": "D", "drop": "1/2", "blocker": -1},
    ...       {"k": "rest", "id": 0, "cons": [-1, -1, -1]}, {"k": "iteration", "n": 1}]
    >>> cols = encode_events(ev); cols["k"], cols["id"], cols["drop"], cols["blocker"]
    ('rDsi', [1, 0, 0, 1], ['1/2'], [-1])
    """
    k: list[str] = []
    ids: list[int] = []
    drops: list[str] = []
    blockers: list[int | None] = []
    cons: list[int] = []
    kids: list[int] = []
    adds: list[list[int]] = []
    info: dict[str, object] = {}
    # what an event says of its own result (P after a move, a split's children): the page checks it against
    # what its drop or its parent gives, so that an event inconsistent with itself is flagged where it is
    ps: list[list[str] | None] = []
    verts: list[list[str] | None] = []
    any_blocker = False
    for i, ev in enumerate(events):
        kind = ev["k"]
        if kind == "move":
            k.append(ev["dir"])
            ids.append(ev["id"])
            drops.append(_frac(Fraction(ev["drop"])))
            b = ev.get("blocker")
            blockers.append(b)
            any_blocker |= b is not None
            ps.append(_numbers(ev.get("p"), 2))
        elif kind in ("remove", "rest", "split"):
            k.append(_CODE[kind])
            ids.append(ev["id"])
            if kind == "rest":
                cons.extend(int(c) for c in ev["cons"])
            elif kind == "split":
                kids.extend(int(c) for c in ev["children"])
                vs = ev.get("vertices")
                a = _numbers(vs[0], 6) if isinstance(vs, (list, tuple)) and len(vs) == 2 else None
                b2 = _numbers(vs[1], 6) if isinstance(vs, (list, tuple)) and len(vs) == 2 else None
                verts.append(a + b2 if a is not None and b2 is not None else None)
        elif kind == "add":
            k.append("a")
            ids.append(ev["ids"][0] if ev["ids"] else -1)
            adds.append([int(t) for t in ev["ids"]])
        elif kind in ("iteration", "pass", "level"):
            k.append(_CODE[kind])
            ids.append(ev.get({"iteration": "n", "pass": "pass", "level": "level"}[kind], -1))
            if kind != "iteration":
                info[str(i)] = {key: _finite(v) if isinstance(v, float) else _plain(v) for key, v in ev.items()
                                if key not in ("k", "by_generation")}
        else:
            k.append("?")
            ids.append(-1)
            info[str(i)] = _plain(ev)
    out = {"k": "".join(k), "id": ids, "drop": drops, "cons": cons, "kids": kids, "add": adds, "info": info}
    if any_blocker:
        out["blocker"] = blockers
    if claims and any(x is not None for x in ps):
        out["p"] = ps
    if claims and any(x is not None for x in verts):
        out["vertices"] = verts
    return out


def encode_tape(draws: Sequence[JSONObject] | None) -> JSONObject | None:
    """Columns of the draws; None when they do not say which event they belong to.

    Parameters
    ----------
    draws : sequence of JSONObject or None
        Tape rows with ``b``, ``purpose``, ``subject``, ``outcome`` and ``event``
        (and a fracture draw's ``c``, ``r``, ``pf`` or ``s``, ``load``).

    Returns
    -------
    JSONObject or None
        ``b``, ``p`` (r, d, f by purpose), ``s``, ``o``, ``e`` (event
        increments), the fracture draws' ``c``, ``r``, ``f``, ``fk``, and ``i0``.

    Examples
    --------
    >>> encode_tape([{"b": 5, "purpose": "remove", "subject": None, "outcome": 1, "event": 0}])["p"]
    'r'
    >>> encode_tape([{"b": 5, "purpose": "remove"}]) is None           # no event: the page cannot place it
    True
    """
    if not draws:
        return None
    if any("event" not in r or r.get("event") is None for r in draws):
        return None
    b: list[int] = []
    p: list[str] = []
    s: list[int] = []
    o: list[int] = []
    e: list[int] = []
    c: list[object] = []
    r: list[object] = []
    f: list[int | float | None] = []
    fk: list[str] = []
    # a load-paths run's fracture draws carry each triangle's exact load at the pass start (R25): as floats, to colour
    ld: list[float | None] | None = [] if any("load" in row for row in draws) else None
    last = 0
    for row in draws:
        purpose = row["purpose"]
        b.append(int(row["b"]))
        subject = row.get("subject")
        s.append(-1 if subject is None else int(subject))
        out = row.get("outcome")
        ev = int(row["event"])
        e.append(ev - last)
        last = ev
        if purpose == "remove":
            p.append("r")
            o.append(-1 if out is None else int(out))
        elif purpose == "diagonal":
            p.append("d")
            o.append({None: 0, "L": 1, "R": 2, 1: 1, 2: 2}.get(out, 0))
        elif purpose == "fracture":
            p.append("f")
            o.append(1 if out else 0)
            c.append(row.get("c"))
            r.append(row.get("r"))
            if ld is not None:
                v = row.get("load")
                ld.append(None if v is None else float(Fraction(str(v))))
            if row.get("pf") is not None:
                fk.append("p")
                f.append(_finite(row["pf"]))
            else:
                fk.append("s")
                f.append(_finite(row.get("s")))
        else:
            p.append("?")
            o.append(-1)
    cols: dict[str, object] = {"b": b, "p": "".join(p), "s": s, "o": o, "e": e, "c": c, "r": r, "f": f, "fk": "".join(fk),
                               "i0": int(draws[0].get("i", 0))}
    if ld is not None:
        cols["ld"] = ld
    return cols


def encode_run(rd: RunData) -> JSONObject:
    """The JSON-ready description of one run (RunData) for the page.

    Parameters
    ----------
    rd : RunData
        The run.

    Returns
    -------
    JSONObject
        Its label, name, size, pattern, and ``encode_start``,
        ``encode_events`` and ``encode_tape`` of it, its checks and notes.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> rd = RunData("run", "tiny", 2, 1, "/", {0: (0, (F(1), F(0), F(1), F(1), F(0), F(0)))}, [{"k": "remove", "id": 0}])
    >>> e = encode_run(rd); e["events"]["k"], e["start"]["scale"], e["tape"]
    ('r', 0, None)
    """
    return {
        "label": rd.label,
        "name": rd.name,
        "width": rd.width,
        "height": rd.height,
        "pattern": rd.pattern,
        "start": encode_start(rd.start, rd.constraints),
        "events": encode_events(rd.events, claims=not rd.claims_checked),
        "tape": encode_tape(rd.draws),
        "checks": [[int(ev), label, sha] for ev, label, sha in rd.checks],
        "notes": list(rd.notes),
    }


def _asset(name: str) -> str:
    return resources.files("triclast.view").joinpath(name).read_text(encoding="utf-8")


def _script_safe(text: str) -> str:
    # inside <script>, "</" could close the element and "<!--" open a comment
    return text.replace("</", "<\\/").replace("<!--", "<\\!--")


def build(runs: Sequence[RunData], divergence: Mapping[str, object] | None = None, open_event: int | None = None,
          select: int | None = None, title: str | None = None) -> str:
    """The HTML text of the page for *runs* (RunData; golden first, candidate second).

    Parameters
    ----------
    runs : sequence of RunData
        The runs shown side by side: the golden set first, a candidate second.
    divergence : mapping, optional
        The first divergence of a check (``{"event", "index", "triangle",
        "text", ...}``), opened at load.
    open_event : int, optional
        The event the page opens at otherwise.
    select : int, optional
        A triangle id selected at load.
    title : str, optional
        The page's title (default: the runs' labels and names).

    Returns
    -------
    str
        One self-contained HTML document (script, style and data inline).

    Raises
    ------
    triclast.errors.SceneError
        *open_event* is no event of the first run.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> rd = RunData("run", "tiny", 2, 1, "/", {0: (0, (F(1), F(0), F(1), F(1), F(0), F(0)))}, [{"k": "remove", "id": 0}])
    >>> page = build([rd]); page.startswith("<!DOCTYPE html>"), "<title>triclast view: run tiny</title>" in page
    (True, True)
    """
    if open_event is not None and runs and not 0 <= open_event <= len(runs[0].events):
        from triclast.errors import SceneError

        raise SceneError(f"--event {open_event} is not an event of this run (it has events 0 to {len(runs[0].events)})")
    if title is None:
        title = "triclast view: " + " vs ".join(r.label if r.name in ("", r.label) else f"{r.label} {r.name}" for r in runs)
    data = {
        "format": VIEW_FORMAT,
        "version": VIEW_VERSION,
        "runs": [encode_run(r) for r in runs],
        "divergence": divergence,
        "open": {"event": open_event or 0, "sel": select},
    }
    page = _asset("template.html")
    parts = {
        "__TITLE__": _html.escape(title),
        "__CSS__": _asset("viewer.css"),
        "__DATA__": _script_safe(json.dumps(data, separators=(",", ":"), allow_nan=False)),
        "__JS__": _script_safe(_asset("viewer.js")),
    }
    # one pass, so that nothing inserted is searched for placeholders again
    import re

    return re.sub("|".join(parts), lambda m: parts[m.group(0)], page)
