#include "run_manifest.h"

#include <CLI/CLI.hpp>
#include <cstdio>

namespace safevln::cli {

std::string GitCommit() {
  std::string out;
  if (FILE* p = popen("git rev-parse HEAD 2>/dev/null", "r")) {
    char buf[128];
    while (std::fgets(buf, sizeof(buf), p)) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string CommandLine(const CLI::App* c, const std::string& prefix) {
  std::string s = prefix;
  for (const CLI::Option* o : c->get_options()) {
    if (o->count() == 0 || o->get_name() == "--help") continue;
    if (o->nonpositional()) s += " " + o->get_name();  // positionals: the value only
    if (o->get_expected_max() == 0) continue;          // a flag: its name says it all
    for (const auto& r : o->results()) s += " " + r;
  }
  return s;
}

}  // namespace safevln::cli
