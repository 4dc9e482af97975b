"""Small writers shared by the stages of the paper reproduction (tables, figures, exact numbers as text)."""

from __future__ import annotations

from triclast.io import write_atomic

__all__ = ["frac", "write_csv", "save_figure", "write_curve"]


def frac(f):
    """An exact Fraction as 'num/den' (None stays None)."""
    return None if f is None else f"{f.numerator}/{f.denominator}"


def write_csv(path, header, rows):
    write_atomic(path, "\n".join([",".join(header)] + [",".join(str(v) for v in r) for r in rows]) + "\n")


def save_figure(folder, ax, name, caption, svg, dpi=None):
    """``name.png`` in *folder* (and ``name.svg`` with *svg*), the caption under the picture.

    *dpi*: the PNG's resolution (default 150; figure 8, whose smallest
    fragments have legs of a few hundredths of d0, asks for 300).
    """
    from triclast import plot

    if svg:
        plot.save(ax.figure, folder.file(f"{name}.svg"), caption=caption, close=False)
        caption = None  # already on the figure
    plot.save(ax.figure, folder.file(f"{name}.png"), caption=caption, dpi=dpi or 150)


def write_curve(folder, curve):
    """compression.csv: one row per completed level, with the fractures by generation."""
    gens = sorted({r for p in curve for r in p["by_generation"]})
    head = ["level", "pass", "stress", "void_ratio", "void_ratio_exact", "triangles", "fractures", "passes"] + [f"fractures_r{r}" for r in gens]
    rows = []
    for p in curve:
        rows.append([p["level"], p["pass"], repr(p["stress"]), repr(float(p["void_ratio"])), frac(p["void_ratio"]),
                     p["triangles"], p["fractures"], p["passes"]] + [p["by_generation"].get(r, 0) for r in gens])
    write_csv(folder.file("compression.csv"), head, rows)


def fmt_g(v, spec):
    """A number for a caption or a message; a run that stopped before its first pass has no stress yet."""
    return "not reached (no pass ran)" if v is None else format(v, spec)
