#include "renderer/geometry/face_curvature.h"

#include <algorithm>

#include <glm/common.hpp>

#include "renderer/geometry/face_patches.h"

namespace tpps {

std::array<double, 6> face_curvature_bounds(const Solid& solid, const gl::StopToken& stop) {
  // The largest bounds of |M_xx|, |M_xy| and |M_yy| over the face's patches, each apart (the
  // chord bound's remainders are taken along segments that may cross several patches): each
  // an interval enclosure of the weights' symbolic second derivatives over the patch
  // (face_patches.h), so the bound holds on all of the face, not only at samples.
  const std::shared_ptr<const FacePatches> patches = face_patches(solid, stop);
  std::array<double, 6> out{};
  for (int face = 0; face < 6; ++face) {
    glm::dvec3 bend(0.0);
    for (const PatchEnclosure& p : patches->faces[static_cast<std::size_t>(face)]) bend = glm::max(bend, p.bend);
    out[static_cast<std::size_t>(face)] = 0.5 * (bend.x + 2.0 * bend.y + bend.z);
  }
  return out;
}

}  // namespace tpps
