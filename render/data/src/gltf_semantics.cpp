// The semantic half of the glTF validation (gltf_validate.h): what each accessor is used for
// and whether its format fits (mesh attributes, indices, skins, animation samplers), accessors
// used two ways, bufferViews shared without a stride, array lengths and value ranges of nodes,
// materials and accessor bounds, declared extensions. Each rule is one the Khronos
// glTF-Validator reports as an error (its code in the comment); gltf_validate.cpp runs it after
// the references are known to be in range.
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "gltf_validate.h"

namespace halogen::render::gltf {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126, kUByte = 5121, kUShort = 5123, kUInt = 5125, kByte = 5120, kShort = 5122;

struct Semantics {
  const json& doc;
  std::vector<Problem>& problems;
  std::map<std::uint64_t, std::string> accessor_use;  // ACCESSOR_USAGE_OVERRIDE
  std::map<std::uint64_t, std::string> view_use;      // BUFFER_VIEW_TARGET_OVERRIDE

  void fail(const std::string& ptr, const std::string& what) { problems.push_back({ptr, what}); }

  const json& arr(const char* name) const {
    static const json empty = json::array();
    auto it = doc.find(name);
    return it != doc.end() && it->is_array() ? *it : empty;
  }
  const json* accessor(const json& index) const {
    const json& as = arr("accessors");
    return index.is_number_unsigned() && index.get<std::uint64_t>() < as.size() ? &as[index.get<std::size_t>()] : nullptr;
  }
  static std::string type_of(const json& a) { return a.value("type", std::string()); }
  static int ctype_of(const json& a) { return a.value("componentType", 0); }
  static bool normalized(const json& a) { return a.value("normalized", false); }
  static std::uint64_t count_of(const json& a) {
    auto c = a.find("count");
    return c != a.end() && c->is_number_unsigned() ? c->get<std::uint64_t>() : 0;
  }

  // One accessor, one use (a vertex attribute, indices, IBMs, animation input or output); the
  // bufferView under it likewise serves vertices, indices, or other data, never two of them.
  void use(const json& index, const std::string& ptr, const std::string& what, const std::string& view_kind) {
    if (!index.is_number_unsigned()) return;
    const std::uint64_t i = index.get<std::uint64_t>();
    auto [it, fresh] = accessor_use.emplace(i, what);
    if (!fresh && it->second != what)
      fail(ptr, "accessor " + std::to_string(i) + " is used as " + what + " and as " + it->second);
    const json* a = accessor(index);
    if (a == nullptr) return;
    auto v = a->find("bufferView");
    if (v == a->end() || !v->is_number_unsigned()) return;
    auto [vt, vfresh] = view_use.emplace(v->get<std::uint64_t>(), view_kind);
    if (!vfresh && vt->second != view_kind)
      fail(ptr, "bufferView " + std::to_string(v->get<std::uint64_t>()) + " holds " + view_kind + " and " + vt->second);
    const json& views = arr("bufferViews");
    if (v->get<std::size_t>() < views.size()) {
      const json target = views[v->get<std::size_t>()].value("target", json());
      const int want = view_kind == "vertex data" ? 34962 : view_kind == "indices" ? 34963 : 0;
      // Only the two targets glTF defines conflict; other values are not errors to the validator.
      if ((target == json(34962) || target == json(34963)) && target != json(want))
        fail(ptr, "bufferView " + std::to_string(v->get<std::uint64_t>()) + " has target " + target.dump() +
                      " but holds " + view_kind);
    }
  }

  bool has_stride(const json& a) const {
    auto v = a.find("bufferView");
    if (v == a.end() || !v->is_number_unsigned() || v->get<std::size_t>() >= arr("bufferViews").size()) return false;
    return arr("bufferViews")[v->get<std::size_t>()].contains("byteStride");
  }

  // MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT, MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT,
  // MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS, MESH_PRIMITIVE_ACCESSOR_WITHOUT_BYTESTRIDE,
  // MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT, MESH_PRIMITIVE_TOO_FEW_TEXCOORDS.
  void primitive(const json& prim, const std::string& pp) {
    auto attrs = prim.find("attributes");
    if (attrs == prim.end() || !attrs->is_object()) return;
    std::uint64_t count = 0;
    std::map<std::uint64_t, std::set<std::uint64_t>> per_view;  // bufferView -> accessors in it
    int joints = 0, weights = 0;
    std::set<std::string> texcoords;
    for (auto it = attrs->begin(); it != attrs->end(); ++it) {
      const std::string name = it.key();
      const std::string ptr = pp + "/attributes/" + name;
      const json* a = accessor(it.value());
      if (a == nullptr) continue;
      use(it.value(), ptr, "a vertex attribute", "vertex data");
      const std::string type = type_of(*a);
      const int ct = ctype_of(*a);
      const bool norm = normalized(*a);
      const std::string base = name.substr(0, name.find('_'));
      bool ok = true;
      if (name == "POSITION" || name == "NORMAL")
        ok = type == "VEC3" && ct == kFloat;
      else if (name == "TANGENT")
        ok = type == "VEC4" && ct == kFloat;
      else if (base == "TEXCOORD")
        ok = type == "VEC2" && (ct == kFloat || ((ct == kUByte || ct == kUShort) && norm));
      else if (base == "COLOR")
        ok = (type == "VEC3" || type == "VEC4") && (ct == kFloat || ((ct == kUByte || ct == kUShort) && norm));
      else if (base == "JOINTS")
        ok = type == "VEC4" && (ct == kUByte || ct == kUShort) && !norm;
      else if (base == "WEIGHTS")
        ok = type == "VEC4" && (ct == kFloat || ((ct == kUByte || ct == kUShort) && norm));
      if (!ok) fail(ptr, "accessor format " + type + "/" + std::to_string(ct) + " is not valid for " + name);
      if (base == "TEXCOORD") texcoords.insert(name);
      if (name == "POSITION" && (!a->contains("min") || !a->contains("max")))
        fail(ptr, "a POSITION accessor must have min and max");
      const std::uint64_t n = count_of(*a);
      if (count == 0)
        count = n;
      else if (n != count)
        fail(ptr, "count " + std::to_string(n) + " differs from the primitive's other attributes (" +
                      std::to_string(count) + ")");
      auto v = a->find("bufferView");
      if (v != a->end() && v->is_number_unsigned() && !has_stride(*a))
        per_view[v->get<std::uint64_t>()].insert(it.value().get<std::uint64_t>());
      joints += base == "JOINTS";
      weights += base == "WEIGHTS";
    }
    for (const auto& [view, accessors] : per_view)
      if (accessors.size() > 1)
        fail(pp + "/attributes", "bufferView " + std::to_string(view) + " holds " + std::to_string(accessors.size()) +
                                     " attribute accessors but has no byteStride");
    if (joints != weights)
      fail(pp + "/attributes", std::to_string(joints) + " JOINTS attributes and " + std::to_string(weights) + " WEIGHTS");
    auto indices = prim.find("indices");
    if (indices != prim.end()) {
      if (const json* a = accessor(*indices)) {
        use(*indices, pp + "/indices", "indices", "indices");
        const int ct = ctype_of(*a);
        if (type_of(*a) != "SCALAR" || (ct != kUByte && ct != kUShort && ct != kUInt) || normalized(*a))
          fail(pp + "/indices", "indices must be SCALAR unsigned byte, short or int, not normalized");
        if (has_stride(*a)) fail(pp + "/indices", "an indices bufferView must not have byteStride");
      }
    }
    auto material = prim.find("material");
    if (material != prim.end() && material->is_number_unsigned() &&
        material->get<std::size_t>() < arr("materials").size()) {
      const json& m = arr("materials")[material->get<std::size_t>()];
      auto need = [&](const json& info, const std::string& where) {
        if (!info.is_object()) return;
        const int tc = info.value("texCoord", 0);
        if (!texcoords.count("TEXCOORD_" + std::to_string(tc)))
          fail(pp + "/material", where + " needs TEXCOORD_" + std::to_string(tc) + ", which the primitive lacks");
      };
      const std::string mp = "/materials/" + std::to_string(material->get<std::size_t>());
      if (auto pbr = m.find("pbrMetallicRoughness"); pbr != m.end() && pbr->is_object())
        for (const char* k : {"baseColorTexture", "metallicRoughnessTexture"})
          if (pbr->contains(k)) need((*pbr)[k], mp + "/pbrMetallicRoughness/" + k);
      for (const char* k : {"normalTexture", "occlusionTexture", "emissiveTexture"})
        if (m.contains(k)) need(m[k], mp + "/" + k);
    }
  }

