"""Speed of the exact engine in initialisation (R12): iterations per second, growth, profile.

Run from the repository root::

    PYTHONPATH=src python bench/speed.py --out /tmp/speed [--quick] [--docs]

or ``triclast bench speed --out DIR``.

- iterations per second of R12 on the default 10x10 sample, seed 0, 1000
  iterations (the solid array's constraints recorded before the clock
  starts), median with min and max of repeated runs in this one process;
- how one iteration's cost grows with the sample: 10x10, 20x20, 40x40,
  each run for as many iterations as 40 % of its triangles (so that the
  samples are equally loose when measured), with the fitted exponent of
  time per iteration against triangle count;
- a cProfile summary of one 1000-iteration run of the default sample:
  where the time goes (own time per function, and the cumulative time of
  the engine's stages).

``--docs`` rewrites the "Initialisation (R12)" section of
docs/performance.md (other sections are left as they are).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import math
import pstats
import statistics
import sys
import time
from pathlib import Path

from triclast.effects import Falling, Removal, Replenishment
from triclast.simulation import Simulation
from triclast.state import State

SIZES = (10, 20, 40)
SECTION = "## Initialisation (R12)"


def machine():
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from accuracy import machine as _m

    return _m()


def make(n, seed=0):
    sim = Simulation(State.solid(n, n), seed=seed, effects=[Removal(), Falling(), Replenishment("/")])
    sim.start()
    return sim


def rate(iterations=1000, repeats=5):
    times = []
    for _ in range(repeats):
        sim = make(10)
        t0 = time.perf_counter()
        sim.initialise(iterations)
        times.append(time.perf_counter() - t0)
    return {"iterations": iterations, "seconds": times, "median": statistics.median(times), "min": min(times),
            "max": max(times), "per_second": iterations / statistics.median(times), "triangles": len(sim.state),
            "moves": sim.effect("falling").moves}


def growth(share=0.4, repeats=3):
    out = []
    for n in SIZES:
        iters = max(20, int(share * 2 * n * n))
        ts = []
        for _ in range(repeats):
            sim = make(n)
            n0 = len(sim.state)
            t0 = time.perf_counter()
            sim.initialise(iters)
            ts.append(time.perf_counter() - t0)
        out.append({"n": n, "iterations": iters, "triangles": (n0 + len(sim.state)) / 2,
                    "per_iteration": statistics.median(ts) / iters, "min": min(ts) / iters, "max": max(ts) / iters,
                    "moves_per_iteration": sim.effect("falling").moves / iters})
    return out


def slope(xs, ys):
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = statistics.mean(lx), statistics.mean(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def profile(iterations=1000):
    sim = make(10)
    pr = cProfile.Profile()
    pr.enable()
    sim.initialise(iterations)
    pr.disable()
    st = pstats.Stats(pr)
    total = st.total_tt
    rows = []
    for (fn, line, name), (cc, nc, tt, ct, _) in st.stats.items():
        rows.append({"function": f"{Path(fn).name}:{line}({name})", "calls": nc, "own": tt, "cumulative": ct})
    rows.sort(key=lambda r: -r["own"])
    buf = io.StringIO()
    pstats.Stats(pr, stream=buf).sort_stats("tottime").print_stats(25)
    stages = {}
    # (label, file, function): cumulative times, nested (settle contains blocked and apply_rule, ...)
    for lab, fname, func in (
        ("settling (R11), all of it", "falling.py", "settle"),
        ("  blocked: the three maxfalls of a resting check", "falling.py", "blocked"),
        ("  apply_rule: the kinematic rule (R8)", "falling.py", "apply_rule"),
        ("maxfall (R7), every call", "falling.py", "maxfall"),
        ("  exact sweeps, enter2", "sweep.py", "enter2"),
        ("  candidate queries (R-tree, images)", "falling.py", "_query"),
        ("R-tree updates after a move (reindex)", "state.py", "reindex"),
        ("removal (R12 draw, vacate, remove)", "removal.py", "apply"),
        ("replenishment (scan for the top, rows, their settling)", "replenish.py", "apply"),
    ):
        ct = sum(r["cumulative"] for r in rows if r["function"].startswith(f"{fname}:") and r["function"].endswith(f"({func})"))
        stages[lab] = ct
    return {"total": total, "top": rows[:15], "stages": stages, "text": buf.getvalue()}


def plot(grow, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.8))
    xs = [g["triangles"] for g in grow]
    ys = [g["per_iteration"] * 1e3 for g in grow]
    ax.loglog(xs, ys, "o-", color="black")
    from matplotlib.ticker import NullFormatter

    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())
    for g, x, y in zip(grow, xs, ys):
        ax.annotate(f"{g['n']}x{g['n']}", (x, y), fontsize=8, xytext=(4, -10), textcoords="offset points")
    ax.set_xlabel("triangles")
    ax.set_ylabel("ms per iteration (R12)")
    ax.grid(True, which="both", lw=0.3)
    ax.set_title("Exact engine: cost of one initialisation iteration", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def section(res, image=None):
    m, r, grow, prof = res["machine"], res["rate"], res["growth"], res["profile"]
    k = slope([g["triangles"] for g in grow], [g["per_iteration"] for g in grow])
    lines = [
        SECTION,
        "",
        f"Measured {m['date']} with bench/speed.py on {m['cpu']} (nproc {m['nproc']}), "
        f"Python {m['python']}; load average {m['load_at_start']:.2f} at the start (the machine was shared).",
        "",
        f"- Default sample (10x10, seed 0, {r['iterations']} iterations, constraints of the solid array recorded "
        f"before the clock starts): **{r['per_second']:.0f} iterations per second**, "
        f"{r['median']:.3f} s per {r['iterations']} iterations (median of {len(r['seconds'])}; "
        f"min {r['min']:.3f}, max {r['max']:.3f}); {r['moves']} moves, {r['triangles']} triangles at the end.",
        "",
        f"| sample | iterations | mean triangles | ms per iteration (median, min-max of {res['growth_repeats']}) | moves per iteration | us per move |",
        "|---|---|---|---|---|---|",
    ]
    for g in grow:
        lines.append(f"| {g['n']}x{g['n']} | {g['iterations']} | {g['triangles']:.0f} | "
                     f"{g['per_iteration'] * 1e3:.3f} ({g['min'] * 1e3:.3f}-{g['max'] * 1e3:.3f}) | {g['moves_per_iteration']:.1f} | "
                     f"{g['per_iteration'] / g['moves_per_iteration'] * 1e6:.0f} |")
    km = slope([g["triangles"] for g in grow], [g["moves_per_iteration"] for g in grow])
    lines += [
        "",
        f"Each sample runs {res['growth'][0]['iterations'] / (2 * res['growth'][0]['n'] ** 2):.0%} of its triangle count in iterations, so all are equally loose when measured. "
        f"Fitted: time per iteration ~ n^{k:.2f} in the triangle count n, and moves per iteration ~ n^{km:.2f}: "
        f"the growth is the work itself (a fresh row holds 2 nx triangles, about sqrt(2 n), and a wider sample's "
        f"cascades are longer), while the cost of one move, with the maxfalls and R-tree queries around it, stays "
        f"about flat. The O(n) parts of an iteration (the ascending-id list of the removal, the scan for the "
        f"highest point before replenishing) do not show yet at 3000 triangles.",
        "",
    ]
    if image:
        lines += [f"![cost per iteration]({image})", ""]
    lines += [
        f"Where the time goes (cProfile, one {r['iterations']}-iteration run of the default sample; "
        f"profiling slows it to {prof['total']:.2f} s): cumulative time of the engine's stages",
        "",
        "| stage | cumulative s | share |",
        "|---|---|---|",
    ]
    for key, ct in prof["stages"].items():
        lines.append(f"| {key.replace('  ', '&nbsp;&nbsp;- ')} | {ct:.3f} | {ct / prof['total']:.0%} |")
    lines += ["", "Own time, the top functions:", "", "| function | calls | own s | cumulative s |", "|---|---|---|---|"]
    for row in prof["top"][:12]:
        lines.append(f"| `{row['function']}` | {row['calls']} | {row['own']:.3f} | {row['cumulative']:.3f} |")
    lines.append("")
    return "\n".join(lines)


def write_docs(res, docs, out):
    import shutil

    docs.mkdir(parents=True, exist_ok=True)
    shutil.copy(out / "speed_growth.png", docs / "performance_init_growth.png")
    md = docs / "performance.md"
    text = md.read_text() if md.exists() else "# Performance\n\nMeasured figures of the exact engine, one section per stage.\n\n"
    new = section(res, "performance_init_growth.png")
    if SECTION in text:
        a = text.index(SECTION)
        b = text.find("\n## ", a + len(SECTION))
        text = text[:a] + new + ("\n" + text[b + 1:] if b >= 0 else "")
    else:
        text = text.rstrip("\n") + "\n\n" + new
    md.write_text(text)


def run(out, quick=False, docs=None, log=print):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    res = {"machine": machine()}
    log("rate: 10x10, 1000 iterations")
    res["rate"] = rate(1000 if not quick else 300, 5 if not quick else 2)
    log(f"  {res['rate']['per_second']:.0f} iterations/s")
    log("growth: 10x10, 20x20, 40x40")
    res["growth_repeats"] = 3 if not quick else 1
    res["growth"] = growth(0.4 if not quick else 0.1, res["growth_repeats"])
    for g in res["growth"]:
        log(f"  {g['n']}x{g['n']}: {g['per_iteration'] * 1e3:.3f} ms/iteration ({g['triangles']:.0f} triangles)")
    log("profile")
    res["profile"] = profile(1000 if not quick else 300)
    (out / "profile.txt").write_text(res["profile"]["text"])
    (out / "speed.json").write_text(json.dumps({k: v for k, v in res.items()}, indent=1, default=str) + "\n")
    plot(res["growth"], out / "speed_growth.png")
    (out / "performance_section.md").write_text(section(res, "speed_growth.png"))
    if docs is not None:
        write_docs(res, Path(docs), out)
    log(f"done: {out}")
    return res


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--docs", nargs="?", const="docs", default=None)
    args = p.parse_args(argv)
    run(args.out, quick=args.quick, docs=args.docs, log=lambda s: print(s, flush=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
