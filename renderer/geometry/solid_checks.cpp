#include "renderer/geometry/solid_checks.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <unordered_set>

#include <glm/geometric.hpp>

#include "renderer/core/error.h"
#include "renderer/geometry/certified_facts.h"

namespace tpps {

glm::dvec3 evaluate_point(const Solid& solid, double u, double v, double w) {
  glm::dvec3 m(0.0);
  for (std::size_t i = 0; i < solid.points.size(); ++i)
    m += solid.points[i] * expr::eval(*solid.weights[i], u, v, w);
  return m;
}

SolidSampler::SolidSampler(const Solid& solid) : solid_(solid) {
  for (const expr::NodePtr& f : solid.weights) slots_.push_back(tape_.add(f));
}

std::vector<double> SolidSampler::weights(const std::vector<glm::dvec3>& uvw, const gl::StopToken& stop) const {
  std::vector<double> u(uvw.size()), v(uvw.size()), w(uvw.size()), out;
  for (std::size_t i = 0; i < uvw.size(); ++i) u[i] = uvw[i].x, v[i] = uvw[i].y, w[i] = uvw[i].z;
  tape_.eval(u.data(), v.data(), w.data(), uvw.size(), slots_, out, stop);
  return out;
}

std::vector<glm::dvec3> SolidSampler::points(const std::vector<glm::dvec3>& uvw, const gl::StopToken& stop) const {
  const std::vector<double> f = weights(uvw, stop);
  std::vector<glm::dvec3> out(uvw.size(), glm::dvec3(0.0));
  for (std::size_t i = 0; i < uvw.size(); ++i)  // the sum in evaluate_point's order
    for (std::size_t k = 0; k < solid_.points.size(); ++k) out[i] += solid_.points[k] * f[k * uvw.size() + i];
  return out;
}

namespace {
constexpr int kGrid = 8;  // (kGrid+1)^3 parameter samples, corners and faces included

// The (n+1)^3 points (a/n, b/n, c/n), a outermost.
std::vector<glm::dvec3> cube_grid(int n) {
  std::vector<glm::dvec3> out;
  out.reserve(static_cast<std::size_t>(n + 1) * (n + 1) * (n + 1));
  for (int a = 0; a <= n; ++a)
    for (int b = 0; b <= n; ++b)
      for (int c = 0; c <= n; ++c) out.emplace_back(double(a) / n, double(b) / n, double(c) / n);
  return out;
}

// cube_grid(n) and, between its points, the n^3 points ((a + g)/n, (b + g)/n, (c + g)/n) with g
// the golden-ratio fraction 0.381966…: no dyadic or rational period (sin(8πu), u(1 − u)·…)
// vanishes on both sets, so features that the regular grid aliases away show up.
std::vector<glm::dvec3> cube_grid_staggered(int n) {
  std::vector<glm::dvec3> out = cube_grid(n);
  constexpr double g = 0.3819660112501051;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < n; ++c) out.emplace_back((a + g) / n, (b + g) / n, (c + g) / n);
  return out;
}

Bounds box_of(const std::vector<glm::dvec3>& points, std::size_t begin, std::size_t end) {
  Bounds b{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
  for (std::size_t i = begin; i < end; ++i) {
    b.lo = glm::min(b.lo, points[i]);
    b.hi = glm::max(b.hi, points[i]);
  }
  return b;
}

Bounds grown_solid_bounds(Bounds b) {
  // Relative only (an absolute term would swamp a solid 1e-12 in size): 5 % of each extent and
  // 1e-9 of the largest, for axes along which the solid is flat.
  const glm::dvec3 extent = b.hi - b.lo;
  const double size = std::max({extent.x, extent.y, extent.z, 1e-300});
  glm::dvec3 margin = 0.05 * extent + 1e-9 * size;
  b.lo -= margin;
  b.hi += margin;
  return b;
}

// Whether each weight is built from the others (the omitted one, "1 - the others", whose
// tree reaches another weight's root): it is counted after them and charged only what it adds.
std::vector<bool> composite_weights(const Solid& solid) {
  std::unordered_set<const expr::Node*> roots;
  for (const expr::NodePtr& f : solid.weights) roots.insert(f.get());
  std::vector<bool> out;
  for (const expr::NodePtr& f : solid.weights) {
    std::unordered_set<const expr::Node*> seen;  // each node visited once
    std::vector<const expr::Node*> todo;
    for (const expr::NodePtr& a : f->args) todo.push_back(a.get());
    bool composite = false;
    while (!todo.empty() && !composite) {
      const expr::Node* n = todo.back();
      todo.pop_back();
      if (!seen.insert(n).second) continue;
      composite = roots.count(n) > 0;
      for (const expr::NodePtr& a : n->args) todo.push_back(a.get());
    }
    out.push_back(composite);
  }
  return out;
}

// Counts the weights of `solid` in cost_order, adding them to `*scene_total` too (solids are
// sampled one by one, so their costs add up); throws for the first weight that brings the
// solid over kMaxSolidCost or the scene over kMaxSceneCost.
void add_weights_cost(const Solid& solid, const std::string& path, std::int64_t* scene_total) {
  const std::vector<bool> composite = composite_weights(solid);
  expr::Tape tape;
  for (bool built : {false, true})
    for (std::size_t i = 0; i < solid.weights.size(); ++i) {
      if (composite[i] != built) continue;
      const std::int64_t before = tape.cost();
      tape.add(solid.weights[i]);
      const std::int64_t own = tape.cost() - before;
      if (scene_total) *scene_total += own;
      if (built) continue;  // what the request wrote is charged, not "1 - the others"
      const std::string at = path + ".weights." + solid.point_names[i];
      if (tape.cost() > kMaxSolidCost)
        throw UserError(at, "expression too costly (" + std::to_string(own) + " operations" +
                                (own < tape.cost() ? ", " + std::to_string(tape.cost()) + " with this solid's other weights" : "") +
                                "; limit " + std::to_string(kMaxSolidCost) + " per solid); simplify it");
      if (scene_total && *scene_total > kMaxSceneCost)
        throw UserError(at, "expression too costly (" + std::to_string(own) + " operations, " +
                                std::to_string(*scene_total) + " with the weights before it in this request; limit " +
                                std::to_string(kMaxSceneCost) + " per request); simplify it");
    }
}
}  // namespace

std::int64_t weights_cost(const Solid& solid) {
  expr::Tape tape;
  for (const expr::NodePtr& f : solid.weights) tape.add(f);
  return tape.cost();
}

void check_weights_cost(const Solid& solid, const std::string& path) { add_weights_cost(solid, path, nullptr); }

void check_scene_cost(const std::vector<Solid>& solids, const std::string& path) {
  std::int64_t total = 0;
  for (std::size_t i = 0; i < solids.size(); ++i)
    add_weights_cost(solids[i], path + "[" + std::to_string(i) + "]", &total);
}

namespace {
// Throws when a constant subexpression of `node` (no u, v, w in it) lies beyond float32 range:
// the GPU methods evaluate the weights in float32, where it becomes ±inf and then NaN (0 · inf),
// and the solid would render as nothing.
void check_constants_fit_float(const expr::Node& node, const std::string& path) {
  for (const expr::NodePtr& arg : node.args) check_constants_fit_float(*arg, path);  // innermost first
  if (expr::is_constant(node)) {
    const double value = expr::eval(node, 0.0, 0.0, 0.0);
    if (!std::isfinite(value) || std::abs(value) > 3.4028234663852886e38) {
      char buf[96];
      std::snprintf(buf, sizeof buf, " = %g is beyond float32 range (|x| <= 3.4e38)", value);
      throw UserError(path, "the constant " + expr::to_string(node) + buf +
                                "; the GPU methods compute in float32: rewrite the weight without it");
    }
  }
}
}  // namespace

void check_weights_sum_to_one(const Solid& solid, const std::string& path, const gl::StopToken& stop) {
  check_weights_cost(solid, path);
  const std::vector<bool> derived = composite_weights(solid);  // "1 - the others": report the user's weight
  for (std::size_t k = 0; k < solid.weights.size(); ++k)
    if (!derived[k]) check_constants_fit_float(*solid.weights[k],
                              path + ".weights" + (k < solid.point_names.size() ? "." + solid.point_names[k] : ""));
  const std::vector<glm::dvec3> uvw = cube_grid_staggered(kGrid);
  const std::vector<double> f = SolidSampler(solid).weights(uvw, stop);
  double max_magnitude = 0.0;
  for (std::size_t i = 0; i < uvw.size(); ++i) {
    double sum = 0.0, magnitude = 0.0;
    for (std::size_t k = 0; k < solid.weights.size(); ++k) {
      const double x = f[k * uvw.size() + i];
      sum += x;
      magnitude += std::abs(x);
    }
    if (!std::isfinite(sum) || std::abs(sum - 1.0) > 1e-9 * std::max(1.0, magnitude)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "weights must sum to 1, but at (u,v,w) = (%g, %g, %g) they sum to %.17g",
                    uvw[i].x, uvw[i].y, uvw[i].z, sum);
      throw UserError(path + ".weights", buf);
    }
    max_magnitude = std::max(max_magnitude, magnitude);
  }
  // Between the samples: an interval search for a point where the sum leaves 1 (sums that are 1
  // by an identity intervals cannot see, sin² + cos², stay undecided and pass on the samples).
  const Certificate c = certify_weight_sum(SolidEnclosure(solid), 1e-9 * std::max(1.0, max_magnitude), stop);
  if (c.verdict == BoundSearch::Verdict::Fails)
    throw UserError(path + ".weights", "weights must sum to 1, but between the sample points the sum minus 1 is " +
                                           c.detail);
}

