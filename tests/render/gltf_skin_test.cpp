// load_gltf with skins and animations: the Fox and SimpleSkin load whole; deliberately broken
// copies (written at test time next to the originals' data) load with a warning naming the
// file and the problem, and the documented fallback, never a crash.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "halogen/render/scene_asset.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"

namespace halogen::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
// These files are broken on purpose to pin the lenient fallbacks; strict mode refuses them
// (tests/render/gltf_hostile_test.cpp).
const GltfOptions kLenient{true};

const std::string kSimpleSkin = "gltf/SimpleSkin/SimpleSkin.gltf";
const std::string kFox = "gltf/Fox/Fox.glb";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(testing::test_output_dir()) / "gltf_skin" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<uint8_t> decode_base64(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<uint8_t> out;
  uint32_t bits = 0;
  int n = 0;
  for (char c : s) {
    const int v = value(c);
    if (v < 0) continue;  // '=' padding
    bits = (bits << 6) | uint32_t(v);
    n += 6;
    if (n >= 8) {
      n -= 8;
      out.push_back(uint8_t(bits >> n));
    }
  }
  return out;
}

// SimpleSkin as JSON plus its (data-URI) buffers decoded, so tests can corrupt either.
struct SimpleSkin {
  json doc;
  std::vector<std::vector<uint8_t>> buffers;

  SimpleSkin() {
    doc = json::parse(std::ifstream(render::asset_path(kSimpleSkin)));
    for (const json& b : doc["buffers"]) {
      const std::string uri = b["uri"];
      buffers.push_back(decode_base64(uri.substr(uri.find(',') + 1)));
    }
  }
  template <class T>
  void set(std::size_t buffer, std::size_t byte_offset, T value) {
    std::memcpy(buffers.at(buffer).data() + byte_offset, &value, sizeof value);
  }
  // Writes the glTF with each buffer as an external .bin file; returns its path.
  std::string write(const std::string& name) {
    const fs::path dir = scratch(name);
    for (std::size_t i = 0; i < buffers.size(); ++i) {
      const std::string file = "buffer" + std::to_string(i) + ".bin";
      std::ofstream(dir / file, std::ios::binary)
          .write(reinterpret_cast<const char*>(buffers[i].data()), std::streamsize(buffers[i].size()));
      doc["buffers"][i]["uri"] = file;
      doc["buffers"][i]["byteLength"] = buffers[i].size();
    }
    const fs::path file = dir / "model.gltf";
    std::ofstream(file) << doc.dump();
    return file.string();
  }
};
// SimpleSkin's data: buffer 1 holds JOINTS_0 (u16 x 4 at stride 16) and WEIGHTS_0 (float x 4
// from byte 160); buffer 3 holds the 12 key times (from 0) and rotations (vec4 from byte 48).
constexpr std::size_t kWeights = 160;
constexpr std::size_t kRotations = 48;

// The Fox's GLB with its JSON chunk replaced by `doc` (the binary chunk kept).
std::string write_fox_variant(const std::string& name, const std::function<void(json&)>& edit) {
  std::ifstream in(render::asset_path(kFox), std::ios::binary);
  std::vector<char> glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  uint32_t json_length;
  std::memcpy(&json_length, glb.data() + 12, 4);
  json doc = json::parse(std::string(glb.data() + 20, json_length));
  edit(doc);
  std::string text = doc.dump();
  while (text.size() % 4) text += ' ';
  std::vector<char> out(glb.begin(), glb.begin() + 12);
  const auto put32 = [&](uint32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);
    out.insert(out.end(), b, b + 4);
  };
  put32(uint32_t(text.size()));
  put32(0x4E4F534A);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  out.insert(out.end(), glb.begin() + 20 + json_length, glb.end());
  const uint32_t total = uint32_t(out.size());
  std::memcpy(out.data() + 8, &total, 4);
  const fs::path file = scratch(name) / "fox.glb";
  std::ofstream(file, std::ios::binary).write(out.data(), std::streamsize(out.size()));
  return file.string();
}

bool warned(const SceneAsset& s, const std::string& what) {
  for (const std::string& w : s.warnings)
    if (w.find(what) != std::string::npos && w.find(s.source) != std::string::npos) return true;
  return false;
}

std::string all_warnings(const SceneAsset& s) {
  std::string out;
  for (const std::string& w : s.warnings) out += w + "\n";
  return out;
}

