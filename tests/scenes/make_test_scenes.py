#!/usr/bin/env python3
"""Writes the renderer's test scenes (standard library only, deterministic output):

  furnace_spheres.gltf  three white spheres, no lights: a diffuse dielectric (roughness 1)
                        and GGX metal at roughness 0.1 and 0.5, for a white furnace
  double_sided.gltf     five quads in a row under an orthographic camera, for glTF's
                        doubleSided rule (like Khronos' TextureSettingsTest and NegativeScaleTest):
                        green and blue ones must show, red ones (single-sided, seen from
                        behind) must not; two are mirrored by a negative scale, whose winding
                        glTF reverses
  material_layers.gltf  nine spheres under a sun, in front of a grey wall (lit by
                        scenes/sky.hdr from the command line): top row KHR_materials_ior and
                        _specular on a red plastic (plain, ior 1.33, ior 2.4, specular 0, a
                        yellow specularColor above 1), bottom row KHR_materials_clearcoat
                        (rough red base bare, coated smooth, coated at roughness 0.4, half a
                        coat over rough blue metal)
  glass.gltf            five spheres in front of a grey wall crossed by red, green and blue
                        bars, under a sun and scenes/sky.hdr: KHR_materials_transmission as a thin
                        sheet (smooth, roughness 0.4), and with KHR_materials_volume (smooth
                        ior 1.5, absorbing green at attenuationDistance 0.3, half transmissive at
                        ior 1.33 with a rough base)
  sheen.gltf            four spheres under a sun and scenes/sky.hdr, KHR_materials_sheen: a dark
                        red base bare, with a white sheen of roughness 0.3 and of 0.8, and a blue
                        sheen over rough grey metal under a smooth coat
  iridescence.gltf      five spheres under a sun and scenes/sky.hdr, KHR_materials_iridescence: a
                        black dielectric under a 400 nm film of index 1.33 (a soap film) and under
                        300 nm of index 1.8, grey metal (roughness 0.1) under 450 nm of 1.5, rough
                        (0.4) gold under 300 nm of 1.5, and 500 nm of 1.8 at factor 0.5 over red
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


def material_layers():
    b = mds.Builder()

    def plastic(name, roughness=0.35, colour=(0.7, 0.08, 0.05), metallic=0.0, **extensions):
        m = {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": list(colour) + [1], "metallicFactor": metallic,
            "roughnessFactor": roughness}}
        if extensions:
            m["extensions"] = {"KHR_materials_" + k: v for k, v in extensions.items()}
        return m

    materials = [
        plastic("plain (ior 1.5)"),
        plastic("ior 1.33", ior={"ior": 1.33}),
        plastic("ior 2.4", ior={"ior": 2.4}),
        plastic("specular 0", specular={"specularFactor": 0.0}),
        plastic("yellow specular colour x 4", specular={"specularColorFactor": [4.0, 3.2, 0.0]}),
        plastic("rough, no coat", roughness=0.8),
        plastic("rough, smooth coat", roughness=0.8, clearcoat={"clearcoatFactor": 1.0}),
        plastic("rough, coat 0.4", roughness=0.8, clearcoat={
            "clearcoatFactor": 1.0, "clearcoatRoughnessFactor": 0.4}),
        plastic("blue metal, half coat", roughness=0.6, colour=(0.2, 0.3, 0.9), metallic=1.0,
                clearcoat={"clearcoatFactor": 0.5, "clearcoatRoughnessFactor": 0.05}),
        {"name": "grey wall", "pbrMetallicRoughness": {
            "baseColorFactor": [0.25, 0.25, 0.25, 1], "metallicFactor": 0.0}},
    ]
    first = b.mesh("sphere 0", mds.uv_sphere(0.4, 48, 24), 0)
    for i in range(1, 9):
        prim = dict(b.meshes[first]["primitives"][0], material=i)
        b.meshes.append({"name": "sphere %d" % i, "primitives": [prim]})
    wall = b.mesh("wall", mds.ground_plane(-3.5, 3.5, -2.0, 2.0, 1), 9)
    nodes = []
    for i in range(9):
        row, col = (0, i) if i < 5 else (1, i - 5)
        x = (col - 2.0) * 0.9 if row == 0 else (col - 1.5) * 0.9
        nodes.append({"name": materials[i]["name"], "mesh": i,
                      "translation": [round(x, 6), 0.45 - 0.9 * row, 0]})
    # The ground plane faces +Y: turned to face the camera (+Z), behind the spheres.
    nodes.append({"name": "wall", "mesh": wall, "translation": [0, 0, -0.6],
                  "rotation": mds.rounded(mds.quaternion_about((1, 0, 0), math.pi / 2))})
    nodes.append({"name": "camera", "camera": 0, "translation": [0, 0, 5.0]})
    sun = [0.4, 0.6, 1.0]
    norm = math.sqrt(sum(c * c for c in sun))
    nodes.append({"name": "sun", "rotation": mds.rounded(mds.quaternion_from_minus_z_to(
        [-c / norm for c in sun])), "extensions": {"KHR_lights_punctual": {"light": 0}}})
    text = json.loads(document(b, nodes, materials, {"type": "perspective", "perspective": {
        "yfov": round(math.radians(30.0), 6), "aspectRatio": 2.0, "znear": 0.1}}))
    del text["extras"]  # lit by --env scenes/sky.hdr and the sun
    text["extensionsUsed"] = ["KHR_lights_punctual", "KHR_materials_clearcoat",
                              "KHR_materials_ior", "KHR_materials_specular"]
    text["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"name": "sun", "type": "directional", "color": [1.0, 0.95, 0.9], "intensity": 2.0}]}}
    return json.dumps(text, indent=1) + "\n"


def glass():
    b = mds.Builder()

    def glass_material(name, roughness=0.0, transmission=1.0, volume=None, ior=None,
                       colour=(1, 1, 1)):
        m = {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": list(colour) + [1], "metallicFactor": 0.0,
            "roughnessFactor": roughness},
            "extensions": {"KHR_materials_transmission": {"transmissionFactor": transmission}}}
        if volume:
            m["extensions"]["KHR_materials_volume"] = volume
        if ior:
            m["extensions"]["KHR_materials_ior"] = {"ior": ior}
        return m

    def matte(name, colour):
        return {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": list(colour) + [1], "metallicFactor": 0.0}}

    materials = [
        glass_material("thin, smooth"),
        glass_material("thin, roughness 0.4", roughness=0.4),
        glass_material("volume, smooth", volume={"thicknessFactor": 0.8}),
        glass_material("volume, absorbing green", volume={
            "thicknessFactor": 0.8, "attenuationDistance": 0.3,
            "attenuationColor": [0.2, 0.8, 0.3]}),
        glass_material("half transmissive, ior 1.33, rough", roughness=0.3, transmission=0.5,
                       ior=1.33, colour=(0.9, 0.8, 0.6), volume={"thicknessFactor": 0.8}),
        matte("grey wall", (0.25, 0.25, 0.25)),
        matte("red bar", (0.8, 0.05, 0.05)),
        matte("green bar", (0.05, 0.7, 0.1)),
        matte("blue bar", (0.05, 0.1, 0.8)),
    ]
    first = b.mesh("sphere 0", mds.uv_sphere(0.38, 48, 24), 0)
    for i in range(1, 5):
        prim = dict(b.meshes[first]["primitives"][0], material=i)
        b.meshes.append({"name": "sphere %d" % i, "primitives": [prim]})
    wall = b.mesh("wall", mds.ground_plane(-3.5, 3.5, -2.0, 2.0, 1), 5)
    bar = b.mesh("bar", mds.ground_plane(-3.5, 3.5, -0.08, 0.08, 1), 6)
    for i in (7, 8):
        prim = dict(b.meshes[bar]["primitives"][0], material=i)
        b.meshes.append({"name": "bar %d" % i, "primitives": [prim]})
    nodes = []
    for i in range(5):
        nodes.append({"name": materials[i]["name"], "mesh": i,
                      "translation": [round((i - 2.0) * 0.85, 6), 0, 0]})
    upright = mds.rounded(mds.quaternion_about((1, 0, 0), math.pi / 2))
    nodes.append({"name": "wall", "mesh": wall, "translation": [0, 0, -0.8], "rotation": upright})
    for k, y in enumerate((0.25, 0.0, -0.25)):
        nodes.append({"name": materials[6 + k]["name"], "mesh": bar + k,
                      "translation": [0, y, -0.79], "rotation": upright})
    nodes.append({"name": "camera", "camera": 0, "translation": [0, 0, 5.0]})
    sun = [0.4, 0.6, 1.0]
    norm = math.sqrt(sum(c * c for c in sun))
    nodes.append({"name": "sun", "rotation": mds.rounded(mds.quaternion_from_minus_z_to(
        [-c / norm for c in sun])), "extensions": {"KHR_lights_punctual": {"light": 0}}})
    text = json.loads(document(b, nodes, materials, {"type": "perspective", "perspective": {
        "yfov": round(math.radians(22.0), 6), "aspectRatio": 2.5, "znear": 0.1}}))
    del text["extras"]  # lit by --env scenes/sky.hdr and the sun
    text["extensionsUsed"] = ["KHR_lights_punctual", "KHR_materials_ior",
                              "KHR_materials_transmission", "KHR_materials_volume"]
    text["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"name": "sun", "type": "directional", "color": [1.0, 0.95, 0.9], "intensity": 2.0}]}}
    return json.dumps(text, indent=1) + "\n"


def sheen():
    b = mds.Builder()

    def velvet(name, colour, sheen=None, metallic=0.0, roughness=0.7, coat=False):
        m = {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": list(colour) + [1], "metallicFactor": metallic,
            "roughnessFactor": roughness}}
        extensions = {}
        if sheen:
            extensions["KHR_materials_sheen"] = {"sheenColorFactor": sheen[0],
                                                 "sheenRoughnessFactor": sheen[1]}
        if coat:
            extensions["KHR_materials_clearcoat"] = {"clearcoatFactor": 1.0}
        if extensions:
            m["extensions"] = extensions
        return m

    red = (0.35, 0.02, 0.03)
    materials = [
        velvet("dark red, no sheen", red),
        velvet("white sheen, roughness 0.3", red, ([1, 1, 1], 0.3)),
        velvet("white sheen, roughness 0.8", red, ([1, 1, 1], 0.8)),
        velvet("blue sheen over grey metal, coated", (0.5, 0.5, 0.5), ([0.2, 0.4, 1.0], 0.5),
               metallic=1.0, roughness=0.6, coat=True),
        {"name": "grey wall", "pbrMetallicRoughness": {
            "baseColorFactor": [0.25, 0.25, 0.25, 1], "metallicFactor": 0.0}},
    ]
    first = b.mesh("sphere 0", mds.uv_sphere(0.4, 48, 24), 0)
    for i in range(1, 4):
        prim = dict(b.meshes[first]["primitives"][0], material=i)
        b.meshes.append({"name": "sphere %d" % i, "primitives": [prim]})
    wall = b.mesh("wall", mds.ground_plane(-3.5, 3.5, -2.0, 2.0, 1), 4)
    nodes = [{"name": materials[i]["name"], "mesh": i,
              "translation": [round((i - 1.5) * 0.9, 6), 0, 0]} for i in range(4)]
    nodes.append({"name": "wall", "mesh": wall, "translation": [0, 0, -0.6],
                  "rotation": mds.rounded(mds.quaternion_about((1, 0, 0), math.pi / 2))})
    nodes.append({"name": "camera", "camera": 0, "translation": [0, 0, 5.0]})
    sun = [-0.3, 0.5, -0.6]  # from behind and above: the sheen shows at grazing angles
    norm = math.sqrt(sum(c * c for c in sun))
    nodes.append({"name": "sun", "rotation": mds.rounded(mds.quaternion_from_minus_z_to(
        [-c / norm for c in sun])), "extensions": {"KHR_lights_punctual": {"light": 0}}})
    text = json.loads(document(b, nodes, materials, {"type": "perspective", "perspective": {
        "yfov": round(math.radians(22.0), 6), "aspectRatio": 2.5, "znear": 0.1}}))
    del text["extras"]  # lit by --env scenes/sky.hdr and the sun
    text["extensionsUsed"] = ["KHR_lights_punctual", "KHR_materials_clearcoat",
                              "KHR_materials_sheen"]
    text["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"name": "sun", "type": "directional", "color": [1.0, 0.95, 0.9], "intensity": 3.0}]}}
    return json.dumps(text, indent=1) + "\n"


def iridescence():
    b = mds.Builder()

    def film(name, colour, ior, thickness, metallic=0.0, roughness=0.05, factor=1.0):
        return {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": list(colour) + [1], "metallicFactor": metallic,
            "roughnessFactor": roughness},
            "extensions": {"KHR_materials_iridescence": {
                "iridescenceFactor": factor, "iridescenceIor": ior,
                "iridescenceThicknessMaximum": thickness}}}

    materials = [
        film("soap film over black", (0.0, 0.0, 0.0), 1.33, 400.0),
        film("ior 1.8 film over black", (0.0, 0.0, 0.0), 1.8, 300.0),
        film("film over grey metal", (0.5, 0.5, 0.5), 1.5, 450.0, metallic=1.0, roughness=0.1),
        film("film over rough gold", (1.0, 0.75, 0.35), 1.5, 300.0, metallic=1.0,
             roughness=0.4),
        film("half an ior 1.8 film over red", (0.5, 0.04, 0.03), 1.8, 500.0, factor=0.5,
             roughness=0.15),
        {"name": "grey wall", "pbrMetallicRoughness": {
            "baseColorFactor": [0.25, 0.25, 0.25, 1], "metallicFactor": 0.0}},
    ]
    first = b.mesh("sphere 0", mds.uv_sphere(0.4, 48, 24), 0)
    for i in range(1, 5):
        prim = dict(b.meshes[first]["primitives"][0], material=i)
        b.meshes.append({"name": "sphere %d" % i, "primitives": [prim]})
    wall = b.mesh("wall", mds.ground_plane(-4.0, 4.0, -2.0, 2.0, 1), 5)
    nodes = [{"name": materials[i]["name"], "mesh": i,
              "translation": [round((i - 2) * 0.9, 6), 0, 0]} for i in range(5)]
    nodes.append({"name": "wall", "mesh": wall, "translation": [0, 0, -0.6],
                  "rotation": mds.rounded(mds.quaternion_about((1, 0, 0), math.pi / 2))})
    nodes.append({"name": "camera", "camera": 0, "translation": [0, 0, 5.0]})
    sun = [0.4, 0.6, 0.7]  # in front, so each sphere shows a highlight and its film's colours
    norm = math.sqrt(sum(c * c for c in sun))
    nodes.append({"name": "sun", "rotation": mds.rounded(mds.quaternion_from_minus_z_to(
        [-c / norm for c in sun])), "extensions": {"KHR_lights_punctual": {"light": 0}}})
    text = json.loads(document(b, nodes, materials, {"type": "perspective", "perspective": {
        "yfov": round(math.radians(20.0), 6), "aspectRatio": 2.5, "znear": 0.1}}))
    del text["extras"]  # lit by --env scenes/sky.hdr and the sun
    text["extensionsUsed"] = ["KHR_lights_punctual", "KHR_materials_iridescence"]
    text["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"name": "sun", "type": "directional", "color": [1.0, 0.95, 0.9], "intensity": 3.0}]}}
    return json.dumps(text, indent=1) + "\n"


def white_hdr(width=16, height=8):
    out = bytearray(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n")
    out += ("-Y %d +X %d\n" % (height, width)).encode("ascii")
    out += mds.rgbe((1.0, 1.0, 1.0)) * (width * height)
    return bytes(out)


def main():
    mds.write_text(HERE, "furnace_spheres.gltf", furnace_spheres())
    mds.write_text(HERE, "double_sided.gltf", double_sided())
    mds.write_text(HERE, "material_layers.gltf", material_layers())
    mds.write_text(HERE, "glass.gltf", glass())
    mds.write_text(HERE, "sheen.gltf", sheen())
    mds.write_text(HERE, "iridescence.gltf", iridescence())
    with open(os.path.join(HERE, "white.hdr"), "wb") as f:
        f.write(white_hdr())


if __name__ == "__main__":
    main()
