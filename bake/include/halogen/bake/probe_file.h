// Baked probes on disk, next to the level: `<level>.probes.json` (format "halogen-probes",
// version kProbeFileVersion), keyed by the content hash of everything the bake read (geometry,
// materials and textures, lights, suns, sky, probe positions, bake settings, the format
// version). The bake tool rebakes only when the hash differs; a file of another version or
// hash is stale. Writing goes through `<path>.partial` renamed into place, so an interrupted
// bake never leaves half a file (lightmaps below likewise). Used by tools/bake_level.cpp; the sandbox will read it when
// the renderer's IBL exists (issue 14).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "halogen/bake/lightmap.h"
#include "halogen/bake/probes.h"
#include "halogen/render/scene_asset.h"

namespace halogen::bake {

// 2: transparent surfaces let light through with their transmission (1: they were opaque).
constexpr int kProbeFileVersion = 3;

struct ProbeFile {
  uint64_t content_hash = 0;
  ProbeBakeSettings settings;
  double seconds = 0.0;  // how long the bake took
  std::vector<glm::vec3> positions;
  std::vector<Sh9> probes;  // one per position
};

// XXH3-64 of what a probe bake depends on.
uint64_t probe_content_hash(const render::SceneAsset& asset, const StaticLights& lights, std::span<const glm::vec3> positions,
                            const ProbeBakeSettings& settings);

// Throws bake::Error naming the path when it cannot be written; the old file, if any, stays.
void write_probe_file(const std::string& path, const ProbeFile& file);

// nullopt when the file is missing; throws bake::Error naming the path and the problem when
// it exists but is not a valid probe file of this version.
std::optional<ProbeFile> read_probe_file(const std::string& path);

// Lightmaps on disk: `<stem>.lightmap.json` (format "halogen-lightmap", the content hash, the
// settings, the layout: per chart its part, page, rectangle and triangles' corner UVs) and one
// RGBA half-float EXR per page, `<stem>.lightmap_<page>.exr` (RGB light, A sun occlusion). The
// pages are written first and the JSON last, each through a rename: the JSON is only there
// (with its hash) once every page it names is.
constexpr int kLightmapFileVersion = 3;  // as kProbeFileVersion

uint64_t lightmap_content_hash(const render::SceneAsset& asset, const StaticLights& lights, const LightmapSettings& settings);
void write_lightmap_files(const std::string& stem, const Lightmap& map, uint64_t content_hash, const LightmapSettings& settings);
// The content hash of `<stem>.lightmap.json`; nullopt when it is missing or unreadable.
std::optional<uint64_t> read_lightmap_hash(const std::string& stem);

// The hash as the file writes it (16 hex digits).
std::string hash_hex(uint64_t hash);

}  // namespace halogen::bake
