"""report.md: the parameters, versions, timings, and each figure of the run set beside the paper's words."""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from triclast.accuracy import describe_kernel
from triclast.paper.analysis import MAIN_YIELD as MAIN
from triclast.paper.files import fmt_g
from triclast.paper.options import PAPER, PaperOptions
from triclast.scene import Scene

__all__ = ["report", "shape_of_curve", "fit_text", "boot_text", "docs_folder", "link_docs"]


def docs_folder(folder: str | Path) -> str | None:
    """The docs of the triclast checkout this process runs from, as a path relative to the run *folder*.

    report.md links the pages it cites (``docs/calibration.md``, ...)
    by that path, so that the links work where the folder is read: in the
    repository (the README's ``out/paper`` gives ``../../docs``) and in a
    docs site built from it.  None when triclast runs from an installed
    package, which carries no docs.

    Parameters
    ----------
    folder : str or pathlib.Path
        The run's folder.

    Returns
    -------
    str or None
        The relative path, POSIX style; None without a checkout's docs.

    Examples
    --------
    >>> import triclast
    >>> root = Path(triclast.__file__).resolve().parents[2]
    >>> docs_folder(root / "out" / "paper") in ("../../docs", None)   # None from an installed package
    True
    """
    import triclast

    root = Path(triclast.__file__).resolve().parents[2]
    docs = root / "docs"
    if not ((docs / "model.md").is_file() and (root / "pyproject.toml").is_file()):
        return None
    return Path(os.path.relpath(docs, Path(folder).resolve())).as_posix()


_DOCS_PAGE = re.compile(r"(?<![\w/.])docs/([a-z][\w-]*\.md)")


def link_docs(text: str, docs: str | None) -> str:
    """Every ``docs/PAGE.md`` in *text* as a Markdown link through *docs* (:func:`docs_folder`), or as code without it.

    Parameters
    ----------
    text : str
        Markdown.
    docs : str or None
        The docs folder relative to the report; None: no links.

    Returns
    -------
    str
        *text* with each page named as a link (or as code).

    Examples
    --------
    >>> link_docs("see docs/model.md, R18a", "../../docs")
    'see [docs/model.md](../../docs/model.md), R18a'
    >>> link_docs("see docs/model.md", None)
    'see `docs/model.md`'
    >>> link_docs("(docs/paper.md, 'The fractal fit')", "docs")
    "([docs/paper.md](docs/paper.md), 'The fractal fit')"
    """
    if docs is None:
        return _DOCS_PAGE.sub(lambda m: f"`docs/{m.group(1)}`", text)
    return _DOCS_PAGE.sub(lambda m: f"[docs/{m.group(1)}]({docs}/{m.group(1)})", text)


def _title(png: str) -> str:
    """'fig04_average_porosity.png' -> 'average porosity'."""
    return Path(png).stem.split("_", 1)[-1].replace("_", " ")


def _alt(caption: str) -> str:
    """A caption's first sentence as an image's alternative text, in plain words (no formula marks, no brackets)."""
    first = re.split(r"(?<=[.:;])\s", caption, maxsplit=1)[0]
    return re.sub(r"[\[\]$\\{}]", "", first).rstrip(".:;")


def shape_of_curve(curve: Sequence[Mapping[str, Any]]) -> dict[str, float] | None:
    """Numbers that say whether a compression curve falls steeply, then levels out.

    Parameters
    ----------
    curve : sequence of mapping
        The level points (``stress``, ``void_ratio``), stress ascending.

    Returns
    -------
    dict or None
        ``e_start``, ``e_end``, ``drop_first_third`` and ``drop_last_third``
        (the fall of e over the first and the last third of the log-stress
        range), ``decades``, ``min_e``; None for fewer than 4 points or no
        range of stress.

    Examples
    --------
    >>> curve = [{"stress": 10.0 ** k, "void_ratio": e} for k, e in enumerate([0.5, 0.3, 0.25, 0.24])]
    >>> sh = shape_of_curve(curve)
    >>> sh["drop_first_third"], round(sh["drop_last_third"], 6), sh["decades"]
    (0.2, 0.01, 3.0)
    """
    if len(curve) < 4:
        return None
    ls = [math.log10(p["stress"]) for p in curve]
    es = [float(p["void_ratio"]) for p in curve]
    lo, hi = ls[0], ls[-1]
    if hi <= lo:
        return None
    third = (hi - lo) / 3

    def e_at(x: float) -> float:
        best = min(range(len(ls)), key=lambda i: abs(ls[i] - x))
        return es[best]

    d1 = es[0] - e_at(lo + third)
    d3 = e_at(lo + 2 * third) - es[-1]
    return {"e_start": es[0], "e_end": es[-1], "drop_first_third": d1, "drop_last_third": d3,
            "decades": hi - lo, "min_e": min(es)}


def versions_line() -> str:
    """The versions of triclast and the libraries it rests on, one line (report.md's parameters).

    Returns
    -------
    str
        ``"triclast X, contract N, python ..., numpy ..., shapely ..., ..."``, each that is known.

    Examples
    --------
    >>> versions_line().split(", ")[1]
    'contract 1'
    """
    from triclast.runfolder import versions

    v = versions()
    return ", ".join(f"{k} {v[k]}" for k in ("triclast", "contract", "python", "numpy", "shapely", "geos", "rtree", "matplotlib")
                     if v.get(k))


