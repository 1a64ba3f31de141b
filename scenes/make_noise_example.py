#!/usr/bin/env python3
"""Writes scenes/noise-example.gltf: a small scene using the GABORTRACE_gabor_noise extension.

Three objects on a ground quad, each showing one way of putting Gabor noise on a material
(docs/gltf-extension.md):
  - the ground: anisotropic noise between two colours on baseColorTexture, whose ordinary
    texture (a 1x1 image of the noise's mean colour) is what other viewers show;
  - a box: band-limited noise through a colour ramp on baseColorTexture, and isotropic noise
    through a scalar range on metallicRoughnessTexture (a grey texel scales roughness and
    metallic alike; the material's metallicFactor is 0);
  - a gold sphere: isotropic noise on metallicRoughnessTexture with no fallback texture at
    all (named in the material's own extensions object), its two colours holding roughness
    in G and metallic 1 in B, as an image's texels would.
Lit by a sun (KHR_lights_punctual) and the default sky (scenes/sky.hdr). The geometry helpers
come from make_default_scene.py beside this script.

Standard library only; the output is deterministic (same bytes on every run).
Usage: python3 scenes/make_noise_example.py [output folder, default: this script's folder]
"""

import base64
import json
import math
import os
import struct
import sys
import zlib

sys.dont_write_bytecode = True  # no __pycache__ left in scenes/ by the import below
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_default_scene import (Builder, box, ground_plane, quaternion_about,  # noqa: E402
                                output_folder, quaternion_from_minus_z_to, rounded,
                                uv_sphere, write_text)

EXTENSION = "GABORTRACE_gabor_noise"


def linear_to_srgb(v):
    v = min(1.0, max(0.0, v))
    return 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1.0 / 2.4) - 0.055


def png_1x1(linear_rgb, srgb=True):
    """A 1x1 RGB PNG of linear values, sRGB-encoded (as glTF colour textures are) or not (as
    metallicRoughness textures are)."""
    encode = linear_to_srgb if srgb else (lambda v: min(1.0, max(0.0, v)))
    pixel = bytes(round(255.0 * encode(c)) for c in linear_rgb)

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", 1, 1, 8, 2, 0, 0, 0)  # 1x1, 8 bits, RGB
    raw = b"\x00" + pixel  # filter type 0, then the row
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def data_uri(png):
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


GROUND_COLORS = [[0.06, 0.05, 0.045], [0.62, 0.55, 0.42]]
BOX_RAMP = [[0.0, [0.02, 0.05, 0.20]], [0.45, [0.10, 0.45, 0.50]],
            [0.7, [0.75, 0.70, 0.30]], [1.0, [0.95, 0.92, 0.85]]]

NOISES = [
    {"name": "ground stripes", "type": "anisotropic", "a": 0.05, "F0": 0.0625, "w0": 0.6,
     "impulses": 32, "seed": 7, "uvScale": 32.0,
     "output": {"colors": GROUND_COLORS}},
    {"name": "box pattern", "type": "bandlimited", "a": 0.08, "F0Range": [0.05, 0.12],
     "w0Range": [0.0, 1.2], "impulses": 32, "seed": 11, "uvScale": 160.0,
     "uvTransform": [1.0, 0.0, 0.0, 1.0, 0.25, 0.5],
     "output": {"ramp": BOX_RAMP}},
    {"name": "box roughness", "type": "isotropic", "a": 0.1, "F0": 0.1, "impulses": 16,
     "seed": 3, "uvScale": 120.0, "output": {"range": [0.2, 0.8]}},
    {"name": "sphere roughness", "type": "isotropic", "a": 0.06, "F0": 0.08, "impulses": 32,
     "seed": 5, "uvScale": [240.0, 120.0],
     "output": {"colors": [[0.0, 0.12, 1.0], [0.0, 0.7, 1.0]]}},
]


def ramp_at(stops, t):
    for (t0, c0), (t1, c1) in zip(stops, stops[1:]):
        if t0 <= t <= t1:
            u = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
            return [a + (b - a) * u for a, b in zip(c0, c1)]
    return stops[-1][1]


