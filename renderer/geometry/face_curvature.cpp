#include "renderer/geometry/face_curvature.h"

#include <algorithm>

#include "renderer/geometry/face_patches.h"

namespace tpps {

std::array<double, 6> face_curvature_bounds(const Solid& solid, const gl::StopToken& stop) {
  // The largest bound over the face's patches: each an interval enclosure of the weights'
  // symbolic second derivatives over the patch (face_patches.h), so the bound holds on all of
  // the face, not only at samples.
  const std::shared_ptr<const FacePatches> patches = face_patches(solid, stop);
  std::array<double, 6> out{};
  for (int face = 0; face < 6; ++face)
    for (const PatchEnclosure& p : patches->faces[static_cast<std::size_t>(face)])
      out[static_cast<std::size_t>(face)] = std::max(out[static_cast<std::size_t>(face)], p.curvature);
  return out;
}

}  // namespace tpps
