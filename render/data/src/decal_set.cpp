// See decal_set.h. Loads a decal set file; called by whoever builds the renderer's decal array
// textures (the sandbox, tests). Every key and value is checked here, so a typo or a bad image
// fails at load time with the file, the kind and the key, not as a wrong-looking decal.
//
// The file (docs/RENDERING.md, "Decal sets"):
//   { "kinds": [
//       { "name": "bullet_hole",                     required, unique, non-empty
//         "albedo": "bullet_hole_albedo.png",        required; RGBA, sRGB colour, alpha = coverage
//         "normal": "bullet_hole_normal.png",        optional; tangent-space normal * 0.5 + 0.5
//         "normal_strength": 1.0,                    optional, 0..4 (default 1)
//         "specular": { "power": 8, "intensity": 0.02 },  optional; both keys required inside;
//                                                    power 1..kMaxSpecPower, intensity 0..1;
//                                                    absent: the surface's specular is kept
//         "fade_angles": [60, 80] },                 optional, degrees, 0 <= start < end <= 90
//       ... ] }                                      1..kMaxKinds kinds
// Image paths are relative to the file. All images of a set are square, of one size, a power
// of two in [kMinSize, kMaxSize] (they become layers of one array texture). Unknown keys are
// errors.
#include "halogen/render/decal_set.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>

#include <nlohmann/json.hpp>

#include "halogen/render/shared/gbuffer_encoding.h"
#include "halogen/render/error.h"

namespace halogen::render {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxKinds = 64;  // per set (docs/RENDERING.md, "Decal sets")
constexpr uint32_t kMinSize = 16;
constexpr uint32_t kMaxSize = 2048;

std::string join(std::initializer_list<const char*> names) {
  std::string out;
  for (const char* n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw Error("decal set '" + file + "': " + where + ": " + what);
  }

  void only_keys(const json& object, const std::string& where, std::initializer_list<const char*> allowed) const {
    for (const auto& [key, value] : object.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) fail(where, "unknown key '" + key + "' (expected " + join(allowed) + ")");
    }
  }

  float number(const json& j, const std::string& where, double min, double max) const {
    if (!j.is_number()) fail(where, "expected a number, got " + j.dump());
    // JSON has no NaN or infinity and the parser refuses overflowing literals (1e999): a guard.
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "expected a finite number, got " + j.dump());
    if (v < min || v > max)
      fail(where, "expected a number in [" + short_number(min) + ", " + short_number(max) + "], got " + j.dump());
    return static_cast<float>(v);
  }

  std::string string(const json& j, const std::string& where) const {
    if (!j.is_string() || j.get<std::string>().empty()) fail(where, "expected a non-empty string, got " + j.dump());
    return j.get<std::string>();
  }
};

bool power_of_two(uint32_t v) { return v != 0 && (v & (v - 1)) == 0; }

