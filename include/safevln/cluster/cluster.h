// The processes of one run: a single process, or the ranks of an MPI job when the process was
// started by an MPI launcher (mpirun, or Slurm's srun with PMI/PMIx). Only this module sees MPI;
// without a launcher it never initialises MPI, so a plain run behaves as if MPI did not exist.
#pragma once

#include <string>
#include <vector>

#include "safevln/core/rank_group.h"

namespace safevln {

class Cluster final : public RankGroup {
 public:
  // The process's cluster, initialised on first use (MPI_Init when launched by MPI).
  static Cluster& Get();
  // True when an MPI launcher started this process (its environment variables are set).
  static bool LaunchedByMpi();

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  // RankGroup: MPI_Reduce to rank 0 and MPI_Bcast, so every rank holds rank 0's bits (an
  // MPI_Allreduce may round differently on different ranks).
  void SumInPlace(std::vector<float>* values) const override;
  void SumInPlace(std::vector<double>* values) const override;
  std::vector<std::string> AllGather(const std::string& payload) const override;

  // Every rank's `payload` on rank 0, in rank order; empty on the other ranks. Collective.
  std::vector<std::string> GatherToRoot(const std::string& payload) const;
  // Rank 0's `payload` on every rank. Collective.
  std::string Broadcast(const std::string& payload) const;
  // Ends the whole job with `code`: one rank's failure must not leave the others waiting in a
  // collective call. A single process just exits.
  [[noreturn]] void Abort(int code) const;

  ~Cluster() override;
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

 private:
  Cluster();
  bool mpi_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace safevln
