"""Error heat maps of one image: the HDR FLIP map and the absolute luminance error, side by
side, each with its colour bar. Pixels outside the valid mask are drawn grey."""

import numpy as np

from .plotting import PNG_METADATA, plt


def shared_abs_scale(abs_errors, valid):
    """One colour scale for the absolute error of every image of a run, so maps compare at a
    glance: the 99.5th percentile of the worst image (clipping a few hot pixels)."""
    top = 0.0
    for err in abs_errors:
        values = err[valid] if valid is not None else err.ravel()
        if values.size:
            top = max(top, float(np.percentile(values, 99.5)))
    return top if top > 0.0 else 1.0


def write_heatmap(path, title, flip_map, abs_error, abs_max, valid, flip_label="HDR FLIP"):
    height, width = abs_error.shape
    aspect = height / width
    panel_w = 4.0
    fig, axes = plt.subplots(1, 2, figsize=(2 * panel_w + 1.6, panel_w * aspect + 0.9),
                             constrained_layout=True)
    fig.suptitle(title)
    panels = [
        (axes[0], flip_map, "magma", 0.0, 1.0, f"{flip_label} (per pixel)"),
        (axes[1], abs_error, "inferno", 0.0, abs_max, "|ΔY|, linear luminance"),
    ]
    for ax, data, cmap_name, lo, hi, label in panels:
        cmap = plt.get_cmap(cmap_name).with_extremes(bad="#808080")
        shown = np.ma.masked_array(data, mask=None if valid is None else ~valid)
        im = ax.imshow(shown, cmap=cmap, vmin=lo, vmax=hi, interpolation="nearest")
        ax.set_title(label)
        ax.set_xticks([])
        ax.set_yticks([])
        fig.colorbar(im, ax=ax, shrink=0.9)
    dpi = int(np.clip(width / panel_w, 100, 200))
    fig.savefig(path, dpi=dpi, metadata=PNG_METADATA)
    plt.close(fig)
