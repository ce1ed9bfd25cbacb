// The screen footprint (CPU): every pixel one of whose sub-pixel segments meets a box has its
// centre inside the footprint polygon; the polygon is not much larger than those pixels; and
// the planes polytope's corners are the solid's own.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "renderer/geometry/camera.h"
#include "renderer/geometry/solid_facts.h"
#include "renderer/geometry/solid_checks.h"
#include "renderer/scene/scene_json.h"
#include "renderer/geometry/screen_footprint.h"

namespace tpps {
namespace {

// Whether segment P→Q (t in [0, 1]) meets the box, in double (the slab test of solid_span).
bool segment_meets_box(const Segment& s, const glm::dvec3& lo, const glm::dvec3& hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double d = s.q[a] - s.p[a];
    if (d == 0.0) {
      if (s.p[a] < lo[a] || s.p[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - s.p[a]) / d, tb = (hi[a] - s.p[a]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

// Strictly inside a counter-clockwise convex polygon.
bool strictly_inside(const std::vector<glm::dvec2>& poly, glm::dvec2 p) {
  if (poly.size() < 3) return false;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) <= 0.0) return false;
  }
  return true;
}

double perimeter(const std::vector<glm::dvec2>& poly) {
  double sum = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) sum += glm::length(poly[(i + 1) % poly.size()] - poly[i]);
  return sum;
}

std::vector<glm::dvec3> box_corners(const glm::dvec3& lo, const glm::dvec3& hi) { return Bounds{lo, hi}.corners(); }

ResolvedCamera random_camera(std::mt19937& rng, bool orthographic) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ResolvedCamera cam;
  cam.projection = orthographic ? Projection::Orthographic : Projection::Perspective;
  cam.width = 40 + static_cast<int>(rng() % 50);
  cam.height = 30 + static_cast<int>(rng() % 50);
  cam.eye = 6.0 * glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
  cam.forward = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)) * 0.3 - cam.eye / 6.0);
  cam.right = glm::normalize(glm::cross(cam.forward, glm::dvec3(0, 1, 0)));
  cam.up = glm::cross(cam.right, cam.forward);
  cam.extent_y = orthographic ? 1.0 + 2.0 * std::abs(unit(rng)) : 0.2 + 0.5 * std::abs(unit(rng));
  cam.extent_x = cam.extent_y * cam.width / cam.height;
  cam.far = 20.0;
  return cam;
}

TEST(ScreenFootprint, HoldsEveryPixelWhoseSamplesMeetTheBoxes) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double subs[] = {0.0, 0.125, 0.5, 0.875, 0.9999};  // sample positions inside a pixel
  int polygons = 0, whole_image = 0;
  for (int trial = 0; trial < 120; ++trial) {
    ResolvedCamera cam = random_camera(rng, trial % 3 == 0);
    std::vector<std::pair<glm::dvec3, glm::dvec3>> boxes;
    std::vector<std::vector<glm::dvec3>> shapes;
    for (int b = 0; b < 1 + trial % 3; ++b) {
      glm::dvec3 c(unit(rng), unit(rng), unit(rng)), half(0.05 + 0.6 * std::abs(unit(rng)), 0.05 + 0.6 * std::abs(unit(rng)),
                                                             trial % 7 == 0 ? 0.0 : 0.05 + 0.6 * std::abs(unit(rng)));
      boxes.emplace_back(c - half, c + half);
      shapes.push_back(box_corners(c - half, c + half));
    }
    std::optional<ScreenFootprint> fp = screen_footprint(cam, shapes);
    if (!fp) {
      ++whole_image;
      continue;
    }
    ++polygons;
    EXPECT_LE(fp->polygon.size(), std::size_t(ScreenFootprint::kMaxFootprintCorners));
    int hit_pixels = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        bool hit = false;
        for (double dy : subs)
          for (double dx : subs) {
            const Segment s = pixel_segment(cam, x, y, dx, dy);
            for (const auto& [lo, hi] : boxes) hit = hit || segment_meets_box(s, lo, hi);
          }
        if (!hit) continue;
        ++hit_pixels;
        const int gl_y = cam.height - 1 - y;
        ASSERT_TRUE(strictly_inside(fp->polygon, {x + 0.5, gl_y + 0.5})) << "trial " << trial << " pixel " << x << "," << y;
        ASSERT_TRUE(x >= fp->rect.x && x < fp->rect.x + fp->rect.width && gl_y >= fp->rect.y &&
                    gl_y < fp->rect.y + fp->rect.height) << "trial " << trial;
      }
    // One box: not much more than those pixels, a rim of about a pixel and a half around
    // them (several boxes share one convex polygon, which spans the gaps between them).
    if (boxes.size() == 1) EXPECT_LE(fp->area(), hit_pixels + 3.0 * perimeter(fp->polygon) + 16.0) << "trial " << trial;
  }
  EXPECT_GT(polygons, 80);  // most cameras see the boxes in front of them
}

TEST(ScreenFootprint, OffScreenIsEmptyAndBehindTheEyeIsTheWholeImage) {
  ResolvedCamera cam;  // eye at the origin looking down -z, 90 degrees across
  cam.width = cam.height = 64;
  cam.extent_x = cam.extent_y = 1.0;
  std::optional<ScreenFootprint> off = screen_footprint(cam, {box_corners({10, -1, -5}, {12, 1, -4})});
  ASSERT_TRUE(off.has_value());
  EXPECT_TRUE(off->polygon.empty());
  EXPECT_TRUE(off->rect.empty());
  EXPECT_FALSE(screen_footprint(cam, {box_corners({-1, -1, -1}, {1, 1, 1})}).has_value());  // holds the eye
  std::optional<ScreenFootprint> centre = screen_footprint(cam, {box_corners({-0.1, -0.1, -2.1}, {0.1, 0.1, -1.9})});
  ASSERT_TRUE(centre.has_value());
  EXPECT_GT(centre->rect.width, 2);
  EXPECT_LT(centre->rect.width, 12);  // about 0.1 / 1.9 of the 32-pixel half width, each side
}

TEST(PolytopeCorners, TetrahedronCornersAreItsPoints) {
  Solid tet = parse_solid(nlohmann::json::parse(
      R"({"preset": "tetrahedron", "points": {"A": [0,0,0], "B": [3,5,0], "C": [8,3,0], "D": [4,2,7]}})"), "solid", 0);
  FaceAnalysis faces = solid_facts(tet, false).faces;
  ASSERT_TRUE(faces.convex_faceted);
  Bounds box;
  box.lo = {-0.1, -0.1, -0.1};
  box.hi = {8.1, 5.1, 7.1};
  std::vector<glm::dvec3> corners = polytope_corners(faces.planes, box);
  for (const glm::dvec3& p : tet.points) {
    bool found = false;
    for (const glm::dvec3& c : corners) found = found || glm::length(c - p) < 1e-9;
    EXPECT_TRUE(found) << p.x << " " << p.y << " " << p.z;
  }
  for (const glm::dvec3& c : corners) {
    bool is_point = false;
    for (const glm::dvec3& p : tet.points) is_point = is_point || glm::length(c - p) < 1e-9;
    EXPECT_TRUE(is_point) << c.x << " " << c.y << " " << c.z;
  }
  // A box that cuts the solid adds the cut's corners, and nothing outside the box.
  box.hi.z = 3.0;
  for (const glm::dvec3& c : polytope_corners(faces.planes, box)) EXPECT_LE(c.z, 3.0 + 1e-9);
}

}  // namespace
}  // namespace tpps
