"""What accuracy costs in time: every accuracy mode against the exact reference.

Run from the repository root::

    PYTHONPATH=src python bench/accuracy.py --quick --out /tmp/acc      # a few minutes
    PYTHONPATH=src python bench/accuracy.py --out /tmp/acc --docs       # the full study, docs/accuracy.md

or ``triclast bench accuracy --out DIR [--quick] [--docs]``.  Run it niced on a
shared machine (``nice -n 10``).  With ``--docs`` the study's results.json is
kept beside the page (``docs/accuracy/results.json``), and::

    PYTHONPATH=src python bench/accuracy.py --redraw --out /tmp/acc --docs

redraws the figures and the page's results from it without the study.

For each scene (solid array nx x ny, pattern "/"), seed and mode setting
the same run is made: ``iterations`` initialisation iterations (R12), then
``passes`` compression passes (R15-R18, m = a = 3), with the event log on.
Per run: the CPU time of the iterations and of the passes (the process's,
``time.process_time``: the machine is shared, so wall time would measure
the other jobs; the state's constraints are recorded before the clock
starts; the load average is sampled every 30 s beside it); against the exact run
of the same scene and seed: the first diverging event, the final
sub-sample void ratio difference, broken invariants left (overlaps,
unstable triangles; exact checks on the exported state), the mean
coordination number difference (R15, exact on both).  ``rational`` is
the reference the contract names; wherever it ran, its hash and event log
are checked equal to ``exact`` (they always were), so the others are
compared with the cheaper ``exact`` log.  A run that raises (an overlap
found by the engine, the R8 guard) is a failure: it counts as diverged at
the event where it stopped.

Timing: the seed-0 run of each setting is repeated ``repeats`` times in
this one process; the table shows the median with min and max.

The Shapely kernel (``shapely``, certified against exact, and
``shapely-float``, plain float64) gets three more studies: the decisions it
handed to the exact kernel, by kind (every row); ``kernel_costs``, the
price of one decision (a sweep: first_contact per call; a contact count:
the exact kernel's per-triangle loop against GEOS per triangle and GEOS
for the whole set at once); and ``divergence``, at least 20 seeds of the
default sample and 20 scenes of fragments deeper than float64, where
``shapely-float`` shows what plain float64 geometry does.  ``paper`` times
the paper's default run (10x10, 1000 iterations, then the compression to
2083 triangles) in every mode.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import random
import statistics
import subprocess
import sys
import threading
import time
from fractions import Fraction
from pathlib import Path

from triclast.accuracy import compare_runs, first_divergence, mode_hash, mode_simulation, share_diverged
from triclast.kernel.modes import make_kernel

FRACTURE = dict(m=3.0, a=3.0)

#: (mode, setting) in table order
SETTINGS = [("exact", {}), ("rational", {})] + [("float-eps", {"eps": e}) for e in (1e-3, 1e-6, 1e-9, 1e-12)] + [
    ("stepping", {"h": h}) for h in (1 / 4, 1 / 16, 1 / 64, 1 / 256, 0.1)
] + [("shapely", {}), ("shapely-float", {})]
QUICK_SETTINGS = [("exact", {}), ("rational", {}), ("float-eps", {"eps": 1e-3}), ("float-eps", {"eps": 1e-12}),
                  ("stepping", {"h": 1 / 4}), ("stepping", {"h": 1 / 64}), ("shapely", {}), ("shapely-float", {})]
#: the paper's default run (10x10, seed 0, 1000 iterations, compression to 2083 triangles or 1193 passes), per mode
PAPER_SETTINGS = [("exact", {}), ("rational", {}), ("float-eps", {"eps": 1e-9}), ("stepping", {"h": 1 / 64}),
                  ("shapely", {}), ("shapely-float", {})]

#: per scene: seeds, iterations, passes, repeats of the seed-0 run
FULL = {
    (5, 5): dict(seeds=(0, 1, 2, 3, 4), iterations=1000, passes=100, repeats=3),
    # 250 passes: the finest features reach about 2**-12, below the coarsest eps
    (10, 10): dict(seeds=(0, 1), iterations=1000, passes=250, repeats=2),
    (40, 40): dict(seeds=(0,), iterations=1000, passes=30, repeats=1, skip=("stepping h=1/256", "stepping h=0.1")),
}
QUICK = {
    (5, 5): dict(seeds=(0, 1), iterations=300, passes=40, repeats=1),
    (10, 10): dict(seeds=(0, 1), iterations=200, passes=30, repeats=2),
}
GROWTH_SIZES = (10, 20, 40)
#: the share of runs diverging within this many events of the start of the compression
DIVERGE_N = 2000


def machine():
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = None
    try:
        commit = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True,
                                cwd=Path(__file__).resolve().parent, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "?"
    return {
        "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "commit": commit,
        "nproc": os.cpu_count(),
        "cpu": cpu,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "load_at_start": load,
    }


class LoadSampler:
    """The machine's 1-minute load average every *period* seconds while the study runs (a daemon thread)."""

    def __init__(self, period=30.0):
        self.period = period
        self.samples = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while True:
            try:
                self.samples.append(round(os.getloadavg()[0], 2))
            except OSError:
                return
            if self._stop.wait(self.period):
                return

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    def summary(self):
        s = self.samples
        return {"min": min(s), "median": statistics.median(s), "max": max(s), "samples": len(s),
                "period_s": self.period} if s else None


