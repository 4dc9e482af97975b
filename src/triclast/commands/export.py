"""``triclast export vtk``: every state of a run folder as ParaView and meshio files (.vtu or .vtp, and a .pvd time series)."""

from __future__ import annotations

HELP = "export a run's states for other programs: vtk (.vtu or .vtp files and a .pvd time series, for ParaView and meshio)"


def add_parser(sub):
    p = sub.add_parser("export", help=HELP, description=HELP + ".")
    fmt = p.add_subparsers(dest="format", metavar="FORMAT")
    fmt.required = True
    v = fmt.add_parser("vtk", help="every state of a run folder as .vtu (or .vtp) files, with a .pvd time series",
                       description="Write every state a run folder holds (triclast paper's, init's, an ensemble's task, a golden"
                                   " set, or start.json, snapshots/, state.json) as VTK XML files, one a state, and a .pvd time"
                                   " series over them in run order: triangle cells, float64 coordinates, cell fields id,"
                                   " generation, constraint_D/L/R (-1 floor, -2 none), coordination, stress (of the pass), load"
                                   " (load-paths runs), pass, iteration and image; pass, iteration and stress also as field data."
                                   " Needs the vtk package: pip install 'triclast[vtk]'.")
    v.add_argument("run", metavar="DIR", help="a run folder: triclast paper's, init's, an ensemble task's, a golden set, or "
                                              "start.json, snapshots/<step>.json, state.json")
    v.add_argument("--out", required=True, help="the .pvd file to write; the state files go to <stem>_vtk/ beside it")
    v.add_argument("--file-type", choices=("vtu", "vtp"), default="vtu",
                   help="each state as an unstructured grid (.vtu, the default: ParaView and meshio read it) or as polydata"
                        " (.vtp, ParaView)")
    v.add_argument("--seam", choices=("clip", "images", "none"), default="clip",
                   help="the triangles across the periodic seam: clip (default) cuts them and their images to [0, W], so the"
                        " sample fills one period; images writes each triangle and its images shifted by -W or +W (field"
                        " 'image'); none writes them as stored (a leg may stick out past x = 0 or x = W)")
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

    res = paraview.export(args.run, args.out, inexact=args.inexact, fmt=args.file_type, seam=args.seam)
    if not args.quiet:
        n = len(res["files"])
        flagged = sum(f["inexact"] for f in res["files"])
        print(f"{res['pvd']}: {n} states as .{args.file_type} in {paraview.series_folder(res['pvd'])}"
              + (f"; {flagged} triangles rounded (cell field 'inexact')" if flagged else ""))
    return 0
