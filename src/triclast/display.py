"""Rich display in Jupyter: states, triangles and simulations show themselves as SVG.

:class:`~triclast.state.State`, :class:`~triclast.state.Tri` and
:class:`~triclast.simulation.Simulation` have ``_repr_svg_`` methods that
call :func:`state_svg`, :func:`tri_svg` and :func:`simulation_svg`; the
text ``repr`` of a simulation is :func:`simulation_text`.

The SVG is written by hand (no matplotlib, a few milliseconds for a
thousand triangles): one ``<polygon>`` per triangle and per visible
wrap-around image, shaded by generation, each with a ``<title>`` so that
hovering over a triangle in a notebook shows its id, generation and
exact vertices.  Its size is capped: above *max_vector* triangles the
picture is rasterised by matplotlib into a PNG embedded in the SVG, so a
sample of 50 000 triangles costs a notebook cell about as much as one of
5 000.  Coordinates are rounded to 0.01 pixel here, for drawing only.

Examples
--------
>>> from triclast.state import State
>>> svg = state_svg(State.solid(2, 1))
>>> svg.startswith("<svg") and svg.count("<polygon") >= 4
True
>>> "<title>triangle 0" in svg
True
"""

from __future__ import annotations

import base64
import io
from html import escape
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    # only for the type checker: this module imports no engine code (the names are spelled out in full in the
    # public signatures, so that the API reference links them without importing them)
    import collections.abc
    from fractions import Fraction

    import triclast.simulation
    import triclast.state
    from triclast.state import State, Tri

__all__ = [
    "MAX_VECTOR",
    "WIDTH",
    "generation_colour",
    "state_svg",
    "tri_svg",
    "simulation_svg",
    "simulation_text",
]

#: above this many triangles a picture is rasterised (a PNG inside the SVG)
MAX_VECTOR = 2000
#: default picture width in pixels
WIDTH = 480

# viridis at 10 stops: generation 0 is dark blue, later generations go to yellow
_PALETTE = ("#440154", "#482878", "#3e4989", "#31688e", "#26828e", "#1f9e89", "#35b779", "#6ece58", "#b5de2b", "#fde725")


def generation_colour(r: int, rmax: int | None = None) -> str:
    """The fill colour of generation *r* (viridis), spread over 0..*rmax* when given.

    Parameters
    ----------
    r : int
        The generation (R1).
    rmax : int, optional
        The highest generation shown: the ten colours then span 0..rmax;
        None gives generation r the r-th colour (the last for r >= 9).

    Returns
    -------
    str
        A ``#rrggbb`` colour.

    Examples
    --------
    >>> generation_colour(0), generation_colour(9), generation_colour(50)
    ('#440154', '#fde725', '#fde725')
    >>> generation_colour(2, rmax=2)
    '#fde725'
    """
    if rmax is not None and rmax > 0:
        k = round(r * (len(_PALETTE) - 1) / rmax)
    else:
        k = r
    return _PALETTE[max(0, min(len(_PALETTE) - 1, k))]


def _fq(v: Fraction) -> str:
    return str(v.numerator) if v.denominator == 1 else f"{v.numerator}/{v.denominator}"


def _tip(t: Tri) -> str:
    p, q, r = t.vertices()
    pts = " ".join(f"({_fq(a)}, {_fq(b)})" for a, b in (p, q, r))
    cons = ""
    if t.cons is not None:
        cons = "; rests on " + ", ".join(f"{n} {'floor' if c < 0 else c}" for n, c in zip("DLR", t.cons))
    return escape(f"triangle {t.id}, generation {t.r}: {pts}{cons}")


#: a triangle's three vertices as floats, for drawing
_XY = tuple[tuple[float, float], tuple[float, float], tuple[float, float]]


class _Canvas:
    """Model coordinates [x0, x1] x [y0, y1] onto pixels (y up)."""

    def __init__(self, x0: float, y0: float, x1: float, y1: float, width: int) -> None:
        self.x0, self.y1 = x0, y1
        self.k = width / (x1 - x0)
        self.w = width
        self.h = max(1.0, (y1 - y0) * self.k)

    def pt(self, x: float, y: float) -> str:
        return f"{(x - self.x0) * self.k:.2f},{(self.y1 - y) * self.k:.2f}"

    def poly(self, xy: collections.abc.Iterable[tuple[float, float]], attrs: str, tip: str | None = None) -> str:
        pts = " ".join(self.pt(x, y) for x, y in xy)
        body = f"<title>{tip}</title>" if tip else ""
        return f'<polygon points="{pts}" {attrs}>{body}</polygon>' if body else f'<polygon points="{pts}" {attrs}/>'