def label(mode, setting):
    return make_kernel(mode, **setting).label


def one_run(mode, setting, nx, ny, seed, iterations, passes):
    """Run once; returns (sim, init seconds, compress seconds, error text or None)."""
    sim = mode_simulation(mode, nx=nx, ny=ny, seed=seed, events=True, fracture=dict(FRACTURE), **setting)
    err = None
    ti = tc = None
    try:
        sim.start()  # constraints of the solid array: not part of an iteration
        t0 = time.process_time()
        sim.initialise(iterations)
        ti = time.process_time() - t0
        sim.init_events = len(sim.events)
        t0 = time.process_time()
        sim.compress(passes)
        tc = time.process_time() - t0
    except Exception as exc:  # a failure of the mode is a result, not a crash of the benchmark
        err = f"{type(exc).__name__}: {exc}"
    return sim, ti, tc, err


def _stats(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "n": len(xs)}


def merge_counts(summaries):
    """Decisions and fallbacks of several runs' kernels, summed (None for a kernel that counts nothing)."""
    out = None
    for k in summaries:
        if "decisions" not in k:
            continue
        if out is None:
            out = {"decisions": {}, "fallbacks": {}}
        for part in ("decisions", "fallbacks"):
            for kind, n in k[part].items():
                out[part][kind] = out[part].get(kind, 0) + n
    return out


def fallback_text(counts):
    """'0 of 1.2e+06' or '12 of 3.4e+05 (coordinate beyond float64 12)' for a table cell; '-' when not counted."""
    if not counts:
        return "-"
    dec = sum(counts["decisions"].values())
    fb = sum(counts["fallbacks"].values())
    text = f"{fb} of {dec:.2g}"
    if fb:
        text += " (" + "; ".join(f"{kind} {n}" for kind, n in sorted(counts["fallbacks"].items())) + ")"
    return text


def share_within(runs, n=None):
    """Share of runs that diverged before *n* events into the compression (no run diverged in the initialisation)."""
    n = DIVERGE_N if n is None else n
    return share_diverged([None if r["first"] is None else r["first"] - r["ref_init_events"] for r in runs], n)


def run_scene(nx, ny, cfg, settings, log=print):
    """All settings on one scene; returns a list of rows (one per setting)."""
    iters, passes = cfg["iterations"], cfg["passes"]
    refs = {}
    for seed in cfg["seeds"]:
        t0 = time.process_time()
        refs[seed] = one_run("exact", {}, nx, ny, seed, iters, passes)
        if refs[seed][3]:
            raise RuntimeError(f"the exact reference failed: {refs[seed][3]}")
        log(f"  {nx}x{ny} seed {seed}: exact reference {time.process_time() - t0:.1f} s, {len(refs[seed][0].events)} events")
    rows = []
    for mode, setting in settings:
        name = label(mode, setting)
        if name in cfg.get("skip", ()):
            continue
        times_i, times_c, runs = [], [], []
        for seed in cfg["seeds"]:
            ref = refs[seed][0]
            if mode == "exact":
                sim, ti, tc, err = refs[seed]
            else:
                sim, ti, tc, err = one_run(mode, setting, nx, ny, seed, iters, passes)
            if seed == cfg["seeds"][0]:
                times_i.append(ti)
                times_c.append(tc)
                for _ in range(cfg["repeats"] - 1):
                    _, ti2, tc2, _ = one_run(mode, setting, nx, ny, seed, iters, passes)
                    times_i.append(ti2)
                    times_c.append(tc2)
            m = compare_runs(ref, sim, coordination=True)
            if err is not None and m["first"] is None:
                m["first"] = len(sim.events)
            m.update(seed=seed, error=err, ref_events=len(ref.events), ref_init_events=ref.init_events,
                     triangles=len(sim.state), kernel=sim.state.kernel.summary())
            # where it went wrong: in the initialisation or in the compression
            m["stage"] = None if m["first"] is None else ("init" if m["first"] < ref.init_events else "compress")
            if mode == "rational":
                m["agrees_with_exact"] = m["same_hash"] and first_divergence(ref.events, sim.events) is None
            runs.append(m)
        firsts = [r["first"] for r in runs]
        row = {
            "scene": f"{nx}x{ny}",
            "mode": mode,
            "setting": setting,
            "label": name,
            "iterations": iters,
            "passes": passes,
            "init_per_1000": _stats([None if t is None else t * 1000 / iters for t in times_i]),
            "compress_per_100": _stats([None if t is None else t * 100 / passes for t in times_c]) if passes else None,
            "runs": runs,
            "diverged": sum(f is not None for f in firsts),
            "share_within_n": share_within(runs),
            "first_median": statistics.median([f for f in firsts if f is not None]) if any(f is not None for f in firsts) else None,
            "de_max": max(abs(r["de"]) for r in runs),
            "overlaps": sum(r["overlaps"] for r in runs),
            "unstable": sum(r["unstable"] for r in runs),
            "dc_mean": statistics.mean(abs(r.get("dc", 0.0)) for r in runs),
            "failures": sum(r["error"] is not None for r in runs),
            "diverged_in_init": sum(r["stage"] == "init" for r in runs),
            "kernel": merge_counts(r["kernel"] for r in runs),
        }
        rows.append(row)
        ti = row["init_per_1000"]
        log(f"  {nx}x{ny} {name:24s} init {ti['median'] if ti else float('nan'):8.2f} s/1000"
            f"  diverged {row['diverged']}/{len(runs)}  first {row['first_median']}  |de| {row['de_max']:.3g}"
            f"  overlaps {row['overlaps']} unstable {row['unstable']} failures {row['failures']}")
    return rows


