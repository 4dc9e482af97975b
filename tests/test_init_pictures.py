"""`triclast init`'s pictures drawn beside the run (sample_pictures.Painter): the files, failures, interruptions.

The forked painter is exercised in child processes (``python -c``): a test
process with other threads (pytest-xdist's) draws in process instead,
which is the fallback these tests compare against.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import triclast
from triclast import sample_pictures
from triclast.io import load_state
from triclast.scene import Scene

SMALL = ["--seed", "2", "--iterations", "30", "--nx", "4", "--ny", "4", "--quiet"]
PICTURES = ["fig01_solid_array.png", "fig02_loose_sample.png"]

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="the painter forks where os.fork exists")


def _env():
    return dict(os.environ, PYTHONPATH=str(Path(triclast.__file__).resolve().parents[1]))


def run_init(out, *extra, before=""):
    """`triclast init` in a fresh one-thread process (the painter forks there); *before* runs first (a fault)."""
    code = f"import sys\n{before}\nfrom triclast.cli import main\nsys.exit(main(sys.argv[1:]))"
    return subprocess.run([sys.executable, "-c", code, "init", *SMALL, *extra, "--out", str(out)],
                          capture_output=True, text=True, env=_env(), timeout=300)


def no_temporary_files(out):
    return [p.name for p in out.iterdir() if p.name.startswith(".")] == []


def test_the_forked_pictures_are_the_bytes_drawn_in_process(tmp_path):
    out = tmp_path / "run"
    r = run_init(out, "--svg")
    assert r.returncode == 0, r.stderr
    solid = Scene.from_dict(json.loads((out / "scene.json").read_text())).build_state()
    state = load_state(out / "state.json")
    with sample_pictures.Painter(solid, ["png", "svg"], fork=False) as painter:
        painter.send(state)
        here = dict(painter.files())
    assert sorted(here) == sorted(PICTURES + ["fig01_solid_array.svg", "fig02_loose_sample.svg"])
    for name, data in here.items():
        assert (out / name).read_bytes() == data, name
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "complete" and set(here) <= set(run["files"])
    assert no_temporary_files(out)


@pytest.mark.parametrize("fault, said", [
    ("raise ValueError('boom')", "ValueError: boom (a bug in triclast or matplotlib: please report it)"),
    ("os.kill(os.getpid(), signal.SIGKILL)", "the picture process was killed by signal 9"),
])
def test_a_failure_in_the_painter_is_one_line_a_non_zero_exit_and_no_picture(tmp_path, fault, said):
    # figure 2 fails in the child (an error, or the child killed): the run says so in one line, exits 2, and
    # writes no picture at all (the child writes nothing; the parent writes only what it was given whole)
    before = ("import os, signal\nimport triclast.sample_pictures as sp\n"
              f"def failing(state, formats, sheet):\n    {fault}\nsp._loose_files = failing")
    out = tmp_path / "run"
    r = run_init(out, before=before)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("triclast: error: ") and said in lines[0], r.stderr
    assert "Traceback" not in r.stderr
    names = {p.name for p in out.iterdir()}
    assert not names & set(PICTURES) and no_temporary_files(out)
    assert json.loads((out / "run.json").read_text())["status"] == "failed"
    assert {"state.json", "summary.json", "layers.csv"} <= names  # the run itself is whole


def _alive_with(marker):
    # processes whose command line names *marker* (the run's own --out: nothing else on the machine does)
    found = []
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                cmd = Path(f"/proc/{pid}/cmdline").read_bytes()
                state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if marker.encode() in cmd and state != "Z":
                found.append(int(pid))
    return found


@pytest.mark.skipif(not Path("/proc/self/cmdline").exists(), reason="reads /proc")
@pytest.mark.parametrize("how", ["SIGTERM to the run", "Ctrl-C to the process group"])
def test_a_stop_during_the_run_ends_the_painter_and_keeps_what_robustness_promises(tmp_path, how):
    # docs/robustness.md: SIGTERM or Ctrl-C stops init at the end of the iteration under way, with a checkpoint,
    # state.json and layers.csv; the painter (drawing figure 1 meanwhile; Ctrl-C reaches it too) ends with the run,
    # and no picture is written
    out = tmp_path / "run"
    code = "import sys\nfrom triclast.cli import main\nsys.exit(main(sys.argv[1:]))"
    p = subprocess.Popen([sys.executable, "-c", code, "init", "--iterations", "1000000", "--quiet", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env(), start_new_session=True)
    try:
        while not (out / "layers.csv.part").exists() and p.poll() is None:
            time.sleep(0.05)
        assert len(_alive_with(str(out))) == 2  # the run and its painter
        if how.startswith("SIGTERM"):
            p.send_signal(signal.SIGTERM)
        else:
            os.killpg(p.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole foreground group
        _, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 130, err
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted"
    names = {p.name for p in out.iterdir()}
    assert {"checkpoint.json", "state.json", "layers.csv"} <= names
    assert not names & set(PICTURES) and no_temporary_files(out)
    assert _alive_with(str(out)) == []


def test_a_forked_child_does_not_hold_the_folder_lock(tmp_path):
    # the painter inherits the run folder's locked descriptor at the fork: it drops it, so that the folder is free
    # as soon as the run releases it, whatever the child is doing
    code = f"""
