#include "renderer/geometry/face_patches.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <string>
#include <thread>

#include "renderer/expr/interval.h"
#include "renderer/expr/tape.h"
#include "renderer/geometry/solid_memo.h"

namespace tpps {

namespace {
using expr::Interval;
using expr::Op;
using Vec = std::array<Interval, 3>;

Interval add(Interval a, Interval b) { return expr::apply_interval(Op::Add, a, b); }
Interval sub(Interval a, Interval b) { return expr::apply_interval(Op::Sub, a, b); }
Interval mul(Interval a, Interval b) { return expr::apply_interval(Op::Mul, a, b); }
Vec add(const Vec& a, const Vec& b) { return {add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2])}; }
Vec negated(const Vec& v) { return {expr::negate(v[0]), expr::negate(v[1]), expr::negate(v[2])}; }
Interval dot(const Vec& a, const Vec& b) { return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2])); }
Vec cross(const Vec& a, const Vec& b) {
  return {sub(mul(a[1], b[2]), mul(a[2], b[1])), sub(mul(a[2], b[0]), mul(a[0], b[2])),
          sub(mul(a[0], b[1]), mul(a[1], b[0]))};
}

// An upper bound on the length of a vector whose coordinates lie in `v`.
double length_bound(const Vec& v) {
  double s = 0.0;
  for (const Interval& x : v) s += x.magnitude() * x.magnitude();
  return std::sqrt(s) * (1.0 + 1e-15);  // the rounding of the sum and the root, upward
}

bool finite(const Vec& v) {
  for (const Interval& x : v)
    if (x.is_empty() || !std::isfinite(x.lo) || !std::isfinite(x.hi)) return false;
  return true;
}

// The box as midpoint and radius: mid ± rad holds [lo, hi] (the radius rounded up).
void mid_rad(const Vec& v, glm::dvec3& mid, glm::dvec3& rad) {
  for (int c = 0; c < 3; ++c) {
    mid[c] = 0.5 * v[c].lo + 0.5 * v[c].hi;
    const double r = std::max(v[c].hi - mid[c], mid[c] - v[c].lo);
    rad[c] = std::nextafter(r, std::numeric_limits<double>::infinity());
  }
}

// The sign of n · in on all of the patch, by more than 1e-6 of the bound on |n|·|in|; 0 where
// not proved.
int side_sign(const Vec& n, const Vec& in) {
  const Interval side = dot(n, in);
  const double margin = 1e-6 * length_bound(n) * length_bound(in);
  return side.lo > margin ? 1 : side.hi < -margin ? -1 : 0;
}

// A vector field F vanishes on a border of the patch (its enclosure there, `on_border`, is
// below 1e-200 of the bound on its derivative across the border into the patch, `derivative`):
// F(s) = F(border) + s·∂F(ξ) with s > 0 the distance from the border, so off the border F has
// the direction of a vector of `derivative`'s enclosure, the border's rounding aside. That
// rounding (its enclosure, ~1e-320 for an exact zero) matters only closer to the border than
// 1e-200 / 1e-6 of the patch's width, a strip narrower than float32's smallest value: the
// fragment stage has no parameter there other than the border itself.
bool vanishes(const Vec& on_border, const Vec& derivative) {
  if (!finite(on_border) || !finite(derivative)) return false;
  return length_bound(on_border) <= 1e-200 * length_bound(derivative);
}

// Second-derivative pairs (a, b) of (u, v, w), a ≤ b; index of (a, b) in this list.
constexpr int kPairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
int pair_index(int a, int b) {
  if (a > b) std::swap(a, b);
  for (int i = 0; i < 6; ++i)
    if (kPairs[i][0] == a && kPairs[i][1] == b) return i;
  return -1;
}

// Slots per weight on the tape: the weight, its three first derivatives, its six second ones.
constexpr int kSlots = 10;

