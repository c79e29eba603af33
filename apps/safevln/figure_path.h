// Where a figure command writes: `--out` is a directory, like every other command's, and the
// file inside it is named after what it shows. Without --out the default directory is used and
// a taken name becomes <stem>-2.<ext>, -3, ... (a default never replaces another figure); an
// explicit --out may replace its own earlier figure.
#pragma once

#include <string>

#include "safevln/core/output_path.h"

namespace safevln::cli {

inline std::string FigurePath(const std::string& out_dir, const std::string& default_dir,
                              const std::string& stem, const std::string& ext) {
  if (!out_dir.empty()) {
    CheckOutputWritable(out_dir, OutputKind::kDirectory, "--out");
    return out_dir + "/" + stem + "." + ext;
  }
  return FreeOutputPath(default_dir + "/" + stem + "." + ext, OutputKind::kFile);
}

}  // namespace safevln::cli
