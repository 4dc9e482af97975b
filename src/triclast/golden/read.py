"""Reading a golden set: the manifest, the tape as numpy columns, the events, snapshots as exact states."""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import cast

import numpy as np
import numpy.typing as npt

from triclast.contract import CONTRACT_VERSION
from triclast.errors import StateFormatError, TriclastError
from triclast.golden.format import (
    GOLDEN_FORMAT,
    GOLDEN_VERSIONS,
    Curves,
    Draw,
    Event,
    Manifest,
    RunSummary,
    check_draws,
    check_events,
    read_jsonl,
    sha256_text,
    triangles_of,
)
from triclast.golden.replay import Replayer
from triclast.io import StateDict, parse_json, read_text, state_from_dict
from triclast.rng import ReplayStream, Stream
from triclast.scene import Scene
from triclast.state import State

__all__ = ["Golden", "Draws", "Snapshot", "load"]


def _example(folder: Path) -> Golden:
    """The examples' golden set (3 x 3, 5 iterations, seed 1, no fracture), written into *folder* and read back."""
    from triclast.golden.record import generate

    generate(Scene(nx=3, ny=3, iterations=5, seed=1, fracture=False), folder / "golden")
    return load(folder / "golden")


class Draws:
    """The draw tape as numpy columns (one entry per draw, in contract order).

    Attributes
    ----------
    index : int64 array
    b : uint64 array
        The 53-bit integers; ``u = b * 2**-53`` exactly.
    u : float64 array
    purpose : str array ("remove", "diagonal", "fracture")
    subject : int64 array
        n (triangles present) for a removal, else the triangle's id; -1 when none.
    event : int64 array
        Events logged before the draw (the draw belongs to event ``event``).
    outcome : object array
        Removed id, "L"/"R"/None, or True/False.
    rows : list of dict
        The entries as read (including ``c``, ``r``, ``pf`` or ``s`` for fracture draws).

    Parameters
    ----------
    rows : list of Draw
        The tape's rows, checked (:func:`triclast.golden.format.check_draws`), each with ``i``, ``b`` and ``purpose``.

    Examples
    --------
    >>> tape = Draws([{"i": 0, "b": 2**52, "purpose": "remove", "subject": 9, "outcome": 4, "event": 0},
    ...               {"i": 1, "b": 3 * 2**51, "purpose": "diagonal", "subject": 7, "outcome": "L", "event": 2}])
    >>> len(tape), tape.u.tolist(), tape.purpose.tolist(), tape.outcome.tolist()
    (2, [0.5, 0.75], ['remove', 'diagonal'], [4, 'L'])
    """

    def __init__(self, rows: list[Draw]) -> None:
        self.rows = rows
        self.index = np.array([r["i"] for r in rows], dtype=np.int64)
        self.b = np.array([r["b"] for r in rows], dtype=np.uint64)
        self.u = self.b.astype(np.float64) * 2.0**-53
        self.purpose = np.array([r["purpose"] for r in rows], dtype=str)
        self.subject = np.array([-1 if r.get("subject") is None else r["subject"] for r in rows], dtype=np.int64)
        self.event = np.array([r.get("event", -1) for r in rows], dtype=np.int64)
        self.outcome = np.array([r.get("outcome") for r in rows] + [None], dtype=object)[:-1]

    def __len__(self) -> int:
        return len(self.rows)

    def bits(self) -> list[int]:
        """The b values as Python ints (for :class:`triclast.rng.ReplayStream`).

        Returns
        -------
        list of int
            Each draw's 53-bit integer, in tape order.

        Examples
        --------
        >>> Draws([{"i": 0, "b": 2**53 - 1, "purpose": "remove"}]).bits() == [2**53 - 1]
        True
        """
        return [r["b"] for r in self.rows]


