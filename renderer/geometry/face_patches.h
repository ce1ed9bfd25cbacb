#pragma once
// Certified enclosures of each parameter face of a solid over a grid of patches: the point M
// and its three partial derivatives. raster-newton's culling (renderer/plan/raster_cull.h)
// reads them to prove, per view, that every crossing of a patch by a ray from the eye leaves the
// solid (so no entry lies there) or enters it (no exit).
#include <array>
#include <memory>
#include <vector>

#include "renderer/core/stop_token.h"
#include "renderer/expr/interval.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// Patches per face side: each face's (x, y) square cut into kPatchGrid × kPatchGrid boxes.
inline constexpr int kPatchGrid = 16;

/// Enclosures over one patch (interval arithmetic with outward rounding, expr/interval.h).
struct PatchEnclosure {
  expr::Interval point[3];       // coordinates of M = Σ P_i f_i
  expr::Interval partial[3][3];  // [u, v or w][coordinate] of ∂M
  bool finite = false;           // every enclosure finite (else nothing is proved there)
};

/// A solid's face patches: per face (0..5 = u=0, u=1, v=0, v=1, w=0, w=1) kPatchGrid² patches,
/// patch (i, j) at j·kPatchGrid + i, i along the face's x (face_param.glsl).
struct FacePatches {
  std::array<std::vector<PatchEnclosure>, 6> faces;
};

/// The enclosures of `solid`'s faces, from its weights and their symbolic first derivatives
/// (each patch one interval evaluation). Memoized by the solid's content: the per-view tests
/// that read them cost no evaluation. Polls `stop`.
std::shared_ptr<const FacePatches> face_patches(const Solid& solid, const gl::StopToken& stop = {});

}  // namespace tpps
