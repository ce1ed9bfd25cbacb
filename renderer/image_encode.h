#pragma once
// Frame -> PNG or EXR bytes, in memory (OpenImageIO with an IOVecOutput proxy).
#include <map>
#include <string>
#include <vector>

#include "renderer/frame.h"
#include "renderer/scene.h"

namespace tpps {

/// Extra key/value pairs stored in the file (renderer, backend, method, ...).
using ImageMetadata = std::map<std::string, std::string>;

/// 8-bit RGBA PNG of frame.color (clamped to [0, 1]; alpha = coverage).
std::vector<unsigned char> encode_png(const Frame& frame, const ImageMetadata& meta);

/// The EXR channels, in file order (api.md).
const std::vector<std::string>& exr_channel_names();

/// 32-bit float EXR with R G B A Z N.X N.Y N.Z iterations face u v w (Z = +inf on a miss).
/// Needs color, depth, normal and entry in the frame.
std::vector<unsigned char> encode_exr(const Frame& frame, const ImageMetadata& meta);

/// encode_png or encode_exr by `format`.
std::vector<unsigned char> encode_image(const Frame& frame, ImageFormat format, const ImageMetadata& meta);

}  // namespace tpps
