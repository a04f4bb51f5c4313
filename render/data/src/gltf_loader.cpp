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
#include "gltf_detail.h"
#include "gltf_validate.h"

namespace halogen::render {
namespace {
using namespace gltf_detail;


// tinygltf's file callbacks, confined to the model's folder: a path outside it (after
// normalising, symlinks included) does not exist, and nothing is read from the working
// directory (tinygltf tries "." after the model's folder).
struct Folder {
  std::filesystem::path dir;
  std::vector<std::string>* files_read = nullptr;  // SceneAsset::files_read
};
bool file_exists_inside(const std::string& path, void* user) {
  const Folder& f = *static_cast<const Folder*>(user);
  std::error_code ec;
  return gltf::inside_folder(f.dir, path) && std::filesystem::is_regular_file(path, ec);
}
std::string expand_nothing(const std::string& path, void*) { return path; }
// The whole file in one read: a copy through istreambuf_iterator goes byte by byte (a third of
// the glTF fuzzer's time went there). False if it cannot be opened, sized or read whole.
bool read_whole_file(const std::string& path, std::vector<unsigned char>& out) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  if (size < 0) return false;
  out.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(out.data()), size);
  return in.gcount() == size;
}
bool read_file_inside(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  if (!file_exists_inside(path, user)) {
    if (err) *err += "'" + path + "' is outside the model's folder or missing\n";
    return false;
  }
  Folder& f = *static_cast<Folder*>(user);
  if (f.files_read) f.files_read->push_back(path);
  return read_whole_file(path, *out);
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

}  // namespace

namespace gltf_detail {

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

}  // namespace gltf_detail

namespace {
using namespace gltf_detail;

bool read_indices(const tinygltf::Model& model, int index, std::vector<uint32_t>& out, std::string& why) {
  std::size_t stride = 0;
  const unsigned char* data = accessor_data(model, index, stride, why);
  if (!data) return false;
  const tinygltf::Accessor& a = model.accessors[index];
  // Only the unsigned types (glTF 2.0, 3.7.2.1): a signed one's negative value has no index.
  const bool unsigned_type = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                             a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                             a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  if (a.type != TINYGLTF_TYPE_SCALAR || !unsigned_type) {
    why = "index accessor " + std::to_string(index) + " is not an unsigned integer scalar (component type " +
          std::to_string(a.componentType) + ")";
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

using namespace gltf_detail;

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

namespace {

// The file read once, its GLB container split, its JSON validated (strict: the first problem
// refused), then parsed by tinygltf through the folder-confined callbacks into `model`.
void read_model(const std::string& path, const GltfOptions& options, LoadContext& lc, tinygltf::Model& model,
                std::vector<std::string>& files_read) {
  if (!std::filesystem::exists(path)) throw Error("glTF '" + path + "' does not exist");
  std::vector<unsigned char> bytes;
  if (!read_whole_file(path, bytes)) throw Error("glTF '" + path + "' could not be read");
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
  files_read.push_back(path);
  Folder folder{std::filesystem::path(path).parent_path(), &files_read};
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

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(decode_with_oiio, nullptr);
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);  // nodes' extras as text: a glTF level's gameplay keys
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
}

// Textures: one per glTF image (a checkerboard for one that is missing); then the materials,
// which mark the textures they use as colour sRGB.
void load_textures_and_materials(const tinygltf::Model& model, SceneAsset& scene, const LoadContext& lc) {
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
    mat.alpha_blend = m.alphaMode == "BLEND";
    mat.alpha_cutoff = static_cast<float>(m.alphaCutoff);
    for (int t : {mat.base_color_texture, mat.emissive_texture})
      if (t != kNoTexture) scene.textures[t].srgb = true;
    scene.materials.push_back(mat);
  }
}

// The material "halogen-default" (added on first use): for primitives without a usable one.
uint32_t default_material(SceneAsset& scene) {
  static constexpr const char* kName = "halogen-default";
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].name == kName) return static_cast<uint32_t>(i);
  MaterialAsset mat;
  mat.name = kName;
  mat.metallic = 0.0f;
  mat.roughness = 0.8f;
  scene.materials.push_back(mat);
  return static_cast<uint32_t>(scene.materials.size() - 1);
}

// What the primitives of a file add up to, for one warning each after the meshes.
struct MeshTally {
  std::size_t non_finite = 0;
  InfluenceStats influences;
};

