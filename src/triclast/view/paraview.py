"""ParaView and meshio files of a run: every state a run folder holds as one time series.

:func:`export` reads any run folder (``triclast paper``, ``triclast init``,
an ensemble's task, a golden set, or a folder of ``start.json``,
``snapshots/*.json`` and ``state.json``), and writes each state it holds as
a VTK XML file, ``.vtu`` (an unstructured grid of triangles, which
ParaView and meshio both read; the default) or ``.vtp`` (polydata), with
a ``.pvd`` time series over them.

Geometry: triangle cells, float64 coordinates (z = 0), counter-clockwise.
The seam (R3: a triangle's P lies in [0, W), so a leg may stick out past
x = 0 or x = W) is drawn as *seam* says: ``clip`` (the default) cuts every
triangle and its images to [0, W], so that the sample fills one period as
it looks; ``images`` writes each triangle and its images shifted by -W or
+W that reach into [0, W] (clip them in ParaView); ``none`` writes the
triangles as stored.  A clipped piece that is not a triangle is written as
triangles fanned from its first vertex; every piece keeps its triangle's
fields.

Cell fields, one value per triangle (each of its pieces repeats it):

=================  ==========================================================
``id``             the triangle's id
``generation``     r (R1); the leg is 2**(-r/2) d0
``constraint_D``   recorded constraints (R9) in D, L, R: a triangle id, -1 the
``constraint_L``   floor, -2 none recorded in that state
``constraint_R``
``coordination``   C of R15 (exact, the scene's eps) in that state
``stress``         the macroscopic stress σ/σ0 of the pass that made the state
                   (NaN before the first pass)
``load``           the triangle's load λ_T (R25, in d0: the load it carries
                   is σ λ_T) when the scene's stress rule computes one
                   (``load-paths``), NaN otherwise
``pass``           compression passes done
``iteration``      initialisation iterations done
``image``          k of the image drawn (shifted by k W: -1, 0 or 1)
``inexact``        1 where a vertex was rounded (``inexact="flag"`` only)
=================  ==========================================================

``pass``, ``iteration`` and ``stress`` are also the file's field data (one
value each).  The .pvd's time is the state's place in the run (0, 1, 2,
...), so that ParaView steps through them in order; its ``name`` is the
state's label.

Coordinates are written as float64 only when every one of them is exactly
a float64 (a dyadic rational with at most 53 significant bits and a
float64 exponent); otherwise :func:`export` refuses with PrecisionError
naming the triangle, unless ``inexact="flag"``, which rounds to nearest
and adds the cell field ``inexact``.  Written with VTK's own XML writers
(``pip install triclast[vtk]``).
"""

from __future__ import annotations

import fractions
import math
from collections.abc import Mapping
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal, NamedTuple, TypedDict
from xml.sax.saxutils import quoteattr

from triclast.errors import OutputError, PrecisionError, SceneError, StateFormatError
from triclast.state import State, Tri

__all__ = ["export", "states_of", "pieces", "write_state", "pvd_text", "series_folder", "PVD_MARKER", "NO_CONSTRAINT",
           "Inexact", "Seam", "SEAMS", "Format", "FORMATS", "Step", "RunStates", "VtkCounts", "VtkFile", "Export"]

#: what :func:`export` does with a coordinate float64 cannot hold: refuse (PrecisionError) or flag it
Inexact = Literal["refuse", "flag"]

#: the VTK XML file of each state: an unstructured grid (meshio and ParaView read it) or polydata
Format = Literal["vtu", "vtp"]
#: the formats :func:`export` writes, the default first
FORMATS: tuple[str, ...] = ("vtu", "vtp")

#: the constraint field's value where no constraint is recorded
NO_CONSTRAINT = -2


