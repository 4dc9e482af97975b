"""Step through a run: an event viewer in one self-contained HTML page.

The page holds the run's start and its event log (no picture per frame)
and rebuilds the state at any event in the browser, in exact arithmetic
(BigInt numerators over one power of two, as :mod:`triclast.state` keeps
them), so it agrees with the engine to the last bit and a run of 100,000
events stays a few MB.  It draws the triangle of each event, its swept path
and blocker, the constraints a rest records, the children of a split, the
images across the seam, and the random draw the event used.  With a
candidate it shows both runs side by side, opened at the first divergence
``triclast check`` reports.

Examples
--------
>>> import tempfile, pathlib
>>> from triclast import golden
>>> from triclast.scene import Scene
>>> out = pathlib.Path(tempfile.mkdtemp()) / "g"
>>> _ = golden.generate(Scene(nx=3, ny=3, iterations=3, seed=1, fracture=False), out)
>>> text = page(out)
>>> text.startswith("<!DOCTYPE html>") and "triclast-data" in text
True
>>> write(out, out.parent / "view.html").name
'view.html'
>>> "<iframe" in html(out)
True
"""

from __future__ import annotations

import html as _html
from pathlib import Path

from triclast.golden.check import Report
from triclast.golden.read import Golden
from triclast.simulation import Simulation
from triclast.view.encode import build
from triclast.view.source import RunData, from_candidate
from triclast.view.source import source as _source

__all__ = ["page", "write", "html", "Viewer", "RunData", "divergence_of"]


def divergence_of(gold: Golden | str | Path, candidate: str | Path) -> tuple[Report, dict[str, object] | None]:
    """(report, divergence dict for the page) of ``triclast check`` on a golden set and a candidate folder.

    Parameters
    ----------
    gold : Golden or path
        The golden set.
    candidate : path
        The candidate folder (``triclast check`` format).

    Returns
    -------
    tuple of (Report, dict or None)
        The report of :func:`triclast.golden.check.compare`, and the first
        divergence as the page shows it (event, index, triangle, where,
        what, status, text), or None when the runs agree.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from triclast import golden
    >>> from triclast.scene import Scene
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "g"
    >>> _ = golden.generate(Scene(nx=3, ny=3, iterations=2, seed=1, fracture=False), out)
    >>> report, div = divergence_of(out, out)  # a golden set is a candidate that agrees with itself
    >>> report.first is None, div
    (True, None)
    """
    from triclast import golden
    from triclast.golden import check

    g = gold if isinstance(gold, golden.Golden) else golden.load(gold)
    rep = check.compare(g, check.load_candidate(candidate))
    if rep.first is None:
        return rep, None
    d = rep.first
    div: dict[str, object] = {
        "event": d.event,
        "index": d.index,
        "triangle": d.triangle,
        "where": d.where,
        "what": d.what,
        "status": rep.status,
        "text": rep.text(),
    }
    return rep, div


def page(obj: Golden | Simulation | RunData | str | Path, candidate: str | Path | None = None, event: int | None = None,
         select: int | None = None, title: str | None = None) -> str:
    """The viewer page (a whole HTML document, as text) for *obj*.

    Parameters
    ----------
    obj : path, Golden, Simulation or RunData
        A golden set (folder or :class:`triclast.golden.Golden`), a run
        folder holding ``start.json`` and ``events.jsonl``, or a
        :class:`triclast.Simulation` built with ``events=True`` (and
        ``tape=True`` for the draws).
    candidate : path, optional
        A candidate folder (``triclast check`` format, with an event log):
        shown beside *obj* (which must be a golden set), opened at the first
        divergence that :func:`triclast.golden.check.compare` reports.
    event : int, optional
        The event to open at (default 0, or the divergence).
    select : int, optional
        A triangle id to select.
    title : str, optional
        The page's title (default: the run's name).

    Returns
    -------
    str
        The HTML document.

    Examples
    --------
    >>> import triclast
    >>> sim = triclast.new_simulation(triclast.solid(3, 3), events=True, tape=True)
    >>> _ = triclast.iterate(sim, 2)
    >>> page(sim).startswith("<!DOCTYPE html>")
    True
    """
    from triclast import golden

    if candidate is not None:
        if isinstance(obj, (str, Path)):
            obj = golden.load(obj)
        if not isinstance(obj, golden.Golden):
            from triclast.errors import SceneError

            raise SceneError("a candidate is compared with a golden set: give the golden set folder first")
        gold = _source(obj)
        cand = from_candidate(candidate, gold)
        rep, div = divergence_of(obj, candidate)
        if div is None:
            cand.notes.insert(0, f"triclast check: {rep.text().splitlines()[0]}")
        return build([gold, cand], divergence=div, open_event=event, select=select, title=title)
    return build([_source(obj)], open_event=event, select=select, title=title)


