"""Outputs: the one writer of everything a command writes, and run folders that never look finished when they are not.

Three shapes of output, one set of rules:

- a run folder (:class:`RunFolder`: ``init``, ``paper``, ``golden``,
  ``ensemble``, ``bench``, ``check --out``), its files listed in run.json;
- a single file (``view --out page.html``, :func:`check_replaceable`),
  recognised as triclast's by a marker in its first lines;
- an index and the folder of files it names (:class:`FileSeries`:
  ``export vtk --out a.pvd`` and ``a_vtk/``).

Whatever the shape: only what triclast wrote is replaced; a symbolic link
is never followed out of the folder (nor is the folder one); every file is
written atomically (:func:`triclast.io.atomic_path`, a temporary name
beside it renamed over it); everything is checked before anything is
removed; only triclast's own temporary names (``.NAME.<12 hex>.tmp``) are
claimed; a FIFO, a device or a socket is never replaced nor opened; an
output is locked (:class:`FolderLock`) while a run writes it; and a series
written again keeps no file of the earlier one.

A run folder holds ``run.json`` whose ``status`` is ``"running"`` while the
run goes on, ``"complete"`` only after every file was written, and
``"interrupted"`` (Ctrl-C, SIGTERM) or ``"failed"`` otherwise.  It also
records the process (``pid``, ``host``): :func:`read_status` reports a
folder whose run.json says ``"running"`` but whose process is gone as
``"died"`` (a SIGKILL, a lost machine).  Every file inside is written
atomically (:func:`triclast.io.atomic_path`), so no file is ever
half-written, and is listed in run.json's ``files`` *before* it is written.

Users' files are sacred.  ``--force`` replaces only what triclast wrote:
the files a run.json (or a golden set's golden.json) lists, its
checkpoint and its temporary files (:func:`owned_entries`).  A folder that
holds anything else is refused, whole, with a line naming what is in the
way; an empty path is never taken for the current folder.

Examples
--------
>>> import pathlib, tempfile
>>> tmp = tempfile.TemporaryDirectory(); out = pathlib.Path(tmp.name) / "run"
>>> with RunFolder(out, command="example", argv=[]) as folder:
...     _ = folder.file("a.txt").write_text("result")
>>> read_status(out), sorted(p.name for p in out.iterdir())
('complete', ['a.txt', 'run.json'])
>>> _ = (out / "thesis.tex").write_text("mine")
>>> RunFolder(out, force=True, command="example")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
triclast.errors.SceneError: output folder ... holds files triclast did not write (thesis.tex); --force replaces only ...: choose ... --out
>>> tmp.cleanup()
"""

from __future__ import annotations

import json
import os
import socket
import stat
import sys
import time
import weakref
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from types import ModuleType, TracebackType
from typing import Literal, Self, cast

from triclast.errors import OutputError, SceneError
from triclast.io import make_folder, write_json
from triclast.paths import check_target, is_temp_name, temp_target

__all__ = ["RunFolder", "RUN_FORMAT", "versions", "read_run", "read_status", "output_path", "owned_entries",
           "clear_output", "remove_entries", "check_replaceable", "check_inside", "process_alive", "FolderLock",
           "FileSeries", "refuse_link"]

#: the ``format`` of run.json
RUN_FORMAT = "triclast-run"

#: files a triclast run may leave beside those its run.json lists
_ALWAYS_OWNED = ("run.json", "checkpoint.json")


def versions(load: bool = False) -> dict[str, str | int | None]:
    """Versions of triclast and of the libraries that can change an answer or a picture (what run.json records).

    A library this process has not loaded cannot have changed anything
    in it: by default it is left out (its key holds None) rather than
    imported just to be named, which would cost a run like ``triclast
    init`` more than its iterations (matplotlib and shapely take a few
    tenths of a second to import).

    Parameters
    ----------
    load : bool
        Import numpy, shapely and matplotlib first, so that every key holds
        a version (a golden file names every one).

    Returns
    -------
    dict of str to str or int or None
        ``triclast``, ``contract`` (:data:`triclast.contract.CONTRACT_VERSION`),
        ``python``, ``numpy``, ``shapely``, ``geos``, ``rtree``,
        ``libspatialindex``, ``matplotlib``.

    Examples
    --------
    >>> import platform
    >>> from triclast.contract import CONTRACT_VERSION
    >>> v = versions()                       # triclast's own index has loaded rtree
    >>> v["contract"] == CONTRACT_VERSION, v["python"] == platform.python_version(), v["rtree"] is not None
    (True, True, True)
    """
    import sys

    from triclast.contract import CONTRACT_VERSION, VERSION

    if load:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
        import shapely  # noqa: F401

    def mod(name: str) -> ModuleType | None:
        return sys.modules.get(name)

    np_, shp, mpl, rt = mod("numpy"), mod("shapely"), mod("matplotlib"), mod("rtree")
    return {
        "triclast": VERSION,
        "contract": CONTRACT_VERSION,
        "python": sys.version.split()[0],  # what platform.python_version() says, without importing it
        "numpy": np_.__version__ if np_ else None,
        "shapely": shp.__version__ if shp else None,
        "geos": shp.geos_version_string if shp else None,
        "rtree": rt.__version__ if rt else None,
        "libspatialindex": (rt.core.rt.SIDX_Version().decode()
                            if rt and hasattr(rt, "core") and hasattr(rt.core.rt, "SIDX_Version") else None),
        "matplotlib": mpl.__version__ if mpl else None,
    }


