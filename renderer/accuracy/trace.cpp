#include "renderer/accuracy/trace.h"

#include "renderer/geometry/camera.h"
#include "renderer/api/render_api.h"
#include "renderer/api/frame_producer.h"
#include "renderer/plan/render_plan.h"
#include "renderer/resolve/resolved_scene.h"

namespace tpps {

namespace {
// One coordinate through float32. `volatile` keeps the round trip: GCC 12.2 at -O2 (its SLP
// vectorizer) turned glm::dvec3(float(v.x), float(v.y), float(v.z)) into a copy of some of
// the coordinates, so "float-rounded" segments kept Q.y and Q.z in double
// (tests/peer/peer_self_test.cpp FloatRounding checks every coordinate).
double through_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}
}  // namespace

glm::dvec3 float_rounded(const glm::dvec3& v) {
  return {through_float(v.x), through_float(v.y), through_float(v.z)};
}

Segment float_rounded(const Segment& s) { return {float_rounded(s.p), float_rounded(s.q)}; }

std::vector<SegmentHit> trace_segments(RenderDevice& device, const std::vector<Solid>& solids,
                                       const std::vector<Segment>& segments, Method method,
                                       const MethodOptions& options) {
  return trace_segments(device, solids, segments, std::vector<Method>(solids.size(), method), options);
}

std::vector<SegmentHit> trace_segments(RenderDevice& device, const std::vector<Solid>& solids,
                                       const std::vector<Segment>& segments, const std::vector<Method>& methods,
                                       const MethodOptions& options) {
  std::vector<SegmentHit> best(segments.size());
  if (segments.empty()) return best;
  for (std::size_t s = 0; s < solids.size(); ++s) {
    IntersectRequest request{solids[s], segments, methods.at(s), options};
    std::vector<SegmentHit> hits = intersect_hits(device, resolve_intersect(std::move(request)));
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
  Scene with_method = scene;
  with_method.method = method;
  ResolvedScene resolved = resolve_scene(std::move(with_method));
  const ResolvedCamera& cam = resolved.camera;
  method = resolved.method;
  const bool rasterized = method_info(method).rasterized;
  out.rasterized = rasterized;
  constexpr unsigned kOutputs = kOutDepth | kOutNormal | kOutEntry | kOutExit;
  // Segment mode receives world rays rounded to float; a rasterized method computes its rays
  // itself, in float in the program's coordinates: rounded there, they are the rays it traces
  // (far from the origin the two roundings differ by more than the depth tolerance).
  glm::dvec3 origin(0.0);
  double scale = 1.0;
  if (rasterized) {
    const RenderPlan plan = plan_render(resolved, kOutputs);
    origin = plan.frame_origin, scale = plan.frame_scale;
  }
  out.segments.reserve(static_cast<std::size_t>(cam.width) * cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Segment s = pixel_segment(cam, x, y);
      if (!rasterized) {
        out.segments.push_back(float_rounded(s));
        continue;
      }
      const Segment local = float_rounded(Segment{(s.p - origin) / scale, (s.q - origin) / scale});
      out.segments.push_back({origin + scale * local.p, origin + scale * local.q});
    }
  if (!rasterized) {
    // Each solid with the method that traces it in a render (auto: per solid).
    out.hits = trace_segments(device, scene.solids, out.segments, resolved.solid_methods, scene.method_options);
    return out;
  }
  const Frame frame = render_frame(device, std::move(resolved), kOutputs).frame;
  out.hits.reserve(out.segments.size());
  for (std::size_t i = 0; i < out.segments.size(); ++i) out.hits.push_back(hit_from_frame(frame, i));
  return out;
}

}  // namespace tpps