def _g(v: float | None, fmt: str = ".3f") -> str:
    return "-" if v is None else format(v, fmt)


def _sp(sp: Mapping[str, float] | None, fmt: str = ".3f") -> str:
    """'median (5-95 %: p5-p95, n seeds)' of a spread, or '-': every spread says over how many seeds."""
    if not sp:
        return "-"
    return f"{sp['median']:{fmt}} (5-95 %: {sp['p5']:{fmt}} to {sp['p95']:{fmt}}, {sp['n']} seeds)"


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{100 * v:.0f} %"


def fit_text(fit: Mapping[str, Any] | None) -> str:
    """A fit of :func:`~triclast.paper.explicit.fit_dict` in words: 'D = 1.23 (R² ..., over ...)' or 'no power law (why; ...)'.

    Parameters
    ----------
    fit : mapping or None
        The fit's numbers; None: no fit.

    Returns
    -------
    str
        The fit in words.

    Examples
    --------
    >>> fit_text({"D": 1.5, "d_min": 0.0156, "d_max": 1.0, "sizes": 11, "decades": 1.51, "r2": 0.999})
    'D = 1.50 (d = 0.0156-1 d0, 11 sizes, 1.51 decade, R² 0.999)'
    >>> fit_text(None)
    'no fit (fewer than three sizes in the range)'
    """
    if not fit:
        return "no fit (fewer than three sizes in the range)"
    where = f"d = {fit['d_min']:.3g}-{fit['d_max']:.3g} d0, {fit['sizes']} sizes"
    if fit["D"] is not None:
        return f"D = {fit['D']:.2f} ({where}, {fit['decades']:.2f} decade, R² {fit['r2']:.3f})"
    return f"no power law ({fit['reason']}; slope {fit['slope']:.2f} over {where})"


def boot_text(b: Mapping[str, Any] | None) -> str:
    """A bootstrap of :func:`triclast.measures.fractal_bootstrap` in words.

    Parameters
    ----------
    b : mapping or None
        The bootstrap's numbers (``D``, ``lo``, ``hi``, ``power_law_share``, ``resamples``, ``seeds``).

    Returns
    -------
    str
        D with its confidence interval, or why there is none; ``"-"`` without seeds.

    Examples
    --------
    >>> boot_text({"D": None, "power_law_share": 0.25, "resamples": 1000, "seeds": 3})
    'no power law (25 % of 1000 resamples of the 3 seeds are one)'
    >>> boot_text(None)
    '-'
    """
    if not b or b.get("seeds", 0) == 0:
        return "-"
    share = b["power_law_share"]
    if b["D"] is None:
        return f"no power law ({100 * share:.0f} % of {b['resamples']} resamples of the {b['seeds']} seeds are one)"
    if b["lo"] is None:
        return (f"D = {b['D']:.2f}, no confidence interval: only {100 * share:.0f} % of {b['resamples']} resamples of the "
                f"{b['seeds']} seeds are a power law")
    return f"D = {b['D']:.2f} (95 % bootstrap interval over the {b['seeds']} seeds {b['lo']:.2f}-{b['hi']:.2f})"


def stop_rules(scene: Scene) -> str:
    """The stop rules that are set, in words ('after 1193 passes or at 2083 triangles').

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene (R17's stop rules: passes, triangles, stress).

    Returns
    -------
    str
        The rules joined by "or"; ``"never (no stop rule)"`` when none is set.

    Examples
    --------
    >>> stop_rules(Scene(passes=1193, max_triangles=2083))
    'after 1193 passes or at 2083 triangles'
    >>> stop_rules(Scene())
    'never (no stop rule)'
    """
    rules = []
    if scene.passes is not None:
        rules.append(f"after {scene.passes} passes")
    if scene.max_triangles is not None:
        rules.append(f"at {scene.max_triangles} triangles")
    if scene.max_stress is not None:
        rules.append(f"when the stress would exceed σ/σ0 = {scene.max_stress:g}")
    return " or ".join(rules) if rules else "never (no stop rule)"


