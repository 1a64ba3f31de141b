#!/usr/bin/env python3
"""Sampling efficiency of `gabortrace render`: Monte Carlo noise and time per sample.

For each scene and sample count, renders the same image with two seeds and reports the MC
noise as RMSE(seed 1 - seed 2) / sqrt(2) over the pixels that hit the object (alpha > 0.5 in
the first render), the measure of issue #13 and of the side-by-side with Blender's Cycles:
320x180, Gaussian pixel filter sigma 0.5 px, --max-depth 8, 2 threads, a constant environment
of radiance 1 for the Khronos models. Time per sample is the renders' own renderTime metadata
over width x height x spp. Every configuration given by --config is run in one process, one
after the other, so ratios between them come from one run.

    .venv/bin/python bench/sampling_bench.py --exe build/gabortrace --out build/sampling-bench \\
        --config sobol:--sampler,sobol --config independent:--sampler,independent

It prints a Markdown table (and writes results.json in --out). This is a benchmark: nothing
here is a test, and nothing asserts a time.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import OpenImageIO as oiio

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "assets", "gltf")


def read_exr(path):
    inp = oiio.ImageInput.open(path)
    if inp is None:
        sys.exit(f"sampling_bench: {path}: {oiio.geterror()}")
    spec = inp.spec()
    pixels = np.asarray(inp.read_image(format="float"))
    names = list(spec.channelnames)
    seconds = float(spec.getattribute("gabortrace:renderTime") or "nan")
    inp.close()
    return pixels, names, seconds


def noise_free_default_scene(out):
    """The default scene without its Gabor noise (the noise-free comparison of issue #13)."""
    with open(os.path.join(ROOT, "scenes", "default.gltf")) as f:
        doc = json.load(f)
    for m in doc.get("materials", []):
        m.get("extensions", {}).pop("GABORTRACE_gabor_noise", None)
        if "extensions" in m and not m["extensions"]:
            del m["extensions"]
    doc.get("extensions", {}).pop("GABORTRACE_gabor_noise", None)
    doc["extensionsUsed"] = [e for e in doc.get("extensionsUsed", [])
                             if e != "GABORTRACE_gabor_noise"]
    doc.get("extras", {}).pop("gabortrace", None)
    path = os.path.join(out, "default-without-noise.gltf")
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


def scenes(out, only):
    constant = ["--env", os.path.join(ROOT, "tests", "renderer", "scenes", "white.hdr")]
    table = [
        ("Box", os.path.join(SHARED, "Box.gltf"), constant),
        ("BoxTextured", os.path.join(SHARED, "BoxTextured.gltf"), constant),
        ("OrientationTest", os.path.join(SHARED, "OrientationTest.gltf"), constant),
        ("default (no noise)", noise_free_default_scene(out),
         ["--env", os.path.join(ROOT, "scenes", "sky.hdr")]),
    ]
    picked = [s for s in table if not only or s[0] in only]
    missing = [s[0] for s in picked if not os.path.exists(s[1])]
    if missing:
        print(f"sampling_bench: skipping {', '.join(missing)} (../shared/assets absent)",
              file=sys.stderr)
    return [s for s in picked if os.path.exists(s[1])]


def render(exe, scene, args, spp, seed, path, res):
    cmd = [exe, "render", scene, "--res", str(res[0]), str(res[1]), "--spp", str(spp),
           "--seed", str(seed), "--max-depth", "8", "--threads", "2", "-q", "-o", path] + args
    subprocess.run(cmd, check=True)
    return read_exr(path)


def mc_noise(a, b, names):
    rgb = [names.index(c) for c in ("R", "G", "B")]
    alpha = names.index("A")
    mask = a[:, :, alpha] > 0.5
    d = a[:, :, rgb] - b[:, :, rgb]
    n = int(mask.sum())
    if n == 0:
        return float("nan"), 0
    return float(np.sqrt(np.mean(d[mask] ** 2)) / math.sqrt(2.0)), n


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--exe", default=os.path.join(ROOT, "build", "gabortrace"))
    p.add_argument("--out", default=os.path.join(ROOT, "build", "sampling-bench"))
    p.add_argument("--spp", default="16,64")
    p.add_argument("--res", type=int, nargs=2, default=[320, 180])
    p.add_argument("--scene", action="append", help="only these scenes (by name)")
    p.add_argument("--config", action="append",
                   help="NAME:ARG,ARG,... extra render arguments of one configuration")
    o = p.parse_args()
    os.makedirs(o.out, exist_ok=True)
    configs = []
    for c in o.config or ["default:"]:
        name, _, args = c.partition(":")
        configs.append((name, [a for a in args.split(",") if a]))
    spps = [int(s) for s in o.spp.split(",")]
    results = []
    for label, scene, scene_args in scenes(o.out, o.scene):
        for cname, cargs in configs:
            for spp in spps:
                imgs = []
                for seed in (1, 2):
                    path = os.path.join(o.out, f"{label.split()[0]}-{cname}-{spp}-{seed}.exr")
                    imgs.append(render(o.exe, scene, scene_args + cargs, spp, seed, path, o.res))
                noise, pixels = mc_noise(imgs[0][0], imgs[1][0], imgs[0][1])
                seconds = 0.5 * (imgs[0][2] + imgs[1][2])
                us = seconds * 1e6 * 2 / (o.res[0] * o.res[1] * spp)  # CPU us, 2 threads
                results.append({"scene": label, "config": cname, "spp": spp, "noise": noise,
                                "pixels": pixels, "seconds": seconds,
                                "cpu_us_per_sample": us})
                print(f"{label:20} {cname:12} {spp:5d} spp  noise {noise:.4f}  "
                      f"{seconds:6.2f} s  {us:5.2f} us/sample", file=sys.stderr)
    with open(os.path.join(o.out, "results.json"), "w") as f:
        json.dump({"machine": os.uname().nodename, "time": time.strftime("%Y-%m-%d %H:%M"),
                   "results": results}, f, indent=2)
    print("| scene | configuration | spp | MC noise | render s | CPU µs / sample |")
    print("|---|---|---:|---:|---:|---:|")
    for r in results:
        print(f"| {r['scene']} | {r['config']} | {r['spp']} | {r['noise']:.4f} | "
              f"{r['seconds']:.2f} | {r['cpu_us_per_sample']:.2f} |")


if __name__ == "__main__":
    main()
