"""triclast export vtk: the .vtp files read back (with VTK's own reader) hold every vertex and field of each state exactly."""

import json
import xml.etree.ElementTree as ET
from fractions import Fraction

import numpy as np
import pytest

from triclast import golden
from triclast.cli import main
from triclast.effects.coordination import Coordination
from triclast.golden import suite
from triclast.io import save_state, state_from_dict
from triclast.scene import build_hand_made

vtk = pytest.importorskip("vtkmodules.vtkIOXML", reason="pip install 'triclast[vtk]'")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(str(path))
    r.Update()
    poly = r.GetOutput()
    pts = vtk_to_numpy(poly.GetPoints().GetData())
    polys = poly.GetPolys()
    offsets = vtk_to_numpy(polys.GetOffsetsArray())
    conn = vtk_to_numpy(polys.GetConnectivityArray())
    cells = [conn[offsets[k]:offsets[k + 1]] for k in range(len(offsets) - 1)]
    cd = poly.GetCellData()
    fields = {cd.GetArrayName(k): vtk_to_numpy(cd.GetArray(k)) for k in range(cd.GetNumberOfArrays())}
    return pts, cells, fields


@pytest.fixture(scope="module")
def cascade(tmp_path_factory):
    out = tmp_path_factory.mktemp("g") / "cascade"
    golden.generate(suite.scene("fragment-cascade"), out, name="fragment-cascade")
    return golden.load(out)


def test_every_state_reads_back_exactly(cascade, tmp_path, capsys):
    pvd = tmp_path / "out" / "run.pvd"
    assert main(["export", "vtk", str(cascade.path), "--out", str(pvd)]) == 0
    assert "states as .vtp" in capsys.readouterr().out
    sets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    times = [float(d.get("timestep")) for d in sets]
    assert times == sorted(times) and len(set(times)) == len(times)
    its, passes = cascade.run["iterations"], cascade.run["passes"]
    want = {"start": -1.0, "final": float(its + passes)}
    for step in cascade.snapshots:
        kind, n = golden.parse_step(step)
        want[step] = float(n if kind == "i" else its + n)
    names = {d.get("name"): float(d.get("timestep")) for d in sets}
    assert names == {k: v for k, v in want.items() if k in names} and "start" in names and "final" in names
    states = {"start": cascade.start.data, "final": cascade.final.data, **{k: s.data for k, s in cascade.snapshots.items()}}
    # the tape's C of each pass start: an independent record of the coordination numbers of a snapshot
    by_pass = {}
    for row in cascade.draws.rows:
        if row["purpose"] == "fracture":
            by_pass.setdefault(row["event"], {})[row["subject"]] = row["c"]
    checked_c = 0
    for d in sets:
        label = d.get("name")
        st = state_from_dict(states[label], validate=False)
        pts, cells, f = read_vtp(pvd.parent / d.get("file"))
        assert pts.dtype == np.float64 and len(cells) == len(st)
        tris = list(st)
        for k, t in enumerate(tris):
            assert list(cells[k]) == [3 * k, 3 * k + 1, 3 * k + 2]
            for v, (x, y) in enumerate(t.vertices()):
                px, py, pz = pts[3 * k + v]
                assert Fraction(float(px)) == x and Fraction(float(py)) == y and pz == 0.0, (label, t.id)
            assert int(f["id"][k]) == t.id and int(f["generation"][k]) == t.r
            cons = t.cons if t.cons is not None else (-2, -2, -2)
            assert [int(f[f"constraint_{n}"][k]) for n in "DLR"] == list(cons)
        coord = Coordination(st, cascade.scene.eps).update()
        assert [int(c) for c in f["coordination"]] == [coord[t.id] for t in tris]
        snap = cascade.snapshots.get(label)
        if snap is not None and snap.event in by_pass:
            assert {t.id: int(f["coordination"][k]) for k, t in enumerate(tris)} == by_pass[snap.event]
            checked_c += 1
    assert checked_c >= 1
    # constraints (-1 floor) appear: the final state rests on the floor
    pts, cells, f = read_vtp(pvd.parent / "run_vtp" / "final.vtp")
    assert (f["constraint_D"] == -1).any()


def test_a_coordinate_float64_cannot_hold_is_refused_or_flagged(tmp_path, capsys):
    tiny = Fraction(1, 2**60)
    x = Fraction(5, 2) + tiny
    st = build_hand_made(4, 4, [((1, 0), (1, 1), (0, 0)), ((x, 2), (x, 3), (x - 1, 2))])
    run = tmp_path / "run"
    run.mkdir()
    save_state(run / "state.json", st)
    assert main(["export", "vtk", str(run), "--out", str(tmp_path / "a.pvd")]) == 2
    err = capsys.readouterr().err
    assert "triangle 1" in err and "float64 cannot hold exactly" in err and "--inexact flag" in err
    assert main(["export", "vtk", str(run), "--out", str(tmp_path / "b.pvd"), "--inexact", "flag"]) == 0
    assert "1 triangles rounded" in capsys.readouterr().out
    pts, cells, f = read_vtp(tmp_path / "b_vtp" / "final.vtp")
    assert list(f["inexact"]) == [0, 1]
    assert pts[3][0] == float(Fraction(5, 2) + tiny) == 2.5


def test_export_errors(tmp_path, capsys):
    assert main(["export", "vtk", str(tmp_path / "nope"), "--out", str(tmp_path / "x.pvd")]) == 2
    assert "no such folder" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert main(["export", "vtk", str(tmp_path / "empty"), "--out", str(tmp_path / "x.pvd")]) == 2
    assert "no state to export" in capsys.readouterr().err
    (tmp_path / "empty" / "state.json").write_text(json.dumps({"format": "triclast-state"}))
    assert main(["export", "vtk", str(tmp_path / "empty"), "--out", str(tmp_path / "x.vtp")]) == 2
    assert ".pvd" in capsys.readouterr().err
