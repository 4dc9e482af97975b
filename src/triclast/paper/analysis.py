"""The numbers report.md and the figures quote: read back from a run's data files, for one seed or many.

:func:`read_run` reads the data files a paper run (or one seed of
``--seeds``) wrote into its folder; :func:`analyse` turns them into the
numbers that explain, figure by figure, where and why the run differs from
the paper.  Everything here is computed from the files, so a seeds run's
spread comes from exactly the numbers each seed's folder holds.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, cast

from triclast.paper.options import ITERATION_STATE, PaperOptions
from triclast.scene import Scene

__all__ = ["read_run", "read_fig4", "analyse", "spread", "curve_story", "flow_story", "level_flow", "yields",
           "settlement_story", "work_story", "YIELD_LABELS", "MAIN_YIELD"]

#: the yield rules the report reads (the share of the initial triangles fractured)
YIELD_LABELS = {"1%": (1, 100), "5%": (5, 100), "25%": (25, 100)}
#: the yield rule the report leads with
MAIN_YIELD = "5%"


def _num(v: str) -> int | float | bool | str | None:
    if v == "":
        return None
    if v in ("true", "false"):
        return v == "true"
    if "/" in v and v.replace("/", "").lstrip("-").isdigit():
        n, d = v.split("/")
        return int(n) / int(d)
    try:
        return int(v)
    except ValueError:
        pass
    try:
        return float(v)
    except ValueError:
        return v  # a label, such as figure 4's "1-1000"


def _csv(path: str | Path) -> list[dict[str, Any]] | None:
    if not Path(path).exists():
        return None
    with open(path, newline="") as fh:
        return [{k: _num(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def read_fig4(folder: str | Path) -> list[tuple[str, list[float]]] | None:
    r"""fig04_periods.csv of a paper run in *folder*: ``(iterations, layer porosities)`` per period (None without the file).

    Parameters
    ----------
    folder : str or pathlib.Path
        The run's folder.

    Returns
    -------
    list of (str, list of float) or None
        Each period's label (``"1-1000"``) and its layers' porosities, bottom layer first.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "fig04_periods.csv").write_text("iterations,layer_1,layer_2\n1-1000,1/2,0.25\n")
    ...     read_fig4(d), read_fig4(Path(d) / "elsewhere")
    ([('1-1000', [0.5, 0.25])], None)
    """
    rows = _csv(Path(folder) / "fig04_periods.csv")
    return None if rows is None else [(r["iterations"], [v for k, v in r.items() if k.startswith("layer_")]) for r in rows]


def read_run(folder: str | Path) -> dict[str, Any]:
    """The data files of a paper run in *folder*, as plain numbers (None for a file the run did not write).

    Parameters
    ----------
    folder : str or pathlib.Path
        The run's folder (a paper run, or one seed's of ``--seeds``).

    Returns
    -------
    dict
        ``folder``, ``seed``, ``curve`` (compression.csv's rows, with
        ``by_generation``), each other CSV's rows by its stem (``flow``,
        ``readings``, ``grading``, ...), ``fig4``, ``layers_loose``, and the
        triangle counts of the loose, the 1193-iteration and the final
        states.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.paper.run import reproduce
    >>> from triclast.runfolder import RunFolder
    >>> scene = Scene(nx=4, ny=4, iterations=10, passes=12, seed=1, m=3, a=3)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "paper", command="paper") as rf:
    ...         s = reproduce(scene, rf, PaperOptions(fig4=False, figures=False), log=None)
    ...     me = read_run(rf.path)
    >>> me["seed"], len(me["curve"]) == s["final"]["levels"], me["final_triangles"] == s["final"]["triangles"]
    (1, True, True)
    >>> me["curve"][0]["by_generation"], me["fig4"]
    ({0: 3, 1: 1}, None)
    """
    folder = Path(folder)
    scene = json.loads((folder / "scene.json").read_text())
    out: dict[str, Any] = {"folder": str(folder), "seed": scene.get("run", {}).get("seed", 0)}
    curve = _csv(folder / "compression.csv") or []
    for p in curve:
        p["by_generation"] = {int(k[len("fractures_r"):]): v for k, v in p.items() if k.startswith("fractures_r") and v}
    out["curve"] = curve
    for name in ("readings", "flow", "settlement", "grading", "grading_history", "fractal_history", "slices", "slices_full",
                 "slices_1d0", "layers_final", "work_equation", "subsample_fractures", "implicit_compression",
                 "implicit_grading", "implicit_grading_history"):
        out[name] = _csv(folder / f"{name}.csv")
    for r in out["subsample_fractures"] or ():
        r["by_generation"] = {int(k[len("f_r"):]): v for k, v in r.items() if k.startswith("f_r") and v}
    st = folder / "state_loose.json"
    out["loose_triangles"] = len(json.loads(st.read_text())["triangles"]) if st.exists() else None
    out["fig4"] = read_fig4(folder)
    layers = _csv(folder / "layers.csv")
    out["layers_loose"] = [v for k, v in layers[-1].items() if k.startswith("layer_")] if layers else None

    st = folder / ITERATION_STATE
    out["iteration_state_triangles"] = len(json.loads(st.read_text())["triangles"]) if st.exists() else None
    st = folder / "state_final.json"
    out["final_triangles"] = len(json.loads(st.read_text())["triangles"]) if st.exists() else None
    return out


def spread(values: Iterable[float | None]) -> dict[str, float] | None:
    """{"median", "p5", "p95", "n"} of the numbers in *values* that are not None (None when there are none).

    Parameters
    ----------
    values : iterable of float or None
        One number a seed; None (and NaN) for a seed that has none.

    Returns
    -------
    dict or None
        The median, the 5th and 95th percentiles (linear interpolation) and how many numbers; None when there are none.

    Examples
    --------
    >>> spread([1, 2, 3, None])
    {'median': 2.0, 'p5': 1.1, 'p95': 2.9, 'n': 3}
    """
    import numpy as np

    vals = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    if not vals:
        return None
    return {"median": float(np.median(vals)), "p5": float(np.percentile(vals, 5)), "p95": float(np.percentile(vals, 95)),
            "n": len(vals)}


def _frac_pos(s: float, s1: float, s2: float) -> float:
    """Where stress *s* lies in [s1, s2] on a log scale (0 at s1, 1 at s2)."""
    return (math.log(s) - math.log(s1)) / (math.log(s2) - math.log(s1)) if s2 > s1 else 0.0


def curve_story(e0: float, curve: Sequence[Mapping[str, Any]]) -> dict[str, float | None] | None:
    """The shape of an area-based compression curve in numbers (e from the loose sample's e0, one point per level).

    ``flat_until``: the share of the log-stress range (from the first
    level to the last) over which e stays exactly at e0; ``e_max``,
    ``e_min`` with where they occur (the same share); ``net`` = e0 - e_end;
    ``fall1``, ``fall2``, ``early`` as :func:`triclast.ensemble.calibrate.curve_shape`.

    Parameters
    ----------
    e0 : float
        The loose sample's void ratio (the sub-sample's, R13).
    curve : sequence of mapping
        The level points: ``stress`` and ``void_ratio``.

    Returns
    -------
    dict or None
        The numbers above, with the stresses they occur at; None for an empty curve.

    Examples
    --------
    >>> st = curve_story(0.2, [{"stress": 1.0, "void_ratio": 0.2}, {"stress": 10.0, "void_ratio": 0.2},
    ...                        {"stress": 100.0, "void_ratio": 0.19}])
    >>> st["flat_until"], st["net"] == 0.2 - 0.19, st["early"]
    (0.5, True, 0.0)
    """
    from triclast.ensemble.calibrate import curve_shape

    if not curve:
        return None
    s1, s2 = curve[0]["stress"], curve[-1]["stress"]
    es = [p["void_ratio"] for p in curve]
    moved = next((i for i, e in enumerate(es) if e != e0), None)
    flat = 1.0 if moved is None else (_frac_pos(curve[moved - 1]["stress"], s1, s2) if moved > 0 else 0.0)
    imax = max(range(len(es)), key=lambda i: es[i])
    imin = min(range(len(es)), key=lambda i: es[i])
    sh = curve_shape(e0, s1, curve)
    return {"e0": e0, "e_end": es[-1], "net": e0 - es[-1], "flat_until": flat,
            "flat_levels": moved if moved is not None else len(es),
            "flat_stress": s2 if moved is None else (curve[moved - 1]["stress"] if moved > 0 else None),
            "e_max": es[imax], "e_max_at": _frac_pos(curve[imax]["stress"], s1, s2), "e_max_stress": curve[imax]["stress"],
            "e_min": es[imin], "e_min_at": _frac_pos(curve[imin]["stress"], s1, s2), "e_min_stress": curve[imin]["stress"],
            "decades": math.log10(s2 / s1) if s2 > s1 else 0.0, "stress_first": s1, "stress_last": s2,
            "fall1": sh["fall1"], "fall2": sh["fall2"], "early": sh["early"],
            "range": max(es + [e0]) - min(es + [e0])}


#: the flows of a row of flow.csv (:class:`triclast.reporters.BoundaryFlow`): solid area into and out of the sub-sample, d0^2
FLOW_KEYS = ("in_top_whole", "in_top_fragments", "out_bottom_whole", "out_bottom_fragments")


def _example_flow() -> list[dict[str, Any]]:
    """The examples' flow.csv: three passes, two levels; half a unit of fragments in at pass 2, a whole unit out at pass 3."""
    zero = dict.fromkeys(FLOW_KEYS, 0.0)
    return [{"pass": 1, "level": 0, "stress": 1.0, "fractures": 2, "level_complete": False, **zero, "solid": 10.0},
            {"pass": 2, "level": 0, "stress": 1.0, "fractures": 1, "level_complete": True, **zero, "in_top_fragments": 0.5,
             "solid": 10.5},
            {"pass": 3, "level": 1, "stress": 2.0, "fractures": 3, "level_complete": True, **zero, "out_bottom_whole": 1.0,
             "solid": 9.5}]


