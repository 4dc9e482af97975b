"""How long SIGTERM takes to stop a long ``triclast init``, against how long the run had gone on.

A run stopped by SIGTERM finishes the iteration under way, writes its state,
its layer profile and a checkpoint, and exits.  Its checkpoint used to hold
the whole profile (and tape), so the stop took longer the longer the run had
gone (issue 27: 20 s after 21,091 iterations, past the 5 s grace, so that no
checkpoint was left).  Now the profile and the tape are journals written as
the run goes (:class:`triclast.checkpoint.Journal`); the stop writes only what
is new.  This script starts ``triclast init`` on the paper's 10 x 10 sample
for a run of ever more iterations, sends SIGTERM after each chosen time, and
prints the iterations done, the seconds from SIGTERM to exit, the
checkpoint's size, and whether the run resumes.

Usage::

    nice -n 10 python3 bench/sigterm_stop.py [--after 5,30,90] [--src DIR]

``--src`` runs another checkout's triclast (its ``src`` folder), to measure
the code before a change.  Wall time is what a scheduler's kill grace counts;
the machine's load average is printed beside each figure.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"


def one(after: float, src: Path, tape: bool) -> dict[str, object]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        args = [sys.executable, "-m", "triclast", "init", "--iterations", str(10**9), "--out", str(out), "--quiet",
                "--no-pictures"] + (["--tape"] if tape else [])
        env = dict(os.environ, PYTHONPATH=str(src))
        p = subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(after)
        load = os.getloadavg()[0]
        t0 = time.monotonic()
        p.send_signal(signal.SIGTERM)
        try:
            _, err = p.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            p.kill()
            _, err = p.communicate()
        stop = time.monotonic() - t0
        run = json.loads((out / "run.json").read_text())
        cp = out / "checkpoint.json"
        return {"after_s": after, "iterations": run.get("iterations_done"), "stop_s": round(stop, 2),
                "exit": p.returncode, "status": run.get("status"), "checkpoint_bytes": cp.stat().st_size if cp.exists() else None,
                "load": round(load, 2), "traceback": "Traceback" in err}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--after", default="5,30,90", help="seconds of running before SIGTERM, comma-separated")
    ap.add_argument("--src", default=str(SRC), help="the src folder of the triclast to measure")
    ap.add_argument("--tape", action="store_true", help="run with --tape (the tape grows by every draw)")
    a = ap.parse_args()
    for after in (float(x) for x in a.after.split(",")):
        print(json.dumps(one(after, Path(a.src), a.tape)), flush=True)


if __name__ == "__main__":
    main()
