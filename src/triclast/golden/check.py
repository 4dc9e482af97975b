"""Checking a candidate engine's files against a golden set.

A candidate folder holds any subset of the golden set's files, in the
same formats (:doc:`/formats`): ``events.jsonl``, ``tape.jsonl``,
``state.json`` (final state), ``snapshots/<step>.json``, ``curves.json``.
:func:`compare` walks each of them against the golden set and reports the
first divergence in run order (the earliest event it touches), with its
context; :func:`picture` draws the neighbourhood at that moment with both
versions overlaid.

What is compared is what the candidate gives: the event kinds it logs
and, in each event, the keys it gives (only the key naming the event is
required: ``id``, ``ids``, ``n``, ``pass`` or ``level``); in a state, the
triangles always, and ``next_id`` (R5), ``constraints`` (R9),
``unstable`` (R11) and ``rng`` (R14) when present; in the curves, each
list or table it holds.  A file that holds nothing to compare, or a
candidate of another scene or seed, is an error (exit 2), never an
agreement.

Exact mode (the default) asks for the same decisions and the same exact
numbers.  Tolerance mode (``tolerance=x``) is for engines that work in
float: decisions (which triangle, which direction, which constraints,
fractured or not, which ids) must still agree; numbers (drops, vertex
coordinates, void ratios, stresses) may differ by up to *x*, and the
largest deviation of each quantity is reported.  Coordinates are compared
modulo the period W in x (R3): a triangle a float engine stored just
across the seam is off by its real offset, not by W.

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
>>> with tempfile.TemporaryDirectory() as d:
...     tmp = pathlib.Path(d)
...     _ = golden.generate(Scene(nx=3, ny=3, iterations=5, seed=1, fracture=False), tmp / "g")
...     (tmp / "c").mkdir(); _ = shutil.copy(tmp / "g" / "events.jsonl", tmp / "c")
...     rep = compare(golden.load(tmp / "g"), load_candidate(tmp / "c"))
>>> rep.status, rep.compared
('agree', ['events'])
"""

from __future__ import annotations

import bisect
import hashlib
import stat
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Literal, TypedDict, TypeGuard, cast

import numpy as np
import numpy.typing as npt

from triclast.effects.falling import Falling
from triclast.errors import SceneError, StateFormatError, TriclastError
from triclast.golden.format import (
    EVENT_ALL_KEYS,
    Curves,
    Draw,
    Event,
    check_draws,
    check_event_values,
    check_events,
    exact_value,
    frac,
    parse_step,
    read_jsonl,
    step_label,
)
from triclast.golden.read import Golden
from triclast.io import StateDict, parse_json, read_text
from triclast.state import State

__all__ = [
    "Book",
    "BookRng",
    "NearTie",
    "Candidate",
    "CandidateMismatch",
    "Divergence",
    "Report",
    "load_candidate",
    "compare",
    "overlay",
    "Overlay",
    "picture",
    "hash_triangles",
    "NEAR_TIE",
    "STATE_KEYS",
    "DRAW_KEYS_COMPARED",
    "LOAD_KEY",
    "CURVE_KEYS",
]

#: R16: a fracture decision this close to Pf is a near-tie, not a divergence
NEAR_TIE = 1e-12

#: numbers that may differ in tolerance mode; everything else is a decision
QUANTITIES = {"drop", "stress", "void_ratio", "coordinates"}

#: what of a candidate's state file is compared, besides the triangles (each when present)
STATE_KEYS = ("width", "height", "next_id", "constraints", "unstable", "rng")

#: the keys of a candidate's draw that are compared (u is b * 2**-53; pf and s are float64 facts, R16)
DRAW_KEYS_COMPARED = ("b", "purpose", "subject", "outcome", "c", "r")
#: a load-paths golden set's fracture draws also hold the exact load (R25), compared exactly where both give it
#: (f, its float64 factor, follows from it)
LOAD_KEY = "load"

#: the parts of curves.json; each one a candidate gives is compared whole
CURVE_KEYS = ("initialisation", "passes", "compression", "grading")

#: keys of an initialisation row that are compared ("events" counts the candidate's own log, which may hold a subset)
_INIT_KEYS = ("iteration", "triangles", "draws", "void_ratio")


class CandidateMismatch(TriclastError, ValueError):
    """The candidate is a run of another scene or seed than the golden set: nothing to compare step by step.

    Raised by :func:`compare` when a candidate's state has another width,
    height or PCG64 start than the golden set's; ``triclast check`` exits 2.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     g, _ = _example(Path(d))
    ...     (Path(d) / "other").mkdir()
    ...     _ = (Path(d) / "other" / "state.json").write_text('{"width": 8, "triangles": []}')
    ...     compare(g, load_candidate(Path(d) / "other"))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.golden.check.CandidateMismatch: ...: the candidate's sample is 8 x 3 (width x height), ...: a run of another scene; ...
    """


def _example(folder: Path) -> tuple[Golden, Candidate]:
    """The examples' golden set (3 x 3, 5 iterations, seed 1) and a candidate whose first move goes the wrong way, in *folder*."""
    from triclast.golden.format import dumps_line
    from triclast.golden.read import load
    from triclast.golden.record import generate
    from triclast.scene import Scene

    generate(Scene(nx=3, ny=3, iterations=5, seed=1, fracture=False), folder / "golden")
    golden = load(folder / "golden")
    events = [dict(e) for e in golden.events]
    move = next(e for e in events if e["k"] == "move")
    move["dir"] = "R" if move["dir"] == "L" else "L"
    (folder / "candidate").mkdir()
    (folder / "candidate" / "events.jsonl").write_text("".join(dumps_line(e) + "\n" for e in events))
    return golden, load_candidate(folder / "candidate")


#: triangles of a state, as compared: id -> (r, (Px, Py, Qx, Qy, Rx, Ry)) exact
_Tris = dict[int, tuple[int, tuple[Fraction, ...]]]


class BookRng(TypedDict, total=False):
    """The ``rng`` of a candidate's state, as compared: draws taken, and the PCG64 start as ints.

    A state file's ``rng`` (:doc:`/formats`, "State files").

    Attributes
    ----------
    drawn : int
        The draws the stream has taken (R14).
    pcg64 : dict of str to int
        ``{"state", "inc"}``: the PCG64 state before the first draw and its
        increment.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = Path(d) / "state.json"
    ...     _ = p.write_text('{"triangles": [], "rng": {"drawn": 3, "pcg64": {"state": "12", "inc": "5"}}}')
    ...     rng: BookRng = read_candidate_state(p)[1]["rng"]
    >>> rng
    {'drawn': 3, 'pcg64': {'state': 12, 'inc': 5}}
    """

    drawn: int
    pcg64: dict[str, int]


class Book(TypedDict, total=False):
    """The bookkeeping a candidate's state gives besides its triangles (:data:`STATE_KEYS`), ids as ints.

    ``constraints`` is R9's record (``[D, L, R]``, -1 for the floor),
    ``unstable`` R11's list, ``next_id`` R5's next id.  Each key is a state
    file's key of that name (:doc:`/formats`, "State files").

    Attributes
    ----------
    width, height : int
        W and H, in d0.
    next_id : int
        The id the next new triangle takes (R5).
    constraints : dict of int to list of int
        Id to its recorded ``[D, L, R]`` (R9), -1 for the floor.
    unstable : list of int
        The unstable list, the first to be taken first (R11).
    rng : BookRng
        The stream's position.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = Path(d) / "state.json"
    ...     _ = p.write_text('{"triangles": [], "next_id": 9, "constraints": {"4": [-1, -1, 2]}, "unstable": [7]}')
    ...     book: Book = read_candidate_state(p)[1]
    >>> book
    {'next_id': 9, 'constraints': {4: [-1, -1, 2]}, 'unstable': [7]}
    """

    width: int
    height: int
    next_id: int
    constraints: dict[int, list[int]]
    unstable: list[int]
    rng: BookRng


NearTie = TypedDict("NearTie", {"pass": int, "draw": int, "triangle": int | None, "gap": float})
NearTie.__doc__ = """The near-tie (R16) a first divergence falls in: the pass, the draw, its triangle and the gap (report.json).

``gap`` is ``|u - Pf|`` of the draw, below :data:`NEAR_TIE`; a :class:`Report`'s ``near_tie``
holds one when the report's status is ``"near-tie"``.

Attributes
----------
pass : int
    The compression pass the divergence falls in.
draw : int
    The index of the near-tie draw on the tape.
triangle : int or None
    The draw's triangle (its ``subject``).
gap : float
    ``|u - Pf|`` of the draw; in a compression's first pass, the relative
    gap between the two smallest stresses at which a triangle breaks (R17).

Examples
--------
>>> nt = NearTie({"pass": 2, "draw": 40, "triangle": 7, "gap": 3e-13})
>>> nt["gap"] < NEAR_TIE
True
"""


# ------------------------------------------------------------ candidates
def hash_triangles(tris: Mapping[int, tuple[int, Sequence[Fraction]]]) -> str:
    """The canonical hash (R20) of {id: (r, 6 Fractions)}.

    Parameters
    ----------
    tris : mapping of int to (int, sequence of fractions.Fraction)
        Each triangle's generation and vertices ``Px, Py, Qx, Qy, Rx, Ry``, by id.

    Returns
    -------
    str
        The SHA-256 (hex) of R20's canonical text: one line ``id r Px Py Qx
        Qy Rx Ry`` a triangle in ascending id, every number ``num/den``.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> hash_triangles({0: (0, (F(1), F(0), F(1), F(1), F(0), F(0)))})[:16]
    '7a6c0dc88505ebd3'
    """
    text = "".join(f"{tid} {r} " + " ".join(frac(x) for x in c) + "\n" for tid, (r, c) in sorted(tris.items()))
    return hashlib.sha256(text.encode("ascii")).hexdigest()


def _is_int(v: object, lo: int | None = None) -> TypeGuard[int]:
    return isinstance(v, int) and not isinstance(v, bool) and (lo is None or v >= lo)


