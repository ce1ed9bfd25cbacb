#pragma once
// How far each parameter face of a solid bends: a bound on its second derivatives, from
// which raster-newton derives the chord error of its coarse tessellation (how much its
// triangles must grow so that they cover every pixel the true face covers).
#include <array>

#include "renderer/core/stop_token.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// Per face (0..5 = u=0, u=1, v=0, v=1, w=0, w=1): K ≥ sup |∂²M/∂d²| over the face and unit
/// directions d of its free parameters (x, y), in world length per unit parameter squared.
/// Certified: max(|M_xx|, |M_yy|) + |M_xy| from interval enclosures (expr/interval.h) of the
/// symbolic second derivatives of the weights over the 16 x 16 patches of the face (one
/// evaluation with the culling's enclosures, face_patches.h) — a bound on all
/// of the face, not on samples. A weight with kinks (abs, min, max, sign) bends where its
/// second derivative does not say: the bound then holds only between the kinks. Infinite where
/// a second derivative is unbounded (a pole, sqrt at 0). Memoized by the solid's content.
std::array<double, 6> face_curvature_bounds(const Solid& solid, const gl::StopToken& stop = {});

/// The chord error of linear interpolation over a right triangle with legs 1/n in a face of
/// curvature bound `k`: |M − L| ≤ ½·K·max Σ λᵢ|pᵢ − p|² = K / (4 n²).
inline double chord_error(double k, int n) { return k / (4.0 * double(n) * double(n)); }

}  // namespace tpps
