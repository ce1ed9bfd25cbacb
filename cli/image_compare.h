#pragma once
// Image comparison for `tpps compare` and `tpps golden`: read PNG/EXR with OpenImageIO,
// compare channel by channel with idiff-style thresholds, write a diff image.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tpps::cli {

/// A decoded image: float pixels, channel-interleaved, row 0 at the top.
struct Image {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  std::vector<float> pixels;
};

/// The most values (width x height x channels) an image may claim before it is read: the
/// largest tpps output (8192 x 8192, 12 EXR channels) fits; a hostile header does not.
inline constexpr std::uint64_t kMaxImageValues = std::uint64_t{1} << 30;

/// Reads a regular file (any format OpenImageIO knows; PNG alpha kept unassociated).
/// Throws UserError("", ..., "bad_input") when it cannot, or when its header claims more
/// than kMaxImageValues (checked before anything is allocated).
Image read_image(const std::string& path);
/// Decodes encoded bytes; `name` only picks the format by its extension (".png", ".exr").
Image decode_image(const std::vector<unsigned char>& bytes, const std::string& name);

/// When a comparison fails (the semantics of OpenImageIO's idiff): a pixel fails when any
/// channel differs by more than `fail`; the images fail when more than `failpercent` % of
/// the pixels fail, or when any channel differs by more than `hardfail`.
struct Thresholds {
  double fail = 1e-6;
  double failpercent = 0.0;
  double hardfail = std::numeric_limits<double>::infinity();
};

struct ChannelStats {
  std::string name;
  double mean_error = 0, rms_error = 0, max_error = 0;
  std::size_t nonfinite_mismatches = 0;  // inf/NaN on one side only (or different infinities)
};

/// Statistics as OpenImageIO's ImageBufAlgo::compare defines them (over every channel value),
/// with non-finite values handled: equal values (+inf == +inf, NaN == NaN) have error 0;
/// non-finite against anything else is an infinite error (the pixel fails) and is counted
/// apart, so mean/RMS/PSNR stay finite.
struct CompareResult {
  int width = 0, height = 0;
  std::vector<ChannelStats> channels;
  double mean_error = 0, rms_error = 0, psnr = 0, max_error = 0;
  int max_x = 0, max_y = 0;
  std::string max_channel;
  std::size_t failing_pixels = 0, nonfinite_mismatches = 0;
  double failing_percent = 0;
  bool hardfail = false;  // some value differs by more than Thresholds::hardfail
  bool pass = true;
  std::vector<float> pixel_error;  // per pixel: the largest channel error (for the diff image)
};

/// Compares two images of the same size and channels; throws UserError("", ..., "bad_input")
/// naming the mismatch otherwise (OpenImageIO's compare gives no message for it).
CompareResult compare_images(const Image& a, const Image& b, const Thresholds& t);

/// Writes the diff image: failing pixels red, the others grey = 10 × their largest error.
/// The format follows the extension; the file is written as write_file_atomic does.
/// Throws UserError("", ..., "bad_output") or IoError.
void write_diff_image(const CompareResult& r, const Thresholds& t, const std::string& path);

/// The machine-readable report (`--json`); infinite values become null.
nlohmann::json compare_json(const CompareResult& r, const Thresholds& t);

/// The golden-test defaults: one 8-bit step is 0.0039, so 0.02 (~5 steps) absorbs rounding
/// of shading; 0.5 % of the pixels may differ more (silhouette pixels on another GPU/driver).
Thresholds golden_default_thresholds();

/// Removes the optional "golden": {"fail", "failpercent", "hardfail"} member from a scene
/// (it is not part of the render schema) and returns those thresholds over the defaults.
/// Throws UserError("golden.fail", ...) for a bad value or an unknown key.
Thresholds take_golden_thresholds(nlohmann::json& scene);

/// Human-readable lines (no trailing newline).
std::string compare_text(const CompareResult& r, const Thresholds& t);

}  // namespace tpps::cli
