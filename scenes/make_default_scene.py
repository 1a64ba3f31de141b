#!/usr/bin/env python3
"""Writes gabortrace's default scene: scenes/default.gltf and its sky, scenes/sky.hdr.

A gold sphere, a red box and a blue torus on a ground plane that reaches 400 m toward the
horizon, seen by a low camera at a grazing angle (0.5 m high, 4 degrees of pitch), lit by a
sun (KHR_lights_punctual directional) and a sky (named in the file's
extras.gabortrace.environment, which gabortrace's renderer reads). The ground's TEXCOORD_0
is in metres, so a texture of fixed frequency shrinks toward the horizon: exactly where
texture filtering matters.

Two Gabor noises (the GABORTRACE_gabor_noise extension, docs/gltf-extension.md) show it:
  - the ground's base colour is anisotropic noise, stripes 0.125 m apart. Past about 6 m a
    pixel's footprint along the view spans more than half a stripe, so without filtering
    (--texture-filter none) the far ground aliases into broken bands and grain at one
    sample per pixel; filtered it fades smoothly to the noise's mean grey;
  - the torus is a blue metal whose roughness is isotropic noise on metallicRoughnessTexture,
    so its reflections break into glossy and rough patches. The noise's "colors" output
    keeps B (metallic) at 1 and sweeps G (roughness) from 0.05 to 0.6; a "range" output
    would scale metallic along with roughness (docs/gltf-extension.md), which on a
    dielectric shows almost nothing and on a metal mixes in diffuse patches. The torus's uv
    wraps with seams where u and v restart; the node turns them away from the camera (u's
    to the far side, v's to the bottom).
Both are named on the material's own extension object, not on a textureInfo with a fallback
image: other viewers see the factors alone (a plain grey ground, a rough blue metal torus).

Standard library only; the output is deterministic (same bytes on every run).
Usage: python3 scenes/make_default_scene.py [output folder, default: this script's folder]
"""

import base64
import json
import math
import os
import struct
import sys

# ---------------------------------------------------------------------------------------
# Geometry


def ground_plane(x0, x1, z0, z1, n):
    """An n x n grid of quads in y = 0 facing +Y; uv = (x, z) in metres."""
    pos, nrm, uv, idx = [], [], [], []
    for j in range(n + 1):
        z = z0 + (z1 - z0) * j / n
        for i in range(n + 1):
            x = x0 + (x1 - x0) * i / n
            pos.append((x, 0.0, z))
            nrm.append((0.0, 1.0, 0.0))
            uv.append((x, z))
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 1, a + n + 2
            # Counter-clockwise seen from +Y.
            idx += [a, c, b, b, c, d]
    return pos, nrm, uv, idx


def uv_sphere(radius, segments, rings):
    pos, nrm, uv, idx = [], [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2.0 * math.pi * s / segments
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            pos.append(tuple(radius * c for c in n))
            nrm.append(n)
            uv.append((s / segments, r / rings))
    row = segments + 1
    for r in range(rings):
        for s in range(segments):
            a = r * row + s
            b, c, d = a + 1, a + row, a + row + 1
            if r > 0:
                idx += [a, c, b]
            if r < rings - 1:
                idx += [b, c, d]
    return pos, nrm, uv, idx


def box(half):
    """A cube with flat faces (24 vertices) and per-face uv."""
    pos, nrm, uv, idx = [], [], [], []
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]
    for n, t, b in faces:
        base = len(pos)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            pos.append(tuple(half * (n[k] + su * t[k] + sv * b[k]) for k in range(3)))
            nrm.append(tuple(float(c) for c in n))
            uv.append(((su + 1) / 2, (1 - sv) / 2))
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, uv, idx


