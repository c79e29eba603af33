// Range checks of numeric flags: the one mechanism every command uses. CLI11 runs them on the
// flag's text during parsing, before any command starts working, so an out-of-range value
// fails with exit code 2 and one message naming the flag and the expected range
// ("--panoramas: expected an integer >= 1, got '0'").
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>

namespace safevln::cli {

constexpr uint64_t kNoMax = std::numeric_limits<uint64_t>::max();
// Upper bounds shared by several commands: far beyond any useful value, low enough that a typo
// fails at once instead of running out of memory or spawning a million threads.
constexpr uint64_t kMaxThreads = 256;
constexpr uint64_t kMaxViewPixels = 4096;  // side of one square camera view
// Every command's --seed default.
constexpr uint64_t kDefaultSeed = 1;

// Decimal integers in [min, max]. Also refuses what CLI11 would convert silently wrong: a
// negative value for an unsigned flag (wrapped to 2^64 - n) and a leading 0 (read as octal);
// the accepted text is handed on in plain decimal.
CLI::Validator IntRange(int64_t min, uint64_t max = kNoMax);
// IntRange(min) or exactly `all_value`, the flag's "no limit" value (e.g. -1 = all episodes).
CLI::Validator IntAtLeastOrAll(int64_t min, int64_t all_value);

enum class Ends { kClosed, kOpenMin, kOpenMax, kOpen };
// Finite numbers in the interval from min to max (either may be infinite: "no bound"); `ends`
// says which bounds are excluded. Refuses nan and inf.
CLI::Validator RealRange(double min, double max, Ends ends = Ends::kClosed);
// Any finite number.
CLI::Validator Finite();

}  // namespace safevln::cli
