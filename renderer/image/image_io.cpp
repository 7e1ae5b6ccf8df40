#include "image/image_io.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "image/exr_preflight.hpp"
#include "image/memory_reader.hpp"
#include "image/rgbe_reader.hpp"
#include "probe/equirect.hpp"

namespace pem {
namespace {

Error about(const std::string& name, Error error) {
  error.message = name + ": " + error.message;
  return error;
}

Error io_error(const std::string& what, const std::filesystem::path& path) {
  return make_error(ErrorCode::Io, what + " " + path.string() + ": " + std::strerror(errno));
}

Status check_exists(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return make_error(ErrorCode::NotFound, "file not found: " + path.string());
  if (!std::filesystem::is_regular_file(path, ec))
    return make_error(ErrorCode::InvalidArgument, "not a regular file: " + path.string());
  return ok_status();
}

Expected<std::vector<uint8_t>> read_file(const std::filesystem::path& path) {
  PEM_CHECK(check_exists(path));
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = file ? std::streamoff(file.tellg()) : -1;
  if (size < 0) return io_error("cannot open", path);
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  file.seekg(0);
  if (!file.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
    return io_error("cannot read", path);
  return bytes;
}

// With kMaxProbeTexels, bounds the buffer a file's header can make us allocate.
constexpr int kMaxChannels = 16;

enum class ProbeFormat { Unknown, Hdr, Exr };

// Magic bytes decide where present; a Radiance file may lack its "#?" line, so the
// hint's extension (or a bare "hdr") decides otherwise.
ProbeFormat probe_format(std::span<const uint8_t> bytes, std::string_view hint) {
  static constexpr uint8_t exr_magic[] = {0x76, 0x2f, 0x31, 0x01};
  if (bytes.size() >= 4 && std::equal(exr_magic, exr_magic + 4, bytes.begin())) return ProbeFormat::Exr;
  if (bytes.size() >= 2 && bytes[0] == '#' && bytes[1] == '?') return ProbeFormat::Hdr;
  const auto dot = hint.rfind('.');
  std::string ext(dot == std::string_view::npos ? hint : hint.substr(dot + 1));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == "hdr" || ext == "pic") return ProbeFormat::Hdr;
  if (ext == "exr") return ProbeFormat::Exr;
  return ProbeFormat::Unknown;
}

struct FilePixels {
  Image image;  // the file's own channel count
  std::vector<std::string> channel_names;
};

// Reads subimage 0 of an opened file as float, all channels.
Expected<FilePixels> read_pixels(OIIO::ImageInput& in, const std::string& name) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    return make_error(ErrorCode::InvalidArgument, name + ": image has no pixels");
  if (spec.deep || spec.depth != 1) return make_error(ErrorCode::Unsupported, name + ": deep or volume image");
  if (spec.x != spec.full_x || spec.y != spec.full_y || spec.width != spec.full_width ||
      spec.height != spec.full_height)
    return make_error(ErrorCode::Unsupported, name + ": data window differs from display window");
  if (uint64_t(spec.width) * uint64_t(spec.height) > kMaxProbeTexels || spec.nchannels > kMaxChannels)
    return make_error(ErrorCode::LimitExceeded,
                      name + ": " + std::to_string(spec.width) + " x " + std::to_string(spec.height) + " texels of " +
                          std::to_string(spec.nchannels) + " channels is more than the limit");
  FilePixels file{Image::make(uint32_t(spec.width), uint32_t(spec.height), uint32_t(spec.nchannels)),
                  spec.channelnames};
  if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, file.image.pixels.data()))
    return make_error(ErrorCode::InvalidArgument, name + ": " + in.geterror());
  return file;
}

Expected<FilePixels> decode_exr(std::span<const uint8_t> bytes, const std::string& name) {
  PEM_CHECK(check_exr_attribute_sizes(bytes, name));
  MemoryReader proxy(bytes);
  // Created by format name, so OpenImageIO neither touches the file system nor
  // tries its other readers on the bytes.
  auto in = OIIO::ImageInput::create("openexr");
  if (!in || !in->set_ioproxy(&proxy))
    return make_error(ErrorCode::Internal, "OpenImageIO cannot read OpenEXR from memory: " + OIIO::geterror());
  OIIO::ImageSpec spec;
  if (!in->open(name, spec)) return make_error(ErrorCode::InvalidArgument, in->geterror());
  return read_pixels(*in, name);
}