// SimpleSkin has no materials; that warning is not the subject here.
bool only_material_warning(const SceneAsset& s) {
  for (const std::string& w : s.warnings)
    if (w.find("no materials") == std::string::npos) return false;
  return true;
}

void expect_unit_weights(const SceneAsset& s) {
  for (const SkinVertex& v : s.skin_vertices) {
    ASSERT_NEAR(v.weights.x + v.weights.y + v.weights.z + v.weights.w, 1.0f, 1e-6f);
    for (int k = 0; k < 4; ++k) ASSERT_GE(v.weights[k], 0.0f);
  }
}

TEST(GltfSkin, FoxLoadsItsSkeletonSkinInfluencesAndThreeClips) {
  const SceneAsset s = load_gltf(render::asset_path(kFox));
  EXPECT_TRUE(s.warnings.empty()) << all_warnings(s);
  ASSERT_EQ(s.skins.size(), 1u);
  EXPECT_EQ(s.skins[0].joints.size(), 24u);
  EXPECT_EQ(s.skins[0].inverse_bind.size(), 24u);
  EXPECT_EQ(s.nodes.size(), 25u);  // 24 joints and the "root" node above them
  for (std::size_t i = 0; i < s.nodes.size(); ++i) EXPECT_LT(s.nodes[i].parent, int32_t(i)) << "parents come first";
  ASSERT_EQ(s.instances.size(), 1u);
  EXPECT_EQ(s.instances[0].skin, 0);
  EXPECT_EQ(s.instances[0].world, glm::mat4(1.0f));
  ASSERT_EQ(s.meshes.size(), 1u);
  const PrimitiveAsset& p = s.meshes[0].primitives.at(0);
  EXPECT_EQ(p.vertex_count, 1728u);
  EXPECT_EQ(p.skin_first, 0);
  EXPECT_EQ(s.skin_vertices.size(), 1728u);
  expect_unit_weights(s);
  for (const SkinVertex& v : s.skin_vertices)
    for (int k = 0; k < 4; ++k) ASSERT_LT(v.joints[k], 24u);
  ASSERT_EQ(s.animations.size(), 3u);
  EXPECT_EQ(s.animations[0].name, "Survey");
  EXPECT_EQ(s.animations[1].name, "Walk");
  EXPECT_EQ(s.animations[2].name, "Run");
  for (const AnimationAsset& a : s.animations) {
    EXPECT_GT(a.duration, 0.5f) << a.name;
    EXPECT_FALSE(a.channels.empty()) << a.name;
    for (const AnimationChannel& c : a.channels) EXPECT_LT(c.node, s.nodes.size());
  }
  // The Fox's bind pose is its rest pose: the skinned rest bounds are the file's POSITION bounds.
  EXPECT_NEAR(p.bounds.min.y, -0.1217f, 1e-2f);
  EXPECT_NEAR(p.bounds.max.y, 78.907f, 1e-2f);
  EXPECT_NEAR(p.bounds.min.z, -88.095f, 1e-2f);
}

TEST(GltfSkin, SimpleSkinLoadsAndItsBoundsAreTheRestPoseAsSkinned) {
  const SceneAsset s = load_gltf(render::asset_path(kSimpleSkin));
  EXPECT_TRUE(only_material_warning(s)) << all_warnings(s);
  ASSERT_EQ(s.skins.size(), 1u);
  EXPECT_EQ(s.nodes.size(), 3u);  // the mesh node is the joints' parent
  ASSERT_EQ(s.animations.size(), 1u);
  ASSERT_EQ(s.animations[0].channels.size(), 1u);
  EXPECT_EQ(s.animations[0].channels[0].path, AnimationPath::rotation);
  EXPECT_FLOAT_EQ(s.animations[0].duration, 5.5f);
  expect_unit_weights(s);
  // Inverse bind matrices translate by (-0.5, -1, 0) and the joints sit at y = 1: the strip is
  // drawn centred on x = 0, not where its POSITIONs are (x in [0, 1]).
  const Bounds& b = s.meshes[0].primitives[0].bounds;
  EXPECT_NEAR(b.min.x, -0.5f, 1e-6f);
  EXPECT_NEAR(b.max.x, 0.5f, 1e-6f);
  EXPECT_NEAR(b.max.y, 2.0f, 1e-6f);
}