def growth(sizes=GROWTH_SIZES, quick=False, log=print, modes=("exact", "rational", "shapely")):
    """Time per iteration and per pass against triangle count, exact, rational and shapely.

    Each sample runs as many iterations as a fixed share of its triangles
    (the looseness of the sample, which decides what an iteration costs,
    then matches across sizes), then a few passes.
    """
    share = 0.1 if quick else 0.4
    out = []
    for mode in modes:
        for n in sizes:
            iters = max(10, int(share * 2 * n * n))
            passes = (2 if quick else 5) if mode == "rational" else (5 if quick else 20)
            sim = mode_simulation(mode, nx=n, ny=n, seed=0, fracture=dict(FRACTURE))
            sim.start()
            n0 = len(sim.state)
            t0 = time.process_time()
            sim.initialise(iters)
            ti = (time.process_time() - t0) / iters
            n1 = len(sim.state)
            t0 = time.process_time()
            sim.compress(passes)
            tp = (time.process_time() - t0) / passes
            n2 = len(sim.state)
            out.append({"mode": mode, "n": n, "triangles_init": (n0 + n1) / 2, "per_iteration": ti,
                        "triangles_compress": (n1 + n2) / 2, "per_pass": tp, "iterations": iters, "passes": passes})
            log(f"  growth {mode} {n}x{n}: {ti * 1e3:.2f} ms/iteration over {iters} ({(n0 + n1) / 2:.0f} triangles), "
                f"{tp * 1e3:.1f} ms/pass over {passes}")
    return out


# ------------------------------------------------------------ the paper's default run, per mode
def paper_default(settings=PAPER_SETTINGS, quick=False, log=print):
    """The paper's default run in each mode: 10x10, seed 0, 1000 iterations, then compression to 2083 triangles."""
    n, iters = (5, 300) if quick else (10, 1000)
    stop = dict(max_triangles=400 if quick else 2083, max_passes=1193)
    ref_hash = None
    out = []
    for mode, setting in settings:
        sim = mode_simulation(mode, nx=n, ny=n, seed=0, fracture=dict(FRACTURE, **stop), **setting)
        row = {"label": label(mode, setting), "mode": mode, "scene": f"{n}x{n}", "iterations": iters, "error": None}
        try:
            sim.start()
            t0 = time.process_time()
            sim.initialise(iters)
            row["init_s"] = time.process_time() - t0
            t0 = time.process_time()
            row["stopped_by"] = sim.compress()
            row["compress_s"] = time.process_time() - t0
        except Exception as exc:  # a failure of the mode is a result
            row["error"] = f"{type(exc).__name__}: {exc}"
        fr = sim.effect("fracture")
        row.update(passes=fr.passes, triangles=len(sim.state), kernel=sim.state.kernel.summary())
        try:
            row["hash"] = mode_hash(sim.state)
        except Exception as exc:
            row["hash"] = f"({type(exc).__name__})"
        if mode == "exact":
            ref_hash = row["hash"]
        row["same_hash"] = row["hash"] == ref_hash
        out.append(row)
        log(f"  paper default {row['label']:18s} init {row.get('init_s', float('nan')):7.2f} s  compression "
            f"{row.get('compress_s', float('nan')):7.2f} s  {row['passes']} passes {row['triangles']} triangles  "
            f"same hash {row['same_hash']}  {row['error'] or ''}")
    return out


