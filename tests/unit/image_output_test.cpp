// What an image answer reads back and encodes: the 8-bit PNG target gives the bytes the float
// path gave, EXR channel subsets hold exactly their channels with the full EXR's values, and
// every compression decodes to the same pixels.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>

#include "renderer/image/frame_pool.h"
#include "renderer/image/image_encode.h"
#include "renderer/api/render_api.h"
#include "renderer/plan/render_plan.h"
#include "renderer/scene/scene_json.h"
#include "tests/unit/test_device.h"

namespace tpps {
namespace {

using nlohmann::json;
using testing::device;

json tetrahedron(int w, int h, const std::string& method) {
  return {{"solids", {{{"preset", "tetrahedron"},
                       {"points", {{"A", {0, 0, 0}}, {"B", {3, 5, 0}}, {"C", {8, 3, 0}}, {"D", {4, 2, 7}}}}}}},
          {"camera", {{"orbit", {{"theta", 2.0}, {"phi", 1.2}, {"radius", 13}}}}},
          {"image", {{"width", w}, {"height", h}, {"background", {0.08, 0.09, 0.11, 1}}}},
          {"method", method}};
}

// Channel name -> its values, decoded from EXR bytes.
std::map<std::string, std::vector<float>> decode_exr(const std::vector<unsigned char>& bytes, OIIO::ImageSpec* out_spec = nullptr) {
  OIIO::Filesystem::IOMemReader reader(const_cast<unsigned char*>(bytes.data()), bytes.size());
  auto in = OIIO::ImageInput::open("x.exr", nullptr, &reader);
  EXPECT_TRUE(in) << OIIO::geterror();
  std::map<std::string, std::vector<float>> channels;
  if (!in) return channels;
  const OIIO::ImageSpec& spec = in->spec();
  if (out_spec) *out_spec = spec;
  std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
  const std::size_t n = static_cast<std::size_t>(spec.width) * spec.height;
  for (int c = 0; c < spec.nchannels; ++c) {
    std::vector<float>& v = channels[spec.channelnames[c]];
    for (std::size_t i = 0; i < n; ++i) v.push_back(pixels[i * spec.nchannels + c]);
  }
  return channels;
}

std::vector<unsigned char> decode_png(const std::vector<unsigned char>& bytes) {
  OIIO::Filesystem::IOMemReader reader(const_cast<unsigned char*>(bytes.data()), bytes.size());
  auto in = OIIO::ImageInput::open("x.png", nullptr, &reader);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  std::vector<unsigned char> pixels(static_cast<std::size_t>(in->spec().width) * in->spec().height * 4);
  EXPECT_EQ(in->spec().nchannels, 4);
  EXPECT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, pixels.data()));
  return pixels;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The 8-bit target holds exactly what encode_png made of the float target (before this
// target existed), for ray methods, anti-aliasing, several solids and the rasterized baseline.
TEST(ImageOutput, EightBitColourIsTheFloatPathsBytes) {
  std::vector<json> scenes = {tetrahedron(97, 61, "planes"), tetrahedron(64, 48, "newton"),
                              tetrahedron(64, 48, "tessellate"), tetrahedron(40, 30, "newton-fd")};
  json aa = tetrahedron(48, 40, "planes");
  aa["image"]["samples"] = 4;
  aa["image"]["background"] = {0.3, 0.2, 0.7, 0.35};  // a translucent background: alpha blends
  scenes.push_back(aa);
  json transparent = tetrahedron(50, 50, "march");
  transparent["image"].erase("background");
  scenes.push_back(transparent);
  for (const json& request : scenes) {
    const Scene scene = parse_scene(request);
    const Frame f = device().draw(plan_render(resolve_scene(scene), kOutColor)).frame;
    const Frame b = device().draw(plan_render(resolve_scene(scene), kOutColor8)).frame;
    ASSERT_EQ(b.color8.size(), f.color.size()) << request.dump();
    EXPECT_TRUE(b.color.empty());
    int differ = 0;
    for (std::size_t i = 0; i < f.color.size(); ++i) {
      const float c = std::isfinite(f.color[i]) ? std::clamp(f.color[i], 0.0f, 1.0f) : 0.0f;
      differ += b.color8[i] != static_cast<unsigned char>(std::lround(c * 255.0f));
    }
    EXPECT_EQ(differ, 0) << request["method"] << " " << request["image"].dump();
    // And the PNG of each decodes to the same pixels, at either compression.
    for (PngCompression c : {PngCompression::Fast, PngCompression::Small})
      EXPECT_EQ(decode_png(encode_png(b, {}, c)), decode_png(encode_png(f, {}, c)));
  }
}

TEST(ImageOutput, PngOfRenderSceneMatchesTheGolden) {
  // render_scene's PNG (8-bit target, fast deflate) decodes to the float path's pixels.
  const Scene scene = parse_scene(tetrahedron(120, 90, "auto"));
  const RenderOutput out = render_scene(device(), scene);
  EXPECT_EQ(out.stats.readback_ms >= 0, true);
  const Frame f = device().draw(plan_render(resolve_scene(scene), kOutColor)).frame;
  EXPECT_EQ(decode_png(out.bytes), decode_png(encode_png(f, {}, PngCompression::Small)));
}

TEST(ImageOutput, ChannelSubsetsHoldExactlyThoseChannelsWithTheFullValues) {
  json request = tetrahedron(53, 41, "newton");
  request["image"]["format"] = "exr";
  const auto full = decode_exr(render_scene(device(), parse_scene(request)).bytes);
  ASSERT_EQ(full.size(), exr_channel_names().size());
  const std::vector<std::vector<std::string>> subsets = {
      {"Z"}, {"R", "G", "B", "A"}, {"A", "Z"}, {"N"}, {"iterations"}, {"face", "iterations"}, {"u", "v", "w"},
      {"w", "R"}, {"face"}, {"Z", "N", "u"}};
  for (const auto& subset : subsets) {
    request["image"]["channels"] = subset;
    const Scene scene = parse_scene(request);
    OIIO::ImageSpec spec;
    const auto part = decode_exr(render_scene(device(), scene).bytes, &spec);
    std::vector<std::string> got, want = exr_channel_names(scene.image.channels);
    for (const auto& [name, values] : part) got.push_back(name);
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want) << json(subset).dump();
    for (const auto& [name, values] : part) {
      const std::vector<float>& reference = full.at(name);
      ASSERT_EQ(values.size(), reference.size());
      int differ = 0;
      for (std::size_t i = 0; i < values.size(); ++i) differ += !same_bits(values[i], reference[i]);
      EXPECT_EQ(differ, 0) << name << " in " << json(subset).dump();
    }
    if (part.count("Z")) {
      EXPECT_EQ(spec.channelnames.at(spec.z_channel), "Z");
    }
    if (part.count("A")) {
      EXPECT_EQ(spec.channelnames.at(spec.alpha_channel), "A");
    }
  }
}

TEST(ImageOutput, ExrChannelsHaveTheDocumentedTypesAndValues) {
  json request = tetrahedron(64, 48, "planes");
  request["image"]["format"] = "exr";
  const Scene scene = parse_scene(request);
  OIIO::ImageSpec spec;
  const auto exr = decode_exr(render_scene(device(), scene).bytes, &spec);
  for (int c = 0; c < spec.nchannels; ++c) {
    const std::string name = spec.channelnames[c];
    const bool colour = name == "R" || name == "G" || name == "B" || name == "A";
    EXPECT_EQ(spec.channelformat(c), colour ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT) << name;
  }
  // The float targets of the same scene: Z, N, u v w exact; colour the half of the float.
  const Frame f = device().draw(plan_render(resolve_scene(scene), kOutColor | kOutDepth | kOutNormal | kOutEntry)).frame;
  const char* rgba[4] = {"R", "G", "B", "A"};
  int colour_differ = 0, data_differ = 0;
  std::string first;
  for (std::size_t i = 0; i < f.depth.size() / 4; ++i) {
    for (int c = 0; c < 4; ++c) {
      const bool d = !same_bits(exr.at(rgba[c])[i], float(half(f.color[4 * i + c])));
      if (d && first.empty())
        first = std::to_string(f.color[4 * i + c]) + " -> " + std::to_string(exr.at(rgba[c])[i]) + " (Imath " +
                std::to_string(float(half(f.color[4 * i + c]))) + ")";
      colour_differ += d;
    }
    data_differ += !same_bits(exr.at("Z")[i], f.depth[4 * i]);
    data_differ += !same_bits(exr.at("N.X")[i], f.normal[4 * i]) + !same_bits(exr.at("iterations")[i], f.normal[4 * i + 3]);
    data_differ += !same_bits(exr.at("u")[i], f.entry[4 * i]) + !same_bits(exr.at("face")[i], f.entry[4 * i + 3]);
  }
  EXPECT_EQ(colour_differ, 0) << first;
  EXPECT_EQ(data_differ, 0);
}

// The float targets (CPU methods, accuracy tools) and the narrow ones an EXR request reads
// back (half colour, Z alone) encode to the same values, channel by channel: the encoder's
// float-to-half conversion (Imath) is the one the half target rounds with.
TEST(ImageOutput, FloatAndNarrowTargetsEncodeToTheSameExr) {
  json request = tetrahedron(64, 48, "planes");
  request["image"]["format"] = "exr";
  const Scene scene = parse_scene(request);
  const auto narrow = decode_exr(render_scene(device(), scene).bytes);
  const Frame f = device().draw(plan_render(resolve_scene(scene), kOutColor | kOutDepth | kOutNormal | kOutEntry)).frame;
  ASSERT_TRUE(f.color16.empty() && f.z.empty());
  const auto wide = decode_exr(encode_exr(f, {}));
  ASSERT_EQ(wide.size(), narrow.size());
  for (const auto& [name, values] : narrow) {
    ASSERT_EQ(wide.at(name).size(), values.size()) << name;
    for (std::size_t i = 0; i < values.size(); ++i)
      ASSERT_TRUE(same_bits(wide.at(name)[i], values[i])) << name << " " << i;
  }
}

// Read-back buffers come from the frame pool: a frame drawn into the buffers of a different,
// larger frame encodes to the very bytes it has in fresh memory (nothing of the old frame
// shows through), for PNG and for EXR (every target width: half colour, Z alone, floats).
TEST(ImageOutput, ReusedReadBackBuffersGiveTheBytesOfFreshOnes) {
  for (const char* format : {"exr", "png"}) {
    json small = tetrahedron(40, 30, "planes"), large = tetrahedron(64, 48, "planes");
    small["image"]["format"] = large["image"]["format"] = format;
    large["camera"]["orbit"]["theta"] = 0.7;
    large["image"]["background"] = {0.5, 0.2, 0.1, 1};
    frame_pool().clear();
    const std::vector<unsigned char> fresh = render_scene(device(), parse_scene(small)).bytes;
    EXPECT_EQ(frame_pool().reuses(), 0) << format;
    frame_pool().clear();
    const std::vector<unsigned char> other = render_scene(device(), parse_scene(large)).bytes;
    EXPECT_GT(frame_pool().kept_bytes(), 0u) << format;
    const std::vector<unsigned char> reused = render_scene(device(), parse_scene(small)).bytes;
    EXPECT_GT(frame_pool().reuses(), 0) << format;
    EXPECT_TRUE(other != fresh) << format;
    EXPECT_TRUE(reused == fresh) << format << ": the reused buffers show through";
  }
}

TEST(ImageOutput, EveryExrCompressionDecodesToTheSameValues) {
  json request = tetrahedron(40, 32, "planes");
  request["image"]["format"] = "exr";
  std::map<std::string, std::vector<float>> first;
  for (const char* c : {"zips", "none", "rle", "zip", "piz"}) {
    request["image"]["exr_compression"] = c;
    OIIO::ImageSpec spec;
    const auto exr = decode_exr(render_scene(device(), parse_scene(request)).bytes, &spec);
    EXPECT_EQ(spec.get_string_attribute("compression"), c);
    if (first.empty()) first = exr;
    for (const auto& [name, values] : exr)
      for (std::size_t i = 0; i < values.size(); ++i)
        ASSERT_TRUE(same_bits(values[i], first.at(name)[i])) << c << " " << name << " " << i;
  }
}

TEST(ImageOutput, CpuMethodEncodesEveryFormat) {
  json request = tetrahedron(24, 18, "exact");
  EXPECT_FALSE(decode_png(render_scene(device(), parse_scene(request)).bytes).empty());
  request["image"]["format"] = "exr";
  request["image"]["channels"] = {"Z", "R"};
  const auto exr = decode_exr(render_scene(device(), parse_scene(request)).bytes);
  EXPECT_EQ(exr.size(), 2u);
}

TEST(ImageOutput, StagesSplitAcrossThreads) {
  // prepare on one thread, draw on the device, encode on another: the bytes render_scene gives.
  const Scene scene = parse_scene(tetrahedron(64, 48, "auto"));
  PreparedFrame prepared = prepare_render(scene);
  ASSERT_TRUE(prepared.plan);
  EXPECT_EQ(prepared.plan->outputs, unsigned(kOutColor8));
  RenderedFrame drawn = draw_frame(device(), std::move(prepared));
  EXPECT_EQ(drawn.frame.color8.size(), 64u * 48 * 4);
  const RenderOutput out = encode_rendered(std::move(drawn), scene.image);
  EXPECT_EQ(decode_png(out.bytes), decode_png(render_scene(device(), scene).bytes));
  std::atomic<bool> cancel{true};
  EXPECT_THROW(prepare_render(scene, {&cancel, std::nullopt}), gl::DrawCancelled);
}

}  // namespace
}  // namespace tpps
