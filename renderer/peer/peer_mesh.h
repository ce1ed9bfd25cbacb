#pragma once
// The triangles the Embree peer casts rays against, in double: for a convex faceted solid
// the exact hull (renderer/oracle solid_polytope, facets fanned), for any other solid a
// dense tessellation of the six parameter faces (renderer/mesh_export mesh_solid) that
// remembers each triangle's face and corner parameters, so a crossing can be polished onto
// the true face in double.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/mesh/mesh_export.h"
#include "renderer/scene/scene.h"

namespace tpps::peer {

struct PeerMesh {
  std::vector<glm::dvec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // outward (counter-clockwise seen from outside)
  bool exact = false;           // true: hull triangles (the solid's facets, vertices rounded to double)
  double chord_tolerance = 0.0; // tessellation: max distance of a triangle from the face (0 when exact)
  MeshParameters parameters;    // tessellation: face and corner (u,v,w) of each triangle
  glm::dvec3 lo{0.0}, hi{0.0};  // bounding box of the vertices
  double diameter = 0.0;        // |hi - lo|
};

/// Builds the peer's triangles for `solid`. Curved or non-convex solids are tessellated
/// with chord tolerance `relative_tolerance` · diameter (coarsened by 2 until under
/// kMaxMeshTriangles).
PeerMesh peer_mesh(const Solid& solid, double relative_tolerance = 1e-5);

}  // namespace tpps::peer