TEST(GltfSkin, UnnormalisedIntegerAndEightInfluenceWeightsKeepTheFourLargestSummingToOne) {
  SimpleSkin m;
  // Vertex 0: float weights summing to 0.4; vertex 1: JOINTS_1 adds four more influences.
  m.set<float>(1, kWeights + 0, 0.2f);
  m.set<float>(1, kWeights + 4, 0.2f);
  json& doc = m.doc;
  // u8 normalized weights for JOINTS_1/WEIGHTS_1, appended as a new buffer.
  std::vector<uint8_t> extra(10 * 4 * 2, 0);
  for (int v = 0; v < 10; ++v) extra[std::size_t(v) * 4] = 1;  // JOINTS_1.x = 1 everywhere
  extra[40 + 0] = 255;  // vertex 0: WEIGHTS_1.x = 1.0, the largest of all its influences
  m.buffers.push_back(extra);
  doc["buffers"].push_back({{"byteLength", extra.size()}});
  doc["bufferViews"].push_back({{"buffer", 4}, {"byteOffset", 0}, {"byteLength", 40}});
  doc["bufferViews"].push_back({{"buffer", 4}, {"byteOffset", 40}, {"byteLength", 40}});
  doc["accessors"].push_back({{"bufferView", 5}, {"componentType", 5121}, {"count", 10}, {"type", "VEC4"}});
  doc["accessors"].push_back(
      {{"bufferView", 6}, {"componentType", 5121}, {"normalized", true}, {"count", 10}, {"type", "VEC4"}});
  doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_1"] = 7;
  doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_1"] = 8;
  const SceneAsset s = load_gltf(m.write("weights"), kLenient);
  EXPECT_TRUE(only_material_warning(s)) << all_warnings(s);
  expect_unit_weights(s);
  // Vertex 0 (file order): 0.2 on joint 0 and 0.2 on joint 1 (JOINTS_0 is 0, 1) plus 1.0 on
  // joint 1 from WEIGHTS_1: largest first, renormalised.
  const SkinVertex& v0 = s.skin_vertices[0];
  EXPECT_EQ(v0.joints[0], 1);
  EXPECT_NEAR(v0.weights[0], 1.0f / 1.4f, 1e-6f);
  EXPECT_NEAR(v0.weights[1] + v0.weights[2], 0.4f / 1.4f, 1e-6f);
}

TEST(GltfSkin, AllZeroWeightsBindTheVertexToJointZeroWithAWarning) {
  SimpleSkin m;
  for (int c = 0; c < 4; ++c) m.set<float>(1, kWeights + 16 * 9 + 4 * c, 0.0f);  // vertex 9
  m.set<float>(1, kWeights + 16 * 8, std::numeric_limits<float>::quiet_NaN());  // vertex 8: NaN and 1
  const SceneAsset s = load_gltf(m.write("zero_weights"), kLenient);
  EXPECT_TRUE(warned(s, "1 skinned vertices have no weight; bound to joint 0")) << all_warnings(s);
  expect_unit_weights(s);
  EXPECT_EQ(s.skin_vertices[9].joints[0], 0);
  EXPECT_FLOAT_EQ(s.skin_vertices[9].weights[0], 1.0f);
  EXPECT_EQ(s.skin_vertices[8].joints[0], 1);  // the NaN weight counts as 0; joint 1 keeps all
  EXPECT_FLOAT_EQ(s.skin_vertices[8].weights[0], 1.0f);
}

TEST(GltfSkin, VertexJointBeyondTheSkinIsDroppedAndTheRestRenormalised) {
  SimpleSkin m;
  m.set<uint16_t>(1, 16 * 4 + 2, 7);  // vertex 4 (weights 0.5 / 0.5): its second joint becomes 7 of 2
  const SceneAsset s = load_gltf(m.write("joint_range"), kLenient);
  EXPECT_TRUE(warned(s, "1 vertices name joints beyond the 2 of skin")) << all_warnings(s);
  expect_unit_weights(s);
  EXPECT_EQ(s.skin_vertices[4].joints[0], 0);
  EXPECT_FLOAT_EQ(s.skin_vertices[4].weights[0], 1.0f);
}

TEST(GltfSkin, SkinNamingAMissingNodeIsDroppedAndTheMeshDrawnRigid) {
  SimpleSkin m;
  m.doc["skins"][0]["joints"] = {1, 99};
  const SceneAsset s = load_gltf(m.write("skin_node"), kLenient);
  EXPECT_TRUE(warned(s, "skin 0 joint 1 names node 99 of 3")) << all_warnings(s);
  EXPECT_TRUE(s.skins.empty());
  ASSERT_EQ(s.instances.size(), 1u);
  EXPECT_EQ(s.instances[0].skin, -1);
}