import os, sys
from triclast.runfolder import FolderLock
lock = FolderLock({str(tmp_path)!r}); lock.acquire()
r, w = os.pipe()
up_r, up_w = os.pipe()
pid = os.fork()
if pid == 0:
    ok = False
    try:
        os.close(w); ok = lock.fd is None
        os.write(up_w, b"1")  # the child runs (its fork handlers have run): it is still alive, reading r
        os.read(r, 1)
    finally:
        os._exit(0 if ok else 3)
os.read(up_r, 1)
lock.release()
again = FolderLock({str(tmp_path)!r}); again.acquire()   # refused if the child still held the lock
os.close(w)
print(os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1]))
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(), timeout=60)
    assert r.returncode == 0 and r.stdout.split() == ["0"], r.stderr


def test_the_in_process_painter_needs_the_state_first():
    from triclast.errors import PictureError
    from triclast.state import State

    with sample_pictures.Painter(State.solid(2, 2), ["png"], fork=False) as painter:
        with pytest.raises(PictureError, match="before the run's state was given"):
            painter.files()


def _figure(canvas, colour):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(2, 2))
    canvas(fig)
    ax = fig.add_subplot()
    ax.plot([0, 1], [0, 1], color=colour)
    ax.set_xlabel(r"$x/d_0$")
    return fig


@pytest.mark.parametrize("colour", ["0.3", "tab:red"])
def test_the_grey_canvas_keeps_every_pixel_and_a_coloured_picture_byte_for_byte(colour):
    # a grey picture is stored as 8-bit greyscale, the same pixels as matplotlib's RGBA; one coloured pixel and the
    # file is matplotlib's own PNG, the same bytes
    import io

    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    from triclast import plot

    files = []
    for canvas in (FigureCanvasAgg, plot.grey_canvas):
        buf = io.BytesIO()
        _figure(canvas, colour).savefig(buf, format="png", dpi=150)
        files.append(buf.getvalue())
    theirs, ours = (Image.open(io.BytesIO(b)) for b in files)
    assert np.array_equal(np.asarray(theirs.convert("RGBA")), np.asarray(ours.convert("RGBA")))
    assert ours.info == theirs.info  # the same text chunks and resolution
    if colour == "tab:red":
        assert files[0] == files[1]
    else:
        assert (theirs.mode, ours.mode) == ("RGBA", "L") and len(files[1]) < len(files[0])


def test_figure_2_made_ready_before_the_run_ends_is_the_picture_drawn_from_scratch(tmp_path):
    # the painter prepares figure 2 (axes, labels, title, crop) while the run goes on and only puts the triangles in
    # at the end: the files are the bytes drawn from scratch
    r = run_init(tmp_path / "run")
    assert r.returncode == 0, r.stderr
    state = load_state(tmp_path / "run" / "state.json")
    sheet = sample_pictures.loose_sample_sheet(state.W, state.H)
    ready = sample_pictures.loose_sample_files(state, ["png", "svg"], sheet=sheet)
    assert sheet.filled
    assert ready == sample_pictures.loose_sample_files(state, ["png", "svg"])