def paper_table(rows):
    lines = ["| mode | init CPU s (1000 it) | compression CPU s | passes | triangles | hash = exact "
             "| decisions handed to exact (kinds) | failure |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ti = f"{r['init_s']:.2f}" if "init_s" in r else "-"
        tc = f"{r['compress_s']:.2f}" if "compress_s" in r else "-"
        counts = r["kernel"] if "decisions" in r["kernel"] else None
        lines.append(f"| {r['label']} | {ti} | {tc} | {r['passes']} | {r['triangles']} | {'yes' if r['same_hash'] else 'no'} | "
                     f"{fallback_text(counts)} | {r['error'] or '-'} |")
    return "\n".join(lines)


# ------------------------------------------------------------ the price of one decision
def kernel_costs(sizes=GROWTH_SIZES, quick=False, log=print):
    """What a sweep and a contact count cost in each kernel, on loose samples of each size.

    Sweeps: every triangle in every direction, its maxfall from a fresh
    R-tree query (the engine's own call), per call.  Contacts: one full
    count (every triangle, R15), the exact kernel's per-triangle loop
    against GEOS per triangle and GEOS for the whole set at once.
    """
    from triclast.effects import Falling
    from triclast.effects.coordination import Coordination

    kernels = [("exact", lambda: make_kernel("exact")), ("shapely", lambda: make_kernel("shapely")),
               ("shapely contacts=triangle", lambda: make_kernel("shapely", contacts="triangle")),
               ("shapely-float", lambda: make_kernel("shapely-float"))]
    repeats = 1 if quick else 3
    out = []
    for n in sizes:
        base = mode_simulation("exact", nx=n, ny=n, seed=0)
        base.initialise(max(10, int(0.1 * 2 * n * n)))
        for name, make in kernels:
            st = base.state.copy(make())
            f = Falling.detached(st)
            tris = list(st)
            best_sweep = best_count = None
            for _ in range(repeats):
                t0 = time.process_time()
                for t in tris:
                    for d in (0, 1, 2):
                        f.invalidate()
                        f.maxfall(t, d)
                dt = (time.process_time() - t0) / (3 * len(tris))
                best_sweep = dt if best_sweep is None else min(best_sweep, dt)
                co = Coordination(st, incremental=False)
                t0 = time.process_time()
                c = co.update()
                dt = time.process_time() - t0
                best_count = dt if best_count is None else min(best_count, dt)
            row = {"n": n, "kernel": name, "triangles": len(tris), "maxfall_us": best_sweep * 1e6,
                   "count_ms": best_count * 1e3, "contacts": sum(c.values())}
            out.append(row)
            log(f"  kernel costs {n}x{n} {name:26s} maxfall {row['maxfall_us']:7.1f} us   full contact count {row['count_ms']:8.1f} ms"
                f"  ({row['contacts']} contact ends)")
    return out


def costs_table(rows):
    lines = ["| sample | triangles | kernel | one maxfall (us, CPU) | one full contact count (ms, CPU) |", "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['n']}x{r['n']} | {r['triangles']} | {r['kernel']} | {r['maxfall_us']:.1f} | {r['count_ms']:.1f} |")
    return "\n".join(lines)


# ------------------------------------------------------------ divergence of shapely-float
def deep_fragment(r):
    """The unit lower "/" triangle split r times keeping child A (R4), moved to the origin: exact Fractions."""
    pts = [Fraction(v) for v in (1, 0, 1, 1, 0, 0)]
    for _ in range(r):
        px, py, qx, qy, rx, ry = pts
        pts = [(qx + rx) / 2, (qy + ry) / 2, px, py, qx, qy]
    x0, y0 = min(pts[0::2]), min(pts[1::2])
    return [(pts[i] - x0, pts[i + 1] - y0) for i in (0, 2, 4)]


def deep_scene(seed, fragments=12):
    """A floor row of four unit squares and *fragments* fragments of generation 40-120 dropped onto it.

    Each fragment sits in its own cell of a 1/4 grid, nudged inside it by
    a random dyadic offset as fine as its own size, so that its coordinates
    need up to about 70 bits: deeper than any float64 holds.
    """
    from triclast.scene import build_hand_made
    from triclast.state import square_halves

    rng = random.Random(seed)
    tris = []
    for i in range(4):
        for c in square_halves(i, 0, "/"):
            tris.append(((c[0], c[1]), (c[2], c[3]), (c[4], c[5])))
    for i, j in rng.sample([(i, j) for i in range(16) for j in range(6, 30)], fragments):
        r = rng.randrange(40, 121)
        bits = r // 2 + 11
        ox = Fraction(i, 4) + Fraction(rng.randrange(2 ** (bits - 3)), 2**bits)
        oy = Fraction(j, 4) + Fraction(rng.randrange(2 ** (bits - 3)), 2**bits)
        tris.append(tuple((x + ox, y + oy) for x, y in deep_fragment(r)))
    return build_hand_made(4, 8, tris)


def _diverged_run(ref, sim, err):
    first = first_divergence(ref.events, sim.events)
    if err is not None and first is None:
        first = len(sim.events)
    try:
        same = mode_hash(sim.state) == mode_hash(ref.state)
    except Exception:
        same = False
    return {"first": first, "same_hash": same and err is None, "error": err, "kernel": sim.state.kernel.summary(),
            "events": len(ref.events)}


def divergence(seeds=range(20), quick=False, log=print):
    """Shapely (certified) and shapely-float against exact on many seeds: the default sample, and deep scenes."""
    from triclast.effects import Falling
    from triclast.simulation import Simulation

    n, iters, passes = (4, 100, 20) if quick else (5, 1000, 100)
    seeds = list(seeds)
    out = {"sample": {"scene": f"{n}x{n}", "iterations": iters, "passes": passes, "seeds": seeds, "runs": {}},
           "deep": {"scene": "4 x 1 floor row + 12 fragments of generation 40-120", "seeds": seeds, "runs": {}}}
    for mode in ("shapely", "shapely-float"):
        out["sample"]["runs"][mode] = []
        out["deep"]["runs"][mode] = []
    for seed in seeds:
        ref, *_ = one_run("exact", {}, n, n, seed, iters, passes)
        for mode in ("shapely", "shapely-float"):
            sim, _, _, err = one_run(mode, {}, n, n, seed, iters, passes)
            out["sample"]["runs"][mode].append(_diverged_run(ref, sim, err))
        base = deep_scene(seed)
        sims = {}
        for mode in ("exact", "shapely", "shapely-float"):
            sim = Simulation(base.copy(make_kernel(mode)), seed=seed, effects=[Falling()], events=True)
            err = None
            try:
                sim.start()
            except Exception as exc:
                err = f"{type(exc).__name__}: {exc}"
            if mode == "exact" and err:
                raise RuntimeError(f"the exact reference failed on deep scene {seed}: {err}")
            sims[mode] = (sim, err)
        for mode in ("shapely", "shapely-float"):
            out["deep"]["runs"][mode].append(_diverged_run(sims["exact"][0], *sims[mode]))
        log(f"  divergence seed {seed}: " + ", ".join(
            f"{part} {mode} first {out[part]['runs'][mode][-1]['first']}"
            for part in ("sample", "deep") for mode in ("shapely", "shapely-float")))
    for part in ("sample", "deep"):
        for mode, runs in out[part]["runs"].items():
            firsts = [r["first"] for r in runs if r["first"] is not None]
            out[part][mode] = {
                "diverged": len(firsts), "runs": len(runs), "share": len(firsts) / len(runs),
                "first_median": statistics.median(firsts) if firsts else None,
                "first_min": min(firsts) if firsts else None,
                "failures": sum(r["error"] is not None for r in runs),
                "same_hash": sum(r["same_hash"] for r in runs),
                "events_median": statistics.median(r["events"] for r in runs),
                "kernel": merge_counts(r["kernel"] for r in runs),
            }
    return out


def divergence_table(div):
    lines = ["| scene | mode | runs | diverged | share diverged | first diverging event (median, min) | events in the exact run (median) | "
             "same hash | failures | decisions handed to exact (kinds) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for part in ("sample", "deep"):
        d = div[part]
        scene = d["scene"] + (f", {d['iterations']} iterations then {d['passes']} passes" if part == "sample" else ", settled")
        for mode in ("shapely", "shapely-float"):
            r = d[mode]
            first = "-" if r["first_median"] is None else f"{r['first_median']:.0f}, {r['first_min']}"
            lines.append(f"| {scene} | {mode} | {r['runs']} | {r['diverged']} | {r['share']:.2f} | {first} | {r['events_median']:.0f} | "
                         f"{r['same_hash']}/{r['runs']} | {r['failures']} | {fallback_text(r['kernel'])} |")
    return "\n".join(lines)


# ------------------------------------------------------------------ output
def _t(s):
    if s is None:
        return "- (seed 0 failed)"
    return f"{s['median']:.2f} ({s['min']:.2f}-{s['max']:.2f})" if s["n"] > 1 else f"{s['median']:.2f}"


def table(rows):
    head = ("| scene | mode | init CPU s / 1000 it | compress CPU s / 100 passes | diverged runs | "
            f"share diverged within {DIVERGE_N} events of compression | "
            "median first divergence, events into compression | diverged in init | max abs de | overlaps | unstable | "
            "mean abs dC | failures | "
            "decisions handed to exact (kinds) |")
    lines = [head, "|" + "---|" * 14]
    for r in rows:
        n = len(r["runs"])
        into = [run["first"] - run["ref_init_events"] for run in r["runs"] if run["first"] is not None]
        first = "-" if not into else f"{statistics.median(into):.0f}"
        lines.append(
            f"| {r['scene']} | {r['label']} | {_t(r['init_per_1000'])} | {_t(r['compress_per_100'])} | {r['diverged']}/{n} | "
            f"{r['share_within_n']:.2f} | {first} | {r.get('diverged_in_init', '?')} | {r['de_max']:.2g} | "
            f"{r['overlaps']} | {r['unstable']} | {r['dc_mean']:.3g} | {r['failures']} | "
            f"{fallback_text(r.get('kernel'))} |"
        )
    return "\n".join(lines)


#: the two figures' captions, set under them in docs/accuracy.md (the pictures hold none)
CAPTIONS = {
    "accuracy": "Time against divergence, one panel a scene: each setting's median CPU time of 1000 initialisation "
                "iterations and 100 compression passes (log axis), against the median over the seeds of the share of "
                "the exact engine's event log its runs followed before they first diverged (1: they never did); colour "
                "the mode, marker its tolerance $\\varepsilon$ or step $h$, an open marker where a run failed.",
    "accuracy_growth": "How the cost grows with the sample (10 x 10, 20 x 20, 40 x 40): the CPU time of one "
                       "initialisation iteration and of one compression pass against the triangle count (the mean "
                       "of the timed run's first and last), log-log.",
}

#: each mode's colour in the figures; within float-eps and stepping a marker tells the settings apart
COLORS = {"exact": "black", "rational": "tab:blue", "float-eps": "tab:orange", "stepping": "tab:red",
          "shapely": "tab:green", "shapely-float": "tab:purple"}
MARKERS = ("v", "s", "D", "^", "P")


def setting_text(mode, setting):
    """A setting's legend text in maths: 'float-eps, $\\varepsilon = 10^{-9}$', 'stepping, $h = 1/64$', 'exact'."""
    import math

    if "eps" in setting:
        k = math.log10(setting["eps"])
        return f"{mode}, $\\varepsilon = 10^{{{round(k)}}}$" if abs(k - round(k)) < 1e-9 else \
            f"{mode}, $\\varepsilon = {setting['eps']:g}$"
    if "h" in setting:
        inv = 1 / setting["h"]
        dyadic = inv == round(inv) and round(inv) & (round(inv) - 1) == 0  # 1/4, 1/64, ...; 0.1 is written as given
        return f"{mode}, $h = 1/{round(inv)}$" if dyadic else f"{mode}, $h = {setting['h']:g}$"
    return mode


def setting_styles(rows):
    """{label: (colour, marker, legend text)} of the rows' settings, in table order."""
    out, seen = {}, {}
    for r in rows:
        if r["label"] in out:
            continue
        mode = r["mode"]
        i = seen.get(mode, 0)
        seen[mode] = i + 1
        marker = MARKERS[i % len(MARKERS)] if mode in ("float-eps", "stepping") else "o"
        out[r["label"]] = (COLORS[mode], marker, setting_text(mode, r.get("setting") or {}))
    return out


def plot(rows, growth_rows, out):
    """accuracy.{pdf,png} and accuracy_growth.{pdf,png} in *out* (a vector PDF beside a 300 dpi PNG, triclast's style)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.lines import Line2D

    from triclast import plot as tplot

    out = Path(out)
    written = []
    with tplot.style():
        scenes = list(dict.fromkeys(r["scene"] for r in rows))
        styles = setting_styles(rows)
        fig, axes = tplot.subplots(1, len(scenes), figsize=(7.2, 3.9), sharey=True, layout="constrained")
        for ax, scene in zip(axes, scenes):
            for r in (r for r in rows if r["scene"] == scene):
                ti, tc = r["init_per_1000"], r["compress_per_100"]
                if ti is None:
                    continue
                x = ti["median"] + (tc["median"] if tc else 0.0)
                # how far into the reference log the run stayed identical (1 = to the end)
                fr = [1.0 if run["first"] is None else run["first"] / run["ref_events"] for run in r["runs"]]
                color, marker, _ = styles[r["label"]]
                ax.scatter([x], [statistics.median(fr)], s=22, zorder=3, marker=marker, linewidths=0.9,
                           edgecolors=color, facecolors="none" if r["failures"] > 0 else color)
            ax.set_xscale("log")
            tplot.log_ticks(ax, "x")
            ax.set_ylim(-0.05, 1.08)
            ax.axhline(1.0, color="grey", lw=0.5, ls=":")
            ax.set_title(scene.replace("x", " x ") + " sample")
        # one x label under the panels (each its own range): too long to repeat under panels a third of a page wide
        fig.supxlabel("CPU time of 1000 iterations + 100 passes (s, log scale)", fontsize=8)
        axes[0].set_ylabel("share of the exact event log followed (median)")
        # the legend a column at a time: the exact and the Shapely modes, float-eps's tolerances, stepping's steps
        columns = [[k for k in styles if not k.startswith(("float-eps", "stepping"))],
                   [k for k in styles if k.startswith("float-eps")], [k for k in styles if k.startswith("stepping")]]
        columns = [c for c in columns if c]
        columns[0] = columns[0] + ["failed"]
        rows_n = max(len(c) for c in columns)
        handles, texts = [], []
        for col in columns:
            for k in col + [None] * (rows_n - len(col)):  # a blank entry keeps the columns aligned
                if k is None:
                    handles.append(Line2D([], [], ls="", marker=""))
                    texts.append(" ")
                elif k == "failed":
                    handles.append(Line2D([], [], marker="o", ls="", color="grey", markerfacecolor="none"))
                    texts.append("a run failed (open marker)")
                else:
                    color, marker, text = styles[k]
                    handles.append(Line2D([], [], marker=marker, ls="", color=color))
                    texts.append(text)
        fig.legend(handles, texts, loc="outside upper center", ncols=len(columns), frameon=False)
        written += tplot.save_all(fig, [out / "accuracy.pdf", out / "accuracy.png"])

        fig, axes = tplot.subplots(1, 2, figsize=(7.2, 3.0), layout="constrained")
        for mode in ("exact", "rational", "shapely"):
            g = [x for x in growth_rows if x["mode"] == mode]
            if not g:
                continue
            c = COLORS[mode]
            axes[0].loglog([x["triangles_init"] for x in g], [x["per_iteration"] * 1e3 for x in g], "o-", color=c, label=mode)
            axes[1].loglog([x["triangles_compress"] for x in g], [x["per_pass"] * 1e3 for x in g], "o-", color=c, label=mode)
        axes[0].set_xlabel("triangles (mean of the timed run)")
        axes[0].set_ylabel("CPU time per initialisation iteration (ms)")
        axes[1].set_xlabel("triangles (mean of the timed run)")
        axes[1].set_ylabel("CPU time per compression pass (ms)")
        for a in axes:
            if a.get_lines():
                tplot.log_ticks(a, "x")
                tplot.log_ticks(a, "y")
            if a.get_legend_handles_labels()[0]:
                a.legend()
            a.grid(True, which="both", lw=0.3)
        written += tplot.save_all(fig, [out / "accuracy_growth.pdf", out / "accuracy_growth.png"])
    return written


def slope(xs, ys):
    """Least-squares slope of log y against log x (the growth exponent)."""
    import math

    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = statistics.mean(lx), statistics.mean(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def growth_table(growth_rows):
    lines = ["| mode | sample | triangles (init) | CPU ms / iteration | triangles (compress) | CPU ms / pass |",
             "|---|---|---|---|---|---|"]
    for g in growth_rows:
        lines.append(f"| {g['mode']} | {g['n']}x{g['n']} | {g['triangles_init']:.0f} | {g['per_iteration'] * 1e3:.2f} | "
                     f"{g['triangles_compress']:.0f} | {g['per_pass'] * 1e3:.1f} |")
    for mode in ("exact", "rational", "shapely"):
        g = [x for x in growth_rows if x["mode"] == mode]
        if len(g) >= 2:
            si = slope([x["triangles_init"] for x in g], [x["per_iteration"] for x in g])
            sp = slope([x["triangles_compress"] for x in g], [x["per_pass"] for x in g])
            lines.append(f"\nFitted growth, {mode}: time per iteration ~ n^{si:.2f}, time per pass ~ n^{sp:.2f} (n triangles).")
    return "\n".join(lines)


def run(out, quick=False, docs=None, log=print):
    """Run the benchmark, write results.json, table.md and the plots into *out* (and docs/ if *docs*)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    info = machine()
    cfgs = QUICK if quick else FULL
    settings = QUICK_SETTINGS if quick else SETTINGS
    t0, c0 = time.perf_counter(), time.process_time()
    rows = []
    with LoadSampler() as load:
        for (nx, ny), cfg in cfgs.items():
            log(f"scene {nx}x{ny}: seeds {list(cfg['seeds'])}, {cfg['iterations']} iterations, {cfg['passes']} passes")
            rows += run_scene(nx, ny, cfg, settings, log)
        log("cost growth")
        grow = growth(quick=quick, log=log)
        log("the paper's default run")
        paper = paper_default(quick=quick, log=log)
        log("the price of one decision")
        costs = kernel_costs(sizes=(10, 20) if quick else GROWTH_SIZES, quick=quick, log=log)
        log("divergence of the Shapely kernels")
        div = divergence(seeds=range(3) if quick else range(20), quick=quick, log=log)
    info["seconds"] = round(time.perf_counter() - t0, 1)
    info["cpu_seconds"] = round(time.process_time() - c0, 1)
    info["load"] = load.summary()
    info["timing"] = "CPU time of the process (time.process_time)"
    info["quick"] = quick
    results = {"machine": info, "config": {f"{k[0]}x{k[1]}": v for k, v in cfgs.items()}, "fracture": FRACTURE,
               "rows": rows, "growth": grow, "paper": paper, "costs": costs, "divergence": div}
    (out / "results.json").write_text(json.dumps(results, indent=1, default=str) + "\n")
    (out / "table.md").write_text("\n\n".join([table(rows), growth_table(grow), paper_table(paper), costs_table(costs),
                                                divergence_table(div)]) + "\n")
    plot(rows, grow, out)
    if docs is not None:
        write_docs(results, Path(docs), out)
    log(f"done in {info['seconds']} s: {out}")
    return results


def load_text(m):
    """The machine's load during the study, as the page says it."""
    ld = m.get("load")
    if ld:
        return (f"load average {ld['min']:.1f}-{ld['max']:.1f} (median {ld['median']:.1f}) on the machine's "
                f"{m['nproc']} cores while the study ran, sampled every {ld['period_s']:.0f} s (other jobs shared it)")
    return f"load average {m['load_at_start']:.2f} at the start (other jobs shared the machine)"


def redraw(results_path, out, docs=None, log=print):
    """The figures, table.md (and with *docs* the page's results) from a finished study's results.json, no study run."""
    results = json.loads(Path(results_path).read_text())
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.md").write_text("\n\n".join([table(results["rows"]), growth_table(results["growth"]),
                                                paper_table(results["paper"]), costs_table(results["costs"]),
                                                divergence_table(results["divergence"])]) + "\n")
    written = plot(results["rows"], results["growth"], out)
    if docs is not None:
        write_docs(results, Path(docs), out)
    log(f"redrawn from {results_path}: {', '.join(p.name for p in written)} in {out}")
    return results


