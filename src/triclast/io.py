"""State files and the canonical hash (MODEL.md R20).

The state format (``triclast-state``, version 1) is JSON::

    {
      "format": "triclast-state", "version": 1, "contract": 1,
      "width": 10, "height": 10, "next_id": 219,
      "triangles": [[id, r, "Px", "Py", "Qx", "Qy", "Rx", "Ry"], ...],
      "constraints": {"id": [D, L, R], ...},      # optional; -1 = floor
      "unstable": [id, ...],                       # optional
      "rng": {"pcg64": {"state": "...", "inc": "..."}, "drawn": 7096},  # optional
      "sha256": "..."                              # canonical hash, checked on load
    }

Every coordinate is the exact reduced fraction ``"num/den"``; big integers
(the PCG64 state) are decimal strings so that no JSON reader rounds them.
See :doc:`/formats`.

Examples
--------
>>> from triclast.state import State
>>> st = State(2, 1); _ = st.add((1, 0, 1, 1, 0, 0))
>>> canonical_text(st)
'0 0 1/1 0/1 1/1 1/1 0/1 0/1\\n'
>>> state_hash(st)[:16]
'7a6c0dc88505ebd3'
>>> back = state_from_dict(state_to_dict(st))
>>> state_hash(back) == state_hash(st)
True
"""

from __future__ import annotations

import contextlib
import json
import os
import sys
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import IO, Literal, NotRequired, Protocol, TypedDict, TypeVar, cast, overload

from triclast.build import build_hand_made, set_bookkeeping
from triclast.contract import CONTRACT_VERSION
from triclast.errors import OutputError, StateFormatError, TriclastError
from triclast.kernel.dyadic import fmt
from triclast.paths import check_target, regular_file, temp_name

# the state and the stream are in the signatures (the API reference links them); both modules are loaded with
# the package, before this one, and neither imports it
from triclast.rng import Stream
from triclast.state import State, Tri, require_state

__all__ = [
    "STATE_FORMAT",
    "STATE_VERSION",
    "canonical_text",
    "state_hash",
    "state_to_dict",
    "state_from_dict",
    "save_state",
    "load_state",
    "atomic_path",
    "write_atomic",
    "make_folder",
    "write_json",
    "read_text",
    "read_json",
    "parse_json",
    "stream_from_dict",
    "StateDict",
    "RngDict",
    "Pcg64Dict",
]

#: the ``format`` of a state file
STATE_FORMAT = "triclast-state"
#: the version of the state format this triclast writes and reads
STATE_VERSION = 1

_T = TypeVar("_T")


class Pcg64Dict(TypedDict):
    """The ``pcg64`` entry of a state file's ``rng``: the bit generator's initial 128-bit state and increment, decimal strings.

    Decimal strings, so that no JSON reader rounds them (R14).  Keys of a
    state file's ``rng`` entry (:doc:`/formats`, "The random stream").

    Attributes
    ----------
    state : str
        The PCG64 state before the stream's first draw, a 128-bit integer in
        decimal.
    inc : str
        The PCG64 increment, an odd 128-bit integer in decimal.

    Examples
    --------
    >>> d = state_to_dict(State.solid(2, 1), Stream(7))["rng"]["pcg64"]
    >>> sorted(d) == sorted(Pcg64Dict.__annotations__), int(d["inc"]) % 2
    (True, 1)
    """

    state: str
    inc: str


class RngDict(TypedDict):
    """A state file's ``rng`` entry: the stream's initial state and the number of draws taken (R14).

    Keys of a state file (:doc:`/formats`, "State files").

    Attributes
    ----------
    pcg64 : Pcg64Dict
        The bit generator's initial state and increment.
    drawn : int
        The number of draws the stream has taken since that state; a reader
        skips that many outputs to resume.

    Examples
    --------
    >>> s = Stream(7); _ = s.uniform("remove", None)
    >>> state_to_dict(State.solid(2, 1), s)["rng"]["drawn"]
    1
    """

    pcg64: Pcg64Dict
    drawn: int


