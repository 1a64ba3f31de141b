"""A synthetic compare run for the tests: a smooth ground truth, 'unfiltered' images with a
near-Nyquist (aliasing-like) error of RMS 0.2/sqrt(spp), 'filtered' images with a smooth error
of RMS 0.06/sqrt(spp), masks as horizontal bands and a valid mask that drops a 'sky' band where
every test image is badly wrong. So unfiltered first reaches filtered 1 spp's RMSE at 16 spp."""

import json
import os

import numpy as np

from gabortrace_experiments import io as image_io

WIDTH, HEIGHT = 64, 48
SKY_ROWS = 6
UNFILTERED_SPP = (1, 4, 16, 64)
FILTERED_SPP = (1, 4)
UNFILTERED_SECONDS_PER_SPP = 0.01
FILTERED_SECONDS_PER_SPP = 0.013


def srgb_encode(linear):
    x = np.clip(linear, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def ground_truth(width=WIDTH, height=HEIGHT):
    y, x = np.mgrid[0:height, 0:width].astype(np.float64)
    base = 0.6 + 0.15 * np.sin(2 * np.pi * (x / 41 + y / 57)) * np.cos(2 * np.pi * y / 31)
    base += 0.05 * np.cos(2 * np.pi * (x / 23 - y / 37))
    return np.stack([base, 0.9 * base + 0.03, 0.8 * base + 0.05], axis=2)


def pattern(width, height, fx, fy, phase):
    """sqrt(2) sin(...): RMS close to 1 over the grid, the same in every channel."""
    y, x = np.mgrid[0:height, 0:width].astype(np.float64)
    p = np.sqrt(2.0) * np.sin(2 * np.pi * (fx * x + fy * y) + phase)
    return np.repeat(p[:, :, np.newaxis], 3, axis=2)


def unfiltered(gt, spp):
    h, w = gt.shape[:2]
    return gt + 0.2 / np.sqrt(spp) * pattern(w, h, 0.43, 0.37, 0.7 * spp)


def filtered(gt, spp):
    h, w = gt.shape[:2]
    return gt + 0.06 / np.sqrt(spp) * pattern(w, h, 0.11, 0.07, 1.3 * spp)


def band_masks(height=HEIGHT, width=WIDTH):
    rows = np.arange(height)[:, np.newaxis] * np.ones((1, width))
    valid = rows >= SKY_ROWS
    usable = height - SKY_ROWS
    far = valid & (rows < SKY_ROWS + usable // 3)
    middle = (rows >= SKY_ROWS + usable // 3) & (rows < SKY_ROWS + 2 * usable // 3)
    near = rows >= SKY_ROWS + 2 * usable // 3
    return valid, {"near": near, "middle": middle, "far": far}


def write_run(directory, crops=None, cxx=True, unfiltered_spp=UNFILTERED_SPP,
              filtered_spp=FILTERED_SPP, width=WIDTH, height=HEIGHT):
    """Writes the images, masks and manifest.json; returns the manifest dict."""
    os.makedirs(directory, exist_ok=True)
    gt = ground_truth(width, height)
    valid, masks = band_masks(height, width)

    def save(name, linear, sky_error=0.0):
        linear = linear.copy()
        linear[:SKY_ROWS] += sky_error
        image_io.write_exr(os.path.join(directory, f"{name}.exr"), linear, ("R", "G", "B"))
        image_io.write_png(os.path.join(directory, f"{name}.png"), srgb_encode(linear))
        return linear

    save("gt", gt)
    images = []
    cxx_metrics = {}
    for mode, spps, make, rate in (("unfiltered", unfiltered_spp, unfiltered,
                                    UNFILTERED_SECONDS_PER_SPP),
                                   ("filtered", filtered_spp, filtered,
                                    FILTERED_SECONDS_PER_SPP)):
        for spp in spps:
            name = f"{mode}_{spp}spp"
            linear = save(name, make(gt, spp), sky_error=2.0)
            images.append({"name": name, "mode": mode, "spp": spp, "exr": f"{name}.exr",
                           "png": f"{name}.png", "time_s": rate * spp})
            d = (linear - gt)[valid]
            mse = float(np.mean(d * d))
            cxx_metrics[name] = {"rmse": float(np.sqrt(mse)),
                                 "rel_mse": float(np.mean(d * d / (gt[valid] ** 2 + 1e-2))),
                                 "psnr": float(10 * np.log10(gt[valid].max() ** 2 / mse))}
    for name, mask in masks.items():
        image_io.write_exr(os.path.join(directory, f"mask_{name}.exr"),
                           mask.astype(np.float32), ("Y",))
    image_io.write_exr(os.path.join(directory, "valid.exr"), valid.astype(np.float32), ("Y",))

    manifest = {
        "schema": "gabortrace-compare/1", "kind": "scene", "scene": "synthetic bands",
        "camera": 0, "resolution": [width, height], "seed": 1, "pixel_filter_sigma": 0.5,
        "command_line": "synthetic.py", "software": "gabortrace tests",
        "machine": {"cpu": "test cpu", "cores": 2, "threads": 2},
        "ground_truth": {"name": "gt", "exr": "gt.exr", "png": "gt.png", "spp": 256,
                         "time_s": 2.56},
        "images": images,
        "masks": [{"name": n, "exr": f"mask_{n}.exr"} for n in ("near", "middle", "far")],
        "valid_mask": "valid.exr",
    }
    if crops is not None:
        manifest["crops"] = crops
    if cxx:
        manifest["cxx_metrics"] = cxx_metrics
    with open(os.path.join(directory, "manifest.json"), "w", encoding="utf-8") as f:
        json.dump(manifest, f, indent=2)
    return manifest
