"""The report pipeline: manifest -> figures -> heat maps, montage, plot, results.json/.csv,
report.html. Everything is written into a staging folder inside DIR and moved into place at
the end, so a failed run leaves no partial output behind."""

import csv
import io as _io
import json
import os
import platform
import shutil
import sys
import tempfile
import time

import numpy as np

from . import PROGRAM, flip_metric, heatmap, html, manifest as manifest_module, metrics
from . import montage, plots, summary
from . import io as image_io
from .errors import ReportError

RESULTS_SCHEMA = "gabortrace-compare-results/1"
# The C++ commands write their own figures to DIR/results.json first (plane --compare: RMSE per
# distance band, issue #3; compare: RMSE, relative MSE, PSNR per mask). The report's
# results.json keeps that object whole under "cxx", so both sets of figures live in one file.
CXX_SCHEMA = "gabortrace-compare-cxx/1"
CXX_CHECKED = ("rmse", "rel_mse", "psnr")
MANIFEST_FIELDS = ("kind", "scene", "camera", "resolution", "seed", "pixel_filter_sigma",
                   "command_line", "software")

DEFINITIONS = {
    "RMSE": "square root of the mean of (x − y)² over the region's pixels and the colour "
            "channels (R, G, B; a Y image counts as grey), linear values from the EXRs.",
    "rel. MSE": "mean of (x − y)² / (y² + 0.01), y the ground truth.",
    "PSNR": "10·log10(peak² / MSE), peak = the largest ground-truth value over the valid "
            "pixels (the same peak for every region); capped at 100 dB, which is also what "
            "identical images give.",
    "SSIM": "Wang et al. 2004 on luminance (0.2126 R + 0.7152 G + 0.0722 B): Gaussian window "
            "11×11, σ 1.5, K1 0.01, K2 0.03, data range = max − min of the ground truth's "
            "luminance over the valid pixels; windows use only valid pixels, a region's SSIM "
            "is the mean over window centres in it at least 5 pixels from the border.",
    "HDR FLIP": "NVIDIA FLIP (flip-evaluator) on the linear EXRs, exposure range chosen by "
                "FLIP from the ground truth, 67 pixels per degree; mean of the error map over "
                "the region. Signed images (raw noise) are shifted by one common offset first.",
    "LDR FLIP": "FLIP on the sRGB PNG previews; mean of the error map over the region.",
    "display RMSE / PSNR / SSIM": "the same on the PNG previews as values in [0, 1], with "
                                  "peak and data range 1.",
    "regions": "'all' is every pixel of the valid mask (every pixel without one); a mask "
               "region is the mask (value > 0.5) within the valid mask.",
}


def progress(message):
    print(f"{PROGRAM}: {message}", file=sys.stderr, flush=True)


def _load_images(man):
    size = man.resolution
    gt = man.ground_truth
    loaded = {gt.name: (image_io.read_beauty(man.path(gt.exr), size),
                        image_io.read_display(man.path(gt.png), size))}
    for im in man.images:
        loaded[im.name] = (image_io.read_beauty(man.path(im.exr), size),
                           image_io.read_display(man.path(im.png), size))
    valid = None
    if man.valid_mask:
        valid = image_io.read_mask(man.path(man.valid_mask), size)
        if not valid.any():
            raise ReportError(f"{man.path(man.valid_mask)}: the valid mask has no pixel > 0.5")
    masks = {m.name: image_io.read_mask(man.path(m.exr), size) for m in man.masks}
    return loaded, valid, masks


def _regions(man, valid, masks):
    height = man.resolution[1]
    width = man.resolution[0]
    everything = valid if valid is not None else np.ones((height, width), dtype=bool)
    regions = [("all", everything)]
    for m in man.masks:
        regions.append((m.name, masks[m.name] & everything))
    return regions


def _far_region(man):
    """The mask that stands for the far field: one named 'far', else the last one listed
    (the contract lists masks from near to far)."""
    if not man.masks:
        return None
    names = [m.name for m in man.masks]
    return "far" if "far" in names else names[-1]


def _cxx_check(figures, cxx):
    check = {}
    for key in CXX_CHECKED:
        if key in cxx and cxx[key] is not None and figures[key] is not None:
            ours = figures[key]
            diff = (cxx[key] - ours) / max(abs(ours), 1e-12)
            check[key] = {"cxx": cxx[key], "python": ours, "rel_diff": diff}
    return check


