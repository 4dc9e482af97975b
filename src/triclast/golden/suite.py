"""The built-in suite of named golden scenes (``triclast golden --list``).

Hand-made hard cases (each exercises one rule an engine is likely to get
wrong), the default paper scene at a few short lengths, and small random
samples.  Every scene is small: the whole suite is generated and checked
in a few seconds.

Examples
--------
>>> names()[:3]
['slide-hypotenuse', 'corner-on-corner', 'wrap-around']
>>> sc = scene("corner-on-corner")
>>> sc.W, len(sc.triangles), sc.removal
(10, 8, False)
>>> scene("nope")
Traceback (most recent call last):
...
triclast.errors.SceneError: no built-in scene 'nope' (known: slide-hypotenuse, corner-on-corner, wrap-around, ..., random-5x3-backslash)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from triclast.errors import SceneError
from triclast.scene import Scene

# a triangle of a scene file's sample.triangles: {"p": [x, y], "q": ..., "r": ...}, ints or "num/den" strings
_Tri = dict[str, list[int | str]]

__all__ = ["SuiteScene", "SUITE", "names", "scene", "describe", "markdown_table"]


def _lower(i: int, j: int, pattern: str = "/") -> _Tri:
    """Lower half of square (i, j) as a scene triangle (R5)."""
    if pattern == "/":
        return {"p": [i + 1, j], "q": [i + 1, j + 1], "r": [i, j]}
    return {"p": [i, j], "q": [i + 1, j], "r": [i, j + 1]}


def _upper(i: int, j: int, pattern: str = "/") -> _Tri:
    if pattern == "/":
        return {"p": [i, j + 1], "q": [i, j], "r": [i + 1, j + 1]}
    return {"p": [i + 1, j + 1], "q": [i, j + 1], "r": [i + 1, j]}


def _ramp(x0: int, height: int, pattern: str) -> list[_Tri]:
    """A staircase of full squares capped by lower halves: a smooth 45-degree slope.

    "/" rises to the right from (x0, 0); "\\\\" falls to the right and reaches
    the floor at x0 + height.
    """
    out: list[_Tri] = []
    for k in range(height):
        col = x0 + k
        h = k if pattern == "/" else height - 1 - k
        for j in range(h):
            out += [_lower(col, j), _upper(col, j)]
        out.append(_lower(col, h, pattern))
    return out


def _moved(t: _Tri, dx: int | str, dy: int | str) -> _Tri:
    from fractions import Fraction

    def sh(p: list[int | str]) -> list[int | str]:
        return [str(Fraction(p[0]) + Fraction(dx)), str(Fraction(p[1]) + Fraction(dy))]

    return {k: sh(v) for k, v in t.items()}


def _falling_only(width: int, height: int, triangles: list[_Tri], seed: int = 0) -> Scene:
    scene: Scene = Scene.from_dict({
        "sample": {"width": width, "height": height, "triangles": triangles},
        "run": {"seed": seed, "iterations": 0},
        "effects": {"removal": False, "falling": True, "replenishment": False, "fracture": False},
    })
    return scene


def _slide() -> Scene:
    # two ramps; a unit triangle dropped on each lands on a corner and slides
    # the whole slope down to the floor (R7: sliding along an edge is free)
    tris = _ramp(0, 3, "/") + _ramp(8, 3, "\\")
    tris.append(_moved(_lower(2, 6), 0, 0))
    tris.append(_moved(_lower(8, 6, "\\"), 0, 0))
    # a third one lands half-way up the "/" slope, at a non-integer height
    tris.append(_moved(_lower(1, 5), "1/2", 0))
    return _falling_only(12, 4, tris, seed=0)


def _corner() -> Scene:
    tris = [
        _lower(0, 0), _upper(1, 1),          # corner on corner, interiors apart: falls past
        _upper(3, 0), _lower(4, 1),          # flat top meets flat bottom at one corner: falls past
        _lower(6, 0, "\\"), _upper(6, 1),    # corner on an apex: blocked down, free diagonally
        _lower(8, 0), _lower(8, 1, "\\"),    # apex on apex
    ]
    return _falling_only(10, 3, tris, seed=1)


def _wrap() -> Scene:
    # a falling-right ramp ending at x = W: the slider crosses the seam;
    # a second triangle is stored sticking out over x = W from the start
    tris = _ramp(1, 3, "\\")
    tris.append(_lower(1, 6, "\\"))
    tris.append(_moved(_lower(3, 7, "\\"), "1/2", 0))
    return _falling_only(4, 4, tris, seed=2)


@dataclass(frozen=True)
class SuiteScene:
    """One named scene of the suite: a description, the scene, its snapshot steps (None: defaults)."""

    name: str
    description: str
    make: Callable[[], Scene]
    steps: tuple[str, ...] | None = None

    def scene(self) -> Scene:
        return self.make()


def _solid(nx: int, ny: int, iterations: int, passes: int | None = None, seed: int = 0, pattern: str = "/",
           max_triangles: int | None = None, m: float = 3.0, a: float = 3.0) -> Callable[[], Scene]:
    def make() -> Scene:
        return Scene(nx=nx, ny=ny, pattern=pattern, seed=seed, iterations=iterations, passes=passes,
                     max_triangles=max_triangles, fracture=passes is not None or max_triangles is not None, m=m, a=a)

    return make


SUITE = {
    s.name: s
    for s in (
        SuiteScene("slide-hypotenuse", "unit triangles land on 45-degree slopes and slide their length to the floor, one from half-way up"
                   " (touching is not blocking, R7, R8)", _slide),
        SuiteScene("corner-on-corner", "corners meeting corners: falling past, blocked down but free diagonally, apex on apex (R7)",
                   _corner),
        SuiteScene("wrap-around", "a slide across the seam x = W, and a triangle stored sticking out over it (R3)", _wrap),
        SuiteScene("fragment-cascade", "a 3 x 3 sample, 6 iterations, crushed until it holds 120 triangles or more (it stops at 122):"
                   " generations down to 10, fragments falling into voids (R15-R18)",
                   _solid(3, 3, 6, seed=4, max_triangles=120)),
        SuiteScene("paper-20", "the paper's 10 x 10 sample: 20 iterations, 10 passes", _solid(10, 10, 20, passes=10)),
        SuiteScene("paper-100", "the paper's 10 x 10 sample: 100 iterations, 40 passes", _solid(10, 10, 100, passes=40)),
        SuiteScene("paper-300", "the paper's 10 x 10 sample: 300 iterations, 80 passes", _solid(10, 10, 300, passes=80)),
        SuiteScene("random-4x4-s0", "a 4 x 4 random sample, seed 0: 30 iterations, 30 passes", _solid(4, 4, 30, passes=30, seed=0)),
        SuiteScene("random-4x4-s1", "a 4 x 4 random sample, seed 1: 30 iterations, 30 passes", _solid(4, 4, 30, passes=30, seed=1)),
        SuiteScene("random-5x3-backslash", "a 5 x 3 sample of the backslash pattern, seed 3: 25 iterations, 30 passes",
                   _solid(5, 3, 25, passes=30, seed=3, pattern="\\")),
    )
}


def names() -> list[str]:
    """The suite's scene names, in listing order."""
    return list(SUITE)


def scene(name: str) -> Scene:
    """The Scene called *name*; SceneError naming the known ones otherwise."""
    s = SUITE.get(name)
    if s is None:
        raise SceneError(f"no built-in scene {name!r} (known: {', '.join(SUITE)})")
    return s.scene()


def describe(name: str) -> str:
    """The one-line description of the scene *name* (what it tests; ``triclast golden --list``)."""
    return SUITE[name].description


def markdown_table() -> str:
    """The suite as the Markdown table of docs/checking-an-engine.md (a test keeps the page equal to it).

    >>> print(markdown_table().splitlines()[2])  # doctest: +ELLIPSIS
    | `slide-hypotenuse` | unit triangles land on 45-degree slopes and slide ... (touching is not blocking, R7, R8) |
    """
    rows = ["| name | what it tests |", "|---|---|"]
    rows += [f"| `{s.name}` | {s.description} |" for s in SUITE.values()]
    return "\n".join(rows) + "\n"
