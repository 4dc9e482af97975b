"""Speed of the exact engine: this tree against a base commit, side by side, plus growth and a profile.

Run from the repository root::

    python bench/speed.py --out /tmp/speed [--quick] [--base 5a4b90c] [--also 9ca633a] [--docs]

or ``triclast bench speed --out DIR``.

Every timed run is a child process (``python bench/speed.py --child
JSON``) with PYTHONPATH pointing at one source tree: this one, or a base
commit checked out into a temporary git worktree (removed afterwards).
Both trees are byte-compiled first, as an installed package is.  The
repeats are interleaved (base, this, base, this, ...), so the machine's
load, which on a shared machine changes from minute to minute, falls on
both alike; the tables give the median and the minimum of each and the
ratio of the medians.  Every child also reports the R20 hash of the state
it ended with: a base and this tree that disagree are reported as an
error, not as a speed.

What is measured:

- ``hashes``: final R20 hashes, draws and moves of a dozen initialisations
  (several seeds, sizes and both patterns) in every tree; any difference
  stops the benchmark;
- ``init``: the initialisation (R12) of a solid nx x ny sample, seed 0,
  the solid array's constraints recorded before the clock starts
  (``Simulation.start``), on 10x10, 40x40 and 100x100;
- ``compress``: a 10x10 sample initialised 1000 iterations (not timed),
  then 200 compression passes (m = a = 3) and on to 5000 triangles;
- ``kernels``: the exact and the certified Shapely kernel (``--accuracy
  shapely``) of this tree on the ``init`` and ``compress`` runs, and on the
  long run (the default 10 x 10 sample, seed 0, 1000 iterations, then
  compressed to 20,000 triangles, m = a = 3: 349 passes to 20,242
  triangles), interleaved, CPU time; with ``--paper`` also ``python -m
  triclast paper --accuracy MODE`` with defaults as a whole process (its
  figures included), whose final state and compression curve must be the
  same bytes on both kernels;
- ``process``: ``python -m triclast init`` as a whole process (default
  scene: 10x10, 1000 iterations), with and without its pictures, against
  the same iterations in process (``Scene.build_simulation`` +
  ``initialise``, reporters off);
- ``paper`` (``--paper``): ``python -m triclast paper`` with defaults;
- growth (this tree only): time per iteration and per compression pass,
  and memory per triangle, on 10x10, 20x20, 40x40, 100x100 and 200x100;
- a cProfile summary of 1000 iterations of the default sample.

``--docs`` rewrites the "Initialisation (R12)" section of
docs/performance.md with the tables (other sections are left as they are).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve()
ROOT = HERE.parents[1]
SECTION = "## Initialisation (R12)"
BASE = "5a4b90c"

# ----------------------------------------------------------------- child side


def _sim(nx, ny, seed=0, pattern="/", mode="exact"):
    from triclast.effects import Falling, Removal, Replenishment
    from triclast.simulation import Simulation
    from triclast.state import State

    # the exact kernel is the state's default: a base tree older than the kernel modes runs it unchanged
    kernel = None
    if mode != "exact":
        from triclast.kernel.modes import make_kernel

        kernel = make_kernel(mode)
    return Simulation(State.solid(nx, ny, pattern, kernel=kernel) if kernel else State.solid(nx, ny, pattern), seed=seed,
                      effects=[Removal(), Falling(), Replenishment(pattern)])


def _rss_mb():
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def child(spec):
    """One measurement in this process (the tree on PYTHONPATH); returns a dict."""
    from triclast.io import state_hash

    task = spec["task"]
    if task == "init":
        sim = _sim(spec["nx"], spec["ny"], spec.get("seed", 0), mode=spec.get("mode", "exact"))
        sim.start()
        t0, c0 = time.perf_counter(), time.process_time()
        sim.initialise(spec["iterations"])
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        return {"wall": wall, "cpu": cpu, "hash": state_hash(sim.state), "triangles": len(sim.state),
                "moves": sim.effect("falling").moves, "rss_mb": _rss_mb()}
    if task == "engine":
        # what `triclast init` runs, in process: the default scene's simulation (start included), no reporters
        from triclast.scene import Scene

        t0, c0 = time.perf_counter(), time.process_time()
        sim = Scene().replace(fracture=False).build_simulation()
        sim.initialise(spec["iterations"])
        return {"wall": time.perf_counter() - t0, "cpu": time.process_time() - c0, "hash": state_hash(sim.state)}
    if task == "compress":
        from triclast.effects import Falling
        from triclast.effects.fracture import Fracture
        from triclast.simulation import Simulation

        sim = _sim(10, 10, mode=spec.get("mode", "exact"))
        sim.initialise(spec.get("iterations", 1000))
        comp = Simulation(sim.state, stream=sim.stream,
                          effects=[Falling(), Fracture(m=3, a=3, max_triangles=spec["max_triangles"])])
        comp.start()
        t0, c0 = time.perf_counter(), time.process_time()
        comp.compress(spec["passes"])
        first, first_cpu = time.perf_counter() - t0, time.process_time() - c0
        comp.compress()
        return {"wall": first, "cpu": first_cpu, "wall_all": time.perf_counter() - t0,
                "cpu_all": time.process_time() - c0, "hash": state_hash(comp.state), "triangles": len(comp.state),
                "passes": comp.effect("fracture").passes}
    if task == "long":
        # the long run: initialisation and compression to max_triangles in one simulation, on a kernel mode
        from triclast.accuracy import mode_simulation

        t0, c0 = time.perf_counter(), time.process_time()
        sim = mode_simulation(spec.get("mode", "exact"), nx=10, ny=10, seed=0,
                              fracture={"m": 3, "a": 3, "max_triangles": spec["max_triangles"]})
        sim.initialise(spec["iterations"])
        sim.compress()
        kernel = sim.state.kernel
        return {"wall": time.perf_counter() - t0, "cpu": time.process_time() - c0, "hash": state_hash(sim.state),
                "triangles": len(sim.state), "passes": sim.effect("fracture").passes,
                "counts": kernel.counts() if hasattr(kernel, "counts") else None}
    if task == "growth":
        return _growth_child(spec)
    if task == "profile":
        return profile(spec["iterations"])
    if task == "hashes":
        out = []
        for nx, ny, pattern, seed, iterations in spec["cases"]:
            sim = _sim(nx, ny, seed, pattern)
            sim.initialise(iterations)
            out.append([nx, ny, pattern, seed, iterations, state_hash(sim.state), sim.stream.drawn,
                        sim.effect("falling").moves])
        return {"runs": out}
    if task == "memory":
        import gc
        import tracemalloc

        tracemalloc.start()
        sim = _sim(spec["nx"], spec["ny"])
        sim.start()
        gc.collect()
        cur, _ = tracemalloc.get_traced_memory()
        return {"bytes": cur, "triangles": len(sim.state)}
    raise SystemExit(f"unknown task {task!r}")


def _growth_child(spec):
    from triclast.effects import Falling
    from triclast.effects.fracture import Fracture
    from triclast.simulation import Simulation

    nx, ny = spec["nx"], spec["ny"]
    sim = _sim(nx, ny)
    t0 = time.perf_counter()
    sim.start()
    start = time.perf_counter() - t0
    warm = spec["warm"]
    sim.initialise(warm)  # loosen first: a solid sample's first removals hardly move anything
    fall = sim.effect("falling")
    m0 = fall.moves
    t0, c0 = time.perf_counter(), time.process_time()
    sim.initialise(spec["iterations"])
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    moves = fall.moves - m0
    n_init = len(sim.state)
    comp = Simulation(sim.state, stream=sim.stream, effects=[Falling(), Fracture(m=3, a=3)])
    comp.start()
    t0, c0 = time.perf_counter(), time.process_time()
    comp.compress(spec["passes"])
    pwall, pcpu = time.perf_counter() - t0, time.process_time() - c0
    return {"nx": nx, "ny": ny, "start": start, "iterations": spec["iterations"], "warm": warm,
            "per_iteration": wall / spec["iterations"], "per_iteration_cpu": cpu / spec["iterations"],
            "moves_per_iteration": moves / spec["iterations"], "triangles": n_init,
            "top": sim.state.top() / sim.state.one, "passes": spec["passes"], "per_pass": pwall / spec["passes"],
            "per_pass_cpu": pcpu / spec["passes"], "triangles_after_passes": len(comp.state), "rss_mb": _rss_mb()}


# ---------------------------------------------------------------- parent side


def machine():
    sys.path.insert(0, str(HERE.parent))
    from accuracy import machine as _m

    return _m()


def _describe(root):
    """The commit this tree is at, and whether its source differs from it."""
    head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "src"], capture_output=True, text=True).stdout.strip()
    return head + (" (with uncommitted changes)" if dirty else "")


def worktree(rev, where):
    """A detached worktree of *rev* under *where* (byte-compiled); returns its path."""
    path = Path(where) / f"triclast-{rev}"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "--force", str(path), rev],
                   check=True, capture_output=True)
    compile_tree(path / "src")
    return path


def drop_worktree(path):
    subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(path)], capture_output=True)


def compile_tree(src):
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(src)], check=True, capture_output=True)


def _env(src):
    env = dict(os.environ, PYTHONPATH=str(src))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def run_child(src, spec):
    out = subprocess.run([sys.executable, str(HERE), "--child", json.dumps(spec)], env=_env(src),
                         capture_output=True, text=True)
    if out.returncode:
        raise RuntimeError(f"child {spec} on {src} failed:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_cli(src, args, folder):
    """Wall and CPU time of ``python -m triclast ARGS --out folder`` as a whole process."""
    import resource

    def used():
        r = resource.getrusage(resource.RUSAGE_CHILDREN)  # microseconds (os.times counts in 10 ms ticks)
        return r.ru_utime + r.ru_stime

    t0 = time.perf_counter()
    c0 = used()
    p = subprocess.run([sys.executable, "-m", "triclast", *args, "--out", str(folder), "--force"], env=_env(src),
                       capture_output=True, text=True)
    wall = time.perf_counter() - t0
    cpu = used() - c0
    if p.returncode:
        raise RuntimeError(f"triclast {' '.join(args)} on {src} failed:\n{p.stderr}")
    return {"wall": wall, "cpu": cpu}


def run_python(src, code):
    """Wall and CPU time of ``python -c CODE`` (the tree on PYTHONPATH) as a whole process."""
    import resource

    def used():
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime

    t0, c0 = time.perf_counter(), used()
    p = subprocess.run([sys.executable, "-c", code], env=_env(src), capture_output=True, text=True)
    if p.returncode:
        raise RuntimeError(f"python -c {code!r} failed:\n{p.stderr}")
    return {"wall": time.perf_counter() - t0, "cpu": used() - c0}


def summary(xs):
    xs = sorted(xs)
    return {"median": statistics.median(xs), "min": xs[0], "max": xs[-1], "n": len(xs), "all": xs}


def side_by_side(trees, spec, repeats, log, key="wall"):
    """Interleaved repeats of *spec* on every tree; {label: {"wall": summary, "cpu": summary, ...}}."""
    res = {lab: [] for lab in trees}
    for _r in range(repeats):
        for lab, src in trees.items():
            res[lab].append(run_child(src, spec))
    hashes = {lab: {x["hash"] for x in rows} for lab, rows in res.items()}
    ref = next(iter(hashes.values()))
    if any(h != ref or len(h) != 1 for h in hashes.values()):
        raise RuntimeError(f"{spec}: the trees end in different states: {hashes}")
    out = {}
    for lab, rows in res.items():
        out[lab] = {k: summary([x[k] for x in rows]) for k in rows[0] if isinstance(rows[0][k], float)}
        out[lab]["hash"] = rows[0]["hash"]
        for k in ("triangles", "moves", "passes"):
            if k in rows[0]:
                out[lab][k] = rows[0][k]
    log("  " + "; ".join(f"{lab} {out[lab][key]['median']:.3f} s (min {out[lab][key]['min']:.3f})" for lab in trees))
    return out


#: ``python -c`` code that runs ``triclast init`` (argv) and writes, to the file $TRICLAST_BENCH_PROBE, the process's own
#: CPU and its children's, and the moments (each process's CPU clock) the picture painter passes: the fork, figure 1
#: done (the child's clock, which starts at the fork), the state handed over, figure 2 begun and done, the wait
_INIT_PROBE = r"""
import json, os, resource, sys, time

