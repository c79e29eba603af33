// safevln: collision-safe vision-and-language navigation in continuous environments.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>

#include "command_registry.h"
#include "safevln/core/error.h"

namespace safevln::cli {
std::vector<RegisteredCommand>& CommandRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

CLI::App* GetOrAddSubcommand(CLI::App& parent, const std::string& name,
                             const std::string& description) {
  for (CLI::App* sub : parent.get_subcommands({})) {
    if (sub->get_name() == name) return sub;
  }
  CLI::App* sub = parent.add_subcommand(name, description);
  sub->require_subcommand(1);
  return sub;
}
}  // namespace safevln::cli

int main(int argc, char** argv) {
  // glibc's default malloc returns big buffers to the OS after every use, so LibTorch page-faults
  // on each training step (3-5x slower, toolchain.md); these are GLIBC_TUNABLES' values.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2147483647));
  CLI::App app{
      "safevln: collision-safe vision-and-language navigation (Safe-VLN) in continuous 3-D "
      "indoor scenes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "safevln 0.1.0");
  auto& registry = safevln::cli::CommandRegistry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& c : registry) c.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const safevln::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const safevln::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
