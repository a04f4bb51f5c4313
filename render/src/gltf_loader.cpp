// load_gltf(): tinygltf parses, this file validates and flattens. Images are decoded through
// OpenImageIO (our image callback), not tinygltf's stb path, so every texture takes one route.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <meshoptimizer.h>
#include <tiny_gltf.h>

#include "halogen/render/log.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/vk_check.h"

namespace halogen::render {
namespace {

struct LoadContext {
  std::string file;
  std::vector<std::string>* warnings;
  void warn(const std::string& what) const {
    warnings->push_back(file + ": " + what);
    HALOGEN_LOG_WARN("%s: %s", file.c_str(), what.c_str());
  }
};

// tinygltf image callback: decode through OIIO into RGBA8. A texture that cannot be decoded
// is left empty; the material then falls back to a checkerboard (see build_textures()).
bool decode_with_oiio(tinygltf::Image* image, const int index, std::string* /*err*/, std::string* warn, int, int,
                      const unsigned char* bytes, int size, void* /*user*/) {
  try {
    HostImage decoded = decode_image(reinterpret_cast<const std::byte*>(bytes), static_cast<std::size_t>(size),
                                     image->uri.empty() ? "image[" + std::to_string(index) + "]" : image->uri);
    image->width = static_cast<int>(decoded.width);
    image->height = static_cast<int>(decoded.height);
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.resize(decoded.pixels.size());
    std::memcpy(image->image.data(), decoded.pixels.data(), decoded.pixels.size());
  } catch (const Error& e) {
    if (warn) *warn += std::string(e.what()) + "\n";
  }
  return true;
}

std::size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

float read_component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0f : *p;
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<int8_t>(*p);
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return static_cast<float>(v);
    }
    default: return 0.0f;
  }
}

// Locates accessor `index` in its buffer and checks that every element lies inside it.
// Returns nullptr (with `why` set) when it does not; sparse accessors are not supported.
const unsigned char* accessor_data(const tinygltf::Model& model, int index, std::size_t& stride, std::string& why) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
    why = "accessor " + std::to_string(index) + " does not exist";
    return nullptr;
  }
  const tinygltf::Accessor& a = model.accessors[index];
  if (a.sparse.isSparse) {
    why = "accessor " + std::to_string(index) + " is sparse (unsupported)";
    return nullptr;
  }
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(model.bufferViews.size())) {
    why = "accessor " + std::to_string(index) + " has no valid bufferView";
    return nullptr;
  }
  const tinygltf::BufferView& view = model.bufferViews[a.bufferView];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) {
    why = "bufferView " + std::to_string(a.bufferView) + " has no valid buffer";
    return nullptr;
  }
  const tinygltf::Buffer& buffer = model.buffers[view.buffer];
  const std::size_t elem = component_size(a.componentType) * tinygltf::GetNumComponentsInType(a.type);
  if (elem == 0) {
    why = "accessor " + std::to_string(index) + " has an unknown component type";
    return nullptr;
  }
  stride = view.byteStride ? view.byteStride : elem;
  const std::size_t start = view.byteOffset + a.byteOffset;
  const std::size_t need = a.count == 0 ? 0 : a.byteOffset + stride * (a.count - 1) + elem;
  if (need > view.byteLength || view.byteOffset + view.byteLength > buffer.data.size()) {
    why = "accessor " + std::to_string(index) + " reads past the end of its buffer (" + std::to_string(start + need) +
          " > " + std::to_string(buffer.data.size()) + " bytes)";
    return nullptr;
  }
  return buffer.data.data() + start;
}

// Reads a float vector accessor of N components into `out`. Returns false with `why` on
// any mismatch (wrong type, out of range).
template <int N>
bool read_floats(const tinygltf::Model& model, int index, std::vector<glm::vec<N, float>>& out, std::string& why) {
  std::size_t stride = 0;
  const unsigned char* data = accessor_data(model, index, stride, why);
  if (!data) return false;
  const tinygltf::Accessor& a = model.accessors[index];
  if (tinygltf::GetNumComponentsInType(a.type) != N) {
    why = "accessor " + std::to_string(index) + " has " + std::to_string(tinygltf::GetNumComponentsInType(a.type)) +
          " components, expected " + std::to_string(N);
    return false;
  }
  const std::size_t cs = component_size(a.componentType);
  out.resize(a.count);
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < N; ++c) out[i][c] = read_component(data + i * stride + c * cs, a.componentType, a.normalized);
  return true;
}

