#include "scene/texture_decode.hpp"

#include <cstring>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace pem {
namespace {

// The OpenImageIO reader the magic bytes call for; glTF 2.0 core allows only these two.
const char* format_of(std::span<const uint8_t> bytes) {
  static const uint8_t kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  static const uint8_t kJpeg[] = {0xFF, 0xD8, 0xFF};
  if (bytes.size() >= sizeof(kPng) && std::memcmp(bytes.data(), kPng, sizeof(kPng)) == 0) return "png";
  if (bytes.size() >= sizeof(kJpeg) && std::memcmp(bytes.data(), kJpeg, sizeof(kJpeg)) == 0) return "jpeg";
  return nullptr;
}

}  // namespace

Expected<DecodedImage> decode_rgba8(std::span<const uint8_t> bytes, const std::string& name, PixelBudget& budget) {
  const char* format = format_of(bytes);
  if (!format) return make_error(ErrorCode::Unsupported, name + ": not a PNG or JPEG image");
  OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
  // Created by format name, so OpenImageIO neither touches the file system nor tries
  // its other readers on the bytes.
  auto in = OIIO::ImageInput::create(format);
  if (!in || !in->set_ioproxy(&proxy))
    return make_error(ErrorCode::Internal, std::string("OpenImageIO cannot read ") + format + " from memory");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // glTF colour is not premultiplied
  OIIO::ImageSpec spec;
  if (!in->open(name, spec, config)) return make_error(ErrorCode::InvalidArgument, name + ": " + in->geterror());
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1 || spec.nchannels > 4)
    return make_error(ErrorCode::Unsupported, name + ": " + std::to_string(spec.width) + " x " +
                                                  std::to_string(spec.height) + " with " +
                                                  std::to_string(spec.nchannels) + " channels");
  const uint64_t texels = uint64_t(spec.width) * uint64_t(spec.height);
  if (texels > budget.limit - budget.used)
    return make_error(ErrorCode::LimitExceeded,
                      name + ": " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
                          " would take the textures past max_texture_pixels = " + std::to_string(budget.limit));
  budget.used += texels;

  const size_t channels = size_t(spec.nchannels);
  std::vector<uint8_t> stored(texels * channels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, stored.data()))
    return make_error(ErrorCode::InvalidArgument, name + ": " + in->geterror());

  DecodedImage out{uint32_t(spec.width), uint32_t(spec.height), std::vector<uint8_t>(texels * 4, 255)};
  const bool grey = channels < 3;
  const bool alpha = channels == 2 || channels == 4;
  for (size_t t = 0; t < texels; ++t) {
    const uint8_t* from = stored.data() + t * channels;
    uint8_t* to = out.rgba8.data() + t * 4;
    for (size_t c = 0; c < 3; ++c) to[c] = from[grey ? 0 : c];
    if (alpha) to[3] = from[channels - 1];
  }
  return out;
}

}  // namespace pem