probe = {"parent": {}, "child": {}}
path = os.environ["TRICLAST_BENCH_PROBE"]


def mark(side, key):
    probe[side][key] = time.process_time()


import triclast.sample_pictures as sp

if hasattr(sp, "Painter"):
    def around(cls_or_mod, name, side, before, after, flush=False):
        real = getattr(cls_or_mod, name)

        def wrapped(*a, **k):
            mark(side, before)
            try:
                return real(*a, **k)
            finally:
                mark(side, after)
                if flush:  # the child's marks, written by the child itself (it ends with os._exit)
                    with open(path + ".child", "w") as fh:
                        json.dump(probe["child"], fh)
        setattr(cls_or_mod, name, wrapped)

    around(sp.Painter, "_start", "parent", "fork", "forked")
    if hasattr(sp.Painter, "begin"):  # a painter forked before the solid array is known (triclast init's)
        around(sp.Painter, "begin", "parent", "begin", "begun")
    if hasattr(sp, "_receive"):  # the child's wait for the solid array (its first message), if it had to wait
        real_receive = sp._receive

        def receive(fd):
            if "solid_wait" in probe["child"]:  # the second message: the run's last state
                try:
                    return real_receive(fd)
                finally:
                    mark("child", "state_got")
            mark("child", "solid_wait")
            try:
                return real_receive(fd)
            finally:
                mark("child", "solid_got")
        sp._receive = receive
    around(sp.Painter, "send", "parent", "send", "sent")
    around(sp.Painter, "files", "parent", "wait", "waited")
    # the child's own figure functions where it has them (it draws from the triangles it is handed, not a state)
    around(sp, "_solid_files" if hasattr(sp, "_solid_files") else "solid_array_files", "child", "fig01", "fig01_done")
    if hasattr(sp.Painter, "_first"):  # figure 1 drawn on the sheet, the sheet made ready for figure 2
        around(sp.Painter, "_first", "child", "sheet", "sheet_done")
    elif hasattr(sp, "loose_sample_sheet"):
        around(sp, "loose_sample_sheet", "child", "sheet", "sheet_done")
    around(sp, "_loose_files" if hasattr(sp, "_loose_files") else "loose_sample_files", "child", "fig02", "fig02_done",
           flush=True)