def _book(d: Mapping[str, object], path: str | Path) -> Book:
    """The bookkeeping a candidate's state gives (of :data:`STATE_KEYS`), checked for type; ints for ids."""
    book: Book = {}
    bounds: tuple[tuple[Literal["width", "height", "next_id"], int], ...] = (("width", 2), ("height", 1), ("next_id", 0))
    for key, lo in bounds:
        if key in d:
            v = d[key]
            if not _is_int(v, lo):
                raise StateFormatError(f"{path}: {key} must be an integer >= {lo}, got {v!r}")
            book[key] = v
    if "constraints" in d:
        cons = d["constraints"]
        if not isinstance(cons, dict):
            raise StateFormatError(f"{path}: constraints must be an object id -> [D, L, R]")
        out: dict[int, list[int]] = {}
        for k, v in cons.items():
            if not k.isdigit() or not isinstance(v, list) or len(v) != 3 or not all(_is_int(x, -1) for x in v):
                raise StateFormatError(f"{path}: constraints[{k!r}] must be [D, L, R], ids or -1 for the floor, got {v!r}")
            out[int(k)] = list(v)
        book["constraints"] = out
    if "unstable" in d:
        unstable = d["unstable"]
        if not isinstance(unstable, list) or not all(_is_int(x, 0) for x in unstable):
            raise StateFormatError(f"{path}: unstable must be a list of ids, got {unstable!r}")
        book["unstable"] = list(unstable)
    if "rng" in d:
        rng = d["rng"]
        if not isinstance(rng, dict):
            raise StateFormatError(f"{path}: rng must be an object {{pcg64, drawn}}")
        brng: BookRng = {}
        if "drawn" in rng:
            if not _is_int(rng["drawn"], 0):
                raise StateFormatError(f"{path}: rng.drawn must be an integer >= 0, got {rng['drawn']!r}")
            brng["drawn"] = rng["drawn"]
        if rng.get("pcg64") is not None:
            pc = rng["pcg64"]
            try:
                brng["pcg64"] = {"state": int(pc["state"]), "inc": int(pc["inc"])}
            except (TypeError, KeyError, ValueError):
                raise StateFormatError(f"{path}: rng.pcg64 must be {{\"state\": decimal string, \"inc\": decimal string}}") from None
        book["rng"] = brng
    return book


def read_candidate_state(path: str | Path, lenient: bool = False) -> tuple[_Tris, Book]:
    """({id: (r, 6 Fractions)}, bookkeeping) of a candidate's state file, checking only what a comparison needs.

    A candidate's state is not validated as a packing (an overlap is a
    divergence to report, not an unreadable file).  The ``sha256`` field,
    when present, must match the triangles (exact mode).  The bookkeeping
    holds the keys of :data:`STATE_KEYS` the file gives.

    Parameters
    ----------
    path : str or pathlib.Path
        The state file (state format v1, or any subset of its keys with ``triangles``).
    lenient : bool
        Read coordinates written as floats or decimals (``--tolerance``); the hash is then not checked.

    Returns
    -------
    tuple of (dict, Book)
        ``{id: (r, 6 Fractions)}`` in ascending id, and the bookkeeping.

    Raises
    ------
    triclast.errors.StateFormatError
        The file is unreadable, of another format, version or contract, a
        row is malformed, the ids are repeated or out of order, or the
        hash does not match.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = Path(d) / "state.json"
    ...     _ = p.write_text('{"triangles": [[0, 0, "0/1", "0/1", "1/1", "0/1", "0/1", "1/1"]], "next_id": 1}')
    ...     tris, book = read_candidate_state(p)
    >>> tris[0][1][2], book
    (Fraction(1, 1), {'next_id': 1})
    """
    path = Path(path)
    text = read_text(path, "state file")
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
    tris: _Tris = {}
    last = -1
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 8:
            raise StateFormatError(f"{path}: triangles[{i}] must be [id, r, Px, Py, Qx, Qy, Rx, Ry]")
        tid, r = row[0], row[1]
        if not _is_int(tid) or not _is_int(r):
            raise StateFormatError(f"{path}: triangles[{i}] must start with integer id and generation")
        if tid in tris:
            raise StateFormatError(f"{path}: triangle id {tid} appears twice")
        if tid < last:
            # the state format lists rows in ascending id, R20's order: a writer that does not would hash in its own
            raise StateFormatError(f"{path}: triangles must be listed in ascending id (R20's order): triangles[{i}] is "
                                   f"triangle {tid}, after triangle {last}")
        last = tid
        tris[tid] = (r, tuple(exact_value(v, f"{path}: triangle {tid}", lenient) for v in row[2:]))
    want = d.get("sha256")
    if want is not None and not lenient and want != hash_triangles(tris):
        raise StateFormatError(f"{path}: canonical hash does not match the triangles (file altered or truncated)")
    return tris, _book(d, path)


def read_state_triangles(path: str | Path, lenient: bool = False) -> _Tris:
    """{id: (r, 6 Fractions)} of a candidate's state file (:func:`read_candidate_state` without the bookkeeping).

    Parameters
    ----------
    path : str or pathlib.Path
        The state file.
    lenient : bool
        Read coordinates written as floats or decimals.

    Returns
    -------
    dict of int to (int, tuple of fractions.Fraction)
        Each triangle's generation and vertices, in ascending id.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = Path(d) / "state.json"
    ...     _ = p.write_text('{"triangles": [[3, 1, 0.0, 0.0, 0.5, 0.0, 0.0, 0.5]]}')
    ...     read_state_triangles(p, lenient=True)[3][1][2]
    Fraction(1, 2)
    """
    return read_candidate_state(path, lenient)[0]


def _check_curves(d: object, path: Path, lenient: bool) -> Curves:
    """A candidate's curves.json: an object with at least one of :data:`CURVE_KEYS`, rows of sound types."""
    if not isinstance(d, dict):
        raise StateFormatError(f"{path}: not a JSON object")
    if not any(k in d for k in CURVE_KEYS):
        raise StateFormatError(f"{path}: holds none of {', '.join(CURVE_KEYS)}: nothing to compare")
    for key, kind in (("initialisation", None), ("passes", "pass"), ("compression", "level")):
        if key not in d:
            continue
        rows = d[key]
        if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
            raise StateFormatError(f"{path}: {key} must be a list of objects")
        for n, row in enumerate(rows):
            where = f"{path}: {key}[{n}]"
            if kind is not None:
                check_event_values(kind, row, where, lenient)
                continue
            for k in ("iteration", "triangles", "draws", "events"):
                if k in row and not _is_int(row[k], 0):
                    raise StateFormatError(f"{where}: {k} must be a non-negative integer, got {row[k]!r}")
            if row.get("void_ratio") is not None:
                exact_value(row["void_ratio"], f"{where} void_ratio", lenient)
    if "grading" in d:
        gr = d["grading"]
        if not isinstance(gr, dict) or not all(k.isdigit() and _is_int(v, 0) for k, v in gr.items()):
            raise StateFormatError(f"{path}: grading must be an object generation -> count")
    # every part it gives checked above: lists of objects whose keys have their row's types
    return cast(Curves, d)


@dataclass
class Candidate:
    """Candidate(path, events=None, draws=None, final=None, snapshots={}, curves=None, books={}, files={}, unread=[])

    The files a candidate folder provides (None where absent), as :func:`load_candidate` reads them.

    Parameters
    ----------
    path : pathlib.Path
        The candidate folder.
    events : list of Event or None
        ``events.jsonl``.
    draws : list of Draw or None
        ``tape.jsonl``.
    final : dict or None
        ``state.json``'s triangles, id -> (r, 6 Fractions).
    snapshots : dict of str to dict
        ``snapshots/<step>.json``'s triangles, by step (``i0004``).
    curves : Curves or None
        ``curves.json``.
    books : dict of str to Book
        For ``"final"`` and each snapshot step, what else the state file
        gives (:data:`STATE_KEYS`).
    files : dict of str to pathlib.Path
        The file behind each part (for messages).
    unread : list of str
        Notes on the files left out.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _, cand = _example(Path(d))
    >>> cand.provided, len(cand.events) > 0, cand.final
    (['events'], True, None)
    """

    path: Path
    events: list[Event] | None = None
    draws: list[Draw] | None = None
    final: dict[int, tuple[int, tuple[Fraction, ...]]] | None = None
    snapshots: dict[str, dict[int, tuple[int, tuple[Fraction, ...]]]] = field(default_factory=dict)
    curves: Curves | None = None
    books: dict[str, Book] = field(default_factory=dict)
    files: dict[str, Path] = field(default_factory=dict)
    unread: list[str] = field(default_factory=list)

    @property
    def provided(self) -> list[str]:
        """The parts the candidate gives, in run order: ``events``, ``tape``, ``final state``, ``curves``, ``snapshot <step>``."""
        parts: tuple[tuple[str, object], ...] = (("events", self.events), ("tape", self.draws), ("final state", self.final),
                                                 ("curves", self.curves))
        out = [n for n, v in parts if v is not None]
        return out + [f"snapshot {s}" for s in sorted(self.snapshots)]


_CANDIDATE_FILES = "events.jsonl, tape.jsonl, state.json, snapshots/*.json, curves.json"


def load_candidate(path: str | Path, lenient: bool = False) -> Candidate:
    r"""Read whichever of the known files a candidate folder holds; StateFormatError if unreadable or empty.

    A file that is there but holds nothing to compare (an event log or
    tape without a line, a curves.json without any of :data:`CURVE_KEYS`)
    is an error: an empty file must not read as an agreement.

    Parameters
    ----------
    path : str or pathlib.Path
        The candidate folder: any of ``events.jsonl``, ``tape.jsonl``,
        ``state.json``, ``snapshots/<step>.json``, ``curves.json``.
    lenient : bool
        Read exact numbers written as floats or decimals (a check with a tolerance).

    Returns
    -------
    Candidate
        What the folder gives; a snapshot file not named after a step is left out with a note.

    Raises
    ------
    triclast.errors.StateFormatError
        The folder is missing or a file, holds none of the files, or a file is unreadable or empty.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "events.jsonl").write_text('{"k": "remove", "id": 3}\n')
    ...     load_candidate(d).events
    [{'k': 'remove', 'id': 3}]
    >>> with tempfile.TemporaryDirectory() as d:
    ...     load_candidate(d)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: ...: holds none of events.jsonl, tape.jsonl, state.json, snapshots/*.json, curves.json
    """
    path = Path(path)
    if not path.exists():
        raise StateFormatError(f"{path}: no such candidate folder")
    if not path.is_dir():
        mode = path.stat().st_mode
        kind = "a file" if stat.S_ISREG(mode) else "a FIFO" if stat.S_ISFIFO(mode) else "a device or a socket"
        raise StateFormatError(f"{path}: is {kind}, not a candidate folder; a candidate is a folder holding any of "
                               f"{_CANDIDATE_FILES} (a single final state goes in as CANDIDATE/state.json)")
    cand = Candidate(path)
    p = path / "events.jsonl"
    if p.exists():
        # an empty log is compared too: it agrees only with a golden set of no event (0 iterations, 0 passes)
        cand.events = check_events(read_jsonl(p, what="event log"), p, lenient, candidate=True)
        cand.files["events"] = p
    p = path / "tape.jsonl"
    if p.exists():
        cand.draws = check_draws(read_jsonl(p, what="tape"), p, candidate=True)  # empty: as the event log
        cand.files["tape"] = p
    p = path / "state.json"
    if p.exists():
        cand.final, cand.books["final"] = read_candidate_state(p, lenient)
        cand.files["final state"] = p
    snapdir = path / "snapshots"
    if snapdir.is_dir():
        for f in sorted(snapdir.glob("*.json")):
            try:
                step = step_label(*parse_step(f.stem))  # i4.json is i0004
            except SceneError:
                cand.unread.append(f"note: {f} is not named after a snapshot step (i<iteration> or p<pass>); not compared")
                continue
            if step in cand.snapshots:
                raise StateFormatError(f"{f}: a second file for snapshot {step} ({cand.files[f'snapshot {step}'].name} is the first)")
            cand.snapshots[step], cand.books[step] = read_candidate_state(f, lenient)
            cand.files[f"snapshot {step}"] = f
    p = path / "curves.json"
    if p.exists():
        text = read_text(p, "curves file")
        cand.curves = _check_curves(parse_json(text, p), p, lenient)
        cand.files["curves"] = p
    if not cand.provided:
        raise StateFormatError(f"{path}: holds none of {_CANDIDATE_FILES}")
    return cand


