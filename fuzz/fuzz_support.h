// Shared by the libFuzzer harnesses: each harness hands the fuzz bytes to one of the project's
// real readers. InputError and ConfigError are the expected outcome for bad bytes; any other
// exception is printed and aborts, so that libFuzzer records it as a crash with a reproducer
// (crashes, sanitizer reports and allocations over -malloc_limit_mb are caught by libFuzzer).
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "safevln/core/error.h"

namespace safevln::fuzz {

inline std::string Bytes(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Writes `bytes` to <per-process temp dir>/<name> (overwriting) and returns its path; for
// readers that only take a path or pick the format by the file name.
std::string WriteInput(const std::string& name, const std::string& bytes);

[[noreturn]] void AbortOnUnexpected(const char* kind, const char* what);

// Calls read(); returns 0 when it returns or throws InputError/ConfigError, aborts otherwise.
template <typename F>
int Expect(F&& read) {
  try {
    read();
  } catch (const InputError&) {
  } catch (const ConfigError&) {
  } catch (const std::exception& e) {
    AbortOnUnexpected("unexpected exception", e.what());
  } catch (...) {
    AbortOnUnexpected("unexpected exception", "not a std::exception");
  }
  return 0;
}

}  // namespace safevln::fuzz