@dataclass
class Snapshot:
    """Snapshot(step, data, event=-1, draws=-1, triangles={})

    One state of a golden set: exact triangles plus numpy views.

    ``triangles`` maps id -> (r, (Px, Py, Qx, Qy, Rx, Ry)) with exact
    Fractions; ``ids``, ``r`` and ``coords`` (float64, n x 6) are numpy
    arrays in ascending id order (``coords`` rounds only when
    ``float64_exact`` is False).

    Parameters
    ----------
    step : str
        The snapshot step (``i0004``, ``p0002``), or ``"final"``, ``"start"``.
    data : StateDict
        The state file's object as read (state format v1).
    event : int
        Events logged before it (-1: not known).
    draws : int
        Draws taken before it (-1: not known).
    triangles : dict of int to (int, tuple of fractions.Fraction)
        Its triangles, exact, in ascending id.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     snap = _example(Path(d)).snapshots["i0004"]
    >>> snap.event, snap.draws, snap.coords.shape == (len(snap.ids), 6), snap.float64_exact
    (12, 4, True, True)
    """

    step: str
    data: StateDict
    event: int = -1
    draws: int = -1
    triangles: dict[int, tuple[int, tuple[Fraction, ...]]] = field(default_factory=dict)

    @property
    def ids(self) -> npt.NDArray[np.int64]:
        """The ids, ascending (int64)."""
        return np.array(list(self.triangles), dtype=np.int64)

    @property
    def r(self) -> npt.NDArray[np.int64]:
        """The generations (R1), in the order of :attr:`ids` (int64)."""
        return np.array([v[0] for v in self.triangles.values()], dtype=np.int64)

    @property
    def coords(self) -> npt.NDArray[np.float64]:
        """The vertices ``Px, Py, Qx, Qy, Rx, Ry`` as float64, one row a triangle in the order of :attr:`ids`."""
        return np.array([[float(x) for x in v[1]] for v in self.triangles.values()], dtype=np.float64).reshape(-1, 6)

    @property
    def float64_exact(self) -> bool:
        """Whether every coordinate is a float64 exactly (then :attr:`coords` does not round)."""
        return all(float(x) == x for v in self.triangles.values() for x in v[1])

    @property
    def sha256(self) -> str | None:
        """The state's canonical hash (R20) as its file gives it, or None."""
        return self.data.get("sha256")

    def state(self) -> State:
        """The snapshot as a validated :class:`~triclast.state.State`.

        Returns
        -------
        triclast.state.State
            Its triangles and bookkeeping, checked as a packing (:func:`triclast.io.state_from_dict`).

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     g = _example(Path(d))
        >>> len(g.final.state()) == len(g.final.triangles) == g.run["triangles"]
        True
        """
        return state_from_dict(self.data, where=f"snapshot {self.step}")