# ------------------------------------------------------------ the report
@dataclass
class Divergence:
    """Divergence(where, event, what, index=None, triangle=None, expected=None, found=None, decision=True, context={})

    The first place one file of the candidate differs from the golden set.

    ``event`` is the golden event index the difference belongs to (its
    position in the run); ``index`` the entry in that file (event line,
    draw index, curve row); ``decision`` False for a number beyond the
    tolerance.

    Parameters
    ----------
    where : str
        The part that differs: ``events``, ``tape``, ``curves``, ``final state`` or ``snapshot <step>``.
    event : int
        The golden event it belongs to.
    what : str
        What differs, in words.
    index : int or None
        The entry of the candidate's file.
    triangle : int or None
        The triangle concerned.
    expected, found : object
        Golden's entry and the candidate's (None where one is missing).
    decision : bool
        True for a decision (which triangle, direction, outcome), False for a number beyond the tolerance.
    context : dict
        What :func:`compare` adds: the phase (``during``), the previous
        events, the triangle before, the blocker, hints.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     first = compare(*_example(Path(d))).first
    >>> first.where, first.what, first.expected["dir"] != first.found["dir"]
    ('events', 'move of triangle 10: dir differs', True)
    """

    where: str
    event: int
    what: str
    index: int | None = None
    triangle: int | None = None
    expected: object = None
    found: object = None
    decision: bool = True
    context: dict[str, object] = field(default_factory=dict)

    def to_dict(self) -> dict[str, object]:
        """The divergence as JSON values (report.json's ``first``).

        Returns
        -------
        dict
            Every field by name; exact numbers as ``"num/den"``, keys as strings.

        Examples
        --------
        >>> Divergence("tape", 4, "draw 2 (remove): b differs", index=2, expected=Fraction(1, 2)).to_dict()["expected"]
        '1/2'
        """
        return {k: _plain(v) for k, v in self.__dict__.items()}


def _plain(v: object) -> object:
    if isinstance(v, Fraction):
        return frac(v)
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


@dataclass
class Report:
    """Report(status, compared, first=None, divergences=[], deviations={}, tolerance=None, near_tie=None, notes=[], not_compared=[])

    Result of :func:`compare`.

    status is ``"agree"``, ``"diverge"`` or ``"near-tie"``; ``first`` the
    earliest divergence (None when they agree); ``divergences`` the first
    one of each file; ``deviations`` the largest ``|difference|`` of each
    quantity (tolerance mode; exact mode records them too, 0 when equal);
    ``not_compared`` what of the golden set the candidate leaves uncompared
    (files, snapshot steps, event kinds, keys, bookkeeping, curve parts);
    ``notes`` what the checker left out and why (unknown keys, unread
    files, steps the golden set does not hold).

    Parameters
    ----------
    status : {"agree", "diverge", "near-tie"}
        The verdict.
    compared : list of str
        The parts compared (:attr:`Candidate.provided` that the golden set holds).
    first : Divergence or None
        The earliest divergence in run order.
    divergences : list of Divergence
        The first divergence of each part, in run order.
    deviations : dict of str to float
        The largest ``|difference|`` of each quantity (relative for the stress).
    tolerance : float or None
        The tolerance; None: exact mode.
    near_tie : NearTie or None
        The near-tie (R16) the first divergence falls in.
    notes : list of str
        What was left out, and why.
    not_compared : list of str
        What of the golden set the candidate leaves uncompared.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     rep = compare(*_example(Path(d)))
    >>> rep.status, rep.compared, rep.exit_code, rep.first.event
    ('diverge', ['events'], 1, 14)
    """

    status: str
    compared: list[str]
    first: Divergence | None = None
    divergences: list[Divergence] = field(default_factory=list)
    deviations: dict[str, float] = field(default_factory=dict)
    tolerance: float | None = None
    near_tie: NearTie | None = None
    notes: list[str] = field(default_factory=list)
    not_compared: list[str] = field(default_factory=list)

    @property
    def exit_code(self) -> int:
        """``triclast check``'s exit status: 1 when the candidate diverges, 0 when it agrees or meets a near-tie."""
        return 1 if self.status == "diverge" else 0

    def to_dict(self) -> dict[str, object]:
        """The report as JSON values (``triclast check --json``, report.json).

        Returns
        -------
        dict
            ``status``, ``tolerance``, ``compared``, ``first``, ``divergences``,
            ``deviations``, ``near_tie``, ``not_compared``, ``notes``.

        Examples
        --------
        >>> import tempfile, json
        >>> with tempfile.TemporaryDirectory() as d:
        ...     doc = compare(*_example(Path(d))).to_dict()
        >>> doc["status"], doc["first"]["triangle"], json.loads(json.dumps(doc)) == doc
        ('diverge', 10, True)
        """
        return {
            "status": self.status,
            "tolerance": self.tolerance,
            "compared": self.compared,
            "first": self.first.to_dict() if self.first else None,
            "divergences": [d.to_dict() for d in self.divergences],
            "deviations": self.deviations,
            "near_tie": self.near_tie,
            "not_compared": self.not_compared,
            "notes": self.notes,
        }

    def text(self) -> str:
        r"""The report as ``triclast check`` prints it.

        Returns
        -------
        str
            The verdict, the first divergence with its context, the other
            parts' divergences, the largest deviations, what was not
            compared and the notes, one a line.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     lines = compare(*_example(Path(d))).text().splitlines()
        >>> print("\n".join(lines[:3]))
        triclast check (exact): DIVERGE; compared events
        first divergence: events, move of triangle 10: dir differs
          at golden event 14 (initialisation iteration 5)
        """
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
            for key in ("order", "hint", "before", "blocker", "blocker_vertices", "deviation", "replay_error"):
                if d.context.get(key) is not None:  # a floor has no vertices
                    lines.append(f"  {key.replace('_', ' ')}: {_show(d.context[key])}")
            for ev in cast("list[object]", d.context.get("previous", [])):  # golden events (_add_context)
                lines.append(f"    previous: {_show(ev)}")
        if self.near_tie:
            nt = self.near_tie
            lines.append(f"near-tie: pass {nt['pass']}, draw {nt['draw']} (triangle {nt['triangle']}, "
                         f"|u - Pf| = {nt['gap']:.3g} < {NEAR_TIE:g});"
                         " R16 functions are not correctly rounded everywhere, so the runs may part here; not a divergence")
        for d in self.divergences:
            if d is not self.first:
                lines.append(f"also: {d.where} differs at golden event {d.event}: {d.what}")
        if self.deviations:
            lines.append("largest deviations: " + ", ".join(f"{k} {v:.3g}" for k, v in sorted(self.deviations.items())))
        lines.append("not compared: " + ("; ".join(self.not_compared) if self.not_compared else
                                         "nothing (the candidate gives every part and key of the golden set)"))
        lines.extend(self.notes)
        return "\n".join(lines)


def _show(v: object) -> str:
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_show(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_show(x) for x in v) + "]"
    if isinstance(v, Fraction):
        return frac(v)
    return str(v)


# ---------------------------------------------------------- comparisons
def _frac_or_float(v: object) -> Fraction | float:
    # an exact number or a float of a file, its type checked when it was read (check_event_values, exact_value)
    return v if isinstance(v, float) else Fraction(cast("str | int | Fraction", v))


class _Dev:
    """Agreement of numbers (exact, or within the tolerance) and the largest deviation of each quantity."""

    def __init__(self, tol: float | None, width: int) -> None:
        self.tol = tol
        self.W = Fraction(width)
        self.max: dict[str, float] = {}

    def _record(self, name: str, diff: float) -> None:
        self.max[name] = max(self.max.get(name, 0.0), diff)

    def same(self, name: str) -> None:
        """Record a quantity that agrees exactly (its deviation 0)."""
        if name not in self.max:
            self.max[name] = 0.0

    def quantity(self, name: str, a: object, b: object) -> bool:
        """True when a and b agree (exactly, or within the tolerance); records the deviation."""
        if a is None or b is None:
            return a is None and b is None
        if a == b and type(a) is type(b):  # the same number written the same way (exact mode: both reduced)
            self._record(name, 0.0)
            return True
        x, y = _frac_or_float(a), _frac_or_float(b)
        diff = abs(float(x) - float(y)) if isinstance(x, float) or isinstance(y, float) else abs(float(x - y))
        if name == "stress":
            diff = diff / max(abs(float(x)), 1e-300)
        self._record(name, diff)
        if self.tol is None:
            return x == y
        return diff <= self.tol

    def offset(self, g: Sequence[Fraction], c: Sequence[Fraction | float]) -> float:
        """Largest ``|difference|`` of two coordinate lists (x, y, x, y, ...), x taken modulo W (R3).

        The candidate's points are shifted together by the whole multiple
        of W that brings its first x nearest to golden's: a triangle stored
        just across the seam is off by its real offset.
        """
        k = round((g[0] - c[0]) / self.W)
        shift = k * self.W
        return max(abs(float(g[i] - c[i] - (shift if i % 2 == 0 else 0))) for i in range(len(g)))

    def points(self, g: Sequence[Fraction], c: Sequence[Fraction | float]) -> bool:
        """True when the coordinate lists agree; records the deviation under "coordinates"."""
        worst = self.offset(g, c)
        self._record("coordinates", worst)
        return tuple(g) == tuple(c) if self.tol is None else worst <= self.tol


