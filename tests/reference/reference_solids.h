#pragma once
// Solids of the reference tests: presets and weights-defined curved solids.
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "renderer/scene/presets.h"
#include "renderer/scene/scene.h"

namespace tpps::reference_testing {

/// points[0] gets the weight 1 − (the others); weights[i] belongs to points[i + 1].
inline Solid weights_solid(const std::vector<glm::dvec3>& points, const std::vector<std::string>& weights) {
  Solid s;
  s.points = points;
  std::string rest = "1";
  for (const std::string& w : weights) rest += "-(" + w + ")";
  s.weights.push_back(expr::parse(rest));
  for (const std::string& w : weights) s.weights.push_back(expr::parse(w));
  for (std::size_t i = 0; i < points.size(); ++i) s.point_names.push_back("P" + std::to_string(i));
  return s;
}

inline Solid preset(const std::string& name, const std::vector<glm::dvec3>& points) {
  const Preset* p = find_preset(name);
  Solid s;
  s.preset = name;
  s.point_names = p->point_names;
  s.points = points;
  for (const std::string& w : p->weights) s.weights.push_back(expr::parse(w));
  return s;
}

/// Quarter cylinder: radius 2, height 3, x, y ≥ 0.
inline Solid quarter_cylinder() {
  return weights_solid({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 3}},
                       {"v*cos(u*pi/2)", "v*sin(u*pi/2)", "w"});
}

/// Quarter annulus: radii 1..2, height 1, x, y ≥ 0.
inline Solid quarter_annulus() {
  return weights_solid({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                       {"(1+v)*cos(u*pi/2)", "(1+v)*sin(u*pi/2)", "w"});
}

/// The positive octant of the ball of radius 2.
inline Solid sphere_sector() {
  return weights_solid({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}},
                       {"v*sin(w*pi/2)*cos(u*pi/2)", "v*sin(w*pi/2)*sin(u*pi/2)", "v*cos(w*pi/2)"});
}

/// The trilinear brick over the unit square with top heights hE, hF, hG, hH: M = (u, v, w·h(u,v)).
inline Solid hexahedron(double he, double hf, double hg, double hh) {
  return preset("hexahedron", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                               {0, 0, he}, {1, 0, hf}, {1, 1, hg}, {0, 1, hh}});
}

}  // namespace tpps::reference_testing
