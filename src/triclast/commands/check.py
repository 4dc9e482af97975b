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
from triclast.runfolder import RunFolder, read_run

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


#: the files a check writes (report.json and its picture, or ensemble.json)
_REPORTS = ("report.json", "divergence.png", "ensemble.json")


def _earlier_check(out):
    """Whether the folder *out* holds an earlier check's report (and nothing else), which a check may replace without --force.

    A check writes a run folder of command "check" (its run.json lists
    report.json and divergence.png, or ensemble.json); a check of an
    earlier triclast wrote the reports alone, recognised by what
    report.json (or ensemble.json) holds.
    """
    run = read_run(out)
    if run is not None:
        return run.get("command") == "check"
    try:
        names = {p.name for p in out.iterdir()}
    except OSError:
        return False
    if not names or not names <= set(_REPORTS):
        return False
    keys = {"report.json": {"status", "compared", "divergences", "notes"}, "ensemble.json": {"differ", "alpha"}}
    for name, need in keys.items():
        p = out / name
        if name in names:
            if p.is_symlink() or not p.is_file():
                return False
            try:
                d = json.loads(p.read_text())
            except (OSError, ValueError, RecursionError):
                return False
            if not isinstance(d, dict) or not need <= set(d):
                return False
    return names & {"report.json", "ensemble.json"} != set()


def _open(out):
    """The check's output folder (a RunFolder): absent, empty, or an earlier check's, which is replaced.

    A check is run again and again into the same folder (by default
    CANDIDATE_DIR/check), so an earlier check's files are replaced without
    --force; a folder that holds anything else (a user's report.json, a
    run of another command) is refused, untouched.
    """
    from triclast.runfolder import output_path

    out = output_path(out)
    if out.is_dir() and not out.is_symlink() and any(out.iterdir()) and not _earlier_check(out):
        raise SceneError(f"--out {out} holds files that are not an earlier check's report; choose another --out (an empty or new folder)")
    # an earlier triclast's check wrote no run.json: its reports, the only files there, are replaced
    legacy = _REPORTS if out.is_dir() and read_run(out) is None else ()
    return RunFolder(out, force=True, command="check", also=legacy)


def run(args):
    out = Path(args.out) if args.out else Path(args.candidate) / "check"
    if args.ensemble:
        alpha = ensemble_check.check_alpha(args.alpha, "--alpha")
        folder = _open(out)
        res = ensemble_check.ensemble_compare(args.golden, args.candidate, alpha=alpha)
        if not res["power"]["detectable"]:
            raise SceneError(res["power"]["note"])
        text = ensemble_check.ensemble_text(res)
        with folder:
            write_atomic(folder.file("ensemble.json"), json.dumps(res, indent=1) + "\n")
        _say(text if not args.quiet else text.splitlines()[-1])
        return 1 if res["differ"] else 0
    tol = _float("tolerance", args.tolerance) if args.tolerance is not None else None
    folder = _open(out)
    g = golden.load(args.golden)
    cand = check.load_candidate(args.candidate, lenient=tol is not None)
    rep = check.compare(g, cand, tolerance=tol)
    text = rep.text()
    with folder:
        write_atomic(folder.file("report.json"), json.dumps(rep.to_dict(), indent=1) + "\n")
        if rep.first is not None and not args.no_picture:
            path = check.picture(g, cand, rep, folder.file("divergence.png"))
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