def _event_diff(g: Mapping[str, object], c: Mapping[str, object], dev: _Dev) -> tuple[str, object, object, bool] | None:
    """None when the events agree on every key the candidate gives, else (key, expected, found, decision)."""
    if g["k"] != c["k"]:
        return "kind", g, c, True
    # the values below were checked when the files were read (check_events, check_event_values): of their key's type
    for key in EVENT_ALL_KEYS[cast(str, g["k"])]:
        if key not in c or key not in g:
            continue
        a, b = g[key], c[key]
        if key in ("drop", "void_ratio"):
            if not dev.quantity(key, a, b):
                return key, a, b, False
        elif key in ("stress", "stress_hex"):
            gs = g.get("stress")
            cs = b if key == "stress" or b is None else float.fromhex(cast(str, b))
            if not dev.quantity("stress", gs, cs if cs is None else float(cast(float, cs))):
                return key, a, b, False
        elif key in ("p", "vertices"):
            if a == b:  # the same reduced "num/den" strings: equal, and no deviation (a long log's usual case)
                dev.same("coordinates")
                continue
            # a vertex list, or each child of a split (R4) as a triangle of a state; x modulo W (R3)
            pairs = [(a, b)] if key == "p" else list(zip(cast("list[list[str]]", a), cast("list[list[object]]", b)))
            for gl, cl in pairs:
                if not dev.points([Fraction(x) for x in cast("list[str]", gl)], [_frac_or_float(x) for x in cast("list[object]", cl)]):
                    return key, a, b, False
        elif key == "by_generation":
            ga, cb = cast("dict[str, int]", a), cast("dict[str, int]", b)
            if {int(k): v for k, v in ga.items()} != {int(k): v for k, v in cb.items()}:
                return key, a, b, True
        elif a != b:
            return key, a, b, True
    return None


class _Phases:
    """Which part of the run a golden event belongs to, in words (the "during" of a report).

    The initialisation runs from the first removal (R12) to the marker of
    its last iteration; the compression starts with the first pass's
    fracture draws (the tape says at which event); before the first
    removal, a hand-made start settles (R11).
    """

    def __init__(self, golden: Golden) -> None:
        ev = golden.events
        rows = golden.draws.rows
        self.ev = ev
        self.run = golden.run
        self.its = [i for i, e in enumerate(ev) if e["k"] == "iteration"]
        self.passes = [i for i, e in enumerate(ev) if e["k"] == "pass"]
        self.comp = next((r["event"] for r in rows if r["purpose"] == "fracture" and "event" in r), None)
        if self.comp is None and self.passes:
            before = [i for i in self.its if i < self.passes[0]]
            self.comp = before[-1] + 1 if before else 0
        self.init = next((r["event"] for r in rows if r["purpose"] == "remove" and "event" in r), None)
        if self.init is None and self.its:
            self.init = 0

    def end(self) -> str:
        p, n = self.run.get("passes") or 0, self.run.get("iterations") or 0
        if p:
            return f"the end of the run, after compression pass {p}"
        if n:
            return f"the end of the run, after initialisation iteration {n}"
        return "the end of the run"

    def during(self, i: int) -> str:
        """What golden event *i* is part of."""
        if i >= len(self.ev):
            return f"after the last golden event: {self.end()}"
        e = self.ev[i]
        if self.comp is not None and i >= self.comp:
            if e["k"] == "level":
                return f"compression pass {e['pass']}, the end of level {e['level']}"
            if e["k"] == "pass":
                return f"the end of compression pass {e['pass']}"
            k = bisect.bisect_left(self.passes, i)
            return f"compression pass {self.ev[self.passes[k - 1]]['pass'] + 1 if k else 1}"
        if self.init is None or i < self.init:
            return "settling the start, R11 on the triangles not blocked at first"
        if e["k"] == "iteration":
            return f"the end of initialisation iteration {e['n']}"
        k = bisect.bisect_left(self.its, i)
        return f"initialisation iteration {self.ev[self.its[k - 1]]['n'] + 1 if k else 1}"

    def after(self, step: str) -> str:
        """The moment of a state: a snapshot step (``i0004``, ``p0002``) or ``"final"``."""
        if step == "final":
            return self.end()
        n = int(step[1:])
        if step[0] == "p":
            return f"after compression pass {n}"
        return f"after initialisation iteration {n}" if n else "after settling the start (iteration 0)"


def _vertices(st: State, tid: int | None) -> dict[str, list[str]] | None:
    if tid is None or tid < 0 or tid not in st:
        return None
    p, q, r = st[tid].vertices()
    return {"P": [frac(p[0]), frac(p[1])], "Q": [frac(q[0]), frac(q[1])], "R": [frac(r[0]), frac(r[1])]}


def _differs(key: str) -> str:
    """ "drop differs", "vertices differ": a key of a record and its verb."""
    return f"{key} {'differ' if key in ('vertices', 'children', 'ids', 'cons') else 'differs'}"


def _a(word: str) -> str:
    """*word* with its indefinite article: "a move", "an iteration"."""
    return f"{'an' if word[:1] in 'aeiou' else 'a'} {word}"


def _phase_end(events: Sequence[Mapping[str, object]], i: int) -> int:
    """The index of the next iteration or pass marker after *i* (the end of the settling *i* is part of)."""
    for k in range(i + 1, len(events)):
        if events[k]["k"] in ("iteration", "pass"):
            return k
    return len(events)


_ORDER_RULES = ("R10 appends what a removal or split vacates in ascending id, R11 takes the unstable list first in, "
                "first out, R4 lists child A before B")
_SPLIT_RULES = "R17 splits the fractured triangles in ascending id"
_SETTLE_RULES = "R17 splits every fractured triangle of the pass, and only then does the sample settle, once"


def _event_order_hint(gsel: Sequence[tuple[int, Mapping[str, object]]], j: int, cev: Sequence[Mapping[str, object]]) -> str | None:
    """When golden's *j*-th event and the candidate's are about other triangles, and each handles the other's a
    little later (in golden, before the settling ends), the same events come in another order: say so."""
    gid, cid = gsel[j][1].get("id"), cev[j].get("id")
    if gid is None or cid is None or gid == cid:
        return None
    end = _phase_end([e for _, e in gsel], j)
    later = next((k for k in range(j + 1, end) if gsel[k][1].get("id") == cid), None)
    cl = next((k for k in range(j + 1, min(len(cev), j + 2 * (end - j) + 8)) if cev[k].get("id") == gid), None)
    if later is None or cl is None:
        return None
    splits = (gsel[j][1]["k"] == "split", cev[j].get("k") == "split")
    rules = _SPLIT_RULES if all(splits) else _SETTLE_RULES if any(splits) else _ORDER_RULES
    return (f"the same triangles in another order: golden takes triangle {gid} here and {cid} later (golden event "
            f"{gsel[later][0]}), the candidate {cid} first and {gid} at its entry {cl}; {rules}")


def _draw_order_hint(grows: Sequence[Mapping[str, object]], j: int, cdraws: Sequence[Mapping[str, object]]) -> str | None:
    """:func:`_event_order_hint` for the subjects of two draws of the same purpose (within 64 draws)."""
    g, c = grows[j], cdraws[j]
    gid, cid, purpose = g.get("subject"), c.get("subject"), g.get("purpose")
    if gid is None or cid is None or gid == cid or c.get("purpose", purpose) != purpose:
        return None
    later = next((k for k in range(j + 1, min(len(grows), j + 64))
                  if grows[k].get("purpose") == purpose and grows[k].get("subject") == cid), None)
    cl = next((k for k in range(j + 1, min(len(cdraws), j + 64))
               if cdraws[k].get("purpose", purpose) == purpose and cdraws[k].get("subject") == gid), None)
    if later is None or cl is None:
        return None
    rules = _SPLIT_RULES if purpose == "fracture" else _ORDER_RULES
    return (f"the same triangles in another order: golden draws for triangle {gid} here and for {cid} at draw {later}, "
            f"the candidate for {cid} first and for {gid} at draw {cl}; {rules}")


def _children_order_hint(g: Mapping[str, object], c: Mapping[str, object], width: int) -> str | None:
    """When a split's children are golden's triangles, listed the other way round or with their vertices in another
    order, say so: R4 fixes both orders."""
    def points(v: object) -> list[tuple[Fraction | float, Fraction | float]]:
        xs = [_frac_or_float(x) for x in cast("list[object]", v)]
        return [(xs[n] % width, xs[n + 1]) for n in (0, 2, 4)]  # x modulo W (R3)

    gv, cv = g.get("vertices"), c.get("vertices")
    if not (isinstance(gv, list) and isinstance(cv, list) and len(gv) == len(cv) == 2):
        return None
    (ga, gb), (ca, cb) = map(points, gv), map(points, cv)
    rule = "R4 gives A = (M, P, Q) the next free id, then B = (M, R, P), the right angle M first"
    if set(ga) == set(cb) and set(gb) == set(ca):
        again = "" if (ga, gb) == (cb, ca) else ", and their vertices in another order too"
        return f"the same children in another order: the candidate's first child is golden's B, its second golden's A{again}; {rule}"
    if set(ga) == set(ca) and set(gb) == set(cb):
        return f"the same children, their vertices in another order; {rule}"
    return None


def _compare_events(golden: Golden, cev: list[Event], dev: _Dev) -> Divergence | None:
    if not cev and golden.events:
        # a log of no event names no kind: compared by kind, it would agree with any golden set
        g = golden.events[0]
        return Divergence("events", 0, f"the candidate's event log is empty; golden has {len(golden.events)} events, "
                          f"{_a(g['k'])} first", index=0, triangle=g.get("id"), expected=g, found=None)
    kinds = {e["k"] for e in cev}
    gsel = [(i, e) for i, e in enumerate(golden.events) if e["k"] in kinds]
    for j, (i, g) in enumerate(gsel):
        if j >= len(cev):
            return Divergence("events", i, f"the candidate's event log ends after {j} events; golden has {_a(g['k'])} next",
                              index=j, triangle=g.get("id"), expected=g, found=None)
        c = cev[j]
        diff = _event_diff(g, c, dev)
        if diff is not None:
            key, a, b, decision = diff
            what = (f"{g['k']} of triangle {g.get('id')}: {_differs(key)}" if key != "kind" else
                    f"expected {_a(g['k'])} event, found {_a(c['k'])} event")
            if key != "kind" and "id" not in g:
                gm: Mapping[str, object] = g
                what = f"{g['k']} {gm[EVENT_ALL_KEYS[g['k']][0]]}: {_differs(key)}"
            d = Divergence("events", i, what, index=j, triangle=g.get("id", c.get("id")), expected=g, found=c, decision=decision)
            hint = (_event_order_hint(gsel, j, cev) if key in ("id", "kind") else
                    _children_order_hint(g, c, int(golden.final.data["width"])) if key == "vertices" and g["k"] == "split" else None)
            if hint is not None:
                d.context["order"] = hint
            return d
    if len(cev) > len(gsel):
        i = len(golden.events)
        return Divergence("events", i, f"the candidate logs {len(cev) - len(gsel)} more events than golden", index=len(gsel),
                          triangle=cev[len(gsel)].get("id"), expected=None, found=cev[len(gsel)])
    return None


