"""Pictures of ensembles: median and 5-95 % bands over seeds, spreads, the calibration maps, the curve-shape study.

Every drawing function takes the axes to draw on; :func:`plot_ensemble`,
:func:`plot_calibration` and :func:`plot_shape` write the figures of
``triclast ensemble`` and ``triclast calibrate`` into ``DIR/plots``: each
as a PDF beside a 300 dpi PNG, in :func:`triclast.plot.style`, its caption
not in the picture but in a Markdown page beside them that shows every
figure with its caption (``ensemble.md``, ``calibration.md``,
``shape.md``).
"""

from __future__ import annotations

import math
import pathlib
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeAlias

from triclast.ensemble import calibrate as cal
from triclast.ensemble.run import PathArg, band, read_task_csv
from triclast.ensemble.study import MEASURES
from triclast.ensemble.tasks import Row, Task, Value, fmt_value

if TYPE_CHECKING:
    # matplotlib is imported only when a picture is drawn; the signatures below that name its types spell every
    # name out (the API reference cannot evaluate them, and shows them as written)
    import matplotlib.axes
    import matplotlib.figure
    import matplotlib.image
    import numpy
    import numpy.typing

#: step curves, one (xs, ys) a run (spelled out in the API reference: autodoc cannot document a builtin generic alias)
Curves: TypeAlias = list[tuple[list[float], list[float]]]

__all__ = [
    "groups",
    "label",
    "step_curves",
    "draw_band",
    "draw_compression_bands",
    "draw_grading_bands",
    "draw_headline_spread",
    "plot_ensemble",
    "draw_reading_map",
    "relative_curves",
    "plot_calibration",
    "reading_curves",
    "normalised",
    "flow_curves",
    "draw_shape_maps",
    "plot_shape",
    "yield_curves",
    "study_label",
    "plot_study",
]


def _save(fig: matplotlib.figure.Figure, root: Path, name: str, caption: str, captions: list[tuple[str, str]]) -> Path:
    """``plots/name.pdf`` and ``plots/name.png`` (returned); the caption kept for the page of captions."""
    from triclast import plot

    _, png = plot.save_all(fig, [root / "plots" / f"{name}.pdf", root / "plots" / f"{name}.png"])
    captions.append((name, caption))
    return png


def _captions_page(root: Path, page: str, title: str, captions: Sequence[tuple[str, str]]) -> Path:
    """``plots/page.md``: every figure (its PNG, a link to its PDF) with its caption."""
    import re

    from triclast.io import write_atomic

    lines = [f"# {title}", ""]
    for name, caption in captions:
        alt = re.sub(r"[\[\]$\\{}^]", "", re.split(r"(?<=[.:;])\s", caption, maxsplit=1)[0]).rstrip(".:;")
        lines += [f"![{alt}]({name}.png)", "", f"*{name}*: {caption} ([PDF]({name}.pdf))", ""]
    path = root / "plots" / f"{page}.md"
    write_atomic(path, "\n".join(lines))
    return path


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.2f}"


def _example_ensemble(folder: Path) -> tuple[list[Task], list[Row]]:
    """The examples' ensemble in *folder*: the shape study's tasks on 3 x 3 samples, seeds 1 and 2, m = 3, a = 1, to 24 triangles."""
    from triclast.ensemble.executors import SerialExecutor
    from triclast.ensemble.run import run_ensemble
    from triclast.scene import Scene

    tasks = cal.shape_tasks(Scene(nx=3, ny=3, iterations=3), [1, 2], [3.0], [1.0], target=24, max_passes=40)
    return tasks, run_ensemble(tasks, folder, SerialExecutor(), progress=False).rows


def groups(tasks: Sequence[Task], rows: Sequence[Row]) -> dict[tuple[tuple[str, Value], ...], list[tuple[Task, Row]]]:
    """{params tuple: [(task, row), ...]} over the complete tasks, in grid order.

    Parameters
    ----------
    tasks : sequence of Task
        The ensemble's tasks.
    rows : sequence of Row
        Their rows, in the same order.

    Returns
    -------
    dict
        The complete tasks with their rows, grouped by the parameters they vary (the seeds of one grid cell).

    Examples
    --------
    >>> from triclast.ensemble.tasks import make_tasks
    >>> from triclast.scene import Scene
    >>> tasks = make_tasks(Scene(nx=2, ny=2), [0, 1], [("m", [2.0, 3.0])])
    >>> g = groups(tasks, [{"status": "complete"}, {"status": "failed"}, {"status": "complete"}, {"status": "complete"}])
    >>> {label(k): [t.seed for t, _ in v] for k, v in g.items()}
    {'m=2': [0], 'm=3': [0, 1]}
    """
    out: dict[tuple[tuple[str, Value], ...], list[tuple[Task, Row]]] = {}
    for t, r in zip(tasks, rows):
        if r.get("status") == "complete":
            out.setdefault(t.params, []).append((t, r))
    return out


def label(params: Iterable[tuple[str, Value]]) -> str:
    """A group's legend text: its parameters, or "all seeds".

    Parameters
    ----------
    params : iterable of (str, Value)
        The group's parameters.

    Returns
    -------
    str
        ``key=value`` pairs, comma-separated (values as in task names).

    Examples
    --------
    >>> label([("m", 3.0), ("a", 1.5)]), label([])
    ('m=3, a=1.5', 'all seeds')
    """
    return ", ".join(f"{k}={fmt_value(v)}" for k, v in params) or "all seeds"


def step_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]], key: str) -> Curves:
    """(stress, y) step curves of the members, starting from the loose sample at the first stress.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder.
    members : iterable of (Task, mapping)
        A group's tasks with their rows.
    key : {"void_ratio", "triangles"}
        The curve's y.

    Returns
    -------
    Curves
        One (stresses, values) a run with a compression: the loose sample
        at the first pass's stress, each level point, and the last pass's
        state when it ends no level.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     curves = step_curves(d, zip(tasks, rows), "triangles")
    >>> [(ys[0], ys[-1]) for _, ys in curves], all(xs == sorted(xs) for xs, _ in curves)
    ([(15, 24), (15, 24)], True)
    """
    curves: Curves = []
    for t, r in members:
        pts = read_task_csv(root, t.name, "curve")
        hist = read_task_csv(root, t.name, "history")
        if not hist:
            continue
        s0 = hist[0]["stress"]
        y0 = r["void_ratio_initial"] if key == "void_ratio" else r["triangles_initial"]
        xs = [s0] + [p["stress"] for p in pts]
        ys = [y0] + [p[key] for p in pts]
        # the last pass may not end a level: its state is the run's last point
        if hist[-1]["stress"] > xs[-1] or not pts:
            xs.append(hist[-1]["stress"])
            ys.append(r["void_ratio"] if key == "void_ratio" else r["triangles"])
        curves.append((xs, ys))
    return curves


def draw_band(curves: Sequence[tuple[Sequence[float], Sequence[float]]], ax: matplotlib.axes.Axes, *, log_x: bool = True,
              color: str | None = None, label: str | None = None, npts: int = 200) -> matplotlib.axes.Axes:
    """Median line and shaded 5-95 % band of step curves (see :func:`triclast.ensemble.band`).

    Parameters
    ----------
    curves : sequence of (sequence of float, sequence of float)
        The step curves, (xs, ys), xs ascending.
    ax : matplotlib.axes.Axes
        Where to draw.
    log_x : bool
        A log x axis (and a geometric grid).
    color : str or None
        The colour; None: the axes' next.
    label : str or None
        The legend text (the run count is added); None: no legend entry.
    npts : int
        The grid's points.

    Returns
    -------
    matplotlib.axes.Axes
        *ax*; nothing drawn when no curve has a positive x or none has a band (one point each).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> _ = draw_band([([1, 10], [0.3, 0.2]), ([1, 20], [0.3, 0.25])], ax, color="k", label="m=3")
    >>> ax.get_lines()[0].get_label(), ax.get_xscale(), len(ax.collections)
    ('m=3 (n=2)', 'log', 1)
    >>> plt.close(fig)
    """
    import numpy as np

    xs = [x for c in curves for x in c[0] if x is not None and x > 0]
    if not xs:
        return ax
    lo, hi = min(xs), max(xs)
    grid = np.geomspace(lo, hi, npts) if log_x and hi > lo else np.linspace(lo, hi, npts)
    med, p5, p95 = band(curves, grid)
    if not np.isfinite(med).any():
        # curves of one point each (a single pass) have no band: nothing to draw, and a log axis without data cannot be drawn
        return ax
    line, = ax.plot(grid, med, color=color, label=f"{label} (n={len(curves)})" if label else None, lw=1.5)
    ax.fill_between(grid, p5, p95, color=line.get_color(), alpha=0.2, lw=0)
    if log_x:
        ax.set_xscale("log")
    return ax


