// Hostile glTF files (issue 25): URIs that leave the model's folder, node graphs that are not a
// forest, bounds that overflow, versions and extensions Halogen cannot honour, dangling
// indices, broken GLB containers. Strict mode (the default) refuses each with the file, the
// JSON pointer and the problem; lenient mode loads what it can, quickly and without reading
// outside the folder. No GPU needed. Label `hostile`.
#include <chrono>
#include <functional>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "halogen/render/scene_asset.h"
#include "halogen/render/error.h"

namespace halogen::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class Folder {
 public:
  Folder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() / ("halogen_gltf_hostile." + std::to_string(::getpid())) / info->name();
    fs::remove_all(root_);
    fs::create_directories(root_ / "model");
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(root_, ec);
    fs::remove(root_.parent_path(), ec);
  }
  fs::path root() const { return root_; }
  fs::path model_dir() const { return root_ / "model"; }
  std::string write(const fs::path& rel, const std::string& bytes) const {
    const fs::path p = root_ / rel;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }

 private:
  fs::path root_;
};

std::string base64(const std::vector<unsigned char>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const unsigned v = in[i] << 16 | (i + 1 < in.size() ? in[i + 1] << 8 : 0) | (i + 2 < in.size() ? in[i + 2] : 0);
    out += t[v >> 18 & 63];
    out += t[v >> 12 & 63];
    out += i + 1 < in.size() ? t[v >> 6 & 63] : '=';
    out += i + 2 < in.size() ? t[v & 63] : '=';
  }
  return out;
}

// One triangle: 3 float positions and 3 ushort indices (padded to 44 bytes), in one buffer.
std::vector<unsigned char> triangle_bytes() {
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t idx[4] = {0, 1, 2, 0};
  std::vector<unsigned char> b(44);
  std::memcpy(b.data(), pos, 36);
  std::memcpy(b.data() + 36, idx, 8);
  return b;
}

json triangle(bool embedded = true) {
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"material", 0}}}}}}},
      {"materials", {{{"name", "grey"}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
        {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}, {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}}}},
      {"buffers", {{{"byteLength", 44}}}},
  };
  if (embedded) doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(triangle_bytes());
  return doc;
}

