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
/// Sampled: max(|M_xx|, |M_yy|) + |M_xy| (symbolic second derivatives of the weights) on a
/// 33 x 33 grid of the face and the 32 x 32 grid between it at the golden-ratio fraction,
/// times kCurvatureSafety. A weight with kinks (abs, min, max, sign) bends where no sample
/// sees it: the bound then holds only between the kinks. Memoized by the solid's content.
std::array<double, 6> face_curvature_bounds(const Solid& solid, const gl::StopToken& stop = {});

/// The factor over the sampled maximum (what lies between the samples).
inline constexpr double kCurvatureSafety = 2.0;

/// The chord error of linear interpolation over a right triangle with legs 1/n in a face of
/// curvature bound `k`: |M − L| ≤ ½·K·max Σ λᵢ|pᵢ − p|² = K / (4 n²).
inline double chord_error(double k, int n) { return k / (4.0 * double(n) * double(n)); }

}  // namespace tpps