def draw_compression_bands(root: str | pathlib.Path,
                           grouped: Mapping[tuple[tuple[str, int | float | str | bool], ...], list[tuple[Task, dict[str, Any]]]],
                           ax: matplotlib.axes.Axes, key: str = "void_ratio") -> matplotlib.axes.Axes:
    """The compression curves of each group, median and 5-95 % band over its seeds (:func:`draw_band`).

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder.
    grouped : mapping
        :func:`groups`'s groups.
    ax : matplotlib.axes.Axes
        Where to draw.
    key : {"void_ratio", "triangles"}
        The curve's y: the sub-sample's void ratio (R13) or the triangle count.

    Returns
    -------
    matplotlib.axes.Axes
        *ax*, labelled, with a legend (a note instead when no run has a curve).

    Examples
    --------
    >>> import tempfile
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     _ = draw_compression_bands(d, groups(tasks, rows), ax, "triangles")
    >>> [t.get_text() for t in ax.get_legend().get_texts()], ax.get_ylabel()
    (['m=3, a=1 (n=2)'], 'triangles')
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (params, members) in enumerate(grouped.items()):
        draw_band(step_curves(root, members, key), ax, color=colors[i % len(colors)], label=label(params))
    from triclast import plot

    if not ax.lines:
        ax.text(0.5, 0.5, "no compression curve to draw: every run's curve is a single point", ha="center", va="center",
                transform=ax.transAxes, fontsize=8)
    ax.set_xlabel(plot.STRESS_LABEL)
    ax.set_ylabel("sub-sample " + plot.VOID_RATIO_LABEL if key == "void_ratio" else "triangles")
    if ax.lines:
        ax.legend(fontsize=7)
    return ax


def draw_grading_bands(root: str | pathlib.Path,
                       grouped: Mapping[tuple[tuple[str, int | float | str | bool], ...], list[tuple[Task, dict[str, Any]]]],
                       ax: matplotlib.axes.Axes) -> matplotlib.axes.Axes:
    """The final grading of the sub-sample of each group: percent finer by number against size, median and 5-95 % band.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder.
    grouped : mapping
        :func:`groups`'s groups.
    ax : matplotlib.axes.Axes
        Where to draw.

    Returns
    -------
    matplotlib.axes.Axes
        *ax*, sizes (d0) on a log scale.

    Examples
    --------
    >>> import tempfile
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     _ = draw_grading_bands(d, groups(tasks, rows), ax)
    >>> line = ax.get_lines()[0]
    >>> float(line.get_xdata()[0]), float(line.get_ydata()[0])   # every triangle is of size <= d0
    (1.0, 100.0)
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt
    import numpy as np

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (params, members) in enumerate(grouped.items()):
        rows = [read_task_csv(root, t.name, "grading") for t, _ in members]
        depth = max((len(g) for g in rows), default=0)
        if depth == 0:
            continue
        vals = np.full((len(rows), depth), np.nan)
        for k, g in enumerate(rows):
            for j in range(depth):
                # deeper than a run's finest generation: nothing finer, 0 %
                vals[k, j] = g[j]["percent_finer"] if j < len(g) and g[j]["percent_finer"] is not None else 0.0
        sizes = 2.0 ** (-np.arange(depth) / 2)
        c = colors[i % len(colors)]
        ax.plot(sizes, np.median(vals, axis=0), color=c, marker=".", label=f"{label(params)} (n={len(rows)})")
        ax.fill_between(sizes, np.percentile(vals, 5, axis=0), np.percentile(vals, 95, axis=0), color=c, alpha=0.2, lw=0)
    from triclast import plot

    ax.set_xscale("log")
    ax.set_xlabel(plot.SIZE_LABEL)
    ax.set_ylabel(r"sub-sample, finer by number: triangles of size $\leq d$ (%)")
    ax.legend(fontsize=7)
    return ax


#: the measures of the headline spread, with their panels' titles
HEADLINE = (("triangles", "final triangles"), ("passes", "passes"), ("void_ratio", "final void ratio"),
            ("fractal_dimension", "fractal dimension"))


def draw_headline_spread(grouped: Mapping[tuple[tuple[str, int | float | str | bool], ...], list[tuple[Task, dict[str, Any]]]],
                         axes: Iterable[matplotlib.axes.Axes]) -> Iterable[matplotlib.axes.Axes]:
    """The spread over seeds of each headline measure (``HEADLINE``), one box a group, one panel a measure.

    Parameters
    ----------
    grouped : mapping
        :func:`groups`'s groups.
    axes : iterable of matplotlib.axes.Axes
        One a measure: final triangles, passes, final void ratio, fractal dimension.

    Returns
    -------
    iterable of matplotlib.axes.Axes
        *axes*: a box (quartiles, whiskers 5-95 %) and the runs as dots.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from triclast.ensemble.tasks import make_tasks
    >>> from triclast.scene import Scene
    >>> tasks = make_tasks(Scene(nx=2, ny=2), [0, 1])
    >>> rows = [{"status": "complete", "triangles": n, "passes": 9, "void_ratio": 0.2, "fractal_dimension": None}
    ...         for n in (20, 24)]
    >>> fig, axes = plt.subplots(1, 4)
    >>> panels = draw_headline_spread(groups(tasks, rows), axes)
    >>> [ax.get_title() for ax in panels], [t.get_text() for t in axes[0].get_xticklabels()]
    (['final triangles', 'passes', 'final void ratio', 'fractal dimension'], ['all seeds'])
    >>> plt.close(fig)
    """
    for ax, (key, title) in zip(axes, HEADLINE):
        data: list[list[float]] = []
        names: list[str] = []
        for params, members in grouped.items():
            got = [r.get(key) for _, r in members]
            vals = [v for v in got if isinstance(v, (int, float)) and math.isfinite(v)]
            data.append(vals)
            names.append(label(params))
        if any(data):
            ax.boxplot([d if d else [float("nan")] for d in data], whis=(5, 95), showfliers=True)
            for k, d in enumerate(data):
                ax.plot([k + 1] * len(d), d, ".", color="k", alpha=0.4, ms=3)
        ax.set_xticks(range(1, len(names) + 1))
        ax.set_xticklabels(names, rotation=60, ha="right", fontsize=6)
        ax.set_title(title, fontsize=9)
    return axes


def plot_ensemble(root: PathArg, tasks: Sequence[Task], rows: Sequence[Row]) -> list[Path]:
    """Write DIR/plots/{compression,triangles,grading,headline}.{pdf,png} and ensemble.md; returns the PNGs' paths.

    The compression and triangle figures only when some run compressed.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder (the figures go in its ``plots``).
    tasks : sequence of Task
        The ensemble's tasks.
    rows : sequence of Row
        Their rows.

    Returns
    -------
    list of pathlib.Path
        The PNGs written; empty when no task is complete.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     pngs = plot_ensemble(d, tasks, rows)
    ...     [p.name for p in pngs], sorted(p.name for p in (Path(d) / "plots").iterdir())[:3]
    (['compression.png', 'triangles.png', 'grading.png', 'headline.png'], ['compression.pdf', 'compression.png', 'ensemble.md'])
    """
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot

    root = Path(root)
    grouped = groups(tasks, rows)
    if not grouped:
        return []
    with plot.style():
        return _plot_ensemble(root, grouped)


