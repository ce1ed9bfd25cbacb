#pragma once
// Typed, path-tracking reads from nlohmann::json: every failure is a tpps::UserError that
// names the JSON path and what was expected.
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

namespace tpps::json_fields {

using nlohmann::json;

/// "solids" + 0 -> "solids[0]"; "camera" + "eye" -> "camera.eye".
std::string join(const std::string& path, std::string_view key);
std::string join(const std::string& path, std::size_t index);

/// JSON type name for messages ("a string", "an array", ...).
std::string describe(const json& value);

/// Requires an object whose keys are all in `allowed`; an unknown key is an error with a
/// "did you mean" suggestion when one allowed key is close.
void require_object(const json& value, const std::string& path,
                    std::initializer_list<std::string_view> allowed);
void require_object(const json& value, const std::string& path, const std::vector<std::string>& allowed);

/// A finite number in [lo, hi].
double number(const json& value, const std::string& path, double lo, double hi);
/// An integer in [lo, hi].
long long integer(const json& value, const std::string& path, long long lo, long long hi);
std::string string(const json& value, const std::string& path);
/// Exactly 3 (or 4) finite numbers, each within ±limit (or [lo, hi] for colours).
glm::dvec3 vec3(const json& value, const std::string& path, double lo, double hi);
glm::dvec4 vec4(const json& value, const std::string& path, double lo, double hi);

/// The closest candidate within edit distance 2 (for "did you mean"), or empty.
std::string nearest(std::string_view word, std::initializer_list<std::string_view> candidates);
std::string nearest(std::string_view word, const std::vector<std::string>& candidates);

/// Largest coordinate magnitude accepted anywhere (keeps float32 on the GPU meaningful).
inline constexpr double kMaxCoordinate = 1e15;

}  // namespace tpps::json_fields
