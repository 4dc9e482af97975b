"""Output folders that never look finished when they are not.

A run folder holds ``run.json`` whose ``status`` is ``"running"`` while the
run goes on, ``"complete"`` only after every file was written, and
``"interrupted"`` (Ctrl-C) or ``"failed"`` otherwise.  Every file inside is
written atomically (temp file + rename), so no file is ever half-written.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from triclast.errors import SceneError
from triclast.io import write_json

__all__ = ["RunFolder", "versions", "read_run", "read_status"]


def versions(load=False):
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

    def mod(name):
        return sys.modules.get(name)

    numpy, shapely, matplotlib, rtree = mod("numpy"), mod("shapely"), mod("matplotlib"), mod("rtree")
    return {
        "triclast": VERSION,
        "contract": CONTRACT_VERSION,
        "python": sys.version.split()[0],  # what platform.python_version() says, without importing it
        "numpy": numpy.__version__ if numpy else None,
        "shapely": shapely.__version__ if shapely else None,
        "geos": shapely.geos_version_string if shapely else None,
        "rtree": rtree.__version__ if rtree else None,
        "libspatialindex": (rtree.core.rt.SIDX_Version().decode()
                            if rtree and hasattr(rtree, "core") and hasattr(rtree.core.rt, "SIDX_Version") else None),
        "matplotlib": matplotlib.__version__ if matplotlib else None,
    }


class RunFolder:
    """Context manager for a run's output folder.

    Parameters
    ----------
    path : path-like
    force : bool
        Allow writing into an existing non-empty folder (its old run.json
        is replaced at once by a "running" one).
    command : str
        What is running, recorded in run.json.
    resume : bool
        Continue the unfinished run in *path* (its files are kept, its
        run.json keeps the command line that started it).
    argv : list of str, optional
        The command line recorded in run.json (default ``sys.argv[1:]``).
    """

    def __init__(self, path, force=False, command="", info=None, resume=False, argv=None):
        self.path = Path(path)
        self.command = command
        self.info = dict(info or {})
        self.files = []
        self.resume = resume
        self.argv = list(sys.argv[1:] if argv is None else argv)
        if self.path.exists() and not self.path.is_dir():
            raise SceneError(f"output path {self.path} exists and is not a folder")
        if resume:
            previous = read_run(self.path)
            if previous is None:
                raise SceneError(f"{self.path} holds no run to resume (no readable run.json)")
            if previous.get("command") != command:
                raise SceneError(f"{self.path} holds a '{previous.get('command')}' run, not a '{command}' run")
            if previous.get("status") == "complete":
                raise SceneError(f"{self.path} is complete: nothing to resume")
            # run.json keeps the command that started the run: a resume re-reads it
            self.argv = previous.get("argv", [])
            self.info["resumed"] = previous.get("resumed", 0) + 1
            self.files = [f for f in previous.get("files", []) if (self.path / f).exists()]
        elif self.path.is_dir() and any(self.path.iterdir()) and not force:
            raise SceneError(f"output folder {self.path} is not empty; choose another --out or pass --force")
        self.force = force
        self.t0 = None

    def __enter__(self):
        if self.force and not self.resume and self.path.is_dir():
            for child in self.path.iterdir():
                if child.is_dir():
                    import shutil

                    shutil.rmtree(child)
                else:
                    child.unlink()
        self.path.mkdir(parents=True, exist_ok=True)
        self.t0 = time.perf_counter()
        self._status("running")
        return self

    def file(self, name):
        p = self.path / name
        self.files.append(name)
        return p

    def _status(self, status, error=None):
        body = {
            "status": status,
            "command": self.command,
            "argv": self.argv,
            "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "seconds": round(time.perf_counter() - self.t0, 3) if self.t0 else 0.0,
            "files": sorted(set(self.files)),
            "versions": versions(),
        }
        body.update(self.info)
        if error:
            body["error"] = error
        write_json(self.path / "run.json", body)

    def __exit__(self, etype, exc, tb):
        if etype is None:
            self._status("complete")
        elif issubclass(etype, KeyboardInterrupt):
            self._status("interrupted", "interrupted (Ctrl-C or SIGTERM); the files present are what was finished")
        else:
            self._status("failed", f"{etype.__name__}: {exc}")
        return False


def read_run(path):
    """The run.json of a run folder as a dict, or None when there is none or it is unreadable."""
    try:
        d = json.loads((Path(path) / "run.json").read_text())
    except (OSError, ValueError, RecursionError):
        return None
    return d if isinstance(d, dict) else None


def read_status(path):
    d = read_run(path)
    return None if d is None else d.get("status")