def _plot_ensemble(root: Path,
                   grouped: Mapping[tuple[tuple[str, Value], ...], list[tuple[Task, dict[str, Any]]]]) -> list[Path]:
    import matplotlib.pyplot as plt

    paths: list[Path] = []
    captions: list[tuple[str, str]] = []
    compress = any(r.get("passes") for _, ms in grouped.items() for _, r in ms)
    if compress:
        for key, name, cap in (("void_ratio", "compression", "Compression curve: sub-sample void ratio against stress"),
                               ("triangles", "triangles", "Triangle count against stress")):
            fig, ax = plt.subplots(figsize=(5.0, 3.6))
            draw_compression_bands(root, grouped, ax, key)
            paths.append(_save(fig, root, name, f"{cap}: median and 5-95 % band over seeds.", captions))
    fig, ax = plt.subplots(figsize=(5.0, 3.6))
    draw_grading_bands(root, grouped, ax)
    paths.append(_save(fig, root, "grading", "Final grading of the sub-sample: median and 5-95 % band over seeds.", captions))
    fig, axes = plt.subplots(1, len(HEADLINE), figsize=(1.8 * len(HEADLINE), 2.8))
    draw_headline_spread(grouped, axes)
    fig.tight_layout()
    paths.append(_save(fig, root, "headline", "Spread across seeds (box: quartiles, whiskers 5-95 %, dots: runs).", captions))
    _captions_page(root, "ensemble", "Ensemble: figures and captions", captions)
    return paths


def draw_reading_map(table: Iterable[Mapping[str, Any]], reading: str, ax: matplotlib.axes.Axes,
                     target_iterations: int = cal.TARGET_ITERATIONS) -> matplotlib.image.AxesImage:
    """log10(median I / target) over the (m, a) grid for one reading; cells annotated with I.

    Parameters
    ----------
    table : iterable of mapping
        The calibration's table (:func:`triclast.ensemble.calibrate.summarise`).
    reading : str
        One of :data:`triclast.ensemble.calibrate.READINGS`.
    ax : matplotlib.axes.Axes
        Where to draw.
    target_iterations : int
        The paper's 1193 (white on the map).

    Returns
    -------
    matplotlib.image.AxesImage
        The map (for a colour bar); a ``>`` marks a lower bound.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> table = [{"m": m, "a": 1.0, "reading": "pass", "I_median": i, "lower_bound": lb}
    ...          for m, i, lb in ((2.0, 1193.0, False), (3.0, 2386.0, True))]
    >>> fig, ax = plt.subplots()
    >>> im = draw_reading_map(table, "pass", ax)
    >>> [t.get_text() for t in ax.texts], [round(float(v), 3) for v in im.get_array().ravel()]
    (['1193', '>2386'], [0.0, 0.301])
    >>> plt.close(fig)
    """
    import numpy as np

    rows = [r for r in table if r["reading"] == reading]
    ms = sorted({r["m"] for r in rows})
    as_ = sorted({r["a"] for r in rows})
    z = np.full((len(as_), len(ms)), np.nan)
    for r in rows:
        i, j = as_.index(r["a"]), ms.index(r["m"])
        z[i, j] = math.log10(r["I_median"] / target_iterations) if r["I_median"] > 0 else np.nan
    lim = max(0.5, float(np.nanmax(np.abs(z)))) if np.isfinite(z).any() else 1
    im = ax.imshow(z, origin="lower", cmap="RdBu_r", vmin=-lim, vmax=lim, aspect="auto")
    for r in rows:
        i, j = as_.index(r["a"]), ms.index(r["m"])
        # white on the darkest cells, black elsewhere: every number readable
        dark = bool(np.isfinite(z[i, j]) and abs(z[i, j]) > 0.6 * lim)
        ax.text(j, i, f"{'>' if r['lower_bound'] else ''}{r['I_median']:.0f}", ha="center", va="center", fontsize=6.5,
                color="w" if dark else "k")
    ax.set_xticks(range(len(ms)))
    ax.set_xticklabels([f"{v:g}" for v in ms])
    ax.set_yticks(range(len(as_)))
    ax.set_yticklabels([f"{v:g}" for v in as_])
    ax.set_xlabel("Weibull modulus $m$")
    ax.set_ylabel("coordination exponent $a$")
    ax.set_title(f"iteration = {reading}", fontsize=9)
    return im


def relative_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]]) -> tuple[Curves, Curves]:
    """Per run, (s / s_first, e - e0) and (triangles, e - e0) step curves from its level points.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder.
    members : iterable of (Task, mapping)
        A group's tasks with their rows.

    Returns
    -------
    (Curves, Curves)
        Against the stress relative to the first pass's, and against the triangle count; each from (1 or the initial count, 0).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     by_stress, by_count = relative_curves(d, zip(tasks, rows))
    >>> [(xs[0], ys[0]) for xs, ys in by_stress], [xs[0] for xs, _ in by_count]
    ([(1.0, 0.0), (1.0, 0.0)], [15, 15])
    """
    by_stress: Curves = []
    by_count: Curves = []
    for t, r in members:
        pts = read_task_csv(root, t.name, "curve")
        hist = read_task_csv(root, t.name, "history")
        if not hist:
            continue
        s1, e0 = hist[0]["stress"], r["void_ratio_initial"]
        by_stress.append(([1.0] + [p["stress"] / s1 for p in pts], [0.0] + [p["void_ratio"] - e0 for p in pts]))
        by_count.append(([r["triangles_initial"]] + [p["triangles"] for p in pts], [0.0] + [p["void_ratio"] - e0 for p in pts]))
    return by_stress, by_count


def plot_calibration(root: PathArg, tasks: Sequence[Task], rows: Sequence[Row], study: cal.Study,
                     target_iterations: int = cal.TARGET_ITERATIONS,
                     picks: Sequence[tuple[float, float]] | None = None) -> list[Path]:
    """calibration (one map per reading) and calibration_curves (the closest combinations), PDF and PNG; calibration.md.

    *picks*: the (m, a) of the curves (default: the closest of the readings
    pass, init+pass and init+level, then m = a = 3 and m = 2, a = 0).
    When none of their runs compressed, the curves' panels say so.

    Parameters
    ----------
    root : str or pathlib.Path
        The study's folder.
    tasks : sequence of Task
        Its tasks.
    rows : sequence of Row
        Their rows.
    study : triclast.ensemble.calibrate.Study
        The study's runs and table.
    target_iterations : int
        The paper's 1193.
    picks : sequence of (float, float) or None
        The (m, a) whose curves are drawn.

    Returns
    -------
    list of pathlib.Path
        The two PNGs.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.ensemble.executors import SerialExecutor
    >>> from triclast.ensemble.run import run_ensemble
    >>> from triclast.scene import Scene
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks = cal.calibration_tasks(Scene(nx=3, ny=3), [1, 2], [3.0], [1.0], 24, 40)
    ...     rows = run_ensemble(tasks, d, SerialExecutor(), progress=False).rows
    ...     runs = cal.analyse(d, tasks, rows, 24, 10)
    ...     study = cal.Study(runs, cal.summarise(runs, 10))
    ...     [p.name for p in plot_calibration(d, tasks, rows, study, 10)]
    ['calibration.png', 'calibration_curves.png']
    """
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot

    with plot.style():
        return _plot_calibration(Path(root), tasks, rows, study, target_iterations, picks)


