#include "cli/scene_set.h"

#include <algorithm>

#include "renderer/core/error.h"

namespace tpps::cli {

void add_set_option(CLI::App& cmd, std::vector<std::string>& sets) {
  cmd.add_option("--set", sets,
                 "override a scene field: /json/pointer=value (RFC 6901; value as JSON, else a string); "
                 "repeatable, applied in order, then validated, e.g. --set /image/width=320 "
                 "--set /solids/0/points/D=[4,2,8]")
      ->allow_extra_args(false);
}

std::vector<SceneSet> parse_sets(const std::vector<std::string>& sets) {
  std::vector<SceneSet> out;
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || s.empty() || s[0] != '/')
      throw UserError("--set", "expected /json/pointer=value, got '" + s + "'", "bad_input");
    SceneSet set;
    set.text = s.substr(0, eq);
    const std::string text = s.substr(eq + 1);
    try {
      set.pointer = nlohmann::json::json_pointer(set.text);
    } catch (const nlohmann::json::exception& e) {
      throw UserError("--set", "'" + set.text + "' is not a JSON pointer (RFC 6901: /member/0/..., ~0 for ~, ~1 for /): " +
                                   e.what(), "bad_input");
    }
    set.value = nlohmann::json::parse(text, nullptr, false);
    if (set.value.is_discarded()) set.value = text;
    out.push_back(std::move(set));
  }
  return out;
}

namespace {
// An index past the end of an array would silently pad it with nulls: refuse it at any
// depth (0..size is fine: size appends, as "-" does).
void check_array_indices(const nlohmann::json& request, const SceneSet& set) {
  const nlohmann::json* node = &request;
  std::size_t pos = 1;  // after the leading '/'
  while (node != nullptr) {
    const std::size_t end = std::min(set.text.find('/', pos), set.text.size());
    std::string token = set.text.substr(pos, end - pos);
    for (std::size_t k; (k = token.find("~1")) != std::string::npos;) token.replace(k, 2, "/");
    for (std::size_t k; (k = token.find("~0")) != std::string::npos;) token.replace(k, 2, "~");
    const nlohmann::json* next = nullptr;
    if (node->is_array() && token != "-") {
      const std::size_t size = node->size();
      const bool digits = !token.empty() && token.size() <= 9 && token.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || std::stoul(token) > size)
        throw UserError("--set", set.text + ": '" + token + "' is not an index of an array of " + std::to_string(size) +
                                     " (0.." + std::to_string(size) + ", or - to append)",
                        "bad_input");
      if (std::stoul(token) < size) next = &(*node)[std::stoul(token)];
    } else if (node->is_object() && node->contains(token)) {
      next = &(*node)[token];
    }
    if (end >= set.text.size()) break;
    node = next;
    pos = end + 1;
  }
}
}  // namespace

void apply_sets(nlohmann::json& request, const std::vector<SceneSet>& sets) {
  for (const SceneSet& set : sets) {
    check_array_indices(request, set);
    try {
      request[set.pointer] = set.value;
    } catch (const nlohmann::json::exception& e) {
      throw UserError("--set", set.text + ": cannot set this field: " + e.what(), "bad_input");
    }
  }
}

void apply_sets(nlohmann::json& request, const std::vector<std::string>& sets) {
  apply_sets(request, parse_sets(sets));
}

}  // namespace tpps::cli