class Step(NamedTuple):
    """One state of a run, as :func:`states_of` lists them.

    Parameters
    ----------
    label : str
        The state's name: ``start``, ``loose``, ``i<n>``, ``p<n>``, ``pass_<n>``, ``iteration<n>``, ``final``.
    iteration : int
        Initialisation iterations done.
    passes : int
        Compression passes done.
    stress : float or None
        The macroscopic stress σ/σ0 of the last pass (None before the first).
    data : mapping
        The state file's dict.

    Examples
    --------
    >>> s = Step("p3", 10, 3, 1.25, {})
    >>> s.label, s.passes, s.stress
    ('p3', 3, 1.25)
    """

    #: the state's name: ``start``, ``loose``, ``i<n>``, ``p<n>``, ``pass_<n>``, ``iteration<n>``, ``final``
    label: str
    #: initialisation iterations done
    iteration: int
    #: compression passes done
    passes: int
    #: the macroscopic stress σ/σ0 of the last pass (None before the first)
    stress: float | None
    #: the state file's dict
    data: Mapping[str, Any]


class RunStates(NamedTuple):
    """What :func:`states_of` finds in a folder: its states in run order and what their fields need.

    Parameters
    ----------
    steps : list of Step
        The states, in run order.
    eps : fractions.Fraction
        The contact tolerance of R15 (the scene's).
    stress_rule : str
        The scene's stress rule (``fair-share`` or ``load-paths``).
    unit_weight : float
        Its self-weight.

    Examples
    --------
    >>> rs = RunStates([Step("final", 0, 0, None, {})], Fraction(1, 10**6), "fair-share", 0.0)
    >>> [s.label for s in rs.steps], rs.eps
    (['final'], Fraction(1, 1000000))
    """

    steps: list[Step]
    #: the contact tolerance of R15 (the scene's)
    eps: fractions.Fraction
    #: the scene's stress rule (``fair-share`` or ``load-paths``) and its self-weight
    stress_rule: str
    unit_weight: float


class VtkCounts(TypedDict):
    """What :func:`write_state` wrote: the triangles, the cells that draw them, and how many were rounded (a :class:`typing.TypedDict`).

    Attributes
    ----------
    triangles : int
        Triangles of the state.
    cells : int
        Triangle cells written (a clipped piece may take several).
    inexact : int
        Triangles with a vertex rounded to float64 (``inexact="flag"``).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from triclast.state import State
    >>> with tempfile.TemporaryDirectory() as d:
    ...     counts: VtkCounts = write_state(State.solid(2, 1), pathlib.Path(d) / "s.vtu", "solid", Fraction(1, 10**6))
    >>> counts
    {'triangles': 4, 'cells': 4, 'inexact': 0}
    """

    triangles: int
    cells: int
    inexact: int


class VtkFile(VtkCounts):
    """One file :func:`export` wrote: its state's label, its time in the .pvd and its path beside the .pvd (a :class:`typing.TypedDict`).

    Attributes
    ----------
    label : str
        The state's label (:class:`Step`).
    time : float
        Its time in the .pvd: its place in the run.
    file : str
        Its path, relative to the .pvd's folder.
    triangles, cells, inexact : int
        What :func:`write_state` wrote in it (:class:`VtkCounts`).

    Examples
    --------
    >>> f: VtkFile = {"label": "final", "time": 0.0, "file": "out_vtk/final.vtu", "triangles": 4, "cells": 4, "inexact": 0}
    >>> 'name="final"' in pvd_text([f], "<!-- files -->")
    True
    """

    label: str
    time: float
    file: str


class Export(TypedDict):
    """What :func:`export` returns: the .pvd file and every state's file, in run order (a :class:`typing.TypedDict`).

    Attributes
    ----------
    pvd : pathlib.Path
        The .pvd file.
    files : list of VtkFile
        Every state's file, in run order.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from triclast.io import save_state
    >>> from triclast.state import State
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_state(pathlib.Path(d, "state.json"), State.solid(2, 1))
    ...     res: Export = export(d, pathlib.Path(d, "out.pvd"))
    >>> res["pvd"].name, [f["file"] for f in res["files"]]
    ('out.pvd', ['out_vtk/final.vtu'])
    """

    pvd: Path
    files: list[VtkFile]


