#!/usr/bin/env python3
"""Writes scenes/surface-noise.gltf: UV-mapped against surface Gabor noise, after Figure 4 of
Lagae et al. 2009 (mapped left, surface right).

Two columns of the same three meshes, a sphere, a torus and a cube:
  - left: the meshes WITH TEXCOORD_0 and isotropic noise in uv space. The uv parameterisation
    shows: the sphere's pattern pinches at its pole and breaks along its u = 0 seam (turned
    toward the camera), the torus' pattern stretches around the ring, and every cube face
    carries the same uv square, so the pattern repeats and jumps at every edge;
  - right: the same meshes WITHOUT any TEXCOORD, with noise evaluated from the 3D point
    (docs/surface-noise.md): surface noise on the sphere and the torus (no pole, no seam),
    sliced solid noise on the cube, which is the one of the two that is continuous across
    creases (surface noise shows each face's own tangent-plane pattern there).
The two columns use the same noise density: noise units per metre on the surface, so the
patterns have the same scale where the uv map does not stretch. A UV-less ground with faint
world-space surface noise runs to the horizon, so filtering toward grazing angles shows (also
at the spheres' and the torus' silhouettes). Lit by a sun (KHR_lights_punctual) and the
default sky (scenes/sky.hdr).

Standard library only; the output is deterministic (same bytes on every run).
Usage: python3 scenes/make_surface_noise_scene.py [output folder, default: this script's folder]
"""

import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ left in scenes/ by the import below
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_default_scene import Builder as DefaultSceneBuilder  # noqa: E402
from make_default_scene import (box, output_folder, quaternion_about,  # noqa: E402
                                quaternion_from_minus_z_to, rounded, torus, uv_sphere,
                                write_text)

EXTENSION = "GABORTRACE_gabor_noise"

# Noise units per metre on every object, and the look shared by both columns.
DENSITY = 64.0
SPHERE_RADIUS = 0.42
TORUS_MAJOR, TORUS_MINOR = 0.34, 0.15
CUBE_HALF = 0.32
COLORS = [[0.04, 0.05, 0.12], [0.95, 0.72, 0.38]]
COMMON = {"type": "isotropic", "a": 0.035, "F0": 0.1, "impulses": 32, "seed": 3,
          "output": {"colors": COLORS}}


def noise(name, **fields):
    n = {"name": name}
    n.update(COMMON)
    n.update(fields)
    return n


NOISES = [
    # uv space: noise units per uv unit = DENSITY times the metres one uv unit spans.
    noise("sphere, uv", uvScale=[round(DENSITY * 2.0 * math.pi * SPHERE_RADIUS, 4),
                                 round(DENSITY * math.pi * SPHERE_RADIUS, 4)]),
    noise("torus, uv", uvScale=[round(DENSITY * 2.0 * math.pi * TORUS_MAJOR, 4),
                                round(DENSITY * 2.0 * math.pi * TORUS_MINOR, 4)]),
    noise("cube, uv", uvScale=round(DENSITY * 2.0 * CUBE_HALF, 4)),
    # The 3D spaces, in object coordinates (the pattern moves with the mesh).
    noise("sphere, surface", space="surface", coordinates="object", scale=DENSITY),
    noise("torus, surface", space="surface", coordinates="object", scale=DENSITY),
    noise("cube, sliced", space="sliced", coordinates="object", scale=DENSITY),
    # The ground: world coordinates, muted; fine enough (a cycle per 0.25 m) that toward the
# horizon many cycles fall in a pixel, where the unfiltered noise aliases.
    {"name": "ground", "type": "isotropic", "a": 0.05, "F0": 0.0625, "impulses": 16, "seed": 8,
     "space": "surface", "coordinates": "world", "scale": 40.0,
     "output": {"colors": [[0.12, 0.12, 0.11], [0.44, 0.43, 0.40]]}},
]


class Builder(DefaultSceneBuilder):
    """The default scene's buffer builder, with meshes with or without TEXCOORD_0."""

    def mesh(self, name, geometry, material, with_uv):
        pos, nrm, uv, idx = geometry
        nrm = [tuple(c / math.sqrt(sum(x * x for x in n)) for c in n) for n in nrm]
        attributes = {"POSITION": self._floats(pos, "VEC3", bounds=True),
                      "NORMAL": self._floats(nrm, "VEC3")}
        if with_uv:
            attributes["TEXCOORD_0"] = self._floats(uv, "VEC2")
        self.meshes.append({"name": name, "primitives": [
            {"attributes": attributes, "indices": self._indices(idx), "material": material,
             "mode": 4}]})
        return len(self.meshes) - 1


def ground(half):
    """A square in y = 0 facing +Y, no uv (the geometry helpers' 4-tuple with uv unused)."""
    pos = [(-half, 0.0, -half), (half, 0.0, -half), (half, 0.0, half), (-half, 0.0, half)]
    return pos, [(0.0, 1.0, 0.0)] * 4, [(0.0, 0.0)] * 4, [0, 2, 1, 0, 3, 2]