TEST(GltfSkin, CyclicSkeletonIsDropped) {
  SimpleSkin m;
  m.doc["nodes"][0].erase("children");
  m.doc["nodes"][2]["children"] = {1};  // 1 -> 2 -> 1
  const SceneAsset s = load_gltf(m.write("cycle"), kLenient);
  EXPECT_TRUE(warned(s, "cyclic hierarchy; skin dropped")) << all_warnings(s);
  EXPECT_TRUE(s.skins.empty());
  EXPECT_EQ(s.instances.at(0).skin, -1);
}

TEST(GltfSkin, MismatchedInfluenceCountDrawsThePrimitiveUnskinned) {
  SimpleSkin m;
  m.doc["accessors"][3]["count"] = 5;  // WEIGHTS_0 for 5 of 10 vertices
  const SceneAsset s = load_gltf(m.write("weight_count"), kLenient);
  EXPECT_TRUE(warned(s, "skin influences unusable (joints/weights have 10/5 entries for 10 vertices)"))
      << all_warnings(s);
  EXPECT_TRUE(warned(s, "no usable JOINTS_0/WEIGHTS_0; drawn unskinned")) << all_warnings(s);
  EXPECT_EQ(s.meshes[0].primitives[0].skin_first, -1);
  EXPECT_EQ(s.instances.at(0).skin, -1);
}

TEST(GltfSkin, FloatJointsAreRefused) {
  SimpleSkin m;
  m.doc["accessors"][2]["componentType"] = 5126;  // JOINTS_0 as float (not allowed)
  const SceneAsset s = load_gltf(m.write("float_joints"), kLenient);
  EXPECT_TRUE(warned(s, "is not unsigned byte or short")) << all_warnings(s);
  EXPECT_EQ(s.instances.at(0).skin, -1);
}

TEST(GltfSkin, InverseBindMatricesOfTheWrongCountAreRebuiltFromTheRestPose) {
  SimpleSkin m;
  m.doc["accessors"][4]["count"] = 1;
  const SceneAsset s = load_gltf(m.write("ibm_count"), kLenient);
  EXPECT_TRUE(warned(s, "1 inverse bind matrices for 2 joints")) << all_warnings(s);
  ASSERT_EQ(s.skins.size(), 1u);
  // Rebuilt: the rest pose binds every joint at identity, so the strip stays where its POSITIONs are.
  const Bounds& b = s.meshes[0].primitives[0].bounds;
  EXPECT_NEAR(b.min.x, 0.0f, 1e-6f);
  EXPECT_NEAR(b.max.x, 1.0f, 1e-6f);
}

TEST(GltfSkin, NonFiniteInverseBindMatrixIsRebuilt) {
  SimpleSkin m;
  m.set<float>(2, 64 + 12 * 4, std::numeric_limits<float>::infinity());  // joint 1, translation x
  const SceneAsset s = load_gltf(m.write("ibm_nan"), kLenient);
  EXPECT_TRUE(warned(s, "1 inverse bind matrices are not finite or singular")) << all_warnings(s);
  EXPECT_TRUE(std::isfinite(s.skins.at(0).inverse_bind[1][3].x));
}

TEST(GltfSkin, NonIncreasingKeyTimesDropTheSampler) {
  SimpleSkin m;
  m.set<float>(3, 4 * 5, 1.0f);  // key 5 at 1.0 s, after key 4 at 2.0 s
  const SceneAsset s = load_gltf(m.write("times"), kLenient);
  EXPECT_TRUE(warned(s, "sampler 0 dropped: key times are not strictly increasing (key 5")) << all_warnings(s);
  ASSERT_EQ(s.animations.size(), 1u);  // the clip stays (indices match the file), empty
  EXPECT_TRUE(s.animations[0].channels.empty());
  EXPECT_FLOAT_EQ(s.animations[0].duration, 0.0f);
}

