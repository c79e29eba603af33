// Cluster without MPI (a build without libopenmpi-dev): always one process of rank 0.
#include <cstdio>
#include <cstdlib>

#include "safevln/cluster/cluster.h"

namespace safevln {

bool Cluster::LaunchedByMpi() { return false; }
Cluster& Cluster::Get() {
  // Ranks of a build without MPI would each run the whole job into the same files.
  const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (n && std::atoi(n) > 1) {
    std::fprintf(stderr,
                 "error: safevln was built without MPI; install libopenmpi-dev and "
                 "rebuild to run under mpirun\n");
    std::exit(2);
  }
  static Cluster cluster;
  return cluster;
}
Cluster::Cluster() = default;
Cluster::~Cluster() = default;
std::vector<std::string> Cluster::GatherToRoot(const std::string& payload) const {
  return {payload};
}
std::string Cluster::Broadcast(const std::string& payload) const { return payload; }
void Cluster::SumInPlace(std::vector<float>*) const {}
void Cluster::SumInPlace(std::vector<double>*) const {}
std::vector<std::string> Cluster::AllGather(const std::string& payload) const { return {payload}; }
void Cluster::Abort(int code) const { std::exit(code); }

}  // namespace safevln
