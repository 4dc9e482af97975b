"""Recording a run as a golden set: events, tape, curves, snapshots, manifest; written whole or not at all."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import cast

from triclast.contract import CONTRACT_VERSION
from triclast.errors import InvariantError, OutputError, SceneError
from triclast.golden.format import (
    GOLDEN_FORMAT,
    GOLDEN_VERSION,
    U_RULE,
    Event,
    Manifest,
    SnapshotEntry,
    default_steps,
    dumps,
    dumps_line,
    encode_event,
    encode_point,
    float_pair,
    frac,
    frac_int,
    parse_step,
    sha256_text,
    step_label,
)
from triclast.golden.replay import Replayer
from triclast.io import UMASK, StateDict, state_from_dict, state_hash, state_to_dict
from triclast.kernel.sweep import DIRECTION_NAMES
from triclast.measures import grading, subsample_void_ratio
from triclast.scene import Scene
from triclast.simulation import Reporter, Simulation

__all__ = ["build_files", "generate", "tape_rows"]


def _logged(sim: Simulation) -> int:
    """Events logged so far."""
    assert sim.events is not None  # a recorded run logs its events (_run checks)
    return len(sim.events)


class _Recorder(Reporter):
    """Curves and snapshots, as the run goes (the simulation itself logs events and the facts of each draw)."""

    def __init__(self, steps: Iterable[str]) -> None:
        self.steps = set(steps)
        self.snapshots: list[tuple[str, int, int, StateDict]] = []
        self.init_rows: list[dict[str, object]] = []
        self.passes: list[Event] = []
        self.points: list[Event] = []

    def _snap(self, sim: Simulation, kind: str, n: int) -> None:
        label = step_label(kind, n)
        if label in self.steps:
            stream = sim.stream if sim.stream.initial_state is not None else None
            self.snapshots.append((label, _logged(sim), sim.stream.drawn, state_to_dict(sim.state, stream)))

    def _curve_row(self, sim: Simulation) -> None:
        e = subsample_void_ratio(sim.state.exact())
        self.init_rows.append({"iteration": sim.iteration, "triangles": len(sim.state), "draws": sim.stream.drawn,
                               "events": _logged(sim), "void_ratio": frac(e) if isinstance(e, Fraction) else None})

    def on_start(self, sim: Simulation) -> None:
        self._curve_row(sim)
        self._snap(sim, "i", 0)

    def on_iteration(self, sim: Simulation) -> None:
        self._curve_row(sim)
        self._snap(sim, "i", sim.iteration)

    def on_pass(self, sim: Simulation, summary: Mapping[str, object]) -> None:
        ev = encode_event(("pass", summary))
        self.passes.append(ev)
        self._snap(sim, "p", ev["pass"])  # summary["pass"]

    def on_level(self, sim: Simulation, point: Mapping[str, object]) -> None:
        row: Event = {**encode_point(point), "events": _logged(sim)}
        self.points.append(row)


def tape_rows(tape: Iterable[Sequence[object]], at: Sequence[int]) -> list[dict[str, object]]:
    """The tape as the rows of tape.jsonl: each draw with its decision, the event it belongs to and its facts.

    *tape* is ``stream.tape``, *at* the simulation's ``draw_events``.

    Parameters
    ----------
    tape : iterable of sequence
        The stream's tape: ``[i, b, purpose, subject, outcome?, facts?]`` a draw (R14).
    at : sequence of int
        For each draw, the events logged before it.

    Returns
    -------
    list of dict
        The rows of ``tape.jsonl``: ``i``, ``b``, ``u``, ``purpose``,
        ``subject``, ``outcome`` (a diagonal's as ``L``/``R``), ``event``,
        and a fracture draw's facts (``c``, ``r``, ``pf``, ``s``; ``f`` and
        the exact ``load`` under the load-paths rule).

    Examples
    --------
    >>> rows = tape_rows([[0, 2**52, "remove", 9, 4], [1, 0, "diagonal", 7, 2]], [0, 3])
    >>> rows[0]
    {'i': 0, 'b': 4503599627370496, 'u': 0.5, 'purpose': 'remove', 'subject': 9, 'outcome': 4, 'event': 0}
    >>> rows[1]["outcome"], rows[1]["event"]   # direction 2 is R
    ('R', 3)
    """
    rows: list[dict[str, object]] = []
    for k, row in enumerate(tape):
        # a row of the stream's tape (triclast.rng.Stream): [i, b, purpose, subject, outcome?, facts?]
        idx, b, purpose, subject = cast("tuple[int, int, str, int | None]", row[:4])
        outcome = row[4] if len(row) > 4 else None
        if purpose == "diagonal" and outcome is not None:
            outcome = DIRECTION_NAMES[cast(int, outcome)]  # the direction's number
        d: dict[str, object] = {"i": idx, "b": b, "u": b * 2.0**-53, "purpose": purpose, "subject": subject, "outcome": outcome,
                                "event": at[k]}
        if len(row) > 5:
            facts = cast("Mapping[str, float | Fraction]", row[5])  # c, r (ints), pf, s, f (floats), load (a Fraction)
            d.update({key: (v if key in ("c", "r") else frac(v) if isinstance(v, Fraction) else float_pair(v)[0])
                      for key, v in facts.items()})
        rows.append(d)
    return rows


def _run(scene: Scene, steps: Iterable[str],
         sim: Simulation | None = None) -> tuple[Simulation, _Recorder, str | None, object, list[int]]:
    """Run *scene* with events and tape on; returns (sim, recorder, stop reason, start state dict, draw events)."""
    rec = _Recorder(steps)
    if sim is None:
        sim = scene.build_simulation(events=True, tape=True, reporters=[rec])
    else:
        if sim.events is None or sim.stream.tape is None:
            raise SceneError("a simulation recorded as a golden set or candidate needs events=True and tape=True")
        sim.reporters.append(rec)
    if sim.events or sim.started:
        raise SceneError("a simulation recorded as a golden set must not have run yet")
    sim.initialise(scene.iterations)
    reason = None
    fr = sim.effect("fracture")
    if fr is not None and fr.has_stop_rule():
        reason = sim.compress()
    sim.finish()
    assert sim.draw_events is not None  # events and tape are on
    return sim, rec, reason, sim.events_start, sim.draw_events


def build_files(scene: Scene, name: str | None = None, steps: Sequence[str] | None = None, sim: Simulation | None = None,
                verify: bool = True) -> dict[str, str]:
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

    Returns
    -------
    dict of str to str
        Every file of the set by its path in the folder (``golden.json``,
        ``tape.jsonl``, ``events.jsonl``, ``curves.json``, ``state.json``,
        ``start.json``, ``snapshots/<step>.json``), the manifest listing the
        SHA-256 of every other one.

    Raises
    ------
    triclast.errors.SceneError
        A snapshot step the run never reaches, or a *sim* that has run or records no events or tape.

    Examples
    --------
    >>> from triclast.golden.format import sha256_text
    >>> from triclast.scene import Scene
    >>> files = build_files(Scene(nx=2, ny=2, iterations=2, seed=3, fracture=False))
    >>> sorted(files)  # doctest: +NORMALIZE_WHITESPACE
    ['curves.json', 'events.jsonl', 'golden.json', 'snapshots/i0000.json', 'snapshots/i0001.json',
     'snapshots/i0002.json', 'start.json', 'state.json', 'tape.jsonl']
    >>> json.loads(files["golden.json"])["files"]["state.json"] == sha256_text(files["state.json"])
    True
    """
    from triclast.runfolder import versions

    if steps is None:
        steps = default_steps(scene.iterations, scene.passes if scene.fracture else 0)
    else:
        # a step the run never reaches would silently be missing from the set
        for s in steps:
            kind, n = parse_step(s)
            if kind == "i" and n > scene.iterations:
                raise SceneError(f"snapshot step {s}: the run has {scene.iterations} iterations")
            if kind == "p" and (not scene.fracture or (scene.passes is None and not (scene.max_stress or scene.max_triangles))):
                raise SceneError(f"snapshot step {s}: the run has no compression passes")
            if kind == "p" and (n < 1 or (scene.passes is not None and n > scene.passes)):
                raise SceneError(f"snapshot step {s}: passes run from p1 to p{scene.passes}")
    for s in steps:
        parse_step(s)
    sim, rec, reason, start, at = _run(scene, steps, sim)
    st = sim.state
    assert sim.events is not None and sim.stream.tape is not None  # _run checked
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
    files: dict[str, str] = {}
    files["tape.jsonl"] = "".join(dumps_line(r) + "\n" for r in tape_rows(sim.stream.tape, at))
    files["events.jsonl"] = "".join(dumps_line(e) + "\n" for e in events)
    files["curves.json"] = dumps({
        "initialisation": rec.init_rows,
        "passes": rec.passes,
        "compression": rec.points,
        "grading": {str(g.generation): g.count_sample for g in grading(st) if g.count_sample},
    })
    stream = sim.stream if sim.stream.initial_state is not None else None
    files["state.json"] = dumps(state_to_dict(st, stream))
    files["start.json"] = dumps(start)
    snap_list: list[SnapshotEntry] = []
    for label, ev_i, drawn, d in sorted(rec.snapshots):
        path = f"snapshots/{label}.json"
        files[path] = dumps(d)
        snap_list.append({"step": label, "file": path, "event": ev_i, "draws": drawn, "sha256": d["sha256"]})
    fr = sim.effect("fracture")
    init = sim.stream.initial_state or {"state": None, "inc": None}
    manifest: Manifest = {
        "format": GOLDEN_FORMAT,
        "version": GOLDEN_VERSION,
        "contract": CONTRACT_VERSION,
        "name": name,
        "versions": versions(load=True),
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
        "files": {p: sha256_text(files[p]) for p in sorted(files)},
    }
    files["golden.json"] = dumps(manifest)
    return files


