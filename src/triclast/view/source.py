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
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from triclast.errors import SceneError, StateFormatError
from triclast.simulation import Reporter

__all__ = ["RunData", "from_golden", "from_folder", "from_candidate", "from_simulation", "record", "Recorder", "source"]

#: event kinds and the keys the page needs to replay them
EVENT_KEYS = {
    "remove": ("id",),
    "move": ("id", "dir", "drop"),
    "rest": ("id", "cons"),
    "add": ("ids",),
    "split": ("id", "children"),
    "iteration": ("n",),
    "pass": ("pass",),
    "level": ("level",),
}


@dataclass
class RunData:
    """One run as the page needs it.

    Attributes
    ----------
    label : str
        "golden", "run", "candidate" or "simulation" (the panel's title).
    name : str
    width, height : int
        W and H.
    pattern : str
        The split pattern of rows added by replenishment (R5, R12).
    start : dict
        id -> (r, (Px, Py, Qx, Qy, Rx, Ry)) exact Fractions: the state before the first event.
    constraints : dict
        id -> [D, L, R] recorded in the start (may be empty).
    events : list of dict
        The event log (docs/formats.md).
    draws : list of dict or None
        Tape rows with at least ``b``, ``purpose``, ``subject``, ``outcome``, ``event``.
    checks : list of (event, label, sha256)
        Canonical hashes (R20) of recorded states: the page compares its replay with them.
    """

    label: str
    name: str
    width: int
    height: int
    pattern: str
    start: dict
    events: list
    draws: list | None = None
    checks: list = field(default_factory=list)
    constraints: dict = field(default_factory=dict)
    path: str | None = None
    notes: list = field(default_factory=list)


# ------------------------------------------------------------------ helpers
def _fraction(v, where):
    if isinstance(v, bool) or v is None:
        raise StateFormatError(f"{where}: {v!r} is not a number")
    if isinstance(v, float):
        return Fraction(v)  # a double is a dyadic rational: exact
    try:
        return Fraction(v)
    except (TypeError, ValueError, ZeroDivisionError):
        raise StateFormatError(f"{where}: {v!r} is not an exact number 'num/den'") from None


def _dyadic(v, where):
    f = _fraction(v, where)
    d = f.denominator
    if d & (d - 1):
        raise StateFormatError(f"{where}: {v!r} is not a dyadic rational (its denominator is not a power of two)")
    return f


