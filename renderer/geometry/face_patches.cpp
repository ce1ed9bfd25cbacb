#include "renderer/geometry/face_patches.h"

#include <cmath>
#include <string>

#include "renderer/expr/tape.h"
#include "renderer/geometry/solid_memo.h"

namespace tpps {

namespace {
using expr::Interval;
using expr::Op;

Interval add(Interval a, Interval b) { return expr::apply_interval(Op::Add, a, b); }
Interval mul(Interval a, Interval b) { return expr::apply_interval(Op::Mul, a, b); }

bool finite(Interval a) { return !a.is_empty() && std::isfinite(a.lo) && std::isfinite(a.hi); }

std::shared_ptr<const FacePatches> enclose(const Solid& solid, const gl::StopToken& stop) {
  auto out = std::make_shared<FacePatches>();
  // Weight w at slot 4 w, its derivatives along u, v, w at 4 w + 1 .. 3.
  expr::Tape tape;
  std::vector<int> slots;
  for (const expr::NodePtr& f : solid.weights) {
    slots.push_back(tape.add(f));
    for (int var = 0; var < 3; ++var) slots.push_back(tape.add(expr::derivative(f, var)));
  }
  std::vector<Interval> regs;
  for (int face = 0; face < 6; ++face) {
    gl::throw_if_stopped(stop);
    const int fixed = face / 2, ax = face < 2 ? 1 : 0, ay = face < 4 ? 2 : 1;
    std::vector<PatchEnclosure>& patches = out->faces[static_cast<std::size_t>(face)];
    patches.resize(kPatchGrid * kPatchGrid);
    for (int j = 0; j < kPatchGrid; ++j)
      for (int i = 0; i < kPatchGrid; ++i) {
        Interval box[3];
        box[fixed] = Interval::point(face & 1);
        box[ax] = {double(i) / kPatchGrid, double(i + 1) / kPatchGrid};
        box[ay] = {double(j) / kPatchGrid, double(j + 1) / kPatchGrid};
        const bool defined = tape.eval_box(box, regs);
        PatchEnclosure& e = patches[static_cast<std::size_t>(j * kPatchGrid + i)];
        for (int c = 0; c < 3; ++c) {
          e.point[c] = Interval::point(0.0);
          for (int var = 0; var < 3; ++var) e.partial[var][c] = Interval::point(0.0);
        }
        for (std::size_t w = 0; w < solid.weights.size(); ++w)
          for (int c = 0; c < 3; ++c) {
            e.point[c] = add(e.point[c], mul(Interval::point(solid.points[w][c]), regs[static_cast<std::size_t>(slots[4 * w])]));
            for (int var = 0; var < 3; ++var)
              e.partial[var][c] =
                  add(e.partial[var][c], mul(Interval::point(solid.points[w][c]), regs[static_cast<std::size_t>(slots[4 * w + 1 + var])]));
          }
        e.finite = defined;
        for (int c = 0; c < 3; ++c) {
          e.finite = e.finite && finite(e.point[c]);
          for (int var = 0; var < 3; ++var) e.finite = e.finite && finite(e.partial[var][c]);
        }
      }
  }
  return out;
}
}  // namespace

std::shared_ptr<const FacePatches> face_patches(const Solid& solid, const gl::StopToken& stop) {
  static detail::SolidMemo<std::shared_ptr<const FacePatches>> memo;
  std::string key = detail::solid_key(solid);
  if (std::optional<std::shared_ptr<const FacePatches>> found = memo.find(key)) return *found;
  std::shared_ptr<const FacePatches> patches = enclose(solid, stop);
  memo.put(std::move(key), patches);
  return patches;
}

}  // namespace tpps