class StateDict(TypedDict):
    """A state file's body (``triclast-state``, version 1; :doc:`/formats`): what :func:`state_to_dict` returns.

    The keys the format does not require (its JSON Schema) are not
    required here either; :func:`state_to_dict` writes them all (``rng``
    only with a stream).  A row of ``triangles`` is ``[id, r, Px, Py, Qx,
    Qy, Rx, Ry]``: two ints, then six ``"num/den"`` strings.  Each key is
    the state file's key of that name: :doc:`/formats` ("State files") says
    what it holds and what a reader refuses.

    Attributes
    ----------
    format : str
        :data:`STATE_FORMAT`, ``"triclast-state"``.
    version : int
        :data:`STATE_VERSION`, the version of the state format.
    contract : int, optional
        :data:`~triclast.contract.CONTRACT_VERSION`, the model contract the
        state was made under.
    width, height : int
        W, the period in x, and H, the sample height, in d0.
    next_id : int, optional
        The id the next new triangle takes (ids are never reused, R5).
    triangles : list of list
        One row per triangle in ascending id, ``[id, r, Px, Py, Qx, Qy, Rx,
        Ry]``: r the generation (R1), the vertices' coordinates in d0 (R2).
    constraints : dict of str to list of int, optional
        Id (as a string) to the triangle's recorded ``[D, L, R]`` constraints
        (R9), for the triangles that have them.
    unstable : list of int, optional
        The unstable list, the first to be taken first (R11).
    rng : RngDict, optional
        The stream's position (R14), when the state is saved with a stream.
    sha256 : str, optional
        The state's canonical hash (R20, :func:`state_hash`), lowercase hex;
        checked on reading.

    Examples
    --------
    >>> d: StateDict = state_to_dict(State.solid(2, 1))
    >>> d["format"], d["version"], d["triangles"][0]
    ('triclast-state', 1, [0, 0, '1/1', '0/1', '1/1', '1/1', '0/1', '0/1'])
    """

    format: str
    version: int
    contract: NotRequired[int]
    width: int
    height: int
    next_id: NotRequired[int]
    triangles: list[list[int | str]]
    constraints: NotRequired[dict[str, list[int]]]
    unstable: NotRequired[list[int]]
    rng: NotRequired[RngDict]
    sha256: NotRequired[str]


def _row(t: Tri, scale: int) -> list[int | str]:
    c = t.c
    return [t.id, t.r] + [fmt(v, scale) for v in c]


def canonical_text(state: State) -> str:
    r"""The text whose SHA-256 is the canonical hash of a state (R20).

    One line per triangle in ascending id order, ``<id> <r> Px Py Qx Qy Rx Ry``,
    each coordinate a reduced fraction with its denominator written.

    Parameters
    ----------
    state : State
        A state in the exact kernel's integers (:meth:`triclast.state.State.exact`).

    Returns
    -------
    str
        The text, every line ended by ``\n``.

    Examples
    --------
    >>> st = State.solid(2, 1); _ = st.split(0)
    >>> print(canonical_text(st), end="")
    1 0 0/1 1/1 0/1 0/1 1/1 1/1
    2 0 0/1 0/1 0/1 1/1 -1/1 0/1
    3 0 1/1 1/1 1/1 0/1 2/1 1/1
    4 1 1/2 1/2 1/1 0/1 1/1 1/1
    5 1 1/2 1/2 0/1 0/1 1/1 0/1
    """
    sc = state.scale
    return "".join(" ".join(str(v) for v in _row(t, sc)) + "\n" for t in state)


class _Digest(Protocol):
    # what state_hash asks of a SHA-256 object
    def hexdigest(self) -> str: ...


def _sha256() -> Callable[[bytes], _Digest]:
    # the built-in SHA-256, without loading OpenSSL through hashlib (a few ms of every command)
    sha256: Callable[[bytes], _Digest]
    try:
        from _sha256 import sha256 as builtin  # type: ignore[import-not-found]  # CPython's private module has no stub
        sha256 = builtin
    except ImportError:  # pragma: no cover - a Python built without it
        from hashlib import sha256
    return sha256