def _vtk() -> dict[str, Any]:
    try:
        from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
        from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIntArray, vtkPoints
        from vtkmodules.vtkCommonDataModel import VTK_TRIANGLE, vtkCellArray, vtkPolyData, vtkUnstructuredGrid
        from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter, vtkXMLUnstructuredGridWriter
    except ImportError:
        raise SceneError("triclast export vtk needs VTK's Python package: pip install 'triclast[vtk]' (or pip install vtk)") from None
    return dict(numpy_to_vtk=numpy_to_vtk, numpy_to_vtkIdTypeArray=numpy_to_vtkIdTypeArray, vtkPoints=vtkPoints,
                vtkCellArray=vtkCellArray, vtkPolyData=vtkPolyData, vtkUnstructuredGrid=vtkUnstructuredGrid,
                VTK_TRIANGLE=VTK_TRIANGLE, vtkXMLPolyDataWriter=vtkXMLPolyDataWriter,
                vtkXMLUnstructuredGridWriter=vtkXMLUnstructuredGridWriter, vtkDoubleArray=vtkDoubleArray,
                vtkIntArray=vtkIntArray)


# --------------------------------------------------------------- the seam
#: what the seam option does with a triangle that crosses x = 0 or x = W (R3: P in [0, W), Q or R may stick out)
Seam = Literal["clip", "images", "none"]
#: the seam options, the default first
SEAMS: tuple[str, ...] = ("clip", "images", "none")

Point = tuple[Fraction, Fraction]


def _clip(poly: list[Point], x: Fraction, keep_right: bool) -> list[Point]:
    """The part of a convex polygon on one side of the vertical line at *x* (Sutherland-Hodgman, exact)."""
    out: list[Point] = []
    for k, p in enumerate(poly):
        q = poly[(k + 1) % len(poly)]
        p_in = p[0] >= x if keep_right else p[0] <= x
        q_in = q[0] >= x if keep_right else q[0] <= x
        if p_in:
            out.append(p)
        if p_in != q_in:  # the edge crosses the line: its crossing, exact (every coordinate is dyadic, so is this one)
            t = (x - p[0]) / (q[0] - p[0])
            out.append((x, p[1] + t * (q[1] - p[1])))
    return out


def pieces(st: State, seam: Seam = "clip") -> list[tuple[Tri, int, list[tuple[fractions.Fraction, fractions.Fraction]]]]:
    """The polygons that draw *st*: (triangle, image k, vertices), the image shifted by k W.

    Clipping is exact: a cut falls on a vertical line x = 0 or x = W, so its
    vertices are dyadic rationals as the triangle's are.

    Parameters
    ----------
    st : State
        The state.
    seam : {"clip", "images", "none"}
        ``"none"`` every triangle as stored (P in [0, W), R3, so a leg
        may stick out past either side); ``"images"`` also each image shifted
        by -W or +W that reaches into [0, W]; ``"clip"`` the stored triangle
        and those images cut to [0, W], so that the sample fills exactly one
        period.

    Returns
    -------
    list of (Tri, int, list of (Fraction, Fraction))
        Each polygon's triangle, image k and vertices (counter-clockwise).

    Examples
    --------
    >>> from triclast.scene import build_hand_made
    >>> st = build_hand_made(4, 2, [((0, 0), (0, 1), (-1, 0))])      # P at x = 0, R at x = -1
    >>> [(k, len(v)) for _, k, v in pieces(st, "none")], [(k, len(v)) for _, k, v in pieces(st, "clip")]
    ([(0, 3)], [(1, 3)])
    >>> [k for _, k, _ in pieces(st, "images")]
    [0, 1]
    """
    w = Fraction(st.W)
    out: list[tuple[Tri, int, list[Point]]] = []
    for t in st:
        tri = [(Fraction(x), Fraction(y)) for x, y in t.vertices()]
        if seam == "none":
            out.append((t, 0, tri))
            continue
        for k in (0, -1, 1):
            shifted = [(x + k * w, y) for x, y in tri]
            xs = [x for x, _ in shifted]
            if k and not (max(xs) > 0 and min(xs) < w):
                continue  # this image lies outside [0, W]
            if seam == "images":
                out.append((t, k, shifted))
                continue
            part = _clip(_clip(shifted, Fraction(0), True), w, False)
            if len(part) >= 3 and _area2(part) > 0:
                out.append((t, k, part))
    return out


