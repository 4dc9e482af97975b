"""The grid of an ensemble: seeds, parameters, and the tasks they make (one scene each)."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeAlias

from triclast.errors import SceneError, shown
from triclast.scene import Scene

__all__ = ["EXTRAS", "Task", "split_values", "parse_seeds", "parse_param", "make_tasks", "fmt_value", "PARAM_TYPES", "MAX_TASKS",
           "Value"]

#: the value of a parameter a --param varies (of the type ``PARAM_TYPES`` gives its field)
Value: TypeAlias = int | float | str | bool
# (not in __all__: autodoc cannot document a builtin generic alias; signatures show it spelled out)
#: a parameter with the values it takes, as :func:`parse_param` returns it: (key, [values])
Param: TypeAlias = tuple[str, list[Value]]
#: a row of an ensemble's table, or a record a task function returns or a data file gives back (a CSV row, a JSON
#: object): column -> value; the values are numbers, text, booleans or None as the column says, known only per column
Row: TypeAlias = dict[str, Any]

#: the scene fields a --param may vary, with the type of their values
PARAM_TYPES: dict[str, type[Value]] = {
    "nx": int,
    "ny": int,
    "pattern": str,
    "iterations": int,
    "removal": bool,
    "falling": bool,
    "replenishment": bool,
    "fracture": bool,
    "m": float,
    "a": float,
    "s0": float,
    "eps": str,
    "passes": int,
    "max_stress": float,
    "max_triangles": int,
    "layers": int,
    "slices": int,
    "stress": str,
    "unit_weight": float,
}


#: measures a task may record besides the standard ones, and the file each writes into its folder
EXTRAS = {
    "readings": "readings.csv",   # the sub-sample's void ratio under three readings, per level (VoidRatioReadings)
    "flow": "flow.csv",           # solid area across the sub-sample's bounds, per pass (BoundaryFlow)
    "grading": "grading_history.csv",  # sub-sample triangles by generation, per level (GradingHistory)
    "settlement": "settlement.csv",  # the whole sample's centroid, surface and void ratio below it, per pass (Settlement)
    "fractures": "subsample_fractures.csv",  # the sub-sample's own fractures by generation, per level (SubsampleFractures)
    "loads": "load_shares.csv",   # the load each pass's fractured triangles carried, under either stress rule (LoadShares)
}


#: the most tasks (seeds x parameter values) one ensemble runs
MAX_TASKS = 100_000


def split_values(text: str, what: str) -> list[str]:
    """The items of a comma-separated list a user typed, stripped; SceneError for an empty item or no item.

    ``1,,2`` is a typing mistake, not the list 1, 2: dropping the empty
    item would run what the user did not ask for.

    Parameters
    ----------
    text : str
        The list as typed.
    what : str
        The option it was given to, for the messages (``--m``).

    Returns
    -------
    list of str
        The items, in order.

    Raises
    ------
    triclast.errors.SceneError
        No item, or an empty one.

    Examples
    --------
    >>> split_values(" 1, 2.5 ,3", "--m")
    ['1', '2.5', '3']
    >>> split_values("1,,2", "--m")
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --m: an empty value in '1,,2' (two commas in a row, or one at an end)
    >>> split_values(" ", "--a")
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --a: no values
    """
    if not text.strip():
        raise SceneError(f"{what}: no values")
    items = [v.strip() for v in text.split(",")]
    if any(not v for v in items):
        raise SceneError(f"{what}: an empty value in {shown(text)} (two commas in a row, or one at an end)")
    return items


def parse_seeds(text: str) -> list[int]:
    """Seeds from ``START:STOP[:STEP]`` (STOP excluded, as in Python), a list ``A,B,C``, or one seed ``S``.

    A single number is one seed, not a count: ``0:N`` is N seeds.  At most
    :data:`MAX_TASKS` seeds.

    Parameters
    ----------
    text : str
        The ``--seeds`` value as typed.

    Returns
    -------
    list of int
        The seeds, in order, each once.

    Raises
    ------
    triclast.errors.SceneError
        Not one of the three forms, empty, negative, repeated, or more than :data:`MAX_TASKS`.

    Examples
    --------
    >>> parse_seeds("0:4"), parse_seeds("7"), parse_seeds("3,1,2"), parse_seeds("0:10:4")
    ([0, 1, 2, 3], [7], [3, 1, 2], [0, 4, 8])
    >>> parse_seeds("4:2")
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --seeds 4:2 is empty (START:STOP excludes STOP)
    """
    s = str(text).strip()
    try:
        if ":" in s:
            parts = [int(p, 10) for p in s.split(":")]
            if len(parts) not in (2, 3) or (len(parts) == 3 and parts[2] <= 0):
                raise ValueError
            start, stop, step = (*parts, 1)[:3]
            # counted in Python integers: len(range(...)) of a range past 2**63 raises OverflowError
            count = max(0, -(-(stop - start) // step))
            if count > MAX_TASKS:
                raise SceneError(f"--seeds {shown(text)} names {count} seeds, more than {MAX_TASKS}")
            seeds = list(range(start, stop, step))
        else:
            seeds = [int(p, 10) for p in split_values(s, "--seeds")]
    except SceneError:
        raise
    except ValueError:
        raise SceneError(f"--seeds must be START:STOP[:STEP], A,B,C or one seed S (non-negative integers), got {shown(text)}") from None
    if not seeds:
        raise SceneError(f"--seeds {text} is empty (START:STOP excludes STOP)")
    if min(seeds) < 0:
        raise SceneError(f"--seeds must be non-negative, got {text!r}")
    if len(set(seeds)) != len(seeds):
        raise SceneError(f"--seeds {text} names a seed twice")
    return seeds


def _cast(key: str, kind: type[Value], text: str) -> Value:
    t = text.strip()
    try:
        if kind is bool:
            if t.lower() in ("true", "1", "yes", "on"):
                return True
            if t.lower() in ("false", "0", "no", "off"):
                return False
            raise ValueError
        if kind is int:
            return int(t, 10)
        if kind is float:
            return float(t)
        return t
    except ValueError:
        raise SceneError(f"--param {key}: {text!r} is not a valid {kind.__name__}") from None


def parse_param(text: str) -> Param:
    """``KEY=V1,V2,...`` -> (key, [values]); KEY is a scene field (m, a, s0, iterations, ...).

    Parameters
    ----------
    text : str
        The ``--param`` value as typed.

    Returns
    -------
    (str, list of Value)
        The key and its values, each of the type :data:`PARAM_TYPES` gives the key.

    Raises
    ------
    triclast.errors.SceneError
        No ``=``, a key that cannot vary, a value of the wrong type, or a value twice.

    Examples
    --------
    >>> parse_param("m=1,2.5,3"), parse_param("fracture=false")
    (('m', [1.0, 2.5, 3.0]), ('fracture', [False]))
    >>> parse_param("seed=1")  # doctest: +NORMALIZE_WHITESPACE
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --param seed: not a parameter that can vary (use --seeds for seeds); known: a, eps, falling,
    fracture, iterations, layers, m, max_stress, max_triangles, nx, ny, passes, pattern, removal, replenishment, s0, slices,
    stress, unit_weight
    """
    if "=" not in text:
        raise SceneError(f"--param must be KEY=V1,V2,..., got {text!r}")
    key, _, vals = text.partition("=")
    key = key.strip()
    if key not in PARAM_TYPES:
        hint = " (use --seeds for seeds)" if key == "seed" else ""
        raise SceneError(f"--param {key}: not a parameter that can vary{hint}; known: {', '.join(sorted(PARAM_TYPES))}")
    values = [_cast(key, PARAM_TYPES[key], v) for v in split_values(vals, f"--param {key}")]
    if len(set(map(repr, values))) != len(values):
        raise SceneError(f"--param {key}: a value appears twice")
    return key, values


def fmt_value(v: object) -> str:
    """A parameter value as it appears in a task name (no slashes).

    Parameters
    ----------
    v : object
        A parameter's value.

    Returns
    -------
    str
        Booleans as ``true``/``false``, whole floats without ``.0``, ``/`` as ``over`` and ``\\`` as ``bs``.

    Examples
    --------
    >>> fmt_value(3.0), fmt_value(2.5), fmt_value(True), fmt_value("/"), fmt_value("1/100000")
    ('3', '2.5', 'true', 'over', '1over100000')
    """
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        r = repr(v)
        return r[:-2] if r.endswith(".0") else r
    return str(v).replace("/", "over").replace("\\", "bs")


@dataclass(frozen=True)
class Task:
    """One run of an ensemble: a whole scene (seed and parameters applied) and its name.

    Attributes
    ----------
    name : str
        The result folder's name, from the parameters and the seed.
    scene_dict : str
        The full scene as canonical JSON (sorted keys); :meth:`scene` rebuilds it.
    seed : int
    params : tuple of (key, value)
        The parameters this task varies, in the grid's order.
    extras : tuple of str
        Measures the task records besides the standard ones (see
        :data:`EXTRAS`): ``"readings"``, ``"flow"``,
        ``"grading"``.
    options : str
        Canonical JSON of the options of a task function other than
        :func:`~triclast.ensemble.run_task` (e.g. ``triclast paper
        --seeds``), empty for none; part of the key.

    Parameters
    ----------
    name : str
        The result folder's name.
    scene_dict : str
        The scene as canonical JSON.
    seed : int
        Its seed.
    params : tuple of (str, Value)
        The parameters it varies.
    extras : tuple of str
        The extra measures it records.
    options : str
        The task function's options as canonical JSON, or empty.

    Examples
    --------
    >>> t = make_tasks(Scene(nx=2, ny=2), [5], [("m", [3.0])])[0]
    >>> t.name, t.seed, t.params, t.scene().m, len(t.key)
    ('m3_seed0005', 5, (('m', 3.0),), 3.0, 64)
    """

    name: str
    scene_dict: str
    seed: int
    params: tuple[tuple[str, Value], ...] = ()
    extras: tuple[str, ...] = ()
    options: str = ""

    @property
    def key(self) -> str:
        """SHA-256 of the scene JSON (and of the extras and options, when any): two tasks with the same key compute the same thing."""
        text = self.scene_dict
        if self.extras:
            text += "\nextras " + ",".join(self.extras)
        if self.options:
            text += "\noptions " + self.options
        return hashlib.sha256(text.encode()).hexdigest()

    def scene(self) -> Scene:
        """The task's :class:`~triclast.scene.Scene`, rebuilt from ``scene_dict``.

        Returns
        -------
        triclast.scene.Scene
            The scene, validated.

        Examples
        --------
        >>> t = make_tasks(Scene(nx=2, ny=3), [1])[0]
        >>> t.scene() == Scene(nx=2, ny=3, seed=1)
        True
        """
        return Scene.from_dict(json.loads(self.scene_dict))


def make_tasks(base: Scene, seeds: Sequence[int], params: Sequence[tuple[str, Sequence[Value]]] = (), extras: Iterable[str] = (),
               options: Mapping[str, Any] | None = None) -> list[Task]:
    """Every combination of *params* (a list of (key, values)) with every seed, as Tasks.

    The order is the grid's: the first parameter varies slowest, the seed
    fastest.  Every scene is validated here, before anything runs.
    *extras* names measures every task records besides the standard ones;
    *options* (a JSON-ready dict) are the options of the task function.

    Parameters
    ----------
    base : triclast.scene.Scene
        The scene every task starts from.
    seeds : sequence of int
        The seeds.
    params : sequence of (str, sequence of Value)
        The parameters to vary, each with its values (:func:`parse_param`).
    extras : iterable of str
        Keys of :data:`EXTRAS`.
    options : mapping or None
        The task function's options.

    Returns
    -------
    list of Task
        One task a combination, the first parameter slowest, the seed fastest.

    Raises
    ------
    triclast.errors.SceneError
        An unknown extra, a key twice, more than :data:`MAX_TASKS` tasks, or a combination that is no valid scene (named).

    Examples
    --------
    >>> [t.name for t in make_tasks(Scene(nx=2, ny=2), [0, 1], [("m", [2.0, 3.0])])]
    ['m2_seed0000', 'm2_seed0001', 'm3_seed0000', 'm3_seed0001']
    >>> make_tasks(Scene(nx=2, ny=2), [0], [("nx", [1])])
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: nx=1: sample.nx must be >= 2, got 1
    """
    extra_names = tuple(extras)
    opts = json.dumps(options, sort_keys=True) if options else ""
    for x in extra_names:
        if x not in EXTRAS:
            raise SceneError(f"unknown extra measure {x!r} (known: {', '.join(EXTRAS)})")
    keys = [k for k, _ in params]
    if len(set(keys)) != len(keys):
        raise SceneError("a --param key appears twice")
    n = len(seeds)
    for _, values in params:
        n *= len(values)
    if n > MAX_TASKS:
        raise SceneError(f"the grid holds {n} tasks, more than {MAX_TASKS}; run it in parts")
    combos: list[tuple[tuple[str, Value], ...]] = [()]
    for key, values in params:
        combos = [c + ((key, v),) for c in combos for v in values]
    tasks = []
    for combo in combos:
        for seed in seeds:
            try:
                sc = base.replace(seed=seed, **dict(combo))
            except SceneError as exc:
                where = ", ".join(f"{k}={fmt_value(v)}" for k, v in combo)
                raise SceneError(f"{where}: {exc}") from None
            name = "_".join([f"{k}{fmt_value(v)}" for k, v in combo] + [f"seed{seed:04d}"])
            tasks.append(Task(name, json.dumps(sc.to_dict(), sort_keys=True), seed, combo, extra_names, opts))
    return tasks
