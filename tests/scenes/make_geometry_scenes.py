#!/usr/bin/env python3
"""Writes the glTF geometry test scenes (standard library only, deterministic output). Each is
small enough that the posed vertex positions its loader tests assert can be worked out by hand
(tests/scene/gltf_pose_test.cpp and gltf_quantization_test.cpp do, in their comments):

  skinned_bar.gltf       a 1 x 2 bar of six vertices skinned to two joints (0.5/0.5 in the
                         middle row; the bottom-left vertex splits its weight over JOINTS_0 and
                         JOINTS_1), under a rig node moved by (0, 0, -1); the skinned node's own
                         translation (5, 0, 0) must be ignored. Animation "bend" turns the upper
                         joint 90 degrees about +X (LINEAR, slerp) over one second.
  morph_quad.gltf        a quad with two morph targets (POSITION, NORMAL, TANGENT deltas), mesh
                         weights [0.5, 0.25], shown by two nodes (one with weights [1, 0]);
                         animation "wave" moves the first node's weights from [0, 0] to [1, 1].
  animated_nodes.gltf    four triangles whose nodes are animated by STEP, LINEAR, CUBICSPLINE
                         translations and a LINEAR rotation whose last key is stored with the
                         opposite sign (the shorter arc must be taken).
  quantized_quad.gltf    KHR_mesh_quantization: a quad stored as SHORT positions (node scale 0.5),
                         normalized BYTE normals and tangents, UNSIGNED_SHORT texcoords and a
                         normalized BYTE morph target, beside the same quad in FLOAT.
  variants.gltf          KHR_materials_variants: one quad, default material red, variants
                         "Blue" and "Green".

Usage: python3 tests/scenes/make_geometry_scenes.py
"""

import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

FLOAT, BYTE, UBYTE, SHORT, USHORT, UINT = 5126, 5120, 5121, 5122, 5123, 5125
FORMATS = {FLOAT: "f", BYTE: "b", UBYTE: "B", SHORT: "h", USHORT: "H", UINT: "I"}
SIZES = {FLOAT: 4, BYTE: 1, UBYTE: 1, SHORT: 2, USHORT: 2, UINT: 4}


class Buffer:
    """One buffer of bufferViews and accessors, embedded as a data URI."""

    def __init__(self):
        self.blob = bytearray()
        self.views, self.accessors = [], []

    def accessor(self, rows, kind, ctype=FLOAT, normalized=False, target=None, bounds=False):
        width = len(rows[0])
        size = SIZES[ctype] * width
        # Vertex attributes are aligned to 4 bytes per element (glTF 2.0, 3.6.2.4).
        stride = (size + 3) // 4 * 4 if target == 34962 else size
        data = bytearray()
        for r in rows:
            data += struct.pack("<%d%s" % (width, FORMATS[ctype]), *r)
            data += b"\0" * (stride - size)
        while len(self.blob) % 4:
            self.blob.append(0)
        view = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)}
        if target:
            view["target"] = target
        if target == 34962 and stride != size:
            view["byteStride"] = stride
        self.blob += data
        self.views.append(view)
        acc = {"bufferView": len(self.views) - 1, "componentType": ctype, "count": len(rows),
               "type": kind}
        if normalized:
            acc["normalized"] = True
        if bounds:
            stored = [struct.unpack("<%d%s" % (width, FORMATS[ctype]),
                                    struct.pack("<%d%s" % (width, FORMATS[ctype]), *r))
                      for r in rows]
            acc["min"] = [min(r[k] for r in stored) for k in range(width)]
            acc["max"] = [max(r[k] for r in stored) for k in range(width)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def attribute(self, rows, kind, ctype=FLOAT, normalized=False, bounds=False):
        return self.accessor(rows, kind, ctype, normalized, 34962, bounds)

    def indices(self, idx):
        return self.accessor([(i,) for i in idx], "SCALAR", USHORT, target=34963)

    def times(self, values):
        return self.accessor([(t,) for t in values], "SCALAR", bounds=True)

    def output(self, rows, kind):
        return self.accessor(rows, kind)

    def buffers(self):
        return [{"byteLength": len(self.blob), "uri": "data:application/octet-stream;base64," +
                 base64.b64encode(bytes(self.blob)).decode("ascii")}]


def document(b, generator_note, **fields):
    gltf = {"asset": {"version": "2.0",
                      "generator": "gabortrace tests/scenes/make_geometry_scenes.py",
                      "copyright": "gabortrace project; CC0"}}
    gltf["extras"] = {"note": generator_note}
    gltf.update(fields)
    gltf["accessors"] = b.accessors
    gltf["bufferViews"] = b.views
    gltf["buffers"] = b.buffers()
    return json.dumps(gltf, indent=1) + "\n"


def quat_x(angle):
    return [math.sin(angle / 2), 0.0, 0.0, math.cos(angle / 2)]


def quat_z(angle):
    return [0.0, 0.0, math.sin(angle / 2), math.cos(angle / 2)]


def camera_node(z):
    return {"name": "camera", "camera": 0, "translation": [0.5, 1.0, z]}


CAMERA = {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.05}}
MATERIAL = {"name": "grey", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1],
                                                     "metallicFactor": 0.0},
            "doubleSided": True}


