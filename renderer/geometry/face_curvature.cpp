#include "renderer/geometry/face_curvature.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "renderer/expr/tape.h"
#include "renderer/geometry/solid_memo.h"

namespace tpps {

namespace {
constexpr int kGrid = 32;
// Second-derivative pairs (a, b) of (u, v, w), a ≤ b; index of (a, b) in this list.
constexpr int kPairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
int pair_index(int a, int b) {
  if (a > b) std::swap(a, b);
  for (int i = 0; i < 6; ++i)
    if (kPairs[i][0] == a && kPairs[i][1] == b) return i;
  return -1;
}

// An upper bound on the length of a vector whose coordinates lie in `c`.
double length_bound(const expr::Interval (&c)[3]) {
  double s = 0.0;
  for (const expr::Interval& x : c) s += x.magnitude() * x.magnitude();
  return std::sqrt(s) * (1.0 + 1e-15);  // the rounding of the sum and the root, upward
}

// Per face: the largest max(|M_xx|, |M_yy|) + |M_xy| over kBoxes x kBoxes boxes of the face, each
// an interval enclosure of the weights' symbolic second derivatives (points taken about their
// centroid: the second derivatives of weights that sum to 1 sum to 0), so the bound holds on
// all of the face, not only at samples.
std::array<double, 6> enclose(const Solid& solid, const gl::StopToken& stop) {
  constexpr int kBoxes = 16;
  expr::Tape tape;
  std::vector<int> slots;  // weight i, pair p at 6 i + p
  for (const expr::NodePtr& f : solid.weights) {
    const expr::NodePtr d[3] = {expr::derivative(f, 0), expr::derivative(f, 1), expr::derivative(f, 2)};
    for (const auto& p : kPairs) slots.push_back(tape.add(expr::derivative(d[p[0]], p[1])));
  }
  glm::dvec3 centroid(0.0);
  for (const glm::dvec3& p : solid.points) centroid += p / double(solid.points.size());
  std::vector<expr::Interval> regs;
  std::array<double, 6> out{};
  for (int face = 0; face < 6; ++face) {
    gl::throw_if_stopped(stop);
    const int fixed = face / 2, ax = face < 2 ? 1 : 0, ay = face < 4 ? 2 : 1;
    const int which[3] = {pair_index(ax, ax), pair_index(ax, ay), pair_index(ay, ay)};  // xx, xy, yy
    double k = 0.0;
    for (int i = 0; i < kBoxes; ++i)
      for (int j = 0; j < kBoxes; ++j) {
        expr::Interval box[3];
        box[fixed] = expr::Interval::point(face & 1);
        box[ax] = {double(i) / kBoxes, double(i + 1) / kBoxes};
        box[ay] = {double(j) / kBoxes, double(j + 1) / kBoxes};
        tape.eval_box(box, regs);
        double n[3];
        for (int e = 0; e < 3; ++e) {
          expr::Interval m[3] = {expr::Interval::point(0.0), expr::Interval::point(0.0), expr::Interval::point(0.0)};
          for (std::size_t w = 0; w < solid.weights.size(); ++w) {
            const expr::Interval f = regs[static_cast<std::size_t>(slots[6 * w + which[e]])];
            for (int c = 0; c < 3; ++c)
              m[c] = expr::apply_interval(
                  expr::Op::Add, m[c],
                  expr::apply_interval(expr::Op::Mul,
                                       expr::apply_interval(expr::Op::Sub, expr::Interval::point(solid.points[w][c]),
                                                            expr::Interval::point(centroid[c])),
                                       f));
          }
          n[e] = length_bound(m);
        }
        const double b = std::max(n[0], n[2]) + n[1];
        k = std::max(k, std::isfinite(b) ? b : INFINITY);
      }
    out[face] = k;
  }
  return out;
}
}  // namespace

std::array<double, 6> face_curvature_bounds(const Solid& solid, const gl::StopToken& stop) {
  static detail::SolidMemo<std::array<double, 6>> memo;
  std::string key = detail::solid_key(solid);
  if (std::optional<std::array<double, 6>> found = memo.find(key)) return *found;
  const std::array<double, 6> k = enclose(solid, stop);
  memo.put(std::move(key), k);
  return k;
}

}  // namespace tpps
