"""Progress for whoever watches a long command: a tqdm bar on a terminal, a line every few seconds in a log.

A command's stderr that is not a terminal (a CI log, a batch job's file, a
pipe) cannot show a bar that redraws itself; it gets whole lines instead,
at most and at least every :data:`EVERY` seconds while a stage runs, from
a timer thread, so that a stage whose counter moves rarely (an ensemble's
task, figure 4's study in a second process, the drawing of the figures)
is never silent for longer.  Only the innermost stage still running
prints: one line per period, never two bars interleaved.

>>> import io
>>> log = io.StringIO()
>>> bar = bar_for(10, "init", unit="it", stream=log, every=60)
>>> bar.update(4)
>>> bar.line()
'init: 4/10 it (40 %), 0 s'
>>> bar.close()
"""

from __future__ import annotations

import math
import os
import sys
import threading
import time
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:
    from tqdm import tqdm

__all__ = ["EVERY", "ENVIRONMENT", "Lines", "bar_for", "interval"]

#: seconds between two progress lines in a log (the environment variable :data:`ENVIRONMENT` changes it)
EVERY = 5.0
#: the environment variable that sets the seconds between two progress lines (a positive number)
ENVIRONMENT = "TRICLAST_PROGRESS_SECONDS"


def interval() -> float:
    """The seconds between two progress lines: ``$TRICLAST_PROGRESS_SECONDS``, or :data:`EVERY`.

    Returns
    -------
    float
        A positive, finite number of seconds; a value of the variable that
        is not one is ignored (progress is no reason to stop a run).

    Examples
    --------
    >>> 0 < interval() < float("inf")
    True
    """
    text = os.environ.get(ENVIRONMENT)
    if text:
        try:
            v = float(text)
        except ValueError:
            return EVERY
        if math.isfinite(v) and v > 0:
            return v
    return EVERY


class Lines:
    """A progress bar written as whole lines: the part of tqdm's interface triclast's commands use.

    ``desc: n/total unit (pct %), postfix, seconds`` is printed every
    *every* seconds while the bar is open and short of its total (by one
    timer thread for the process, whatever the counter does), and nothing
    when it closes: the command's own summary lines say how each stage
    ended.  Of the bars open at once, the one opened last that is short
    of its total prints.

    Parameters
    ----------
    total : int, optional
        The count the stage goes to; None when it is not known.
    desc : str
        The stage's name, which starts each line.
    unit : str
        What is counted (``"it"``, ``"pass"``, ``"task"``); ``""``: nothing,
        the line says what is under way (the postfix) and since when.
    stream : file-like, optional
        Where the lines go (default: ``sys.stderr`` as it is when a line is printed).
    every : float, optional
        Seconds between two lines (default :func:`interval`).
    initial : int
        The count the bar starts at (a resumed run).

    Examples
    --------
    >>> import io
    >>> log = io.StringIO()
    >>> bar = Lines(None, "compress", unit="pass", stream=log, every=60)
    >>> bar.update(3)
    >>> bar.set_postfix(triangles=180, refresh=False)
    >>> bar.line()
    'compress: 3 pass, triangles=180, 0 s'
    >>> bar.close()
    """

    def __init__(self, total: float | None, desc: str, unit: str = "it", stream: TextIO | None = None,
                 every: float | None = None, initial: int = 0) -> None:
        self.total = total
        self.desc = desc
        self.unit = unit
        self.n = initial
        self.postfix = ""
        self.stream = stream
        self.every = every if every is not None else interval()
        self.t0 = time.monotonic()
        self.closed = False
        _PRINTER.open(self)

    # tqdm's interface, as the commands use it
    def update(self, n: int = 1) -> None:
        """Count *n* more.

        Parameters
        ----------
        n : int
            How many more.

        Examples
        --------
        >>> bar = Lines(10, "init", every=60)
        >>> bar.update(), bar.update(2), bar.n
        (None, None, 3)
        >>> bar.close()
        """
        self.n += n

    def set_description_str(self, desc: str) -> None:
        """Name the stage anew (tqdm's ``set_description_str``).

        Parameters
        ----------
        desc : str
            The name that starts each line from now on.

        Examples
        --------
        >>> bar = Lines(2083, "compress", unit="tri", every=60)
        >>> bar.set_description_str("compress (to 2083 triangles)")
        >>> bar.line()
        'compress (to 2083 triangles): 0/2083 tri (0 %), 0 s'
        >>> bar.close()
        """
        self.desc = desc

    def set_postfix(self, refresh: bool = True, **values: object) -> None:
        """``key=value`` pairs after the count (tqdm's ``set_postfix``).

        Parameters
        ----------
        refresh : bool
            tqdm's; nothing here (the lines come at their own pace).
        **values
            The pairs, in their order.

        Examples
        --------
        >>> bar = Lines(None, "compress", unit="pass", every=60)
        >>> bar.set_postfix(passes=3, stress="0.91", refresh=False)
        >>> bar.line()
        'compress: 0 pass, passes=3, stress=0.91, 0 s'
        >>> bar.close()
        """
        self.postfix = ", ".join(f"{k}={v}" for k, v in values.items())

    def set_postfix_str(self, text: str, refresh: bool = True) -> None:
        """A text after the count (tqdm's ``set_postfix_str``).

        Parameters
        ----------
        text : str
            The text.
        refresh : bool
            tqdm's; nothing here.

        Examples
        --------
        >>> bar = Lines(None, "paper", unit="", every=60)
        >>> bar.set_postfix_str("drawing the figures")
        >>> bar.line()
        'paper: drawing the figures, 0 s'
        >>> bar.close()
        """
        self.postfix = text

    def refresh(self) -> None:
        """Nothing: the lines come at their own pace (a log is not redrawn).

        Examples
        --------
        >>> bar = Lines(1, "init", every=60)
        >>> bar.refresh()
        >>> bar.close()
        """

    def write(self, text: str, file: TextIO | None = None) -> None:
        """Print *text* as a line of its own (tqdm's ``write``).

        Parameters
        ----------
        text : str
            The line.
        file : file-like, optional
            Where it goes (default: where the bar's lines go).

        Examples
        --------
        >>> import io
        >>> log = io.StringIO()
        >>> bar = Lines(8, "ensemble", unit="task", stream=log, every=60)
        >>> bar.write("task seed-3 failed: ...")
        >>> log.getvalue()
        'task seed-3 failed: ...\\n'
        >>> bar.close()
        """
        print(text, file=file or self._stream(), flush=True)

    def close(self) -> None:
        """End the bar: no more lines from it (closing it again does nothing).

        Examples
        --------
        >>> bar = Lines(1, "init", every=60)
        >>> bar.close(), bar.close(), bar.closed
        (None, None, True)
        """
        if not self.closed:
            self.closed = True
            _PRINTER.close(self)

    def line(self) -> str:
        """The line the bar prints now.

        Returns
        -------
        str
            ``desc: n/total unit (pct %), postfix, seconds`` (without the
            parts that are not known).

        Examples
        --------
        >>> bar = Lines(1000, "init", every=60)
        >>> bar.update(420)
        >>> bar.line()
        'init: 420/1000 it (42 %), 0 s'
        >>> bar.close()
        """
        parts = []
        if self.unit:  # a bar with no unit counts nothing: it says what is under way (its postfix) and for how long
            count = f"{self.n}/{self.total:g} {self.unit}" if self.total else f"{self.n} {self.unit}"
            parts.append(count + (f" ({100 * self.n / self.total:.0f} %)" if self.total else ""))
        parts += ([self.postfix] if self.postfix else []) + [f"{time.monotonic() - self.t0:.0f} s"]
        return f"{self.desc}: {', '.join(parts)}"

    def _stream(self) -> TextIO:
        return self.stream if self.stream is not None else sys.stderr


