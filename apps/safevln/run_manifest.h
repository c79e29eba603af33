// What the training commands record in a model manifest about how they were run.
#pragma once

#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace safevln::cli {

// `git rev-parse HEAD` of the working directory ("" outside a checkout).
std::string GitCommit();

// The options given to `c` as one command line, e.g. "safevln train agent --seed 1" for
// prefix "safevln train agent". Flags appear without their "true".
std::string CommandLine(const CLI::App* c, const std::string& prefix);

}  // namespace safevln::cli
