#include "safevln/cluster/cluster.h"

#include <mpi.h>

#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace safevln {
namespace {

void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI ") + what + " failed");
}

int CountOf(size_t n) {
  if (n > static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("MPI message of more than 2 GiB");
  }
  return static_cast<int>(n);
}

// Each rank's offset in the concatenation of `sizes` bytes; throws past 2 GiB in all.
std::vector<int> Displacements(const std::vector<int>& sizes, size_t* total) {
  std::vector<int> offsets(sizes.size());
  *total = 0;
  for (size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = CountOf(*total);
    *total += static_cast<size_t>(sizes[r]);
  }
  CountOf(*total);
  return offsets;
}

}  // namespace

bool Cluster::LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

Cluster& Cluster::Get() {
  static Cluster cluster;
  return cluster;
}

Cluster::Cluster() {
  if (!LaunchedByMpi()) return;
  int provided = 0;
  // The ranks' worker threads never call MPI; only the main thread does.
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "init");
  mpi_ = true;
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "size");
}

Cluster::~Cluster() {
  if (mpi_) MPI_Finalize();
}

std::vector<std::string> Cluster::GatherToRoot(const std::string& payload) const {
  if (!mpi_) return {payload};
  int n = CountOf(payload.size());
  std::vector<int> sizes(size_);
  Check(MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "gather");
  size_t total = 0;
  const std::vector<int> offsets = Displacements(sizes, &total);
  std::string all(is_root() ? total : 0, '\0');
  Check(MPI_Gatherv(payload.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR,
                    0, MPI_COMM_WORLD),
        "gatherv");
  std::vector<std::string> out;
  if (!is_root()) return out;
  for (int r = 0; r < size_; ++r) out.push_back(all.substr(offsets[r], sizes[r]));
  return out;
}

std::string Cluster::Broadcast(const std::string& payload) const {
  if (!mpi_) return payload;
  int n = CountOf(payload.size());
  Check(MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD), "bcast");
  std::string out = is_root() ? payload : std::string(n, '\0');
  Check(MPI_Bcast(out.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD), "bcast");
  return out;
}

namespace {

template <typename T>
void ReduceAndBroadcast(std::vector<T>* values, MPI_Datatype type) {
  const int n = CountOf(values->size());
  int rank = 0;
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank), "rank");
  std::vector<T> sum(rank == 0 ? values->size() : 0);
  Check(MPI_Reduce(values->data(), sum.data(), n, type, MPI_SUM, 0, MPI_COMM_WORLD), "reduce");
  if (rank == 0) values->swap(sum);
  Check(MPI_Bcast(values->data(), n, type, 0, MPI_COMM_WORLD), "bcast");
}

}  // namespace

void Cluster::SumInPlace(std::vector<float>* values) const {
  if (mpi_ && size_ > 1) ReduceAndBroadcast(values, MPI_FLOAT);
}

void Cluster::SumInPlace(std::vector<double>* values) const {
  if (mpi_ && size_ > 1) ReduceAndBroadcast(values, MPI_DOUBLE);
}

std::vector<std::string> Cluster::AllGather(const std::string& payload) const {
  if (!mpi_) return {payload};
  int n = CountOf(payload.size());
  std::vector<int> sizes(size_);
  Check(MPI_Allgather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD), "allgather");
  size_t total = 0;
  const std::vector<int> offsets = Displacements(sizes, &total);
  std::string all(total, '\0');
  Check(MPI_Allgatherv(payload.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(),
                       MPI_CHAR, MPI_COMM_WORLD),
        "allgatherv");
  std::vector<std::string> out;
  for (int r = 0; r < size_; ++r) out.push_back(all.substr(offsets[r], sizes[r]));
  return out;
}

void Cluster::Abort(int code) const {
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace safevln
