"""Figure 4: the long initialisation study (mean porosity of the layers over periods of iterations).

The study is a simulation of its own: when there is a second CPU it runs
in a child process (:class:`Background`, started when the run starts),
beside the other stages, and sends its exact numbers back on a pipe; the
figure, its CSV and the summary are byte for byte those of a serial run.
"""

from __future__ import annotations

import subprocess
import time
from collections.abc import Callable, Mapping
from fractions import Fraction
from typing import Any

from triclast.paper.files import FigureWriter, Progress, Say, write_csv
from triclast.paper.options import PaperOptions
from triclast.reporters import LayerProfile
from triclast.runfolder import RunFolder
from triclast.scene import Scene
from triclast.simulation import Simulation
from triclast.state import State

__all__ = ["study", "compute", "child", "Background"]


def study(scene: Scene, opt: PaperOptions, solid: State, fig: FigureWriter, folder: RunFolder, progress: Progress | None, say: Say,
          background: Background | None = None) -> dict[str, Any]:
    """Figure 4's study (the child's numbers, or computed here) and fig04_periods.csv; returns the stage's results.

    The figure is drawn from fig04_periods.csv at the end of the run
    (:func:`triclast.paper.figures.average_porosity`), with the other seeds'
    band when there are any.
    """
    res = background.result(progress) if background is not None else None
    if res is None:  # no second process, or it failed: the study runs here
        res = compute(scene, opt.fig4_iterations, opt.fig4_period, accuracy=opt.accuracy,
                      progress=(lambda s: progress("fig4", s, None)) if progress else None)
    rows = [[f"{lo + 1}-{hi}"] + [repr(float(p)) for p in mean] for (lo, hi), mean in zip(res["periods"], res["means"])]
    write_csv(folder.file("fig04_periods.csv"), ["iterations"] + [f"layer_{k + 1:02d}" for k in range(scene.layers)], rows)
    say(f"figure 4 study: {opt.fig4_iterations} iterations ({res['seconds']:.1f} s)")
    return {"seconds": res["seconds"], "periods": len(res["periods"]),
            "subsample_porosity_by_period": [float(ps / max(1, hi - lo))
                                             for (lo, hi), ps in zip(res["periods"], res["porosity_sums"])],
            "subsample_e_first_100": res["sub_series"][1:101]}


def compute(scene: Scene, iterations: int, period: int, progress: Callable[[Simulation], None] | None = None,
            accuracy: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Figure 4's study, the computation: *iterations* of the scene's initialisation with the layers after every one.

    Returns what the figure, its CSV and the summary need: the seconds it
    took, the periods ``(lo, hi)``, each period's exact mean layer
    porosities, each period's exact sum of sub-sample porosities, and the
    first 101 sub-sample void ratios as floats.
    """
    t0 = time.perf_counter()
    study = LayerProfile(scene.layers, scene.subsample)
    kernel = None
    if accuracy:
        from triclast.kernel.modes import make_kernel

        kernel = make_kernel(**accuracy)
    ssim = scene.replace(fracture=False).build_simulation(reporters=[study], kernel=kernel)
    ssim.initialise(iterations, progress=progress)
    seconds = time.perf_counter() - t0
    spans = [(k * period, (k + 1) * period) for k in range(iterations // period)]
    sub_series: list[float] = []
    for r in study.rows:
        if len(sub_series) > 100:
            break
        if r["subsample_e"] is not None:
            sub_series.append(r.subsample_e_float())
    res = {"seconds": seconds, "periods": spans, "means": [study.mean_profile(lo, hi) for lo, hi in spans],
           "porosity_sums": [study.subsample_porosity_sum(lo, hi) for lo, hi in spans], "sub_series": sub_series}
    study.close()
    return res


def child() -> None:
    """The study in a child process (see :class:`Background`): the job on stdin, progress and the result on stdout."""
    import json
    import signal
    import sys

    from triclast.scene import Scene

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle; it stops this process
    job = json.loads(sys.stdin.read())
    out = sys.stdout
    every = max(1, job["iterations"] // 200)

    def progress(sim: Simulation) -> None:
        if sim.iteration % every == 0:
            out.write(f"P {sim.iteration}\n")
            out.flush()

    res = compute(Scene.from_dict(job["scene"]), job["iterations"], job["period"], progress, job.get("accuracy"))
    res["means"] = [[[f.numerator, f.denominator] for f in mean] for mean in res["means"]]
    res["porosity_sums"] = [[f.numerator, f.denominator] for f in res["porosity_sums"]]
    out.write("R " + json.dumps(res) + "\n")
    out.flush()


class Background:
    """Background(proc, iterations: int)

    Figure 4's study in a child process (``python -c ... _study_child()``), results as exact numbers on a pipe.
    *proc* is the child (a text-mode ``subprocess.Popen``; the API reference cannot name that type).

    The child computes exactly what :func:`compute` computes here (the same
    scene and seed give the same simulation), so the figure, its CSV and
    the summary are byte for byte those of a serial run.  When no child
    can be started, or it fails, :meth:`result` returns None and the study
    runs in the parent as before.
    """

    def __init__(self, proc: subprocess.Popen[str], iterations: int) -> None:
        self.proc = proc
        self.iterations = iterations

    @classmethod
    def start(cls, scene: Scene, opt: PaperOptions) -> Background | None:
        import json
        import os
        import subprocess
        import sys
        from pathlib import Path

        try:
            n = len(os.sched_getaffinity(0))
        except (AttributeError, OSError):
            n = os.cpu_count() or 1
        if n < 2:
            return None
        here = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([here] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
        try:
            proc = subprocess.Popen([sys.executable, "-c", "from triclast.paper.fig4 import child; child()"],
                                    stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env,
                                    text=True)
            assert proc.stdin is not None  # stdin=PIPE
            proc.stdin.write(json.dumps({"scene": scene.to_dict(), "iterations": opt.fig4_iterations, "period": opt.fig4_period,
                                         "accuracy": opt.accuracy}))
            proc.stdin.close()
        except OSError:
            return None
        return cls(proc, opt.fig4_iterations)

    def finished(self) -> bool:
        """True when the child has ended (its result is ready, or it failed)."""
        return self.proc.poll() is not None

    def result(self, progress: Progress | None = None) -> dict[str, Any] | None:
        """Wait for the child (advancing the "fig4" progress bar); its result, or None when it failed."""
        import json

        assert self.proc.stdout is not None  # stdout=PIPE
        done = 0
        res: dict[str, Any] | None = None
        try:
            for line in self.proc.stdout:
                if line.startswith("P "):
                    k = int(line[2:])
                    if progress:
                        for _ in range(k - done):
                            progress("fig4", None, None)
                    done = k
                elif line.startswith("R "):
                    res = json.loads(line[2:])
        except (OSError, ValueError):
            res = None
        if self.proc.wait() != 0 or res is None:
            return None
        if progress:
            for _ in range(self.iterations - done):
                progress("fig4", None, None)
        res["periods"] = [tuple(p) for p in res["periods"]]
        res["means"] = [[Fraction(n, d) for n, d in mean] for mean in res["means"]]
        res["porosity_sums"] = [Fraction(n, d) for n, d in res["porosity_sums"]]
        return res

    def stop(self) -> None:
        """End the child if it still runs (an interrupted or failed run)."""
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        if self.proc.stdout:
            self.proc.stdout.close()
