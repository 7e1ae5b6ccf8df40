#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "shell.hpp"
#include "image/image_io.hpp"
#include "image_metrics.hpp"

namespace pem::cli {
namespace {

constexpr const char* kFooter =
    "Relative RMSE over the pixels the reference covers (alpha > 0.99, or all pixels\n"
    "without alpha) whose coverage the test shares, the fraction of pixels whose coverage\n"
    "differs, and the mean LDR-FLIP error (Andersson et al. 2020) over the same pixels, of\n"
    "both images shown with exposure 1 and the neutral tone curve. The default --ppd,\n"
    "67.02, is a 0.7 m wide 3840-pixel monitor at 0.7 m.";

struct Options {
  std::vector<std::string> images;
  std::string flip_map;
  api::FlipOptions flip;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("TEST REFERENCE", o.images, "the render and the reference image")->required()->expected(2);
  app.add_option("--flip-map", o.flip_map, "write the per-pixel FLIP error, every pixel, as 8-bit grey PNG")
      ->check([](const std::string& v) {
        const auto ext = std::filesystem::path(v).extension().string();
        return ext == ".png" || ext == ".PNG" ? std::string() : v + ": the map is written as .png";
      });
  app.add_option("--ppd", o.flip.ppd, "the observer's pixels per degree")
      ->check(CLI::Range(api::kFlipMinPpd, api::kFlipMaxPpd));
  app.footer(kFooter);
}

}  // namespace

// Compares a render with a reference the way ../shared/reference/README.md says.
int diff_command(const Args& args) {
  CLI::App app{"Compare a render with a reference image.", "pemrender diff"};
  Options o;
  add_options(app, o);
  if (auto done = parse_command_line(app, args)) return *done;
  auto test = read_image(o.images[0]);
  if (!test.ok()) return fail(test.error());
  auto ref = read_image(o.images[1]);
  if (!ref.ok()) return fail(ref.error());
  auto diff = api::compare_images(*test, *ref, api::CompareMask::Covered, o.flip);
  if (!diff.ok()) return fail(diff.error());
  std::printf("relRMSE %.4f%% over %zu covered pixels; coverage mismatch %.3f%% of pixels\n", 100 * diff->rel_rmse,
              diff->pixels, 100.0 * diff->coverage_mismatch);
  std::printf("FLIP %.4f mean over %zu covered pixels (LDR-FLIP, neutral tone curve, %.2f pixels per degree)\n",
              diff->flip_mean, diff->pixels, o.flip.ppd);
  if (!o.flip_map.empty()) {
    EncodeOptions png;
    png.format = ImageFormat::Png;
    if (auto written = write_image(o.flip_map, diff->flip_map, png); !written.ok()) return fail(written.error());
  }
  return 0;
}

}  // namespace pem::cli
