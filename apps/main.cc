// beamguide: laser-beam end-effector guidance of robot arms (Koren & Shoham 1987).
//
// Thin front end: parses the command line, runs one subcommand, and maps
// errors to exit codes (DESIGN.md section 3): 2 usage or configuration,
// 3 unreadable or invalid input data, 4 an output that cannot be written,
// 1 anything internal.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "beamguide/common/errors.h"

namespace beamguide::apps {
std::vector<CommandInfo>& CommandRegistry() {
  static std::vector<CommandInfo> registry;
  return registry;
}
}  // namespace beamguide::apps

int main(int argc, char** argv) {
  using namespace beamguide;
  CLI::App app{"beamguide: laser-beam end-effector guidance of robot arms"};
  app.set_version_flag("--version", std::string("beamguide ") + BEAMGUIDE_VERSION);
  app.require_subcommand(1);

  auto& registry = apps::CommandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> commands;
  try {
    for (auto& info : registry) {
      CLI::App* sub = app.add_subcommand(info.name, info.description);
      commands.emplace_back(sub, info.setup(*sub));
    }
  } catch (const std::exception& e) {
    std::cerr << "beamguide: internal error while building the command line: " << e.what() << "\n";
    return 1;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    for (auto& [sub, run] : commands) {
      if (sub->parsed()) return run();
    }
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "beamguide: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const OutputError& e) {
    std::cerr << "beamguide: output error: " << e.what() << "\n";
    return 4;
  } catch (const InputError& e) {
    std::cerr << "beamguide: input error: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "beamguide: internal error: " << e.what() << "\n";
    return 1;
  }
}
