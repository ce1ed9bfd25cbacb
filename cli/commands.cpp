#include "cli/commands.h"

#include <algorithm>
#include <utility>

namespace tpps::cli {

namespace {
std::vector<std::pair<int, Registrar>>& table() {
  static std::vector<std::pair<int, Registrar>> t;
  return t;
}
}  // namespace

CommandRegistration::CommandRegistration(int order, Registrar registrar) {
  table().emplace_back(order, std::move(registrar));
}

std::vector<Registrar> registered_commands() {
  auto sorted = table();
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Registrar> out;
  for (auto& [order, r] : sorted) out.push_back(r);
  return out;
}

}  // namespace tpps::cli
