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

std::array<double, 6> sample(const Solid& solid, const gl::StopToken& stop) {
  expr::Tape tape;
  std::vector<int> slots;  // weight i, pair p at 6 i + p
  for (const expr::NodePtr& f : solid.weights) {
    const expr::NodePtr d[3] = {expr::derivative(f, 0), expr::derivative(f, 1), expr::derivative(f, 2)};
    for (const auto& p : kPairs) slots.push_back(tape.add(expr::derivative(d[p[0]], p[1])));
  }
  std::array<double, 6> out{};
  for (int face = 0; face < 6; ++face) {
    const double c = face & 1;
    const int ax = face < 2 ? 1 : 0, ay = face < 4 ? 2 : 1;
    std::vector<double> u, v, w;
    auto add = [&](double x, double y) {
      const glm::dvec3 p = face < 2 ? glm::dvec3(c, x, y) : face < 4 ? glm::dvec3(x, c, y) : glm::dvec3(x, y, c);
      u.push_back(p.x);
      v.push_back(p.y);
      w.push_back(p.z);
    };
    constexpr double g = 0.3819660112501051;
    for (int i = 0; i <= kGrid; ++i)
      for (int j = 0; j <= kGrid; ++j) add(double(i) / kGrid, double(j) / kGrid);
    for (int i = 0; i < kGrid; ++i)
      for (int j = 0; j < kGrid; ++j) add((i + g) / kGrid, (j + g) / kGrid);
    std::vector<double> r;
    tape.eval(u.data(), v.data(), w.data(), u.size(), slots, r, stop);
    const std::size_t count = u.size();
    const int xx = pair_index(ax, ax), xy = pair_index(ax, ay), yy = pair_index(ay, ay);
    double k = 0.0;
    for (std::size_t s = 0; s < count; ++s) {
      glm::dvec3 m[3](glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0));  // M_xx, M_xy, M_yy
      for (std::size_t i = 0; i < solid.weights.size(); ++i) {
        const int which[3] = {xx, xy, yy};
        for (int e = 0; e < 3; ++e) m[e] += solid.points[i] * r[(6 * i + which[e]) * count + s];
      }
      const double b = std::max(glm::length(m[0]), glm::length(m[2])) + glm::length(m[1]);
      k = std::max(k, std::isfinite(b) ? b : INFINITY);
    }
    out[face] = kCurvatureSafety * k;
  }
  return out;
}
}  // namespace

std::array<double, 6> face_curvature_bounds(const Solid& solid, const gl::StopToken& stop) {
  static detail::SolidMemo<std::array<double, 6>> memo;
  std::string key = detail::solid_key(solid);
  if (std::optional<std::array<double, 6>> found = memo.find(key)) return *found;
  const std::array<double, 6> k = sample(solid, stop);
  memo.put(std::move(key), k);
  return k;
}

}  // namespace tpps