from triclast.cli import main

rc = main(sys.argv[1:])
mark("parent", "end")
me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
probe["self"], probe["children"] = me.ru_utime + me.ru_stime, kids.ru_utime + kids.ru_stime
with open(path, "w") as fh:
    json.dump(probe, fh)
sys.exit(rc)
"""


def run_init_probed(src, args, folder):
    """``triclast init ARGS --out folder`` as a whole process: wall, CPU (all processes), the run's own CPU, the
    painter's, and the critical path their CPU clocks give on two free cores (``idle_wall``, see process_bench)."""
    import resource

    def used():
        r = resource.getrusage(resource.RUSAGE_CHILDREN)  # every process reaped, the painter included
        return r.ru_utime + r.ru_stime

    probe_file = Path(str(folder) + ".probe.json")
    for f in (probe_file, Path(str(probe_file) + ".child")):
        f.unlink(missing_ok=True)
    env = dict(_env(src), TRICLAST_BENCH_PROBE=str(probe_file))
    t0, c0 = time.perf_counter(), used()
    p = subprocess.run([sys.executable, "-c", _INIT_PROBE, *args, "--out", str(folder), "--force"], env=env,
                       capture_output=True, text=True)
    wall, cpu = time.perf_counter() - t0, used() - c0
    if p.returncode:
        raise RuntimeError(f"triclast {' '.join(args)} on {src} failed:\n{p.stderr}")
    probe = json.loads(probe_file.read_text())
    child_file = Path(str(probe_file) + ".child")
    kid = json.loads(child_file.read_text()) if child_file.exists() else {}
    par = probe["parent"]
    out = {"wall": wall, "cpu": cpu, "cpu_run": probe["self"], "cpu_painter": probe["children"]}
    if "fork" in par and kid:
        # on two free cores each process runs at its CPU clock's pace: the child starts figure 2 once both it has drawn
        # figure 1 and the state is handed over; the run waits for it after its own last files (state.json, summary)
        ready_at = kid.get("sheet_done", kid["fig01_done"])  # figure 1 drawn and figure 2 made ready
        ready_wall = par["forked"] + ready_at
        if "solid_got" in kid and "begun" in par:
            # the child imports, then waits for the solid array the parent hands it once the options are valid
            ready_wall = max(par["forked"] + kid["solid_wait"], par["begun"]) + (ready_at - kid["solid_got"])
            out_extra = {"painter_imports": kid["solid_wait"], "run_at_begin": par["begun"]}
        else:
            out_extra = {}
        fig2_start = max(par["sent"], ready_wall)
        # figure 2 from the moment the painter has the state in hand (its rebuilding from the rows included)
        fig2 = kid["fig02_done"] - kid.get("state_got", kid["fig02"])
        ready = fig2_start + fig2
        out["idle_wall"] = max(par["wait"], ready) + (probe["self"] - par["wait"])
        out["painter_fig01"] = kid["fig01_done"]
        out["painter_ready"] = ready_at
        out["run_at_fork"] = par["forked"]
        out["painter_fig02"] = fig2
        out["run_tail"] = par["wait"] - par["sent"]
        out["run_at_send"] = par["sent"]
        out["painter_ready_wall"] = ready_wall
        out.update(out_extra)
    else:
        out["idle_wall"] = probe["self"] + probe["children"]  # one process (or a child that ran after it): serial
    return out


