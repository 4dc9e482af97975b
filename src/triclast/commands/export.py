"""``triclast export vtk``: a run's states as ParaView files (.vtp polydata and a .pvd time series)."""

from __future__ import annotations

HELP = "export a run's states for other programs: vtk (ParaView .vtp polydata and a .pvd time series)"


def add_parser(sub):
    p = sub.add_parser("export", help=HELP, description=HELP + ".")
    fmt = p.add_subparsers(dest="format", metavar="FORMAT")
    fmt.required = True
    v = fmt.add_parser("vtk", help="the start, every snapshot and the final state as .vtp files, with a .pvd time series",
                       description="Write the start, every snapshot and the final state of a golden set or run folder as VTK polydata"
                                   " (.vtp: one polygon per triangle, float64 coordinates, cell fields id, generation, constraint_D/L/R"
                                   " (-1 floor, -2 none), coordination) and a .pvd time series over iterations and passes. Needs the"
                                   " vtk package: pip install 'triclast[vtk]'.")
    v.add_argument("run", metavar="DIR", help="a golden set folder, or a run folder (start.json, snapshots/, state.json)")
    v.add_argument("--out", required=True, help="the .pvd file to write; the .vtp files go to <stem>_vtp/ beside it")
    v.add_argument("--inexact", choices=("refuse", "flag"), default="refuse",
                   help="a coordinate that is not exactly a float64: refuse (default, an error naming the triangle) or flag"
                        " (round to nearest and mark the triangle in the cell field 'inexact')")
    v.add_argument("--quiet", action="store_true", help="print nothing on success")
    # `triclast export --help` shows each format's options too
    import argparse

    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.epilog = "triclast export vtk:\n\n" + v.format_help()
    return p


def run(args):
    from triclast.view import paraview

    res = paraview.export(args.run, args.out, inexact=args.inexact)
    if not args.quiet:
        n = len(res["files"])
        flagged = sum(f["inexact"] for f in res["files"])
        print(f"{res['pvd']}: {n} states as .vtp in {paraview.series_folder(res['pvd'])}"
              + (f"; {flagged} triangles rounded (cell field 'inexact')" if flagged else ""))
    return 0
