// See gltf_validate.h. The checks follow the glTF 2.0 specification's requirements for what
// Halogen reads; each names the JSON pointer of the offending value. All size arithmetic is in
// 64 bits with overflow checks (a byteOffset near 2^64 must be refused, not wrap).
#include "gltf_validate.h"

#include <cstring>
#include <functional>
#include <string_view>
#include <system_error>

#include "halogen/render/error.h"

namespace halogen::render::gltf {
namespace {

using nlohmann::json;

std::uint32_t read_u32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

std::string escape_key(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

struct Checker {
  const json& doc;
  const std::filesystem::path& dir;
  std::optional<std::size_t> glb_bin;
  std::vector<Problem> problems;

  void fail(const std::string& pointer, const std::string& what) { problems.push_back({pointer, what}); }

  const json* array(const char* name) const {
    auto it = doc.find(name);
    return it != doc.end() && it->is_array() ? &*it : nullptr;
  }
  std::size_t count(const char* name) const {
    const json* a = array(name);
    return a ? a->size() : 0;
  }

  // An unsigned integer, or nullopt with the problem recorded.
  std::optional<std::uint64_t> unsigned_value(const json& v, const std::string& ptr) {
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    if (v.is_number_integer())
      fail(ptr, "must be >= 0 (got " + v.dump() + ")");
    else
      fail(ptr, "must be an integer (got " + v.dump() + ")");
    return std::nullopt;
  }
  std::optional<std::uint64_t> field(const json& obj, const char* key, const std::string& ptr, bool required = false,
                                     std::uint64_t minimum = 0) {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail(ptr, std::string("required property '") + key + "' is missing");
      return std::nullopt;
    }
    const auto v = unsigned_value(*it, ptr + "/" + key);
    if (v && *v < minimum) {
      fail(ptr + "/" + key, "must be >= " + std::to_string(minimum) + " (got " + std::to_string(*v) + ")");
      return std::nullopt;
    }
    return v;
  }
  // A reference into the top-level array `target`.
  std::optional<std::uint64_t> reference(const json& obj, const char* key, const std::string& ptr, const char* target,
                                         bool required = false) {
    const auto v = field(obj, key, ptr, required);
    if (v && *v >= count(target)) {
      fail(ptr + "/" + key, std::string("index ") + std::to_string(*v) + " does not exist (" + target + " has " +
                                std::to_string(count(target)) + ")");
      return std::nullopt;
    }
    return v;
  }
  void reference_value(const json& v, const std::string& ptr, const char* target) {
    const auto i = unsigned_value(v, ptr);
    if (i && *i >= count(target))
      fail(ptr, std::string("index ") + std::to_string(*i) + " does not exist (" + target + " has " +
                    std::to_string(count(target)) + ")");
  }

  void asset() {
    auto it = doc.find("asset");
    if (it == doc.end() || !it->is_object()) return fail("/asset", "required object 'asset' is missing");
    auto v = it->find("version");
    if (v == it->end() || !v->is_string()) return fail("/asset/version", "required string 'version' is missing");
    const std::string version = v->get<std::string>();
    const std::size_t dot = version.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == version.size() ||
        version.find_first_not_of("0123456789.") != std::string::npos || version.find('.', dot + 1) != std::string::npos)
      return fail("/asset/version", "'" + version + "' is not MAJOR.MINOR");
    if (version.substr(0, dot) != "2")
      fail("/asset/version", "glTF " + version + " is not supported (Halogen reads glTF 2.x)");
    auto m = it->find("minVersion");
    if (m != it->end() && (!m->is_string() || m->get<std::string>().rfind("2.", 0) != 0 || m->get<std::string>() > version))
      fail("/asset/minVersion", "minVersion " + m->dump() + " is not 2.x at most version " + version);
  }

  void extensions() {
    const json* used = nullptr;
    auto u = doc.find("extensionsUsed");
    if (u != doc.end()) used = &*u;
    auto r = doc.find("extensionsRequired");
    if (r == doc.end()) return;
    if (!r->is_array()) return fail("/extensionsRequired", "must be an array of names");
    for (std::size_t i = 0; i < r->size(); ++i) {
      const std::string ptr = "/extensionsRequired/" + std::to_string(i);
      const json& name = (*r)[i];
      if (!name.is_string()) {
        fail(ptr, "must be a string");
        continue;
      }
      bool listed = false;
      if (used && used->is_array())
        for (const json& x : *used) listed = listed || x == name;
      if (!listed) fail(ptr, "required extension " + name.dump() + " is not in extensionsUsed");
      // Halogen implements no extension a file can require: KHR_lights_punctual is read when
      // used, and its absence never changes what a file means.
      if (name != "KHR_lights_punctual")
        fail(ptr, "required extension " + name.dump() + " is not supported by Halogen");
    }
  }

