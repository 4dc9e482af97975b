"""``triclast check``: compare a candidate engine's files with a golden set (exit 0 agree, 1 diverge, 2 unreadable)."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from triclast import golden
from triclast.errors import SceneError
from triclast.golden import check, ensemble_check
from triclast.io import write_atomic

HELP = "check a candidate engine's files against a golden set (or two ensembles, --ensemble)"


def add_parser(sub):
    p = sub.add_parser("check", help=HELP, description=HELP + ". Exit 0: agree, 1: diverge, 2: unreadable input, nothing to compare, "
                                                              "or a candidate of another scene or seed. See docs/checking-an-engine.md.")
    p.add_argument("golden", metavar="GOLDEN_DIR", help="golden set folder (with --ensemble: folder of reference run folders)")
    p.add_argument("candidate", metavar="CANDIDATE_DIR",
                   help="candidate folder: any of events.jsonl, tape.jsonl, state.json, snapshots/, curves.json (compared: what it gives)")
    p.add_argument("--tolerance", default=None, metavar="X",
                   help="float engines: numbers may differ by up to X (drops, vertices, void ratios; stress relatively); "
                        "decisions must agree")
    p.add_argument("--out", default=None, help="where to write report.json and divergence.png (default CANDIDATE_DIR/check)")
    p.add_argument("--no-picture", action="store_true", help="do not draw the neighbourhood of the divergence")
    p.add_argument("--ensemble", action="store_true", help="statistical check of two ensembles (Kolmogorov-Smirnov per quantity)")
    p.add_argument("--alpha", default="0.01", help="family-wise significance level of --ensemble (default 0.01)")
    p.add_argument("--quiet", action="store_true", help="print only the verdict line")
    return p


def _float(name, text):
    try:
        v = float(text)
    except ValueError:
        raise SceneError(f"--{name} must be a number, got {text!r}") from None
    if not v >= 0 or v == float("inf"):
        raise SceneError(f"--{name} must be a finite number >= 0, got {text!r}")
    return v


def run(args):
    out = Path(args.out) if args.out else Path(args.candidate) / "check"
    if args.ensemble:
        alpha = _float("alpha", args.alpha)
        res = ensemble_check.ensemble_compare(args.golden, args.candidate, alpha=alpha)
        text = ensemble_check.ensemble_text(res)
        write_atomic(out / "ensemble.json", json.dumps(res, indent=1) + "\n")
        _say(text if not args.quiet else text.splitlines()[-1])
        return 1 if res["differ"] else 0
    tol = _float("tolerance", args.tolerance) if args.tolerance is not None else None
    g = golden.load(args.golden)
    cand = check.load_candidate(args.candidate, lenient=tol is not None)
    rep = check.compare(g, cand, tolerance=tol)
    write_atomic(out / "report.json", json.dumps(rep.to_dict(), indent=1) + "\n")
    text = rep.text()
    if rep.first is not None and not args.no_picture:
        path = check.picture(g, cand, rep, out / "divergence.png")
        text += f"\npicture of the neighbourhood: {path}"
    _say(text if not args.quiet else text.splitlines()[0])
    return rep.exit_code


def _say(text):
    """Print the report; a reader that stops early (``| head -1``) does not change the verdict's exit status."""
    try:
        print(text, flush=True)
    except BrokenPipeError:
        # the verdict stands (report.json is written); point stdout at devnull so
        # that the interpreter's last flush does not fail a second time
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
