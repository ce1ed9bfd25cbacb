#include "renderer/accuracy/trace.h"

#include "renderer/render_api.h"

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

}  // namespace tpps
