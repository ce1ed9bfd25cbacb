#include "renderer/image/png_bands.h"

#include <algorithm>
#include <atomic>
#include <cstring>

#include <libdeflate.h>
#include <zlib.h>

#include <OpenImageIO/parallel.h>

#include "renderer/core/error.h"

namespace tpps {

int png_band_rows(int width) {
  const std::size_t row = static_cast<std::size_t>(std::max(width, 1)) * 4 + 1;
  return static_cast<int>(std::max<std::size_t>(8, (512u << 10) / row));
}

namespace {

// Row `row` minus row `above`, byte by byte (mod 256), into `out`: eight bytes at a time in
// one 64-bit word (the high bit of each byte kept out of the borrow chain), ~6x the byte loop.
void subtract_row(const unsigned char* row, const unsigned char* above, std::size_t n, unsigned char* out) {
  constexpr std::uint64_t kHigh = 0x8080808080808080ull;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t a, b;
    std::memcpy(&a, row + i, 8);
    std::memcpy(&b, above + i, 8);
    const std::uint64_t d = ((a | kHigh) - (b & ~kHigh)) ^ ((a ^ ~b) & kHigh);
    std::memcpy(out + i, &d, 8);
  }
  for (; i < n; ++i) out[i] = static_cast<unsigned char>(row[i] - above[i]);
}

// Rows [y0, y1) with the Up filter (type byte 2, each byte minus the one above it; the first
// row of the image has none above, which PNG reads as zeros) into `out`.
void filter_up(const unsigned char* rgba, std::size_t row_bytes, int y0, int y1, unsigned char* out) {
  for (int y = y0; y < y1; ++y) {
    const unsigned char* row = rgba + row_bytes * y;
    unsigned char* dst = out + (row_bytes + 1) * (y - y0);
    dst[0] = 2;
    if (y == 0) std::memcpy(dst + 1, row, row_bytes);
    else subtract_row(row, row - row_bytes, row_bytes, dst + 1);
  }
}

// A raw-deflate stream (negative window bits: no header or checksum per band) kept per
// thread and reset between bands: a fresh one per band costs ~70 us of allocation. Run-length
// matching: renders are mostly runs (background, flat faces) the Up filter turns into zeros.
struct Deflater {
  z_stream zs{};
  bool ready = false;
  std::vector<unsigned char> filtered;  // the band's filtered scanlines, reused
  Deflater() { ready = deflateInit2(&zs, 1, Z_DEFLATED, -15, 8, Z_RLE) == Z_OK; }
  ~Deflater() {
    if (ready) deflateEnd(&zs);
  }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;
};

// One band: filtered, checksummed, deflated ending with a sync flush (or the final block for
// the last band). False when zlib fails.
bool deflate_band(const unsigned char* rgba, std::size_t row_bytes, int y0, int y1, bool last, PngBand& band) {
  thread_local Deflater d;
  if (!d.ready || deflateReset(&d.zs) != Z_OK) return false;
  d.filtered.resize((row_bytes + 1) * static_cast<std::size_t>(y1 - y0));
  filter_up(rgba, row_bytes, y0, y1, d.filtered.data());
  band.raw_bytes = d.filtered.size();
  band.adler = libdeflate_adler32(1, d.filtered.data(), d.filtered.size());  // ~10x zlib's
  band.bytes.resize(deflateBound(&d.zs, d.filtered.size()) + 16);  // + the sync flush's empty block
  d.zs.next_in = d.filtered.data();
  d.zs.avail_in = static_cast<uInt>(d.filtered.size());
  d.zs.next_out = band.bytes.data();
  d.zs.avail_out = static_cast<uInt>(band.bytes.size());
  const int status = deflate(&d.zs, last ? Z_FINISH : Z_SYNC_FLUSH);
  const bool ok = (last ? status == Z_STREAM_END : status == Z_OK) && d.zs.avail_in == 0 && d.zs.avail_out > 0;
  band.bytes.resize(d.zs.total_out);
  return ok;
}

}  // namespace

std::vector<PngBand> deflate_png_bands(const unsigned char* rgba, int width, int height, int band_rows) {
  band_rows = std::max(1, band_rows);
  const std::size_t row_bytes = static_cast<std::size_t>(width) * 4;
  const int count = std::max(1, (height + band_rows - 1) / band_rows);
  std::vector<PngBand> bands(static_cast<std::size_t>(count));
  std::atomic<bool> failed{false};
  // One band a task (chunk size 1, no minimum): bands are few and large.
  OIIO::parallel_for_chunked(
      0, count, 1,
      [&](int64_t b0, int64_t b1) {
        for (int64_t b = b0; b < b1; ++b) {
          const int y0 = static_cast<int>(b) * band_rows, y1 = std::min(height, y0 + band_rows);
          if (!deflate_band(rgba, row_bytes, y0, y1, b == count - 1, bands[static_cast<std::size_t>(b)]))
            failed = true;
        }
      },
      OIIO::paropt(0, OIIO::paropt::SplitDir::Y, 1));
  if (failed) throw InternalError("encoding the PNG failed (zlib deflate)");
  return bands;
}

std::vector<unsigned char> zlib_header() {
  // CMF 0x78: deflate with a 32 KiB window; FLG 0x01: "fastest" level, no dictionary, and
  // (CMF * 256 + FLG) % 31 == 0 as RFC 1950 requires.
  return {0x78, 0x01};
}

std::vector<unsigned char> zlib_trailer(const std::vector<PngBand>& bands) {
  uLong adler = 1;
  for (const PngBand& band : bands) adler = adler32_combine(adler, band.adler, static_cast<z_off_t>(band.raw_bytes));
  return {static_cast<unsigned char>(adler >> 24), static_cast<unsigned char>(adler >> 16),
          static_cast<unsigned char>(adler >> 8), static_cast<unsigned char>(adler)};
}

}  // namespace tpps
