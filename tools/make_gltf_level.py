#!/usr/bin/env python3
"""Writes assets/levels/blockout.gltf and blockout.bin: the example level made from one glTF
(docs/LEVELS.md "A level from one glTF"), as a content tool such as Blender exports it: a node
hierarchy of meshes, KHR_lights_punctual lights in their photometric units (candela, lux) and
node "extras" (Blender's custom properties) carrying the level's gameplay keys.

Standard library only, deterministic (the same bytes every run). Run from anywhere:
    python3 tools/make_gltf_level.py [output folder]   (default: assets/levels)
"""
import json
import math
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cube():
    """A unit cube (-0.5..0.5): 24 vertices (flat normals, UVs per face), 36 indices."""
    pos, nrm, uv, idx = [], [], [], []
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]
    for n, u, v in faces:
        base = len(pos)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            pos.append(tuple(0.5 * n[k] + 0.5 * su * u[k] + 0.5 * sv * v[k] for k in range(3)))
            nrm.append(n)
            uv.append((0.5 + 0.5 * su, 0.5 - 0.5 * sv))
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, uv, idx


def quat_y(degrees):
    """(x, y, z, w) of a rotation about +Y."""
    h = math.radians(degrees) / 2
    return [0.0, round(math.sin(h), 7), 0.0, round(math.cos(h), 7)]