  // The data size of buffer i: GLB BIN chunk, data: URI or external file; nullopt if unknown.
  std::optional<std::uint64_t> buffer_data_size(const json& b, std::size_t i, const std::string& ptr) {
    auto uri = b.find("uri");
    if (uri == b.end()) {
      if (i == 0 && glb_bin) return *glb_bin;
      fail(ptr, "buffer has no uri and is not the GLB BIN chunk");
      return std::nullopt;
    }
    if (!uri->is_string()) {
      fail(ptr + "/uri", "must be a string");
      return std::nullopt;
    }
    const std::string u = uri->get<std::string>();
    if (u.rfind("data:", 0) == 0) {
      const std::size_t comma = u.find(',');
      // "data:4,...": the comma before index 7 once made compare() throw std::out_of_range
      // (found by the glTF fuzzer).
      if (comma == std::string::npos || !std::string_view(u).substr(0, comma).ends_with(";base64")) {
        fail(ptr + "/uri", "data URI is not base64");
        return std::nullopt;
      }
      std::uint64_t n = u.size() - comma - 1;
      std::uint64_t pad = 0;
      for (std::size_t k = u.size(); k > comma + 1 && u[k - 1] == '='; --k) ++pad;
      return n / 4 * 3 - std::min<std::uint64_t>(pad, n / 4 * 3);
    }
    std::string why;
    const auto file = resolve_uri(dir, u, why);
    if (!file) {
      fail(ptr + "/uri", why);
      return std::nullopt;
    }
    std::error_code ec;
    const auto size = std::filesystem::file_size(*file, ec);
    if (ec) {
      fail(ptr + "/uri", "'" + u + "' cannot be read (" + ec.message() + ")");
      return std::nullopt;
    }
    return size;
  }

  // Sizes of buffers and bufferViews (0 where unknown or invalid), for the accessor bounds.
  std::vector<std::uint64_t> view_length, view_offset, view_stride;
  std::vector<bool> view_ok;

  void buffers_and_views() {
    std::vector<std::uint64_t> buffer_length;
    std::vector<bool> buffer_ok;
    if (const json* bs = array("buffers")) {
      for (std::size_t i = 0; i < bs->size(); ++i) {
        const std::string ptr = "/buffers/" + std::to_string(i);
        const json& b = (*bs)[i];
        const auto length = field(b, "byteLength", ptr, true, 1);
        const auto data = buffer_data_size(b, i, ptr);
        buffer_length.push_back(length.value_or(0));
        buffer_ok.push_back(length && data);
        if (length && data && *data < *length)
          fail(ptr + "/byteLength", "is " + std::to_string(*length) + " bytes, but the data has only " +
                                        std::to_string(*data));
      }
    }
    if (const json* vs = array("bufferViews")) {
      for (std::size_t i = 0; i < vs->size(); ++i) {
        const std::string ptr = "/bufferViews/" + std::to_string(i);
        const json& v = (*vs)[i];
        const auto buffer = reference(v, "buffer", ptr, "buffers", true);
        const auto offset = field(v, "byteOffset", ptr);
        const auto length = field(v, "byteLength", ptr, true, 1);
        const auto stride = field(v, "byteStride", ptr);
        bool ok = buffer && length && (offset || !v.contains("byteOffset"));
        if (stride && (*stride < 4 || *stride > 252 || *stride % 4 != 0)) {
          fail(ptr + "/byteStride", "must be a multiple of 4 in [4, 252] (got " + std::to_string(*stride) + ")");
          ok = false;
        }
        if (ok && buffer_ok[*buffer]) {
          std::uint64_t end = 0;
          if (__builtin_add_overflow(offset.value_or(0), *length, &end) || end > buffer_length[*buffer]) {
            fail(ptr, "byteOffset " + std::to_string(offset.value_or(0)) + " + byteLength " + std::to_string(*length) +
                          " is past the end of buffer " + std::to_string(*buffer) + " (" +
                          std::to_string(buffer_length[*buffer]) + " bytes)");
            ok = false;
          }
        }
        view_length.push_back(length.value_or(0));
        view_offset.push_back(offset.value_or(0));
        view_stride.push_back(stride.value_or(0));
        view_ok.push_back(ok);
      }
    }
  }

