"""Golden sets: a self-describing record of one triclast run, and its reader.

A golden set is a folder (format ``triclast-golden``, version 1; see
docs/formats.md for every field and a JSON Schema)::

    golden.json           manifest: scene, contract, versions, PCG64 state,
                          run summary, snapshot list, SHA-256 of every file
    tape.jsonl            every draw in contract order (R14), one per line
    events.jsonl          the event log, one event per line
    curves.json           initialisation curve, pass summaries, compression
                          curve (R18), final grading
    state.json            the final state (state format v1, io.py)
    snapshots/<step>.json states at chosen steps (``i0010``: after
                          initialisation iteration 10; ``p0004``: after
                          compression pass 4)

Exact numbers are exact in the files: coordinates and drops are reduced
fractions ``"num/den"``, every draw is its 53-bit integer ``b``
(``u = b / 2**53``), the 128-bit PCG64 state is a decimal string, and a
float64 (the stress) is written as the shortest decimal that reads back to
the same double, with ``float.hex`` beside it.

Examples
--------
>>> import tempfile, pathlib
>>> from triclast.scene import Scene
>>> out = pathlib.Path(tempfile.mkdtemp()) / "g"
>>> sc = Scene(nx=3, ny=3, iterations=4, seed=2, fracture=False)
>>> man = generate(sc, out)
>>> g = load(out)
>>> g.scene.nx, g.seed, len(g.draws) == g.run["draws"], g.events[0]["k"]
(3, 2, True, 'remove')
>>> int(g.draws.b[0]) == g.stream().bits("remove", None)   # the PCG64 state replays the tape
True
>>> sorted(g.snapshots)
['i0000', 'i0001', 'i0002', 'i0004']
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

import numpy as np

from triclast import CONTRACT_VERSION
from triclast.errors import InvariantError, SceneError, StateFormatError, TriclastError
from triclast.io import parse_json, state_from_dict, state_hash, state_to_dict
from triclast.kernel.sweep import DIRECTION_NAMES, DISPLACEMENT
from triclast.kernel.triangle import split
from triclast.simulation import Reporter

__all__ = [
    "GOLDEN_FORMAT",
    "GOLDEN_VERSION",
    "Golden",
    "Draws",
    "Replayer",
    "generate",
    "load",
    "encode_event",
    "default_steps",
    "step_label",
    "parse_step",
    "frac",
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


def _float(x):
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
        stress, hx = _float(s["stress"])
        return {"k": "pass", "pass": s["pass"], "level": s["level"], "stress": stress, "stress_hex": hx,
                "n": s["n"], "fractures": s["fractures"], "triangles": s["triangles"],
                "level_complete": s["level_complete"], "first": s["first"]}
    if kind == "level":
        return {"k": "level", **_point(ev[1])}
    raise ValueError(f"unknown event {ev!r}")


def _point(p):
    stress, hx = _float(p["stress"])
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


def _dumps_line(obj):
    return json.dumps(obj, separators=(",", ":"))


def _dumps(obj):
    return json.dumps(obj, indent=1) + "\n"


def _sha(data):
    return hashlib.sha256(data.encode("utf-8")).hexdigest()


# ------------------------------------------------------------------ replay
class Replayer:
    """Rebuild a run's states from its start and its event log, without any kinematics.

    Removals remove, moves translate by the logged exact drop, rows and
    splits add the logged ids.  Before each move the exact maxfall of the
    triangle in the logged direction is computed and must equal the logged
    drop; it also names the blocker (R9's smallest id, -1 for the floor).
    So a replayed log is checked against the geometry at every step.

    Parameters
    ----------
    state : State
        The start of the run (the scene's state before the first event).
    pattern : str
        The sample's pattern (for rows added by replenishment).

    Examples
    --------
    >>> from triclast.scene import build_hand_made
    >>> st = build_hand_made(4, 4, [((2, 3), (2, 4), (1, 3))])
    >>> rp = Replayer(st)
    >>> rp.apply({"k": "move", "id": 0, "dir": "D", "drop": "3/1"})
    {'blocker': -1, 'p': ['2/1', '0/1']}
    >>> rp.apply({"k": "move", "id": 0, "dir": "D", "drop": "1/1"})
    Traceback (most recent call last):
    ...
    triclast.errors.InvariantError: event 1: triangle 0 moves D by 1/1 but its maxfall is 0/1
    """

    def __init__(self, state, pattern="/"):
        from types import SimpleNamespace

        from triclast.effects.falling import Falling

        self.state = state
        self.pattern = pattern
        # a falling effect with no stream: only its exact maxfall is used
        self.falling = Falling()
        self.falling.attach(SimpleNamespace(state=state, stream=None, events=None))
        self.index = 0

    def _fail(self, msg):
        raise InvariantError(f"event {self.index}: {msg}")

    def apply(self, ev):
        """Apply one decoded event; returns extra facts ({"blocker", "p"} for a move, else {})."""
        st = self.state
        kind = ev["k"]
        info = {}
        try:
            if kind == "remove":
                st.remove(ev["id"])
            elif kind == "move":
                info = self._move(ev)
            elif kind == "add":
                ids = st.add_row(st.H - 1, self.pattern)
                if ids != list(ev["ids"]):
                    self._fail(f"the added row has ids {ids}, the log says {ev['ids']}")
            elif kind == "split":
                t = st[ev["id"]]
                kids = split(t.c, st.scale)
                if kids is None:
                    st.rescale(1)
                    kids = split(t.c, st.scale)
                st.remove(t.id)
                a = st.add(kids[0], t.r + 1)
                b = st.add(kids[1], t.r + 1)
                if [a.id, b.id] != list(ev["children"]):
                    self._fail(f"triangle {t.id} splits into {a.id}, {b.id}, the log says {ev['children']}")
            elif kind == "rest":
                t = st[ev["id"]]
                st.record(t, tuple(ev["cons"]))
        except KeyError as exc:
            self._fail(f"{kind} of triangle {exc.args[0]}, which does not exist")
        self.falling.invalidate()
        self.index += 1
        return info

    def _move(self, ev):
        st = self.state
        t = st[ev["id"]]
        d = _DIR[ev["dir"]]
        drop = Fraction(ev["drop"])
        while (drop * 2 * st.one).denominator != 1:
            st.rescale(1)
        want2 = int(drop * 2 * st.one)
        got2, blocker = self.falling.maxfall(t, d)
        if got2 != want2:
            self._fail(f"triangle {t.id} moves {ev['dir']} by {frac(drop)} but its maxfall is {frac(Fraction(got2, 2 * st.one))}")
        if want2 & 1:
            st.rescale(1)
            k = want2
        else:
            k = want2 >> 1
        dx, dy = DISPLACEMENT[d]
        st.move(t, dx * k, dy * k)
        st.reindex(t)
        p = t.vertices()[0]
        return {"blocker": blocker, "p": [frac(p[0]), frac(p[1])]}

    def run(self, events, stop=None):
        """Apply events[index:stop]; returns self."""
        stop = len(events) if stop is None else stop
        while self.index < stop:
            self.apply(events[self.index])
        return self


# ----------------------------------------------------------------- writing
class _Recorder(Reporter):
    """Event markers, curves, snapshots and the fracture facts of each draw, as the run goes."""

    def __init__(self, steps):
        self.steps = set(steps)
        self.snapshots = []
        self.init_rows = []
        self.passes = []
        self.points = []
        self.draw_facts = {}
        self._gens = {}
        self._tape_pos = 0

    def _snap(self, sim, kind, n):
        label = step_label(kind, n)
        if label in self.steps:
            stream = sim.stream if sim.stream.initial_state is not None else None
            self.snapshots.append((label, len(sim.events), sim.stream.drawn, state_to_dict(sim.state, stream)))

    def _curve_row(self, sim):
        from triclast.measures import subsample_void_ratio

        e = subsample_void_ratio(sim.state)
        self.init_rows.append({"iteration": sim.iteration, "triangles": len(sim.state), "draws": sim.stream.drawn,
                               "events": len(sim.events), "void_ratio": frac(e) if isinstance(e, Fraction) else None})

    def _remember(self, sim):
        self._gens = {t.id: t.r for t in sim.state}
        self._tape_pos = len(sim.stream.tape)

    def on_start(self, sim):
        self._curve_row(sim)
        self._snap(sim, "i", 0)
        self._remember(sim)

    def on_iteration(self, sim):
        sim.events.append(("iteration", sim.iteration))
        self._curve_row(sim)
        self._snap(sim, "i", sim.iteration)
        self._remember(sim)

    def on_pass(self, sim, summary):
        from triclast.effects.fracture import failure_probability, first_stress

        fr = sim.effect("fracture")
        coord = fr.coordination
        tape = sim.stream.tape
        stress = summary["stress"]
        for row in tape[self._tape_pos:]:
            if row[2] != "fracture":
                continue
            tid = row[3]
            c, r = coord[tid], self._gens[tid]
            u = row[1] * 2.0**-53
            if summary["first"]:
                fact = {"c": c, "r": r, "s": first_stress(u, c, r, fr.m, fr.a, fr.s0)}
            else:
                fact = {"c": c, "r": r, "pf": failure_probability(stress, c, r, fr.m, fr.a, fr.s0)}
            self.draw_facts[row[0]] = fact
        sim.events.append(("pass", summary))
        self.passes.append(encode_event(("pass", summary)))
        self._snap(sim, "p", summary["pass"])
        self._remember(sim)

    def on_level(self, sim, point):
        sim.events.append(("level", point))
        self.points.append({**_point(point), "events": len(sim.events)})


def _tape_rows(stream, at, facts):
    rows = []
    for k, row in enumerate(stream.tape):
        idx, b, purpose, subject = row[:4]
        outcome = row[4] if len(row) > 4 else None
        if purpose == "diagonal" and outcome is not None:
            outcome = DIRECTION_NAMES[outcome]
        d = {"i": idx, "b": b, "u": b * 2.0**-53, "purpose": purpose, "subject": subject, "outcome": outcome, "event": at[k]}
        f = facts.get(idx)
        if f is not None:
            d.update({key: (v if key in ("c", "r") else _float(v)[0]) for key, v in f.items()})
        rows.append(d)
    return rows


def _run(scene, steps, sim=None):
    """Run *scene* with events and tape on; returns (sim, recorder, stop reason, start state dict, draw events)."""
    rec = _Recorder(steps)
    if sim is None:
        sim = scene.build_simulation(events=True, tape=True, reporters=[rec])
    else:
        if sim.events is None or sim.stream.tape is None:
            raise SceneError("a simulation recorded as a golden set or candidate needs events=True and tape=True")
        sim.reporters.append(rec)
    start = state_to_dict(sim.state)
    events = sim.events
    at = []
    bits = sim.stream.bits

    def counted(purpose, subject):
        # which event a draw belongs to: the number of events logged before it
        at.append(len(events))
        return bits(purpose, subject)

    sim.stream.bits = counted
    sim.initialise(scene.iterations)
    reason = None
    fr = sim.effect("fracture")
    if fr is not None and fr.has_stop_rule() and hasattr(sim, "compress"):
        reason = sim.compress()
    sim.finish()
    return sim, rec, reason, start, at


def _grading(state):
    by = {}
    for t in state:
        by[t.r] = by.get(t.r, 0) + 1
    return {str(r): by[r] for r in sorted(by)}


def build_files(scene, name=None, steps=None, sim=None, verify=True):
    """Run *scene* and return the golden set as {relative path: text} (nothing written).

    Parameters
    ----------
    scene : Scene
    name : str, optional
        The set's name (a suite name or a scene file's stem).
    steps : list of str, optional
        Snapshot steps (``i<k>``, ``p<k>``); :func:`default_steps` otherwise.
    sim : Simulation, optional
        Run this simulation (built with ``events=True, tape=True``, not yet
        started) instead of the scene's own: how a test records a
        deliberately different engine as a candidate.
    verify : bool
        Replay the event log against the exact geometry (every move's drop
        must equal its maxfall) and annotate moves with blocker and
        position.  A golden set always is; a defective candidate cannot be.
    """
    from triclast.output import versions

    if steps is None:
        steps = default_steps(scene.iterations, scene.passes if scene.fracture else 0)
    for s in steps:
        parse_step(s)
    sim, rec, reason, start, at = _run(scene, steps, sim)
    st = sim.state
    events = [encode_event(e) for e in sim.events]
    if verify:
        # replay the log from the start: every move is checked against the exact
        # maxfall and annotated with its blocker and the position it reaches
        rp = Replayer(state_from_dict(start, where="start state"), scene.pattern)
        snaps = sorted(rec.snapshots, key=lambda s: s[1])
        k = 0
        for i, ev in enumerate(events):
            while k < len(snaps) and snaps[k][1] == i:
                if state_hash(rp.state) != snaps[k][3]["sha256"]:
                    raise InvariantError(f"replayed event log disagrees with snapshot {snaps[k][0]}")
                k += 1
            ev.update(rp.apply(ev))
        if state_hash(rp.state) != state_hash(st):
            raise InvariantError("the replayed event log does not end in the final state")
    files = {}
    files["tape.jsonl"] = "".join(_dumps_line(r) + "\n" for r in _tape_rows(sim.stream, at, rec.draw_facts))
    files["events.jsonl"] = "".join(_dumps_line(e) + "\n" for e in events)
    files["curves.json"] = _dumps({
        "initialisation": rec.init_rows,
        "passes": rec.passes,
        "compression": rec.points,
        "grading": _grading(st),
    })
    stream = sim.stream if sim.stream.initial_state is not None else None
    files["state.json"] = _dumps(state_to_dict(st, stream))
    files["start.json"] = _dumps(start)
    snap_list = []
    for label, ev_i, drawn, d in sorted(rec.snapshots):
        path = f"snapshots/{label}.json"
        files[path] = _dumps(d)
        snap_list.append({"step": label, "file": path, "event": ev_i, "draws": drawn, "sha256": d["sha256"]})
    fr = sim.effect("fracture")
    init = sim.stream.initial_state or {"state": None, "inc": None}
    manifest = {
        "format": GOLDEN_FORMAT,
        "version": GOLDEN_VERSION,
        "contract": CONTRACT_VERSION,
        "name": name,
        "versions": versions(),
        "scene": scene.to_dict(),
        "seed": scene.seed,
        "pcg64": {"state": frac_int(init["state"]), "inc": frac_int(init["inc"])},
        "u_rule": U_RULE,
        "run": {
            "iterations": sim.iteration,
            "passes": fr.passes if fr is not None else 0,
            "stop": reason,
            "draws": sim.stream.drawn,
            "events": len(events),
            "triangles": len(st),
            "max_generation": max((t.r for t in st), default=0),
            "scale": st.bits_needed(),
            "float64_exact": st.float64_exact(),
            "sha256": state_hash(st),
        },
        "snapshots": snap_list,
        "files": {p: _sha(files[p]) for p in sorted(files)},
    }
    files["golden.json"] = _dumps(manifest)
    return files


def generate(scene, out, name=None, steps=None, force=False, sim=None, verify=True):
    """Run *scene* and write its golden set to the folder *out*; returns the manifest.

    The folder is written whole or not at all (a temporary sibling folder
    renamed at the end).  An existing non-empty *out* is an error unless
    *force*.  Same scene and seed give byte-identical files.  *sim* and
    *verify* as in :func:`build_files`.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise SceneError(f"output path {out} exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not force:
        raise SceneError(f"output folder {out} is not empty; choose another --out or pass --force")
    files = build_files(scene, name=name, steps=steps, sim=sim, verify=verify)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.", suffix=".tmp"))
    try:
        for rel, text in files.items():
            p = tmp / rel
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(text)
        if out.exists():
            shutil.rmtree(out)
        os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return json.loads(files["golden.json"])


# ----------------------------------------------------------------- reading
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
    """

    def __init__(self, rows):
        self.rows = rows
        self.index = np.array([r["i"] for r in rows], dtype=np.int64)
        self.b = np.array([r["b"] for r in rows], dtype=np.uint64)
        self.u = self.b.astype(np.float64) * 2.0**-53
        self.purpose = np.array([r["purpose"] for r in rows], dtype=str)
        self.subject = np.array([-1 if r.get("subject") is None else r["subject"] for r in rows], dtype=np.int64)
        self.event = np.array([r.get("event", -1) for r in rows], dtype=np.int64)
        self.outcome = np.array([r.get("outcome") for r in rows] + [None], dtype=object)[:-1]

    def __len__(self):
        return len(self.rows)

    def bits(self):
        """The b values as Python ints (for :class:`triclast.rng.ReplayStream`)."""
        return [r["b"] for r in self.rows]


@dataclass
class Snapshot:
    """One state of a golden set: exact triangles plus numpy views.

    ``triangles`` maps id -> (r, (Px, Py, Qx, Qy, Rx, Ry)) with exact
    Fractions; ``ids``, ``r`` and ``coords`` (float64, n x 6) are numpy
    arrays in ascending id order (``coords`` rounds only when
    ``float64_exact`` is False).
    """

    step: str
    data: dict
    event: int = -1
    draws: int = -1
    triangles: dict = field(default_factory=dict)

    @property
    def ids(self):
        return np.array(list(self.triangles), dtype=np.int64)

    @property
    def r(self):
        return np.array([v[0] for v in self.triangles.values()], dtype=np.int64)

    @property
    def coords(self):
        return np.array([[float(x) for x in v[1]] for v in self.triangles.values()], dtype=np.float64).reshape(-1, 6)

    @property
    def float64_exact(self):
        return all(float(x) == x for v in self.triangles.values() for x in v[1])

    @property
    def sha256(self):
        return self.data.get("sha256")

    def state(self):
        """The snapshot as a validated :class:`~triclast.state.State`."""
        return state_from_dict(self.data, where=f"snapshot {self.step}")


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
        The event log (see docs/formats.md for each kind).
    snapshots : dict step -> Snapshot
    final : Snapshot
        The final state (``state.json``).
    start : Snapshot
        The state before the first event (``start.json``).
    curves : dict
    """

    path: Path
    manifest: dict
    scene: object
    draws: Draws
    events: list
    snapshots: dict
    final: Snapshot
    start: Snapshot
    curves: dict

    @property
    def seed(self):
        return self.manifest["seed"]

    @property
    def pcg64(self):
        p = self.manifest["pcg64"]
        return {"state": int(p["state"]), "inc": int(p["inc"])}

    @property
    def run(self):
        return self.manifest["run"]

    @property
    def versions(self):
        return self.manifest["versions"]

    def stream(self):
        """A :class:`triclast.rng.Stream` at the run's first draw."""
        from triclast.rng import Stream

        return Stream(state=self.pcg64)

    def replay_stream(self, tape=True):
        """A :class:`triclast.rng.ReplayStream` that hands out the tape's draws in order."""
        from triclast.rng import ReplayStream

        return ReplayStream(self.draws.bits(), tape=tape)

    def replayer(self):
        """A :class:`Replayer` at the start of the run (apply events to walk it forward)."""
        return Replayer(self.start.state(), self.scene.pattern)

    def state_at(self, event):
        """The exact State just before event *event* (replayed from the start)."""
        return self.replayer().run(self.events, event).state

    def pass_bounds(self):
        """[(pass number, first event index, pass event index)] of the compression passes."""
        out, begin = [], None
        for i, ev in enumerate(self.events):
            if ev["k"] in ("iteration", "level"):
                begin = i + 1
            elif ev["k"] == "pass":
                out.append((ev["pass"], begin if begin is not None else 0, i))
                begin = i + 1
        return out


def _read_text(path, what):
    try:
        return path.read_text()
    except FileNotFoundError:
        raise StateFormatError(f"{path}: missing {what}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise StateFormatError(f"{path}: cannot read ({exc})") from None


def _json(path, text):
    return parse_json(text, path)


def read_jsonl(path, text=None, what="file"):
    """The objects of a JSON Lines file, StateFormatError naming the bad line."""
    path = Path(path)
    if text is None:
        text = _read_text(path, what)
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


_EVENT_KEYS = {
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
        if kind not in _EVENT_KEYS:
            raise StateFormatError(f"{path}: event {n} has unknown kind {kind!r} (known: {', '.join(_EVENT_KEYS)})")
        for key in _EVENT_KEYS[kind]:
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


def load(path, verify=True):
    """Read a golden set folder (see the module docstring); StateFormatError on anything wrong.

    Parameters
    ----------
    path : path-like
    verify : bool
        Check the SHA-256 of every file against the manifest (a truncated
        or edited file is named).
    """
    from triclast.scene import Scene

    path = Path(path)
    if not path.is_dir():
        raise StateFormatError(f"{path}: no such golden set folder")
    mpath = path / "golden.json"
    man = _json(mpath, _read_text(mpath, "manifest golden.json"))
    if not isinstance(man, dict):
        raise StateFormatError(f"{mpath}: not a JSON object")
    if man.get("format") != GOLDEN_FORMAT:
        raise StateFormatError(f"{mpath}: not a golden set (format {man.get('format')!r}, expected {GOLDEN_FORMAT!r})")
    if man.get("version") != GOLDEN_VERSION:
        raise StateFormatError(f"{mpath}: golden format version {man.get('version')!r} is not supported (this triclast reads version {GOLDEN_VERSION})")
    if man.get("contract") != CONTRACT_VERSION:
        raise StateFormatError(f"{mpath}: written for model contract {man.get('contract')!r}, this triclast implements contract {CONTRACT_VERSION}")
    for key in ("scene", "seed", "pcg64", "run", "snapshots", "files"):
        if key not in man:
            raise StateFormatError(f"{mpath}: missing key {key!r}")
    texts = {}
    for rel, want in man["files"].items():
        p = path / rel
        texts[rel] = _read_text(p, f"file listed in {mpath.name}")
        if verify and _sha(texts[rel]) != want:
            raise StateFormatError(f"{p}: SHA-256 differs from the manifest (file truncated or edited)")
    for rel in ("tape.jsonl", "events.jsonl", "curves.json", "state.json", "start.json"):
        if rel not in texts:
            raise StateFormatError(f"{mpath}: 'files' does not list {rel}")
    try:
        scene = Scene.from_dict(man["scene"])
    except TriclastError as exc:
        raise StateFormatError(f"{mpath}: bad scene ({exc})") from None
    draws = Draws(check_draws(read_jsonl(path / "tape.jsonl", texts["tape.jsonl"]), path / "tape.jsonl"))
    events = check_events(read_jsonl(path / "events.jsonl", texts["events.jsonl"]), path / "events.jsonl")
    curves = _json(path / "curves.json", texts["curves.json"])

    def snap(rel, step, event=-1, draws=-1):
        d = _json(path / rel, texts[rel])
        if not isinstance(d, dict):
            raise StateFormatError(f"{path / rel}: not a JSON object")
        return Snapshot(step, d, event, draws, triangles_of(d, str(path / rel)))

    snaps = {}
    for s in man["snapshots"]:
        snaps[s["step"]] = snap(s["file"], s["step"], s["event"], s["draws"])
    run = man["run"]
    final = snap("state.json", "final", run.get("events", len(events)), run.get("draws", len(draws)))
    start = snap("start.json", "start", 0, 0)
    if len(draws) != run.get("draws") or len(events) != run.get("events"):
        raise StateFormatError(f"{mpath}: run says {run.get('draws')} draws and {run.get('events')} events, the files hold {len(draws)} and {len(events)}")
    return Golden(path, man, scene, draws, events, snaps, final, start, curves)