def torus(major, minor, segments, sides):
    """A torus around the Y axis; u runs around the ring from +X, v around the tube from its
    bottom (so the v seam touches the ground)."""
    pos, nrm, uv, idx = [], [], [], []
    for i in range(segments + 1):
        u = 2.0 * math.pi * i / segments
        cu, su = math.cos(u), math.sin(u)
        for j in range(sides + 1):
            v = 2.0 * math.pi * j / sides - 0.5 * math.pi
            cv, sv = math.cos(v), math.sin(v)
            n = (cv * cu, sv, -cv * su)
            pos.append(((major + minor * cv) * cu, minor * sv, -(major + minor * cv) * su))
            nrm.append(n)
            uv.append((i / segments, j / sides))
    row = sides + 1
    for i in range(segments):
        for j in range(sides):
            a = i * row + j
            b, c, d = a + 1, a + row, a + row + 1
            idx += [a, c, b, b, c, d]
    return pos, nrm, uv, idx


# ---------------------------------------------------------------------------------------
# glTF assembly


class Builder:
    def __init__(self):
        self.blob = bytearray()
        self.views, self.accessors, self.meshes = [], [], []

    def _view(self, data, target):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data),
                           "target": target})
        self.blob += data
        return len(self.views) - 1

    def _floats(self, rows, kind, bounds=False):
        width = len(rows[0])
        data = b"".join(struct.pack("<%df" % width, *r) for r in rows)
        acc = {"bufferView": self._view(data, 34962), "componentType": 5126,
               "count": len(rows), "type": kind}
        if bounds:
            # min/max of the stored (float32) values, as the validator checks them.
            stored = [struct.unpack("<%df" % width, struct.pack("<%df" % width, *r)) for r in rows]
            acc["min"] = [min(r[k] for r in stored) for k in range(width)]
            acc["max"] = [max(r[k] for r in stored) for k in range(width)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def _indices(self, idx):
        big = max(idx) > 65535
        data = struct.pack("<%d%s" % (len(idx), "I" if big else "H"), *idx)
        self.accessors.append({"bufferView": self._view(data, 34963),
                               "componentType": 5125 if big else 5123,
                               "count": len(idx), "type": "SCALAR"})
        return len(self.accessors) - 1

    def mesh(self, name, geometry, material):
        pos, nrm, uv, idx = geometry
        nrm = [tuple(c / math.sqrt(sum(x * x for x in n)) for c in n) for n in nrm]
        prim = {"attributes": {"POSITION": self._floats(pos, "VEC3", bounds=True),
                               "NORMAL": self._floats(nrm, "VEC3"),
                               "TEXCOORD_0": self._floats(uv, "VEC2")},
                "indices": self._indices(idx), "material": material, "mode": 4}
        self.meshes.append({"name": name, "primitives": [prim]})
        return len(self.meshes) - 1

    def embedded_buffers(self):
        """The glTF "buffers" array: the one buffer, embedded as a base64 data URI."""
        return [{"byteLength": len(self.blob), "uri": "data:application/octet-stream;base64," +
                 base64.b64encode(bytes(self.blob)).decode("ascii")}]


def quaternion_about(axis, angle):
    s = math.sin(angle / 2.0)
    return [axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2.0)]


def quaternion_from_minus_z_to(d):
    """The rotation taking -Z (where lights and cameras point) to unit vector d."""
    a = (0.0, 0.0, -1.0)
    axis = (a[1] * d[2] - a[2] * d[1], a[2] * d[0] - a[0] * d[2], a[0] * d[1] - a[1] * d[0])
    length = math.sqrt(sum(c * c for c in axis))
    angle = math.acos(max(-1.0, min(1.0, sum(a[k] * d[k] for k in range(3)))))
    return quaternion_about(tuple(c / length for c in axis), angle)


def rounded(values, digits=6):
    return [round(v, digits) for v in values]


SUN_TOWARD = (-0.62, 0.55, 0.56)  # direction from the scene toward the sun (normalised below)

EXTENSION = "GABORTRACE_gabor_noise"
TORUS_MAJOR, TORUS_MINOR = 0.42, 0.16
TORUS_AT = (1.35, 0.16, -3.7)