def _plot_calibration(root: Path, tasks: Sequence[Task], rows: Sequence[Row], study: cal.Study,
                      target_iterations: int, chosen: Sequence[tuple[float, float]] | None) -> list[Path]:
    import matplotlib.pyplot as plt

    from triclast import plot

    captions: list[tuple[str, str]] = []
    # two maps a row on a page's width, each cell wide enough for its four-digit I; the colour bar in a spare place
    cols = 2
    nrows = -(-(len(cal.READINGS) + 1) // cols)
    fig, grid = plt.subplots(nrows, cols, figsize=(7.2, 2.5 * nrows), sharex=True, sharey=True, squeeze=False)
    cells = [ax for row in grid for ax in row]
    im = None
    for i, (ax, k) in enumerate(zip(cells, cal.READINGS)):
        im = draw_reading_map(study.table, k, ax, target_iterations)
        if i % cols:
            ax.set_ylabel("")  # one y axis a row
        # one x axis a column, under its lowest map
        ax.tick_params(labelbottom=i + cols >= len(cal.READINGS))
        if i + cols < len(cal.READINGS):
            ax.set_xlabel("")
    for ax in cells[len(cal.READINGS):]:
        ax.set_visible(False)
    assert im is not None  # one map a reading, and there are readings
    fig.tight_layout()
    spare = cells[-1].get_position()
    cax = fig.add_axes((spare.x0 + 0.1 * spare.width, spare.y0 + 0.5 * spare.height, 0.8 * spare.width, 0.07 * spare.height))
    fig.colorbar(im, cax=cax, orientation="horizontal", label=f"$\\log_{{10}}$(median $I$ / {target_iterations})")
    p1 = _save(fig, root, "calibration",
               f"Median iteration $I$ at which the count reaches the paper's triangles, per reading; white = "
               f"{target_iterations} (the paper), red = later, blue = earlier; '>' = cut short by the pass cap.", captions)
    grouped = groups(tasks, rows)
    picks: list[tuple[tuple[str, Value], ...]] = []
    if chosen is not None:
        picks = [(("m", float(m)), ("a", float(a))) for m, a in chosen]
    else:
        for k in ("pass", "init+pass", "init+level"):
            for r in cal.best(study.table, 1, k):
                if (("m", r["m"]), ("a", r["a"])) not in picks:
                    picks.append((("m", r["m"]), ("a", r["a"])))
        for extra in ((("m", 3.0), ("a", 3.0)), (("m", 2.0), ("a", 0.0))):
            if extra in grouped and extra not in picks:
                picks.append(extra)
    fig, axes = plt.subplots(1, 2, figsize=(7.2, 3.5), sharey=True, layout="constrained")
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    drawn = False
    series: list[list[tuple[Any, Any]]] = [[], []]  # each panel's (band, median line), for the legend
    for i, params in enumerate(picks):
        lab = ", ".join(f"${k}$ = {v:g}" for k, v in params)
        by_stress, by_count = relative_curves(root, grouped.get(params, []))
        drawn = drawn or bool(by_stress)
        for j, (ax, curves) in enumerate(zip(axes, (by_stress, by_count))):
            before = len(ax.lines)
            draw_band(curves, ax, log_x=True, color=colors[i % len(colors)], label=lab)
            if len(ax.lines) > before:  # drawn: its line and its band are the axes' last
                series[j].append((ax.collections[-1], ax.lines[-1]))
    axes[0].set_xlabel(FIRST_PASS)
    axes[1].set_xlabel("triangles")
    axes[0].set_ylabel(r"$e - e_0$ ($e_0$: the loose sub-sample)")
    if drawn:
        plot.log_ticks(axes[0])
        plot.log_ticks(axes[1])
        # one legend over both panels (they show the same (m, a)): two series a column, then the band's keys
        shown = max(series, key=len)
        if shown:
            plot.band_legend(fig, [shown[k:k + 2] for k in range(0, len(shown), 2)])
    else:  # no run of the picked (m, a) compressed: an empty log axis cannot be drawn, and there is nothing to label
        for ax in axes:
            ax.text(0.5, 0.5, "no run of these $(m, a)$ compressed", transform=ax.transAxes, ha="center", va="center")
    which = ("the closest $(m, a)$ of three readings, $m = a = 3$ and $m = 2$, $a = 0$" if chosen is None else
             "$(m, a)$ = " + ", ".join(f"({dict(p)['m']:g}, {dict(p)['a']:g})" for p in picks))
    p2 = _save(fig, root, "calibration_curves",
               f"Change of the sub-sample void ratio from the loose sample (median, 5-95 % band over seeds) for {which}.",
               captions)
    _captions_page(root, "calibration", "Calibration: figures and captions", captions)
    return [p1, p2]


def reading_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]], reading: str) -> Curves:
    """Per run, the step curve (stress / stress of the first pass, e - e0) of one reading of the void ratio.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder (its tasks recorded the ``readings``).
    members : iterable of (Task, mapping)
        A group's tasks with their rows.
    reading : str
        One of :data:`triclast.ensemble.calibrate.SHAPE_READINGS`.

    Returns
    -------
    Curves
        One a run, from (1, 0).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     curves = reading_curves(d, zip(tasks, rows), "whole")
    >>> len(curves), [(xs[0], ys[0]) for xs, ys in curves]
    (2, [(1.0, 0.0), (1.0, 0.0)])
    """
    out: Curves = []
    for t, _ in members:
        rows = read_task_csv(root, t.name, "readings")
        hist = read_task_csv(root, t.name, "history")
        if not rows or not hist:
            continue
        s1, e0 = hist[0]["stress"], rows[0][reading]
        pts = [r for r in rows[1:] if r[reading] is not None]
        out.append(([1.0] + [r["stress"] / s1 for r in pts], [0.0] + [r[reading] - e0 for r in pts]))
    return out


def normalised(curves: Iterable[tuple[Sequence[float], Sequence[float]]]) -> list[tuple[list[float], Sequence[float]]]:
    """The curves with x rescaled to the position in each run's own log-stress range (0 at its first pass, 1 at its end).

    Parameters
    ----------
    curves : iterable of (sequence of float, sequence of float)
        Step curves with positive, ascending xs.

    Returns
    -------
    list of (list of float, sequence of float)
        The curves with a range, their ys unchanged; a curve of one point or no range is left out.

    Examples
    --------
    >>> normalised([([1.0, 10.0, 100.0], [0, -1, -2]), ([2.0], [0])])
    [([0.0, 0.5, 1.0], [0, -1, -2])]
    """
    out: list[tuple[list[float], Sequence[float]]] = []
    for xs, ys in curves:
        if len(xs) < 2 or xs[-1] <= xs[0]:
            continue
        lo, hi = math.log(xs[0]), math.log(xs[-1])
        out.append(([(math.log(x) - lo) / (hi - lo) for x in xs], ys))
    return out


def flow_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]]) -> tuple[Curves, Curves]:
    """Per run, cumulative solid area in at the top and out at the bottom (d0^2) against stress / first stress.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder (its tasks recorded the ``flow``).
    members : iterable of (Task, mapping)
        A group's tasks with their rows.

    Returns
    -------
    (Curves, Curves)
        The inflow and the outflow, each from (1, 0), never falling.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     ins, outs = flow_curves(d, zip(tasks, rows))
    >>> len(ins), all(ys == sorted(ys) for _, ys in ins + outs)
    (2, True)
    """
    ins: Curves = []
    outs: Curves = []
    for t, _ in members:
        rows = read_task_csv(root, t.name, "flow")
        if not rows:
            continue
        s1 = rows[0]["stress"]
        xs, a, b = [1.0], [0.0], [0.0]
        for r in rows:
            xs.append(r["stress"] / s1)
            a.append(a[-1] + r["in_top_whole"] + r["in_top_fragments"])
            b.append(b[-1] + r["out_bottom_whole"] + r["out_bottom_fragments"])
        ins.append((xs, a))
        outs.append((xs, b))
    return ins, outs


#: the stress of a run relative to its first pass's
FIRST_PASS = r"$\sigma/\sigma_1$ ($\sigma_1$: the first pass)"

READING_LABELS = {"fixed": "window fixed at initialisation (R13: 10-60 % of $H$)",
                  "moving": "window at 10-60 % of the surface height",
                  "whole": "whole sample below its surface"}


#: the readings' colours and line styles in every figure of the shape study
READING_STYLE = {"fixed": ("tab:blue", "-"), "moving": ("tab:orange", "--"), "whole": ("tab:green", ":")}

#: the readings' names in the legends
READING_NAMES = {"fixed": "fixed window (R13)", "moving": "moving window", "whole": "whole sample"}

#: the x of the normalised curves: each run's own log-stress range rescaled to [0, 1]
LOG_RANGE = (r"position in the run's $\log\sigma$ range, "
             r"$\log(\sigma/\sigma_1)\,/\,\log(\sigma_\mathrm{end}/\sigma_1)$")

#: the change of the void ratio from the loose sample, the y of the shape study's curves
E_CHANGE = r"$e - e_0$ ($e_0$: the loose sample)"


