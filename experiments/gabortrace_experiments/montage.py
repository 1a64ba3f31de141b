"""The montage: one row per mode (ground truth first, then that mode at each spp, columns
aligned by spp so unfiltered and filtered at equal cost sit one above the other), then the
same rows again for each zoom region (nearest-neighbour, so aliasing stays visible)."""

import numpy as np
from matplotlib.patches import Rectangle

from .plotting import PNG_METADATA, plt

CROP_COLOURS = ["#00e5ff", "#ffea00", "#ff4081", "#76ff03"]


def crop_from_mask(mask, valid, width, height):
    """A zoom region from a mask: its bounding box, shrunk to at most half the image in each
    direction around the mask's centroid so that the zoom magnifies. None if the mask is empty."""
    pixels = mask if valid is None else mask & valid
    ys, xs = np.nonzero(pixels)
    if xs.size == 0:
        return None
    x0, x1, y0, y1 = int(xs.min()), int(xs.max()) + 1, int(ys.min()), int(ys.max()) + 1
    w = min(x1 - x0, max(1, width // 2))
    h = min(y1 - y0, max(1, height // 2))
    cx, cy = float(xs.mean()), float(ys.mean())
    x = int(np.clip(round(cx - w / 2), x0, x1 - w))
    y = int(np.clip(round(cy - h / 2), y0, y1 - h))
    return {"x": x, "y": y, "w": w, "h": h}


def write_montage(path, ground_truth, rows, crops):
    """ground_truth: (title, HxWx3 display image in [0, 1]); rows: [(label, [cell])], every
    row as long as the others, a cell (title, image) or None where that mode lacks that spp;
    crops: [{name, x, y, w, h}]."""
    height, width = ground_truth[1].shape[:2]
    columns = 1 + len(rows[0][1])
    tile_px = int(np.clip(width, 192, 512))
    dpi = 100
    tile_w = tile_px / dpi
    # Text and lines grow with the tiles: the page shows the montage scaled to its width.
    scale = tile_px / 192
    font = 9 * scale
    heights = [tile_w * height / width] * len(rows)
    for c in crops:
        heights += [min(tile_w * c["h"] / c["w"], 2.0 * tile_w)] * len(rows)
    title_h = 0.42 * scale
    size = (tile_w * columns + 0.5, sum(heights) + title_h * len(heights))
    fig, axes = plt.subplots(len(heights), columns, squeeze=False, figsize=size,
                             gridspec_kw={"height_ratios": heights}, constrained_layout=True)
    for ax in axes.ravel():
        ax.set_xticks([])
        ax.set_yticks([])
    for block in range(1 + len(crops)):
        crop = crops[block - 1] if block else None
        colour = CROP_COLOURS[(block - 1) % len(CROP_COLOURS)] if crop else None
        for r, (label, cells) in enumerate(rows):
            line = axes[block * len(rows) + r]
            for j, cell in enumerate([ground_truth] + list(cells)):
                ax = line[j]
                if cell is None:
                    ax.axis("off")
                    continue
                title, image = cell
                if crop is None:
                    ax.imshow(image, interpolation="nearest")
                    ax.set_title(title, fontsize=font)
                    for k, c in enumerate(crops):
                        ax.add_patch(Rectangle(
                            (c["x"] - 0.5, c["y"] - 0.5), c["w"], c["h"], fill=False,
                            linewidth=1.2 * scale,
                            edgecolor=CROP_COLOURS[k % len(CROP_COLOURS)]))
                else:
                    ax.imshow(image[crop["y"]:crop["y"] + crop["h"],
                                    crop["x"]:crop["x"] + crop["w"]], interpolation="nearest")
                    for side in ax.spines.values():
                        side.set_edgecolor(colour)
                        side.set_linewidth(2 * scale)
            first = line[0]
            first.set_ylabel(label if crop is None else f"{label}\nzoom: {crop['name']}",
                             color="black" if crop is None else colour, fontsize=font)
    fig.savefig(path, dpi=dpi, metadata=PNG_METADATA)
    plt.close(fig)
