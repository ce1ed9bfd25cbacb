// Method `exact` for intersect requests: every segment clipped exactly, on all cores.
#include "renderer/oracle/exact.h"
#include "renderer/oracle/exact_solid.h"
#include "renderer/oracle/parallel_chunks.h"

namespace tpps {

std::vector<SegmentHit> exact_intersect(const Solid& solid, const std::vector<Segment>& segments) {
  const oracle::ExactSolid exact(solid, "solid");
  std::vector<SegmentHit> hits(segments.size());
  oracle::parallel_chunks(segments.size(), 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Segment& s = segments[i];
      hits[i] = exact.to_hit(exact.clip(s.p, s.q), s.p, s.q, true);
    }
  });
  return hits;
}

}  // namespace tpps
