"""``triclast init``: make a loose sample (R12) and write its files.

This module parses the options and starts the run; the run itself is
:mod:`triclast.commands.init_run`.  A run that draws its pictures forks
their painter (:class:`triclast.sample_pictures.Painter`) first, before
the engine, numpy and rtree are imported: the painter imports matplotlib
while this process imports the engine and validates the options, then
draws figure 1 while the iterations run (docs/performance.md, issue 28).
Nothing the painter does is seen outside: it writes no file, and a
validation error (or any other end of the run) ends it before the one
line that says so.
"""

from __future__ import annotations

from triclast.commands.common import add_accuracy_options, add_scene_options, add_stress_option

HELP = "make a loose sample: removal, falling and replenishment (R12)"


def add_parser(sub):
    p = sub.add_parser("init", help=HELP, description=HELP)
    add_scene_options(p)
    p.add_argument("--out", required=True, help="output folder (created; must be empty unless --force)")
    p.add_argument("--force", action="store_true", help="write into a non-empty output folder")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--tape", action="store_true", help="record every random draw with its purpose (tape.csv)")
    p.add_argument("--svg", action="store_true", help="also write the pictures as SVG")
    p.add_argument("--no-pictures", action="store_true",
                   help="write no pictures (fig01, fig02): no picture process and no matplotlib, half a short run's CPU")
    add_accuracy_options(p)
    add_stress_option(p, "a later compression of this sample (recorded in scene.json; init itself fractures nothing)")
    g = p.add_argument_group("interruption")
    g.add_argument("--resume", action="store_true",
                   help="continue the interrupted run in --out from its checkpoint.json (same scene and options): "
                        "Ctrl-C or SIGTERM stops a run at the end of the iteration under way and writes one")
    return p


def run(args):
    if args.no_pictures or args.resume:
        # a resumed run's checkpoint says whether it draws pictures: its painter starts once that is read
        from triclast.commands import init_run

        return init_run.run(args)
    from triclast.sample_pictures import Painter, file_formats

    with Painter(None, file_formats(args.svg)) as early:
        # imported while the painter imports matplotlib
        from triclast.commands import init_run

        return init_run.run(args, early=early)
