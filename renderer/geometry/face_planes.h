#pragma once
// Plan-time analysis of a solid's six parameter faces in double precision: which are planar,
// which collapse (to an edge or a point), and — for convex faceted solids — the outward face
// planes that the `planes` method clips against. No CGAL here (GPU request path).
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/scene/scene.h"
#include "renderer/geometry/solid_checks.h"

namespace tpps {

/// An outward face plane: dot(normal, x) <= offset inside; `face` is the parameter face.
struct FacePlane {
  int face = -1;
  glm::dvec3 normal{0.0};
  double offset = 0.0;
};

struct FaceAnalysis {
  bool convex_faceted = false;
  std::string reason;               // why not, e.g. "face v=1 is curved"
  std::vector<FacePlane> planes;    // valid when convex_faceted
  bool face_degenerate[6] = {};     // the face collapses to an edge or a point
  bool face_planar[6] = {};
};

/// Samples each face on a grid to find candidate planes, then certifies them with interval
/// enclosures (certified_facts.h): a face is planar when all of it provably lies within 1e-9
/// of the solid's size of its plane (a face that cannot be proved flat counts as curved), and
/// the solid convex when every face provably lies inside every face plane and the planes bound
/// `bounds` (the solid's certified bounds). Polls `stop` (gl::DrawCancelled). Callers go through
/// solid_facts (solid_facts.h), which runs this once per solid.
FaceAnalysis analyze_faces(const Solid& solid, const Bounds& bounds, const gl::StopToken& stop = {});

/// Corners of the convex polytope {x : dot(normal, x) <= offset for every plane} ∩ `box`,
/// from every triple of planes (the box's six sides among them), in double precision: what
/// the `planes` method can hit, for the screen footprint. Empty when the set is empty.
std::vector<glm::dvec3> polytope_corners(const std::vector<FacePlane>& planes, const Bounds& box);

}  // namespace tpps
