#include "renderer/plan/raster_cull.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/geometric.hpp>

#include "renderer/geometry/face_patches.h"

namespace tpps {

namespace {
// The sign of along = n · view on all of the patch, by more than 1e-4 of the bound on
// |n|·|view| (view = M − eye, or the orthographic forward); 0 where not proved. Midpoint-radius
// arithmetic: n·v over n_mid ± n_rad and v_mid ± v_rad lies within n_mid·v_mid ± (|n_mid|·v_rad
// + n_rad·|v_mid| + n_rad·v_rad), and the double rounding of these sums stays below
// 8 ε of the sums of magnitudes.
int along_sign(const PatchEnclosure& p, const ResolvedCamera& cam) {
  const bool ortho = cam.projection == Projection::Orthographic;
  const glm::dvec3 v_mid = ortho ? cam.forward : p.point_mid - cam.eye;
  const double eps = std::numeric_limits<double>::epsilon();
  const glm::dvec3 v_rad = ortho ? glm::dvec3(0.0) : p.point_rad + 2.0 * eps * glm::abs(v_mid);  // the subtraction
  const double mid = glm::dot(p.normal_mid, v_mid);
  const double rad = glm::dot(glm::abs(p.normal_mid), v_rad) + glm::dot(p.normal_rad, glm::abs(v_mid)) +
                     glm::dot(p.normal_rad, v_rad);
  const double rounding = 8.0 * eps * (glm::dot(glm::abs(p.normal_mid), glm::abs(v_mid)) + rad);
  const double margin = 1e-4 * (glm::length(glm::abs(p.normal_mid) + p.normal_rad) * glm::length(glm::abs(v_mid) + v_rad));
  if (mid - rad - rounding > margin) return 1;
  if (mid + rad + rounding < -margin) return -1;
  return 0;
}
}  // namespace

std::vector<int> raster_cull_masks(const ResolvedScene& resolved, const gl::StopToken& stop) {
  constexpr int kPerCell = kPatchGrid / kCullCells;
  static_assert(kPatchGrid % kCullCells == 0 && kCullCells * kCullCells == 64, "two 32-bit words per pass");
  std::vector<int> out;
  for (std::size_t s = 0; s < resolved.facts.size(); ++s) {
    if (resolved.solid_methods[s] != Method::RasterNewton) {
      out.insert(out.end(), 4 * 6, 0);
      continue;
    }
    const std::shared_ptr<const FacePatches> patches = face_patches(resolved.scene.solids[s], stop);
    // The passes whose kept root enters (leaves) the solid: where the pixel rays start (end)
    // outside it.
    const RayEndsOutside ends = pixel_ray_ends_outside(resolved.facts[s].bounds, resolved.camera);
    const bool entry = ends.start, exit = ends.end;
    for (int face = 0; face < 6; ++face) {
      std::uint32_t mask[4] = {0, 0, 0, 0};  // entry pass (2 words), exit pass (2 words)
      const std::vector<PatchEnclosure>& f = patches->faces[static_cast<std::size_t>(face)];
      for (int j = 0; j < kCullCells; ++j)
        for (int i = 0; i < kCullCells; ++i) {
          bool all_leave = true, all_enter = true;
          for (int pj = 0; pj < kPerCell && (all_leave || all_enter); ++pj)
            for (int pi = 0; pi < kPerCell; ++pi) {
              const PatchEnclosure& p = f[static_cast<std::size_t>((j * kPerCell + pj) * kPatchGrid + i * kPerCell + pi)];
              // +1: every crossing enters (side and along agree), -1: every one leaves.
              const int crossing = p.side * (p.side != 0 ? along_sign(p, resolved.camera) : 0);
              all_leave = all_leave && crossing < 0;
              all_enter = all_enter && crossing > 0;
            }
          const int bit = j * kCullCells + i;
          if (all_leave && entry) mask[bit / 32] |= 1u << (bit % 32);
          if (all_enter && exit) mask[2 + bit / 32] |= 1u << (bit % 32);
        }
      for (std::uint32_t m : mask) out.push_back(static_cast<int>(m));
    }
  }
  return out;
}

}  // namespace tpps