def _area2(poly: list[Point]) -> Fraction:
    """Twice the signed area of a polygon (positive counter-clockwise)."""
    return sum((p[0] * q[1] - q[0] * p[1] for p, q in zip(poly, poly[1:] + poly[:1])), Fraction(0))


# ------------------------------------------------------------- the states
def _step(text: str, where: str | Path) -> tuple[str, int]:
    """("i", 10) for a snapshot step "i0010" (or "pass_00010", the paper's: ("p", 10)); StateFormatError otherwise."""
    if text.startswith("pass_") and text[5:].isdigit():
        return "p", int(text[5:])
    if len(text) < 2 or text[0] not in "ip" or not text[1:].isdigit():
        raise StateFormatError(f"{where}: snapshot step {text!r} is not i<iteration>, p<pass> or pass_<pass>")
    return text[0], int(text[1:])


def _read(p: Path) -> Any:
    from triclast.io import read_json

    return read_json(p)


def _pass_stress(path: Path) -> dict[int, float]:
    """{pass: stress} from a folder's per-pass table (the paper's flow.csv, an ensemble task's history.csv)."""
    import csv

    for name in ("flow.csv", "history.csv"):
        f = path / name
        if f.is_file():
            try:
                with f.open(newline="") as fh:
                    return {int(r["pass"]): float(r["stress"]) for r in csv.DictReader(fh) if r.get("pass") and r.get("stress")}
            except (OSError, KeyError, ValueError, UnicodeDecodeError) as exc:
                raise StateFormatError(f"{f}: cannot read its passes and stresses ({exc})") from None
    return {}


def _scene_of(path: Path) -> tuple[Fraction, str, float, int]:
    """(eps, stress rule, unit weight, iterations) of the folder's scene.json (the defaults without one)."""
    from triclast.scene import Scene

    if not (path / "scene.json").is_file():
        return Fraction(1, 10**6), "fair-share", 0.0, 0
    sc = Scene.from_dict(_read(path / "scene.json"))
    return sc.eps, _rule(sc), float(getattr(sc, "unit_weight", None) or 0.0), sc.iterations


def _rule(sc: Any) -> str:
    rule = getattr(sc, "stress", None)
    return str(rule) if rule else "fair-share"


