#pragma once
// The convex polytope of a convex faceted solid, in double precision: what the accuracy
// harness and the stability families need to know about the exact geometry (vertices,
// facets with their parameter face, edges). The exact twin lives in exact_polytope.h.
#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/scene/scene.h"

namespace tpps {

/// One facet: the plane normal·x + offset = 0 (normal outward, unit length), its vertices
/// (indices into Polytope::vertices, counter-clockwise seen from outside) and the parameter
/// face (0..5 = u=0 ... w=1) whose image lies in that plane.
struct PolytopeFacet {
  glm::dvec3 normal{0.0};
  double offset = 0.0;
  std::vector<int> vertices;
  int face = -1;
};

/// Vertices are the distinct images of the parameter cube's corners (rounded to double from
/// their exact values); edges join vertices of two facets that are not coplanar.
struct Polytope {
  std::vector<glm::dvec3> vertices;
  std::vector<PolytopeFacet> facets;
  std::vector<std::pair<int, int>> edges;
  double scale = 0.0;  // max |coordinate| of the vertices: the size float32 must represent
  double diameter = 0.0;
};

/// The polytope of `solid`; throws UserError(kind "not_renderable", `path`) unless the
/// solid is convex and faceted (the same check as check_exact_applicable).
Polytope solid_polytope(const Solid& solid, const std::string& path);

/// Distance from the segment (as a set) to the nearest polytope edge, in double.
double distance_to_edges(const Polytope& polytope, const Segment& segment);

/// Distance from point x to the polytope's surface, in double (0 on the surface).
double distance_to_surface(const Polytope& polytope, const glm::dvec3& x);

}  // namespace tpps
