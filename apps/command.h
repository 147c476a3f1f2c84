// Subcommand registry of the `beamguide` tool.
//
// Each apps/cmd_*.cc file defines one subcommand and registers it with a
// static CommandRegistrar; the files are compiled straight into the
// executable, so adding a command touches no shared file.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace beamguide::apps {

// Adds options to `sub` and returns the function that runs the command after
// parsing; it returns the process exit code.
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandInfo {
  std::string name;
  std::string description;
  CommandSetup setup;
};

std::vector<CommandInfo>& CommandRegistry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, CommandSetup setup) {
    CommandRegistry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace beamguide::apps
