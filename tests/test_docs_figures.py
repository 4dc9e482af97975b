"""Every picture the docs pages show is one a journal takes: a 300 dpi PNG with its vector PDF beside it, linked.

The rule of the brief ("vector or 300 dpi output a journal takes") for the
files under docs/: each ``![...](X.png)`` of a page is a PNG stored at 300
dpi, ``X.pdf`` lies beside it and the page links it (``[PDF](X.pdf)``, as
under the captions of docs/calibration.md), and no picture file under docs/
is shown by no page.  The scripts that draw them are named in the pages.
"""

import re
from pathlib import Path

import pytest
from PIL import Image

DOCS = Path(__file__).resolve().parents[1] / "docs"

#: pictures the pages show that are not yet in the house style, and why (each a debt, not a licence)
NOT_YET: dict[str, str] = {}  # none left since the accuracy study of 2026-12-24 (docs/accuracy/results.json)


def shown():
    """(page, picture path relative to docs/) for every picture a docs page shows."""
    out = []
    for page in sorted(DOCS.glob("*.md")):
        for target in re.findall(r"!\[[^\]]*\]\(([^)\s]+\.(?:png|svg|jpe?g|gif))\)", page.read_text(), re.S):
            out.append((page, target))
    return out


def test_the_pages_show_pictures():
    assert len(shown()) >= 20


@pytest.mark.parametrize("page,target", shown(), ids=lambda v: v.name if isinstance(v, Path) else v)
def test_a_picture_is_a_300_dpi_png_with_its_pdf_linked_beside_it(page, target):
    png = DOCS / target
    assert png.is_file(), f"{page.name} shows {target}, which is not there"
    if png.name in NOT_YET:
        assert not png.with_suffix(".pdf").exists(), f"{png.name} has its PDF now: take it off NOT_YET"
        pytest.skip(f"{png.name}: {NOT_YET[png.name]}")
    assert png.suffix == ".png", f"{page.name}: {target} (a PNG beside a PDF, or an SVG page of its own)"
    dpi = Image.open(png).info.get("dpi")
    assert dpi is not None and dpi == pytest.approx((300, 300), abs=0.01), f"{target}: {dpi} dpi, not 300"
    pdf = png.with_suffix(".pdf")
    assert pdf.is_file() and pdf.read_bytes().startswith(b"%PDF"), f"{target}: no vector PDF beside it"
    assert f"[PDF]({Path(target).with_suffix('.pdf').as_posix()})" in page.read_text(), \
        f"{page.name} shows {target} without linking its PDF"


def test_every_picture_under_docs_is_shown_by_a_page():
    on_pages = {(DOCS / t).resolve() for _, t in shown()}
    files = [p for p in DOCS.rglob("*") if p.suffix in (".png", ".svg", ".jpg", ".jpeg", ".gif")
             and "_build" not in p.parts and "_static" not in p.parts]
    orphans = sorted(str(p.relative_to(DOCS)) for p in files if p.resolve() not in on_pages)
    assert not orphans, f"pictures no page shows (remove them, or show them): {orphans}"
