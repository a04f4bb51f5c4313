// load_gltf(): the file is read once, its GLB container split and its JSON validated
// (gltf_validate.cpp: strict by default, every problem a warning with GltfOptions::lenient);
// tinygltf parses, this file flattens. External files are read through our callbacks, inside
// the model's folder only. Images are decoded through OpenImageIO (our image callback), not
// tinygltf's stb path, so every texture takes one route.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <meshoptimizer.h>
#include <tiny_gltf.h>

#include "halogen/render/log.h"
#include "halogen/render/scene_asset.h"
#include "halogen/render/error.h"
#include "gltf_validate.h"

namespace halogen::render {
namespace {

struct LoadContext {
  std::string file;
  std::vector<std::string>* warnings;
  bool lenient = false;
  void warn(const std::string& what) const {
    warnings->push_back(file + ": " + what);
    HALOGEN_LOG_WARN("%s: %s", file.c_str(), what.c_str());
  }
  // What the glTF-Validator calls an error: refused in strict mode, a warning (and the part
  // dropped by the caller) in lenient mode.
  void invalid(const std::string& pointer, const std::string& what) const {
    if (!lenient) throw Error("glTF '" + file + "': " + pointer + ": " + what);
    warn(pointer + ": " + what);
  }
};

// tinygltf's file callbacks, confined to the model's folder: a path outside it (after
// normalising, symlinks included) does not exist, and nothing is read from the working
// directory (tinygltf tries "." after the model's folder).
struct Folder {
  std::filesystem::path dir;
};
bool file_exists_inside(const std::string& path, void* user) {
  const Folder& f = *static_cast<const Folder*>(user);
  std::error_code ec;
  return gltf::inside_folder(f.dir, path) && std::filesystem::is_regular_file(path, ec);
}
std::string expand_nothing(const std::string& path, void*) { return path; }
bool read_file_inside(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  if (!file_exists_inside(path, user)) {
    if (err) *err += "'" + path + "' is outside the model's folder or missing\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}
bool write_nothing(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not supported\n";
  return false;
}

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
  const std::size_t elem = component_size(a.componentType) * tinygltf::GetNumComponentsInType(a.type);
  if (a.bufferView < 0 && elem != 0) {
    // glTF: an accessor without a bufferView is all zeros. Stride 0 reads one zero element.
    static const unsigned char zeros[64] = {};
    stride = 0;
    return zeros;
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
  if (elem == 0) {
    why = "accessor " + std::to_string(index) + " has an unknown component type";
    return nullptr;
  }
  stride = view.byteStride ? view.byteStride : elem;
  // Overflow-safe: a byteOffset near 2^64 must fail the check, not wrap around it.
  std::size_t start = 0, need = 0, view_end = 0;
  const bool wraps = __builtin_add_overflow(view.byteOffset, a.byteOffset, &start) ||
                     (a.count != 0 && (__builtin_mul_overflow(stride, a.count - 1, &need) ||
                                       __builtin_add_overflow(need, elem, &need) ||
                                       __builtin_add_overflow(need, a.byteOffset, &need))) ||
                     __builtin_add_overflow(view.byteOffset, view.byteLength, &view_end);
  if (wraps || need > view.byteLength || view_end > buffer.data.size()) {
    why = "accessor " + std::to_string(index) + " reads past the end of its buffer (offset " +
          std::to_string(a.byteOffset) + ", " + std::to_string(a.count) + " elements of stride " +
          std::to_string(stride) + "; bufferView " + std::to_string(a.bufferView) + " of " +
          std::to_string(view.byteLength) + " bytes in a buffer of " + std::to_string(buffer.data.size()) + ")";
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

// --- skins -------------------------------------------------------------------------------

// Reads a JOINTS_n / WEIGHTS_n pair of `count` vertices as floats (joints are exact integers).
bool read_influence_set(const tinygltf::Model& model, int joints, int weights, std::size_t count,
                        std::vector<glm::vec4>& j, std::vector<glm::vec4>& w, std::string& why) {
  if (joints < 0 || weights < 0) {
    why = "JOINTS and WEIGHTS must come in pairs";
    return false;
  }
  if (!read_floats<4>(model, joints, j, why) || !read_floats<4>(model, weights, w, why)) return false;
  const int jt = model.accessors[joints].componentType;
  if (jt != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && jt != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    why = "joint accessor " + std::to_string(joints) + " is not unsigned byte or short";
    return false;
  }
  const int wt = model.accessors[weights].componentType;
  if (wt != TINYGLTF_COMPONENT_TYPE_FLOAT && wt != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      wt != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    why = "weight accessor " + std::to_string(weights) + " is not float or normalized unsigned byte/short";
    return false;
  }
  if (j.size() != count || w.size() != count) {
    why = "joints/weights have " + std::to_string(j.size()) + "/" + std::to_string(w.size()) + " entries for " +
          std::to_string(count) + " vertices";
    return false;
  }
  return true;
}

struct InfluenceStats {
  std::size_t zero_weight = 0;   // bound to joint 0 instead
  std::size_t over_four = 0;     // more than four non-zero influences: the four largest kept
};

// Up to eight (joint, weight) pairs -> the four largest weights, renormalised to sum 1.
// Non-finite and negative weights count as 0; all-zero weights bind the vertex to joint 0.
SkinVertex make_skin_vertex(const float* joints, const float* weights, int n, InfluenceStats& stats) {
  std::pair<float, uint16_t> inf[8];
  int nonzero = 0;
  for (int i = 0; i < n; ++i) {
    const float wi = std::isfinite(weights[i]) && weights[i] > 0.0f ? weights[i] : 0.0f;
    inf[i] = {wi, static_cast<uint16_t>(joints[i])};
    nonzero += wi > 0.0f ? 1 : 0;
  }
  // Largest first; ties keep the file's order (stable), so the result is deterministic.
  std::stable_sort(inf, inf + n, [](const auto& a, const auto& b) { return a.first > b.first; });
  if (nonzero > 4) stats.over_four += 1;
  SkinVertex v;
  float sum = 0.0f;
  for (int i = 0; i < 4 && i < n; ++i) sum += inf[i].first;
  if (!(sum > 0.0f)) {
    stats.zero_weight += 1;
    return v;  // joint 0, weight 1
  }
  for (int i = 0; i < 4; ++i) {
    const bool used = i < n && inf[i].first > 0.0f;
    v.joints[i] = used ? inf[i].second : 0;
    v.weights[i] = used ? inf[i].first / sum : 0.0f;
  }
  return v;
}

template <int N>
bool all_finite(const glm::vec<N, float>& v) {
  for (int c = 0; c < N; ++c)
    if (!std::isfinite(v[c])) return false;
  return true;
}

// Rest local transform of a glTF node as TRS (a `matrix` is decomposed; a mirrored matrix
// keeps its reflection in a negative x scale). Returns false if it is not finite.
bool node_trs(const tinygltf::Node& node, glm::vec3& t, glm::quat& r, glm::vec3& s) {
  t = glm::vec3(0.0f);
  r = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  s = glm::vec3(1.0f);
  if (node.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(node.matrix[i]);
    t = glm::vec3(m[3]);
    glm::mat3 rot(m);
    s = glm::vec3(glm::length(rot[0]), glm::length(rot[1]), glm::length(rot[2]));
    if (glm::determinant(rot) < 0.0f) s.x = -s.x;
    if (std::abs(s.x) > 1e-20f && std::abs(s.y) > 1e-20f && std::abs(s.z) > 1e-20f) {
      rot[0] /= s.x;
      rot[1] /= s.y;
      rot[2] /= s.z;
      r = glm::normalize(glm::quat_cast(rot));
    }
  } else {
    if (node.translation.size() == 3) t = glm::vec3(node.translation[0], node.translation[1], node.translation[2]);
    if (node.rotation.size() == 4) {
      r = glm::quat(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                    static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
      const float len = glm::length(r);
      r = len > 0.0f && std::isfinite(len) ? r / len : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    }
    if (node.scale.size() == 3) s = glm::vec3(node.scale[0], node.scale[1], node.scale[2]);
  }
  return all_finite(t) && all_finite(s) && all_finite(glm::vec4(r.x, r.y, r.z, r.w));
}

bool finite_matrix(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    if (!all_finite(m[c])) return false;
  return true;
}

// Skeletons: SceneAsset::nodes (every joint and its ancestors, parents first) and skins.
// Returns, per glTF skin, its index in scene.skins or -1 when it was dropped.
std::vector<int32_t> load_skins(const tinygltf::Model& model, SceneAsset& scene, const LoadContext& lc) {
  const int node_count = static_cast<int>(model.nodes.size());
  std::vector<int32_t> skin_map(model.skins.size(), -1);
  if (model.skins.empty()) return skin_map;

  std::vector<int> parent(node_count, -1);
  for (int i = 0; i < node_count; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || c >= node_count || c == i) continue;  // reported by the hierarchy walk
      if (parent[c] < 0) parent[c] = i;
      else if (parent[c] != i) lc.warn("node " + std::to_string(c) + " has several parents; the first is kept");
    }
  // Depth (ancestor count) of a node, or -1 if walking up loops.
  auto depth_of = [&](int n) {
    int d = 0;
    for (int p = parent[n]; p >= 0; p = parent[p])
      if (++d > node_count) return -1;
    return d;
  };

  std::vector<int> depth(node_count, -2);  // -2: not needed
  std::vector<uint8_t> skin_ok(model.skins.size(), 0);
  for (std::size_t si = 0; si < model.skins.size(); ++si) {
    const tinygltf::Skin& skin = model.skins[si];
    const std::string label = "skin " + std::to_string(si);
    if (skin.joints.empty()) {
      lc.warn(label + " has no joints; dropped, its meshes are drawn unskinned");
      continue;
    }
    if (skin.joints.size() > 65535) {
      lc.warn(label + " has " + std::to_string(skin.joints.size()) + " joints (at most 65535); dropped");
      continue;
    }
    bool ok = true;
    for (std::size_t j = 0; j < skin.joints.size() && ok; ++j) {
      const int n = skin.joints[j];
      if (n < 0 || n >= node_count) {
        lc.warn(label + " joint " + std::to_string(j) + " names node " + std::to_string(n) + " of " +
                std::to_string(node_count) + "; skin dropped, its meshes are drawn unskinned");
        ok = false;
      } else if (depth_of(n) < 0) {
        lc.warn(label + " joint " + std::to_string(j) + " (node " + std::to_string(n) +
                ") sits in a cyclic hierarchy; skin dropped, its meshes are drawn unskinned");
        ok = false;
      }
    }
    if (!ok) continue;
    skin_ok[si] = 1;
    for (int n : skin.joints)
      for (int a = n; a >= 0 && depth[a] == -2; a = parent[a]) depth[a] = depth_of(a);
  }

  // Parents first: by depth, then by glTF index (deterministic).
  std::vector<int> order;
  for (int i = 0; i < node_count; ++i)
    if (depth[i] >= 0) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] < depth[b]; });
  std::vector<int32_t> node_map(node_count, -1);
  for (int gi : order) {
    node_map[gi] = static_cast<int32_t>(scene.nodes.size());
    const tinygltf::Node& src = model.nodes[gi];
    NodeAsset n;
    n.name = src.name.empty() ? "node" + std::to_string(gi) : src.name;
    n.parent = parent[gi] >= 0 ? node_map[parent[gi]] : -1;
    n.gltf_node = gi;
    if (!node_trs(src, n.translation, n.rotation, n.scale)) {
      lc.warn("node " + std::to_string(gi) + " has a non-finite transform; its rest pose is the identity");
      n.translation = glm::vec3(0.0f);
      n.rotation = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
      n.scale = glm::vec3(1.0f);
    }
    scene.nodes.push_back(n);
  }
  std::vector<glm::mat4> rest_world(scene.nodes.size());
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
    const NodeAsset& n = scene.nodes[i];
    const glm::mat4 local = trs_matrix(n.translation, n.rotation, n.scale);
    rest_world[i] = n.parent >= 0 ? rest_world[n.parent] * local : local;
  }

  for (std::size_t si = 0; si < model.skins.size(); ++si) {
    if (!skin_ok[si]) continue;
    const tinygltf::Skin& src = model.skins[si];
    const std::string label = "skin " + std::to_string(si);
    SkinAsset skin;
    skin.name = src.name.empty() ? "skin" + std::to_string(si) : src.name;
    for (int n : src.joints) skin.joints.push_back(static_cast<uint32_t>(node_map[n]));
    // Missing inverse bind matrices are identities (glTF); unusable ones are rebuilt from the
    // rest pose, i.e. the mesh is taken as bound in the pose the file's nodes describe.
    skin.inverse_bind.assign(skin.joints.size(), glm::mat4(1.0f));
    if (src.inverseBindMatrices >= 0) {
      std::string why;
      std::size_t stride = 0;
      const unsigned char* data = accessor_data(model, src.inverseBindMatrices, stride, why);
      const tinygltf::Accessor* a = data ? &model.accessors[src.inverseBindMatrices] : nullptr;
      if (a && (a->type != TINYGLTF_TYPE_MAT4 || a->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT))
        why = "accessor " + std::to_string(src.inverseBindMatrices) + " is not a float MAT4";
      else if (a && a->count != skin.joints.size())
        why = std::to_string(a->count) + " inverse bind matrices for " + std::to_string(skin.joints.size()) +
              " joints";
      if (!why.empty()) {
        lc.warn(label + ": inverse bind matrices unusable (" + why + "); rebuilt from the rest pose");
        for (std::size_t j = 0; j < skin.joints.size(); ++j) skin.inverse_bind[j] = glm::inverse(rest_world[skin.joints[j]]);
      } else {
        std::size_t bad = 0;
        for (std::size_t j = 0; j < skin.joints.size(); ++j) {
          glm::mat4 m;
          std::memcpy(glm::value_ptr(m), data + j * stride, sizeof m);
          if (!finite_matrix(m) || std::abs(glm::determinant(m)) < 1e-30f) {
            m = glm::inverse(rest_world[skin.joints[j]]);
            ++bad;
          }
          skin.inverse_bind[j] = m;
        }
        if (bad)
          lc.warn(label + ": " + std::to_string(bad) +
                  " inverse bind matrices are not finite or singular; rebuilt from the rest pose");
      }
    }
    skin_map[si] = static_cast<int32_t>(scene.skins.size());
    scene.skins.push_back(std::move(skin));
  }
  return skin_map;
}

// --- animations --------------------------------------------------------------------------

const char* path_name(AnimationPath p) {
  return p == AnimationPath::translation ? "translation" : p == AnimationPath::rotation ? "rotation" : "scale";
}

// Reads one sampler; returns false with `why` when it is unusable.
bool read_sampler(const tinygltf::Model& model, const tinygltf::AnimationSampler& src, AnimationSampler& out,
                  int& components, std::string& why) {
  if (src.interpolation == "STEP") out.interpolation = Interpolation::step;
  else if (src.interpolation == "CUBICSPLINE") out.interpolation = Interpolation::cubic_spline;
  else if (src.interpolation == "LINEAR" || src.interpolation.empty()) out.interpolation = Interpolation::linear;
  else {
    why = "unknown interpolation '" + src.interpolation + "'";
    return false;
  }
  std::vector<glm::vec1> times;
  if (!read_floats<1>(model, src.input, times, why)) return false;
  if (model.accessors[src.input].componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
    why = "input accessor " + std::to_string(src.input) + " is not float";
    return false;
  }
  if (times.empty()) {
    why = "no keyframes";
    return false;
  }
  out.times.resize(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    out.times[i] = times[i].x;
    if (!std::isfinite(out.times[i])) {
      why = "key time " + std::to_string(i) + " is not finite";
      return false;
    }
    if (i > 0 && !(out.times[i] > out.times[i - 1])) {
      why = "key times are not strictly increasing (key " + std::to_string(i) + ": " + std::to_string(out.times[i]) +
            " after " + std::to_string(out.times[i - 1]) + ")";
      return false;
    }
  }
  if (src.output < 0 || src.output >= static_cast<int>(model.accessors.size())) {
    why = "output accessor " + std::to_string(src.output) + " does not exist";
    return false;
  }
  components = tinygltf::GetNumComponentsInType(model.accessors[src.output].type);
  if (components == 3) {
    std::vector<glm::vec3> v;
    if (!read_floats<3>(model, src.output, v, why)) return false;
    for (const glm::vec3& x : v) out.values.emplace_back(x, 0.0f);
  } else if (components == 4) {
    if (!read_floats<4>(model, src.output, out.values, why)) return false;
  } else {
    why = "output accessor " + std::to_string(src.output) + " has " + std::to_string(components) +
          " components (VEC3 or VEC4 expected)";
    return false;
  }
  const std::size_t per_key = out.interpolation == Interpolation::cubic_spline ? 3 : 1;
  if (out.values.size() != per_key * out.times.size()) {
    why = std::to_string(out.values.size()) + " output values for " + std::to_string(out.times.size()) + " keys" +
          (per_key == 3 ? " (CUBICSPLINE needs 3 per key)" : "");
    return false;
  }
  for (std::size_t i = 0; i < out.values.size(); ++i)
    if (!all_finite(out.values[i])) {
      why = "output value " + std::to_string(i) + " is not finite";
      return false;
    }
  return true;
}

void load_animations(const tinygltf::Model& model, SceneAsset& scene, const LoadContext& lc) {
  std::vector<int32_t> node_map(model.nodes.size(), -1);
  for (std::size_t i = 0; i < scene.nodes.size(); ++i) node_map[scene.nodes[i].gltf_node] = static_cast<int32_t>(i);
  for (std::size_t ai = 0; ai < model.animations.size(); ++ai) {
    const tinygltf::Animation& src = model.animations[ai];
    AnimationAsset anim;
    anim.name = src.name.empty() ? "animation" + std::to_string(ai) : src.name;
    const std::string label = "animation '" + anim.name + "'";
    // Samplers: unusable ones are reported once and their channels dropped.
    std::vector<int32_t> sampler_map(src.samplers.size(), -1);
    std::vector<int> components(src.samplers.size(), 0);
    for (std::size_t s = 0; s < src.samplers.size(); ++s) {
      AnimationSampler sampler;
      std::string why;
      if (!read_sampler(model, src.samplers[s], sampler, components[s], why)) {
        lc.warn(label + " sampler " + std::to_string(s) + " dropped: " + why);
        continue;
      }
      sampler_map[s] = static_cast<int32_t>(anim.samplers.size());
      anim.samplers.push_back(std::move(sampler));
    }
    std::size_t outside = 0, morph = 0;
    std::vector<uint8_t> used(anim.samplers.size(), 0);
    for (std::size_t c = 0; c < src.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = src.channels[c];
      const std::string clabel = label + " channel " + std::to_string(c);
      if (ch.target_path == "weights") {
        ++morph;
        continue;
      }
      AnimationChannel out;
      if (ch.target_path == "translation") out.path = AnimationPath::translation;
      else if (ch.target_path == "rotation") out.path = AnimationPath::rotation;
      else if (ch.target_path == "scale") out.path = AnimationPath::scale;
      else {
        lc.warn(clabel + " dropped: unknown path '" + ch.target_path + "'");
        continue;
      }
      if (ch.target_node < 0 || ch.target_node >= static_cast<int>(model.nodes.size())) {
        lc.warn(clabel + " dropped: target node " + std::to_string(ch.target_node) + " of " +
                std::to_string(model.nodes.size()));
        continue;
      }
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(src.samplers.size())) {
        lc.warn(clabel + " dropped: sampler " + std::to_string(ch.sampler) + " of " +
                std::to_string(src.samplers.size()));
        continue;
      }
      if (sampler_map[ch.sampler] < 0) continue;  // already reported with the sampler
      const int want = out.path == AnimationPath::rotation ? 4 : 3;
      if (components[ch.sampler] != want) {
        lc.warn(clabel + " dropped: " + path_name(out.path) + " needs VEC" + std::to_string(want) + " values");
        continue;
      }
      if (node_map[ch.target_node] < 0) {
        ++outside;
        continue;
      }
      out.node = static_cast<uint32_t>(node_map[ch.target_node]);
      out.sampler = static_cast<uint32_t>(sampler_map[ch.sampler]);
      used[out.sampler] = 1;
      anim.channels.push_back(out);
    }
    if (outside)
      lc.warn(label + ": " + std::to_string(outside) +
              " channels animate nodes outside every skeleton (rigid node animation is not supported); ignored");
    if (morph) lc.warn(label + ": " + std::to_string(morph) + " morph-weight channels ignored (unsupported)");
    for (std::size_t s = 0; s < anim.samplers.size(); ++s) {
      AnimationSampler& sampler = anim.samplers[s];
      if (!used[s]) continue;
      anim.duration = std::max(anim.duration, sampler.times.back());
    }
    // Rotation keys are unit quaternions (tangents of cubic splines are left as they are).
    for (const AnimationChannel& ch : anim.channels) {
      if (ch.path != AnimationPath::rotation) continue;
      AnimationSampler& sampler = anim.samplers[ch.sampler];
      const std::size_t per_key = sampler.interpolation == Interpolation::cubic_spline ? 3 : 1;
      for (std::size_t k = 0; k < sampler.times.size(); ++k) {
        glm::vec4& q = sampler.values[k * per_key + (per_key == 3 ? 1 : 0)];
        const float len = glm::length(q);
        q = len > 1e-12f ? q / len : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
      }
    }
    scene.animations.push_back(std::move(anim));
  }
}

// What the glTF-Validator checks in the vertex data Halogen reads (ACCESSOR_INVALID_FLOAT,
// ACCESSOR_VECTOR3_NON_UNIT, ACCESSOR_INVALID_SIGN): refused in strict mode; in lenient mode
// the loader's fallbacks apply (non-finite positions to the origin, normals renormalised).
void check_vertex_data(const LoadContext& lc, const std::string& ptr, const std::vector<glm::vec3>& pos, const std::vector<glm::vec3>& nrm,
                       const std::vector<glm::vec2>& uv, const std::vector<glm::vec4>& tng, bool has_normals,
                       bool has_uv, bool has_tangents) {
  auto first = [](const auto& values, auto bad) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (bad(values[i])) return static_cast<std::ptrdiff_t>(i);
    return -1;
  };
  auto non_finite = [](const auto& v) {
    for (int c = 0; c < v.length(); ++c)
      if (!std::isfinite(v[c])) return true;
    return false;
  };
  // The glTF-Validator's tolerance for unit length.
  auto non_unit = [](float len) { return !(std::abs(len - 1.0f) <= gltf::kUnitLengthTolerance); };
  std::ptrdiff_t i = first(pos, non_finite);
  if (i >= 0) lc.invalid(ptr + "/attributes/POSITION", "element " + std::to_string(i) + " is not finite");
  if (has_normals && (i = first(nrm, [&](const glm::vec3& n) { return non_finite(n) || non_unit(glm::length(n)); })) >= 0)
    lc.invalid(ptr + "/attributes/NORMAL", "element " + std::to_string(i) + " is not a finite unit vector");
  if (has_uv && (i = first(uv, non_finite)) >= 0)
    lc.invalid(ptr + "/attributes/TEXCOORD_0", "element " + std::to_string(i) + " is not finite");
  if (has_tangents && (i = first(tng, [&](const glm::vec4& t) {
                         return non_finite(t) || non_unit(glm::length(glm::vec3(t))) || (t.w != 1.0f && t.w != -1.0f);
                       })) >= 0)
    lc.invalid(ptr + "/attributes/TANGENT", "element " + std::to_string(i) + " is not a unit xyz with w = +-1");
}

