"""The effects a simulation can switch on, one module each.

- :mod:`.removal` (R12's random removal), :mod:`.falling` (R7-R11),
  :mod:`.replenish` (R12's fresh rows), :mod:`.fracture` (R15-R18), with
  the fracture's parts :mod:`.coordination` (R15), :mod:`.weibull`
  (R16-R17), :mod:`.ramp` (R18) and :mod:`.loads` (R21-R27, the
  load-paths stress rule);
- :mod:`.base`: what an effect is, and the detached host that lets a tool
  run an effect's own step without a simulation.

An effect reads and writes the :class:`~triclast.state.State` through its
methods, asks the state's kernel for geometry, and never reaches into
another effect; the :class:`~triclast.simulation.Simulation` calls them
in its loop order.  :func:`build_effects` is the one place effects are
built from names and parameters (scenes, the notebook API, the accuracy
modes and the paper all call it).

Examples
--------
>>> [e.name for e in build_effects(["fracture", "falling"], fracture={"m": 3, "a": 3})]
['falling', 'fracture']
"""

from collections.abc import Iterable, Mapping
from typing import TypedDict, Unpack

from triclast.effects.base import ORDER, Detached, Effect
from triclast.effects.falling import MAX_MOVES, Falling
from triclast.effects.fracture import Fracture
from triclast.effects.removal import Removal
from triclast.effects.replenish import Replenishment
from triclast.errors import SceneError

__all__ = ["Falling", "Fracture", "Removal", "Replenishment", "Effect", "Detached", "ORDER", "EFFECTS",
           "make_effect", "build_effects", "EffectParams"]

#: the effect names, in the order a simulation runs them
EFFECTS = ORDER


class EffectParams(TypedDict, total=False):
    """The parameters of :func:`make_effect` that :func:`build_effects` passes on (a :class:`typing.TypedDict`).

    Attributes
    ----------
    pattern : str
        The split pattern of replenishment rows.
    fracture : mapping, optional
        The fracture effect's keyword arguments.
    max_moves : int
        The falling effect's R8 guard.

    Examples
    --------
    >>> params: EffectParams = {"fracture": {"m": 3, "a": 3}}
    >>> [e.name for e in build_effects(["fracture"], **params)]
    ['fracture']
    """

    pattern: str
    fracture: Mapping[str, object] | None
    max_moves: int


def make_effect(name: str, *, pattern: str = "/", fracture: Mapping[str, object] | None = None,
                max_moves: int = MAX_MOVES) -> Removal | Falling | Replenishment | Fracture:
    r"""The effect called *name*, built from its parameters.

    Parameters
    ----------
    name : {"removal", "falling", "replenishment", "fracture"}
        The effect (:data:`EFFECTS`).
    pattern : {"/", "\\"}
        The split pattern of replenishment rows (the sample's, R5).
    fracture : dict, optional
        Keyword arguments of :class:`~triclast.effects.fracture.Fracture`
        (m and a are required: the calibration is open, MODEL.md R18a).
    max_moves : int
        The R8 guard of the falling effect.

    Returns
    -------
    Removal or Falling or Replenishment or Fracture
        The effect, not yet attached.

    Raises
    ------
    triclast.errors.SceneError
        An unknown name, a fracture without m or a, or a parameter the fracture effect does not take.

    Examples
    --------
    >>> make_effect("falling", max_moves=10).max_moves
    10
    >>> make_effect("fracture", fracture={"m": 3})
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: the fracture effect needs a (no default: MODEL.md R18a)
    """
    if name == "removal":
        return Removal()
    if name == "falling":
        return Falling(max_moves)
    if name == "replenishment":
        return Replenishment(pattern)
    if name == "fracture":
        kw = dict(fracture or {})
        missing = [k for k in ("m", "a") if k not in kw]
        if missing:
            raise SceneError(f"the fracture effect needs {' and '.join(missing)} (no default: MODEL.md R18a)")
        try:
            return Fracture(**kw)  # type: ignore[arg-type]  # a user's parameters: Fracture validates each
        except TypeError as exc:
            raise SceneError(f"fracture parameters: {exc}") from None
    raise SceneError(f"unknown effect {name!r} (known effects: {', '.join(EFFECTS)})")


def build_effects(names: Iterable[str], **params: Unpack[EffectParams]) -> list[Removal | Falling | Replenishment | Fracture]:
    """The effects *names* switches on, in the simulation's order (:data:`EFFECTS`).

    Parameters
    ----------
    names : iterable of str
        The effects' names, in any order, each once.
    **params
        Passed on to :func:`make_effect` (:class:`EffectParams`).

    Returns
    -------
    list of Removal, Falling, Replenishment or Fracture
        One effect per name, in the order a simulation runs them.

    Raises
    ------
    triclast.errors.SceneError
        A name that is no string, named twice, or unknown.

    Examples
    --------
    >>> [e.name for e in build_effects(["fracture", "falling"], fracture={"m": 3, "a": 3})]
    ['falling', 'fracture']
    >>> build_effects(["falling", "falling"])
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: an effect is named twice in ['falling', 'falling']
    """
    names = list(names)
    for n in names:
        if not isinstance(n, str):
            raise SceneError(f"an effect name must be a string, got {n!r}")
    if len(set(names)) != len(names):
        raise SceneError(f"an effect is named twice in {names}")
    known = [n for n in EFFECTS if n in names]
    for n in names:
        if n not in EFFECTS:
            raise SceneError(f"unknown effect {n!r} (known effects: {', '.join(EFFECTS)})")
    return [make_effect(n, **params) for n in known]
