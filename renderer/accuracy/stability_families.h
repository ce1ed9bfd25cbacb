#pragma once
// The stability suite's adversarial families: segments against convex faceted solids
// where intersection methods are known to fail, generated reproducibly from a seed. The
// exact answer of each segment is what the oracle says for exactly these doubles.
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/scene/scene.h"

namespace tpps {

/// One solid and the segments aimed at it.
struct StabilityCase {
  Solid solid;
  std::vector<Segment> segments;
};

/// A named family: several random solids, each with its segments.
struct StabilityFamily {
  std::string name;
  std::string description;
  std::vector<StabilityCase> cases;
};

/// The families in table order: generic (control), vertex, edge, face-plane, graze-1e-3,
/// graze-1e-7, sliver, offset-1e4, scaled-1e-4, eye-inside, ends-on-face, degenerate-faces.
/// About `segments` segments per family over `solids` solids (presets cycled); the same
/// seed gives the same doubles.
std::vector<StabilityFamily> stability_families(std::uint64_t seed, int segments = 2048, int solids = 8);

/// The preset `name` over the points A, B, C, D (the presets' weights parsed).
Solid make_preset_solid(const std::string& name, const std::vector<glm::dvec3>& points);

}  // namespace tpps