def state_hash(state: State) -> str:
    r"""The canonical hash of a state (R20): SHA-256 (hex) of :func:`canonical_text`.

    Two engines agree on a state exactly when the hashes agree.

    Parameters
    ----------
    state : State
        A state in the exact kernel's integers.

    Returns
    -------
    str
        64 hexadecimal digits.

    Examples
    --------
    >>> import hashlib
    >>> st = State(2, 1); _ = st.add((1, 0, 1, 1, 0, 0))      # R20's example
    >>> state_hash(st) == hashlib.sha256(b"0 0 1/1 0/1 1/1 1/1 0/1 0/1\n").hexdigest()
    True
    """
    return _sha256()(canonical_text(require_state(state, "state_hash")).encode("ascii")).hexdigest()


def state_to_dict(state: State, stream: Stream | None = None) -> StateDict:
    """A JSON-ready dict of the state (exact): the body of a version-1 state file.

    Parameters
    ----------
    state : State
        A state in the exact kernel's integers.
    stream : Stream, optional
        The random stream; its initial state and the draws taken are
        recorded as ``rng`` (a scripted :class:`triclast.rng.ReplayStream`
        has none to record).

    Returns
    -------
    StateDict
        Triangles, constraints, unstable list, next id, ``rng`` with a
        stream, and ``sha256`` (:func:`state_hash`).

    Examples
    --------
    >>> st = State.solid(2, 1); st.record(st[0], (-1, -1, -1)); st.push(3)
    >>> d = state_to_dict(st)
    >>> d["constraints"], d["unstable"], d["next_id"], d["sha256"] == state_hash(st), "rng" in d
    ({'0': [-1, -1, -1]}, [3], 4, True, False)
    """
    sc = require_state(state, "state_to_dict").scale
    d: StateDict = {
        "format": STATE_FORMAT,
        "version": STATE_VERSION,
        "contract": CONTRACT_VERSION,
        "width": state.W,
        "height": state.H,
        "next_id": state.next_id,
        "triangles": [_row(t, sc) for t in state],
        "constraints": {str(t.id): list(t.cons) for t in state if t.cons is not None},
        "unstable": list(state.unstable),
    }
    if stream is not None:
        snap = stream.snapshot()
        pcg = snap["pcg64"]
        assert pcg is not None  # a stream with a PCG64 state: a scripted one (ReplayStream) has none to save
        d["rng"] = {
            "pcg64": {"state": str(pcg["state"]), "inc": str(pcg["inc"])},
            "drawn": snap["drawn"],
        }
    d["sha256"] = state_hash(state)
    return d


class _HandRow(TypedDict):
    # a row of "triangles" for build_hand_made: its id and generation checked, its vertices as they are written
    id: int
    r: int
    p: list[object]
    q: list[object]
    r_: list[object]


def _need(d: Mapping[str, object], key: str, kind: type[_T], where: str = "state file") -> _T:
    if key not in d:
        raise StateFormatError(f"{where}: missing key {key!r}")
    v = d[key]
    if not isinstance(v, kind) or isinstance(v, bool):
        raise StateFormatError(f"{where}: {key!r} must be {getattr(kind, '__name__', kind)}, not {type(v).__name__}")
    return v


