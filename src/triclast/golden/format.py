"""The golden-set format (``triclast-golden``, version 2): names, exact encodings, line checks.

See :doc:`/formats` for every field and its JSON Schema.  Exact numbers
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
import re
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import NotRequired, Required, TypedDict, TypeGuard, cast, overload

from triclast.errors import SceneError, StateFormatError
from triclast.io import parse_json, read_text
from triclast.kernel.sweep import DIRECTION_NAMES

__all__ = [
    "GOLDEN_FORMAT",
    "GOLDEN_VERSION",
    "GOLDEN_VERSIONS",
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
    "REPLAY_EVENT_KEYS",
    "event_keys",
    "EVENT_ALL_KEYS",
    "CANDIDATE_EVENT_KEYS",
    "DRAW_KEYS",
    "CANDIDATE_DRAW_KEYS",
    "exact_value",
    "check_event_values",
    "dumps",
    "dumps_line",
    "sha256_text",
    "float_pair",
    "Event",
    "Draw",
    "Manifest",
    "RunSummary",
    "SnapshotEntry",
    "Pcg64Start",
    "Curves",
    "InitRow",
]

#: the ``format`` of every golden.json
GOLDEN_FORMAT = "triclast-golden"
#: the version this triclast writes: 2 gives every split event its children's ``vertices``
GOLDEN_VERSION = 2
#: the versions it reads (a version-1 set's splits carry no vertices; everything else reads the same)
GOLDEN_VERSIONS = (1, 2)

#: the u rule of R14, written into every manifest
U_RULE = "u = (raw >> 11) * 2**-53 for the next 64-bit PCG64 output raw"

_DIR = {name: d for d, name in enumerate(DIRECTION_NAMES)}

# the event of the log (docs/formats.md, events.jsonl): ``k`` names the kind, the other keys are those of its row;
# a candidate's event (``triclast check --tolerance``) may give drop, p and void_ratio as floats or decimals.
# Also a row of curves.json's passes (a pass event) and compression (a level point with ``events``)
Event = TypedDict("Event", {
    "k": str,
    "id": int,
    "dir": str,
    "drop": str | float,
    "blocker": int,
    "p": list[str | float],
    "cons": list[int],
    "ids": list[int],
    "children": list[int],
    "vertices": list[list[str | float]],
    "n": int,
    "pass": int,
    "level": int,
    "stress": float | None,
    "stress_hex": str | None,
    "fractures": int,
    "triangles": int,
    "level_complete": bool,
    "first": bool,
    "void_ratio": str | float | None,
    "by_generation": dict[str, int],
    "passes": int,
    "events": int,
}, total=False)
Event.__doc__ = """An event of the log (``events.jsonl``, :doc:`/formats`), as read and checked by :func:`check_events`.

