#!/usr/bin/env python3
"""headless_outputs.py SANDBOX SCENE OUT: what README promises of a headless run, checked.

Runs halogen_sandbox headless on SCENE (a scene description with known lights, models and a sun)
for a few frames, once with the talk's lighting and once with --lighting tiled, and checks the
files it writes into OUT against each other and against the scene file:
  frame.json   the last frame's description: its lights are the scene's (type, radius, colour,
               intensity, position relative to the frame's origin), its sun is the scene's, its
               projection has the run's aspect ratio;
  stats.json   the last frame's statistics: one entry per light of frame.json, the extraction's
               counts equal to the lists in frame.json, pixels shaded the sum of the lights' lit
               pixels, lit-nothing the count of queried lights that lit no pixel, the passes the
               lighting method records (light_query or tiled_lights);
  summary.json frames, ticks (two 60 Hz ticks per 30 fps frame after the first), size, and a
               median GPU time for every pass stats.json lists, in its order;
  frame.png    the run's size.
Exits non-zero with every failed check named.
"""
import json
import math
import os
import struct
import subprocess
import sys

FRAMES, WIDTH, HEIGHT = 4, 200, 120
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
    return condition


def close(a, b, tol=1e-4):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def run(sandbox, scene, out, extra):
    cmd = [sandbox, "--headless", "--frames", str(FRAMES), "--width", str(WIDTH), "--height", str(HEIGHT),
           "--scene", scene, "--out", out, "--no-pipeline-cache"] + extra
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(done.stdout)
    if done.returncode != 0:
        print(f"FAIL: {' '.join(cmd)} exited {done.returncode}")
        sys.exit(1)
    files = {}
    for name in ("frame.json", "stats.json", "summary.json"):
        path = os.path.join(out, name)
        try:
            with open(path) as f:
                files[name] = json.load(f)
        except (OSError, ValueError) as e:
            print(f"FAIL: {path}: {e}")
            sys.exit(1)
    return files


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    check(head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is a PNG")
    return struct.unpack(">II", head[16:24])


def check_run(label, files, scene, out, method):
    frame, stats, summary = files["frame.json"], files["stats.json"], files["summary.json"]
    render, extraction = stats.get("render", {}), stats.get("extraction", {})
    where = f"[{label}]"
    # Schema: the keys README's users read.
    for key in ("frames", "ticks", "width", "height", "frame_ms_median", "pass_gpu_ms_median"):
        check(key in summary, f"{where} summary.json has '{key}'")
    for key in ("ticks", "extraction", "render"):
        check(key in stats, f"{where} stats.json has '{key}'")
    for key in ("objects", "objects_culled", "draw_parts", "lights", "lights_culled", "suns", "shadow_lists",
                "shadow_parts", "cascade_parts"):
        check(isinstance(extraction.get(key), int) and extraction.get(key) >= 0,
              f"{where} stats.json extraction.{key} is a count")
    for key in ("passes", "lights", "lights_submitted", "lights_lit_nothing", "pixels_shaded", "shadow_maps",
                "cascades", "sun_stencil", "sun_marked_pixels", "draws", "triangles", "frame_ms"):
        check(key in render, f"{where} stats.json render.{key} present")
    for key in ("origin", "view", "opaque", "suns", "sun_shadow", "lights", "shadow_lists", "decals", "ambient"):
        check(key in frame, f"{where} frame.json has '{key}'")
    if failures:
        return

    # Sizes and ticks.
    check(summary["frames"] == FRAMES, f"{where} summary frames {summary['frames']} == {FRAMES}")
    check(summary["width"] == WIDTH and summary["height"] == HEIGHT,
          f"{where} summary size {summary['width']}x{summary['height']} == {WIDTH}x{HEIGHT}")
    check(summary["ticks"] == 2 * (FRAMES - 1), f"{where} summary ticks {summary['ticks']} == 2 x ({FRAMES} - 1)")
    check(stats["ticks"] == summary["ticks"], f"{where} stats ticks {stats['ticks']} == summary ticks")
    check(summary["frame_ms_median"] > 0, f"{where} frame_ms_median > 0")
    check(png_size(os.path.join(out, "frame.png")) == (WIDTH, HEIGHT), f"{where} frame.png is {WIDTH}x{HEIGHT}")
    proj = frame["view"]["proj"]  # column-major: [0] is m[0][0], [5] is m[1][1]
    check(close(abs(proj[5] / proj[0]), WIDTH / HEIGHT), f"{where} frame.json projection aspect {abs(proj[5] / proj[0])} == {WIDTH / HEIGHT}")

    # Passes: summary lists a median for each pass of stats, in the same order.
    names = [p["name"] for p in render["passes"]]
    check(list(summary["pass_gpu_ms_median"].keys()) == names,
          f"{where} summary passes {list(summary['pass_gpu_ms_median'].keys())} == stats passes {names}")
    check(len(set(names)) == len(names), f"{where} pass names are unique")
    recorded = {p["name"] for p in render["passes"] if p["recorded"]}
    for p in render["passes"]:
        check(p["gpu_ms"] >= 0, f"{where} pass {p['name']} gpu_ms >= 0")
        check(not (p["recorded"] and p["culled"]), f"{where} pass {p['name']} not both recorded and culled")
    check({"geometry", "lighting", "output"} <= recorded, f"{where} geometry, lighting, output recorded: {sorted(recorded)}")
    check(("light_query" in recorded) == (method == "stencil_volumes"), f"{where} light_query recorded iff stencil volumes")
    check(("tiled_lights" in recorded) == (method == "tiled"), f"{where} tiled_lights recorded iff tiled")

    # Lights: the frame's are the scene's, and stats has one entry per frame light.
    origin = frame["origin"]
    scene_lights = sorted(scene["lights"], key=lambda l: l["radius"])
    frame_lights = sorted(frame["lights"], key=lambda l: l["radius"])
    check(len(frame_lights) == len(scene_lights), f"{where} frame.json has the scene's {len(scene_lights)} lights")
    for s, f in zip(scene_lights, frame_lights):
        check(f["type"] == s["type"], f"{where} light type {f['type']} == {s['type']}")
        check(close(f["radius"], s["radius"]) and close(f["intensity"], s["intensity"]),
              f"{where} light radius/intensity {f['radius']}/{f['intensity']} == {s['radius']}/{s['intensity']}")
        check(all(close(a, b) for a, b in zip(f["color"], s["color"])), f"{where} light colour {f['color']} == {s['color']}")
        world = [f["position"][i] + origin[i] for i in range(3)]
        check(all(close(a, b, 1e-3) for a, b in zip(world, s["position"])),
              f"{where} light position {world} (origin added) == {s['position']}")
        check(f["cast_shadows"] == s.get("cast_shadows", False), f"{where} light cast_shadows")
    check(render["lights_submitted"] == len(frame["lights"]) == len(render["lights"]),
          f"{where} lights_submitted {render['lights_submitted']} == frame lights == stats lights")
    check(extraction["lights"] - extraction["lights_culled"] == len(frame["lights"]),
          f"{where} extraction lights - culled == frame lights")
    queried = [l for l in render["lights"] if l["queried"]]
    check(len(queried) == (len(render["lights"]) if method == "stencil_volumes" else 0),
          f"{where} lights queried only by stencil volumes")
    check(render["pixels_shaded"] == sum(l["lit_pixels"] for l in queried),
          f"{where} pixels_shaded {render['pixels_shaded']} == sum of the lights' lit pixels")
    check(render["lights_lit_nothing"] == sum(1 for l in queried if l["lit_pixels"] == 0),
          f"{where} lights_lit_nothing == queried lights with no lit pixel")
    if method == "stencil_volumes":
        check(all(l["lit_pixels"] > 0 for l in queried), f"{where} every light of the room lights pixels")
        check(render["shadow_maps"] == sum(1 for l in render["lights"] if l["shadowed"]) == len(frame["shadow_lists"]),
              f"{where} shadow maps == shadowed lights == frame shadow lists")

    # The extraction's counts are the frame's lists.
    check(extraction["suns"] == len(frame["suns"]) == len(scene.get("suns", [])), f"{where} suns: extraction == frame == scene")
    for fs, ss in zip(frame["suns"], scene.get("suns", [])):
        n = math.sqrt(sum(c * c for c in ss["direction"]))
        check(all(close(a, b / n, 1e-3) for a, b in zip(fs["direction"], ss["direction"])), f"{where} sun direction")
        check(close(fs["intensity"], ss["intensity"]), f"{where} sun intensity")
    check(extraction["shadow_lists"] == len(frame["shadow_lists"]), f"{where} extraction shadow_lists == frame")
    check(extraction["shadow_parts"] == sum(l["parts"] for l in frame["shadow_lists"]), f"{where} shadow parts == frame")
    check(extraction["cascade_parts"] == sum(c["parts"] for c in frame["sun_shadow"]["cascades"]), f"{where} cascade parts == frame")
    check(extraction["draw_parts"] == len(frame["opaque"]), f"{where} extraction draw_parts {extraction['draw_parts']} == frame opaque {len(frame['opaque'])}")
    check(extraction["objects"] - extraction["objects_culled"] > 0, f"{where} some objects drawn")
    check(render["draws"] >= len(frame["opaque"]), f"{where} draws {render['draws']} >= frame opaque draws")
    check(render["sun_stencil"] == (len(frame["suns"]) > 0), f"{where} sun pre-pass ran iff the frame has a sun")


def main():
    sandbox, scene_path, out = sys.argv[1:4]
    with open(scene_path) as f:
        scene = json.load(f)
    for method in ("stencil_volumes", "tiled"):
        out_dir = os.path.join(out, method)
        files = run(sandbox, scene_path, out_dir, ["--lighting", method])
        check_run(method, files, scene, out_dir, method)
    for f in failures:
        print("FAIL:", f)
    if failures:
        sys.exit(1)
    print(f"PASS: frame.json, stats.json, summary.json and frame.png of {FRAMES} frames agree, for both methods")


if __name__ == "__main__":
    main()
