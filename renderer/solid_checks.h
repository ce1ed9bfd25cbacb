#pragma once
// Geometric sanity checks of a parsed solid, and its sampled bounds.
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/scene.h"

namespace tpps {

/// Weights must sum to 1: checked on a grid of parameter points; the error names the
/// point and the sum. Throws UserError at `path` + ".weights".
void check_weights_sum_to_one(const Solid& solid, const std::string& path);

/// The control points must span 3D (not all on one plane). Throws at `path` + ".points".
void check_points_span_3d(const Solid& solid, const std::string& path);

/// Axis-aligned box of M(u,v,w) sampled on a grid, grown by a small margin.
struct Bounds {
  glm::dvec3 lo{0.0}, hi{0.0};
  /// The eight corners (bit 0 picks x, bit 1 y, bit 2 z from hi, else from lo).
  std::vector<glm::dvec3> corners() const {
    std::vector<glm::dvec3> c;
    for (int i = 0; i < 8; ++i) c.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    return c;
  }
};
Bounds sampled_bounds(const Solid& solid);

/// The same for one parameter face (0..5 = u=0 ... w=1): 33×33 samples, grown by 10 % of
/// the face's extent and 1e-6 of the solid's, so a curved face cannot bulge out of it.
Bounds face_bounds(const Solid& solid, int face);

/// M(u,v,w) in double precision (CPU): Σ points[i]·weights[i](u,v,w).
glm::dvec3 evaluate_point(const Solid& solid, double u, double v, double w);

}  // namespace tpps
