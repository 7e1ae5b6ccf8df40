#pragma once
// Reading probes and writing frames through OpenImageIO. Files and memory buffers
// both work, so the service can send images without temporary files.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/expected.hpp"
#include "image/image.hpp"

namespace pem {

struct ProbeFileInfo {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t file_channels = 0;         // channels stored in the file
  double peak_luminance = 0.0;        // max Rec. 709 Y over texels
  double mean_luminance = 0.0;        // solid-angle-weighted mean Y (spec/conventions.md)
  std::vector<std::string> notes;     // what was done to the input: grey expanded, alpha dropped, ...
};

// Probes with more texels are refused (LimitExceeded) before their pixels are allocated.
inline constexpr uint64_t kMaxProbeTexels = uint64_t(16384) * 8192;

struct DecodedProbe {
  Image image;  // 3 channels, linear float
  ProbeFileInfo info;
};

// Reads a .hdr (Radiance RGBE) or .exr probe into linear float RGB. Pixel values are
// used as the file holds them (RGBE decodes as m * 2^(e - 136)); no colour transform.
// The format comes from the file's magic bytes, else from the extension or hint
// ("hdr", ".exr", "name.hdr": case-insensitive). Texels that are NaN or infinite are
// an InvalidArgument error: every integral over the probe would be poisoned by them.
Expected<DecodedProbe> read_probe(const std::filesystem::path& path);
Expected<DecodedProbe> read_probe_memory(std::span<const uint8_t> bytes, const std::string& format_hint);

// Peak and solid-angle-weighted mean luminance over the finite texels, into `info`.
// Non-finite texels are left out and noted: validate_probe refuses or sanitises them.
Status measure_probe(const Image& rgb, ProbeFileInfo& info);

enum class ImageFormat { Png, Exr };

struct EncodeOptions {
  ImageFormat format = ImageFormat::Exr;
  bool exr_half = false;    // EXR: half instead of float32
  int png_bit_depth = 8;    // PNG: 8 or 16
  // Named strings stored with the pixels (PNG tEXt chunks, EXR header attributes), so a
  // file can say what made it.
  std::vector<std::pair<std::string, std::string>> text;
};

// Encodes an image whose values are already what the file should hold: linear radiance
// for EXR, display-encoded values in [0, 1] for PNG (see display_transform.hpp), which
// are clamped and quantised as round(v * maxval), NaN as 0. Channels: 1 (Y), 2 (Y, A),
// 3 (R, G, B) or 4 (R, G, B, A); PNG alpha is written as is, never un-premultiplied.
Expected<std::vector<uint8_t>> encode_image(const Image& image, const EncodeOptions& options);
Status write_image(const std::filesystem::path& path, const Image& image, const EncodeOptions& options);

// Reads any image OpenImageIO knows (used by tests and the diff tools) as float,
// keeping the file's channel count and its values as stored (colour is never multiplied
// by alpha); 8/16-bit files come back as code / maxval.
Expected<Image> read_image(const std::filesystem::path& path);

struct ImageExtent {
  uint32_t width = 0, height = 0, channels = 0;
};
// The size a file declares, from its header alone: lets a caller refuse an image too large
// to decode before it allocates a byte of pixels.
Expected<ImageExtent> read_image_extent(const std::filesystem::path& path);
// The named string encode_image stored in a file, or nothing where the file has none;
// reads the header, not the pixels. NotFound for a missing file.
Expected<std::optional<std::string>> read_image_text(const std::filesystem::path& path, const std::string& name);

}  // namespace pem