  static std::uint64_t component_bytes(std::uint64_t type) {
    switch (type) {
      case 5120: case 5121: return 1;
      case 5122: case 5123: return 2;
      case 5125: case 5126: return 4;
      default: return 0;
    }
  }
  static std::uint64_t components(const std::string& type) {
    if (type == "SCALAR") return 1;
    if (type == "VEC2") return 2;
    if (type == "VEC3") return 3;
    if (type == "VEC4" || type == "MAT2") return 4;
    if (type == "MAT3") return 9;
    if (type == "MAT4") return 16;
    return 0;
  }

  void accessors() {
    const json* as = array("accessors");
    if (!as) return;
    for (std::size_t i = 0; i < as->size(); ++i) {
      const std::string ptr = "/accessors/" + std::to_string(i);
      const json& a = (*as)[i];
      const auto view = reference(a, "bufferView", ptr, "bufferViews");
      const auto offset = field(a, "byteOffset", ptr);
      const auto count = field(a, "count", ptr, true, 1);
      const auto ctype = field(a, "componentType", ptr, true);
      std::uint64_t csize = 0;
      if (ctype) {
        csize = component_bytes(*ctype);
        if (csize == 0) fail(ptr + "/componentType", "unknown component type " + std::to_string(*ctype));
      }
      auto type = a.find("type");
      std::uint64_t n = 0;
      if (type == a.end() || !type->is_string())
        fail(ptr, "required string 'type' is missing");
      else if ((n = components(type->get<std::string>())) == 0)
        fail(ptr + "/type", "unknown type " + type->dump());
      if (a.contains("sparse")) fail(ptr + "/sparse", "sparse accessors are not supported by Halogen");
      if (!view || !count || !ctype || csize == 0 || n == 0 || !view_ok[*view]) continue;
      if (offset && *offset % csize != 0)
        fail(ptr + "/byteOffset", "must be a multiple of the component size " + std::to_string(csize));
      else if ((view_offset[*view] + offset.value_or(0)) % csize != 0)
        fail(ptr, "the total byteOffset " + std::to_string(view_offset[*view] + offset.value_or(0)) +
                      " (bufferView's and accessor's) is not a multiple of the component size " + std::to_string(csize));
      // byteOffset + stride * (count - 1) + element size <= the view's length, overflow-safe.
      const std::uint64_t element = csize * n;
      const std::uint64_t stride = view_stride[*view] ? view_stride[*view] : element;
      std::uint64_t span = 0, end = 0;
      if (__builtin_mul_overflow(stride, *count - 1, &span) || __builtin_add_overflow(span, element, &end) ||
          __builtin_add_overflow(end, offset.value_or(0), &end) || end > view_length[*view])
        fail(ptr, "byteOffset " + std::to_string(offset.value_or(0)) + " with " + std::to_string(*count) +
                      " elements of stride " + std::to_string(stride) + " is past the end of bufferView " +
                      std::to_string(*view) + " (" + std::to_string(view_length[*view]) + " bytes)");
    }
  }

  void texture_info(const json& m, const char* key, const std::string& ptr) {
    auto it = m.find(key);
    if (it == m.end() || !it->is_object()) return;
    reference(*it, "index", ptr + "/" + key, "textures", true);
  }

