#include "renderer/render_api.h"

#include <chrono>

#include "renderer/cpu_methods.h"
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
  const unsigned outputs = scene.image.format == ImageFormat::Png ? unsigned(kOutColor) : unsigned(kOutAll & ~kOutIntervals);
  const Method method = resolve_method(scene.method, scene.solids);
  Frame frame;
  if (method_info(method).shader_file.empty()) {  // a CPU method
    const auto cpu_start = Clock::now();
    frame = exact_render(scene, outputs, stop);
    out.stats.render_ms = ms_since(cpu_start);
    out.stats.renderer = "cpu";
    out.stats.backend = "cpu";
  } else {
    RenderPlan plan = plan_render(scene, outputs);
    out.plan_ms = ms_since(start);
    DrawResult drawn = device.draw(std::move(plan), stop);
    out.stats = drawn.stats;
    frame = std::move(drawn.frame);
  }
  out.method = method;
  const auto encode_start = Clock::now();
  ImageMetadata meta{{"renderer", out.stats.renderer}, {"backend", out.stats.backend}, {"method", to_string(method)}};
  out.bytes = encode_image(frame, scene.image.format, meta);
  out.content_type = scene.image.format == ImageFormat::Png ? "image/png" : "image/x-exr";
  out.encode_ms = ms_since(encode_start);
  out.total_ms = ms_since(start);
  return out;
}

std::vector<SegmentHit> intersect_hits(RenderDevice& device, const IntersectRequest& request,
                                       const gl::StopToken& stop, std::string* renderer) {
  const Method method = resolve_method(request.method, {request.solid});
  if (method_info(method).shader_file.empty()) {
    if (renderer) *renderer = "cpu";
    return exact_intersect(request.solid, request.segments);
  }
  DrawResult drawn = device.draw(plan_intersect(request), stop);
  if (renderer) *renderer = drawn.stats.renderer;
  std::vector<SegmentHit> hits;
  hits.reserve(request.segments.size());
  for (std::size_t i = 0; i < request.segments.size(); ++i) hits.push_back(hit_from_frame(drawn.frame, i));
  return hits;
}

nlohmann::json hit_json(const SegmentHit& h) {
  nlohmann::json r;
  r["hit"] = h.hit;
  nlohmann::json intervals = nlohmann::json::array();
  for (const auto& [a, b] : h.intervals) intervals.push_back({a, b});
  if (h.hit) {
    r["t_in"] = h.t_in;
    r["t_out"] = h.t_out;
    r["entry"] = {{"face", face_name(h.face_in)}, {"uvw", {h.uvw_in.x, h.uvw_in.y, h.uvw_in.z}}};
    r["exit"] = {{"face", face_name(h.face_out)}, {"uvw", {h.uvw_out.x, h.uvw_out.y, h.uvw_out.z}}};
  }
  r["intervals"] = std::move(intervals);
  r["iterations"] = h.iterations;
  return r;
}

nlohmann::json intersect_segments(RenderDevice& device, const IntersectRequest& request,
                                  const gl::StopToken& stop) {
  std::string renderer;
  std::vector<SegmentHit> hits = intersect_hits(device, request, stop, &renderer);
  nlohmann::json results = nlohmann::json::array();
  for (const SegmentHit& h : hits) results.push_back(hit_json(h));
  return {{"method", to_string(resolve_method(request.method, {request.solid}))},
          {"renderer", renderer},
          {"results", std::move(results)}};
}

nlohmann::json stats_json(const RenderOutput& o) {
  return {{"method", to_string(o.method)},     {"compile_ms", o.stats.compile_ms}, {"render_ms", o.stats.render_ms},
          {"gpu_ms", o.stats.gpu_ms},         {"readback_ms", o.stats.readback_ms},
          {"shaded_pixels", o.stats.shaded_pixels},
          {"encode_ms", o.encode_ms},         {"plan_ms", o.plan_ms},
          {"total_ms", o.total_ms},           {"cache_hit", o.stats.cache_hit},
          {"program_source", o.stats.program_source}, {"validate_ms", o.stats.validate_ms},
          {"renderer", o.stats.renderer},     {"backend", o.stats.backend},
          {"context_ms", o.stats.context.total_ms},
          {"context", {{"display_ms", o.stats.context.display_ms}, {"initialize_ms", o.stats.context.initialize_ms},
                       {"create_ms", o.stats.context.create_ms}, {"make_current_ms", o.stats.context.make_current_ms},
                       {"driver_ms", o.stats.context.driver_ms}}}};
}

}  // namespace tpps