  // ARRAY_LENGTH_NOT_IN_LIST, VALUE_NOT_IN_RANGE, TYPE_MISMATCH on fixed-size number arrays.
  bool numbers(const json& obj, const char* key, const std::string& ptr, std::size_t length, double low, double high) {
    auto it = obj.find(key);
    if (it == obj.end()) return true;
    const std::string p = ptr + "/" + key;
    if (!it->is_array() || it->size() != length) {
      fail(p, std::string("must be an array of ") + std::to_string(length) + " numbers");
      return false;
    }
    for (std::size_t i = 0; i < length; ++i) {
      if (!(*it)[i].is_number()) {
        fail(p + "/" + std::to_string(i), "must be a number");
        return false;
      }
      const double v = (*it)[i].get<double>();
      if (!(v >= low && v <= high)) {
        fail(p + "/" + std::to_string(i), "value " + (*it)[i].dump() + " is out of range");
        return false;
      }
    }
    return true;
  }
  void number(const json& obj, const char* key, const std::string& ptr, double low, double high) {
    auto it = obj.find(key);
    if (it == obj.end()) return;
    if (!it->is_number() || !(it->get<double>() >= low && it->get<double>() <= high))
      fail(ptr + "/" + key, "value " + it->dump() + " is out of range");
  }

  void nodes() {
    const double inf = INFINITY;
    const json& ns = arr("nodes");
    for (std::size_t i = 0; i < ns.size(); ++i) {
      const std::string ptr = "/nodes/" + std::to_string(i);
      numbers(ns[i], "translation", ptr, 3, -inf, inf);
      if (numbers(ns[i], "rotation", ptr, 4, -1.0, 1.0) && ns[i].contains("rotation")) {
        double len2 = 0;
        for (const json& c : ns[i]["rotation"]) len2 += c.get<double>() * c.get<double>();
        if (!(std::abs(std::sqrt(len2) - 1.0) <= kUnitLengthTolerance))
          fail(ptr + "/rotation", "the rotation quaternion is not normalised");
      }
      numbers(ns[i], "scale", ptr, 3, -inf, inf);
      numbers(ns[i], "matrix", ptr, 16, -inf, inf);
    }
  }

  void materials() {
    const json& ms = arr("materials");
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const std::string ptr = "/materials/" + std::to_string(i);
      const json& m = ms[i];
      if (auto pbr = m.find("pbrMetallicRoughness"); pbr != m.end() && pbr->is_object()) {
        numbers(*pbr, "baseColorFactor", ptr + "/pbrMetallicRoughness", 4, 0.0, 1.0);
        number(*pbr, "metallicFactor", ptr + "/pbrMetallicRoughness", 0.0, 1.0);
        number(*pbr, "roughnessFactor", ptr + "/pbrMetallicRoughness", 0.0, 1.0);
      }
      numbers(m, "emissiveFactor", ptr, 3, 0.0, 1.0);
      number(m, "alphaCutoff", ptr, 0.0, INFINITY);
      if (auto occ = m.find("occlusionTexture"); occ != m.end() && occ->is_object())
        number(*occ, "strength", ptr + "/occlusionTexture", 0.0, 1.0);
      if (auto mode = m.find("alphaMode");
          mode != m.end() && *mode != "OPAQUE" && *mode != "MASK" && *mode != "BLEND")
        fail(ptr + "/alphaMode", "must be OPAQUE, MASK or BLEND (got " + mode->dump() + ")");
    }
  }

