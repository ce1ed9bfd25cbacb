#include "renderer/render_api.h"

#include <chrono>

#include "renderer/image_encode.h"
#include "renderer/render_plan.h"

namespace tpps {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
}  // namespace

std::string face_name(int face) {
  static const char* names[6] = {"u=0", "u=1", "v=0", "v=1", "w=0", "w=1"};
  return face >= 0 && face < 6 ? names[face] : "none";
}

RenderOutput render_scene(RenderDevice& device, const Scene& scene, const gl::StopToken& stop) {
  const auto start = Clock::now();
  RenderOutput out;
  const unsigned outputs = scene.image.format == ImageFormat::Png ? unsigned(kOutColor) : unsigned(kOutAll);
  RenderPlan plan = plan_render(scene, outputs);
  out.plan_ms = ms_since(start);
  DrawResult drawn = device.draw(std::move(plan), stop);
  out.stats = drawn.stats;
  const auto encode_start = Clock::now();
  ImageMetadata meta{{"renderer", drawn.stats.renderer},
                     {"backend", drawn.stats.backend},
                     {"method", to_string(scene.method)}};
  out.bytes = encode_image(drawn.frame, scene.image.format, meta);
  out.content_type = scene.image.format == ImageFormat::Png ? "image/png" : "image/x-exr";
  out.encode_ms = ms_since(encode_start);
  out.total_ms = ms_since(start);
  return out;
}

nlohmann::json intersect_segments(RenderDevice& device, const IntersectRequest& request,
                                  const gl::StopToken& stop) {
  DrawResult drawn = device.draw(plan_intersect(request), stop);
  const Frame& f = drawn.frame;
  nlohmann::json results = nlohmann::json::array();
  for (std::size_t i = 0; i < request.segments.size(); ++i) {
    const float* depth = &f.depth[4 * i];
    const float* entry = &f.entry[4 * i];
    const float* exit = &f.exit[4 * i];
    nlohmann::json r;
    const int face_in = static_cast<int>(entry[3]);
    r["hit"] = face_in >= 0;
    if (face_in >= 0) {
      const double t_in = depth[1], t_out = depth[2];
      r["t_in"] = t_in;
      r["t_out"] = t_out;
      r["intervals"] = nlohmann::json::array({nlohmann::json::array({t_in, t_out})});
      r["entry"] = {{"face", face_name(face_in)},
                    {"uvw", {double(entry[0]), double(entry[1]), double(entry[2])}}};
      r["exit"] = {{"face", face_name(static_cast<int>(exit[3]))},
                   {"uvw", {double(exit[0]), double(exit[1]), double(exit[2])}}};
    } else {
      r["intervals"] = nlohmann::json::array();
    }
    r["iterations"] = static_cast<int>(f.normal[4 * i + 3]);
    results.push_back(std::move(r));
  }
  return {{"method", to_string(request.method)},
          {"renderer", drawn.stats.renderer},
          {"backend", drawn.stats.backend},
          {"results", std::move(results)}};
}

nlohmann::json stats_json(const RenderOutput& o) {
  return {{"compile_ms", o.stats.compile_ms}, {"render_ms", o.stats.render_ms},
          {"gpu_ms", o.stats.gpu_ms},         {"readback_ms", o.stats.readback_ms},
          {"encode_ms", o.encode_ms},         {"plan_ms", o.plan_ms},
          {"total_ms", o.total_ms},           {"cache_hit", o.stats.cache_hit},
          {"renderer", o.stats.renderer},     {"backend", o.stats.backend}};
}

}  // namespace tpps
