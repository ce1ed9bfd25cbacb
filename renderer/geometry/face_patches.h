#pragma once
// Certified enclosures of each parameter face of a solid over a grid of patches, from one
// interval evaluation per patch of the weights and their symbolic first and second
// derivatives: the bend of the face there (raster-newton's chord error, face_curvature.h) and
// the point M with the face normal, from which raster-newton's culling (renderer/plan/
// raster_cull.h) proves per view that every crossing of a patch by a ray from the eye leaves
// the solid (so no entry lies there) or enters it (no exit).
#include <array>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/core/stop_token.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// Patches per face side: each face's (x, y) square cut into kPatchGrid × kPatchGrid boxes.
inline constexpr int kPatchGrid = 16;

/// What holds on all of one patch (interval arithmetic with outward rounding, expr/interval.h;
/// boxes kept as midpoint ± radius, the radius rounded up).
struct PatchEnclosure {
  /// Bounds of |M_xx|, |M_xy|, |M_yy| over the patch (x, y: the face's free parameters; the
  /// face's bend for chord_error, face_curvature.h); infinite where a second derivative is
  /// unbounded (a pole, sqrt at 0).
  glm::dvec3 bend{0.0};
  glm::dvec3 point_mid{0.0}, point_rad{0.0};    // M = Σ P_i f_i (radius infinite where side is 0 for want of an enclosure)
  /// n = M_x × M_y (the same); on a patch along a border where n vanishes (an axis, a pole), its
  /// derivative across the border into the patch instead, which has n's direction off the
  /// border (the signs of side and along are all that is read of it).
  glm::dvec3 normal_mid{0.0}, normal_rad{0.0};
  /// The sign of n · M_in (M_in: ∂M along the face's fixed parameter, signed into the solid)
  /// on all of the patch, by more than 1e-6 of the bound on |n|·|M_in|; 0 where not proved (a
  /// collapse) or where an enclosure is not finite or an operation undefined on the patch. Next
  /// to a border where n or M_in vanishes (weights without kinks), on the patch off the border,
  /// decided by their derivatives across it (face_patches.cpp, vanishes).
  int side = 0;
};

/// A solid's face patches: per face (0..5 = u=0, u=1, v=0, v=1, w=0, w=1) kPatchGrid² patches,
/// patch (i, j) at j·kPatchGrid + i, i along the face's x (face_param.glsl).
struct FacePatches {
  std::array<std::vector<PatchEnclosure>, 6> faces;
};

/// The enclosures of `solid`'s faces. Memoized by the solid's content: the curvature bound of
/// resolve and the per-view culling read the same evaluation. Polls `stop`.
std::shared_ptr<const FacePatches> face_patches(const Solid& solid, const gl::StopToken& stop = {});

}  // namespace tpps
