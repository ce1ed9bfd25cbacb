#include "renderer/scene/image_options.h"

#include <nlohmann/json.hpp>

#include "renderer/core/error.h"
#include "renderer/scene/json_fields.h"
#include "renderer/scene/request_fields.h"
#include "renderer/scene/scene.h"

namespace tpps {

using namespace json_fields;

namespace {
std::string listed(const std::vector<std::string>& names, const char* quote = "\"") {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + std::string(quote) + names[i] + quote;
  return out;
}

// The compression names, from the field table (request_fields.cpp), in enum order.
const fields::Field& png_field() { return request_fields::image().field("png_compression"); }
const fields::Field& exr_field() { return request_fields::image().field("exr_compression"); }
}  // namespace

const std::vector<std::string>& image_channel_names() {
  static const std::vector<std::string> names = {"R", "G", "B", "A", "Z", "N", "iterations", "face", "u", "v", "w"};
  return names;
}

std::string to_string(PngCompression c) { return png_field().choices[static_cast<std::size_t>(c)]; }
std::string to_string(ExrCompression c) { return exr_field().choices[static_cast<std::size_t>(c)]; }

unsigned parse_image_channels(const nlohmann::json& value, const std::string& path) {
  if (!value.is_array())
    throw UserError(path, "expected an array of channel names (" + listed(image_channel_names(), "") + "), got " +
                              describe(value));
  if (value.empty()) throw UserError(path, "expected at least one channel");
  const std::vector<std::string>& names = image_channel_names();
  unsigned mask = 0;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string where = join(path, i);
    const std::string name = string(value[i], where);
    std::size_t k = 0;
    while (k < names.size() && names[k] != name) ++k;
    if (k == names.size()) {
      std::string hint = nearest(name, names);
      if (hint.empty() && (name == "N.X" || name == "N.Y" || name == "N.Z")) hint = "N";
      throw UserError(where, "unknown channel \"" + name + "\"" + (hint.empty() ? "" : "; did you mean \"" + hint + "\"?") +
                                 " (expected any of " + listed(names, "") + ")");
    }
    if (mask & (1u << k)) throw UserError(where, "channel \"" + name + "\" is listed twice");
    mask |= 1u << k;
  }
  return mask;
}

PngCompression parse_png_compression(const nlohmann::json& value, const std::string& path) {
  return static_cast<PngCompression>(fields::choice_of(png_field(), value, path));
}

ExrCompression parse_exr_compression(const nlohmann::json& value, const std::string& path) {
  return static_cast<ExrCompression>(fields::choice_of(exr_field(), value, path));
}

void parse_image_output(const nlohmann::json& value, const std::string& path, ImageOptions& image) {
  if (value.contains("png_compression"))
    image.png_compression = parse_png_compression(value["png_compression"], join(path, "png_compression"));
  if (value.contains("exr_compression"))
    image.exr_compression = parse_exr_compression(value["exr_compression"], join(path, "exr_compression"));
  if (!value.contains("channels")) return;
  const std::string where = join(path, "channels");
  image.channels = parse_image_channels(value["channels"], where);
  if (image.format == ImageFormat::Png && image.channels != kChColor)
    throw UserError(where, "a PNG holds exactly R, G, B and A; other channels need \"format\": \"exr\"");
}

}  // namespace tpps
