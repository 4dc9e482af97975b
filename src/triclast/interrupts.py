"""SIGINT and SIGTERM as requests to stop a run (:class:`Interrupts`).

Kept apart from :mod:`triclast.checkpoint`, which gives it as its own,
so that the command line can install it before the engine is imported
(``triclast init`` starts its picture painter first: docs/performance.md,
issue 28).
"""

from __future__ import annotations

import _thread
import contextlib
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from types import FrameType
from typing import Any, Literal, Self

__all__ = ["Interrupts"]

#: a signal's handler as :func:`signal.signal` takes and returns it
_Handler = Callable[[int, FrameType | None], object] | int | signal.Handlers | None


class Interrupts:
    """Context manager: SIGINT and SIGTERM stop the run, cleanly where a checkpoint can be written.

    Outside :meth:`deferred` both raise ``KeyboardInterrupt`` at once (so
    SIGTERM, which would otherwise kill the process and leave its run
    folder saying "running", marks it "interrupted").  Inside it, the first
    signal only sets ``requested``; a :class:`triclast.checkpoint.Checkpointer` then writes
    the checkpoint after the pass under way and stops the run.  A second
    signal (SIGINT or SIGTERM) stops at once, and so does the end of a grace
    period (:attr:`GRACE` seconds) the pass or iteration under way did not meet.  A stop that lands in a
    finalizer (a weakref callback or ``__del__`` the garbage collector runs), where Python would print and
    drop it, is delivered again once the finalizer has returned.  Outside the main thread, where handlers
    cannot be installed, it does nothing.

    Parameters
    ----------
    grace : float, optional
        Seconds a deferred stop waits (default :attr:`GRACE`).

    Attributes
    ----------
    requested : str or None
        The name of the signal that asked for a stop.

    Examples
    --------
    >>> import signal
    >>> before = signal.getsignal(signal.SIGTERM)
    >>> with Interrupts() as stops:
    ...     try:
    ...         signal.raise_signal(signal.SIGTERM)
    ...     except KeyboardInterrupt as exc:
    ...         print("stopped at once by", exc)
    stopped at once by SIGTERM
    >>> signal.getsignal(signal.SIGTERM) is before                # the handlers are put back
    True
    """

    #: the signals that ask a run to stop
    SIGNALS = ("SIGINT", "SIGTERM")

    #: seconds a deferred stop may wait for the pass or iteration under way before the run stops at once
    GRACE = 5.0

    def __init__(self, grace: float | None = None) -> None:
        self.requested: str | None = None
        self._old: dict[int, _Handler] = {}
        self._defer = False
        self.grace = self.GRACE if grace is None else grace
        self._timer: threading.Timer | None = None
        self._active = False
        self._lost: str | None = None
        self._old_unraisable = sys.unraisablehook

    def _handler(self, signum: int, frame: FrameType | None) -> None:
        name = self._lost or signal.Signals(signum).name
        self._lost = None
        if not self._defer or self.requested is not None:
            # not deferring, or a second signal (Ctrl-C, SIGTERM or the grace timer): stop now
            raise KeyboardInterrupt(name)
        self.requested = name
        # an iteration or pass that does not end within the grace period must not hold the
        # signal for ever: the timer delivers a second one
        self._timer = threading.Timer(self.grace, self._fire)
        self._timer.daemon = True
        self._timer.start()

    def _unraisable(self, info: Any) -> None:
        # a handler runs between two bytecodes of whatever the main thread executes: inside a weakref callback
        # or a __del__ (the garbage collector's), its KeyboardInterrupt is printed as "Exception ignored" and
        # dropped, and the run would go on to the end as if never asked to stop; deliver it again, from another
        # thread so that it lands once the finalizer has returned (should it land in one again, so does this)
        if self._active and isinstance(info.exc_value, KeyboardInterrupt):
            self._lost = str(info.exc_value) or "SIGINT"
            _thread.start_new_thread(self._fire_soon, ())  # threading's start() would wait for it, here
            return
        self._old_unraisable(info)

    def _fire_soon(self) -> None:
        time.sleep(0.01)
        self._fire()

    def _fire(self) -> None:
        # only while this context is active: a timer that fires as the run ends must not
        # interrupt whatever the process does next
        if self._active:
            _thread.interrupt_main()

    @contextlib.contextmanager
    def deferred(self) -> Iterator[Self]:
        """Within: a signal waits for the next checkpoint instead of stopping at once.

        Yields
        ------
        Interrupts
            This object.

        Examples
        --------
        >>> import signal
        >>> with Interrupts() as stops, stops.deferred():
        ...     signal.raise_signal(signal.SIGTERM)
        ...     stops.requested
        'SIGTERM'
        """
        self._defer = True
        try:
            yield self
        finally:
            self._defer = False

    def __enter__(self) -> Self:
        self._active = True
        if threading.current_thread() is threading.main_thread():
            for name in self.SIGNALS:
                sig = getattr(signal, name, None)
                if sig is not None:
                    self._old[sig] = signal.signal(sig, self._handler)
            self._old_unraisable = sys.unraisablehook
            sys.unraisablehook = self._unraisable
        return self

    def __exit__(self, *exc: object) -> Literal[False]:
        self._active = False
        if self._timer is not None:
            self._timer.cancel()
            self._timer = None
        if self._old:
            sys.unraisablehook = self._old_unraisable
        for sig, old in self._old.items():
            signal.signal(sig, old)
        self._old = {}
        return False
