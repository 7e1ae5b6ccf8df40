#include "image/rgbe_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "image/image_io.hpp"

namespace pem {
namespace {

Error bad(const std::string& what) { return make_error(ErrorCode::InvalidArgument, "Radiance .hdr: " + what); }

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// The next '\n'-terminated line (a trailing '\r' dropped); false when none is left.
bool next_line(std::span<const uint8_t> bytes, size_t& pos, std::string_view& line) {
  for (size_t end = pos; end < bytes.size(); ++end) {
    if (bytes[end] != '\n') continue;
    line = std::string_view(reinterpret_cast<const char*>(bytes.data()) + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    return true;
  }
  return false;
}

struct Header {
  double exposure = 1.0;  // product of all EXPOSURE lines, as Radiance defines it
  std::vector<std::string> notes;
};

Expected<Header> parse_header(std::span<const uint8_t> bytes, size_t& pos) {
  Header header;
  bool magic = false, format = false;
  std::string_view line;
  for (;;) {
    if (!next_line(bytes, pos, line)) return bad("header is truncated (no blank line before the resolution)");
    if (line.empty()) break;
    if (line.starts_with("#")) {
      magic = magic || line.starts_with("#?");  // "#?RADIANCE", "#?RGBE", repeated: all fine
    } else if (line.starts_with("FORMAT=")) {
      const auto value = trim(line.substr(7));
      if (value == "32-bit_rle_xyze")
        return make_error(ErrorCode::Unsupported, "Radiance .hdr: XYZE pixels are not supported, only RGBE");
      if (value != "32-bit_rle_rgbe") return bad("unknown FORMAT '" + std::string(value) + "'");
      format = true;
    } else if (line.starts_with("EXPOSURE=")) {
      const auto value = trim(line.substr(9));
      double e = 0.0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), e);
      if (ec != std::errc() || end != value.data() + value.size())
        header.notes.push_back("header line '" + std::string(line) + "' not understood; ignored");
      else
        header.exposure *= e;
    }
  }
  if (!magic && !format) return bad("not a Radiance file (neither a '#?' line nor FORMAT=32-bit_rle_rgbe)");
  if (header.exposure != 1.0) {
    char text[96];
    std::snprintf(text, sizeof text, "header EXPOSURE=%g not applied: pixel values are as stored", header.exposure);
    header.notes.emplace_back(text);
  }
  return header;
}

struct Resolution {
  uint32_t width = 0, height = 0;
  bool top_down = true;     // "-Y": the first scanline is the top row
  bool left_right = true;   // "+X": each scanline runs left to right
};

Expected<Resolution> parse_resolution(std::span<const uint8_t> bytes, size_t& pos) {
  std::string_view line;
  if (!next_line(bytes, pos, line)) return bad("resolution line is missing");
  std::istringstream in{std::string(line)};
  std::string y_axis, x_axis;
  long long h = 0, w = 0;
  if (!(in >> y_axis >> h >> x_axis >> w) || !(in >> std::ws).eof())
    return bad("malformed resolution line '" + std::string(line) + "'");
  const bool y_major = (y_axis == "-Y" || y_axis == "+Y") && (x_axis == "-X" || x_axis == "+X");
  if (!y_major) {
    const bool x_major = (y_axis == "-X" || y_axis == "+X") && (x_axis == "-Y" || x_axis == "+Y");
    if (x_major) return make_error(ErrorCode::Unsupported, "Radiance .hdr: column-major '" + std::string(line) + "'");
    return bad("malformed resolution line '" + std::string(line) + "'");
  }
  if (w < 1 || h < 1) return bad("image size " + std::to_string(w) + " x " + std::to_string(h));
  if (uint64_t(w) * uint64_t(h) > kMaxProbeTexels)
    return make_error(ErrorCode::LimitExceeded, "Radiance .hdr: " + std::to_string(w) + " x " + std::to_string(h) +
                                                    " texels is more than the limit");
  return Resolution{uint32_t(w), uint32_t(h), y_axis == "-Y", x_axis == "+X"};
}

// New-style RLE exists only for these widths; other scanlines are always flat.
bool rle_width(uint32_t width) { return width >= 8 && width <= 0x7fff; }

// Reads one scanline of `width` RGBE quadruplets into `out` (4 * width bytes).
Status read_scanline(std::span<const uint8_t> bytes, size_t& pos, uint32_t width, uint32_t row,
                     std::vector<uint8_t>& out) {
  const auto truncated = [&] { return bad("data ends inside scanline " + std::to_string(row)); };
  const size_t left = bytes.size() - pos;
  const uint8_t* p = bytes.data() + pos;
  // New-style RLE starts with 2, 2, width (15 bits); anything else is flat pixels.
  const bool rle = rle_width(width) && left >= 4 && p[0] == 2 && p[1] == 2 && (p[2] & 0x80) == 0;
  if (!rle) {
    if (left < size_t(width) * 4) return truncated();
    std::copy(p, p + size_t(width) * 4, out.begin());
    pos += size_t(width) * 4;
    return ok_status();
  }
  if (((uint32_t(p[2]) << 8) | p[3]) != width)
    return bad("scanline " + std::to_string(row) + " declares width " + std::to_string((p[2] << 8) | p[3]));
  pos += 4;
  // The four components are stored one after another, each as runs and literals.
  for (uint32_t c = 0; c < 4; ++c) {
    for (uint32_t x = 0; x < width;) {
      if (pos >= bytes.size()) return truncated();
      const uint32_t code = bytes[pos++];
      const bool run = code > 128;
      const uint32_t count = run ? code - 128 : code;
      if (count == 0 || count > width - x) return bad("bad run length in scanline " + std::to_string(row));
      const size_t need = run ? 1 : count;
      if (bytes.size() - pos < need) return truncated();
      for (uint32_t i = 0; i < count; ++i) out[size_t(x + i) * 4 + c] = bytes[pos + (run ? 0 : i)];
      pos += need;
      x += count;
    }
  }
  return ok_status();
}

float decode_component(uint8_t mantissa, uint8_t exponent) {
  return exponent == 0 ? 0.0f : std::ldexp(float(mantissa), int(exponent) - 136);
}

}  // namespace

Expected<RgbeFile> decode_rgbe(std::span<const uint8_t> bytes) {
  size_t pos = 0;
  PEM_TRY(header, parse_header(bytes, pos));
  PEM_TRY(res, parse_resolution(bytes, pos));
  // The smallest encoding of every scanline must fit before the image is allocated.
  const uint64_t min_scanline =
      rle_width(res.width) ? 4 + 8 * ((uint64_t(res.width) + 126) / 127) : 4 * uint64_t(res.width);
  if (bytes.size() - pos < min_scanline * res.height) return bad("pixel data is truncated");
  RgbeFile file{Image::make(res.width, res.height, 3), std::move(header.notes)};
  std::vector<uint8_t> scan(size_t(res.width) * 4);
  for (uint32_t s = 0; s < res.height; ++s) {
    PEM_CHECK(read_scanline(bytes, pos, res.width, s, scan));
    const uint32_t y = res.top_down ? s : res.height - 1 - s;
    for (uint32_t i = 0; i < res.width; ++i) {
      const uint8_t* q = scan.data() + size_t(i) * 4;
      float* texel = file.image.at(res.left_right ? i : res.width - 1 - i, y);
      for (int c = 0; c < 3; ++c) texel[c] = decode_component(q[c], q[3]);
    }
  }
  return file;
}

}  // namespace pem
