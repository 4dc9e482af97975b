"""Figures 5-7: the Weibull function and the implicit-voids model of McDowell, Bolton & Robertson (R19)."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Protocol

from triclast.paper.files import FigureWriter, Progress, Say, fmt_g, write_csv
from triclast.paper.options import PaperOptions
from triclast.paper.report import shape_of_curve
from triclast.runfolder import RunFolder
from triclast.scene import Scene

if TYPE_CHECKING:
    import matplotlib.axes

__all__ = ["stage", "FILES", "counts_by_level", "PlotModule"]

#: the data files of this stage
FILES = ("implicit_compression.csv", "implicit_grading.csv", "implicit_grading_history.csv")


class PlotModule(Protocol):
    """What :func:`stage` draws figure 5 with: the module :mod:`triclast.plot`, imported once matplotlib's backend is set.

    A structural type (:class:`typing.Protocol`): the driver hands in the module itself.

    Parameters
    ----------
    *args, **kwargs
        Not taken: a protocol is not instantiated.

    Examples
    --------
    >>> from triclast import plot
    >>> module: PlotModule = plot
    >>> callable(module.draw_weibull)
    True
    """

    def draw_weibull(self) -> matplotlib.axes.Axes:
        """Figure 5: the Weibull survival probability against the stress, for a few moduli (R16).

        Returns
        -------
        matplotlib.axes.Axes
            The figure's axes.

        Examples
        --------
        >>> import matplotlib.pyplot as plt
        >>> from triclast import plot
        >>> ax = plot.draw_weibull()
        >>> bool(ax.get_xlabel()), bool(ax.get_ylabel())
        (True, True)
        >>> plt.close(ax.figure)
        """
        ...


def counts_by_level(n0: int, curve: Sequence[Mapping[str, Any]]) -> list[dict[int, int]]:
    """Triangles of each generation after every level of an implicit run, from its fractures alone.

    Every fracture of a generation-r triangle replaces it by two of
    generation r + 1 (R4), so the counts follow from the curve's
    ``by_generation``; returns one ``{r: n}`` per point, the first (before
    any level) ``{0: n0}``.

    Parameters
    ----------
    n0 : int
        The triangles of generation 0 at the start (the solid array's ``2 nx ny``).
    curve : sequence of mapping
        The implicit run's level points, each with ``by_generation`` (the fractures of each generation during it).

    Returns
    -------
    list of dict of int to int
        The counts before the first level and after each one, generations with none left out.

    Examples
    --------
    >>> counts_by_level(4, [{"by_generation": {0: 1}}, {"by_generation": {0: 1, 1: 1}}])
    [{0: 4}, {0: 3, 1: 2}, {0: 2, 1: 3, 2: 2}]
    """
    now = {0: n0}
    out = [dict(now)]
    for p in curve:
        for r, b in sorted(p["by_generation"].items()):
            now[r] -= b
            now[r + 1] = now.get(r + 1, 0) + 2 * b
        now = {r: n for r, n in sorted(now.items()) if n}
        out.append(dict(now))
    return out


def stage(scene: Scene, opt: PaperOptions, plot: PlotModule, fig: FigureWriter, folder: RunFolder, progress: Progress | None,
          say: Say) -> dict[str, Any]:
    """Figures 5-7: the Weibull function and the implicit-voids model (R19); returns the stage's results.

    Writes implicit_compression.csv, implicit_grading.csv and
    implicit_grading_history.csv (:data:`FILES`); figures 6 and 7 only
    with ``opt.figures``.

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene (the solid array's size, the Weibull parameters, the seed).
    opt : PaperOptions
        The run's options: the work equation's K and e0, the implicit model's stop rule.
    plot : PlotModule
        :mod:`triclast.plot`, imported once matplotlib's backend is set.
    fig : FigureWriter
        Where the figures go.
    folder : triclast.runfolder.RunFolder
        The open run folder.
    progress : callable or None
        The progress hook (its stage ``"implicit"``).
    say : callable
        Where the stage's one-line message goes.

    Returns
    -------
    dict
        ``passes``, ``triangles``, ``K``, ``e0``, ``final_void_ratio``,
        ``stress``, ``fractal_dimension``, ``shape`` (the curve's shape,
        :func:`triclast.paper.report.shape_of_curve`) and ``seconds``.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import matplotlib.pyplot as plt
    >>> from triclast import plot
    >>> drawn = []
    >>> def collect(n, ax, name, caption, dpi=None):
    ...     drawn.append(n)
    ...     plt.close(ax.figure)
    >>> scene, opt = Scene(nx=2, ny=2, seed=1), PaperOptions(fig4=False, implicit_passes=3)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "run", command="paper") as rf:
    ...         res = stage(scene, opt, plot, collect, rf, None, lambda line: None)
    ...     written = sorted(p.name for p in rf.path.iterdir())
    >>> drawn, res["passes"], written == sorted(FILES + ("run.json",))
    ([5, 6, 7], 3, True)
    """
    from triclast import measures
    from triclast.implicit import ImplicitModel
    from triclast.paper import figures

    fig(5, plot.draw_weibull(), "fig05_weibull",
        r"The Weibull function $P_s = \exp(-(\sigma/\sigma_0)^m)$: the survival probability of a specimen under the stress "
        r"$\sigma$, for four moduli $m$.")
    t0 = time.perf_counter()
    model = ImplicitModel(scene.nx, scene.ny, scene.pattern, m=scene.m, a=scene.a, s0=scene.s0,
                          K=opt.K, e0=opt.e0, seed=scene.seed)
    ipasses = opt.implicit_passes if opt.implicit_passes is not None else scene.passes
    itris = opt.implicit_triangles if opt.implicit_triangles is not None else scene.max_triangles
    if ipasses is None and itris is None:
        ipasses = 200
    icurve, itriangles = model.run(passes=ipasses, max_triangles=itris,
                                   progress=(lambda m, s: progress("implicit", m, s)) if progress else None)
    seconds = time.perf_counter() - t0
    gens = sorted({r for _, r, _ in itriangles})
    if opt.figures:
        fig(6, figures.implicit_fragments(itriangles, scene), "fig06_implicit_fractal",
            f"Fractal geometry of the implicit-voids model (McDowell, Bolton & Robertson 1996: nothing moves, no voids in the "
            f"geometry) after {model.ramp.passes} passes (stress $\\sigma/\\sigma_0$ = {fmt_g(model.ramp.stress, '.3g')}): "
            f"{len(itriangles)} triangles in place, one colour a generation ({gens[0]}-{gens[-1]}). The paper's caption reads "
            "'for explicit voids'; its text says this figure is the earlier, implicit model, which is what is drawn.")
        fig(7, figures.implicit_compression(icurve, opt), "fig07_implicit_compression",
            "Compression curve using the work equation $de = (K/\\sigma)\\,\\sum_r B_r d_r$ (eq. 5; $B_r$ the fractures of "
            f"size $d_r$ during a level; $K$ = {opt.K:g}, $e_0$ = {opt.e0:g}: the paper gives neither).")
    write_csv(folder.file("implicit_compression.csv"), ["level", "pass", "stress", "void_ratio", "de", "triangles", "fractures", "passes"],
              # the implicit model's void ratio is a float at every level (ImplicitModel._measure), never None
              [[p["level"], p["pass"], repr(p["stress"]), repr(float(p["void_ratio"])),  # type: ignore[arg-type]
                repr(p["de"]), p["triangles"], p["fractures"], p["passes"]] for p in icurve])
    counts: dict[int, int] = {}
    for _, r, _ in itriangles:
        counts[r] = counts.get(r, 0) + 1
    grading = [(r, 2.0 ** (-r / 2), counts.get(r, 0)) for r in range(max(counts) + 1)]
    write_csv(folder.file("implicit_grading.csv"), ["generation", "size", "count"], [[r, repr(d), n] for r, d, n in grading])
    history = counts_by_level(2 * scene.nx * scene.ny, icurve)
    top = max(max(h) for h in history)
    write_csv(folder.file("implicit_grading_history.csv"), ["level", "pass", "stress"] + [f"n_r{r}" for r in range(top + 1)],
              [["" if i == 0 else icurve[i - 1]["level"], 0 if i == 0 else icurve[i - 1]["pass"],
                "" if i == 0 else repr(icurve[i - 1]["stress"])] + [h.get(r, 0) for r in range(top + 1)]
               for i, h in enumerate(history)])
    say(f"implicit model: {model.ramp.passes} passes, {len(itriangles)} triangles ({seconds:.1f} s)")
    fit = measures.fractal_fit(grading)
    return {"passes": model.ramp.passes, "triangles": len(itriangles), "K": opt.K, "e0": opt.e0,
            "final_void_ratio": float(model.void_ratio), "stress": model.ramp.stress,
            "fractal_dimension": fit.D if fit else None, "shape": shape_of_curve(icurve), "seconds": seconds}
