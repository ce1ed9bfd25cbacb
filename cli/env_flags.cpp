#include "cli/env_flags.h"

#include <cctype>
#include <cstdlib>
#include <vector>

namespace tpps::cli {

std::string env_name_for_flag(const std::string& long_name) {
  std::string name = "TPPS_";
  for (char c : long_name) name += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

void add_env_names(CLI::App& cmd, const std::set<std::string>& except) {
  for (CLI::Option* opt : cmd.get_options()) {
    const auto& names = opt->get_lnames();
    if (names.empty() || names[0] == "help" || except.count(names[0])) continue;
    opt->envname(env_name_for_flag(names[0]));
  }
  // CLI11 (2.1) reads every subcommand's variables at the end of the parse unless the
  // subcommand has a parse-complete callback; with one, only when it is the one parsed.
  cmd.parse_complete_callback([] {});
}

namespace {
bool on_command_line(const CLI::Option& opt, int argc, const char* const* argv) {
  std::vector<std::string> flags;
  for (const std::string& l : opt.get_lnames()) flags.push_back("--" + l);
  for (const std::string& s : opt.get_snames()) flags.push_back("-" + s);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    for (const std::string& f : flags)
      if (arg == f || arg.rfind(f + "=", 0) == 0 || (f.size() == 2 && arg.rfind(f, 0) == 0)) return true;
  }
  return false;
}

// CLI11's messages about an option: "NAME: ..." (validation) or "Could not convert: NAME = ...".
bool mentions(const std::string& message, const std::string& name) {
  return message.rfind(name + ":", 0) == 0 || message.find("Could not convert: " + name + " =") != std::string::npos ||
         message.find("allowed value for " + name) != std::string::npos;
}

void collect(const CLI::App& app, std::vector<const CLI::App*>& out) {
  for (const CLI::App* sub : app.get_subcommands()) {  // the ones parsed
    out.push_back(sub);
    collect(*sub, out);
  }
}
}  // namespace

std::string name_env_source(const CLI::App& app, const std::string& message, int argc, const char* const* argv) {
  std::vector<const CLI::App*> apps{&app};
  collect(app, apps);
  for (const CLI::App* a : apps) {
    for (const CLI::Option* opt : a->get_options()) {
      const std::string& env = opt->get_envname();
      if (env.empty()) continue;
      const char* value = std::getenv(env.c_str());
      if (value == nullptr || value[0] == '\0' || on_command_line(*opt, argc, argv)) continue;
      if (mentions(message, opt->get_name())) return "environment variable " + env + "='" + value + "': " + message;
    }
  }
  return message;
}

}  // namespace tpps::cli
