"""``triclast view``: one self-contained HTML page to step through a run (golden set, run folder, or golden vs candidate)."""

from __future__ import annotations

from pathlib import Path

from triclast.errors import SceneError

HELP = "write an HTML page that steps through a run's events, exactly (golden set or run folder; --candidate: side by side)"


def add_parser(sub):
    p = sub.add_parser("view", help=HELP, description=HELP + ". The page needs no server and fetches nothing; open it in a browser."
                       " See docs/debugging.md.")
    p.add_argument("run", metavar="DIR", help="a golden set folder, or a run folder holding start.json and events.jsonl")
    p.add_argument("--candidate", default=None, metavar="DIR2",
                   help="a candidate folder (triclast check format, with events.jsonl): shown beside DIR, opened at the first divergence")
    p.add_argument("--out", required=True, help="the HTML file to write")
    p.add_argument("--event", default=None, help="the event to open at (default 0, or the first divergence)")
    p.add_argument("--select", default=None, metavar="ID", help="a triangle id to select when the page opens")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    return p


def _int(name, text):
    if text is None:
        return None
    try:
        v = int(text, 10)
    except ValueError:
        raise SceneError(f"--{name} must be an integer, got {text!r}") from None
    if v < 0:
        raise SceneError(f"--{name} must be >= 0, got {v}")
    return v


def run(args):
    from triclast import view

    out = Path(args.out)
    if out.is_dir():
        raise SceneError(f"--out {out} is a folder; give the HTML file to write")
    path = view.write(args.run, out, candidate=args.candidate, event=_int("event", args.event), select=_int("select", args.select))
    if not args.quiet:
        print(f"{path}: {path.stat().st_size / 1e6:.2f} MB; open it in a browser")
    return 0