def level_flow(flow: Iterable[Mapping[str, Any]] | None) -> list[dict[str, float]]:
    """The flow rows summed over each completed level: one dict per level (stress, the four flows, solid after it).

    Parameters
    ----------
    flow : iterable of mapping or None
        flow.csv's rows, one a pass.

    Returns
    -------
    list of dict
        One a completed level: its ``level``, ``pass`` (the last), ``stress``,
        the four ``FLOW_KEYS`` summed over its passes, and ``solid`` after it.

    Examples
    --------
    >>> [(r["level"], r["in_top_fragments"], r["out_bottom_whole"], r["solid"]) for r in level_flow(_example_flow())]
    [(0, 0.5, 0.0, 10.5), (1, 0.0, 1.0, 9.5)]
    """
    out: list[dict[str, float]] = []
    acc: dict[str, float] | None = None
    for r in flow or ():
        if acc is None:
            acc = {k: 0.0 for k in FLOW_KEYS}
        for k in FLOW_KEYS:
            acc[k] += r[k]
        if r["level_complete"]:
            acc.update({"level": r["level"], "pass": r["pass"], "stress": r["stress"], "solid": r["solid"]})
            out.append(acc)
            acc = None
    return out


def flow_story(flow: Sequence[Mapping[str, Any]] | None, curve: Sequence[Mapping[str, Any]], e0: float,
               until: float | None = None) -> dict[str, float | None] | None:
    """The flow across the sub-sample's bounds in numbers: totals by class, when it starts, what it does to e.

    *until*: a stress; ``in_until`` and ``out_until`` are the flows up to it
    (e.g. to the curve's highest e).

    Parameters
    ----------
    flow : sequence of mapping or None
        flow.csv's rows, one a pass.
    curve : sequence of mapping
        The level points (``stress``).
    e0 : float
        The sub-sample's void ratio at the start.
    until : float or None
        A stress; None: ``in_until`` and ``out_until`` are 0.

    Returns
    -------
    dict or None
        The totals of each flow, in and out, the net, the solid area at
        the start and the end, the first pass with any flow (and its
        stress, and the fractures before it), the net flow of the first
        half of the log-stress range, and ``de_per_area``; None without flow or curve.

    Examples
    --------
    >>> st = flow_story(_example_flow(), [{"stress": 1.0}, {"stress": 2.0}], 0.25, until=1.0)
    >>> st["in_top"], st["out_bottom"], st["net"], st["solid_start"], st["solid_end"]
    (0.5, 1.0, -0.5, 10.0, 9.5)
    >>> st["first_flow_pass"], st["fractures_before_flow"], st["in_until"], st["out_until"], st["region"]
    (2, 2, 0.5, 0.0, 12.5)
    """
    if not flow or not curve:
        return None
    tot = {k: math.fsum(r[k] for r in flow) for k in FLOW_KEYS}
    t_in = tot["in_top_whole"] + tot["in_top_fragments"]
    t_out = tot["out_bottom_whole"] + tot["out_bottom_fragments"]
    first = next((r for r in flow if any(r[k] > 0 for k in FLOW_KEYS)), None)
    passes_flow = sum(1 for r in flow if any(r[k] > 0 for k in FLOW_KEYS))
    fractures = sum(r["fractures"] for r in flow)
    before = sum(r["fractures"] for r in flow if first is None or r["pass"] < first["pass"])
    s1, s2 = curve[0]["stress"], curve[-1]["stress"]
    solid0 = flow[0]["solid"] - (flow[0]["in_top_whole"] + flow[0]["in_top_fragments"]
                                 - flow[0]["out_bottom_whole"] - flow[0]["out_bottom_fragments"])
    region = solid0 * (1 + e0)
    mid = math.sqrt(s1 * s2)
    half = [r for r in flow if r["stress"] <= mid]
    net_first_half = math.fsum(r["in_top_whole"] + r["in_top_fragments"] - r["out_bottom_whole"] - r["out_bottom_fragments"]
                               for r in half)
    upto = [r for r in flow if until is not None and r["stress"] <= until]
    return {**tot, "in_top": t_in, "out_bottom": t_out, "net": t_in - t_out,
            "in_until": math.fsum(r["in_top_whole"] + r["in_top_fragments"] for r in upto),
            "out_until": math.fsum(r["out_bottom_whole"] + r["out_bottom_fragments"] for r in upto),
            "solid_start": solid0, "region": region, "solid_end": flow[-1]["solid"],
            "passes": len(flow), "passes_with_flow": passes_flow, "fractures": fractures,
            "first_flow_pass": first["pass"] if first else None,
            "first_flow_stress": first["stress"] if first else None,
            "first_flow_at": _frac_pos(first["stress"], s1, s2) if first else None,
            "fractures_before_flow": before, "net_first_half": net_first_half,
            # e = (region - solid) / solid: the change one d0^2 of net inflow makes at the start
            "de_per_area": region / solid0 ** 2 if solid0 else None}


