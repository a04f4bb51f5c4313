// libFuzzer harness of replay files: parse_replay() on the input, and when it parses, the
// replay written back and parsed again must give the same bytes. Refusals are render::Error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "halogen/render/error.h"
#include "halogen/sandbox/replay.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  halogen::sandbox::Replay replay;
  try {
    replay = halogen::sandbox::parse_replay(bytes, "fuzz.hreplay");
  } catch (const halogen::render::Error&) {
    return 0;
  }
  const std::string again = halogen::sandbox::serialize_replay(replay);
  if (halogen::sandbox::serialize_replay(halogen::sandbox::parse_replay(again, "again")) != again) std::abort();
  return 0;
}
