// load_gltf: real assets load whole; broken ones give a clear error or a documented fallback
// with a warning naming the file, and never crash.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "halogen/render/scene_asset.h"
#include "halogen/render/vk_check.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"

namespace halogen::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
// These files are broken on purpose to pin the lenient fallbacks; strict mode refuses them
// (tests/render/gltf_hostile_test.cpp).
const GltfOptions kLenient{true};

const std::string kHelmet = "gltf/FlightHelmet/FlightHelmet.gltf";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(testing::test_output_dir()) / "gltf" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

json helmet_json() { return json::parse(std::ifstream(render::asset_path(kHelmet))); }

// Writes `doc` next to copies of the helmet's buffer and textures (unless told otherwise).
std::string write_helmet_variant(const std::string& name, const json& doc, bool copy_buffer = true) {
  const fs::path dir = scratch(name);
  const fs::path src = fs::path(render::asset_path(kHelmet)).parent_path();
  for (const auto& e : fs::directory_iterator(src)) {
    if (e.path().extension() == ".gltf") continue;
    if (e.path().extension() == ".bin" && !copy_buffer) continue;
    fs::copy_file(e.path(), dir / e.path().filename());
  }
  const fs::path file = dir / "model.gltf";
  std::ofstream(file) << doc.dump();
  return file.string();
}

bool any_warning_contains(const SceneAsset& s, const std::string& what) {
  for (const std::string& w : s.warnings)
    if (w.find(what) != std::string::npos) return true;
  return false;
}

TEST(GltfLoader, FlightHelmetLoadsWithAllMeshesMaterialsAndTextures) {
  const SceneAsset s = load_gltf(render::asset_path(kHelmet));
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.meshes.size(), 6u);
  EXPECT_EQ(s.instances.size(), 6u);
  EXPECT_EQ(s.materials.size(), 6u);
  EXPECT_EQ(s.textures.size(), 15u);
  for (const TextureAsset& t : s.textures) {
    EXPECT_GE(t.image.width, 32u) << t.name;  // decoded, not the 8x8 fallback
    EXPECT_EQ(t.image.pixels.size(), std::size_t(t.image.width) * t.image.height * 4) << t.name;
  }
  EXPECT_TRUE(s.textures[s.materials[0].base_color_texture].srgb);
  EXPECT_FALSE(s.textures[s.materials[0].normal_texture].srgb);
  EXPECT_EQ(s.indices.size() % 3, 0u);
  for (uint32_t i : s.indices) ASSERT_LT(i, s.vertices.size());
  for (const Vertex& v : s.vertices) ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-3f);
}

TEST(GltfLoader, CornellBoxGlbLoadsAndGetsGeneratedTangents) {
  const SceneAsset s = load_gltf(render::asset_path("gltf/CornellBox/CornellBox.glb"));
  EXPECT_FALSE(s.meshes.empty());
  EXPECT_FALSE(s.instances.empty());
  for (const Vertex& v : s.vertices) {
    ASSERT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-3f);
    ASSERT_NEAR(glm::dot(glm::vec3(v.tangent), v.normal), 0.0f, 1e-3f);
  }
}

TEST(GltfLoader, MissingFileIsAnErrorNamingIt) {
  try {
    load_gltf("/nonexistent/model.gltf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.gltf"), std::string::npos) << e.what();
  }
}

