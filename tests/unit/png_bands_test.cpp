// The PNG written in parallel bands (image.png_compression "fast") is one standard zlib
// stream: libpng, zlib and OpenImageIO decode it to the input pixels; a corrupted band, or
// a wrong checksum, is reported by the decoder instead of passing as an image.
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "renderer/image/image_encode.h"
#include "renderer/image/png_bands.h"

namespace tpps {
namespace {

// A frame like a render (flat runs, a gradient, a noisy patch), so every band holds matches,
// literals and rows unlike the one above.
Frame synthetic_frame(int width, int height) {
  Frame f;
  f.width = width;
  f.height = height;
  f.color8.resize(static_cast<std::size_t>(width) * height * 4);
  std::mt19937 rng(7);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      unsigned char* p = &f.color8[(static_cast<std::size_t>(y) * width + x) * 4];
      const bool noisy = x > width / 2 && (y / 37) % 3 == 1;
      const bool solid = (x - y / 3) % 90 < 40;
      p[0] = noisy ? static_cast<unsigned char>(rng()) : solid ? 230 : 20;
      p[1] = static_cast<unsigned char>(solid ? y : 23);
      p[2] = static_cast<unsigned char>(noisy ? rng() : x);
      p[3] = solid ? 255 : 128;
    }
  return f;
}

// The chunks of a PNG file: type and where the data starts, with its length.
struct Chunk {
  std::string type;
  std::size_t data = 0, length = 0;
};
std::vector<Chunk> chunks_of(const std::vector<unsigned char>& png) {
  std::vector<Chunk> chunks;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::size_t n = (std::size_t{png[at]} << 24) | (std::size_t{png[at + 1]} << 16) | (std::size_t{png[at + 2]} << 8) | png[at + 3];
    chunks.push_back({std::string(reinterpret_cast<const char*>(&png[at + 4]), 4), at + 8, n});
    at += 12 + n;
  }
  return chunks;
}

// Recomputes the CRC of `chunk` (so a changed byte in its data is seen by zlib, not the CRC).
void fix_crc(std::vector<unsigned char>& png, const Chunk& chunk) {
  const uLong crc = crc32(0, &png[chunk.data - 4], static_cast<uInt>(chunk.length + 4));
  for (int i = 0; i < 4; ++i) png[chunk.data + chunk.length + i] = static_cast<unsigned char>(crc >> (24 - 8 * i));
}

// libpng's decode (checks chunk CRCs and the zlib stream's Adler-32); empty on an error.
std::vector<unsigned char> libpng_decode(const std::vector<unsigned char>& png, std::string* error = nullptr) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  std::vector<unsigned char> pixels;
  if (png_image_begin_read_from_memory(&image, png.data(), png.size())) {
    image.format = PNG_FORMAT_RGBA;
    pixels.resize(PNG_IMAGE_SIZE(image));
    if (png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) return pixels;
  }
  if (error) *error = image.message;
  png_image_free(&image);
  return {};
}

// OpenImageIO's decode; empty (and its message in `error`) on an error.
std::vector<unsigned char> oiio_decode(const std::vector<unsigned char>& png, std::string* error = nullptr) {
  OIIO::Filesystem::IOMemReader reader(const_cast<unsigned char*>(png.data()), png.size());
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the stored values, not premultiplied
  void* proxy = &reader;  // with a config, OpenImageIO takes the proxy from it
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto in = OIIO::ImageInput::open("x.png", &config);
  if (!in) {
    if (error) *error = OIIO::geterror();
    return {};
  }
  std::vector<unsigned char> pixels(static_cast<std::size_t>(in->spec().width) * in->spec().height * 4);
  if (in->spec().nchannels != 4 || !in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, pixels.data())) {
    if (error) *error = in->geterror();
    return {};
  }
  return pixels;
}