  void meshes_materials_textures() {
    if (const json* ms = array("meshes")) {
      for (std::size_t i = 0; i < ms->size(); ++i) {
        const std::string ptr = "/meshes/" + std::to_string(i);
        auto prims = (*ms)[i].find("primitives");
        if (prims == (*ms)[i].end() || !prims->is_array() || prims->empty()) {
          fail(ptr, "required non-empty array 'primitives' is missing");
          continue;
        }
        for (std::size_t p = 0; p < prims->size(); ++p) {
          const std::string pp = ptr + "/primitives/" + std::to_string(p);
          const json& prim = (*prims)[p];
          auto attrs = prim.find("attributes");
          if (attrs == prim.end() || !attrs->is_object()) {
            fail(pp, "required object 'attributes' is missing");
          } else {
            for (auto it = attrs->begin(); it != attrs->end(); ++it)
              reference_value(it.value(), pp + "/attributes/" + escape_key(it.key()), "accessors");
          }
          reference(prim, "indices", pp, "accessors");
          reference(prim, "material", pp, "materials");
          auto mode = prim.find("mode");
          if (mode != prim.end() && (!mode->is_number_unsigned() || mode->get<std::uint64_t>() > 6))
            fail(pp + "/mode", "must be 0 to 6 (got " + mode->dump() + ")");
        }
      }
    }
    if (const json* ms = array("materials")) {
      for (std::size_t i = 0; i < ms->size(); ++i) {
        const std::string ptr = "/materials/" + std::to_string(i);
        const json& m = (*ms)[i];
        auto pbr = m.find("pbrMetallicRoughness");
        if (pbr != m.end() && pbr->is_object()) {
          texture_info(*pbr, "baseColorTexture", ptr + "/pbrMetallicRoughness");
          texture_info(*pbr, "metallicRoughnessTexture", ptr + "/pbrMetallicRoughness");
        }
        for (const char* key : {"normalTexture", "occlusionTexture", "emissiveTexture"}) texture_info(m, key, ptr);
      }
    }
    if (const json* ts = array("textures")) {
      for (std::size_t i = 0; i < ts->size(); ++i) {
        const std::string ptr = "/textures/" + std::to_string(i);
        reference((*ts)[i], "source", ptr, "images");
        reference((*ts)[i], "sampler", ptr, "samplers");
      }
    }
    if (const json* is = array("images")) {
      for (std::size_t i = 0; i < is->size(); ++i) {
        const std::string ptr = "/images/" + std::to_string(i);
        const json& img = (*is)[i];
        reference(img, "bufferView", ptr, "bufferViews");
        auto uri = img.find("uri");
        if (uri != img.end() && uri->is_string() && uri->get<std::string>().rfind("data:", 0) != 0) {
          std::string why;
          const auto file = resolve_uri(dir, uri->get<std::string>(), why);
          std::error_code ec;
          if (!file)
            fail(ptr + "/uri", why);
          else if (!std::filesystem::is_regular_file(*file, ec))
            fail(ptr + "/uri", "'" + uri->get<std::string>() + "' does not exist in the model's folder");
        }
      }
    }
  }

  void skins_animations_cameras() {
    if (const json* ss = array("skins")) {
      for (std::size_t i = 0; i < ss->size(); ++i) {
        const std::string ptr = "/skins/" + std::to_string(i);
        const json& s = (*ss)[i];
        reference(s, "inverseBindMatrices", ptr, "accessors");
        reference(s, "skeleton", ptr, "nodes");
        auto joints = s.find("joints");
        if (joints == s.end() || !joints->is_array() || joints->empty()) {
          fail(ptr, "required non-empty array 'joints' is missing");
          continue;
        }
        for (std::size_t j = 0; j < joints->size(); ++j)
          reference_value((*joints)[j], ptr + "/joints/" + std::to_string(j), "nodes");
      }
    }
    if (const json* as = array("animations")) {
      for (std::size_t i = 0; i < as->size(); ++i) {
        const std::string ptr = "/animations/" + std::to_string(i);
        const json& a = (*as)[i];
        auto samplers = a.find("samplers");
        const std::size_t nsamplers = samplers != a.end() && samplers->is_array() ? samplers->size() : 0;
        for (std::size_t k = 0; k < nsamplers; ++k) {
          reference((*samplers)[k], "input", ptr + "/samplers/" + std::to_string(k), "accessors", true);
          reference((*samplers)[k], "output", ptr + "/samplers/" + std::to_string(k), "accessors", true);
        }
        auto channels = a.find("channels");
        if (channels == a.end() || !channels->is_array()) continue;
        for (std::size_t c = 0; c < channels->size(); ++c) {
          const std::string cp = ptr + "/channels/" + std::to_string(c);
          const json& ch = (*channels)[c];
          const auto s = field(ch, "sampler", cp, true);
          if (s && *s >= nsamplers)
            fail(cp + "/sampler", "index " + std::to_string(*s) + " does not exist (the animation has " +
                                      std::to_string(nsamplers) + " samplers)");
          auto target = ch.find("target");
          if (target != ch.end() && target->is_object()) reference(*target, "node", cp + "/target", "nodes");
        }
      }
    }
  }