def states_of(path: str | Path) -> RunStates:
    """Every state a run folder holds, in run order, with its iteration, pass and stress.

    * a golden set (``golden.json``): its start, every snapshot and its final
      state, the stress of each pass from its event log;
    * a ``triclast paper`` folder: ``state_loose.json``, every
      ``snapshots/pass_<n>.json``, ``state_iteration1193.json`` and
      ``state_final.json``, the stresses from ``flow.csv``;
    * any other run folder (``triclast init``, an ensemble's task, a folder
      written by hand): ``start.json``, ``snapshots/<step>.json`` (``i<n>``
      after iteration n, ``p<n>`` after pass n) and ``state.json``, the
      stresses from ``history.csv`` where there is one.

    Parameters
    ----------
    path : str or pathlib.Path
        The run folder.

    Returns
    -------
    RunStates
        Its states and the scene's tolerance and stress rule (the defaults without a ``scene.json``).

    Raises
    ------
    triclast.errors.StateFormatError
        No such folder, a folder that holds no state, or a file that does not read.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from triclast.io import save_state
    >>> from triclast.state import State
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_state(pathlib.Path(d, "start.json"), State.solid(2, 1))
    ...     save_state(pathlib.Path(d, "state.json"), State.solid(2, 1))
    ...     rs = states_of(d)
    >>> [(s.label, s.iteration, s.passes, s.stress) for s in rs.steps], rs.stress_rule
    ([('start', 0, 0, None), ('final', 0, 0, None)], 'fair-share')
    """
    from triclast import golden

    path = Path(path)
    if not path.is_dir():
        raise StateFormatError(f"{path}: no such folder")
    if (path / "golden.json").exists():
        g = golden.load(path)
        its, total = g.run["iterations"], g.run["passes"]
        stress: dict[int, float] = {}
        for e in g.events:
            s_, p_ = e.get("stress"), e.get("pass")
            if e.get("k") == "pass" and isinstance(s_, (int, float)) and isinstance(p_, int):
                stress[p_] = float(s_)
        out = [Step("start", 0, 0, None, g.start.data)]
        for step, snap in sorted(g.snapshots.items(), key=lambda kv: (kv[1].event, kv[0])):
            kind, n = _step(step, path)
            out.append(Step(step, n, 0, None, snap.data) if kind == "i" else Step(step, its, n, stress.get(n), snap.data))
        out.append(Step("final", its, total, stress.get(total), g.final.data))
        return RunStates(out, g.scene.eps, _rule(g.scene), float(getattr(g.scene, "unit_weight", None) or 0.0))
    eps, rule, weight, its = _scene_of(path)
    stress = _pass_stress(path)
    last = max(stress, default=0)
    out = []
    snaps = sorted((path / "snapshots").glob("*.json")) if (path / "snapshots").is_dir() else []
    steps = [(p, *_step(p.stem, p)) for p in snaps]
    if (path / "state_loose.json").is_file() or (path / "state_final.json").is_file():  # triclast paper's
        from triclast.paper.options import ITERATION_STATE, PAPER_ITERATIONS

        if (path / "state_loose.json").is_file():
            out.append(Step("loose", its, 0, None, _read(path / "state_loose.json")))
        middle = [(p, "p", n) for p, kind, n in steps if kind == "p"]
        if (path / ITERATION_STATE).is_file():
            middle.append((path / ITERATION_STATE, "p", PAPER_ITERATIONS - its))
        seen: set[int] = set()
        for p, _, n in sorted(middle, key=lambda m: m[2]):
            if n not in seen:  # the 1193-iteration state may be a snapshot too
                seen.add(n)
                out.append(Step(p.stem.removeprefix("state_"), its, n, stress.get(n), _read(p)))
        if (path / "state_final.json").is_file():
            summary = _read(path / "summary.json") if (path / "summary.json").is_file() else {}
            final = summary.get("final", {}) if isinstance(summary, dict) else {}
            n = int(final.get("passes", last)) if isinstance(final, dict) else last
            out.append(Step("final", its, n, stress.get(n), _read(path / "state_final.json")))
    else:
        if (path / "start.json").is_file():
            out.append(Step("start", 0, 0, None, _read(path / "start.json")))
        for p, kind, n in sorted(steps, key=lambda s: (s[1] == "p", s[2])):
            out.append(Step(p.stem, n, 0, None, _read(p)) if kind == "i" else Step(p.stem, its, n, stress.get(n), _read(p)))
        if (path / "state.json").is_file():
            out.append(Step("final", its, last, stress.get(last), _read(path / "state.json")))
    if not out:
        raise StateFormatError(f"{path}: no state to export (a golden set, a triclast paper or init folder, an ensemble "
                               "task, or start.json, snapshots/*.json, state.json)")
    return RunStates(out, eps, rule, weight)


# ------------------------------------------------------------ the writer
def _exact_float(x: Fraction, tid: int, label: str, inexact: Inexact) -> tuple[float, bool]:
    try:
        f = float(x)
    except OverflowError:
        # no rounding brings it into range: flagged or not, it cannot be written
        raise PrecisionError(f"{label}: triangle {tid} has a coordinate of 2**1024 or more, beyond float64's range; "
                             "VTK files hold float64 coordinates, so it cannot be exported") from None
    if Fraction(f) != x:
        if inexact == "flag":
            return f, True
        raise PrecisionError(f"{label}: triangle {tid} has the coordinate {x} that float64 cannot hold exactly; "
                             "export with --inexact flag to round it and mark the triangle (cell field 'inexact')")
    return f, False


def _fan(poly: list[Point]) -> list[list[Point]]:
    """A convex polygon as triangles fanned from its first vertex (no repeated point, no empty triangle)."""
    pts: list[Point] = []
    for p in poly:
        if not pts or p != pts[-1]:
            pts.append(p)
    if len(pts) > 1 and pts[0] == pts[-1]:
        pts.pop()
    return [[pts[0], pts[k], pts[k + 1]] for k in range(1, len(pts) - 1) if _area2([pts[0], pts[k], pts[k + 1]]) > 0]


