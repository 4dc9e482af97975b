"""Scenes: what to simulate, from a TOML file, a dict, or by hand.

A scene names the sample (a solid array, or hand-made triangles), the
seed, which effects are switched on, and their parameters.  Every key is
validated; an unknown key or a value out of range raises SceneError with
a message naming the key.

Scene file (TOML), every key optional::

    [sample]
    nx = 10            # solid array of nx x ny unit squares (R5), nx >= 2
    ny = 10
    pattern = "/"      # or "\\\\"
    # hand-made instead of the solid array:
    # width = 4
    # height = 4
    # triangles = [ { p = [1, 0], q = [1, 1], r = [0, 0] }, ... ]   # id = optional

    [run]
    seed = 0
    iterations = 1000  # initialisation iterations (R12)

    [effects]
    removal = true
    falling = true
    replenishment = true
    fracture = true

    [fracture]
    m = 3.0            # Weibull modulus
    a = 3.0            # coordination exponent
    s0 = 1.0
    eps = "1/1000000"  # contact tolerance of R15
    passes = 1193      # stop rules: any that is set
    max_stress = 1e9
    max_triangles = 2083
    stress = "fair-share"   # what a triangle feels (R21): or "load-paths" (R22-R27)
    unit_weight = 0.0       # self-weight of the load paths (stress per d0), load-paths only

    [measures]
    layers = 20
    slices = 20
    subsample = ["1/10", "6/10"]

Examples
--------
>>> sc = Scene.from_dict({"sample": {"nx": 4, "ny": 3}, "run": {"seed": 5}})
>>> sc.nx, sc.ny, sc.seed, sc.iterations
(4, 3, 5, 1000)
>>> Scene.from_dict({"sample": {"nz": 4}})
Traceback (most recent call last):
...
triclast.errors.SceneError: unknown key 'sample.nz' (known keys: height, nx, ny, pattern, triangles, width)
>>> st = build_hand_made(4, 2, [((1, 0), (1, 1), (0, 0)), ((1, 1), (1, 2), (0, 1))])
>>> len(st), st.scale
(2, 0)
>>> build_hand_made(4, 2, [((1, 0), (1, 1), (0, 0)), (("1/2", 0), ("1/2", 1), (0, 0))])
Traceback (most recent call last):
...
triclast.errors.SceneError: triangle 1: the legs PQ and PR differ in length (not isosceles)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, NotRequired, TypedDict, cast

from triclast.build import Coordinate, HandTriangle, Point, build_hand_made, set_bookkeeping
from triclast.effects import EFFECTS, Falling, Fracture, Removal, Replenishment, build_effects
from triclast.effects.loads import FAIR_SHARE, validate_stress_rule
from triclast.errors import SceneError, StateFormatError, shown
from triclast.kernel import dyadic
from triclast.paths import regular_file
from triclast.state import PATTERNS, State

if TYPE_CHECKING:
    from triclast.kernel.protocol import Kernel
    from triclast.rng import Stream
    from triclast.simulation import Reporter, Simulation

__all__ = ["Scene", "build_hand_made", "set_bookkeeping", "load_scene", "DEFAULT_M", "DEFAULT_A", "LIMITS", "size_problem",
           "float64_problem", "FLOAT64_RANGE",
           "Coordinate", "Point", "TriangleTable", "HandTriangle"]


class TriangleTable(TypedDict):
    """One hand-made triangle of a scene (``sample.triangles``): its vertices P, Q, R and optionally its id.

    Each coordinate is an integer, a float that is a dyadic rational, or a
    ``"num/den"`` string (R2: every coordinate is dyadic).  The keys of a
    row of a scene file's ``sample.triangles`` (:doc:`/cli`, "Scene files").

    Attributes
    ----------
    p : pair of coordinates
        P, the right-angle vertex, ``[x, y]`` in d0.
    q, r : pair of coordinates
        Q and R, the other two vertices in d0, counter-clockwise from P (R2).
    id : int, optional
        The triangle's id (>= 0), given to every triangle of the scene or to
        none; without them the triangles take 0, 1, 2, ... in their order.

    Examples
    --------
    >>> tri: TriangleTable = {"p": [1, 0], "q": [1, 1], "r": [0, 0]}
    >>> Scene(width=4, height=2, triangles=[tri]).build_state()[0].c
    (1, 0, 1, 1, 0, 0)
    """

    p: Point
    q: Point
    r: Point
    id: NotRequired[int]


#: the end of float64's range: a picture, a Shapely polygon or a VTK file cannot hold a coordinate this large
FLOAT64_RANGE = 2**1024

#: default Weibull modulus (see docs/calibration.md)
DEFAULT_M = 3.0
#: default coordination exponent (see docs/calibration.md)
DEFAULT_A = 3.0

#: below this Weibull modulus, (C_eff - 2)**a * ldexp(-log1p(-u), r) ** (1/m) overflows or underflows
#: float64 for draws u near 0 (|ln 2**-53| / m > 745): R17's first stress is then 0 or inf
MIN_M = 0.05

#: what this machine does in reasonable time (docs/cli.md); the command line's --no-size-limit lifts them
LIMITS = {
    # a 158 x 158 solid array: building it takes seconds, an iteration about a second
    "triangles": 50_000,
    # layers and slices are measured after every iteration
    "layers": 10_000,
    "slices": 10_000,
}


def float64_problem(scene: Scene) -> str | None:
    """None when every hand-made coordinate of *scene* lies within float64's range, else the sentence naming the first that does not.

    The engine holds any coordinate exactly; a picture, a Shapely polygon
    or a VTK file needs float64, whose range ends at 2**1024.

    Parameters
    ----------
    scene : Scene
        The scene (a solid array has no such coordinate).

    Returns
    -------
    str or None
        The sentence, or None.

    Examples
    --------
    >>> float64_problem(Scene(width=4, height=4, triangles=[{"p": [1, 2**1100], "q": [1, 2**1100 + 1], "r": [0, 2**1100]}]))
    "triangle 0 P: y is an integer of 1101 bits, beyond float64's range (2**1024)"
    >>> float64_problem(Scene()) is None
    True
    """
    rows: Sequence[object] = scene.triangles or ()  # as the scene file gave them: build_state validates them
    for k, t in enumerate(rows):
        if not isinstance(t, Mapping):
            continue  # build_state names what is wrong with it
        for v in "pqr":
            pt = t.get(v)
            if not isinstance(pt, (list, tuple)) or len(pt) != 2:
                continue
            for axis, raw in zip("xy", pt):
                try:
                    c = dyadic.parse(raw)
                except (ValueError, TypeError):
                    continue  # build_state names what is wrong with it
                if abs(c) >= FLOAT64_RANGE:
                    what = "an integer" if c.denominator == 1 else "a number"
                    return (f"triangle {t.get('id', k)} {v.upper()}: {axis} is {what} of {abs(c.numerator // c.denominator).bit_length()}"
                            " bits, beyond float64's range (2**1024)")
    return None


def size_problem(scene: Scene) -> str | None:
    """None when *scene* is within :data:`LIMITS`, else the sentence that says which limit it passes.

    A hand-made sample is held to the same limit: by its triangles, and,
    when replenishment refills it (rows of W squares up to the height H,
    R12), by the W x H solid array it grows into.

    Parameters
    ----------
    scene : Scene
        The scene.

    Returns
    -------
    str or None
        The sentence, or None.

    Examples
    --------
    >>> size_problem(Scene(nx=10**6, ny=10))
    'the solid array of 1000000 x 10 squares holds 20000000 triangles, more than the 50000 this machine handles in reasonable time'
    >>> size_problem(Scene()) is None
    True
    >>> tri = {"p": [1, 0], "q": [1, 1], "r": [0, 0]}
    >>> size_problem(Scene(width=60000, height=1, triangles=[tri]))  # doctest: +ELLIPSIS
    'the hand-made sample of width 60000 and height 1, refilled by replenishment, grows to 120000 triangles, more than ...'
    """
    limit = LIMITS["triangles"]
    if scene.triangles is None:
        n = 2 * scene.nx * scene.ny
        if n > limit:
            return (f"the solid array of {scene.nx} x {scene.ny} squares holds {n} triangles, more than the {limit} "
                    "this machine handles in reasonable time")
    else:
        n = len(scene.triangles)
        if n > limit:
            return f"the hand-made sample holds {n} triangles, more than the {limit} this machine handles in reasonable time"
        grown = 2 * scene.W * scene.H
        if scene.replenishment and grown > limit:
            return (f"the hand-made sample of width {scene.W} and height {scene.H}, refilled by replenishment, grows to "
                    f"{grown} triangles, more than the {limit} this machine handles in reasonable time")
    for key in ("layers", "slices"):
        v = getattr(scene, key)
        if v > LIMITS[key]:
            return f"measures.{key} = {v} is more than {LIMITS[key]} (they are measured after every iteration)"
    return None


_SECTIONS = {
    "sample": {"nx", "ny", "pattern", "width", "height", "triangles"},
    "run": {"seed", "iterations"},
    "effects": {"removal", "falling", "replenishment", "fracture"},
    "fracture": {"m", "a", "s0", "eps", "passes", "max_stress", "max_triangles", "stress", "unit_weight"},
    "measures": {"layers", "slices", "subsample"},
}


def _int(key: str, v: object, lo: int | None = None) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise SceneError(f"{key} must be an integer, got {shown(v)}")
    if lo is not None and v < lo:
        raise SceneError(f"{key} must be >= {lo}, got {v}")
    return v


def _num(key: str, v: object, positive: bool = True) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise SceneError(f"{key} must be a number, got {shown(v)}")
    try:
        f = float(v)
    except OverflowError:  # an integer too large for float64 (a float converts always)
        raise SceneError(f"{key} must be finite, got an integer of {int(v).bit_length()} bits") from None
    if f != f or f in (float("inf"), float("-inf")):
        raise SceneError(f"{key} must be finite, got {f!r}")
    if positive and f <= 0:
        raise SceneError(f"{key} must be > 0, got {f}")
    return f


def _frac(key: str, v: Fraction | int | float | str) -> Fraction:
    try:
        if isinstance(v, float):
            return Fraction(repr(v))
        return Fraction(v)
    except (TypeError, ValueError, ZeroDivisionError):
        raise SceneError(f"{key} must be a number or 'num/den', got {shown(v)}") from None


@dataclass
class Scene:
    r"""A validated scene (see the module docstring for the file keys); SceneError names the first bad value.

    Parameters
    ----------
    nx, ny : int
        The solid array: nx x ny unit squares (R5), nx >= 2, ny >= 1.
    pattern : {"/", "\\"}
        The squares' diagonal (R5), and the replenishment rows' (R12).
    width, height : int, optional
        W and H of a hand-made sample (both required with *triangles*).
    triangles : sequence of TriangleTable, optional
        A hand-made sample instead of the solid array.
    seed : int
        Seed of the PCG64 stream (R14).
    iterations : int
        Initialisation iterations (R12).
    removal, falling, replenishment, fracture : bool
        Which effects are switched on.
    m : float
        The Weibull modulus of R16 (>= ``MIN_M``).
    a : float
        The coordination exponent of R16 (>= 0).
    s0 : float
        The reference stress of R16.
    eps : Fraction
        R15's relative contact tolerance, in [0, 1).
    passes : int, optional
        Stop the compression after this many passes (R18).
    max_stress : float, optional
        Stop it at this stress.
    max_triangles : int, optional
        Stop it at this triangle count.
    stress : str, optional
        What a triangle feels (R21): ``"fair-share"`` (None: the default)
        or ``"load-paths"`` (R22-R27).
    unit_weight : float, optional
        The load paths' self-weight, stress per d0 (load paths only).
    layers, slices : int
        The layers and vertical slices of R13's measures.
    subsample : sequence of Fraction
        The sub-sample's bounds (lo, hi) as fractions of H (R13).

    Examples
    --------
    >>> sc = Scene(nx=4, ny=3, seed=2, m=5, passes=10)
    >>> sc.W, sc.H, sc.effect_names, sc.fracture_parameters()["max_passes"]
    (4, 3, ['removal', 'falling', 'replenishment', 'fracture'], 10)
    >>> Scene(fracture="yes")
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: effects.fracture must be true or false, got 'yes'
    """

    nx: int = 10
    ny: int = 10
    pattern: str = "/"
    width: int | None = None
    height: int | None = None
    triangles: Sequence[TriangleTable] | None = None
    seed: int = 0
    iterations: int = 1000
    removal: bool = True
    falling: bool = True
    replenishment: bool = True
    fracture: bool = True
    m: float = DEFAULT_M
    a: float = DEFAULT_A
    s0: float = 1.0
    eps: Fraction = field(default_factory=lambda: Fraction(1, 10**6))
    passes: int | None = None
    max_stress: float | None = None
    max_triangles: int | None = None
    # None: not given (the fair share, no weight), so that a scene that does not name them writes neither
    stress: str | None = None
    unit_weight: float | None = None
    layers: int = 20
    slices: int = 20
    # (lo, hi) once validated; Sequence, not tuple[Fraction, Fraction]: the API reference's signature of this
    # dataclass is parsed loosely (the <factory> default of eps), which a comma in an annotation breaks
    subsample: Sequence[Fraction] = (Fraction(1, 10), Fraction(6, 10))

    def __post_init__(self) -> None:
        self.validate()

    # -------------------------------------------------------------- validation
    def validate(self) -> None:
        """Check every value (and normalise a few: numbers to float, eps and the sub-sample to Fractions).

        Called when a scene is made (and by :meth:`replace`); a user's values
        reach here unchecked.

        Returns
        -------
        None

        Raises
        ------
        SceneError
            Naming the first key out of range or of the wrong type.

        Examples
        --------
        >>> sc = Scene(subsample=("1/5", 0.5)); sc.validate(); sc.subsample
        (Fraction(1, 5), Fraction(1, 2))
        >>> sc.layers = 0; sc.validate()
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: measures.layers must be >= 1, got 0
        """
        _int("sample.nx", self.nx, 2)
        _int("sample.ny", self.ny, 1)
        if self.pattern not in PATTERNS:
            raise SceneError(f"sample.pattern must be '/' or '\\\\', got {shown(self.pattern)}")
        if self.triangles is not None:
            if not isinstance(self.triangles, (list, tuple)):
                raise SceneError(f"sample.triangles must be a list of tables, got {type(self.triangles).__name__}")
            if self.width is None or self.height is None:
                raise SceneError("a hand-made sample (sample.triangles) needs sample.width and sample.height")
        elif self.width is not None or self.height is not None:
            # Ignoring them silently would run a 10 x 10 array for a user who asked for 20 x 20.
            key = "sample.width" if self.width is not None else "sample.height"
            raise SceneError(
                f"{key} sizes a hand-made sample (sample.triangles); size the solid array with sample.nx and sample.ny"
            )
        if self.width is not None:
            _int("sample.width", self.width, 2)
        if self.height is not None:
            _int("sample.height", self.height, 1)
        _int("run.seed", self.seed, 0)
        _int("run.iterations", self.iterations, 0)
        for k in ("removal", "falling", "replenishment", "fracture"):
            if not isinstance(getattr(self, k), bool):
                raise SceneError(f"effects.{k} must be true or false, got {shown(getattr(self, k))}")
        self.m = _num("fracture.m", self.m)
        if self.m < MIN_M:
            # R17's first stress is s0 * (...)**(1/m): for m this small it is 0 or inf for nearly every draw
            raise SceneError(f"fracture.m = {self.m:g} is too small: the first stress s0 * (...)**(1/m) of R17 leaves "
                             f"float64's range for nearly every draw (m must be >= {MIN_M:g})")
        self.a = _num("fracture.a", self.a, positive=False)
        if self.a < 0:
            raise SceneError(f"fracture.a must be >= 0, got {self.a}")
        self.s0 = _num("fracture.s0", self.s0)
        self.eps = _frac("fracture.eps", self.eps)
        if not 0 <= self.eps < 1:
            raise SceneError(f"fracture.eps must be in [0, 1), got {self.eps}")
        if self.passes is not None:
            _int("fracture.passes", self.passes, 0)
        if self.max_stress is not None:
            self.max_stress = _num("fracture.max_stress", self.max_stress)
        if self.max_triangles is not None:
            _int("fracture.max_triangles", self.max_triangles, 1)
        if self.unit_weight is not None:
            self.unit_weight = _num("fracture.unit_weight", self.unit_weight, positive=False)
        if self.stress is not None or self.unit_weight is not None:
            validate_stress_rule(FAIR_SHARE if self.stress is None else self.stress, self.unit_weight or 0.0)
            if self.stress == FAIR_SHARE:
                # the default named is the default: the same files as a scene that does not name it
                self.stress = None
        _int("measures.layers", self.layers, 1)
        _int("measures.slices", self.slices, 1)
        lo, hi = (_frac("measures.subsample", v) for v in self.subsample)
        if not 0 <= lo < hi <= 1:
            raise SceneError(f"measures.subsample must be two fractions 0 <= lo < hi <= 1, got {shown(self.subsample)}")
        self.subsample = (lo, hi)

    # ---------------------------------------------------------------- reading
    @classmethod
    def from_dict(cls, d: Mapping[str, object], **overrides: object) -> Scene:
        """A scene from nested sections (as in the TOML file), then *overrides* (field=value).

        The sections' own values are checked as written, before an override
        replaces one: a file that one command refuses is refused by every command.

        Parameters
        ----------
        d : mapping
            ``{section: {key: value}}`` (the module docstring lists them).
        **overrides
            Scene fields (``nx=4``, ``iterations=10``); a None is ignored (an
            option not given).

        Returns
        -------
        Scene
            The validated scene.

        Raises
        ------
        SceneError
            For an unknown section, key or field, or a bad value.

        Examples
        --------
        >>> sc = Scene.from_dict({"sample": {"nx": 4}, "fracture": {"eps": "1/1000"}}, iterations=5, seed=None)
        >>> sc.nx, sc.eps, sc.iterations, sc.seed
        (4, Fraction(1, 1000), 5, 0)
        >>> Scene.from_dict({"samples": {}})
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: unknown section [samples] (known sections: effects, fracture, measures, run, sample)
        """
        if not isinstance(d, dict):
            raise SceneError("a scene must be a table of sections")
        kw: dict[str, object] = {}
        for sec, body in d.items():
            if sec not in _SECTIONS:
                raise SceneError(f"unknown section [{sec}] (known sections: {', '.join(sorted(_SECTIONS))})")
            if not isinstance(body, dict):
                raise SceneError(f"[{sec}] must be a table")
            for key, val in body.items():
                if key not in _SECTIONS[sec]:
                    raise SceneError(f"unknown key '{sec}.{key}' (known keys: {', '.join(sorted(_SECTIONS[sec]))})")
                kw[key] = val
        fields = {f.name for f in dataclasses.fields(cls)}
        given: dict[str, object] = {}
        for k, v in overrides.items():
            if k not in fields:
                raise SceneError(f"unknown scene setting {shown(k)} (known: {', '.join(sorted(fields))})")
            if v is not None:
                given[k] = v
        if "subsample" in kw:
            v = kw["subsample"]
            if not isinstance(v, (list, tuple)) or len(v) != 2:
                raise SceneError("measures.subsample must be a list of two fractions [lo, hi]")
            kw["subsample"] = tuple(v)
        if given and kw:
            # the file's own values are checked as they are written, before an option replaces one: a file that
            # one command refuses is refused by every command (init overrides effects.fracture, --iterations
            # overrides run.iterations)
            cls(**kw)  # type: ignore[arg-type]  # a user's values: validate() checks every one
        return cls(**{**kw, **given})  # type: ignore[arg-type]  # a user's values: validate() checks every one

    @classmethod
    def from_toml(cls, path: str | Path, **overrides: object) -> Scene:
        r"""Read a TOML scene file, then *overrides* (see :meth:`from_dict`).

        Parameters
        ----------
        path : str or pathlib.Path
            The scene file.
        **overrides
            Scene fields that replace the file's.

        Returns
        -------
        Scene
            The validated scene.

        Raises
        ------
        SceneError
            When the file is missing, unreadable or not TOML, or a value is bad.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "scene.toml"
        >>> _ = p.write_text('[sample]\nnx = 4\n[run]\niterations = 7\n')
        >>> sc = Scene.from_toml(p, seed=3); sc.nx, sc.iterations, sc.seed
        (4, 7, 3)
        >>> _ = p.write_text('[sample]\nnx = \n')
        >>> Scene.from_toml(p)  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: scene file .../scene.toml is not valid TOML: ...
        >>> tmp.cleanup()
        """
        import tomllib  # here: a run from defaults never needs it

        try:
            path = regular_file(path, "scene file")
        except StateFormatError as exc:
            raise SceneError(str(exc)) from None
        try:
            raw = tomllib.loads(path.read_text())
        except FileNotFoundError:
            raise SceneError(f"scene file {path} does not exist") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise SceneError(f"cannot read scene file {path}: {exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise SceneError(f"scene file {path} is not valid TOML: {exc}") from None
        except RecursionError:
            raise SceneError(f"scene file {path} nests arrays or tables too deeply to be a scene") from None
        sample = raw.get("sample")
        if isinstance(sample, dict) and sample.get("triangles") is not None:
            # nx, ny size the solid array only: in a file a user writes, taking one silently would run a sample
            # they did not ask for.  (from_dict lets them pass: golden sets written before this check hold them.)
            given = [f"--{k}" for k in ("nx", "ny") if overrides.get(k) is not None]
            given += [f"sample.{k}" for k in ("nx", "ny") if k in sample]
            if given:
                raise SceneError(f"{given[0]} sizes the solid array, and {path} holds a hand-made sample "
                                 "(sample.triangles): give its size as sample.width and sample.height")
        return cls.from_dict(raw, **overrides)

    def to_dict(self) -> dict[str, dict[str, object]]:
        """Nested sections, ready for TOML or JSON (fractions as 'num/den'); :meth:`from_dict` reads them back.

        A hand-made sample is written with its ``width`` and ``height`` and
        without ``nx``, ``ny`` (they size the solid array only).

        Returns
        -------
        dict of str to dict
            ``{section: {key: value}}``; a key whose value is None is left out.

        Examples
        --------
        >>> tri = {"p": [1, 0], "q": [1, 1], "r": [0, 0]}
        >>> sorted(Scene.from_dict({"sample": {"width": 4, "height": 2, "triangles": [tri]}}).to_dict()["sample"])
        ['height', 'pattern', 'triangles', 'width']
        >>> sorted(Scene(nx=4, ny=3).to_dict()["sample"])
        ['nx', 'ny', 'pattern']
        >>> sc = Scene(nx=4, eps="1/1000"); sc.to_dict()["fracture"]["eps"], Scene.from_dict(sc.to_dict()) == sc
        ('1/1000', True)
        """

        def enc(v: object) -> object:
            if isinstance(v, Fraction):
                return f"{v.numerator}/{v.denominator}"
            if isinstance(v, tuple):
                return [enc(x) for x in v]
            return v

        out: dict[str, dict[str, object]] = {}
        for sec, keys in _SECTIONS.items():
            body: dict[str, object] = {}
            for k in sorted(keys):
                v = getattr(self, k)
                if v is not None:
                    body[k] = enc(v)
            out[sec] = body
        if self.triangles is None:
            for k in ("triangles", "width", "height"):
                out["sample"].pop(k, None)
        else:
            # W and H of a hand-made sample are width and height (a fresh row has W
            # squares, R12); nx and ny size the solid array only and would read as a
            # second, contradicting size
            for k in ("nx", "ny"):
                out["sample"].pop(k, None)
            out["sample"]["triangles"] = [
                # a TriangleTable's p, q and r are Points (its items() lose the types of its keys)
                {kk: (_enc_pt(cast(Point, vv)) if kk in ("p", "q", "r") else vv) for kk, vv in t.items()}
                for t in self.triangles
            ]
        return out

    def replace(self, **changes: object) -> Scene:
        """A copy with some fields changed, validated again.

        Parameters
        ----------
        **changes
            Scene fields and their new values.

        Returns
        -------
        Scene
            The new scene (this one is unchanged).

        Raises
        ------
        SceneError
            For a bad value.

        Examples
        --------
        >>> sc = Scene(nx=4)
        >>> sc.replace(seed=9).seed, sc.seed
        (9, 0)
        """
        return dataclasses.replace(self, **changes)  # type: ignore[arg-type]  # validate() checks every value

    # --------------------------------------------------------------- building
    @property
    def W(self) -> int:
        """The period W: the hand-made sample's width, or nx."""
        if self.triangles is not None:
            assert self.width is not None  # validate(): a hand-made sample has a width
            return self.width
        return self.nx

    @property
    def H(self) -> int:
        """The height H: the hand-made sample's height, or ny."""
        if self.triangles is not None:
            assert self.height is not None  # validate(): a hand-made sample has a height
            return self.height
        return self.ny

    def build_state(self, kernel: Kernel | None = None) -> State:
        """The starting state: the solid array (R5) or the hand-made triangles, validated.

        Parameters
        ----------
        kernel : triclast.kernel.protocol.Kernel, optional
            The geometry the state's effects will ask (default the exact one,
            :mod:`triclast.kernel.protocol`).

        Returns
        -------
        State
            The state (no constraints recorded yet).

        Raises
        ------
        SceneError
            For hand-made triangles that are not the model's or that overlap.

        Examples
        --------
        >>> len(Scene(nx=3, ny=2).build_state())
        12
        >>> tri = {"p": [1, 0], "q": [1, 1], "r": [0, 0]}
        >>> Scene(width=4, height=2, triangles=[tri, tri]).build_state()  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        triclast.errors.SceneError: ...overlap...
        """
        if self.triangles is None:
            return State.solid(self.nx, self.ny, self.pattern, kernel=kernel)
        pts: list[HandTriangle] = []
        ids: list[int | None] = []
        for i, t in enumerate(self.triangles):
            if not isinstance(t, dict) or not {"p", "q", "r"} <= set(t) or set(t) - {"p", "q", "r", "id"}:
                raise SceneError(f"sample.triangles[{i}] must be a table with keys p, q, r (and optionally id)")
            pts.append((t["p"], t["q"], t["r"]))
            ids.append(t.get("id"))
        given: list[int] | None
        if all(i is None for i in ids):
            given = None
        elif any(i is None for i in ids):
            raise SceneError("sample.triangles: give an id to every triangle or to none")
        else:
            given = [i for i in ids if i is not None]  # every one of them
        assert self.width is not None and self.height is not None  # validate(): a hand-made sample has both
        state = build_hand_made(self.width, self.height, pts, ids=given)
        return state if kernel is None else state.copy(kernel)

    @property
    def effect_names(self) -> list[str]:
        """The effects this scene switches on, in the simulation's order."""
        return [n for n in EFFECTS if getattr(self, n)]

    def fracture_parameters(self) -> dict[str, object]:
        """The keyword arguments of :class:`~triclast.effects.fracture.Fracture` this scene gives.

        Returns
        -------
        dict of str to object
            m, a, s0, eps and the stop rules (``max_passes`` from ``passes``),
            and the stress rule and unit weight when the scene names them.

        Examples
        --------
        >>> Scene(m=5, max_triangles=100).fracture_parameters()
        {'m': 5.0, 'a': 3.0, 's0': 1.0, 'eps': Fraction(1, 1000000), 'max_passes': None, 'max_stress': None, 'max_triangles': 100}
        """
        out: dict[str, object] = {"m": self.m, "a": self.a, "s0": self.s0, "eps": self.eps, "max_passes": self.passes,
                                  "max_stress": self.max_stress, "max_triangles": self.max_triangles}
        if self.stress is not None:
            out["stress_rule"] = self.stress
        if self.unit_weight is not None:
            out["unit_weight"] = self.unit_weight
        return out

    @property
    def stress_rule(self) -> str:
        """The stress rule of R21 this scene asks for (``"fair-share"`` when it names none)."""
        return FAIR_SHARE if self.stress is None else self.stress

    def build_effects(self, names: Sequence[str] | None = None) -> list[Removal | Falling | Replenishment | Fracture]:
        """The effects this scene switches on (or those of *names*), built with its parameters.

        Parameters
        ----------
        names : sequence of str, optional
            Effect names (``"removal"``, ``"falling"``, ``"replenishment"``,
            ``"fracture"``); None: :attr:`effect_names`.

        Returns
        -------
        list
            The effect objects, in the simulation's order.

        Examples
        --------
        >>> [e.name for e in Scene(fracture=False).build_effects()]
        ['removal', 'falling', 'replenishment']
        >>> Scene(m=4).build_effects(["fracture"])[0].m
        4.0
        """
        return build_effects(self.effect_names if names is None else names, pattern=self.pattern,
                             fracture=self.fracture_parameters())

    def build_simulation(self, *, events: bool = False, tape: bool = False, reporters: Sequence[Reporter] = (),
                         state: State | None = None, stream: Stream | None = None,
                         kernel: Kernel | None = None) -> Simulation:
        """A Simulation with the effects this scene switches on.

        *state* and *stream* (a state read back from a file and its stream)
        continue a run instead of starting one from :meth:`build_state`.

        Parameters
        ----------
        events, tape : bool
            Keep the event log and the tape of draws
            (:class:`~triclast.simulation.Simulation`).
        reporters : sequence of Reporter
            The run's reporters.
        state : State, optional
            The state to run on (default :meth:`build_state`).
        stream : Stream, optional
            The stream to draw from (default one seeded with ``seed``).
        kernel : triclast.kernel.protocol.Kernel, optional
            The geometry of a state built here (default the exact kernel).

        Returns
        -------
        Simulation
            Ready to :meth:`~triclast.simulation.Simulation.initialise` and
            :meth:`~triclast.simulation.Simulation.compress`.

        Examples
        --------
        >>> sim = Scene(nx=3, ny=3, seed=1, iterations=5).build_simulation(events=True)
        >>> sim.initialise(5); sim.iteration, sim.events[-1]
        (5, ('iteration', 5))
        """
        from triclast.simulation import Simulation

        if state is None:
            state = self.build_state(kernel)
        return Simulation(state, seed=self.seed, stream=stream, effects=self.build_effects(), reporters=reporters,
                          events=events, tape=tape)


def _enc_pt(p: Point) -> list[int | str]:
    return [f"{Fraction(v).numerator}/{Fraction(v).denominator}" if not isinstance(v, int) else v for v in p]


def load_scene(path: str | Path | None = None, **overrides: object) -> Scene:
    """A scene from a TOML file (or the defaults when *path* is None), with overrides.

    Parameters
    ----------
    path : str or pathlib.Path, optional
        The scene file (:meth:`Scene.from_toml`); None: the defaults.
    **overrides
        Scene fields that replace the file's (a None is ignored).

    Returns
    -------
    Scene
        The validated scene.

    Raises
    ------
    SceneError
        For a bad file or value.
    TypeError
        When *path* is neither a path nor None.

    Examples
    --------
    >>> load_scene(nx=4).nx, load_scene().iterations
    (4, 1000)
    >>> load_scene(123)
    Traceback (most recent call last):
    ...
    TypeError: load_scene(path): path must be a scene file's path (str or Path) or None, not int
    """
    if path is None:
        return Scene.from_dict({}, **overrides)
    if not isinstance(path, (str, Path)):
        raise TypeError(f"load_scene(path): path must be a scene file's path (str or Path) or None, not {type(path).__name__}")
    return Scene.from_toml(path, **overrides)
