"""Figures 8-11: the compressed sample, its compression curve, grading and vertical slices."""

from __future__ import annotations

from triclast import measures
from triclast.paper.files import frac, write_csv, write_curve

__all__ = ["figures"]


def figures(scene, final, fracture, plot, fig, folder):
    """Draw figures 8-11 of the compressed *final* state and write their tables; returns their numbers."""
    curve = fracture.curve
    write_curve(folder, curve)
    fig(8, plot.draw_sample(final, color_by="generation", colorbar=True, linewidth=0.1,
                            title=f"{len(final)} triangles after {fracture.passes} passes"),
        "fig08_compressed_sample", f"Sample containing {len(final)} triangles after {fracture.passes} passes "
        f"({fracture.level} stress levels), shaded by generation.")
    ax = plot.draw_compression_curve(curve)
    ax.set_title("Void ratio of the sub-sample from areas")
    fig(9, ax, "fig09_compression_curve", "Compression curve calculated from area (sub-sample void ratio against log stress).")
    # the sizes present in the sub-sample, as the figure and its table show them
    grading = [g for g in measures.grading(final) if g.count]
    D, fit_range, _ = measures.fractal_dimension(grading)
    ax = plot.draw_grading(grading)
    ax.set_title("Grading of the sub-sample" + (f" (fractal dimension {D:.2f})" if D else ""))
    fig(10, ax, "fig10_grading", "Distribution of particle sizes in the sub-sample (by number).")
    write_csv(folder.file("grading.csv"), ["generation", "size", "count", "percent_finer"],
              [[g.generation, repr(g.size), g.count, repr(g.percent_finer)] for g in grading])
    slices = measures.slice_porosities(final, scene.slices)
    ax = plot.draw_slices(slices, scene.W)
    ax.set_title(f"Porosity of {scene.slices} vertical slices over the sub-sample height")
    fig(11, ax, "fig11_vertical_slices", "Porosity within vertical slices (percentage void).")
    layers = measures.layer_porosities(final, scene.layers)
    write_csv(folder.file("slices.csv"), ["slice", "porosity"], [[k + 1, frac(p)] for k, p in enumerate(slices)])
    write_csv(folder.file("layers_final.csv"), ["layer", "porosity"], [[k + 1, frac(p)] for k, p in enumerate(layers)])
    return {"fractal_dimension": D, "fractal_fit_range": fit_range, "slices": slices}