# The ground: uv in metres, 128 noise units per metre, F0 = 0.0625 cycles per noise unit:
# 8 stripes per metre, their frequency 0.9 rad from the x axis toward +z (stripes slanting
# across the view), kernels 0.38 m in radius (a = 0.02) so each stripe runs on for several
# periods. At the default 960 x 540 a pixel spans more than half a period along the view
# beyond about 6 m. The base colour is the texel times baseColorFactor: 0.5 * [0.08, 1.0]
# spans 0.04 to 0.5, mean 0.27.
GROUND_NOISE = {
    "name": "ground stripes", "type": "anisotropic", "a": 0.02, "F0": 0.0625, "w0": 0.9,
    "impulses": 24, "seed": 5, "uvScale": 128.0,
    "output": {"colors": [[0.08, 0.08, 0.08], [1.0, 1.0, 1.0]]}}
# The torus: noise units about isotropic in metres on the tube (u spans the ring's
# circumference, v the tube's), 100 per metre; patches about 0.15 m across. The texel's G
# (roughness) runs 0.05 to 0.6, its B (metallic) stays 1.
TORUS_NOISE = {
    "name": "torus roughness", "type": "isotropic", "a": 0.08, "F0": 0.06, "impulses": 16,
    "seed": 9, "uvScale": [round(100.0 * 2.0 * math.pi * TORUS_MAJOR, 4),
                           round(100.0 * 2.0 * math.pi * TORUS_MINOR, 4)],
    "output": {"colors": [[0.0, 0.05, 1.0], [0.0, 0.6, 1.0]]}}


def build_gltf():
    b = Builder()
    materials = [
        {"name": "ground", "pbrMetallicRoughness": {
            "baseColorFactor": [0.5, 0.5, 0.5, 1.0], "metallicFactor": 0.0,
            "roughnessFactor": 0.85},
         "extensions": {EXTENSION: {"baseColorTexture": {"noise": 0}}}},
        {"name": "gold", "pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 0.766, 0.336, 1.0], "metallicFactor": 1.0,
            "roughnessFactor": 0.35}},
        {"name": "red plastic", "pbrMetallicRoughness": {
            "baseColorFactor": [0.7, 0.08, 0.06, 1.0], "metallicFactor": 0.0,
            "roughnessFactor": 0.45}},
        {"name": "blue metal", "pbrMetallicRoughness": {
            "baseColorFactor": [0.3, 0.45, 0.9, 1.0], "metallicFactor": 1.0,
            "roughnessFactor": 1.0},
         "extensions": {EXTENSION: {"metallicRoughnessTexture": {"noise": 1}}}},
    ]
    ground = b.mesh("ground", ground_plane(-200.0, 200.0, -400.0, 20.0, 16), 0)
    sphere = b.mesh("sphere", uv_sphere(0.5, 64, 32), 1)
    cube = b.mesh("box", box(0.4), 2)
    ring = b.mesh("torus", torus(TORUS_MAJOR, TORUS_MINOR, 64, 24), 3)

    sun = [c / math.sqrt(sum(x * x for x in SUN_TOWARD)) for c in SUN_TOWARD]
    pitch = math.radians(-4.0)
    nodes = [
        {"name": "ground", "mesh": ground},
        {"name": "sphere", "mesh": sphere, "translation": [-1.15, 0.5, -4.2]},
        {"name": "box", "mesh": cube, "translation": [0.3, 0.4, -5.3],
         "rotation": rounded(quaternion_about((0.0, 1.0, 0.0), math.radians(30.0)))},
        # Turned about Y so that its u seam (local +X) points away from the camera.
        {"name": "torus", "mesh": ring, "translation": list(TORUS_AT),
         "rotation": rounded(quaternion_about(
             (0.0, 1.0, 0.0), math.atan2(-TORUS_AT[2], TORUS_AT[0])))},
        {"name": "camera", "camera": 0, "translation": [0.0, 0.5, 0.0],
         "rotation": rounded(quaternion_about((1.0, 0.0, 0.0), pitch))},
        {"name": "sun", "rotation": rounded(quaternion_from_minus_z_to([-c for c in sun])),
         "extensions": {"KHR_lights_punctual": {"light": 0}}},
    ]
    gltf = {
        "asset": {"version": "2.0", "generator": "gabortrace scenes/make_default_scene.py",
                  "copyright": "gabortrace project; CC0"},
        "extensionsUsed": ["KHR_lights_punctual", EXTENSION],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"name": "sun", "type": "directional", "color": [1.0, 0.95, 0.88],
             "intensity": 5.0}]},
            EXTENSION: {"noises": [GROUND_NOISE, TORUS_NOISE]}},
        # gabortrace's renderer lights the scene with this lat-long sky unless --env says
        # otherwise (glTF has no environment of its own); other viewers ignore extras.
        "extras": {"gabortrace": {"environment": "sky.hdr"}},
        "scene": 0,
        "scenes": [{"name": "default", "nodes": list(range(len(nodes)))}],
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


