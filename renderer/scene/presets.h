#pragma once
// The preset solids: exactly the parametrizations of docs/point-calculus.md, written in the
// weight-expression language so presets and user solids share one code path.
#include <string>
#include <string_view>
#include <vector>

namespace tpps {

/// A named parametrization over control points (weights in point order).
struct Preset {
  std::string name;
  std::vector<std::string> point_names;
  std::vector<std::string> weights;  // expression text, one per point
  std::string vertices;              // the solid's vertices, for documentation
};

/// All presets, in a stable order.
const std::vector<Preset>& presets();

/// The preset called `name`, or nullptr.
const Preset* find_preset(std::string_view name);

}  // namespace tpps