class _Per:
    """``n * _Per(one)`` is ``n / one``, correctly rounded at any scale (``1.0 / 2**S`` overflows past S = 1023).

    >>> 3 * _Per(2**3000) == 3 / 2**3000, 2**3001 * _Per(2**3000)
    (True, 2.0)
    """

    __slots__ = ("one",)

    def __init__(self, one: int) -> None:
        self.one = one

    def __rmul__(self, n: int) -> float:
        return n / self.one


def _float_xy(t: Tri, inv: _Per, ox: float = 0.0) -> _XY:
    c = t.c
    return ((c[0] * inv + ox, c[1] * inv), (c[2] * inv + ox, c[3] * inv), (c[4] * inv + ox, c[5] * inv))


def _images(state: State, t: Tri, inv: _Per, x0: float, x1: float) -> list[_XY]:
    """Float vertices of every image of *t* that shows in [x0, x1]."""
    w = state.W
    s = t.s
    lo, hi = s[0] * inv, s[1] * inv
    out: list[_XY] = []
    for k in (-2, -1, 0, 1, 2):
        if lo + k * w < x1 and hi + k * w > x0:
            out.append(_float_xy(t, inv, k * w))
    return out


def _svg_open(cv: _Canvas, below: float = 0) -> str:
    """The <svg> element for the canvas plus *below* pixels of caption."""
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{cv.w:.0f}" height="{cv.h + below:.0f}" '
            f'viewBox="0 0 {cv.w:.2f} {cv.h + below:.2f}" font-family="sans-serif">')


def _fill(t: Tri, highlight: collections.abc.Collection[int], color_by: str | None, rmax: int) -> tuple[str, float]:
    """A triangle's fill colour and opacity, the same in the vector and the rasterised picture."""
    if t.id in highlight:
        return "#d62728", 1.0
    if color_by == "generation":
        return generation_colour(t.r, rmax if rmax >= len(_PALETTE) else None), 0.6
    return "#bfbfbf", 1.0