def test_a_sheet_refuses_what_draw_sample_draws_differently():
    from triclast import plot
    from triclast.state import State

    taller = State.solid(2, 2)
    taller.add((0, 2, 1, 2, 0, 3))  # a triangle above H: the picture is taller than the sheet made ready
    assert not plot.SampleSheet(2, 2).fill(taller)
    assert not plot.SampleSheet(3, 2).fill(State.solid(2, 2))  # another width
    sheet = plot.SampleSheet(2, 2)
    assert sheet.fill(State.solid(2, 2)) and not sheet.fill(State.solid(2, 2))  # one state per sheet


#: code run before `triclast init` that records every fork: the child's pid, and which of numpy, the state, the
#: engine (the simulation, the effects, scenes) and matplotlib were imported in the parent at that moment; after the
#: run, whether any child is left (running or unreaped) to be waited for
_RECORD_FORKS = """
import atexit, json, os, sys
_forks = []
_real_fork = os.fork
def _fork():
    loaded = {m: m in sys.modules for m in ("numpy", "triclast.state", "triclast.simulation", "triclast.effects",
                                            "triclast.scene", "matplotlib")}
    pid = _real_fork()
    if pid:
        _forks.append({"pid": pid, "loaded": loaded})
    return pid
os.fork = _fork
def _left():
    try:
        left = os.waitpid(-1, os.WNOHANG)[0]   # 0: a child still running; its pid: one not reaped
    except ChildProcessError:
        left = None                           # no child at all
    with open(%r, "w") as fh:
        json.dump({"forks": _forks, "left": left}, fh)
atexit.register(_left)
"""


def run_recorded(tmp_path, out, *extra):
    record = tmp_path / "forks.json"
    r = run_init(out, *extra, before=_RECORD_FORKS % str(record))
    return r, json.loads(record.read_text())


def test_the_painter_is_forked_before_the_engine_and_matplotlib_are_imported(tmp_path):
    # issue 28: the painter imports numpy and matplotlib while the run imports numpy, the state and the engine, so
    # it forks before any of them
    r, seen = run_recorded(tmp_path, tmp_path / "run")
    assert r.returncode == 0, r.stderr
    assert [f["loaded"] for f in seen["forks"]] == [{"numpy": False, "triclast.state": False, "triclast.simulation": False,
                                                     "triclast.effects": False, "triclast.scene": False,
                                                     "matplotlib": False}]
    assert seen["left"] is None
    assert set(PICTURES) <= {p.name for p in (tmp_path / "run").iterdir()}


def test_no_pictures_forks_nothing(tmp_path):
    r, seen = run_recorded(tmp_path, tmp_path / "run", "--no-pictures")
    assert r.returncode == 0, r.stderr
    assert seen["forks"] == [] and not set(PICTURES) & {p.name for p in (tmp_path / "run").iterdir()}


@pytest.mark.parametrize("extra, said", [
    (["--iterations", "-1"], "run.iterations must be >= 0"),           # refused before the painter has its array
    (["--accuracy", "float-eps", "--eps", "0.5"], "--no-size-limit"),  # (the same, by another check)
    ([], "not empty"),                                                 # refused after: the folder holds a file
])
def test_an_option_refused_after_the_fork_ends_the_painter_and_writes_nothing(tmp_path, extra, said):
    # every option is still validated before any work: a refusal is one line and exit 2, the painter forked for the
    # run is gone (killed and reaped: no child left), and nothing is written (the painter never writes)
    out = tmp_path / "run"
    if not extra:
        out.mkdir()
        (out / "mine.txt").write_text("a user's file\n")
    r, seen = run_recorded(tmp_path, out, *extra)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("triclast: error: ") and said in lines[0], r.stderr
    assert len(seen["forks"]) == 1 and seen["left"] is None
    with pytest.raises(ProcessLookupError):
        os.kill(seen["forks"][0]["pid"], 0)
    if extra:
        assert sorted(p.name for p in tmp_path.iterdir()) == ["forks.json"]
    else:
        assert [p.name for p in out.iterdir()] == ["mine.txt"]