def _entry(im):
    return {"name": im.name, "mode": im.mode, "spp": im.spp, "time_s": im.time_s,
            "exr": im.exr, "png": im.png}


def _csv(results):
    out = _io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    machine = results["machine"]
    header = ["image", "mode", "spp", "time_s", "region"] + list(metrics.FIGURES) + [
        "gt_spp", "gt_time_s", "cpu", "cores", "threads"]
    writer.writerow(header)
    gt = results["ground_truth"]
    for e in results["images"]:
        for region in results["regions"]:
            figures = e["metrics"][region["name"]]
            writer.writerow([e["name"], e["mode"], e["spp"], repr(e["time_s"]), region["name"]]
                            + ["" if figures[k] is None else repr(figures[k])
                               for k in metrics.FIGURES]
                            + [gt["spp"], repr(gt["time_s"]), machine.get("cpu"),
                               machine.get("cores"), machine.get("threads")])
    return out.getvalue()


def _versions():
    import matplotlib
    import OpenImageIO
    from importlib import metadata

    def version(dist):
        try:
            return metadata.version(dist)
        except metadata.PackageNotFoundError:
            return None

    return {"python": platform.python_version(), "numpy": np.__version__,
            "matplotlib": matplotlib.__version__, "OpenImageIO": OpenImageIO.__version__,
            "flip-evaluator": version("flip-evaluator")}


def _montage_cells(man, loaded, entries):
    """The ground truth cell and one row per mode, columns aligned by spp."""
    gt = (f"ground truth\n{man.ground_truth.spp} spp, {man.ground_truth.time_s:.3g} s",
          loaded[man.ground_truth.name][1])
    spps = sorted({e["spp"] for e in entries})
    rows = []
    for mode in ("unfiltered", "filtered"):
        by_spp = {e["spp"]: e for e in entries if e["mode"] == mode}
        if not by_spp:
            continue
        cells = []
        for spp in spps:
            e = by_spp.get(spp)
            cells.append(None if e is None else (
                f"{mode} {spp} spp, {e['time_s']:.3g} s\n"
                f"RMSE {e['metrics']['all']['rmse']:.3g}, "
                f"FLIP {e['metrics']['all']['flip_hdr']:.3f}", loaded[e["name"]][1]))
        rows.append((mode, cells))
    return gt, rows


def _crops(man, valid, masks, far):
    if man.crops:
        return [{"name": c.name, "x": c.x, "y": c.y, "w": c.w, "h": c.h} for c in man.crops]
    if far is None:
        return []
    box = montage.crop_from_mask(masks[far], valid, *man.resolution)
    return [] if box is None else [{"name": f"{far} mask", **box}]


def _cxx_results(directory):
    """The C++ side's results.json: the file itself when the C++ command wrote it last, or the
    "cxx" object of an earlier report's results.json; None when neither is there."""
    path = os.path.join(directory, "results.json")
    try:
        with open(path, encoding="utf-8") as f:
            previous = json.load(f)
    except (OSError, ValueError):
        return None
    if not isinstance(previous, dict):
        return None
    if previous.get("schema") == RESULTS_SCHEMA:
        return previous.get("cxx")
    return previous


