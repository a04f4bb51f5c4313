// The KHR_lights_punctual part of the strict glTF validation (gltf_validate.h, called by
// validate()): the lights' types, colours, intensities, ranges and spot cones as the extension's
// schema gives them, and the nodes' references to them. A light's problem also names the nodes
// that use it, so a level built from the file (render/gltf_level.h) reports the node as well as
// the field.
#include <cmath>
#include <numbers>
#include <string>

#include "gltf_validate.h"

namespace halogen::render::gltf {
namespace {

using nlohmann::json;

std::string node_label(const json& node, std::size_t index) {
  const auto name = node.find("name");
  return "node " + std::to_string(index) +
         (name != node.end() && name->is_string() ? " '" + name->get<std::string>() + "'" : std::string());
}

// "(used by node 3 'Lamp')", or "" when no node names light `index`.
std::string users(const json& doc, std::size_t index) {
  std::string out;
  const auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_array()) return out;
  for (std::size_t n = 0; n < nodes->size(); ++n) {
    const json& node = (*nodes)[n];
    if (!node.is_object()) continue;
    const json* l = nullptr;
    if (auto e = node.find("extensions"); e != node.end() && e->is_object())
      if (auto k = e->find("KHR_lights_punctual"); k != e->end() && k->is_object())
        if (auto li = k->find("light"); li != k->end()) l = &*li;
    if (l && l->is_number_unsigned() && l->get<std::uint64_t>() == index)
      out += (out.empty() ? " (used by " : ", ") + node_label(node, n);
  }
  return out.empty() ? out : out + ")";
}

struct LightChecker {
  std::vector<Problem>& problems;
  std::string suffix;  // the nodes that use the light being checked

  void fail(const std::string& ptr, const std::string& what) { problems.push_back({ptr, what + suffix}); }
  // obj[key]: a number within [lo, hi] (lo excluded when open_lo); `fallback` when absent, or
  // (with the problem recorded) when it is not.
  double number(const json& obj, const char* key, const std::string& ptr, double fallback, double lo, double hi,
                bool open_lo, const char* range) {
    const auto it = obj.find(key);
    if (it == obj.end()) return fallback;
    if (!it->is_number()) {
      fail(ptr + "/" + key, std::string("must be a number ") + range + " (got " + it->dump() + ")");
      return fallback;
    }
    const double v = it->get<double>();
    if (!std::isfinite(v) || v < lo || v > hi || (open_lo && v == lo)) {
      fail(ptr + "/" + key, std::string("must be a number ") + range + " (got " + it->dump() + ")");
      return fallback;
    }
    return v;
  }

  void light(const json& l, const std::string& ptr) {
    if (!l.is_object()) return fail(ptr, "a light must be an object");
    const auto type = l.find("type");
    if (type == l.end()) return fail(ptr, "required property 'type' is missing");
    if (!type->is_string() || (*type != "point" && *type != "spot" && *type != "directional"))
      return fail(ptr + "/type", "must be \"directional\", \"point\" or \"spot\" (got " + type->dump() + ")");
    if (const auto c = l.find("color"); c != l.end()) {
      bool ok = c->is_array() && c->size() == 3;
      for (std::size_t i = 0; ok && i < 3; ++i)
        ok = (*c)[i].is_number() && (*c)[i].get<double>() >= 0.0 && (*c)[i].get<double>() <= 1.0;
      if (!ok) fail(ptr + "/color", "must be 3 numbers in [0, 1] (got " + c->dump() + ")");
    }
    number(l, "intensity", ptr, 1.0, 0.0, 1e30, false, "in [0, inf)");
    number(l, "range", ptr, 1.0, 0.0, 1e30, true, "in (0, inf)");
    const auto spot = l.find("spot");
    if (*type != "spot") {
      if (spot != l.end()) fail(ptr + "/spot", "only a \"spot\" light has a 'spot' object");
      return;
    }
    if (spot == l.end()) return fail(ptr, "a \"spot\" light needs its 'spot' object");
    if (!spot->is_object()) return fail(ptr + "/spot", "must be an object");
    const double half_pi = std::numbers::pi / 2.0;
    const double outer = number(*spot, "outerConeAngle", ptr + "/spot", std::numbers::pi / 4.0, 0.0, half_pi, true,
                                "in (0, pi/2] radians");
    const double inner = number(*spot, "innerConeAngle", ptr + "/spot", 0.0, 0.0, half_pi, false,
                                "in [0, pi/2] radians");
    if (inner >= outer)
      fail(ptr + "/spot/innerConeAngle", "must be less than outerConeAngle (" + std::to_string(inner) +
                                             " >= " + std::to_string(outer) + ")");
  }
};

}  // namespace

void check_lights(const json& doc, std::vector<Problem>& problems) {
  std::size_t count = 0;
  if (const auto ext = doc.find("extensions"); ext != doc.end() && ext->is_object()) {
    if (const auto k = ext->find("KHR_lights_punctual"); k != ext->end()) {
      const std::string ptr = "/extensions/KHR_lights_punctual";
      const auto lights = k->is_object() ? k->find("lights") : k->end();
      if (!k->is_object() || lights == k->end() || !lights->is_array()) {
        problems.push_back({ptr, "must be an object with an array 'lights'"});
      } else {
        count = lights->size();
        for (std::size_t i = 0; i < lights->size(); ++i) {
          LightChecker c{problems, users(doc, i)};
          c.light((*lights)[i], ptr + "/lights/" + std::to_string(i));
        }
      }
    }
  }
  const auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_array()) return;
  for (std::size_t n = 0; n < nodes->size(); ++n) {
    const json& node = (*nodes)[n];
    const auto e = node.is_object() ? node.find("extensions") : node.end();
    if (!node.is_object() || e == node.end() || !e->is_object()) continue;
    const auto k = e->find("KHR_lights_punctual");
    if (k == e->end()) continue;
    const std::string ptr = "/nodes/" + std::to_string(n) + "/extensions/KHR_lights_punctual";
    const auto l = k->is_object() ? k->find("light") : k->end();
    if (l == k->end()) {
      problems.push_back({ptr, "required property 'light' is missing (" + node_label(node, n) + ")"});
    } else if (!l->is_number_unsigned() || l->get<std::uint64_t>() >= count) {
      problems.push_back({ptr + "/light", "light " + l->dump() + " does not exist (" + std::to_string(count) +
                                              " lights; " + node_label(node, n) + ")"});
    }
  }
}

}  // namespace halogen::render::gltf
