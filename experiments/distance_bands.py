#!/usr/bin/env python3
"""Error by distance band of a `gabortrace compare` folder, as `gabortrace plane` reports it.

`compare` splits its valid mask by the pixel's noise footprint (small, medium, large);
`plane --compare` splits the picture by distance into near, middle and far thirds (quantiles
of the distance over the pixels it measures) and reports RMSE in units of the noise's sigma.
This script gives a compare folder the plane's bands, so a render of scenes/grazing-plane.gltf
(the plane's scene as glTF) can be set beside the closed form: the distance is the ground
truth's depth (Z) inside compare's valid mask, the error is over R, G, B against gt.exr, and
--sigma-per-unit turns it into sigma units (6 for a `colors` ramp from black to white, whose
texel is 0.5 + N / (6 sigma)).

    .venv/bin/python experiments/distance_bands.py out/grazing-plane --sigma-per-unit 6

Prints a Markdown table, one row per image of the folder's results.json.
"""

import argparse
import json
import os
import sys

import numpy as np
import OpenImageIO as oiio


def read_channels(path, names):
    inp = oiio.ImageInput.open(path)
    if inp is None:
        sys.exit(f"distance_bands: {path}: {oiio.geterror()}")
    spec = inp.spec()
    pixels = np.asarray(inp.read_image(format="float")).reshape(spec.height, spec.width, -1)
    inp.close()
    channels = list(spec.channelnames)
    missing = [n for n in names if n not in channels]
    if missing:
        sys.exit(f"distance_bands: {path}: no channel {', '.join(missing)}")
    return np.stack([pixels[:, :, channels.index(n)] for n in names], axis=-1)


def band_labels(distance, mask, bands):
    """Quantile bands of the distance over the masked pixels: 0 nearest ... bands-1 farthest."""
    edges = np.quantile(distance[mask], np.linspace(0.0, 1.0, bands + 1))
    labels = np.full(distance.shape, -1, dtype=int)
    inner = np.clip(np.searchsorted(edges, distance, side="right") - 1, 0, bands - 1)
    labels[mask] = inner[mask]
    return labels, edges


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("folder", help="a gabortrace compare --out folder")
    p.add_argument("--sigma-per-unit", type=float, default=1.0,
                   help="noise sigmas per unit of image value (6 for a black-to-white colors ramp)")
    p.add_argument("--bands", type=int, default=3)
    o = p.parse_args()
    results_path = os.path.join(o.folder, "results.json")
    if not os.path.isfile(results_path):
        sys.exit(f"distance_bands: {results_path}: no such file (not a compare folder?)")
    with open(results_path) as f:
        results = json.load(f)
    gt = read_channels(os.path.join(o.folder, "gt.exr"), ["R", "G", "B", "Z"])
    valid = read_channels(os.path.join(o.folder, "valid.exr"), ["Y"])[:, :, 0] > 0.5
    valid &= np.isfinite(gt[:, :, 3]) & (gt[:, :, 3] > 0.0)
    if not valid.any():
        sys.exit(f"distance_bands: {o.folder}: the valid mask is empty")
    labels, edges = band_labels(gt[:, :, 3], valid, o.bands)
    names = ["near", "middle", "far"] if o.bands == 3 else [f"band {k}" for k in range(o.bands)]
    unit = "sigma" if o.sigma_per_unit != 1.0 else "value"
    print(f"distance bands (depth, m): " + ", ".join(
        f"{names[k]} {edges[k]:.3g}-{edges[k + 1]:.3g}" for k in range(o.bands)))
    print(f"| image | spp | " + " | ".join(names) + f" | all |  (RMSE, {unit})")
    print("|---|---:|" + "---:|" * (o.bands + 1))
    for image in results["images"]:
        img = read_channels(os.path.join(o.folder, image["exr"]), ["R", "G", "B"])
        err2 = np.mean((img - gt[:, :, :3]) ** 2, axis=-1)
        cells = [np.sqrt(err2[labels == k].mean()) * o.sigma_per_unit for k in range(o.bands)]
        cells.append(np.sqrt(err2[valid].mean()) * o.sigma_per_unit)
        print(f"| {image['mode']} | {image['spp']} | " + " | ".join(f"{c:.4f}" for c in cells)
              + " |")


if __name__ == "__main__":
    main()