def process_bench(src, repeats, log, iterations=1000):
    """``triclast init`` as a whole process (with and without pictures) against the same run in process.

    Wall and CPU of every run (CPU counts every process: the run and the
    picture painter it forks, sample_pictures.Painter), the run's own CPU
    apart, and ``idle_wall``: the critical path the processes' CPU clocks
    give, what the wall clock is on a machine with two free cores (the
    painter's figure 1 beside the iterations, figure 2 beside the run's last
    files).  On a shared machine the measured wall swings with the load;
    the CPU clocks much less.
    """
    rows = {"engine": [], "process": [], "process_no_pictures": [], "interpreter": [], "floor": []}
    with tempfile.TemporaryDirectory(prefix="triclast-speed-") as tmp:
        for _r in range(repeats):
            rows["engine"].append(run_child(src, {"task": "engine", "iterations": iterations}))
            # what any process that runs the engine pays before its first iteration: the interpreter, and the two
            # libraries the engine cannot run without (numpy for the R14 stream, rtree for the index)
            rows["interpreter"].append(run_python(src, "pass"))
            rows["floor"].append(run_python(src, "import numpy.random, rtree.index"))
            rows["process_no_pictures"].append(run_init_probed(
                src, ["init", "--quiet", "--no-pictures", "--iterations", str(iterations)], Path(tmp) / "a"))
            rows["process"].append(run_init_probed(src, ["init", "--quiet", "--iterations", str(iterations)], Path(tmp) / "b"))
    out = {k: {key: summary([x[key] for x in v]) for key in v[0] if isinstance(v[0][key], float)} for k, v in rows.items()}
    # medians, and the fastest runs: on a shared machine the fastest of each is the least disturbed, and a ratio
    # of medians swings with the load that happened to fall on the one or the other
    for k in ("process", "process_no_pictures"):
        out[k]["ratio_wall"] = out[k]["wall"]["median"] / out["engine"]["wall"]["median"]
        out[k]["ratio_wall_min"] = out[k]["wall"]["min"] / out["engine"]["wall"]["min"]
        out[k]["ratio_cpu"] = out[k]["cpu"]["median"] / out["engine"]["cpu"]["median"]
    # the pictures' price: with them against without, on the wall (measured, and on two free cores) and in CPU
    pic, bare = out["process"], out["process_no_pictures"]
    out["pictures"] = {
        "wall": pic["wall"]["median"] / bare["wall"]["median"],
        "idle_wall": pic["idle_wall"]["median"] / bare["idle_wall"]["median"],
        "cpu": pic["cpu"]["median"] / bare["cpu"]["median"],
        "cpu_run": pic["cpu_run"]["median"] / bare["cpu_run"]["median"],
        "load": os.getloadavg()[0],
    }
    # the smallest ratio a whole process could reach: that fixed cost and the engine, nothing else
    out["floor"]["ratio_wall"] = (out["floor"]["wall"]["median"] + out["engine"]["wall"]["median"]) / out["engine"]["wall"]["median"]
    out["floor"]["ratio_wall_min"] = (out["floor"]["wall"]["min"] + out["engine"]["wall"]["min"]) / out["engine"]["wall"]["min"]
    log(f"  in process {out['engine']['wall']['median']:.3f} s; whole process {out['process_no_pictures']['wall']['median']:.3f} s "
        f"without pictures ({out['process_no_pictures']['ratio_wall']:.2f}x; fastest runs "
        f"{out['process_no_pictures']['ratio_wall_min']:.2f}x), {out['process']['wall']['median']:.3f} s with "
        f"({out['process']['ratio_wall']:.2f}x); interpreter and numpy + rtree alone {out['floor']['wall']['median']:.3f} s "
        f"(a floor of {out['floor']['ratio_wall']:.2f}x; fastest runs {out['floor']['ratio_wall_min']:.2f}x)")
    q = out["pictures"]
    phases = ("run_at_fork", "painter_imports", "run_at_begin", "painter_fig01", "painter_ready", "painter_ready_wall",
              "painter_fig02", "run_tail", "run_at_send")
    extra = "".join(f"; {k} {pic[k]['median']:.3f} s" for k in phases if k in pic)
    log(f"  pictures: wall {pic['wall']['median']:.3f} against {bare['wall']['median']:.3f} s ({q['wall']:.2f}x measured); "
        f"on two free cores {pic['idle_wall']['median']:.3f} against {bare['idle_wall']['median']:.3f} s ({q['idle_wall']:.2f}x); "
        f"CPU {pic['cpu']['median']:.3f} against {bare['cpu']['median']:.3f} s ({q['cpu']:.2f}x), the run's own "
        f"{pic['cpu_run']['median']:.3f} s ({q['cpu_run']:.2f}x), the painter's {pic['cpu_painter']['median']:.3f} s"
        f"{extra}; load {q['load']:.1f}")
    return out


