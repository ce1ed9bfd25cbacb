#pragma once
// One solid prepared for the oracle: its exact clipper and parameter inverse, and the
// conversion of an exact clip to the SegmentHit every method reports.
#include <string>

#include "renderer/oracle/exact_clip.h"
#include "renderer/oracle/parameter_inverse.h"
#include "renderer/geometry/segment_hit.h"

namespace tpps::oracle {

/// Built once per request and solid (throws UserError at `path` if exact does not apply);
  /// keeps a reference to `solid`, which must outlive it.
class ExactSolid {
 public:
  ExactSolid(const Solid& solid, const std::string& path);
  /// The exact clip of p→q.
  ExactClip clip(const glm::dvec3& p, const glm::dvec3& q) const { return clipper_.clip(p, q); }
  /// The clip as a SegmentHit: t rounded to nearest double, faces from the facets, uvw by
  /// inversion (only when want_uvw), normal = outward facet normal at entry (−direction
  /// when the segment starts inside). iterations = 0.
  SegmentHit to_hit(const ExactClip& clip, const glm::dvec3& p, const glm::dvec3& q, bool want_uvw) const;
  const Polytope& shape() const { return clipper_.polytope().shape; }

 private:
  SegmentClipper clipper_;
  ParameterInverse inverse_;
};

}  // namespace tpps::oracle