def _compare_draws(golden: Golden, cdraws: list[Draw]) -> Divergence | None:
    grows = golden.draws.rows
    pcg: object = golden.manifest.get("pcg64")
    scripted = not isinstance(pcg, dict) or pcg.get("state") is None
    for j, g in enumerate(grows):
        if j >= len(cdraws):
            return Divergence("tape", g.get("event", 0), f"the candidate's tape ends after {j} draws", index=j, triangle=None,
                              expected=_draw(g), found=None)
        c: Mapping[str, object] = cdraws[j]
        gm: Mapping[str, object] = g
        for key in DRAW_KEYS_COMPARED + ((LOAD_KEY,) if LOAD_KEY in gm else ()):
            if key in c and c[key] != gm.get(key):
                tri = g["subject"] if g["purpose"] != "remove" else cast("int | None", g.get("outcome"))  # the removed id
                what = f"draw {j} ({g['purpose']}): {key} differs"
                if j == 0 and key == "b":
                    what += ("; the very first draw, so the stream itself differs: this golden set runs on a scripted "
                             "stream (golden.json pcg64 is null), take its draws from tape.jsonl" if scripted else
                             "; the very first draw, so the stream itself differs "
                             "(another seed, or not R14's PCG64 from golden.json's state)")
                elif j == 0 and key == "subject" and g["purpose"] == "remove":
                    what += f"; the first removal is among {c[key]} triangles, golden's among {gm[key]} (another scene?)"
                d = Divergence("tape", g.get("event", 0), what, index=j, triangle=tri, expected=_draw(g), found=_draw(c))
                if key == "subject" and g["purpose"] != "remove":
                    hint = _draw_order_hint(grows, j, cdraws)
                    if hint is not None:
                        d.context["order"] = hint
                return d
    if len(cdraws) > len(grows):
        return Divergence("tape", len(golden.events), f"the candidate draws {len(cdraws) - len(grows)} more numbers than golden",
                          index=len(grows), expected=None, found=_draw(cdraws[len(grows)]))
    return None


def _draw(r: Mapping[str, object]) -> dict[str, object]:
    return {k: r[k] for k in ("i", "b", "purpose", "subject", "outcome", "c", "r", "pf", "s", "f", "load") if k in r}


def _compare_triangles(where: str, event: int, gtris: _Tris, ctris: _Tris, dev: _Dev) -> Divergence | None:
    """First differing triangle (smallest id) of two {id: (r, coords)} maps; x compared modulo W (R3)."""
    first = None
    for tid in sorted(set(gtris) | set(ctris)):
        if tid not in ctris:
            d = Divergence(where, event, f"triangle {tid} is missing from the candidate", triangle=tid, expected=_tri(gtris[tid]),
                           found=None)
        elif tid not in gtris:
            d = Divergence(where, event, f"the candidate has triangle {tid}, golden has not", triangle=tid, expected=None,
                           found=_tri(ctris[tid]))
        else:
            (gr, gc), (cr, cc) = gtris[tid], ctris[tid]
            if gr != cr:
                d = Divergence(where, event, f"triangle {tid}: generation differs", triangle=tid, expected=_tri(gtris[tid]),
                               found=_tri(ctris[tid]))
            elif dev.points(gc, cc):
                continue
            else:
                worst = dev.offset(gc, cc)
                what = f"triangle {tid}: vertices differ"
                if worst == 0:
                    what += f" by a whole period: P.x = {frac(cc[0])} is not normalised to 0 <= P.x < W = {frac(dev.W)} (R3)"
                d = Divergence(where, event, what, triangle=tid, expected=_tri(gtris[tid]), found=_tri(ctris[tid]),
                               decision=False, context={"deviation": worst})
        if first is None:
            first = d
            if dev.tol is None:
                break
    return first


def _compare_books(where: str, event: int, gdata: StateDict, book: Book) -> Divergence | None:
    """The bookkeeping of a state (R5 next id, R9 constraints, R11 unstable list, R14 draws taken), where the candidate gives it."""
    if "next_id" in book and "next_id" in gdata and book["next_id"] != gdata["next_id"]:
        return Divergence(where, event, "next_id differs (R5: a new triangle takes the largest id ever used + 1)",
                          expected=gdata["next_id"], found=book["next_id"])
    if "constraints" in book:
        gcons = {int(k): list(v) for k, v in (gdata.get("constraints") or {}).items()}
        ccons = book["constraints"]
        for tid in sorted(set(gcons) | set(ccons)):
            if gcons.get(tid) != ccons.get(tid):
                what = (f"triangle {tid}: constraints differ (R9)" if tid in gcons and tid in ccons else
                        f"triangle {tid}: constraints recorded {'only by golden' if tid in gcons else 'only by the candidate'} (R9)")
                return Divergence(where, event, what, triangle=tid, expected=gcons.get(tid), found=ccons.get(tid))
    if "unstable" in book and book["unstable"] != list(gdata.get("unstable") or []):
        return Divergence(where, event, "the unstable list differs (R11)", expected=list(gdata.get("unstable") or []),
                          found=book["unstable"])
    grng: Mapping[str, object] = gdata.get("rng") or {}
    crng: Mapping[str, object] = book.get("rng") or {}
    if "drawn" in crng and "drawn" in grng and crng["drawn"] != grng["drawn"]:
        return Divergence(where, event, "the number of draws taken differs (rng.drawn, R14)", expected=grng["drawn"], found=crng["drawn"])
    return None


def _compare_state(where: str, event: int, gtris: _Tris, gdata: StateDict, ctris: _Tris, book: Book,
                  dev: _Dev) -> Divergence | None:
    return _compare_triangles(where, event, gtris, ctris, dev) or _compare_books(where, event, gdata, book)


def _tri(v: tuple[int, Sequence[Fraction]]) -> dict[str, object]:
    r, c = v
    return {"r": r, "P": [frac(c[0]), frac(c[1])], "Q": [frac(c[2]), frac(c[3])], "R": [frac(c[4]), frac(c[5])]}


def _compare_curves(golden: Golden, ccurves: Curves, dev: _Dev, phases: _Phases) -> Divergence | None:
    """Each part of curves.json the candidate gives, whole: row by row, the keys each row gives."""
    g = golden.curves

    def div(ev: int, what: str, during: str, index: int | None = None, expected: object = None, found: object = None,
            decision: bool = True) -> Divergence:
        return Divergence("curves", ev, what, index=index, expected=expected, found=found, decision=decision,
                          context={"during": during})

    if "initialisation" in ccurves:
        grows, crows = g.get("initialisation", []), ccurves["initialisation"]
        for j, row in enumerate(grows):
            ev = max(0, row.get("events", 1) - 1)
            during = phases.after(f"i{row['iteration']}")
            if j >= len(crows):
                return div(ev, f"the candidate's initialisation curve ends after {j} rows; golden has {len(grows)} "
                           "(one per iteration from 0)", during, j, row)
            c: Mapping[str, object] = crows[j]
            rm: Mapping[str, object] = row
            for key in _INIT_KEYS:
                if key not in c:
                    continue
                if key == "void_ratio":
                    if not dev.quantity("void_ratio", row["void_ratio"], c["void_ratio"]):
                        return div(ev, f"initialisation row {j}: void ratio differs", during, j, row, c, decision=False)
                elif c[key] != rm.get(key):
                    return div(ev, f"initialisation row {j}: {key} differs", during, j, row, c)
        if len(crows) > len(grows):
            return div(len(golden.events), f"the candidate's initialisation curve has {len(crows) - len(grows)} more rows than golden",
                       phases.end(), len(grows), None, crows[len(grows)])
    pass_event = {e["pass"]: i for i, e in enumerate(golden.events) if e["k"] == "pass"}
    parts: tuple[tuple[Literal["passes", "compression"], str], ...] = (("passes", "pass"), ("compression", "level"))
    for key, kind in parts:
        if key not in ccurves:
            continue
        lrows, lcrows = g.get(key, []), ccurves[key]
        for j, lrow in enumerate(lrows):
            if kind == "pass":
                ev, during = pass_event.get(lrow["pass"], len(golden.events)), f"the end of compression pass {lrow['pass']}"
            else:
                ev = max(0, lrow.get("events", len(golden.events)) - 1)
                during = f"compression pass {lrow['pass']}, the end of level {lrow['level']}"
            if j >= len(lcrows):
                return div(ev, f"the candidate's {key} curve ends after {j} rows; golden has {len(lrows)}", during, j, lrow)
            diff = _event_diff({**lrow, "k": kind}, {**lcrows[j], "k": kind}, dev)
            if diff is not None:
                k, a, b, decision = diff
                name = f"pass {lrow['pass']}" if kind == "pass" else f"level {lrow['level']}"
                return div(ev, f"{key} row {j} ({name}): {_differs(k)}", during, j, lrow, lcrows[j], decision)
        if len(lcrows) > len(lrows):
            return div(len(golden.events), f"the candidate's {key} curve has {len(lcrows) - len(lrows)} more rows than golden",
                       phases.end(), len(lrows), None, lcrows[len(lrows)])
    if "grading" in ccurves:
        ggr = {int(k): v for k, v in (g.get("grading") or {}).items()}
        if {int(k): v for k, v in ccurves["grading"].items()} != ggr:
            return div(len(golden.events), "final grading (triangles by generation) differs", phases.end(), None,
                       g.get("grading"), ccurves["grading"])
    return None


_ORDER = {"snapshot": 0, "tape": 1, "events": 2, "curves": 3, "final state": 4}


