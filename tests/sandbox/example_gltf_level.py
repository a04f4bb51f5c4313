#!/usr/bin/env python3
"""The example glTF level (assets/levels/blockout.gltf and .bin) is what its generator writes,
and the Khronos glTF-Validator finds no error in it (the oracle the glTF loader's tests use).

    example_gltf_level.py GENERATOR VALIDATOR_DIR LEVELS_DIR SCRATCH_DIR
"""
import filecmp
import json
import os
import subprocess
import sys

generator, validator_dir, levels, scratch = sys.argv[1:5]
os.makedirs(scratch, exist_ok=True)
subprocess.run([sys.executable, generator, scratch], check=True)
failed = False
for name in ("blockout.gltf", "blockout.bin"):
    if not filecmp.cmp(os.path.join(scratch, name), os.path.join(levels, name), shallow=False):
        print(f"FAIL: {levels}/{name} differs from what {generator} writes: run it and commit the result")
        failed = True
out = subprocess.run(["node", os.path.join(validator_dir, "validate.mjs"), os.path.join(levels, "blockout.gltf")],
                     check=True, capture_output=True, text=True).stdout
report = json.loads(out.strip().splitlines()[-1])
print("glTF-Validator:", report)
if report["errors"] != 0:
    print(f"FAIL: the validator reports {report['errors']} errors: {report['first']}")
    failed = True
sys.exit(1 if failed else 0)