def yields(flow: Sequence[Mapping[str, Any]] | None, n0: int | None) -> dict[str, dict[str, Any] | None]:
    """The yield points of a run under each rule of :data:`YIELD_LABELS` (:func:`triclast.measures.yield_point` on flow.csv).

    Parameters
    ----------
    flow : sequence of mapping or None
        flow.csv's rows (their ``fractures``).
    n0 : int or None
        The loose sample's triangles.

    Returns
    -------
    dict of str to dict or None
        For each rule, the first pass by which that share of the *n0*
        triangles has broken (its ``pass``, ``stress``, ``fractures``), or None.

    Examples
    --------
    >>> ys = yields(_example_flow(), 100)
    >>> ys["1%"]["pass"], ys["5%"]["pass"], ys["25%"]
    (1, 3, None)
    """
    from fractions import Fraction

    from triclast.measures import yield_point

    if not flow or not n0:
        return {k: None for k in YIELD_LABELS}
    return {k: yield_point(flow, Fraction(*v), n0) for k, v in YIELD_LABELS.items()}


def settlement_story(rows: Sequence[Mapping[str, Any]] | None, s_from: float | None = None) -> dict[str, Any] | None:
    """The whole sample's settlement in numbers, from settlement.csv (the first row before the first pass).

    ``centroid_drop``, ``surface_drop``: how far the solid's centroid and
    the surface fell over the run (d0); ``whole_fall``: the fall of the void
    ratio below the surface; ``top_drop``: of the highest point; the early
    shares of the centroid's and the surface's fall, from the first pass and
    from *s_from* (a yield stress), as :func:`triclast.ensemble.calibrate.curve_shape`.

    Parameters
    ----------
    rows : sequence of mapping or None
        settlement.csv's rows (:class:`triclast.reporters.Settlement`): ``pass``,
        ``stress``, ``top``, ``surface``, ``centroid``, ``whole``.
    s_from : float or None
        A stress (the yield's) the ``early_*_yield`` shares count from.

    Returns
    -------
    dict or None
        The starts, ends and drops of the centroid, the surface and the top,
        the whole sample's void ratio's fall, the first pass the centroid
        moves, the early shares; None with fewer than two rows.

    Examples
    --------
    >>> rows = [{"pass": 0, "stress": None, "top": 4.0, "surface": 3.5, "centroid": 1.75, "whole": 0.25},
    ...         {"pass": 1, "stress": 1.0, "top": 4.0, "surface": 3.5, "centroid": 1.75, "whole": 0.25},
    ...         {"pass": 2, "stress": 2.0, "top": 3.5, "surface": 3.0, "centroid": 1.5, "whole": 0.125}]
    >>> st = settlement_story(rows)
    >>> st["centroid_drop"], st["surface_drop"], st["whole_fall"], st["centroid_first_drop_pass"], st["passes"]
    (0.25, 0.5, 0.125, 2, 2)
    """
    from triclast.ensemble.calibrate import curve_shape, shape_from

    if not rows or len(rows) < 2:
        return None
    first, last = rows[0], rows[-1]
    pts = rows[1:]
    s1 = pts[0]["stress"]
    out: dict[str, Any] = {
        "centroid_start": first["centroid"], "centroid_end": last["centroid"], "centroid_drop": first["centroid"] - last["centroid"],
        "surface_start": first["surface"], "surface_end": last["surface"], "surface_drop": first["surface"] - last["surface"],
        "top_start": first["top"], "top_end": last["top"], "top_drop": first["top"] - last["top"],
        "whole_start": first["whole"], "whole_end": last["whole"],
        "whole_fall": first["whole"] - last["whole"] if first["whole"] is not None and last["whole"] is not None else None,
        "passes": len(pts)}
    moved = next((r for r in pts if r["centroid"] != first["centroid"]), None)
    out["centroid_first_drop_pass"] = moved["pass"] if moved else None
    for key in ("centroid", "surface", "whole"):
        curve = [{"stress": r["stress"], "void_ratio": r[key]} for r in pts if r[key] is not None]
        out[f"early_{key}"] = curve_shape(first[key], s1, curve)["early"] if first[key] is not None and curve else None
        if s_from is not None and first[key] is not None and curve:
            out[f"early_{key}_yield"] = shape_from(first[key], s_from, curve)["early"]
        else:
            out[f"early_{key}_yield"] = None
    return out