def _read_json(path, what):
    from triclast.io import parse_json

    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        raise StateFormatError(f"{path}: missing {what}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise StateFormatError(f"{path}: cannot read ({exc})") from None
    return parse_json(text, path)


def _read_jsonl(path, what):
    from triclast.io import parse_json

    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        raise StateFormatError(f"{path}: missing {what}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise StateFormatError(f"{path}: cannot read ({exc})") from None
    out = []
    for n, line in enumerate(text.splitlines(), 1):
        if line.strip():
            obj = parse_json(line, path, line=n)
            if not isinstance(obj, dict):
                raise StateFormatError(f"{path}: line {n} is not a JSON object")
            out.append(obj)
    if text and not text.endswith("\n"):
        raise StateFormatError(f"{path}: the last line has no newline; the file is truncated")
    return out


def check_events(events, where):
    """Every event has a kind the page knows and the keys it needs; drops are dyadic (StateFormatError naming the event)."""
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


def _tris_of_state_dict(d, where, validate=True):
    """(W, H, {id: (r, 6 Fractions)}, constraints) of a state-format dict."""
    from triclast.io import state_from_dict

    st = state_from_dict(d, where=where, validate=validate)
    tris = {t.id: (t.r, tuple(x for p in t.vertices() for x in p)) for t in st}
    cons = {t.id: list(t.cons) for t in st if t.cons is not None}
    return st.W, st.H, tris, cons


def _hash(tris):
    import hashlib

    def fr(x):
        return f"{x.numerator}/{x.denominator}"

    text = "".join(f"{tid} {r} " + " ".join(fr(x) for x in c) + "\n" for tid, (r, c) in sorted(tris.items()))
    return hashlib.sha256(text.encode("ascii")).hexdigest()


# ------------------------------------------------------------------ sources
def from_golden(g, label="golden"):
    """A golden set (:class:`triclast.golden.Golden`) as RunData, checked against every snapshot and the final state."""
    start = g.start.data
    checks = [(s.event, step, s.sha256) for step, s in sorted(g.snapshots.items(), key=lambda kv: kv[1].event) if s.sha256]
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
    )


def _pattern_of(folder):
    p = Path(folder) / "scene.json"
    if p.exists():
        from triclast.scene import Scene

        return Scene.from_dict(_read_json(p, "scene")).pattern, None
    return "/", "no scene.json: rows added by replenishment are drawn with the default pattern '/'"


def from_folder(path, label=None):
    """A golden set folder, or a run folder with ``start.json`` and ``events.jsonl``."""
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
    events = check_events(_read_jsonl(path / "events.jsonl", "event log"), path / "events.jsonl")
    pattern, note = _pattern_of(path)
    draws = _read_jsonl(path / "tape.jsonl", "tape") if (path / "tape.jsonl").exists() else None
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


def from_candidate(path, gold):
    """A candidate folder (``triclast check`` format) as RunData, replayed from its own start.json or the golden start.

    *gold* is the golden set's RunData.  The candidate's final ``state.json``,
    when present, is the hash its replay is checked against.
    """
    from triclast import check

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
        checks.append((len(events), "state.json", _hash(cand.final)))
    return RunData(label="candidate", name=path.name, width=W, height=H, pattern=gold.pattern, start=start, constraints=cons,
                   events=events, draws=draws, checks=checks, path=str(path), notes=notes)


# ------------------------------------------------------------ simulations
class Recorder(Reporter):
    """Remembers what the viewer needs of a simulation as it runs; attach it with :func:`record`.

    It keeps the start state, which event each draw belongs to, and logs
    iteration, pass and level markers and the fracture facts (C, r, Pf or
    s) of each draw, as a golden set does.
    """

    def __init__(self, sim):
        from triclast.io import state_to_dict

        if sim.events is None:
            raise SceneError("the viewer needs the event log: build the simulation with events=True")
        if sim.events:
            raise SceneError("record(sim) must be called before the simulation runs: it keeps the start state")
        self.start = state_to_dict(sim.state)
        self.at = []
        self.facts = {}
        self._gens = {t.id: t.r for t in sim.state}
        self._tape_pos = 0
        events = sim.events
        bits = sim.stream.bits

        def counted(purpose, subject):
            self.at.append(len(events))
            return bits(purpose, subject)

        sim.stream.bits = counted

    def _remember(self, sim):
        self._gens = {t.id: t.r for t in sim.state}
        tape = sim.stream.tape
        self._tape_pos = len(tape) if tape is not None else 0

    def on_start(self, sim):
        self._remember(sim)

    def on_iteration(self, sim):
        sim.events.append(("iteration", sim.iteration))
        self._remember(sim)

    def on_pass(self, sim, summary):
        from triclast.effects.fracture import failure_probability, first_stress

        fr = sim.effect("fracture")
        tape = sim.stream.tape
        if tape is not None and fr is not None:
            coord = fr.coordination
            for row in tape[self._tape_pos:]:
                if row[2] != "fracture":
                    continue
                tid = row[3]
                c, r = coord[tid], self._gens[tid]
                u = row[1] * 2.0**-53
                if summary["first"]:
                    self.facts[row[0]] = {"c": c, "r": r, "s": first_stress(u, c, r, fr.m, fr.a, fr.s0)}
                else:
                    self.facts[row[0]] = {"c": c, "r": r, "pf": failure_probability(summary["stress"], c, r, fr.m, fr.a, fr.s0)}
        sim.events.append(("pass", summary))
        self._remember(sim)

    def on_level(self, sim, point):
        sim.events.append(("level", point))


def record(sim):
    """Make *sim* viewable: call before running it (``sim = scene.build_simulation(events=True, tape=True)``).

    Returns the :class:`Recorder` (also appended to ``sim.reporters``).
    """
    for r in sim.reporters:
        if isinstance(r, Recorder):
            return r
    rec = Recorder(sim)
    sim.reporters.append(rec)
    return rec


def _unwind(sim, events):
    """The start of a simulation that was not recorded: its state with the log undone, or SceneError."""
    from triclast.kernel.sweep import DISPLACEMENT

    W = sim.state.W
    tris = {t.id: (t.r, [x for p in t.vertices() for x in p]) for t in sim.state}

    def norm(c):
        k = c[0] // W  # Fraction floor division
        return [c[0] - k * W, c[1], c[2] - k * W, c[3], c[4] - k * W, c[5]] if k else c

    for i in range(len(events) - 1, -1, -1):
        ev = events[i]
        k = ev["k"]
        if k == "move":
            r, c = tris[ev["id"]]
            dx, dy = DISPLACEMENT["DLR".index(ev["dir"])]
            s = Fraction(ev["drop"])
            tris[ev["id"]] = (r, norm([c[0] - dx * s, c[1] - dy * s, c[2] - dx * s, c[3] - dy * s, c[4] - dx * s, c[5] - dy * s]))
        elif k == "split":
            a_id, b_id = ev["children"]
            (ra, a), (_, b) = tris.pop(a_id), tris.pop(b_id)
            # A = (M, P, Q), B = (M, R, P), each normalised on its own: align B's P with A's
            sx = a[2] - b[4]
            tris[ev["id"]] = (ra - 1, norm([a[2], a[3], a[4], a[5], b[2] + sx, b[3]]))
        elif k == "add":
            for tid in ev["ids"]:
                tris.pop(tid)
        elif k == "remove":
            raise SceneError(f"this simulation removed triangle {ev['id']} (event {i}) and was not recorded from its start, so its start "
                             "cannot be rebuilt; call triclast.view.record(sim) before running it")
    return {tid: (r, tuple(c)) for tid, (r, c) in sorted(tris.items())}


def _tape_events(tape, events):
    """Which event each draw belongs to, for a simulation that was not recorded (removal and diagonal draws)."""
    out = []
    e = 0
    n = len(events)
    for row in tape:
        purpose, subject = row[2], row[3]
        outcome = row[4] if len(row) > 4 else None
        j = e
        while j < n:
            ev = events[j]
            if purpose == "remove" and ev["k"] == "remove":
                break
            if purpose == "diagonal" and ev.get("id") == subject and (
                    (outcome is not None and ev["k"] == "move" and ev["dir"] == "DLR"[outcome]) or (outcome is None and ev["k"] == "rest")):
                break
            j += 1
        if j >= n:
            return None
        out.append(j)
        e = j
    return out


def from_simulation(sim, label="simulation", name=None):
    """A :class:`triclast.Simulation` that kept its event log (``events=True``; ``tape=True`` for the draws)."""
    from triclast.golden import encode_event

    if sim.events is None:
        raise SceneError("the viewer needs the event log: build the simulation with events=True (and tape=True for the draws)")
    rec = next((r for r in sim.reporters if isinstance(r, Recorder)), None)
    events = [encode_event(e) for e in sim.events]
    notes = []
    if rec is not None:
        W, H, start, cons = _tris_of_state_dict(rec.start, "the recorded start", validate=False)
        at = rec.at
        facts = rec.facts
    else:
        W, H = sim.state.W, sim.state.H
        start, cons = _unwind(sim, events), {}
        at = _tape_events(sim.stream.tape, events) if sim.stream.tape is not None else None
        facts = {}
        notes.append("not recorded from its start (triclast.view.record): start rebuilt by undoing the log; no iteration or pass markers")
    draws = None
    tape = sim.stream.tape
    if tape is not None and at is not None:
        draws = []
        for k, row in enumerate(tape):
            idx, b, purpose, subject = row[:4]
            outcome = row[4] if len(row) > 4 else None
            if purpose == "diagonal" and outcome is not None:
                outcome = "DLR"[outcome]
            d = {"i": idx, "b": b, "purpose": purpose, "subject": subject, "outcome": outcome, "event": at[k]}
            d.update(facts.get(idx, {}))
            draws.append(d)
    elif tape is None:
        notes.append("no tape (build the simulation with tape=True to see the draws)")
    rep = sim.effect("replenishment")
    pattern = getattr(rep, "pattern", "/")
    from triclast.io import state_hash

    return RunData(label=label, name=name or "", width=W, height=H, pattern=pattern, start=start, constraints=cons,
                   events=events, draws=draws, checks=[(len(events), "current state", state_hash(sim.state))], notes=notes)


def source(obj, label=None):
    """RunData of a golden set, a folder path, a Simulation or a RunData."""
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
    raise SceneError(f"cannot view a {type(obj).__name__}: give a golden set folder, a run folder, a triclast.golden.Golden or a Simulation")


def dumps(obj):
    return json.dumps(obj, separators=(",", ":"))