std::shared_ptr<const FacePatches> enclose(const Solid& solid, const gl::StopToken& stop) {
  expr::Tape tape;
  std::vector<int> slots;
  for (const expr::NodePtr& f : solid.weights) {
    const expr::NodePtr d[3] = {expr::derivative(f, 0), expr::derivative(f, 1), expr::derivative(f, 2)};
    slots.push_back(tape.add(f));
    for (const expr::NodePtr& di : d) slots.push_back(tape.add(di));
    for (const auto& p : kPairs) slots.push_back(tape.add(expr::derivative(d[p[0]], p[1])));
  }
  // The second derivatives are taken with the points about their centroid (the second
  // derivatives of weights that sum to 1 sum to 0), which keeps their enclosures tight.
  glm::dvec3 centroid(0.0);
  for (const glm::dvec3& p : solid.points) centroid += p / double(solid.points.size());
  std::vector<Vec> point, arm;
  for (const glm::dvec3& p : solid.points) {
    Vec a, b;
    for (int c = 0; c < 3; ++c) {
      a[c] = Interval::point(p[c]);
      b[c] = sub(Interval::point(p[c]), Interval::point(centroid[c]));
    }
    point.push_back(a);
    arm.push_back(b);
  }
  // Σ_w coeff_w · f_w(slot k of weight w), per coordinate.
  auto sum = [&](const std::vector<Vec>& coeff, int k, const std::vector<Interval>& regs) {
    Vec s{Interval::point(0.0), Interval::point(0.0), Interval::point(0.0)};
    for (std::size_t w = 0; w < coeff.size(); ++w)
      for (int c = 0; c < 3; ++c)
        s[c] = add(s[c], mul(coeff[w][c], regs[static_cast<std::size_t>(slots[kSlots * w + k])]));
    return s;
  };
  // The border certificate below needs n and M_in continuously differentiable across the
  // border: a weight with a kink (abs, min, max, sign) has first derivatives that jump where
  // the symbolic second derivatives do not say.
  bool smooth = true;
  for (const expr::NodePtr& f : solid.weights) smooth = smooth && !expr::has_kinks(*f);
  auto out = std::make_shared<FacePatches>();
  auto enclose_face = [&](int face) {
    std::vector<Interval> regs;
    const int fixed = face / 2, ax = face < 2 ? 1 : 0, ay = face < 4 ? 2 : 1;
    const int xx = 4 + pair_index(ax, ax), xy = 4 + pair_index(ax, ay), yy = 4 + pair_index(ay, ay);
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
        const glm::dvec3 bend(length_bound(sum(arm, xx, regs)), length_bound(sum(arm, xy, regs)),
                              length_bound(sum(arm, yy, regs)));
        for (int c = 0; c < 3; ++c) e.bend[c] = std::isfinite(bend[c]) ? bend[c] : INFINITY;
        const Vec m = sum(point, 0, regs), a = sum(point, 1 + ax, regs), b = sum(point, 1 + ay, regs);
        // Signed into the solid: the face at 1 has the solid toward lower values.
        auto into_solid = [&](const Vec& v) { return face & 1 ? negated(v) : v; };
        const Vec in = into_solid(sum(point, 1 + fixed, regs));
        Vec n = cross(a, b);
        if (!defined || !finite(m) || !finite(n) || !finite(in)) {  // side 0: nothing proved
          e.point_rad = e.normal_rad = glm::dvec3(INFINITY);
          continue;
        }
        e.side = side_sign(n, in);
        // A patch along the face's border where n or M_in vanishes (an axis, a pole, a
        // face's apex): the sign of each, off the border, is that of its derivative across it.
        for (int border = 0; border < 4 && e.side == 0 && smooth; ++border) {
          const int across = border < 2 ? ax : ay;  // the parameter the border fixes
          const int index = border < 2 ? i : j;
          const bool high = border & 1;  // the border at 1 (the first patch's at 0)
          if (index != (high ? kPatchGrid - 1 : 0)) continue;
          Interval edge[3] = {box[0], box[1], box[2]};
          edge[across] = Interval::point(high ? 1.0 : 0.0);
          std::vector<Interval> edge_regs;
          if (!tape.eval_box(edge, edge_regs)) continue;
          const Vec in_edge = sum(point, 1 + fixed, edge_regs);
          const Vec n_edge = cross(sum(point, 1 + ax, edge_regs), sum(point, 1 + ay, edge_regs));
          // Toward the patch from the border: +d/d(across) at 0, -d/d(across) at 1.
          auto inward = [&](const Vec& v) { return high ? negated(v) : v; };
          // The points themselves, not their arms about the centroid: the arms' second
          // derivatives equal these only where the weights sum to 1 exactly, which a sign proof
          // should not assume.
          const Vec a_t = sum(point, 4 + pair_index(ax, across), regs), b_t = sum(point, 4 + pair_index(ay, across), regs);
          const Vec n_t = inward(add(cross(a_t, b), cross(a, b_t)));  // ∂n across, into the patch
          const Vec in_t = inward(into_solid(sum(point, 4 + pair_index(fixed, across), regs)));
          Vec n_sign = n, in_sign = in;
          if (vanishes(n_edge, n_t)) n_sign = n_t;
          if (vanishes(in_edge, in_t)) in_sign = in_t;
          if (!finite(n_sign) || !finite(in_sign)) continue;
          e.side = side_sign(n_sign, in_sign);
          if (e.side != 0) n = n_sign;
        }
        mid_rad(m, e.point_mid, e.point_rad);
        mid_rad(n, e.normal_mid, e.normal_rad);
      }
  };
  // The six faces are independent (the tape is only read, each face writes its own patches):
  // they are enclosed on up to one thread per core, the first on this one. Serially a curved
  // example's faces took 12-17 ms, which a server's first request of a solid waits for.
  const int workers = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 6);
  std::atomic<int> next_face{0};
  auto work = [&] {
    try {
      for (int face; (face = next_face++) < 6;) {
        gl::throw_if_stopped(stop);
        enclose_face(face);
      }
    } catch (...) {
      next_face = 6;  // the other threads stop after their current face
      throw;
    }
  };
  std::vector<std::future<void>> helpers;
  for (int k = 1; k < workers; ++k) helpers.push_back(std::async(std::launch::async, work));
  std::exception_ptr error;
  try {
    work();
  } catch (...) {
    error = std::current_exception();
  }
  for (std::future<void>& helper : helpers) try {
      helper.get();
    } catch (...) {
      if (!error) error = std::current_exception();
    }
  if (error) std::rethrow_exception(error);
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
