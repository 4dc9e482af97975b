"""ParaView files of a run: every recorded state as VTK polydata (.vtp) and a .pvd time series.

One polygon per triangle (P, Q, R, counter-clockwise, z = 0), float64
coordinates, and per-triangle cell fields:

=================  ==========================================================
``id``             the triangle's id
``generation``     r (R1); the leg is 2**(-r/2)
``constraint_D``   recorded constraints (R9) in D, L, R: a triangle id, -1 the
``constraint_L``   floor, -2 none recorded in that state
``constraint_R``
``coordination``   C of R15 (exact, the scene's eps) in that state
=================  ==========================================================

Coordinates are written as float64 only when every one of them is exactly
a float64 (a dyadic rational with at most 53 significant bits and a
float64 exponent); otherwise :func:`export` refuses with PrecisionError
naming the triangle, unless ``inexact="flag"``, which rounds to nearest
and adds a cell field ``inexact`` (1 where a vertex was rounded).

The time of each state in the .pvd: the start is -1, snapshot ``i<n>``
(after initialisation iteration n) is n, snapshot ``p<n>`` (after
compression pass n) is I + n with I the run's iterations, the final state
I + P.  Written with VTK's own XML writer (``pip install triclast[vtk]``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal, TypedDict
from xml.sax.saxutils import quoteattr

from triclast.errors import OutputError, PrecisionError, SceneError, StateFormatError
from triclast.state import State

__all__ = ["export", "states_of", "write_vtp", "pvd_text", "series_folder", "PVD_MARKER", "NO_CONSTRAINT", "Inexact", "VtpCounts",
           "VtpFile", "Export"]

#: what :func:`export` does with a coordinate float64 cannot hold: refuse (PrecisionError) or flag it
Inexact = Literal["refuse", "flag"]

#: one state of a run as :func:`states_of` lists it: (label, time in the .pvd, state-file dict)
StateEntry = tuple[str, float, Mapping[str, Any]]

#: the constraint field's value where no constraint is recorded
NO_CONSTRAINT = -2


class VtpCounts(TypedDict):
    """What ``write_vtp`` wrote (one .vtp file): the triangles, and how many of them were rounded (``inexact="flag"``)."""

    triangles: int
    inexact: int


class VtpFile(VtpCounts):
    """One .vtp file :func:`export` wrote: its state's label, its time in the .pvd and its path beside the .pvd."""

    label: str
    time: float
    file: str


class Export(TypedDict):
    """What :func:`export` returns: the .pvd file and every .vtp file, in run order."""

    pvd: Path
    files: list[VtpFile]


def _step(text: str, where: str | Path) -> tuple[str, int]:
    """("i", 10) for a snapshot step "i0010"; StateFormatError otherwise."""
    if len(text) < 2 or text[0] not in "ip" or not text[1:].isdigit():
        raise StateFormatError(f"{where}: snapshot step {text!r} is not i<iteration> or p<pass>")
    return text[0], int(text[1:])


def _vtk() -> tuple[Callable[..., Any], Callable[..., Any], type[Any], type[Any], type[Any], type[Any]]:
    try:
        from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
        from vtkmodules.vtkCommonCore import vtkPoints
        from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
        from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    except ImportError:
        raise SceneError("triclast export vtk needs VTK's Python package: pip install 'triclast[vtk]' (or pip install vtk)") from None
    return numpy_to_vtk, numpy_to_vtkIdTypeArray, vtkPoints, vtkCellArray, vtkPolyData, vtkXMLPolyDataWriter


def states_of(path: str | Path) -> tuple[list[StateEntry], Fraction]:
    """[(label, time, state dict)] of a golden set or a run folder, in run order, and the scene's eps.

    A golden set gives its start, every snapshot and its final state; a run
    folder its ``start.json`` (if any), ``snapshots/*.json`` and ``state.json``.
    """
    from triclast import golden
    from triclast.io import parse_json, read_text

    path = Path(path)
    if not path.is_dir():
        raise StateFormatError(f"{path}: no such folder")
    out: list[StateEntry] = []
    if (path / "golden.json").exists():
        g = golden.load(path)
        its = g.run["iterations"]
        out.append(("start", -1.0, g.start.data))
        for step, snap in sorted(g.snapshots.items(), key=lambda kv: (kv[1].event, kv[0])):
            kind, n = _step(step, path)
            out.append((step, float(n if kind == "i" else its + n), snap.data))
        out.append(("final", float(its + g.run["passes"]), g.final.data))
        return out, g.scene.eps

    def read(p: Path) -> Any:
        return parse_json(read_text(p, "state file"), p)

    eps = Fraction(1, 10**6)
    if (path / "scene.json").exists():
        from triclast.scene import Scene

        eps = Scene.from_dict(read(path / "scene.json")).eps
    if (path / "start.json").exists():
        out.append(("start", -1.0, read(path / "start.json")))
    snaps = sorted((path / "snapshots").glob("*.json")) if (path / "snapshots").is_dir() else []
    last = 0.0
    for p in snaps:
        kind, n = _step(p.stem, p)
        out.append((p.stem, float(n), read(p)))
        last = max(last, float(n))
    if (path / "state.json").exists():
        out.append(("final", last + 1 if snaps else 0.0, read(path / "state.json")))
    if not out:
        raise StateFormatError(f"{path}: no state to export (golden.json, start.json, snapshots/*.json or state.json)")
    return out, eps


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