def look_rotation(eye, target):
    """The rotation of a camera at eye looking at target with +Y up (no roll)."""
    f = [t - e for t, e in zip(target, eye)]
    length = math.sqrt(sum(c * c for c in f))
    f = [c / length for c in f]
    yaw = quaternion_about((0.0, 1.0, 0.0), math.atan2(-f[0], -f[2]))
    pitch = quaternion_about((1.0, 0.0, 0.0), math.asin(f[1]))
    (x1, y1, z1, w1), (x2, y2, z2, w2) = yaw, pitch
    return rounded([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                    w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])


def noise_material(name, index, roughness=0.55):
    return {"name": name,
            "pbrMetallicRoughness": {"metallicFactor": 0.0, "roughnessFactor": roughness},
            "extensions": {EXTENSION: {"baseColorTexture": {"noise": index}}}}


def build_gltf():
    b = Builder()
    materials = [noise_material(n["name"], i, 0.9 if n["name"] == "ground" else 0.55)
                 for i, n in enumerate(NOISES)]
    shapes = [("sphere", uv_sphere(SPHERE_RADIUS, 64, 32)),
              ("torus", torus(TORUS_MAJOR, TORUS_MINOR, 64, 24)),
              ("cube", box(CUBE_HALF))]
    mapped = [b.mesh(name + " (uv)", g, k, True) for k, (name, g) in enumerate(shapes)]
    bare = [b.mesh(name + " (no uv)", g, 3 + k, False) for k, (name, g) in enumerate(shapes)]
    floor = b.mesh("ground (no uv)", ground(40.0), 6, False)

    # Rows from the back: sphere, torus, cube. Each row: mapped at x < 0, surface at x > 0.
    rows = [(-1.3, SPHERE_RADIUS), (0.0, TORUS_MINOR), (1.3, CUBE_HALF)]
    # The uv sphere's u = 0 seam lies along +X; turn it toward the camera's side of the
    # sphere, and tilt the poles toward the camera so the top pole shows.
    sphere_turn = quaternion_about((0.0, 1.0, 0.0), math.radians(-60.0))
    # The torus stands tilted, so its inner side and its silhouettes are in view.
    torus_turn = quaternion_about((1.0, 0.0, 0.0), math.radians(35.0))
    cube_turn = quaternion_about((0.0, 1.0, 0.0), math.radians(35.0))
    turns = [sphere_turn, torus_turn, cube_turn]
    lifts = [SPHERE_RADIUS, TORUS_MAJOR * math.sin(math.radians(35.0)) + TORUS_MINOR, CUBE_HALF]
    nodes = []
    for k, (name, _) in enumerate(shapes):
        z = rows[k][0]
        for side, mesh in ((-1.0, mapped[k]), (1.0, bare[k])):
            nodes.append({"name": "%s %s" % (name, "mapped" if side < 0 else "surface"),
                          "mesh": mesh, "translation": rounded([0.66 * side, lifts[k], z]),
                          "rotation": rounded(turns[k])})
    nodes.append({"name": "ground", "mesh": floor})
    # Camera 0 frames all six from above; camera 1 ("grazing") looks low across the ground
    # and the right column, toward the horizon.
    for index, (eye, target) in enumerate((((0.0, 3.3, 3.4), (0.0, 0.15, -0.15)),
                                           ((3.7, 0.5, 2.9), (-0.2, 0.25, -1.2)))):
        nodes.append({"name": "camera" if index == 0 else "grazing camera", "camera": index,
                      "translation": list(eye), "rotation": look_rotation(eye, target)})
    sun_toward = (-0.45, 0.75, 0.6)
    sun = [c / math.sqrt(sum(x * x for x in sun_toward)) for c in sun_toward]
    nodes.append({"name": "sun",
                  "rotation": rounded(quaternion_from_minus_z_to([-c for c in sun])),
                  "extensions": {"KHR_lights_punctual": {"light": 0}}})
    gltf = {
        "asset": {"version": "2.0", "generator": "gabortrace scenes/make_surface_noise_scene.py",
                  "copyright": "gabortrace project; CC0"},
        "extensionsUsed": ["KHR_lights_punctual", EXTENSION],
        "extensions": {
            "KHR_lights_punctual": {"lights": [
                {"name": "sun", "type": "directional", "color": [1.0, 0.96, 0.9],
                 "intensity": 3.5}]},
            EXTENSION: {"noises": NOISES},
        },
        "extras": {"gabortrace": {"environment": "sky.hdr"}},
        "scene": 0,
        "scenes": [{"name": "uv-mapped (left) against surface noise (right)",
                    "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "cameras": [{"name": name, "type": "perspective", "perspective": {
            "yfov": round(math.radians(40.0), 6), "aspectRatio": round(4.0 / 3.0, 6),
            "znear": 0.05}} for name in ("main", "grazing")],
        "meshes": b.meshes,
        "materials": materials,
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": b.embedded_buffers(),
    }
    return json.dumps(gltf, indent=1) + "\n"


def main():
    write_text(output_folder(), "surface-noise.gltf", build_gltf())


if __name__ == "__main__":
    main()