def output_path(path: str | Path | None, what: str = "--out") -> Path:
    """*path* as a Path, refusing an empty one (``Path("")`` would be the current folder).

    Parameters
    ----------
    path : str or pathlib.Path or None
        What the user gave.
    what : str
        The option's name, for the message.

    Returns
    -------
    pathlib.Path
        The path.

    Raises
    ------
    SceneError
        For None, an empty or blank string, or something that is not a path.

    Examples
    --------
    >>> output_path("out/run")
    PosixPath('out/run')
    >>> output_path("")
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --out is empty; name the output folder (use '.' if you really mean this folder)
    """
    if path is None or (isinstance(path, str) and not path.strip()):
        raise SceneError(f"{what} is empty; name the output folder (use '.' if you really mean this folder)")
    try:
        return Path(path)
    except TypeError:
        raise SceneError(f"{what} must be a path, got {path!r}") from None


def check_replaceable(path: str | Path, marker: str, what: str = "--out") -> Path:
    """Check that the single-file output *path* may be written: absent, or a file triclast wrote (*marker* in its first 4 kB).

    A single-file output (``triclast view --out page.html``) may replace an
    earlier page, never a file of the user's that happens to have that name;
    a symbolic link, a FIFO or a device is never replaced (nor opened: a
    FIFO would wait for a writer for ever).

    Parameters
    ----------
    path : str or pathlib.Path
        The file to write.
    marker : str
        Text every such file triclast writes holds in its first 4 kB.
    what : str
        The option's name, for the messages.

    Returns
    -------
    pathlib.Path
        *path*, ready to be written.

    Raises
    ------
    SceneError
        When *path* is a folder, a link, a FIFO or a device, or a file
        without *marker*.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> _ = (d / "page.html").write_text("<!-- triclast view -->")
    >>> check_replaceable(d / "page.html", "triclast view").name
    'page.html'
    >>> _ = (d / "thesis.tex").write_text("my thesis")
    >>> check_replaceable(d / "thesis.tex", "triclast view")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --out .../thesis.tex exists and was not written by triclast; choose another --out
    >>> tmp.cleanup()
    """
    path = output_path(path, what)
    if path.is_dir() and not path.is_symlink():
        raise SceneError(f"{what} {path} is a folder; give the file to write")
    try:
        check_target(path)
    except OutputError as exc:
        raise SceneError(f"{what} {str(exc).removeprefix('cannot write ')}") from None
    if path.exists():
        try:
            with open(path, "rb") as fh:
                head = fh.read(4096)
        except OSError:
            head = b""
        if marker.encode() not in head:
            raise SceneError(f"{what} {path} exists and was not written by triclast; choose another --out")
    return path


def check_inside(root: str | Path, rel: str, what: str = "output folder") -> Path:
    """``root / rel``, refusing a way from *root* through a symbolic link (or through something not a folder).

    A file of an output folder is written where the folder is, never
    through a link the folder holds to somewhere else.

    Parameters
    ----------
    root : str or pathlib.Path
        The output folder.
    rel : str
        A relative path inside it (no ``..``).
    what : str
        What *root* is, for the messages.

    Returns
    -------
    pathlib.Path
        ``root / rel``.

    Raises
    ------
    SceneError
        When *rel* is not inside *root*, or a folder on its way is a link or
        not a folder.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> check_inside(d, "states/s1.json") == d / "states" / "s1.json"
    True
    >>> (d / "states").symlink_to(d.parent)
    >>> check_inside(d, "states/s1.json")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: output folder ...: states is a symbolic link; triclast never writes through one (remove it ...)
    >>> check_inside(d, "../x")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: '../x' is not a name inside the output folder ...
    >>> tmp.cleanup()
    """
    root = Path(root)
    parts = Path(rel).parts
    if not parts or Path(rel).is_absolute() or ".." in parts:
        raise SceneError(f"{rel!r} is not a name inside the {what} {root}")
    up = root
    for part in parts[:-1]:
        up = up / part
        if up.is_symlink():
            raise SceneError(f"{what} {root}: {up.relative_to(root)} is a symbolic link; triclast never writes through one "
                             "(remove it or choose another --out)")
        if up.exists() and not up.is_dir():
            raise SceneError(f"{what} {root}: {up.relative_to(root)} is not a folder")
    return root / rel