  // glTF requires the node graph to be a forest: one parent at most, no cycles; Halogen also
  // bounds its depth (kMaxNodeDepth).
  void nodes_and_scenes() {
    const json* ns = array("nodes");
    const std::size_t n = ns ? ns->size() : 0;
    std::vector<std::int64_t> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      const std::string ptr = "/nodes/" + std::to_string(i);
      const json& node = (*ns)[i];
      reference(node, "mesh", ptr, "meshes");
      reference(node, "skin", ptr, "skins");
      reference(node, "camera", ptr, "cameras");
      auto children = node.find("children");
      if (children == node.end() || !children->is_array()) continue;
      for (std::size_t c = 0; c < children->size(); ++c) {
        const std::string cp = ptr + "/children/" + std::to_string(c);
        const auto child = unsigned_value((*children)[c], cp);
        if (!child) continue;
        if (*child >= n) {
          fail(cp, "index " + std::to_string(*child) + " does not exist (nodes has " + std::to_string(n) + ")");
        } else if (*child == i) {
          fail(cp, "node " + std::to_string(i) + " is its own child");
        } else if (parent[*child] >= 0) {
          fail(cp, "node " + std::to_string(*child) + " already has parent node " + std::to_string(parent[*child]) +
                       " (the node graph must be a forest)");
        } else {
          parent[*child] = static_cast<std::int64_t>(i);
        }
      }
    }
    // With one parent each, a cycle is a walk up that never reaches a root.
    std::vector<int> depth(n, -1);  // -1 unknown, -2 on the current walk
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::size_t> walk;
      std::int64_t at = static_cast<std::int64_t>(i);
      while (at >= 0 && depth[at] == -1) {
        depth[at] = -2;
        walk.push_back(static_cast<std::size_t>(at));
        at = parent[at];
      }
      if (at >= 0 && depth[at] == -2) {  // back on this walk: a cycle
        fail("/nodes/" + std::to_string(at), "node " + std::to_string(at) + " is its own ancestor (a cycle)");
        for (std::size_t w : walk) depth[w] = 0;
        continue;
      }
      int d = at >= 0 ? depth[at] + 1 : 0;
      for (auto w = walk.rbegin(); w != walk.rend(); ++w, ++d) {
        depth[*w] = d;
        if (d == kMaxNodeDepth + 1)
          fail("/nodes/" + std::to_string(*w), "node " + std::to_string(*w) + " is deeper than " +
                                                   std::to_string(kMaxNodeDepth) + " levels");
      }
    }
    if (const json* ss = array("scenes")) {
      for (std::size_t s = 0; s < ss->size(); ++s) {
        auto nodes = (*ss)[s].find("nodes");
        if (nodes == (*ss)[s].end() || !nodes->is_array()) continue;
        for (std::size_t k = 0; k < nodes->size(); ++k) {
          const std::string ptr = "/scenes/" + std::to_string(s) + "/nodes/" + std::to_string(k);
          const auto node = unsigned_value((*nodes)[k], ptr);
          if (!node) continue;
          if (*node >= n)
            fail(ptr, "index " + std::to_string(*node) + " does not exist (nodes has " + std::to_string(n) + ")");
          else if (parent[*node] >= 0)
            fail(ptr, "node " + std::to_string(*node) + " is not a root (its parent is node " +
                          std::to_string(parent[*node]) + ")");
        }
      }
    }
    reference(doc, "scene", "", "scenes");
  }

  void top_level_types() {
    for (const char* key : {"accessors", "animations", "buffers", "bufferViews", "cameras", "images", "materials",
                            "meshes", "nodes", "samplers", "scenes", "skins", "textures"}) {
      auto it = doc.find(key);
      if (it == doc.end()) continue;
      if (!it->is_array()) {
        fail(std::string("/") + key, "must be an array");
        continue;
      }
      for (std::size_t i = 0; i < it->size(); ++i)
        if (!(*it)[i].is_object()) fail(std::string("/") + key + "/" + std::to_string(i), "must be an object");
    }
  }
};

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