class _Printer:
    """The process's one timer thread: every few seconds, the line of the innermost open bar."""

    def __init__(self) -> None:
        self.bars: list[Lines] = []
        self.lock = threading.Lock()
        self.wake = threading.Condition(self.lock)
        self.thread: threading.Thread | None = None

    def open(self, bar: Lines) -> None:
        with self.lock:
            self.bars.append(bar)
            if self.thread is None or not self.thread.is_alive():
                self.thread = threading.Thread(target=self._run, name="triclast-progress", daemon=True)
                self.thread.start()
            self.wake.notify_all()

    def close(self, bar: Lines) -> None:
        with self.lock:
            if bar in self.bars:
                self.bars.remove(bar)
            self.wake.notify_all()

    def _run(self) -> None:
        last = time.monotonic()
        while True:
            with self.lock:
                if not self.bars:
                    self.thread = None
                    return
                # the innermost stage still under way: a bar at its total has ended, whatever runs after it
                bar = next((b for b in reversed(self.bars) if not (b.total and b.n >= b.total)), self.bars[-1])
                now = time.monotonic()
                if now < last + bar.every:
                    self.wake.wait(last + bar.every - now)
                    continue
                text, stream = bar.line(), bar._stream()
            # printed outside the lock: a log that blocks (a pipe nobody reads) must not block the run's bars
            try:
                print(text, file=stream, flush=True)
            except (OSError, ValueError):  # a closed or full log: progress is no reason to stop a run
                pass
            last = time.monotonic()

    def after_fork(self) -> None:
        # a forked worker has no timer thread, and none of the parent's bars
        self.bars = []
        self.lock = threading.Lock()
        self.wake = threading.Condition(self.lock)
        self.thread = None


_PRINTER = _Printer()
if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_PRINTER.after_fork)


def bar_for(total: float | None, desc: str, quiet: bool = False, unit: str = "it", *, initial: int = 0,
            stream: TextIO | None = None, every: float | None = None) -> tqdm[Any] | Lines | None:
    """The progress of a stage: a tqdm bar on a terminal, :class:`Lines` in a log, None when *quiet*.

    Parameters
    ----------
    total : int, optional
        The count the stage goes to (None: not known).
    desc : str
        The stage's name.
    quiet : bool
        No progress at all (``--quiet``).
    unit : str
        What is counted.
    initial : int
        The count the stage starts at.
    stream : file-like, optional
        Where it goes (default ``sys.stderr``); a bar is drawn only when it is a terminal.
    every : float, optional
        Seconds between two lines in a log (default :func:`interval`).

    Returns
    -------
    tqdm, Lines or None
        Close it when the stage ends.

    Examples
    --------
    >>> bar_for(100, "init", quiet=True) is None
    True
    """
    if quiet:
        return None
    out = stream if stream is not None else sys.stderr
    isatty = getattr(out, "isatty", None)
    if isatty is not None and isatty():
        from tqdm import tqdm

        return tqdm(total=total, initial=initial, desc=desc, unit=unit, dynamic_ncols=True, leave=True, file=out)
    return Lines(total, desc, unit=unit, stream=stream, every=every, initial=initial)
