"""The viewer's pictures in the docs, taken of real pages in headless Chromium: docs/img/view_move and view_divergence.

Run from the repository root (needs Debian's chromium, ``apt-get install chromium``, as tests/test_view_browser.py)::

    PYTHONPATH=src python bench/view_figures.py --docs docs

- ``view_move``: ``triclast golden fragment-cascade``, then ``triclast view``,
  opened at ``#event=383&focus=1`` (docs/debugging.md, "The event viewer");
- ``view_divergence``: the golden set and the defective candidate of
  examples/04_checking_an_engine.py (its own code, run up to the cleanup of
  its folder), side by side at the first divergence the page opens on
  (docs/debugging.md and docs/checking-an-engine.md).

Each is a 1400 x 820 window: a screenshot at device scale 2 (2800 x 1640
pixels, stored at 300 dpi, 9.3 inches wide) and the page printed to PDF by
the same browser, one page of the screen's layout (viewer.css's print
rules): the viewer draws the sample in SVG, so the PDF's drawing is vector.
The captions are the pages'.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

#: the browser window every picture is taken at (the @page size of viewer.css's print rules)
WINDOW = (1400, 820)
#: pixels per CSS pixel of the screenshots: 2800 pixels across, 9.3 inches at 300 dpi
SCALE = 2
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run", "--hide-scrollbars", f"--window-size={WINDOW[0]},{WINDOW[1]}",
         "--virtual-time-budget=20000"]  # the page's replay and hash check finish before the picture is taken


def browser() -> str:
    found = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)
    if found is None:
        sys.exit("bench/view_figures.py: no chromium on this machine (apt-get install chromium)")
    return found


def take(page: Path, fragment: str, stem: Path, work: Path) -> list[Path]:
    """stem.png (the screenshot, 300 dpi) and stem.pdf (the page printed) of *page* at #fragment."""
    from PIL import Image

    from triclast.io import write_atomic

    url = f"file://{page}" + (f"#{fragment}" if fragment else "")
    png, pdf = work / f"{stem.name}.png", work / f"{stem.name}.pdf"
    for out in ([f"--force-device-scale-factor={SCALE}", f"--screenshot={png}"], ["--no-pdf-header-footer", f"--print-to-pdf={pdf}"]):
        prof = tempfile.mkdtemp(prefix="profile-", dir=work)
        proc = subprocess.run([browser(), *FLAGS, f"--user-data-dir={prof}", *out, url], capture_output=True, text=True,
                              timeout=180)
        if proc.returncode or not Path(out[-1].split("=", 1)[1]).exists():
            sys.exit(f"chromium failed on {url}: {proc.stderr[-2000:]}")
    # the screenshot carries no resolution: say the 300 dpi it is meant for (the pixels are chromium's, unchanged)
    with Image.open(png) as im:
        im.load()
        tagged = work / f"{stem.name}.300dpi.png"
        im.save(tagged, dpi=(300, 300), optimize=True)
    written = []
    for src, suffix in ((tagged, ".png"), (pdf, ".pdf")):
        write_atomic(stem.with_suffix(suffix), src.read_bytes())
        written.append(stem.with_suffix(suffix))
    return written


def move_page(work: Path) -> Path:
    from triclast.cli import main

    if main(["golden", "fragment-cascade", "--out", str(work / "fragment-cascade"), "--quiet"]) != 0:
        sys.exit("triclast golden fragment-cascade failed")
    page = work / "cascade.html"
    if main(["view", str(work / "fragment-cascade"), "--out", str(page)]) != 0:
        sys.exit("triclast view failed")
    return page


def divergence_page(work: Path) -> Path:
    """examples/04's divergence.html: its golden set and defective candidate, by its own code (up to its cleanup)."""
    import matplotlib

    matplotlib.use("Agg")
    example = ROOT / "examples" / "04_checking_an_engine.py"
    code = example.read_text()
    code = code[:code.index("folder.cleanup()")]  # keep its temporary folder while the page is saved
    scope: dict[str, object] = {"__name__": "example04", "__file__": str(example)}
    exec(compile(code, str(example), "exec"), scope)
    page = work / "divergence.html"
    shutil.copyfile(scope["page"], page)  # type: ignore[arg-type]
    scope["folder"].cleanup()  # type: ignore[attr-defined]
    return page


def main(argv: list[str] | None = None) -> list[Path]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", default="docs", help="the docs folder (pictures go to DOCS/img)")
    args = ap.parse_args(argv)
    img = Path(args.docs) / "img"
    img.mkdir(parents=True, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory(prefix="view-figures-") as tmp:
        work = Path(tmp)
        written += take(move_page(work), "event=383&focus=1", img / "view_move", work)
        written += take(divergence_page(work), "", img / "view_divergence", work)
    print("wrote", *written)
    return written


if __name__ == "__main__":
    main()
