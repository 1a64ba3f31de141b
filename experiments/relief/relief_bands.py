#!/usr/bin/env python3
"""The relief experiment's figures (issue 17, docs/relief.md, docs/experiments.md): per distance
band of `gabortrace compare` folders on scenes/relief.gltf, each image's RMSE, HDR FLIP and the
relative error of the band's mean against the ground truth.

The bands are experiments/distance_bands.py's: thirds of the ground truth's depth over
compare's valid mask (the inside of relief-bumped surfaces: the ground and the sphere). HDR FLIP
is computed on the whole image against gt.exr and averaged over the band, as the report
averages it over its regions. A fourth region, `horizon`, is the ground beyond the far band that
the valid mask leaves out (pixels there are partly sky, or their mean normals differ from their
neighbours'): its RMSE and mean are printed too, as the farthest and hardest pixels. The first
folder holds the ground truth; the others (e.g. the
--no-roughness-transfer run, which reused it) must have the same gt.exr.

    .venv/bin/python experiments/relief/relief_bands.py out/relief out/relief-no-transfer

Prints a Markdown table: one row per image of each folder's results.json.
"""

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from distance_bands import band_labels, read_channels  # noqa: E402
from gabortrace_experiments.flip_metric import flip_map  # noqa: E402

NAMES = ["near", "middle", "far"]


def images_of(folder):
    with open(os.path.join(folder, "results.json")) as f:
        results = json.load(f)
    cxx = results.get("cxx", results)
    transfer = cxx.get("roughness_transfer", True)
    for image in cxx["images"]:
        label = image["mode"]
        if label == "filtered":
            label += " (transfer)" if transfer else " (no transfer)"
        yield label, image["spp"], os.path.join(folder, image["exr"])


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("folders", nargs="+", help="gabortrace compare --out folders")
    o = p.parse_args()
    gt = read_channels(os.path.join(o.folders[0], "gt.exr"), ["R", "G", "B", "Z"])
    valid = read_channels(os.path.join(o.folders[0], "valid.exr"), ["Y"])[:, :, 0] > 0.5
    valid &= np.isfinite(gt[:, :, 3]) & (gt[:, :, 3] > 0.0)
    for folder in o.folders[1:]:
        other = read_channels(os.path.join(folder, "gt.exr"), ["R", "G", "B"])
        if not np.array_equal(other, gt[:, :, :3]):
            sys.exit(f"relief_bands: {folder}/gt.exr differs from {o.folders[0]}/gt.exr")
    labels, edges = band_labels(gt[:, :, 3], valid, 3)
    depth = np.nan_to_num(gt[:, :, 3], nan=0.0, posinf=0.0)
    labels[(~valid) & (depth > edges[-1])] = 3
    reference = gt[:, :, :3]
    means = [reference[labels == k].mean() for k in range(4)]
    print("distance bands (depth, m): " + ", ".join(
        f"{NAMES[k]} {edges[k]:.3g}-{edges[k + 1]:.3g} ({(labels == k).sum()} px, "
        f"mean {means[k]:.3f})" for k in range(3))
        + f"; horizon beyond {edges[-1]:.3g} ({(labels == 3).sum()} px, mean {means[3]:.3f})")
    print("| image | spp | " + " | ".join(f"{n} RMSE" for n in NAMES) + " | far HDR FLIP | "
          + " | ".join(f"{n} mean" for n in NAMES) + " | horizon RMSE | horizon mean |")
    print("|---|---:|" + "---:|" * 9)
    for folder in o.folders:
        for label, spp, path in images_of(folder):
            img = read_channels(path, ["R", "G", "B"])
            err2 = np.mean((img - reference) ** 2, axis=-1)
            rmse = [np.sqrt(err2[labels == k].mean()) for k in range(3)]
            flip, _ = flip_map(reference, img, "HDR")
            far_flip = float(flip[labels == 2].mean())
            rel = [100.0 * (img[labels == k].mean() / means[k] - 1.0) for k in range(4)]
            horizon = np.sqrt(err2[labels == 3].mean())
            print(f"| {label} | {spp} | " + " | ".join(f"{v:.3f}" for v in rmse)
                  + f" | {far_flip:.4f} | " + " | ".join(f"{v:+.1f}%" for v in rel[:3])
                  + f" | {horizon:.3f} | {rel[3]:+.1f}% |")


if __name__ == "__main__":
    main()