def quat_x(degrees):
    h = math.radians(degrees) / 2
    return [round(math.sin(h), 7), 0.0, 0.0, round(math.cos(h), 7)]


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [round(v, 7) for v in (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                                  aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)]


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "assets", "levels")
    pos, nrm, uv, idx = cube()
    blob = bytearray()
    views = []

    def add_view(data, target):
        while len(blob) % 4:
            blob.append(0)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
        blob.extend(data)
        return len(views) - 1

    v_pos = add_view(b"".join(struct.pack("<3f", *p) for p in pos), 34962)
    v_nrm = add_view(b"".join(struct.pack("<3f", *n) for n in nrm), 34962)
    v_uv = add_view(b"".join(struct.pack("<2f", *t) for t in uv), 34962)
    v_idx = add_view(b"".join(struct.pack("<H", i) for i in idx), 34963)
    accessors = [
        {"bufferView": v_pos, "componentType": 5126, "count": len(pos), "type": "VEC3",
         "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5]},
        {"bufferView": v_nrm, "componentType": 5126, "count": len(nrm), "type": "VEC3"},
        {"bufferView": v_uv, "componentType": 5126, "count": len(uv), "type": "VEC2"},
        {"bufferView": v_idx, "componentType": 5123, "count": len(idx), "type": "SCALAR"},
    ]

    def material(name, rgb, metallic=0.0, roughness=0.7, emissive=None, alpha=None):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [alpha if alpha else 1.0],
                                                     "metallicFactor": metallic, "roughnessFactor": roughness}}
        if emissive:
            m["emissiveFactor"] = list(emissive)
        if alpha:
            m["alphaMode"] = "BLEND"
        return m

    materials = [material("concrete", (0.55, 0.55, 0.52)), material("brick", (0.45, 0.22, 0.16), roughness=0.85),
                 material("steel", (0.35, 0.37, 0.4), metallic=0.8, roughness=0.35),
                 material("crate", (0.5, 0.36, 0.18)), material("lamp glow", (1.0, 0.9, 0.7), emissive=(1.0, 0.85, 0.6)),
                 material("glass", (0.6, 0.75, 0.8), roughness=0.1, alpha=0.3)]
    mat_index = {m["name"]: i for i, m in enumerate(materials)}
    meshes = [{"name": "cube " + m["name"], "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                                          "indices": 3, "material": i}]}
              for i, m in enumerate(materials)]

    # Lights as Blender exports them: point and spot in candela, the sun in lux, cone half-angles
    # in radians; "range" given for one (the others end where their light falls to 1 lux).
    lights = [
        {"name": "platform lamp", "type": "point", "color": [1.0, 0.78, 0.5], "intensity": 250.0, "range": 7.0},
        {"name": "pillar spot", "type": "spot", "color": [0.75, 0.85, 1.0], "intensity": 400.0,
         "spot": {"innerConeAngle": 0.35, "outerConeAngle": 0.6}},
        {"name": "sun", "type": "directional", "color": [1.0, 0.95, 0.88], "intensity": 90.0},
    ]

    nodes = []

    def node(name, mesh=None, t=None, r=None, s=None, children=None, light=None, extras=None):
        n = {"name": name}
        if mesh is not None:
            n["mesh"] = mat_index[mesh]
        if t:
            n["translation"] = t
        if r:
            n["rotation"] = r
        if s:
            n["scale"] = s
        if children:
            n["children"] = children
        if light is not None:
            n["extensions"] = {"KHR_lights_punctual": {"light": light}}
        if extras:
            n["extras"] = extras
        nodes.append(n)
        return len(nodes) - 1

    # Children first in the list, so their indices exist when the parents name them.
    crate = node("crate", "crate", t=[0.6, 0.75, 0.2], s=[0.9, 0.9, 0.9])
    lamp = node("lamp", t=[-0.8, 1.6, 0.0], light=0)
    bulb = node("bulb", "lamp glow", t=[-0.8, 1.6, 0.0], s=[0.15, 0.15, 0.15])
    # The path places the platform (its own placement rides on the path frame: none here).
    platform = node("platform", children=[crate, lamp, bulb],
                    extras={"path": {"points": [[-3.0, 0.15, -3.0], [3.0, 0.15, -3.0]], "speed": 0.8, "loop": False}})
    deck = node("deck", "steel", s=[3.0, 0.3, 2.0])  # the platform's slab, under the platform node
    nodes[platform]["children"].insert(0, deck)
    # A stain on the deck (a decal looks down its node's -Z: the node turned to face up) rides with it.
    stain = node("deck stain", t=[0.8, 0.15, -0.3], r=quat_x(-90.0), extras={"decal": {"kind": "stain", "size": [1.0, 0.8]}})
    nodes[platform]["children"].append(stain)
    spot_down = quat_x(-90.0)  # -Z turned to point down
    spot = node("pillar spot", t=[0.0, 1.4, 0.6], r=spot_down, light=1, extras={"cast_shadows": True})
    pillar_mesh = node("pillar body", "concrete", s=[0.5, 4.0, 0.5], t=[0.0, 2.0, 0.0])
    pillar = node("pillar", t=[-2.5, 0.0, 0.5], children=[pillar_mesh, spot])
    floor = node("floor", "concrete", t=[0.0, -0.1, 0.0], s=[14.0, 0.2, 14.0])
    wall = node("north wall", "brick", t=[0.0, 2.0, -7.0], s=[14.0, 4.0, 0.3])
    pane = node("window", "glass", t=[3.5, 1.5, 1.0], r=quat_y(90.0), s=[2.0, 2.0, 0.05])
    vent = node("vent", t=[4.0, 0.05, -5.5], extras={"emitter": {"preset": "steam", "seed": 7, "rate": 30}})
    sun = node("sun", r=quat_mul(quat_y(-35.0), quat_x(-50.0)), light=2, extras={"cast_shadows": True})
    start = node("player start", t=[0.0, 0.0, 5.0], r=quat_y(0.0), extras={"player_start": True})
    poster = node("poster", t=[-1.5, 2.2, -6.85], extras={"decal": {"kind": "poster", "size": [1.2, 1.6], "depth": 0.3}})
    # The light probes: empties marked "probe" (3 x 3 at head height), under one empty.
    probe_nodes = [node(f"probe {i}", t=[-4.5 + 4.5 * (i % 3), 1.5, -4.5 + 4.5 * (i // 3)], extras={"probe": True})
                   for i in range(9)]
    probes = node("probes", children=probe_nodes)
    level = node("blockout", children=[floor, wall, platform, pillar, pane, vent, sun, start, poster, probes])

    gltf = {
        "asset": {"version": "2.0", "generator": "halogen tools/make_gltf_level.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": lights}},
        "scene": 0,
        "scenes": [{"name": "blockout", "nodes": [level]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"uri": "blockout.bin", "byteLength": len(blob)}],
    }
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "blockout.bin"), "wb") as f:
        f.write(bytes(blob))
    with open(os.path.join(out_dir, "blockout.gltf"), "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
