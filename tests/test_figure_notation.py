"""Every figure of `triclast paper` writes its formulas in mathtext, one notation (issue 26): no ASCII maths.

What is checked is every text the figures hold as they are saved (titles,
axis labels, tick labels, legends, annotations): outside ``$...$`` none
holds an ASCII formula (``^``, ``exp(``, ``>=``, ``sigma0``, ``d^-D``,
``N(>= d)``, ``2^(-r/2)``), and a σ, d0 or e0 written as a symbol with a
subscript is maths (``$\\sigma_0$``, not ``σ0``).
"""

import re

import pytest

from triclast.cli import main

SMALL = ["--nx", "4", "--ny", "4", "--iterations", "20", "--passes", "12", "--m", "3", "--a", "3",
         "--fig4-iterations", "200", "--fig4-period", "100", "--quiet"]

# ASCII maths, outside $...$
ASCII = [r"\^", r"\bexp\(", r">=", r"<=", r"\bsigma", r"\bsqrt\(", r"σ[0-9a-z]\b", r"\bd0\b", r"\be0\b", r"\bd_r\b",
         r"\bB_r\b", r"N\(>"]


def texts(fig):
    import matplotlib.text

    return [t.get_text() for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and t.get_text().strip()]


def outside_maths(text):
    # mathtext is whatever sits between unescaped dollars
    return "".join(re.split(r"(?<!\\)\$.*?(?<!\\)\$", text))


@pytest.fixture(scope="module")
def figure_texts(tmp_path_factory):
    import triclast.paper.run as run

    seen = {}
    keep = run.save_figure

    def collect(folder, ax, name, caption, svg, dpi=None, png_caption=False):
        seen[name] = texts(ax.get_figure(root=True))
        keep(folder, ax, name, caption, svg, dpi, png_caption=png_caption)

    mp = pytest.MonkeyPatch()
    mp.setattr(run, "save_figure", collect)
    try:
        out = tmp_path_factory.mktemp("notation") / "paper"
        assert main(["paper", *SMALL, "--out", str(out)]) == 0
    finally:
        mp.undo()
    return seen


def test_every_figure_is_seen(figure_texts):
    assert len(figure_texts) == 18 and all(figure_texts.values())


def test_no_figure_writes_a_formula_in_ascii(figure_texts):
    bad = [(name, t) for name, ts in figure_texts.items() for t in ts
           if any(re.search(p, outside_maths(t)) for p in ASCII)]
    assert not bad, f"ASCII maths in the figures (write it as mathtext, $...$): {bad}"


def test_the_check_sees_ascii_maths():
    # the patterns above catch what the figures used to write
    for old in ("P_s = exp(-(σ/σ0)^m)", "N(>= d) ~ d^-D", "leg 2^(-r/2)", "e - e0", "B_r d_r", "y/d0"):
        assert any(re.search(p, outside_maths(old)) for p in ASCII), old
    for new in (r"$P_s = \exp(-(\sigma/\sigma_0)^m)$", r"$e - e_0$", r"height $y/d_0$", "2083 triangles"):
        assert not any(re.search(p, outside_maths(new)) for p in ASCII), new
