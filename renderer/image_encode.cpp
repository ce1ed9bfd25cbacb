#include "renderer/image_encode.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/half.h>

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

// The EXR writer's worker threads, set once for the process (OpenEXR compresses blocks of
// scanlines in parallel; OIIO's default pool size is not documented to follow the cores).
void set_exr_threads() {
  static const bool once = [] {
    OIIO::attribute("exr_threads", static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    return true;
  }();
  (void)once;
}

}  // namespace

std::vector<unsigned char> encode_png(const Frame& frame, const ImageMetadata& meta, PngCompression compression) {
  if (frame.color8.empty() && frame.color.empty()) throw InternalError("encode_png: frame has no colour channels");
  OIIO::ImageSpec spec(frame.width, frame.height, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  add_metadata(spec, meta);
  if (compression == PngCompression::Fast) {
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 32);  // PNG_FILTER_UP: one filter, no per-row search
  }
  if (!frame.color8.empty()) return write("image.png", spec, OIIO::TypeDesc::UINT8, frame.color8.data());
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

namespace {
// File channel k (exr_channel_names() order) -> its ImageChannel bit.
unsigned channel_bit(std::size_t k) {
  static const unsigned bits[13] = {kChR, kChG, kChB, kChA, kChZ, kChN, kChN, kChN, kChIterations, kChFace,
                                    kChU, kChV, kChW};
  return bits[k];
}
}  // namespace

std::vector<std::string> exr_channel_names(unsigned channels) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < exr_channel_names().size(); ++k)
    if (channels & channel_bit(k)) names.push_back(exr_channel_names()[k]);
  return names;
}

std::vector<unsigned char> encode_exr(const Frame& frame, const ImageMetadata& meta, unsigned channels,
                                      ExrCompression compression) {
  channels &= kChAll;
  if (!channels) throw InternalError("encode_exr: no channels asked for");
  const bool has_color = !frame.color16.empty() || !frame.color.empty();
  const bool has_z = !frame.z.empty() || !frame.depth.empty();
  if (((channels & kChColor) && !has_color) || ((channels & kChZ) && !has_z) ||
      ((channels & (kChN | kChIterations)) && frame.normal.empty()) ||
      ((channels & (kChFace | kChUvw)) && frame.entry.empty()))
    throw InternalError("encode_exr: frame lacks channels");
  set_exr_threads();
  const std::size_t n = static_cast<std::size_t>(frame.width) * frame.height;
  // Each file channel: its name, whether it is half, and where its floats come from.
  struct Source {
    const float* floats = nullptr;           // float source (stride floats per pixel)
    const std::uint16_t* halves = nullptr;   // half source (4 per pixel)
    std::size_t stride = 4;
  };
  std::vector<std::string> names;
  std::vector<OIIO::TypeDesc> formats;
  std::vector<Source> sources;
  std::vector<std::size_t> offsets;  // byte offset of each channel in a pixel
  std::size_t pixel_bytes = 0;
  auto add = [&](std::size_t k, Source src, bool half) {
    if (!(channels & channel_bit(k))) return;
    names.push_back(exr_channel_names()[k]);
    formats.push_back(half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    sources.push_back(src);
    offsets.push_back(pixel_bytes);
    pixel_bytes += half ? 2 : 4;
  };
  // Component c of a group with 4 per pixel (null for a group the frame does not have).
  auto group = [](const std::vector<float>& v, std::size_t c) { return Source{v.empty() ? nullptr : v.data() + c, nullptr, 4}; };
  for (std::size_t c = 0; c < 4; ++c)
    add(c, frame.color16.empty() ? group(frame.color, c) : Source{nullptr, frame.color16.data() + c, 4}, true);
  add(4, frame.z.empty() ? group(frame.depth, 0) : Source{frame.z.data(), nullptr, 1}, false);
  for (std::size_t c = 0; c < 4; ++c) add(5 + c, group(frame.normal, c), false);  // N.xyz, iterations
  add(9, group(frame.entry, 3), false);                                         // face
  for (std::size_t c = 0; c < 3; ++c) add(10 + c, group(frame.entry, c), false);  // u v w

  std::vector<unsigned char> pixels(n * pixel_bytes);
  for (std::size_t ch = 0; ch < sources.size(); ++ch) {  // channel by channel: strided copies
    const Source& src = sources[ch];
    unsigned char* dst = pixels.data() + offsets[ch];
    if (src.halves) {
      for (std::size_t i = 0; i < n; ++i, dst += pixel_bytes) std::memcpy(dst, src.halves + 4 * i, 2);
    } else if (formats[ch] == OIIO::TypeDesc::HALF) {
      for (std::size_t i = 0; i < n; ++i, dst += pixel_bytes) {
        const std::uint16_t h = half(src.floats[src.stride * i]).bits();
        std::memcpy(dst, &h, 2);
      }
    } else {
      for (std::size_t i = 0; i < n; ++i, dst += pixel_bytes) std::memcpy(dst, src.floats + src.stride * i, 4);
    }
  }
  OIIO::ImageSpec spec(frame.width, frame.height, static_cast<int>(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.channelformats = formats;
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  for (std::size_t ch = 0; ch < names.size(); ++ch) {
    if (names[ch] == "A") spec.alpha_channel = static_cast<int>(ch);
    if (names[ch] == "Z") spec.z_channel = static_cast<int>(ch);
  }
  spec.attribute("compression", to_string(compression));
  add_metadata(spec, meta);
  return write("image.exr", spec, OIIO::TypeDesc::UNKNOWN, pixels.data());
}

std::vector<unsigned char> encode_image(const Frame& frame, const ImageOptions& image, const ImageMetadata& meta) {
  return image.format == ImageFormat::Png ? encode_png(frame, meta, image.png_compression)
                                          : encode_exr(frame, meta, image.channels, image.exr_compression);
}

}  // namespace tpps
