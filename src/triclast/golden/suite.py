"""The built-in suite of named golden scenes (``triclast golden --list``).

Hand-made hard cases (each exercises one rule an engine is likely to get
wrong), the default paper scene at a few short lengths, small random
samples, and sets built to catch the mistakes a suite of random samples
lets through (the kill matrix of docs/checking-an-engine.md): diagonal
choices with both sides free (R8), gaps just inside and just outside the
contact tolerance (R15), coordinates and splits beyond float64 (R2, R4),
removal draws where float64's ``u * n`` rounds up past R12's exact index
(on a scripted stream), and a pass exactly at R18's 2 % limit.  Every
scene is small: the whole suite is generated and checked in a few
seconds.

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
triclast.errors.SceneError: no built-in scene 'nope' (known: slide-hypotenuse, corner-on-corner, wrap-around, ..., ramp-boundary-backslash)
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING

from triclast.errors import SceneError
from triclast.rng import ReplayStream, Stream
from triclast.scene import Scene

if TYPE_CHECKING:
    from triclast.golden.format import Manifest
    from triclast.simulation import Simulation

# a triangle of a scene file's sample.triangles: {"p": [x, y], "q": ..., "r": ...}, ints or "num/den" strings
_Tri = dict[str, list[int | str]]

__all__ = ["SuiteScene", "SUITE", "names", "scene", "describe", "markdown_table", "generate", "RoundingRemovals",
           "rounding_removal"]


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


def _moved(t: _Tri, dx: int | str | Fraction, dy: int | str | Fraction) -> _Tri:
    def sh(p: list[int | str]) -> list[int | str]:
        return [str(Fraction(p[0]) + Fraction(dx)), str(Fraction(p[1]) + Fraction(dy))]

    return {k: sh(v) for k, v in t.items()}


def _tri(p: tuple[Fraction, Fraction], q: tuple[Fraction, Fraction], r: tuple[Fraction, Fraction]) -> _Tri:
    return {k: [str(v[0]), str(v[1])] for k, v in (("p", p), ("q", q), ("r", r))}


def _facing(x: Fraction, gap: Fraction, left: Fraction = Fraction(1), right: Fraction = Fraction(1)) -> list[_Tri]:
    """Two triangles on the floor, vertical legs facing across *gap*: a "/" lower half of side *left* at x, and
    a "\\" lower half of side *right* after the gap (edge to edge at distance *gap*)."""
    a = x + left
    b = a + gap
    return [_tri((a, Fraction(0)), (a, left), (x, Fraction(0))), _tri((b, Fraction(0)), (b + right, Fraction(0)), (b, right))]


def _diagonal_pair(x: Fraction, offset: Fraction) -> list[_Tri]:
    """A "/" lower unit half at [x, x+1] and a "/" upper one *offset* to its left: hypotenuses parallel, at distance
    offset / sqrt(2) (R15 squares it: offset**2 / 2)."""
    one, zero = Fraction(1), Fraction(0)
    return [_tri((x + one, zero), (x + one, one), (x, zero)), _tri((x - offset, one), (x - offset, zero), (x + one - offset, one))]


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


def _towers(xs: Iterable[int], height: int, fallers: int, mirror: bool) -> list[_Tri]:
    """Columns of full squares capped by a lower half whose apex is a corner (R5's "\\" half; "/" mirrored), and
    fallers above each: a faller lands corner on apex, blocked below and free on both diagonals (R7, R8)."""
    cap, fall = ("/", "\\") if mirror else ("\\", "/")
    out: list[_Tri] = []
    for i in xs:
        for j in range(height):
            out += [_lower(i, j), _upper(i, j)]
        out.append(_lower(i, height, cap))
    for k in range(fallers):
        for i in xs:
            out.append(_upper(i, height + 1 + 2 * k, fall))
    return out


def _hand_made(width: int, height: int, triangles: list[_Tri], seed: int, *, fracture: dict[str, object] | None = None,
               iterations: int = 0, removal: bool = False, replenishment: bool = False) -> Scene:
    d: dict[str, dict[str, object]] = {
        "sample": {"width": width, "height": height, "triangles": triangles},
        "run": {"seed": seed, "iterations": iterations},
        "effects": {"removal": removal, "falling": True, "replenishment": replenishment, "fracture": fracture is not None},
    }
    if fracture is not None:
        d["fracture"] = {"m": 3.0, "a": 3.0, **fracture}
    scene: Scene = Scene.from_dict(d)
    return scene


def _both_sides(mirror: bool, seed: int) -> Callable[[], Scene]:
    def make() -> Scene:
        return _hand_made(16, 24, _towers((2, 10), 6, 8, mirror), seed)

    return make


# gaps against R15's tolerance eps * min(d) = 1/10**6 for unit triangles (d = 1), half of it for d = 1/2
_BELOW = Fraction(1, 2**20)            # 9.54e-7: in contact
_ABOVE = Fraction(17, 2**24)           # 1.013e-6: not in contact
_TENFOLD = Fraction(1, 2**17)          # 7.63e-6: in contact only for a tolerance ten times too large
_HALF_BELOW = Fraction(1, 2**21)       # 4.77e-7: in contact with a triangle of d = 1/2, not with eps d**2 = 2.5e-7
_DIAG_BELOW = Fraction(23, 2**24)      # hypotenuses at 9.69e-7
_DIAG_ABOVE = Fraction(24, 2**24)      # hypotenuses at 1.011e-6


def _tolerance_gaps() -> Scene:
    half = Fraction(1, 2)
    tris: list[_Tri] = []
    x = Fraction(2)
    for gap, left, right in ((_BELOW, 1, 1), (_ABOVE, 1, 1), (_TENFOLD, 1, 1), (_HALF_BELOW, 1, half), (_BELOW, half, 1)):
        tris += _facing(x, gap, Fraction(left), Fraction(right))
        x += 4
    for offset in (_DIAG_BELOW, _DIAG_ABOVE):
        tris += _diagonal_pair(x + 1, offset)
        x += 4
    width = int(x) + 2
    # across the seam: the corner of a "/" half just right of x = 0 meets the corner of a "\\" half ending at
    # x = W only through its image one period over (R3, R15)
    one, zero = Fraction(1), Fraction(0)
    tris += [_tri((1 + _BELOW, zero), (1 + _BELOW, one), (_BELOW, zero)),
             _tri((Fraction(width - 1), zero), (Fraction(width), zero), (Fraction(width - 1), one))]
    return _hand_made(width, 3, tris, 0, fracture={"passes": 3})


def _tolerance_blocks() -> Scene:
    # blocks of two full squares on the floor, side by side at gaps below, above and ten times the tolerance:
    # the facing triangles' C (and so C_eff, their stress and Pf) depends on which gaps are contacts
    tris: list[_Tri] = []
    shift = Fraction(0)
    for x, gap in enumerate((Fraction(0), _BELOW, _ABOVE, _TENFOLD)):
        shift += gap
        tris += [_moved(h(2 * x + i, j), shift, 0) for j in range(2) for i in range(2) for h in (_lower, _upper)]
    return _hand_made(9, 3, tris, 2, fracture={"passes": 6})


_DEEP = Fraction(1, 2**60)


def _deep_fracture() -> Scene:
    # a part-solid block offset by 2**-60, two triangles above it offset further: every coordinate needs more than
    # float64's 53 bits, and so does every split's midpoint and every fall
    tris = [_moved(h(i, j), _DEEP, 0) for j in range(2) for i in range(4) if (i, j) != (1, 1) for h in (_lower, _upper)]
    tris += [_moved(_upper(1, 3), 3 * _DEEP, 0), _moved(_lower(2, 3, "\\"), 5 * _DEEP, 0)]
    return _hand_made(4, 4, tris, 7, fracture={"max_triangles": 60})


def _deep_fracture_random() -> Scene:
    # the solid 3 x 3 array offset by 3 * 2**-70, loosened and crushed: deep fragments fall among integer fresh rows
    eps = Fraction(3, 2**70)
    tris = [_moved(h(i, j), eps, 0) for j in range(3) for i in range(3) for h in (_lower, _upper)]
    return _hand_made(3, 3, tris, 4, fracture={"max_triangles": 80}, iterations=6, removal=True, replenishment=True)


def _deep_fractions() -> Scene:
    # examples/engine-author/deep-fractions.toml (a test keeps the two equal)
    big = 2**100
    def f(n: int) -> str:
        return f"{n}/{big}"

    tris = [
        {"p": ["1", "0"], "q": ["1", "1"], "r": ["0", "0"]},
        {"p": [f(big // 2 + 1), "3"], "q": [f(big // 2 + 1), "7/2"], "r": [f(1), "3"]},
        {"p": [f(5 * big // 2 + 1), "2"], "q": [f(5 * big // 2 + 1), "5/2"], "r": [f(2 * big + 1), "2"]},
        {"p": [f(2 * big + 3), "3"], "q": [f(5 * big // 2 + 3), "3"], "r": [f(2 * big + 3), "7/2"]},
        {"p": [f(7 * big // 2 + 5), "5"], "q": [f(9 * big // 2 + 5), "5"], "r": [f(7 * big // 2 + 5), "6"]},
    ]
    scene: Scene = Scene.from_dict({
        "sample": {"width": 4, "height": 4, "triangles": tris},
        "run": {"seed": 5, "iterations": 0},
        "effects": {"removal": False, "replenishment": False, "fracture": False},
    })
    return scene


def _refill(width: int, height: int, triangles: list[_Tri], seed: int, pattern: str) -> Callable[[], Scene]:
    def make() -> Scene:
        sc = _hand_made(width, height, triangles, seed, iterations=4, removal=True, replenishment=True)
        return sc.replace(pattern=pattern)

    return make


def rounding_removal(b: int, n: int) -> int:
    """A 53-bit draw near *b* whose removal index among *n* triangles is one that float64 gets wrong.

    R12's index is ``k = (b n) >> 53``; ``floor(u * n)`` in float64 rounds
    the product to 53 bits and, for some b, up to ``k + 1``.  The draw
    returned is the largest b' with ``(b' n) >> 53 = k'`` for the k' nearest
    to b's own index at which the float product rounds up (b itself when
    there is none: n a power of two).

    Parameters
    ----------
    b : int
        A 53-bit draw (R14).
    n : int
        The triangles present, among which the draw picks one to remove (R12).

    Returns
    -------
    int
        A 53-bit draw whose exact index ``(b' n) >> 53`` is not ``floor(u n)`` in float64.

    Examples
    --------
    >>> b = rounding_removal(0, 3); b, (b * 3) >> 53, int(b * 2.0**-53 * 3)
    (6004799503160661, 1, 2)
    """
    k0 = (b * n) >> 53
    for dk in range(n):
        for k in (k0 - dk, k0 + dk):
            if 0 <= k < n:
                c = (((k + 1) << 53) - 1) // n  # the largest draw whose exact index is k
                if int(c * 2.0**-53 * n) != k:
                    return c
    return b


class RoundingRemovals(ReplayStream):
    """A scripted stream: PCG64's draws from *seed*, except that every removal draw is :func:`rounding_removal`'s.

    The golden set it records runs on no PCG64 stream (golden.json's
    ``pcg64`` is null): an engine takes its draws from the tape.  It is the
    suite's way to hold removals where ``floor(u * n)`` in float64 is not
    R12's index, which no seed gives (about one draw in 2**45).

    Parameters
    ----------
    seed : int
        The PCG64 seed of every other draw (R14).
    tape : bool
        Record every draw handed out (the golden set's tape).

    Examples
    --------
    >>> s = RoundingRemovals(6, tape=True)
    >>> b = s.bits("remove", 3)
    >>> (b * 3) >> 53 != int(b * 2.0**-53 * 3), s.drawn, s.tape[0][2:]
    (True, 1, ['remove', 3])
    """

    def __init__(self, seed: int, *, tape: bool = False) -> None:
        super().__init__((), tape=tape)
        self._pcg = Stream(seed)

    def bits(self, purpose: str, subject: int | None) -> int:
        """The next draw: PCG64's, or for a removal among *subject* triangles :func:`rounding_removal`'s near it.

        Parameters
        ----------
        purpose : str
            What the draw is for (``remove``, ``diagonal``, ``fracture``; R14).
        subject : int or None
            For a removal, the triangles present; else the triangle's id.

        Returns
        -------
        int
            A 53-bit draw, recorded on the tape and told to the listeners.

        Examples
        --------
        >>> s = RoundingRemovals(6)
        >>> s.bits("diagonal", 4) == Stream(6).bits("diagonal", 4)   # only removals are scripted
        True
        """
        b = self._pcg.bits(purpose, subject)
        if purpose == "remove" and subject:
            b = rounding_removal(b, subject)
        self.drawn += 1
        if self.tape is not None:
            self.tape.append([self.drawn - 1, b, purpose, subject])
        for fn in self._listeners:
            fn(self.drawn - 1, b, purpose, subject)
        return b


@dataclass(frozen=True)
class SuiteScene:
    """One named scene of the suite: a description, the scene, its snapshot steps (None: defaults).

    Parameters
    ----------
    name : str
        The set's name (``triclast golden --suite NAME``).
    description : str
        What it tests, one line (``triclast golden --list``).
    make : callable
        Builds the scene, with no argument.
    steps : tuple of str or None
        Its snapshot steps; None: :func:`triclast.golden.format.default_steps`.
    stream : callable or None
        The stream of a set that does not run on the scene's PCG64 seed
        (a scripted one), from its scene; None: PCG64.

    Examples
    --------
    >>> s = SUITE["rounding-removals"]
    >>> s.scene().nx, type(s.simulation().stream).__name__, SUITE["wrap-around"].simulation()
    (3, 'RoundingRemovals', None)
    """

    name: str
    description: str
    make: Callable[[], Scene]
    steps: tuple[str, ...] | None = None
    #: the stream of a set that does not run on the scene's PCG64 seed (a scripted one), from its scene
    stream: Callable[[Scene], Stream] | None = None

    def scene(self) -> Scene:
        """A new Scene of this set.

        Returns
        -------
        triclast.scene.Scene
            ``make()``'s scene.

        Examples
        --------
        >>> SUITE["paper-20"].scene().iterations
        20
        """
        return self.make()

    def simulation(self, scene: Scene | None = None) -> Simulation | None:
        """The simulation its golden set records (of *scene*, default its own), or None: the scene's own, on PCG64.

        Parameters
        ----------
        scene : triclast.scene.Scene or None
            The scene to run on the set's stream; None: its own.

        Returns
        -------
        triclast.simulation.Simulation or None
            The scene's simulation on the set's scripted stream, events and tape on; None when the set runs on PCG64.

        Examples
        --------
        >>> sim = SUITE["rounding-removals"].simulation()
        >>> len(sim.state), SUITE["paper-20"].simulation() is None
        (18, True)
        """
        if self.stream is None:
            return None
        sc = self.scene() if scene is None else scene
        return sc.build_simulation(events=True, tape=True, stream=self.stream(sc))


def _rounding(scene: Scene) -> Stream:
    return RoundingRemovals(scene.seed, tape=True)


def _solid(nx: int, ny: int, iterations: int, passes: int | None = None, seed: int = 0, pattern: str = "/",
           max_triangles: int | None = None, m: float = 3.0, a: float = 3.0) -> Callable[[], Scene]:
    def make() -> Scene:
        return Scene(nx=nx, ny=ny, pattern=pattern, seed=seed, iterations=iterations, passes=passes,
                     max_triangles=max_triangles, fracture=passes is not None or max_triangles is not None, m=m, a=a)

    return make


#: the built-in suite, name -> :class:`SuiteScene`, in listing order (``triclast golden --list``)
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
        SuiteScene("both-sides-free", "towers capped by an apex, fallers landing corner on apex, blocked below and free on both"
                   " diagonals, so that R8's draw alone picks the side: 16 diagonal draws with both L and R free (R7, R8)",
                   _both_sides(False, 0)),
        SuiteScene("both-sides-free-mirror", "the mirror image of both-sides-free, seed 1: 16 diagonal draws with both L and R"
                   " free (R7, R8)", _both_sides(True, 1)),
        SuiteScene("tolerance-gaps", "pairs of triangles on the floor at gaps just inside and just outside R15's tolerance,"
                   " at ten times it, between a unit triangle and a half one, along facing hypotenuses and across the seam"
                   " x = W: C at every fracture draw (R15); 3 passes", _tolerance_gaps),
        SuiteScene("tolerance-blocks", "blocks of full squares side by side at gaps just inside, just outside and at ten times"
                   " R15's tolerance, so that C_eff, the stress and Pf of their facing triangles hang on it (R15-R17);"
                   " 6 passes", _tolerance_blocks),
        SuiteScene("deep-fractions", "examples/engine-author/deep-fractions.toml: coordinates with denominators beyond"
                   " any machine integer, a fall that stops head-on against a hypotenuse, a triangle over the seam (R2, R3)",
                   _deep_fractions),
        SuiteScene("deep-fracture", "a block offset from the integers by less than float64 resolves, crushed until it holds"
                   " 60 triangles or more (it stops at 61): every split's children and every fall need exact"
                   " coordinates (R2, R4)", _deep_fracture),
        SuiteScene("deep-fracture-random", "the solid 3 x 3 array offset by less than float64 resolves, loosened for 6"
                   " iterations and crushed until it holds 80 triangles or more (it stops at 81): deep fragments falling"
                   " among integer fresh rows (R2, R4, R12)", _deep_fracture_random),
        SuiteScene("rounding-removals", "a 3 x 3 sample on a scripted stream (the tape is the stream) whose removal draws"
                   " are, wherever n is no power of two, ones where floor(u n) in float64 is not R12's exact index:"
                   " 8 iterations, 4 passes",
                   _solid(3, 3, 8, passes=4, seed=6), stream=_rounding),
        SuiteScene("rounding-removals-backslash", "the same on a 4 x 3 sample of the backslash pattern, seed 8:"
                   " 12 iterations, 4 passes", _solid(4, 3, 12, passes=4, seed=8, pattern="\\"), stream=_rounding),
        SuiteScene("refill", "a 3 x 4 sample of two triangles: the first removal leaves one, and fresh rows fall to the floor,"
                   " each settled before the next test of the top: 3 fresh rows in its first iteration (R12);"
                   " 4 iterations", _refill(3, 4, [_lower(0, 0), _upper(2, 0)], 0, "/")),
        SuiteScene("refill-backslash", "the same from one triangle of a 4 x 5 sample of the backslash pattern, seed 3:"
                   " 5 fresh rows in its first iteration (R5, R12); 4 iterations",
                   _refill(4, 5, [_lower(1, 0, "\\")], 3, "\\")),
        SuiteScene("ramp-boundary", "the solid 5 x 5 array, crushed from the start: its first pass breaks one triangle of"
                   " 50, exactly R18's limit, so the level goes on (R17, R18); 6 passes", _solid(5, 5, 0, passes=6, seed=2)),
        SuiteScene("ramp-boundary-backslash", "the same with the backslash pattern, seed 5: one of 50 triangles at R18's limit;"
                   " 6 passes", _solid(5, 5, 0, passes=6, seed=5, pattern="\\")),
    )
}


def names() -> list[str]:
    """The suite's scene names, in listing order.

    Returns
    -------
    list of str
        The keys of :data:`SUITE`.

    Examples
    --------
    >>> names()[:2], len(names()) == len(SUITE)
    (['slide-hypotenuse', 'corner-on-corner'], True)
    """
    return list(SUITE)


def scene(name: str) -> Scene:
    """The Scene called *name*; SceneError naming the known ones otherwise.

    Parameters
    ----------
    name : str
        A name of :func:`names`.

    Returns
    -------
    triclast.scene.Scene
        Its scene, new.

    Raises
    ------
    triclast.errors.SceneError
        No scene of the suite is called *name*.

    Examples
    --------
    >>> sc = scene("wrap-around")
    >>> sc.removal, sc.fracture
    (False, False)
    """
    s = SUITE.get(name)
    if s is None:
        raise SceneError(f"no built-in scene {name!r} (known: {', '.join(SUITE)})")
    return s.scene()


def generate(name: str, out: str | Path, force: bool = False, scene: Scene | None = None) -> Manifest:
    """Write the suite set *name* to the folder *out* (its own snapshot steps and stream); returns the manifest.

    *scene* replaces the set's scene (an override of its own, e.g. another
    stress rule); the set's stream and steps stay.

    Parameters
    ----------
    name : str
        A name of :func:`names`.
    out : str or pathlib.Path
        The set's folder.
    force : bool
        Replace a golden set already there (only what triclast wrote).
    scene : triclast.scene.Scene or None
        The scene to record instead of the set's own.

    Returns
    -------
    Manifest
        The set's golden.json.

    Raises
    ------
    triclast.errors.SceneError
        No scene of the suite is called *name*.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     man = generate("corner-on-corner", Path(d) / "g")
    >>> man["name"], man["run"]["iterations"], man["pcg64"]["state"] is not None
    ('corner-on-corner', 0, True)
    """
    from triclast import golden

    s = SUITE.get(name)
    if s is None:
        raise SceneError(f"no built-in scene {name!r} (known: {', '.join(SUITE)})")
    sc = s.scene() if scene is None else scene
    return golden.generate(sc, out, name=name, steps=list(s.steps) if s.steps else None, force=force, sim=s.simulation(sc))


def describe(name: str) -> str:
    """The one-line description of the scene *name* (what it tests; ``triclast golden --list``).

    Parameters
    ----------
    name : str
        A name of :func:`names`.

    Returns
    -------
    str
        Its description.

    Examples
    --------
    >>> describe("paper-20")
    "the paper's 10 x 10 sample: 20 iterations, 10 passes"
    """
    return SUITE[name].description


def markdown_table() -> str:
    """The suite as the Markdown table of docs/checking-an-engine.md (a test keeps the page equal to it).

    Returns
    -------
    str
        A header, a rule and one row ``| `name` | description |`` a scene, with a final newline.

    Examples
    --------
    >>> print(markdown_table().splitlines()[2])  # doctest: +ELLIPSIS
    | `slide-hypotenuse` | unit triangles land on 45-degree slopes and slide ... (touching is not blocking, R7, R8) |
    """
    rows = ["| name | what it tests |", "|---|---|"]
    rows += [f"| `{s.name}` | {s.description} |" for s in SUITE.values()]
    return "\n".join(rows) + "\n"