def write_docs(results, docs, out):
    """docs/accuracy.md with the table, the plots and the reading (the reading is in docs/accuracy.md's template)."""
    import shutil

    docs.mkdir(parents=True, exist_ok=True)
    for name in ("accuracy", "accuracy_growth"):
        for suffix in (".pdf", ".png"):
            shutil.copy(out / f"{name}{suffix}", docs / f"{name}{suffix}")
    # the study's numbers beside the page, so that the figures and the tables can be redrawn without the study
    (docs / "accuracy").mkdir(exist_ok=True)
    (docs / "accuracy" / "results.json").write_text(json.dumps(results, indent=1, default=str) + "\n")
    md = docs / "accuracy.md"
    text = md.read_text() if md.exists() else ""
    m = results["machine"]
    block = [
        "<!-- results: generated by bench/accuracy.py; everything between these markers is rewritten -->",
        f"Measured {m['date']} at commit {m.get('commit', '?')} on {m['nproc']} x {m['cpu']}, Python {m['python']} "
        f"({m['platform']}); {load_text(m)}; the whole study took {m['seconds']:.0f} s"
        + (f" ({m['cpu_seconds']:.0f} s of CPU)" if "cpu_seconds" in m else "") + (" (--quick)" if m["quick"] else "")
        + f". Times are {'CPU time of the process' if 'cpu_seconds' in m else 'wall time'}; the numbers are kept in "
        "[accuracy/results.json](accuracy/results.json) (`python bench/accuracy.py --redraw --out DIR --docs` redraws "
        "the figures and this section from them).",
        "",
        "Runs: " + "; ".join(f"{k}: seeds {list(v['seeds'])}, {v['iterations']} iterations then {v['passes']} passes, "
                             f"{v['repeats']} timing repeat(s)" for k, v in results["config"].items()) + ".",
        "",
        table(results["rows"]),
        "",
        "![time against divergence](accuracy.png)",
        "",
        f"*{CAPTIONS['accuracy']}* ([PDF](accuracy.pdf))",
        "",
        "### How cost grows",
        "",
        growth_table(results["growth"]),
        "",
        "![cost growth](accuracy_growth.png)",
        "",
        f"*{CAPTIONS['accuracy_growth']}* ([PDF](accuracy_growth.pdf))",
        "",
        "### The paper's default run in each mode",
        "",
        f"{results['paper'][0]['scene']} sample, seed 0, {results['paper'][0]['iterations']} iterations, then the compression "
        "(m = a = 3) until 2083 triangles or 1193 passes; one run each, "
        f"{'CPU time' if 'cpu_seconds' in m else 'wall time'}.",
        "",
        paper_table(results["paper"]),
        "",
        "### The price of one decision (Shapely against exact)",
        "",
        "Loose samples (0.2 n^2 iterations of the n x n sample, seed 0); CPU time, best of the repeats. A maxfall is the "
        "engine's own call from a fresh R-tree query (every triangle, every direction); a full contact count is R15 for "
        "every triangle at once (a compression pass recomputes only the triangles that changed).",
        "",
        costs_table(results["costs"]),
        "",
        "### Divergence of the Shapely kernels from exact",
        "",
        divergence_table(results["divergence"]),
        "<!-- end of results -->",
    ]
    start, end = "<!-- results:", "<!-- end of results -->"
    if start in text and end in text:
        a = text.index(start)
        b = text.index(end) + len(end)
        text = text[:a] + "\n".join(block) + text[b:]
    else:
        text = text + "\n## Results\n\n" + "\n".join(block) + "\n"
    md.write_text(text)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, help="folder for results.json, table.md and the plots")
    p.add_argument("--quick", action="store_true", help="a few minutes: fewer settings, seeds, iterations")
    p.add_argument("--docs", nargs="?", const="docs", default=None, help="also rewrite the results of docs/accuracy.md")
    p.add_argument("--redraw", nargs="?", const="docs/accuracy/results.json", default=None, metavar="RESULTS",
                   help="run no study: draw the figures and tables (with --docs, the page's results) from a finished "
                        "study's results.json (default docs/accuracy/results.json)")
    args = p.parse_args(argv)
    log = lambda s: print(s, flush=True)  # noqa: E731
    if args.redraw is not None:
        redraw(args.redraw, args.out, docs=args.docs, log=log)
    else:
        run(args.out, quick=args.quick, docs=args.docs, log=log)
    return 0


if __name__ == "__main__":
    sys.exit(main())