TEST(GltfLoader, BrokenJsonIsAnErrorNamingTheFile) {
  const fs::path file = scratch("broken-json") / "model.gltf";
  std::ofstream(file) << "{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": [ {";
  try {
    load_gltf(file.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(GltfLoader, MissingBufferIsAnError) {
  const std::string file = write_helmet_variant("missing-buffer", helmet_json(), /*copy_buffer=*/false);
  EXPECT_THROW(load_gltf(file), Error);
}

TEST(GltfLoader, MissingTextureFallsBackToCheckerboardWithWarning) {
  json doc = helmet_json();
  doc["images"][0]["uri"] = "does-not-exist.png";
  const SceneAsset s = load_gltf(write_helmet_variant("missing-texture", doc), kLenient);
  EXPECT_TRUE(any_warning_contains(s, "does-not-exist.png")) << (s.warnings.empty() ? "" : s.warnings[0]);
  EXPECT_EQ(s.textures[0].image.width, 8u);  // the checkerboard
  EXPECT_EQ(s.meshes.size(), 6u);            // everything else still loads
}

TEST(GltfLoader, OutOfRangeAccessorSkipsOnlyThatPrimitive) {
  json doc = helmet_json();
  const int position = doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  doc["accessors"][position]["count"] = 100000000;
  const SceneAsset s = load_gltf(write_helmet_variant("bad-accessor", doc), kLenient);
  EXPECT_TRUE(any_warning_contains(s, "reads past the end")) << (s.warnings.empty() ? "" : s.warnings[0]);
  EXPECT_TRUE(s.meshes[0].primitives.empty());
  for (std::size_t m = 1; m < s.meshes.size(); ++m) EXPECT_EQ(s.meshes[m].primitives.size(), 1u);
}

TEST(GltfLoader, NoMaterialsGetsADefaultMaterial) {
  json doc = helmet_json();
  doc.erase("materials");
  for (auto& mesh : doc["meshes"])
    for (auto& prim : mesh["primitives"]) prim.erase("material");
  const SceneAsset s = load_gltf(write_helmet_variant("no-materials", doc), kLenient);
  EXPECT_TRUE(any_warning_contains(s, "no materials"));
  ASSERT_EQ(s.materials.size(), 1u);
  for (const MeshAsset& m : s.meshes)
    for (const PrimitiveAsset& p : m.primitives) EXPECT_EQ(p.material, 0u);
}

// A one-triangle glTF with its buffer inline (base64), positions given by the test.
std::string triangle_gltf(const std::string& name, const float (&positions)[9]) {
  static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = reinterpret_cast<const unsigned char*>(positions);
  std::string enc;
  for (std::size_t i = 0; i < sizeof positions; i += 3) {
    const uint32_t n = (bytes[i] << 16) | ((i + 1 < sizeof positions ? bytes[i + 1] : 0) << 8) |
                       (i + 2 < sizeof positions ? bytes[i + 2] : 0);
    enc += b64[(n >> 18) & 63];
    enc += b64[(n >> 12) & 63];
    enc += i + 1 < sizeof positions ? b64[(n >> 6) & 63] : '=';
    enc += i + 2 < sizeof positions ? b64[n & 63] : '=';
  }
  json doc = {{"asset", {{"version", "2.0"}}},
              {"scenes", {{{"nodes", {0}}}}},
              {"nodes", {{{"mesh", 0}}}},
              {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
              {"buffers", {{{"byteLength", sizeof positions}, {"uri", "data:application/octet-stream;base64," + enc}}}},
              {"bufferViews", {{{"buffer", 0}, {"byteLength", sizeof positions}}}},
              {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}}};
  const fs::path file = scratch(name) / "triangle.gltf";
  std::ofstream(file) << doc.dump();
  return file.string();
}

// A 1 x 1 m quad with TEXCOORD_1 (4 vertices, 2 triangles), its buffer inline (base64); `edit`
// changes the document before it is written (a broken attribute).
std::string lightmapped_quad_gltf(const std::string& name, const std::function<void(json&)>& edit = {}) {
  struct Data {
    float positions[12] = {0, 0, 0, 1, 0, 0, 1, 0, -1, 0, 0, -1};
    float uv1[8] = {0.25f, 0.5f, 0.75f, 0.5f, 0.75f, 0.0f, 0.25f, 0.0f};
    uint16_t indices[6] = {0, 1, 2, 0, 2, 3};
  } data;
  static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = reinterpret_cast<const unsigned char*>(&data);
  const std::size_t size = sizeof data;
  std::string enc;
  for (std::size_t i = 0; i < size; i += 3) {
    const uint32_t n = (bytes[i] << 16) | ((i + 1 < size ? bytes[i + 1] : 0) << 8) | (i + 2 < size ? bytes[i + 2] : 0);
    enc += b64[(n >> 18) & 63];
    enc += b64[(n >> 12) & 63];
    enc += i + 1 < size ? b64[(n >> 6) & 63] : '=';
    enc += i + 2 < size ? b64[n & 63] : '=';
  }
  json doc = {{"asset", {{"version", "2.0"}}},
              {"scenes", {{{"nodes", {0}}}}},
              {"nodes", {{{"mesh", 0}}}},
              {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_1", 1}}}, {"indices", 2}}}}}}},
              {"buffers", {{{"byteLength", size}, {"uri", "data:application/octet-stream;base64," + enc}}}},
              {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                               {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 32}},
                               {{"buffer", 0}, {"byteOffset", 80}, {"byteLength", 12}}}},
              {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"},
                              {"min", {0, 0, -1}}, {"max", {1, 0, 0}}},
                             {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
                             {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}}};
  if (edit) edit(doc);
  const fs::path file = scratch(name) / "quad.gltf";
  std::ofstream(file) << doc.dump();
  return file.string();
}

TEST(GltfLoader, TexCoord1IsReadAsThePrimitivesLightmapUvs) {
  const SceneAsset s = load_gltf(lightmapped_quad_gltf("uv1"));
  ASSERT_EQ(s.meshes.size(), 1u);
  const PrimitiveAsset& p = s.meshes[0].primitives.at(0);
  ASSERT_EQ(p.uv1.size(), 4u);
  EXPECT_EQ(p.uv1[0], glm::vec2(0.25f, 0.5f));
  EXPECT_EQ(p.uv1[2], glm::vec2(0.75f, 0.0f));
  const SceneAsset none = load_gltf(triangle_gltf("no-uv1", {0, 0, 0, 1, 0, 0, 0, 1, 0}), kLenient);
  EXPECT_TRUE(none.meshes[0].primitives[0].uv1.empty());
}

TEST(GltfLoader, ABrokenTexCoord1IsAnErrorNamingItOrWithLeniencyNoLightmapUvs) {
  const std::pair<const char*, std::function<void(json&)>> cases[] = {
      {"accessor format VEC2/5125 is not valid for TEXCOORD_1", [](json& d) { d["accessors"][1]["componentType"] = 5125; }},
      {"count 3 differs from the primitive's other attributes", [](json& d) { d["accessors"][1]["count"] = 3; }},
      {"/accessors/1: byteOffset 1000", [](json& d) { d["accessors"][1]["byteOffset"] = 1000; }},
  };
  int n = 0;
  for (const auto& [message, edit] : cases) {
    const std::string file = lightmapped_quad_gltf("bad-uv1-" + std::to_string(n++), edit);
    try {
      load_gltf(file);
      ADD_FAILURE() << "strict loading accepted: " << message;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
    const SceneAsset lenient = load_gltf(file, kLenient);
    EXPECT_TRUE(any_warning_contains(lenient, "attributes/TEXCOORD_1")) << message;
    ASSERT_EQ(lenient.meshes.size(), 1u) << message;
    for (const PrimitiveAsset& p : lenient.meshes[0].primitives) EXPECT_TRUE(p.uv1.empty()) << message;
  }
}

TEST(GltfLoader, TriangleWithoutNormalsGetsGeneratedOnes) {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const SceneAsset s = load_gltf(triangle_gltf("triangle", p), kLenient);
  ASSERT_EQ(s.vertices.size(), 3u);
  for (const Vertex& v : s.vertices) EXPECT_NEAR(v.normal.z, 1.0f, 1e-6f);
}

TEST(GltfLoader, NonFinitePositionsAreReplacedWithWarning) {
  const float p[9] = {0, 0, 0, NAN, 0, 0, 0, INFINITY, 0};
  const SceneAsset s = load_gltf(triangle_gltf("non-finite", p), kLenient);
  EXPECT_TRUE(any_warning_contains(s, "non-finite"));
  for (const Vertex& v : s.vertices) {
    EXPECT_TRUE(std::isfinite(v.position.x) && std::isfinite(v.position.y) && std::isfinite(v.position.z));
    EXPECT_TRUE(std::isfinite(v.normal.x) && std::isfinite(v.tangent.x));
  }
  EXPECT_TRUE(std::isfinite(s.world_bounds().max.x));
}


TEST(HostImage, ExrRoundTripKeepsFloatValuesAboveOne) {
  HostImage img;
  img.width = 4;
  img.height = 2;
  img.type = PixelType::f32;
  std::vector<float> values(4 * 2 * 4);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.25f * float(i);  // up to 7.75
  img.pixels.resize(values.size() * 4);
  std::memcpy(img.pixels.data(), values.data(), img.pixels.size());
  const std::string path = testing::test_output_dir() + "/host-image/values.exr";
  write_image(img, path);
  const HostImage back = read_image(path, PixelType::f32);
  ASSERT_EQ(back.width, 4u);
  ASSERT_EQ(back.pixels.size(), img.pixels.size());
  std::vector<float> got(values.size());
  std::memcpy(got.data(), back.pixels.data(), back.pixels.size());
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_NEAR(got[i], values[i], 1e-3f * values[i] + 1e-6f);
}

// Decal albedo keeps its colour under low coverage: no premultiplying on the way in or out.
TEST(HostImage, PngRoundTripKeepsStraightAlphaExactly) {
  HostImage img;
  img.width = 8;
  img.height = 1;
  for (uint32_t i = 0; i < 8; ++i)
    for (int c : {200, 120, 40, int(i * 36)}) img.pixels.push_back(std::byte(uint8_t(c)));
  const std::string path = testing::test_output_dir() + "/host-image/straight_alpha.png";
  write_image(img, path);
  const HostImage back = read_image(path);
  EXPECT_TRUE(back.pixels == img.pixels);
}

TEST(HostImage, WriteToUnwritablePathIsAClearError) {
  HostImage img;
  img.width = img.height = 1;
  img.pixels.resize(4);
  try {
    write_image(img, "/proc/halogen-nope/x.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/halogen-nope"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace halogen::render
