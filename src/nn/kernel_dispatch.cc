#include "safevln/nn/kernel_dispatch.h"

#include <cstdio>
#include <cstdlib>

namespace safevln {
namespace {

constexpr const char* kVariables[] = {"ATEN_CPU_CAPABILITY", "DNNL_MAX_CPU_ISA",
                                      "OPENBLAS_CORETYPE"};

}  // namespace

nlohmann::json PinTrainingKernels() {
  setenv("ATEN_CPU_CAPABILITY", "avx2", /*overwrite=*/0);
  setenv("DNNL_MAX_CPU_ISA", "AVX2", /*overwrite=*/0);
  if (!std::getenv("OPENBLAS_CORETYPE")) {
    std::fprintf(stderr,
                 "note: OPENBLAS_CORETYPE is unset, so OpenBLAS picks its kernels by CPU and the "
                 "result bits depend on the machine; set OPENBLAS_CORETYPE=Haswell to pin them\n");
  }
  return KernelDispatch();
}

nlohmann::json KernelDispatch() {
  nlohmann::json j;
  for (const char* v : kVariables) {
    const char* value = std::getenv(v);
    j[v] = value ? value : "(unset)";
  }
  return j;
}

}  // namespace safevln
