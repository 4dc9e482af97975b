"""What the viewer shows: one run as its start, its event log and its draws.

A :class:`RunData` is built from a golden set (:func:`triclast.golden.load`),
from a run folder holding ``start.json`` and ``events.jsonl`` (and
optionally ``tape.jsonl``, ``scene.json``, ``state.json``), from a
candidate folder checked against a golden set, or from a
:class:`triclast.Simulation` that kept its event log.  Nothing here
replays anything: the page does, in exact arithmetic.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from triclast.errors import SceneError, StateFormatError
from triclast.golden.check import hash_triangles
from triclast.golden.format import CANDIDATE_EVENT_KEYS, read_jsonl
from triclast.golden.format import REPLAY_EVENT_KEYS as EVENT_KEYS_GOLDEN
from triclast.golden.read import Golden
from triclast.io import read_json
from triclast.simulation import Simulation

__all__ = ["RunData", "from_golden", "from_folder", "from_candidate", "from_simulation", "source"]

# the type aliases below are not in __all__: autodoc cannot document a generic alias, and the signatures show them spelled out

#: a JSON object as a file holds it (an event, a tape row, a state file): its values are whatever the JSON
#: says (``json.loads`` types them Any), checked where they are used (:func:`check_events`)
JSONObject = Mapping[str, Any]

#: a triangle of a start: (r, (Px, Py, Qx, Qy, Rx, Ry)) as exact Fractions
StartTriangle = tuple[int, tuple[Fraction, ...]]

#: event kinds and the keys the page needs to replay them: a change of the triangles needs every key a
#: golden set's event always has, in every version (golden.format.REPLAY_EVENT_KEYS), a marker only the key that names it
EVENT_KEYS = {kind: (EVENT_KEYS_GOLDEN[kind] if kind in ("remove", "move", "rest", "add", "split") else keys)
              for kind, keys in CANDIDATE_EVENT_KEYS.items()}


@dataclass
class RunData:
    """One run as the page needs it.

    Parameters
    ----------
    label : str
        "golden", "run", "candidate" or "simulation" (the panel's title).
    name : str
        The run's name (a folder's name; may be empty).
    width, height : int
        W and H.
    pattern : str
        The split pattern of rows added by replenishment (R5, R12).
    start : dict
        id -> (r, (Px, Py, Qx, Qy, Rx, Ry)) exact Fractions: the state before the first event.
    events : list of dict
        The event log (:doc:`/formats`).
    draws : list of dict or None
        Tape rows with at least ``b``, ``purpose``, ``subject``, ``outcome``, ``event``.
    checks : list of (event, label, sha256)
        Canonical hashes (R20) of recorded states: the page compares its replay with them.
    constraints : dict
        id -> [D, L, R] recorded at the start (may be empty).
    path : str or None
        The folder it was read from.
    notes : list of str
        What the page says of the run as it opens (a missing start, a missing tape).
    claims_checked : bool
        The log's own claims (a move's ``p``, a split's ``vertices``) were
        checked when it was written (a golden set: by the exact replay that
        wrote it; a simulation: the engine made them).  Otherwise (a
        candidate, a run folder of any engine) the page checks each event
        against what its drop or its parent gives.

    Examples
    --------
    >>> rd = RunData("run", "tiny", 2, 1, "/", {0: (0, (Fraction(1), 0, 1, 1, 0, 0))}, [{"k": "remove", "id": 0}])
    >>> rd.draws, rd.checks, rd.claims_checked
    (None, [], False)
    """

    label: str
    name: str
    width: int
    height: int
    pattern: str
    start: dict[int, StartTriangle]
    events: Sequence[JSONObject]
    draws: Sequence[JSONObject] | None = None
    checks: Sequence[tuple[int, str, str | None]] = field(default_factory=list)
    constraints: dict[int, list[int]] = field(default_factory=dict)
    path: str | None = None
    notes: list[str] = field(default_factory=list)
    claims_checked: bool = False


# ------------------------------------------------------------------ helpers
def _fraction(v: Fraction | int | float | str | None, where: str) -> Fraction:
    if isinstance(v, bool) or v is None:
        raise StateFormatError(f"{where}: {v!r} is not a number")
    if isinstance(v, float):
        return Fraction(v)  # a double is a dyadic rational: exact
    try:
        return Fraction(v)
    except (TypeError, ValueError, ZeroDivisionError):
        raise StateFormatError(f"{where}: {v!r} is not an exact number 'num/den'") from None


def _dyadic(v: Fraction | int | float | str | None, where: str) -> Fraction:
    f = _fraction(v, where)
    d = f.denominator
    if d & (d - 1):
        raise StateFormatError(f"{where}: {v!r} is not a dyadic rational (its denominator is not a power of two)")
    return f


def _read_json(path: Path, what: str) -> Any:
    return read_json(path, missing=f"missing {what}")


def check_events(events: Sequence[JSONObject], where: str | Path) -> Sequence[JSONObject]:
    """Every event has a kind the page knows and the keys it needs; drops are dyadic.

    Parameters
    ----------
    events : sequence of JSONObject
        The event log as read.
    where : str or pathlib.Path
        The file, for the messages.

    Returns
    -------
    sequence of JSONObject
        *events* itself.

    Raises
    ------
    triclast.errors.StateFormatError
        Naming the event: an unknown kind, a missing key, a direction other
        than D, L, R, a drop that is no dyadic rational.

    Examples
    --------
    >>> check_events([{"k": "move", "id": 0, "dir": "D", "drop": "1/2"}], "events.jsonl")
    [{'k': 'move', 'id': 0, 'dir': 'D', 'drop': '1/2'}]
    >>> check_events([{"k": "move", "id": 0, "dir": "D", "drop": "1/3"}], "events.jsonl")
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: events.jsonl: event 0 drop: '1/3' is not a dyadic rational (its denominator is not a power of two)
    """
    for n, ev in enumerate(events):
        kind = ev.get("k")
        if kind not in EVENT_KEYS:
            raise StateFormatError(f"{where}: event {n} has unknown kind {kind!r} (known: {', '.join(EVENT_KEYS)})")
        for key in EVENT_KEYS[kind]:
            if key not in ev:
                raise StateFormatError(f"{where}: event {n} ({kind}) is missing key {key!r}")
        if kind == "move":
            if ev["dir"] not in ("D", "L", "R"):
                raise StateFormatError(f"{where}: event {n}: direction {ev['dir']!r} is not D, L or R")
            _dyadic(ev["drop"], f"{where}: event {n} drop")
    return events


def _tris_of_state_dict(d: JSONObject, where: str, validate: bool = True
                        ) -> tuple[int, int, dict[int, StartTriangle], dict[int, list[int]]]:
    """(W, H, {id: (r, 6 Fractions)}, constraints) of a state-format dict."""
    from triclast.io import state_from_dict

    st = state_from_dict(d, where=where, validate=validate)
    tris = {t.id: (t.r, tuple(x for p in t.vertices() for x in p)) for t in st}
    cons = {t.id: list(t.cons) for t in st if t.cons is not None}
    return st.W, st.H, tris, cons


# ------------------------------------------------------------------ sources
def from_golden(g: Golden, label: str = "golden") -> RunData:
    """A golden set (:class:`triclast.golden.Golden`) as RunData, checked against every snapshot and the final state.

    Parameters
    ----------
    g : Golden
        The golden set (:func:`triclast.golden.load`).
    label : str
        The panel's title.

    Returns
    -------
    RunData
        Its start, events and draws, the hashes of its snapshots and final
        state as checks, its claims checked.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from triclast import golden
    >>> from triclast.scene import Scene
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = golden.generate(Scene(nx=2, ny=2, iterations=2, seed=1, fracture=False), pathlib.Path(d) / "g")
    ...     rd = from_golden(golden.load(pathlib.Path(d) / "g"))
    >>> rd.label, rd.name, (rd.width, rd.height), len(rd.events), rd.checks[-1][:2], rd.claims_checked
    ('golden', 'g', (2, 2), 4, (4, 'final state'), True)
    """
    start = g.start.data
    snapshots = sorted(g.snapshots.items(), key=lambda kv: kv[1].event)
    checks: list[tuple[int, str, str | None]] = [(s.event, step, s.sha256) for step, s in snapshots if s.sha256]
    checks.append((len(g.events), "final state", g.final.sha256))
    return RunData(
        label=label,
        name=g.manifest.get("name") or Path(g.path).name,
        width=start["width"],
        height=start["height"],
        pattern=g.scene.pattern,
        start=dict(g.start.triangles),
        constraints={int(k): v for k, v in (start.get("constraints") or {}).items()},
        events=g.events,
        draws=g.draws.rows,
        checks=checks,
        path=str(g.path),
        claims_checked=True,
    )


def _pattern_of(folder: str | Path) -> tuple[str, str | None]:
    p = Path(folder) / "scene.json"
    if p.exists():
        from triclast.scene import Scene

        return Scene.from_dict(_read_json(p, "scene")).pattern, None
    return "/", "no scene.json: rows added by replenishment are drawn with the default pattern '/'"


def from_folder(path: str | Path, label: str | None = None) -> RunData:
    r"""A golden set folder, or a run folder with ``start.json`` and ``events.jsonl``.

    Parameters
    ----------
    path : str or pathlib.Path
        The folder.
    label : str, optional
        The panel's title (default "golden" or "run").

    Returns
    -------
    RunData
        The run; a run folder's ``tape.jsonl``, ``scene.json`` (its pattern)
        and ``state.json`` (its hash, a check) are read when present.

    Raises
    ------
    triclast.errors.StateFormatError
        No such folder, no event log, no start state, or a file that does not read.

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> from triclast.io import save_state
    >>> from triclast.state import State
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_state(pathlib.Path(d, "start.json"), State.solid(2, 1))
    ...     _ = pathlib.Path(d, "events.jsonl").write_text(json.dumps({"k": "remove", "id": 3}) + "\n")
    ...     rd = from_folder(d, label="tiny")
    >>> rd.label, len(rd.start), rd.events, rd.notes[0][:14]
    ('tiny', 4, [{'k': 'remove', 'id': 3}], 'no scene.json:')
    """
    from triclast import golden

    path = Path(path)
    if not path.is_dir():
        raise StateFormatError(f"{path}: no such folder")
    if (path / "golden.json").exists():
        return from_golden(golden.load(path), label=label or "golden")
    if not (path / "events.jsonl").exists():
        raise StateFormatError(f"{path}: neither a golden set (golden.json) nor a run folder with an event log (events.jsonl)")
    if not (path / "start.json").exists():
        raise StateFormatError(f"{path}: has events.jsonl but no start.json, the state before the first event; "
                               "the viewer replays the log from it (a candidate folder: use --candidate with its golden set)")
    W, H, start, cons = _tris_of_state_dict(_read_json(path / "start.json", "start state"), str(path / "start.json"))
    events = check_events(read_jsonl(path / "events.jsonl", what="event log"), path / "events.jsonl")
    pattern, note = _pattern_of(path)
    draws = read_jsonl(path / "tape.jsonl", what="tape") if (path / "tape.jsonl").exists() else None
    if draws is not None and any("event" not in r for r in draws):
        draws = None
    checks = []
    final = path / "state.json"
    if final.exists():
        d = _read_json(final, "final state")
        if isinstance(d, dict) and isinstance(d.get("sha256"), str):
            checks.append((len(events), "state.json", d["sha256"]))
    return RunData(label=label or "run", name=path.name, width=W, height=H, pattern=pattern, start=start, constraints=cons,
                   events=events, draws=draws, checks=checks, path=str(path), notes=[note] if note else [])


def from_candidate(path: str | Path, gold: RunData) -> RunData:
    r"""A candidate folder (``triclast check`` format) as RunData, replayed from its own start.json or the golden start.

    The candidate's final ``state.json``, when present, is the hash its
    replay is checked against.

    Parameters
    ----------
    path : str or pathlib.Path
        The candidate folder.
    gold : RunData
        The golden set's RunData.

    Returns
    -------
    RunData
        Labelled "candidate", its claims to be checked by the page.

    Raises
    ------
    triclast.errors.StateFormatError
        No event log, or one that leaves out the events that change the triangles.

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> from triclast.io import save_state
    >>> from triclast.state import State
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_state(pathlib.Path(d, "start.json"), State.solid(2, 1))
    ...     _ = pathlib.Path(d, "events.jsonl").write_text(json.dumps({"k": "remove", "id": 3}) + "\n")
    ...     cand = from_candidate(d, from_folder(d))
    >>> cand.label, cand.events, cand.claims_checked
    ('candidate', [{'k': 'remove', 'id': 3}], False)
    """
    from triclast.golden import check

    path = Path(path)
    cand = check.load_candidate(path)
    if cand.events is None:
        raise StateFormatError(f"{path}: the viewer replays the candidate's event log, and there is no events.jsonl")
    events = check_events(cand.events, path / "events.jsonl")
    kinds = {e["k"] for e in events}
    if {"move", "remove", "add", "split"} & {e["k"] for e in gold.events} - kinds:
        missing = sorted({"move", "remove", "add", "split"} & {e["k"] for e in gold.events} - kinds)
        raise StateFormatError(f"{path}: events.jsonl logs no {', '.join(missing)} events, so its states cannot be rebuilt; "
                               "log every remove, move, add and split to step through it")
    notes = []
    if (path / "start.json").exists():
        W, H, start, cons = _tris_of_state_dict(_read_json(path / "start.json", "start state"), str(path / "start.json"), validate=False)
    else:
        W, H, start, cons = gold.width, gold.height, gold.start, gold.constraints
        notes.append("no start.json: replayed from the golden set's start")
    draws = cand.draws if cand.draws is not None and all("event" in r for r in cand.draws) else None
    checks = []
    if cand.final is not None:
        checks.append((len(events), "state.json", hash_triangles(cand.final)))
    return RunData(label="candidate", name=path.name, width=W, height=H, pattern=gold.pattern, start=start, constraints=cons,
                   events=events, draws=draws, checks=checks, path=str(path), notes=notes)


# ------------------------------------------------------------ simulations
def from_simulation(sim: Simulation, label: str = "simulation", name: str | None = None) -> RunData:
    """A :class:`triclast.Simulation` that kept its event log (``events=True``; ``tape=True`` for the draws).

    The simulation keeps the state its log starts from
    (:attr:`~triclast.simulation.Simulation.events_start`) and, with a tape,
    the event each draw belongs to and the facts of each fracture draw, so
    its page is the page of the golden set of the same run.

    Parameters
    ----------
    sim : Simulation
        The simulation.
    label : str
        The panel's title.
    name : str, optional
        The run's name.

    Returns
    -------
    RunData
        Its start, events and draws, the current state's hash as a check.

    Raises
    ------
    triclast.errors.SceneError
        The simulation kept no event log.

    Examples
    --------
    >>> import triclast
    >>> sim = triclast.new_simulation(triclast.solid(2, 2), events=True, tape=True)
    >>> _ = triclast.iterate(sim, 2)
    >>> rd = from_simulation(sim, name="two")
    >>> rd.name, len(rd.events), rd.checks[-1][1], len(rd.draws)
    ('two', 7, 'current state', 2)
    """
    from triclast.golden import encode_event
    from triclast.golden.record import tape_rows
    from triclast.io import state_hash

    if sim.events is None:
        raise SceneError("the viewer needs the event log: build the simulation with events=True (and tape=True for the draws)")
    events = [encode_event(e) for e in sim.events]
    assert sim.events_start is not None  # kept with the event log (Simulation(events=True))
    W, H, start, cons = _tris_of_state_dict(sim.events_start, "the simulation's start", validate=False)
    notes = []
    draws = None
    if sim.stream.tape is not None and sim.draw_events is not None:
        draws = tape_rows(sim.stream.tape, sim.draw_events)
    else:
        notes.append("no tape (build the simulation with tape=True to see the draws)")
    rep = sim.effect("replenishment")
    pattern = rep.pattern if rep is not None else "/"
    return RunData(label=label, name=name or "", width=W, height=H, pattern=pattern, start=start, constraints=cons,
                   events=events, draws=draws, checks=[(len(events), "current state", state_hash(sim.state.exact()))],
                   notes=notes, claims_checked=True)


def source(obj: Golden | Simulation | RunData | str | Path, label: str | None = None) -> RunData:
    """RunData of a golden set, a folder path, a Simulation or a RunData.

    Parameters
    ----------
    obj : Golden, Simulation, RunData, str or pathlib.Path
        What to view (a RunData is returned as it is).
    label : str, optional
        The panel's title.

    Returns
    -------
    RunData
        :func:`from_golden`, :func:`from_simulation` or :func:`from_folder` of it.

    Raises
    ------
    triclast.errors.SceneError
        Anything else.

    Examples
    --------
    >>> import triclast
    >>> sim = triclast.new_simulation(triclast.solid(2, 2), events=True)
    >>> rd = source(sim); rd.label, rd.notes, source(rd) is rd
    ('simulation', ['no tape (build the simulation with tape=True to see the draws)'], True)
    """
    from triclast import golden
    from triclast.simulation import Simulation

    if isinstance(obj, RunData):
        return obj
    if isinstance(obj, golden.Golden):
        return from_golden(obj, label=label or "golden")
    if isinstance(obj, Simulation):
        return from_simulation(obj, label=label or "simulation")
    if isinstance(obj, (str, Path)):
        return from_folder(obj, label=label)
    raise SceneError(f"cannot view a {type(obj).__name__}: give a golden set folder, a run folder, "
                     "a triclast.golden.Golden or a Simulation")


def dumps(obj: object) -> str:
    """Compact JSON text: no spaces after separators.

    Parameters
    ----------
    obj : object
        JSON-ready data.

    Returns
    -------
    str
        Its JSON.

    Examples
    --------
    >>> dumps({"k": "remove", "id": [1, 2]})
    '{"k":"remove","id":[1,2]}'
    """
    return json.dumps(obj, separators=(",", ":"))