def pictures_bench(trees, repeats, log, iterations=1000):
    """``triclast init`` (default scene) with its pictures and with ``--no-pictures``, in each tree, interleaved.

    Every round runs each tree's two commands once, one after the other, so
    that the machine's load falls alike on all of them.  Per tree: the
    medians of the measured wall, the CPU of all processes, the run's own
    CPU and ``idle_wall`` (the critical path the processes' CPU clocks give
    on two free cores, :func:`run_init_probed`), each with its pictures
    against without; the load average (1 min) beside each run.
    """
    rows = {lab: {"pictures": [], "no_pictures": []} for lab in trees}
    loads = []
    with tempfile.TemporaryDirectory(prefix="triclast-pictures-") as tmp:
        for r in range(repeats):
            for lab, src in trees.items():
                for kind, extra in (("no_pictures", ["--no-pictures"]), ("pictures", [])):
                    row = run_init_probed(src, ["init", "--quiet", *extra, "--iterations", str(iterations)],
                                          Path(tmp) / f"{lab}-{kind}")
                    row["load"] = os.getloadavg()[0]
                    loads.append(row["load"])
                    rows[lab][kind].append(row)
            log(f"  round {r + 1} of {repeats}: load {loads[-1]:.1f}")
    out = {"load": summary(loads)}
    for lab, kinds in rows.items():
        res = {kind: {k: summary([x[k] for x in v]) for k in v[0] if isinstance(v[0][k], float)} for kind, v in kinds.items()}
        pic, bare = res["pictures"], res["no_pictures"]
        res["ratio"] = {k: pic[k]["median"] / bare[k]["median"] for k in ("wall", "cpu", "cpu_run", "idle_wall")}
        out[lab] = res
        extra = "".join(f"; {k} {pic[k]['median']:.3f}" for k in ("run_at_fork", "painter_imports", "run_at_begin",
                                                                    "painter_ready_wall", "painter_fig02", "run_at_send")
                        if k in pic)
        log(f"  {lab}: on two free cores {pic['idle_wall']['median']:.3f} against {bare['idle_wall']['median']:.3f} s "
            f"({res['ratio']['idle_wall']:.2f}x); wall {pic['wall']['median']:.3f} against {bare['wall']['median']:.3f} s "
            f"({res['ratio']['wall']:.2f}x); CPU {pic['cpu']['median']:.3f} against {bare['cpu']['median']:.3f} s "
            f"({res['ratio']['cpu']:.2f}x){extra}")
    log(f"  load {out['load']['median']:.1f} ({out['load']['min']:.1f}-{out['load']['max']:.1f})")
    return out


def kernels_bench(src, runs, repeats, log, modes=("exact", "shapely")):
    """The same runs on each kernel of this tree (``--accuracy`` modes), interleaved; CPU time, hashes equal."""
    out = {}
    for name, spec in runs.items():
        rows = {m: [] for m in modes}
        for _r in range(repeats):
            for m in modes:
                rows[m].append(run_child(src, {**spec, "mode": m}))
        hs = {m: {x["hash"] for x in v} for m, v in rows.items()}
        if len({h for v in hs.values() for h in v}) != 1:
            raise RuntimeError(f"{name}: the kernels end in different states: {hs}")
        keys = [k for k in ("cpu", "cpu_all") if k in rows[modes[0]][0]]
        out[name] = {m: {k: summary([x[k] for x in v]) for k in keys} for m, v in rows.items()}
        if "cpu_all" in keys or spec["task"] == "long":
            out[name]["triangles"], out[name]["passes"] = rows[modes[0]][0]["triangles"], rows[modes[0]][0]["passes"]
        if spec["task"] == "long":
            out[name]["counts"] = {m: v[-1]["counts"] for m, v in rows.items()}
        log(f"  {name}: " + "; ".join(f"{m} CPU {out[name][m]['cpu']['median']:.3f} s" for m in modes)
            + f" ({out[name][modes[1]]['cpu']['median'] / out[name][modes[0]]['cpu']['median']:.2f}x)")
    return out


def paper_kernels_bench(src, repeats, log, modes=("exact", "shapely")):
    """``triclast paper --accuracy MODE`` with defaults on each kernel of this tree, interleaved; CPU, same outputs."""
    import hashlib

    rows = {m: [] for m in modes}
    with tempfile.TemporaryDirectory(prefix="triclast-speed-") as tmp:
        for _r in range(repeats):
            for m in modes:
                folder = Path(tmp) / m
                got = run_cli(src, ["paper", "--quiet", "--accuracy", m], folder)
                got["hash"] = hashlib.sha256(b"".join((folder / f).read_bytes()
                                                      for f in ("state_final.json", "compression.csv"))).hexdigest()
                got["load"] = os.getloadavg()[0]
                rows[m].append(got)
    hs = {x["hash"] for v in rows.values() for x in v}
    if len(hs) != 1:
        raise RuntimeError(f"triclast paper: the kernels write different final states or curves: {hs}")
    out = {m: {k: summary([x[k] for x in v]) for k in ("cpu", "wall", "load")} for m, v in rows.items()}
    log("  triclast paper: " + "; ".join(f"{m} CPU {out[m]['cpu']['median']:.2f} s" for m in modes)
        + f" ({out[modes[1]]['cpu']['median'] / out[modes[0]]['cpu']['median']:.2f}x)")
    return out


def paper_bench(trees, repeats, log):
    res = {lab: [] for lab in trees}
    with tempfile.TemporaryDirectory(prefix="triclast-speed-") as tmp:
        for _r in range(repeats):
            for lab, src in trees.items():
                res[lab].append(run_cli(src, ["paper", "--quiet"], Path(tmp) / lab))
    out = {lab: {"wall": summary([x["wall"] for x in v]), "cpu": summary([x["cpu"] for x in v])} for lab, v in res.items()}
    log("  " + "; ".join(f"{lab} {out[lab]['wall']['median']:.1f} s" for lab in trees))
    return out


GROWTH = ((10, 10), (20, 20), (40, 40), (100, 100), (200, 100))

#: initialisations whose final states must agree between the trees: (nx, ny, pattern, seed, iterations)
HASH_CASES = ([(10, 10, "/", s, 1000) for s in range(4)] + [(20, 20, "/", 1, 600), (40, 40, "/", 2, 400), (7, 5, "\\", 3, 700),
              (13, 4, "/", 5, 500), (3, 9, "\\", 6, 400), (100, 100, "/", 0, 150), (200, 100, "\\", 7, 100)])


