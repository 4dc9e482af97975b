"""triclast export vtk: every state of any run folder, read back with VTK's own readers and with meshio, exactly."""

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
    assert main(["export", "vtk", str(cascade.path), "--out", str(pvd), "--file-type", "vtp", "--seam", "none"]) == 0
    assert "states as .vtp" in capsys.readouterr().out
    sets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    # one dataset a state, in run order: the start, every snapshot, the final state
    assert [float(d.get("timestep")) for d in sets] == [float(k) for k in range(len(cascade.snapshots) + 2)]
    names = [d.get("name") for d in sets]
    assert names[0] == "start" and names[-1] == "final" and set(names[1:-1]) == set(cascade.snapshots)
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
    pts, cells, f = read_vtp(pvd.parent / "run_vtk" / "final.vtp")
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
    assert main(["export", "vtk", str(run), "--out", str(tmp_path / "b.pvd"), "--inexact", "flag", "--file-type", "vtp",
                 "--seam", "none"]) == 0
    assert "1 triangles rounded" in capsys.readouterr().out
    pts, cells, f = read_vtp(tmp_path / "b_vtk" / "final.vtp")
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


# ------------------------------------------------------------------ meshio, every run folder, the seam, the fields
meshio = pytest.importorskip("meshio", reason="pip install 'triclast[test]'")


def _area(points, tri):
    (x0, y0), (x1, y1), (x2, y2) = (points[i][:2] for i in tri)
    return ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)) / 2


def _series(pvd):
    return [(float(d.get("timestep")), d.get("name"), pvd.parent / d.get("file"))
            for d in ET.parse(pvd).getroot().find("Collection").findall("DataSet")]


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("p") / "paper"
    assert main(["paper", "--nx", "4", "--ny", "4", "--iterations", "20", "--passes", "12", "--m", "3", "--a", "3",
                 "--no-fig4", "--snapshots", "5", "--quiet", "--out", str(out)]) == 0
    return out


def test_a_paper_folder_exports_every_state_it_holds_as_one_series_meshio_reads(paper_run, tmp_path):
    import csv

    pvd = tmp_path / "paper.pvd"
    assert main(["export", "vtk", str(paper_run), "--out", str(pvd), "--quiet"]) == 0
    series = _series(pvd)
    # the loose sample, the snapshot after pass 5, the state after 1193 - 20 passes (not reached: 12 passes), the final
    assert [(t, n) for t, n, _ in series] == [(0.0, "loose"), (1.0, "pass_00005"), (2.0, "final")]
    stress = {int(r["pass"]): float(r["stress"]) for r in csv.DictReader((paper_run / "flow.csv").open())}
    for (_, _, f), (passes, state_file) in zip(series, ((0, "state_loose.json"), (5, "snapshots/pass_00005.json"),
                                                           (12, "state_final.json"))):
        m = meshio.read(f)
        st = state_from_dict(json.loads((paper_run / state_file).read_text()))
        assert m.cells[0].type == "triangle"
        # the seam clipped: the sample fills [0, W] and no more, and no area is lost or doubled
        assert m.points[:, 0].min() >= 0 and m.points[:, 0].max() <= st.W
        areas = [_area(m.points, tri) for tri in m.cells[0].data]
        assert min(areas) > 0 and sum(areas) == pytest.approx(float(sum(t.area for t in st)), rel=1e-12)
        cd = {k: v[0] for k, v in m.cell_data.items()}
        assert set(cd["id"]) == {t.id for t in st}
        gen = {t.id: t.r for t in st}
        assert all(gen[i] == r for i, r in zip(cd["id"], cd["generation"]))
        assert (cd["pass"] == passes).all() and (cd["iteration"] == 20).all() and int(m.field_data["pass"][0]) == passes
        if passes:
            assert cd["stress"][0] == stress[passes] == float(m.field_data["stress"][0])
        else:
            assert np.isnan(cd["stress"]).all()  # the loose sample: no pass yet
        assert np.isnan(cd["load"]).all()  # the fair share computes no load


def test_init_folders_ensemble_tasks_and_golden_sets_export_too(cascade, tmp_path):
    init = tmp_path / "init"
    assert main(["init", "--nx", "3", "--ny", "3", "--iterations", "5", "--out", str(init), "--quiet", "--no-pictures"]) == 0
    scene = tmp_path / "s.toml"
    scene.write_text("[sample]\nnx = 3\nny = 3\n[run]\niterations = 5\n[fracture]\nmax_triangles = 30\n")
    ens = tmp_path / "ens"
    assert main(["ensemble", str(scene), "--seeds", "0:1", "--out", str(ens), "--quiet", "--no-plots"]) == 0
    task = next((ens / "tasks").iterdir())
    for run, names in ((init, ["final"]), (task, ["final"]), (cascade.path, None)):
        pvd = tmp_path / f"{run.name}.pvd"
        assert main(["export", "vtk", str(run), "--out", str(pvd), "--quiet"]) == 0
        series = _series(pvd)
        assert names is None or [n for _, n, _ in series] == names
        for _, _, f in series:
            assert meshio.read(f).cells[0].type == "triangle"
    m = meshio.read(_series(tmp_path / f"{task.name}.pvd")[-1][2])
    history = (task / "history.csv").read_text().splitlines()
    assert int(m.field_data["pass"][0]) == len(history) - 1 and int(m.field_data["iteration"][0]) == 5


def test_the_seam_clip_images_and_none(tmp_path):
    # P at x = 0 with R at x = -1 (sticks out on the left), and a triangle wholly inside
    st = build_hand_made(4, 2, [((0, 0), (0, 1), (-1, 0)), ((2, 0), (2, 1), (1, 0))])
    run = tmp_path / "run"
    run.mkdir()
    save_state(run / "state.json", st)
    got = {}
    for seam in ("none", "images", "clip"):
        pvd = tmp_path / f"{seam}.pvd"
        assert main(["export", "vtk", str(run), "--out", str(pvd), "--seam", seam, "--quiet"]) == 0
        m = meshio.read(_series(pvd)[0][2])
        got[seam] = (m.points[:, 0].min(), m.points[:, 0].max(), list(m.cell_data["image"][0]), list(m.cell_data["id"][0]))
    assert got["none"] == (-1.0, 2.0, [0, 0], [0, 1])
    assert got["images"][:2] == (-1.0, 4.0) and sorted(got["images"][2]) == [0, 0, 1] and sorted(got["images"][3]) == [0, 0, 1]
    # clipped: the part outside [0, W] is gone, its image inside drawn in its place
    assert got["clip"] == (1.0, 4.0, [1, 0], [0, 1])


def test_a_load_paths_scene_gets_each_triangles_load(tmp_path):
    from triclast.effects.loads import LoadPaths
    from triclast.scene import Scene
    from triclast.state import State

    run = tmp_path / "run"
    run.mkdir()
    st = State.solid(3, 2)
    save_state(run / "state.json", st)
    (run / "scene.json").write_text(json.dumps(Scene.from_dict({"fracture": {"stress": "load-paths"}}).to_dict()))
    pvd = tmp_path / "l.pvd"
    assert main(["export", "vtk", str(run), "--out", str(pvd), "--quiet"]) == 0
    m = meshio.read(_series(pvd)[0][2])
    lp = LoadPaths(State.solid(3, 2))
    lp.update()
    assert {int(i): float(v) for i, v in zip(m.cell_data["id"][0], m.cell_data["load"][0])} == {
        i: float(v) for i, v in lp.load.items()}