  // Accessor min/max: one entry per component, each within the component type's range
  // (ARRAY_LENGTH_NOT_IN_LIST, INVALID_GL_VALUE); whether they match the data is not checked.
  // A byteOffset needs a bufferView (UNSATISFIED_DEPENDENCY).
  void accessor_bounds() {
    static const std::map<std::string, std::size_t> components = {
        {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};
    const json& as = arr("accessors");
    for (std::size_t i = 0; i < as.size(); ++i) {
      const std::string ptr = "/accessors/" + std::to_string(i);
      const json& a = as[i];
      if (a.contains("byteOffset") && !a.contains("bufferView"))
        fail(ptr + "/byteOffset", "a byteOffset needs a bufferView");
      auto n = components.find(type_of(a));
      if (n == components.end()) continue;
      double low = -INFINITY, high = INFINITY;
      switch (ctype_of(a)) {
        case kByte: low = -128, high = 127; break;
        case kUByte: low = 0, high = 255; break;
        case kShort: low = -32768, high = 32767; break;
        case kUShort: low = 0, high = 65535; break;
        case kUInt: low = 0, high = 4294967295.0; break;
        default: break;
      }
      numbers(a, "min", ptr, n->second, low, high);
      numbers(a, "max", ptr, n->second, low, high);
    }
  }

  // SKIN_IBM_INVALID_FORMAT, SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE, SKIN_IBM_INVALID_COUNT,
  // DUPLICATE_ELEMENTS in joints.
  void skins() {
    const json& ss = arr("skins");
    for (std::size_t i = 0; i < ss.size(); ++i) {
      const std::string ptr = "/skins/" + std::to_string(i);
      const json& s = ss[i];
      const std::size_t joints = s.contains("joints") && s["joints"].is_array() ? s["joints"].size() : 0;
      if (joints) {
        std::set<json> seen;
        for (std::size_t j = 0; j < joints; ++j)
          if (!seen.insert(s["joints"][j]).second) fail(ptr + "/joints/" + std::to_string(j), "duplicate joint");
      }
      if (s.contains("skeleton") && s["skeleton"].is_number_unsigned() && joints) {  // SKIN_SKELETON_INVALID
        const json& ns = arr("nodes");
        std::vector<std::int64_t> parent(ns.size(), -1);
        for (std::size_t n = 0; n < ns.size(); ++n)
          for (const json& c : ns[n].value("children", json::array()))
            if (c.is_number_unsigned() && c.get<std::size_t>() < ns.size()) parent[c.get<std::size_t>()] = std::int64_t(n);
        const auto root = s["skeleton"].get<std::int64_t>();
        for (const json& j : s["joints"]) {
          if (!j.is_number_unsigned() || j.get<std::size_t>() >= ns.size()) continue;
          std::int64_t at = j.get<std::int64_t>();
          for (std::size_t steps = 0; at >= 0 && at != root && steps <= ns.size(); ++steps) at = parent[at];
          if (at != root) {
            fail(ptr + "/skeleton", "node " + s["skeleton"].dump() + " is not an ancestor of joint node " + j.dump());
            break;
          }
        }
      }
      auto ibm = s.find("inverseBindMatrices");
      if (ibm == s.end()) continue;
      const json* a = accessor(*ibm);
      if (a == nullptr) continue;
      use(*ibm, ptr + "/inverseBindMatrices", "inverse bind matrices", "inverse bind matrices");
      if (type_of(*a) != "MAT4" || ctype_of(*a) != kFloat)
        fail(ptr + "/inverseBindMatrices", "inverse bind matrices must be MAT4 FLOAT");
      if (has_stride(*a)) fail(ptr + "/inverseBindMatrices", "an inverse bind matrix bufferView must not have byteStride");
      if (count_of(*a) < joints)
        fail(ptr + "/inverseBindMatrices", std::to_string(count_of(*a)) + " matrices for " + std::to_string(joints) +
                                                " joints");
    }
  }

  // ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT, _WITHOUT_BOUNDS, _OUTPUT_ACCESSOR_INVALID_
  // FORMAT and _COUNT, ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE, unknown paths.
  void animations() {
    const json& as = arr("animations");
    for (std::size_t i = 0; i < as.size(); ++i) {
      const std::string ptr = "/animations/" + std::to_string(i);
      const json& anim = as[i];
      const json samplers = anim.value("samplers", json::array());
      for (std::size_t k = 0; k < samplers.size(); ++k) {
        const std::string sp = ptr + "/samplers/" + std::to_string(k);
        const json& s = samplers[k];
        const json* in = accessor(s.value("input", json()));
        const json* out = accessor(s.value("output", json()));
        if (in) {
          use(s["input"], sp + "/input", "an animation input", "animation data");
          if (type_of(*in) != "SCALAR" || ctype_of(*in) != kFloat) fail(sp + "/input", "input must be SCALAR FLOAT");
          if (!in->contains("min") || !in->contains("max")) fail(sp + "/input", "an input accessor must have min and max");
          if (has_stride(*in)) fail(sp + "/input", "an animation accessor's bufferView must not have byteStride");
        }
        if (out) {
          use(s["output"], sp + "/output", "an animation output", "animation data");
          if (has_stride(*out)) fail(sp + "/output", "an animation accessor's bufferView must not have byteStride");
        }
        const std::string interpolation = s.value("interpolation", std::string("LINEAR"));
        if (interpolation != "LINEAR" && interpolation != "STEP" && interpolation != "CUBICSPLINE")
          fail(sp + "/interpolation", "must be LINEAR, STEP or CUBICSPLINE");
        if (in && out && !(anim.contains("channels") && anim["channels"].is_array())) continue;
        if (!in || !out) continue;
        // Output keys per input key: 1, or 3 for cubic splines, times the morph targets for
        // weights (checked per channel below).
        std::uint64_t per_key = interpolation == "CUBICSPLINE" ? 3 : 1;
        for (const json& ch : anim["channels"]) {
          if (ch.value("sampler", json()) != json(k)) continue;
          const json target = ch.value("target", json::object());
          const std::string path = target.value("path", std::string());
          if (path != "weights" && count_of(*out) != count_of(*in) * per_key)
            fail(sp + "/output", "output count " + std::to_string(count_of(*out)) + ", expected " +
                                     std::to_string(count_of(*in) * per_key));
          bool ok = true;
          if (path == "translation" || path == "scale")
            ok = type_of(*out) == "VEC3" && ctype_of(*out) == kFloat;
          else if (path == "rotation")
            ok = type_of(*out) == "VEC4" &&
                 (ctype_of(*out) == kFloat || (normalized(*out) && ctype_of(*out) != kUInt && ctype_of(*out) != kFloat));
          else if (path == "weights")
            ok = type_of(*out) == "SCALAR";
          if (!ok) fail(sp + "/output", "output format does not fit the path '" + path + "'");
        }
      }
      const json channels = anim.value("channels", json::array());
      std::map<std::pair<json, std::string>, std::size_t> targets;  // ANIMATION_DUPLICATE_TARGETS
      for (std::size_t c = 0; c < channels.size(); ++c) {
        const json target = channels[c].value("target", json::object());
        const std::string path = target.value("path", std::string());
        if (path != "translation" && path != "rotation" && path != "scale" && path != "weights")
          fail(ptr + "/channels/" + std::to_string(c) + "/target/path", "unknown path '" + path + "'");
        if (!target.contains("node")) continue;
        auto [it, fresh] = targets.emplace(std::make_pair(target["node"], path), c);
        if (!fresh)
          fail(ptr + "/channels/" + std::to_string(c) + "/target",
               "the same target as channel " + std::to_string(it->second));
      }
    }
  }

  // UNDECLARED_EXTENSION: an extension object whose name extensionsUsed does not list.
  void extensions(const json& node, const std::string& ptr, const std::set<std::string>& used) {
    if (node.is_object()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string p = ptr + "/" + it.key();
        if (it.key() == "extensions" && it->is_object()) {
          for (auto e = it->begin(); e != it->end(); ++e)
            if (!used.count(e.key())) fail(p + "/" + e.key(), "extension '" + e.key() + "' is not in extensionsUsed");
        } else if (it.key() != "extras") {
          extensions(*it, p, used);
        }
      }
    } else if (node.is_array()) {
      for (std::size_t i = 0; i < node.size(); ++i) extensions(node[i], ptr + "/" + std::to_string(i), used);
    }
  }