def _grid_axes(ms: Sequence[float], as_: Sequence[float], xlabel: str,
               ylabel: str) -> tuple[matplotlib.figure.Figure, numpy.typing.NDArray[numpy.object_]]:
    """A page-wide (7.2 in) grid of panels, rows m and columns a, one x and one y label for the grid, no title.

    The caption goes beside the picture, not into it; the legend, drawn
    by the caller with :func:`_grid_legend`, goes above the panels.
    """
    import matplotlib.pyplot as plt

    width = 7.2
    row = max(1.3, 0.62 * width / len(as_))
    fig, axes = plt.subplots(len(ms), len(as_), figsize=(width, row * len(ms) + 1.0), sharex=True, sharey=True,
                             squeeze=False, layout="constrained")
    for i, m in enumerate(ms):
        for j, a in enumerate(as_):
            axes[i][j].set_title(f"$m$ = {m:g}, $a$ = {a:g}", fontsize=7)
            axes[i][j].tick_params(labelsize=6.5)
    fig.supxlabel(xlabel, fontsize=8)
    fig.supylabel(ylabel, fontsize=8)
    return fig, axes


def _grid_log_ticks(axes: numpy.typing.NDArray[numpy.object_]) -> None:
    """Plain labels on the grid's shared log x axis (:func:`triclast.plot.log_ticks`), only the decades where a panel is narrow."""
    from matplotlib.ticker import LogLocator

    from triclast import plot

    ax = axes[0][0]
    plot.log_ticks(ax)
    lo, hi = ax.get_xlim()
    narrow = ax.get_position().width * ax.get_figure(root=True).get_figwidth() < 1.6
    if narrow and lo > 0 and math.log10(hi / lo) >= 1:
        # 1, 2, 5, 10, 20, 50 run into one another in a panel a sixth of a page wide
        ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0,)))


