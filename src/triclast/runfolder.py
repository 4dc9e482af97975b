"""Output folders: the one writer of a run's folder, which never looks finished when it is not.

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
>>> out = pathlib.Path(tempfile.mkdtemp()) / "run"
>>> with RunFolder(out, command="example", argv=[]) as folder:
...     _ = folder.file("a.txt").write_text("result")
>>> read_status(out), sorted(p.name for p in out.iterdir())
('complete', ['a.txt', 'run.json'])
>>> _ = (out / "thesis.tex").write_text("mine")
>>> RunFolder(out, force=True, command="example")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
triclast.errors.SceneError: output folder ... holds files triclast did not write (thesis.tex); --force replaces only ...: choose ... --out
"""

from __future__ import annotations

import json
import os
import socket
import sys
import time
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from types import ModuleType, TracebackType
from typing import Literal, Self, cast

from triclast.errors import OutputError, SceneError
from triclast.io import make_folder, write_json

__all__ = ["RunFolder", "RUN_FORMAT", "versions", "read_run", "read_status", "output_path", "owned_entries",
           "clear_output", "remove_entries", "check_replaceable", "process_alive"]

#: the ``format`` of run.json
RUN_FORMAT = "triclast-run"

#: files a triclast run may leave beside those its run.json lists
_ALWAYS_OWNED = ("run.json", "checkpoint.json")


def versions(load: bool = False) -> dict[str, str | int | None]:
    """Versions of triclast and of the libraries that can change an answer or a picture.

    A library this process has not loaded cannot have changed anything
    in it: by default it is left out (its key holds None) rather than
    imported just to be named, which would cost a run like ``triclast
    init`` more than its iterations (matplotlib and shapely take a few
    tenths of a second to import).  *load* imports them all (a golden
    file names every one).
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
    """SceneError when the file *path* exists and is not one triclast wrote (its first 4 kB lack *marker*).

    A single-file output (``triclast view --out page.html``) may replace an
    earlier page, never a file of the user's that happens to have that name.

    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "thesis.tex"
    >>> _ = p.write_text("my thesis")
    >>> check_replaceable(p, "triclast view")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.SceneError: --out .../thesis.tex exists and was not written by triclast; choose another --out
    """
    path = output_path(path, what)
    if path.is_dir():
        raise SceneError(f"{what} {path} is a folder; give the file to write")
    if path.exists() or path.is_symlink():
        try:
            with open(path, "rb") as fh:
                head = fh.read(4096)
        except OSError:
            head = b""
        if marker.encode() not in head:
            raise SceneError(f"{what} {path} exists and was not written by triclast; choose another --out")
    return path


def _process_start(pid: int) -> int | None:
    """The start time of process *pid* in clock ticks since boot (Linux), or None."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            text = fh.read()
        return int(text[text.rindex(")") + 2:].split()[19])
    except (OSError, ValueError, IndexError):
        return None


def process_alive(pid: object, start: int | None = None) -> bool:
    """Whether process *pid* of this host still runs (and, with *start*, is the same process, not a reused pid)."""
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


def owned_entries(path: str | Path) -> tuple[list[str], list[str]]:
    """What in the folder *path* triclast wrote, as (owned, foreign): relative paths, sorted.

    Owned: run.json and what it lists (a run folder), or golden.json and
    what it lists (a golden set), their checkpoint, and triclast's
    temporary files (``.NAME.XXXX.tmp``); a sub-folder is owned when all it
    holds is.  Everything else is foreign.
    """
    path = Path(path)
    listed: set[str] = set()
    run = _json(path / "run.json")
    if run is not None and (run.get("format") == RUN_FORMAT or {"status", "command", "versions"} <= set(run)):
        listed |= _listed(run, "files") | set(_ALWAYS_OWNED)
    gold = _json(path / "golden.json")
    if gold is not None and gold.get("format") == "triclast-golden":
        listed |= _listed(gold, "files") | {"golden.json"}
    owned: list[str] = []
    foreign: list[str] = []

    def walk(folder: Path, rel: str) -> bool:
        mine = True
        for child in sorted(folder.iterdir(), key=lambda p: p.name):
            name = f"{rel}{child.name}"
            if child.is_dir() and not child.is_symlink():
                # a folder is triclast's when it holds only triclast's files, at least one
                # (a user's empty folder is the user's), or when it is itself listed
                if not walk(child, name + "/") or not (any(child.iterdir()) or name in listed):
                    if name not in foreign and not any(f.startswith(name + "/") for f in foreign):
                        foreign.append(name)
                    mine = False
                continue
            if name in listed or (child.name.startswith(".") and child.name.endswith(".tmp") and listed):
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


