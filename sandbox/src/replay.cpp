// See replay.h; the format is docs/REPLAYS.md.
#include "halogen/sandbox/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#define XXH_STATIC_LINKING_ONLY  // XXH3_state_t on the stack
#include <xxhash.h>

#include "halogen/gameplay/decals.h"
#include "halogen/gameplay/player.h"
#include "halogen/render/log.h"
#include "halogen/render/vk_check.h"
#include "halogen/sandbox/level.h"
#include "halogen/scripts/script_host.h"

namespace halogen::sandbox {
namespace {

constexpr char kMagic[8] = {'H', 'G', 'R', 'E', 'P', 'L', 'A', 'Y'};
constexpr uint32_t kVersion = 2;
// Sanity bounds: far above any real recording, low enough that a corrupt count cannot make the
// reader allocate gigabytes before the length checks catch it.
constexpr uint64_t kMaxTicks = 60ull * 60 * 60 * 48;  // two days at 60 Hz
constexpr uint32_t kMaxString = 4096;
constexpr uint32_t kMaxSettings = 1024;
constexpr uint64_t kMaxMarkers = 1u << 20;

// Input deltas: a tick's mask byte says which fields differ from the tick before.
enum : uint8_t { kButtons = 1, kMove = 2, kLook = 4, kAllFields = 7 };

uint8_t buttons(const gameplay::PlayerInput& in) {
  return uint8_t((in.jump ? 1 : 0) | (in.crouch ? 2 : 0) | (in.fire ? 4 : 0) | (in.use ? 8 : 0) |
                 (in.flashlight_toggle ? 16 : 0));
}
bool same_bits(const glm::vec2& a, const glm::vec2& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void varint(uint64_t v) {
    do {
      const auto byte = uint8_t((v & 0x7f) | (v > 0x7f ? 0x80 : 0));
      put(byte);
      v >>= 7;
    } while (v);
  }
  void str(const std::string& s) {
    put(static_cast<uint32_t>(s.size()));
    out += s;
  }
  std::string out;
};

class Reader {
 public:
  Reader(const std::string& name, const std::string& data, std::size_t end) : name_(name), data_(data), end_(end) {}
  [[noreturn]] void fail(const std::string& what) const { throw render::Error("replay '" + name_ + "': " + what); }
  std::size_t left() const { return end_ - at_; }
  void need(std::size_t n, const char* field) const {
    if (left() < n) fail(std::string("truncated in ") + field);
  }
  template <class T>
  T get(const char* field) {
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, data_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  uint64_t varint(const char* field) {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const auto byte = get<uint8_t>(field);
      v |= uint64_t(byte & 0x7f) << shift;
      if (!(byte & 0x80)) return v;
    }
    fail(std::string("bad number in ") + field);
  }
  std::string str(const char* field) {
    const auto n = get<uint32_t>(field);
    if (n > kMaxString) fail(std::string(field) + " is " + std::to_string(n) + " bytes long (limit " + std::to_string(kMaxString) + ")");
    need(n, field);
    std::string s(data_, at_, n);
    at_ += n;
    return s;
  }
  bool finite_vec(const glm::vec2& v) const { return std::isfinite(v.x) && std::isfinite(v.y); }

