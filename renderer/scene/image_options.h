#pragma once
// What an image answer holds and how it is compressed: `image.channels`,
// `image.png_compression`, `image.exr_compression` (api.md, Outputs). Parsed with the rest
// of `image` (scene_json.cpp); the planner reads the channels to choose what the program
// writes and the driver reads back, the encoders read the rest.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace tpps {

struct ImageOptions;

/// EXR channels a request may ask for, one bit each (file names in exr_channel_names()).
enum ImageChannel : unsigned {
  kChR = 1u << 0,
  kChG = 1u << 1,
  kChB = 1u << 2,
  kChA = 1u << 3,
  kChZ = 1u << 4,
  kChN = 1u << 5,  // N.X N.Y N.Z
  kChIterations = 1u << 6,
  kChFace = 1u << 7,
  kChU = 1u << 8,
  kChV = 1u << 9,
  kChW = 1u << 10,
  kChColor = kChR | kChG | kChB | kChA,
  kChUvw = kChU | kChV | kChW,
  kChAll = (1u << 11) - 1,  // what EXR gives by default
};

/// The request names of the channels, in file order (R G B A Z N iterations face u v w).
const std::vector<std::string>& image_channel_names();

/// PNG deflate effort: `fast` (zlib level 1, one row filter) or `small` (level 6, adaptive filters).
enum class PngCompression { Fast, Small };
/// EXR compression (all lossless).
enum class ExrCompression { None, Rle, Zips, Zip, Piz };

std::string to_string(PngCompression c);
std::string to_string(ExrCompression c);

/// `image.channels`: an array of distinct names from image_channel_names(); UserError (with
/// the path of the element) otherwise.
unsigned parse_image_channels(const nlohmann::json& value, const std::string& path);
PngCompression parse_png_compression(const nlohmann::json& value, const std::string& path);
ExrCompression parse_exr_compression(const nlohmann::json& value, const std::string& path);

/// Reads channels, png_compression and exr_compression of the `image` object `value` into
/// `image` (whose format is already read): a PNG holds R G B A, so other channels need EXR.
void parse_image_output(const nlohmann::json& value, const std::string& path, ImageOptions& image);

}  // namespace tpps