TEST(GltfSkin, NanKeyTimeAndNanValueDropTheSampler) {
  SimpleSkin t;
  t.set<float>(3, 4 * 3, std::numeric_limits<float>::quiet_NaN());
  const SceneAsset a = load_gltf(t.write("nan_time"), kLenient);
  EXPECT_TRUE(warned(a, "key time 3 is not finite")) << all_warnings(a);
  SimpleSkin v;
  v.set<float>(3, kRotations + 16 * 2 + 8, std::numeric_limits<float>::quiet_NaN());
  const SceneAsset b = load_gltf(v.write("nan_value"), kLenient);
  EXPECT_TRUE(warned(b, "output value 2 is not finite")) << all_warnings(b);
  EXPECT_TRUE(b.animations.at(0).channels.empty());
}

TEST(GltfSkin, CubicSplineNeedsThreeValuesPerKey) {
  SimpleSkin m;
  m.doc["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";
  const SceneAsset s = load_gltf(m.write("cubic_count"), kLenient);
  EXPECT_TRUE(warned(s, "12 output values for 12 keys (CUBICSPLINE needs 3 per key)")) << all_warnings(s);
}

TEST(GltfSkin, BrokenChannelsAreDroppedOneByOne) {
  SimpleSkin m;
  json& anim = m.doc["animations"][0];
  anim["channels"].push_back({{"sampler", 0}, {"target", {{"node", 42}, {"path", "rotation"}}}});
  anim["channels"].push_back({{"sampler", 5}, {"target", {{"node", 2}, {"path", "rotation"}}}});
  anim["channels"].push_back({{"sampler", 0}, {"target", {{"node", 2}, {"path", "translation"}}}});
  anim["samplers"].push_back({{"input", 5}, {"output", 6}, {"interpolation", "SMOOTH"}});
  const SceneAsset s = load_gltf(m.write("channels"), kLenient);
  EXPECT_TRUE(warned(s, "channel 1 dropped: target node 42 of 3")) << all_warnings(s);
  EXPECT_TRUE(warned(s, "channel 2 dropped: sampler 5 of 2")) << all_warnings(s);
  EXPECT_TRUE(warned(s, "channel 3 dropped: translation needs VEC3 values")) << all_warnings(s);
  EXPECT_TRUE(warned(s, "sampler 1 dropped: unknown interpolation 'SMOOTH'")) << all_warnings(s);
  ASSERT_EQ(s.animations.at(0).channels.size(), 1u);  // the good one is kept
}

TEST(GltfSkin, AccessorsOutOfRangeNeverCrash) {
  SimpleSkin m;
  m.doc["accessors"][5]["count"] = 1000;  // key times read past their buffer
  m.doc["skins"][0]["inverseBindMatrices"] = 77;
  const SceneAsset s = load_gltf(m.write("accessors"), kLenient);
  EXPECT_TRUE(warned(s, "sampler 0 dropped: accessor 5 reads past the end")) << all_warnings(s);
  EXPECT_TRUE(warned(s, "inverse bind matrices unusable (accessor 77 does not exist)")) << all_warnings(s);
}

TEST(GltfSkin, FoxWithAShortenedSkinLoadsWithWarningsAndInRangeJoints) {
  // 20 of its 24 joints: the inverse bind matrices no longer match and some vertices name
  // joints the skin lacks.
  const std::string path = write_fox_variant("short_skin", [](json& doc) {
    json& joints = doc["skins"][0]["joints"];
    joints.erase(joints.begin() + 20, joints.end());
  });
  const SceneAsset s = load_gltf(path, kLenient);
  EXPECT_TRUE(warned(s, "24 inverse bind matrices for 20 joints")) << all_warnings(s);
  EXPECT_TRUE(warned(s, "name joints beyond the 20 of skin")) << all_warnings(s);
  expect_unit_weights(s);
  for (const SkinVertex& v : s.skin_vertices)
    for (int k = 0; k < 4; ++k) ASSERT_LT(v.joints[k], 20u);
}

TEST(GltfSkin, FoxAnimationTargetingAMeshNodeIsIgnoredWithAWarning) {
  const std::string path = write_fox_variant("mesh_node_channel", [](json& doc) {
    doc["animations"][1]["channels"][0]["target"]["node"] = 1;  // the mesh node, not a joint
  });
  const SceneAsset s = load_gltf(path, kLenient);
  EXPECT_TRUE(warned(s, "animation 'Walk': 1 channels animate nodes outside every skeleton")) << all_warnings(s);
  EXPECT_EQ(s.animations.at(1).channels.size(), 20u);
}

}  // namespace
}  // namespace halogen::render