 private:
  const std::string& name_;
  const std::string& data_;
  std::size_t end_;
  std::size_t at_ = sizeof kMagic;
};

bool valid_marker_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string format_setting(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

uint64_t replay_checksum(std::string_view body) { return XXH3_64bits(body.data(), body.size()); }

std::string serialize_replay(const Replay& replay) {
  Writer w;
  w.out.assign(kMagic, sizeof kMagic);
  w.put(kVersion);
  // header
  w.str(replay.level);
  w.put(replay.level_hash);
  w.put(replay.seed);
  w.put(replay.tick_seconds);
  w.put(static_cast<uint32_t>(replay.settings.size()));
  for (const SimulationSetting& s : replay.settings) {
    w.str(s.name);
    w.put(s.value);
  }
  // inputs, delta-coded
  w.put(static_cast<uint64_t>(replay.inputs.size()));
  gameplay::PlayerInput prev{};
  for (std::size_t t = 0; t < replay.inputs.size();) {
    const gameplay::PlayerInput& in = replay.inputs[t];
    const uint8_t mask = uint8_t((buttons(in) != buttons(prev) ? kButtons : 0) | (!same_bits(in.move, prev.move) ? kMove : 0) |
                                 (!same_bits(in.look_delta, prev.look_delta) ? kLook : 0));
    w.put(mask);
    if (mask == 0) {  // a run of ticks equal to the one before
      std::size_t run = 1;
      while (t + run < replay.inputs.size() && buttons(replay.inputs[t + run]) == buttons(prev) &&
             same_bits(replay.inputs[t + run].move, prev.move) && same_bits(replay.inputs[t + run].look_delta, prev.look_delta))
        ++run;
      w.varint(run);
      t += run;
      continue;
    }
    if (mask & kButtons) w.put(buttons(in));
    if (mask & kMove) w.put(in.move);
    if (mask & kLook) w.put(in.look_delta);
    prev = in;
    ++t;
  }
  // markers
  w.put(static_cast<uint64_t>(replay.markers.size()));
  for (const ReplayMarker& m : replay.markers) {
    w.put(m.tick);
    w.put(m.checks);
    w.str(m.name);
  }
  // state hashes
  w.put(static_cast<uint32_t>(kStatePartCount));
  for (std::size_t p = 0; p < kStatePartCount; ++p) w.str(state_part_name(static_cast<StatePart>(p)));
  w.put(static_cast<uint64_t>(replay.hashes.size()));
  for (const StateHash& h : replay.hashes) {
    w.put(h.total);
    for (uint32_t part : h.parts) w.put(part);
  }
  w.put(replay_checksum(w.out));
  return w.out;
}

Replay parse_replay(const std::string& data, const std::string& name, ForeignHashes foreign) {
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    Reader(name, data, data.size()).fail("not a Halogen replay (bad magic)");
  if (data.size() < sizeof kMagic + sizeof(uint32_t))
    Reader(name, data, data.size()).fail("truncated in the version");
  uint32_t version = 0;
  std::memcpy(&version, data.data() + sizeof kMagic, sizeof version);
  if (version != kVersion)
    Reader(name, data, data.size())
        .fail("format version " + std::to_string(version) + ", this build reads version " + std::to_string(kVersion) +
              (version == 1 ? " (version 1 had no state hashes: record it again)" : ""));
  if (data.size() < sizeof kMagic + sizeof(uint32_t) + sizeof(uint64_t))
    Reader(name, data, data.size()).fail("truncated (no checksum)");
  const std::size_t body = data.size() - sizeof(uint64_t);
  uint64_t stored = 0;
  std::memcpy(&stored, data.data() + body, sizeof stored);
  if (replay_checksum(std::string_view(data).substr(0, body)) != stored)
    Reader(name, data, data.size()).fail("corrupt or truncated (checksum mismatch over " + std::to_string(body) + " bytes)");

  Reader r(name, data, body);
  r.get<uint32_t>("the version");
  Replay replay;
  replay.level = r.str("the level path");
  replay.level_hash = r.get<uint64_t>("the level hash");
  replay.seed = r.get<uint64_t>("the seed");
  replay.tick_seconds = r.get<double>("the tick length");
  if (!(replay.tick_seconds >= 1e-4 && replay.tick_seconds <= 1.0))
    r.fail("tick length " + format_setting(replay.tick_seconds) + " s is outside [0.0001, 1]");
  const auto settings = r.get<uint32_t>("the settings count");
  if (settings > kMaxSettings) r.fail(std::to_string(settings) + " settings (limit " + std::to_string(kMaxSettings) + ")");
  for (uint32_t i = 0; i < settings; ++i) {
    SimulationSetting s;
    s.name = r.str("a setting's name");
    s.value = r.get<double>("a setting's value");
    replay.settings.push_back(std::move(s));
  }

  const auto ticks = r.get<uint64_t>("the tick count");
  if (ticks > kMaxTicks) r.fail(std::to_string(ticks) + " ticks (limit " + std::to_string(kMaxTicks) + ")");
  replay.inputs.reserve(std::min<uint64_t>(ticks, r.left() * 64));
  gameplay::PlayerInput prev{};
  while (replay.inputs.size() < ticks) {
    const std::string at = "tick " + std::to_string(replay.inputs.size() + 1);
    const auto mask = r.get<uint8_t>("the inputs");
    if (mask & ~kAllFields) r.fail(at + ": bad input field mask " + std::to_string(mask));
    if (mask == 0) {
      const uint64_t run = r.varint("the inputs");
      if (run == 0 || run > ticks - replay.inputs.size())
        r.fail(at + ": a run of " + std::to_string(run) + " repeated inputs, " +
               std::to_string(ticks - replay.inputs.size()) + " ticks left");
      replay.inputs.insert(replay.inputs.end(), run, prev);
      continue;
    }
    gameplay::PlayerInput in = prev;
    if (mask & kButtons) {
      const auto b = r.get<uint8_t>("the inputs");
      if (b & ~0x1f) r.fail(at + ": bad button bits " + std::to_string(b));
      in.jump = b & 1, in.crouch = b & 2, in.fire = b & 4, in.use = b & 8, in.flashlight_toggle = b & 16;
    }
    if (mask & kMove) in.move = r.get<glm::vec2>("the inputs");
    if (mask & kLook) in.look_delta = r.get<glm::vec2>("the inputs");
    if (!r.finite_vec(in.move) || !r.finite_vec(in.look_delta)) r.fail(at + " has a non-finite input");
    replay.inputs.push_back(in);
    prev = in;
  }

  const auto markers = r.get<uint64_t>("the marker count");
  if (markers > kMaxMarkers) r.fail(std::to_string(markers) + " markers (limit " + std::to_string(kMaxMarkers) + ")");
  for (uint64_t i = 0; i < markers; ++i) {
    ReplayMarker m;
    m.tick = r.get<uint64_t>("a marker");
    m.checks = r.get<uint8_t>("a marker");
    m.name = r.str("a marker's name");
    const std::string which = "marker " + std::to_string(i) + " ('" + m.name + "')";
    if (m.tick == 0 || m.tick > ticks) r.fail(which + " is at tick " + std::to_string(m.tick) + ", outside 1.." + std::to_string(ticks));
    if (!replay.markers.empty() && m.tick < replay.markers.back().tick) r.fail(which + " is out of tick order");
    if (m.checks == 0 || (m.checks & ~(kCheckFrame | kCheckState))) r.fail(which + " has bad check bits " + std::to_string(m.checks));
    if (!valid_marker_name(m.name)) r.fail(which + ": a name is [a-z0-9_]+");
    replay.markers.push_back(std::move(m));
  }

  const auto parts = r.get<uint32_t>("the state part count");
  if (parts > 64) r.fail(std::to_string(parts) + " state parts (limit 64)");
  std::vector<std::string> part_names;
  for (uint32_t p = 0; p < parts; ++p) part_names.push_back(r.str("a state part's name"));
  auto hashes = r.get<uint64_t>("the state hash count");
  if (hashes != 0 && hashes != ticks)
    r.fail(std::to_string(hashes) + " state hashes for " + std::to_string(ticks) + " ticks");
  bool same_parts = parts == kStatePartCount;
  for (uint32_t p = 0; same_parts && p < parts; ++p) same_parts = part_names[p] == state_part_name(static_cast<StatePart>(p));
  if (hashes && !same_parts) {
    if (foreign == ForeignHashes::refuse)
      r.fail("its state hashes cover other parts than this build's (recorded by another version: refresh them with "
             "'halogen_replay update')");
    r.need(hashes * (sizeof(uint64_t) + uint64_t(parts) * sizeof(uint32_t)), "the state hashes");
    for (uint64_t i = 0; i < hashes; ++i) {  // skipped over, to be recorded again
      (void)r.get<uint64_t>("the state hashes");
      for (uint32_t p = 0; p < parts; ++p) (void)r.get<uint32_t>("the state hashes");
    }
    replay.warnings.push_back("replay '" + name + "': its state hashes cover other parts than this build's; dropped");
    hashes = 0;
  }
  if (hashes) {
    r.need(hashes * (sizeof(uint64_t) + kStatePartCount * sizeof(uint32_t)), "the state hashes");
    replay.hashes.resize(hashes);
    for (StateHash& h : replay.hashes) {
      h.total = r.get<uint64_t>("the state hashes");
      for (uint32_t& part : h.parts) part = r.get<uint32_t>("the state hashes");
    }
  }
  if (r.left() != 0) r.fail(std::to_string(r.left()) + " unexpected bytes after the state hashes");
  // Ticks looking further than the player takes in one tick (runs of repeated inputs included).
  uint64_t wild = 0;
  std::string first;
  for (std::size_t t = 0; t < replay.inputs.size(); ++t) {
    const glm::vec2 look = replay.inputs[t].look_delta;
    if (std::abs(look.x) <= gameplay::kMaxLookPerTick && std::abs(look.y) <= gameplay::kMaxLookPerTick) continue;
    if (wild++ == 0) {
      char v[96];
      std::snprintf(v, sizeof v, "tick %zu (%g, %g)", t + 1, double(look.x), double(look.y));
      first = v;
    }
  }
  if (wild > 0)
    replay.warnings.push_back("replay '" + name + "': " + std::to_string(wild) +
                              " ticks look further than pi radians in one tick (the first at " + first +
                              "); the player clamps each to +-pi");
  return replay;
}

void save_replay(const Replay& replay, const std::string& path) {
  const std::string out = serialize_replay(replay);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f || !f.write(out.data(), static_cast<std::streamsize>(out.size())))
    throw render::Error("replay '" + path + "': cannot be written");
}

Replay load_replay(const std::string& path, ForeignHashes foreign) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw render::Error("replay '" + path + "' does not exist or cannot be read");
  const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Replay replay = parse_replay(data, path, foreign);
  for (const std::string& w : replay.warnings) HALOGEN_LOG_WARN("%s", w.c_str());
  return replay;
}

std::vector<SimulationSetting> simulation_settings(double tick_seconds) {
  const gameplay::PlayerSettings p;
  const scripts::ScriptConfig s;
  const gameplay::DecalSettings d;
  return {
      {"tick_seconds", tick_seconds},
      {"player.radius", p.radius},
      {"player.stand_height", p.stand_height},
      {"player.crouch_height", p.crouch_height},
      {"player.stand_eye_height", p.stand_eye_height},
      {"player.crouch_eye_height", p.crouch_eye_height},
      {"player.eye_height_speed", p.eye_height_speed},
      {"player.walk_speed", p.walk_speed},
      {"player.crouch_speed", p.crouch_speed},
      {"player.ground_accel", p.ground_accel},
      {"player.air_accel", p.air_accel},
      {"player.friction", p.friction},
      {"player.stop_speed", p.stop_speed},
      {"player.gravity", p.gravity},
      {"player.jump_speed", p.jump_speed},
      {"player.max_speed", p.max_speed},
      {"player.walkable_slope_cos", p.walkable_slope_cos},
      {"player.step_height", p.step_height},
      {"player.skin", p.skin},
      {"player.max_pitch", p.max_pitch},
      {"player.max_dt", p.max_dt},
      {"player.slide_iterations", double(p.slide_iterations)},
      {"player.fire_range", p.fire_range},
      {"player.fire_interval", p.fire_interval},
      {"player.use_range", p.use_range},
      {"scripts.instruction_budget", double(s.instruction_budget)},
      {"scripts.memory_limit", double(s.memory_limit)},
      {"scripts.spawn_reserve", double(s.spawn_reserve)},
      {"decals.max_live", double(d.max_live)},
  };
}

void check_compatible(const Replay& replay, const std::string& replay_name, const std::string& level,
                      uint64_t level_hash, const std::vector<SimulationSetting>& settings) {
  auto fail = [&](const std::string& what) { throw render::Error("replay '" + replay_name + "': " + what); };
  auto hex = [](uint64_t v) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
    return std::string(buf);
  };
  if (replay.level != level) fail("recorded in level '" + replay.level + "', not '" + level + "'");
  if (replay.level_hash != level_hash)
    fail("recorded in another version of level '" + level + "' (content hash " + hex(replay.level_hash) + ", now " +
         hex(level_hash) + "): record it again, or refresh it with 'halogen_replay update' if the run still makes sense");
  for (const SimulationSetting& now : settings) {
    const auto was = std::find_if(replay.settings.begin(), replay.settings.end(),
                                  [&](const SimulationSetting& s) { return s.name == now.name; });
    if (was == replay.settings.end()) fail("recorded without the setting " + now.name + " (this build has " + format_setting(now.value) + ")");
    if (std::memcmp(&was->value, &now.value, sizeof now.value) != 0)
      fail("recorded with " + now.name + " = " + format_setting(was->value) + ", this build has " + format_setting(now.value));
  }
  for (const SimulationSetting& was : replay.settings)
    if (std::none_of(settings.begin(), settings.end(), [&](const SimulationSetting& s) { return s.name == was.name; }))
      fail("recorded with a setting this build does not have: " + was.name);
}