bool read_indices(const tinygltf::Model& model, int index, std::vector<uint32_t>& out, std::string& why) {
  std::size_t stride = 0;
  const unsigned char* data = accessor_data(model, index, stride, why);
  if (!data) return false;
  const tinygltf::Accessor& a = model.accessors[index];
  if (a.type != TINYGLTF_TYPE_SCALAR || a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
    why = "index accessor " + std::to_string(index) + " is not an unsigned integer scalar";
    return false;
  }
  out.resize(a.count);
  for (std::size_t i = 0; i < a.count; ++i)
    out[i] = static_cast<uint32_t>(read_component(data + i * stride, a.componentType, false));
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {  // floats lose bits above 2^24
    for (std::size_t i = 0; i < a.count; ++i) std::memcpy(&out[i], data + i * stride, 4);
  }
  return true;
}

void generate_normals(std::vector<Vertex>& v, const std::vector<uint32_t>& idx) {
  for (Vertex& x : v) x.normal = glm::vec3(0.0f);
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const glm::vec3 n = glm::cross(v[idx[t + 1]].position - v[idx[t]].position,
                                   v[idx[t + 2]].position - v[idx[t]].position);  // area-weighted
    for (int k = 0; k < 3; ++k) v[idx[t + k]].normal += n;
  }
  for (Vertex& x : v) {
    const float len = glm::length(x.normal);
    x.normal = len > 1e-20f ? x.normal / len : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

// Per-vertex tangents from UV derivatives (Lengyel's method), Gram-Schmidt against the normal.
void generate_tangents(std::vector<Vertex>& v, const std::vector<uint32_t>& idx) {
  std::vector<glm::vec3> tan(v.size(), glm::vec3(0.0f)), bit(v.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const Vertex &a = v[idx[t]], &b = v[idx[t + 1]], &c = v[idx[t + 2]];
    const glm::vec3 e1 = b.position - a.position, e2 = c.position - a.position;
    const glm::vec2 d1 = b.uv - a.uv, d2 = c.uv - a.uv;
    const float det = d1.x * d2.y - d2.x * d1.y;
    if (std::abs(det) < 1e-20f) continue;
    const float r = 1.0f / det;
    const glm::vec3 s = (e1 * d2.y - e2 * d1.y) * r;
    const glm::vec3 u = (e2 * d1.x - e1 * d2.x) * r;
    for (int k = 0; k < 3; ++k) {
      tan[idx[t + k]] += s;
      bit[idx[t + k]] += u;
    }
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    const glm::vec3 n = v[i].normal;
    glm::vec3 t = tan[i] - n * glm::dot(n, tan[i]);
    if (glm::dot(t, t) < 1e-20f) {  // no UV gradient: any vector perpendicular to n
      t = std::abs(n.x) < 0.9f ? glm::cross(n, glm::vec3(1, 0, 0)) : glm::cross(n, glm::vec3(0, 1, 0));
    }
    t = glm::normalize(t);
    const float w = glm::dot(glm::cross(n, t), bit[i]) < 0.0f ? -1.0f : 1.0f;
    v[i].tangent = glm::vec4(t, w);
  }
}

glm::mat4 local_matrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(node.matrix[i]);
    return m;
  }
  glm::mat4 m(1.0f);
  if (node.translation.size() == 3)
    m = glm::translate(m, glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4) {
    glm::quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
    const float len = glm::length(q);
    m *= glm::mat4_cast(len > 0.0f ? q / len : glm::quat(1, 0, 0, 0));
  }
  if (node.scale.size() == 3) m = glm::scale(m, glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

int texture_image(const tinygltf::Model& model, int texture) {
  if (texture < 0 || texture >= static_cast<int>(model.textures.size())) return kNoTexture;
  const int source = model.textures[texture].source;
  return source >= 0 && source < static_cast<int>(model.images.size()) ? source : kNoTexture;
}

HostImage checkerboard() {
  HostImage img;
  img.width = img.height = 8;
  img.pixels.resize(8 * 8 * 4);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 8; ++x) {
      const bool on = ((x ^ y) & 1) != 0;
      std::byte* p = img.pixels.data() + (y * 8 + x) * 4;
      p[0] = std::byte{on ? uint8_t(255) : uint8_t(0)};
      p[1] = std::byte{0};
      p[2] = std::byte{on ? uint8_t(255) : uint8_t(0)};
      p[3] = std::byte{255};
    }
  return img;
}

}  // namespace