def write_vtp(st: State, path: str | Path, label: str, eps: Fraction, inexact: Inexact = "refuse") -> VtpCounts:
    """Write one State as a .vtp file; returns {"triangles", "inexact"}."""
    import numpy as np

    from triclast.effects.coordination import Coordination

    numpy_to_vtk, numpy_to_vtkIdTypeArray, vtkPoints, vtkCellArray, vtkPolyData, vtkXMLPolyDataWriter = _vtk()
    tris = list(st)
    n = len(tris)
    pts = np.zeros((3 * n, 3), dtype=np.float64)
    flag = np.zeros(n, dtype=np.uint8)
    ids = np.zeros(n, dtype=np.int64)
    gen = np.zeros(n, dtype=np.int32)
    cons = np.full((n, 3), NO_CONSTRAINT, dtype=np.int64)
    coord = Coordination(st, eps).update() if n else {}
    cc = np.zeros(n, dtype=np.int32)
    for k, t in enumerate(tris):
        for v, (x, y) in enumerate(t.vertices()):
            fx, bx = _exact_float(x, t.id, label, inexact)
            fy, by = _exact_float(y, t.id, label, inexact)
            pts[3 * k + v] = (fx, fy, 0.0)
            flag[k] |= bx or by
        ids[k] = t.id
        gen[k] = t.r
        if t.cons is not None:
            cons[k] = t.cons
        cc[k] = coord.get(t.id, 0)
    poly = vtkPolyData()
    vp = vtkPoints()
    vp.SetData(numpy_to_vtk(pts, deep=True))
    poly.SetPoints(vp)
    cells = vtkCellArray()
    offsets = np.arange(0, 3 * n + 1, 3, dtype=np.int64)
    conn = np.arange(3 * n, dtype=np.int64)
    cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True), numpy_to_vtkIdTypeArray(conn, deep=True))
    poly.SetPolys(cells)
    fields = [("id", ids), ("generation", gen), ("constraint_D", cons[:, 0].copy()), ("constraint_L", cons[:, 1].copy()),
              ("constraint_R", cons[:, 2].copy()), ("coordination", cc)]
    if inexact == "flag":
        fields.append(("inexact", flag))
    for name, arr in fields:
        a = numpy_to_vtk(arr, deep=True)
        a.SetName(name)
        poly.GetCellData().AddArray(a)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(str(path))
    w.SetInputData(poly)
    w.SetDataModeToBinary()
    if not w.Write():
        raise OutputError(f"cannot write {path}: VTK could not write the file")
    return {"triangles": n, "inexact": int(flag.sum())}


#: what every .pvd file triclast writes holds in its first lines (an earlier export may be replaced, nothing else)
PVD_MARKER = "triclast export vtk"


def series_folder(out: str | Path) -> Path:
    """The folder of the .vtp files of the .pvd file *out*: ``<stem>_vtp/`` beside it."""
    out = Path(out)
    return out.parent / f"{out.stem}_vtp"


def pvd_text(datasets: list[VtpFile], manifest: str, complete: bool = True) -> str:
    """The .pvd time series of *datasets*: one dataset per time, the later state of a time winning (the final state over the last snapshot).

    *manifest* is the line naming every file of the series' folder
    (:class:`triclast.runfolder.FileSeries`); an incomplete series (an
    export under way or stopped) lists no dataset.
    """
    by_time: dict[float, VtpFile] = {}
    for w in datasets if complete else []:
        by_time[w["time"]] = w
    lines = ['<?xml version="1.0"?>',
             f"<!-- {PVD_MARKER}: start at time -1, snapshot i<n> at n, p<n> at I + n, final at I + P (I iterations, P passes) -->",
             manifest]
    if not complete:
        lines.append(f"<!-- {PVD_MARKER}: incomplete (the export did not finish); export again to write it whole -->")
    lines += ['<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">', "  <Collection>"]
    for t in sorted(by_time):
        w = by_time[t]
        lines.append(f'    <DataSet timestep={quoteattr(repr(t))} group="" part="0" file={quoteattr(w["file"])} '
                     f'name={quoteattr(w["label"])}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    return "\n".join(lines)


def export(run: str | Path, out: str | Path, inexact: Inexact = "refuse") -> Export:
    """Write every state of *run* (a golden set or run folder) as .vtp files beside the .pvd file *out*.

    Returns a dict: ``pvd`` (Path), ``files`` ([{"label", "time", "file", "triangles", "inexact"}]).
    The .vtp files go into ``<out stem>_vtp/`` next to *out*, written as a
    :class:`triclast.runfolder.FileSeries`: an earlier export there is
    replaced whole (none of its files stays), anything else in the way
    (a user's file, a symbolic link, a FIFO) is refused before anything is
    written, and each file is written under a temporary name and renamed.
    """
    from triclast.io import atomic_path, state_from_dict
    from triclast.runfolder import FileSeries, output_path

    if inexact not in ("refuse", "flag"):
        raise SceneError(f"inexact must be 'refuse' or 'flag', not {inexact!r}")
    _vtk()
    out = output_path(out)
    if out.suffix != ".pvd":
        raise SceneError(f"--out {out}: the time series file must end in .pvd")
    written: list[VtpFile] = []
    series = FileSeries(out, series_folder(out), PVD_MARKER, lambda manifest, complete: pvd_text(written, manifest, complete))
    states, eps = states_of(run)
    # every state is read before the first file is written: a run that cannot be read leaves the earlier export whole
    parsed = [(label, time, state_from_dict(d, where=f"{run}: {label}", validate=False)) for label, time, d in states]
    with series:
        for label, time, st in parsed:
            name = f"{label}.vtp"
            with atomic_path(series.file(name)) as tmp:
                info = write_vtp(st, tmp, f"{run}: {label}", eps, inexact=inexact)
            written.append({"label": label, "time": time, "file": f"{series.folder.name}/{name}", **info})
    return {"pvd": out, "files": written}
