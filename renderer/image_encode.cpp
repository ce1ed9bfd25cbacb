#include "renderer/image_encode.h"

#include <algorithm>
#include <cmath>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "renderer/error.h"

namespace tpps {

namespace {

void add_metadata(OIIO::ImageSpec& spec, const ImageMetadata& meta) {
  spec.attribute("Software", std::string("tpps ") + TPPS_VERSION);
  for (const auto& [key, value] : meta) spec.attribute("tpps:" + key, value);
}

std::vector<unsigned char> write(const std::string& fake_name, const OIIO::ImageSpec& spec,
                                 OIIO::TypeDesc type, const void* pixels) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create(fake_name, &proxy);
  if (!out) throw InternalError("OpenImageIO cannot create a writer for " + fake_name + ": " + OIIO::geterror());
  if (!out->open(fake_name, spec) || !out->write_image(type, pixels) || !out->close())
    throw InternalError("encoding " + fake_name + " failed: " + out->geterror());
  return bytes;
}

}  // namespace

std::vector<unsigned char> encode_png(const Frame& frame, const ImageMetadata& meta) {
  if (frame.color.empty()) throw InternalError("encode_png: frame has no colour channels");
  OIIO::ImageSpec spec(frame.width, frame.height, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  add_metadata(spec, meta);
  std::vector<unsigned char> pixels(frame.color.size());
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    float c = std::isfinite(frame.color[i]) ? std::clamp(frame.color[i], 0.0f, 1.0f) : 0.0f;
    pixels[i] = static_cast<unsigned char>(std::lround(c * 255.0f));
  }
  return write("image.png", spec, OIIO::TypeDesc::UINT8, pixels.data());
}

const std::vector<std::string>& exr_channel_names() {
  static const std::vector<std::string> names = {"R",   "G",   "B",          "A",    "Z", "N.X", "N.Y",
                                                 "N.Z", "iterations", "face", "u", "v",   "w"};
  return names;
}

std::vector<unsigned char> encode_exr(const Frame& frame, const ImageMetadata& meta) {
  if (frame.color.empty() || frame.depth.empty() || frame.normal.empty() || frame.entry.empty())
    throw InternalError("encode_exr: frame lacks channels");
  const auto& names = exr_channel_names();
  const int nch = static_cast<int>(names.size());
  OIIO::ImageSpec spec(frame.width, frame.height, nch, OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = 3;
  spec.z_channel = 4;
  spec.attribute("compression", "zip");
  add_metadata(spec, meta);
  const std::size_t n = static_cast<std::size_t>(frame.width) * frame.height;
  std::vector<float> pixels(n * nch);
  for (std::size_t i = 0; i < n; ++i) {
    float* p = &pixels[i * nch];
    for (int c = 0; c < 4; ++c) p[c] = frame.color[4 * i + c];
    p[4] = frame.depth[4 * i];
    for (int c = 0; c < 4; ++c) p[5 + c] = frame.normal[4 * i + c];  // N.xyz, iterations
    p[9] = frame.entry[4 * i + 3];                                      // face
    for (int c = 0; c < 3; ++c) p[10 + c] = frame.entry[4 * i + c];    // u v w
  }
  return write("image.exr", spec, OIIO::TypeDesc::FLOAT, pixels.data());
}

std::vector<unsigned char> encode_image(const Frame& frame, ImageFormat format, const ImageMetadata& meta) {
  return format == ImageFormat::Png ? encode_png(frame, meta) : encode_exr(frame, meta);
}

}  // namespace tpps
