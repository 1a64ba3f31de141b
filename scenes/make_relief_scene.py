#!/usr/bin/env python3
"""Writes scenes/relief.gltf: Gabor noise as relief (issue 17, docs/relief.md).

A large glossy ground whose normal is bumped by isotropic Gabor noise in uv space (uv in
metres, 320 noise units per metre: bumps 5 cm across, so that a pixel covers many of them
beyond about 10 m and the unfiltered bumps sparkle there), receding to the horizon under a low
sun ahead of the camera and the default sky; and a metal sphere with anisotropic "brushed" bumps in surface space
(oriented by the constant direction +Y, so the fine ridges run along its meridians; at the
poles, where the field is parallel to the normal, the relief fades to flat). Both reference
their noise from the material's own extension object with a "scale" (glTF's
normalTexture.scale), so no fallback image is needed and other viewers see the smooth surfaces.

Standard library only; the output is deterministic (same bytes on every run).
Usage: python3 scenes/make_relief_scene.py [output folder, default: this script's folder]
"""

import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ left in scenes/ by the import below
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_default_scene import Builder, ground_plane  # noqa: E402
from make_default_scene import (output_folder, quaternion_about,  # noqa: E402
                                quaternion_from_minus_z_to, rounded, uv_sphere, write_text)

EXTENSION = "GABORTRACE_gabor_noise"
# The sun low ahead of the camera (16 degrees up, a little to the left), so that its glint on the
# glossy ground runs from the sphere's foot to the horizon: where unfiltered bumps sparkle. (The
# default sky's glow stays where scenes/make_default_scene.py puts it, behind the camera.)
SUN_TOWARD = (-0.25, 0.28, -0.93)

# Ground: F0 = 0.0625 cycles per noise unit at 320 noise units per metre, a 5 cm period;
# height 0.4 noise units per sigma, so the slopes' RMS is about 2 pi F0 0.4 = 0.16.
GROUND_RELIEF = {
    "name": "ground bumps", "type": "isotropic", "a": 0.05, "F0": 0.0625, "impulses": 32,
    "seed": 4, "uvScale": 320.0, "output": {"height": 0.4}}
# Sphere: anisotropic, F across the meridians (w0 = 90 degrees from the field's direction):
# ridges along the meridians, 5 cm apart (F0 = 0.1 at 200 noise units per metre) and long
# (a = 0.01: kernels half a metre in radius along the ridges), height 0.25 per sigma (slopes'
# RMS about 2 pi F0 0.25 = 0.16).
SPHERE_RELIEF = {
    "name": "brushed metal", "type": "anisotropic", "a": 0.01, "F0": 0.1, "w0": 1.5707963,
    "impulses": 32, "seed": 6, "space": "surface", "coordinates": "object", "scale": 200.0,
    "direction": [0.0, 1.0, 0.0], "output": {"height": 0.25}}


def build_gltf():
    b = Builder()
    materials = [
        {"name": "glossy ground", "pbrMetallicRoughness": {
            "baseColorFactor": [0.05, 0.055, 0.06, 1.0], "metallicFactor": 0.0,
            "roughnessFactor": 0.12},
         "extensions": {EXTENSION: {"normalTexture": {"noise": 0, "scale": 1.0}}}},
        {"name": "brushed steel", "pbrMetallicRoughness": {
            "baseColorFactor": [0.92, 0.9, 0.87, 1.0], "metallicFactor": 1.0,
            "roughnessFactor": 0.08},
         "extensions": {EXTENSION: {"normalTexture": {"noise": 1, "scale": 1.0}}}},
    ]
    ground = b.mesh("ground", ground_plane(-300.0, 300.0, -600.0, 20.0, 8), 0)
    sphere = b.mesh("sphere", uv_sphere(0.6, 96, 48), 1)
    sun = [c / math.sqrt(sum(x * x for x in SUN_TOWARD)) for c in SUN_TOWARD]
    nodes = [
        {"name": "ground", "mesh": ground},
        {"name": "sphere", "mesh": sphere, "translation": [0.9, 0.6, -4.0]},
        {"name": "camera", "camera": 0, "translation": [0.0, 1.1, 0.0],
         "rotation": rounded(quaternion_about((1.0, 0.0, 0.0), math.radians(-7.0)))},
        {"name": "sun", "rotation": rounded(quaternion_from_minus_z_to([-c for c in sun])),
         "extensions": {"KHR_lights_punctual": {"light": 0}}},
    ]
    gltf = {
        "asset": {"version": "2.0", "generator": "gabortrace scenes/make_relief_scene.py",
                  "copyright": "gabortrace project; CC0"},
        "extensionsUsed": ["KHR_lights_punctual", EXTENSION],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"name": "sun", "type": "directional", "color": [1.0, 0.95, 0.88],
             "intensity": 5.0}]},
            EXTENSION: {"noises": [GROUND_RELIEF, SPHERE_RELIEF]}},
        "extras": {"gabortrace": {"environment": "sky.hdr"}},
        "scene": 0,
        "scenes": [{"name": "relief", "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "cameras": [{"name": "grazing", "type": "perspective", "perspective": {
            "yfov": round(math.radians(40.0), 6), "aspectRatio": round(16.0 / 9.0, 6),
            "znear": 0.05}}],
        "meshes": b.meshes,
        "materials": materials,
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": b.embedded_buffers(),
    }
    return json.dumps(gltf, indent=1, sort_keys=False) + "\n"


def main():
    write_text(output_folder(), "relief.gltf", build_gltf())


if __name__ == "__main__":
    main()
