#include "renderer/oracle/exact_solid.h"

#include <glm/geometric.hpp>

namespace tpps::oracle {

ExactSolid::ExactSolid(const Solid& solid, const std::string& path)
    : clipper_(build_exact_polytope(solid, path)), inverse_(solid) {}

SegmentHit ExactSolid::to_hit(const ExactClip& c, const glm::dvec3& p, const glm::dvec3& q, bool want_uvw) const {
  SegmentHit h;
  if (!c.hit) return h;
  const Polytope& shape = clipper_.polytope().shape;
  h.hit = true;
  h.solid = 0;
  h.t_in = nearest_double(c.t_in);
  h.t_out = nearest_double(c.t_out);
  h.intervals = {{h.t_in, h.t_out}};
  h.face_in = c.facet_in < 0 ? -1 : shape.facets[c.facet_in].face;
  h.face_out = c.facet_out < 0 ? -1 : shape.facets[c.facet_out].face;
  h.normal = c.facet_in < 0 ? -glm::normalize(q - p) : shape.facets[c.facet_in].normal;
  if (want_uvw) {
    h.uvw_in = inverse_.invert(p + h.t_in * (q - p), h.face_in);
    h.uvw_out = inverse_.invert(p + h.t_out * (q - p), h.face_out);
  }
  return h;
}

}  // namespace tpps::oracle
