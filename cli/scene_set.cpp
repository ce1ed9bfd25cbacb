#include "cli/scene_set.h"

#include "renderer/error.h"

namespace tpps::cli {

void add_set_option(CLI::App& cmd, std::vector<std::string>& sets) {
  cmd.add_option("--set", sets,
                 "override a field: /json/pointer=value (value as JSON, else a string), e.g. "
                 "--set /image/width=320 --set /solids/0/points/D=[4,2,8]")
      ->allow_extra_args(false);
}

void apply_sets(nlohmann::json& request, const std::vector<std::string>& sets) {
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || s.empty() || s[0] != '/')
      throw UserError("--set", "expected /json/pointer=value, got '" + s + "'");
    const std::string pointer = s.substr(0, eq), text = s.substr(eq + 1);
    nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
    if (value.is_discarded()) value = text;
    try {
      request[nlohmann::json::json_pointer(pointer)] = value;
    } catch (const nlohmann::json::exception& e) {
      throw UserError("--set", "cannot set '" + pointer + "': " + e.what());
    }
  }
}

}  // namespace tpps::cli