def run(directory):
    """Writes the report for DIR; raises ReportError on bad input (nothing written then)."""
    started = time.monotonic()
    directory = os.path.abspath(directory)
    if not os.path.isdir(directory):
        raise ReportError(f"{directory}: not a folder")
    progress(f"reading {os.path.join(directory, 'manifest.json')}")
    man = manifest_module.load(directory)
    progress(f"reading {2 * (len(man.images) + 1)} images and {len(man.masks)} masks")
    loaded, valid, masks = _load_images(man)

    gt_linear, gt_display = loaded[man.ground_truth.name]
    ref = metrics.Reference(gt_linear, gt_display, valid)
    offset = flip_metric.hdr_offset([lin for lin, _ in loaded.values()])
    regions = _regions(man, valid, masks)

    entries, abs_errors, flip_maps = [], {}, {}
    flip_parameters = {}
    for i, im in enumerate(man.images, 1):
        progress(f"metrics {i}/{len(man.images)}: {im.name}")
        linear, display = loaded[im.name]
        hdr_map, flip_parameters["hdr"] = flip_metric.flip_map(gt_linear + offset,
                                                               linear + offset, "HDR")
        ldr_map, flip_parameters["ldr"] = flip_metric.flip_map(gt_display, display, "LDR")
        entry = _entry(im)
        maps = metrics.Maps(ref, linear, display, hdr_map, ldr_map)
        entry["metrics"] = {name: metrics.region_figures(ref, linear, display, maps, region)
                            for name, region in regions}
        if im.name in man.cxx_metrics:
            entry["cxx_check"] = _cxx_check(entry["metrics"]["all"], man.cxx_metrics[im.name])
            for key, c in entry["cxx_check"].items():
                if abs(c["rel_diff"]) > 1e-3:
                    progress(f"warning: {im.name} {key}: C++ {c['cxx']:.6g} but Python "
                             f"{c['python']:.6g}")
        entries.append(entry)
        abs_errors[im.name] = np.abs(metrics.luminance(linear) - ref.linear_y)
        flip_maps[im.name] = hdr_map

    far = _far_region(man)
    abs_scale = heatmap.shared_abs_scale(abs_errors.values(), valid)
    results = {
        "schema": RESULTS_SCHEMA,
        "manifest": {k: man.raw.get(k) for k in MANIFEST_FIELDS},
        "machine": man.machine,
        "ground_truth": _entry(man.ground_truth),
        "regions": [{"name": name, "pixels": int(np.count_nonzero(r))} for name, r in regions],
        "far_region": far,
        "settings": {"psnr_peak": ref.peak, "psnr_cap_db": metrics.PSNR_CAP_DB,
                     "ssim": {"window": 11, "sigma": 1.5, "k1": 0.01, "k2": 0.03,
                              "data_range": ref.data_range, "display_data_range": 1.0,
                              "channel": "luminance"},
                     "rel_mse_epsilon": metrics.REL_MSE_EPSILON,
                     "hdr_flip_offset": offset, "flip": flip_parameters,
                     "abs_error_scale": abs_scale},
        "images": entries,
        "findings": summary.findings(entries, far),
        "definitions": DEFINITIONS,
        "versions": _versions(),
    }
    cxx = _cxx_results(directory)
    if cxx is not None:
        results["cxx"] = cxx
        results["findings"] += summary.split_findings(cxx.get("images", []))

    staging = tempfile.mkdtemp(prefix=".report-staging-", dir=directory)
    try:
        outputs = {"montage": "montage.png", "plot_png": "time_quality.png",
                   "plot_svg": "time_quality.svg", "results_json": "results.json",
                   "results_csv": "results.csv", "heatmaps": {}}
        progress("heat maps")
        for e in entries:
            name = f"heatmap_{e['name']}.png"
            outputs["heatmaps"][e["name"]] = name
            heatmap.write_heatmap(
                os.path.join(staging, name),
                f"{e['mode']} {e['spp']} spp: HDR FLIP {e['metrics']['all']['flip_hdr']:.4f}, "
                f"RMSE {e['metrics']['all']['rmse']:.4g}",
                flip_maps[e["name"]], abs_errors[e["name"]], abs_scale, valid)
        progress("montage")
        crops = _crops(man, valid, masks, far)
        results["crops"] = crops
        montage.write_montage(os.path.join(staging, outputs["montage"]),
                              *_montage_cells(man, loaded, entries), crops)
        progress("time-to-quality plot")
        # The scene's file name: its folder is the machine's, not the experiment's.
        scene_name = os.path.basename(man.raw["scene"])
        plots.write_time_quality(os.path.join(staging, outputs["plot_png"]),
                                 os.path.join(staging, outputs["plot_svg"]), entries,
                                 f"{scene_name}: error against render time")
        progress("results.json, results.csv")
        results["outputs"] = outputs
        results["report_time_s"] = time.monotonic() - started
        with open(os.path.join(staging, outputs["results_json"]), "w", encoding="utf-8") as f:
            json.dump(results, f, indent=2, allow_nan=False)
            f.write("\n")
        with open(os.path.join(staging, outputs["results_csv"]), "w", encoding="utf-8",
                  newline="") as f:
            f.write(_csv(results))
        progress("report.html")
        with open(os.path.join(staging, "report.html"), "w", encoding="utf-8") as f:
            f.write(html.render(results, outputs))
        # report.html last: when it is there, everything it shows is there too.
        names = sorted(os.listdir(staging), key=lambda n: n == "report.html")
        for name in names:
            os.replace(os.path.join(staging, name), os.path.join(directory, name))
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    page = os.path.join(directory, "report.html")
    progress(f"done in {time.monotonic() - started:.1f} s: {page}")
    return results
