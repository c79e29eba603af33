// Text from files and flags quoted in messages: an error that echoes a token read from a binary
// file must not print raw bytes (terminal control sequences, broken UTF-8) or a whole line of
// megabytes.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace safevln {

// `text` as printable one-line text: ASCII controls become \n, \r, \t or \xNN, bytes that are
// not valid UTF-8 (and the C1 controls U+0080..U+009F) become \xNN, valid UTF-8 stays. Only the
// first `max_bytes` bytes of `text` are kept; a longer text ends in "... (N bytes)".
std::string PrintableExcerpt(std::string_view text, size_t max_bytes = 48);

}  // namespace safevln