  void duplicates(const json& list, const std::string& ptr) {
    if (!list.is_array()) return;
    std::set<json> seen;
    for (std::size_t i = 0; i < list.size(); ++i)
      if (!seen.insert(list[i]).second) fail(ptr + "/" + std::to_string(i), "duplicate element " + list[i].dump());
  }
};

}  // namespace

void check_semantics(const json& doc, std::vector<Problem>& problems) {
  Semantics s{doc, problems, {}, {}};
  const json& meshes = s.arr("meshes");
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const json prims = meshes[m].value("primitives", json::array());
    for (std::size_t p = 0; p < prims.size(); ++p)
      s.primitive(prims[p], "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p));
  }
  s.skins();
  s.animations();
  s.nodes();
  s.materials();
  s.accessor_bounds();
  const json& images = s.arr("images");
  for (std::size_t i = 0; i < images.size(); ++i) {
    auto v = images[i].find("bufferView");
    if (v == images[i].end() || !v->is_number_unsigned()) continue;
    auto [it, fresh] = s.view_use.emplace(v->get<std::uint64_t>(), "an image");
    if (!fresh && it->second != "an image")
      s.fail("/images/" + std::to_string(i) + "/bufferView",
             "bufferView " + v->dump() + " holds an image and " + it->second);
  }
  std::set<std::string> used;
  if (doc.contains("extensionsUsed") && doc["extensionsUsed"].is_array()) {
    s.duplicates(doc["extensionsUsed"], "/extensionsUsed");
    for (const json& e : doc["extensionsUsed"])
      if (e.is_string()) used.insert(e.get<std::string>());
  }
  s.extensions(doc, "", used);
  const json& scenes = s.arr("scenes");
  for (std::size_t i = 0; i < scenes.size(); ++i)
    s.duplicates(scenes[i].value("nodes", json::array()), "/scenes/" + std::to_string(i) + "/nodes");
}

}  // namespace halogen::render::gltf
