// Per-face roots of M(face; x, y) = P + t·(Q − P): the bilinear closed form and the general
// grid-seeded Newton (curvilinear reference internals).
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/geometry/solid_facts.h"
#include "renderer/reference/reference_detail.h"

namespace tpps::reference::detail {

namespace {
constexpr int kBlock = 4;              // cells per side of a culling block
constexpr int kNewtonIterations = 60;  // per seed
constexpr double kBilinearTol = 1e-10; // second derivatives / interpolation error, × scale
constexpr double kDuplicateParam = 1e-6;

/// Does the segment P + t·D, t ∈ [−e, 1+e], meet the box [lo, hi]?
bool segment_meets_box(const glm::dvec3& p, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi) {
  double t0 = -kRangeTol, t1 = 1.0 + kRangeTol;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (p[k] < lo[k] || p[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - p[k]) / d[k], b = (hi[k] - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

/// Real roots of qa·s² + qb·s + qc = 0 (a double root once), the stable formula; a slightly
/// negative discriminant (rounding of a tangent contact) counts as zero.
int solve_quadratic(double qa, double qb, double qc, double (&s)[2]) {
  if (qa == 0.0) {
    if (qb == 0.0) return 0;
    s[0] = -qc / qb;
    return 1;
  }
  double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0.0) {
    if (disc < -1e-12 * (qb * qb + 4.0 * std::abs(qa * qc))) return 0;
    disc = 0.0;
  }
  const double sq = std::sqrt(disc);
  const double q = -0.5 * (qb + (qb >= 0.0 ? sq : -sq));
  if (q == 0.0) {  // qb = 0, disc = 0 → qc = 0: double root at 0
    s[0] = 0.0;
    return 1;
  }
  s[0] = q / qa;
  s[1] = qc / q;
  if (disc == 0.0) return 1;
  if (s[0] > s[1]) std::swap(s[0], s[1]);
  return 2;
}

void add_unique(std::vector<Root>& roots, std::size_t first, const Root& r, double t_tol) {
  for (std::size_t i = first; i < roots.size(); ++i) {
    Root& o = roots[i];
    if (o.face != r.face) continue;
    const bool same_param = std::abs(o.x - r.x) <= kDuplicateParam && std::abs(o.y - r.y) <= kDuplicateParam;
    if (same_param || std::abs(o.t - r.t) <= t_tol) {
      if (r.residual < o.residual) o = r;
      return;
    }
  }
  roots.push_back(r);
}
}  // namespace

FaceSet::FaceSet(const SolidEval& eval, const ReferenceOptions& options, double scale) : eval_(eval) {
  const FaceAnalysis analysis = solid_facts(eval.solid(), false).faces;
  const int n = std::clamp(options.grid, 1, 1024);
  for (int f = 0; f < 6; ++f) {
    for (int k = 0; k < 4; ++k) corner_[f][k] = eval_.point(face_uvw(f, k & 1, k >> 1));
    if (analysis.face_degenerate[f]) {
      kind_[f] = Kind::Degenerate;
      continue;
    }
    int ax = 0, ay = 0;
    face_axes(f, ax, ay);
    bool bilinear = !options.force_general;
    const glm::dvec3 a = corner_[f][0], b = corner_[f][1] - a, c = corner_[f][2] - a,
                     d = corner_[f][3] - corner_[f][1] - corner_[f][2] + a;
    constexpr int kCheck = 6;
    for (int i = 0; i < kCheck && bilinear; ++i)
      for (int j = 0; j < kCheck && bilinear; ++j) {
        // Off-grid points (no rational of small denominator), corners' neighbourhoods too.
        const double x = (i + 0.3819660112501051) / kCheck, y = (j + 0.6180339887498949) / kCheck;
        const glm::dvec3 uvw = face_uvw(f, x, y);
        const glm::dvec3 interp = a + b * x + c * y + d * (x * y);
        const double tol = kBilinearTol * scale;
        const double e = std::max({glm::length(eval_.second(uvw, ax)), glm::length(eval_.second(uvw, ay)),
                                   glm::length(eval_.point(uvw) - interp)});
        if (!(e <= tol)) bilinear = false;
      }
    if (bilinear) {
      kind_[f] = Kind::Bilinear;
      continue;
    }
    kind_[f] = Kind::General;
    General& g = general_[f];
    g.n = n;
    const int ns = 2 * n + 1;
    std::vector<glm::dvec3> samples(static_cast<std::size_t>(ns) * ns);
    for (int j = 0; j < ns; ++j)
      for (int i = 0; i < ns; ++i)
        samples[i + ns * j] = eval_.point(face_uvw(f, double(i) / (2 * n), double(j) / (2 * n)));
    g.cells.resize(static_cast<std::size_t>(n) * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        auto at = [&](int di, int dj) { return samples[(2 * i + di) + ns * (2 * j + dj)]; };
        glm::dvec3 lo(INFINITY), hi(-INFINITY);
        for (int dj = 0; dj < 3; ++dj)
          for (int di = 0; di < 3; ++di) {
            lo = glm::min(lo, at(di, dj));
            hi = glm::max(hi, at(di, dj));
          }
        const glm::dvec3 c00 = at(0, 0), c10 = at(2, 0), c01 = at(0, 2), c11 = at(2, 2);
        double dev = 0.0;
        for (int dj = 0; dj < 3; ++dj)
          for (int di = 0; di < 3; ++di) {
            const double x = di / 2.0, y = dj / 2.0;
            const glm::dvec3 bl = c00 * ((1 - x) * (1 - y)) + c10 * (x * (1 - y)) + c01 * ((1 - x) * y) + c11 * (x * y);
            dev = std::max(dev, glm::length(at(di, dj) - bl));
          }
        double margin = dev + 0.05 * glm::length(hi - lo) + 1e-9 * scale;
        if (!std::isfinite(margin)) {  // a non-finite sample: never cull this cell
          lo = glm::dvec3(-INFINITY);
          hi = glm::dvec3(INFINITY);
          margin = 0.0;
        }
        g.cells[i + n * j] = {lo - margin, hi + margin};
      }
    g.nb = (n + kBlock - 1) / kBlock;
    g.blocks.assign(static_cast<std::size_t>(g.nb) * g.nb, Cell{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)});
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Cell& blk = g.blocks[i / kBlock + g.nb * (j / kBlock)];
        blk.lo = glm::min(blk.lo, g.cells[i + n * j].lo);
        blk.hi = glm::max(blk.hi, g.cells[i + n * j].hi);
      }
  }
}

bool FaceSet::newton_face(int face, const Segment& s, double x0, double y0, double tol, Root& root,
                          int& iterations) const {
  int ax = 0, ay = 0;
  face_axes(face, ax, ay);
  bool need[3] = {false, false, false};
  need[ax] = need[ay] = true;
  const glm::dvec3 D = s.q - s.p;
  auto f = [&](const glm::dvec3& z, glm::dvec3& r, glm::dmat3& J) {
    glm::dvec3 d[3];
    r = eval_.point_jacobian(face_uvw(face, z.x, z.y), d, need) - (s.p + z.z * D);
    J = glm::dmat3(d[ax], d[ay], -D);
    return std::isfinite(r.x + r.y + r.z) && std::isfinite(J[0][0] + J[0][1] + J[0][2] + J[1][0] + J[1][1] + J[1][2]);
  };
  const double dd = glm::dot(D, D);
  const glm::dvec3 m0 = eval_.point(face_uvw(face, x0, y0));
  const double t0 = dd > 0.0 ? std::clamp(glm::dot(m0 - s.p, D) / dd, 0.0, 1.0) : 0.0;
  const SolveResult res =
      solve3(f, glm::dvec3(x0, y0, t0), glm::dvec3(0.0, 0.0, -0.5), glm::dvec3(1.0, 1.0, 1.5), tol, kNewtonIterations, 0.0);
  iterations += res.iterations;
  if (!res.converged || res.z.z < -kRangeTol || res.z.z > 1.0 + kRangeTol) return false;
  root = {face, res.z.x, res.z.y, std::clamp(res.z.z, 0.0, 1.0), res.residual};
  return true;
}

void FaceSet::bilinear_roots(int face, const Segment& s, double scale, std::vector<Root>& out,
                             int& iterations) const {
  const glm::dvec3 D = s.q - s.p;
  const double len = glm::length(D);
  const glm::dvec3 dir = D / len;
  // Two unit directions ⊥ D.
  const glm::dvec3 ad = glm::abs(dir);
  const glm::dvec3 axis = ad.x <= ad.y && ad.x <= ad.z ? glm::dvec3(1, 0, 0)
                          : ad.y <= ad.z               ? glm::dvec3(0, 1, 0)
                                                       : glm::dvec3(0, 0, 1);
  const glm::dvec3 n1 = glm::normalize(glm::cross(dir, axis));
  const glm::dvec3 n2 = glm::cross(dir, n1);
  const glm::dvec3* c = corner_[face];
  const glm::dvec3 a = c[0] - s.p, b = c[1] - c[0], cc = c[2] - c[0], d = c[3] - c[1] - c[2] + c[0];
  // A_k + B_k x + C_k y + D_k x y = 0, k = 1, 2.
  const double A[2] = {glm::dot(a, n1), glm::dot(a, n2)}, B[2] = {glm::dot(b, n1), glm::dot(b, n2)},
               C[2] = {glm::dot(cc, n1), glm::dot(cc, n2)}, E[2] = {glm::dot(d, n1), glm::dot(d, n2)};
  double mag = 0.0;
  for (int k = 0; k < 2; ++k) mag = std::max({mag, std::abs(A[k]), std::abs(B[k]), std::abs(C[k]), std::abs(E[k])});
  if (!(mag > 0.0)) return;
  const double degenerate = 1e-14 * mag * mag;
  const double tol = kResidualTol * scale;
  const double t_tol = kMergeTol * scale / len;
  const std::size_t first = out.size();

  auto accept = [&](double x, double y) {
    if (!(x >= -kRangeTol && x <= 1.0 + kRangeTol && y >= -kRangeTol && y <= 1.0 + kRangeTol)) return;
    x = std::clamp(x, 0.0, 1.0);
    y = std::clamp(y, 0.0, 1.0);
    // t by projection onto the segment, then two Newton steps on the true map.
    const glm::dvec3 m = eval_.point(face_uvw(face, x, y));
    double t = glm::dot(m - s.p, D) / (len * len);
    Root r{face, x, y, t, glm::length(m - (s.p + t * D))};
    int ax = 0, ay = 0;
    face_axes(face, ax, ay);
    bool need[3] = {false, false, false};
    need[ax] = need[ay] = true;
    auto f = [&](const glm::dvec3& z, glm::dvec3& res, glm::dmat3& J) {
      glm::dvec3 dm[3];
      res = eval_.point_jacobian(face_uvw(face, z.x, z.y), dm, need) - (s.p + z.z * D);
      J = glm::dmat3(dm[ax], dm[ay], -D);
      return std::isfinite(res.x + res.y + res.z);
    };
    const SolveResult p = solve3(f, glm::dvec3(x, y, t), glm::dvec3(0.0, 0.0, -0.5), glm::dvec3(1.0, 1.0, 1.5),
                                 tol, 3, 0.0);
    iterations += p.iterations;
    if (p.residual < r.residual) r = {face, p.z.x, p.z.y, p.z.z, p.residual};
    if (!(r.residual <= tol) || r.t < -kRangeTol || r.t > 1.0 + kRangeTol) return;
    r.t = std::clamp(r.t, 0.0, 1.0);
    add_unique(out, first, r, t_tol);
  };
  // The other parameter from one equation (the better-conditioned one); when both
  // denominators vanish the isoline is parallel to the ray: try its ends.
  auto other = [&](double s0, bool x_known) {
    const double* K = x_known ? B : C;  // coefficient of the known parameter
    const double* L = x_known ? C : B;  // coefficient of the unknown one
    const double den0 = L[0] + E[0] * s0, den1 = L[1] + E[1] * s0;
    const int k = std::abs(den0) >= std::abs(den1) ? 0 : 1;
    const double den = k == 0 ? den0 : den1;
    if (std::abs(den) > 1e-12 * mag) {
      const double o = -(A[k] + K[k] * s0) / den;
      x_known ? accept(s0, o) : accept(o, s0);
    } else if (x_known) {
      accept(s0, 0.0);
      accept(s0, 1.0);
    } else {
      accept(0.0, s0);
      accept(1.0, s0);
    }
  };
  // Quadratic in x: (A1 + B1 x)(C2 + D2 x) − (A2 + B2 x)(C1 + D1 x) = 0.
  const double xa = B[0] * E[1] - B[1] * E[0];
  const double xb = A[0] * E[1] - A[1] * E[0] + B[0] * C[1] - B[1] * C[0];
  const double xc = A[0] * C[1] - A[1] * C[0];
  double roots[2];
  if (std::max({std::abs(xa), std::abs(xb), std::abs(xc)}) > degenerate) {
    const int nr = solve_quadratic(xa, xb, xc, roots);
    for (int i = 0; i < nr; ++i) other(roots[i], true);
    return;
  }
  // Quadratic in y (x and y swapped).
  const double ya = C[0] * E[1] - C[1] * E[0];
  const double yb = A[0] * E[1] - A[1] * E[0] + C[0] * B[1] - C[1] * B[0];
  const double yc = A[0] * B[1] - A[1] * B[0];
  if (std::max({std::abs(ya), std::abs(yb), std::abs(yc)}) > degenerate) {
    const int nr = solve_quadratic(ya, yb, yc, roots);
    for (int i = 0; i < nr; ++i) other(roots[i], false);
  }
  // Both identically zero: the segment lies in the surface; its ends on the face's edges
  // are roots of the neighbouring faces.
}

void FaceSet::general_roots(int face, const Segment& s, double scale, std::vector<Root>& out,
                            int& iterations) const {
  const General& g = general_[face];
  const glm::dvec3 D = s.q - s.p;
  const double tol = kResidualTol * scale;
  const double t_tol = kMergeTol * scale / glm::length(D);
  const std::size_t first = out.size();
  const int n = g.n;
  for (int bj = 0; bj < g.nb; ++bj)
    for (int bi = 0; bi < g.nb; ++bi) {
      const Cell& blk = g.blocks[bi + g.nb * bj];
      if (!segment_meets_box(s.p, D, blk.lo, blk.hi)) continue;
      for (int j = bj * kBlock; j < std::min(n, (bj + 1) * kBlock); ++j)
        for (int i = bi * kBlock; i < std::min(n, (bi + 1) * kBlock); ++i) {
          const Cell& cell = g.cells[i + n * j];
          if (!segment_meets_box(s.p, D, cell.lo, cell.hi)) continue;
          Root r;
          const double h = 1.0 / n;
          bool in_cell = false;
          if (newton_face(face, s, (i + 0.5) * h, (j + 0.5) * h, tol, r, iterations)) {
            add_unique(out, first, r, t_tol);
            in_cell = std::abs(r.x - (i + 0.5) * h) <= h && std::abs(r.y - (j + 0.5) * h) <= h;
          }
          if (in_cell) continue;
          for (int q = 0; q < 4; ++q)
            if (newton_face(face, s, (i + 0.25 + 0.5 * (q & 1)) * h, (j + 0.25 + 0.5 * (q >> 1)) * h, tol, r,
                            iterations))
              add_unique(out, first, r, t_tol);
        }
    }
}

void FaceSet::roots(const Segment& s, double scale, std::vector<Root>& out, int& iterations) const {
  for (int f = 0; f < 6; ++f) {
    if (kind_[f] == Kind::Bilinear)
      bilinear_roots(f, s, scale, out, iterations);
    else if (kind_[f] == Kind::General)
      general_roots(f, s, scale, out, iterations);
  }
}

glm::dvec3 FaceSet::normal(int face, double x, double y) const {
  int ax = 0, ay = 0;
  face_axes(face, ax, ay);
  bool need[3] = {false, false, false};
  need[ax] = need[ay] = true;
  // At a collapsed point of the face (a cone's apex) step toward the face centre.
  for (int k = 0; k < 4; ++k) {
    const double f = k == 0 ? 0.0 : std::pow(10.0, -8 + 2 * k);
    const double xs = x + f * (0.5 - x), ys = y + f * (0.5 - y);
    glm::dvec3 d[3];
    eval_.point_jacobian(face_uvw(face, xs, ys), d, need);
    const glm::dvec3 nrm = glm::cross(d[ax], d[ay]);
    const double l = glm::length(nrm);
    const double ref = glm::length(d[ax]) * glm::length(d[ay]);
    if (l > 1e-10 * ref && l > 0.0 && std::isfinite(l)) return nrm / l;
  }
  return glm::dvec3(0.0);
}

}  // namespace tpps::reference::detail