def write_state(st: State, path: str | Path, label: str, eps: fractions.Fraction, step: Step | None = None, fmt: Format = "vtu",
                seam: Seam = "clip", inexact: Inexact = "refuse",
                loads: Mapping[int, fractions.Fraction] | None = None) -> VtkCounts:
    """Write one State as a VTK XML file (``.vtu`` or ``.vtp``); returns {"triangles", "cells", "inexact"}.

    Parameters
    ----------
    st : State
        The state.
    path : str or pathlib.Path
        The file to write (VTK's writer writes it; :func:`export` gives it a
        temporary name and moves it into place).
    label : str
        The state's name in error messages.
    eps : Fraction
        R15's tolerance for the coordination numbers.
    step : Step, optional
        The state's iteration, pass and stress (the fields ``iteration``,
        ``pass``, ``stress``; 0, 0 and NaN without it).
    fmt : {"vtu", "vtp"}
        An unstructured grid (meshio and ParaView read it) or polydata.
    seam : {"clip", "images", "none"}
        What to draw of the triangles across the seam (:func:`pieces`).
    inexact : {"refuse", "flag"}
        A coordinate float64 cannot hold: PrecisionError, or rounded and
        marked in the cell field ``inexact``.
    loads : mapping id -> Fraction, optional
        Each triangle's load λ_T (the field ``load``; NaN without it).

    Returns
    -------
    dict
        ``triangles``, ``cells`` (triangle cells written) and ``inexact``
        (triangles with a rounded vertex).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from triclast.state import State
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_state(State.solid(2, 1), pathlib.Path(d) / "solid.vtu", "solid", Fraction(1, 10**6))
    {'triangles': 4, 'cells': 4, 'inexact': 0}
    """
    import numpy as np

    from triclast.effects.coordination import Coordination

    if fmt not in FORMATS:
        raise SceneError(f"the format must be one of {', '.join(FORMATS)}, not {fmt!r}")
    if seam not in SEAMS:
        raise SceneError(f"the seam must be one of {', '.join(SEAMS)}, not {seam!r}")
    v = _vtk()
    coord = Coordination(st, eps).update() if len(st) else {}
    cells: list[tuple[Tri, int, list[Point]]] = [(t, k, tri) for t, k, poly in pieces(st, seam) for tri in _fan(poly)]
    n = len(cells)
    pts = np.zeros((3 * n, 3), dtype=np.float64)
    flag = np.zeros(n, dtype=np.uint8)
    rounded: set[int] = set()
    ids = np.zeros(n, dtype=np.int64)
    gen = np.zeros(n, dtype=np.int32)
    image = np.zeros(n, dtype=np.int8)
    cons = np.full((n, 3), NO_CONSTRAINT, dtype=np.int64)
    cc = np.zeros(n, dtype=np.int32)
    load = np.full(n, np.nan)
    for j, (t, k, tri) in enumerate(cells):
        for vtx, (x, y) in enumerate(tri):
            fx, bx = _exact_float(x, t.id, label, inexact)
            fy, by = _exact_float(y, t.id, label, inexact)
            pts[3 * j + vtx] = (fx, fy, 0.0)
            if bx or by:
                flag[j] = 1
                rounded.add(t.id)
        ids[j], gen[j], image[j] = t.id, t.r, k
        if t.cons is not None:
            cons[j] = t.cons
        cc[j] = coord.get(t.id, 0)
        if loads is not None and t.id in loads:
            load[j] = float(loads[t.id])
    stress = math.nan if step is None or step.stress is None else step.stress
    passes = 0 if step is None else step.passes
    iteration = 0 if step is None else step.iteration
    vp = v["vtkPoints"]()
    vp.SetData(v["numpy_to_vtk"](pts, deep=True))
    ca = v["vtkCellArray"]()
    ca.SetData(v["numpy_to_vtkIdTypeArray"](np.arange(0, 3 * n + 1, 3, dtype=np.int64), deep=True),
               v["numpy_to_vtkIdTypeArray"](np.arange(3 * n, dtype=np.int64), deep=True))
    if fmt == "vtu":
        data = v["vtkUnstructuredGrid"]()
        data.SetPoints(vp)
        data.SetCells(v["VTK_TRIANGLE"], ca)
        writer = v["vtkXMLUnstructuredGridWriter"]()
    else:
        data = v["vtkPolyData"]()
        data.SetPoints(vp)
        data.SetPolys(ca)
        writer = v["vtkXMLPolyDataWriter"]()
    fields: list[tuple[str, Any]] = [
        ("id", ids), ("generation", gen), ("constraint_D", cons[:, 0].copy()), ("constraint_L", cons[:, 1].copy()),
        ("constraint_R", cons[:, 2].copy()), ("coordination", cc), ("stress", np.full(n, stress)), ("load", load),
        ("pass", np.full(n, passes, dtype=np.int64)), ("iteration", np.full(n, iteration, dtype=np.int64)), ("image", image)]
    if inexact == "flag":
        fields.append(("inexact", flag))
    for name, arr in fields:
        a = v["numpy_to_vtk"](arr, deep=True)
        a.SetName(name)
        data.GetCellData().AddArray(a)
    for name, value, kind in (("pass", passes, "vtkIntArray"), ("iteration", iteration, "vtkIntArray"),
                              ("stress", stress, "vtkDoubleArray")):
        a = v[kind]()
        a.SetName(name)
        a.InsertNextValue(value)
        data.GetFieldData().AddArray(a)
    writer.SetFileName(str(path))
    writer.SetInputData(data)
    writer.SetDataModeToBinary()
    if not writer.Write():
        raise OutputError(f"cannot write {path}: VTK could not write the file")
    return {"triangles": len(st), "cells": n, "inexact": len(rounded)}


