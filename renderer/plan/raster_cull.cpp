#include "renderer/plan/raster_cull.h"

#include <cmath>
#include <cstdint>

#include "renderer/geometry/face_patches.h"

namespace tpps {

namespace {
using expr::Interval;
using expr::Op;
using Vec = std::array<Interval, 3>;

Interval add(Interval a, Interval b) { return expr::apply_interval(Op::Add, a, b); }
Interval sub(Interval a, Interval b) { return expr::apply_interval(Op::Sub, a, b); }
Interval mul(Interval a, Interval b) { return expr::apply_interval(Op::Mul, a, b); }

Interval dot(const Vec& a, const Vec& b) { return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2])); }

Vec cross(const Vec& a, const Vec& b) {
  return {sub(mul(a[1], b[2]), mul(a[2], b[1])), sub(mul(a[2], b[0]), mul(a[0], b[2])),
          sub(mul(a[0], b[1]), mul(a[1], b[0]))};
}

// An upper bound on the length of a vector whose coordinates lie in `v`.
double length_bound(const Vec& v) {
  double s = 0.0;
  for (const Interval& x : v) s += x.magnitude() * x.magnitude();
  return std::sqrt(s) * (1.0 + 1e-15);
}

// -1 or +1 when `x` keeps that sign by more than `margin`, else 0.
int sign_beyond(Interval x, double margin) {
  if (x.lo > margin) return 1;
  if (x.hi < -margin) return -1;
  return 0;
}

// How every ray from the eye (or along the orthographic forward) crosses the patch: +1 enters,
// -1 leaves, 0 not proved.
int patch_crossing(const PatchEnclosure& p, int face, const ResolvedCamera& cam) {
  if (!p.finite) return 0;
  const int fixed = face / 2, ax = face < 2 ? 1 : 0, ay = face < 4 ? 2 : 1;
  const Vec a{p.partial[ax][0], p.partial[ax][1], p.partial[ax][2]};
  const Vec b{p.partial[ay][0], p.partial[ay][1], p.partial[ay][2]};
  Vec in{p.partial[fixed][0], p.partial[fixed][1], p.partial[fixed][2]};
  if (face & 1)
    for (Interval& x : in) x = expr::negate(x);
  const Vec n = cross(a, b);
  Vec view;
  for (int c = 0; c < 3; ++c)
    view[c] = cam.projection == Projection::Orthographic ? Interval::point(cam.forward[c])
                                                         : sub(p.point[c], Interval::point(cam.eye[c]));
  const double n_len = length_bound(n);
  const int side = sign_beyond(dot(n, in), 1e-6 * n_len * length_bound(in));
  const int along = sign_beyond(dot(n, view), 1e-4 * n_len * length_bound(view));
  return side * along;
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
    for (int face = 0; face < 6; ++face) {
      std::uint32_t mask[4] = {0, 0, 0, 0};  // entry pass (2 words), exit pass (2 words)
      const std::vector<PatchEnclosure>& f = patches->faces[static_cast<std::size_t>(face)];
      for (int j = 0; j < kCullCells; ++j)
        for (int i = 0; i < kCullCells; ++i) {
          bool all_leave = true, all_enter = true;
          for (int pj = 0; pj < kPerCell; ++pj)
            for (int pi = 0; pi < kPerCell; ++pi) {
              const int k = (j * kPerCell + pj) * kPatchGrid + i * kPerCell + pi;
              const int crossing = patch_crossing(f[static_cast<std::size_t>(k)], face, resolved.camera);
              all_leave = all_leave && crossing < 0;
              all_enter = all_enter && crossing > 0;
            }
          const int bit = j * kCullCells + i;
          if (all_leave) mask[bit / 32] |= 1u << (bit % 32);
          if (all_enter) mask[2 + bit / 32] |= 1u << (bit % 32);
        }
      for (std::uint32_t m : mask) out.push_back(static_cast<int>(m));
    }
  }
  return out;
}

}  // namespace tpps
