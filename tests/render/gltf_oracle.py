#!/usr/bin/env python3
"""Differential test of Halogen's strict glTF loading against the Khronos glTF-Validator.

Mutates the sample assets (truncations, bit flips, index and offset changes, JSON edits; a fixed
seed, so every run makes the same files), runs the validator (tools/gltf-validator) and
halogen_gltf_check over every mutant, and fails when a file the validator calls an error is
loaded by Halogen's strict mode, unless every error code of that file is one of the EXCEPTIONS
below (each justified in docs/SECURITY.md), or when Halogen crashes. Files Halogen refuses and
the validator accepts are counted and listed (Halogen may be stricter: its limits).

usage: gltf_oracle.py HALOGEN_GLTF_CHECK VALIDATOR_DIR ASSET_DIR OUT_DIR [--count N] [--seed S]
"""
import argparse
import copy
import json
import os
import random
import shutil
import struct
import subprocess
import sys

# Validator errors about data Halogen does not use, so loading the file anyway cannot make a
# frame wrong (docs/SECURITY.md, "glTF: exceptions").
EXCEPTIONS = {
    # accessor.min/max against the data: Halogen computes bounds from the data itself and never
    # reads the declared ones (their presence, length and type range are checked).
    "ACCESSOR_MIN_MISMATCH", "ACCESSOR_MAX_MISMATCH", "ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND",
    "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND",
    # Skin weights: Halogen renormalises every vertex's weights and adds the influences of a
    # joint named twice, which is what merging the duplicates would give (docs/animation.md).
    "ACCESSOR_WEIGHTS_NON_NORMALIZED", "ACCESSOR_JOINTS_INDEX_DUPLICATE",
}


def glb_parts(data):
    """(json dict, bin bytes) of a valid GLB."""
    jlen = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + jlen])
    rest = data[20 + jlen:]
    binary = rest[8:8 + struct.unpack_from("<I", rest, 0)[0]] if len(rest) >= 8 else b""
    return doc, binary


def make_glb(doc, binary):
    j = json.dumps(doc).encode()
    j += b" " * (-len(j) % 4)
    b = binary + b"\0" * (-len(binary) % 4)
    out = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(j) + (8 + len(b) if binary else 0))
    out += struct.pack("<II", len(j), 0x4E4F534A) + j
    if binary:
        out += struct.pack("<II", len(b), 0x004E4942) + b
    return out


