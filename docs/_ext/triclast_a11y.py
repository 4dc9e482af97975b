"""Every picture on the site says what it shows: an image without alt text is a warning (so the build fails).

Markdown pictures carry theirs (``![what it shows](img/x.png)``); a
notebook's output images get theirs from their cell's metadata
(``# %% mystnb={"image": {"alt": "..."}}`` in the jupytext files of
``examples/``).  Without it a reader who cannot see the picture, and a
search engine, get only its file name.
"""

from sphinx.util import logging

logger = logging.getLogger(__name__)


def check_alt(app, doctree, docname):
    """doctree-resolved: warn of every image whose alt text is missing or is its file name."""
    from docutils import nodes

    for img in doctree.findall(nodes.image):
        alt = (img.get("alt") or "").strip()
        uri = img.get("uri", "")
        if not alt or alt == uri or alt.rsplit("/", 1)[-1] == uri.rsplit("/", 1)[-1]:
            where = "a notebook's output: give its cell mystnb={\"image\": {\"alt\": ...}}" if docname.startswith(
                "notebooks/") else "give it ![what it shows](...)"
            logger.warning("a picture without alt text (%s): %s", where, uri, location=img, type="triclast",
                           subtype="alt")


def setup(app):
    app.connect("doctree-resolved", check_alt)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