# ---------------------------------------------------------------------------------------
# Sky: a lat-long Radiance HDR in gabortrace's mapping (environment.h): row 0 is +Y, the
# centre column looks along -Z, columns to its right turn toward +X.


def sky_radiance(d):
    sun = [c / math.sqrt(sum(x * x for x in SUN_TOWARD)) for c in SUN_TOWARD]
    up = d[1]
    horizon = (0.45, 0.56, 0.72)
    if up >= 0.0:
        t = math.sqrt(up)
        zenith = (0.07, 0.18, 0.52)
        c = [horizon[k] + (zenith[k] - horizon[k]) * t for k in range(3)]
        # A soft glow around the sun; the sun itself is the directional light.
        cos_sun = max(0.0, sum(d[k] * sun[k] for k in range(3)))
        glow = 0.3 * cos_sun ** 16
        c = [c[0] + glow * 1.0, c[1] + glow * 0.85, c[2] + glow * 0.6]
    else:
        # Below the horizon the 400 m ground hides the sky; keep it dark so that light
        # sampling does not waste shadow rays on it.
        g = math.exp(40.0 * up)
        ground = (0.03, 0.03, 0.03)
        c = [ground[k] + (horizon[k] - ground[k]) * g for k in range(3)]
    return c


def rgbe(c):
    m = max(c)
    if m < 1e-32:
        return bytes((0, 0, 0, 0))
    mantissa, exponent = math.frexp(m)
    scale = mantissa * 256.0 / m
    return bytes([min(255, int(c[0] * scale)), min(255, int(c[1] * scale)),
                  min(255, int(c[2] * scale)), exponent + 128])


def build_sky(width=256, height=128):
    out = bytearray(b"#?RADIANCE\n# gabortrace default sky (scenes/make_default_scene.py)\n"
                    b"FORMAT=32-bit_rle_rgbe\n\n")
    out += ("-Y %d +X %d\n" % (height, width)).encode("ascii")
    for y in range(height):
        theta = math.pi * (y + 0.5) / height
        for x in range(width):
            phi = 2.0 * math.pi * ((x + 0.5) / width - 0.5)
            d = (math.sin(theta) * math.sin(phi), math.cos(theta), -math.sin(theta) * math.cos(phi))
            out += rgbe(sky_radiance(d))
    return bytes(out)


def write_text(folder, name, text):
    """Writes a generated .gltf with fixed encoding and line ends (same bytes on every OS)."""
    with open(os.path.join(folder, name), "w", encoding="ascii", newline="\n") as f:
        f.write(text)


def output_folder():
    """The folder given on the command line, else the scenes/ folder of these scripts."""
    return sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))


def main():
    folder = output_folder()
    write_text(folder, "default.gltf", build_gltf())
    with open(os.path.join(folder, "sky.hdr"), "wb") as f:
        f.write(build_sky())


if __name__ == "__main__":
    main()
