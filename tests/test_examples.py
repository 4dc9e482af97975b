"""Every notebook in examples/ runs as a plain script (matplotlib Agg, in a temporary folder)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


def test_there_are_notebooks():
    assert len(EXAMPLES) >= 3


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(path, tmp_path):
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.run([sys.executable, str(path)], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, f"{path.name} failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-4000:]}"
    head = path.read_text().splitlines()[:8]
    assert "#       format_name: percent" in head, "keep the jupytext py:percent header"


def test_notebook_04_leaves_nothing_and_prints_no_path(tmp_path):
    # its golden sets go into a temporary folder it removes; what it prints names files, not the machine's folders
    env = dict(os.environ, MPLBACKEND="Agg", TMPDIR=str(tmp_path),
               PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    run = tmp_path / "run"
    run.mkdir()
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "04_checking_an_engine.py")], cwd=run, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert str(tmp_path) not in proc.stdout and "temporary folder removed: True" in proc.stdout
    assert [p.name for p in tmp_path.iterdir()] == ["run"] and not any(run.iterdir())
    assert len(proc.stdout.splitlines()) < 60, "a cell prints a whole manifest"


def test_every_picture_a_notebook_draws_has_alt_text():
    # a cell that draws (display, plot., diagnostics.draw_, plt.subplots) says what its picture shows; the docs build
    # checks the rendered images too (docs/_ext/triclast_a11y.py)
    import re

    for path in EXAMPLES:
        for cell in re.split(r"\n(?=# %%)", path.read_text()):
            head, _, body = cell.partition("\n")
            if head.startswith("# %% [markdown]") or not head.startswith("# %%"):
                continue
            # (the inline viewer is an iframe with a title, no picture)
            draws = re.search(r"^(display\((?!viewer\))|ax = |plot\.draw_|diagnostics\.draw_|fig, )", body, re.M)
            if draws:
                assert '"alt":' in head, f"{path.name}: a cell that draws has no alt text:\n{cell[:300]}"


# ------------------------------------------------------------------ the docs
DOCS = ROOT / "docs"
REGEN = "regenerate it with `python3 tests/test_examples.py` (docs/cli.md and the tutorial's picture)"


def test_docs_api_names_exist():
    # every dotted name `triclast.x.y` the API reference mentions is importable
    import importlib
    import re

    text = (DOCS / "api.md").read_text()
    names = sorted(set(re.findall(r"`(triclast(?:\.[A-Za-z_][A-Za-z0-9_]*)+)", text)))
    assert len(names) > 40
    missing = []
    for name in names:
        parts = name.split(".")
        obj = None
        for k in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:k]))
            except ImportError:
                continue
            for attr in parts[k:]:
                obj = getattr(obj, attr, None)
            break
        if obj is None:
            missing.append(name)
    assert not missing, f"docs/api.md names what does not exist: {missing}"


def test_docs_cli_lists_every_command_and_flag():
    from triclast.cli import build_parser

    text = (DOCS / "cli.md").read_text()
    parser, mods = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name in mods:
        assert f"## triclast {name}" in text, f"docs/cli.md lacks `triclast {name}`: {REGEN}"
        for action in sub.choices[name]._actions:
            for opt in action.option_strings:
                assert opt in text, f"docs/cli.md lacks {name} {opt}: {REGEN}"


def test_docs_links_between_pages_resolve():
    import re

    for page in ("index.md", "tutorial.md", "api.md", "cli.md"):
        for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", (DOCS / page).read_text()):
            assert (DOCS / target).exists(), f"{page} links to a missing {target}"


def test_links_between_pages_read_as_titles_not_file_names():
    # "see [File formats](formats.md)", never "see [formats.md](formats.md)": on the site and in the repository
    import re

    pages = sorted(DOCS.glob("*.md")) + EXAMPLES
    named = [(p.name, m) for p in pages for m in re.findall(r"\[([^\]]*)\]\([^)#:]*\.md(?:#[^)]*)?\)", p.read_text())]
    assert len(named) > 50
    bad = [(page, text) for page, text in named if re.fullmatch(r"[\w./-]+\.md", text.strip("`"))]
    assert not bad, f"links whose text is a file name (use the page's title): {bad}"


TUTORIAL_PICTURE = DOCS / "img" / "tutorial_compression.png"
TUTORIAL_PDF = DOCS / "img" / "tutorial_compression.pdf"
# after the tutorial's own code: the legend it draws, and every level where the curve's void ratio changes
TUTORIAL_CHECKS = """
print("legend:", [t.get_text() for t in ax.get_legend().get_texts()])
e_was = None
for p in curve:
    if float(p["void_ratio"]) != e_was:
        print("step:", p["level"], f"{p['stress']:.3g}", f"{float(p['void_ratio']):.4f}", p["triangles"])
        e_was = float(p["void_ratio"])