@dataclass
class Golden:
    """A golden set read by :func:`load` (plain Python and numpy objects).

    Attributes
    ----------
    path : Path
    manifest : dict
        golden.json as read.
    scene : Scene
    seed : int
    pcg64 : dict
        ``{"state": int, "inc": int}``, the bit generator's initial state.
    draws : Draws
    events : list of dict
        The event log (see :doc:`/formats` for each kind).
    snapshots : dict step -> Snapshot
    final : Snapshot
        The final state (``state.json``).
    start : Snapshot
        The state before the first event (``start.json``).
    curves : dict

    Parameters
    ----------
    path : pathlib.Path
        The set's folder.
    manifest : Manifest
        golden.json as read.
    scene : triclast.scene.Scene
        The scene recorded.
    draws : Draws
        The tape.
    events : list of Event
        The event log.
    snapshots : dict of str to Snapshot
        The snapshots by step.
    final : Snapshot
        ``state.json``.
    start : Snapshot
        ``start.json``.
    curves : Curves
        ``curves.json``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     g = _example(Path(d))
    >>> g.seed, g.version, len(g.events) == g.run["events"], g.final.sha256 == g.run["sha256"]
    (1, 2, True, True)
    """

    path: Path
    manifest: Manifest
    scene: Scene
    draws: Draws
    events: list[Event]
    snapshots: dict[str, Snapshot]
    final: Snapshot
    start: Snapshot
    curves: Curves

    @property
    def seed(self) -> int:
        """The scene's seed (R14)."""
        return self.manifest["seed"]

    @property
    def pcg64(self) -> dict[str, int]:
        """``{"state": int, "inc": int}``, the bit generator's initial state (TypeError for a scripted stream's set)."""
        p = self.manifest["pcg64"]
        # null (a set recorded on a scripted stream) raises TypeError here, as it always did
        return {"state": int(cast(str, p["state"])), "inc": int(cast(str, p["inc"]))}

    @property
    def run(self) -> RunSummary:
        """golden.json's ``run``: iterations, passes, draws, events, triangles, the final hash."""
        return self.manifest["run"]

    @property
    def version(self) -> int:
        """The set's format version (1: its splits carry no vertices)."""
        return self.manifest["version"]

    @property
    def versions(self) -> dict[str, str | int | None]:
        """The versions of triclast and its libraries that recorded the set (golden.json's ``versions``)."""
        return self.manifest["versions"]

    def stream(self) -> Stream:
        """A :class:`triclast.rng.Stream` at the run's first draw.

        Returns
        -------
        triclast.rng.Stream
            R14's PCG64 stream from the manifest's initial state.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     g = _example(Path(d))
        >>> g.stream().bits("remove", None) == int(g.draws.b[0])
        True
        """
        return Stream(state=self.pcg64)

    def replay_stream(self, tape: bool = True) -> ReplayStream:
        """A :class:`triclast.rng.ReplayStream` that hands out the tape's draws in order.

        Parameters
        ----------
        tape : bool
            Record the draws as they are handed out (the stream's own tape).

        Returns
        -------
        triclast.rng.ReplayStream
            The stream of the tape's ``b`` values.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     g = _example(Path(d))
        >>> g.replay_stream().bits("remove", None) == int(g.draws.b[0])
        True
        """
        return ReplayStream(self.draws.bits(), tape=tape)

    def replayer(self) -> Replayer:
        """A :class:`Replayer` at the start of the run (apply events to walk it forward).

        Returns
        -------
        triclast.golden.replay.Replayer
            A replayer of ``start.json``'s state, at event 0.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     g = _example(Path(d))
        >>> from triclast.io import state_hash
        >>> state_hash(g.replayer().run(g.events).state) == g.run["sha256"]
        True
        """
        return Replayer(self.start.state(), self.scene.pattern)

    def state_at(self, event: int) -> State:
        """The exact State just before event *event*, replayed from the latest snapshot at or before it.

        Its triangles are those of a replay from the start; its constraints
        include those recorded at the start of the run, which a snapshot
        holds and no event shows.

        Parameters
        ----------
        event : int
            An event index, 0 to ``len(events)`` (the final state).

        Returns
        -------
        triclast.state.State
            The state after events ``0 .. event - 1``.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     g = _example(Path(d))
        >>> from triclast.io import state_hash
        >>> state_hash(g.state_at(len(g.events))) == g.run["sha256"]
        True
        >>> g.events[0], len(g.state_at(0)) - len(g.state_at(1))   # the first event removes a triangle
        ({'k': 'remove', 'id': 9}, 1)
        """
        snaps = [s for s in self.snapshots.values() if 0 <= s.event <= event]
        if not snaps:
            return self.replayer().run(self.events, event).state
        snap = max(snaps, key=lambda s: s.event)
        # the set's own snapshot, its hash checked when the set was read: no packing test again
        rp = Replayer(state_from_dict(snap.data, where=f"snapshot {snap.step}", validate=False), self.scene.pattern)
        rp.index = snap.event
        return rp.run(self.events, event).state

    def pass_bounds(self) -> list[tuple[int, int, int]]:
        """[(pass number, first event index, pass event index)] of the compression passes.

        A pass begins where its fracture draws are taken (their ``event``),
        so the first pass of a run without iterations does not take in the
        settling of a hand-made start.

        Returns
        -------
        list of (int, int, int)
            One entry a compression pass (R17), in order; empty for a run without compression.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     g = _example(Path(d))
        >>> g.pass_bounds()
        []
        """
        starts = sorted({r["event"] for r in self.draws.rows if r["purpose"] == "fracture" and "event" in r})
        out: list[tuple[int, int, int]] = []
        begin = None
        for i, ev in enumerate(self.events):
            if ev["k"] in ("iteration", "level"):
                begin = i + 1
            elif ev["k"] == "pass":
                b = begin if begin is not None else 0
                k = bisect.bisect_left(starts, b)
                if k < len(starts) and starts[k] <= i:
                    b = starts[k]
                out.append((ev["pass"], b, i))
                begin = i + 1
        return out