def number_paths(node, path=()):
    """Paths of every integer in the document, with its value."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from number_paths(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from number_paths(v, path + (i,))
    elif isinstance(node, int) and not isinstance(node, bool):
        yield path, node


def set_at(doc, path, value):
    for p in path[:-1]:
        doc = doc[p]
    doc[path[-1]] = value


def delete_at(doc, path):
    for p in path[:-1]:
        doc = doc[p]
    del doc[path[-1]]


def json_edit(rng, doc):
    doc = copy.deepcopy(doc)
    paths = list(number_paths(doc))
    kind = rng.randrange(9)
    if kind <= 3 and paths:  # an integer (index, offset, length, count, type) changed
        path, value = rng.choice(paths)
        set_at(doc, path, rng.choice([-1, 0, 1, value + 1, value - 1, value * 2, 2**31, 2**32 + value,
                                      2**63, 18446744073709551612, value + 4, 3, 255]))
    elif kind == 4 and paths:  # a key removed
        path, _ = rng.choice(paths)
        delete_at(doc, path)
    elif kind == 5:
        doc.setdefault("asset", {})["version"] = rng.choice(["3.0", "1.0", "2", "2.1", "x"])
    elif kind == 6:
        name = rng.choice(["EXT_unknown", "KHR_draco_mesh_compression", "KHR_lights_punctual"])
        doc["extensionsRequired"] = [name]
        if rng.random() < 0.7:
            doc["extensionsUsed"] = [name]
    elif kind == 7 and doc.get("nodes"):  # the node graph: cycles, self and second parents
        n = len(doc["nodes"])
        a, b = rng.randrange(n), rng.randrange(n)
        doc["nodes"][a].setdefault("children", []).append(b)
    elif kind == 8:  # a URI
        for key in ("images", "buffers"):
            for item in doc.get(key, []):
                if "uri" in item and not item["uri"].startswith("data:") and rng.random() < 0.5:
                    item["uri"] = rng.choice(["../" + item["uri"], "/etc/passwd", "missing.bin", "%2E%2E/x"])
    return doc


def byte_edit(rng, data):
    data = bytearray(data)
    kind = rng.randrange(3)
    if kind == 0:  # truncation
        return bytes(data[:rng.randrange(len(data))])
    if kind == 1:  # bit flips, mostly in the header and the JSON
        for _ in range(rng.randrange(1, 4)):
            at = rng.randrange(min(len(data), 64)) if rng.random() < 0.6 else rng.randrange(len(data))
            data[at] ^= 1 << rng.randrange(8)
        return bytes(data)
    at = rng.choice([8, 12, 20 + struct.unpack_from("<I", data, 12)[0]])  # a length field
    if at + 4 <= len(data):
        struct.pack_into("<I", data, at, rng.choice([0, 1, 4, len(data), len(data) + 4, 2**32 - 1]))
    return bytes(data)


def mutants(rng, assets, out, count):
    seeds = []
    for rel in ["CornellBox/CornellBox.glb", "Fox/Fox.glb"]:
        data = open(os.path.join(assets, "gltf", rel), "rb").read()
        seeds.append(("glb", os.path.basename(rel), data))
    for rel in ["SimpleSkin/SimpleSkin.gltf"]:
        seeds.append(("gltf", os.path.basename(rel), open(os.path.join(assets, "gltf", rel), "rb").read()))
    # FlightHelmet: its JSON with its .bin beside every mutant (the textures are not copied:
    # images are left out of the document, so each mutant stands alone).
    helmet = json.load(open(os.path.join(assets, "gltf/FlightHelmet/FlightHelmet.gltf")))
    for m in helmet.get("materials", []):
        for k in ("normalTexture", "occlusionTexture", "emissiveTexture"):
            m.pop(k, None)
        m.get("pbrMetallicRoughness", {}).pop("baseColorTexture", None)
        m.get("pbrMetallicRoughness", {}).pop("metallicRoughnessTexture", None)
    for k in ("images", "textures", "samplers"):
        helmet.pop(k, None)
    shutil.copy(os.path.join(assets, "gltf/FlightHelmet/FlightHelmet.bin"), out)
    seeds.append(("gltf", "FlightHelmet.gltf", json.dumps(helmet).encode()))
    files = []
    for i in range(count):
        kind, name, data = seeds[i % len(seeds)]
        stem, ext = os.path.splitext(name)
        path = os.path.join(out, f"{stem}.{i:04d}{ext}")
        if kind == "glb" and rng.random() < 0.5:
            mutated = byte_edit(rng, data)
        elif kind == "glb":
            doc, binary = glb_parts(data)
            mutated = make_glb(json_edit(rng, doc), binary)
        else:
            mutated = json.dumps(json_edit(rng, json.loads(data))).encode()
        open(path, "wb").write(mutated)
        files.append(path)
    for _, name, data in seeds:  # the seeds themselves: both must accept them
        path = os.path.join(out, "seed." + name)
        open(path, "wb").write(data)
        files.append(path)
    return files


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("check")
    ap.add_argument("validator_dir")
    ap.add_argument("assets")
    ap.add_argument("out")
    ap.add_argument("--count", type=int, default=400)
    ap.add_argument("--seed", type=int, default=25)
    args = ap.parse_args()
    args.out = os.path.abspath(args.out)
    args.check = os.path.abspath(args.check)
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    files = mutants(random.Random(args.seed), args.assets, args.out, args.count)

    node = subprocess.run(["node", os.path.abspath(os.path.join(args.validator_dir, "validate.mjs"))] + files, capture_output=True,
                          text=True, errors="replace", cwd=args.validator_dir)
    if node.returncode != 0:
        sys.exit("the validator failed: " + node.stderr[-2000:])
    oracle = {}
    for line in node.stdout.splitlines():
        r = json.loads(line)
        oracle[r["file"]] = r
    halogen = {}
    check = subprocess.run([args.check] + files, capture_output=True, text=True, errors="replace", cwd=args.out, timeout=600)
    for line in check.stdout.splitlines():
        verdict, rest = line.split(" ", 1)
        path = rest.split(" (")[0] if verdict == "ok" else rest.split(": ", 1)[0]
        halogen[path] = (verdict, rest)

    counts = {"both refuse": 0, "both accept": 0, "excepted": 0, "halogen stricter": 0, "missed": 0, "crashed": 0}
    missed, stricter, excepted = [], [], {}
    for f in files:
        v = oracle.get(f, {"errors": 1, "codes": ["NO_ANSWER"], "first": ""})
        h = halogen.get(f, ("crashed", f + ": no answer (the checker died)"))
        if h[0] == "crashed":
            counts["crashed"] += 1
            missed.append(f"{f}: Halogen crashed: {h[1]}")
        elif v["errors"] > 0 and h[0] == "refused":
            counts["both refuse"] += 1
        elif v["errors"] == 0 and h[0] == "ok":
            counts["both accept"] += 1
        elif v["errors"] > 0:
            if set(v["codes"]) <= EXCEPTIONS:
                counts["excepted"] += 1
                for c in v["codes"]:
                    excepted[c] = excepted.get(c, 0) + 1
            else:
                counts["missed"] += 1
                missed.append(f"{f}: validator {v['codes']} {v['first']}")
        else:
            counts["halogen stricter"] += 1
            stricter.append(f"{f}: {h[1]}")
    print(f"{len(files)} files: " + ", ".join(f"{k} {n}" for k, n in counts.items()))
    if excepted:
        print("excepted codes: " + ", ".join(f"{c} x{n}" for c, n in sorted(excepted.items())))
    for s in stricter:
        print("stricter: " + s)
    for m in missed:
        print("MISSED: " + m)
    if counts["missed"] or counts["crashed"]:
        sys.exit(1)


if __name__ == "__main__":
    main()
