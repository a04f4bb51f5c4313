// See replay.h.
#include "halogen/sandbox/replay.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "halogen/render/vk_check.h"

namespace halogen::sandbox {
namespace {

constexpr char kMagic[8] = {'H', 'G', 'R', 'E', 'P', 'L', 'A', 'Y'};
constexpr uint32_t kVersion = 1;

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

struct Reader {
  const std::string& path;
  const std::string& data;
  std::size_t at = 0;
  [[noreturn]] void fail(const std::string& what) const { throw render::Error("replay '" + path + "': " + what); }
  template <class T>
  T get(const char* field) {
    if (data.size() - at < sizeof(T)) fail(std::string("truncated in the header (") + field + ")");
    T v;
    std::memcpy(&v, data.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
};

}  // namespace

void save_replay(const Replay& replay, const std::string& path) {
  std::string out(kMagic, sizeof kMagic);
  put(out, kVersion);
  put(out, static_cast<uint32_t>(sizeof(gameplay::PlayerInput)));
  put(out, replay.seed);
  put(out, static_cast<uint32_t>(replay.level.size()));
  out += replay.level;
  put(out, static_cast<uint64_t>(replay.inputs.size()));
  for (gameplay::PlayerInput in : replay.inputs) {
    std::memset(in.reserved, 0, sizeof in.reserved);
    put(out, in);
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f || !f.write(out.data(), static_cast<std::streamsize>(out.size())))
    throw render::Error("replay '" + path + "': cannot be written");
}

Replay load_replay(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw render::Error("replay '" + path + "' does not exist or cannot be read");
  const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Reader r{path, data};
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    r.fail("not a Halogen replay (bad magic)");
  r.at = sizeof kMagic;
  const auto version = r.get<uint32_t>("version");
  if (version != kVersion) r.fail("version " + std::to_string(version) + ", this build reads " + std::to_string(kVersion));
  const auto input_size = r.get<uint32_t>("input size");
  if (input_size != sizeof(gameplay::PlayerInput))
    r.fail("inputs of " + std::to_string(input_size) + " bytes, this build's are " +
           std::to_string(sizeof(gameplay::PlayerInput)));
  Replay replay;
  replay.seed = r.get<uint64_t>("seed");
  const auto name_length = r.get<uint32_t>("level path length");
  if (name_length > 4096 || data.size() - r.at < name_length) r.fail("truncated in the level path");
  replay.level.assign(data, r.at, name_length);
  r.at += name_length;
  const auto ticks = r.get<uint64_t>("tick count");
  const std::size_t left = data.size() - r.at;
  if (ticks > left / sizeof(gameplay::PlayerInput) || left != ticks * sizeof(gameplay::PlayerInput))
    r.fail("the header says " + std::to_string(ticks) + " ticks, the file holds " +
           std::to_string(left / sizeof(gameplay::PlayerInput)) + (left % sizeof(gameplay::PlayerInput) ? " and a partial one" : ""));
  replay.inputs.resize(ticks);
  for (uint64_t t = 0; t < ticks; ++t) {
    std::memcpy(&replay.inputs[t], data.data() + r.at, sizeof(gameplay::PlayerInput));
    r.at += sizeof(gameplay::PlayerInput);
    const gameplay::PlayerInput& in = replay.inputs[t];
    const bool finite = std::isfinite(in.move.x) && std::isfinite(in.move.y) && std::isfinite(in.look_delta.x) &&
                        std::isfinite(in.look_delta.y);
    if (!finite) r.fail("tick " + std::to_string(t) + " has a non-finite input");
  }
  return replay;
}

gameplay::PlayerInput demo_autopilot(uint64_t tick) {
  gameplay::PlayerInput in;
  const double s = double(tick) / 60.0;  // seconds into the demo
  auto between = [&](double a, double b) { return s >= a && s < b; };
  // 0-3 s: walk towards the hall door, glancing left and right.
  if (between(0.0, 3.0)) {
    in.move = {0.0f, 1.0f};
    in.look_delta.x = float(0.004 * std::sin(s * 2.0));
  }
  // 3-4 s: turn round to face the spray wall, fire a burst at it.
  if (between(3.0, 4.0)) in.look_delta.x = float(3.14159265 / 60.0);
  if (between(4.0, 4.6)) in.fire = true;
  // 4.6-5.4 s: turn back, flashlight on.
  if (between(4.6, 5.4)) in.look_delta.x = float(-3.14159265 / 48.0);
  if (tick == uint64_t(5.5 * 60)) in.flashlight_toggle = true;
  // 5.5-10 s: into the hall, a jump on the way, then a crouch.
  if (between(5.5, 10.0)) in.move = {0.0f, 1.0f};
  if (between(6.5, 6.6)) in.jump = true;
  if (between(8.5, 9.5)) in.crouch = true;
  // 10-12 s: look up at the catwalk and around.
  if (between(10.0, 11.0)) {
    in.look_delta = {0.01f, 0.004f};
    in.move = {0.3f, 0.0f};
  }
  if (between(11.0, 12.0)) in.look_delta = {-0.015f, -0.004f};
  return in;
}

}  // namespace halogen::sandbox