// A primitive's skin influences (JOINTS_0/WEIGHTS_0, and _1) into scene.skin_vertices, a stream
// parallel to its vertices; p.skin_first set when usable.
template <class Attr>
void load_influences(const tinygltf::Model& model, const Attr& attr, std::size_t vertices, const std::string& label,
                     SceneAsset& scene, PrimitiveAsset& p, MeshTally& tally, const LoadContext& lc) {
  if (attr("JOINTS_0") < 0 && attr("WEIGHTS_0") < 0) return;
  std::string why;
  std::vector<glm::vec4> j0, w0, j1, w1;
  const bool set0 = read_influence_set(model, attr("JOINTS_0"), attr("WEIGHTS_0"), vertices, j0, w0, why);
  bool set1 = false;
  if (!set0) {
    lc.warn(label + ": skin influences unusable (" + why + "); drawn unskinned");
    return;
  }
  if (attr("JOINTS_1") >= 0 || attr("WEIGHTS_1") >= 0) {
    set1 = read_influence_set(model, attr("JOINTS_1"), attr("WEIGHTS_1"), vertices, j1, w1, why);
    if (!set1) lc.warn(label + ": JOINTS_1/WEIGHTS_1 unusable (" + why + "); the first four influences are used");
  }
  p.skin_first = static_cast<int32_t>(scene.skin_vertices.size());
  for (std::size_t i = 0; i < vertices; ++i) {
    float js[8], ws[8];
    for (int k = 0; k < 4; ++k) {
      js[k] = j0[i][k];
      ws[k] = w0[i][k];
      if (set1) {
        js[4 + k] = j1[i][k];
        ws[4 + k] = w1[i][k];
      }
    }
    scene.skin_vertices.push_back(make_skin_vertex(js, ws, set1 ? 8 : 4, tally.influences));
  }
}