def _process_start(pid: int) -> int | None:
    """The start time of process *pid* in clock ticks since boot (Linux), or None."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            text = fh.read()
        return int(text[text.rindex(")") + 2:].split()[19])
    except (OSError, ValueError, IndexError):
        return None


def process_alive(pid: object, start: int | None = None) -> bool:
    """Whether process *pid* of this host still runs (and, with *start*, is the same process, not a reused pid).

    Parameters
    ----------
    pid : object
        The process id (anything else, or a pid <= 0, is not alive).
    start : int, optional
        Its start time in clock ticks since boot, as run.json records it
        (Linux); another start means the pid was reused.

    Returns
    -------
    bool
        True when it runs.

    Examples
    --------
    >>> import os
    >>> process_alive(os.getpid()), process_alive("1"), process_alive(-5)
    (True, False, False)
    """
    if isinstance(pid, bool) or not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, someone else's
        pass
    except OSError:
        return False
    if start is not None:
        now = _process_start(pid)
        if now is not None and now != start:
            return False
    return True


def _listed(d: object, key: str) -> set[str]:
    v = d.get(key) if isinstance(d, dict) else None
    if isinstance(v, dict):
        v = list(v)
    return {f for f in v if isinstance(f, str)} if isinstance(v, list) else set()


def _json(path: Path) -> dict[str, object] | None:
    try:
        d = json.loads(path.read_text())
    except (OSError, ValueError, RecursionError):
        return None
    return d if isinstance(d, dict) else None


def owned_entries(path: str | Path, also: Iterable[str] = ()) -> tuple[list[str], list[str]]:
    """What in the folder *path* triclast wrote, as (owned, foreign): relative paths, sorted.

    Owned: run.json and what it lists (a run folder), or golden.json and
    what it lists (a golden set), their checkpoint, and triclast's
    temporary files (``.NAME.<12 hex>.tmp``, :func:`triclast.paths.is_temp_name`,
    and no other dot-name); in a folder with no manifest yet, its
    temporary files when one of them is the manifest's (``.run.json.<12
    hex>.tmp``: a run stopped while it wrote its first run.json); a
    sub-folder is owned when all it holds is.
    Everything else is foreign, and so is whatever triclast never writes
    even where a listed name is: a symbolic link (never followed), a FIFO,
    a device or a socket.

    Parameters
    ----------
    path : str or pathlib.Path
        The folder.
    also : iterable of str
        Files the caller knows triclast wrote (an earlier version's output
        without a manifest).

    Returns
    -------
    (list of str, list of str)
        The owned and the foreign entries.

    Raises
    ------
    OutputError
        When the folder cannot be read.

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> _ = (d / "run.json").write_text(json.dumps({"format": RUN_FORMAT, "files": ["a.csv", "pics/b.png"]}))
    >>> (d / "pics").mkdir(); _ = (d / "pics" / "b.png").write_text("png"); _ = (d / "a.csv").write_text("1")
    >>> _ = (d / "notes.txt").write_text("mine")
    >>> owned_entries(d)
    (['a.csv', 'pics', 'pics/b.png', 'run.json'], ['notes.txt'])
    >>> tmp.cleanup()
    """
    path = Path(path)
    listed: set[str] = set(also)
    run = _json(path / "run.json")
    if run is not None and (run.get("format") == RUN_FORMAT or {"status", "command", "versions"} <= set(run)):
        listed |= _listed(run, "files") | set(_ALWAYS_OWNED)
    gold = _json(path / "golden.json")
    if gold is not None and gold.get("format") == "triclast-golden":
        listed |= _listed(gold, "files") | {"golden.json"}
    begun = not listed and _has_manifest_temp(path)
    owned: list[str] = []
    foreign: list[str] = []

    def walk(folder: Path, rel: str) -> bool:
        mine = True
        for child in sorted(folder.iterdir(), key=lambda p: p.name):
            name = f"{rel}{child.name}"
            mode = child.lstat().st_mode
            if stat.S_ISDIR(mode):
                # a folder is triclast's when it holds only triclast's files, at least one
                # (a user's empty folder is the user's), or when it is itself listed
                if not walk(child, name + "/") or not (any(child.iterdir()) or name in listed):
                    if name not in foreign and not any(f.startswith(name + "/") for f in foreign):
                        foreign.append(name)
                    mine = False
                continue
            # a temporary name is triclast's where a manifest says the folder is (or, before any manifest, where
            # the manifest's own temporary file lies: a run stopped while it wrote its first run.json)
            if stat.S_ISREG(mode) and (name in listed or ((listed or (begun and not rel)) and is_temp_name(child.name))):
                owned.append(name)
            else:
                foreign.append(name)
                mine = False
        if rel and mine:
            owned.append(rel.rstrip("/"))
        return mine

    try:
        walk(path, "")
    except OSError as exc:
        raise OutputError(f"cannot read the folder {path}: {exc.strerror or exc}") from None
    return sorted(owned), sorted(foreign)


def _has_manifest_temp(path: Path) -> bool:
    # whether the folder holds a temporary file of run.json or golden.json (``.run.json.<12 hex>.tmp``), a regular file
    try:
        return any(temp_target(c.name) in ("run.json", "golden.json") and stat.S_ISREG(c.lstat().st_mode)
                   for c in path.iterdir())
    except (FileNotFoundError, NotADirectoryError):
        return False


def refuse_link(path: Path, what: str = "output folder", fix: str = "give the folder it points to as --out") -> None:
    """Refuse *path* when it is itself a symbolic link: an output folder is written (and cleared) where it is.

    Parameters
    ----------
    path : pathlib.Path
        The output folder.
    what : str
        What it is, for the message.
    fix : str
        What the user should do instead, for the message.

    Returns
    -------
    None

    Raises
    ------
    SceneError
        When *path* is a symbolic link.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> refuse_link(d)                                 # a folder: nothing to say
    >>> (d / "out").symlink_to(d)
    >>> refuse_link(d / "out")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: output folder .../out is a symbolic link (to ...); triclast never writes through one: ... --out
    >>> tmp.cleanup()
    """
    if path.is_symlink():
        try:
            target = f" (to {os.path.realpath(path)})"
        except OSError:
            target = ""
        raise SceneError(f"{what} {path} is a symbolic link{target}; triclast never writes through one: {fix}")


def clear_output(path: str | Path, force: bool, what: str = "output folder", also: Iterable[str] = ()) -> list[str]:
    """Check that *path* may be written: absent, empty, or (with *force*) holding only triclast's files.

    Nothing is removed here: the caller removes the entries returned
    (:func:`remove_entries`) once every other check passed.

    Parameters
    ----------
    path : str or pathlib.Path
        The output folder.
    force : bool
        Whether a folder of triclast's own files may be replaced.
    what : str
        What the folder is, for the messages.
    also : iterable of str
        Files the caller knows triclast wrote (see :func:`owned_entries`).

    Returns
    -------
    list of str
        The entries that replacing it must remove first (relative paths,
        files before their folders); empty for an absent or empty folder.

    Raises
    ------
    SceneError
        When the folder is a link or not a folder, is not empty and *force*
        is off, or holds anything triclast did not write (then nothing is
        removed, even with *force*).

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> clear_output(d / "new", force=False)
    []
    >>> _ = (d / "run.json").write_text(json.dumps({"format": RUN_FORMAT, "files": ["a.csv"]}))
    >>> _ = (d / "a.csv").write_text("1")
    >>> clear_output(d, force=True)
    ['a.csv', 'run.json']
    >>> clear_output(d, force=False)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: output folder ... is not empty; choose another --out or pass --force
    >>> tmp.cleanup()
    """
    path = Path(path)
    refuse_link(path, what)
    if path.exists() and not path.is_dir():
        raise SceneError(f"output path {path} exists and is not a folder")
    try:
        empty = not path.is_dir() or not any(path.iterdir())
    except OSError as exc:
        raise OutputError(f"cannot read the folder {path}: {exc.strerror or exc}") from None
    if empty:
        return []
    if not force:
        raise SceneError(f"{what} {path} is not empty; choose another --out or pass --force")
    owned, foreign = owned_entries(path, also)
    if foreign:
        shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
        raise SceneError(f"{what} {path} holds files triclast did not write ({shown}); "
                         "--force replaces only triclast's own output: choose another --out")
    # deepest first, so that a folder is empty when its turn comes
    return sorted(owned, key=lambda rel: (-rel.count("/"), (path / rel).is_dir(), rel))


def remove_entries(path: str | Path, entries: Iterable[str]) -> None:
    """Remove *entries* (from :func:`clear_output`) of the folder *path*, files before their folders.

    Parameters
    ----------
    path : str or pathlib.Path
        The folder.
    entries : iterable of str
        Relative paths, in the order :func:`clear_output` gives them (a
        folder after what it holds).

    Returns
    -------
    None

    Raises
    ------
    OutputError
        When one cannot be removed.

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> _ = (d / "run.json").write_text(json.dumps({"format": RUN_FORMAT, "files": ["sub/a.csv"]}))
    >>> (d / "sub").mkdir(); _ = (d / "sub" / "a.csv").write_text("1")
    >>> remove_entries(d, clear_output(d, force=True)); list(d.iterdir())
    []
    >>> tmp.cleanup()
    """
    path = Path(path)
    for rel in entries:
        p = path / rel
        try:
            if p.is_dir() and not p.is_symlink():
                p.rmdir()
            else:
                p.unlink(missing_ok=True)
        except OSError as exc:
            raise OutputError(f"cannot replace {p}: {exc.strerror or exc}") from None


class FolderLock:
    """An exclusive lock on a folder while one process writes it.

    ``flock`` on the folder itself: no file is added to the folder, and the
    lock goes with the process that holds it (a killed run leaves none
    behind; a child forked while it is held, such as ``triclast init``'s
    picture process, drops its copy at once, so the folder is never kept
    locked by anything but its writer).  A second run on the same folder is refused in one line
    instead of both writing it.  On a file system that has no locks the
    folder is written unlocked, as before.

    Parameters
    ----------
    path : str or pathlib.Path
        The folder (it must exist when :meth:`acquire` is called).
    what : str
        What the folder is, for the messages.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> first = FolderLock(d); first.acquire()
    >>> FolderLock(d).acquire()  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: output folder ... is being written by another triclast process ...; wait for it to end or stop it
    >>> first.release(); FolderLock(d).acquire()
    >>> tmp.cleanup()
    """

    def __init__(self, path: str | Path, what: str = "output folder") -> None:
        self.path = Path(path)
        self.what = what
        #: the descriptor of the open lock file while the lock is held, None otherwise
        self.fd: int | None = None

    def acquire(self) -> None:
        """Take the lock (nothing when this object holds it already).

        Returns
        -------
        None

        Raises
        ------
        SceneError
            When another process (or another lock object) holds it: the message
            names the process run.json records.
        OutputError
            When the folder cannot be opened.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory()
        >>> lock = FolderLock(tmp.name); lock.acquire(); lock.acquire()
        >>> lock.fd is not None
        True
        >>> lock.release(); tmp.cleanup()
        """
        import fcntl

        if self.fd is not None:
            return
        try:
            fd = os.open(self.path, os.O_RDONLY | os.O_DIRECTORY)
        except OSError as exc:
            raise OutputError(f"cannot open the folder {self.path}: {exc.strerror or exc}") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            run = read_run(self.path) or {}
            who = f"(process {run.get('pid')} on {run.get('host')})" if "pid" in run else "(a run that has not started yet)"
            raise SceneError(f"{self.what} {self.path} is being written by another triclast process {who}; "
                             "wait for it to end or stop it") from None
        except OSError:
            pass  # no locks on this file system: written unlocked
        self.fd = fd
        _HELD.add(self)

    def release(self) -> None:
        """Drop the lock (nothing when it is not held).

        Returns
        -------
        None

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory()
        >>> lock = FolderLock(tmp.name); lock.acquire(); lock.release()
        >>> lock.fd is None
        True
        >>> again = FolderLock(tmp.name); again.acquire(); again.release(); tmp.cleanup()
        """
        if self.fd is not None:
            os.close(self.fd)  # closing the last descriptor drops the lock
            self.fd = None

    def __del__(self) -> None:
        # a folder checked but never written (a later option refused) does not stay locked
        self.release()


#: the locks this process holds (a forked child closes its copies of them)
_HELD: weakref.WeakSet[FolderLock] = weakref.WeakSet()


def _drop_locks_in_child() -> None:
    # the child's descriptors share the parent's lock: were one kept open, the folder would stay locked after the
    # parent released it, for as long as the child lives
    for lock in list(_HELD):
        if lock.fd is not None:
            os.close(lock.fd)
            lock.fd = None
    _HELD.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_drop_locks_in_child)


class RunFolder:
    """Context manager for a run's output folder (see the module docstring).

    Every check (the folder's contents, a resume's run.json) is made when
    it is built, before anything is written; entering it removes what
    *force* replaces and writes run.json "running"; leaving it writes
    "complete", "interrupted" or "failed".

    Parameters
    ----------
    path : path-like
        The output folder (created when absent).
    force : bool
        Replace the files of an earlier triclast run in *path* (only
        those: a folder holding anything else is refused).
    command : str
        What is running, recorded in run.json.
    info : mapping, optional
        More keys for run.json (the scene, the seed).
    resume : bool
        Continue the unfinished run in *path* (its files are kept, its
        run.json keeps the command line that started it).
    argv : list of str, optional
        The command line recorded in run.json (default ``sys.argv[1:]``).
    also : iterable of str
        Files of the folder that the caller knows triclast wrote although
        no run.json lists them (an earlier version's output): *force*
        replaces them too.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); out = pathlib.Path(tmp.name) / "run"
    >>> with RunFolder(out, command="example", argv=["init"], info={"seed": 1}) as folder:
    ...     _ = folder.file("a.txt").write_text("result")
    >>> run = read_run(out)
    >>> run["status"], run["command"], run["argv"], run["files"], run["seed"]
    ('complete', 'example', ['init'], ['a.txt'], 1)
    >>> RunFolder(out, command="example")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: output folder ... is not empty; choose another --out or pass --force
    >>> tmp.cleanup()
    """

    def __init__(self, path: str | Path, force: bool = False, command: str = "", info: Mapping[str, object] | None = None,
                 resume: bool = False, argv: Sequence[str] | None = None, also: Iterable[str] = ()) -> None:
        self.path = output_path(path)
        self.command = command
        self.info: dict[str, object] = dict(info or {})
        #: the files the run wrote (or is writing), paths relative to the folder: run.json's ``files``
        self.files: list[str] = []
        #: versions of libraries that a process of the run other than this one loaded (the picture painter's
        #: matplotlib): run.json's ``versions`` names them beside this process's own (:func:`versions`)
        self.child_versions: dict[str, str] = {}
        self._gone: set[str] = set()
        self.resume = resume
        self.argv = list(sys.argv[1:] if argv is None else argv)
        self._remove: list[str] = []
        self.also = list(also)
        refuse_link(self.path)
        if self.path.exists() and not self.path.is_dir():
            raise SceneError(f"output path {self.path} exists and is not a folder")
        # held from the checks below to the end of the run: a second run on the folder is refused, not interleaved
        self.lock = FolderLock(self.path)
        if self.path.is_dir():
            self.lock.acquire()
        try:
            if resume:
                previous = read_run(self.path)
                if previous is None:
                    raise SceneError(f"{self.path} holds no run to resume (no readable run.json)")
                if previous.get("command") != command:
                    raise SceneError(f"{self.path} holds a '{previous.get('command')}' run, not a '{command}' run")
                status = read_status(self.path)
                if status == "complete":
                    raise SceneError(f"{self.path} is complete: nothing to resume")
                if status == "running":
                    raise SceneError(f"{self.path} is still running (process {previous.get('pid')} on {previous.get('host')}); "
                                     "stop it first")
                # run.json keeps the command that started the run: a resume re-reads it
                # as the run.json triclast wrote holds them (a list of str, an int, a list): the values go through
                # unchecked, as they always did
                self.argv = cast("list[str]", previous.get("argv", []))
                self.info["resumed"] = cast(int, previous.get("resumed", 0)) + 1
                self.files = [f for f in cast("list[object]", previous.get("files", [])) if isinstance(f, str) and (self.path / f).exists()]
            else:
                self._remove = clear_output(self.path, force, also=self.also)
        except BaseException:
            self.lock.release()
            raise
        self.force = force
        #: ``time.perf_counter()`` when the run started (entering the folder), for run.json's ``seconds``; None before
        self.t0: float | None = None

    def __enter__(self) -> Self:
        if self.lock.fd is None:
            # a folder created now: locked once it exists, and checked again (another run may have filled it meanwhile)
            make_folder(self.path)
            self.lock.acquire()
            if not self.resume:
                self._remove = clear_output(self.path, self.force, also=self.also)
        try:
            remove_entries(self.path, self._remove)
            make_folder(self.path)
        except BaseException:
            self.lock.release()
            raise
        self.t0 = time.perf_counter()
        self._status("running")
        return self

    def file(self, name: str) -> Path:
        """The path of the file *name* in the folder, listed in run.json before anything writes it.

        Parameters
        ----------
        name : str
            A relative path inside the folder.

        Returns
        -------
        pathlib.Path
            Where to write it (atomically: :func:`triclast.io.atomic_path`).

        Raises
        ------
        SceneError
            When a folder on its way is a symbolic link (:func:`check_inside`).

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); out = pathlib.Path(tmp.name) / "run"
        >>> with RunFolder(out, command="example", argv=[]) as folder:
        ...     p = folder.file("pics/fig.png")
        ...     read_run(out)["status"], read_run(out)["files"], p.exists()
        ('running', ['pics/fig.png'], False)
        >>> tmp.cleanup()
        """
        p = check_inside(self.path, name)
        if name not in self.files:
            self.files.append(name)
            if self.t0 is not None:
                # listed before it exists: a run killed while writing it leaves a folder --force may replace
                self._status("running")
        return p

    def finished(self, part: str, name: str) -> Path:
        r"""The path *name*, listed in run.json, and *part* (a journal that becomes *name*) unlisted once it is gone.

        The caller renames *part* to the returned path; until the run ends
        run.json lists both (whichever exists is the run's), and from then
        on only *name*.

        Parameters
        ----------
        part : str
            The journal's name (listed earlier with :meth:`file`).
        name : str
            The finished file's name.

        Returns
        -------
        pathlib.Path
            The path of *name*.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); out = pathlib.Path(tmp.name) / "run"
        >>> with RunFolder(out, command="example", argv=[]) as folder:
        ...     _ = folder.file("rows.part").write_text("1\n")
        ...     _ = (out / "rows.part").rename(folder.finished("rows.part", "rows.csv"))
        >>> read_run(out)["files"]
        ['rows.csv']
        >>> tmp.cleanup()
        """
        p = self.file(name)
        self._gone.add(part)
        return p

    def _status(self, status: str, error: object = None) -> None:
        body: dict[str, object] = {
            "format": RUN_FORMAT,
            "status": status,
            "command": self.command,
            "argv": self.argv,
            "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "seconds": round(time.perf_counter() - self.t0, 3) if self.t0 else 0.0,
            "files": sorted({f for f in self.files if f not in self._gone or (self.path / f).exists()}),
            "pid": os.getpid(),
            "pid_start": _process_start(os.getpid()),
            "host": socket.gethostname(),
            # named at every write: the libraries loaded by then (matplotlib once the run draws), so that the
            # last run.json names every one the run used
            "versions": {**versions(), **self.child_versions},
        }
        body.update(self.info)
        if error:
            body["error"] = error
        write_json(self.path / "run.json", body)

    def __exit__(self, etype: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> Literal[False]:
        try:
            if etype is None:
                self._status("complete")
            elif issubclass(etype, KeyboardInterrupt):
                self._status("interrupted", self.info.get("stopped", "interrupted (Ctrl-C or SIGTERM): the run is not complete"))
                if exc is not None:
                    exc.triclast_folder = str(self.path)  # type: ignore[attr-defined]  # the CLI says which folder it marked
            else:
                self._status("failed", f"{etype.__name__}: {exc}")
        except OutputError:
            if etype is None:
                raise
            # the folder cannot be written any more: the error under way is the one to report
        finally:
            self.lock.release()
        return False


#: the line of a series' index that names every file of its folder the series wrote (see :class:`FileSeries`)
_MANIFEST = "triclast-files:"


class FileSeries:
    """An index file and the folder of files it indexes (a .pvd and its .vtu files), written as one output.

    The rules of a run folder, for an output that is one file and a folder
    beside it (``triclast export vtk --out a.pvd`` writes ``a.pvd`` and
    ``a_vtk/``):

    - the index may replace only an index triclast wrote (*marker* in its
      first 4 kB, :func:`check_replaceable`), and the folder may hold only
      the files that index names (in its manifest line, or as ``file="..."``
      attributes, as indexes written before the manifest did) and
      triclast's temporary files; anything else (a user's file, a
      sub-folder, a symbolic link, a FIFO) refuses the whole export before
      anything is written;
    - the folder itself is never a symbolic link, and it is locked
      (:class:`FolderLock`) while the series is written;
    - every file is listed in the index before it is written: the index
      is first written "incomplete", naming the files of the earlier series
      and each new one as :meth:`file` claims it, so an export stopped at
      any point leaves an index that names everything in the folder;
    - at the end, the files of the earlier series that this one did not
      write are removed, then the complete index is written: no file of an
      earlier run stays in the series.

    Parameters
    ----------
    index : path
        The index file.
    folder : path
        The folder of the files it indexes (beside *index*).
    marker : str
        Text that every index triclast writes holds in its first 4 kB.
    render : callable
        ``render(manifest, complete)``: the index's text, where *manifest*
        is the line (an XML comment) to put in it that names the files, and
        *complete* says whether the series is whole.
    what : str
        The option that named the index, for the messages.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); root = pathlib.Path(tmp.name)
    >>> page = lambda manifest, complete: f"<!-- my index -->\\n{manifest}\\n{'whole' if complete else 'incomplete'}\\n"
    >>> with FileSeries(root / "a.idx", root / "a_files", "my index", page) as series:
    ...     _ = series.file("one.txt").write_text("1")
    >>> (root / "a.idx").read_text().splitlines()[1:]
    ['<!-- triclast-files: ["a_files/one.txt"] -->', 'whole']
    >>> with FileSeries(root / "a.idx", root / "a_files", "my index", page) as series:
    ...     _ = series.file("two.txt").write_text("2")
    >>> sorted(p.name for p in (root / "a_files").iterdir())  # the earlier series' file went
    ['two.txt']
    >>> tmp.cleanup()
    """

    def __init__(self, index: str | Path, folder: str | Path, marker: str, render: Callable[[str, bool], str],
                 what: str = "--out") -> None:
        self.index = check_replaceable(index, marker, what)
        self.folder = Path(folder)
        self.render = render
        self.what = what
        refuse_link(self.folder, f"{what} {self.index}: the folder", "remove the link or choose another --out")
        if self.folder.exists() and not self.folder.is_dir():
            raise SceneError(f"{what} {self.index}: {self.folder} is in the way of its folder of files and is not a folder; "
                             "choose another --out")
        self.earlier = self._earlier_files()
        #: the names of the files of the folder this series has handed out (:meth:`file`), in order
        self.claimed: list[str] = []
        self.lock = FolderLock(self.folder, f"{what} {self.index}: the folder")
        if self.folder.is_dir():
            self.lock.acquire()
        try:
            self._old = self._check_folder()
        except BaseException:
            self.lock.release()
            raise

    def _rel(self, name: str) -> str:
        return f"{self.folder.name}/{name}"

    def _earlier_files(self) -> set[str]:
        import re

        if not self.index.exists():
            return set()
        try:
            text = self.index.read_text(errors="replace")
        except OSError as exc:
            raise OutputError(f"cannot read {self.index}: {exc.strerror or exc}") from None
        names: set[str] = set()
        for line in text.splitlines():
            line = line.strip()
            if line.startswith(f"<!-- {_MANIFEST}") and line.endswith("-->"):
                try:
                    listed = json.loads(line[len(f"<!-- {_MANIFEST}"):-3])
                except ValueError:
                    listed = []
                names |= {f for f in listed if isinstance(f, str)} if isinstance(listed, list) else set()
        # an index written before the manifest line names its files only as its datasets do
        names |= set(re.findall(r"""\bfile=["']([^"'<>]+)["']""", text))
        return names

    def _check_folder(self) -> list[str]:
        """The names in the folder that the earlier series wrote (or triclast's temporary files); SceneError for anything else."""
        if not self.folder.is_dir():
            return []
        owned: list[str] = []
        foreign: list[str] = []
        try:
            for child in sorted(self.folder.iterdir(), key=lambda p: p.name):
                mode = child.lstat().st_mode
                if stat.S_ISREG(mode) and (self._rel(child.name) in self.earlier or is_temp_name(child.name)):
                    owned.append(child.name)
                else:
                    foreign.append(child.name + ("/" if stat.S_ISDIR(mode) else ""))
        except OSError as exc:
            raise OutputError(f"cannot read the folder {self.folder}: {exc.strerror or exc}") from None
        if foreign:
            shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
            why = "" if self.index.exists() else f" (there is no {self.index.name} naming them)"
            raise SceneError(f"{self.what} {self.index}: {self.folder} holds files triclast did not write ({shown}){why}; "
                             "they are never replaced: choose another --out or move them away")
        return owned

    def _manifest(self, names: Iterable[str]) -> str:
        # JSON inside an XML comment, which may not hold "--": every '-' is written as the JSON escape \u002d
        listed = json.dumps(sorted(set(names))).replace("-", "\\u002d")
        return f"<!-- {_MANIFEST} {listed} -->"

    def _write_index(self, complete: bool) -> None:
        names = [self._rel(n) for n in self.claimed]
        if not complete:
            names += [self._rel(n) for n in self._old]
        from triclast.io import write_atomic

        write_atomic(self.index, self.render(self._manifest(names), complete))

    def __enter__(self) -> Self:
        if self.lock.fd is None:
            make_folder(self.folder)
            self.lock.acquire()
            self._old = self._check_folder()
        try:
            self._write_index(complete=False)
        except BaseException:
            self.lock.release()
            raise
        return self

    def file(self, name: str) -> Path:
        r"""The path of the file *name* in the folder, named by the index before anything writes it.

        Parameters
        ----------
        name : str
            A plain file name (no ``/``, not a temporary name of triclast's).

        Returns
        -------
        pathlib.Path
            ``folder / name``.

        Raises
        ------
        SceneError
            For a name that is not a plain file name.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> tmp = tempfile.TemporaryDirectory(); root = pathlib.Path(tmp.name)
        >>> page = lambda manifest, complete: f"<!-- my index -->\n{manifest}\n"
        >>> with FileSeries(root / "a.idx", root / "a_files", "my index", page) as series:
        ...     p = series.file("one.txt")
        ...     p == root / "a_files" / "one.txt", "one.txt" in (root / "a.idx").read_text()
        (True, True)
        >>> tmp.cleanup()
        """
        if "/" in name or name in ("", ".", "..") or is_temp_name(name):
            raise SceneError(f"{name!r} is not a file name for the folder {self.folder}")
        if name not in self.claimed:
            self.claimed.append(name)
            self._write_index(complete=False)
        return self.folder / name

    def __exit__(self, etype: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> Literal[False]:
        try:
            if etype is None:
                for name in self._old:
                    if name not in self.claimed:
                        try:
                            (self.folder / name).unlink(missing_ok=True)
                        except OSError as err:
                            raise OutputError(f"cannot remove {self.folder / name}: {err.strerror or err}") from None
                self._old = []
                self._write_index(complete=True)
        finally:
            self.lock.release()
        return False


def read_run(path: str | Path) -> dict[str, object] | None:
    """The run.json of a run folder.

    Parameters
    ----------
    path : str or pathlib.Path
        The run folder.

    Returns
    -------
    dict or None
        run.json as a dict; None when there is none, or it is unreadable or
        not a JSON object.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> tmp = tempfile.TemporaryDirectory(); d = pathlib.Path(tmp.name)
    >>> read_run(d) is None
    True
    >>> _ = (d / "run.json").write_text('{"status": "complete"}'); read_run(d)
    {'status': 'complete'}
    >>> tmp.cleanup()
    """
    return _json(Path(path) / "run.json")


def read_status(path: str | Path) -> object:
    """run.json's status; ``"died"`` for a folder still "running" whose process on this host is gone.

    Parameters
    ----------
    path : str or pathlib.Path
        The run folder.

    Returns
    -------
    object
        ``"running"``, ``"complete"``, ``"interrupted"``, ``"failed"`` or
        ``"died"`` (what run.json holds, unchecked, otherwise); None without
        a readable run.json.

    Examples
    --------
    >>> import pathlib, tempfile, json
    >>> tmp = tempfile.TemporaryDirectory(); out = pathlib.Path(tmp.name)
    >>> _ = (out / "run.json").write_text(json.dumps({"status": "running", "pid": 2**22 + 1, "host": socket.gethostname()}))
    >>> read_status(out)
    'died'
    >>> tmp.cleanup()
    """
    d = read_run(path)
    if d is None:
        return None
    status = d.get("status")
    if status == "running" and d.get("host") == socket.gethostname() and "pid" in d:
        start = d.get("pid_start")
        if not process_alive(d.get("pid"), start if isinstance(start, int) else None):
            return "died"
    return status