void check_points_span_3d(const Solid& solid, const std::string& path) {
  const auto& p = solid.points;
  if (p.size() < 4)
    throw UserError(path + ".points", "a solid needs at least 4 points spanning 3D, got " +
                                          std::to_string(p.size()));
  // Greedy: farthest pair, farthest from their line, farthest from their plane.
  std::size_t i0 = 0, i1 = 0;
  double best = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (double d = glm::length(p[j] - p[i]); d > best) best = d, i0 = i, i1 = j;
  const double diameter = best;
  std::size_t i2 = 0;
  best = 0.0;
  glm::dvec3 e1 = p[i1] - p[i0];
  for (std::size_t i = 0; i < p.size(); ++i)
    if (double a = glm::length(glm::cross(e1, p[i] - p[i0])); a > best) best = a, i2 = i;
  glm::dvec3 n = glm::cross(e1, p[i2] - p[i0]);
  double volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    volume = std::max(volume, std::abs(glm::dot(n, p[i] - p[i0])));
  if (!(diameter > 0.0) || !(volume > 1e-12 * diameter * diameter * diameter))
    throw UserError(path + ".points",
                    "points do not span 3D (they are coincident, collinear or coplanar); a "
                    "solid needs four points not on one plane");
}

namespace {
std::atomic<std::uint64_t> g_counts[3];
}  // namespace

