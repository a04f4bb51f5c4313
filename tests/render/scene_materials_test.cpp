// A scene file's named materials: boxes take their textures and factors, UVs in world metres
// per tile so neighbouring boxes' tiles line up, each texture read once; bad entries name the
// file and the field.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "halogen/render/error.h"
#include "halogen/render/scene_description.h"
#include "halogen/render/smoke_scene.h"
#include "halogen/testing/golden.h"

namespace halogen::render {
namespace {

std::string write_scene(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::path(testing::test_output_dir()) / "scene_materials";
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file) << text;
  return file.string();
}

std::string texture(const std::string& file) { return asset_path("textures/" + file); }

std::string materials_json() {
  return R"("materials": {
      "_comment": "two materials sharing one ORM file",
      "blocks": {"base_color_texture": ")" + texture("painted_blocks_albedo.png") + R"(",
                 "normal_texture": ")" + texture("painted_blocks_normal.png") + R"(",
                 "metallic_roughness_texture": ")" + texture("painted_blocks_orm.png") + R"(",
                 "occlusion_texture": ")" + texture("painted_blocks_orm.png") + R"(",
                 "tile_metres": 2.0, "color": [0.9, 0.8, 0.7]},
      "plain": {"metallic_roughness_texture": ")" + texture("painted_blocks_orm.png") + R"("}
    })";
}

// The UV of instance `instance`'s vertex at world position `p` (within 1e-4) on a face with normal `n`.
glm::vec2 uv_at(const LoadedScene& s, uint32_t instance, glm::vec3 p, glm::vec3 n) {
  const InstanceAsset& inst = s.asset.instances[instance];
  const PrimitiveAsset& prim = s.asset.meshes[inst.mesh].primitives[0];
  for (uint32_t i = 0; i < prim.vertex_count; ++i) {
    const Vertex& v = s.asset.vertices[std::size_t(prim.vertex_offset) + i];
    const glm::vec3 world = glm::vec3(inst.world * glm::vec4(v.position, 1.0f));
    if (glm::length(world - p) < 1e-4f && glm::length(v.normal - n) < 1e-4f) return v.uv;
  }
  ADD_FAILURE() << "no vertex at (" << p.x << ", " << p.y << ", " << p.z << ")";
  return glm::vec2(NAN);
}

TEST(SceneMaterials, BoxesTakeTheNamedMaterialsTexturesAndTheirOwnFactors) {
  const LoadedScene s = load_scene_file(write_scene("materials.json", std::string("{") + materials_json() + R"(,
      "boxes": [{"material": "blocks", "half_extents": [1, 1, 0.1], "position": [1, 1, 0]},
                {"material": "blocks", "half_extents": [1, 1, 0.1], "position": [3, 1, 0], "color": [0.5, 0.5, 0.5], "roughness": 0.5},
                {"material": "plain", "half_extents": [0.5, 0.5, 0.5]},
                {"half_extents": [1, 1, 1]}]})"));
  ASSERT_EQ(s.asset.materials.size(), 4u);
  // Three files, the ORM once for both materials; base colour in sRGB, the rest linear.
  ASSERT_EQ(s.asset.textures.size(), 3u);
  const MaterialAsset& a = s.asset.materials[0];
  const MaterialAsset& b = s.asset.materials[1];
  ASSERT_NE(a.base_color_texture, kNoTexture);
  EXPECT_TRUE(s.asset.textures[std::size_t(a.base_color_texture)].srgb);
  EXPECT_FALSE(s.asset.textures[std::size_t(a.normal_texture)].srgb);
  EXPECT_EQ(a.metallic_roughness_texture, a.occlusion_texture);
  EXPECT_EQ(s.asset.materials[2].metallic_roughness_texture, a.metallic_roughness_texture);
  EXPECT_EQ(glm::vec3(a.base_color), glm::vec3(0.9f, 0.8f, 0.7f));  // the material's colour
  EXPECT_EQ(glm::vec3(b.base_color), glm::vec3(0.5f));                // the box's own
  EXPECT_EQ(a.roughness, 1.0f);  // glTF's factor: the texture says it
  EXPECT_EQ(b.roughness, 0.5f);
  EXPECT_EQ(a.metallic, 1.0f);
  // The box without a material keeps the flat defaults.
  EXPECT_EQ(s.asset.materials[3].base_color_texture, kNoTexture);
  EXPECT_EQ(s.asset.materials[3].metallic, 0.0f);
  for (const char* f : {"painted_blocks_albedo.png", "painted_blocks_normal.png", "painted_blocks_orm.png"})
    EXPECT_EQ(std::count(s.asset.files_read.begin(), s.asset.files_read.end(),
                         std::filesystem::path(texture(f)).lexically_normal().string()),
              1)
        << f << " is not among the files the scene read (hot reload watches them)";
}

