#pragma once
// The scene JSON of examples/NAME.json, for tests that start from an example and change it.
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace tpps::testing {

inline nlohmann::json example_scene(const std::string& name) {
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/" + name + ".json");
  return nlohmann::json::parse(in);
}

}  // namespace tpps::testing