def generate(scene: Scene, out: str | Path, name: str | None = None, steps: Sequence[str] | None = None, force: bool = False,
             sim: Simulation | None = None, verify: bool = True) -> Manifest:
    """Run *scene* and write its golden set to the folder *out*; returns the manifest.

    The folder is written whole or not at all (a temporary sibling folder
    renamed at the end).  An existing non-empty *out* is an error unless
    *force*.  Same scene and seed give byte-identical files.  *sim* and
    *verify* as in :func:`build_files`.

    Parameters
    ----------
    scene : triclast.scene.Scene
        The scene to run.
    out : str or pathlib.Path
        The set's folder.
    name : str or None
        The set's name (a suite name or a scene file's stem).
    steps : sequence of str or None
        Snapshot steps; None: :func:`default_steps`.
    force : bool
        Replace what an earlier golden set or run wrote in *out* (nothing else).
    sim : triclast.simulation.Simulation or None
        Record this simulation instead of the scene's own.
    verify : bool
        Replay and check the event log (:func:`build_files`).

    Returns
    -------
    Manifest
        The set's golden.json.

    Raises
    ------
    triclast.errors.OutputError
        *out* holds files triclast did not write, or cannot be written.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.scene import Scene
    >>> sc = Scene(nx=2, ny=2, iterations=2, seed=3, fracture=False)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     man = generate(sc, Path(d) / "g")
    ...     again = generate(sc, Path(d) / "g", force=True)   # the same scene and seed: the same files
    ...     names = sorted(p.name for p in (Path(d) / "g").iterdir())
    >>> man == again, names[:3]
    (True, ['curves.json', 'events.jsonl', 'golden.json'])
    """
    from triclast.io import atomic_path, make_folder
    from triclast.runfolder import clear_output, output_path, remove_entries

    out = output_path(out)
    clear_output(out, force)  # before the run: a refused folder costs nothing
    files = build_files(scene, name=name, steps=steps, sim=sim, verify=verify)
    make_folder(out.parent)
    try:
        tmp = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name[:200]}.", suffix=".tmp"))
    except OSError as exc:
        raise OutputError(f"cannot write {out}: {exc.strerror or exc}") from None
    try:
        for rel, text in files.items():
            with atomic_path(tmp / rel) as p:
                p.write_text(text)
        os.chmod(tmp, 0o777 & ~UMASK)
        # only what an earlier golden set (or run) wrote is removed; anything else refuses, untouched
        remove_entries(out, clear_output(out, force))
        if out.exists():
            try:
                out.rmdir()
            except OSError as exc:
                raise OutputError(f"cannot replace {out}: {exc.strerror or exc}") from None
        try:
            os.replace(tmp, out)
        except OSError as exc:
            raise OutputError(f"cannot write {out}: {exc.strerror or exc}") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    manifest: Manifest = json.loads(files["golden.json"])  # the manifest build_files made
    return manifest