// Reads `relative` (next to the set's file) and checks its size against the set's; the first
// image read fixes `set_size`.
HostImage read_kind_image(const Reader& r, const std::filesystem::path& folder, const std::string& relative,
                          const std::string& where, uint32_t& set_size) {
  const std::string what = where + " '" + relative + "'";
  HostImage image;
  try {
    image = read_image((folder / relative).string(), PixelType::u8);
  } catch (const Error& e) {
    r.fail(what, e.what());
  }
  if (image.width != image.height)
    r.fail(what, "not square (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
  if (!power_of_two(image.width) || image.width < kMinSize || image.width > kMaxSize)
    r.fail(what, "size " + std::to_string(image.width) + ": expected a power of two in [" + std::to_string(kMinSize) +
                     ", " + std::to_string(kMaxSize) + "]");
  if (set_size == 0) set_size = image.width;
  if (image.width != set_size)
    r.fail(what, "size " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                     " differs from the set's other images (" + std::to_string(set_size) + "x" +
                     std::to_string(set_size) + ")");
  return image;
}

DecalKind read_kind(const Reader& r, const json& j, const std::string& index_where,
                    const std::filesystem::path& folder, uint32_t& set_size) {
  if (!j.is_object()) r.fail(index_where, "expected an object, got " + j.dump());
  DecalKind kind;
  kind.name = r.string(j.contains("name") ? j["name"] : json(), index_where + ".name");
  const std::string where = index_where + " '" + kind.name + "'";
  r.only_keys(j, where, {"name", "albedo", "normal", "normal_strength", "specular", "fade_angles"});

  if (!j.contains("albedo")) r.fail(where, "missing key 'albedo'");
  kind.albedo = read_kind_image(r, folder, r.string(j["albedo"], where + ".albedo"), where + ".albedo", set_size);
  if (j.contains("normal"))
    kind.normal = read_kind_image(r, folder, r.string(j["normal"], where + ".normal"), where + ".normal", set_size);
  if (j.contains("normal_strength"))
    kind.normal_strength = r.number(j["normal_strength"], where + ".normal_strength", 0.0, 4.0);

  if (j.contains("specular")) {
    const json& s = j["specular"];
    const std::string sw = where + ".specular";
    if (!s.is_object()) r.fail(sw, "expected an object with power and intensity, got " + s.dump());
    r.only_keys(s, sw, {"power", "intensity"});
    if (!s.contains("power")) r.fail(sw, "missing key 'power'");
    if (!s.contains("intensity")) r.fail(sw, "missing key 'intensity'");
    kind.writes_specular = true;
    kind.spec_power = r.number(s["power"], sw + ".power", 1.0, encoding::kMaxSpecPower);
    kind.spec_intensity = r.number(s["intensity"], sw + ".intensity", 0.0, 1.0);
  }

  if (j.contains("fade_angles")) {
    const json& f = j["fade_angles"];
    const std::string fw = where + ".fade_angles";
    if (!f.is_array() || f.size() != 2) r.fail(fw, "expected [start, end] in degrees, got " + f.dump());
    kind.fade_start_degrees = r.number(f[0], fw + "[0]", 0.0, 90.0);
    kind.fade_end_degrees = r.number(f[1], fw + "[1]", 0.0, 90.0);
    if (!(kind.fade_start_degrees < kind.fade_end_degrees))
      r.fail(fw, "start must be below end (0 <= start < end <= 90), got " + f.dump());
  }
  return kind;
}

}  // namespace

int DecalSet::find(const std::string& name) const {
  for (std::size_t i = 0; i < kinds.size(); ++i)
    if (kinds[i].name == name) return static_cast<int>(i);
  return -1;
}

DecalSet load_decal_set(const std::string& path) {
  const Reader r{path};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error("decal set '" + path + "': no such file");
  std::ifstream in(path);
  if (!in) throw Error("decal set '" + path + "': cannot open the file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for overflowing numbers
    throw Error("decal set '" + path + "': malformed JSON: " + e.what());
  }
  if (!doc.is_object()) r.fail("top level", "expected an object with a \"kinds\" array");
  r.only_keys(doc, "top level", {"kinds"});
  if (!doc.contains("kinds") || !doc["kinds"].is_array()) r.fail("top level", "missing \"kinds\" array");
  const json& kinds = doc["kinds"];
  if (kinds.empty()) r.fail("kinds", "empty: a set needs at least one kind");
  if (kinds.size() > kMaxKinds)
    r.fail("kinds", std::to_string(kinds.size()) + " kinds, at most " + std::to_string(kMaxKinds) + " are allowed");

  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  DecalSet set;
  std::set<std::string> names;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    DecalKind kind = read_kind(r, kinds[i], "kinds[" + std::to_string(i) + "]", folder, set.size);
    if (!names.insert(kind.name).second)
      r.fail("kinds[" + std::to_string(i) + "] '" + kind.name + "'", "duplicate kind name");
    set.kinds.push_back(std::move(kind));
  }
  return set;
}

}  // namespace halogen::render