GlbChunks split_glb(const std::vector<unsigned char>& bytes, const std::string& file) {
  const std::string where = "glTF '" + file + "': ";
  const std::size_t size = bytes.size();
  if (size < 12)
    throw Error(where + "GLB header needs 12 bytes, the file has " + std::to_string(size));
  if (std::memcmp(bytes.data(), "glTF", 4) != 0) throw Error(where + "not a GLB file (the magic is not 'glTF')");
  const std::uint32_t version = read_u32(bytes.data() + 4);
  if (version != 2)
    throw Error(where + "GLB version " + std::to_string(version) + " is not supported (Halogen reads GLB version 2)");
  const std::uint32_t length = read_u32(bytes.data() + 8);
  if (length != size)
    throw Error(where + "GLB header length is " + std::to_string(length) + " bytes, the file has " + std::to_string(size));
  GlbChunks out;
  std::size_t at = 12;
  bool first = true;
  while (at < size) {
    if (size - at < 8)
      throw Error(where + "GLB chunk header at byte " + std::to_string(at) + " needs 8 bytes, " +
                  std::to_string(size - at) + " are left");
    const std::uint32_t chunk = read_u32(bytes.data() + at);
    const std::uint32_t type = read_u32(bytes.data() + at + 4);
    const char* name = type == 0x4E4F534Au ? "JSON" : type == 0x004E4942u ? "BIN" : "unknown";
    if (chunk % 4 != 0)
      throw Error(where + "GLB " + name + " chunk at byte " + std::to_string(at) + " has length " +
                  std::to_string(chunk) + ", not a multiple of 4");
    if (chunk > size - at - 8)
      throw Error(where + "GLB " + name + " chunk at byte " + std::to_string(at) + " has length " +
                  std::to_string(chunk) + ", but only " + std::to_string(size - at - 8) + " bytes follow its header");
    if (first && type != 0x4E4F534Au) throw Error(where + "GLB first chunk is not JSON");
    if (first && chunk == 0) throw Error(where + "GLB JSON chunk is empty (length 0)");
    if (first) {
      out.json.assign(reinterpret_cast<const char*>(bytes.data() + at + 8), chunk);
    } else if (type == 0x004E4942u) {
      if (out.has_bin) throw Error(where + "GLB has a second BIN chunk at byte " + std::to_string(at));
      if (chunk == 0) throw Error(where + "GLB BIN chunk at byte " + std::to_string(at) + " is empty (length 0)");
      out.has_bin = true;
      out.bin_offset = at + 8;
      out.bin_size = chunk;
    } else if (type == 0x4E4F534Au) {
      throw Error(where + "GLB has a second JSON chunk at byte " + std::to_string(at));
    }
    first = false;
    at += 8 + std::size_t{chunk};
  }
  if (first) throw Error(where + "GLB has no JSON chunk (the file ends after its 12-byte header)");
  return out;
}

bool inside_folder(const std::filesystem::path& dir, const std::filesystem::path& file) {
  std::error_code ec;
  const std::filesystem::path base = std::filesystem::weakly_canonical(dir.empty() ? "." : dir, ec);
  if (ec) return false;
  const std::filesystem::path full = std::filesystem::weakly_canonical(file, ec);
  if (ec) return false;
  auto b = base.begin(), f = full.begin();
  for (; b != base.end(); ++b, ++f)
    if (f == full.end() || *b != *f) return false;
  return f != full.end();  // strictly below the folder
}

std::optional<std::filesystem::path> resolve_uri(const std::filesystem::path& dir, const std::string& uri,
                                                 std::string& why) {
  std::string decoded;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      decoded += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      decoded += uri[i];
    }
  }
  if (decoded.empty()) {
    why = "the URI is empty";
    return std::nullopt;
  }
  if (decoded.find('\0') != std::string::npos || decoded.find("://") != std::string::npos) {
    why = "'" + uri + "' is not a relative file URI";
    return std::nullopt;
  }
  const std::filesystem::path rel(decoded);
  if (rel.is_absolute()) {
    why = "'" + uri + "' is an absolute path (URIs are resolved inside the model's folder only)";
    return std::nullopt;
  }
  const std::filesystem::path full = (dir.empty() ? std::filesystem::path(".") : dir) / rel;
  if (!inside_folder(dir, full)) {
    why = "'" + uri + "' leaves the model's folder (after normalising, symlinks included)";
    return std::nullopt;
  }
  return full.lexically_normal();
}

std::vector<Problem> validate(const json& doc, const std::filesystem::path& dir, std::optional<std::size_t> glb_bin) {
  if (!doc.is_object()) return {{"", "the document is not a JSON object"}};
  Checker c{doc, dir, glb_bin, {}};
  c.asset();
  c.extensions();
  c.top_level_types();
  if (!c.problems.empty()) return c.problems;  // the rest reads the arrays as objects
  c.buffers_and_views();
  c.accessors();
  c.meshes_materials_textures();
  c.skins_animations_cameras();
  c.nodes_and_scenes();
  if (c.problems.empty()) check_semantics(doc, c.problems);  // it trusts the references
  check_lights(doc, c.problems);
  return c.problems;
}

}  // namespace halogen::render::gltf
