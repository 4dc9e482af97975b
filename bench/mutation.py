"""The machinery of the hand-written mutation runs under bench/ (one textual change to a copy of the package at a time).

A run's script lists its :class:`Mutant` rows and its stages (callables that
say whether the copy still passes); :func:`run` copies ``src/`` and
``tests/`` to a temporary folder, checks that the unmutated copy passes every
stage (else no kill means anything), then applies each mutant in turn and
runs the stages in order until one fails (the mutant is *killed* there).

A mutant whose text does not occur exactly once in its file is STALE (the
code changed: update the mutant).  A mutant marked equivalent (its row
carries the reason) that a stage kills is counted apart: it was not
equivalent.  :func:`run` prints one line per mutant and the totals, and
returns 1 if any mutant not marked equivalent survived or was stale, 2 if
the unmutated copy fails a stage, else 0.

Used by bench/shapely_contact_mutants.py, bench/shapely_sweep_mutants.py, bench/shapely_shared_mutants.py,
bench/area_mutants.py, bench/dyadic_mutants.py,
bench/shapely_geos_sweep_mutants.py and bench/load_path_mutants.py.
"""

from __future__ import annotations

import hashlib
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[1]


class Mutant(NamedTuple):
    """One textual change: *old* (occurring once in *file*) replaced by *new*."""

    name: str
    what: str
    old: str
    new: str
    #: why no run can observe the change (None: it must be killed)
    equivalent: str | None = None
    #: the file under src/ it changes (None: the run's default file)
    file: str | None = None


