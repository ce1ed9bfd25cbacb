#pragma once
// Frame -> PNG or EXR bytes, in memory (PNG: libpng and png_bands; EXR: OpenEXR, reading the
// frame's buffers in place). Runs on the caller's thread (HTTP worker, batch pool), never on
// the render thread.
#include <map>
#include <string>
#include <vector>

#include "renderer/image/frame.h"
#include "renderer/scene/image_options.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// Extra key/value pairs stored in the file (renderer, backend, method, ...).
using ImageMetadata = std::map<std::string, std::string>;

/// 8-bit RGBA PNG of frame.color8, or of frame.color (clamped to [0, 1], rounded half away
/// from zero; alpha = coverage). `fast`: zlib level 1 (run-length) with the Up row filter,
/// in parallel bands (png_bands.h); `small`: level 6 with libpng's adaptive filters (the
/// bytes tpps wrote before the knob existed).
std::vector<unsigned char> encode_png(const Frame& frame, const ImageMetadata& meta,
                                      PngCompression compression = PngCompression::Fast);

/// The EXR channels, in file order (api.md): R G B A Z N.X N.Y N.Z iterations face u v w.
const std::vector<std::string>& exr_channel_names();

/// The file channel names that `channels` (ImageChannel bits) selects, in file order.
std::vector<std::string> exr_channel_names(unsigned channels);

/// EXR with the `channels` asked for: R G B A as half floats (from frame.color16 or
/// frame.color), the others 32-bit float (Z from frame.z or frame.depth; Z = +inf on a miss).
std::vector<unsigned char> encode_exr(const Frame& frame, const ImageMetadata& meta, unsigned channels = kChAll,
                                      ExrCompression compression = ExrCompression::Zips);

/// encode_png or encode_exr by `image.format`, with its channels and compression.
std::vector<unsigned char> encode_image(const Frame& frame, const ImageOptions& image, const ImageMetadata& meta);

}  // namespace tpps