// The two wall boxes meet at x = 2: their front faces' UVs agree there (world-aligned), and a
// 2 m face spans one tile (tile_metres 2). A box without a material keeps its corner-based UVs.
TEST(SceneMaterials, TiledUvsAreWorldMetresPerTileSoNeighboursLineUp) {
  const LoadedScene s = load_scene_file(write_scene("uvs.json", std::string("{") + materials_json() + R"(,
      "boxes": [{"material": "blocks", "half_extents": [1, 1, 0.1], "position": [1, 1, 0]},
                {"material": "blocks", "half_extents": [1, 1, 0.1], "position": [3, 1, 0]},
                {"half_extents": [1, 1, 0.1], "position": [5, 1, 0]}]})"));
  const glm::vec3 front(0, 0, 1);
  const glm::vec2 a_right = uv_at(s, 0, {2, 0, 0.1f}, front), b_left = uv_at(s, 1, {2, 0, 0.1f}, front);
  EXPECT_NEAR(a_right.x, b_left.x, 1e-5f);
  EXPECT_NEAR(a_right.y, b_left.y, 1e-5f);
  const glm::vec2 a_left = uv_at(s, 0, {0, 0, 0.1f}, front), a_top = uv_at(s, 0, {0, 2, 0.1f}, front);
  EXPECT_NEAR(std::abs(a_right.x - a_left.x), 1.0f, 1e-5f);  // 2 m at 2 m a tile
  EXPECT_NEAR(std::abs(a_top.y - a_left.y), 1.0f, 1e-5f);
  EXPECT_NEAR(a_left.x, 0.0f, 1e-5f);  // world x = 0
  const glm::vec2 c_left = uv_at(s, 2, {4, 0, 0.1f}, front), c_right = uv_at(s, 2, {6, 0, 0.1f}, front);
  EXPECT_EQ(c_left, glm::vec2(0.0f));                  // from its own corner
  EXPECT_NEAR(c_right.x - c_left.x, 2.0f, 1e-5f);      // in metres
}

// glTF's tangent frame: the bitangent cross(n, t) * t.w points up the texture image (towards
// decreasing v), where a normal map's green channel points; t along increasing u. Otherwise a
// groove lit from above would shade as a ridge.
TEST(SceneMaterials, BoxTangentFramesFollowGltfsConvention) {
  const LoadedScene s = load_scene_file(write_scene("frames.json", std::string("{") + materials_json() + R"(,
      "boxes": [{"material": "blocks", "half_extents": [1, 1.5, 0.5], "position": [1, 2, 3], "rotation_y_degrees": 30}]})"));
  const InstanceAsset& inst = s.asset.instances[0];
  const PrimitiveAsset& prim = s.asset.meshes[inst.mesh].primitives[0];
  ASSERT_EQ(prim.vertex_count, 24u);
  for (uint32_t face = 0; face < 6; ++face) {
    SCOPED_TRACE("face " + std::to_string(face));
    const Vertex* v = &s.asset.vertices[std::size_t(prim.vertex_offset) + 4 * face];
    const glm::vec3 b = glm::cross(v[0].normal, glm::vec3(v[0].tangent)) * v[0].tangent.w;
    for (int i = 1; i < 4; ++i) {
      const glm::vec3 dp = v[i].position - v[0].position;
      const glm::vec2 duv = v[i].uv - v[0].uv;
      // Moving along the tangent raises u; along the bitangent lowers v.
      if (std::abs(duv.x) > 1e-4f) {
        EXPECT_GT(glm::dot(dp, glm::vec3(v[0].tangent)) * duv.x, 0.0f);
      }
      if (std::abs(duv.y) > 1e-4f) {
        EXPECT_LT(glm::dot(dp, b) * duv.y, 0.0f);
      }
    }
  }
}

std::string error_of(const std::string& name, const std::string& text) {
  try {
    load_scene_file(write_scene(name, text));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SceneMaterials, BadMaterialsFailNamingTheFileAndTheField) {
  const std::string box = R"("boxes": [{"material": "m"}])";
  struct Case {
    std::string materials, box, field, says;
  } cases[] = {
      {R"("materials": [])", box, "materials", "expected an object"},
      {R"("materials": {"m": 3})", box, "materials.m", "expected an object"},
      {R"("materials": {"m": {"shine": 1}})", box, "materials.m.shine", "unknown key"},
      {R"("materials": {"m": {"tile_metres": 0}})", box, "materials.m.tile_metres", "expected a finite number"},
      {R"("materials": {"m": {"base_color_texture": 5}})", box, "materials.m.base_color_texture", "expected an image path"},
      {R"("materials": {"m": {"normal_texture": "missing_normal.png"}})", box, "materials.m.normal_texture", "missing_normal.png"},
      {R"("materials": {"m": {}})", R"("boxes": [{"material": "n"}])", "boxes[0].material", "no material named 'n'"},
      {R"("materials": {"m": {}})", R"("boxes": [{"material": 1}])", "boxes[0].material", "expected the name"},
  };
  int i = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    const std::string name = "bad_material_" + std::to_string(i++) + ".json";
    const std::string e = error_of(name, std::string("{") + c.materials + ", " + c.box + "}");
    EXPECT_NE(e.find(name), std::string::npos) << e;
    EXPECT_NE(e.find(": " + c.field + ": "), std::string::npos) << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << e;
  }
}

// The industrial level's walls, floors, crates and steel are textured; its glass is not.
TEST(SceneMaterials, TheSandboxLevelsBoxesAreTextured) {
  const LoadedScene s = load_scene_file(asset_path("levels/industrial.json"));
  std::size_t textured = 0, boxes = 0;
  for (const SceneObject& o : s.objects) {
    if (o.kind != SceneObject::Kind::box) continue;
    ++boxes;
    const MaterialAsset& m = s.asset.materials[s.asset.meshes[s.asset.instances[o.first].mesh].primitives[0].material];
    if (m.base_color_texture != kNoTexture) {
      ++textured;
      EXPECT_NE(m.normal_texture, kNoTexture) << o.name;
    }
    if (o.name == "window_glass") {
      EXPECT_EQ(m.base_color_texture, kNoTexture);
    }
  }
  EXPECT_GT(textured, boxes * 3 / 4) << textured << " of " << boxes << " boxes textured";
  // Four materials, three images each, each read once (the glTF models bring their own).
  EXPECT_EQ(std::count_if(s.asset.textures.begin(), s.asset.textures.end(),
                          [](const TextureAsset& t) { return t.name.find("textures/") != std::string::npos; }),
            12);
}

}  // namespace
}  // namespace halogen::render