Bounds SceneAsset::world_bounds() const {
  Bounds b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (const InstanceAsset& inst : instances) {
    for (const PrimitiveAsset& p : meshes[inst.mesh].primitives) {
      for (int c = 0; c < 8; ++c) {
        const glm::vec3 corner((c & 1) ? p.bounds.max.x : p.bounds.min.x, (c & 2) ? p.bounds.max.y : p.bounds.min.y,
                               (c & 4) ? p.bounds.max.z : p.bounds.min.z);
        const glm::vec3 w = glm::vec3(inst.world * glm::vec4(corner, 1.0f));
        b.min = glm::min(b.min, w);
        b.max = glm::max(b.max, w);
      }
    }
  }
  if (b.min.x > b.max.x) b = Bounds{};
  return b;
}

SceneAsset load_gltf(const std::string& path) {
  SceneAsset scene;
  scene.source = path;
  LoadContext lc{path, &scene.warnings};
  if (!std::filesystem::exists(path)) throw Error("glTF '" + path + "' does not exist");

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(decode_with_oiio, nullptr);
  std::string err, warn;
  const bool binary = path.size() >= 4 && path.compare(path.size() - 4, 4, ".glb") == 0;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  auto trim = [](std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    std::replace(s.begin(), s.end(), '\n', ';');
    return s;
  };
  if (!ok) throw Error("glTF '" + path + "' could not be loaded: " + trim(err.empty() ? warn : err));
  if (!warn.empty()) lc.warn(trim(warn));

  // Textures: one per glTF image, sRGB-ness from the material slot that uses it.
  scene.textures.resize(model.images.size());
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const tinygltf::Image& src = model.images[i];
    TextureAsset& tex = scene.textures[i];
    tex.name = src.uri.empty() ? (src.name.empty() ? "image" + std::to_string(i) : src.name) : src.uri;
    if (src.image.empty() || src.width <= 0 || src.height <= 0) {
      lc.warn("texture '" + tex.name + "' is missing or unreadable; using a checkerboard");
      tex.image = checkerboard();
      continue;
    }
    tex.image.width = static_cast<uint32_t>(src.width);
    tex.image.height = static_cast<uint32_t>(src.height);
    tex.image.pixels.resize(src.image.size());
    std::memcpy(tex.image.pixels.data(), src.image.data(), src.image.size());
  }

  for (const tinygltf::Material& m : model.materials) {
    MaterialAsset mat;
    mat.name = m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    for (int c = 0; c < 4 && c < static_cast<int>(pbr.baseColorFactor.size()); ++c)
      mat.base_color[c] = static_cast<float>(pbr.baseColorFactor[c]);
    for (int c = 0; c < 3 && c < static_cast<int>(m.emissiveFactor.size()); ++c)
      mat.emissive[c] = static_cast<float>(m.emissiveFactor[c]);
    mat.metallic = static_cast<float>(pbr.metallicFactor);
    mat.roughness = static_cast<float>(pbr.roughnessFactor);
    mat.base_color_texture = texture_image(model, pbr.baseColorTexture.index);
    mat.metallic_roughness_texture = texture_image(model, pbr.metallicRoughnessTexture.index);
    mat.normal_texture = texture_image(model, m.normalTexture.index);
    mat.normal_scale = static_cast<float>(m.normalTexture.scale);
    mat.occlusion_texture = texture_image(model, m.occlusionTexture.index);
    mat.occlusion_strength = static_cast<float>(m.occlusionTexture.strength);
    mat.emissive_texture = texture_image(model, m.emissiveTexture.index);
    mat.double_sided = m.doubleSided;
    mat.alpha_mask = m.alphaMode == "MASK";
    mat.alpha_cutoff = static_cast<float>(m.alphaCutoff);
    for (int t : {mat.base_color_texture, mat.emissive_texture})
      if (t != kNoTexture) scene.textures[t].srgb = true;
    scene.materials.push_back(mat);
  }
  const auto default_material = [&]() -> uint32_t {
    static constexpr const char* kName = "halogen-default";
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
      if (scene.materials[i].name == kName) return static_cast<uint32_t>(i);
    MaterialAsset mat;
    mat.name = kName;
    mat.metallic = 0.0f;
    mat.roughness = 0.8f;
    scene.materials.push_back(mat);
    return static_cast<uint32_t>(scene.materials.size() - 1);
  };

  std::size_t non_finite = 0;
  for (std::size_t mi = 0; mi < model.meshes.size(); ++mi) {
    const tinygltf::Mesh& mesh = model.meshes[mi];
    MeshAsset out;
    out.name = mesh.name.empty() ? "mesh" + std::to_string(mi) : mesh.name;
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = mesh.primitives[pi];
      const std::string label = "mesh '" + out.name + "' primitive " + std::to_string(pi);
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
        lc.warn(label + " is not a triangle list (mode " + std::to_string(prim.mode) + "); skipped");
        continue;
      }
      auto attr = [&](const char* name) {
        auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      std::string why;
      std::vector<glm::vec3> pos, nrm;
      std::vector<glm::vec4> tng;
      std::vector<glm::vec2> uv;
      if (attr("POSITION") < 0 || !read_floats<3>(model, attr("POSITION"), pos, why)) {
        lc.warn(label + " skipped: " + (why.empty() ? "no POSITION" : why));
        continue;
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        if (!read_indices(model, prim.indices, idx, why)) {
          lc.warn(label + " skipped: " + why);
          continue;
        }
      } else {
        idx.resize(pos.size());
        for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<uint32_t>(i);
      }
      if (std::any_of(idx.begin(), idx.end(), [&](uint32_t i) { return i >= pos.size(); })) {
        lc.warn(label + " skipped: an index is out of range of its " + std::to_string(pos.size()) + " vertices");
        continue;
      }
      idx.resize(idx.size() - idx.size() % 3);
      // Reorder triangles for the post-transform vertex cache (large on lavapipe, which
      // re-shades vertices that fall out of its small batch cache).
      meshopt_optimizeVertexCache(idx.data(), idx.data(), idx.size(), pos.size());
      const bool has_normals = attr("NORMAL") >= 0 && read_floats<3>(model, attr("NORMAL"), nrm, why) &&
                               nrm.size() == pos.size();
      if (attr("NORMAL") >= 0 && !has_normals) lc.warn(label + ": normals unusable (" + why + "); regenerated");
      const bool has_uv = attr("TEXCOORD_0") >= 0 && read_floats<2>(model, attr("TEXCOORD_0"), uv, why) &&
                          uv.size() == pos.size();
      const bool has_tangents = attr("TANGENT") >= 0 && read_floats<4>(model, attr("TANGENT"), tng, why) &&
                                tng.size() == pos.size();

      std::vector<Vertex> verts(pos.size());
      PrimitiveAsset p;
      p.bounds = {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
      for (std::size_t i = 0; i < pos.size(); ++i) {
        glm::vec3 x = pos[i];
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) {
          x = glm::vec3(0.0f);
          ++non_finite;
        }
        verts[i].position = x;
        verts[i].uv = has_uv ? uv[i] : glm::vec2(0.0f);
        verts[i].normal = has_normals ? nrm[i] : glm::vec3(0.0f, 0.0f, 1.0f);
        verts[i].tangent = has_tangents ? tng[i] : glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
        p.bounds.min = glm::min(p.bounds.min, x);
        p.bounds.max = glm::max(p.bounds.max, x);
      }
      if (pos.empty()) p.bounds = Bounds{};
      if (!has_normals) generate_normals(verts, idx);
      for (Vertex& v : verts) {  // collapsed or non-finite normals would poison lighting
        const float len = glm::length(v.normal);
        v.normal = std::isfinite(len) && len > 1e-12f ? v.normal / len : glm::vec3(0.0f, 0.0f, 1.0f);
      }
      if (!has_tangents) generate_tangents(verts, idx);

      p.first_index = static_cast<uint32_t>(scene.indices.size());
      p.index_count = static_cast<uint32_t>(idx.size());
      p.vertex_offset = static_cast<int32_t>(scene.vertices.size());
      p.material = prim.material >= 0 && prim.material < static_cast<int>(scene.materials.size())
                       ? static_cast<uint32_t>(prim.material)
                       : default_material();
      scene.vertices.insert(scene.vertices.end(), verts.begin(), verts.end());
      scene.indices.insert(scene.indices.end(), idx.begin(), idx.end());
      out.primitives.push_back(p);
    }
    scene.meshes.push_back(std::move(out));
  }
  if (non_finite) lc.warn(std::to_string(non_finite) + " non-finite vertex positions replaced by the origin");
  if (model.materials.empty()) lc.warn("no materials; using a default grey material");

  // Flatten the node hierarchy of the default scene (or every root when there is none).
  std::vector<int> roots;
  const int scene_index = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (scene_index < static_cast<int>(model.scenes.size())) {
    roots = model.scenes[scene_index].nodes;
  } else {
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && c < static_cast<int>(is_child.size())) is_child[c] = true;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(static_cast<int>(i));
  }
  std::function<void(int, const glm::mat4&, int)> visit = [&](int ni, const glm::mat4& parent, int level) {
    if (ni < 0 || ni >= static_cast<int>(model.nodes.size()) || level > 256 /* a cycle in a broken file */) {
      lc.warn("node " + std::to_string(ni) + " is invalid or the hierarchy is cyclic; skipped");
      return;
    }
    const tinygltf::Node& node = model.nodes[ni];
    const glm::mat4 world = parent * local_matrix(node);
    if (node.mesh >= 0 && node.mesh < static_cast<int>(scene.meshes.size()))
      scene.instances.push_back({static_cast<uint32_t>(node.mesh), world});
    if (node.camera >= 0 && node.camera < static_cast<int>(model.cameras.size())) {
      const tinygltf::Camera& c = model.cameras[node.camera];
      CameraAsset cam;
      cam.name = c.name;
      cam.world = world;
      if (c.type == "perspective") {
        cam.yfov = static_cast<float>(c.perspective.yfov);
        cam.znear = static_cast<float>(c.perspective.znear);
        cam.zfar = c.perspective.zfar > 0.0 ? static_cast<float>(c.perspective.zfar) : cam.znear * 1000.0f;
      }
      scene.cameras.push_back(cam);
    }
    auto ext = node.extensions.find("KHR_lights_punctual");
    if (ext != node.extensions.end() && ext->second.Has("light")) {
      const int li = ext->second.Get("light").GetNumberAsInt();
      if (li >= 0 && li < static_cast<int>(model.lights.size())) {
        const tinygltf::Light& l = model.lights[li];
        LightAsset light;
        light.name = l.name;
        light.type = l.type == "directional" ? LightType::directional
                     : l.type == "spot"      ? LightType::spot
                                             : LightType::point;
        if (l.color.size() == 3) light.color = glm::vec3(l.color[0], l.color[1], l.color[2]);
        light.intensity = static_cast<float>(l.intensity);
        light.range = static_cast<float>(l.range);
        light.inner_cone = static_cast<float>(l.spot.innerConeAngle);
        light.outer_cone = static_cast<float>(l.spot.outerConeAngle);
        light.world = world;
        scene.lights.push_back(light);
      }
    }
    for (int c : node.children) visit(c, world, level + 1);
  };
  for (int r : roots) visit(r, glm::mat4(1.0f), 0);
  return scene;
}

}  // namespace halogen::render