def clear_output(path: str | Path, force: bool, what: str = "output folder") -> list[str]:
    """Check that *path* may be written: absent, empty, or (with *force*) holding only triclast's files.

    Returns the entries that replacing it must remove first (relative
    paths, files before their folders).  Raises SceneError when the
    folder is not empty and *force* is off, or when it holds anything
    triclast did not write (then nothing is removed, even with *force*).
    """
    path = Path(path)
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
    owned, foreign = owned_entries(path)
    if foreign:
        shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
        raise SceneError(f"{what} {path} holds files triclast did not write ({shown}); "
                         "--force replaces only triclast's own output: choose another --out")
    # deepest first, so that a folder is empty when its turn comes
    return sorted(owned, key=lambda rel: (-rel.count("/"), (path / rel).is_dir(), rel))


def remove_entries(path: str | Path, entries: Iterable[str]) -> None:
    """Remove *entries* (from :func:`clear_output`) of the folder *path*; OutputError on failure."""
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


class RunFolder:
    """Context manager for a run's output folder (see the module docstring).

    Parameters
    ----------
    path : path-like
    force : bool
        Replace the files of an earlier triclast run in *path* (only
        those: a folder holding anything else is refused).
    command : str
        What is running, recorded in run.json.
    resume : bool
        Continue the unfinished run in *path* (its files are kept, its
        run.json keeps the command line that started it).
    argv : list of str, optional
        The command line recorded in run.json (default ``sys.argv[1:]``).
    """

    def __init__(self, path: str | Path, force: bool = False, command: str = "", info: Mapping[str, object] | None = None,
                 resume: bool = False, argv: Sequence[str] | None = None) -> None:
        self.path = output_path(path)
        self.command = command
        self.info: dict[str, object] = dict(info or {})
        self.files: list[str] = []
        self.resume = resume
        self.argv = list(sys.argv[1:] if argv is None else argv)
        self._remove: list[str] = []
        if self.path.exists() and not self.path.is_dir():
            raise SceneError(f"output path {self.path} exists and is not a folder")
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
            self._remove = clear_output(self.path, force)
        self.force = force
        self.t0: float | None = None

    def __enter__(self) -> Self:
        remove_entries(self.path, self._remove)
        make_folder(self.path)
        self.t0 = time.perf_counter()
        self._status("running")
        return self

    def file(self, name: str) -> Path:
        """The path of the file *name* in the folder, listed in run.json before anything writes it."""
        p = self.path / name
        if name not in self.files:
            self.files.append(name)
            if self.t0 is not None:
                # listed before it exists: a run killed while writing it leaves a folder --force may replace
                self._status("running")
        return p

    def _status(self, status: str, error: object = None) -> None:
        body: dict[str, object] = {
            "format": RUN_FORMAT,
            "status": status,
            "command": self.command,
            "argv": self.argv,
            "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "seconds": round(time.perf_counter() - self.t0, 3) if self.t0 else 0.0,
            "files": sorted(set(self.files)),
            "pid": os.getpid(),
            "pid_start": _process_start(os.getpid()),
            "host": socket.gethostname(),
            # named at every write: the libraries loaded by then (matplotlib once the run draws), so that the
            # last run.json names every one the run used
            "versions": versions(),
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
        return False


def read_run(path: str | Path) -> dict[str, object] | None:
    """The run.json of a run folder as a dict, or None when there is none or it is unreadable."""
    return _json(Path(path) / "run.json")


def read_status(path: str | Path) -> object:
    """run.json's status; ``"died"`` for a folder still "running" whose process on this host is gone.

    >>> import pathlib, tempfile, json
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (out / "run.json").write_text(json.dumps({"status": "running", "pid": 2**22 + 1, "host": socket.gethostname()}))
    >>> read_status(out)
    'died'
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
