#include "renderer/image/image_encode.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include <csetjmp>

#include <png.h>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include "renderer/core/error.h"
#include "renderer/core/large_buffer.h"
#include "renderer/image/png_bands.h"

namespace tpps {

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

namespace {
// Imf output into a byte vector: appends (the common case) copy without a zero fill; the
// line offset table OpenEXR writes back at the end overwrites in place.
class VectorOStream final : public Imf::OStream {
 public:
  explicit VectorOStream(std::vector<unsigned char>& bytes) : Imf::OStream("image.exr"), bytes_(bytes) {}
  void write(const char c[], int n) override {
    const auto* p = reinterpret_cast<const unsigned char*>(c);
    const std::size_t count = static_cast<std::size_t>(n);
    const std::size_t inside = pos_ < bytes_.size() ? std::min(count, bytes_.size() - pos_) : 0;
    if (pos_ > bytes_.size()) bytes_.resize(pos_);
    std::memcpy(bytes_.data() + pos_, p, inside);
    bytes_.insert(bytes_.end(), p + inside, p + count);
    pos_ += count;
  }
  std::uint64_t tellp() override { return pos_; }
  void seekp(std::uint64_t pos) override { pos_ = pos; }

 private:
  std::vector<unsigned char>& bytes_;
  std::size_t pos_ = 0;
};

// OpenEXR compresses blocks of scanlines on its global worker pool: one thread per core
// (OpenImageIO, reading EXRs, may have set another count since).
void set_exr_threads() {
  const int want = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (Imf::globalThreadCount() != want) Imf::setGlobalThreadCount(want);
}

Imf::Compression imf_compression(ExrCompression c) {
  switch (c) {
    case ExrCompression::None: return Imf::NO_COMPRESSION;
    case ExrCompression::Rle: return Imf::RLE_COMPRESSION;
    case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
    case ExrCompression::Zips: break;
  }
  return Imf::ZIPS_COMPRESSION;
}
}  // namespace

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
  // OpenEXR reads each channel straight from the frame's buffers (a slice: base, x and y
  // strides); nothing is laid out here first.
  const std::size_t w = static_cast<std::size_t>(frame.width);
  Imf::Header header(frame.width, frame.height);
  header.compression() = imf_compression(compression);
  header.zipCompressionLevel() = 1;  // zip/zips: on render data ~2x quicker than the default level, ~15 % larger
  header.insert("Software", Imf::StringAttribute(std::string("tpps ") + TPPS_VERSION));
  for (const auto& [key, value] : meta) header.insert("tpps:" + key, Imf::StringAttribute(value));
  Imf::FrameBuffer slices;
  std::size_t pixel_bytes = 0;
  auto add = [&](std::size_t k, Imf::PixelType type, const void* base, std::size_t stride) {
    if (!(channels & channel_bit(k))) return;
    const std::string& name = exr_channel_names()[k];
    header.channels().insert(name, Imf::Channel(type));
    slices.insert(name, Imf::Slice(type, static_cast<char*>(const_cast<void*>(base)), stride, stride * w));
    pixel_bytes += type == Imf::HALF ? 2 : 4;
  };
  // Float colour (CPU methods) is halved here: OpenEXR writes a slice only at its channel's type.
  std::vector<std::uint16_t> halves;
  if (frame.color16.empty() && !frame.color.empty() && (channels & kChColor)) {
    halves.resize(frame.color.size());
    for (std::size_t i = 0; i < halves.size(); ++i) halves[i] = Imath::half(frame.color[i]).bits();
  }
  const std::uint16_t* color16 = frame.color16.empty() ? halves.data() : frame.color16.data();
  for (std::size_t c = 0; c < 4; ++c) add(c, Imf::HALF, color16 + c, 8);
  if (!frame.z.empty()) add(4, Imf::FLOAT, frame.z.data(), 4);
  else if (!frame.depth.empty()) add(4, Imf::FLOAT, frame.depth.data(), 16);
  // Component c of a four-float group (absent groups were refused above when asked for).
  auto group = [&](std::size_t k, const std::vector<float>& v, std::size_t c) {
    if (!v.empty()) add(k, Imf::FLOAT, v.data() + c, 16);
  };
  for (std::size_t c = 0; c < 4; ++c) group(5 + c, frame.normal, c);  // N.xyz, iterations
  group(9, frame.entry, 3);                                            // face
  for (std::size_t c = 0; c < 3; ++c) group(10 + c, frame.entry, c);  // u v w

  std::vector<unsigned char> bytes;
  const std::size_t raw = w * static_cast<std::size_t>(frame.height) * pixel_bytes;
  reserve_large(bytes, (compression == ExrCompression::None ? raw : raw / 8) + (64u << 10));
  try {
    VectorOStream stream(bytes);
    Imf::OutputFile out(stream, header, Imf::globalThreadCount());
    out.setFrameBuffer(slices);
    out.writePixels(frame.height);
  } catch (const std::exception& e) {
    throw InternalError(std::string("encoding image.exr failed: ") + e.what());
  }
  return bytes;
}

std::vector<unsigned char> encode_image(const Frame& frame, const ImageOptions& image, const ImageMetadata& meta) {
  return image.format == ImageFormat::Png ? encode_png(frame, meta, image.png_compression)
                                          : encode_exr(frame, meta, image.channels, image.exr_compression);
}

}  // namespace tpps