"""


def run_tutorial(folder):
    """The tutorial's compress.toml and Python code run in *folder*; the process (its stdout holds what it printed)."""
    import re

    text = (DOCS / "tutorial.md").read_text()
    toml = re.search(r"Save this as `compress.toml`:\n\n```toml\n(.*?)```", text, re.S).group(1)
    (folder / "compress.toml").write_text(toml)
    code = "import matplotlib\nmatplotlib.use('Agg')\n" + "\n".join(re.findall(r"```python\n(.*?)```", text, re.S))
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-c", code + TUTORIAL_CHECKS], cwd=folder, env=env, capture_output=True,
                          text=True, timeout=120)


def test_tutorial_runs_and_prints_what_it_says(tmp_path):
    proc = run_tutorial(tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout
    # the numbers the tutorial quotes in its comments
    assert "<Simulation 140 triangles, iteration 1000, pass 0, stress not yet known, draws 6977" in out
    assert "triangles <Simulation 1005 triangles, iteration 1000, pass 237, stress 2.49944" in out
    assert "\n0.16279" in out and "\n0 0.33159" in out and "\n1 0.33490" in out
    assert "\n202 2.47469" in out and " 0.17085" in out and " 985 37 2\n" in out
    assert (tmp_path / "compression.png").exists() and (tmp_path / "compressed.json").exists()
    # section 5: the curve is named in its legend, and the steps its text and picture describe are the run's
    assert "legend: ['seed 1, to 1000 triangles']" in out
    steps = [line.split()[1:] for line in out.splitlines() if line.startswith("step:")]
    assert steps == [["0", "0.332", "0.1628", "141"], ["164", "1.7", "0.1662", "310"], ["198", "2.38", "0.1657", "531"],
                     ["199", "2.4", "0.1705", "921"], ["201", "2.45", "0.1709", "948"]]
    text = (DOCS / "tutorial.md").read_text()
    for quoted in ("0.1628 (7/43) from σ/σ0 = 0.33 to 1.7", "steps up to 0.166 there and to\n0.170 at 2.4",
                   "ends at 0.171", "140 become 310 by σ/σ0 = 1.7", "σ/σ0 = 2.40", "531 triangles become 921"):
        assert quoted in text, quoted
    assert "](img/tutorial_compression.png)" in text and TUTORIAL_PICTURE.exists(), REGEN
    # the committed picture is the one the tutorial's code draws, pixel for pixel
    import matplotlib.image
    import numpy as np

    drawn, committed = (matplotlib.image.imread(p) for p in (tmp_path / "compression.png", TUTORIAL_PICTURE))
    assert drawn.shape == committed.shape and np.array_equal(drawn, committed), f"docs/img/tutorial_compression.png: {REGEN}"
    # a journal's picture: a 300 dpi PNG and the vector PDF beside it (linked from the page), both what the code draws
    from PIL import Image

    assert Image.open(TUTORIAL_PICTURE).info["dpi"] == pytest.approx((300, 300), abs=0.01)
    assert "](img/tutorial_compression.pdf)" in text
    assert (tmp_path / "compression.pdf").read_bytes() == TUTORIAL_PDF.read_bytes(), f"docs/img/tutorial_compression.pdf: {REGEN}"


def test_tutorial_commands_run_in_folders_of_their_own(tmp_path):
    # the tutorial runs after the README's quick start (and again): its folders are not the README's
    import re

    def outs(page):
        return set(re.findall(r"--out (\S+)", (ROOT / page).read_text()))

    tutorial, readme = outs("docs/tutorial.md"), outs("README.md")
    assert tutorial and all(o.startswith("out/tutorial/") for o in tutorial), tutorial
    assert not tutorial & readme
    # its command lines, but the paper's (section 8, a minute), as written: the one-line error and `init`
    text = (DOCS / "tutorial.md").read_text()
    toml = re.search(r"Save this as `compress.toml`:\n\n```toml\n(.*?)```", text, re.S).group(1)
    (tmp_path / "compress.toml").write_text(toml)
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    bad = re.search(r"\n\$ (printf .*bad.toml .*)\n(triclast: error: .*)\n", text)
    proc = subprocess.run(bad.group(1).replace("python3", sys.executable), shell=True, cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and proc.stderr.strip() == bad.group(2)
    line = re.search(r"\n(python3 -m triclast init compress.toml --out \S+)\n", text).group(1)
    proc = subprocess.run([sys.executable, *line.split()[1:]], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    summary = (tmp_path / "out/tutorial/loose/summary.json").read_text()
    assert '"triangles": 140' in summary and '"subsample_void_ratio": "7/43"' in summary



# --------------------------------------------- docs/cli.md, from every --help
CLI_HEAD = """# The command line

`triclast COMMAND ...` (or `python3 -m triclast COMMAND ...`).  Every
command parses and validates its options, then calls the same Python API a
notebook calls ([Python API](api.md)).  This page is generated from each
command's `--help`; the scene file keys are at the end.

Exit status: 0 on success; 2 for a mistake the user can fix (a bad option,
scene key or file) and for an output that cannot be written (a path under a
file, a read-only folder, a name too long), printed as one line
`triclast: error: ...` naming the path or option and what is wrong; 130 when
interrupted (Ctrl-C or SIGTERM), with the output folder's `run.json` marked
`interrupted`.  Every option is checked before any work starts.
`triclast init` and `triclast paper` stop at the end of the iteration or
pass under way; a second signal, or an iteration that has not ended 5 s
after the first, stops at once (then `init` keeps no state: it would be
caught half-way).  `triclast paper` writes a checkpoint as it goes (its
whole body hashed: an edited checkpoint is refused) and, when interrupted
during the compression, finishes the pass under way and writes one more;
`triclast paper --out DIR --resume` continues from it and writes the same
files the uninterrupted run would have written (a second Ctrl-C stops at
once, losing only the passes since the last checkpoint).  `triclast init`
stopped at the end of an iteration writes its state, its layer profile
and a checkpoint; `triclast init --out DIR --resume` continues it to the
files of an uninterrupted run (the same state, profile, tape and
pictures).  Its profile and tape are written as the run goes
(`layers.csv.part`, `tape.csv.part`, renamed when the run completes), and
the checkpoint names how far they go instead of holding them, so a stop
costs the same whatever the run's length: measured with
`bench/sigterm_stop.py` on the 10 x 10 sample, SIGTERM to exit in 0.27 s
after 1,356 iterations and 0.23 s after 42,891 (a 23 kB checkpoint), where
the checkpoint that held the history took 25.5 s and 30.7 MB after 41,436
(machine load 10-12 on 2 cores, wall time).  `triclast check` exits 1 when the candidate diverges.

Progress goes to stderr: a bar on a terminal and, when stderr is not a
terminal (a CI log, a batch job's file, a pipe), a line every 5 s while
a stage runs (`init: 420/1000 it (42 %), 3 s`), so that a long stage is
never silent for longer; between stages `triclast paper` says what it
is doing (`paper: the compression done; drawing the figures, 40 s`).
The environment variable `TRICLAST_PROGRESS_SECONDS` sets the seconds
between two lines.  `--quiet` prints neither.

Output folders must be empty unless `--force`, and `--force` replaces only
what triclast wrote there: the files its `run.json` (or a golden set's
`golden.json`) lists.  A folder that holds anything else (your notes, a
`.git`) is refused whole, and an empty `--out` is never taken for the
current folder.  `run.json` lists every file before it is written and
records the process (`pid`, `host`): a folder still saying `running` whose
process is gone (SIGKILL, a lost machine) reads as `died`
(`triclast.runfolder.read_status`), and `--force` may replace it.  Every
file is written atomically with the permissions your umask gives, and the
same scene and seed give byte-identical results (the recorded times in
`run.json` and summaries aside).

Every output of every command follows the same rules
(`triclast.runfolder`), whether it is a run folder (`init`, `paper`,
`golden`, `ensemble`, `calibrate`, `bench`, `check --out`), a single file
(`view --out page.html`) or a series (`export vtk --out a.pvd` and its
folder `a_vtp/`):

- only what triclast wrote is replaced: a file of yours in the way refuses
  the whole command before anything is removed (`check --out DIR` replaces
  an earlier check's report there without `--force`, since a check is run
  again and again, but never a `report.json` of yours; `export vtk`
  replaces only the files its earlier `.pvd` names, and leaves none of
  them behind when the new series is shorter);
- a symbolic link is never written through nor followed out of the folder:
  an `--out` that is a link, a link inside the folder where a file goes, a
  `_vtp` folder that is a link: all refused (give the real folder);
- a FIFO, a device or a socket is never replaced nor opened
  (`--out /dev/null` is refused rather than replaced by a file; a FIFO as
  an input or output is refused at once instead of waiting for a writer);
- temporary files are named `.NAME.<12 hex digits>.tmp`; `--force` removes
  those and no other dot-file (your `.draft.tmp` is yours);
- a run folder is locked while a run writes it: a second run on the same
  folder (two `--resume` at once, a `--force` into a running folder) is
  refused in one line naming the process that holds it.

Every value is checked where it enters, the same way in every command: a
scene file's own values before an option replaces one (`iterations = 1.5`
is refused even with `--iterations 20`), a list with an empty item
(`--param m=1,,2`, `--a ''`), a hand-made sample whose refilled size
(width x height, with replenishment) passes the solid array's limit, a
coordinate beyond float64's range, a triangle id from 2^62, a checkpoint
whose parts disagree (its stream position, stresses, passes, curve and
state are checked against one another, not only its hash).

Sizes beyond what one machine does in reasonable time are refused up front,
naming the limit: a solid array of more than 50000 triangles, more than
10000 layers or slices, `--accuracy stepping` with a step below 1/65536,
`--accuracy float-eps` with an eps above 2^-10 (it lets triangles pass
through each other), the same for `init` and `paper`.  `--no-size-limit` runs them anyway.

`triclast check --out` is a run folder of its own (`run.json` of command `check`,
`report.json`, `divergence.png`, or `ensemble.json`); an earlier check's
folder is replaced, anything else refused.  `--ensemble` compares runs of
one scene only (each run's `scene.json`, or a golden set's `golden.json`,
seeds aside; runs that name none are said to be unchecked), takes `--alpha`
strictly between 0 and 1, and says what the run counts allow: the smallest
p-value a Kolmogorov-Smirnov test of n against m runs can give is
2 / C(n + m, n), so with too few runs (3 against 5 at 0.01: 0.036) no
difference can be detected at all, and the check refuses (exit 2, naming
how many runs each side it needs) instead of reporting "no quantity
differs".  It needs scipy (`pip install 'triclast[stats]'`).

Commands: {commands}.

## triclast

```
{main_help}
```
"""

# the rows of the scene-file table in docs/cli.md: key, default, meaning
SCENE_KEYS = [
    ('`sample.nx`, `sample.ny`', '10, 10',
     'the solid array of nx x ny unit squares (R5); nx >= 2, ny >= 1; W = nx, H = ny; refused beside '
     '`sample.triangles` (a hand-made sample is sized by width and height)'),
    ('`sample.pattern`', '`"/"`', 'how the squares are split: `"/"` or `"\\\\"` (R5)'),
    ('`sample.width`, `sample.height`', '',
     'W and H of a hand-made sample (needed with `sample.triangles`); a fresh row of replenishment (R12) '
     'is W squares [i, i+1] x [H - 1, H] split with `sample.pattern`'),
    ('`sample.triangles`', '',
     'hand-made triangles instead of the solid array: `[{p = [x, y], q = [x, y], r = [x, y]}, ...]`, P the'
     ' right angle, counter-clockwise (R2); coordinates as integers, `"num/den"` strings or dyadic '
     'decimals; optional `id` on every triangle or none'),
    ('`run.seed`', '0', 'seed of the PCG64 stream (R14)'),
    ('`run.iterations`', '1000', 'initialisation iterations (R12)'),
    ('`effects.removal`, `effects.falling`, `effects.replenishment`, `effects.fracture`', 'true', 'which effects run'),
    ('`fracture.m`', '3.0', 'Weibull modulus (> 0); the paper gives none (R18a)'),
    ('`fracture.a`', '3.0', 'coordination exponent (>= 0)'),
    ('`fracture.s0`', '1.0', 'reference stress (> 0)'),
    ('`fracture.eps`', '`"1/1000000"`', 'contact tolerance of R15, an exact rational in [0, 1)'),
    ('`fracture.passes`, `fracture.max_stress`, `fracture.max_triangles`', 'none',
     'stop rules of the compression: it stops at the first that holds'),
    ('`fracture.stress`', '`"fair-share"`',
     'what stress a triangle feels (R21): the macroscopic stress (`"fair-share"`, R16 as written), or its local stress, '
     'the load it carries down the load paths over its width (`"load-paths"`, '
     '[R22-R27 of the model](model.md#load-paths-local-stress-r21-r27)); `--stress` on init, paper, golden, ensemble and study'),
    ('`fracture.unit_weight`', '0', 'self-weight per unit area of the load paths (stress per d0, R25); only with '
     '`stress = "load-paths"`'),
    ('`measures.layers`, `measures.slices`', '20, 20', 'numbers of horizontal layers and vertical slices (R13)'),
    ('`measures.subsample`', '`["1/10", "6/10"]`', "the sub-sample's bottom and top as fractions of H (R13)"),
]

CLI_SCENES = '''
## Scene files

A scene is a TOML file; every section and key is optional, and an unknown
section or key, or a value out of range, stops the command with a message
naming it (`triclast: error: unknown key 'fracture.mm' (known keys: ...)`).
Command-line options (`--seed`, `--nx`, ...) override the file.

{scene_keys}

Example: a hand-made scene with only the falling effect.

```toml
[sample]
width = 4
height = 4
triangles = [
  { p = [1, 0], q = [1, 1], r = [0, 0] },
  { p = [1, 2], q = [1, 3], r = [0, 2] },
]

[run]
iterations = 0

[effects]
removal = false
replenishment = false
fracture = false
```
'''


def test_docs_cli_is_what_its_generator_writes():
    # docs/cli.md is generated (every --help, the scene keys): the committed page is what the generator writes now
    assert cli_markdown() == (DOCS / "cli.md").read_text(), f"docs/cli.md is not what its generator writes: {REGEN}"


def _helptext(*args):
    env = dict(os.environ, COLUMNS="88")
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, "-m", "triclast", *args, "--help"], env=env, capture_output=True, text=True,
                         check=True)
    return out.stdout.rstrip()


def cli_markdown():
    """The text of docs/cli.md: each command's --help, the exit codes and the scene file keys."""
    from triclast.cli import build_parser

    _, mods = build_parser()
    commands = ", ".join(f"[`{n}`](#triclast-{n})" for n in mods)
    parts = [CLI_HEAD.replace("{commands}", commands).replace("{main_help}", _helptext())]
    for name in mods:
        parts.append(f"\n## triclast {name}\n\n```\n{_helptext(name)}\n```\n")
    rows = ["|" + "|".join(f" {cell} " if cell else " " for cell in row) + "|" for row in SCENE_KEYS]
    table = "\n".join(["| key | default | meaning |", "|---|---|---|", *rows])
    parts.append(CLI_SCENES.replace("{scene_keys}", table))
    return "".join(parts)


if __name__ == "__main__":
    # python3 tests/test_examples.py: regenerate docs/cli.md after a command or a flag changed
    # (each file written only when it changed: a regeneration with nothing new leaves the checkout clean)
    sys.path.insert(0, str(ROOT / "src"))
    page = DOCS / "cli.md"
    text = cli_markdown()
    if page.read_text() != text:
        page.write_text(text)
        print("wrote", page)
    else:
        print("unchanged", page)
    # and the tutorial's picture of its compression curve (section 5), drawn by the tutorial's own code
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        proc = run_tutorial(Path(tmp))
        if proc.returncode:
            sys.exit(proc.stderr)
        drawn = {p: (Path(tmp) / f"compression{p.suffix}").read_bytes() for p in (TUTORIAL_PICTURE, TUTORIAL_PDF)}
    for path, body in drawn.items():
        if not path.exists() or path.read_bytes() != body:
            path.write_bytes(body)
            print("wrote", path)
        else:
            print("unchanged", path)
