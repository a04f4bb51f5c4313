// The strict side of load_gltf() (gltf_loader.cpp): the GLB container split with precise length
// messages, URIs resolved inside the model's folder only, and a structural validation of the
// glTF JSON (references, offsets, overflow-safe bounds, the node forest) that reports what the
// Khronos glTF-Validator calls an error as a JSON pointer and a problem. Private to render/src.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace halogen::render::gltf {

// Deepest node hierarchy accepted (a root has depth 0): deeper is a validation error.
inline constexpr int kMaxNodeDepth = 256;
// How far from 1 the length of a normal, a tangent or a rotation may be (the glTF-Validator's).
inline constexpr float kUnitLengthTolerance = 0.00769f;

struct Problem {
  std::string pointer;  // JSON pointer into the document, e.g. /meshes/0/primitives/1/indices
  std::string what;
};

// The chunks of a GLB file. Every length error names the length, where it was read and what it
// should be (throws render::Error prefixed with the file).
struct GlbChunks {
  std::string json;
  std::size_t bin_offset = 0;  // into the file's bytes
  std::size_t bin_size = 0;
  bool has_bin = false;
};
GlbChunks split_glb(const std::vector<unsigned char>& bytes, const std::string& file);

// The file a relative URI names inside `dir` (percent-decoded, normalised, symlinks resolved),
// or nullopt with `why` when it is absolute, leaves the folder or cannot be resolved.
std::optional<std::filesystem::path> resolve_uri(const std::filesystem::path& dir, const std::string& uri,
                                                 std::string& why);

// Whether `file` (any spelling) lies inside `dir` once both are resolved, symlinks included.
bool inside_folder(const std::filesystem::path& dir, const std::filesystem::path& file);

// Structural errors of a parsed glTF document. `dir` is the model's folder (for external
// buffers' sizes); `glb_bin` the size of the GLB BIN chunk when there is one.
std::vector<Problem> validate(const nlohmann::json& doc, const std::filesystem::path& dir,
                              std::optional<std::size_t> glb_bin);

// The semantic rules (gltf_semantics.cpp): formats per use, usage conflicts, array lengths and
// ranges, declared extensions. Appends to `problems`; references must already be in range.
void check_semantics(const nlohmann::json& doc, std::vector<Problem>& problems);

// KHR_lights_punctual (gltf_lights_check.cpp): each light's type, colour, intensity, range and
// spot cone, and every node's reference to one; a light's problem names the nodes that use it.
void check_lights(const nlohmann::json& doc, std::vector<Problem>& problems);

}  // namespace halogen::render::gltf