uint64_t level_content_hash(const Level& level) {
  XXH3_state_t state;
  XXH3_64bits_reset(&state);
  auto file = [&](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw render::Error("level '" + level.source + "': cannot read '" + path + "' to hash it");
    const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const uint64_t n = data.size();
    XXH3_64bits_update(&state, &n, sizeof n);
    XXH3_64bits_update(&state, data.data(), data.size());
  };
  if (!level.source.empty()) file(level.source);
  std::vector<std::string> scripts;
  for (const ScriptAttachment& a : level.scripts) scripts.push_back(a.path);
  std::sort(scripts.begin(), scripts.end());
  scripts.erase(std::unique(scripts.begin(), scripts.end()), scripts.end());
  for (const std::string& s : scripts) file(level.script_root.empty() || s.starts_with("/") ? s : level.script_root + "/" + s);
  const render::SceneAsset& a = level.asset;
  for (const render::Vertex& v : a.vertices) XXH3_64bits_update(&state, &v.position, sizeof v.position);
  // The authored geometry only: LOD levels are derived from it (and may change with the LOD
  // settings without changing what a replay simulates).
  XXH3_64bits_update(&state, a.indices.data(), std::min(a.indices.size(), level.authored_indices) * sizeof(uint32_t));
  for (const render::InstanceAsset& i : a.instances) {
    XXH3_64bits_update(&state, &i.mesh, sizeof i.mesh);
    XXH3_64bits_update(&state, &i.world, sizeof i.world);
  }
  return XXH3_64bits_digest(&state);
}

std::optional<Divergence> compare_to_recording(const Replay& replay, uint64_t tick, const StateHash& actual) {
  if (tick == 0 || tick > replay.hashes.size()) return std::nullopt;
  const StateHash& recorded = replay.hashes[tick - 1];
  if (recorded == actual) return std::nullopt;
  return Divergence{tick, recorded.total, actual.total, differing_parts(recorded, actual)};
}

std::string Divergence::describe() const {
  char head[160];
  std::snprintf(head, sizeof head, "diverged at tick %llu: state hash %016llx, recorded %016llx; differing: ",
                static_cast<unsigned long long>(tick), static_cast<unsigned long long>(actual),
                static_cast<unsigned long long>(expected));
  std::string s = head;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? ", " : "") + parts[i];
  if (parts.empty()) s += "(no part's 32-bit hash differs: only the total)";
  return s;
}

}  // namespace halogen::sandbox