def hashes(trees, log, quick=False):
    """R20 hashes, draws and moves of the HASH_CASES initialisations in every tree; raises when they differ."""
    cases = HASH_CASES if not quick else HASH_CASES[:3]
    got = {lab: run_child(src, {"task": "hashes", "cases": cases})["runs"] for lab, src in trees.items()}
    ref = next(iter(got.values()))
    for lab, runs in got.items():
        if runs != ref:
            bad = [r[:5] for r, q in zip(runs, ref) if r != q]
            raise RuntimeError(f"{lab} ends in other states than {next(iter(got))} for {bad}")
    log(f"  {len(cases)} initialisations, the same final state (R20 hash), draws and moves in {', '.join(trees)}")
    return {"cases": len(cases), "runs": ref}


def growth(src, log, quick=False):
    rows = []
    for nx, ny in GROWTH:
        n = 2 * nx * ny
        # loosen with 20 % of the triangle count in iterations, then time 10 % more (at least 100)
        warm = max(50, n // 5) if not quick else max(20, n // 50)
        iters = max(100, n // 10) if not quick else max(20, n // 100)
        passes = 20 if not quick else 3
        row = run_child(src, {"task": "growth", "nx": nx, "ny": ny, "warm": warm, "iterations": iters, "passes": passes})
        mem = run_child(src, {"task": "memory", "nx": nx, "ny": ny})
        row["bytes_per_triangle"] = mem["bytes"] / mem["triangles"]
        rows.append(row)
        log(f"  {nx}x{ny}: {row['per_iteration'] * 1e3:.2f} ms/iteration ({row['moves_per_iteration']:.1f} moves), "
            f"{row['per_pass'] * 1e3:.1f} ms/pass, {row['bytes_per_triangle']:.0f} B/triangle, RSS {row['rss_mb']:.0f} MB")
    return rows


def slope(xs, ys):
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = statistics.mean(lx), statistics.mean(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def profile(iterations=1000):
    """cProfile of the default sample in this process (this tree)."""
    import cProfile
    import io
    import pstats

    sim = _sim(10, 10)
    sim.start()
    pr = cProfile.Profile()
    pr.enable()
    sim.initialise(iterations)
    pr.disable()
    st = pstats.Stats(pr)
    rows = []
    for (fn, line, name), (_cc, nc, tt, ct, _) in st.stats.items():
        rows.append({"function": f"{Path(fn).name}:{line}({name})", "calls": nc, "own": tt, "cumulative": ct})
    rows.sort(key=lambda r: -r["own"])
    buf = io.StringIO()
    pstats.Stats(pr, stream=buf).sort_stats("tottime").print_stats(25)
    stages = {}
    for lab, fname, func in (
        ("settling (R11), all of it", "falling.py", "settle"),
        ("  resting checks: the sweeps of a step", "falling.py", "_blocked"),
        ("  apply_rule: the kinematic rule (R8)", "falling.py", "apply_rule"),
        ("maxfall (R7), every call", "falling.py", "maxfall"),
        ("  exact sweeps (first_contact)", "exact.py", "first_contact"),
        ("  candidate queries (R-tree, images)", "falling.py", "_query"),
        ("index updates after a move (reindex)", "state.py", "reindex"),
        ("removal (R12 draw, vacate, remove)", "removal.py", "apply"),
        ("replenishment (top rows, fresh rows, their settling)", "replenish.py", "apply"),
    ):
        stages[lab] = sum(r["cumulative"] for r in rows if r["function"].startswith(f"{fname}:") and r["function"].endswith(f"({func})"))
    return {"total": st.total_tt, "top": rows[:15], "stages": stages, "text": buf.getvalue()}


# --------------------------------------------------------------------- report


def _row(lab, s, key="wall"):
    v = s[key]
    return f"{v['median']:.3f} ({v['min']:.3f}-{v['max']:.3f})"


def section(res):
    m = res["machine"]
    base = res["base"]
    lines = [
        SECTION,
        "",
        f"Measured {m['date']} with `python bench/speed.py` on {m['cpu']} (nproc {m['nproc']}), Python {m['python']}; "
        f"load average {m['load_at_start']:.1f} at the start: the machine's 2 cores were shared with other engineers' "
        "tests and runs all along, so single timings swing by a factor of two. Every number below is a child process; "
        f"the base commit ({base}) and this tree ({res.get('this', '?')}) ran interleaved, {res['repeats']} times each, "
        "so the load fell on both alike. "
        "Seconds are wall-clock medians (min-max in brackets); the ratio is base / this of the medians. "
        "Both trees ended every run in the same state (R20 hash), checked by the benchmark.",
        "",
    ]
    if res.get("hashes"):
        h = res["hashes"]
        lines += [f"Exactness: {h['cases']} initialisations (10x10 seeds 0-3 for 1000 iterations, 20x20, 40x40, 7x5 and "
                  "3x9 with pattern \\, 13x4, 100x100, 200x100) end in the same state (R20 hash), with the same draws "
                  "and moves, in every tree compared.", ""]
    if res.get("compare"):
        lines += ["| run | base s | this tree s | ratio | base CPU s | this tree CPU s | CPU ratio |",
                  "|---|---|---|---|---|---|---|"]
        for name, r in res["compare"].items():
            b, a = r[base], r["this"]
            lines.append(f"| {name} | {_row(base, b)} | {_row('this', a)} | {b['wall']['median'] / a['wall']['median']:.2f}x "
                         f"| {_row(base, b, 'cpu')} | {_row('this', a, 'cpu')} | **{b['cpu']['median'] / a['cpu']['median']:.2f}x** |")
        lines += [""]
    k = res.get("kernels")
    if k:
        lines += ["The exact kernel and the certified Shapely kernel (`--accuracy shapely`) on the same runs, this tree, "
                  "interleaved, CPU seconds (medians, min-max in brackets); every run of both ended in the same state "
                  "(R20 hash):", "", "| run | exact CPU s | shapely CPU s | shapely / exact |", "|---|---|---|---|"]
        for name, r in k.items():
            for key, label in (("cpu", name), ("cpu_all", f"compression to {r.get('triangles')} triangles ({r.get('passes')} passes)")):
                if key in r["exact"]:
                    e, sh = r["exact"][key], r["shapely"][key]
                    lines.append(f"| {label} | {_row('exact', {key: e}, key)} | {_row('shapely', {key: sh}, key)} "
                                 f"| **{sh['median'] / e['median']:.2f}x** |")
        pk = res.get("paper_kernels")
        if pk:
            e, sh = pk["exact"]["cpu"], pk["shapely"]["cpu"]
            lines.append(f"| `triclast paper --accuracy MODE`, whole process | {_row('exact', {'cpu': e}, 'cpu')} "
                         f"| {_row('shapely', {'cpu': sh}, 'cpu')} | **{sh['median'] / e['median']:.2f}x** |")
        lines += [""]
    if res.get("also"):
        for rev, table in res["also"].items():
            lines += [f"The redesign's base ({rev}) against {base} (before this issue), same method:", "",
                      f"| run | {rev} s | {base} s | ratio {rev} / {base} |", "|---|---|---|---|"]
            for name, r in table.items():
                b, a = r[rev], r[base]
                lines.append(f"| {name} | {_row(rev, b)} | {_row(base, a)} | {b['wall']['median'] / a['wall']['median']:.2f} |")
            lines.append("")
    p = res.get("process")
    if p:
        lines += [
            f"`triclast init` as a whole process (default scene, 1000 iterations) against the same iterations in process "
            f"({p['engine']['wall']['median']:.3f} s, CPU {p['engine']['cpu']['median']:.3f} s): "
            f"{p['process_no_pictures']['wall']['median']:.3f} s with `--no-pictures` "
            f"(**{p['process_no_pictures']['ratio_wall']:.2f}x**, fastest runs {p['process_no_pictures']['ratio_wall_min']:.2f}x; "
            f"CPU {p['process_no_pictures']['cpu']['median']:.3f} s, {p['process_no_pictures']['ratio_cpu']:.2f}x), "
            f"{p['process']['wall']['median']:.3f} s with its two pictures ({p['process']['ratio_wall']:.2f}x; matplotlib's "
            "import and two figures). "
            f"The interpreter alone starts in {p['interpreter']['wall']['median']:.3f} s, and with numpy's random module and "
            f"rtree's index imported (what the engine cannot run without) in {p['floor']['wall']['median']:.3f} s: "
            f"no whole process can come nearer than **{p['floor']['ratio_wall']:.2f}x** (fastest runs "
            f"{p['floor']['ratio_wall_min']:.2f}x).",
            "",
        ]
    pa = res.get("paper")
    if pa:
        lines += ["`triclast paper` with defaults (figure 4's 10,000-iteration study included), wall-clock and CPU "
                  "(both processes): "
                  + "; ".join(f"{lab} {v['wall']['median']:.1f} s (min {v['wall']['min']:.1f}; CPU {v['cpu']['median']:.1f} s)"
                              for lab, v in pa.items()) + ".", ""]
    g = res.get("growth")
    if g:
        lines += [
            "Growth (this tree): each sample loosened with 20 % of its triangle count in iterations, then timed over 10 % more "
            "(at least 100), then 20 compression passes (m = a = 3) from there.",
            "",
            "| sample | triangles | height fallen through (top) | ms per iteration | moves per iteration | us per move "
            "| ms per pass | bytes per triangle | RSS MB |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for r in g:
            lines.append(f"| {r['nx']}x{r['ny']} | {r['triangles']} | {r['top']:.0f} | {r['per_iteration'] * 1e3:.2f} | "
                         f"{r['moves_per_iteration']:.1f} | {r['per_iteration'] / max(r['moves_per_iteration'], 1e-9) * 1e6:.0f} | "
                         f"{r['per_pass'] * 1e3:.1f} | {r['bytes_per_triangle']:.0f} | {r['rss_mb']:.0f} |")
        ns = [r["triangles"] for r in g]
        lines += ["", f"Fitted over all five: ms per iteration ~ n^{slope(ns, [r['per_iteration'] for r in g]):.2f}, "
                  f"moves per iteration ~ n^{slope(ns, [r['moves_per_iteration'] for r in g]):.2f}, "
                  f"us per move ~ n^{slope(ns, [r['per_iteration'] / r['moves_per_iteration'] for r in g]):.2f}, "
                  f"ms per pass ~ n^{slope(ns, [r['per_pass'] for r in g]):.2f} (n the triangle count).", ""]
    prof = res.get("profile")
    if prof:
        lines += [f"Where the time goes (cProfile, 1000 iterations of the default sample; profiling slows it to {prof['total']:.2f} s):",
                  "", "| stage | cumulative s | share |", "|---|---|---|"]
        for key, ct in prof["stages"].items():
            lines.append(f"| {key.replace('  ', '&nbsp;&nbsp;- ')} | {ct:.3f} | {ct / prof['total']:.0%} |")
        lines += ["", "| function | calls | own s | cumulative s |", "|---|---|---|---|"]
        for row in prof["top"][:10]:
            lines.append(f"| `{row['function']}` | {row['calls']} | {row['own']:.3f} | {row['cumulative']:.3f} |")
        lines.append("")
    return "\n".join(lines)


def write_docs(res, docs):
    docs = Path(docs)
    md = docs / "performance.md"
    text = md.read_text() if md.exists() else "# Performance\n\n"
    new = section(res)
    if SECTION in text:
        a = text.index(SECTION)
        b = text.find("\n## ", a + len(SECTION))
        text = text[:a] + new + ("\n" + text[b + 1:] if b >= 0 else "")
    else:
        text = text.rstrip("\n") + "\n\n" + new
    md.write_text(text)


def run(out, quick=False, docs=None, log=print, base=BASE, also=(), repeats=None, paper=False, parts=None, sizes=(10, 40, 100)):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    parts = set(parts or ("hashes", "compare", "kernels", "process", "growth", "profile"))
    repeats = repeats or (5 if not quick else 2)
    res = {"machine": machine(), "base": base, "repeats": repeats}
    with tempfile.TemporaryDirectory(prefix="triclast-bench-") as tmp:
        import shutil

        # a copy of this tree's source as it is now: edits made while the benchmark runs do not leak in
        this = Path(tmp) / "this" / "src"
        shutil.copytree(ROOT / "src", this, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        compile_tree(this)
        res["this"] = _describe(ROOT)
        trees = {}
        # --paper times each kernel's paper run with the kernels part, base against this tree otherwise
        paper_base = paper and ("compare" in parts or "kernels" not in parts)
        try:
            # only the parts that compare trees need the base's
            for rev in (base, *also) if parts & {"hashes", "compare", "pictures"} or paper_base else ():
                log(f"worktree of {rev}")
                trees[rev] = worktree(rev, tmp) / "src"
            init_runs = {}
            for n, it in ((10, 1000 if not quick else 200), (40, 1000 if not quick else 100), (100, 1000 if not quick else 50)):
                if n not in sizes:
                    continue
                init_runs[f"init {n}x{n}, {it} iterations"] = {"task": "init", "nx": n, "ny": n, "iterations": it}
            passes = 200 if not quick else 20
            comp_runs = {f"compression, {passes} passes": {"task": "compress", "passes": passes,
                                                          "max_triangles": 5000 if not quick else 600}}
            if "hashes" in parts:
                log("final states: " + ", ".join([base, *also, "this tree"]))
                res["hashes"] = hashes({**trees, "this": this}, log, quick)
            if "compare" in parts:
                res["compare"] = {}
                for name, spec in {**init_runs, **comp_runs}.items():
                    log(f"{name}: {base} against this tree")
                    res["compare"][name] = side_by_side({base: trees[base], "this": this}, spec, repeats, log)
                    if spec["task"] == "compress":
                        r = res["compare"][name]
                        res["compare"][f"compression to {r['this']['triangles']} triangles ({r['this']['passes']} passes)"] = {
                            lab: {"wall": v["wall_all"], "cpu": v["cpu_all"]} for lab, v in r.items()}
                res["also"] = {}
                for rev in also:
                    res["also"][rev] = {}
                    for name, spec in {**init_runs, **comp_runs}.items():
                        log(f"{name}: {rev} against {base}")
                        r = res["also"][rev][name] = side_by_side({rev: trees[rev], base: trees[base]}, spec, repeats, log)
                        if spec["task"] == "compress":
                            res["also"][rev][f"compression to {r[base]['triangles']} triangles ({r[base]['passes']} passes)"] = {
                                lab: {"wall": v["wall_all"], "cpu": v["cpu_all"]} for lab, v in r.items()}
            if "pictures" in parts:
                log(f"triclast init with and without its pictures: {base} and this tree, interleaved")
                res["pictures"] = pictures_bench({base: trees[base], "this": this}, repeats, log)
            if "kernels" in parts:
                log("the exact and Shapely kernels, this tree")
                most = 20000 if not quick else 2000
                long_run = {f"the long run: seed 0, 1000 iterations, compressed to {most} triangles":
                            {"task": "long", "iterations": 1000, "max_triangles": most}}
                res["kernels"] = kernels_bench(this, {**{k: v for k, v in init_runs.items() if v["nx"] <= 40}, **comp_runs,
                                                      **long_run}, repeats, log)
                if paper:
                    log("triclast paper --accuracy MODE: the exact and Shapely kernels, this tree")
                    res["paper_kernels"] = paper_kernels_bench(this, max(1, repeats // 2), log)
            if paper_base:
                log("triclast paper: base against this tree")
                res["paper"] = paper_bench({base: trees[base], "this": this}, max(2, repeats // 2), log)
        finally:
            for src in trees.values():
                drop_worktree(src.parent)
        if "process" in parts:
            log("triclast init as a whole process")
            res["process"] = process_bench(this, repeats, log)
        if "growth" in parts:
            log("growth")
            res["growth"] = growth(this, log, quick)
        if "profile" in parts:
            log("profile")
            res["profile"] = run_child(this, {"task": "profile", "iterations": 1000 if not quick else 200})
            (out / "profile.txt").write_text(res["profile"]["text"])
    (out / "speed.json").write_text(json.dumps(res, indent=1, default=str) + "\n")
    (out / "performance_section.md").write_text(section(res))
    if docs is not None:
        write_docs(res, docs)
    log(f"done: {out}")
    return res


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--child", help=argparse.SUPPRESS)
    p.add_argument("--out")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--docs", nargs="?", const="docs", default=None)
    p.add_argument("--base", default=BASE, help=f"the commit to compare with (default {BASE})")
    p.add_argument("--also", nargs="*", default=[], help="more commits, each compared with --base")
    p.add_argument("--repeats", type=int, default=None)
    p.add_argument("--paper", action="store_true", help="also time `triclast paper` (slow)")
    p.add_argument("--sizes", nargs="*", type=int, choices=[10, 40, 100], default=[10, 40, 100],
                   help="the initialisations timed (nx = ny; default all three)")
    p.add_argument("--parts", nargs="*", choices=["hashes", "compare", "kernels", "process", "pictures", "growth", "profile"],
                   default=None)
    args = p.parse_args(argv)
    if args.child:
        print(json.dumps(child(json.loads(args.child))))
        return 0
    if not args.out:
        p.error("--out is required")
    run(args.out, quick=args.quick, docs=args.docs, log=lambda s: print(s, flush=True), base=args.base, also=args.also,
        repeats=args.repeats, paper=args.paper, parts=args.parts, sizes=tuple(args.sizes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
