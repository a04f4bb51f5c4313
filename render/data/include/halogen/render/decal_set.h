// DecalSet: the kinds of decal a level can spawn (bullet holes, posters, cracks, stains), as
// loaded from a JSON description (docs/RENDERING.md, "Decal sets"). Every kind has an albedo image
// (colour + coverage in alpha) and optionally a tangent-space normal map; all images of a set
// have one size, so the renderer keeps them as layers of two array textures. A Decal's
// `material` is the index of its kind.
#pragma once

#include <string>
#include <vector>

#include "halogen/render/host_image.h"

namespace halogen::render {

struct DecalKind {
  std::string name;
  HostImage albedo;  // RGBA8, sRGB colour, alpha = coverage (0: the surface shows through)
  HostImage normal;  // RGBA8, linear, tangent-space normal * 0.5 + 0.5; empty: surface normal kept
  float normal_strength = 1.0f;  // scales the normal map's tilt (0..4)
  // Specular: a kind either keeps the surface's (false) or replaces power and intensity under
  // its coverage.
  bool writes_specular = false;
  float spec_power = 16.0f;      // 1..kMaxSpecPower
  float spec_intensity = 0.04f;  // 0..1
  // Angle fade, degrees between the surface normal and the decal's projection axis: full
  // opacity up to `fade_start`, none from `fade_end` (no stretching on grazing surfaces).
  float fade_start_degrees = 60.0f;
  float fade_end_degrees = 80.0f;
};

struct DecalSet {
  std::vector<DecalKind> kinds;
  uint32_t size = 0;  // width and height of every image of the set
  int find(const std::string& name) const;  // index of the kind called `name`, or -1
};

// Loads the decal set described by the JSON file at `path`; image paths in it are relative to
// the file. Throws render::Error naming the file (and the kind, key or image) and the problem:
// missing or unreadable files, malformed JSON, unknown keys, images of different sizes,
// values out of range.
DecalSet load_decal_set(const std::string& path);

}  // namespace halogen::render
