// image.channels, image.png_compression, image.exr_compression: what parses, and the error
// (with its JSON path) for what does not.
#include <gtest/gtest.h>

#include "renderer/core/error.h"
#include "renderer/api/render_api.h"
#include "renderer/plan/render_plan.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using nlohmann::json;

json scene_with_image(json image) {
  return {{"solids", {{{"preset", "tetrahedron"},
                       {"points", {{"A", {0, 0, 0}}, {"B", {1, 0, 0}}, {"C", {0, 1, 0}}, {"D", {0, 0, 1}}}}}}},
          {"image", std::move(image)}};
}

void expect_error(const json& image, const std::string& path, const std::string& part) {
  try {
    parse_scene(scene_with_image(image));
    ADD_FAILURE() << "accepted " << image.dump();
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), path) << image.dump();
    EXPECT_NE(e.message().find(part), std::string::npos) << e.message();
  }
}

TEST(ImageOptions, Defaults) {
  const Scene s = parse_scene(scene_with_image(json::object()));
  EXPECT_EQ(s.image.channels, unsigned(kChAll));
  EXPECT_EQ(s.image.png_compression, PngCompression::Fast);
  EXPECT_EQ(s.image.exr_compression, ExrCompression::Zips);
  EXPECT_EQ(image_outputs(s.image), unsigned(kOutColor8));
}

TEST(ImageOptions, ChannelsChooseTheOutputs) {
  auto outputs = [](json channels) {
    return image_outputs(parse_scene(scene_with_image({{"format", "exr"}, {"channels", channels}})).image);
  };
  EXPECT_EQ(outputs({"Z"}), unsigned(kOutZ));
  EXPECT_EQ(outputs({"R", "A"}), unsigned(kOutColorHalf));
  EXPECT_EQ(outputs({"iterations"}), unsigned(kOutNormal));
  EXPECT_EQ(outputs({"face", "v"}), unsigned(kOutEntry));
  EXPECT_EQ(outputs({"R", "G", "B", "A", "Z", "N", "iterations", "face", "u", "v", "w"}),
            unsigned(kOutColorHalf | kOutZ | kOutNormal | kOutEntry));
  const Scene s = parse_scene(scene_with_image({{"format", "exr"}, {"channels", {"w", "Z"}}}));
  EXPECT_EQ(s.image.channels, unsigned(kChW | kChZ));
  // No exit, no intervals: nothing EXR does not write is drawn.
  EXPECT_EQ(image_outputs(parse_scene(scene_with_image({{"format", "exr"}})).image) & (kOutExit | kOutIntervals), 0u);
}

TEST(ImageOptions, CompressionsParse) {
  const Scene s = parse_scene(scene_with_image({{"png_compression", "small"}, {"exr_compression", "piz"}}));
  EXPECT_EQ(s.image.png_compression, PngCompression::Small);
  EXPECT_EQ(s.image.exr_compression, ExrCompression::Piz);
  for (const char* c : {"none", "rle", "zips", "zip", "piz"})
    EXPECT_EQ(to_string(parse_scene(scene_with_image({{"exr_compression", c}})).image.exr_compression), c);
}

TEST(ImageOptions, BadValuesNameTheirPath) {
  expect_error({{"format", "exr"}, {"channels", "Z"}}, "image.channels", "expected an array");
  expect_error({{"format", "exr"}, {"channels", json::array()}}, "image.channels", "at least one");
  expect_error({{"format", "exr"}, {"channels", {"R", "Zz"}}}, "image.channels[1]", "did you mean \"Z\"");
  expect_error({{"format", "exr"}, {"channels", {"R", "N.X"}}}, "image.channels[1]", "did you mean \"N\"");
  expect_error({{"format", "exr"}, {"channels", {"Z", 3}}}, "image.channels[1]", "string");
  expect_error({{"format", "exr"}, {"channels", {"Z", "R", "Z"}}}, "image.channels[2]", "listed twice");
  expect_error({{"channels", {"Z"}}}, "image.channels", "\"format\": \"exr\"");
  expect_error({{"png_compression", "fsat"}}, "image.png_compression", "did you mean \"fast\"");
  expect_error({{"png_compression", 1}}, "image.png_compression", "string");
  expect_error({{"exr_compression", "zip2"}}, "image.exr_compression", "did you mean");
  expect_error({{"exr_compression", "dwaa"}}, "image.exr_compression", "expected one of");
  expect_error({{"chanels", {"Z"}}}, "image.chanels", "did you mean 'channels'");
}

TEST(ImageOptions, PngAcceptsItsOwnChannels) {
  EXPECT_EQ(parse_scene(scene_with_image({{"channels", {"A", "B", "G", "R"}}})).image.channels, unsigned(kChColor));
}

}  // namespace
}  // namespace tpps