// Primitive `pi` of mesh `mi` into the scene's vertex and index arrays and `out`; a primitive
// that cannot be drawn is skipped with a warning (or refused, strict, where the validator would).
void load_primitive(const tinygltf::Model& model, std::size_t mi, std::size_t pi, MeshAsset& out, SceneAsset& scene,
                    MeshTally& tally, const LoadContext& lc) {
  const tinygltf::Primitive& prim = model.meshes[mi].primitives[pi];
  const std::string label = "mesh '" + out.name + "' primitive " + std::to_string(pi);
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
    lc.warn(label + " is not a triangle list (mode " + std::to_string(prim.mode) + "); skipped");
    return;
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
    return;
  }
  if (!read_floats<3>(model, attr("POSITION"), pos, why)) {
    lc.invalid(ptr + "/attributes/POSITION", why + " (" + label + " skipped)");
    return;
  }
  std::vector<uint32_t> idx;
  if (prim.indices >= 0) {
    if (!read_indices(model, prim.indices, idx, why)) {
      lc.invalid(ptr + "/indices", why + " (" + label + " skipped)");
      return;
    }
  } else {
    idx.resize(pos.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<uint32_t>(i);
  }
  if (std::any_of(idx.begin(), idx.end(), [&](uint32_t i) { return i >= pos.size(); })) {
    lc.invalid(ptr + "/indices", "an index is out of range of the " + std::to_string(pos.size()) + " vertices (" +
                                     label + " skipped)");
    return;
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
  // TEXCOORD_1: the lightmap UVs (the baker's). Unusable ones are refused like the other
  // attributes' (strict), or dropped with a warning (lenient: the baker then charts its own).
  std::vector<glm::vec2> uv1;
  if (attr("TEXCOORD_1") >= 0) {
    why.clear();
    const int index = attr("TEXCOORD_1");
    bool ok = index < static_cast<int>(model.accessors.size());
    if (!ok) why = "accessor " + std::to_string(index) + " does not exist";
    if (ok) {
      const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
      ok = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
           (a.normalized && (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                             a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
      if (!ok) why = "component type " + std::to_string(a.componentType) + " is not float or a normalized byte or short";
    }
    ok = ok && read_floats<2>(model, index, uv1, why);
    if (ok && uv1.size() != pos.size())
      ok = false, why = std::to_string(uv1.size()) + " elements for " + std::to_string(pos.size()) + " vertices";
    for (std::size_t i = 0; ok && i < uv1.size(); ++i)
      if (!std::isfinite(uv1[i].x) || !std::isfinite(uv1[i].y)) ok = false, why = "element " + std::to_string(i) + " is not finite";
    if (!ok) {
      lc.invalid(ptr + "/attributes/TEXCOORD_1", why + " (" + label + ": no lightmap UVs)");
      uv1.clear();
    }
  }

  std::vector<Vertex> verts(pos.size());
  PrimitiveAsset p;
  p.bounds = {glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (std::size_t i = 0; i < pos.size(); ++i) {
    glm::vec3 x = pos[i];
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) {
      x = glm::vec3(0.0f);
      ++tally.non_finite;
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
  load_influences(model, attr, pos.size(), label, scene, p, tally, lc);

  p.first_index = static_cast<uint32_t>(scene.indices.size());
  p.index_count = static_cast<uint32_t>(idx.size());
  p.vertex_offset = static_cast<int32_t>(scene.vertices.size());
  p.vertex_count = static_cast<uint32_t>(verts.size());
  p.material = prim.material >= 0 && prim.material < static_cast<int>(scene.materials.size())
                   ? static_cast<uint32_t>(prim.material)
                   : default_material(scene);
  p.uv1 = std::move(uv1);
  scene.vertices.insert(scene.vertices.end(), verts.begin(), verts.end());
  scene.indices.insert(scene.indices.end(), idx.begin(), idx.end());
  out.primitives.push_back(p);
}

void load_meshes(const tinygltf::Model& model, SceneAsset& scene, const LoadContext& lc) {
  MeshTally tally;
  for (std::size_t mi = 0; mi < model.meshes.size(); ++mi) {
    const tinygltf::Mesh& mesh = model.meshes[mi];
    MeshAsset out;
    out.name = mesh.name.empty() ? "mesh" + std::to_string(mi) : mesh.name;
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) load_primitive(model, mi, pi, out, scene, tally, lc);
    scene.meshes.push_back(std::move(out));
  }
  if (tally.non_finite) lc.warn(std::to_string(tally.non_finite) + " non-finite vertex positions replaced by the origin");
  if (model.materials.empty()) lc.warn("no materials; using a default grey material");
  if (tally.influences.zero_weight)
    lc.warn(std::to_string(tally.influences.zero_weight) + " skinned vertices have no weight; bound to joint 0");
  if (tally.influences.over_four)
    lc.warn(std::to_string(tally.influences.over_four) +
            " skinned vertices have more than 4 influences; the 4 largest kept");
}

// What node `ni` (placed at `world`) holds: its mesh instance, camera and KHR_lights_punctual light.
// Records it in scene.scene_nodes (the hierarchy a glTF level keeps) under `parent`.
void place_node(const tinygltf::Model& model, int ni, const glm::mat4& world, const std::vector<int32_t>& skin_map,
                SceneAsset& scene, const LoadContext& lc, SceneNodeAsset& placed) {
  const tinygltf::Node& node = model.nodes[ni];
  placed.name = node.name;
  placed.gltf_node = ni;
  placed.world = world;
  placed.extras = node.extras_json_string;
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
    placed.instance = static_cast<int32_t>(scene.instances.size());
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
  if (ext == node.extensions.end() || !ext->second.Has("light")) return;
  const int li = ext->second.Get("light").GetNumberAsInt();
  if (li < 0 || li >= static_cast<int>(model.lights.size())) return;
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
  placed.light = static_cast<int32_t>(scene.lights.size());
  scene.lights.push_back(light);
}

// Flattens the node hierarchy of the default scene (or every root when there is none).
void place_nodes(const tinygltf::Model& model, const std::vector<int32_t>& skin_map, SceneAsset& scene,
                 const LoadContext& lc) {
  std::vector<int> roots;
  const int scene_index = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (scene_index < static_cast<int>(model.scenes.size())) {
    roots = model.scenes[scene_index].nodes;
    scene.scene_extras = model.scenes[scene_index].extras_json_string;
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
  std::function<void(int, const glm::mat4&, int, int32_t)> visit = [&](int ni, const glm::mat4& parent, int level,
                                                                       int32_t parent_node) {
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
    const glm::mat4 local = local_matrix(model.nodes[ni]);
    const glm::mat4 world = parent * local;
    SceneNodeAsset placed_node;
    placed_node.parent = parent_node;
    placed_node.local = local;
    place_node(model, ni, world, skin_map, scene, lc, placed_node);
    const auto self = static_cast<int32_t>(scene.scene_nodes.size());
    scene.scene_nodes.push_back(std::move(placed_node));
    for (int c : model.nodes[ni].children) visit(c, world, level + 1, self);
  };
  for (int r : roots) visit(r, glm::mat4(1.0f), 0, -1);
}

}  // namespace

SceneAsset load_gltf(const std::string& path, const GltfOptions& options) {
  SceneAsset scene;
  scene.source = path;
  LoadContext lc{path, &scene.warnings, options.lenient};
  tinygltf::Model model;
  read_model(path, options, lc, model, scene.files_read);
  load_textures_and_materials(model, scene, lc);
  load_meshes(model, scene, lc);
  const std::vector<int32_t> skin_map = load_skins(model, scene, lc);
  load_animations(model, scene, lc);
  place_nodes(model, skin_map, scene, lc);
  finish_skinned_instances(scene, lc);
  return scene;
}

}  // namespace halogen::render
