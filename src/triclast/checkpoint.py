"""Checkpoints: an interrupted run continues where it stopped, exactly.

A compression of a large sample runs for minutes to hours; Ctrl-C, a
scheduler's SIGTERM or a lost machine must not cost all of it.  A
checkpoint file holds everything a run needs to go on as if it had never
stopped:

- the state and the stream's position, as a version-1 state file body
  (:doc:`/formats`), so the triangles, constraints and unstable list
  are exactly those of the moment it was written;
- the fracture effect's progress (:meth:`triclast.effects.fracture.Fracture.progress`):
  the stress ramp, the compression curve so far, the pass summaries;
- the results of the stages that are already finished (for ``triclast
  paper``: the initialisation, figure 4's study, the implicit model), so a
  resumed run skips them.

It is written between passes only (a pass half done is not a state a run
can continue from), atomically, every ``every`` seconds and when the run is
asked to stop.  :class:`triclast.interrupts.Interrupts` turns the first SIGINT or SIGTERM into
such a request while a compression runs: the pass under way finishes, the
checkpoint is written, and only then does the run stop with
``KeyboardInterrupt`` (:class:`Stopped`).  A second signal, or a pass that
has not ended :attr:`triclast.interrupts.Interrupts.GRACE` seconds after the first, stops at once
(the last checkpoint written stays valid).

A run resumed from a checkpoint writes byte-identical data files to the
uninterrupted run (``tests/test_checkpoint.py`` checks it); only timings and
the coordination cache's work counters differ.

Examples
--------
>>> import tempfile, pathlib
>>> from triclast.scene import Scene
>>> scene = Scene.from_dict({"sample": {"nx": 3, "ny": 3}, "run": {"iterations": 20},
...                          "effects": {"fracture": True}, "fracture": {"m": 3, "a": 3, "max_triangles": 40}})
>>> sim = scene.build_simulation(); sim.initialise(20); _ = sim.compress(passes=3)
>>> tmp = tempfile.TemporaryDirectory(); path = pathlib.Path(tmp.name) / "checkpoint.json"
>>> save(path, sim, command="example", scene=scene)
>>> back = resume_simulation(load(path), scene)
>>> back.effect("fracture").passes, len(back.state) == len(sim.state)
(3, True)
>>> sim.compress() == back.compress(), sim.state.tris.keys() == back.state.tris.keys()
(True, True)
>>> tmp.cleanup()
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import IO, Any, NotRequired, TypedDict, cast

from triclast.effects.fracture import FractureProgress
from triclast.errors import OutputError, StateFormatError
from triclast.interrupts import Interrupts
from triclast.io import StateDict, read_json, state_from_dict, state_to_dict, stream_from_dict, write_json
from triclast.kernel.protocol import Kernel
from triclast.rng import Stream
from triclast.scene import Scene
from triclast.simulation import Reporter, Simulation

__all__ = ["FILE", "FORMAT", "VERSION", "CheckpointDict", "Stopped", "Checkpointer", "StopWhenAsked", "Journal",
           "JournalPosition", "save", "load",
           "resume_simulation", "payload", "body_hash", "check_meaning"]

#: the checkpoint's name in the output folder of an unfinished run (``paper`` and ``init``)
#: the checkpoint's name in a run folder
FILE = "checkpoint.json"
#: the ``format`` of a checkpoint file
FORMAT = "triclast-checkpoint"
#: 2: the whole body is hashed (``sha256``); version 1 hashed only the state
VERSION = 2


class CheckpointDict(TypedDict):
    """A checkpoint's body (``triclast-checkpoint``, version 2; :doc:`/formats`).

    ``sha256`` is there once written (:func:`save`); ``path``, the file it
    was read from, only in what :func:`load` returns (it is not hashed).
    Every other key is the checkpoint file's key of that name:
    :doc:`/formats` ("Checkpoints") says what each holds.

    Attributes
    ----------
    format : str
        :data:`FORMAT`, ``"triclast-checkpoint"``.
    version : int
        :data:`VERSION`, the checkpoint format's version.
    command : str
        The command that wrote it, ``"paper"`` or ``"init"``.
    scene : dict
        The run's scene, :meth:`~triclast.scene.Scene.to_dict`.
    options : dict
        The command's own options.
    stages : dict
        The results of the run's finished stages.
    iteration : int
        The initialisation iterations done.
    state : StateDict
        The state between two passes, with its stream's position.
    fracture : FractureProgress or None
        The compression's progress; None without a fracture effect.
    written : str
        When it was written, local time, ``%Y-%m-%dT%H:%M:%S%z``.
    kernel : dict, optional
        The geometry kernel's summary so far
        (:meth:`~triclast.kernel.protocol.Kernel.summary`).
    next_draw : int or None, optional
        The 53-bit value the stream draws next (None for a scripted stream):
        :func:`check_meaning` checks it against the state's ``rng``.
    sha256 : str, optional
        SHA-256 of the body without ``sha256`` and ``path`` (:func:`body_hash`).
    path : str, optional
        The file it was read from, in what :func:`load` returns only.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> scene = Scene(nx=3, ny=3, iterations=2)
    >>> sim = scene.build_simulation(); sim.initialise(2)
    >>> body = payload(sim, command="init", scene=scene)
    >>> set(body) <= set(CheckpointDict.__annotations__), body["iteration"], body["fracture"]["ramp"]["passes"]
    (True, 2, 0)
    """

    format: str
    version: int
    command: str
    scene: dict[str, dict[str, object]]
    options: dict[str, object]
    stages: dict[str, object]
    iteration: int
    state: StateDict
    fracture: FractureProgress | None
    written: str
    kernel: NotRequired[dict[str, object]]
    next_draw: NotRequired[int | None]
    sha256: NotRequired[str]
    path: NotRequired[str]


def payload(sim: Simulation, *, command: str, scene: Scene, stages: dict[str, object] | None = None,
            options: dict[str, object] | None = None) -> CheckpointDict:
    """The JSON-ready body of a checkpoint of *sim* (between passes or iterations), without its hash.

    Parameters
    ----------
    sim : Simulation
        The run, between two iterations or passes.
    command : str
        The command that runs (a resume must be the same command).
    scene : Scene
        The run's scene (recorded whole: a resume rebuilds its effects).
    stages : dict, optional
        Results of the stages already finished (``triclast paper``'s).
    options : dict, optional
        The command's options that a resume must keep.

    Returns
    -------
    CheckpointDict
        The body: the exact state and the stream's position (a state file's
        body), the fracture effect's progress, the kernel's counts and the
        stream's next draw (:func:`check_meaning` checks it).

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> scene = Scene(nx=3, ny=3, iterations=6, m=3, a=3)
    >>> sim = scene.build_simulation(); sim.initialise(6); _ = sim.compress(2)
    >>> body = payload(sim, command="example", scene=scene, stages={"init": "done"})
    >>> body["format"], body["version"], body["fracture"]["ramp"]["passes"], body["stages"]
    ('triclast-checkpoint', 2, 2, {'init': 'done'})
    """
    fracture = sim.effect("fracture")
    return {
        "format": FORMAT,
        "version": VERSION,
        "command": command,
        "scene": scene.to_dict(),
        "options": options or {},
        "stages": stages or {},
        "iteration": sim.iteration,
        "state": state_to_dict(sim.state.exact(), sim.stream),
        "fracture": fracture.progress() if fracture is not None else None,
        "written": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        # the kernel's counts so far (a Shapely kernel's decisions and fallbacks), so that a resumed run counts the whole run
        "kernel": sim.state.kernel.summary(),
        # the draw the stream gives next: ties rng.drawn to the stream itself (see check_meaning)
        "next_draw": _next_draw(sim.stream),
    }


def _next_draw(stream: Stream) -> int | None:
    """The 53-bit value *stream* would draw next, without drawing it (None for a scripted stream)."""
    snap = stream.snapshot()
    pcg = snap["pcg64"]
    if pcg is None:
        return None
    return Stream(state={"state": pcg["state"], "inc": pcg["inc"]}, drawn=snap["drawn"]).bits("checkpoint", None)


def body_hash(d: Mapping[str, object]) -> str:
    """SHA-256 of a checkpoint body without its ``sha256`` and ``path`` entries, as JSON reads it back (sorted keys, no spaces).

    The whole checkpoint is covered, not only its state: a truncated
    compression curve, an edited scene or option would otherwise resume
    into a run reported complete with wrong results.

    Parameters
    ----------
    d : mapping
        The body (what :func:`payload` gives, or a file read back).

    Returns
    -------
    str
        64 hexadecimal digits.

    Examples
    --------
    >>> h = body_hash({"a": 1, "b": [1.5]})
    >>> h == body_hash({"b": [1.5], "a": 1, "sha256": h, "path": "x"}), h == body_hash({"a": 2, "b": [1.5]}), len(h)
    (True, False, 64)
    """
    body = {k: v for k, v in d.items() if k not in ("sha256", "path")}
    # through JSON and back, so that the hash of what is saved equals the hash of what is read
    text = json.dumps(json.loads(json.dumps(body)), sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


def save(path: str | Path, sim: Simulation, *, command: str, scene: Scene, stages: dict[str, object] | None = None,
         options: dict[str, object] | None = None) -> None:
    """Write a checkpoint of *sim* to *path* atomically, with the hash of its whole body.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (in a run folder: :data:`FILE`).
    sim : Simulation
        The run, between two iterations or passes.
    command : str
        The command that runs.
    scene : Scene
        The run's scene.
    stages : dict, optional
        Results of the stages already finished.
    options : dict, optional
        The command's options that a resume must keep.

    Returns
    -------
    None

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> from triclast.scene import Scene
    >>> scene = Scene(nx=3, ny=3, iterations=2)
    >>> sim = scene.build_simulation(); sim.initialise(2)
    >>> tmp = tempfile.TemporaryDirectory(); path = pathlib.Path(tmp.name) / FILE
    >>> save(path, sim, command="init", scene=scene)
    >>> body = json.loads(path.read_text()); body["sha256"] == body_hash(body)
    True
    >>> tmp.cleanup()
    """
    body = payload(sim, command=command, scene=scene, stages=stages, options=options)
    body["sha256"] = body_hash(body)
    write_json(path, body)


def load(path: str | Path) -> CheckpointDict:
    """Read a checkpoint file; StateFormatError (one line naming the file) when it is not one.

    The hash of the whole body must match: any edit or truncation is
    refused; then what it holds must make sense (:func:`check_meaning`).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    CheckpointDict
        Its body, with ``path`` added.

    Raises
    ------
    StateFormatError
        When the file is missing, is not a checkpoint of this version, or
        its contents do not match their hash or one another.

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> from triclast.scene import Scene
    >>> scene = Scene(nx=3, ny=3, iterations=2)
    >>> sim = scene.build_simulation(); sim.initialise(2)
    >>> tmp = tempfile.TemporaryDirectory(); path = pathlib.Path(tmp.name) / FILE
    >>> save(path, sim, command="init", scene=scene)
    >>> load(path)["iteration"]
    2
    >>> _ = path.write_text(path.read_text().replace('"iteration": 2', '"iteration": 1'))
    >>> load(path)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: ...: the checkpoint's contents do not match its sha256 (file altered or truncated); ...
    >>> tmp.cleanup()
    """
    path = Path(path)
    d = read_json(path, missing="no checkpoint here (the run finished, or stopped before writing one)")
    if not isinstance(d, dict) or d.get("format") != FORMAT:
        raise StateFormatError(f"{path}: not a triclast checkpoint (format must be {FORMAT!r})")
    if d.get("version") != VERSION:
        raise StateFormatError(f"{path}: checkpoint version {d.get('version')!r} is not supported (this triclast reads {VERSION}); "
                               "start the run again with --force")
    if not isinstance(d.get("sha256"), str):
        raise StateFormatError(f"{path}: the checkpoint holds no sha256 of its contents; start the run again with --force")
    if d["sha256"] != body_hash(d):
        raise StateFormatError(f"{path}: the checkpoint's contents do not match its sha256 (file altered or truncated); "
                               "start the run again with --force")
    for key, kind in (("scene", dict), ("stages", dict), ("state", dict), ("iteration", int), ("command", str)):
        if not isinstance(d.get(key), kind) or isinstance(d.get(key), bool):
            raise StateFormatError(f"{path}: checkpoint key {key!r} is missing or not a {kind.__name__}")
    d["path"] = str(path)
    # the keys a resume reads are checked above, and the whole body is what save() wrote (its hash matched)
    cp = cast(CheckpointDict, d)
    check_meaning(cp, path)
    return cp


def _finite(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0


def check_meaning(cp: CheckpointDict, where: str | Path = "checkpoint") -> None:
    """StateFormatError unless the checkpoint's parts agree with one another, as a run writes them.

    Its hash says it is the file save() wrote; a body edited and rehashed
    would still resume into a run reported complete with wrong results.
    So what it holds is checked by its meaning: the stream's position
    gives the draw recorded beside it (``next_draw``), the iteration lies
    in the scene's initialisation, and the compression's progress holds
    together: one summary per pass, one curve point per completed level,
    each point its pass's stress and count, the stresses positive, finite
    and rising, and the last count the state's.

    Parameters
    ----------
    cp : CheckpointDict
        The body.
    where : str or pathlib.Path
        Its file, for the message.

    Returns
    -------
    None

    Raises
    ------
    StateFormatError
        Naming the first part that disagrees.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> scene = Scene(nx=3, ny=3, iterations=6, m=3, a=3)
    >>> sim = scene.build_simulation(); sim.initialise(6); _ = sim.compress(2)
    >>> body = payload(sim, command="example", scene=scene)
    >>> check_meaning(body)
    >>> body["iteration"] = 7
    >>> check_meaning(body)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: checkpoint: iteration 7 is not one of the scene's 6 iterations; the checkpoint was altered (...)
    """
    def bad(what: str) -> StateFormatError:
        return StateFormatError(f"{where}: {what}; the checkpoint was altered (start the run again with --force)")

    state = cp["state"]
    stream = stream_from_dict(state, where=where) if state.get("rng") is not None else None
    if stream is not None and "next_draw" in cp and cp["next_draw"] is not None and _next_draw(stream) != cp["next_draw"]:
        raise bad(f"rng.drawn = {stream.drawn} is not where the stream stood (its next draw is not the one recorded)")
    run = cp["scene"].get("run", {}) if isinstance(cp["scene"], dict) else {}
    iterations = run.get("iterations") if isinstance(run, dict) else None
    if cp["iteration"] < 0 or (isinstance(iterations, int) and cp["iteration"] > iterations):
        raise bad(f"iteration {cp['iteration']} is not one of the scene's {iterations} iterations")
    progress = cp.get("fracture")
    if progress is None:
        return
    try:
        # JSON as a hand may have edited it: every key and type is checked below (a KeyError or TypeError is "malformed")
        ramp = cast("dict[str, Any]", progress["ramp"])
        history = cast("list[dict[str, Any]]", progress["history"])
        curve = cast("list[dict[str, Any]]", ramp["curve"])
        if ramp["stress"] is not None and not _finite(ramp["stress"]):
            raise bad(f"the stress ramp stands at {ramp['stress']!r}, not a stress > 0")
        if ramp["passes"] != len(history):
            raise bad(f"the ramp counts {ramp['passes']} passes and the history holds {len(history)}")
        done = [h for h in history if h["level_complete"]]
        if not ramp["level"] == len(curve) == len(done):
            raise bad(f"the ramp counts {ramp['level']} levels, the curve holds {len(curve)} points and the history "
                      f"{len(done)} completed levels")
        last = 0.0
        for k, h in enumerate(history, 1):
            if h["pass"] != k:
                raise bad(f"pass {k} of the history is numbered {h['pass']!r}")
            st = h["stress"]
            if st is not None and (not _finite(st) or st < last):
                raise bad(f"pass {k} ran at the stress {st!r}, not a finite stress at or above the one before")
            last = st if st is not None else last
        for p, h in zip(curve, done):
            if p["pass"] != h["pass"] or p["stress"] != h["stress"] or p["triangles"] != h["triangles"]:
                raise bad(f"curve point {p.get('level')!r} is not the level its pass {h['pass']} completed")
        if history and history[-1]["triangles"] != len(state["triangles"]):
            raise bad(f"the last pass left {history[-1]['triangles']} triangles and the state holds {len(state['triangles'])}")
        if ramp["fractures"] != sum(h["fractures"] for h in history):
            raise bad("the ramp's fractures are not the sum of the passes'")
    except (KeyError, TypeError, IndexError, AttributeError):
        raise bad("the compression's progress is malformed") from None


def resume_simulation(checkpoint: CheckpointDict, scene: Scene, reporters: Sequence[Reporter] = (),
                      kernel: Kernel | None = None) -> Simulation:
    """The simulation a checkpoint describes, ready to go on.

    The state keeps its recorded constraints and unstable list
    (:meth:`triclast.simulation.Simulation.resume`: recording them afresh
    could pick other blockers and change what R10 vacates), the stream
    goes on from its position (R14), and the fracture effect from its
    progress.

    Parameters
    ----------
    checkpoint : CheckpointDict
        What :func:`load` read.
    scene : Scene
        The run's scene: its effects are built from it.
    reporters : sequence of Reporter
        The resumed run's reporters (their own ``restore`` is the caller's).
    kernel : triclast.kernel.protocol.Kernel, optional
        The geometry of the resumed run (default the exact kernel).

    Returns
    -------
    Simulation
        The run as it stood when the checkpoint was written.

    Raises
    ------
    StateFormatError
        When the fracture progress or the kernel's counts are malformed.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> scene = Scene(nx=3, ny=3, iterations=6, m=3, a=3)
    >>> sim = scene.build_simulation(); sim.initialise(6); _ = sim.compress(2)
    >>> back = resume_simulation(payload(sim, command="example", scene=scene), scene)
    >>> _ = sim.compress(3), back.compress(3)
    >>> back.effect("fracture").passes, back.state.tris.keys() == sim.state.tris.keys()
    (5, True)
    """
    where = checkpoint.get("path", "checkpoint")
    state = state_from_dict(checkpoint["state"], where=where)
    if kernel is not None:
        state = state.copy(kernel)
    counts = checkpoint.get("kernel")
    if counts is not None:
        try:
            state.kernel.add_counts(counts)
        except (AttributeError, ValueError) as exc:
            raise StateFormatError(f"{where}: the kernel's counts are malformed ({exc})") from None
    stream = stream_from_dict(checkpoint["state"], where=where)
    sim: Simulation = scene.build_simulation(state=state, stream=stream, reporters=reporters)
    # Constraints and the unstable list come from the file; recording them
    # afresh (Simulation.start) could pick other blockers and change R10.
    sim.resume(iteration=checkpoint["iteration"])
    fracture = sim.effect("fracture")
    progress = checkpoint.get("fracture")
    if fracture is not None and progress is not None:
        try:
            fracture.restore(progress)
        except (KeyError, TypeError, ValueError) as exc:
            raise StateFormatError(f"{where}: the fracture progress is malformed ({exc})") from None
    return sim


class JournalPosition(TypedDict):
    r"""How much of a :class:`Journal` a checkpoint covers: its length in bytes and the SHA-256 of those bytes.

    Attributes
    ----------
    bytes : int
        The journal's length so far, in bytes.
    sha256 : str
        The SHA-256 of those bytes, lowercase hex.

    Examples
    --------
    >>> import hashlib, pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory()
    >>> j = Journal.create(pathlib.Path(tmp.name) / "rows.part", "a,b\n")
    >>> j.position() == JournalPosition(bytes=4, sha256=hashlib.sha256(b"a,b\n").hexdigest())
    True
    >>> j.close(); tmp.cleanup()
    """

    bytes: int
    sha256: str


class Journal:
    r"""A text file written as the run goes, so that a checkpoint names its length instead of holding its lines.

    A run's history (a layer profile's row per iteration, a tape's row per
    draw) grows without bound; a checkpoint that held it would take longer
    to write the longer the run, and a stop asked for by SIGTERM must not
    (it is written within a grace period).  So the history goes to a
    journal: lines are appended to a file of the run folder (``NAME.part``)
    as they are made, handed to the operating system every *every* seconds
    and whenever the journal is asked where it stands (:meth:`position`:
    its length and the SHA-256 of its bytes so far, kept up to date as it
    grows: O(1) at a stop).  A resumed run reopens it at that position
    (:meth:`reopen`: the bytes must hash as recorded; anything written
    after the checkpoint is cut off) and appends on; a run that completes
    renames it to its final name (:meth:`finish`), whole, in one step.

    Made by :meth:`create` or :meth:`reopen`, not directly.

    Parameters
    ----------
    path : pathlib.Path
        The journal's file.
    fh : binary file
        It, open for writing at its end.
    digest : hashlib hash object
        The SHA-256 of its bytes so far.
    size : int
        Its length so far, in bytes.
    every : float
        Seconds between two hand-overs to the operating system.
    clock : callable
        The clock those seconds are read from.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> j = Journal.create(d / "rows.csv.part", "a,b\n")
    >>> j.write("1,2\n"); at = j.position()
    >>> j.write("3,4\n"); j.close()            # a stop after the checkpoint: the line is cut off again
    >>> j = Journal.reopen(d / "rows.csv.part", at); j.write("5,6\n"); _ = j.finish(d / "rows.csv")
    >>> (d / "rows.csv").read_text()
    'a,b\n1,2\n5,6\n'
    >>> tmp.cleanup()
    """

    def __init__(self, path: Path, fh: IO[bytes], digest: Any, size: int, every: float = 1.0,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.path = path
        self._fh = fh
        self._digest = digest
        self.bytes = size
        self._buf: list[str] = []
        self.every = every
        self.clock = clock
        self._last = clock()

    @classmethod
    def create(cls, path: str | Path, head: str = "", every: float = 1.0) -> Journal:
        r"""A new journal at *path* (replacing one there), starting with *head*.

        Parameters
        ----------
        path : str or pathlib.Path
            Its file (a regular file or nothing: :func:`triclast.paths.check_target`).
        head : str
            Its first text (a CSV header), handed to the file system at once.
        every : float
            Seconds between two hand-overs to the operating system.

        Returns
        -------
        Journal
            The journal, open at its end.

        Raises
        ------
        OutputError
            When the file cannot be written.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "rows.part"
        >>> j = Journal.create(p, "a,b\n", every=3600)
        >>> j.write("1,2\n"); p.read_text(), j.bytes            # the row waits for the next flush
        ('a,b\n', 4)
        >>> j.close(); p.read_text(); tmp.cleanup()
        'a,b\n1,2\n'
        """
        from triclast.paths import check_target

        path = check_target(path)
        try:
            fh = open(path, "wb")
        except OSError as exc:
            raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
        j = cls(path, fh, hashlib.sha256(), 0, every)
        if head:
            j.write(head)
            j.flush()
        return j

    @classmethod
    def reopen(cls, path: str | Path, at: JournalPosition, every: float = 1.0) -> Journal:
        r"""The journal at *path* as it stood at *at* (what :meth:`position` gave): a resumed run appends from there.

        Anything written after *at* (the lines of a run after its last
        checkpoint) is cut off: the resumed run writes them again.

        Parameters
        ----------
        path : str or pathlib.Path
            Its file.
        at : JournalPosition
            Where the checkpoint recorded it stood.
        every : float
            Seconds between two hand-overs to the operating system.

        Returns
        -------
        Journal
            The journal, open at *at*.

        Raises
        ------
        StateFormatError
            When the file is missing, shorter, or its first ``at["bytes"]``
            bytes do not hash as recorded.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "rows.part"
        >>> j = Journal.create(p, "a\n"); at = j.position(); j.write("b\n"); j.close()
        >>> j = Journal.reopen(p, at); j.close(); p.read_text()
        'a\n'
        >>> Journal.reopen(p, {"bytes": 2, "sha256": "0" * 64})  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        triclast.errors.StateFormatError: ...rows.part: does not hold what the checkpoint recorded of it (altered or cut short); ...
        >>> tmp.cleanup()
        """
        from triclast.paths import check_target, regular_file

        path = regular_file(check_target(path), "journal")
        n, want = at.get("bytes"), at.get("sha256")
        if isinstance(n, bool) or not isinstance(n, int) or n < 0 or not isinstance(want, str):
            raise StateFormatError(f"{path}: the checkpoint's journal position is malformed")
        digest = hashlib.sha256()
        try:
            fh = open(path, "r+b")
        except FileNotFoundError:
            raise StateFormatError(f"{path}: missing (the checkpoint's journal); start the run again with --force") from None
        except OSError as exc:
            raise OutputError(f"cannot open {path}: {exc.strerror or exc}") from None
        left = n
        while left:
            chunk = fh.read(min(left, 1 << 20))
            if not chunk:
                break
            digest.update(chunk)
            left -= len(chunk)
        if left or digest.hexdigest() != want:
            fh.close()
            raise StateFormatError(f"{path}: does not hold what the checkpoint recorded of it (altered or cut short); "
                                   "start the run again with --force")
        fh.truncate(n)  # lines a run wrote after its last checkpoint: the resumed run writes them again
        fh.seek(n)
        return cls(path, fh, digest, n, every)

    @staticmethod
    def detach_snapshot(path: str | Path, final: str | Path) -> None:
        r"""Make *final* a file of its own when it is a :meth:`snapshot` link to the journal *path*.

        A resumed run appends to the journal; *final* must keep what the stop
        left (it goes with the stop's state.json) until the run completes.
        Done once, when a run resumes: a copy, written under a temporary name.

        Parameters
        ----------
        path : str or pathlib.Path
            The journal's file.
        final : str or pathlib.Path
            The snapshot (nothing is done when it is another file or absent).

        Returns
        -------
        None

        Examples
        --------
        >>> import os, pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
        >>> j = Journal.create(d / "rows.part", "a\n"); _ = j.snapshot(d / "rows.csv"); j.close()
        >>> os.path.samefile(d / "rows.part", d / "rows.csv")
        True
        >>> Journal.detach_snapshot(d / "rows.part", d / "rows.csv")
        >>> os.path.samefile(d / "rows.part", d / "rows.csv"), (d / "rows.csv").read_text()
        (False, 'a\n')
        >>> tmp.cleanup()
        """
        import shutil

        from triclast.io import atomic_path

        try:
            if not os.path.samefile(path, final):
                return
        except FileNotFoundError:
            return
        except OSError as exc:
            raise OutputError(f"cannot read {final}: {exc.strerror or exc}") from None
        with atomic_path(final) as tmp:
            shutil.copyfile(path, tmp)

    def write(self, text: str) -> None:
        r"""Append *text*; handed to the file system every ``every`` seconds.

        Parameters
        ----------
        text : str
            Whole lines, as the history makes them.

        Returns
        -------
        None

        Raises
        ------
        OutputError
            When a hand-over to the file system fails.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "rows.part"
        >>> j = Journal.create(p, every=0)                         # every write handed over at once
        >>> j.write("1\n"); p.read_text()
        '1\n'
        >>> j.close(); tmp.cleanup()
        """
        self._buf.append(text)
        if self.clock() - self._last >= self.every:
            self.flush()

    def flush(self) -> None:
        r"""Hand what was written so far to the file system (and to the running SHA-256).

        Returns
        -------
        None

        Raises
        ------
        OutputError
            When the file cannot be written.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "rows.part"
        >>> j = Journal.create(p, every=3600); j.write("1\n")
        >>> j.flush(); p.read_text(), j.bytes
        ('1\n', 2)
        >>> j.close(); tmp.cleanup()
        """
        if self._buf:
            data = "".join(self._buf).encode()
            self._buf = []
            try:
                self._fh.write(data)
                self._fh.flush()
            except OSError as exc:
                raise OutputError(f"cannot write {self.path}: {exc.strerror or exc}") from None
            self._digest.update(data)
            self.bytes += len(data)
        self._last = self.clock()

    def position(self) -> JournalPosition:
        r"""Where the journal stands, everything written so far flushed: what a checkpoint records.

        Returns
        -------
        JournalPosition
            Its length and the SHA-256 of its bytes.

        Examples
        --------
        >>> import hashlib, pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory()
        >>> j = Journal.create(pathlib.Path(tmp.name) / "rows.part", every=3600); j.write("1\n")
        >>> j.position() == {"bytes": 2, "sha256": hashlib.sha256(b"1\n").hexdigest()}
        True
        >>> j.close(); tmp.cleanup()
        """
        self.flush()
        return {"bytes": self.bytes, "sha256": self._digest.hexdigest()}

    def close(self) -> None:
        r"""Flush and close the file (nothing when it is closed already).

        Returns
        -------
        None

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "rows.part"
        >>> j = Journal.create(p, every=3600); j.write("1\n"); j.close(); j.close()
        >>> p.read_text()
        '1\n'
        >>> tmp.cleanup()
        """
        if not self._fh.closed:
            self.flush()
            self._fh.close()

    def snapshot(self, final: str | Path) -> Path:
        r"""The journal as it stands, also at *final*: a hard link (a copy where the file system has none), in O(1).

        Written as every file is: under a temporary name beside *final*,
        renamed over it.  A resumed run calls :meth:`detach_snapshot`, so that
        nothing appended later changes it in place.

        Parameters
        ----------
        final : str or pathlib.Path
            Where the snapshot goes.

        Returns
        -------
        pathlib.Path
            *final*.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
        >>> j = Journal.create(d / "rows.part", every=3600); j.write("1\n")
        >>> j.snapshot(d / "rows.csv").read_text()
        '1\n'
        >>> j.close(); tmp.cleanup()
        """
        import shutil

        from triclast.io import atomic_path

        self.flush()
        final = Path(final)
        with atomic_path(final) as tmp:
            tmp.unlink()
            try:
                os.link(self.path, tmp)
            except OSError:
                shutil.copyfile(self.path, tmp)
        return final

    def finish(self, final: str | Path) -> Path:
        r"""Close the journal and rename it to *final* (a regular file or nothing there): the whole file appears at once.

        Parameters
        ----------
        final : str or pathlib.Path
            The finished file's path.

        Returns
        -------
        pathlib.Path
            *final*.

        Raises
        ------
        OutputError
            When the rename fails.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
        >>> j = Journal.create(d / "rows.part", "a\n")
        >>> j.finish(d / "rows.csv").read_text(), (d / "rows.part").exists()
        ('a\n', False)
        >>> tmp.cleanup()
        """
        from triclast.paths import check_target

        self.close()
        final = check_target(final)
        try:
            os.replace(self.path, final)
        except OSError as exc:
            raise OutputError(f"cannot write {final}: {exc.strerror or exc}") from None
        return final


class Stopped(KeyboardInterrupt):
    """A run stopped on request between two iterations or passes: its state is whole (not caught mid-move).

    A ``KeyboardInterrupt``, so that whatever stops on Ctrl-C stops on it too.

    Examples
    --------
    >>> issubclass(Stopped, KeyboardInterrupt), str(Stopped("stopped by SIGTERM"))
    (True, 'stopped by SIGTERM')
    """


class Checkpointer(Reporter):
    """Write a checkpoint every *every* seconds of passes, and stop cleanly when asked.

    Parameters
    ----------
    write : callable
        ``write(sim)`` writes the checkpoint (the caller knows the stages).
    every : float
        Seconds between checkpoints (0: after every pass).
    interrupts : triclast.interrupts.Interrupts, optional
        When it holds a request, the checkpoint is written after the pass
        and ``KeyboardInterrupt`` stops the run.
    clock : callable
        The clock the seconds are read from.

    Examples
    --------
    >>> from triclast.scene import Scene
    >>> written = []
    >>> cp = Checkpointer(lambda sim: written.append(sim.effect("fracture").passes), every=0)
    >>> sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[cp])
    >>> sim.initialise(6); sim.compress(3)
    'passes'
    >>> written
    [1, 2, 3]
    """

    #: nothing: it writes what the caller's ``write`` takes from the simulation
    needs = ()

    def __init__(self, write: Callable[[Simulation], object], every: float = 60.0, interrupts: Interrupts | None = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.write = write
        self.every = every
        self.interrupts = interrupts
        self.clock = clock
        self.last = clock()

    def on_pass(self, sim: Simulation, summary: Mapping[str, object]) -> None:
        """Write a checkpoint when *every* seconds have passed since the last, or a stop was asked for; then stop if asked.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports (between two passes: a state a run
            can continue from).
        summary : mapping
            The pass's summary (not read).

        Returns
        -------
        None

        Raises
        ------
        Stopped
            After the checkpoint, when ``interrupts`` holds a request.

        Examples
        --------
        >>> import signal
        >>> from triclast.scene import Scene
        >>> written = []
        >>> with Interrupts() as stops, stops.deferred():
        ...     cp = Checkpointer(lambda sim: written.append(sim.effect("fracture").passes), every=3600, interrupts=stops)
        ...     sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[cp])
        ...     sim.initialise(6); _ = sim.compress(1); signal.raise_signal(signal.SIGTERM)
        ...     try:
        ...         sim.compress(5)
        ...     except Stopped as exc:
        ...         print(exc)
        stopped by SIGTERM after a checkpoint
        >>> written                                    # one pass after the request, and only then
        [2]
        """
        stop = self.interrupts is not None and self.interrupts.requested is not None
        if stop or self.clock() - self.last >= self.every:
            self.write(sim)
            self.last = self.clock()
        if stop:
            assert self.interrupts is not None  # stop says so
            raise Stopped(f"stopped by {self.interrupts.requested} after a checkpoint")


class StopWhenAsked(Reporter):
    """Stop a run at the next iteration or pass boundary once *interrupts* holds a request.

    What a command saves after ``KeyboardInterrupt`` is then a state between
    two iterations, never one caught half-way through a move.

    Parameters
    ----------
    interrupts : triclast.interrupts.Interrupts
        The context whose request stops the run.

    Examples
    --------
    >>> import signal
    >>> from triclast.scene import Scene
    >>> with Interrupts() as stops, stops.deferred():
    ...     sim = Scene(nx=3, ny=3, iterations=6).build_simulation(reporters=[StopWhenAsked(stops)])
    ...     sim.initialise(2); signal.raise_signal(signal.SIGTERM)
    ...     try:
    ...         sim.initialise(4)
    ...     except Stopped:
    ...         print("stopped after iteration", sim.iteration)
    stopped after iteration 3
    """

    #: nothing: it only reads its interrupts' request
    needs = ()

    def __init__(self, interrupts: Interrupts) -> None:
        self.interrupts = interrupts

    def _check(self) -> None:
        if self.interrupts.requested is not None:
            raise Stopped(f"stopped by {self.interrupts.requested}")

    def on_iteration(self, sim: Simulation) -> None:
        """Stop after the iteration when a stop was asked for.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.

        Returns
        -------
        None

        Raises
        ------
        Stopped
            When ``interrupts`` holds a request.

        Examples
        --------
        >>> from triclast.scene import Scene
        >>> with Interrupts() as stops:
        ...     sim = Scene(nx=3, ny=3).build_simulation()
        ...     StopWhenAsked(stops).on_iteration(sim)           # nothing asked: nothing happens
        ...     stops.requested is None
        True
        """
        self._check()

    def on_pass(self, sim: Simulation, summary: Mapping[str, object]) -> None:
        """Stop after the pass when a stop was asked for.

        Parameters
        ----------
        sim : Simulation
            The simulation that reports.
        summary : mapping
            The pass's summary (not read).

        Returns
        -------
        None

        Raises
        ------
        Stopped
            When ``interrupts`` holds a request.

        Examples
        --------
        >>> import signal
        >>> from triclast.scene import Scene
        >>> with Interrupts() as stops, stops.deferred():
        ...     sim = Scene(nx=3, ny=3, iterations=6, m=3, a=3).build_simulation(reporters=[StopWhenAsked(stops)])
        ...     sim.initialise(6); signal.raise_signal(signal.SIGTERM)
        ...     try:
        ...         sim.compress(4)
        ...     except Stopped as exc:
        ...         print(exc, "after pass", sim.effect("fracture").passes)
        stopped by SIGTERM after pass 1
        """
        self._check()