def _near_tie(golden: Golden, event: int) -> NearTie | None:
    """The near-tie draw of the pass that golden event *event* belongs to, or None."""
    for p, begin, end in golden.pass_bounds():
        if begin <= event <= end:
            rows = [r for r in golden.draws.rows if r["purpose"] == "fracture" and r.get("event") == begin]
            if rows and "s" in rows[0]:
                ss = sorted((s, r) for r in rows if (s := r.get("s")) is not None)
                if len(ss) > 1 and abs(ss[1][0] - ss[0][0]) <= NEAR_TIE * abs(ss[0][0]):
                    r = ss[1][1]
                    return {"pass": p, "draw": r["i"], "triangle": r["subject"], "gap": abs(ss[1][0] - ss[0][0]) / abs(ss[0][0])}
                return None
            best: NearTie | None = None
            for r in rows:
                if "pf" in r:
                    gap = abs(r["u"] - r["pf"])
                    if gap < NEAR_TIE and (best is None or gap < best["gap"]):
                        best = {"pass": p, "draw": r["i"], "triangle": r["subject"], "gap": gap}
            return best
    return None


def _same_run(golden: Golden, cand: Candidate) -> None:
    """CandidateMismatch when a candidate state says it is a run of another scene (W, H) or seed (the PCG64 start)."""
    W, H = golden.final.data["width"], golden.final.data["height"]
    pcg: object = golden.manifest.get("pcg64")  # an object, as golden.json's schema has it; a null reads as none
    init = cast("Mapping[str, object]", pcg or {})
    for part, book in sorted(cand.books.items()):
        f = cand.files["final state" if part == "final" else f"snapshot {part}"]
        cw, ch = book.get("width", W), book.get("height", H)
        if (cw, ch) != (W, H):
            raise CandidateMismatch(f"{f}: the candidate's sample is {cw} x {ch} (width x height), the golden set {golden.path}'s "
                                    f"is {W} x {H}: a run of another scene; check it against the golden set of its own scene and seed")
        pc = (book.get("rng") or {}).get("pcg64")
        # golden.json's pcg64 holds decimal strings (or nulls, tested first)
        if pc is not None and init.get("state") is not None and (pc["state"], pc["inc"]) != (int(cast(str, init["state"])),
                                                                                              int(cast(str, init["inc"]))):
            raise CandidateMismatch(f"{f}: the candidate's stream starts from another PCG64 state than {golden.path}/golden.json's "
                                    f"(rng.pcg64): a run of another seed; check it against the golden set of its own scene and seed")


#: a state's bookkeeping keys as :func:`_compare_books` compares them, and where each is in the file
_BOOK_KEYS = (("next_id", "next_id"), ("constraints", "constraints"), ("unstable", "unstable"), ("rng.drawn", "rng"))


def _absent_books(book: Book) -> list[str]:
    return [name for name, key in _BOOK_KEYS if key not in book or (key == "rng" and "drawn" not in book["rng"])]


def _coverage(golden: Golden, cand: Candidate) -> tuple[list[str], list[str]]:
    """(what of the golden set the candidate leaves uncompared, notes on what the checker left out of what it gives).

    Uncompared: the files it does not give, golden's snapshot steps it does
    not give, event kinds it does not log and keys none of its events give,
    draw keys none of its draws give, the bookkeeping its states leave out,
    the parts of curves.json it leaves out.  Notes: keys that are no key of
    their kind (never compared), and what :func:`load_candidate` left unread.
    """
    out: list[str] = []
    notes: list[str] = []
    files = (("events", "events.jsonl", cand.events), ("tape", "tape.jsonl", cand.draws), ("final state", "state.json", cand.final),
             ("curves", "curves.json", cand.curves))
    out += [f"{part} (no {name})" for part, name, given in files if given is None]
    steps = [s for s in sorted(golden.snapshots) if s not in cand.snapshots]
    if steps:
        out.append("snapshots (no snapshots/)" if not cand.snapshots else f"snapshots {', '.join(steps)} (not given)")
    if cand.events is not None:
        gkinds = {e["k"] for e in golden.events}
        ckinds = {e["k"] for e in cand.events}
        missing = [k for k in EVENT_ALL_KEYS if k in gkinds and k not in ckinds]
        if missing:
            out.append(f"events of kind {', '.join(missing)} (the candidate logs none)")
        given: dict[str, set[str]] = {}
        unknown: set[str] = set()
        for e in cand.events:
            known = EVENT_ALL_KEYS[e["k"]]
            for key in e:
                if key in known:
                    given.setdefault(e["k"], set()).add(key)
                elif key != "k":
                    unknown.add(f"{e['k']}.{key}")
        absent = []
        for kind in EVENT_ALL_KEYS:
            if kind in ckinds:
                keys = [k for k in EVENT_ALL_KEYS[kind] if k not in given.get(kind, ())]
                if keys:
                    absent.append(f"{kind} {', '.join(keys)}")
        if absent:
            out.append(f"event keys {'; '.join(absent)} (no candidate event gives them)")
        if unknown:
            notes.append(f"note: keys that are no key of their event kind, not compared: {', '.join(sorted(unknown))}")
        if golden.version == 1 and "vertices" in given.get("split", ()):
            out.append("split vertices (this golden set is of format version 1, whose splits carry none)")
    if cand.draws is not None:
        dgiven = {key for r in cand.draws for key in r}
        fracture = any(r["purpose"] == "fracture" for r in golden.draws.rows)
        loads = any(LOAD_KEY in r for r in golden.draws.rows)
        keys = [k for k in DRAW_KEYS_COMPARED + ((LOAD_KEY,) if loads else ())
                if k not in dgiven and (fracture or k not in ("c", "r"))]
        if keys:
            out.append(f"draw keys {', '.join(keys)} (no candidate draw gives them)")
    if cand.final is not None:
        keys = _absent_books(cand.books.get("final", {}))
        if keys:
            out.append(f"final state {', '.join(keys)} (not in state.json)")
    if cand.snapshots:
        keys = sorted({k for step in cand.snapshots for k in _absent_books(cand.books.get(step, {}))},
                      key=[n for n, _ in _BOOK_KEYS].index)
        if keys:
            out.append(f"snapshot {', '.join(keys)} (not in every snapshot file)")
    if cand.curves is not None:
        g = golden.curves
        parts = [k for k in CURVE_KEYS if k not in cand.curves and g.get(k)]
        if parts:
            out.append(f"curves {', '.join(parts)} (not in curves.json)")
    return out, notes + list(cand.unread)


def compare(golden: Golden, cand: Candidate, tolerance: float | None = None) -> Report:
    """Compare a candidate (:func:`load_candidate`) with a golden set (:func:`triclast.golden.load`).

    Each part the candidate gives is walked against the golden set (see
    the module docstring); the divergences are sorted into run order and
    the first one gets its context.

    Parameters
    ----------
    golden : triclast.golden.Golden
        The golden set.
    cand : Candidate
        The candidate's files.
    tolerance : float or None
        None: exact mode (same decisions, same exact numbers).  A number:
        the decisions must agree, drops, coordinates, void ratios and
        (relative) stresses may differ by up to it.

    Returns
    -------
    Report
        The verdict; its ``exit_code`` is 0 (agree or near-tie) or 1 (diverge).

    Raises
    ------
    CandidateMismatch
        A candidate state is a run of another scene or seed.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     g, cand = _example(Path(d))
    ...     same = load_candidate(g.path)   # the golden set's own files agree with it
    ...     verdicts = compare(g, same).status, compare(g, cand).status
    >>> verdicts
    ('agree', 'diverge')
    """
    _same_run(golden, cand)
    dev = _Dev(tolerance, golden.final.data["width"])
    phases = _Phases(golden)
    found: list[Divergence] = []
    compared: list[str] = []
    if cand.events is not None:
        compared.append("events")
        d = _compare_events(golden, cand.events, dev)
        if d:
            found.append(d)
    if cand.draws is not None:
        compared.append("tape")
        d = _compare_draws(golden, cand.draws)
        if d:
            found.append(d)
    not_compared, notes = _coverage(golden, cand)
    for step in sorted(cand.snapshots):
        snap = golden.snapshots.get(step)
        if snap is None:
            notes.append(f"note: the golden set has no snapshot {step}; not compared")
            continue
        compared.append(f"snapshot {step}")
        d = _compare_state(f"snapshot {step}", snap.event, snap.triangles, snap.data, cand.snapshots[step], cand.books.get(step, {}),
                          dev)
        if d:
            d.context.setdefault("during", phases.after(step))
            found.append(d)
    if cand.final is not None:
        compared.append("final state")
        d = _compare_state("final state", len(golden.events), golden.final.triangles, golden.final.data, cand.final,
                          cand.books.get("final", {}), dev)
        if d:
            d.context.setdefault("during", phases.after("final"))
            found.append(d)
    if cand.curves is not None:
        compared.append("curves")
        d = _compare_curves(golden, cand.curves, dev, phases)
        if d:
            found.append(d)
    # run order: at one golden event E, a snapshot taken after E events comes first, then the draws taken
    # before event E (they hold the decision the event carries out), then event E, then what is measured after it
    found.sort(key=lambda d: (d.event, _ORDER[d.where.split(" ")[0] if d.where.startswith("snapshot") else d.where],
                              d.index or 0))
    rep = Report("agree" if not found else "diverge", compared, found[0] if found else None, found,
                 {k: v for k, v in dev.max.items()}, tolerance, notes=notes, not_compared=not_compared)
    if rep.first is not None:
        _add_context(golden, rep.first, phases)
        _stream_hint(golden, cand, rep.first)
        _order_from_events(rep)
        nt = _near_tie(golden, rep.first.event)
        if nt is not None:
            rep.status = "near-tie"
            rep.near_tie = nt
    return rep


def _order_from_events(rep: Report) -> None:
    """A draw for another triangle than golden's, with no order hint of its own (the candidate's later draws
    follow its own geometry, so golden's triangle need not get one soon): when the candidate's event log parts at
    the same golden event and shows the same triangles in another order, the draw takes that hint."""
    d = rep.first
    if d is None or d.where != "tape" or "order" in d.context or not d.what.endswith("subject differs"):
        return
    ev = next((x for x in rep.divergences if x.where == "events" and x.event == d.event), None)
    if ev is not None and "order" in ev.context:
        d.context["order"] = "in the candidate's event log, " + str(ev.context["order"])


def _stream_hint(golden: Golden, cand: Candidate, d: Divergence) -> None:
    """Say that the seed may differ only when nothing the candidate gives can tell: an event log whose first
    decision taken on a draw already differs, with no tape and no state naming its PCG64 start."""
    rows = golden.draws.rows
    if d.where != "events" or not rows or cand.draws is not None or "hint" in d.context:
        return
    if any((b.get("rng") or {}).get("pcg64") is not None for b in cand.books.values()):
        return  # _same_run found the candidate's PCG64 start to be golden's
    if d.event == rows[0].get("event", -1):
        d.context["hint"] = ("the first decision taken on a draw already differs, and the candidate gives no tape: a run of "
                             "another seed does this too (its tape.jsonl would tell the stream from the engine)")


