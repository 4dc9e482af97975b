"""``import triclast`` loads no engine (PEP 562): its public names are imported on first use, the same objects."""

import importlib
import subprocess
import sys

import pytest

import triclast


def test_import_triclast_and_the_command_lines_parser_load_no_engine():
    # the command line parses `init`'s options before numpy, rtree or the kernel are imported (issue 28)
    code = ("import sys, triclast, triclast.cli\n"
            "parser, _ = triclast.cli.build_parser('init')\n"
            "parser.parse_args(['init', '--out', 'x', '--accuracy', 'shapely', '--stress', 'load-paths'])\n"
            "print(sorted(m for m in ('numpy', 'rtree', 'shapely', 'matplotlib', 'triclast.kernel', 'triclast.state')"
            " if m in sys.modules))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["[]"]


@pytest.mark.parametrize("name", triclast.__all__)
def test_every_public_name_is_there_and_is_its_modules_own(name):
    value = getattr(triclast, name)
    assert name in dir(triclast)
    home = getattr(value, "__module__", None)
    if home and home.startswith("triclast.") and name in vars(importlib.import_module(home)):
        assert getattr(importlib.import_module(home), name) is value


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        triclast.nope  # noqa: B018


def test_the_choices_are_the_engines():
    from triclast import choices
    from triclast.effects import loads
    from triclast.kernel import modes

    assert modes.MODES is choices.MODES and loads.STRESS_RULES is choices.STRESS_RULES
    assert set(modes.MODES) == {modes.make_kernel(m).name for m in modes.MODES}
