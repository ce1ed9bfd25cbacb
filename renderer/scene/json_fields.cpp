#include "renderer/scene/json_fields.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "renderer/core/error.h"

namespace tpps::json_fields {

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string join(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::discarded: return "invalid JSON";
    default: return "a number";
  }
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string nearest(std::string_view word, std::initializer_list<std::string_view> candidates) {
  return nearest(word, std::vector<std::string>(candidates.begin(), candidates.end()));
}

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = 3;
  for (const std::string& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = std::string(c);
  }
  return best;
}

void require_object(const json& value, const std::string& path,
                    std::initializer_list<std::string_view> allowed) {
  require_object(value, path, std::vector<std::string>(allowed.begin(), allowed.end()));
}

void require_object(const json& value, const std::string& path, const std::vector<std::string>& allowed) {
  if (!value.is_object()) throw UserError(path, "expected an object, got " + describe(value));
  for (const auto& [key, unused] : value.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string hint = nearest(key, allowed);
    std::string known;
    for (const std::string& a : allowed) known += (known.empty() ? "" : ", ") + a;
    throw UserError(join(path, key), "unknown field" +
                                         (hint.empty() ? "" : "; did you mean '" + hint + "'?") +
                                         " (known fields: " + known + ")");
  }
}

double number(const json& value, const std::string& path, double lo, double hi) {
  if (!value.is_number()) throw UserError(path, "expected a number, got " + describe(value));
  double x = value.get<double>();
  if (!std::isfinite(x)) throw UserError(path, "expected a finite number");
  if (x < lo || x > hi) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.17g is out of range [%.17g, %.17g]", x, lo, hi);
    throw UserError(path, buf);
  }
  return x;
}

long long integer(const json& value, const std::string& path, long long lo, long long hi) {
  if (!value.is_number()) throw UserError(path, "expected an integer, got " + describe(value));
  double x = value.get<double>();
  if (!std::isfinite(x) || std::floor(x) != x)
    throw UserError(path, "expected an integer, got " + value.dump());
  if (x < static_cast<double>(lo) || x > static_cast<double>(hi))
    throw UserError(path, value.dump() + " is out of range [" + std::to_string(lo) + ", " +
                              std::to_string(hi) + "]");
  return static_cast<long long>(x);
}

std::string string(const json& value, const std::string& path) {
  if (!value.is_string()) throw UserError(path, "expected a string, got " + describe(value));
  return value.get<std::string>();
}

namespace {
template <int N>
void numbers(const json& value, const std::string& path, double lo, double hi, double* out) {
  if (!value.is_array() || value.size() != N)
    throw UserError(path, "expected " + std::to_string(N) + " finite numbers, got " +
                              (value.is_array() ? std::to_string(value.size()) + " elements"
                                                : describe(value)));
  for (int i = 0; i < N; ++i) out[i] = number(value[i], join(path, i), lo, hi);
}
}  // namespace

glm::dvec3 vec3(const json& value, const std::string& path, double lo, double hi) {
  double v[3];
  numbers<3>(value, path, lo, hi, v);
  return {v[0], v[1], v[2]};
}

glm::dvec4 vec4(const json& value, const std::string& path, double lo, double hi) {
  double v[4];
  numbers<4>(value, path, lo, hi, v);
  return {v[0], v[1], v[2], v[3]};
}

}  // namespace tpps::json_fields
