#pragma once
// How far raster-newton grows its coarse tessellation on screen (shaders/raster_newton.vert.glsl
// reads it as u_grow): per solid and face, NDC half widths (x, y) that move the projection of a
// chord triangle onto every pixel whose ray meets the face patch over it.
#include <vector>

#include "renderer/resolve/resolved_scene.h"

namespace tpps {

/// Pixels added to the projected chord error: the pixel centre rule of the rasterizer and
/// float32 rounding of the vertex positions.
inline constexpr double kGrowMarginPixels = 1.0;
/// The growth's cap in NDC (2 is the whole screen): beyond it a triangle covers everything.
inline constexpr double kGrowCapNdc = 4.0;

/// 2 floats per face, 6 faces per solid, in scene order, for an N x N grid per face:
///   ε = chord_error(K_face, N) (face_curvature.h) bounds |X − L| between a point X of the face
///   and its chord point L, and both lie in the solid's bounds B (L in the hull of face points).
///   Perspective: NDC x = (r·R)/(r·F)/e_x with r = p − eye, so along X→L it moves by at most
///   ε·√(1 + s_x²)/(w·e_x), with w ≥ w_min = min over B's corners of (c − eye)·F and |s_x| ≤ the
///   largest |s_x| of B's corners (s_x is linear-fractional: extreme at a vertex). Orthographic:
///   ε/e_x. Plus kGrowMarginPixels, capped at kGrowCapNdc (beyond the screen). The same for y.
///   A solid traced by the closed form (auto's planes, drawn as the polygon of its corners' images): the margin only.
/// Throws UserError (camera, not_renderable) when some solid's bounds reach the plane of a
/// perspective eye (w_min ≤ 0: the projection is unbounded there); newton handles that.
std::vector<float> raster_growth_ndc(const ResolvedScene& resolved, int n);

/// The widest projected chord error over the raster-newton solids' faces that are drawn (not
/// collapsed) for an N x N grid, in pixels (raster_growth_ndc less its margin): how far past a
/// chord triangle its growth reaches; infinite where a growth is at kGrowCapNdc.
double raster_band_pixels(const ResolvedScene& resolved, int n);

/// Grids raster-newton picks from when the request names none (method_options.tessellation).
inline constexpr int kRasterGrids[] = {8, 12, 16};
/// Its band target: the first grid whose raster_band_pixels is at most this is drawn. Below
/// ~4 px a finer grid gains nothing on llvmpipe (its extra rectangles' one-pixel margins add as
/// many fragments as the narrower band saves: bench numbers in README, "Less fragment work").
inline constexpr double kRasterBandPixels = 4.0;

/// The grid raster-newton draws: `asked` when the request names one (> 0), else the coarsest
/// of kRasterGrids whose band stays within kRasterBandPixels (the finest if none does; the
/// coarsest when a band is capped, which no grid narrows). A finer
/// grid costs vertex work (42 vertices per quad); a coarser one grows wider bands along the
/// borders and folds, whose fragments each run a polish that mostly loses: at 1080p the
/// sphere sector's band is 11 px at N = 8, 2.8 at N = 16.
int raster_newton_grid(const ResolvedScene& resolved, int asked);

}  // namespace tpps