def test_a_painter_started_without_its_solid_array_draws_the_same_bytes():
    from triclast.state import State

    solid, state = State.solid(3, 2), State.solid(3, 1)
    with sample_pictures.Painter(solid, ["png"], fork=False) as painter:
        painter.send(state)
        given = painter.files()
    with sample_pictures.Painter(None, ["png"], fork=False) as painter:
        painter.begin(solid)
        with pytest.raises(ValueError, match="solid array already"):
            painter.begin(solid)
        painter.send(state)
        assert painter.files() == given


@pytest.mark.parametrize("seed, nx, ny, iterations", [(0, 10, 10, 1000), (3, 6, 4, 200)])
def test_both_pictures_drawn_on_one_sheet_are_the_bytes_drawn_from_scratch(seed, nx, ny, iterations):
    # the painter draws figure 1 on a sheet, then empties it, retitles it and draws figure 2 on it: every PNG and SVG
    # is the file each picture gives drawn on a figure of its own
    from triclast import plot

    scene = Scene.from_dict({"sample": {"nx": nx, "ny": ny}, "run": {"seed": seed, "iterations": iterations}})
    solid = scene.build_state()
    sim = scene.build_simulation()
    sim.initialise(iterations)
    state = sim.state.exact()
    with sample_pictures.Painter(solid, ["png", "svg"], fork=False) as painter:
        painter.send(state)
        drawn = [data for _, data in painter.files()]
    fresh = [*sample_pictures.solid_array_files(solid, ["png", "svg"]),
             *sample_pictures.loose_sample_files(state, ["png", "svg"])]
    assert drawn == fresh
    sheet = plot.SampleSheet(nx, ny, ax=sample_pictures.new_axes(), title=sample_pictures.SOLID_TITLE)
    assert sample_pictures.solid_array_files(solid, ["png"], sheet=sheet) == fresh[:1] and not sheet.filled


_HOLDING = r"""
import json, os, signal, sys, time
import triclast.sample_pictures as sp
from triclast.state import State

folder, ignore = sys.argv[1], sys.argv[2] == "ignore"
sp.STOP_GRACE = 0.5


def holding(*args, **kwargs):
    # figure 1's drawing stands for matplotlib writing its font cache on a machine's first import: it holds the
    # lock file matplotlib holds then
    from matplotlib import cbook

    if ignore:  # a child stuck where no signal reaches Python
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    with cbook._lock_path(os.path.join(folder, "fontlist.json")):
        open(os.path.join(folder, "holding"), "w").close()
        time.sleep(60)


sp._solid_files = holding
with sp.Painter(State.solid(2, 2), ["png"]) as painter:
    while not os.path.exists(os.path.join(folder, "holding")):
        time.sleep(0.01)
    pid, t0 = painter.pid, time.monotonic()
    painter.stop()
    took = time.monotonic() - t0
print(json.dumps({"pid": pid, "took": took, "reaped": painter.pid is None}))
"""


@pytest.mark.parametrize("ignore", [False, True], ids=["stops", "killed after the grace"])
def test_a_stopped_painter_runs_matplotlib_s_clean_up_and_leaves_no_lock_file(tmp_path, ignore):
    # Painter.stop (an option refused, Ctrl-C, SIGTERM, a failed run) asks the child to stop with SIGTERM, which
    # raises in it: matplotlib's lock beside its font cache is removed on the way out, where a SIGKILL left it (and
    # every later import then waited 5 s for it, then failed); a child that cannot stop is killed after STOP_GRACE
    r = subprocess.run([sys.executable, "-c", _HOLDING, str(tmp_path), "ignore" if ignore else "stops"],
                       capture_output=True, text=True, env=_env(), timeout=120)
    assert r.returncode == 0, r.stderr
    seen = json.loads(r.stdout.strip().splitlines()[-1])
    assert seen["reaped"] and not Path(f"/proc/{seen['pid']}").exists()
    lock = tmp_path / "fontlist.json.matplotlib-lock"
    if ignore:
        assert 0.5 <= seen["took"] < 30
    else:
        assert not lock.exists(), "the painter was killed inside matplotlib's lock"
        assert seen["took"] < 0.5  # stopped at once, not killed after the grace