def _raster(state: State, width: int, color_by: str | None, highlight: collections.abc.Collection[int]) -> bytes:
    """PNG bytes of the whole sample, drawn as the vector picture is (same fills, same images), for big samples.

    A bare Figure on an Agg canvas and one PolyCollection: pyplot and the notebook's backend are left alone.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import to_rgba
    from matplotlib.figure import Figure

    top = max(state.H, state.top() / state.one)
    dpi = 100
    fig = Figure(figsize=(width / dpi, max(0.5, width / dpi * top / state.W)), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, state.W)
    ax.set_ylim(0, top)
    ax.set_axis_off()
    inv = _Per(state.one)
    rmax = max((t.r for t in state), default=0)
    polys: list[_XY] = []
    faces: list[tuple[float, float, float, float]] = []
    for t in state:
        face = to_rgba(*_fill(t, highlight, color_by, rmax))
        for xy in _images(state, t, inv, 0.0, float(state.W)):
            polys.append(xy)
            faces.append(face)
    ax.add_collection(PolyCollection(polys, facecolors=faces, edgecolors="k",
                                     linewidths=0.0 if len(state) > 20000 else 0.1))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def state_svg(state: triclast.state.State, width: int = WIDTH, highlight: collections.abc.Iterable[int] = (),
              labels: bool | None = None, caption: str | None = None, max_vector: int = MAX_VECTOR,
              color_by: str | None = "generation") -> str:
    """The sample as an SVG string: [0, W] x [0, max(H, top)] with the wrap-around images.

    Parameters
    ----------
    state : State
    width : int
        Width in pixels.
    highlight : iterable of int
        Ids drawn in red.
    labels : bool, optional
        Write the ids on the triangles; default: when there are at most 80.
    caption : str, optional
        A line of text under the picture.
    max_vector : int
        Above this many triangles the sample is rasterised (a PNG inside
        the SVG, whose size no longer grows with the count).
    color_by : {"generation", None}
        Shade by generation, or plain grey.

    Returns
    -------
    str

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(4, 2)
    >>> svg = state_svg(st, highlight=[3], caption="two rows")
    >>> svg.count('fill="#d62728"'), "two rows" in svg
    (1, True)
    >>> big = state_svg(st, max_vector=4)      # 16 triangles > 4: rasterised
    >>> "<polygon" in big, "data:image/png;base64," in big
    (False, True)
    """
    hl = set(highlight)
    n = len(state)
    top = max(state.H, state.top() / state.one)
    cv = _Canvas(0.0, 0.0, float(state.W), float(top), width)
    cap_h = 16 if caption else 0
    out = [_svg_open(cv, cap_h)]
    if n > max_vector:
        png = base64.b64encode(_raster(state, int(width), color_by, hl)).decode("ascii")
        out.append(f'<image x="0" y="0" width="{cv.w:.2f}" height="{cv.h:.2f}" preserveAspectRatio="none" '
                   f'href="data:image/png;base64,{png}"/>')
    else:
        inv = _Per(state.one)
        rmax = max((t.r for t in state), default=0)
        out.append(f'<defs><clipPath id="dom"><rect x="0" y="0" width="{cv.w:.2f}" height="{cv.h:.2f}"/></clipPath></defs>'
                   )
        out.append(f'<rect x="0" y="0" width="100%" height="{cv.h:.2f}" fill="white"/>')
        out.append('<g clip-path="url(#dom)" stroke="black" stroke-width="0.5" stroke-linejoin="round">')
        show = (n <= 80) if labels is None else labels
        texts = []
        for t in state:
            colour, opacity = _fill(t, hl, color_by, rmax)
            fill = f'fill="{colour}"' + (f' fill-opacity="{opacity}"' if opacity < 1 else "")
            tip = _tip(t)
            for xy in _images(state, t, inv, 0.0, float(state.W)):
                out.append(cv.poly(xy, fill, tip))
                if show:
                    cx = sum(p[0] for p in xy) / 3
                    cy = sum(p[1] for p in xy) / 3
                    if 0 <= cx <= state.W:
                        texts.append(f'<text x="{(cx - cv.x0) * cv.k:.1f}" y="{(cv.y1 - cy) * cv.k:.1f}" '
                                     f'font-size="9" text-anchor="middle" dominant-baseline="middle" fill="white" '
                                     f'stroke="none">{t.id}</text>')
        out.append("</g>")
        out.extend(texts)
    # the sample region [0, W] x [0, H] of R12/R13
    out.append(f'<rect x="0" y="{(cv.y1 - state.H) * cv.k:.2f}" width="{cv.w:.2f}" height="{state.H * cv.k:.2f}" '
               f'fill="none" stroke="#666" stroke-dasharray="4 3" stroke-width="0.8"/>')
    if caption:
        out.append(f'<text x="4" y="{cv.h + 12:.1f}" font-size="11">{escape(caption)}</text>')
    out.append("</svg>")
    return "".join(out)


def tri_svg(tri: triclast.state.Tri, width: int = 280, margin: float | None = None) -> str:
    """One triangle in its neighbourhood: it in gold, what it rests on in red, the rest grey.

    The window is the triangle's box grown by *margin* (default one leg,
    at least 1/2) on every side; a caption gives the id, the generation,
    the exact vertices and the recorded constraints (R9).

    Parameters
    ----------
    tri : Tri
        The triangle (its state is read for the neighbourhood).
    width : int
        The picture's width in pixels.
    margin : float, optional
        The window's margin around the triangle, in d0.

    Returns
    -------
    str
        An SVG document.

    Examples
    --------
    >>> from triclast.state import State
    >>> st = State.solid(3, 2)
    >>> st[7].cons = (1, 3, 1)                # as R9 would record them
    >>> svg = tri_svg(st[7])
    >>> svg.count('fill="#ffd700"'), svg.count('fill="#f4a6a6"')
    (1, 2)
    >>> "rests on D 1, L 3, R 1" in svg
    True
    """
    st = tri._state
    inv = _Per(st.one)
    s = tri.s
    g = margin if margin is not None else max(0.5, tri.leg)
    x0, x1, y0, y1 = s[0] * inv - g, s[1] * inv + g, max(0.0, s[2] * inv - g), s[3] * inv + g
    cv = _Canvas(x0, y0, x1, y1, width)
    lines = [f"triangle {tri.id}, generation {tri.r}, leg {tri.leg:g}"]
    p, q, r = tri.vertices()
    lines.append("P=({}, {}) Q=({}, {}) R=({}, {})".format(*(_fq(v) for pt in (p, q, r) for v in pt)))
    cons: set[int] = set()
    if tri.cons is not None:
        cons = {c for c in tri.cons if c >= 0}
        lines.append("rests on " + ", ".join(f"{n} {'floor' if c < 0 else c}" for n, c in zip("DLR", tri.cons)))
    else:
        lines.append("constraints not recorded")
    cap_h = 14 * len(lines) + 4
    out = [_svg_open(cv, cap_h),
           f'<defs><clipPath id="win{tri.id}"><rect x="0" y="0" width="{cv.w:.2f}" height="{cv.h:.2f}"/></clipPath></defs>',
           f'<rect x="0" y="0" width="{cv.w:.2f}" height="{cv.h:.2f}" fill="white" stroke="#999"/>',
           f'<g clip-path="url(#win{tri.id})" stroke="black" stroke-width="0.8" stroke-linejoin="round">']
    one = st.one
    box = (int((x0 - 1) * one), int(y0 * one) - 1, int((x1 + 1) * one) + 1, int((y1 + 1) * one) + 1)
    for b, ox in st.neighbours(box):
        xy = _float_xy(b, inv, ox * inv)
        if b is tri and ox == 0:
            continue
        bs = b.s
        # of a constraint, only the image that touches the triangle is red
        touches = bs[0] + ox <= s[1] and s[0] <= bs[1] + ox and bs[2] <= s[3] and s[2] <= bs[3]
        fill = 'fill="#f4a6a6"' if b.id in cons and touches else 'fill="#d9d9d9"'
        out.append(cv.poly(xy, fill, _tip(b)))
        cx, cy = sum(pt[0] for pt in xy) / 3, sum(pt[1] for pt in xy) / 3
        out.append(f'<text x="{(cx - x0) * cv.k:.1f}" y="{(y1 - cy) * cv.k:.1f}" font-size="10" '
                   f'text-anchor="middle" dominant-baseline="middle" stroke="none">{b.id}</text>')
    out.append(cv.poly(_float_xy(tri, inv), 'fill="#ffd700"', _tip(tri)))
    xy = _float_xy(tri, inv)
    cx, cy = sum(pt[0] for pt in xy) / 3, sum(pt[1] for pt in xy) / 3
    out.append(f'<text x="{(cx - x0) * cv.k:.1f}" y="{(y1 - cy) * cv.k:.1f}" font-size="11" font-weight="bold" '
               f'text-anchor="middle" dominant-baseline="middle" stroke="none">{tri.id}</text>')
    out.append("</g>")
    if y0 == 0:
        out.append(f'<line x1="0" y1="{cv.h:.2f}" x2="{cv.w:.2f}" y2="{cv.h:.2f}" stroke="#5a3" stroke-width="3"/>')
    for i, line in enumerate(lines):
        out.append(f'<text x="4" y="{cv.h + 14 * (i + 1):.1f}" font-size="11">{escape(line)}</text>')
    out.append("</svg>")
    return "".join(out)


def _fracture_text(sim: triclast.simulation.Simulation) -> str:
    fr = sim.effect("fracture")
    if fr is None:
        return ""
    stress = getattr(fr, "stress", None)
    passes = getattr(fr, "passes", 0)
    s = "not yet known" if stress is None else f"{stress:.6g}"
    return f", pass {passes}, stress {s}"


def simulation_text(sim: triclast.simulation.Simulation) -> str:
    """A short text summary: triangles, iteration, pass and stress when fracturing, draws, effects.

    Parameters
    ----------
    sim : Simulation
        The simulation.

    Returns
    -------
    str
        One line, ``<Simulation ...>`` (the simulation's ``repr``).

    Examples
    --------
    >>> from triclast.state import State
    >>> from triclast.effects import Falling
    >>> from triclast.simulation import Simulation
    >>> simulation_text(Simulation(State.solid(2, 2), effects=[Falling()]))
    '<Simulation 8 triangles, iteration 0, draws 0, unstable 0; falling>'
    """
    names = ", ".join(e.name for e in sim.effects) or "no effects"
    return (f"<Simulation {len(sim.state)} triangles, iteration {sim.iteration}{_fracture_text(sim)}, "
            f"draws {sim.stream.drawn}, unstable {len(sim.state.unstable)}; {names}>")


def simulation_svg(sim: triclast.simulation.Simulation, width: int = WIDTH, max_vector: int = MAX_VECTOR) -> str:
    """The simulation's sample (:func:`state_svg`) with its summary as the caption.

    Parameters
    ----------
    sim : Simulation
        The simulation.
    width : int
        The picture's width in pixels.
    max_vector : int
        Above this many triangles the picture is rasterised (see the module
        docstring).

    Returns
    -------
    str
        An SVG document.

    Examples
    --------
    >>> from triclast.state import State
    >>> from triclast.simulation import Simulation
    >>> "iteration 0" in simulation_svg(Simulation(State.solid(2, 2)))
    True
    """
    caption = f"{len(sim.state)} triangles, iteration {sim.iteration}{_fracture_text(sim)}, draws {sim.stream.drawn}"
    return state_svg(sim.state, width=width, caption=caption, max_vector=max_vector)
