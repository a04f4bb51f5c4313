// halogen_flip REFERENCE TEST [--heat-map OUT.png] [--ppd N] [--max-mean B]: the image error between two
// images of the same size (render/image_error.h): mean, 99th percentile and max LDR-FLIP, PSNR
// and the largest 8-bit channel difference, one line; optionally the FLIP map as a picture.
// Exit status 0, 1 when the mean is above --max-mean, 2 for unreadable or mismatched images.
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "halogen/render/host_image.h"
#include "halogen/render/image_error.h"

int main(int argc, char** argv) {
  CLI::App app{"halogen_flip: LDR-FLIP, PSNR and max difference between a reference and a test image"};
  std::string reference, test, heat_map;
  float ppd = halogen::render::kFlipDefaultPixelsPerDegree;
  app.add_option("reference", reference, "the reference image (PNG, sRGB)")->required();
  app.add_option("test", test, "the image to evaluate, same size")->required();
  app.add_option("--heat-map", heat_map, "write the per-pixel FLIP map here (black 0 .. white 1)");
  float max_mean = -1.0f;
  app.add_option("--max-mean", max_mean, "exit with status 1 when the mean FLIP is above this (a test's bound)")
      ->check(CLI::Range(0.0f, 1.0f));
  app.add_option("--ppd", ppd, "observer's pixels per degree (default: a 0.7 m wide 4K screen at 0.7 m)")
      ->check(CLI::Range(1.0f, 999.0f));
  CLI11_PARSE(app, argc, argv);
  try {
    const halogen::render::HostImage a = halogen::render::read_image(reference), b = halogen::render::read_image(test);
    const auto start = std::chrono::steady_clock::now();
    const halogen::render::FlipResult f = halogen::render::flip(a, b, ppd);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("FLIP mean %.5f p99 %.5f max %.5f, PSNR %.2f dB, max difference %d/255 (%ux%u, %.0f ppd, %.0f ms)\n", f.mean,
                f.p99, f.max, halogen::render::psnr(a, b), halogen::render::max_channel_difference(a, b), a.width, a.height,
                double(ppd), ms);
    if (!heat_map.empty()) halogen::render::write_image(halogen::render::flip_heat_map(f), heat_map);
    if (max_mean >= 0.0f && f.mean > max_mean) {
      std::fprintf(stderr, "halogen_flip: mean FLIP %.5f is above the bound %.5f\n", f.mean, double(max_mean));
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "halogen_flip: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
