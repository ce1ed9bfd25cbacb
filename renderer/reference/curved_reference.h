#pragma once
// The curvilinear reference: where a segment P→Q enters and leaves ANY point-calculus solid
// (faceted or curved, convex or not), on the CPU in double precision. The reference for
// solids the exact (CGAL) oracle cannot take.
//
// Method, per segment and per parameter face (u=0, u=1, v=0, v=1, w=0, w=1):
// - Collapsed faces (analyze_faces: the image is an edge or a point) give no roots.
// - Bilinear faces (the face map is a + b·x + c·y + d·x·y: ∂²/∂x² = ∂²/∂y² = 0 checked on
//   the symbolic second derivatives and against the corner interpolation at off-grid points)
//   are solved in closed form: projecting onto two directions ⊥ (Q − P) eliminates t, then
//   y, leaving a quadratic in x (or, when that one is identically zero, in y); each root is
//   polished by two Newton steps on the true map.
// - Other faces: the parameter square is split into kGrid × kGrid cells (default 32 × 32);
//   each cell's image is boxed (its 3 × 3 samples, grown by their deviation from the
//   bilinear interpolant plus 5 % of the cell's diagonal); for every cell whose box the
//   segment crosses, a damped Newton / Levenberg–Marquardt solve of the 3 × 3 system
//   M(face; x, y) = P + t·(Q − P) starts at the cell centre (and at the four quarter points
//   when the centre seed fails or leaves the cell). Converged in-range roots are kept and
//   deduplicated. Guarantee (smooth faces): every root lies in some cell whose box the
//   segment crosses, so it gets a seed in its own cell; roots separated by more than one
//   cell get separate seeds and are all found as long as each cell lies in its root's
//   Newton basin (cells of 1/32 of the face for the curvatures of the tests).
// Roots of all faces are sorted by t and merged within 1e-9 · scale (world distance; edges
// shared by two faces give one root). Each gap between consecutive roots (and the ends 0
// and 1) is classified by an inside test at its midpoint: M(u,v,w) = X solved for
// (u,v,w) ∈ [0,1]³ by projected Newton/LM from the 8 nearest of 9³ parameter samples and 27
// coarse seeds; inside when the residual is ≤ 1e-9 · scale (the boundary counts as inside).
// Inside gaps joined give the intervals; a root with no inside gap is a touching contact,
// reported (when it is the only contact) as a hit with t_in == t_out.
// scale = max(diameter of the solid's sampled bounds, max |coordinate| of the solid and the
// segment). Root residual tolerance: 1e-11 · scale.
#include <vector>

#include "renderer/scene/scene.h"
#include "renderer/geometry/segment_hit.h"

namespace tpps::reference {

struct ReferenceOptions {
  int grid = 32;               // cells per side of a general face's parameter square
  bool force_general = false;  // solve bilinear faces by the general path too (tests)
  int threads = 0;             // 0: std::thread::hardware_concurrency()
};

/// One answer per segment, in order (deterministic: independent of the thread count).
/// hit.solid = 0 for hits. iterations = Newton steps spent on the roots.
std::vector<SegmentHit> reference_intersect(const Solid& solid, const std::vector<Segment>& segments,
                                            const ReferenceOptions& options = {});

/// Several solids: per segment the hit with the nearest entry (ties: the lower index);
/// hit.solid = that solid's index. Intervals are that solid's.
std::vector<SegmentHit> reference_intersect_scene(const std::vector<Solid>& solids,
                                                  const std::vector<Segment>& segments,
                                                  const ReferenceOptions& options = {});

}  // namespace tpps::reference

namespace tpps {
using reference::reference_intersect;
using reference::reference_intersect_scene;
}  // namespace tpps