// Strict mode, before anything is built: the accessor data checks of the glTF-Validator that
// concern every accessor, not only vertex attributes: floats must be finite
// (ACCESSOR_INVALID_FLOAT), inverse bind matrices affine (ACCESSOR_INVALID_IBM), rotation keys
// unit quaternions (ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION).
void check_accessor_data(const LoadContext& lc, const tinygltf::Model& model) {
  std::vector<uint8_t> ibm(model.accessors.size(), 0), rotation(model.accessors.size(), 0);
  for (const tinygltf::Skin& skin : model.skins)
    if (skin.inverseBindMatrices >= 0 && skin.inverseBindMatrices < static_cast<int>(ibm.size()))
      ibm[skin.inverseBindMatrices] = 1;
  for (const tinygltf::Animation& anim : model.animations)
    for (const tinygltf::AnimationChannel& ch : anim.channels)
      if (ch.target_path == "rotation" && ch.sampler >= 0 && ch.sampler < static_cast<int>(anim.samplers.size())) {
        const int out = anim.samplers[ch.sampler].output;
        if (out >= 0 && out < static_cast<int>(rotation.size()) && anim.samplers[ch.sampler].interpolation != "CUBICSPLINE")
          rotation[out] = 1;
      }
  for (std::size_t i = 0; i < model.accessors.size(); ++i) {
    const tinygltf::Accessor& a = model.accessors[i];
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) continue;
    std::size_t stride = 0;
    std::string why;
    const unsigned char* data = accessor_data(model, static_cast<int>(i), stride, why);
    if (data == nullptr) continue;  // reported where it is used
    const int n = tinygltf::GetNumComponentsInType(a.type);
    const std::string ptr = "/accessors/" + std::to_string(i);
    for (std::size_t e = 0; e < a.count; ++e) {
      float v[16];
      std::memcpy(v, data + e * stride, sizeof(float) * static_cast<std::size_t>(std::min(n, 16)));
      for (int c = 0; c < n && c < 16; ++c)
        if (!std::isfinite(v[c])) lc.invalid(ptr, "element " + std::to_string(e) + " is not finite");
      if (ibm[i] && n == 16 && (v[3] != 0.0f || v[7] != 0.0f || v[11] != 0.0f || v[15] != 1.0f))
        lc.invalid(ptr, "inverse bind matrix " + std::to_string(e) + " is not affine (its last row is not 0 0 0 1)");
      if (rotation[i] && n == 4 &&
          !(std::abs(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]) - 1.0f) <= gltf::kUnitLengthTolerance))
        lc.invalid(ptr, "rotation key " + std::to_string(e) + " is not a unit quaternion");
    }
  }
}

