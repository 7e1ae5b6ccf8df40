#include "image_diff.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "diff_gate.hpp"
#include "flip_stats.hpp"
#include "image/display_transform.hpp"
#include "image/image_io.hpp"
#include "image_pair.hpp"

namespace pem::api {
namespace {

Expected<PixelMask> compared_pixels(const Image& reference, bool mask_alpha) {
  PixelMask mask = all_pixels(reference);
  if (!mask_alpha) return mask;
  if (reference.channels < 4)
    return make_error(ErrorCode::InvalidArgument, "the alpha mask needs a reference with an alpha channel");
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = reference.pixels[i * reference.channels + 3] != 0.0f;
  return mask;
}

// LDR-FLIP as each kind is shown: LDR pairs as the sRGB values they were decoded from,
// HDR pairs through the neutral display, as compare_images shows renders.
Expected<Image> ldr_flip_map(const Image& test, const Image& reference, DiffInputKind kind, double ppd) {
  if (kind == DiffInputKind::Hdr) return flip_error_map(test, reference, FlipOptions{DisplayOptions{}, ppd});
  const DisplayOptions as_decoded{1.0f, ToneCurve::Linear};
  return ldr_flip(to_display(test, as_decoded), to_display(reference, as_decoded), ppd);
}

// OpenEXR and Radiance files hold linear HDR values; other formats hold sRGB codes.
Expected<DiffInputKind> kind_of_file(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::array<char, 10> head{};
  if (!file.read(head.data(), head.size()) && file.gcount() == 0)
    return make_error(ErrorCode::Io, "cannot read " + path.string());
  const std::string bytes(head.data(), size_t(file.gcount()));
  const bool exr = bytes.rfind(std::string("\x76\x2f\x31\x01", 4), 0) == 0;
  const bool radiance = bytes.rfind("#?RADIANCE", 0) == 0 || bytes.rfind("#?RGBE", 0) == 0;
  return exr || radiance ? DiffInputKind::Hdr : DiffInputKind::Ldr;
}

// A missing file stays NotFound; any other failure to read or decode it is Io, so the
// exit code (4) and HTTP status follow from the code alone.
Error unreadable(const char* role, const std::filesystem::path& path, const Error& error) {
  const ErrorCode code = error.code == ErrorCode::NotFound ? ErrorCode::NotFound : ErrorCode::Io;
  return make_error(code, std::string("cannot read the ") + role + " " + path.string() + ": " + error.message);
}

// Grey (and grey + alpha) files compare as RGB (and RGBA) with equal channels.
Image as_rgb(Image image) {
  if (image.channels >= 3) return image;
  Image out = Image::make(image.width, image.height, image.channels + 2);
  for (size_t i = 0, n = size_t(image.width) * image.height; i < n; ++i) {
    const float* src = image.pixels.data() + i * image.channels;
    float* dst = out.pixels.data() + i * out.channels;
    dst[0] = dst[1] = dst[2] = src[0];
    if (image.channels == 2) dst[3] = src[1];
  }
  return out;
}

struct Input {
  Image image;
  DiffInputKind kind = DiffInputKind::Ldr;
};

Expected<Input> read_input(const char* role, const std::filesystem::path& path) {
  auto image = read_image(path);
  if (!image) return unreadable(role, path, image.error());
  auto kind = kind_of_file(path);
  if (!kind) return unreadable(role, path, kind.error());
  Input in{as_rgb(std::move(*image)), *kind};
  if (in.kind == DiffInputKind::Ldr)
    for (size_t i = 0; i < in.image.pixels.size(); i += in.image.channels)
      for (size_t c = 0; c < 3 && c < in.image.channels; ++c)
        in.image.pixels[i + c] = srgb_decode(in.image.pixels[i + c]);
  return in;
}

}  // namespace

Expected<DiffReport> diff_images(const Image& test, const Image& reference, DiffInputKind kind,
                                 const DiffOptions& options) {
  PEM_CHECK(check_image_pair(test, reference));
  if (!(options.ppd >= kFlipMinPpd && options.ppd <= kFlipMaxPpd))
    return make_error(ErrorCode::InvalidArgument, "pixels per degree must be between " +
                                                      std::to_string(int(kFlipMinPpd)) + " and " +
                                                      std::to_string(int(kFlipMaxPpd)));
  PEM_CHECK(validate_diff_thresholds(options.thresholds));
  PEM_TRY(mask, compared_pixels(reference, options.mask_alpha));

  DiffReport report;
  report.kind = kind;
  report.options = options;
  const RgbError error = rgb_error(test, reference, mask);
  report.pixels = error.pixels;
  report.worst = {error.worst_x, error.worst_y, error.max_abs_error};
  DiffMetrics& m = report.metrics;
  m.rmse = error.rmse;
  m.rel_rmse = error.rel_rmse;
  m.psnr = error.rmse > 0 ? -20.0 * std::log10(error.rmse) : std::numeric_limits<double>::infinity();
  m.max_abs_error = error.max_abs_error;

  PEM_TRY(ldr_map, ldr_flip_map(test, reference, kind, options.ppd));
  m.flip = flip_stats(ldr_map, mask, options.thresholds);
  report.flip_map = std::move(ldr_map);
  if (kind == DiffInputKind::Hdr) {
    const HdrExposures exposures = hdr_flip_exposures(reference, mask);
    PEM_TRY(hdr_map, hdr_flip(test, reference, exposures, options.ppd));
    m.hdr_flip = HdrFlipStats{flip_stats(hdr_map, mask, options.thresholds), exposures};
    report.flip_map = std::move(hdr_map);
  }
  judge_diff(report);
  return report;
}

Expected<DiffReport> diff_files(const std::filesystem::path& test, const std::filesystem::path& reference,
                                const DiffOptions& options) {
  PEM_TRY(t, read_input("test image", test));
  PEM_TRY(r, read_input("reference", reference));
  if (t.kind != r.kind)
    return make_error(ErrorCode::Unsupported, "cannot compare an HDR image with an LDR one: " + test.string() +
                                                  " and " + reference.string());
  return diff_images(t.image, r.image, r.kind, options);
}

}  // namespace pem::api
