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


# ------------------------------------------------------------------ the docs
DOCS = ROOT / "docs"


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
        assert f"## triclast {name}" in text, f"docs/cli.md lacks `triclast {name}`: regenerate it"
        for action in sub.choices[name]._actions:
            for opt in action.option_strings:
                assert opt in text, f"docs/cli.md lacks {name} {opt}: regenerate it"


def test_docs_links_between_pages_resolve():
    import re

    for page in ("index.md", "tutorial.md", "api.md", "cli.md"):
        for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", (DOCS / page).read_text()):
            assert (DOCS / target).exists(), f"{page} links to a missing {target}"


def test_tutorial_runs_and_prints_what_it_says(tmp_path):
    import re

    text = (DOCS / "tutorial.md").read_text()
    toml = re.search(r"Save this as `compress.toml`:\n\n```toml\n(.*?)```", text, re.S).group(1)
    (tmp_path / "compress.toml").write_text(toml)
    code = "import matplotlib\nmatplotlib.use('Agg')\n" + "\n".join(re.findall(r"```python\n(.*?)```", text, re.S))
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout
    # the numbers the tutorial quotes in its comments
    assert "<Simulation 140 triangles, iteration 1000, pass 0, stress not yet known, draws 6977" in out
    assert "triangles <Simulation 1005 triangles, iteration 1000, pass 237, stress 2.49944" in out
    assert "\n0.16279" in out and "\n0 0.33159" in out and "\n1 0.33490" in out
    assert "\n202 2.47469" in out and " 0.17085" in out and " 985 37 2\n" in out
    assert (tmp_path / "compression.png").exists() and (tmp_path / "compressed.json").exists()