def state_from_dict(d: object, where: str = "state file", validate: bool = True) -> State:
    """Rebuild a State from :func:`state_to_dict` output, checking everything.

    Parameters
    ----------
    d : object
        The parsed JSON of a state file.
    where : str
        The file's name, for the messages.
    validate : bool
        Check every pair for overlapping interiors (R7); each triangle's
        shape (R1, R2) is checked either way.  False only for a state whose
        pairs were checked already.

    Returns
    -------
    State
        The state, with its constraints, unstable list and next id.

    Raises
    ------
    StateFormatError
        Naming what is wrong: the format or version, a key, a row, a
        triangle, or a hash that does not match the triangles.

    Examples
    --------
    >>> d = state_to_dict(State.solid(2, 1))
    >>> state_hash(state_from_dict(d)) == d["sha256"]
    True
    >>> d["triangles"][0][2] = "1/2"
    >>> state_from_dict(d, where="s.json")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: s.json: ...
    """
    if not isinstance(d, dict):
        raise StateFormatError(f"{where}: not a JSON object")
    if d.get("format") != STATE_FORMAT:
        raise StateFormatError(f"{where}: not a triclast state (format {d.get('format')!r}, expected {STATE_FORMAT!r})")
    version = d.get("version")
    if version != STATE_VERSION:
        raise StateFormatError(f"{where}: state format version {version!r} is not supported (this triclast reads version {STATE_VERSION})")
    contract = d.get("contract", CONTRACT_VERSION)
    if contract != CONTRACT_VERSION:
        raise StateFormatError(f"{where}: written for model contract {contract!r}, this triclast implements contract {CONTRACT_VERSION}")
    width = _need(d, "width", int, where)
    height = _need(d, "height", int, where)
    rows = _need(d, "triangles", list, where)
    tris: list[_HandRow] = []
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 8:
            raise StateFormatError(f"{where}: triangles[{i}] must be [id, r, Px, Py, Qx, Qy, Rx, Ry]")
        tid, r = row[0], row[1]
        if not isinstance(tid, int) or isinstance(tid, bool) or tid < 0:
            raise StateFormatError(f"{where}: triangles[{i}] has a bad id {tid!r}")
        if not isinstance(r, int) or isinstance(r, bool):
            raise StateFormatError(f"{where}: triangle {tid} has a bad generation {r!r}")
        tris.append({"id": tid, "r": r, "p": row[2:4], "q": row[4:6], "r_": row[6:8]})
    try:
        state: State = build_hand_made(
            width,
            height,
            [(t["p"], t["q"], t["r_"]) for t in tris],
            ids=[t["id"] for t in tris],
            generations=[t["r"] for t in tris],
            validate=validate,
        )
    except TriclastError as exc:
        raise StateFormatError(f"{where}: {exc}") from None
    try:
        set_bookkeeping(state, constraints=d.get("constraints", {}), unstable=d.get("unstable", []),
                        next_id=d.get("next_id", state.next_id))
    except TriclastError as exc:
        raise StateFormatError(f"{where}: {exc}") from None
    want = d.get("sha256")
    if want is not None and want != state_hash(state):
        raise StateFormatError(f"{where}: canonical hash does not match the triangles (file altered or truncated)")
    return state


def _read_umask() -> int:
    # os.umask can only be read by setting it; done once, at import, before any thread starts
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