def _add_context(golden: Golden, d: Divergence, phases: _Phases) -> None:
    ctx = d.context
    ctx.setdefault("during", phases.during(d.event))
    if d.where == "events" or d.where == "tape":
        i = min(d.event, len(golden.events))
        ctx["previous"] = golden.events[max(0, i - 3):i]
        try:
            st = golden.state_at(i)
        except Exception as exc:  # context is best effort; the divergence stands
            ctx["replay_error"] = str(exc)
            return
        tid = d.triangle
        if tid is not None and tid in st:
            ctx["before"] = _vertices(st, tid)
        c = d.found if isinstance(d.found, dict) else {}
        cid = c.get("id") if d.where == "events" else None
        if isinstance(cid, int) and cid not in st and c.get("k") in ("remove", "move", "rest", "split"):
            ctx["hint"] = (f"the candidate's {c['k']} is of triangle {cid}, which does not exist at this point of the golden run"
                           + ("; at the very first event: the candidate's start has other triangles than golden's "
                              "start.json (a run of another scene?)" if d.event == 0 else ""))
        elif d.where == "events" and isinstance(cid, int) and c.get("k") in ("move", "rest"):
            start = _blocked_at_start_hint(golden, d, cid)
            if start is not None:
                ctx["hint"] = start
        elif d.where == "tape" and d.what.endswith("outcome differs"):
            removal = _removal_hint(d, sorted(t.id for t in st))
            if removal is not None:
                ctx["hint"] = removal
        if "hint" not in ctx and d.where == "events":
            again = _smallest_blocker_hint(golden, st, d) or _settled_again_hint(golden, d)
            if again is not None:
                ctx["hint"] = again
        g = d.expected if isinstance(d.expected, dict) else {}
        if g.get("k") == "move":
            ctx["blocker"] = "floor" if g.get("blocker") == -1 else g.get("blocker")
            ctx["blocker_vertices"] = _vertices(st, g.get("blocker"))


def _removal_hint(d: Divergence, ids: Sequence[int]) -> str | None:
    """A removal draw whose candidate removed another triangle: when it is the one of two likely mistakes of R12's
    index, say which (k = floor(u n) in float64, where u n rounds up; the triangle of id k, not the k-th)."""
    g = d.expected if isinstance(d.expected, dict) else {}
    c = d.found if isinstance(d.found, dict) else {}
    b, n, got = g.get("b"), g.get("subject"), c.get("outcome")
    if g.get("purpose") != "remove" or not isinstance(b, int) or not isinstance(got, int) or n != len(ids):
        return None
    k = (b * n) >> 53
    fk = int(b * 2.0**-53 * n)
    if fk != k and fk < n and got == ids[fk]:
        return (f"the candidate removes the triangle at k = {fk}, floor(u n) computed in float64, where u n rounds up; "
                f"R12's k = (b n) >> 53 = {k}, exact, is triangle {ids[k]} (the k-th of the {n} ascending ids)")
    if got == k != ids[k] and k in ids:
        return f"the candidate removes triangle {k}, the id k = {k}; R12 removes the k-th of the {n} ascending ids, triangle {ids[k]}"
    return None


def _smallest_blocker_hint(golden: Golden, st: State, d: Divergence) -> str | None:
    """A constraint or a move's blocker that is another of the triangles stopping the triangle, not the one of
    smallest id: say so, with every triangle that stops it there (R9; a move's blocker is chosen the same way).

    Two ways it shows: the candidate's rest or move names a larger id than golden's, or, just after a removal or a
    split of X, the candidate settles a triangle golden does not, one that X blocks without being its smallest
    blocker (the candidate recorded X, so it vacates it: R10).  *st* is golden's state just before the event.  The
    hint is given only when the candidate's id (or X) is one of the triangles the sweep meets there, so it names the
    cause and nothing else."""
    g = d.expected if isinstance(d.expected, dict) else {}
    c = d.found if isinstance(d.found, dict) else {}
    tid, cid, kind = g.get("id"), c.get("id"), g.get("k")
    if kind in ("move", "rest") and c.get("k") == kind and cid == tid and isinstance(tid, int) and tid in st:
        if kind == "move" and d.what.endswith("blocker differs") and g.get("dir") in ("D", "L", "R"):
            pairs = [("DLR".index(cast(str, g["dir"])), g.get("blocker"), c.get("blocker"))]
        elif kind == "rest" and d.what.endswith("cons differ"):
            gc, cc = g.get("cons"), c.get("cons")
            if not (isinstance(gc, list) and isinstance(cc, list) and len(gc) == len(cc) == 3):
                return None
            pairs = [(k, gc[k], cc[k]) for k in range(3) if gc[k] != cc[k]]
        else:
            return None
        falling = Falling.detached(st)
        said = []
        for k, gb, cb in pairs:
            if not (_is_id(cb) and _is_id(gb)):
                return None  # the floor on either side is another mistake (R7, R9: the floor comes first)
            ids = sorted({b for b, _ in falling.sweep(st[tid], k).blockers})
            if cb not in ids or ids[0] != gb:
                return None
            said.append(f"{'DLR'[k]}: the candidate's {cb}, golden's {gb} (the triangles there: {', '.join(map(str, ids))})")
        what = "as the blocker of this move" if kind == "move" else f"as a constraint of triangle {tid}"
        return (f"the candidate records {what} another of the triangles that stop it, not the smallest id; "
                f"{'; '.join(said)}; {_R9_SMALLEST}")
    prev = golden.events[d.event - 1] if 0 < d.event <= len(golden.events) else {}
    x = prev.get("id")
    if c.get("k") not in ("move", "rest") or cid == tid or not _is_id(cid) or prev.get("k") not in ("remove", "split"):
        return None
    before = golden.state_at(d.event - 1)
    if not _is_id(x) or x not in before or cid not in before or cid in before.dependents.get(x, ()):
        return None
    falling = Falling.detached(before)
    for k in range(3):
        sw = falling.sweep(before[cid], k)
        ids = sorted({b for b, _ in sw.blockers})
        if sw.drop2 == 0 and x in ids and ids[0] != x:
            return (f"the candidate settles triangle {cid} after the {prev['k']} of {x}, which golden's {cid} does not "
                    f"depend on: {x} blocks it in {'DLR'[k]}, but golden's constraint there is {ids[0]} (the triangles "
                    f"there: {', '.join(map(str, ids))}); a candidate that recorded {x} vacates {cid} here (R10); "
                    f"{_R9_SMALLEST}")
    return None


def _settled_again_hint(golden: Golden, d: Divergence) -> str | None:
    """The candidate settles a triangle that already rested in this settling and that golden does not settle again
    before the settling ends: say that a triangle listed twice is settled twice (R10 lists it once)."""
    c = d.found if isinstance(d.found, dict) else {}
    cid = c.get("id")
    if "order" in d.context or c.get("k") not in ("move", "rest") or not _is_id(cid) or d.event > len(golden.events):
        return None
    events = golden.events
    begin = next((k + 1 for k in range(d.event - 1, -1, -1) if events[k]["k"] not in ("move", "rest")), 0)
    end = _phase_end(events, d.event - 1) if d.event else len(events)
    rested = [k for k in range(begin, d.event) if events[k]["k"] == "rest" and events[k].get("id") == cid]
    if not rested or any(events[k].get("id") == cid for k in range(d.event, end)):
        return None
    return (f"the candidate settles triangle {cid} again: it rested at golden event {rested[-1]} of this settling, and "
            f"golden does not settle it again before the settling ends (event {end}): the candidate listed it again where "
            "golden does not; a triangle on the unstable list twice is settled twice (R10 appends a vacated triangle "
            "only when it is not already on the list), and one vacated for a triangle it does not rest on is listed "
            "once too often (R10: only those that recorded it)")


_R9_SMALLEST = ("R9 records the smallest id among the triangles that block it in that direction (a move's blocker: "
                "among those that block it afterwards)")


def _is_id(v: object) -> TypeGuard[int]:
    """A triangle id of a record (not the floor's -1, not a bool)."""
    return isinstance(v, int) and not isinstance(v, bool) and v >= 0


def _settling_end(events: Sequence[Mapping[str, object]]) -> int:
    """The number of events that settle the start (the moves and rests before the first other event)."""
    return next((k for k, e in enumerate(events) if e["k"] not in ("move", "rest")), len(events))


def _blocked_at_start_hint(golden: Golden, d: Divergence, cid: int) -> str | None:
    """When the candidate, still settling its start, logs a move or rest of a triangle of golden's start that golden
    logs no event of while it settles the start (blocked in all three directions at first): say what golden does,
    and what the candidate's event says it did instead."""
    end = _settling_end(golden.events)
    if d.event > end or cid not in golden.start.triangles or d.index is None:
        return None
    if any(e.get("id") == cid for e in golden.events[:end]):
        return None
    head = (f"golden logs no event of triangle {cid} while it settles the start: blocked in all three directions at "
            "first, its constraints are recorded at once, without an event (R11, R12)")
    if isinstance(d.found, dict) and d.found.get("k") == "rest":
        return head + ("; only the triangles not blocked at first go on the unstable list, and the candidate's rest "
                       "says it was listed")
    return head + "; the candidate moves it, so its blocking test finds a way out where golden's finds none (R7, R3)"


# --------------------------------------------------------------- picture
def _poly(c: Sequence[Fraction | float], shift: tuple[float, float] = (0.0, 0.0)) -> npt.NDArray[np.float64]:
    xy = np.array([[float(c[0]), float(c[1])], [float(c[2]), float(c[3])], [float(c[4]), float(c[5])]], dtype=np.float64)
    return xy + np.array(shift, dtype=np.float64)


def _step(ev: Mapping[str, object]) -> tuple[float, float]:
    """(dx, dy) of a move event: its direction times its drop (R6)."""
    from triclast.kernel.sweep import DISPLACEMENT

    # a move event of a log, checked when it was read: dir D, L or R, drop an exact number (or a float)
    dx, dy = DISPLACEMENT["DLR".index(cast(str, ev["dir"]))]
    s = float(Fraction(cast("str | float", ev["drop"])))
    return dx * s, dy * s


def _at_p(c: Sequence[Fraction], p: Sequence[object], near: float, width: int) -> npt.NDArray[np.float64]:
    """The triangle of coordinates *c* translated so that its P is at *p* (a logged position, normalised by R3),
    the copy of the period nearest to x = *near*."""
    px, py = float(_frac_or_float(p[0])), float(_frac_or_float(p[1]))
    dx = px - float(c[0])
    dx -= width * round((dx - near) / width)
    return _poly(c, (dx, py - float(c[1])))