// World matrices of the skeleton nodes in their rest pose (parents come first).
std::vector<glm::mat4> rest_world(const std::vector<NodeAsset>& nodes) {
  std::vector<glm::mat4> world(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const glm::mat4 local = trs_matrix(nodes[i].translation, nodes[i].rotation, nodes[i].scale);
    world[i] = nodes[i].parent >= 0 ? world[nodes[i].parent] * local : local;
  }
  return world;
}

// Skinned instances: joint indices checked against their skin (an influence naming a joint the
// skin lacks is dropped and the rest renormalised), and the bounds of each skinned primitive
// set to its rest pose as skinned.
void finish_skinned_instances(SceneAsset& scene, const LoadContext& lc) {
  const std::vector<glm::mat4> world = rest_world(scene.nodes);
  std::vector<uint8_t> done(scene.meshes.size(), 0);
  for (const InstanceAsset& inst : scene.instances) {
    if (inst.skin < 0 || done[inst.mesh]) continue;
    done[inst.mesh] = 1;  // a mesh shared by several skins is checked against the first
    const SkinAsset& skin = scene.skins[inst.skin];
    std::vector<glm::mat4> palette(skin.joints.size());
    for (std::size_t j = 0; j < palette.size(); ++j) palette[j] = world[skin.joints[j]] * skin.inverse_bind[j];
    for (PrimitiveAsset& p : scene.meshes[inst.mesh].primitives) {
      if (p.skin_first < 0) continue;
      std::size_t bad = 0;
      p.bounds = {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
      for (uint32_t i = 0; i < p.vertex_count; ++i) {
        SkinVertex& v = scene.skin_vertices[static_cast<std::size_t>(p.skin_first) + i];
        bool dropped = false;
        for (int k = 0; k < 4; ++k)
          if (v.joints[k] >= palette.size()) {
            v.joints[k] = 0;
            v.weights[k] = 0.0f;
            dropped = true;
          }
        if (dropped) {
          ++bad;
          const float sum = v.weights[0] + v.weights[1] + v.weights[2] + v.weights[3];
          v = sum > 0.0f ? SkinVertex{v.joints, v.weights / sum} : SkinVertex{};
        }
        glm::mat4 m(0.0f);
        for (int k = 0; k < 4; ++k) m += v.weights[k] * palette[v.joints[k]];
        const glm::vec3 x = glm::vec3(m * glm::vec4(scene.vertices[p.vertex_offset + i].position, 1.0f));
        p.bounds.min = glm::min(p.bounds.min, x);
        p.bounds.max = glm::max(p.bounds.max, x);
      }
      if (p.vertex_count == 0) p.bounds = Bounds{};
      if (bad)
        lc.invalid("/meshes/" + std::to_string(inst.mesh),
                   "mesh '" + scene.meshes[inst.mesh].name + "': " + std::to_string(bad) + " vertices name joints beyond the " +
                       std::to_string(palette.size()) + " of skin '" + skin.name + "'; those influences were dropped");
    }
  }
}

}  // namespace