def write(obj: Golden | Simulation | RunData | str | Path, out: str | Path, candidate: str | Path | None = None,
          event: int | None = None, select: int | None = None, title: str | None = None) -> Path:
    """Write the page of *obj* (see :func:`page`) to the file *out*; returns its Path.

    Parameters
    ----------
    obj : path, Golden, Simulation or RunData
        What to show, as for :func:`page`.
    out : str or Path
        The HTML file; an earlier page of triclast's there is replaced,
        any other file refused (:class:`~triclast.errors.OutputError`).
    candidate, event, select, title
        As for :func:`page`.

    Returns
    -------
    Path
        The file written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import triclast
    >>> sim = triclast.new_simulation(triclast.solid(3, 3), events=True, tape=True)
    >>> _ = triclast.iterate(sim, 2)
    >>> write(sim, pathlib.Path(tempfile.mkdtemp()) / "run.html").name
    'run.html'
    """
    from triclast.io import write_atomic
    from triclast.runfolder import check_replaceable

    # an earlier page may be replaced, a user's file of that name never
    path = check_replaceable(out, '<meta name="generator" content="triclast view">')
    write_atomic(path, page(obj, candidate=candidate, event=event, select=select, title=title))
    return path


def html(obj: Golden | Simulation | RunData | str | Path, candidate: str | Path | None = None, event: int | None = None,
         select: int | None = None, height: int = 760) -> str:
    """The viewer as an ``<iframe srcdoc=...>`` for a notebook cell (Jupyter: ``IPython.display.HTML(html(g))``).

    The iframe keeps the page's script and style apart from the notebook's.

    Parameters
    ----------
    obj, candidate, event, select
        As for :func:`page`.
    height : int
        The iframe's height in pixels.

    Returns
    -------
    str
        The ``<iframe>`` element, the page in its ``srcdoc``.

    Examples
    --------
    >>> import triclast
    >>> sim = triclast.new_simulation(triclast.solid(3, 3), events=True, tape=True)
    >>> _ = triclast.iterate(sim, 2)
    >>> html(sim, height=500).startswith("<iframe srcdoc=")
    True
    """
    text = page(obj, candidate=candidate, event=event, select=select)
    return (f'<iframe srcdoc="{_html.escape(text, quote=True)}" style="width:100%;height:{int(height)}px;border:1px solid #ccd" '
            'title="triclast view"></iframe>')


class Viewer:
    """A run to step through in a notebook: ``Viewer(golden_dir)`` as a cell's last line shows it.

    Parameters
    ----------
    obj : path, Golden, Simulation or RunData
        What to show, as for :func:`page`.
    candidate : path, optional
        A candidate folder shown beside a golden set, as for :func:`page`.
    event : int, optional
        The event to open at.
    select : int, optional
        A triangle id to select.
    height : int
        The inline iframe's height in pixels.

    Examples
    --------
    >>> import triclast
    >>> sim = triclast.new_simulation(triclast.solid(3, 3), events=True, tape=True)
    >>> _ = triclast.iterate(sim, 2)
    >>> Viewer(sim)._repr_html_().startswith("<iframe")  # what Jupyter shows
    True
    """

    def __init__(self, obj: Golden | Simulation | RunData | str | Path, candidate: str | Path | None = None,
                 event: int | None = None, select: int | None = None, height: int = 760) -> None:
        self.obj = obj
        self.candidate = candidate
        self.event = event
        self.select = select
        self.height = height

    def page(self) -> str:
        """The standalone page, as text (see :func:`triclast.view.page`).

        Returns
        -------
        str
            The HTML document.

        Examples
        --------
        >>> import triclast
        >>> Viewer(triclast.new_simulation(triclast.solid(3, 3), events=True)).page().startswith("<!DOCTYPE html>")
        True
        """
        return page(self.obj, candidate=self.candidate, event=self.event, select=self.select)

    def save(self, out: str | Path) -> Path:
        """Write the standalone page to *out*; returns its Path.

        Parameters
        ----------
        out : str or Path
            The HTML file (as for :func:`write`).

        Returns
        -------
        Path
            The file written.

        Examples
        --------
        >>> import tempfile, pathlib, triclast
        >>> sim = triclast.new_simulation(triclast.solid(3, 3), events=True)
        >>> Viewer(sim).save(pathlib.Path(tempfile.mkdtemp()) / "v.html").name
        'v.html'
        """
        return write(self.obj, out, candidate=self.candidate, event=self.event, select=self.select)

    def _repr_html_(self) -> str:
        return html(self.obj, candidate=self.candidate, event=self.event, select=self.select, height=self.height)

    def __repr__(self) -> str:
        return f"<triclast.view.Viewer of {self.obj!r}{' against ' + repr(self.candidate) if self.candidate else ''}>"
