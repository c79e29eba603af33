// safevln: collision-safe vision-and-language navigation in continuous environments.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "command_registry.h"
#include "help_formatter.h"
#include "safevln/cluster/cluster.h"
#include "safevln/core/error.h"
#include "safevln/core/printable.h"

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

namespace {

// "safevln render panorama": the subcommands selected on the command line.
std::string CommandPath(const CLI::App& app) {
  std::string path = "safevln";
  const CLI::App* a = &app;
  while (!a->get_subcommands().empty()) {
    a = a->get_subcommands().front();
    path += " " + a->get_name();
  }
  return path;
}

int PrintError(const std::string& message, int code) {
  std::fprintf(stderr, "error: %s\n", safevln::PrintableExcerpt(message, 2000).c_str());
  // Under mpirun the other ranks may be waiting for this one in a collective call: end the
  // whole job with the same code rather than leave them hanging.
  const safevln::Cluster& cluster = safevln::Cluster::Get();
  if (cluster.distributed()) {
    std::fflush(stderr);
    cluster.Abort(code);
  }
  return code;
}

// The commands that split their work among MPI ranks; any other would run whole on every rank
// and write the same files from each.
bool RunsOnCluster(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  const std::string sub = argc > 2 ? argv[2] : "";
  if (command == "eval") return sub != "waypoint";
  if (command == "gen") return sub == "benchmark";
  if (command == "train") return sub == "waypoint" || sub == "agent";
  if (command == "demo" || command == "experiments") return true;
  return command.empty() || command[0] == '-';  // --help, --version
}

}  // namespace

// Exit codes, the same for every command:
//   0  success, and --help / --version;
//   1  a check ran and found problems (`data check` on a bad file, `grid solve` with JPS/A*
//      mismatches): the command prints its report, then throws CLI::RuntimeError(1);
//   2  bad input or usage: unknown flags, missing or extra arguments, values of the wrong type
//      or out of range (CLI11 parse errors, flag_checks.h), unreadable or malformed files
//      (InputError, ConfigError). Detected before any work; nothing is written;
//   3  an internal failure that is not about the input (out of memory, a library error): a bug
//      or the machine, never "the check failed".
// Every error is one line on stderr: "error: <file or command>: <field>: <problem>".
int main(int argc, char** argv) {
  // glibc's default malloc returns big buffers to the OS after every use, so LibTorch page-faults
  // on each training step (3-5x slower, toolchain.md); these are GLIBC_TUNABLES' values.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2147483647));
  // MPI_Init under mpirun, before any thread starts.
  if (safevln::Cluster::Get().distributed() && !RunsOnCluster(argc, argv)) {
    return PrintError(std::string("safevln ") + (argc > 1 ? argv[1] : "") +
                          ": runs as one process; start it without mpirun (under mpirun: eval, "
                          "gen benchmark, train waypoint, train agent, demo, experiments)",
                      2);
  }
  CLI::App app{
      "safevln: collision-safe vision-and-language navigation (Safe-VLN) in continuous 3-D "
      "indoor scenes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "safevln 0.1.0");
  // Inherited by every subcommand created below: one --help layout, every default shown.
  app.formatter(std::make_shared<safevln::cli::HelpFormatter>());
  app.option_defaults()->always_capture_default();
  auto& registry = safevln::cli::CommandRegistry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& c : registry) c.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help, version, Success and RuntimeError(1) (a check found problems) keep CLI11's
    // handling; every other parse error is bad usage.
    const int code = e.get_exit_code();
    const std::string name = e.get_name();
    if (code == 0 || name == "RuntimeError" || name == "CallForHelp" || name == "CallForAllHelp" ||
        name == "CallForVersion") {
      return app.exit(e);
    }
    return PrintError(CommandPath(app) + ": " + e.what(), 2);
  } catch (const safevln::InputError& e) {
    return PrintError(e.what(), 2);
  } catch (const safevln::ConfigError& e) {
    return PrintError(e.what(), 2);
  } catch (const std::bad_alloc&) {
    return PrintError(CommandPath(app) + ": internal error: out of memory", 3);
  } catch (const std::exception& e) {
    return PrintError(CommandPath(app) + ": internal error: " + e.what(), 3);
  }
  return 0;
}
