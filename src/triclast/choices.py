"""The names a user chooses from on the command line: the accuracy modes and the stress rules.

Kept apart from the engine (as :mod:`triclast.contract` keeps the
versions) so that the command line can build its parsers and check its
options without importing the engine: ``triclast init`` parses its
options and starts its picture painter before numpy, rtree and the
kernel are loaded (docs/performance.md, issue 28).
:mod:`triclast.kernel.modes` and :mod:`triclast.effects.loads` give
these names as their own.

>>> MODES[0], STRESS_RULES[0]
('exact', 'fair-share')
"""

__all__ = ["MODES", "FAIR_SHARE", "LOAD_PATHS", "STRESS_RULES"]

#: the accuracy modes, in order of the benchmark's tables
MODES = ("exact", "rational", "float-eps", "stepping", "shapely", "shapely-float")

#: the stress rule of R16 as written: every triangle feels the macroscopic stress
FAIR_SHARE = "fair-share"
#: the stress rule of R21-R27: every triangle feels its local stress, its load over its width
LOAD_PATHS = "load-paths"
#: the stress rules of R21, the default first
STRESS_RULES = (FAIR_SHARE, LOAD_PATHS)
