"""The paper reproduction: figures 1-11 of Robertson & Bolton and a report.

:func:`reproduce` runs the default scene (or any scene) and writes every
figure with a caption naming the paper's figure, the data behind each one,
and ``report.md``, which sets what the paper says beside what this run
shows.  The command ``triclast paper`` is a thin front to it.

Run order::

    solid array                                   -> figure 1
    initialisation (R12), layers every iteration  -> figure 2, layers.csv
    fall directions                               -> figure 3
    [study] long initialisation, mean layers      -> figure 4 (switchable)
    Weibull function                              -> figure 5
    implicit-voids model (R19)                    -> figures 6, 7
    compression of the loose sample (R15-R18)     -> figures 8, 9, 10, 11
    report.md

The package's modules follow the stages:

- :mod:`~triclast.paper.run`: :func:`reproduce`, the driver (stages 1-3,
  the compression, checkpoints, summary.json);
- :mod:`~triclast.paper.fig4`: figure 4's study;
- :mod:`~triclast.paper.implicit_voids`: figures 5-7;
- :mod:`~triclast.paper.explicit`: figures 8-11 and their tables;
- :mod:`~triclast.paper.report`: report.md;
- :mod:`~triclast.paper.options`: :class:`PaperOptions`, the paper's words
  (:data:`~triclast.paper.options.PAPER`); :mod:`~triclast.paper.files`: small writers.

A checkpoint (``checkpoint.json``, :mod:`triclast.checkpoint`) is written
after each of the first three stages and during the compression; a run
resumed from it skips the finished stages and continues the compression at
the pass where it stopped, writing the same data files.
"""

from triclast.paper.options import CHECKPOINT, PAPER, PaperOptions
from triclast.paper.report import report
from triclast.paper.run import reproduce

__all__ = ["PaperOptions", "reproduce", "report", "PAPER", "CHECKPOINT"]
