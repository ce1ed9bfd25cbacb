#include "renderer/accuracy/stability_families.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include <glm/geometric.hpp>

#include "renderer/oracle/polytope.h"
#include "renderer/scene/presets.h"

namespace tpps {

Solid make_preset_solid(const std::string& name, const std::vector<glm::dvec3>& points) {
  const Preset* preset = find_preset(name);
  Solid s;
  s.preset = name;
  s.point_names = preset->point_names;
  s.points = points;
  for (const std::string& w : preset->weights) s.weights.push_back(expr::parse(w));
  return s;
}

namespace {
using Rng = std::mt19937_64;
const char* const kPresets[4] = {"tetrahedron", "prism", "pyramid", "parallelepiped"};

// Coordinates k/8 in [-4, 4]: sums and small dyadic multiples stay exact in double.
glm::dvec3 dyadic(Rng& rng, int range = 32) {
  std::uniform_int_distribution<int> k(-range, range);
  return {k(rng) / 8.0, k(rng) / 8.0, k(rng) / 8.0};
}
double dyadic_fraction(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng) / 16.0; }
glm::dvec3 unit(Rng& rng) {
  std::normal_distribution<double> n;
  glm::dvec3 v(n(rng), n(rng), n(rng));
  return glm::length(v) > 1e-6 ? glm::normalize(v) : glm::dvec3(1, 0, 0);
}

// A well-shaped random solid: A, B, C, D with volume well away from zero.
Solid random_solid(Rng& rng, const std::string& preset) {
  for (;;) {
    std::vector<glm::dvec3> p = {dyadic(rng), dyadic(rng), dyadic(rng), dyadic(rng)};
    const double volume = std::abs(glm::dot(p[1] - p[0], glm::cross(p[2] - p[0], p[3] - p[0])));
    double longest = 0.0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) longest = std::max(longest, glm::length(p[i] - p[j]));
    if (longest > 1.0 && volume > 0.15 * longest * longest * longest) return make_preset_solid(preset, p);
  }
}

struct Geometry {
  const Solid& solid;
  Polytope poly;
  glm::dvec3 centre{0.0};
  double radius = 0.0;
  explicit Geometry(const Solid& s) : solid(s), poly(solid_polytope(s, "")) {
    for (const glm::dvec3& v : poly.vertices) centre += v;
    centre /= static_cast<double>(poly.vertices.size());
    for (const glm::dvec3& v : poly.vertices) radius = std::max(radius, glm::length(v - centre));
  }
};

// A segment through X exactly: X ± a dyadic offset of about 3 radii (exact in double).
Segment through(Rng& rng, const glm::dvec3& x, double radius) {
  glm::dvec3 o;
  do o = dyadic(rng, 64); while (glm::length(o) < 2.0);
  o *= std::exp2(std::ceil(std::log2(3.0 * radius / glm::length(o))));
  return {x + o, x - o};
}

// Generic: from a point on a sphere of 3 radii through a random point of the bounding box.
Segment generic(Rng& rng, const Geometry& g) {
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::dvec3& v : g.poly.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const glm::dvec3 target = lo + glm::dvec3(u(rng), u(rng), u(rng)) * (hi - lo);
  const glm::dvec3 p = g.centre + 3.0 * g.radius * unit(rng);
  return {p, p + 2.0 * (target - p)};
}

glm::dvec3 vertex_normal(const Geometry& g, int vertex) {
  glm::dvec3 n(0.0);
  for (const PolytopeFacet& f : g.poly.facets)
    if (std::find(f.vertices.begin(), f.vertices.end(), vertex) != f.vertices.end()) n += f.normal;
  return glm::normalize(n);
}

// A segment perpendicular to vertex V's outward normal o, through a point at delta from V:
// outside (V + delta·o) it misses by delta; inside (delta towards the centre) it cuts a corner.
Segment graze(Rng& rng, const Geometry& g, double relative, bool outside) {
  const int v = std::uniform_int_distribution<int>(0, int(g.poly.vertices.size()) - 1)(rng);
  const glm::dvec3 o = vertex_normal(g, v);
  const double delta = relative * g.poly.diameter;
  const glm::dvec3 x = g.poly.vertices[v] + delta * (outside ? o : glm::normalize(g.centre - g.poly.vertices[v]));
  const glm::dvec3 d = glm::normalize(glm::cross(o, unit(rng)));
  return {x - 2.0 * g.radius * d, x + 2.0 * g.radius * d};
}

using Maker = std::function<Segment(Rng&, const Geometry&, int index)>;

struct FamilySpec {
  const char* name;
  const char* description;
  std::function<Solid(Rng&, int solid_index)> solid;
  Maker segment;
};

Solid any_preset(Rng& rng, int i) { return random_solid(rng, kPresets[i % 4]); }

