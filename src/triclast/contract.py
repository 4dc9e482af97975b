"""The versions a file records: this package's, and the model contract's it implements.

Kept apart from the package root so that the file formats can name them
without importing the whole library.
"""

__all__ = ["VERSION", "CONTRACT_VERSION"]

#: the version of triclast
VERSION = "0.1.0"
#: the version of the model contract (MODEL.md) this code implements
CONTRACT_VERSION = 1