#: the process's umask: what triclast's files and folders get is what any other program's would
UMASK = _read_umask()


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside *path*; on success it is renamed to *path*, else removed.

    The one way triclast writes a file: the file is either complete or
    absent, it gets the permissions the user's umask gives any new file
    (it is created as ``open()`` creates one, not with a temporary file's
    0600), and every ``OSError`` (a parent that is a file, a read-only
    folder, a name too long) becomes one
    :class:`~triclast.errors.OutputError` naming the path and the reason.
    A symbolic link, a folder, a FIFO or a device at *path* is refused
    (:func:`triclast.paths.check_target`), before anything is created and again just
    before the rename.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to write (its folder is created when absent).

    Yields
    ------
    pathlib.Path
        The temporary file (created empty) to write into.

    Raises
    ------
    OutputError
        When the file cannot be written where *path* says.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> tmpdir = tempfile.TemporaryDirectory(); target = pathlib.Path(tmpdir.name) / "out" / "a.txt"
    >>> with atomic_path(target) as tmp:
    ...     _ = tmp.write_text("whole")
    >>> target.read_text(), sorted(p.name for p in target.parent.iterdir())
    ('whole', ['a.txt'])
    >>> with atomic_path(target / "under-a-file") as tmp:  # doctest: +ELLIPSIS
    ...     pass
    Traceback (most recent call last):
    ...
    triclast.errors.OutputError: cannot create the folder .../a.txt: a file of that name exists
    >>> tmpdir.cleanup()
    """
    path = Path(path)
    if not path.name:
        raise OutputError(f"cannot write {str(path)!r}: not a file name")
    check_target(path)
    tmp = None
    try:
        make_folder(path.parent)
        # a fresh name beside the file (what tempfile.mkstemp does, without importing tempfile and
        # random), created with the mode an ordinary open() gives: 0666 less the umask
        while True:
            tmp = temp_name(path)
            try:
                os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
                break
            except FileExistsError:
                continue
        yield tmp
        check_target(path)  # what the write took time over may have been replaced meanwhile
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        if isinstance(exc, TriclastError):
            raise
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def make_folder(path: str | Path) -> Path:
    """Create the folder *path* and its parents; OutputError (one line) when that cannot be done.

    Parameters
    ----------
    path : str or pathlib.Path
        The folder.

    Returns
    -------
    pathlib.Path
        *path* (an existing folder is left as it is).

    Raises
    ------
    OutputError
        When a file is in the way or the folder cannot be created.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory()
    >>> make_folder(pathlib.Path(tmp.name) / "a" / "b").is_dir()
    True
    >>> make_folder("/proc/version/sub")
    Traceback (most recent call last):
    ...
    triclast.errors.OutputError: cannot create the folder /proc/version/sub: /proc/version is a file, not a folder
    >>> tmp.cleanup()
    """
    path = Path(path)
    if path.is_dir():
        return path
    for up in (path, *path.parents):
        if up.exists() or up.is_symlink():
            if not up.is_dir():
                why = "a file of that name exists" if up == path else f"{up} is a file, not a folder"
                raise OutputError(f"cannot create the folder {path}: {why}")
            break
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create the folder {path}: {exc.strerror or exc}") from None
    return path


def write_atomic(path: str | Path, data: str | bytes | Callable[[IO[str]], object], mode: str = "w") -> None:
    r"""Write a file so that it is either complete or absent (see :func:`atomic_path`).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    data : str, bytes or callable
        Text, bytes, or a function that writes into the open (text) file.
    mode : str
        The mode the temporary file is opened in, ``"w"`` (``"b"`` is added
        for bytes).

    Returns
    -------
    None

    Raises
    ------
    OutputError
        When the file cannot be written.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "a.txt"
    >>> write_atomic(p, "one\n"); write_atomic(p, lambda fh: fh.write("two\n")); p.read_text()
    'two\n'
    >>> write_atomic(p, b"\x00"); p.read_bytes()
    b'\x00'
    >>> tmp.cleanup()
    """
    with atomic_path(path) as tmp:
        with open(tmp, mode + ("b" if isinstance(data, bytes) else "")) as fh:
            if callable(data):
                data(fh)
            else:
                fh.write(data)


def write_json(path: str | Path, obj: object) -> None:
    # streamed: the same text as json.dumps(obj, indent=1) + "\n", without holding it all (a large state's file)
    r"""Write *obj* as JSON (``indent=1``, a final newline), atomically (:func:`write_atomic`).

    The text is streamed into the file: the same text as
    ``json.dumps(obj, indent=1) + "\n"``, without holding it all (a large
    state's file).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    obj : object
        Anything ``json.dump`` writes.

    Returns
    -------
    None

    Raises
    ------
    OutputError
        When the file cannot be written.

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "a.json"
    >>> write_json(p, {"a": [1, 2]}); p.read_text() == json.dumps({"a": [1, 2]}, indent=1) + "\n"
    True
    >>> tmp.cleanup()
    """
    def write(fh: IO[str]) -> None:
        json.dump(obj, fh, indent=1)
        fh.write("\n")

    write_atomic(path, write)


def save_state(path: str | Path, state: State, stream: Stream | None = None) -> None:
    """Write *state* (and the stream's position) as a version-1 state file, atomically.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    state : State
        A state in the exact kernel's integers.
    stream : Stream, optional
        The random stream, so that a run can go on from the file (R14).

    Returns
    -------
    None

    Raises
    ------
    OutputError
        When the file cannot be written.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "state.json"
    >>> st = State.solid(2, 1); s = Stream(3); _ = s.uniform("remove", None)
    >>> save_state(p, st, s)
    >>> back, stream = load_state(p, with_stream=True)
    >>> state_hash(back) == state_hash(st), stream.drawn, stream.uniform("remove", None) == s.uniform("remove", None)
    (True, 1, True)
    >>> tmp.cleanup()
    """
    if isinstance(cast(object, path), State):  # the arguments swapped: what the annotations cannot stop at run time
        raise TypeError("save_state takes the path first: save_state(path, state)")
    write_json(path, state_to_dict(require_state(state, "save_state"), stream))


def read_text(path: str | Path, what: str = "file", missing: str | None = None) -> str:
    r"""The text of the file *path*; StateFormatError naming the file when it cannot be read.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (a regular file: a FIFO or a device is refused, never opened).
    what : str
        What the file is, for the messages.
    missing : str, optional
        The message when it does not exist (default ``"no such <what>"``).

    Returns
    -------
    str
        Its text.

    Raises
    ------
    StateFormatError
        When it is missing, not a regular file, or cannot be read as text.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "scene.toml"
    >>> read_text(p, "scene")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: .../scene.toml: no such scene
    >>> _ = p.write_text("[sample]\n"); read_text(p, "scene")
    '[sample]\n'
    >>> tmp.cleanup()
    """
    path = regular_file(path, what)
    try:
        return path.read_text()
    except FileNotFoundError:
        raise StateFormatError(f"{path}: {missing or f'no such {what}'}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise StateFormatError(f"{path}: cannot read ({exc})") from None


def read_json(path: str | Path, what: str = "file", missing: str | None = None) -> object:
    """The JSON in the file *path*; StateFormatError naming the file when it cannot be read or parsed.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    what : str
        What the file is, for the messages.
    missing : str, optional
        The message when it does not exist.

    Returns
    -------
    object
        The parsed JSON.

    Raises
    ------
    StateFormatError
        When it is missing or unreadable, or not JSON (:func:`parse_json`).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "a.json"
    >>> _ = p.write_text('{"a": 1}'); read_json(p)
    {'a': 1}
    >>> tmp.cleanup()
    """
    return parse_json(read_text(path, what, missing), path)


def parse_json(text: str, path: str | Path, line: int | None = None) -> object:
    """``json.loads`` with every way it can fail turned into one StateFormatError line.

    Besides malformed JSON, Python refuses integers of more than 4300 digits
    (``ValueError``) and nesting deeper than its recursion limit
    (``RecursionError``); neither is a file triclast writes, and both must
    read as "this file is wrong", not as a traceback.

    Parameters
    ----------
    text : str
        The JSON text.
    path : str or pathlib.Path
        Where it came from, for the message.
    line : int, optional
        Its line in that file (a JSON-lines file); None for a whole file.

    Returns
    -------
    object
        The parsed JSON.

    Raises
    ------
    StateFormatError
        When *text* is not JSON triclast could have written.

    Examples
    --------
    >>> parse_json("[1, 2]", "a.json")
    [1, 2]
    >>> parse_json('{"a": ', "a.json")
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: a.json: not valid JSON (Expecting value at line 1); truncated?
    >>> parse_json("[" * 100000, "deep.json", line=3)
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: deep.json: line 3 JSON nested too deeply to be a triclast file
    """
    where = f"{path}: line {line}" if line is not None else f"{path}:"
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        at = "" if line is not None else f" at line {exc.lineno}"
        raise StateFormatError(f"{where} not valid JSON ({exc.msg}{at}); truncated?") from None
    except RecursionError:
        raise StateFormatError(f"{where} JSON nested too deeply to be a triclast file") from None
    except ValueError:  # the int digit limit is json's only other ValueError
        raise StateFormatError(
            f"{where} holds an integer of more than {sys.get_int_max_str_digits()} digits, which no triclast file has"
        ) from None


@overload
def load_state(path: str | Path, with_stream: Literal[False] = False) -> State: ...
@overload
def load_state(path: str | Path, with_stream: Literal[True]) -> tuple[State, Stream]: ...
@overload
def load_state(path: str | Path, with_stream: bool) -> State | tuple[State, Stream]: ...
def load_state(path: str | Path, with_stream: bool = False) -> State | tuple[State, Stream]:
    """Read a state file; with *with_stream*, also the Stream positioned where it was saved.

    Parameters
    ----------
    path : str or pathlib.Path
        The state file (:func:`save_state` writes them).
    with_stream : bool
        Also return the random stream of its ``rng`` entry.

    Returns
    -------
    State or (State, Stream)
        The state; with *with_stream*, the state and the stream.

    Raises
    ------
    StateFormatError
        When the file is missing, not JSON, not a state file of this version,
        or (with *with_stream*) holds no stream.
    TypeError
        When *path* is not a path.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); p = pathlib.Path(tmp.name) / "state.json"
    >>> save_state(p, State.solid(3, 2))
    >>> len(load_state(p)), load_state(p).W
    (12, 3)
    >>> load_state(p, with_stream=True)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: .../state.json: holds no random stream position ('rng')
    >>> load_state(None)
    Traceback (most recent call last):
    ...
    TypeError: load_state(path): path must be a state file's path (str or Path), not NoneType
    >>> tmp.cleanup()
    """
    if not isinstance(path, (str, Path)):
        raise TypeError(f"load_state(path): path must be a state file's path (str or Path), not {type(path).__name__}")
    d = read_json(path, "state file")
    state = state_from_dict(d, where=str(path))
    if not with_stream:
        return state
    assert isinstance(d, dict)  # state_from_dict refused anything else
    return state, stream_from_dict(d, where=path)


def stream_from_dict(d: Mapping[str, object], where: str | Path = "state file") -> Stream:
    """The Stream a state dict's ``rng`` entry describes, positioned where it was saved.

    Parameters
    ----------
    d : mapping
        A state file's body (or a checkpoint's ``state``).
    where : str or pathlib.Path
        Its file, for the messages.

    Returns
    -------
    Stream
        A PCG64 stream with ``drawn`` draws already taken: its next draw is
        the one the saved run would have taken next (R14).

    Raises
    ------
    StateFormatError
        When there is no ``rng`` entry or it is not a PCG64 state.

    Examples
    --------
    >>> s = Stream(11); _ = [s.uniform("remove", None) for _ in range(5)]
    >>> back = stream_from_dict(state_to_dict(State.solid(2, 1), s))
    >>> back.drawn, back.uniform("remove", None) == s.uniform("remove", None)
    (5, True)
    """
    rng = d.get("rng")
    if rng is None:
        raise StateFormatError(f"{where}: holds no random stream position ('rng')")
    if not isinstance(rng, dict):
        raise StateFormatError(f"{where}: bad 'rng' entry")
    try:
        state, inc, drawn = int(rng["pcg64"]["state"]), int(rng["pcg64"]["inc"]), rng["drawn"]
    except (KeyError, TypeError, ValueError):
        raise StateFormatError(f"{where}: bad 'rng' entry") from None
    # PCG64's state and increment are 128-bit numbers, the increment odd; a count of draws is an integer >= 0
    if not 0 <= state < 2**128 or not 0 < inc < 2**128 or inc % 2 == 0:
        raise StateFormatError(f"{where}: rng.pcg64 is not a PCG64 state (128-bit state, odd 128-bit increment)")
    if isinstance(drawn, bool) or not isinstance(drawn, int) or not 0 <= drawn < 2**64:
        raise StateFormatError(f"{where}: rng.drawn must be the number of draws taken, an integer >= 0, got {drawn!r}"[:300])
    return Stream(state={"state": state, "inc": inc}, drawn=drawn)
