#include "renderer/geometry/face_planes.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "renderer/geometry/certified_facts.h"
#include "renderer/geometry/solid_checks.h"
#include "renderer/geometry/solid_memo.h"

namespace tpps {

namespace {
constexpr int kGrid = 8;
constexpr double kTolerance = 1e-9;  // relative to the solid's size

std::string face_label(int face) {
  static const char* names[6] = {"u=0", "u=1", "v=0", "v=1", "w=0", "w=1"};
  return names[face];
}

// The (kGrid+1)^2 parameter points of face `face`, i outermost, then kGrid^2 points between
// them at the golden-ratio fraction (no periodic term vanishes on both sets).
void append_face_grid(int face, std::vector<glm::dvec3>& out) {
  const double c = face & 1;
  auto add = [&](double x, double y) {
    out.push_back(face < 2 ? glm::dvec3(c, x, y) : face < 4 ? glm::dvec3(x, c, y) : glm::dvec3(x, y, c));
  };
  for (int i = 0; i <= kGrid; ++i)
    for (int j = 0; j <= kGrid; ++j) add(double(i) / kGrid, double(j) / kGrid);
  constexpr double g = 0.3819660112501051;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) add((i + g) / kGrid, (j + g) / kGrid);
}
}  // namespace

namespace {
// Empty when the half-spaces of `planes` bound exactly the hull of the solid's corner images
// M({0,1}³) — every vertex of their intersection (within a box well beyond the bounds) is such
// a corner — else why not. Faces can lie on planes that leave the solid open (M = (4u(1−u), v,
// w) puts u=0 and u=1 on x = 0, and nothing bounds x ≤ 1): clipping against them is wrong.
std::string planes_bound_reason(const Solid& solid, const std::vector<FacePlane>& planes, const Bounds& bounds,
                                double size, const gl::StopToken& stop) {
  std::vector<glm::dvec3> cube;
  for (int i = 0; i < 8; ++i) cube.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const std::vector<glm::dvec3> corners = SolidSampler(solid).points(cube, stop);
  const glm::dvec3 grow(std::max(size, 1e-300));
  const std::vector<glm::dvec3> vertices = polytope_corners(planes, {bounds.lo - grow, bounds.hi + grow});
  if (vertices.empty()) return "the face planes enclose nothing";
  const double tol = 1e-6 * size;
  for (const glm::dvec3& v : vertices) {
    const bool at_corner = std::any_of(corners.begin(), corners.end(), [&](const glm::dvec3& c) {
      return glm::length(v - c) <= tol;
    });
    if (!at_corner)
      return "the face planes do not bound the solid (they meet at (" + std::to_string(v.x) + ", " +
             std::to_string(v.y) + ", " + std::to_string(v.z) + "), which is no corner of it)";
  }
  return "";
}

FaceAnalysis analyze(const Solid& solid, const Bounds& b, const gl::StopToken& stop) {
  FaceAnalysis a;
  const SolidEnclosure enclosure(solid);
  std::vector<glm::dvec3> uvw;
  for (int f = 0; f < 6; ++f) append_face_grid(f, uvw);
  const std::vector<glm::dvec3> m = SolidSampler(solid).points(uvw, stop);
  const std::size_t per_face = m.size() / 6;
  std::vector<glm::dvec3> samples[6];
  glm::dvec3 centroid(0.0);
  double size = 0.0;
  std::size_t n = 0;
  for (int f = 0; f < 6; ++f) {
    samples[f].assign(m.begin() + f * per_face, m.begin() + (f + 1) * per_face);
    for (const glm::dvec3& x : samples[f]) {
      centroid += x;
      ++n;
      size = std::max({size, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
    }
  }
  centroid /= double(n);
  size = std::max(size, glm::length(b.hi - b.lo));
  const double tol = kTolerance * size;

  for (int f = 0; f < 6; ++f) {
    const auto& s = samples[f];
    std::size_t i0 = 0, i1 = 0, i2 = 0;
    double best = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::size_t j = i + 1; j < s.size(); ++j)
        if (double d = glm::length(s[j] - s[i]); d > best) best = d, i0 = i, i1 = j;
    glm::dvec3 axis = best > tol ? (s[i1] - s[i0]) / best : glm::dvec3(0.0);
    double area = 0.0;
    for (std::size_t i = 0; i < s.size() && best > tol; ++i)
      if (double d = glm::length(glm::cross(axis, s[i] - s[i0])); d > area) area = d, i2 = i;
    if (best <= tol || area <= tol) {
      a.face_degenerate[f] = true;
      continue;
    }
    glm::dvec3 normal = glm::normalize(glm::cross(axis, s[i2] - s[i0]));
    double offset = glm::dot(normal, s[i0]);
    bool planar = std::all_of(s.begin(), s.end(), [&](const glm::dvec3& x) {
      return std::abs(glm::dot(normal, x) - offset) <= tol;
    });
    std::string why = "face " + face_label(f) + " is curved";
    if (planar) {  // the samples lie on the plane: is all of the face on it?
      const Certificate c = certify_on_plane(solid, enclosure, f, {f, normal, offset}, tol, stop);
      planar = c.verdict == BoundSearch::Verdict::Holds;
      if (c.verdict == BoundSearch::Verdict::Fails)
        why += " between its samples (it leaves its plane by " + c.detail + ")";
      else if (!planar)
        why = "face " + face_label(f) + " could not be certified flat (its distance to its plane is bounded by " +
              c.detail + " only)";
    }
    a.face_planar[f] = planar;
    if (!planar) {
      if (a.reason.empty()) a.reason = why;
      continue;
    }
    if (glm::dot(normal, centroid) > offset) normal = -normal, offset = -offset;  // outward
    a.planes.push_back({f, normal, offset});
  }
  if (a.reason.empty()) {
    for (const FacePlane& p : a.planes)
      for (int f = 0; f < 6 && a.reason.empty(); ++f)
        for (const glm::dvec3& x : samples[f])
          if (glm::dot(p.normal, x) - p.offset > tol) {
            a.reason = "the solid is not convex (face " + face_label(f) + " crosses the plane of face " +
                       face_label(p.face) + ")";
            break;
          }
  }
  // The samples lie inside every plane: does all of every face?
  for (const FacePlane& p : a.planes)
    for (int f = 0; f < 6 && a.reason.empty(); ++f) {
      if (f == p.face) continue;
      const Certificate c = certify_inside_plane(solid, enclosure, f, p, tol, stop);
      if (c.verdict == BoundSearch::Verdict::Fails)
        a.reason = "the solid is not convex (face " + face_label(f) + " crosses the plane of face " +
                   face_label(p.face) + " between the samples: by " + c.detail + ")";
      else if (c.verdict == BoundSearch::Verdict::Undecided)
        a.reason = "the solid could not be certified convex (face " + face_label(f) + " against the plane of face " +
                   face_label(p.face) + ": bound " + c.detail + ")";
    }
  if (a.reason.empty() && a.planes.size() < 4) a.reason = "fewer than 4 planar faces";
  if (a.reason.empty()) a.reason = planes_bound_reason(solid, a.planes, b, size, stop);
  a.convex_faceted = a.reason.empty();
  if (!a.convex_faceted) a.planes.clear();
  return a;
}
}  // namespace

FaceAnalysis analyze_faces(const Solid& solid, const Bounds& bounds, const gl::StopToken& stop) {
  count_sampling(SamplingKind::Faces);
  return analyze(solid, bounds, stop);
}

std::vector<glm::dvec3> polytope_corners(const std::vector<FacePlane>& planes, const Bounds& box) {
  std::vector<FacePlane> all = planes;
  for (int axis = 0; axis < 3; ++axis) {
    FacePlane high, low;
    high.normal[axis] = 1.0;
    high.offset = box.hi[axis];
    low.normal[axis] = -1.0;
    low.offset = -box.lo[axis];
    all.push_back(high);
    all.push_back(low);
  }
  const double size = std::max(glm::length(box.hi - box.lo), 1e-300);
  const double slack = kTolerance * size;
  std::vector<glm::dvec3> corners;
  const std::size_t n = all.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        const glm::dvec3 &a = all[i].normal, &b = all[j].normal, &c = all[k].normal;
        const glm::dvec3 bc = glm::cross(b, c), ca = glm::cross(c, a), ab = glm::cross(a, b);
        const double det = glm::dot(a, bc);
        if (!(std::abs(det) > 1e-12 * glm::length(a) * glm::length(b) * glm::length(c))) continue;
        const glm::dvec3 x = (all[i].offset * bc + all[j].offset * ca + all[k].offset * ab) / det;
        const bool inside = std::all_of(all.begin(), all.end(), [&](const FacePlane& p) {
          return glm::dot(p.normal, x) <= p.offset + slack * glm::length(p.normal);
        });
        if (inside) corners.push_back(x);
      }
  return corners;
}

}  // namespace tpps
