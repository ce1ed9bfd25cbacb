#include "cli/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "cli/file_io.h"
#include "renderer/core/error.h"
#include "renderer/scene/scene_json.h"

namespace tpps::cli {

namespace {
std::string size_claim(const OIIO::ImageSpec& spec) {
  return std::to_string(spec.width) + "x" + std::to_string(spec.height) +
         (spec.depth > 1 ? "x" + std::to_string(spec.depth) : std::string()) + " pixels x " +
         std::to_string(spec.nchannels) + " channels";
}

// Reads the first subimage of an opened image as float, after checking what its header
// claims against kMaxImageValues (a hostile header must not decide the allocation).
Image read_opened(std::unique_ptr<OIIO::ImageInput> in, const std::string& what) {
  if (!in) throw UserError("", "cannot read image '" + what + "': " + OIIO::geterror(), "bad_input");
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.deep) throw UserError("", "cannot read image '" + what + "': deep images are not supported", "bad_input");
  if (spec.width <= 0 || spec.height <= 0 || spec.depth <= 0 || spec.nchannels <= 0)
    throw UserError("", "cannot read image '" + what + "': its header claims " + size_claim(spec), "bad_input");
  const std::uint64_t values = std::uint64_t(spec.width) * std::uint64_t(spec.height) * std::uint64_t(spec.depth) *
                               std::uint64_t(spec.nchannels);
  if (values > kMaxImageValues)
    throw UserError("", "cannot read image '" + what + "': its header claims " + size_claim(spec) + " (" +
                            std::to_string(values) + " values), more than the limit of " +
                            std::to_string(kMaxImageValues) + " values",
                    "bad_input");
  if (spec.depth != 1)
    throw UserError("", "cannot read image '" + what + "': volume images are not supported", "bad_input");
  Image img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels.assign(spec.channelnames.begin(), spec.channelnames.end());
  img.pixels.resize(static_cast<std::size_t>(values));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
    throw UserError("", "cannot decode image '" + what + "': " + in->geterror(), "bad_input");
  return img;
}

OIIO::ImageSpec read_config() {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // compare the file's values, not premultiplied ones
  return config;
}

// Error between two channel values (see CompareResult).
double value_error(float a, float b, bool& nonfinite) {
  nonfinite = false;
  if (a == b) return 0.0;
  if (std::isnan(a) && std::isnan(b)) return 0.0;
  if (!std::isfinite(a) || !std::isfinite(b)) {
    nonfinite = true;
    return std::numeric_limits<double>::infinity();
  }
  return std::fabs(static_cast<double>(a) - static_cast<double>(b));
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

Image read_image(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status))
    throw UserError("", "cannot read image '" + path + "': no such file", "bad_input");
  if (!std::filesystem::is_regular_file(status))  // a FIFO or /dev/zero would never end
    throw UserError("", "cannot read image '" + path + "': not a regular file", "bad_input");
  const OIIO::ImageSpec config = read_config();
  return read_opened(OIIO::ImageInput::open(path, &config), path);
}

Image decode_image(const std::vector<unsigned char>& bytes, const std::string& name) {
  OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
  const OIIO::ImageSpec config = read_config();
  return read_opened(OIIO::ImageInput::create(name, /*do_open=*/true, &config, &reader), name);
}

CompareResult compare_images(const Image& a, const Image& b, const Thresholds& t) {
  if (a.width != b.width || a.height != b.height)
    throw UserError("", "image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
                            std::to_string(b.width) + "x" + std::to_string(b.height), "bad_input");
  if (a.channels != b.channels)
    throw UserError("", "channels differ: " + join(a.channels) + " vs " + join(b.channels), "bad_input");
  CompareResult r;
  r.width = a.width;
  r.height = a.height;
  const std::size_t nc = a.channels.size(), npix = static_cast<std::size_t>(a.width) * a.height;
  r.channels.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) r.channels[c].name = a.channels[c];
  r.pixel_error.assign(npix, 0.0f);
  std::vector<double> sum(nc, 0.0), sum_sq(nc, 0.0);
  double total = 0, total_sq = 0;
  std::size_t finite_values = 0;
  bool have_max = false;
  for (std::size_t p = 0; p < npix; ++p) {
    double pixel_max = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      bool nonfinite = false;
      const double e = value_error(a.pixels[p * nc + c], b.pixels[p * nc + c], nonfinite);
      ChannelStats& cs = r.channels[c];
      if (nonfinite) {
        ++cs.nonfinite_mismatches;
        ++r.nonfinite_mismatches;
      } else {
        sum[c] += e;
        sum_sq[c] += e * e;
        total += e;
        total_sq += e * e;
        ++finite_values;
      }
      cs.max_error = std::max(cs.max_error, e);
      if (!have_max || e > r.max_error) {
        have_max = true;
        r.max_error = e;
        r.max_x = static_cast<int>(p % static_cast<std::size_t>(a.width));
        r.max_y = static_cast<int>(p / static_cast<std::size_t>(a.width));
        r.max_channel = a.channels[c];
      }
      pixel_max = std::max(pixel_max, e);
    }
    r.pixel_error[p] = static_cast<float>(pixel_max);
    if (pixel_max > t.fail) ++r.failing_pixels;
    if (pixel_max > t.hardfail) r.hardfail = true;
  }
  for (std::size_t c = 0; c < nc; ++c) {
    const double n = static_cast<double>(npix - r.channels[c].nonfinite_mismatches);
    r.channels[c].mean_error = n > 0 ? sum[c] / n : 0.0;
    r.channels[c].rms_error = n > 0 ? std::sqrt(sum_sq[c] / n) : 0.0;
  }
  r.mean_error = finite_values ? total / static_cast<double>(finite_values) : 0.0;
  r.rms_error = finite_values ? std::sqrt(total_sq / static_cast<double>(finite_values)) : 0.0;
  r.psnr = r.rms_error > 0 ? 20.0 * std::log10(1.0 / r.rms_error) : std::numeric_limits<double>::infinity();
  r.failing_percent = npix ? 100.0 * static_cast<double>(r.failing_pixels) / static_cast<double>(npix) : 0.0;
  r.pass = !r.hardfail && r.failing_percent <= t.failpercent;
  return r;
}