def work_equation_why(mine: Mapping[str, Any], runs: Sequence[Mapping[str, Any] | None] = ()) -> str:
    """Figure 7b's 'why': the paper's contrast, and which curve makes half its change first here (this run, and over *runs*).

    Parameters
    ----------
    mine : Mapping
        This run's ``work`` record of :func:`triclast.paper.analysis.analyse`:
        ``half_area_at`` and ``half_work_at``, where the area-based curve and
        eq. 4's have made half their change, as a share of the log-stress
        range (None without a K).
    runs : Sequence of Mapping or None
        Every seed's ``work`` record (empty for one seed).

    Returns
    -------
    str
        The paper's words, which curve is the earlier here and in how many
        of the seeds with a K.

    Examples
    --------
    >>> why = work_equation_why({"half_area_at": 0.6, "half_work_at": 0.8},
    ...                         [{"half_area_at": 0.6, "half_work_at": 0.8}, {"half_area_at": 0.9, "half_work_at": 0.8}])
    >>> "earlier than the work equation's (60 % against 80 %" in why, "earlier in 1 of the 2 seeds" in why
    (True, True)
    """
    text = ("the paper contrasts the two: figure 9's curve \"differs from the curve generated using the work equation. "
            "During the first stages of fracturing the sample has undergone significant compression\", and then \"the "
            "curve begins to level out\"; so in the paper the area-based curve falls first and levels, the work-equation "
            "curve does not.")
    ha, hw = mine.get("half_area_at"), mine.get("half_work_at")
    if ha is None or hw is None:
        return text + " Here there is no K (e did not fall), so no comparison of the shapes."
    order = "earlier than" if ha < hw else "later than" if ha > hw else "at the same point as"
    text += (f" Here the area-based curve makes half its change {order} the work equation's ({_pct(ha)} against "
             f"{_pct(hw)} of the log-stress range)")
    pairs = [(r["half_area_at"], r["half_work_at"]) for r in runs
             if r and r.get("half_area_at") is not None and r.get("half_work_at") is not None]
    if len(pairs) > 1:
        text += f"; over the seeds it is earlier in {sum(a < b for a, b in pairs)} of the {len(pairs)} seeds"
        if len(runs) > len(pairs):
            text += f" with a K ({len(runs) - len(pairs)} without)"
    if min(ha, hw) >= 0.5:
        text += (". Both make half their change in the second half of the range: eq. 4 turns every fracture of the "
                 "sub-sample into a fall of e at once, and the fractures multiply as the stress rises; the area-based e "
                 "moves only when solid crosses the sub-sample's bounds (figure 9c)")
    return text + " (docs/paper.md, 'What figure 9 needs')."