def work_story(e0: float, curve: Sequence[Mapping[str, Any]], fractures: Sequence[Mapping[str, Any]] | None,
               s_yield: float | None = None) -> dict[str, Any] | None:
    """Equation 4's form on the sub-sample's own fractures beside the area-based e, in numbers.

    *curve*: the level points (``stress``, ``void_ratio``, ``fractures``);
    *fractures*: the sub-sample's fractures per level (``by_generation``,
    subsample_fractures.csv).  ``K`` is fitted to the area-based total
    (:func:`triclast.paper.explicit.work_equation_eq4`); ``half_work_at``
    and ``half_area_at`` are where each has made half its change, as a
    share of the log-stress range; ``early_*`` as :func:`triclast.ensemble.calibrate.curve_shape`,
    ``early_*_yield`` from *s_yield*.

    Parameters
    ----------
    e0 : float
        The sub-sample's void ratio at the start.
    curve : sequence of mapping
        The level points.
    fractures : sequence of mapping or None
        subsample_fractures.csv's rows, one a level.
    s_yield : float or None
        The yield stress the ``early_*_yield`` shares count from.

    Returns
    -------
    dict or None
        ``K``, the fractures in the sub-sample and in all, the area-based e
        at the end, the early shares and the half-change points; None
        without fractures or curve.

    Examples
    --------
    >>> curve = [{"stress": 1.0, "void_ratio": 0.225, "fractures": 3}, {"stress": 2.0, "void_ratio": 0.2, "fractures": 3}]
    >>> fr = [{"stress": 1.0, "by_generation": {0: 2}}, {"stress": 2.0, "by_generation": {0: 2}}]
    >>> w = work_story(0.25, curve, fr)
    >>> round(w["K"], 6), w["fractures_subsample"], w["fractures_all"], w["half_area_at"]
    (0.013607, 4, 6, 0.0)
    """
    from triclast.ensemble.calibrate import curve_shape, shape_from
    from triclast.paper.explicit import work_equation_eq4

    if not fractures or not curve:
        return None
    e_end = curve[-1]["void_ratio"]
    eq4 = work_equation_eq4(e0, fractures, e_end)
    out: dict[str, Any] = {"K": eq4["K"], "fractures_subsample": sum(r["fractures"] for r in eq4["rows"]),
                           "fractures_all": sum(p["fractures"] for p in curve), "e_area_end": e_end,
                           "early_work": None, "early_area": None, "half_area_at": None, "half_work_at": None,
                           "early_work_yield": None, "early_area_yield": None}
    area_pts = [{"stress": p["stress"], "void_ratio": p["void_ratio"]} for p in curve]
    out["early_area"] = curve_shape(e0, area_pts[0]["stress"], area_pts)["early"]
    if eq4["K"] is None:
        return out
    work_pts = [{"stress": r["stress"], "void_ratio": r["e_work"]} for r in eq4["rows"]]
    out["early_work"] = curve_shape(e0, work_pts[0]["stress"], work_pts)["early"]
    s1, s2 = area_pts[0]["stress"], area_pts[-1]["stress"]
    for key, pts in (("half_area_at", area_pts), ("half_work_at", work_pts)):
        half = next((p["stress"] for p in pts if e0 - p["void_ratio"] >= (e0 - e_end) / 2), None)
        out[key] = _frac_pos(half, s1, s2) if half else None
    if s_yield is not None:
        out["early_work_yield"] = shape_from(e0, s_yield, work_pts)["early"]
        out["early_area_yield"] = shape_from(e0, s_yield, area_pts)["early"]
    return out