def skinned_bar():
    b = Buffer()
    pos = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 2, 0), (1, 2, 0)]
    idx = [0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4]
    joints0 = [(0, 0, 0, 0), (0, 0, 0, 0), (0, 1, 0, 0), (0, 1, 0, 0), (1, 0, 0, 0), (1, 0, 0, 0)]
    weights0 = [(0.5, 0, 0, 0), (1, 0, 0, 0), (0.5, 0.5, 0, 0), (0.5, 0.5, 0, 0), (1, 0, 0, 0),
                (1, 0, 0, 0)]
    # Vertex 0 gives its other half to joint 1 through the second set of influences.
    joints1 = [(1, 0, 0, 0)] + [(0, 0, 0, 0)] * 5
    weights1 = [(0.5, 0, 0, 0)] + [(0, 0, 0, 0)] * 5
    prim = {"attributes": {
        "POSITION": b.attribute(pos, "VEC3", bounds=True),
        "NORMAL": b.attribute([(0, 0, 1)] * 6, "VEC3"),
        "TANGENT": b.attribute([(1, 0, 0, 1)] * 6, "VEC4"),
        "JOINTS_0": b.attribute(joints0, "VEC4", UBYTE),
        "WEIGHTS_0": b.attribute(weights0, "VEC4"),
        "JOINTS_1": b.attribute(joints1, "VEC4", UBYTE),
        "WEIGHTS_1": b.attribute(weights1, "VEC4")},
        "indices": b.indices(idx), "material": 0}
    # Bind pose: joint 0 at the origin, joint 1 at (0, 1, 0), the rig at the origin.
    ibm = [(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1),
           (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1)]
    skin = {"joints": [1, 2], "inverseBindMatrices": b.accessor(ibm, "MAT4"), "skeleton": 1}
    nodes = [{"name": "rig", "translation": [0, 0, -1], "children": [1]},
             {"name": "joint0", "children": [2]},
             {"name": "joint1", "translation": [0, 1, 0]},
             {"name": "bar", "mesh": 0, "skin": 0, "translation": [5, 0, 0]},
             camera_node(4.0)]
    anim = {"name": "bend",
            "samplers": [{"input": b.times([0.0, 1.0]),
                          "output": b.output([quat_x(0.0), quat_x(math.pi / 2)], "VEC4"),
                          "interpolation": "LINEAR"}],
            "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}]}
    return document(b, "skin test: see tests/scene/gltf_pose_test.cpp",
                    scene=0, scenes=[{"nodes": [0, 3, 4]}], nodes=nodes, skins=[skin],
                    meshes=[{"name": "bar", "primitives": [prim]}], materials=[MATERIAL],
                    cameras=[CAMERA], animations=[anim])


def morph_quad():
    b = Buffer()
    pos = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)]
    zero = [(0, 0, 0)] * 4
    t0 = {"POSITION": b.attribute([(0, 0, 0), (0, 0, 0), (0, 0, 0), (0, 0, 1)], "VEC3",
                                  bounds=True),
          "NORMAL": b.attribute([(0, 0, 0), (0, 0, 0), (0, 0, 0), (0, 1, 0)], "VEC3"),
          "TANGENT": b.attribute([(0, 0, 0), (0, 0, 0), (0, 0, 0), (0, 1, 0)], "VEC3")}
    t1 = {"POSITION": b.attribute([(0, 0, 0), (0, 0, 0), (0, 0, 2), (0, 0, 0)], "VEC3",
                                  bounds=True),
          "NORMAL": b.attribute(zero, "VEC3")}
    prim = {"attributes": {"POSITION": b.attribute(pos, "VEC3", bounds=True),
                           "NORMAL": b.attribute([(0, 0, 1)] * 4, "VEC3"),
                           "TANGENT": b.attribute([(1, 0, 0, 1)] * 4, "VEC4")},
            "indices": b.indices([0, 1, 3, 0, 3, 2]), "material": 0, "targets": [t0, t1]}
    nodes = [{"name": "default weights", "mesh": 0},
             {"name": "own weights", "mesh": 0, "weights": [1.0, 0.0], "translation": [2, 0, 0]},
             camera_node(5.0)]
    anim = {"name": "wave",
            "samplers": [{"input": b.times([0.0, 1.0]),
                          "output": b.output([(0.0,), (0.0,), (1.0,), (1.0,)], "SCALAR")}],
            "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}
    return document(b, "morph test: see tests/scene/gltf_pose_test.cpp",
                    scene=0, scenes=[{"nodes": [0, 1, 2]}], nodes=nodes,
                    meshes=[{"name": "quad", "primitives": [prim], "weights": [0.5, 0.25]}],
                    materials=[MATERIAL], cameras=[CAMERA], animations=[anim])


def animated_nodes():
    b = Buffer()
    prim = {"attributes": {"POSITION": b.attribute([(0, 0, 0), (0.2, 0, 0), (0, 0.2, 0)],
                                                   "VEC3", bounds=True)},
            "material": 0}
    nodes = [{"name": "step", "mesh": 0}, {"name": "linear", "mesh": 0},
             {"name": "cubic", "mesh": 0}, {"name": "spin", "mesh": 0},
             camera_node(5.0)]
    samplers = [
        {"input": b.times([0.0, 1.0, 2.0]),
         "output": b.output([(0, 0, 0), (1, 0, 0), (2, 0, 0)], "VEC3"), "interpolation": "STEP"},
        {"input": b.times([0.0, 2.0]), "output": b.output([(0, 0, 0), (4, 2, 0)], "VEC3"),
         "interpolation": "LINEAR"},
        # Keys (in-tangent, value, out-tangent): (0, 0, 3) in x at t = 0, (0, 1, 0) at t = 1.
        {"input": b.times([0.0, 1.0]),
         "output": b.output([(0, 0, 0), (0, 0, 0), (3, 0, 0), (0, 0, 0), (1, 0, 0), (0, 0, 0)],
                            "VEC3"),
         "interpolation": "CUBICSPLINE"},
        # 0, 90 and 180 degrees about +Z; the last stored as -q, so that a slerp that does
        # not take the shorter arc turns back instead of on.
        {"input": b.times([0.0, 1.0, 2.0]),
         "output": b.output([quat_z(0.0), quat_z(math.pi / 2),
                             [-c for c in quat_z(math.pi)]], "VEC4"),
         "interpolation": "LINEAR"},
    ]
    channels = [{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                {"sampler": 1, "target": {"node": 1, "path": "translation"}},
                {"sampler": 2, "target": {"node": 2, "path": "translation"}},
                {"sampler": 3, "target": {"node": 3, "path": "rotation"}}]
    return document(b, "sampler test: see tests/scene/gltf_pose_test.cpp",
                    scene=0, scenes=[{"nodes": [0, 1, 2, 3, 4]}], nodes=nodes,
                    meshes=[{"name": "triangle", "primitives": [prim]}], materials=[MATERIAL],
                    cameras=[CAMERA],
                    animations=[{"name": "samplers", "samplers": samplers, "channels": channels}])


def quantized_quad():
    b = Buffer()
    quad = [(0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 2, 0)]
    uv = [(0, 0), (1, 0), (0, 1), (1, 1)]
    idx = b.indices([0, 1, 3, 0, 3, 2])
    quantized = {"attributes": {
        "POSITION": b.attribute(quad, "VEC3", SHORT, bounds=True),
        "NORMAL": b.attribute([(0, 0, 127)] * 4, "VEC3", BYTE, normalized=True),
        "TANGENT": b.attribute([(127, 0, 0, 127)] * 4, "VEC4", BYTE, normalized=True),
        "TEXCOORD_0": b.attribute(uv, "VEC2", USHORT)},
        "indices": idx, "material": 0,
        # Vertex 3 rises by 127/127 = 1 stored unit (0.5 after the node's scale).
        "targets": [{"POSITION": b.attribute([(0, 0, 0)] * 3 + [(0, 0, 127)], "VEC3", BYTE,
                                             normalized=True, bounds=True)}]}
    plain = {"attributes": {
        "POSITION": b.attribute(quad, "VEC3", bounds=True),
        "NORMAL": b.attribute([(0, 0, 1)] * 4, "VEC3"),
        "TANGENT": b.attribute([(1, 0, 0, 1)] * 4, "VEC4"),
        "TEXCOORD_0": b.attribute(uv, "VEC2")},
        "indices": idx, "material": 0,
        "targets": [{"POSITION": b.attribute([(0, 0, 0)] * 3 + [(0, 0, 1)], "VEC3",
                                             bounds=True)}]}
    meshes = [{"name": "quantized", "primitives": [quantized], "weights": [1.0]},
              {"name": "plain", "primitives": [plain], "weights": [1.0]}]
    nodes = [{"name": "quantized", "mesh": 0, "scale": [0.5, 0.5, 0.5]},
             {"name": "plain", "mesh": 1, "scale": [0.5, 0.5, 0.5], "translation": [1.5, 0, 0]},
             camera_node(4.0)]
    return document(b, "KHR_mesh_quantization test: see tests/scene/gltf_quantization_test.cpp",
                    extensionsUsed=["KHR_mesh_quantization"],
                    extensionsRequired=["KHR_mesh_quantization"],
                    scene=0, scenes=[{"nodes": [0, 1, 2]}], nodes=nodes, meshes=meshes,
                    materials=[MATERIAL], cameras=[CAMERA])


def variants():
    b = Buffer()
    prim = {"attributes": {"POSITION": b.attribute([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)],
                                                   "VEC3", bounds=True),
                           "NORMAL": b.attribute([(0, 0, 1)] * 4, "VEC3")},
            "indices": b.indices([0, 1, 3, 0, 3, 2]), "material": 0,
            "extensions": {"KHR_materials_variants": {"mappings": [
                {"material": 1, "variants": [0]}, {"material": 2, "variants": [1]}]}}}

    def colour(name, rgb):
        return {"name": name, "pbrMetallicRoughness": {"baseColorFactor": rgb + [1],
                                                       "metallicFactor": 0.0}}

    materials = [colour("red", [0.8, 0.1, 0.1]), colour("blue", [0.1, 0.1, 0.8]),
                 colour("green", [0.1, 0.8, 0.1])]
    return document(b, "KHR_materials_variants test: see GltfVariants in tests/scene/gltf_quantization_test.cpp",
                    extensionsUsed=["KHR_materials_variants"],
                    extensions={"KHR_materials_variants": {"variants": [{"name": "Blue"},
                                                                        {"name": "Green"}]}},
                    scene=0, scenes=[{"nodes": [0, 1]}],
                    nodes=[{"name": "quad", "mesh": 0}, camera_node(3.0)],
                    meshes=[{"name": "quad", "primitives": [prim]}], materials=materials,
                    cameras=[CAMERA])


def main():
    scenes = {"skinned_bar.gltf": skinned_bar(), "morph_quad.gltf": morph_quad(),
              "animated_nodes.gltf": animated_nodes(), "quantized_quad.gltf": quantized_quad(),
              "variants.gltf": variants()}
    for name, text in scenes.items():
        with open(os.path.join(HERE, name), "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