def cpu() -> float:
    """CPU seconds of this process and of its finished children."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


class Sandbox:
    """A copy of src/ and tests/ in a temporary folder (bench/, docs/, examples/ linked), and children that import it."""

    def __init__(self, tmp: str) -> None:
        self.root = Path(tmp)
        self.src = self.root / "src"
        shutil.copytree(ROOT / "src", self.src, ignore=shutil.ignore_patterns("__pycache__"))
        shutil.copytree(ROOT / "tests", self.root / "tests", ignore=shutil.ignore_patterns("__pycache__"))
        # what tests read and never write (a scene file, a docs page, a benchmark they load): the checkout's own
        for name in ("bench", "docs", "examples"):
            (self.root / name).symlink_to(ROOT / name, target_is_directory=True)
        self.env = dict(os.environ, PYTHONPATH=str(self.src), PYTHONDONTWRITEBYTECODE="1")
        #: the first failure of the last pytest run that failed
        self.failure = ""
        #: seconds (wall) a child may run before it is killed and counts as failed (run() sets it per stage)
        self.timeout: float | None = None

    def imports_the_copy(self) -> bool:
        probe = self.python(["-c", "import triclast; print(triclast.__file__)"]).stdout.strip()
        return probe.startswith(str(self.src))

    def python(self, args: Sequence[str]) -> subprocess.CompletedProcess[str]:
        """A Python child run in the copy; one still running after :attr:`timeout` seconds is killed (status -9).

        The child runs in a session of its own, so that a timeout kills what it started too (a test's own
        ``triclast`` process).
        """
        with subprocess.Popen([sys.executable, *args], env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, cwd=self.root, start_new_session=True) as child:
            try:
                out, err = child.communicate(timeout=self.timeout)
            except subprocess.TimeoutExpired:
                # a mutant that makes a run go on and on is caught, not waited for: the stage fails, which kills it
                os.killpg(child.pid, signal.SIGKILL)
                child.communicate()
                return subprocess.CompletedProcess(args, -9, "", f"timed out after {self.timeout:.0f} s")
        return subprocess.CompletedProcess(args, child.returncode, out, err)

    def golden_agrees(self, script: str, *extra: str) -> bool:
        """The golden stage: *script* run in the copy as ``--golden-child OUT [EXTRA]``; True when it wrote OUT and
        OUT lists nothing that differs (the child's JSON list: :func:`golden_differences`'s scenes whose R20 hash
        differs from the exact kernel's, or bench/load_path_mutants.py's load-path sets that differ from the
        unmutated copy's)."""
        out = self.root / f"golden{''.join('-' + e for e in extra)}.json"
        out.unlink(missing_ok=True)
        self.python([script, "--golden-child", str(out), *extra])
        return out.exists() and json.loads(out.read_text()) == []

    def pytest(self, files: Sequence[str], k: str | None = None, doctests: bool = False) -> bool:
        """Whether the test *files* (paths relative to the copy's root) pass in one process, stopping at the first failure."""
        argv = ["-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", "-p", "no:xdist", "-c", os.devnull, "--rootdir",
                str(self.root), "-W", "ignore::RuntimeWarning", *(["--doctest-modules"] if doctests else []),
                *(["-k", k] if k else []), *[str(self.root / f) for f in files]]
        r = self.python(argv)
        if r.returncode:
            # what failed first (pytest -x stops there): the verdict line names it with --why
            lines = [ln for ln in r.stdout.splitlines() if ln.startswith(("FAILED ", "ERROR "))]
            self.failure = lines[0] if lines else (r.stdout.strip().splitlines() or r.stderr.strip().splitlines() or ["?"])[-1]
        return r.returncode == 0


Stage = tuple[str, Callable[[], bool]]

#: a mutated stage's child is killed (and the mutant counts as killed by that stage) after this many times the
#: unmutated stage's wall time, or TIMEOUT_FLOOR seconds if that is longer: a mutant that loops for ever (a settling
#: cascade that never ends) is caught rather than waited for
TIMEOUT_FACTOR = 10.0
TIMEOUT_FLOOR = 60.0


def golden_differences(out: str, sweeps: str = "filter") -> int:
    """Run every built-in golden suite scene in the (mutated) Shapely kernel and the exact one; write what differs.

    Run in a child of the copy (:meth:`Sandbox.python`): *out* gets the JSON list of the scenes whose R20 hash
    or event log differ between ``make_kernel("shapely", sweeps=sweeps)`` and the exact kernel (a crash counts).
    """
    from triclast.accuracy import mode_hash
    from triclast.golden import suite
    from triclast.io import state_hash
    from triclast.kernel.modes import make_kernel

    def run(name: str, mode: str) -> tuple[str, str]:
        s = suite.SUITE[name]
        sc = s.scene()
        sim = sc.build_simulation(events=True, tape=True, stream=s.stream(sc) if s.stream else None,
                                  kernel=make_kernel(mode) if mode == "exact" else make_kernel(mode, sweeps=sweeps))
        sim.initialise(sc.iterations)
        fr = sim.effect("fracture")
        if fr is not None and fr.has_stop_rule():
            sim.compress()
        sim.finish()
        h = state_hash(sim.state) if mode == "exact" else mode_hash(sim.state)
        return h, hashlib.sha256(repr(sim.events).encode()).hexdigest()

    bad = []
    for name in suite.names():
        try:
            if run(name, "shapely") != run(name, "exact"):
                bad.append(name)
        except Exception as e:  # a mutant may crash a run: that is a kill too
            bad.append(f"{name} ({type(e).__name__})")
    Path(out).write_text(json.dumps(bad))
    return 0


def run(mutants: Sequence[Mutant], stages: Callable[[Sandbox], Sequence[Stage]], default_file: str,
        prefix: str = "triclast-mutants-", why: bool = False) -> int:
    """Apply each mutant to a copy of the package and run *stages* on it; print the verdicts and the totals.

    With *why*, each kill's line is followed by the first test that failed (pytest's FAILED or ERROR line).
    """
    t0 = cpu()
    failures = 0
    counts = {"killed": 0, "survived": 0, "equivalent": 0, "stale": 0, "equivalent but killed": 0}
    with tempfile.TemporaryDirectory(prefix=prefix) as tmp:
        box = Sandbox(tmp)
        if not box.imports_the_copy():
            print("the child does not import the copy: the run would test nothing")
            return 2
        steps = stages(box)
        limits = {}
        for stage, ok in steps:
            started = time.monotonic()
            if not ok():
                print(f"stage {stage} fails on the unmutated code: fix it first")
                return 2
            # a mutated stage may take TIMEOUT_FACTOR times the unmutated one's wall time (at least TIMEOUT_FLOOR s)
            limits[stage] = max(TIMEOUT_FLOOR, TIMEOUT_FACTOR * (time.monotonic() - started))

        def passes(stage: str, ok: Callable[[], bool]) -> bool:
            box.timeout = limits[stage]
            try:
                return ok()
            finally:
                box.timeout = None
        originals: dict[str, str] = {}
        for m in mutants:
            rel = m.file or default_file
            path = box.src / rel
            original = originals.setdefault(rel, path.read_text())  # the copy: the checkout may move meanwhile
            if original.count(m.old) != 1:
                print(f"{m.name:34s} STALE          ({original.count(m.old)} occurrences of its text in {rel}): {m.what}")
                counts["stale"] += 1
                failures += 1
                continue
            path.write_text(original.replace(m.old, m.new))
            try:
                killer = next((stage for stage, ok in steps if not passes(stage, ok)), None)
            finally:
                path.write_text(original)
            if killer is not None:
                verdict = f"killed:{killer}"
                counts["killed" if m.equivalent is None else "equivalent but killed"] += 1
                failures += m.equivalent is not None  # an 'equivalent' mutant that a test kills is not equivalent
            elif m.equivalent is not None:
                verdict = "equivalent"
                counts["equivalent"] += 1
            else:
                verdict = "SURVIVED"
                counts["survived"] += 1
                failures += 1
            print(f"{m.name:34s} {verdict:14s} {m.what}", flush=True)
            if killer is not None and why:
                print(f"{'':34s} {box.failure}", flush=True)
                box.failure = ""
    load = os.getloadavg()[0]
    print(f"{len(mutants)} mutants: {counts['killed']} killed, {counts['survived']} survived, "
          f"{counts['equivalent']} equivalent, {counts['stale']} stale, {counts['equivalent but killed']} marked equivalent"
          f" but killed; {cpu() - t0:.0f} s CPU with the child processes (load {load:.1f})")
    return 1 if failures else 0
