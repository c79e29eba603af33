// The default output directory of a command that may run on MPI ranks: rank 0 picks a free one
// (FreeOutputPath) and tells the others, so that every rank writes into the same directory.
#pragma once

#include <string>

#include "safevln/cluster/cluster.h"
#include "safevln/core/output_path.h"

namespace safevln::cli {

inline std::string FreeOutputPathOnRanks(const std::string& base, OutputKind kind) {
  const Cluster& cluster = Cluster::Get();
  return cluster.Broadcast(cluster.is_root() ? FreeOutputPath(base, kind) : std::string());
}

}  // namespace safevln::cli