def analyse(scene: Scene, opt: PaperOptions, me: Mapping[str, Any], everyone: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The numbers of report.md: this run's (*me*) stories and, over *everyone* (this run first), their spread.

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene.
    opt : PaperOptions
        The run's options (the implicit model's e0).
    me : mapping
        This run's data (:func:`read_run`).
    everyone : sequence of mapping
        Every seed's data, this run's first.

    Returns
    -------
    dict
        ``this`` (this run's stories: the curve, the flow, the readings,
        the fractal fits, the yields, the settlement, the work equation,
        the implicit model, the slices), ``seeds``; with several seeds also
        ``spread`` (:func:`spread` of each number), ``fractal_bootstrap``
        and ``runs``.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.paper.run import reproduce
    >>> from triclast.runfolder import RunFolder
    >>> scene, opt = Scene(nx=4, ny=4, iterations=10, passes=12, seed=1, m=3, a=3), PaperOptions(fig4=False, figures=False)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "paper", command="paper") as rf:
    ...         _ = reproduce(scene, rf, opt, log=None)
    ...     me = read_run(rf.path)
    >>> an = analyse(scene, opt, me, [me])
    >>> an["seeds"], an["this"]["levels"], an["this"]["story"]["e0"] == me["readings"][0]["fixed"], "spread" in an
    ([1], 2, True, False)
    """
    from triclast.ensemble.calibrate import curve_shape, shape_from
    from triclast.measures import fractal_fit
    from triclast.paper.explicit import fit_dict

    def one(run: Mapping[str, Any]) -> dict[str, Any]:
        rd = run["readings"] or []
        e0 = rd[0]["fixed"] if rd else None
        story = curve_story(e0, run["curve"]) if e0 is not None else None
        flow = flow_story(run["flow"], run["curve"], e0, story["e_max_stress"] if story else None) if e0 is not None else None
        ys = yields(run["flow"], run["loose_triangles"])
        main_y = ys.get(MAIN_YIELD)
        readings: dict[str, Any] = {}
        from_yield: dict[str, Any] = {}
        if rd:
            s1 = run["curve"][0]["stress"] if run["curve"] else None
            for k in ("fixed", "moving", "whole"):
                pts = [{"stress": r["stress"], "void_ratio": r[k]} for r in rd[1:] if r[k] is not None]
                sh = curve_shape(rd[0][k], s1, pts) if s1 else None
                readings[k] = {"e0": rd[0][k], "e_end": pts[-1]["void_ratio"] if pts else None,
                               "fall": rd[0][k] - pts[-1]["void_ratio"] if pts else None,
                               "early": sh["early"] if sh else None}
                for label, y in ys.items():
                    if y is not None and pts and rd[0][k] is not None:
                        from_yield.setdefault(label, {"stress": y["stress"], "pass": y["pass"], "fractures": y["fractures"],
                                                      "stress_ratio": y["stress"] / s1 if s1 else None})
                        from_yield[label][k] = shape_from(rd[0][k], y["stress"], pts)
            readings["top_start"], readings["top_end"] = rd[0]["top"], rd[-1]["top"]
            readings["top_min"] = min(r["top"] for r in rd)
            readings["surface_start"], readings["surface_end"] = rd[0]["surface"], rd[-1]["surface"]
        settle = settlement_story(run["settlement"], main_y["stress"] if main_y else None)
        grading = [(g["generation"], g["size"], g["count"]) for g in run["grading"] or ()]
        igrading = [(g["generation"], g["size"], g["count"]) for g in run["implicit_grading"] or ()]
        fits: dict[str, dict[str, Any] | list[float] | None] = {
            "number": fit_dict(fractal_fit(grading, "number")), "mass": fit_dict(fractal_fit(grading, "mass")),
            "implicit_number": fit_dict(fractal_fit(igrading, "number")),
            "implicit_mass": fit_dict(fractal_fit(igrading, "mass"))}
        from triclast.measures import grading_points

        gpts = grading_points(grading)
        fits["slopes"] = [-(math.log(y2) - math.log(y1)) / (math.log(d2) - math.log(d1))
                          for (d1, y1), (d2, y2) in zip(gpts, gpts[1:])]
        work = work_story(e0, run["curve"], run["subsample_fractures"], main_y["stress"] if main_y else None) \
            if story and e0 is not None else None
        ic = run["implicit_compression"] or []
        implicit = None
        if ic:
            ish = curve_shape(opt.e0, ic[0]["stress"], ic)
            implicit = {"e_end": ic[-1]["void_ratio"], "fall": opt.e0 - ic[-1]["void_ratio"], "early": ish["early"],
                        "decades": ish["decades"], "triangles": ic[-1]["triangles"]}
        fh = [r for r in run["fractal_history"] or () if r["r2_number"] is not None]
        dvs = None
        if fh:
            law = [r for r in fh if r["power_law"]]
            dvs = {"first_stress": fh[0]["stress"], "levels_with_fit": len(fh), "levels_power_law": len(law),
                   "D_first": law[0]["D_number"] if law else None, "D_last": law[-1]["D_number"] if law else None,
                   "first_power_law_stress": law[0]["stress"] if law else None,
                   "decades_last": fh[-1]["decades"], "slope_last": fh[-1]["slope_number"]}
        sl = [r["porosity"] for r in run["slices"] or ()]
        sfull = [r["porosity"] for r in run["slices_full"] or ()]
        s1d0 = [r["porosity"] for r in run["slices_1d0"] or ()]

        def cv(v: Sequence[float]) -> float | None:
            import numpy as np

            return float(np.std(v) / np.mean(v)) if v and np.mean(v) > 0 else None

        last = run["curve"][-1] if run["curve"] else {}
        return {"seed": run["seed"], "story": story, "flow": flow, "readings": readings, "fractal": fits,
                "yields": ys, "from_yield": from_yield, "settlement": settle, "loose_triangles": run["loose_triangles"],
                "fractal_vs_stress": dvs, "work": work, "implicit": implicit,
                "slices": {"min": min(sl) if sl else None, "max": max(sl) if sl else None, "cv": cv(sl),
                           "full_min": min(sfull) if sfull else None, "full_max": max(sfull) if sfull else None,
                           "full_cv": cv(sfull), "cv_1d0": cv(s1d0), "n_1d0": len(s1d0),
                           "min_1d0": min(s1d0) if s1d0 else None, "max_1d0": max(s1d0) if s1d0 else None},
                "triangles": run["final_triangles"], "levels": len(run["curve"]),
                "passes": run["flow"][-1]["pass"] if run["flow"] else last.get("pass"),
                "iteration_state_triangles": run["iteration_state_triangles"]}

    runs = [one(r) for r in everyone]
    mine = runs[0]
    out: dict[str, Any] = {"this": mine, "seeds": [r["seed"] for r in runs]}
    if len(runs) > 1:
        from triclast.measures import fractal_bootstrap

        gradings = [[(g["generation"], g["size"], g["count"]) for g in r["grading"] or ()] for r in everyone]
        out["fractal_bootstrap"] = {form: fractal_bootstrap(gradings, form, resamples=1000) for form in ("number", "mass")}
    if len(runs) > 1:
        def get(path: Sequence[str]) -> dict[str, float] | None:
            vals = []
            for r in runs:
                v: object = r
                for k in path:
                    v = v.get(k) if isinstance(v, dict) else None
                # the leaves these paths name are numbers or None (the records one() builds)
                vals.append(cast("float | None", v))
            return spread(vals)

        y = MAIN_YIELD
        out["spread"] = {
            "e0": get(("story", "e0")), "e_end": get(("story", "e_end")), "net": get(("story", "net")),
            "early": get(("story", "early")), "flat_until": get(("story", "flat_until")), "range": get(("story", "range")),
            "decades": get(("story", "decades")),
            **{f"early_y{k[:-1]}": get(("from_yield", k, "fixed", "early")) for k in YIELD_LABELS},
            **{f"stress_ratio_y{k[:-1]}": get(("from_yield", k, "stress_ratio")) for k in YIELD_LABELS},
            "fall_y": get(("from_yield", y, "fixed", "fall")), "fall_per_decade_y": get(("from_yield", y, "fixed", "fall_per_decade")),
            "decades_y": get(("from_yield", y, "fixed", "decades")),
            "early_whole_y": get(("from_yield", y, "whole", "early")), "fall_whole_y": get(("from_yield", y, "whole", "fall")),
            "in_top": get(("flow", "in_top")), "out_bottom": get(("flow", "out_bottom")), "flow_net": get(("flow", "net")),
            "fall_moving": get(("readings", "moving", "fall")), "fall_whole": get(("readings", "whole", "fall")),
            "early_moving": get(("readings", "moving", "early")), "early_whole": get(("readings", "whole", "early")),
            "centroid_drop": get(("settlement", "centroid_drop")), "surface_drop": get(("settlement", "surface_drop")),
            "top_drop": get(("settlement", "top_drop")), "early_centroid_y": get(("settlement", "early_centroid_yield")),
            "triangles": get(("triangles",)), "passes": get(("passes",)), "levels": get(("levels",)),
            "iteration_state_triangles": get(("iteration_state_triangles",)),
            "D_number": get(("fractal", "number", "D")), "decades_number": get(("fractal", "number", "decades")),
            "D_mass": get(("fractal", "mass", "D")), "D_implicit": get(("fractal", "implicit_number", "D")),
            "K_work": get(("work", "K")), "early_work": get(("work", "early_work")), "early_area": get(("work", "early_area")),
            "early_work_y": get(("work", "early_work_yield")), "early_area_y": get(("work", "early_area_yield")),
            "half_work_at": get(("work", "half_work_at")), "half_area_at": get(("work", "half_area_at")),
            "slices_cv": get(("slices", "cv")), "slices_full_cv": get(("slices", "full_cv")),
            "slices_1d0_cv": get(("slices", "cv_1d0")),
            "implicit_fall": get(("implicit", "fall")), "implicit_early": get(("implicit", "early")),
        }
        out["runs"] = runs
    return out
