#include "renderer/api/render_api.h"

#include <algorithm>
#include <chrono>

#include "renderer/image/frame_pool.h"
#include "renderer/image/image_encode.h"
#include "renderer/plan/render_plan.h"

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

unsigned image_outputs(const ImageOptions& image) {
  if (image.format == ImageFormat::Png) return kOutColor8;
  const unsigned ch = image.channels;
  unsigned outputs = 0;
  if (ch & kChColor) outputs |= kOutColorHalf;
  if (ch & kChZ) outputs |= kOutZ;
  if (ch & (kChN | kChIterations)) outputs |= kOutNormal;
  if (ch & (kChFace | kChUvw)) outputs |= kOutEntry;
  return outputs;
}

PreparedFrame prepare_render(const Scene& scene, const gl::StopToken& stop) {
  const auto start = Clock::now();
  PreparedFrame p = prepare_frame(resolve_scene(scene, stop), image_outputs(scene.image), stop);
  p.plan_ms = ms_since(start);  // resolving is planning too
  return p;
}

RenderOutput encode_rendered(RenderedFrame&& drawn, const ImageOptions& image) {
  const auto start = Clock::now();
  RenderOutput out;
  out.method = drawn.method;
  out.solid_methods = std::move(drawn.solid_methods);
  out.plan_ms = drawn.plan_ms;
  out.stats = std::move(drawn.stats);
  ImageMetadata meta{{"renderer", out.stats.renderer}, {"backend", out.stats.backend}, {"method", to_string(out.method)}};
  out.bytes = encode_image(drawn.frame, image, meta);
  out.content_type = image.format == ImageFormat::Png ? "image/png" : "image/x-exr";
  frame_pool().give(std::move(drawn.frame));  // the next read-back reuses the buffers (no page faults)
  out.encode_ms = ms_since(start);
  return out;
}

RenderOutput render_prepared(RenderDevice& device, PreparedFrame prepared, const ImageOptions& image,
                             const gl::StopToken& stop) {
  const auto start = Clock::now();
  const double plan_ms = prepared.plan_ms;
  RenderOutput out = encode_rendered(draw_frame(device, std::move(prepared), stop), image);
  out.total_ms = plan_ms + ms_since(start);
  return out;
}

RenderOutput render_scene(RenderDevice& device, const Scene& scene, const gl::StopToken& stop) {
  return render_prepared(device, prepare_render(scene, stop), scene.image, stop);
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
  const ResolvedIntersect resolved = resolve_intersect(request, stop);
  std::vector<SegmentHit> hits = intersect_hits(device, resolved, stop, &renderer);
  nlohmann::json results = nlohmann::json::array();
  for (const SegmentHit& h : hits) results.push_back(hit_json(h));
  return {{"method", to_string(resolved.method)},
          {"renderer", renderer},
          {"results", std::move(results)}};
}

nlohmann::json stats_json(const RenderOutput& o) {
  const DrawStats& st = o.stats;
  const double parts = o.plan_ms + st.compile_ms + st.render_ms + st.readback_ms + o.encode_ms;
  nlohmann::json solid_methods = nlohmann::json::array();
  for (Method m : o.solid_methods) solid_methods.push_back(to_string(m));
  return {{"method", to_string(o.method)},     {"solid_methods", std::move(solid_methods)},     {"compile_ms", st.compile_ms}, {"render_ms", st.render_ms},
          {"gpu_ms", st.gpu_ms},              {"readback_ms", st.readback_ms},
          {"shaded_pixels", st.shaded_pixels},
          {"fragment_invocations", st.fragment_invocations},
          {"encode_ms", o.encode_ms},         {"plan_ms", o.plan_ms},
          {"other_ms", std::max(0.0, o.total_ms - parts)},
          {"total_ms", o.total_ms},           {"cache_hit", st.cache_hit},
          {"program_source", st.program_source}, {"validate_ms", st.validate_ms},
          {"renderer", st.renderer},          {"backend", st.backend},
          {"context_ms", st.context.total_ms},
          {"context", {{"display_ms", st.context.display_ms}, {"initialize_ms", st.context.initialize_ms},
                       {"create_ms", st.context.create_ms}, {"make_current_ms", st.context.make_current_ms},
                       {"driver_ms", st.context.driver_ms}}}};
}

}  // namespace tpps