glm::mat4 trs_matrix(const glm::vec3& translation, const glm::quat& rotation, const glm::vec3& scale) {
  glm::mat4 m = glm::mat4_cast(rotation);
  m[0] *= scale.x;
  m[1] *= scale.y;
  m[2] *= scale.z;
  m[3] = glm::vec4(translation, 1.0f);
  return m;
}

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

SceneAsset load_gltf(const std::string& path, const GltfOptions& options) {
  SceneAsset scene;
  scene.source = path;
  LoadContext lc{path, &scene.warnings, options.lenient};
  if (!std::filesystem::exists(path)) throw Error("glTF '" + path + "' does not exist");

  std::vector<unsigned char> bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw Error("glTF '" + path + "' could not be read");
  }
  if (bytes.size() > UINT32_MAX)  // GLB lengths are 32-bit, and so are tinygltf's sizes
    throw Error("glTF '" + path + "' is " + std::to_string(bytes.size()) + " bytes, over the 4 GiB glTF allows");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  std::string json_text;
  std::optional<std::size_t> bin;
  if (binary) {
    gltf::GlbChunks chunks = gltf::split_glb(bytes, path);
    json_text = std::move(chunks.json);
    if (chunks.has_bin) bin = chunks.bin_size;
  } else {
    json_text.assign(bytes.begin(), bytes.end());
  }
  Folder folder{std::filesystem::path(path).parent_path()};
  {
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::exception& e) {
      throw Error("glTF '" + path + "': not valid JSON (" + e.what() + ")");
    }
    const std::vector<gltf::Problem> problems = gltf::validate(doc, folder.dir, bin);
    if (!problems.empty() && !options.lenient)
      throw Error("glTF '" + path + "': " + problems[0].pointer + ": " + problems[0].what +
                  (problems.size() > 1 ? " (and " + std::to_string(problems.size() - 1) + " more; --lenient loads what it can)"
                                       : std::string(" (--lenient loads what it can)")));
    for (const gltf::Problem& p : problems) lc.warn(p.pointer + ": " + p.what);
  }

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(decode_with_oiio, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{file_exists_inside, expand_nothing, read_file_inside, write_nothing, &folder});
  std::string err, warn;
  const std::string base_dir = folder.dir.empty() ? std::string(".") : folder.dir.string();
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                       static_cast<unsigned int>(bytes.size()), base_dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn, json_text.data(),
                                                      static_cast<unsigned int>(json_text.size()), base_dir);
  auto trim = [](std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    std::replace(s.begin(), s.end(), '\n', ';');
    return s;
  };
  if (!ok) throw Error("glTF '" + path + "' could not be loaded: " + trim(err.empty() ? warn : err));
  if (!warn.empty()) lc.warn(trim(warn));
  if (!options.lenient) check_accessor_data(lc, model);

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
  InfluenceStats influences;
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
      const std::string ptr = "/meshes/" + std::to_string(mi) + "/primitives/" + std::to_string(pi);
      if (attr("POSITION") < 0) {
        lc.warn(label + " skipped: no POSITION");
        continue;
      }
      if (!read_floats<3>(model, attr("POSITION"), pos, why)) {
        lc.invalid(ptr + "/attributes/POSITION", why + " (" + label + " skipped)");
        continue;
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        if (!read_indices(model, prim.indices, idx, why)) {
          lc.invalid(ptr + "/indices", why + " (" + label + " skipped)");
          continue;
        }
      } else {
        idx.resize(pos.size());
        for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<uint32_t>(i);
      }
      if (std::any_of(idx.begin(), idx.end(), [&](uint32_t i) { return i >= pos.size(); })) {
        lc.invalid(ptr + "/indices", "an index is out of range of the " + std::to_string(pos.size()) + " vertices (" +
                                         label + " skipped)");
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
      // An accessor without a bufferView is zeros, which the validator does not check either.
      auto stored = [&](const char* name) { return model.accessors[attr(name)].bufferView >= 0; };
      check_vertex_data(lc, ptr, pos, nrm, uv, tng, has_normals && stored("NORMAL"), has_uv,
                        has_tangents && stored("TANGENT"));

      // Skin influences (JOINTS_0/WEIGHTS_0, and _1): a stream parallel to the vertices.
      if (attr("JOINTS_0") >= 0 || attr("WEIGHTS_0") >= 0) {
        std::vector<glm::vec4> j0, w0, j1, w1;
        const bool set0 = read_influence_set(model, attr("JOINTS_0"), attr("WEIGHTS_0"), pos.size(), j0, w0, why);
        bool set1 = false;
        if (!set0) {
          lc.warn(label + ": skin influences unusable (" + why + "); drawn unskinned");
        } else if (attr("JOINTS_1") >= 0 || attr("WEIGHTS_1") >= 0) {
          set1 = read_influence_set(model, attr("JOINTS_1"), attr("WEIGHTS_1"), pos.size(), j1, w1, why);
          if (!set1) lc.warn(label + ": JOINTS_1/WEIGHTS_1 unusable (" + why + "); the first four influences are used");
        }
        if (set0) {
          p.skin_first = static_cast<int32_t>(scene.skin_vertices.size());
          for (std::size_t i = 0; i < pos.size(); ++i) {
            float js[8], ws[8];
            for (int k = 0; k < 4; ++k) {
              js[k] = j0[i][k];
              ws[k] = w0[i][k];
              if (set1) {
                js[4 + k] = j1[i][k];
                ws[4 + k] = w1[i][k];
              }
            }
            scene.skin_vertices.push_back(make_skin_vertex(js, ws, set1 ? 8 : 4, influences));
          }
        }
      }

      p.first_index = static_cast<uint32_t>(scene.indices.size());
      p.index_count = static_cast<uint32_t>(idx.size());
      p.vertex_offset = static_cast<int32_t>(scene.vertices.size());
      p.vertex_count = static_cast<uint32_t>(verts.size());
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
  if (influences.zero_weight)
    lc.warn(std::to_string(influences.zero_weight) + " skinned vertices have no weight; bound to joint 0");
  if (influences.over_four)
    lc.warn(std::to_string(influences.over_four) + " skinned vertices have more than 4 influences; the 4 largest kept");
  const std::vector<int32_t> skin_map = load_skins(model, scene, lc);
  load_animations(model, scene, lc);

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
  // Lenient mode reaches here with whatever graph the file has: each node is placed once (a
  // second parent, a cycle or a repeated child is skipped), down to kMaxNodeDepth.
  std::vector<uint8_t> placed(model.nodes.size(), 0);
  std::function<void(int, const glm::mat4&, int)> visit = [&](int ni, const glm::mat4& parent, int level) {
    if (ni < 0 || ni >= static_cast<int>(model.nodes.size())) {
      lc.warn("node " + std::to_string(ni) + " does not exist; skipped");
      return;
    }
    if (placed[ni]) {
      lc.warn("/nodes/" + std::to_string(ni) + ": node " + std::to_string(ni) +
              " is reached a second time (two parents or a cycle); placed once");
      return;
    }
    if (level > gltf::kMaxNodeDepth) {
      lc.warn("/nodes/" + std::to_string(ni) + ": node " + std::to_string(ni) + " is deeper than " +
              std::to_string(gltf::kMaxNodeDepth) + " levels; skipped with its subtree");
      return;
    }
    placed[ni] = 1;
    const tinygltf::Node& node = model.nodes[ni];
    const glm::mat4 world = parent * local_matrix(node);
    if (node.mesh >= 0 && node.mesh < static_cast<int>(scene.meshes.size())) {
      // A skinned mesh is placed by its joints alone: glTF ignores its node's transform.
      int32_t skin = node.skin >= 0 && node.skin < static_cast<int>(skin_map.size()) ? skin_map[node.skin] : -1;
      if (node.skin >= static_cast<int>(skin_map.size()))
        lc.warn("node " + std::to_string(ni) + " names skin " + std::to_string(node.skin) + " of " +
                std::to_string(skin_map.size()) + "; drawn unskinned");
      const auto& prims = scene.meshes[node.mesh].primitives;
      if (skin >= 0 && std::none_of(prims.begin(), prims.end(), [](const PrimitiveAsset& p) { return p.skin_first >= 0; })) {
        lc.warn("node " + std::to_string(ni) + " is skinned but its mesh has no usable JOINTS_0/WEIGHTS_0; drawn unskinned");
        skin = -1;
      }
      scene.instances.push_back({static_cast<uint32_t>(node.mesh), skin >= 0 ? glm::mat4(1.0f) : world, skin});
    }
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
  finish_skinned_instances(scene, lc);
  return scene;
}

}  // namespace halogen::render
