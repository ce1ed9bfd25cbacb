#include "renderer/accuracy/trace.h"

#include "renderer/camera.h"
#include "renderer/render_api.h"
#include "renderer/render_plan.h"

namespace tpps {

Segment float_rounded(const Segment& s) {
  auto f = [](const glm::dvec3& v) {
    return glm::dvec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
  };
  return {f(s.p), f(s.q)};
}

std::vector<SegmentHit> trace_segments(RenderDevice& device, const std::vector<Solid>& solids,
                                       const std::vector<Segment>& segments, Method method,
                                       const MethodOptions& options) {
  std::vector<SegmentHit> best(segments.size());
  if (segments.empty()) return best;
  for (std::size_t s = 0; s < solids.size(); ++s) {
    IntersectRequest request{solids[s], segments, method, options};
    std::vector<SegmentHit> hits = intersect_hits(device, request);
    for (std::size_t i = 0; i < hits.size(); ++i) {
      const int iterations = best[i].iterations + hits[i].iterations;
      if (hits[i].hit && (!best[i].hit || hits[i].t_in < best[i].t_in)) {
        best[i] = std::move(hits[i]);
        best[i].solid = static_cast<int>(s);
      }
      best[i].iterations = iterations;
    }
  }
  return best;
}

PixelTrace trace_pixels(RenderDevice& device, const Scene& scene, Method method) {
  PixelTrace out;
  const ResolvedCamera cam = resolve_camera(scene);
  out.segments.reserve(static_cast<std::size_t>(cam.width) * cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) out.segments.push_back(float_rounded(pixel_segment(cam, x, y)));
  method = resolve_method(method, scene.solids);
  if (!method_info(method).rasterized) {
    out.hits = trace_segments(device, scene.solids, out.segments, method, scene.method_options);
    return out;
  }
  Scene one = scene;
  one.method = method;
  const Frame frame = device.draw(plan_render(one, kOutDepth | kOutNormal | kOutEntry | kOutExit)).frame;
  out.hits.reserve(out.segments.size());
  for (std::size_t i = 0; i < out.segments.size(); ++i) out.hits.push_back(hit_from_frame(frame, i));
  return out;
}

}  // namespace tpps
