#pragma once
// Helpers of the oracle tests: preset solids from points, random dyadic solids.
#include <random>

#include <glm/geometric.hpp>
#include <string>

#include "renderer/scene/presets.h"
#include "renderer/scene/scene.h"

namespace tpps::testing {

/// The preset `name` over points A, B, C, D (weights parsed from the preset table).
inline Solid preset_solid(const std::string& name, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                          const glm::dvec3& d) {
  const Preset* preset = find_preset(name);
  Solid s;
  s.preset = name;
  s.point_names = preset->point_names;
  s.points = {a, b, c, d};
  for (const std::string& w : preset->weights) s.weights.push_back(expr::parse(w));
  return s;
}

/// A point with coordinates k/8, k in [-32, 32].
inline glm::dvec3 dyadic_point(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> k(-32, 32);
  return {k(rng) / 8.0, k(rng) / 8.0, k(rng) / 8.0};
}

}  // namespace tpps::testing
