#!/usr/bin/env python3
"""Writes the renderer's test scenes (standard library only, deterministic output):

  furnace_spheres.gltf  three white spheres, no lights: a diffuse dielectric (roughness 1)
                        and GGX metal at roughness 0.1 and 0.5, for a white furnace
  double_sided.gltf     five quads in a row under an orthographic camera, for glTF's
                        doubleSided rule (like Khronos' TextureSettingsTest and NegativeScaleTest):
                        green and blue ones must show, red ones (single-sided, seen from
                        behind) must not; two are mirrored by a negative scale, whose winding
                        glTF reverses
  white.hdr             a uniform lat-long environment of radiance 1

The geometry helpers come from scenes/make_default_scene.py.
Usage: python3 tests/scenes/make_test_scenes.py
"""

import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scenes"))
import make_default_scene as mds  # noqa: E402


def document(b, nodes, materials, camera):
    """The glTF text of a test scene: every node a root, one camera, lit by white.hdr."""
    gltf = {
        "asset": {"version": "2.0", "generator": "gabortrace tests/scenes/make_test_scenes.py",
                  "copyright": "gabortrace project; CC0"},
        "extras": {"gabortrace": {"environment": "white.hdr"}},
        "scene": 0,
        "scenes": [{"nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "cameras": [camera],
        "meshes": b.meshes,
        "materials": materials,
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": b.embedded_buffers(),
    }
    return json.dumps(gltf, indent=1) + "\n"


def furnace_spheres():
    b = mds.Builder()
    materials = [
        {"name": "white diffuse", "pbrMetallicRoughness": {
            "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0, "roughnessFactor": 1.0}},
        {"name": "white metal r0.1", "pbrMetallicRoughness": {
            "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 1.0, "roughnessFactor": 0.1}},
        {"name": "white metal r0.5", "pbrMetallicRoughness": {
            "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 1.0, "roughnessFactor": 0.5}},
    ]
    # One set of accessors, three meshes that differ only in their material.
    first = b.mesh("sphere 0", mds.uv_sphere(0.45, 64, 32), 0)
    for i in (1, 2):
        prim = dict(b.meshes[first]["primitives"][0], material=i)
        b.meshes.append({"name": "sphere %d" % i, "primitives": [prim]})
    meshes = [0, 1, 2]
    nodes = [{"name": "sphere %d" % i, "mesh": meshes[i], "translation": [1.0 * (i - 1), 0, 0]}
             for i in range(3)]
    nodes.append({"name": "camera", "camera": 0, "translation": [0, 0, 4.0]})
    return document(b, nodes, materials, {"type": "perspective", "perspective": {
        "yfov": round(math.radians(25.0), 6), "aspectRatio": round(4.0 / 3.0, 6), "znear": 0.1}})


def double_sided():
    b = mds.Builder()
    colours = {"green": [0, 1, 0, 1], "red": [1, 0, 0, 1], "blue": [0, 0, 1, 1]}
    materials = [
        {"name": "green single-sided", "pbrMetallicRoughness": {
            "baseColorFactor": colours["green"], "metallicFactor": 0.0}},
        {"name": "red single-sided", "pbrMetallicRoughness": {
            "baseColorFactor": colours["red"], "metallicFactor": 0.0}},
        {"name": "blue double-sided", "doubleSided": True, "pbrMetallicRoughness": {
            "baseColorFactor": colours["blue"], "metallicFactor": 0.0}},
    ]
    # One quad facing +Y (counter-clockwise seen from +Y), one mesh per material.
    quad = mds.ground_plane(-0.8, 0.8, -0.8, 0.8, 1)
    for m in range(3):
        b.mesh(materials[m]["name"], quad, m)
    towards = mds.rounded(mds.quaternion_about((1, 0, 0), math.pi / 2))   # +Y -> +Z (camera)
    away = mds.rounded(mds.quaternion_about((1, 0, 0), -math.pi / 2))     # +Y -> -Z
    flip = [1, -1, 1]  # mirrors the quad: its front (glTF: now clockwise) becomes -Y
    quads = [
        ("front, single-sided: shows", 0, towards, None),
        ("back, single-sided: culled", 1, away, None),
        ("back, double-sided: shows", 2, away, None),
        ("mirrored, front towards the camera: shows", 0, away, flip),
        ("mirrored, back towards the camera: culled", 1, towards, flip),
    ]
    nodes = []
    for i, (name, mesh, rotation, scale) in enumerate(quads):
        node = {"name": name, "mesh": mesh, "translation": [2.0 * i - 4.0, 0, 0],
                "rotation": rotation}
        if scale:
            node["scale"] = scale
        nodes.append(node)
    nodes.append({"name": "camera", "camera": 0, "translation": [0, 0, 5.0]})
    return document(b, nodes, materials, {"type": "orthographic", "orthographic": {
        "xmag": 5.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0}})


def white_hdr(width=16, height=8):
    out = bytearray(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n")
    out += ("-Y %d +X %d\n" % (height, width)).encode("ascii")
    out += mds.rgbe((1.0, 1.0, 1.0)) * (width * height)
    return bytes(out)


def main():
    mds.write_text(HERE, "furnace_spheres.gltf", furnace_spheres())
    mds.write_text(HERE, "double_sided.gltf", double_sided())
    with open(os.path.join(HERE, "white.hdr"), "wb") as f:
        f.write(white_hdr())


if __name__ == "__main__":
    main()