void write_diff_image(const CompareResult& r, const Thresholds& t, const std::string& path) {
  // EXR keeps the float errors; any other format gets 8 bits.
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  OIIO::ImageSpec spec(r.width, r.height, 4, ext == ".exr" ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  std::vector<float> px(static_cast<std::size_t>(r.width) * r.height * 4);
  for (std::size_t p = 0; p < r.pixel_error.size(); ++p) {
    const float e = r.pixel_error[p];
    float* o = &px[p * 4];
    if (e > t.fail) {
      o[0] = 1.0f, o[1] = 0.0f, o[2] = 0.0f;
    } else {
      const float g = std::min(1.0f, 10.0f * e);
      o[0] = o[1] = o[2] = g;
    }
    o[3] = 1.0f;
  }
  // Encoded in memory, then written like every other output (atomically, no symlink followed).
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  const std::string fake_name = "diff" + ext;
  auto out = OIIO::ImageOutput::create(fake_name, &proxy);
  if (!out) throw UserError("", "cannot write diff image '" + path + "': unknown image format", "bad_output");
  if (!out->open(fake_name, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, px.data()) || !out->close())
    throw UserError("", "cannot write diff image '" + path + "': " + out->geterror(), "bad_output");
  write_file_atomic(path, bytes);
}

nlohmann::json compare_json(const CompareResult& r, const Thresholds& t) {
  nlohmann::json channels = nlohmann::json::object();
  for (const ChannelStats& c : r.channels)
    channels[c.name] = {{"mean_error", c.mean_error},
                        {"rms_error", c.rms_error},
                        {"max_error", finite_or_null(c.max_error)},
                        {"nonfinite_mismatches", c.nonfinite_mismatches}};
  return {{"pass", r.pass},
          {"width", r.width},
          {"height", r.height},
          {"mean_error", r.mean_error},
          {"rms_error", r.rms_error},
          {"psnr", finite_or_null(r.psnr)},
          {"max_error", finite_or_null(r.max_error)},
          {"max_error_at", {{"x", r.max_x}, {"y", r.max_y}, {"channel", r.max_channel}}},
          {"failing_pixels", r.failing_pixels},
          {"failing_percent", r.failing_percent},
          {"nonfinite_mismatches", r.nonfinite_mismatches},
          {"hardfail", r.hardfail},
          {"thresholds", {{"fail", t.fail}, {"failpercent", t.failpercent}, {"hardfail", finite_or_null(t.hardfail)}}},
          {"channels", std::move(channels)}};
}

std::string compare_text(const CompareResult& r, const Thresholds& t) {
  char buf[512];
  std::string s;
  std::snprintf(buf, sizeof buf, "  %dx%d, %zu channels\n", r.width, r.height, r.channels.size());
  s += buf;
  std::snprintf(buf, sizeof buf, "  mean error %.6g, RMS error %.6g, PSNR %.2f dB\n", r.mean_error, r.rms_error, r.psnr);
  s += buf;
  std::snprintf(buf, sizeof buf, "  max error %.6g at (%d, %d) channel %s\n", r.max_error, r.max_x, r.max_y,
                r.max_channel.c_str());
  s += buf;
  for (const ChannelStats& c : r.channels) {
    std::snprintf(buf, sizeof buf, "    %-10s mean %.6g  RMS %.6g  max %.6g%s\n", c.name.c_str(), c.mean_error,
                  c.rms_error, c.max_error,
                  c.nonfinite_mismatches ? ("  (" + std::to_string(c.nonfinite_mismatches) + " inf/nan mismatches)").c_str()
                                         : "");
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "  %zu failing pixels (%.4g%%) over %.6g; limits: %.4g%%, hardfail %.6g\n",
                r.failing_pixels, r.failing_percent, t.fail, t.failpercent, t.hardfail);
  s += buf;
  s += r.pass ? "PASS" : (r.hardfail ? "FAIL (hardfail)" : "FAIL");
  return s;
}

Thresholds golden_default_thresholds() {
  Thresholds t;
  t.fail = 0.02;
  t.failpercent = 0.5;
  return t;
}

Thresholds take_golden_thresholds(nlohmann::json& scene) {
  Thresholds t = golden_default_thresholds();
  if (!scene.is_object() || !scene.contains("golden")) return t;
  const GoldenThresholds g = parse_golden_thresholds(scene["golden"], "golden");
  scene.erase("golden");
  t.fail = g.fail.value_or(t.fail);
  t.failpercent = g.failpercent.value_or(t.failpercent);
  t.hardfail = g.hardfail.value_or(t.hardfail);
  return t;
}

}  // namespace tpps::cli