_STOPPED_AT_ONCE = r"""
import os, signal, sys
import triclast.sample_pictures as sp


def raising(signum, frame):  # what a run's handler does (triclast.interrupts): the child inherits it at the fork
    raise KeyboardInterrupt(signal.Signals(signum).name)


signal.signal(signal.SIGTERM, raising)
me = os.getpid()
for _ in range(int(sys.argv[1])):
    painter = sp.Painter(None, ["png"])
    painter.__enter__()
    painter.stop()  # at once, as a refused option does: the SIGTERM reaches a child that has only just forked
    if os.getpid() != me:
        print("escaped", flush=True)  # a child back in the caller's code, past its own os._exit
        os._exit(3)
print("done", flush=True)
"""


def test_a_painter_stopped_as_it_forks_never_runs_the_callers_code():
    # SIGINT and SIGTERM are held across the fork until the child has its own handlers: a SIGTERM landing before
    # them ran the caller's handler in the child, whose KeyboardInterrupt took the child back into the caller's
    # code (under pytest-xdist, a copy of the worker that ran on; for a user, a second "triclast: interrupted")
    r = subprocess.run([sys.executable, "-c", _STOPPED_AT_ONCE, "200"], capture_output=True, text=True, env=_env(),
                       timeout=60)  # about 1 s; the escaped children of the unheld fork ran on past any timeout
    assert r.returncode == 0 and r.stdout.split() == ["done"], (r.stdout, r.stderr[-2000:])


#: a painter forked in a fresh process before the state's modules are imported (as `triclast init` forks it), handed
#: the solid array and a last state built in argv[2] (Python), its files printed as hex, and which modules the painter
#: had imported when it drew figure 2 written to argv[1]
_FORKED_PAINTER = r"""
import json, sys
import triclast.sample_pictures as sp

real = sp._loose_files


def recording(picture, formats, sheet):
    with open(sys.argv[1], "w") as fh:
        json.dump({m: m in sys.modules for m in ("numpy", "matplotlib", "triclast.state", "rtree")}, fh)
    return real(picture, formats, sheet)


sp._loose_files = recording
with sp.Painter(None, ["png", "svg"]) as painter:
    from triclast.state import State

    solid = State.solid(3, 2)
    last = eval(sys.argv[2])
    painter.begin(solid)
    painter.send(last)
    print(json.dumps({"forked": painter.pid is not None, "files": [data.hex() for _, data in painter.files()]}))
"""


@pytest.mark.parametrize("last, state_modules", [
    ("State.solid(3, 1)", False),                             # a sheet holds it: the painter is handed its triangles
    ("(lambda s: (s.add((0, 2, 1, 2, 0, 3)), s)[1])(State.solid(3, 2))", True),  # taller than H: drawn afresh
])
def test_the_painter_draws_from_the_triangles_it_is_handed_and_imports_the_state_only_for_one_no_sheet_holds(
        tmp_path, last, state_modules):
    # issue 28: the painter forks before the run imports numpy or the state and never needs the state's modules
    # (nor rtree): the run hands it each picture's float triangles (plot.sheet_polygons).  Only a state drawn
    # otherwise (a triangle above H: a taller picture) goes over as its rows.  Either way the files are the bytes
    # drawn in process from the states themselves
    from triclast.state import State

    seen = tmp_path / "modules.json"
    r = subprocess.run([sys.executable, "-c", _FORKED_PAINTER, str(seen), last], capture_output=True, text=True,
                       env=_env(), timeout=120)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["forked"]
    assert json.loads(seen.read_text()) == {"numpy": True, "matplotlib": True, "triclast.state": state_modules,
                                            "rtree": state_modules}
    solid, state = State.solid(3, 2), eval(last)
    fresh = [*sample_pictures.solid_array_files(solid, ["png", "svg"]),
             *sample_pictures.loose_sample_files(state, ["png", "svg"])]
    assert [bytes.fromhex(h) for h in out["files"]] == fresh
