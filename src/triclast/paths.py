"""What a path names, before triclast reads or replaces it: a regular file, a link, a FIFO, a device; triclast's temporary names.

Reading a FIFO waits for a writer for ever, renaming a file over
``/dev/null`` replaces the device, writing through a symbolic link changes
a file somewhere else: every reader and writer of triclast asks here first
(:func:`regular_file` before reading, :func:`check_target` before
replacing).  A temporary file is triclast's only when its name is one
:func:`temp_name` makes.
"""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path

from triclast.errors import OutputError, StateFormatError

__all__ = ["temp_name", "is_temp_name", "temp_target", "check_target", "regular_file"]


#: triclast's temporary names, and only those: ``.NAME.<12 hex digits>.tmp`` (:func:`temp_name`)
_TEMP = re.compile(r"\.(?P<name>.+)\.[0-9a-f]{12}\.tmp")


def temp_name(path: str | Path) -> Path:
    """A fresh name beside *path* for triclast to write before renaming: ``.NAME.<12 hex digits>.tmp``.

    Only names of this form are triclast's temporary files (:func:`is_temp_name`):
    a user's ``.draft.tmp`` is not one, and ``--force`` leaves it alone.

    Parameters
    ----------
    path : str or Path
        The file to be written.

    Returns
    -------
    Path
        The temporary file's path, in *path*'s folder (the name cut to 200
        characters of *path*'s, so that a long name still fits).

    Examples
    --------
    >>> name = temp_name("/data/run/state.json").name
    >>> name.startswith(".state.json.") and is_temp_name(name) and not is_temp_name(".draft.tmp")
    True
    """
    path = Path(path)
    return path.parent / f".{path.name[:200]}.{os.urandom(6).hex()}.tmp"


def is_temp_name(name: str) -> bool:
    """Whether *name* (a file name, no folder) is one :func:`temp_name` makes.

    Parameters
    ----------
    name : str
        A file name, without its folder.

    Returns
    -------
    bool
        True for ``.NAME.<12 hex digits>.tmp``, False for anything else.

    Examples
    --------
    >>> is_temp_name(".state.json.0123456789ab.tmp"), is_temp_name(".draft.tmp")
    (True, False)
    """
    return temp_target(name) is not None


def temp_target(name: str) -> str | None:
    """The name of the file a temporary name of :func:`temp_name` stands for, or None for any other name.

    Parameters
    ----------
    name : str
        A file name, without its folder.

    Returns
    -------
    str or None
        ``NAME`` of ``.NAME.<12 hex digits>.tmp``; None when *name* is not one.

    Examples
    --------
    >>> temp_target(".run.json.0123456789ab.tmp"), temp_target(".draft.tmp")
    ('run.json', None)
    """
    m = _TEMP.fullmatch(name)
    return None if m is None else m["name"]


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def check_target(path: str | Path) -> Path:
    """*path* as a Path, OutputError when triclast must not replace what is there.

    triclast writes a file by renaming a finished temporary file over it.
    That is right for a regular file; over a symbolic link it would replace
    the link (and a write through it would change a file outside the
    folder), over a FIFO or a device (``/dev/null``, ``/dev/full``) it would
    put a regular file where the device was.  All of these are refused,
    before anything is created.

    Parameters
    ----------
    path : str or Path
        The file triclast is about to write (it may not exist yet).

    Returns
    -------
    Path
        *path*, when it is missing or a regular file.

    Raises
    ------
    OutputError
        When *path* is a symbolic link, a FIFO, a device, a socket or a folder.

    Examples
    --------
    >>> check_target("/dev/null")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    triclast.errors.OutputError: cannot write /dev/null: it is a device, not a regular file; ...
    """
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return path
    except OSError:
        return path  # a parent that is a file, a name too long: the write says why
    if stat.S_ISLNK(st.st_mode):
        raise OutputError(f"cannot write {path}: it is a symbolic link; triclast never writes through one "
                          "(remove the link or choose another path)")
    if not stat.S_ISREG(st.st_mode):
        raise OutputError(f"cannot write {path}: it is {_kind(st.st_mode)}, not a regular file; "
                          "triclast replaces only regular files (choose another path)")
    return path


def regular_file(path: str | Path, what: str = "file") -> Path:
    """*path* as a Path; StateFormatError when it exists and is not a regular file (it is then never opened).

    Opening a FIFO to read waits for a writer for ever, and a device is no
    file triclast wrote; a symbolic link to a regular file is read.

    Parameters
    ----------
    path : str or Path
        The file triclast is about to read.
    what : str
        What the file is, for the message (``"state file"``).

    Returns
    -------
    Path
        *path*, when it is a regular file (or a link to one), or missing or
        unreadable (the read then says which).

    Raises
    ------
    StateFormatError
        When *path* is a FIFO, a device, a socket or a folder.

    Examples
    --------
    >>> regular_file("/dev/null", "state file")
    Traceback (most recent call last):
    ...
    triclast.errors.StateFormatError: /dev/null: the state file is a device, not a regular file; give a regular file
    """
    path = Path(path)
    try:
        st = os.stat(path)
    except OSError:
        return path  # missing or unreadable: the read says which
    if not stat.S_ISREG(st.st_mode):
        raise StateFormatError(f"{path}: the {what} is {_kind(st.st_mode)}, not a regular file; give a regular file")
    return path