def build_gltf():
    b = Builder()
    materials = [
        {"name": "noisy ground", "pbrMetallicRoughness": {
            "baseColorTexture": {"index": 0, "extensions": {EXTENSION: {"noise": 0}}},
            "metallicFactor": 0.0, "roughnessFactor": 0.8}},
        {"name": "noisy box", "pbrMetallicRoughness": {
            "baseColorTexture": {"index": 1, "extensions": {EXTENSION: {"noise": 1}}},
            "metallicRoughnessTexture": {"index": 2, "extensions": {EXTENSION: {"noise": 2}}},
            "metallicFactor": 0.0, "roughnessFactor": 1.0}},
        {"name": "gold with noisy roughness", "pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 0.766, 0.336, 1.0], "metallicFactor": 1.0,
            "roughnessFactor": 1.0},
         "extensions": {EXTENSION: {"metallicRoughnessTexture": {"noise": 3}}}},
    ]
    ground = b.mesh("ground", ground_plane(-4.0, 4.0, -9.0, 1.0, 1), 0)
    cube = b.mesh("box", box(0.4), 1)
    sphere = b.mesh("sphere", uv_sphere(0.45, 48, 24), 2)

    # The fallback textures: each noise's mean texel (t = 0.5), as 1x1 images.
    mean_ground = [(a + c) / 2.0 for a, c in zip(*GROUND_COLORS)]
    mean_box = ramp_at(BOX_RAMP, 0.5)
    mean_rough = [0.5] * 3
    images = [{"name": "ground mean", "uri": data_uri(png_1x1(mean_ground))},
              {"name": "box mean", "uri": data_uri(png_1x1(mean_box))},
              {"name": "box roughness mean", "uri": data_uri(png_1x1(mean_rough, srgb=False))}]

    sun_toward = (-0.5, 0.7, 0.5)
    sun = [c / math.sqrt(sum(x * x for x in sun_toward)) for c in sun_toward]
    nodes = [
        {"name": "ground", "mesh": ground},
        {"name": "box", "mesh": cube, "translation": [0.75, 0.4, -2.6],
         "rotation": rounded(quaternion_about((0.0, 1.0, 0.0), math.radians(25.0)))},
        {"name": "sphere", "mesh": sphere, "translation": [-0.6, 0.45, -2.2]},
        {"name": "camera", "camera": 0, "translation": [0.0, 0.9, 1.0],
         "rotation": rounded(quaternion_about((1.0, 0.0, 0.0), math.radians(-14.0)))},
        {"name": "sun", "rotation": rounded(quaternion_from_minus_z_to([-c for c in sun])),
         "extensions": {"KHR_lights_punctual": {"light": 0}}},
    ]
    gltf = {
        "asset": {"version": "2.0", "generator": "gabortrace scenes/make_noise_example.py",
                  "copyright": "gabortrace project; CC0"},
        "extensionsUsed": ["KHR_lights_punctual", EXTENSION],
        "extensions": {
            "KHR_lights_punctual": {"lights": [
                {"name": "sun", "type": "directional", "color": [1.0, 0.96, 0.9],
                 "intensity": 4.0}]},
            EXTENSION: {"noises": NOISES},
        },
        "extras": {"gabortrace": {"environment": "sky.hdr"}},
        "scene": 0,
        "scenes": [{"name": "noise example", "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "cameras": [{"name": "main", "type": "perspective", "perspective": {
            "yfov": round(math.radians(45.0), 6), "aspectRatio": round(4.0 / 3.0, 6),
            "znear": 0.05}}],
        "meshes": b.meshes,
        "materials": materials,
        "textures": [{"source": 0}, {"source": 1}, {"source": 2}],
        "images": images,
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": b.embedded_buffers(),
    }
    return json.dumps(gltf, indent=1) + "\n"


def main():
    write_text(output_folder(), "noise-example.gltf", build_gltf())


if __name__ == "__main__":
    main()
