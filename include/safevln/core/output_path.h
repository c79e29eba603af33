// Where a command writes: default paths never replace another run's results, and an output
// path that cannot be written is found before any work starts.
#pragma once

#include <string>

namespace safevln {

enum class OutputKind { kFile, kDirectory };

// `preferred` when nothing exists there yet; otherwise the first free `<stem>-2<ext>`,
// `<stem>-3<ext>`, ... (the extension of a file stays last: `a/b-2.png`). For default output
// paths, so that a second run with the same defaults lands beside the first one.
std::string FreeOutputPath(const std::string& preferred, OutputKind kind);

// Throws InputError(path, flag, ...) unless `path` can be written as `kind` without touching
// anything: an existing path must be of that kind, and the nearest existing ancestor must be a
// writable directory (missing parents are created later by MakeDirs). Creates nothing.
void CheckOutputWritable(const std::string& path, OutputKind kind, const std::string& flag);

}  // namespace safevln
