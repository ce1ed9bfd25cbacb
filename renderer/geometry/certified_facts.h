#pragma once
// The facts of a solid that its sample grids only suggest, decided by interval enclosures
// (solid_enclosure.h): boxes that provably hold the solid and each face, whether a face that
// samples as flat is flat, whether the solid lies on the inner side of a face plane, and
// whether the weights sum to 1 between the samples. solid_facts (solid_facts.h) and the weight
// check (solid_checks.h) use them; each takes the sampled answer as its starting point.
#include <string>
#include <vector>

#include "renderer/core/stop_token.h"
#include "renderer/geometry/face_planes.h"
#include "renderer/geometry/solid_enclosure.h"

namespace tpps {

/// Box evaluations each decision may spend (a few ms of CPU for the costliest weights).
inline constexpr int kBoundsBudget = 2048;
inline constexpr int kFaceBoundsBudget = 256;
inline constexpr int kFlatBudget = 256;
inline constexpr int kInsideBudget = 128;
inline constexpr int kSumBudget = 512;

/// `sampled` (sampled_bounds, with its margin) grown until it provably holds M(cube).
/// Throws UserError (empty path: the caller names the solid) when no finite box holds it — a
/// weight that is unbounded (a pole) or overflows double.
Bounds certified_bounds(const Solid& solid, const SolidEnclosure& e, const Bounds& sampled,
                        const gl::StopToken& stop = {});

/// The same for each face, from all_face_bounds' sampled boxes.
std::vector<Bounds> certified_face_bounds(const Solid& solid, const SolidEnclosure& e, std::vector<Bounds> sampled,
                                          const gl::StopToken& stop = {});

/// What a certification concluded: proved, disproved (with where), or neither within budget.
struct Certificate {
  BoundSearch::Verdict verdict = BoundSearch::Verdict::Undecided;
  std::string detail;  // for messages: where it fails, or the bound left
};

/// Whether |n·M − offset| ≤ tol on parameter face `face`.
Certificate certify_on_plane(const Solid& solid, const SolidEnclosure& e, int face, const FacePlane& plane,
                             double tol, const gl::StopToken& stop = {});

/// Whether n·M − offset ≤ tol on parameter face `face` (the face lies on the plane's inner side).
Certificate certify_inside_plane(const Solid& solid, const SolidEnclosure& e, int face, const FacePlane& plane,
                                 double tol, const gl::StopToken& stop = {});

/// Whether |Σ f_i − 1| ≤ tol on the whole cube.
Certificate certify_weight_sum(const SolidEnclosure& e, double tol, const gl::StopToken& stop = {});

}  // namespace tpps
