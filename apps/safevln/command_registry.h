// Each cmd_<area>.cc registers its subcommands here at static-initialisation time, so that the
// CLI grows by adding a file and main.cc stays free of per-module knowledge.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace safevln::cli {

using CommandFactory = std::function<void(CLI::App&)>;

struct RegisteredCommand {
  int order;  // position in --help
  CommandFactory add;
};

std::vector<RegisteredCommand>& CommandRegistry();

// The subcommand `name` of `parent`, created with `description` when it does not exist yet, so
// that several cmd_*.cc files can add their own children to one group (`gen`, `bench`, `eval`).
CLI::App* GetOrAddSubcommand(CLI::App& parent, const std::string& name,
                             const std::string& description);

struct CommandRegistrar {
  CommandRegistrar(int order, CommandFactory add) {
    CommandRegistry().push_back({order, std::move(add)});
  }
};

}  // namespace safevln::cli
