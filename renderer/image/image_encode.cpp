#include "renderer/image/image_encode.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include <csetjmp>

#include <png.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/half.h>

#include "renderer/core/error.h"
#include "renderer/core/large_buffer.h"
#include "renderer/image/png_bands.h"

namespace tpps {

namespace {

void add_metadata(OIIO::ImageSpec& spec, const ImageMetadata& meta) {
  spec.attribute("Software", std::string("tpps ") + TPPS_VERSION);
  for (const auto& [key, value] : meta) spec.attribute("tpps:" + key, value);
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

namespace {

// libpng output into a byte vector (a failed allocation becomes a png_error, as libpng wants).
void append_png_bytes(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  try {
    out->insert(out->end(), data, data + size);
  } catch (...) {
    png_error(png, "out of memory");
  }
}
void flush_png(png_structp) {}

// Writes 8-bit RGBA rows (top first) as a PNG into `out`; false on a libpng error. Only plain
// data lives in this frame (libpng reports errors by longjmp). `fast`: libpng writes the
// signature, IHDR and text chunks, the IDAT data comes from deflate_png_bands (parallel
// bands, one IDAT chunk each), then IEND; `small`: libpng does it all.
bool write_png(std::vector<unsigned char>* out, const unsigned char* rgba, int width, int height,
               PngCompression compression, const std::vector<png_text>& text, const std::vector<PngBand>& bands,
               const std::vector<unsigned char>& zlib_head, const std::vector<unsigned char>& zlib_tail) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  png_bytepp rows = nullptr;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_free(png, rows);
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, append_png_bytes, flush_png);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!text.empty()) png_set_text(png, info, const_cast<png_textp>(text.data()), static_cast<int>(text.size()));
  if (compression == PngCompression::Fast) {
    png_write_info(png, info);
    static const png_byte idat[5] = "IDAT", iend[5] = "IEND";
    for (std::size_t b = 0; b < bands.size(); ++b) {
      const bool first = b == 0, last = b + 1 == bands.size();
      png_write_chunk_start(png, idat, static_cast<png_uint_32>(bands[b].bytes.size() + (first ? zlib_head.size() : 0) +
                                                                 (last ? zlib_tail.size() : 0)));
      if (first) png_write_chunk_data(png, zlib_head.data(), zlib_head.size());
      png_write_chunk_data(png, bands[b].bytes.data(), bands[b].bytes.size());
      if (last) png_write_chunk_data(png, zlib_tail.data(), zlib_tail.size());
      png_write_chunk_end(png);
    }
    png_write_chunk(png, iend, nullptr, 0);
    png_destroy_write_struct(&png, &info);
    return true;
  }
  png_set_compression_level(png, 6);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
  png_write_info(png, info);
  rows = static_cast<png_bytepp>(png_malloc(png, sizeof(png_bytep) * static_cast<std::size_t>(height)));
  for (int y = 0; y < height; ++y)
    rows[y] = const_cast<png_bytep>(rgba + static_cast<std::size_t>(y) * width * 4);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_free(png, rows);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<unsigned char> encode_png(const Frame& frame, const ImageMetadata& meta, PngCompression compression) {
  if (frame.color8.empty() && frame.color.empty()) throw InternalError("encode_png: frame has no colour channels");
  std::vector<unsigned char> converted;
  const unsigned char* rgba = frame.color8.data();
  if (frame.color8.empty()) {
    converted.resize(frame.color.size());
    for (std::size_t i = 0; i < converted.size(); ++i) {
      float c = std::isfinite(frame.color[i]) ? std::clamp(frame.color[i], 0.0f, 1.0f) : 0.0f;
      converted[i] = static_cast<unsigned char>(std::lround(c * 255.0f));
    }
    rgba = converted.data();
  }
  // Metadata as tEXt chunks (what OpenImageIO reads back as attributes).
  std::vector<std::pair<std::string, std::string>> pairs = {{"Software", std::string("tpps ") + TPPS_VERSION}};
  for (const auto& [key, value] : meta) pairs.emplace_back("tpps:" + key, value);
  std::vector<png_text> text;
  for (auto& [key, value] : pairs) {
    png_text t{};
    t.compression = PNG_TEXT_COMPRESSION_NONE;
    t.key = key.data();
    t.text = value.data();
    t.text_length = value.size();
    text.push_back(t);
  }
  // The IDAT data of `fast` is deflated here, before libpng starts (no C++ exception may cross
  // its longjmp frame).
  std::vector<PngBand> bands;
  if (compression == PngCompression::Fast)
    bands = deflate_png_bands(rgba, frame.width, frame.height, png_band_rows(frame.width));
  std::size_t compressed = 0;
  for (const PngBand& band : bands) compressed += band.bytes.size() + 12;
  std::vector<unsigned char> bytes;
  bytes.reserve(compressed + 4096);
  if (!write_png(&bytes, rgba, frame.width, frame.height, compression, text, bands, zlib_header(), zlib_trailer(bands)))
    throw InternalError("encoding the PNG failed (libpng)");
  return bytes;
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

  OIIO::ImageSpec spec(frame.width, frame.height, static_cast<int>(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.channelformats = formats;
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  for (std::size_t ch = 0; ch < names.size(); ++ch) {
    if (names[ch] == "A") spec.alpha_channel = static_cast<int>(ch);
    if (names[ch] == "Z") spec.z_channel = static_cast<int>(ch);
  }
  // zip/zips at zlib level 1: on render data ~2x quicker than the default level, ~15 % larger.
  const std::string name = to_string(compression);
  spec.attribute("compression", name == "zip" || name == "zips" ? name + ":1" : name);
  add_metadata(spec, meta);

  std::vector<unsigned char> bytes;
  if (compression == ExrCompression::None) resize_large(bytes, n * pixel_bytes + (64u << 10)), bytes.clear();
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("image.exr", &proxy);
  if (!out || !out->open("image.exr", spec))
    throw InternalError("encoding image.exr failed: " + (out ? out->geterror() : OIIO::geterror()));
  // Interleaved a band of rows at a time into one small buffer (cache-resident, reused), each
  // band 16 compression blocks deep so OpenEXR's threads share it.
  const int band = 256;
  const std::size_t w = static_cast<std::size_t>(frame.width);
  std::vector<unsigned char> rows(w * std::min(band, frame.height) * pixel_bytes);
  for (int y0 = 0; y0 < frame.height; y0 += band) {
    const int y1 = std::min(frame.height, y0 + band);
    const std::size_t p0 = w * y0, count = w * (y1 - y0);
    for (std::size_t i = 0; i < count; ++i) {
      unsigned char* dst = rows.data() + i * pixel_bytes;
      const std::size_t p = p0 + i;
      for (std::size_t ch = 0; ch < sources.size(); ++ch) {
        const Source& src = sources[ch];
        if (src.halves) {
          std::memcpy(dst + offsets[ch], src.halves + 4 * p, 2);
        } else if (formats[ch] == OIIO::TypeDesc::HALF) {
          const std::uint16_t h = half(src.floats[src.stride * p]).bits();
          std::memcpy(dst + offsets[ch], &h, 2);
        } else {
          std::memcpy(dst + offsets[ch], src.floats + src.stride * p, 4);
        }
      }
    }
    if (!out->write_scanlines(y0, y1, 0, OIIO::TypeDesc::UNKNOWN, rows.data()))
      throw InternalError("encoding image.exr failed: " + out->geterror());
  }
  if (!out->close()) throw InternalError("encoding image.exr failed: " + out->geterror());
  return bytes;
}

std::vector<unsigned char> encode_image(const Frame& frame, const ImageOptions& image, const ImageMetadata& meta) {
  return image.format == ImageFormat::Png ? encode_png(frame, meta, image.png_compression)
                                          : encode_exr(frame, meta, image.channels, image.exr_compression);
}

}  // namespace tpps
