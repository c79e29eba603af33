// Typed errors for bad files and bad configs. The CLI turns them into one line and exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace safevln {

// A file (or config) whose content is not what we expect.
// what() is "<file>: <field>: <problem>" so that one line tells the user everything.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string problem);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string field_;
  std::string problem_;
};

// A config value outside its valid range (raised by the Validate() of config structs).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& field, const std::string& problem);
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string field_;
  std::string problem_;
};

[[noreturn]] void ThrowInput(const std::string& file, const std::string& field,
                             const std::string& problem);

}  // namespace safevln