// The message of the render::Error load_gltf throws, or "" when it loads.
std::string refusal(const std::string& path, GltfOptions options = {}) {
  try {
    load_gltf(path, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REFUSED(path, pointer, text)                                                    \
  do {                                                                                         \
    const std::string message = refusal(path);                                                 \
    EXPECT_NE(message.find("glTF '" + std::string(path) + "': " + (pointer) + ": "), std::string::npos) \
        << message;                                                                            \
    EXPECT_NE(message.find(text), std::string::npos) << message;                               \
  } while (0)

double seconds_to_load_leniently(const std::string& path, SceneAsset* out = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  SceneAsset a = load_gltf(path, GltfOptions{true});
  if (out) *out = std::move(a);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(HostileGltf, TheTriangleLoadsStrictlyWithoutWarnings) {
  Folder f;
  const std::string path = f.write("model/t.gltf", triangle().dump());
  const SceneAsset a = load_gltf(path);
  EXPECT_EQ(a.instances.size(), 1u);
  EXPECT_TRUE(a.warnings.empty()) << a.warnings[0];
}

// --- URIs -----------------------------------------------------------------------------------

TEST(HostileGltf, AnImageUriLeavingTheModelFolderIsRefusedAndNeverRead) {
  Folder f;
  f.write("secret.png", "not an image, and outside the model's folder");
  json doc = triangle();
  doc["images"] = {{{"uri", "../secret.png"}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"][0]["pbrMetallicRoughness"] = {{"baseColorTexture", {{"index", 0}}}};
  const std::string path = f.write("model/t.gltf", doc.dump());
  EXPECT_REFUSED(path, "/images/0/uri", "'../secret.png' leaves the model's folder");
  SceneAsset a;
  seconds_to_load_leniently(path, &a);
  bool decode_tried = false;  // a read file would have failed to decode with its name
  for (const std::string& w : a.warnings) decode_tried = decode_tried || w.find("decode") != std::string::npos;
  EXPECT_FALSE(decode_tried);
  bool fell_back = false;
  for (const std::string& w : a.warnings) fell_back = fell_back || w.find("using a checkerboard") != std::string::npos;
  EXPECT_TRUE(fell_back);
}

TEST(HostileGltf, ASymlinkOutOfTheFolderAndAnAbsolutePathAreRefused) {
  Folder f;
  f.write("outside.bin", std::string(reinterpret_cast<const char*>(triangle_bytes().data()), 44));
  fs::create_symlink(f.root() / "outside.bin", f.model_dir() / "link.bin");
  json doc = triangle(false);
  doc["buffers"][0]["uri"] = "link.bin";
  const std::string path = f.write("model/t.gltf", doc.dump());
  EXPECT_REFUSED(path, "/buffers/0/uri", "'link.bin' leaves the model's folder (after normalising, symlinks included)");
  doc["buffers"][0]["uri"] = (f.root() / "outside.bin").string();
  const std::string absolute = f.write("model/a.gltf", doc.dump());
  EXPECT_REFUSED(absolute, "/buffers/0/uri", "is an absolute path");
  doc["buffers"][0]["uri"] = "sub/%2E%2E/%2E%2E/outside.bin";  // percent-encoded ".."
  const std::string encoded = f.write("model/e.gltf", doc.dump());
  EXPECT_REFUSED(encoded, "/buffers/0/uri", "leaves the model's folder");
}

TEST(HostileGltf, NothingIsReadFromTheWorkingDirectory) {
  Folder f;
  f.write("cwd_only.bin", std::string(reinterpret_cast<const char*>(triangle_bytes().data()), 44));
  json doc = triangle(false);
  doc["buffers"][0]["uri"] = "cwd_only.bin";
  const std::string path = f.write("model/t.gltf", doc.dump());
  const fs::path before = fs::current_path();
  fs::current_path(f.root());  // the file is in the working directory, not the model's folder
  const std::string strict = refusal(path);
  const std::string lenient = refusal(path, GltfOptions{true});
  fs::current_path(before);
  EXPECT_NE(strict.find("/buffers/0/uri: 'cwd_only.bin' cannot be read"), std::string::npos) << strict;
  EXPECT_NE(lenient, "") << "the buffer was found in the working directory";
}

// --- the node graph ------------------------------------------------------------------------------

TEST(HostileGltf, ACycleIsRefusedNamingTheNodeAndLenientModeDrawsEachNodeOnce) {
  Folder f;
  json doc = triangle();
  doc["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"mesh", 0}, {"children", {2}}}, {{"mesh", 0}, {"children", {1}}}};
  const std::string path = f.write("model/t.gltf", doc.dump());
  EXPECT_REFUSED(path, "/nodes/2/children/0", "node 1 already has parent node 0");
  SceneAsset a;
  EXPECT_LT(seconds_to_load_leniently(path, &a), 2.0);
  EXPECT_EQ(a.instances.size(), 3u);
}

TEST(HostileGltf, ANodeListingItselfTwiceIsRefusedAndNeverGrowsExponentially) {
  Folder f;
  json doc = triangle();
  doc["nodes"] = {{{"mesh", 0}, {"children", {0, 0}}}};
  const std::string path = f.write("model/t.gltf", doc.dump());
  EXPECT_REFUSED(path, "/nodes/0/children/0", "node 0 is its own child");
  SceneAsset a;
  EXPECT_LT(seconds_to_load_leniently(path, &a), 2.0);
  EXPECT_EQ(a.instances.size(), 1u);
}

TEST(HostileGltf, TwoParentsAreRefused) {
  Folder f;
  json doc = triangle();
  doc["nodes"] = {{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}};
  doc["scenes"][0]["nodes"] = {0, 1};
  const std::string path = f.write("model/t.gltf", doc.dump());
  EXPECT_REFUSED(path, "/nodes/1/children/0", "node 2 already has parent node 0 (the node graph must be a forest)");
}

TEST(HostileGltf, AChainDeeperThanTheLimitIsRefusedNamingTheNodeAndWarnedInLenientMode) {
  Folder f;
  json doc = triangle();
  json nodes = json::array();
  for (int i = 0; i < 300; ++i) nodes.push_back(i + 1 < 300 ? json{{"children", {i + 1}}} : json{{"mesh", 0}});
  doc["nodes"] = nodes;
  const std::string path = f.write("model/t.gltf", doc.dump());
  EXPECT_REFUSED(path, "/nodes/257", "node 257 is deeper than 256 levels");
  SceneAsset a;
  seconds_to_load_leniently(path, &a);
  EXPECT_TRUE(a.instances.empty());
  bool named = false;
  for (const std::string& w : a.warnings) named = named || w.find("node 257 is deeper than 256 levels") != std::string::npos;
  EXPECT_TRUE(named);
}

// --- bounds, indices, versions -----------------------------------------------------------------

TEST(HostileGltf, AnAccessorOffsetNear2To64IsRefusedNotWrapped) {
  Folder f;
  json doc = triangle();
  doc["accessors"][0]["byteOffset"] = 18446744073709551612ull;
  const std::string path = f.write("model/t.gltf", doc.dump());
  EXPECT_REFUSED(path, "/accessors/0", "is past the end of bufferView 0");
  SceneAsset a;
  seconds_to_load_leniently(path, &a);  // under ASan: no out-of-bounds read
  ASSERT_EQ(a.meshes.size(), 1u);
  EXPECT_TRUE(a.meshes[0].primitives.empty());
  doc = triangle();
  doc["accessors"][0]["count"] = 6148914691236517206ull;  // stride * (count - 1) wraps to 0
  EXPECT_REFUSED(f.write("model/c.gltf", doc.dump()), "/accessors/0", "is past the end of bufferView 0");
}

// Found by the glTF fuzzer (tests/fuzz/regressions/gltf/signed-indices.glb): lenient mode cast
// a SHORT index of -1 to an index (undefined behaviour, a wild vertex in Release).
TEST(HostileGltf, SignedIndicesAreRefusedStrictlyAndDroppedLenientlyNeverCastToAnIndex) {
  Folder f;
  json doc = triangle();
  std::vector<unsigned char> bytes = triangle_bytes();
  const int16_t idx[3] = {0, -1, 2};
  std::memcpy(bytes.data() + 36, idx, 6);
  doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bytes);
  doc["accessors"][1]["componentType"] = 5122;  // SHORT
  const std::string path = f.write("model/t.gltf", doc.dump());
  EXPECT_REFUSED(path, "/meshes/0/primitives/0/indices", "indices must be SCALAR unsigned byte, short or int");
  SceneAsset a;
  seconds_to_load_leniently(path, &a);  // under UBSan: no float-to-unsigned overflow
  ASSERT_EQ(a.meshes.size(), 1u);
  EXPECT_TRUE(a.meshes[0].primitives.empty());
  bool named = false;
  for (const std::string& w : a.warnings)
    named = named || w.find("index accessor 1 is not an unsigned integer scalar (component type 5122)") != std::string::npos;
  EXPECT_TRUE(named) << (a.warnings.empty() ? std::string("no warning") : a.warnings[0]);
}

// Found by the glTF fuzzer (tests/fuzz/regressions/gltf/short-data-uri.gltf): a comma before
// index 7 made the base64 check throw std::out_of_range past the loader, in both modes.
TEST(HostileGltf, ADataUriTooShortToSayBase64IsRefusedNotThrownPastTheLoader) {
  Folder f;
  for (const char* uri : {"data:4,AAAA", "data:,", "data:;base64"}) {
    SCOPED_TRACE(uri);
    json doc = triangle();
    doc["buffers"][0]["uri"] = uri;
    const std::string path = f.write("model/t.gltf", doc.dump());
    EXPECT_REFUSED(path, "/buffers/0/uri", "data URI is not base64");
    try {
      load_gltf(path, GltfOptions{true});  // lenient: the buffer is dropped or the file refused
    } catch (const Error&) {
    }
  }
}

TEST(HostileGltf, WhatTheValidatorCallsAnErrorIsRefusedNamingThePointer) {
  Folder f;
  struct Case {
    const char* name;
    std::function<void(json&)> edit;
    const char* pointer;
    const char* text;
  };
  const std::vector<Case> cases = {
      {"version3", [](json& d) { d["asset"]["version"] = "3.0"; }, "/asset/version", "glTF 3.0 is not supported"},
      {"required", [](json& d) { d["extensionsUsed"] = {"EXT_unknown"}; d["extensionsRequired"] = {"EXT_unknown"}; },
       "/extensionsRequired/0", "required extension \"EXT_unknown\" is not supported by Halogen"},
      {"material", [](json& d) { d["meshes"][0]["primitives"][0]["material"] = 7; },
       "/meshes/0/primitives/0/material", "index 7 does not exist (materials has 1)"},
      {"mesh", [](json& d) { d["nodes"][0]["mesh"] = 3; }, "/nodes/0/mesh", "index 3 does not exist (meshes has 1)"},
      {"source", [](json& d) { d["textures"] = {{{"source", 2}}}; }, "/textures/0/source",
       "index 2 does not exist (images has 0)"},
      {"negative", [](json& d) { d["bufferViews"][1]["byteOffset"] = -4; }, "/bufferViews/1/byteOffset",
       "must be >= 0 (got -4)"},
      {"attribute", [](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 9; },
       "/meshes/0/primitives/0/attributes/NORMAL", "index 9 does not exist"},
      {"index_oob", [](json& d) { d["accessors"][0]["count"] = 2; }, "/meshes/0/primitives/0/indices",
       "an index is out of range of the 2 vertices"},
  };
  for (const Case& c : cases) {
    json doc = triangle();
    c.edit(doc);
    const std::string path = f.write(std::string("model/") + c.name + ".gltf", doc.dump());
    SCOPED_TRACE(c.name);
    EXPECT_REFUSED(path, c.pointer, c.text);
    EXPECT_NO_THROW(load_gltf(path, GltfOptions{true}));
  }
}

// --- GLB -------------------------------------------------------------------------------------

// A GLB of the JSON and BIN chunk (none when `bin` is empty, unless `empty_bin_chunk`), with
// the header's version and its total length off by `length_delta`.
std::string glb(const std::string& json_text, const std::vector<unsigned char>& bin, uint32_t version = 2,
                int length_delta = 0, bool empty_bin_chunk = false) {
  std::string j = json_text;
  while (j.size() % 4) j += ' ';
  std::vector<unsigned char> b = bin;
  while (b.size() % 4) b.push_back(0);
  auto u32 = [](std::string& s, uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  std::string out = "glTF";
  u32(out, version);
  const bool bin_chunk = !bin.empty() || empty_bin_chunk;
  u32(out, static_cast<uint32_t>(12 + 8 + j.size() + (bin_chunk ? 8 + b.size() : 0) + length_delta));
  u32(out, static_cast<uint32_t>(j.size()));
  u32(out, 0x4E4F534A);
  out += j;
  if (bin_chunk) {
    u32(out, static_cast<uint32_t>(b.size()));
    u32(out, 0x004E4942);
    out.append(reinterpret_cast<const char*>(b.data()), b.size());
  }
  return out;
}

TEST(HostileGltf, GlbLengthErrorsSayWhichLengthAndWhatItShouldBe) {
  Folder f;
  const std::string text = triangle(false).dump();
  const std::string good = f.write("model/good.glb", glb(text, triangle_bytes()));
  EXPECT_NO_THROW(load_gltf(good));
  const std::string v1 = f.write("model/v1.glb", glb(text, triangle_bytes(), 1));
  EXPECT_NE(refusal(v1).find("GLB version 1 is not supported (Halogen reads GLB version 2)"), std::string::npos)
      << refusal(v1);
  const std::string longer = f.write("model/long.glb", glb(text, triangle_bytes(), 2, 8));
  EXPECT_NE(refusal(longer).find("GLB header length is " + std::to_string(fs::file_size(longer) + 8) +
                                 " bytes, the file has " + std::to_string(fs::file_size(longer))),
            std::string::npos)
      << refusal(longer);
  std::string cut = glb(text, triangle_bytes());
  cut.resize(cut.size() - 8);
  const uint32_t n = static_cast<uint32_t>(cut.size());
  std::memcpy(cut.data() + 8, &n, 4);
  const std::string truncated = f.write("model/cut.glb", cut);
  EXPECT_NE(refusal(truncated).find("GLB BIN chunk at byte"), std::string::npos) << refusal(truncated);
  EXPECT_NE(refusal(truncated).find("has length 44, but only 36 bytes follow its header"), std::string::npos)
      << refusal(truncated);
  const std::string empty_bin = f.write("model/empty.glb", glb(text, {}, 2, 0, true));
  EXPECT_NE(refusal(empty_bin).find("is empty (length 0)"), std::string::npos) << refusal(empty_bin);
}

TEST(HostileGltf, TheSampleAssetsLoadStrictly) {
  for (const char* model : {"CornellBox/CornellBox.glb", "FlightHelmet/FlightHelmet.gltf", "Fox/Fox.glb",
                            "SimpleSkin/SimpleSkin.gltf"}) {
    SCOPED_TRACE(model);
    EXPECT_NO_THROW(load_gltf(std::string(HALOGEN_ASSET_DIR) + "/gltf/" + model));
  }
}

}  // namespace
}  // namespace halogen::render
