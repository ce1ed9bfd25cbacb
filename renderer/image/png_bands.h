#pragma once
// The IDAT data of a PNG (one zlib stream of filtered scanlines), deflated in horizontal
// bands on several threads, pigz-style: each band is filtered and deflated on its own (raw
// deflate, zlib level 1, run-length matching), every band but the last ends on a byte
// boundary (Z_SYNC_FLUSH), so the bands laid end to end are one deflate stream; the Adler-32
// checksums of the bands are joined with adler32_combine. Any PNG decoder reads the result.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tpps {

/// One band's compressed bytes and the Adler-32 of its filtered scanlines.
struct PngBand {
  std::vector<unsigned char> bytes;
  std::uint32_t adler = 1;
  std::size_t raw_bytes = 0;  // filtered scanline bytes (the length adler32_combine needs)
};

/// Rows per band for an image `width` pixels wide: about 512 KiB of scanlines, so a
/// 1080p frame splits into ~16 bands (load balance) while each band stays long enough that
/// the restart of its dictionary costs next to nothing in size.
int png_band_rows(int width);

/// The bands of 8-bit RGBA rows `rgba` (top first, width*4 bytes each), `band_rows` rows
/// each, every row with the Up filter, deflated in parallel (OpenImageIO's thread pool; the
/// calling thread takes part). Throws InternalError when zlib fails.
std::vector<PngBand> deflate_png_bands(const unsigned char* rgba, int width, int height, int band_rows);

/// The zlib header (2 bytes) and trailer (Adler-32 of all bands, 4 bytes, big-endian) that
/// frame `bands` as one zlib stream (RFC 1950).
std::vector<unsigned char> zlib_header();
std::vector<unsigned char> zlib_trailer(const std::vector<PngBand>& bands);

}  // namespace tpps