def report(scene: Scene, opt: PaperOptions, s: Mapping[str, Any], docs: str | None = None) -> str:
    """The text of report.md: parameters, versions, timings, and each figure against the paper, with the reasons it differs.

    Each figure is embedded (its PNG, a link to its PDF) with its caption
    (``s["captions"]``); the docs pages it cites are links through *docs*
    (:func:`docs_folder`).

    Parameters
    ----------
    scene : triclast.scene.Scene
        The run's scene.
    opt : PaperOptions
        The run's options.
    s : mapping
        The run's summary (:func:`triclast.paper.reproduce`'s, summary.json), with its analysis.
    docs : str or None
        The docs folder relative to the run's folder; None: the pages are named, not linked.

    Returns
    -------
    str
        report.md's Markdown.

    Examples
    --------
    >>> import tempfile
    >>> from triclast.paper.run import reproduce
    >>> from triclast.runfolder import RunFolder
    >>> scene, opt = Scene(nx=4, ny=4, iterations=10, passes=12, seed=1, m=3, a=3), PaperOptions(fig4=False, figures=False)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with RunFolder(Path(d) / "paper", command="paper") as rf:
    ...         s = reproduce(scene, rf, opt, log=None)
    >>> text = report(scene, opt, s)
    >>> [line for line in text.splitlines() if line.startswith("## ")][:2]
    ['## Parameters', '## Where this run differs from the paper, in short']
    >>> "### Figure 9: (not drawn)" in text   # a run of data files only draws no figure
    True
    """
    f = s["final"]
    lo = s["loose"]
    an = s.get("analysis") or {}
    me = an.get("this") or {}
    sp = an.get("spread") or {}
    story = me.get("story")
    flow = me.get("flow")
    ish = s["implicit_shape"]
    seeds = an.get("seeds") or [scene.seed]
    many = len(seeds) > 1
    H, W = scene.H, scene.W
    ylo, yhi = (float(v) * H for v in scene.subsample)
    lines = [
        "# triclast paper reproduction",
        "",
        "Robertson & Bolton, statistical fracture of a granular aggregate with explicit voids, figures 1-11, "
        "reproduced by triclast under model contract version 1.  Lengths are in d0, the leg of an initial triangle "
        "(the side of an initial square, R1); stresses are σ/σ0; e = void area / solid area (R13).",
        "",
        "## Parameters",
        "",
        f"- sample: {scene.nx} x {scene.ny} solid array, pattern '{scene.pattern}' ({2 * scene.nx * scene.ny} triangles), "
        f"W = {W} d0, H = {H} d0",
        f"- seed {scene.seed}; PCG64 initial state {s['pcg64_initial']['state']}, increment {s['pcg64_initial']['inc']}; "
        f"{s['draws']} draws in all",
        f"- initialisation: {scene.iterations} iterations; sub-sample {scene.subsample[0]}-{scene.subsample[1]} of H "
        f"(y = {ylo:g}-{yhi:g} d0)",
        f"- fracture: m = {scene.m:g}, a = {scene.a:g}, s0 = {scene.s0:g}, eps = {scene.eps}; stop {stop_rules(scene)}"
        + ("" if scene.stress is None else f"; stress rule {scene.stress_rule}"
           + (f" (unit weight {scene.unit_weight:g})" if scene.unit_weight else "")),
        f"- implicit model: K = {opt.K:g}, e0 = {opt.e0:g}",
        f"- geometry: {describe_kernel(s.get('kernel'))}",
    ]
    if many:
        lines.append(f"- seeds: {seeds[0]} (this folder, drawn as a line) and {len(seeds) - 1} more ({seeds[1]}-{seeds[-1]}, "
                     "in seeds/tasks/); bands and the spread below are over all of them")
    lines += [
        f"- versions: {versions_line()}",
        "- run time: " + ", ".join(f"{k} {v:.1f} s" for k, v in s["seconds"].items()),
        "",
        "The paper gives neither m nor a (the model contract, docs/model.md, R18a): docs/calibration.md measures which "
        "(m, a) match its triangle count and which give its curve shape.",
        "",
    ]
    # --------------------------------------------------------- in short
    short = []
    k1193 = 1193 - scene.iterations
    if me.get("iteration_state_triangles") is not None:
        short.append(f"Figure 8: the paper's 2083 triangles 'after 1193 iterations'; here {f['triangles']} triangles after "
                     f"{f['passes']} passes (stopped by the {f['stopped_by']} rule) and {me['iteration_state_triangles']} after "
                     f"{scene.iterations} + {k1193} = 1193 iterations (passes counted on from the initialisation).")
    if story and flow:
        fy = ((me.get("from_yield") or {}).get(MAIN) or {}).get("fixed") or {}
        short.append("Figure 9: not the paper's \"significant compression\" in \"the first stages of fracturing\" followed by "
                     f"a levelling out. e stays at e0 = {story['e0']:.4f} for the first {100 * story['flat_until']:.0f} % of the "
                     f"log-stress range, then moves between {story['e_min']:.4f} and {story['e_max']:.4f}; net change "
                     f"{-story['net']:+.4f}; early share {_g(story['early'], '.2f')} from the first fracture, "
                     f"{_g(fy.get('early'), '.2f')} from yield ({MAIN} of the triangles broken). The sub-sample's e changes only by "
                     f"solid area crossing its bounds: {flow['in_top']:.3f} d0² in at the top, {flow['out_bottom']:.3f} d0² out at "
                     f"the bottom, against {flow['solid_start']:.2f} d0² of solid in it.")
    fn = (f.get("fractal") or {}).get("number")
    if fn:
        fm = (f.get("fractal") or {}).get("mass")
        short.append(f"Figure 10: by number {fit_text(fn)}" + (f"; by area {fit_text(fm)}" if fm else "")
                     + ". The paper gives no D.")
    short.append("Figure 6: the paper's caption says 'explicit voids', its text the implicit model; the implicit model is drawn.")
    lines += ["## Where this run differs from the paper, in short", ""] + [f"- {x}" for x in short] + [""]
    lines += ["## Figures: what the paper says, what this run shows, why they differ", ""]

    captions = s.get("captions") or {}

    embedded: dict[str, int] = {}  # figure -> the end of its block in lines

    def embed(key: str) -> list[str]:
        """Figure *key*'s picture, its caption and its vector files (nothing for a figure not drawn)."""
        png = s["figures"].get(key)
        if not png:
            return []
        cap = captions.get(key, "")
        stem = Path(png).stem
        files = f"[PDF]({stem}.pdf)" + (f", [SVG]({stem}.svg)" if opt.svg else "")
        return [f"![Fig. {key}. {_alt(cap)}]({png})", "", f"*Fig. {key}.* {cap} ({files})", ""]

    def item(n: int | str, shows: str, why: str | None = None) -> None:
        key = str(n)
        png = s["figures"].get(key)
        lines.extend([f"### Figure {n}: {_title(png) if png else '(not drawn)'}", ""] + embed(key))
        if n in PAPER:
            lines.append(f"- Paper: {PAPER[n]}")
        lines.append(f"- This run: {shows}")
        if why:
            lines.append(f"- Why: {why}")
        lines.append("")
        embedded[key] = len(lines)

    item(1, f"the solid array of {2 * scene.nx * scene.ny} triangles, no voids (void ratio 0).")
    item(2, f"after {scene.iterations} iterations the sample holds {lo['triangles']} triangles; the sub-sample void ratio is "
            f"{lo['float']:.4f} (exactly {lo['subsample_void_ratio']}), porosity {lo['float'] / (1 + lo['float']):.3f}"
            + (f" (over the seeds: e0 {_sp(sp.get('e0'))})" if many else "") + ". "
            "The voids are whole half-squares: gen-0 triangles can only fall by whole units here, so the loose sample keeps the grid. "
            "The paper gives no number to compare.")
    item(3, "the three directions D, L, R of the kinematic rule.")
    if s["fig4"]:
        per = s["fig4"]["subsample_porosity_by_period"]
        item(4, f"{opt.fig4_iterations} iterations in {s['fig4']['seconds']:.1f} s. Mean sub-sample porosity per "
                f"{opt.fig4_period}-iteration period: " + ", ".join(f"{p:.3f}" for p in per) +
                (f". The spread between periods is {max(per) - min(per):.3f}: "
                 + ("a stable level, as the paper says." if max(per) - min(per) < 0.05
                 else "not as stable as the paper describes.") if per else "")
                + (" The band is the spread over the seeds of each seed's mean profile." if many else ""))
    else:
        item(4, "not run in this reproduction (switched off with --no-fig4).")
    item(5, "the survival function for m = 1, 3, 5, 10; all curves pass 37 % at σ = σ0, larger m is steeper.")
    item(6, f"the implicit model after {s['implicit']['passes']} passes holds {s['implicit']['triangles']} triangles in place, "
            "fragments of many generations nested inside the original squares.",
         "the paper's caption reads 'Fractal geometry for explicit voids', but its text introduces the figure as McDowell, "
         "Bolton & Robertson's model, which 'did not explicitly represent voids'; the text is followed here.")
    imp = me.get("implicit")
    if ish:
        item(7, f"e falls from {ish['e_start']:.3f} to {ish['e_end']:.3f} over {ish['decades']:.2f} decades of stress "
                f"(first third of the log-stress range: {ish['drop_first_third']:.3f}, last third: {ish['drop_last_third']:.3f}"
                + (f"; share of the fall in the first half, early = {_g(imp['early'], '.2f')}" if imp else "") + "). "
                "The work equation's curve depends on K and e0, which the paper does not give; ours are chosen for a visible curve.",
             "the paper's figure 7 cannot be compared point by point (no K, e0, m or a); its form is: "
             "$de = (K/\\sigma) \\sum_r B_r d_r$ grows "
             "with the breakage, which grows with the stress, so the curve steepens on log σ.")
    else:
        item(7, "too few stress levels for a curve.")
    w = me.get("work")
    if w and story:
        if w["K"] is None:
            shows7b = (f"equation 4's form, de/(1+e) = -(K/σ) Σ B_r d_r, on the {w['fractures_subsample']} fractures of the "
                       f"sub-sample's own triangles (of {w['fractures_all']} in the sample): no K > 0 gives the area-based "
                       f"change, since e from areas did not fall (e0 {story['e0']:.4f} -> {story['e_end']:.4f}).")
        else:
            shows7b = (f"equation 4's form, de/(1+e) = -(K/σ) Σ B_r d_r, integrated level by level over the "
                       f"{w['fractures_subsample']} fractures of the sub-sample's own triangles (of {w['fractures_all']} in the "
                       f"sample), with K = {w['K']:.3g} fitted so that its total change equals the area-based one "
                       f"({-story['net']:+.4f}). Both start at e0 and end at the same e; they differ in when they fall: "
                       f"half of the change is made at {_pct(w.get('half_work_at'))} of the log-stress range by the work "
                       f"equation and at {_pct(w.get('half_area_at'))} by the areas; the early share (first half of the "
                       f"range) is {_g(w.get('early_work'), '.2f')} against {_g(w.get('early_area'), '.2f')}, from yield "
                       f"({MAIN} rule) {_g(w.get('early_work_yield'), '.2f')} against {_g(w.get('early_area_yield'), '.2f')}")
            if many:
                shows7b += (f". Over the seeds: K {_sp(sp.get('K_work'), '.3g')}; half of the change at "
                            f"{_sp(sp.get('half_work_at'), '.2f')} (work equation) and {_sp(sp.get('half_area_at'), '.2f')} (areas) "
                            "of the log-stress range")
            shows7b += "."
        item("7b", shows7b, work_equation_why(w, [r.get("work") for r in an.get("runs") or ()]))
    item(8, f"{f['triangles']} triangles after {f['passes']} passes ({f['levels']} stress levels, "
            f"final stress σ/σ0 = {fmt_g(f['stress'], '.4g')}), "
            f"stopped by the {f['stopped_by']} rule; generations {f['generations'][0]}-{f['generations'][-1]}"
            + (f"; after {scene.iterations} + {k1193} = 1193 iterations (the 'initialisation + passes' reading, panel a) "
               f"{me['iteration_state_triangles']} triangles" if me.get("iteration_state_triangles") is not None else
               f"; the run ended before pass {k1193} (1193 iterations counted on from the initialisation)")
            + (f". Over the seeds: {_sp(sp.get('triangles'), '.0f')} triangles at the stop, "
               f"{_sp(sp.get('iteration_state_triangles'), '.0f')} after 1193 iterations" if many else "") + ".",
         "the paper does not define its 'iterations'; docs/calibration.md reads them as the compression's passes (or "
         "levels) counted on from the 1000 initialisation iterations, which leaves 193 for the compression: m = a = 3 "
         "takes 230 passes (+19 %) or 185 levels (-4 %), medians of 6 seeds. The stop at 2083 triangles is the paper's "
         "caption, \"Sample containing 2083 triangles.\"")
    if story:
        why9 = ""
        if flow:
            why9 = (f"splitting conserves area (R4) and nothing is removed during a compression, so the solid area of the "
                    f"sub-sample [{ylo:g}, {yhi:g}] d0 changes only when material crosses y = {yhi:g} d0 (in) or y = {ylo:g} d0 (out). "
                    f"The first {flow['fractures_before_flow']} fractures (to pass {flow['first_flow_pass']}, σ/σ0 = "
                    f"{_g(flow['first_flow_stress'], '.3g')}, {100 * (flow['first_flow_at'] or 0):.0f} % of the log-stress range) "
                    f"moved no solid across either bound: e did not move. "
                    f"Over the run {flow['in_top']:.3f} d0² came in at the top "
                    f"({flow['in_top_fragments']:.3f} as fragments, {flow['in_top_whole']:.3f} as whole triangles) and "
                    f"{flow['out_bottom']:.3f} d0² left at the bottom ({flow['out_bottom_fragments']:.3f} fragments, "
                    f"{flow['out_bottom_whole']:.3f} whole), in {flow['passes_with_flow']} of {flow['passes']} passes: a net "
                    f"{flow['net']:+.3f} d0² on {flow['solid_start']:.2f} d0² of solid in {flow['region']:.0f} d0², i.e. "
                    f"Δe ≈ -{_g(flow['de_per_area'], '.4f')} per d0² gained, {flow['net_first_half']:+.3f} d0² of it in the first "
                    "half of the log-stress range. The paper's account (\"During the first stages of fracturing the sample has "
                    "undergone significant compression\") needs solid to migrate into the sub-sample early; here it comes with "
                    "the avalanche of fractures near the end. 'What figure 9 needs' in docs/paper.md measures each candidate "
                    "cause (the stress axis's origin, the reading of e, sample size, looseness, m below 1, the stop rule).")
        fy = (me.get("from_yield") or {}).get(MAIN) or {}
        fix_y = fy.get("fixed") or {}
        ytxt = ""
        if fy:
            ys = me.get("yields") or {}
            ytxt = (" From yield (the stated rule: the stress at which the fractures so far reach a share of the "
                    f"{me['loose_triangles']} initial triangles): σ_y/σ_first = "
                    + ", ".join(f"{(ys[k]['stress'] / story['stress_first']):.3g} ({k})" if ys.get(k) else f"never ({k})"
                                for k in ("1%", "5%", "25%"))
                    + f"; from σ_y ({MAIN}) the curve spans {_g(fix_y.get('decades'), '.2f')} decades, e falls by "
                    f"{_g(fix_y.get('fall'), '.4f')} ({_g(fix_y.get('fall_per_decade'), '.4f')} a decade), early share "
                    + ", ".join(f"{_g(((me['from_yield'].get(k) or {}).get('fixed') or {}).get('early'), '.2f')} ({k})"
                                for k in ("1%", "5%", "25%"))
                    + f" against {_g(story['early'], '.2f')} from the first fracture (figure 9c).")
        item(9, f"e = {story['e0']:.4f} before the first pass; it stays exactly there for {story['flat_levels']} of "
                f"{me['levels']} levels ({100 * story['flat_until']:.0f} % of the {story['decades']:.2f} decades of stress from the "
                f"first fracture), reaches {story['e_max']:.4f} at {100 * story['e_max_at']:.0f} % and {story['e_min']:.4f} at "
                f"{100 * story['e_min_at']:.0f} %, and ends at {story['e_end']:.4f}: a net change of {-story['net']:+.4f}, fall "
                f"over the first half of the log-stress range {story['fall1']:.4f}, over the second {story['fall2']:.4f} (early "
                f"share {_g(story['early'], '.2f')}). The whole excursion is {story['range']:.4f}, "
                + (f"{100 * story['range'] / story['e0']:.1f} % of e0" if story['e0'] else "with e0 = 0 (a sample without voids)")
                + ": panel (a) shows e, panel (b) magnifies the change."
                + ytxt
                + (f" Over the {len(seeds)} seeds: net change of e {_sp(sp.get('net'), '.4f')} (as a fall), early share from the "
                   f"first fracture {_sp(sp.get('early'), '.2f')}, from yield ({MAIN}) {_sp(sp.get('early_y5'), '.2f')}; flat for "
                   f"the first {_sp(sp.get('flat_until'), '.2f')} of the log-stress range. The band stops where fewer than half "
                   "the seeds remain, and is dashed where some have stopped."
                   if many else ""),
             why9)
        rd = me.get("readings") or {}
        st9 = me.get("settlement")
        if rd.get("moving") and st9:
            item("9b", f"the whole sample settles: the solid's centroid falls by {st9['centroid_drop']:.4f} d0 "
                       f"({st9['centroid_start']:.4f} -> {st9['centroid_end']:.4f}, first moving at pass "
                       f"{st9['centroid_first_drop_pass']}), the surface (the mean over x of the highest solid) by "
                       f"{st9['surface_drop']:.4f} d0 ({st9['surface_start']:.4f} -> {st9['surface_end']:.4f}), while the highest "
                       f"point moves by {st9['top_drop']:.4g} d0 ({st9['top_start']:.4g} -> {st9['top_end']:.4g}). Below the "
                       f"surface the void ratio falls by {_g(st9['whole_fall'], '.4f')} ({_g(st9['whole_start'], '.4f')} -> "
                       f"{_g(st9['whole_end'], '.4f')}; early share {_g(rd['whole']['early'], '.2f')}, from yield "
                       f"{_g(((me['from_yield'].get(MAIN) or {}).get('whole') or {}).get('early'), '.2f')}); the window at "
                       f"{float(scene.subsample[0]) * 100:g}-{float(scene.subsample[1]) * 100:g} % of the surface height by "
                       f"{_g(rd['moving']['fall'], '.4f')}; the share of the centroid's fall in the first half of the log-stress "
                       f"range {_g(st9['early_centroid'], '.2f')}, from yield {_g(st9['early_centroid_yield'], '.2f')}"
                       + (f". Over the {len(seeds)} seeds: centroid drop {_sp(sp.get('centroid_drop'), '.4f')} d0, surface drop "
                          f"{_sp(sp.get('surface_drop'), '.4f')} d0, fall of e below the surface {_sp(sp.get('fall_whole'), '.4f')}"
                          if many else "") + ".",
                 "the earlier 'whole sample' reading took the sample's highest point as its top; one triangle can hold that "
                 f"up (here it moved by {st9['top_drop']:.4g} d0), so that reading could not see the settlement. The surface "
                 "height moves with the whole surface: one half-square resting on a flat top raises it by 0.5/W d0 "
                 "(tests/test_r13_settlement.py).")
        fyc = me.get("from_yield") or {}
        if fyc.get(MAIN):
            item("9c", f"from yield ({MAIN} rule: σ_y = {fyc[MAIN]['stress']:.4g}, pass {fyc[MAIN]['pass']}, "
                       f"{fyc[MAIN]['fractures']} fractures) the sub-sample's e falls by {_g(fyc[MAIN]['fixed']['fall'], '.4f')} "
                       f"over {_g(fyc[MAIN]['fixed']['decades'], '.2f')} decades, early share "
                       f"{_g(fyc[MAIN]['fixed']['early'], '.2f')}; the whole sample below its surface by "
                       f"{_g((fyc[MAIN].get('whole') or {}).get('fall'), '.4f')}, early share "
                       f"{_g((fyc[MAIN].get('whole') or {}).get('early'), '.2f')}"
                       + (f". Over the {len(seeds)} seeds: early share {_sp(sp.get('early_y5'), '.2f')} (sub-sample), "
                          f"{_sp(sp.get('early_whole_y'), '.2f')} (whole sample); fall per decade "
                          f"{_sp(sp.get('fall_per_decade_y'), '.4f')}" if many else "") + ".",
                 "the early share measured from the first fracture depends on where the stress axis starts: the first "
                 "fracture is the weakest grain's; a yield rule moves the origin to where breakage is under way. The paper "
                 "gives no axis values for figure 9, so its origin is not known.")
    else:
        item(9, "too few stress levels for a curve.")
    fits = f.get("fractal") or {}
    fn, fm = fits.get("number"), fits.get("mass")
    fr = me.get("fractal") or {}
    if fn:
        txt = (f"sizes from generation {f['generations'][0]} to {f['generations'][-1]} "
               f"(legs 1 to {2 ** (-f['generations'][-1] / 2):.3g} d0). The fit rule (docs/paper.md): from the largest size "
               "but one (the largest are the unbroken originals) to the most numerous size (finer sizes are fewer: still being "
               "produced); a power law needs a decade of sizes or more, R² >= 0.99 and 0 < D < 2 (a grading of a plane), "
               f"else it is no power law and has no D. Number form $N(\\geq d) \\propto d^{{-D}}$: {fit_text(fn)}")
        if fm:
            txt += f"; mass form (area per size class) $A_d/A \\propto d^{{\\,2-D}}$: {fit_text(fm)}"
        if fr.get("implicit_number"):
            inum, imas = fr["implicit_number"], fr.get("implicit_mass")
            txt += (f". The implicit model's fragments (figure 6): by number {fit_text(inum)}"
                    + (f", by area {fit_text(imas)}" if imas else ""))
        dv = me.get("fractal_vs_stress")
        if dv:
            txt += (f". Against stress (figure 10c): {dv['levels_power_law']} of {dv['levels_with_fit']} levels with a fit "
                    "are a power law" + (f", D from {dv['D_first']:.2f} to {dv['D_last']:.2f}" if dv["D_first"] is not None else ""))
        boot = an.get("fractal_bootstrap")
        if many and boot:
            txt += (f". Over the {boot['seeds']} seeds pooled: by number " + boot_text(boot["number"])
                    + "; by area " + boot_text(boot["mass"]))
        item(10, txt + ".",
             "the paper gives no D: it says only that in the hardening, crushing aggregate 'particle size distributions can "
             "display some fractal properties' and that 'work is in hand relating the kinematics of broken fragments to "
             "earlier observations of fractals'. A fractal grading is a straight line on log-log axes over a decade or more "
             "(Turcotte 1986, Sammis et al. 1987). Here the local slope of $N(\\geq d)$"
             + (f" runs from {fr['slopes'][0]:.2f} at the coarse end to {fr['slopes'][-1]:.2f} at the fine end"
                if fr.get("slopes") else " is not constant")
             + ": each generation comes from the one before, so the finest sizes are still being produced and the grading "
             "is a front moving towards small sizes; within 2083 triangles its regular part spans less than a decade.")
    else:
        item(10, "too few sizes for a fractal fit.")
    sl = me.get("slices") or {}
    width = W / scene.slices
    wider = sl.get("cv_1d0") is not None and sl.get("cv") is not None and sl["cv_1d0"] < sl["cv"]
    item(11, f"over the sub-sample's height (R13) the {scene.slices} slice porosities range from {s['slices']['min']:.3f} to "
             f"{s['slices']['max']:.3f} (coefficient of variation {_g(sl.get('cv'), '.2f')}); through the entire sample space "
             f"[0, {H}] d0 from {s['slices']['full_min']:.3f} to {s['slices']['full_max']:.3f} (CV {_g(sl.get('full_cv'), '.2f')}); "
             f"{sl.get('n_1d0')} slices of 1 d0 over the sub-sample's height: {_g(sl.get('min_1d0'))} to {_g(sl.get('max_1d0'))} "
             f"(CV {_g(sl.get('cv_1d0'), '.2f')})"
             + (f". Over the {len(seeds)} seeds: CV {_sp(sp.get('slices_cv'), '.2f')} ({scene.slices} slices), "
                f"{_sp(sp.get('slices_1d0_cv'), '.2f')} (slices of 1 d0), {_sp(sp.get('slices_full_cv'), '.2f')} (whole height)"
                if many else "") + ".",
         f"a slice is {width:g} d0 wide, narrower than an unbroken triangle (leg 1 d0), so whole triangles and the half-square "
         "voids between them can make single slices very full or very empty. Tested with slices of 1 d0: "
         + ("the coefficient of variation is lower, as that explanation predicts" if wider else
            "the coefficient of variation is not lower, so the slice width does not explain the scatter")
         + (f" ({_sp(sp.get('slices_1d0_cv'), '.2f')} against {_sp(sp.get('slices_cv'), '.2f')} over the seeds)" if many else "")
         + ". The paper's 'reasonably consistent' gives no number to compare.")
    item("11b", "the porosity of the 20 layers by height after the compression beside the loose sample's "
                "(layers_final.csv, layers.csv): where the compression moved the voids.")
    # a figure drawn with no statement of its own (9b beside 9, 10b beside 10, ...) goes under its paper figure's
    for key in reversed(list(s["figures"])):
        parent = key.rstrip("abcdefghijklmnopqrstuvwxyz")
        if key not in embedded and parent in embedded:
            at = embedded[parent]
            lines[at:at] = embed(key)
    if many:
        lines += ["## Spread over the seeds", "",
                  f"Median and 5-95 % over the seeds ({seeds[0]}-{seeds[-1]}, {len(seeds)} in all; seed {scene.seed} is this "
                  "folder's run); n is the number of seeds a measure exists for (a D only where a seed's grading is a power "
                  "law, a yield only where a run gets there).", "",
                  "| measure | median | 5 % | 95 % | n |", "|---|---|---|---|---|"]
        names = {"e0": "loose sample's e0", "e_end": "final e", "net": "net fall of e",
                 "early": "early share of the fall, from the first fracture",
                 **{f"early_y{k[:-1]}": f"early share from yield ({k} rule)" for k in ("1%", "5%", "25%")},
                 **{f"stress_ratio_y{k[:-1]}": f"σ_y / σ at the first fracture ({k} rule)" for k in ("1%", "5%", "25%")},
                 "fall_y": f"fall of e from yield ({MAIN})", "fall_per_decade_y": f"fall of e per decade from yield ({MAIN})",
                 "decades": "decades of stress from the first fracture", "decades_y": f"decades of stress from yield ({MAIN})",
                 "flat_until": "share of log stress with e flat", "in_top": "solid in at the top (d0²)",
                 "out_bottom": "solid out at the bottom (d0²)",
                 "fall_moving": "fall of e, window at 10-60 % of the surface height",
                 "fall_whole": "fall of e, whole sample below its surface", "early_whole": "early share, whole sample below its surface",
                 "early_whole_y": f"early share from yield ({MAIN}), whole sample below its surface",
                 "centroid_drop": "fall of the solid's centroid (d0)", "surface_drop": "fall of the surface (d0)",
                 "top_drop": "fall of the highest point (d0)",
                 "triangles": "triangles at the stop", "passes": "passes", "levels": "levels",
                 "iteration_state_triangles": "triangles after 1000 + 193 iterations",
                 "D_number": "D (number form), power-law seeds only", "decades_number": "decades of sizes in the fit range",
                 "D_mass": "D (mass form), power-law seeds only", "D_implicit": "D of the implicit model",
                 "K_work": "K fitted (eq. 4 on the sub-sample's fractures)",
                 "half_work_at": "half the change made at (share of log stress): work equation",
                 "half_area_at": "half the change made at (share of log stress): areas",
                 "implicit_fall": "fall of e, implicit model", "slices_cv": f"CV of slice porosity ({scene.slices} slices)",
                 "slices_1d0_cv": "CV of slice porosity (slices of 1 d0)", "slices_full_cv": "CV of slice porosity (whole height)"}
        for k, name in names.items():
            v = sp.get(k)
            if v:
                lines.append(f"| {name} | {v['median']:.4g} | {v['p5']:.4g} | {v['p95']:.4g} | {v['n']} |")
        lines.append("")
    lines += [
        "## Exactness",
        "",
        f"The final state uses {f['bits_needed']} fractional bits (scale 2^-{f['scale_bits']}); every coordinate "
        + ("is still exactly a float64." if f["float64_exact"]
           else "is NOT representable in float64 any more: triclast carried on exactly.")
        + f" Canonical hash (R20): `{f['sha256']}`.",
        "",
        f"Coordination numbers computed: {f['coordination_computed']}, reused because nothing near a triangle changed: "
        f"{f['coordination_saved']}.",
        "",
    ]
    return link_docs("\n".join(lines), docs)
