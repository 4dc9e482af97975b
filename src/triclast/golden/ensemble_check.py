"""Checking a candidate engine statistically: many runs of each against many of the reference.

Where a candidate cannot agree draw for draw (another random stream, float
geometry), its runs are compared with the reference's as distributions:
scalar quantities of each run's curves (void ratio and triangle count at
fixed stresses, the grading), a two-sample Kolmogorov-Smirnov test each.

Two ensembles are compared only when they are runs of one scene (their
scene.json, or a golden set's golden.json, seeds aside), and only when the
test can see anything at all: a Kolmogorov-Smirnov test of n against m runs
can give no p-value below its value at the largest distance, D = 1, so a
few runs at a strict level can never fail.  :func:`power` says what the
run counts allow; ``triclast check --ensemble`` refuses a comparison that
cannot detect any difference instead of reporting "no quantity differs".
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any, NotRequired, TypedDict, cast

from triclast.errors import SceneError, StateFormatError
from triclast.golden.format import Curves
from triclast.io import read_json

__all__ = ["ensemble_quantities", "ensemble_compare", "ensemble_text", "check_alpha", "power", "Quantity", "Power",
           "EnsembleResult"]


def _example_runs(e0: int, n: int = 10) -> list[Curves]:
    """The examples' ensemble: *n* runs' curves whose void ratios after initialisation are e0/100, (e0 + 1)/100, ..."""
    return [{"initialisation": [{"iteration": 0, "triangles": 9, "void_ratio": f"{k}/100"}], "grading": {"0": 9}}
            for k in range(e0, e0 + n)]


class Quantity(TypedDict, total=False):
    """One quantity's test in :func:`ensemble_compare`: the samples' sizes and means, KS D and p, Holm's p.

    Attributes
    ----------
    name : str
        The quantity (:func:`ensemble_quantities`).
    n_ref, n_cand : int
        The reference's and the candidate's runs that give it.
    mean_ref, mean_cand : float
        Its mean over each.
    ks : float
        The two-sample Kolmogorov-Smirnov distance D.
    p : float
        The test's p-value.
    p_holm : float
        The p-value Holm-corrected over all the quantities.
    differs : bool
        Whether ``p_holm`` is below the level alpha.

    Examples
    --------
    >>> q: Quantity = ensemble_compare(_example_runs(40), _example_runs(60))["quantities"][1]
    >>> q["name"], q["n_ref"], q["mean_ref"], q["ks"], q["differs"]
    ('initial_void_ratio', 10, 0.445, 1.0, True)
    """

    name: str
    n_ref: int
    n_cand: int
    mean_ref: float
    mean_cand: float
    ks: float
    p: float
    p_holm: float
    differs: bool


class Power(TypedDict):
    """What the run counts allow (:func:`power`): the smallest p-value, whether any difference can be detected, and more.

    Attributes
    ----------
    p_min : float
        The smallest p-value the test can give (at KS distance D = 1).
    detectable : bool
        Whether any quantity can be found to differ (Holm's first step:
        ``p_min`` times the quantities below alpha).
    d_min : float
        About the smallest KS distance that can be detected (the asymptotic
        critical value, at most 1).
    runs_needed : int
        The runs each side at which any difference becomes detectable.
    note : str
        The same in words.

    Examples
    --------
    >>> p: Power = power(3, 3, 1, 0.01)
    >>> p["p_min"], p["detectable"], p["runs_needed"]
    (0.1, False, 5)
    """

    p_min: float
    detectable: bool
    d_min: float
    runs_needed: int
    note: str


class EnsembleResult(TypedDict):
    """What :func:`ensemble_compare` returns (``triclast check --ensemble`` writes it as ensemble.json).

    Attributes
    ----------
    alpha : float
        The family-wise level.
    test : str
        The test, in words.
    n_ref, n_cand : int
        The reference's and the candidate's runs.
    stresses : list of float
        The stresses (in the scene's units) at which the void ratio and the
        triangle count are compared.
    counts : list of int
        The triangle counts N at which the stress is compared.
    quantities : list of Quantity
        Every quantity's test.
    differ : list of str
        The names of the quantities that differ.
    power : Power, optional
        What the run counts allow (:func:`power`).
    scenes : str, optional
        The scene check's line, when the runs name their scenes.

    Examples
    --------
    >>> res: EnsembleResult = ensemble_compare(_example_runs(40), _example_runs(40))
    >>> res["n_ref"], res["n_cand"], res["differ"], [q["name"] for q in res["quantities"]]
    (10, 10, [], ['grading_0', 'initial_void_ratio'])
    """

    alpha: float
    test: str
    n_ref: int
    n_cand: int
    stresses: list[float]
    counts: list[int]
    quantities: list[Quantity]
    differ: list[str]
    power: NotRequired[Power]
    scenes: NotRequired[str]


def check_alpha(alpha: object, what: str = "alpha") -> float:
    """*alpha* as a float in the open interval (0, 1); SceneError naming *what* otherwise.

    At 0 no test can fail, at 1 every one does: neither is a significance level.

    Parameters
    ----------
    alpha : object
        The level as given (a number or its string).
    what : str
        Its name, for the error message (an option's name).

    Returns
    -------
    float
        The level.

    Raises
    ------
    triclast.errors.SceneError
        *alpha* is no number or not strictly between 0 and 1.

    Examples
    --------
    >>> check_alpha("0.05")
    0.05
    >>> check_alpha(0)
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: alpha must be a significance level strictly between 0 and 1 (0.01 is usual), got 0
    """
    if isinstance(alpha, bool) or not isinstance(alpha, (int, float, str)):
        raise SceneError(f"{what} must be a number strictly between 0 and 1, got {type(alpha).__name__}")
    try:
        v = float(alpha)
    except ValueError:
        raise SceneError(f"{what} must be a number, got {alpha!r}") from None
    if not 0 < v < 1:
        raise SceneError(f"{what} must be a significance level strictly between 0 and 1 (0.01 is usual), got {alpha}")
    return v


def _p_min(n: int, m: int) -> float:
    # the two-sided exact KS p-value at D = 1: of the C(n + m, n) orders of the pooled runs, two put one sample wholly below the other
    return min(1.0, 2 / math.comb(n + m, n))


def power(n_ref: int, n_cand: int, quantities: int, alpha: float) -> Power:
    """What a Kolmogorov-Smirnov test of *n_ref* against *n_cand* runs can detect, Holm-corrected over *quantities* at *alpha*.

    ``p_min`` is the smallest p-value the test can give (at KS distance
    D = 1); unless ``p_min * quantities < alpha`` (Holm's first step) no
    quantity can ever be found to differ (``detectable`` False).
    ``d_min`` is about the smallest KS distance that can be detected
    (the asymptotic critical value, at most 1), and ``runs_needed`` the
    number of runs each side at which any difference at all becomes
    detectable.

    Parameters
    ----------
    n_ref, n_cand : int
        The reference's and the candidate's runs.
    quantities : int
        The quantities tested (Holm's correction over them).
    alpha : float
        The family-wise level.

    Returns
    -------
    Power
        ``p_min``, ``detectable``, ``d_min``, ``runs_needed`` and a ``note`` saying it in words.

    Examples
    --------
    >>> power(3, 5, 10, 0.01)["detectable"], power(20, 20, 10, 0.01)["detectable"]
    (False, True)
    """
    k = max(1, quantities)
    p_min = _p_min(n_ref, n_cand)
    level = alpha / k
    d_min = 1.0 if min(n_ref, n_cand) < 1 else min(1.0, math.sqrt(-math.log(level / 2) / 2)
                                                    * math.sqrt((n_ref + n_cand) / (n_ref * n_cand)))
    need = 2
    while _p_min(need, need) * k >= alpha and need < 10**4:
        need += 1
    detectable = p_min * k < alpha
    if not detectable:
        note = (f"with {n_ref} reference and {n_cand} candidate runs no difference can be detected at alpha {alpha:g} over "
                f"{k} quantities (the smallest p-value a KS test of these counts gives is {p_min:.3g}); give at least "
                f"{need} runs each")
    else:
        note = (f"with {n_ref} reference and {n_cand} candidate runs only a KS distance above about {d_min:.2f} can be detected"
                + (" (the ensembles differ in size: the smaller one bounds the power)" if n_ref != n_cand else "")
                + "; more runs detect smaller differences")
    return {"p_min": p_min, "detectable": detectable, "d_min": d_min, "runs_needed": need, "note": note}


def _float(v: float | str | None) -> float:
    # float() of a number of curves.json; null raises TypeError, as float(None) does
    if v is None:
        raise TypeError("float() argument must be a string or a real number, not 'NoneType'")
    return float(v)


def ensemble_quantities(curves: Curves, stresses: Sequence[float] | None = None,
                        counts: Sequence[int] | None = None) -> dict[str, float]:
    """Scalar quantities of one run's curves.json for the statistical check.

    ``first_stress`` (the stress of the first pass), ``initial_void_ratio``
    (after initialisation), ``void_ratio@s`` and ``triangles@s`` (at the
    last completed level with stress <= s, for each s of *stresses*; a run
    without such a level gives no value), ``stress@N`` (the stress of the
    first completed level with at least N triangles, for each N of
    *counts*) and ``grading_r`` (fraction of the final triangles of
    generation r).

    Parameters
    ----------
    curves : Curves
        One run's curves.json.
    stresses : sequence of float or None
        The stresses s of ``void_ratio@s`` and ``triangles@s``.
    counts : sequence of int or None
        The triangle counts N of ``stress@N``.

    Returns
    -------
    dict of str to float
        The quantities the run gives, by name.

    Examples
    --------
    >>> c = {"initialisation": [{"iteration": 0, "void_ratio": "1/2"}],
    ...      "passes": [{"pass": 1, "stress": 0.25}],
    ...      "compression": [{"level": 1, "pass": 1, "stress": 0.5, "void_ratio": "1/4", "triangles": 12},
    ...                      {"level": 2, "pass": 2, "stress": 1.0, "void_ratio": "1/8", "triangles": 20}],
    ...      "grading": {"0": 6, "1": 2}}
    >>> ensemble_quantities(c, stresses=[0.7], counts=[15])  # doctest: +NORMALIZE_WHITESPACE
    {'initial_void_ratio': 0.5, 'first_stress': 0.25, 'void_ratio@0.7': 0.25, 'triangles@0.7': 12.0,
     'stress@15': 1.0, 'grading_0': 0.75, 'grading_1': 0.25}
    """
    q: dict[str, float] = {}
    init = curves.get("initialisation") or []
    e0 = init[-1].get("void_ratio") if init else None
    if e0 is not None:
        q["initial_void_ratio"] = float(Fraction(e0))
    pts = curves.get("compression") or []
    passes = curves.get("passes") or []
    if passes:
        q["first_stress"] = _float(passes[0]["stress"])
    for s in stresses or ():
        sel = [p for p in pts if _float(p["stress"]) <= s]
        if sel:
            p = sel[-1]
            e = p.get("void_ratio")
            if e is not None:
                q[f"void_ratio@{s:.4g}"] = float(Fraction(e))
            q[f"triangles@{s:.4g}"] = float(p["triangles"])
    for n in counts or ():
        sel = [p for p in pts if p["triangles"] >= n]
        if sel:
            q[f"stress@{n}"] = _float(sel[0]["stress"])
    grading = curves.get("grading") or {}
    total = sum(grading.values())
    if total:
        for r, n in grading.items():
            q[f"grading_{r}"] = n / total
    return q


def _scene_of(run: Path) -> dict[str, Any] | None:
    """The scene a run folder (scene.json) or golden set (golden.json) was run with, seed aside; None when it names none."""
    d: object = None
    if (run / "scene.json").exists():
        d = read_json(run / "scene.json", "scene file")
    elif (run / "golden.json").exists():
        g = read_json(run / "golden.json", "golden manifest")
        d = g.get("scene") if isinstance(g, dict) else None
    if not isinstance(d, dict):
        return None
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in d.items()}
    if isinstance(out.get("run"), dict):
        out["run"].pop("seed", None)
    return out


def _read_runs(path: str | Path) -> tuple[list[Curves], list[dict[str, Any] | None]]:
    path = Path(path)
    if not path.is_dir():
        raise StateFormatError(f"{path}: no such ensemble folder")
    runs: list[Curves] = []
    scenes: list[dict[str, Any] | None] = []
    for sub in sorted(p for p in path.iterdir() if p.is_dir() and not p.is_symlink()):
        f = sub / "curves.json"
        if f.exists():
            runs.append(cast(Curves, read_json(f)))  # a run folder's curves.json, as triclast writes it
            scenes.append(_scene_of(sub))
    if len(runs) < 2:
        raise StateFormatError(f"{path}: an ensemble needs at least 2 run folders holding curves.json, found {len(runs)}")
    return runs, scenes


def _diff(a: Mapping[str, Any], b: Mapping[str, Any]) -> str:
    for sec in sorted(set(a) | set(b)):
        x, y = a.get(sec), b.get(sec)
        if isinstance(x, dict) and isinstance(y, dict):
            for k in sorted(set(x) | set(y)):
                if x.get(k) != y.get(k):
                    return f"{sec}.{k} {x.get(k)!r} against {y.get(k)!r}"
        elif x != y:
            return f"{sec} {x!r} against {y!r}"
    return "?"


def scene_check(reference: Sequence[Mapping[str, Any] | None], candidate: Sequence[Mapping[str, Any] | None],
                where: tuple[object, object] = ("reference", "candidate")) -> str:
    """SceneError when the runs are not all of one scene (seeds aside); else a line saying what was checked.

    Runs that name no scene (a candidate engine's curves.json alone) cannot
    be checked; the line says how many.

    Parameters
    ----------
    reference, candidate : sequence of mapping or None
        Each run's scene (its scene.json or golden.json's, seed aside); None for a run that names none.
    where : (object, object)
        The two ensembles' names (their folders), for the messages.

    Returns
    -------
    str
        What was checked, one line.

    Raises
    ------
    triclast.errors.SceneError
        Two runs are of different scenes; the message names the first key that differs.

    Examples
    --------
    >>> a = {"sample": {"nx": 4}, "run": {"iterations": 30}}
    >>> scene_check([a, a], [a, None])
    'scenes: the 3 runs that hold a scene.json are of one scene; 1 hold none (not checked)'
    >>> scene_check([a], [{"sample": {"nx": 5}, "run": {"iterations": 30}}])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: the runs are not all of one scene: reference and candidate differ in sample.nx 4 against 5; ...
    """
    known = [(where[0], s) for s in reference if s is not None] + [(where[1], s) for s in candidate if s is not None]
    for side, s in known[1:]:
        if s != known[0][1]:
            raise SceneError(f"the runs are not all of one scene: {known[0][0]} and {side} differ in {_diff(known[0][1], s)}; "
                             "an ensemble check compares runs of one scene (seeds aside)")
    unknown = len(reference) + len(candidate) - len(known)
    if not known:
        return "scenes not checked: no run holds a scene.json"
    if unknown:
        return f"scenes: the {len(known)} runs that hold a scene.json are of one scene; {unknown} hold none (not checked)"
    return f"scenes: all {len(known)} runs are of one scene (seeds aside)"


def ensemble_compare(reference: str | Path | list[Curves], candidate: str | Path | list[Curves], alpha: float = 0.01,
                     n_stresses: int = 4) -> EnsembleResult:
    """Two-sample Kolmogorov-Smirnov test of each quantity, Holm-corrected at *alpha*.

    Parameters
    ----------
    reference, candidate : path-like or list of dict
        Folders of run folders holding curves.json, or the curves themselves.
    alpha : float
        Family-wise error rate over all quantities (Holm-Bonferroni).
    n_stresses : int
        Stresses at which void ratio and triangle count are compared,
        geometrically spaced between the upper quartile of the reference
        runs' first stresses and the lower quartile of their last level
        stresses; and as many triangle counts N at which the stress is
        compared, evenly spaced between the median count after
        initialisation and the smallest final count.

    Returns
    -------
    EnsembleResult
        ``{"alpha", "test", "quantities": [{name, n_ref, n_cand, mean_ref,
        mean_cand, ks, p, p_holm, differs}], "differ": [names]}``, with
        the stresses and counts chosen, the :func:`power` of the run
        counts, and the scene check's line when the runs name their scenes.

    Raises
    ------
    triclast.errors.SceneError
        *alpha* is no level, the runs are of different scenes, or scipy is not installed.
    triclast.errors.StateFormatError
        A folder is missing or holds fewer than 2 runs with curves.json.

    Examples
    --------
    >>> res = ensemble_compare(_example_runs(40), _example_runs(60))
    >>> res["differ"], res["power"]["detectable"], res["stresses"]
    (['initial_void_ratio'], True, [])
    """
    alpha = check_alpha(alpha)
    try:
        from scipy import stats  # type: ignore[import-untyped]  # scipy ships no type hints (no scipy-stubs in the venv)
    except ImportError:
        raise SceneError("the statistical check needs scipy: pip install 'triclast[stats]' (or pip install scipy)") from None

    ref, ref_scenes = (reference, []) if isinstance(reference, list) else _read_runs(reference)
    cnd, cnd_scenes = (candidate, []) if isinstance(candidate, list) else _read_runs(candidate)
    scenes = scene_check(ref_scenes, cnd_scenes, (reference, candidate)) if ref_scenes or cnd_scenes else None
    import numpy as np

    firsts = [_float(r["passes"][0]["stress"]) for r in ref if r.get("passes")]
    lasts = [_float(r["compression"][-1]["stress"]) for r in ref if r.get("compression")]
    stresses: list[float] = []
    counts: list[int] = []
    if firsts and lasts:
        lo, hi = float(np.quantile(firsts, 0.75)), float(np.quantile(lasts, 0.25))
        if hi > lo:
            stresses = [lo * (hi / lo) ** (k / max(1, n_stresses - 1)) for k in range(n_stresses)]
    starts = [r["initialisation"][-1]["triangles"] for r in ref if r.get("initialisation")]
    ends = [r["compression"][-1]["triangles"] for r in ref if r.get("compression")]
    if starts and ends:
        lo, hi = int(np.median(starts)), min(ends)
        if hi > lo:
            counts = sorted({lo + round((hi - lo) * (k + 1) / n_stresses) for k in range(n_stresses)})
    qr = [ensemble_quantities(r, stresses, counts) for r in ref]
    qc = [ensemble_quantities(r, stresses, counts) for r in cnd]
    names = sorted({k for q in qr for k in q} & {k for q in qc for k in q})
    rows: list[Quantity] = []
    for name in names:
        a = [q[name] for q in qr if name in q]
        b = [q[name] for q in qc if name in q]
        if len(a) < 2 or len(b) < 2:
            continue
        res = stats.ks_2samp(a, b)
        rows.append({"name": name, "n_ref": len(a), "n_cand": len(b), "mean_ref": sum(a) / len(a), "mean_cand": sum(b) / len(b),
                     "ks": float(res.statistic), "p": float(res.pvalue)})
    # Holm: the k-th smallest p (0-based) is compared with alpha / (m - k), stopping at the first that passes
    m = len(rows)
    order = sorted(range(m), key=lambda i: rows[i]["p"])
    running = 0.0
    for k, i in enumerate(order):
        running = max(running, min(1.0, rows[i]["p"] * (m - k)))
        rows[i]["p_holm"] = running
        rows[i]["differs"] = running < alpha
    out: EnsembleResult = {
        "alpha": alpha, "test": "two-sample Kolmogorov-Smirnov per quantity, Holm-Bonferroni over quantities",
        "n_ref": len(ref), "n_cand": len(cnd), "stresses": stresses, "counts": counts, "quantities": rows,
        "differ": [r["name"] for r in rows if r["differs"]],
        "power": power(len(ref), len(cnd), m, alpha)}
    if scenes is not None:
        out["scenes"] = scenes
    return out


def ensemble_text(res: EnsembleResult) -> str:
    """The result of :func:`ensemble_compare` as the lines ``triclast check --ensemble`` prints.

    Parameters
    ----------
    res : EnsembleResult
        :func:`ensemble_compare`'s result.

    Returns
    -------
    str
        The test, a table of the quantities (means, KS D, p, Holm's p), the
        scene check, the power and the verdict, one a line.

    Examples
    --------
    >>> print(ensemble_text(ensemble_compare(_example_runs(40), _example_runs(60))).splitlines()[-1])
    DIFFER: initial_void_ratio
    """
    lines = [f"ensemble check: {res['test']} at alpha {res['alpha']:g}; {res['n_ref']} reference runs, {res['n_cand']} candidate runs"]
    lines.append(f"{'quantity':28s} {'mean ref':>12s} {'mean cand':>12s} {'KS D':>6s} {'p':>9s} {'p Holm':>9s}")
    for r in res["quantities"]:
        lines.append(f"{r['name']:28s} {r['mean_ref']:12.6g} {r['mean_cand']:12.6g} {r['ks']:6.3f} {r['p']:9.3g} {r['p_holm']:9.3g}"
                     + ("  DIFFERS" if r["differs"] else ""))
    if "scenes" in res:
        lines.append(res["scenes"])
    if "power" in res:
        lines.append(f"power: {res['power']['note']}")
    lines.append("DIFFER: " + ", ".join(res["differ"]) if res["differ"] else "no quantity differs")
    return "\n".join(lines)