def _children(ev: Mapping[str, object]) -> list[npt.NDArray[np.float64]]:
    """The children a split event gives (its ``vertices``), as polygons; none when it gives none."""
    vs = ev.get("vertices")
    if not isinstance(vs, list):
        return []
    return [_poly([_frac_or_float(x) for x in v]) for v in vs if isinstance(v, list) and len(v) == 6]


#: how each kind of outline of a divergence picture is drawn (matplotlib patch keywords) and named in its caption
_STYLE: dict[str, dict[str, object]] = {
    "gold": {"fc": "gold", "ec": "k"},
    "golden": {"fill": False, "ec": "tab:blue", "lw": 2},
    "candidate": {"fill": False, "ec": "tab:red", "lw": 2, "ls": "--"},
    "candidate-thin": {"fill": False, "ec": "tab:red", "lw": 1.2, "ls": "--"},
}


@dataclass
class Overlay:
    """Overlay(state, highlight, outlines, caption, title, center=None, leg=1.0)

    What the picture of a divergence draws (:func:`overlay`): the golden
    *state* in grey with ids, the ids in *highlight* filled red, then each
    outline ``(style, 3 x 2 vertices, legend label or None)`` with a style of
    ``_STYLE`` (``"gold"``: the triangle before, ``"golden"``: golden's
    result, blue; ``"candidate"``: the candidate's own, red dashed).  The
    caption lists only what is drawn.

    Parameters
    ----------
    state : triclast.state.State
        The golden state drawn in grey.
    highlight : set of int
        Ids filled red (the blocker of golden's move).
    outlines : list of (str, numpy.ndarray, str or None)
        The outlines drawn over it: style, 3 x 2 vertices, legend label.
    caption : str
        What is drawn, in words.
    title : str
        The divergence, in words.
    center : numpy.ndarray or None
        The point the picture centres on; None: the whole sample.
    leg : float
        The leg of the triangle concerned (the window's scale).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     g, cand = _example(Path(d))
    ...     ov = overlay(g, cand, compare(g, cand))
    >>> [style for style, _, _ in ov.outlines], ov.leg
    (['gold', 'golden', 'candidate'], 1.0)
    """

    state: State
    highlight: set[int]
    outlines: list[tuple[str, npt.NDArray[np.float64], str | None]]
    caption: str
    title: str
    center: npt.NDArray[np.float64] | None = None
    leg: float = 1.0


def overlay(golden: Golden, cand: Candidate, report: Report) -> Overlay | None:
    """What :func:`picture` draws for the first divergence of *report* (None when there is none).

    Events: the golden state just before the event, the triangle (gold),
    where golden's event puts it (blue: the move, or a split's children)
    and where the candidate's puts it (red, dashed), drawn from the
    candidate's own logged position (a move's ``p``, a split's
    ``vertices``; a move without ``p`` is drawn from golden's position
    moved by the candidate's direction and drop, and its label says so),
    the blocker of golden's move (filled red).  States: golden's
    triangles grey, golden's differing triangle blue, the candidate's
    triangles red, dashed.  Curves: the golden sample when the differing
    number was measured.

    Parameters
    ----------
    golden : triclast.golden.Golden
        The golden set.
    cand : Candidate
        The candidate compared with it.
    report : Report
        :func:`compare`'s report of the two.

    Returns
    -------
    Overlay or None
        What to draw; None when the report has no divergence.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     g, cand = _example(Path(d))
    ...     ov = overlay(g, cand, compare(g, cand))
    ...     agree = overlay(g, cand, compare(g, load_candidate(g.path)))
    >>> ov.caption.split("; ")[:2], agree
    (['grey: golden state just before the event, with ids', 'gold: triangle 10 before the event'], None)
    """
    d = report.first
    if d is None:
        return None
    W = golden.final.data["width"]
    drawn: list[str] = []
    outlines: list[tuple[str, npt.NDArray[np.float64], str | None]] = []
    center: npt.NDArray[np.float64] | None = None
    leg = 1.0
    hl: set[int] = set()
    if d.where in ("events", "tape"):
        st = golden.state_at(min(d.event, len(golden.events)))
        g = d.expected if isinstance(d.expected, dict) else {}
        c = d.found if isinstance(d.found, dict) else {}
        blocker = g.get("blocker") if g.get("k") == "move" else None
        drawn.append("grey: golden state just before the event, with ids")
        if isinstance(blocker, int) and blocker in st:
            hl = {blocker}
            drawn.append(f"filled red: triangle {blocker}, which ends golden's move")
        tid = d.triangle
        if tid is not None and tid in st:
            t = st[tid]
            tc = [Fraction(v, st.one) for v in t.c]
            rests = " (the candidate rests it here)" if c.get("k") == "rest" and c.get("id") == tid else ""
            outlines.append(("gold", _poly(tc), f"triangle {tid} before{rests}"))
            drawn.append(f"gold: triangle {tid} before the event")
            gdx = 0.0
            if g.get("k") == "move" and g.get("id") == tid:
                gdx = _step(g)[0]
                outlines.append(("golden", _poly(tc, _step(g)), f"golden: {g['dir']} by {g['drop']}"))
                drawn.append("blue: where golden's move puts it")
            elif g.get("k") == "split" and g.get("id") == tid and _children(g):
                outlines += [("golden", kid, "golden's children A, B" if k == 0 else None) for k, kid in enumerate(_children(g))]
                drawn.append("blue: golden's children")
            if c.get("k") == "move" and c.get("id") == tid and "dir" in c:
                if isinstance(c.get("p"), list) and len(c["p"]) == 2:
                    outlines.append(("candidate", _at_p(tc, c["p"], gdx, W),
                                     f"candidate: {c['dir']} by {_show(c.get('drop', '?'))}, at its logged P = "
                                     f"({_show(c['p'][0])}, {_show(c['p'][1])})"))
                    drawn.append("red dashed: where the candidate's move puts it (its logged p)")
                elif "drop" in c:
                    outlines.append(("candidate", _poly(tc, _step(c)),
                                     f"candidate: {c['dir']} by {_show(c['drop'])} from golden's position (its log gives no p)"))
                    drawn.append("red dashed: the candidate's move, from golden's position (its log gives no p)")
            elif c.get("k") == "split" and c.get("id") == tid and _children(c):
                outlines += [("candidate", kid, "the candidate's children A, B" if k == 0 else None) for k, kid in enumerate(_children(c))]
                drawn.append("red dashed: the candidate's children")
            center = _poly(tc).mean(axis=0)
            leg = 2.0 ** (-t.r / 2)
        title = f"{d.where}: {d.what}\n(golden event {d.event}, {d.context.get('during', '')})"
    elif d.where == "curves":
        # a measured number differs: the golden sample at that moment, for orientation
        st = golden.state_at(min(d.event + 1, len(golden.events)))
        drawn.append("grey: golden state when the number was measured, with ids (a curve gives no positions)")
        title = f"{d.where}: {d.what}\n(golden event {d.event}, {d.context.get('during', '')})"
    else:
        step = d.where.split(" ", 1)[1] if d.where.startswith("snapshot") else None
        snap = golden.snapshots[step] if step else golden.final
        ctris = cand.snapshots[step] if step else cand.final
        assert ctris is not None  # the candidate gave the state that differs
        st = snap.state()
        drawn.append("grey: golden state, with ids")
        gsrc = snap.triangles.get(d.triangle) if d.triangle is not None else None
        if gsrc is not None:
            outlines.append(("golden", _poly(gsrc[1]), f"golden: triangle {d.triangle}"))
            drawn.append(f"blue: golden's triangle {d.triangle}")
        for tid2, (_r, cc) in ctris.items():
            mine = tid2 == d.triangle
            outlines.append(("candidate" if mine else "candidate-thin", _poly(cc), f"candidate: triangle {tid2}" if mine else None))
        if ctris:
            drawn.append("red dashed: the candidate's triangles" + (f" (thick: triangle {d.triangle})" if d.triangle in ctris else ""))
        src = (ctris.get(d.triangle) or snap.triangles.get(d.triangle)) if d.triangle is not None else None
        if src is not None:
            center = _poly(src[1]).mean(axis=0)
            leg = 2.0 ** (-src[0] / 2)
        title = f"{d.where}: {d.what}"
    drawn.append("dashed grey frame: the sample [0, W] x [0, H]")
    return Overlay(st, hl, outlines, "; ".join(drawn), title, center, leg)


def picture(golden: Golden, cand: Candidate, report: Report, path: str | Path, radius: float | None = None) -> Path | None:
    """Draw the neighbourhood of the first divergence, golden and candidate overlaid; returns the path.

    What is drawn is :func:`overlay`'s, the caption too (it names only what
    is drawn).  *radius* (half the window) defaults to six legs of the
    triangle, at least 1.

    Parameters
    ----------
    golden : triclast.golden.Golden
        The golden set.
    cand : Candidate
        The candidate compared with it.
    report : Report
        :func:`compare`'s report of the two.
    path : str or pathlib.Path
        The picture file (PNG or SVG by suffix).
    radius : float or None
        Half the window's side, d0; None: six legs of the triangle concerned, at least 1.

    Returns
    -------
    pathlib.Path or None
        The file written; None (nothing written) when the report has no divergence.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     g, cand = _example(Path(d))
    ...     out = picture(g, cand, compare(g, cand), Path(d) / "divergence.png")
    ...     out.name, out.stat().st_size > 0
    ('divergence.png', True)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    from triclast import plot

    ov = overlay(golden, cand, report)
    if ov is None:
        return None
    fig, ax = plt.subplots(figsize=(7, 7))
    plot.draw_sample(ov.state, ax=ax, color_by=None, labels=True, highlight=ov.highlight)
    for style, xy, label in ov.outlines:
        kw = dict(_STYLE[style])
        ax.add_patch(Polygon(xy, closed=True, label=label, **kw))
    if any(style == "candidate-thin" for style, _, _ in ov.outlines):
        ax.plot([], [], color="tab:red", ls="--", lw=1.2, label="candidate's triangles")
    if ov.center is not None:
        if radius is None:
            radius = max(1.0, 6 * ov.leg)
        ax.set_xlim(ov.center[0] - radius, ov.center[0] + radius)
        ax.set_ylim(max(-0.2, ov.center[1] - radius), ov.center[1] + radius)
    for txt in ax.texts:
        txt.set_clip_on(True)
    ax.set_title(ov.title, fontsize=8)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="upper right")
    ax.set_xlabel("x (d0, the side of an initial square)")
    ax.set_ylabel("y (d0)")
    saved: Path = plot.save(ax, path, caption=ov.caption)
    return saved