std::vector<FamilySpec> specs() {
  auto transformed = [](double scale, double offset) {
    return [scale, offset](Rng& rng, int i) {
      Solid s = any_preset(rng, i);
      for (glm::dvec3& p : s.points) p = p * scale + offset;
      return s;
    };
  };
  auto generic_maker = [](Rng& rng, const Geometry& g, int) { return generic(rng, g); };
  return {
      {"generic", "control group: random rays through the bounding box", any_preset, generic_maker},
      {"vertex", "rays through a vertex exactly", any_preset,
       [](Rng& rng, const Geometry& g, int) {
         const int v = std::uniform_int_distribution<int>(0, int(g.poly.vertices.size()) - 1)(rng);
         return through(rng, g.poly.vertices[v], g.radius);
       }},
      {"edge", "rays through a point of an edge exactly (k/16 along it)", any_preset,
       [](Rng& rng, const Geometry& g, int) {
         const auto& e = g.poly.edges[std::uniform_int_distribution<std::size_t>(0, g.poly.edges.size() - 1)(rng)];
         const glm::dvec3 a = g.poly.vertices[e.first], b = g.poly.vertices[e.second];
         return through(rng, a + dyadic_fraction(rng, 1, 15) * (b - a), g.radius);
       }},
      {"face-plane", "segments lying exactly in a facet's plane", any_preset,
       [](Rng& rng, const Geometry& g, int) {
         const auto& f = g.poly.facets[std::uniform_int_distribution<std::size_t>(0, g.poly.facets.size() - 1)(rng)];
         const glm::dvec3 a = g.poly.vertices[f.vertices[0]], b = g.poly.vertices[f.vertices[1]],
                          c = g.poly.vertices[f.vertices[2]];
         auto in_plane = [&] { return a + dyadic_fraction(rng, -8, 24) * (b - a) + dyadic_fraction(rng, -8, 24) * (c - a); };
         const glm::dvec3 x = in_plane(), y = in_plane();
         return Segment{2.0 * x - y, 2.0 * y - x};
       }},
      {"graze-1e-3", "rays passing 1e-3 of the scene size outside (half) or inside (half) a vertex", any_preset,
       [](Rng& rng, const Geometry& g, int i) { return graze(rng, g, 1e-3, i % 2 == 0); }},
      {"graze-1e-7", "rays passing 1e-7 of the scene size outside (half) or inside (half) a vertex", any_preset,
       [](Rng& rng, const Geometry& g, int i) { return graze(rng, g, 1e-7, i % 2 == 0); }},
      {"sliver", "generic rays against tetrahedra of height 1e-3 of their base",
       [](Rng& rng, int) {
         for (;;) {
           const glm::dvec3 a = dyadic(rng), b = dyadic(rng), c = dyadic(rng);
           const glm::dvec3 n = glm::cross(b - a, c - a);
           const double base = std::max({glm::length(b - a), glm::length(c - a), glm::length(c - b)});
           if (glm::length(n) < 0.3 * base * base) continue;
           const glm::dvec3 d = (a + b + c) / 3.0 + 1e-3 * base * glm::normalize(n);
           return make_preset_solid("tetrahedron", {a, b, c, d});
         }
       },
       generic_maker},
      {"offset-1e4", "generic rays, every coordinate offset by 1e4", transformed(1.0, 1e4), generic_maker},
      {"scaled-1e-4", "generic rays, every coordinate scaled by 1e-4", transformed(1e-4, 0.0), generic_maker},
      {"eye-inside", "segments starting strictly inside the solid", any_preset,
       [](Rng& rng, const Geometry& g, int) {
         std::uniform_real_distribution<double> u(0.05, 1.0);
         glm::dvec3 p(0.0);
         double total = 0.0;
         for (const glm::dvec3& v : g.poly.vertices) {
           const double w = u(rng);
           p += w * v;
           total += w;
         }
         p /= total;
         return Segment{p, p + 3.0 * g.radius * unit(rng)};
       }},
      {"ends-on-face", "segments from outside ending exactly on a facet", any_preset,
       [](Rng& rng, const Geometry& g, int) {
         const auto& f = g.poly.facets[std::uniform_int_distribution<std::size_t>(0, g.poly.facets.size() - 1)(rng)];
         const glm::dvec3 a = g.poly.vertices[f.vertices[0]], b = g.poly.vertices[f.vertices[1]],
                          c = g.poly.vertices[f.vertices[2]];
         const double l = dyadic_fraction(rng, 1, 7), m = dyadic_fraction(rng, 1, 7);
         const glm::dvec3 q = a + l * (b - a) + m * (c - a);
         return Segment{g.centre + 3.0 * g.radius * unit(rng), q};
       }},
      {"degenerate-faces", "tetrahedron: rays through its collapsed faces (v=0 is edge BD, w=1 is point D)",
       [](Rng& rng, int) { return random_solid(rng, "tetrahedron"); },
       [](Rng& rng, const Geometry& g, int i) {
         const glm::dvec3 b = g.solid.points[1], d = g.solid.points[3];  // B, D
         return through(rng, i % 2 ? d : b + dyadic_fraction(rng, 1, 15) * (d - b), g.radius);
       }},
  };
}
}  // namespace

std::vector<StabilityFamily> stability_families(std::uint64_t seed, int segments, int solids) {
  std::vector<StabilityFamily> out;
  std::uint64_t family_seed = seed;
  for (const FamilySpec& spec : specs()) {
    Rng rng(++family_seed * 0x9E3779B97F4A7C15ull);
    StabilityFamily family{spec.name, spec.description, {}};
    const int per_solid = std::max(1, segments / std::max(1, solids));
    for (int s = 0; s < solids; ++s) {
      StabilityCase c{spec.solid(rng, s), {}};
      const Geometry g(c.solid);
      for (int i = 0; i < per_solid; ++i) c.segments.push_back(spec.segment(rng, g, i));
      family.cases.push_back(std::move(c));
    }
    out.push_back(std::move(family));
  }
  return out;
}

}  // namespace tpps