std::string joined(const std::vector<std::string>& names, size_t first) {
  std::string out;
  for (size_t i = first; i < names.size(); ++i) out += (out.empty() ? "" : ", ") + names[i];
  return out;
}

// Probes are RGB: grey is replicated, channels after the third dropped, each said in a note.
Image to_rgb(FilePixels file, std::vector<std::string>& notes) {
  const Image& in = file.image;
  if (in.channels == 3) return std::move(file.image);
  Image rgb = Image::make(in.width, in.height, 3);
  const bool grey = in.channels < 3;
  for (size_t t = 0; t < size_t(in.width) * in.height; ++t)
    for (size_t c = 0; c < 3; ++c) rgb.pixels[t * 3 + c] = in.pixels[t * in.channels + (grey ? 0 : c)];
  const std::string first = file.channel_names.empty() ? "0" : file.channel_names[0];
  if (grey) notes.push_back("grey channel " + first + " replicated to R, G, B");
  const size_t kept = grey ? 1 : 3;
  if (in.channels > kept) notes.push_back("channels dropped: " + joined(file.channel_names, kept));
  return rgb;
}

}  // namespace

Status measure_probe(const Image& rgb, ProbeFileInfo& info) {
  double peak = 0.0, weighted = 0.0, total_weight = 0.0;
  uint64_t bad = 0;
  uint32_t bad_x = 0, bad_y = 0;
  for (uint32_t y = 0; y < rgb.height; ++y) {
    double row = 0.0;
    for (uint32_t x = 0; x < rgb.width; ++x) {
      const double lum = luminance(glm::dvec3(rgb.rgb(x, y)));
      if (!std::isfinite(lum)) {
        if (bad++ == 0) {
          bad_x = x;
          bad_y = y;
        }
        continue;
      }
      peak = std::max(peak, lum);
      row += lum;
    }
    const double w = texel_solid_angle(y, rgb.width, rgb.height);
    weighted += w * row;
    total_weight += w * rgb.width;
  }
  if (bad > 0)
    info.notes.push_back(std::to_string(bad) + " texels are NaN or infinite (first at x=" + std::to_string(bad_x) +
                         ", y=" + std::to_string(bad_y) + "); statistics leave them out");
  info.peak_luminance = peak;
  info.mean_luminance = weighted / total_weight;
  return ok_status();
}

namespace {

// `name` says where the bytes came from in messages; `hint` names the format.
Expected<DecodedProbe> decode_probe(std::span<const uint8_t> bytes, const std::string& name, std::string_view hint) {
  DecodedProbe probe;
  switch (probe_format(bytes, hint)) {
    case ProbeFormat::Hdr: {
      auto rgbe = decode_rgbe(bytes);
      if (!rgbe) return about(name, rgbe.error());
      probe.image = std::move(rgbe->image);
      probe.info.notes = std::move(rgbe->notes);
      probe.info.file_channels = 3;
      break;
    }
    case ProbeFormat::Exr: {
      PEM_TRY(file, decode_exr(bytes, name));
      probe.info.file_channels = file.image.channels;
      probe.image = to_rgb(std::move(file), probe.info.notes);
      break;
    }
    case ProbeFormat::Unknown:
      return make_error(ErrorCode::Unsupported, name + ": not a Radiance .hdr or OpenEXR probe");
  }
  probe.info.width = probe.image.width;
  probe.info.height = probe.image.height;
  const Status measured = measure_probe(probe.image, probe.info);
  if (!measured) return about(name, measured.error());
  return probe;
}

// PNG holds display values: clamp to [0, 1] (NaN to 0), then round(v * maxval).
template <class T>
std::vector<T> quantise(const std::vector<float>& values) {
  constexpr double maxval = double(std::numeric_limits<T>::max());
  std::vector<T> codes(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const float v = values[i] > 0.0f ? std::min(values[i], 1.0f) : 0.0f;
    codes[i] = static_cast<T>(std::lround(double(v) * maxval));
  }
  return codes;
}

Status check_encodable(const Image& image, const EncodeOptions& options) {
  if (image.empty() || image.channels < 1 || image.channels > 4)
    return make_error(ErrorCode::InvalidArgument, "cannot encode an image of " + std::to_string(image.width) + " x " +
                                                      std::to_string(image.height) + " x " +
                                                      std::to_string(image.channels) + " channels");
  if (image.pixels.size() != size_t(image.width) * image.height * image.channels)
    return make_error(ErrorCode::Internal, "image pixel count does not match its size");
  if (options.format == ImageFormat::Png && options.png_bit_depth != 8 && options.png_bit_depth != 16)
    return make_error(ErrorCode::InvalidArgument,
                      "PNG bit depth must be 8 or 16, not " + std::to_string(options.png_bit_depth));
  return ok_status();
}

OIIO::ImageSpec make_spec(const Image& image, const EncodeOptions& options) {
  const bool png = options.format == ImageFormat::Png;
  const OIIO::TypeDesc type = png ? (options.png_bit_depth == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8)
                                  : (options.exr_half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), type);
  static const std::vector<std::string> names[] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  spec.channelnames = names[image.channels - 1];
  spec.alpha_channel = image.channels % 2 == 0 ? int(image.channels) - 1 : -1;
  if (png) {
    // Colour is not premultiplied by coverage; without this OIIO would divide by alpha.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("oiio:ColorSpace", "sRGB");
  } else {
    spec.attribute("compression", "zip");
  }
  for (const auto& [name, value] : options.text) spec.attribute(name, value);
  return spec;
}

}  // namespace

