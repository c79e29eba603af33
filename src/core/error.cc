#include "safevln/core/error.h"

namespace safevln {
namespace {
std::string Compose(const std::string& file, const std::string& field, const std::string& p) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (!field.empty()) s += ": " + field;
  return s + ": " + p;
}
}  // namespace

InputError::InputError(std::string file, std::string field, std::string problem)
    : std::runtime_error(Compose(file, field, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

ConfigError::ConfigError(const std::string& field, const std::string& problem)
    : std::runtime_error("config: " + field + ": " + problem), field_(field), problem_(problem) {}

void ThrowInput(const std::string& file, const std::string& field, const std::string& problem) {
  throw InputError(file, field, problem);
}

}  // namespace safevln
