#!/usr/bin/env python3
"""Writes scenes/grazing-plane.gltf: `gabortrace plane`'s default test bed as a glTF scene.

The analytic `plane` command renders Gabor noise on the infinite plane y = 0 without ray
tracing. This scene is the same picture for the renderer, so that its pixel sampling and
texture filtering can be measured against the closed form (issue 13): a camera 1 m above the
plane, pitched 8 degrees down, 60 degrees of horizontal field of view at 16:9 (the plane's
256 x 144); a 10 km square of ground (its far edge 0.006 degrees below the horizon, a fortieth
of a pixel at that size) whose TEXCOORD_0 is in metres, u to the right of the image and v away
from the camera, as the plane's noise coordinates; and the plane's default noise,
anisotropic, a = 0.025, F0 = 0.0625, w0 = 1.2 rad, 64 impulses, seed 1, 50 noise units per
metre, mapped to the base colour by `colors` black to white: t = 0.5 + N / (6 sigma), so an
albedo error times 6 is the noise error in units of sigma (up to the clamp at 3 sigma).

Standard library only; the output is deterministic (same bytes on every run).
Usage: python3 scenes/make_grazing_plane_scene.py [output folder, default: this script's folder]
"""

import json
import math
import os
import sys

from make_default_scene import Builder, quaternion_about, rounded

EXTENSION = "GABORTRACE_gabor_noise"
HEIGHT = 1.0
PITCH_DEGREES = 8.0
HFOV_DEGREES = 60.0
ASPECT = 256.0 / 144.0
EXTENT = 10000.0  # metres of ground to each side and ahead
NOISE = {"name": "plane stripes", "type": "anisotropic", "a": 0.025, "F0": 0.0625, "w0": 1.2,
         "impulses": 64, "seed": 1, "uvScale": 50.0,
         "output": {"colors": [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]}}


def ground():
    """One quad in y = 0 facing +Y, from 2 m behind the camera to EXTENT ahead (-Z).

    uv = (x, -z): u grows to the right of an image looking along -Z, v away from it.
    """
    z_near, z_far = 2.0, -EXTENT
    pos = [(-EXTENT, 0.0, z_near), (EXTENT, 0.0, z_near), (-EXTENT, 0.0, z_far),
           (EXTENT, 0.0, z_far)]
    nrm = [(0.0, 1.0, 0.0)] * 4
    uv = [(p[0], -p[2]) for p in pos]
    idx = [0, 1, 2, 2, 1, 3]  # counter-clockwise seen from +Y
    return pos, nrm, uv, idx


def build_gltf():
    b = Builder()
    materials = [{"name": "plane", "pbrMetallicRoughness": {
        "baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0},
        "extensions": {EXTENSION: {"baseColorTexture": {"noise": 0}}}}]
    mesh = b.mesh("plane", ground(), 0)
    yfov = 2.0 * math.atan(math.tan(math.radians(HFOV_DEGREES) / 2.0) / ASPECT)
    nodes = [
        {"name": "plane", "mesh": mesh},
        {"name": "camera", "camera": 0, "translation": [0.0, HEIGHT, 0.0],
         "rotation": rounded(quaternion_about((1.0, 0.0, 0.0), math.radians(-PITCH_DEGREES)))},
    ]
    gltf = {
        "asset": {"version": "2.0", "generator": "gabortrace scenes/make_grazing_plane_scene.py",
                  "copyright": "gabortrace project; CC0"},
        "extensionsUsed": [EXTENSION],
        "extensions": {EXTENSION: {"noises": [NOISE]}},
        "scene": 0,
        "scenes": [{"name": "grazing plane", "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "cameras": [{"name": "plane camera", "type": "perspective", "perspective": {
            "yfov": round(yfov, 6), "aspectRatio": round(ASPECT, 6), "znear": 0.05}}],
        "meshes": b.meshes,
        "materials": materials,
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": b.embedded_buffers(),
    }
    return json.dumps(gltf, indent=1, sort_keys=False) + "\n"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(out, "grazing-plane.gltf")
    with open(path, "w") as f:
        f.write(build_gltf())
    print("wrote", path)


if __name__ == "__main__":
    main()