def load(path: str | Path, verify: bool = True) -> Golden:
    """Read a golden set folder (see the module docstring); StateFormatError on anything wrong.

    Parameters
    ----------
    path : str or pathlib.Path
        The set's folder (holding golden.json).
    verify : bool
        Check the SHA-256 of every file against the manifest (a truncated
        or edited file is named).

    Returns
    -------
    Golden
        The set, every file read and checked.

    Raises
    ------
    triclast.errors.StateFormatError
        The folder, a file or a key is missing, the format, version or
        contract is not this triclast's, a file's hash differs, or the run's
        counts do not match the files.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     g = _example(Path(d))
    ...     _ = (Path(d) / "golden" / "tape.jsonl").write_text("")
    ...     load(Path(d) / "golden")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: .../tape.jsonl: SHA-256 differs from the manifest (file truncated or edited)
    >>> g.scene.nx, len(g.draws)
    (3, 8)
    """
    path = Path(path)
    if not path.exists():
        raise StateFormatError(f"{path}: no such golden set folder")
    if not path.is_dir():
        raise StateFormatError(f"{path}: is a file, not a golden set folder (one holding golden.json)")
    mpath = path / "golden.json"
    man = parse_json(read_text(mpath, missing="missing manifest golden.json"), mpath)
    if not isinstance(man, dict):
        raise StateFormatError(f"{mpath}: not a JSON object")
    if man.get("format") != GOLDEN_FORMAT:
        raise StateFormatError(f"{mpath}: not a golden set (format {man.get('format')!r}, expected {GOLDEN_FORMAT!r})")
    if man.get("version") not in GOLDEN_VERSIONS:
        raise StateFormatError(f"{mpath}: golden format version {man.get('version')!r} is not supported "
                               f"(this triclast reads versions {', '.join(map(str, GOLDEN_VERSIONS))})")
    if man.get("contract") != CONTRACT_VERSION:
        raise StateFormatError(f"{mpath}: written for model contract {man.get('contract')!r}, "
                               f"this triclast implements contract {CONTRACT_VERSION}")
    for key in ("scene", "seed", "pcg64", "run", "snapshots", "files"):
        if key not in man:
            raise StateFormatError(f"{mpath}: missing key {key!r}")
    texts: dict[str, str] = {}
    for rel, want in man["files"].items():
        p = path / rel
        texts[rel] = read_text(p, missing=f"missing file listed in {mpath.name}")
        if verify and sha256_text(texts[rel]) != want:
            raise StateFormatError(f"{p}: SHA-256 differs from the manifest (file truncated or edited)")
    for rel in ("tape.jsonl", "events.jsonl", "curves.json", "state.json", "start.json"):
        if rel not in texts:
            raise StateFormatError(f"{mpath}: 'files' does not list {rel}")
    try:
        scene = Scene.from_dict(man["scene"])
    except TriclastError as exc:
        raise StateFormatError(f"{mpath}: bad scene ({exc})") from None
    draws = Draws(check_draws(read_jsonl(path / "tape.jsonl", texts["tape.jsonl"]), path / "tape.jsonl"))
    events = check_events(read_jsonl(path / "events.jsonl", texts["events.jsonl"]), path / "events.jsonl",
                          version=man["version"])
    curves = parse_json(texts["curves.json"], path / "curves.json")

    def snap(rel: str, step: str, event: int = -1, draws: int = -1) -> Snapshot:
        d = parse_json(texts[rel], path / rel)
        if not isinstance(d, dict):
            raise StateFormatError(f"{path / rel}: not a JSON object")
        # a state file of the set (its hash is the manifest's): triangles_of checks its rows
        return Snapshot(step, cast(StateDict, d), event, draws, triangles_of(d, str(path / rel)))

    snaps: dict[str, Snapshot] = {}
    for s in man["snapshots"]:
        snaps[s["step"]] = snap(s["file"], s["step"], s["event"], s["draws"])
    run = man["run"]
    final = snap("state.json", "final", run.get("events", len(events)), run.get("draws", len(draws)))
    start = snap("start.json", "start", 0, 0)
    if len(draws) != run.get("draws") or len(events) != run.get("events"):
        raise StateFormatError(f"{mpath}: run says {run.get('draws')} draws and {run.get('events')} events, "
                               f"the files hold {len(draws)} and {len(events)}")
    # the manifest holds the keys checked above, as golden.json's format has them; curves.json is what the
    # manifest's hash says (as recorded)
    return Golden(path, cast(Manifest, man), scene, draws, events, snaps, final, start, cast(Curves, curves))
