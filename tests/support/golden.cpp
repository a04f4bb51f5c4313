// See golden.h.
#include "halogen/testing/golden.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "halogen/render/vk_check.h"

namespace halogen::testing {
namespace {

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::string(v) != "0";
}

bool update_requested() { return env_flag("HALOGEN_UPDATE_GOLDENS"); }

}  // namespace

std::string golden_dir() {
  if (const char* d = std::getenv("HALOGEN_GOLDEN_DIR"); d && *d) return d;
  return HALOGEN_DEFAULT_GOLDEN_DIR;
}

std::string test_output_dir() { return HALOGEN_TEST_OUTPUT_DIR; }

CompareReport check_golden(const std::string& name, const render::HostImage& rendered, const GoldenThresholds& thresholds) {
  const std::string path = golden_dir() + "/" + name + ".png";
  // HALOGEN_GOLDEN_STRICT=1: any difference at all fails (and, updating, rewrites): the check
  // that a change keeps the images bit for bit (tools/golden-identity.sh).
  const GoldenThresholds t = env_flag("HALOGEN_GOLDEN_STRICT") ? GoldenThresholds{0.0f, 0.0f, 0.0f} : thresholds;
  // ctest runs the binary's tests with HALOGEN_GOLDEN_LABEL=0 and the ones carrying the label
  // `golden` with 1 (tests/CMakeLists.txt): a golden test without the label would be missed by
  // the one-lavapipe-thread rerun and by tools/update-goldens.sh.
  if (const char* label = std::getenv("HALOGEN_GOLDEN_LABEL"); label && std::string(label) == "0")
    ADD_FAILURE() << "this test compares against the golden '" << name
                  << "' but ctest did not label it `golden`: add its name to the halogen_golden_tests call of its "
                     "binary (tests/<folder>/CMakeLists.txt)";
  if (update_requested()) {
    CompareReport r;
    std::string before = "new golden";
    bool write = true;
    if (std::filesystem::exists(path)) {
      try {
        const CompareReport old = compare_images(rendered, render::read_image(path), t);
        write = !old.passed;  // within thresholds: keep the file, so git shows only real changes
        before = old.passed ? "unchanged within thresholds, kept (" + old.message + ")" : "changed (" + old.message + ")";
      } catch (const render::Error& e) {
        before = std::string("replaced unreadable golden (") + e.what() + ")";
      }
    }
    if (write) render::write_image(rendered, path);
    r.passed = true;
    r.message = (write ? "updated golden " : "golden ") + path + ": " + before;
    std::printf("%s\n", r.message.c_str());
    return r;
  }
  CompareReport r;
  render::HostImage golden;
  try {
    golden = render::read_image(path);
  } catch (const render::Error& e) {
    r.message = std::string("golden '") + path + "' unusable: " + e.what() +
                " (create or refresh it with HALOGEN_UPDATE_GOLDENS=1, see tools/update-goldens.sh)";
  }
  if (r.message.empty()) r = compare_images(rendered, golden, t);
  if (!r.passed) {
    const std::string out = test_output_dir() + "/" + name;
    try {
      render::write_image(rendered, out + ".rendered.png");
      std::string extra = "; rendered image: " + out + ".rendered.png";
      if (!golden.empty() && golden.width == rendered.width && golden.height == rendered.height) {
        write_diff_image(rendered, golden, 10.0f, out + ".diff.png");
        extra += ", diff (x10): " + out + ".diff.png";
      }
      r.message += extra;
    } catch (const render::Error& e) {
      r.message += std::string("; could not write artefacts: ") + e.what();
    }
  }
  std::printf("golden %s: %s\n", name.c_str(), r.message.c_str());
  return r;
}

}  // namespace halogen::testing