def _loads(st: State, rule: str, unit_weight: float) -> dict[int, Fraction] | None:
    """Each triangle's load λ_T when the scene's stress rule computes loads (load-paths), else None."""
    if rule != "load-paths":
        return None
    from triclast.effects.loads import LoadPaths

    lp = LoadPaths(st, unit_weight=unit_weight)
    lp.update()
    return dict(lp.load)


#: what every .pvd file triclast writes holds in its first lines (an earlier export may be replaced, nothing else)
PVD_MARKER = "triclast export vtk"


def series_folder(out: str | Path) -> Path:
    """The folder of the state files of the .pvd file *out*: ``<stem>_vtk/`` beside it.

    Parameters
    ----------
    out : str or pathlib.Path
        The .pvd file.

    Returns
    -------
    pathlib.Path
        The folder.

    Examples
    --------
    >>> series_folder("runs/out.pvd").as_posix()
    'runs/out_vtk'
    """
    out = Path(out)
    return out.parent / f"{out.stem}_vtk"


def pvd_text(datasets: list[VtkFile], manifest: str, complete: bool = True) -> str:
    """The .pvd time series of *datasets*, one dataset a state in run order (time 0, 1, 2, ...), named by its label.

    Parameters
    ----------
    datasets : list of VtkFile
        The state files, in run order.
    manifest : str
        The line naming every file of the series' folder
        (:class:`triclast.runfolder.FileSeries`).
    complete : bool
        False for an incomplete series (an export under way or stopped):
        it lists no dataset, and says so.

    Returns
    -------
    str
        The .pvd XML text.

    Examples
    --------
    >>> f = {"label": "final", "time": 0.0, "file": "out_vtk/final.vtu", "triangles": 4, "cells": 4, "inexact": 0}
    >>> [line.strip() for line in pvd_text([f], "<!-- files -->").splitlines() if "DataSet" in line]
    ['<DataSet timestep="0.0" group="" part="0" file="out_vtk/final.vtu" name="final"/>']
    >>> "DataSet" in pvd_text([f], "<!-- files -->", complete=False)
    False
    """
    lines = ['<?xml version="1.0"?>',
             f"<!-- {PVD_MARKER}: one dataset a state, in run order (time 0, 1, 2, ...); each file holds its state's "
             "iteration, pass and stress as field data and as cell fields -->",
             manifest]
    if not complete:
        lines.append(f"<!-- {PVD_MARKER}: incomplete (the export did not finish); export again to write it whole -->")
    lines += ['<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">', "  <Collection>"]
    for w in datasets if complete else []:
        lines.append(f'    <DataSet timestep={quoteattr(repr(w["time"]))} group="" part="0" file={quoteattr(w["file"])} '
                     f'name={quoteattr(w["label"])}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    return "\n".join(lines)


def export(run: str | Path, out: str | Path, inexact: Inexact = "refuse", fmt: Format = "vtu",
           seam: Seam = "clip") -> Export:
    """Write every state of *run* (any run folder, :func:`states_of`) as VTK files beside the .pvd file *out*.

    Parameters
    ----------
    run : str or pathlib.Path
        A run folder: ``triclast paper``'s, ``init``'s, an ensemble's task,
        a golden set, or one of ``start.json``, ``snapshots/``, ``state.json``.
    out : str or pathlib.Path
        The ``.pvd`` time series to write; the state files go into
        ``<stem>_vtk/`` beside it (:func:`series_folder`).
    inexact : {"refuse", "flag"}
        A coordinate float64 cannot hold: refused, or rounded and marked.
    fmt : {"vtu", "vtp"}
        Each state as an unstructured grid (``.vtu``, which meshio and
        ParaView read) or as polydata (``.vtp``).
    seam : {"clip", "images", "none"}
        The triangles across the seam cut to [0, W], drawn with their
        images, or as stored (:func:`pieces`).

    Returns
    -------
    dict
        ``pvd`` (Path), ``files`` ([{"label", "time", "file", "triangles", "cells", "inexact"}]).

    Notes
    -----
    The series is written as a :class:`triclast.runfolder.FileSeries`: an
    earlier export there is replaced whole (none of its files stays),
    anything else in the way (a user's file, a symbolic link, a FIFO) is
    refused before anything is written, and each file is written under a
    temporary name and renamed.  Every state is read before the first file
    is written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from triclast.io import save_state
    >>> from triclast.state import State
    >>> with tempfile.TemporaryDirectory() as d:
    ...     run = pathlib.Path(d)
    ...     save_state(run / "state.json", State.solid(2, 1))
    ...     res = export(run, run / "out.pvd")
    >>> [(f["label"], f["file"], f["cells"]) for f in res["files"]]
    [('final', 'out_vtk/final.vtu', 4)]
    """
    from triclast.io import atomic_path, state_from_dict
    from triclast.runfolder import FileSeries, output_path

    if inexact not in ("refuse", "flag"):
        raise SceneError(f"inexact must be 'refuse' or 'flag', not {inexact!r}")
    if fmt not in FORMATS:
        raise SceneError(f"--format must be one of {', '.join(FORMATS)}, not {fmt!r}")
    if seam not in SEAMS:
        raise SceneError(f"--seam must be one of {', '.join(SEAMS)}, not {seam!r}")
    _vtk()
    out = output_path(out)
    if out.suffix != ".pvd":
        raise SceneError(f"--out {out}: the time series file must end in .pvd")
    written: list[VtkFile] = []
    series = FileSeries(out, series_folder(out), PVD_MARKER, lambda manifest, complete: pvd_text(written, manifest, complete))
    found = states_of(run)
    # every state is read before the first file is written: a run that cannot be read leaves the earlier export whole
    parsed = [(step, state_from_dict(step.data, where=f"{run}: {step.label}", validate=False)) for step in found.steps]
    with series:
        for time, (step, st) in enumerate(parsed):
            name = f"{step.label}.{fmt}"
            with atomic_path(series.file(name)) as tmp:
                info = write_state(st, tmp, f"{run}: {step.label}", found.eps, step, fmt=fmt, seam=seam, inexact=inexact,
                                   loads=_loads(st, found.stress_rule, found.unit_weight))
            written.append({"label": step.label, "time": float(time), "file": f"{series.folder.name}/{name}", **info})
    return {"pvd": out, "files": written}
