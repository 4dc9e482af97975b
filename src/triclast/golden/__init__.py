"""Golden sets: a self-describing record of one triclast run, its reader, and the checks against it.

A golden set is a folder (format ``triclast-golden``, version 2; see
:doc:`/formats` for every field and a JSON Schema)::

    golden.json           manifest: scene, contract, versions, PCG64 state,
                          run summary, snapshot list, SHA-256 of every file
    tape.jsonl            every draw in contract order (R14), one per line
    events.jsonl          the event log, one event per line
    curves.json           initialisation curve, pass summaries, compression
                          curve (R18), final grading
    state.json            the final state (state format v1, :mod:`triclast.io`)
    start.json            the state before the first event
    snapshots/<step>.json states at chosen steps (``i0010``: after
                          initialisation iteration 10; ``p0004``: after
                          compression pass 4)

The package, by what each module holds:

- :mod:`.format`: names, the exact encodings, the line checks;
- :mod:`.record`: running a scene and writing its set
  (:func:`generate`, :func:`build_files`);
- :mod:`.replay`: rebuilding the states from the start and the event log,
  every move checked against the geometry (:class:`Replayer`);
- :mod:`.read`: reading a set (:func:`load`, :class:`Golden`);
- :mod:`.check`: comparing a candidate engine's files with a set
  (``triclast check``);
- :mod:`.ensemble_check`: comparing ensembles statistically;
- :mod:`.suite`: the built-in suite of named scenes.

Examples
--------
>>> import tempfile, pathlib
>>> from triclast.scene import Scene
>>> sc = Scene(nx=3, ny=3, iterations=4, seed=2, fracture=False)
>>> with tempfile.TemporaryDirectory() as d:
...     man = generate(sc, pathlib.Path(d) / "g")
...     g = load(pathlib.Path(d) / "g")
>>> g.scene.nx, g.seed, len(g.draws) == g.run["draws"], g.events[0]["k"]
(3, 2, True, 'remove')
>>> int(g.draws.b[0]) == g.stream().bits("remove", None)   # the PCG64 state replays the tape
True
>>> sorted(g.snapshots)
['i0000', 'i0001', 'i0002', 'i0004']
"""

from triclast.golden.format import (
    GOLDEN_FORMAT,
    GOLDEN_VERSION,
    default_steps,
    encode_event,
    frac,
    parse_step,
    step_label,
)
from triclast.golden.read import Draws, Golden, Snapshot, load
from triclast.golden.record import build_files, generate
from triclast.golden.replay import Replayer

__all__ = [
    "GOLDEN_FORMAT",
    "GOLDEN_VERSION",
    "Golden",
    "Draws",
    "Snapshot",
    "Replayer",
    "generate",
    "build_files",
    "load",
    "encode_event",
    "default_steps",
    "step_label",
    "parse_step",
    "frac",
]