TEST(PngBands, TallImageOfSeveralBandsDecodesToItsPixels) {
  const int width = 173, height = 3 * png_band_rows(173) + 29;  // four bands, the last short
  const Frame frame = synthetic_frame(width, height);
  const std::vector<unsigned char> png = encode_png(frame, {{"method", "planes"}}, PngCompression::Fast);
  int idat = 0;
  for (const Chunk& c : chunks_of(png)) idat += c.type == "IDAT";
  EXPECT_EQ(idat, 4);  // one IDAT chunk a band
  std::string error;
  EXPECT_EQ(libpng_decode(png, &error), frame.color8) << error;
  EXPECT_EQ(oiio_decode(png, &error), frame.color8) << error;
  // And what the bands hold is the Up-filtered scanlines, for zlib too (uncompress checks the Adler-32).
  const std::vector<PngBand> bands = deflate_png_bands(frame.color8.data(), width, height, 50);
  std::vector<unsigned char> stream = zlib_header();
  for (const PngBand& b : bands) stream.insert(stream.end(), b.bytes.begin(), b.bytes.end());
  const std::vector<unsigned char> tail = zlib_trailer(bands);
  stream.insert(stream.end(), tail.begin(), tail.end());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<unsigned char> raw((row + 1) * height + 1);
  uLongf raw_size = raw.size();
  ASSERT_EQ(uncompress(raw.data(), &raw_size, stream.data(), stream.size()), Z_OK);
  ASSERT_EQ(raw_size, (row + 1) * height);
  int wrong = 0;
  for (int y = 0; y < height; ++y)
    for (std::size_t i = 0; i < row; ++i) {
      const unsigned char above = y ? frame.color8[row * (y - 1) + i] : 0;
      wrong += raw[(row + 1) * y] != 2 || static_cast<unsigned char>(raw[(row + 1) * y + 1 + i] + above) != frame.color8[row * y + i];
    }
  EXPECT_EQ(wrong, 0);
}

TEST(PngBands, OneRowBandsAndOneRowImagesDecode) {
  for (auto [w, h, rows] : {std::tuple{5, 9, 1}, std::tuple{1, 1, 8}, std::tuple{64, 3, 2}}) {
    const Frame frame = synthetic_frame(w, h);
    const std::vector<PngBand> bands = deflate_png_bands(frame.color8.data(), w, h, rows);
    EXPECT_EQ(bands.size(), static_cast<std::size_t>((h + rows - 1) / rows));
    EXPECT_EQ(libpng_decode(encode_png(frame, {}, PngCompression::Fast)), frame.color8) << w << "x" << h;
  }
}

TEST(PngBands, CorruptedBandOrChecksumIsAnError) {
  const int width = 173, height = 3 * png_band_rows(173);
  const Frame frame = synthetic_frame(width, height);
  const std::vector<unsigned char> png = encode_png(frame, {}, PngCompression::Fast);
  std::vector<Chunk> idat;
  for (const Chunk& c : chunks_of(png))
    if (c.type == "IDAT") idat.push_back(c);
  ASSERT_EQ(idat.size(), 3u);
  ASSERT_EQ(libpng_decode(png), frame.color8);
  // A byte in the middle of the second band's deflate data (CRC made to match).
  std::vector<unsigned char> bad = png;
  bad[idat[1].data + idat[1].length / 2] ^= 0x5a;
  fix_crc(bad, idat[1]);
  EXPECT_NE(libpng_decode(bad), frame.color8);
  EXPECT_NE(oiio_decode(bad), frame.color8);
  // The stream's Adler-32 (the last 4 bytes of the last IDAT chunk) off by one.
  bad = png;
  bad[idat[2].data + idat[2].length - 1] ^= 0x01;
  fix_crc(bad, idat[2]);
  std::string error;
  EXPECT_TRUE(libpng_decode(bad, &error).empty());
  EXPECT_NE(error.find("incorrect data check"), std::string::npos) << error;  // zlib's word for it
}

}  // namespace
}  // namespace tpps