void count_sampling(SamplingKind kind) { g_counts[static_cast<int>(kind)].fetch_add(1, std::memory_order_relaxed); }

std::uint64_t sampling_count(SamplingKind kind) { return g_counts[static_cast<int>(kind)].load(std::memory_order_relaxed); }

Bounds sampled_bounds(const Solid& solid, const gl::StopToken& stop) {
  count_sampling(SamplingKind::Bounds);
  const std::vector<glm::dvec3> m = SolidSampler(solid).points(cube_grid_staggered(16), stop);
  return grown_solid_bounds(box_of(m, 0, m.size()));
}

std::vector<Bounds> all_face_bounds(const Solid& solid, const Bounds& whole, const gl::StopToken& stop) {
  count_sampling(SamplingKind::FaceBounds);
  constexpr int n = 32;
  constexpr std::size_t per_face = (n + 1) * (n + 1);
  std::vector<glm::dvec3> uvw;  // each face's (n+1)^2 points
  for (int face = 0; face < 6; ++face) {
    const double c = face & 1;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double x = double(i) / n, y = double(j) / n;
        uvw.push_back(face < 2 ? glm::dvec3(c, x, y) : face < 4 ? glm::dvec3(x, c, y) : glm::dvec3(x, y, c));
      }
  }
  const std::vector<glm::dvec3> m = SolidSampler(solid).points(uvw, stop);
  std::vector<Bounds> out;
  for (int face = 0; face < 6; ++face) {
    Bounds b = box_of(m, face * per_face, (face + 1) * per_face);
    glm::dvec3 margin = 0.1 * (b.hi - b.lo) + 1e-6 * glm::length(whole.hi - whole.lo);
    b.lo -= margin;
    b.hi += margin;
    out.push_back(b);
  }
  return out;
}

}  // namespace tpps
