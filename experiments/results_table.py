#!/usr/bin/env python3
"""Markdown tables of one or more compare folders' results.json (the report's, or the C++ one
when Python was missing), for docs/experiments.md: one row per image, the whole valid region
and each mask, with render times.

    experiments/results_table.py out/experiments/default-albedo [...]
"""

import json
import os
import sys


def _fmt(value, digits=4):
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)


def table(directory):
    with open(os.path.join(directory, "results.json"), encoding="utf-8") as f:
        results = json.load(f)
    report = results.get("schema") == "gabortrace-compare-results/1"
    images = results["images"]
    gt = results["ground_truth"]
    lines = [f"**{os.path.basename(os.path.normpath(directory))}** — ground truth "
             f"{gt['spp']} spp, {gt['time_s']:.1f} s"]
    regions = list(images[0]["metrics"])
    figures = (("rmse", "RMSE"), ("psnr", "PSNR"), ("ssim", "SSIM"), ("flip_hdr", "HDR FLIP"),
               ("flip_ldr", "LDR FLIP")) if report else (("rmse", "RMSE"), ("psnr", "PSNR"))
    for region in regions:
        pixels = images[0]["metrics"][region].get("pixels")
        lines.append("")
        lines.append(f"region `{region}` ({pixels} px)")
        lines.append("")
        lines.append("| mode | spp | time (s) | " + " | ".join(n for _, n in figures) + " |")
        lines.append("|---|---|---|" + "---|" * len(figures))
        for im in images:
            m = im["metrics"][region]
            lines.append(f"| {im['mode']} | {im['spp']} | {im['time_s']:.3g} | " +
                         " | ".join(_fmt(m.get(k)) for k, _ in figures) + " |")
    cxx = results.get("cxx", {}) if report else results
    split = [im for im in cxx.get("images", []) if im.get("texture_lighting_split")]
    if split:
        names = [r for r in ("all", "small", "medium", "large")
                 if r in split[0]["texture_lighting_split"]]
        lines += ["", "texture and lighting parts of the error (RMSE)", "",
                  "| mode | spp | " + " | ".join(f"{r}: texture | {r}: lighting" for r in names) +
                  " |", "|---|---|" + "---|---|" * len(names)]
        for im in split:
            s = im["texture_lighting_split"]
            lines.append(f"| {im['mode']} | {im['spp']} | " + " | ".join(
                f"{_fmt(s[r]['texture_rmse'])} | {_fmt(s[r]['lighting_rmse'])}" for r in names) +
                " |")
    if report:
        lines.append("")
        for finding in results.get("findings", []):
            lines.append(f"- {finding['sentence']}")
    return "\n".join(lines)


def main(argv):
    if not argv:
        print(__doc__.strip(), file=sys.stderr)
        return 1
    for directory in argv:
        try:
            print(table(directory))
        except (OSError, ValueError, KeyError) as e:
            print(f"results_table.py: error: {directory}: {e}", file=sys.stderr)
            return 1
        print()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
