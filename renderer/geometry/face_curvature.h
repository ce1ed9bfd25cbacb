#pragma once
// How far each parameter face of a solid bends: a bound on its second derivatives, from
// which raster-newton derives the chord error of its coarse tessellation (how much its
// triangles must grow so that they cover every pixel the true face covers).
#include <array>

#include "renderer/core/stop_token.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// Per face (0..5 = u=0, u=1, v=0, v=1, w=0, w=1): K = ½·(A + 2B + C) with A ≥ |M_xx|,
/// B ≥ |M_xy|, C ≥ |M_yy| (x, y: the face's free parameters; world length per unit parameter
/// squared) over all of the face (each the largest over its 16 x 16 patches): the bend that
/// chord_error below needs. Certified: interval enclosures (expr/interval.h) of the
/// symbolic second derivatives of the weights on each patch (one evaluation with the culling's
/// enclosures, face_patches.h) — a bound on all of the face, not on samples. A weight with kinks (abs, min, max, sign) bends where its
/// second derivative does not say: the bound then holds only between the kinks. Infinite where
/// a second derivative is unbounded (a pole, sqrt at 0). Memoized by the solid's content.
std::array<double, 6> face_curvature_bounds(const Solid& solid, const gl::StopToken& stop = {});

/// The chord error of linear interpolation over a triangle inside a parameter square of side
/// h = 1/n, in a face of bend `k` (above): at p = Σ λᵢ pᵢ, L − M = Σ λᵢ Rᵢ with the Taylor
/// remainders |Rᵢ| ≤ ½·(A dxᵢ² + 2B |dxᵢ dyᵢ| + C dyᵢ²) (dᵢ = pᵢ − p), and Σ λᵢ dxᵢ² and
/// Σ λᵢ dyᵢ² are variances of values spread over h (≤ h²/4), Σ λᵢ |dxᵢ dyᵢ| at most their
/// geometric mean: |M − L| ≤ (h²/8)·(A + 2B + C) = K / (4 n²). Tighter than ½·K'·Σ λᵢ|dᵢ|² with
/// K' = max(A, C) + B (the bound until this release) by up to 2× (a face bent one way only).
inline double chord_error(double k, int n) { return k / (4.0 * double(n) * double(n)); }

}  // namespace tpps