def _grid_legend(fig: matplotlib.figure.Figure, handles: Sequence[Any]) -> None:
    """The grid's one legend, above its panels (outside every one of them: it crosses no curve)."""
    # filled a column at a time: a median above its band
    fig.legend(handles=list(handles), loc="outside upper center", ncols=-(-len(handles) // 2), fontsize=7, frameon=False)


def _seeds_of(grouped: Mapping[tuple[tuple[str, Value], ...], Sequence[object]]) -> str:
    """'8 seeds' (or '6-8 seeds' where cells have lost runs)."""
    ns = sorted({len(v) for v in grouped.values()}) or [0]
    return f"{ns[0]} seeds" if len(ns) == 1 else f"{ns[0]}-{ns[-1]} seeds"


def _target(tasks: Sequence[Task]) -> int | None:
    """The triangle count the runs stop at (None: not one count)."""
    counts = {t.scene().max_triangles for t in tasks}
    return counts.pop() if len(counts) == 1 else None


def draw_shape_maps(table: Sequence[Mapping[str, Any]]) -> matplotlib.figure.Figure:
    """The maps of the shape study: the early share (top) and the fall of e (bottom) over (m, a), one column a reading.

    *table* is the study's table (``shape.csv``: one row per m, a and
    reading, with ``early_median`` and ``fall_median``); a page's width
    (7.2 in), each cell annotated with its value.

    Parameters
    ----------
    table : sequence of mapping
        The shape study's table (:func:`triclast.ensemble.calibrate.summarise_shape`).

    Returns
    -------
    matplotlib.figure.Figure
        Two rows of maps (early share, fall), one column a reading, each with its colour bar.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> table = [{"m": 3.0, "a": a, "reading": k, "early_median": 0.75, "fall_median": 0.02}
    ...          for a in (1.0, 3.0) for k in cal.SHAPE_READINGS]
    >>> fig = draw_shape_maps(table)
    >>> len(fig.axes), fig.axes[0].texts[0].get_text()   # six maps, six colour bars
    (12, '0.75')
    >>> plt.close(fig)
    """
    import textwrap

    import matplotlib.pyplot as plt
    import numpy as np

    ms = sorted({r["m"] for r in table})
    as_ = sorted({r["a"] for r in table})
    fig, axes = plt.subplots(2, len(cal.SHAPE_READINGS), figsize=(7.2, 5.8), sharex=True, sharey=True, squeeze=False)
    for j, reading in enumerate(cal.SHAPE_READINGS):
        for i, (key, lab, cmap, lim) in enumerate((("early_median", "early share (median)", "RdBu_r", (0, 1)),
                                                   ("fall_median", "fall of $e$ (median)", "viridis", None))):
            z = np.full((len(as_), len(ms)), np.nan)
            for r in table:
                if r["reading"] == reading and r[key] is not None:
                    z[as_.index(r["a"]), ms.index(r["m"])] = r[key]
            ax = axes[i][j]
            im = ax.imshow(z, origin="lower", aspect="auto", cmap=cmap,
                           vmin=lim[0] if lim else None, vmax=lim[1] if lim else None)
            for r in table:
                if r["reading"] == reading and r[key] is not None:
                    ax.text(ms.index(r["m"]), as_.index(r["a"]), f"{r[key]:.2f}" if key == "early_median" else f"{r[key]:.3f}",
                            ha="center", va="center", fontsize=6,
                            bbox=dict(boxstyle="round,pad=0.15", fc="w", ec="none", alpha=0.7))
            ax.set_xticks(range(len(ms)))
            ax.set_xticklabels([f"{v:g}" for v in ms])
            ax.set_yticks(range(len(as_)))
            ax.set_yticklabels([f"{v:g}" for v in as_])
            ax.tick_params(labelbottom=i == 1, labelleft=j == 0)
            if i == 1:
                ax.set_xlabel("Weibull modulus $m$")
            if j == 0:
                ax.set_ylabel("coordination exponent $a$")
            ax.set_title(lab + "\n" + textwrap.fill(f"{reading}: {READING_LABELS[reading]}", 40), fontsize=6.5)
            fig.colorbar(im, ax=ax, shrink=0.85, pad=0.03)
    fig.tight_layout()
    return fig


def plot_shape(root: PathArg, tasks: Sequence[Task], rows: Sequence[Row],
               table: Sequence[Mapping[str, Any]]) -> list[Path]:
    """plots/shape_map, plots/shape_curves_<reading> (one per reading) and plots/shape_flow, PDF and PNG; shape.md.

    tests/test_shape_figures.py checks the figures' notation and legends on a 2 x 2 study.

    Parameters
    ----------
    root : str or pathlib.Path
        The study's folder.
    tasks : sequence of Task
        Its tasks (:func:`triclast.ensemble.calibrate.shape_tasks`).
    rows : sequence of Row
        Their rows.
    table : sequence of mapping
        The study's table (:func:`triclast.ensemble.calibrate.summarise_shape`).

    Returns
    -------
    list of pathlib.Path
        The PNGs' paths.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     table = cal.summarise_shape(cal.analyse_shape(d, tasks, rows))
    ...     sorted(p.name for p in plot_shape(d, tasks, rows, table))   # doctest: +NORMALIZE_WHITESPACE
    ['shape_curves_fixed.png', 'shape_curves_moving.png', 'shape_curves_whole.png',
     'shape_flow.png', 'shape_map.png', 'shape_normalised.png']
    """
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot

    with plot.style():
        return _plot_shape(Path(root), tasks, rows, table)


def _plot_shape(root: Path, tasks: Sequence[Task], rows: Sequence[Row], table: Sequence[Mapping[str, Any]]) -> list[Path]:
    import matplotlib.lines
    import matplotlib.patches
    import numpy as np


    captions: list[tuple[str, str]] = []
    grouped = groups(tasks, rows)
    ms = sorted({r["m"] for r in table})
    as_ = sorted({r["a"] for r in table})
    cell = {(r["m"], r["a"], r["reading"]): r for r in table}
    paths: list[Path] = []
    seeds = _seeds_of(grouped)
    target = _target(tasks)
    runs_to = f"each run compressed to {target} triangles" if target else "each run compressed to its stop rule"

    def members(m: float, a: float) -> list[tuple[Task, Row]]:
        return grouped.get((("m", m), ("a", a)), [])

    def verdict(ax: matplotlib.axes.Axes, m: float, a: float, reading: str) -> None:
        r = cell.get((m, a, reading))
        if r:
            ax.set_title(f"$m$ = {m:g}, $a$ = {a:g}\n{r['verdict']}", fontsize=7)

    zero = matplotlib.lines.Line2D([], [], color="0.6", lw=0.5, label="$e = e_0$")
    for reading in cal.SHAPE_READINGS:
        color, ls = READING_STYLE[reading]
        fig, axes = _grid_axes(ms, as_, FIRST_PASS, E_CHANGE)
        for i, m in enumerate(ms):
            for j, a in enumerate(as_):
                ax = axes[i][j]
                draw_band(reading_curves(root, members(m, a), reading), ax, color=color)
                ax.axhline(0, color="0.6", lw=0.5)
                verdict(ax, m, a, reading)
        _grid_log_ticks(axes)
        _grid_legend(fig, [matplotlib.lines.Line2D([], [], color=color, lw=1.5, label=f"{READING_NAMES[reading]}: median"),
                           matplotlib.patches.Patch(color=color, alpha=0.2, lw=0, label=f"5-95 % of the {seeds}"), zero])
        paths.append(_save(fig, root, f"shape_curves_{reading}",
                           f"Change of the void ratio of the {READING_NAMES[reading]} against the stress, in each cell of "
                           f"$(m, a)$: $e - e_0$ against $\\sigma/\\sigma_1$ ($\\sigma_1$: the stress of each run's first "
                           f"pass), median and 5-95 % band over {seeds} a cell, {runs_to}; rows $m$, columns $a$, each "
                           f"panel titled with the verdict of its cell. The reading: the {READING_LABELS[reading]}. A band "
                           "ends where half of its seeds have ended.", captions))
    # the same, each run's log-stress range rescaled to [0, 1]: every run is defined over the whole axis,
    # and the value at 1/2 is the fall of its first half (the 'early' share's numerator)
    fig, axes = _grid_axes(ms, as_, LOG_RANGE, E_CHANGE)
    grid = np.linspace(0, 1, 200)
    for i, m in enumerate(ms):
        for j, a in enumerate(as_):
            ax = axes[i][j]
            for reading in cal.SHAPE_READINGS:
                color, ls = READING_STYLE[reading]
                curves = normalised(reading_curves(root, members(m, a), reading))
                if reading == "fixed":
                    draw_band(curves, ax, log_x=False, color=color)
                elif curves:
                    ax.plot(grid, band(curves, grid)[0], color=color, lw=1, ls=ls)
            ax.axhline(0, color="0.6", lw=0.5)
            ax.axvline(0.5, color="0.8", lw=0.5)
            verdict(ax, m, a, "fixed")
            ax.set_xticks([0, 0.5, 1], ["0", "0.5", "1"])
    fixed_color = READING_STYLE["fixed"][0]
    _grid_legend(fig, [matplotlib.lines.Line2D([], [], color=fixed_color, lw=1.5, label=f"{READING_NAMES['fixed']}: median"),
                       matplotlib.patches.Patch(color=fixed_color, alpha=0.2, lw=0,
                                                label=f"{READING_NAMES['fixed']}: 5-95 % of the {seeds}"),
                       *(matplotlib.lines.Line2D([], [], color=READING_STYLE[k][0], ls=READING_STYLE[k][1], lw=1,
                                                 label=f"{READING_NAMES[k]}: median") for k in ("moving", "whole")),
                       zero, matplotlib.lines.Line2D([], [], color="0.8", lw=0.5, label="half of the range")])
    paths.append(_save(fig, root, "shape_normalised",
                       "Change of the void ratio against the position in each run's own log-stress range, in each cell "
                       "of $(m, a)$: $e - e_0$ against "
                       r"$\log(\sigma/\sigma_1) / \log(\sigma_\mathrm{end}/\sigma_1)$ ($\sigma_1$: "
                       r"the run's first pass; $\sigma_\mathrm{end}$: its last level), so that every run covers the whole "
                       f"axis; the fixed window's median and 5-95 % band over {seeds} a cell and the medians of the moving "
                       f"window and of the whole sample; {runs_to}; rows $m$, columns $a$, each panel titled with the "
                       "fixed window's verdict. A 'steep, then level' curve falls left of the grey line at 1/2 and is "
                       "flat right of it.", captions))
    # maps of early and fall for each reading
    fig = draw_shape_maps(table)
    at = f"at {target} triangles" if target else "at the end of each run"
    paths.append(_save(fig, root, "shape_map",
                       "Maps of the early share and of the fall of the void ratio over $(m, a)$, one column a reading "
                       "(medians over the seeds). "
                       r"Top: early $= f_1 / (|f_1| + |f_2|)$, the share of the fall of $e$ in the first half of the "
                       r"log-stress range ($f_1$, $f_2$: the falls over each half; 1 = all early, 0.5 = straight, 0 = all late). "
                       f"Bottom: $e_0 - e$ {at}.", captions))
    # the flow across the fixed window's bounds
    fig, axes = _grid_axes(ms, as_, FIRST_PASS, r"cumulative solid area $A/d_0^2$")
    flows = (("tab:red", "in at the top (0.6 $H$)"), ("tab:purple", "out at the bottom (0.1 $H$)"))
    for i, m in enumerate(ms):
        for j, a in enumerate(as_):
            for flow, (color, _) in zip(flow_curves(root, members(m, a)), flows):
                draw_band(flow, axes[i][j], color=color)
    _grid_log_ticks(axes)
    _grid_legend(fig, [h for color, lab in flows for h in
                       (matplotlib.lines.Line2D([], [], color=color, lw=1.5, label=f"{lab}: median"),
                        matplotlib.patches.Patch(color=color, alpha=0.2, lw=0, label=f"5-95 % of the {seeds}"))])
    paths.append(_save(fig, root, "shape_flow",
                       "Solid area crossing the bounds of the fixed window (R13) since the first pass, in each cell of "
                       "$(m, a)$: the cumulative area in at its top and out at its bottom, in $d_0^2$, against "
                       f"$\\sigma/\\sigma_1$; median and 5-95 % band over {seeds} a cell, {runs_to}; rows $m$, columns "
                       "$a$. The window changes its void ratio only by this flow (a split conserves area). A band is "
                       "drawn where at least half of its seeds still run, so its median may fall when a seed ends.",
                       captions))
    _captions_page(root, "shape", "Curve shape: figures and captions", captions)
    return paths


# ------------------------------------------------------- figure-9 studies
def yield_curves(root: PathArg, members: Iterable[tuple[Task, Mapping[str, Any]]], reading: str = "fixed",
                 share: int = 5) -> Curves:
    """Per complete run, e - e(σ_y) against σ/σ_y (σ_y: *share* % of the initial triangles broken) of *reading*.

    Parameters
    ----------
    root : str or pathlib.Path
        The ensemble folder (its tasks recorded the ``readings``).
    members : iterable of (Task, mapping)
        Tasks with their rows.
    reading : str
        One of :data:`triclast.ensemble.calibrate.SHAPE_READINGS`.
    share : int
        The yield rule, percent of the initial triangles broken (:func:`triclast.measures.yield_point`).

    Returns
    -------
    Curves
        One a run that reaches the yield, from (1, 0).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks, rows = _example_ensemble(Path(d))
    ...     curves = yield_curves(d, zip(tasks, rows))
    >>> [(xs[0], ys[0]) for xs, ys in curves]
    [(1.0, 0.0), (1.0, 0.0)]
    """
    from fractions import Fraction

    from triclast.measures import yield_point

    out: Curves = []
    for t, row in members:
        if row.get("status") != "complete":
            continue
        rd = read_task_csv(root, t.name, "readings")
        y = yield_point(read_task_csv(root, t.name, "history"), Fraction(share, 100))
        if y is None or len(rd) < 2 or rd[0][reading] is None:
            continue
        sy = y["stress"]
        pts = [r for r in rd[1:] if r[reading] is not None]
        before = [r[reading] for r in pts if r["stress"] < sy]
        e_y = before[-1] if before else rd[0][reading]
        after = [r for r in pts if r["stress"] >= sy]
        out.append(([1.0] + [r["stress"] / sy for r in after], [0.0] + [r[reading] - e_y for r in after]))
    return out


#: the studies' measures drawn against the study's axis, with their labels
#: the measures of a study's figures, each with its axis label (every one a ratio or a count: none has a unit)
STUDY_PANELS = (("early_y5", "early share from yield (5 %)"), ("early", "early share from the first fracture"),
                ("flat_until", "share of the log-$\\sigma$ range with $e$ flat"), ("net_fall", "net fall of $e$"),
                ("fall_per_decade_y5", "fall of $e$ per decade of $\\sigma$ from yield"),
                ("flow_net_share", "net solid area gained / solid area"),
                ("centroid_drop_share", "fall of the solid's centroid / $H$"),
                ("fit_decades", "decades of $d/d_0$ in the fit range"))

#: a study parameter as its figures write it (mathtext where the docs write a symbol)
STUDY_SYMBOLS = {"m": "$m$", "a": "$a$", "iterations": "initialisation iterations"}


def study_label(params: Iterable[tuple[str, Value]]) -> str:
    """A study group's legend text, as the docs write it: ``10 x 10``, ``fair-share``, ``$m$ = 3, $a$ = 1.5``.

    A size is written as the docs' tables write it (``nx`` squares a
    side: ``10 x 10``), a stress rule by its name; every other parameter
    as ``symbol = value``.

    Parameters
    ----------
    params : iterable of (str, Value)
        The group's parameters.

    Returns
    -------
    str
        Their texts, comma-separated; "all seeds" for none.

    Examples
    --------
    >>> study_label([("stress", "load-paths"), ("nx", 10)]), study_label([("a", 3.0)]), study_label([])
    ('load-paths, 10 x 10', '$a$ = 3', 'all seeds')
    """
    def text(key: str, value: Value) -> str:
        if key == "nx":
            return f"{fmt_value(value)} x {fmt_value(value)}"
        if key == "stress":
            return str(value)
        return f"{STUDY_SYMBOLS.get(key, key)} = {fmt_value(value)}"

    return ", ".join(text(k, v) for k, v in params) or "all seeds"


def plot_study(root: PathArg, name: str, tasks: Sequence[Task], rows: Sequence[Row], runs: Sequence[Mapping[str, Any]],
               table: Sequence[Mapping[str, Any]], by: str, axis_label: str,
               correlations: Sequence[Mapping[str, Any]] = ()) -> list[Path]:
    """plots/<name>_curves, plots/<name>_measures and plots/<name>_e0 (PDF and PNG) of a size or looseness study; <name>.md.

    *by*: the column the study varies (``nx`` or ``iterations``); runs that
    differ in further parameters are drawn as further groups.  A panel of
    the e0 figure whose measure no run has says so.

    Parameters
    ----------
    root : str or pathlib.Path
        The study's folder.
    name : str
        The study (``size``, ``looseness``): the files' prefix.
    tasks : sequence of Task
        Its tasks.
    rows : sequence of Row
        Their rows.
    runs : sequence of mapping
        The runs' measures (``triclast.ensemble.study.analyse``).
    table : sequence of mapping
        The study's table (``triclast.ensemble.study.summarise``).
    by : str
        The column the study varies.
    axis_label : str
        Its axis label.
    correlations : sequence of mapping
        Rank correlations to print beside the measures (``triclast.ensemble.study.rank_correlations``).

    Returns
    -------
    list of pathlib.Path
        The PNGs' paths.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.ensemble import study as st
    >>> from triclast.ensemble.executors import SerialExecutor
    >>> from triclast.ensemble.run import run_ensemble
    >>> from triclast.scene import Scene
    >>> with tempfile.TemporaryDirectory() as d:
    ...     tasks = st.looseness_tasks(Scene(nx=3, ny=3, m=3.0, a=1.0), [2, 4], [1, 2], max_passes=40, target=24)
    ...     rows = run_ensemble(tasks, d, SerialExecutor(), progress=False).rows
    ...     runs = st.analyse(d, tasks, rows)
    ...     table = st.summarise(runs, ["iterations"])
    ...     [p.name for p in plot_study(d, "looseness", tasks, rows, runs, table, "iterations", "iterations")]
    ['looseness_curves.png', 'looseness_measures.png', 'looseness_e0.png']
    """
    import matplotlib

    matplotlib.use("Agg")
    from triclast import plot

    with plot.style():
        return _plot_study(Path(root), name, tasks, rows, runs, table, by, axis_label, correlations)


def _study_color(i: int) -> str:
    """The colour of a study's i-th group (tab10, as hex)."""
    import matplotlib.colors
    import matplotlib.pyplot as plt

    return str(matplotlib.colors.to_hex(plt.get_cmap("tab10")(i % 10)))


def _plot_study(root: Path, name: str, tasks: Sequence[Task], rows: Sequence[Row], runs: Sequence[Mapping[str, Any]],
                table: Sequence[Mapping[str, Any]], by: str, axis_label: str,
                correlations: Sequence[Mapping[str, Any]]) -> list[Path]:
    from triclast import plot

    captions: list[tuple[str, str]] = []
    grouped = groups(tasks, rows)
    paths: list[Path] = []

    # curves from yield, one band per group; one legend over both panels (the same groups in each)
    fig, axes = plot.subplots(1, 2, figsize=(7.2, 3.4), sharex=True, layout="constrained")
    series: list[list[tuple[Any, Any]]] = [[], []]
    for i, key in enumerate(grouped):
        for j, (ax, reading) in enumerate(zip(axes, ("fixed", "whole"))):
            curves = yield_curves(root, grouped[key], reading)
            before = len(ax.lines)
            if curves:
                draw_band(curves, ax, color=_study_color(i), label=study_label(key))
            if len(ax.lines) > before:  # drawn: its line and its band are the axes' last
                series[j].append((ax.collections[-1], ax.lines[-1]))
    for ax, drawn, title in zip(axes, series, ("(a) the sub-sample (fixed window, R13)",
                                               "(b) the whole sample below its surface")):
        ax.axhline(0, color="0.6", lw=0.5)
        ax.set_xlabel(r"stress from yield $\sigma/\sigma_y$ (log scale)")
        ax.set_ylabel(r"$e - e(\sigma_y)$")
        ax.set_title(title)
        if drawn:  # a log axis (draw_band's): its ticks
            plot.log_ticks(ax)
    shown = max(series, key=len)
    if shown:
        plot.band_legend(fig, [shown[k:k + 2] for k in range(0, len(shown), 2)])
    paths.append(_save(fig, root, f"{name}_curves",
                       "The change of the void ratio from yield, $e - e(\\sigma_y)$, against $\\sigma/\\sigma_y$ "
                       "($\\sigma_y$: 5 % of the initial triangles broken): the median (line) and 5-95 % (band) of "
                       "the n seeds of each group. Each band is drawn where at least half of its seeds have not "
                       "stopped (the stop rule is a triangle count).", captions))
    paths.append(_save(draw_study_measures(runs, table, by, axis_label), root, f"{name}_measures",
                       "Every shape measure against the study's axis. Dots: the runs (one a seed); squares and bars: "
                       "the median and its 95 % bootstrap interval over the n seeds. Dashed: early share 2/3 (the "
                       "paper's 'steep, then level'); dotted: one decade of sizes (a power law needs it).", captions))
    paths.append(_save(draw_study_e0(runs, correlations, by), root, f"{name}_e0",
                       "Every run's loose void ratio $e_0$ against its curve's shape; Spearman's "
                       "$\\rho$ over all the runs drawn.", captions))
    _captions_page(root, name, f"Study {name}: figures and captions", captions)
    return paths


def draw_study_measures(runs: Sequence[Mapping[str, Any]], table: Sequence[Mapping[str, Any]], by: str,
                        axis_label: str) -> matplotlib.figure.Figure:
    """The measures figure of a size or looseness study: every shape measure against the study's axis.

    One panel a measure (:data:`STUDY_PANELS`, four rows of two on a
    page's width): every run as a dot, the median with its 95 % bootstrap
    interval as a square with bars, one legend above the panels.  It needs
    only the study's tables (``<study>_runs.csv`` and ``<study>.csv``, as
    :func:`plot_study` has them, or read back with their numbers typed), so
    a finished study's figure can be redrawn from its tables alone.  Draw
    it inside :func:`triclast.plot.style` for the print sizes.

    Parameters
    ----------
    runs : sequence of mapping
        The runs' measures (``triclast.ensemble.study.analyse``): a value
        per measure, None where a run has none.
    table : sequence of mapping
        The study's table (``triclast.ensemble.study.summarise``).
    by : str
        The column the study varies (``nx``, ``iterations``).
    axis_label : str
        Its axis label.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not saved).

    Examples
    --------
    >>> runs = [{"task": f"t{n}_{s}", "seed": s, "nx": n, "net_fall": 0.01 * n + 0.001 * s}
    ...         for n in (10, 20) for s in range(3)]
    >>> fig = draw_study_measures(runs, [], "nx", "sample size $n_x$")
    >>> len(fig.axes), [t.get_text() for t in fig.legends[0].get_texts()][:1], fig.axes[0].get_xlabel()
    (8, ['one run (a seed)'], 'sample size $n_x$')
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    import numpy as np

    from triclast import plot

    fig, axs = plot.subplots(4, 2, figsize=(7.2, 8.6), layout="constrained")
    order = sorted({r[by] for r in runs if r.get(by) is not None})
    skip = ("task", "seed", by, *_measure_names())
    others = sorted({tuple((k, v) for k, v in r.items() if k not in skip) for r in runs}, key=str)
    rng = np.random.default_rng(0)  # the jitter of the dots only
    handles: dict[str, Any] = {}  # the legend's entries: the first artist drawn of each kind
    for ax, (m, lab) in zip(axs, STUDY_PANELS):
        for j, other in enumerate(others):
            shift = (j - (len(others) - 1) / 2) * 0.12
            for k, v in enumerate(order):
                vals = [float(r[m]) for r in runs if r.get(by) == v and r.get(m) is not None
                        and tuple((a, b) for a, b in r.items() if a not in skip) == other]
                if not vals:
                    continue
                dots, = ax.plot(k + shift + rng.uniform(-0.05, 0.05, len(vals)), vals, "o", ms=3, alpha=0.5,
                                color=_study_color(j))
                handles.setdefault(f"one run (a seed), {study_label(other)}" if len(others) > 1 else "one run (a seed)", dots)
                cell = next((r for r in table if r.get(by) == v and r["measure"] == m and r.get("median") is not None
                             and all(r.get(a) == b for a, b in other)), None)
                if cell:
                    bar = ax.errorbar([k + shift], [cell["median"]],
                                      yerr=[[cell["median"] - cell["ci_lo"]], [cell["ci_hi"] - cell["median"]]],
                                      fmt="s", color="k", ms=4, capsize=3, lw=1.0)
                    handles.setdefault("median and its 95 % bootstrap interval (n seeds)", bar)
                    ax.annotate(f"n={cell['n']}", (k + shift, cell["median"]), fontsize=6.5, xytext=(4, 2),
                                textcoords="offset points")
        if m.startswith("early"):
            handles.setdefault("early share 2/3 (steep, then level)", ax.axhline(cal.STEEP_EARLY, color="tab:red", lw=0.8, ls="--"))
        if m == "fit_decades":
            handles.setdefault("one decade (a power law needs it)", ax.axhline(1.0, color="tab:red", lw=0.8, ls=":"))
        ax.set_xticks(range(len(order)), [fmt_value(v) for v in order])
        ax.set_xlabel(axis_label)
        ax.set_ylabel(lab)
    # one legend for every panel, above them (it crosses no dot)
    if handles:
        runs_first = sorted(handles, key=lambda text: not text.startswith("one run"))  # the groups' dots, then the rest
        fig.legend([handles[k] for k in runs_first], runs_first, loc="outside upper center", ncols=min(len(handles), 2),
                   frameon=False)
    return fig


def _p_value(p: float | None) -> str:
    """'$p = 0.46$', '$p = 6.6 \\times 10^{-16}$' (never Python's 6.6e-16), '$p = 0$': mathtext."""
    if p is None:
        return "$p$ undefined"
    if p == 0 or p >= 1e-3:
        return f"$p = {p:.2g}$"
    k = math.floor(math.log10(p))
    return f"$p = {p / 10 ** k:.1f} \\times 10^{{{k}}}$"


def draw_study_e0(runs: Sequence[Mapping[str, Any]], correlations: Sequence[Mapping[str, Any]],
                  by: str) -> matplotlib.figure.Figure:
    """The e0 figure of a size or looseness study: every run's loose void ratio against three shape measures.

    Three panels (the early share from yield, the net fall of $e$, the
    share of the range with $e$ flat), the runs coloured by the study's
    axis, Spearman's rho over all the runs above each panel, one legend
    above them.  Like :func:`draw_study_measures` it needs only the
    study's tables (runs and ``<study>_correlations.csv``).

    Parameters
    ----------
    runs : sequence of mapping
        The runs' measures, with ``e0``.
    correlations : sequence of mapping
        ``triclast.ensemble.study.rank_correlations`` (the rows of group ``all`` are shown).
    by : str
        The column the study varies.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (not saved).

    Examples
    --------
    >>> runs = [{"task": f"t{n}_{s}", "seed": s, "nx": n, "e0": 0.2 + 0.01 * s, "net_fall": 0.01 * s}
    ...         for n in (10, 20) for s in range(3)]
    >>> fig = draw_study_e0(runs, [{"group": "all", "y": "net_fall", "rho": 1.0, "p": 0.0, "n": 6}], "nx")
    >>> [t.get_text() for t in fig.legends[0].get_texts()]
    ['10 x 10 (n=3)', '20 x 20 (n=3)']
    >>> print(fig.axes[1].get_title())
    Spearman $\\rho = 1.00$, $p = 0$
    >>> _p_value(6.6e-16)
    '$p = 6.6 \\\\times 10^{-16}$'
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    from triclast import plot

    order = sorted({r[by] for r in runs if r.get(by) is not None})
    fig, axs = plot.subplots(1, 3, figsize=(7.2, 3.0), layout="constrained")
    rho = {c["y"]: c for c in correlations if c.get("group", "all") == "all"}
    for ax, m in zip(axs, ("early_y5", "net_fall", "flat_until")):
        for k, v in enumerate(order):
            pts = [(float(r["e0"]), float(r[m])) for r in runs if r.get(by) == v and r.get(m) is not None and r.get("e0") is not None]
            if pts:
                ax.plot([p_[0] for p_ in pts], [p_[1] for p_ in pts], "o", ms=3, alpha=0.7, color=_study_color(k),
                        label=f"{study_label([(by, v)])} (n={len(pts)})")
        c = rho.get(m)
        # n is the legend's (the runs of every group), the test Spearman's (the caption's)
        # in maths, so that a negative rho gets a minus sign, not a hyphen
        ax.set_title(f"Spearman $\\rho = {c['rho']:.2f}$, {_p_value(c['p'])}" if c and c["rho"] is not None else "")
        ax.set_xlabel(r"$e_0$ (the loose sub-sample)")
        ax.set_ylabel(dict(STUDY_PANELS).get(m, m))
        if not ax.get_legend_handles_labels()[0]:  # no run has this measure (none compressed far enough): say so
            ax.text(0.5, 0.5, "no run has this measure", transform=ax.transAxes, ha="center", va="center")
    # one legend, above the panels (the groups are the same in each)
    drawn = next((ax.get_legend_handles_labels() for ax in axs if ax.get_legend_handles_labels()[0]), None)
    if drawn:
        # one row while it fits the page's width (about 90 characters at the legend's size), else two
        wide = sum(len(t) for t in drawn[1]) > 90
        fig.legend(*drawn, loc="outside upper center", ncols=-(-len(drawn[0]) // 2) if wide else len(drawn[0]),
                   frameon=False)
    return fig


def _measure_names() -> tuple[str, ...]:
    return MEASURES
