#include "renderer/peer/peer_mesh.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/core/error.h"
#include "renderer/oracle/polytope.h"
#include "renderer/reference/reference_detail.h"

namespace tpps::peer {

namespace {

void set_bounds(PeerMesh& m) {
  m.lo = glm::dvec3(INFINITY), m.hi = glm::dvec3(-INFINITY);
  for (const glm::dvec3& v : m.vertices) m.lo = glm::min(m.lo, v), m.hi = glm::max(m.hi, v);
  m.diameter = glm::length(m.hi - m.lo);
}

// Diameter of M sampled on a 17³ grid: only to size the tessellation tolerance.
double sampled_diameter(const Solid& solid) {
  const reference::detail::SolidEval ev(solid);
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (int i = 0; i <= 16; ++i)
    for (int j = 0; j <= 16; ++j)
      for (int k = 0; k <= 16; ++k) {
        const glm::dvec3 m = ev.point({i / 16.0, j / 16.0, k / 16.0});
        lo = glm::min(lo, m), hi = glm::max(hi, m);
      }
  return glm::length(hi - lo);
}

}  // namespace

PeerMesh peer_mesh(const Solid& solid, double relative_tolerance) {
  PeerMesh m;
  bool faceted = true;
  Polytope poly;
  try {
    poly = solid_polytope(solid, "solid");
  } catch (const UserError&) {
    faceted = false;
  }
  if (faceted) {
    m.exact = true;
    m.vertices = poly.vertices;
    for (const PolytopeFacet& f : poly.facets)
      for (std::size_t k = 1; k + 1 < f.vertices.size(); ++k)
        m.triangles.push_back({std::uint32_t(f.vertices[0]), std::uint32_t(f.vertices[k]),
                               std::uint32_t(f.vertices[k + 1])});
    set_bounds(m);
    return m;
  }
  double tol = relative_tolerance * sampled_diameter(solid);
  for (;;) {
    try {
      MeshParameters params;
      Mesh mesh = mesh_solid(solid, tol, &params);
      m.vertices = std::move(mesh.vertices);
      m.triangles = std::move(mesh.triangles);
      m.parameters = std::move(params);
      m.chord_tolerance = tol;
      break;
    } catch (const UserError&) {  // too many triangles
      tol *= 2.0;
    }
  }
  set_bounds(m);
  return m;
}

}  // namespace tpps::peer
