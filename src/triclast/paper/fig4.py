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

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene (its layers, sub-sample, seed).
    opt : PaperOptions
        The run's options: the study's iterations and period, the accuracy mode.
    solid : triclast.state.State
        The solid array (the study starts from the scene itself; kept for the stage's signature).
    fig : FigureWriter
        Where figures go (none is drawn here).
    folder : triclast.runfolder.RunFolder
        The open run folder.
    progress : callable or None
        The progress hook (its stage ``"fig4"``).
    say : callable
        Where the stage's one-line message goes.
    background : Background or None
        The child running the study, when one was started.

    Returns
    -------
    dict
        ``seconds``, ``periods`` (how many), ``subsample_porosity_by_period``
        (each period's mean sub-sample porosity) and ``subsample_e_first_100``.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> scene, opt = Scene(nx=2, ny=2, seed=1), PaperOptions(fig4_iterations=4, fig4_period=2)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "run", command="paper") as rf:
    ...         res = study(scene, opt, scene.build_state(), None, rf, None, print)  # doctest: +ELLIPSIS
    ...     rows = (rf.path / "fig04_periods.csv").read_text().splitlines()
    figure 4 study: 4 iterations (... s)
    >>> res["periods"], res["subsample_porosity_by_period"], [r.split(",")[0] for r in rows]
    (2, [0.095, 0.305], ['iterations', '1-2', '3-4'])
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

    Parameters
    ----------
    scene : triclast.scene.Scene
        The scene (its initialisation, R12; fracture is off here).
    iterations : int
        The study's length.
    period : int
        The period the layers' porosities are averaged over.
    progress : callable or None
        Called with the simulation after every iteration.
    accuracy : mapping or None
        The accuracy mode (:func:`triclast.kernel.modes.make_kernel`'s keywords); None: exact.

    Returns
    -------
    dict
        ``seconds``, ``periods`` (``(lo, hi)`` a period), ``means`` (each
        period's layer porosities, exact), ``porosity_sums`` (exact) and
        ``sub_series`` (floats).

    Examples
    --------
    >>> res = compute(Scene(nx=2, ny=2, seed=1), 4, 2)
    >>> res["periods"], res["porosity_sums"], len(res["means"][0])
    ([(0, 2), (2, 4)], [Fraction(19, 100), Fraction(61, 100)], 20)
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
    """The study in a child process (see :class:`Background`): the job on stdin, progress and the result on stdout.

    The job is JSON: ``scene`` (:meth:`triclast.scene.Scene.to_dict`),
    ``iterations``, ``period``, ``accuracy``.  The child writes ``P <k>``
    as iterations pass and, at the end, ``R <json>``: :func:`compute`'s
    result with every fraction as ``[numerator, denominator]``.  It ignores
    Ctrl-C (the parent stops it).

    Returns
    -------
    None

    Examples
    --------
    >>> import json, subprocess, sys
    >>> job = {"scene": Scene(nx=2, ny=2, seed=1).to_dict(), "iterations": 4, "period": 2}
    >>> out = subprocess.run([sys.executable, "-c", "from triclast.paper.fig4 import child; child()"],
    ...                      input=json.dumps(job), capture_output=True, text=True, check=True).stdout.splitlines()
    >>> out[0], json.loads(out[-1][2:])["porosity_sums"] == [[19, 100], [61, 100]]   # compute()'s exact numbers
    ('P 1', True)
    """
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

    Parameters
    ----------
    proc : subprocess.Popen
        The child, its stdout a text pipe.
    iterations : int
        The study's length (to finish the progress bar).

    Examples
    --------
    A child that writes a result line, as :func:`child` does:

    >>> import subprocess, sys
    >>> line = 'R {"seconds": 0.5, "periods": [[0, 2]], "means": [[[1, 4]]], "porosity_sums": [[1, 2]], "sub_series": []}'
    >>> bg = Background(subprocess.Popen([sys.executable, "-c", f"print({line!r})"], stdout=subprocess.PIPE, text=True), 2)
    >>> res = bg.result()
    >>> res["periods"], res["means"], res["porosity_sums"], bg.finished()
    ([(0, 2)], [[Fraction(1, 4)]], [Fraction(1, 2)], True)
    >>> bg.stop()
    """

    def __init__(self, proc: subprocess.Popen[str], iterations: int) -> None:
        self.proc = proc
        self.iterations = iterations

    @classmethod
    def start(cls, scene: Scene, opt: PaperOptions) -> Background | None:
        """Start figure 4's study in a child process, when there is a second CPU.

        Parameters
        ----------
        scene : triclast.scene.Scene
            The run's scene.
        opt : PaperOptions
            The run's options (the study's iterations and period, the accuracy mode).

        Returns
        -------
        Background or None
            The running child; None on one CPU or when no child can be started.

        Examples
        --------
        >>> scene, opt = Scene(nx=2, ny=2, seed=1), PaperOptions(fig4_iterations=4, fig4_period=2)
        >>> bg = Background.start(scene, opt)
        >>> res = bg.result() if bg is not None else compute(scene, 4, 2)   # the same numbers either way
        >>> res["porosity_sums"] == compute(scene, 4, 2)["porosity_sums"]
        True
        >>> if bg is not None:
        ...     bg.stop()
        """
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
        """True when the child has ended (its result is ready, or it failed).

        Returns
        -------
        bool
            Whether the child's process has exited.

        Examples
        --------
        >>> import subprocess, sys
        >>> bg = Background(subprocess.Popen([sys.executable, "-c", "pass"], stdout=subprocess.PIPE, text=True), 1)
        >>> bg.result(), bg.finished()   # a child that writes no result failed
        (None, True)
        >>> bg.stop()
        """
        return self.proc.poll() is not None

    def result(self, progress: Progress | None = None) -> dict[str, Any] | None:
        """Wait for the child (advancing the "fig4" progress bar); its result, or None when it failed.

        Parameters
        ----------
        progress : callable or None
            The progress hook, called ``progress("fig4", None, None)`` once an iteration.

        Returns
        -------
        dict or None
            :func:`compute`'s result, its fractions exact again; None when the
            child failed or wrote no result.

        Examples
        --------
        >>> import subprocess, sys
        >>> line = 'R {"seconds": 0, "periods": [[0, 3]], "means": [], "porosity_sums": [], "sub_series": []}'
        >>> bg = Background(subprocess.Popen([sys.executable, "-c", f"print('P 1'); print({line!r})"],
        ...                                  stdout=subprocess.PIPE, text=True), 3)
        >>> ticks = []
        >>> bg.result(lambda *a: ticks.append(a[0]))["periods"], ticks   # the bar ends at the study's length
        ([(0, 3)], ['fig4', 'fig4', 'fig4'])
        >>> bg.stop()
        """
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
        """End the child if it still runs (an interrupted or failed run).

        Returns
        -------
        None

        Examples
        --------
        >>> import subprocess, sys
        >>> bg = Background(subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"],
        ...                                  stdout=subprocess.PIPE, text=True), 1)
        >>> bg.stop()
        >>> bg.finished(), bg.proc.returncode != 0
        (True, True)
        """
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        if self.proc.stdout:
            self.proc.stdout.close()
