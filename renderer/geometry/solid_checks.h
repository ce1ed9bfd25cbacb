#pragma once
// Geometric sanity checks of a parsed solid, and its sampled bounds.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/expr/tape.h"
#include "renderer/scene/scene.h"
#include "renderer/core/stop_token.h"

namespace tpps {

/// Weights must sum to 1: checked on a grid of parameter points, then between them by an
/// interval search (certified_facts.h) that proves the sum is 1 or finds a point where it is
/// not; the error names the point and the sum. Throws UserError at `path` + ".weights" (and, first, what
/// check_weights_cost throws).
void check_weights_sum_to_one(const Solid& solid, const std::string& path, const gl::StopToken& stop = {});

/// Limits on what weight expressions cost to evaluate (expr::Tape::cost: distinct operations,
/// transcendental ones weighted), so that planning — about 13,000 sample points per solid —
/// and the generated program stay small: ~0.4 ns of CPU per operation and point, so a solid
/// at the limit samples in ~10 ms, a request at the limit in ~20 ms. The presets cost at
/// most 27, every example and golden scene at most 75.
inline constexpr std::int64_t kMaxSolidCost = 2048;
inline constexpr std::int64_t kMaxSceneCost = 4096;

/// What one sample of the solid's weights costs (shared subexpressions counted once).
std::int64_t weights_cost(const Solid& solid);

/// Throws UserError at `path` + ".weights." + a point's name, "expression too costly (N
/// operations...; limit M per solid)", for the weight that brings the solid's weights over
/// kMaxSolidCost. The omitted weight, built from the others, is counted last, for what it adds
/// (a subtraction per weight), and never named.
void check_weights_cost(const Solid& solid, const std::string& path);

/// The same for every solid of a request, and for the weight that brings all of them over
/// kMaxSceneCost ("limit M per request"); `path` names the solids array ("solids").
void check_scene_cost(const std::vector<Solid>& solids, const std::string& path);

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
/// The sample grids poll `stop` (throw gl::DrawCancelled when it says stop). Callers go
/// through solid_facts (solid_facts.h), which runs this once per solid.
Bounds sampled_bounds(const Solid& solid, const gl::StopToken& stop = {});

/// The same for each parameter face (0..5 = u=0 ... w=1): 33×33 samples, grown by 10 % of
/// the face's extent and 1e-6 of `whole` (the solid's sampled_bounds), so a curved face
/// cannot bulge out of it.
std::vector<Bounds> all_face_bounds(const Solid& solid, const Bounds& whole, const gl::StopToken& stop = {});

/// Which sampling analysis ran (counted for sampling_counts(), solid_facts.h).
enum class SamplingKind { Bounds, Faces, FaceBounds };
void count_sampling(SamplingKind kind);
std::uint64_t sampling_count(SamplingKind kind);

/// M(u,v,w) in double precision (CPU): Σ points[i]·weights[i](u,v,w).
glm::dvec3 evaluate_point(const Solid& solid, double u, double v, double w);

/// M at many parameter points: the weights compiled once (expr::Tape, shared subexpressions
/// evaluated once), values bit-identical to evaluate_point.
class SolidSampler {
 public:
  explicit SolidSampler(const Solid& solid);
  /// M at each of `uvw`, in order; polls `stop`.
  std::vector<glm::dvec3> points(const std::vector<glm::dvec3>& uvw, const gl::StopToken& stop = {}) const;
  /// The weights at each of `uvw`: weight k at point i is result[k * uvw.size() + i].
  std::vector<double> weights(const std::vector<glm::dvec3>& uvw, const gl::StopToken& stop = {}) const;

 private:
  const Solid& solid_;
  expr::Tape tape_;
  std::vector<int> slots_;  // per weight
};

}  // namespace tpps