Expected<DecodedProbe> read_probe(const std::filesystem::path& path) {
  PEM_TRY(bytes, read_file(path));
  return decode_probe(bytes, path.string(), path.filename().string());
}

Expected<DecodedProbe> read_probe_memory(std::span<const uint8_t> bytes, const std::string& format_hint) {
  return decode_probe(bytes, "probe in memory (" + (format_hint.empty() ? "no format hint" : format_hint) + ")",
                      format_hint);
}

Expected<std::vector<uint8_t>> encode_image(const Image& image, const EncodeOptions& options) {
  PEM_CHECK(check_encodable(image, options));
  const bool png = options.format == ImageFormat::Png;
  std::vector<uint8_t> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create(png ? "png" : "openexr");
  if (!out || !out->set_ioproxy(&proxy))
    return make_error(ErrorCode::Internal, "OpenImageIO cannot write to memory: " + OIIO::geterror());
  const OIIO::ImageSpec spec = make_spec(image, options);
  const char* name = png ? "PNG" : "OpenEXR";
  if (!out->open(name, spec)) return make_error(ErrorCode::Io, std::string(name) + ": " + out->geterror());
  bool written = false;
  if (!png)
    written = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
  else if (options.png_bit_depth == 16)
    written = out->write_image(OIIO::TypeDesc::UINT16, quantise<uint16_t>(image.pixels).data());
  else
    written = out->write_image(OIIO::TypeDesc::UINT8, quantise<uint8_t>(image.pixels).data());
  if (!written || !out->close()) return make_error(ErrorCode::Io, std::string(name) + ": " + out->geterror());
  out.reset();
  return bytes;
}

Status write_image(const std::filesystem::path& path, const Image& image, const EncodeOptions& options) {
  auto bytes = encode_image(image, options);
  if (!bytes) return about(path.string(), bytes.error());
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return io_error("cannot create", path);
  if (!file.write(reinterpret_cast<const char*>(bytes->data()), std::streamsize(bytes->size())) || !file.flush())
    return io_error("cannot write", path);
  return ok_status();
}

Expected<Image> read_image(const std::filesystem::path& path) {
  PEM_CHECK(check_exists(path));
  // Values as stored: without this OIIO premultiplies PNG/TIFF colour by alpha on read.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) return make_error(ErrorCode::InvalidArgument, path.string() + ": " + OIIO::geterror());
  PEM_TRY(file, read_pixels(*in, path.string()));
  return std::move(file.image);
}

Expected<ImageExtent> read_image_extent(const std::filesystem::path& path) {
  PEM_CHECK(check_exists(path));
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return make_error(ErrorCode::InvalidArgument, path.string() + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    return make_error(ErrorCode::InvalidArgument, path.string() + ": the header declares no pixels");
  return ImageExtent{uint32_t(spec.width), uint32_t(spec.height), uint32_t(spec.nchannels)};
}

Expected<std::optional<std::string>> read_image_text(const std::filesystem::path& path, const std::string& name) {
  PEM_CHECK(check_exists(path));
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return make_error(ErrorCode::InvalidArgument, path.string() + ": " + OIIO::geterror());
  const OIIO::ParamValue* value = in->spec().find_attribute(name, OIIO::TypeDesc::STRING);
  if (!value) return std::optional<std::string>();
  return std::optional<std::string>(value->get_string());
}

}  // namespace pem