``k`` names the kind; every other key is optional here (a candidate's
event gives any subset of its row; a golden set's holds :data:`EVENT_KEYS`).
A candidate checked with a tolerance may write ``drop``, ``p`` and
``void_ratio`` as floats or decimal strings.  The rows of ``curves.json``'s
``passes`` and ``compression`` have this shape too (with ``events``).
Each key is the key of that name of an ``events.jsonl`` row:
:doc:`/formats` ("events.jsonl: the event log") says which kinds have it.
Exact values (``drop``, ``p``, ``vertices``, ``void_ratio``) are reduced
``"num/den"`` strings, lengths in d0.

Attributes
----------
k : str
    The kind: ``remove``, ``move``, ``rest``, ``add``, ``split``,
    ``iteration``, ``pass`` or ``level``.
id : int
    The triangle removed (R12), moved, recorded at rest or split.
dir : str
    A move's direction, ``"D"``, ``"L"`` or ``"R"`` (R6).
drop : str or float
    A move's exact vertical drop s > 0, in d0 (R6).
blocker : int
    What ends a move: the smallest id that blocks it afterwards, -1 the floor.
p : list of str or float
    P after a move, normalised by R3, in d0.
cons : list of int
    A rest's recorded constraints ``[D, L, R]`` (R9).
ids : list of int
    The ids of a fresh row's triangles (R12).
children : list of int
    A split's children ``[A, B]`` (R4).
vertices : list of list
    A split's children as they are made, ``[Px, Py, Qx, Qy, Rx, Ry]`` of A
    and of B, exact, in d0 (version 2).
n : int
    An iteration's number; for a pass, the triangles at its start.
pass, level : int
    A pass's number (from 1) and its level (from 0); for a level, the level
    completed and the pass that completed it.
stress : float or None
    The stress of a pass or a level, in the scene's units.
stress_hex : str or None
    The same float64, written by ``float.hex``.
fractures : int
    The triangles that broke in the pass, or in all the level's passes.
triangles : int
    The triangles after the pass's settling, or after the level's last pass.
level_complete : bool
    Whether the pass completed its level (50 B < n, R18).
first : bool
    Whether it is the compression's first pass (R17).
void_ratio : str, float or None
    A level's exact sub-sample void ratio after its last pass (R13).
by_generation : dict of str to int
    A level's fractures by the generation r of the triangle that broke.
passes : int
    The level's passes.
events : int
    In ``curves.json``'s ``compression``: the events logged so far.

Examples
--------
>>> ev: Event = encode_event(("move", 7, 1, 3, 1))
>>> ev["k"], ev["dir"], ev["drop"]
('move', 'L', '3/2')
"""


class Draw(TypedDict, total=False):
    """A draw of the tape (``tape.jsonl``, :doc:`/formats`), as read and checked by :func:`check_draws`.

    Only ``b`` is required (a candidate's draw); a golden set's draw also
    holds :data:`DRAW_KEYS`, and ``c``, ``r``, ``pf``, ``s`` for fracture draws
    (with ``f`` and ``load`` too in a run of the load-paths stress rule, R26).
    Each key is the key of that name of a ``tape.jsonl`` row: :doc:`/formats`
    ("tape.jsonl: the draws") says what it holds.

    Attributes
    ----------
    i : int
        The draw's index, from 0.
    b : int
        The 53-bit integer ``raw >> 11``; ``u = b / 2**53`` exactly (R14).
    u : float
        The double ``b * 2**-53``.
    purpose : str
        ``"remove"``, ``"diagonal"`` or ``"fracture"``.
    subject : int or None
        A removal's number of triangles present; a diagonal or fracture
        draw's triangle id.
    outcome : int, str, bool or None
        The removed id; the diagonal that moved (None when neither did);
        whether the triangle broke.
    event : int
        The events logged before this draw.
    c, r : int
        A fracture draw's coordination number C at the pass start (R15) and
        the triangle's generation.
    pf : float
        Pf of R16 (fracture draws after the first pass): it breaks when ``u < pf``.
    s : float or None
        The stress at which the triangle would break (a first pass's
        fracture draws, R17), in the scene's units.
    f : float
        The stress factor a_T of R26 (load paths).
    load : str
        lambda_T of R25, the load carried per unit stress, in d0, exact
        ``"num/den"`` (load paths).

    Examples
    --------
    >>> d = Draw(i=0, b=2**52, purpose="remove", subject=None, outcome=4)
    >>> check_draws([d], "tape.jsonl")[0]["b"] / 2**53   # R14: u = b / 2**53
    0.5
    """

    i: int
    b: Required[int]
    u: float
    purpose: str
    subject: int | None
    outcome: int | str | bool | None
    event: int
    c: int
    r: int
    pf: float
    s: float | None
    f: float
    load: str


class Pcg64Start(TypedDict):
    """golden.json's ``pcg64``: the bit generator's initial state and increment, decimal strings (null for a scripted stream).

    Decimal strings, because a JSON reader may round a 128-bit number
    (:func:`frac_int`).  Keys of golden.json's ``pcg64`` (:doc:`/formats`,
    "golden.json").

    Attributes
    ----------
    state : str or None
        The PCG64 state before the first draw, a 128-bit integer in decimal.
    inc : str or None
        The PCG64 increment, odd, as numpy stores it.

    Examples
    --------
    >>> start = Pcg64Start(state=frac_int(2**100), inc=frac_int(1))
    >>> int(start["state"]) == 2**100
    True
    """

    state: str | None
    inc: str | None


class RunSummary(TypedDict):
    """golden.json's ``run``: what the run did (:doc:`/formats`).

    ``sha256`` is the R20 hash of the final state; ``stop`` names why the
    compression stopped (None: it did not run).  Keys of golden.json's
    ``run`` (:doc:`/formats`, "golden.json").

    Attributes
    ----------
    iterations, passes : int
        The initialisation iterations and the compression passes run.
    stop : str or None
        Why the compression ended: ``"passes"``, ``"stress"``,
        ``"triangles"``, ``"empty"``; None when it did not run.
    draws, events : int
        The draws taken and the events logged.
    triangles : int
        The triangles of the final state.
    max_generation : int, optional
        Its highest generation r.
    scale : int, optional
        The fractional bits its coordinates use.
    float64_exact : bool, optional
        Whether every coordinate of it is a float64 exactly.
    sha256 : str
        Its canonical hash (R20).

    Examples
    --------
    >>> run = RunSummary(iterations=4, passes=0, stop=None, draws=5, events=9, triangles=13, sha256="0" * 64)
    >>> sorted(run)[:3]
    ['draws', 'events', 'iterations']
    """

    iterations: int
    passes: int
    stop: str | None
    draws: int
    events: int
    triangles: int
    max_generation: NotRequired[int]
    scale: NotRequired[int]
    float64_exact: NotRequired[bool]
    sha256: str


class SnapshotEntry(TypedDict):
    """An entry of golden.json's ``snapshots``: the state after ``event`` events and ``draws`` draws.

    Attributes
    ----------
    step : str
        Its step label (:func:`step_label`, :func:`parse_step`).
    file : str
        The state file, relative to the set's folder.
    event, draws : int
        The events logged and the draws taken before it.
    sha256 : str
        The state's canonical hash (R20).

    Examples
    --------
    >>> e = SnapshotEntry(step=step_label("i", 2), file="snapshots/i0002.json", event=6, draws=2, sha256="0" * 64)
    >>> parse_step(e["step"])
    ('i', 2)
    """

    step: str
    file: str
    event: int
    draws: int
    sha256: str


class Manifest(TypedDict):
    """golden.json, a golden set's manifest (``triclast-golden``, version 1 or 2; :doc:`/formats`).

    ``files`` maps every other file of the set to the SHA-256 of its text
    (:func:`sha256_text`); ``u_rule`` is :data:`U_RULE`.  Each key is the
    key of that name of golden.json: :doc:`/formats` ("golden.json") says
    what it holds.

    Attributes
    ----------
    format, version, contract : str, int, int
        ``"triclast-golden"``, :data:`GOLDEN_VERSION` (or 1, read as it
        always was), the model contract's version.
    name : str or None, optional
        The suite name or the scene file's stem.
    versions : dict
        The versions of triclast, the contract, Python and the libraries.
    scene : dict
        The scene, in the sections of a scene file.
    seed : int
        The seed given to PCG64.
    pcg64 : Pcg64Start
        The bit generator's initial state and increment.
    u_rule : str
        :data:`U_RULE`, how a draw u is made (R14).
    run : RunSummary
        What the run did.
    snapshots : list of SnapshotEntry
        The states the set holds.
    files : dict of str to str
        Every other file of the set to the SHA-256 of its text.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from triclast.golden import generate
    >>> from triclast.scene import Scene
    >>> with tempfile.TemporaryDirectory() as d:
    ...     man: Manifest = generate(Scene(nx=2, ny=2, iterations=1, seed=1, fracture=False), Path(d) / "g")
    ...     ok = man["files"]["tape.jsonl"] == sha256_text((Path(d) / "g" / "tape.jsonl").read_text())
    >>> man["format"], man["version"] == GOLDEN_VERSION, man["u_rule"] == U_RULE, ok
    ('triclast-golden', True, True, True)
    """

    format: str
    version: int
    contract: int
    name: NotRequired[str | None]
    versions: dict[str, str | int | None]
    scene: dict[str, dict[str, object]]
    seed: int
    pcg64: Pcg64Start
    u_rule: str
    run: RunSummary
    snapshots: list[SnapshotEntry]
    files: dict[str, str]


class InitRow(TypedDict, total=False):
    """A row of curves.json's ``initialisation``: one per iteration from 0 (``void_ratio`` exact, or null).

    Keys of curves.json (:doc:`/formats`, "curves.json").

    Attributes
    ----------
    iteration : int
        The iteration, from 0 (the settled start).
    triangles : int
        The triangles after it.
    draws, events : int
        The draws taken and the events logged so far.
    void_ratio : str, float or None
        The sub-sample's exact void ratio (R13), ``"num/den"``; None when
        the sub-sample is empty.

    Examples
    --------
    >>> row = InitRow(iteration=0, triangles=8, draws=0, events=0, void_ratio=frac(Fraction(0)))
    >>> exact_value(row["void_ratio"], "initialisation 0")
    Fraction(0, 1)
    """

    iteration: int
    triangles: int
    draws: int
    events: int
    void_ratio: str | float | None


class Curves(TypedDict, total=False):
    """curves.json (:doc:`/formats`): the initialisation rows, the pass events, the level points, the final grading.

    ``compression`` holds the level points of R18's compression curve;
    ``grading`` counts the triangles of each generation at the end.  Keys
    of curves.json (:doc:`/formats`, "curves.json").

    Attributes
    ----------
    initialisation : list of InitRow
        One row per iteration from 0.
    passes : list of Event
        One ``pass`` event per compression pass, as in the log.
    compression : list of Event
        One ``level`` point per completed level (R18), with ``events``.
    grading : dict of str to int
        The final triangle count by generation, ``{"r": count}``.

    Examples
    --------
    >>> c = Curves(initialisation=[InitRow(iteration=0, triangles=8)], passes=[], compression=[], grading={"0": 8})
    >>> dumps_line(c)
    '{"initialisation":[{"iteration":0,"triangles":8}],"passes":[],"compression":[],"grading":{"0":8}}'
    """

    initialisation: list[InitRow]
    passes: list[Event]
    compression: list[Event]
    grading: dict[str, int]


class _PassSummary(TypedDict):
    # a pass summary of the ramp (triclast.effects.ramp.Ramp.end_pass), as the engine logs it
    stress: float | None
    level: int
    n: int
    fractures: int
    triangles: int
    level_complete: bool
    first: bool


_PassEntry = TypedDict("_PassEntry", {"pass": int})


class _Summary(_PassSummary, _PassEntry):
    pass


_LevelPoint = TypedDict("_LevelPoint", {
    "level": int, "pass": int, "stress": float | None, "void_ratio": object, "triangles": int, "fractures": int,
    "by_generation": Mapping[int, int], "passes": int,
})


# --------------------------------------------------------------- encodings
@overload
def frac(value: None) -> None: ...
@overload
def frac(value: Fraction | int) -> str: ...
@overload
def frac(value: Fraction | int | None) -> str | None: ...
def frac(value: Fraction | int | None) -> str | None:
    """An exact rational as ``"num/den"`` (denominator always written); None stays None.

    Parameters
    ----------
    value : fractions.Fraction or int or None
        The number.

    Returns
    -------
    str or None
        ``"num/den"`` in lowest terms, the denominator positive (``"2/1"`` for 2); None for None.

    Examples
    --------
    >>> frac(Fraction(-3, 4)), frac(2), frac(None)
    ('-3/4', '2/1', None)
    """
    if value is None:
        return None
    value = Fraction(value)
    return f"{value.numerator}/{value.denominator}"


@overload
def frac_int(v: None) -> None: ...
@overload
def frac_int(v: int) -> str: ...
@overload
def frac_int(v: int | None) -> str | None: ...
def frac_int(v: int | None) -> str | None:
    """A big integer as a decimal string (JSON readers may round big numbers); None stays None.

    Parameters
    ----------
    v : int or None
        The integer (a 128-bit PCG64 state, say).

    Returns
    -------
    str or None
        Its decimal digits; None for None.

    Examples
    --------
    >>> frac_int(2**64), frac_int(None)
    ('18446744073709551616', None)
    """
    return None if v is None else str(int(v))


def unfrac(text: object, where: str) -> Fraction | None:
    """Inverse of :func:`frac`, with StateFormatError naming *where* on bad input.

    Parameters
    ----------
    text : object
        A value read from a file: ``"num/den"``, an integer (or its string), or None.
    where : str
        What the value is, for the error message (``"triangle 4"``).

    Returns
    -------
    fractions.Fraction or None
        The number; None for None.

    Raises
    ------
    triclast.errors.StateFormatError
        *text* is no exact number (a float, a bool, a malformed string, a zero denominator).

    Examples
    --------
    >>> unfrac("-3/4", "x"), unfrac(5, "x"), unfrac(None, "x")
    (Fraction(-3, 4), Fraction(5, 1), None)
    >>> unfrac(0.5, "triangle 4")
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: triangle 4: 0.5 is not an exact number 'num/den'
    """
    if text is None:
        return None
    if isinstance(text, bool) or not isinstance(text, (str, int)):
        raise StateFormatError(f"{where}: {text!r} is not an exact number 'num/den'")
    try:
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise StateFormatError(f"{where}: {text!r} is not an exact number 'num/den'") from None


def float_pair(x: float | None) -> tuple[float, str] | tuple[None, None]:
    """A float64 as (shortest round-trip decimal, hex); inf/nan as None.

    Parameters
    ----------
    x : float or None
        The float64 (a stress).

    Returns
    -------
    (float, str) or (None, None)
        *x* itself (JSON writes it as its shortest round-trip decimal) and
        ``float.hex(x)``; ``(None, None)`` for None, an infinity or a NaN.

    Examples
    --------
    >>> float_pair(1.5), float_pair(float("inf"))
    ((1.5, '0x1.8000000000000p+0'), (None, None))
    """
    if x is None or not math.isfinite(x):
        return None, None
    return x, float.hex(x)


def step_label(kind: str, n: int) -> str:
    """The name of a snapshot step: ``i`` (after initialisation iteration n) or ``p`` (after pass n).

    Parameters
    ----------
    kind : {"i", "p"}
        ``"i"``: after an initialisation iteration; ``"p"``: after a compression pass.
    n : int
        The iteration or the pass.

    Returns
    -------
    str
        *kind* and *n* in four digits at least (the snapshot file's stem).

    Examples
    --------
    >>> step_label("i", 10), step_label("p", 3)
    ('i0010', 'p0003')
    """
    return f"{kind}{n:04d}"


def parse_step(text: object) -> tuple[str, int]:
    """``"i10"`` / ``"p0003"`` -> ("i", 10); SceneError otherwise.

    Parameters
    ----------
    text : object
        A step as a user writes it (``--snapshot``) or a set names it: ``i`` or ``p`` and digits.

    Returns
    -------
    (str, int)
        The kind (``"i"`` or ``"p"``) and the number.

    Raises
    ------
    triclast.errors.SceneError
        *text* is not ``i<iteration>`` or ``p<pass>``.

    Examples
    --------
    >>> parse_step("i10"), parse_step("p0003")
    (('i', 10), ('p', 3))
    """
    if not isinstance(text, str) or len(text) < 2 or text[0] not in "ip" or not text[1:].isdigit():
        raise SceneError(f"snapshot step {text!r} must be i<iteration> or p<pass>, e.g. i10 or p3")
    return text[0], int(text[1:])


def default_steps(iterations: int, passes: int | None = None) -> list[str]:
    """Iterations 0, 1, 2, 4, 8, ... and the last; passes 1, 2, 4, 8, ... (early divergences matter most).

    Parameters
    ----------
    iterations : int
        The scene's initialisation iterations (R9).
    passes : int or None
        The compression's last pass; None: not known yet (powers of two up to 4096, the last one 4096).

    Returns
    -------
    list of str
        The snapshot steps (:func:`step_label`), iterations first, each list in order.

    Examples
    --------
    >>> default_steps(10, 5)
    ['i0000', 'i0001', 'i0002', 'i0004', 'i0008', 'i0010', 'p0001', 'p0002', 'p0004', 'p0005']
    """
    its = {0, iterations}
    k = 1
    while k < iterations:
        its.add(k)
        k *= 2
    out = [step_label("i", n) for n in sorted(its)]
    ps: set[int] = set()
    last = 4096 if passes is None else passes
    k = 1
    while k < last:
        ps.add(k)
        k *= 2
    if last:
        ps.add(last)
    return out + [step_label("p", n) for n in sorted(ps)]


def encode_event(ev: Sequence[object]) -> Event:
    """One engine event tuple (``sim.events``) as the JSON object of the event log.

    Parameters
    ----------
    ev : sequence
        The engine's tuple: its kind, then the values of that kind (a move's
        id, direction index, drop numerator and scale exponent; a rest's id
        and contacts, ...).

    Returns
    -------
    Event
        The event's row of ``events.jsonl``: exact numbers as :func:`frac`,
        directions as ``D``/``L``/``R``.

    Raises
    ------
    ValueError
        *ev* is of no known kind.

    Examples
    --------
    >>> encode_event(("move", 7, 1, 3, 1))
    {'k': 'move', 'id': 7, 'dir': 'L', 'drop': '3/2'}
    >>> encode_event(("rest", 7, (-1, -1, -1)))
    {'k': 'rest', 'id': 7, 'cons': [-1, -1, -1]}
    """
    # the engine's event tuples (simulation.py and the effects append them) hold, per kind, the values cast below
    kind = ev[0]
    if kind == "move":
        _, tid, d, drop, scale = cast("tuple[str, int, int, int, int]", ev)
        return {"k": "move", "id": tid, "dir": DIRECTION_NAMES[d], "drop": frac(Fraction(drop, 1 << scale))}
    if kind == "rest":
        return {"k": "rest", "id": cast(int, ev[1]), "cons": list(cast("Iterable[int]", ev[2]))}
    if kind == "remove":
        return {"k": "remove", "id": cast(int, ev[1])}
    if kind == "add":
        return {"k": "add", "ids": list(cast("Iterable[int]", ev[1]))}
    if kind == "split":
        return {"k": "split", "id": cast(int, ev[1]), "children": [cast(int, ev[2]), cast(int, ev[3])]}
    if kind == "iteration":
        return {"k": "iteration", "n": cast(int, ev[1])}
    if kind == "pass":
        s = cast(_Summary, ev[1])
        stress, hx = float_pair(s["stress"])
        return {"k": "pass", "pass": s["pass"], "level": s["level"], "stress": stress, "stress_hex": hx,
                "n": s["n"], "fractures": s["fractures"], "triangles": s["triangles"],
                "level_complete": s["level_complete"], "first": s["first"]}
    if kind == "level":
        return {"k": "level", **encode_point(cast("Mapping[str, object]", ev[1]))}
    raise ValueError(f"unknown event {ev!r}")


def encode_point(p: Mapping[str, object]) -> Event:
    """A compression-curve point (the ramp's level point) as the JSON object of a ``level`` event, without ``k``.

    Parameters
    ----------
    p : mapping
        The ramp's level point (R18): ``level``, ``pass``, ``stress``,
        ``void_ratio`` (exact, or None), ``triangles``, ``fractures``,
        ``by_generation`` and ``passes``.

    Returns
    -------
    Event
        The row: the stress with its hex (:func:`float_pair`), the void
        ratio as :func:`frac`, the generation counts keyed by strings.

    Examples
    --------
    >>> pt = {"level": 1, "pass": 3, "stress": 0.5, "void_ratio": Fraction(1, 3), "triangles": 9,
    ...       "fractures": 1, "by_generation": {0: 7, 1: 2}, "passes": 2}
    >>> row = encode_point(pt)
    >>> row["void_ratio"], row["stress_hex"], row["by_generation"]
    ('1/3', '0x1.0000000000000p-1', {'0': 7, '1': 2})
    """
    # a level point of the ramp (triclast.effects.ramp): the keys and values of _LevelPoint
    p = cast(_LevelPoint, p)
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


def dumps_line(obj: object) -> str:
    """One JSON Lines line (compact).

    Parameters
    ----------
    obj : object
        A JSON value.

    Returns
    -------
    str
        Its JSON text without spaces and without a newline.

    Examples
    --------
    >>> dumps_line({"k": "remove", "id": 3})
    '{"k":"remove","id":3}'
    """
    return json.dumps(obj, separators=(",", ":"))


def dumps(obj: object) -> str:
    """A JSON file's text, as triclast writes every one (indent 1, final newline).

    Parameters
    ----------
    obj : object
        A JSON value.

    Returns
    -------
    str
        Its JSON text, indented by one space a level, ending in a newline.

    Examples
    --------
    >>> print(dumps({"seed": 1}), end="")
    {
     "seed": 1
    }
    """
    return json.dumps(obj, indent=1) + "\n"


def sha256_text(data: str) -> str:
    """SHA-256 (hex) of a text's UTF-8 bytes: the checksums a manifest lists.

    Parameters
    ----------
    data : str
        The text of a file.

    Returns
    -------
    str
        64 lowercase hex digits.

    Examples
    --------
    >>> sha256_text("")
    'e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855'
    """
    return hashlib.sha256(data.encode("utf-8")).hexdigest()


def read_jsonl(path: str | Path, text: str | None = None, what: str = "file") -> list[dict[str, object]]:
    r"""The objects of a JSON Lines file, StateFormatError naming the bad line.

    Blank lines are skipped; a file whose last line has no newline is
    taken as truncated.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (named in the errors).
    text : str or None
        Its text when already read; None reads *path*.
    what : str
        What the file is, for the message when it is missing.

    Returns
    -------
    list of dict
        One object a line, in order.

    Raises
    ------
    triclast.errors.StateFormatError
        The file is missing, truncated, or a line is no JSON object.

    Examples
    --------
    >>> read_jsonl("tape.jsonl", '{"b": 1}\n\n{"b": 2}\n')
    [{'b': 1}, {'b': 2}]
    >>> read_jsonl("tape.jsonl", '{"b": 1}\n[2]\n')
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: tape.jsonl: line 2 is not a JSON object
    """
    path = Path(path)
    if text is None:
        text = read_text(path, what, missing=f"missing {what}")
    if text and not text.endswith("\n"):
        raise StateFormatError(f"{path}: the last line has no newline; the file is truncated")
    lines = [line for line in text.splitlines() if line.strip()]
    # one parse of the whole file as an array (a long log reads several times faster); when that fails or does
    # not give one object per line, the line-by-line parse below names the line at fault
    try:
        whole = json.loads("[" + ",".join(lines) + "]")
    except (ValueError, RecursionError):
        whole = None
    if isinstance(whole, list) and len(whole) == len(lines) and all(isinstance(obj, dict) for obj in whole):
        return whole
    out: list[dict[str, object]] = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        obj = parse_json(line, path, line=n)
        if not isinstance(obj, dict):
            raise StateFormatError(f"{path}: line {n} is not a JSON object")
        out.append(obj)
    return out


#: the keys every golden set's event holds, per kind, in every version: all a replay needs
REPLAY_EVENT_KEYS = {
    "remove": ("id",),
    "move": ("id", "dir", "drop"),
    "rest": ("id", "cons"),
    "add": ("ids",),
    "split": ("id", "children"),
    "iteration": ("n",),
    "pass": ("pass", "stress", "n", "fractures", "triangles"),
    "level": ("level", "stress", "triangles"),
}

#: the keys a golden set of this version (:data:`GOLDEN_VERSION`) always holds, per kind (the golden reader requires them)
EVENT_KEYS = {**REPLAY_EVENT_KEYS, "split": ("id", "children", "vertices")}


def event_keys(version: int) -> dict[str, tuple[str, ...]]:
    """The keys a golden set of format *version* always holds, per kind (version 1: splits without vertices).

    Parameters
    ----------
    version : int
        The set's format version (one of :data:`GOLDEN_VERSIONS`).

    Returns
    -------
    dict of str to tuple of str
        The keys of each event kind: :data:`REPLAY_EVENT_KEYS` for version 1, :data:`EVENT_KEYS` otherwise.

    Examples
    --------
    >>> event_keys(1)["split"], event_keys(2)["split"]
    (('id', 'children'), ('id', 'children', 'vertices'))
    """
    return REPLAY_EVENT_KEYS if version == 1 else EVENT_KEYS


#: every key of each kind, in the order of :doc:`/formats` (blocker and p of a move, the vertices of a split's
#: children, are written by the replay).  A key added later goes at the end of its kind, optional in the
#: golden reader (EVENT_KEYS) unless the format's version changes with it
EVENT_ALL_KEYS = {
    "remove": ("id",),
    "move": ("id", "dir", "drop", "blocker", "p"),
    "rest": ("id", "cons"),
    "add": ("ids",),
    "split": ("id", "children", "vertices"),
    "iteration": ("n",),
    "pass": ("pass", "level", "stress", "stress_hex", "n", "fractures", "triangles", "level_complete", "first"),
    "level": ("level", "pass", "stress", "stress_hex", "void_ratio", "triangles", "fractures", "by_generation", "passes"),
}

#: the one key besides ``k`` that a candidate's event must give: what the event is about
CANDIDATE_EVENT_KEYS = {kind: keys[:1] for kind, keys in EVENT_ALL_KEYS.items()}

#: the keys a golden set's draw always holds; a candidate's draw needs only ``b``
DRAW_KEYS = ("i", "b", "purpose", "subject", "outcome")
#: the keys a candidate's draw must give: only the 53-bit integer ``b`` (R14)
CANDIDATE_DRAW_KEYS = ("b",)

_PURPOSES = ("remove", "diagonal", "fracture")

#: an exact number as written: integer or "num/den" (group 1: the numerator, group 2: the denominator)
_EXACT = re.compile(r"(-?[0-9]+)(?:/([0-9]+))?")


def _is_int(v: object) -> TypeGuard[int]:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_number(v: object) -> bool:
    return _is_int(v) or (isinstance(v, float) and math.isfinite(v))


def exact_value(v: object, where: str, lenient: bool = False) -> Fraction:
    """An exact number of a file as a Fraction: ``"num/den"`` or an integer; *lenient* also takes decimals and floats.

    A fraction must be written reduced, with its denominator (``"1/2"``, not
    ``"2/4"``): the form of R20's canonical text, which an engine writing
    ``"2/2"`` would also hash.  *lenient* (``--tolerance``) reads any
    spelling of a number as its value.

    Parameters
    ----------
    v : object
        The value as read from JSON.
    where : str
        What the value is, for the error message.
    lenient : bool
        Also take floats and decimal strings (a candidate checked with a tolerance).

    Returns
    -------
    fractions.Fraction
        The number.

    Raises
    ------
    triclast.errors.StateFormatError
        *v* is no number, not finite, rounded (unless *lenient*) or an unreduced fraction.

    Examples
    --------
    >>> exact_value("3/4", "x"), exact_value(2, "x"), exact_value("0.5", "x", lenient=True)
    (Fraction(3, 4), Fraction(2, 1), Fraction(1, 2))
    >>> exact_value(0.5, "event 3 drop")
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: event 3 drop: 0.5 is rounded; write exact numbers as 'num/den' (or check with --tolerance)
    >>> exact_value("2/2", "triangle 4")
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: triangle 4: '2/2' is not reduced; write '1/1' (exact numbers are reduced 'num/den', as in R20's text)
    """
    if _is_int(v):
        return Fraction(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise StateFormatError(f"{where}: {v!r} is not a finite number")
        if not lenient:
            raise StateFormatError(f"{where}: {v!r} is rounded; write exact numbers as 'num/den' (or check with --tolerance)")
        return Fraction(v)
    if isinstance(v, str):
        try:
            f = Fraction(v)
        except (ValueError, ZeroDivisionError):
            raise StateFormatError(f"{where}: {v!r} is not a number 'num/den'") from None
        if not lenient:
            if "/" not in v and not v.strip().lstrip("+-").isdigit():
                raise StateFormatError(f"{where}: {v!r} is rounded; write exact numbers as 'num/den' (or check with --tolerance)")
            if "/" in v and v != frac(f):
                raise StateFormatError(f"{where}: {v!r} is not reduced; write {frac(f)!r} (exact numbers are reduced "
                                       "'num/den', as in R20's text)")
        return f
    raise StateFormatError(f"{where}: {v!r} is not a number 'num/den'")


def _check_exact(v: object, where: str, lenient: bool) -> None:
    """:func:`exact_value` without building the Fraction when *v* is plainly exact and reduced (reading a long log)."""
    if type(v) is str:
        m = _EXACT.fullmatch(v)
        if m is not None:
            den = m.group(2)
            if den is None:
                return
            num = m.group(1)
            n, d = int(num), int(den)
            if d and math.gcd(n, d) == 1 and str(n) == num and str(d) == den:
                return
    exact_value(v, where, lenient)


def _ints(v: object, n: int | None = None, lo: int | None = None) -> bool:
    return (isinstance(v, list) and (n is None or len(v) == n)
            and all(_is_int(x) and (lo is None or x >= lo) for x in v))


def _value_error(key: str, v: object) -> str | None:
    """What is wrong with the value *v* of key *key* of a *kind* event (None when it is fine)."""
    if key in ("id", "n", "pass", "level", "fractures", "triangles", "passes"):
        return None if _is_int(v) and v >= 0 else "a non-negative integer"
    if key == "blocker":
        return None if _is_int(v) and v >= -1 else "an integer >= -1 (-1: the floor)"
    if key == "dir":
        return None if v in _DIR else "D, L or R"
    if key == "cons":
        return None if _ints(v, 3, -1) else "a list of 3 integers [D, L, R] (-1: the floor)"
    if key == "children":
        return None if _ints(v, 2, 0) else "a list of 2 ids [A, B]"
    if key == "ids":
        return None if _ints(v, None, 0) else "a list of ids"
    if key in ("level_complete", "first"):
        return None if isinstance(v, bool) else "true or false"
    if key == "stress":
        return None if v is None or _is_number(v) else "a number"
    if key == "stress_hex":
        if v is None:
            return None
        if not isinstance(v, str):  # float.fromhex's TypeError
            return "a float64 in float.hex form, e.g. '0x1.8p+0'"
        try:
            float.fromhex(v)
        except ValueError:
            return "a float64 in float.hex form, e.g. '0x1.8p+0'"
        return None
    if key == "by_generation":
        ok = isinstance(v, dict) and all(k.isdigit() and _is_int(x) and x >= 0 for k, x in v.items())
        return None if ok else "an object generation -> count"
    return None  # drop, p, void_ratio: exact numbers, checked by the caller


def check_event_values(kind: str, obj: Mapping[str, object], where: str, lenient: bool = False) -> None:
    """Check the type of every key of a *kind* event that *obj* gives (StateFormatError naming *where*).

    The rows of a candidate's ``curves.json`` (``passes``, ``compression``)
    are checked with it too.  Keys *obj* does not give are not required here
    (:func:`check_events` requires them).

    Parameters
    ----------
    kind : str
        The event's kind, a key of :data:`EVENT_ALL_KEYS`.
    obj : mapping
        The event's row.
    where : str
        What the row is (``"events.jsonl: event 3"``), for the error message.
    lenient : bool
        Accept drops, positions, vertices and void ratios as floats or decimals.

    Returns
    -------
    None

    Raises
    ------
    triclast.errors.StateFormatError
        A value is not of its key's type.

    Examples
    --------
    >>> check_event_values("move", {"id": 3, "dir": "L", "drop": "1/2"}, "event 0")
    >>> check_event_values("move", {"id": 3, "dir": "up"}, "event 0")
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: event 0: direction 'up' is not D, L or R
    """
    for key in EVENT_ALL_KEYS[kind]:
        if key not in obj:
            continue
        v = obj[key]
        if key == "drop":
            _check_exact(v, f"{where} drop", lenient)
        elif key == "void_ratio":
            if v is not None:
                _check_exact(v, f"{where} void_ratio", lenient)
        elif key == "p":
            if not isinstance(v, list) or len(v) != 2:
                raise StateFormatError(f"{where} ({kind}): p must be [Px, Py], got {v!r}")
            for x in v:
                _check_exact(x, f"{where} p", lenient)
        elif key == "vertices":
            if not isinstance(v, list) or len(v) != 2 or not all(isinstance(c, list) and len(c) == 6 for c in v):
                raise StateFormatError(f"{where} ({kind}): vertices must be [[Px, Py, Qx, Qy, Rx, Ry] of A, the same of B], "
                                       f"got {v!r}")
            for c in v:
                for x in c:
                    _check_exact(x, f"{where} vertices", lenient)
        else:
            bad = _value_error(key, v)
            if bad is not None:
                if key == "dir":
                    raise StateFormatError(f"{where}: direction {v!r} is not D, L or R")
                raise StateFormatError(f"{where} ({kind}): {key} must be {bad}, got {v!r}")


def check_events(events: Sequence[Mapping[str, object]], path: str | Path, lenient: bool = False,
                 candidate: bool = False, version: int = GOLDEN_VERSION) -> list[Event]:
    """Check every event: a known kind, its keys, and the type of every key it gives (StateFormatError naming the event).

    A golden set's event holds the keys of :func:`event_keys` of its format
    *version* (:data:`EVENT_KEYS` for this one); a candidate's
    (*candidate*) needs only the first key of its kind
    (:data:`CANDIDATE_EVENT_KEYS`).  *lenient* accepts drops, positions and
    void ratios written as floats or decimals (a candidate checked with a
    tolerance).  Keys that are no key of the kind are left alone (the
    checker names them).

    Parameters
    ----------
    events : sequence of mapping
        The rows of an event log, in order.
    path : str or pathlib.Path
        The file they come from, named in the errors.
    lenient : bool
        Accept floats and decimals for the exact numbers (:func:`exact_value`).
    candidate : bool
        The events of a candidate engine: only :data:`CANDIDATE_EVENT_KEYS` are required.
    version : int
        The golden set's format version (which keys are required).

    Returns
    -------
    list of Event
        *events* themselves, checked.

    Raises
    ------
    triclast.errors.StateFormatError
        An event of unknown kind, missing a required key, or with a value of the wrong type.

    Examples
    --------
    >>> check_events([{"k": "pass", "pass": 3}], "log", candidate=True)
    [{'k': 'pass', 'pass': 3}]
    >>> check_events([{"k": "pass", "pass": 3}], "log")
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: log: event 0 (pass) is missing key 'stress'
    """
    need = CANDIDATE_EVENT_KEYS if candidate else event_keys(version)
    path = str(path)
    for n, ev in enumerate(events):
        kind = ev.get("k")
        if kind not in EVENT_KEYS:
            raise StateFormatError(f"{path}: event {n} has unknown kind {kind!r} (known: {', '.join(EVENT_KEYS)})")
        for key in need[kind]:
            if key not in ev:
                raise StateFormatError(f"{path}: event {n} ({kind}) is missing key {key!r}")
        check_event_values(kind, ev, f"{path}: event {n}", lenient)
    # every event checked above: a known kind, its keys, each value of its row's type
    return cast("list[Event]", events)


def check_draws(rows: Sequence[Mapping[str, object]], path: str | Path, candidate: bool = False) -> list[Draw]:
    """Check every draw has its keys (all of :data:`DRAW_KEYS`; a *candidate*'s: ``b``) and sound values.

    ``i``, when given, must be the draw's place in the file (from 0): a tape
    lists the draws in the order they are taken (R14).

    Parameters
    ----------
    rows : sequence of mapping
        The rows of a tape, in order.
    path : str or pathlib.Path
        The file they come from, named in the errors.
    candidate : bool
        The tape of a candidate engine: only ``b`` is required.

    Returns
    -------
    list of Draw
        *rows* themselves, checked.

    Raises
    ------
    triclast.errors.StateFormatError
        A draw misses a key, its ``b`` is not a 53-bit integer, it is out of
        order, or a purpose, subject, load or outcome is of the wrong type.

    Examples
    --------
    >>> check_draws([{"b": 5}, {"b": 7}], "tape.jsonl", candidate=True)
    [{'b': 5}, {'b': 7}]
    >>> check_draws([{"b": 2**53}], "tape.jsonl", candidate=True)
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: tape.jsonl: draw 0: b must be an integer in [0, 2**53), got 9007199254740992
    """
    need = CANDIDATE_DRAW_KEYS if candidate else DRAW_KEYS
    path = str(path)
    for n, r in enumerate(rows):
        if not all(key in r for key in need):
            key = next(key for key in need if key not in r)
            raise StateFormatError(f"{path}: draw on line {n + 1} is missing key {key!r}")
        b = r["b"]
        if type(b) is not int or not 0 <= b < 2**53:
            raise StateFormatError(f"{path}: draw {r.get('i', n)}: b must be an integer in [0, 2**53), got {b!r}")
        if r.get("i", n) != n:
            raise StateFormatError(f"{path}: draw on line {n + 1} has i = {r['i']!r}; the draws are listed in order, i = {n}")
        if r.get("purpose", "remove") not in _PURPOSES:
            raise StateFormatError(f"{path}: draw {n}: purpose {r['purpose']!r} is not one of {', '.join(_PURPOSES)}")
        for key in ("subject", "c", "r"):
            v = r.get(key)
            if v is not None and type(v) is not int:
                raise StateFormatError(f"{path}: draw {n}: {key} must be an integer, got {v!r}")
        if "load" in r:
            # a load-paths run's exact load (R25): a reduced 'num/den', >= 0
            load = r["load"]
            try:
                v = unfrac(load, "") if isinstance(load, str) else None
            except StateFormatError:
                v = None
            if v is None or v < 0 or frac(v) != load:
                raise StateFormatError(f"{path}: draw {n}: load must be a reduced non-negative 'num/den', got {load!r}")
        out = r.get("outcome")
        if out is not None and not isinstance(out, (bool, int, str)):
            raise StateFormatError(f"{path}: draw {n}: outcome must be an id, a direction, true/false or null, got {out!r}")
    # every draw checked above: its keys, each value of its type
    return cast("list[Draw]", rows)


def _coordinate(v: object, where: str) -> Fraction:
    # a coordinate is an exact number: null is none (unfrac lets None through)
    f = unfrac(v, where)
    if f is None:
        raise StateFormatError(f"{where}: null is not an exact number 'num/den'")
    return f


def triangles_of(d: Mapping[str, object], where: str) -> dict[int, tuple[int, tuple[Fraction, ...]]]:
    """{id: (r, 6 Fractions)} of a state-format dict, checking only the row shapes.

    Parameters
    ----------
    d : mapping
        A state file's object (state format v1, :mod:`triclast.io`), with ``triangles``.
    where : str
        What the state is, for the error message.

    Returns
    -------
    dict of int to (int, tuple of fractions.Fraction)
        Each triangle's generation and its vertices ``Px, Py, Qx, Qy, Rx, Ry``, by id in order.

    Raises
    ------
    triclast.errors.StateFormatError
        ``triangles`` is missing, a row is not ``[id, r, 6 numbers]``, or a coordinate is not exact.

    Examples
    --------
    >>> triangles_of({"triangles": [[4, 1, "0/1", "0/1", "1/2", "0/1", "0/1", "1/2"]]}, "state.json")[4][1][2]
    Fraction(1, 2)
    """
    rows = d.get("triangles")
    if not isinstance(rows, list):
        raise StateFormatError(f"{where}: missing key 'triangles' (a list of [id, r, Px, Py, Qx, Qy, Rx, Ry])")
    out: dict[int, tuple[int, tuple[Fraction, ...]]] = {}
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 8 or not all(isinstance(v, int) and not isinstance(v, bool) for v in row[:2]):
            raise StateFormatError(f"{where}: triangles[{i}] must be [id, r, Px, Py, Qx, Qy, Rx, Ry]")
        out[row[0]] = (row[1], tuple(_coordinate(v, f"{where}: triangle {row[0]}") for v in row[2:]))
    return dict(sorted(out.items()))


