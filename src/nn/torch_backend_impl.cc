// The one symbol libsafevln_nn_torch.so exports for Torch() (torch_backend.cc) to find.
#include "torch_backend_impl.h"

extern "C" __attribute__((visibility("default"))) const safevln::TorchBackend*
safevln_torch_backend_v1() {
  static const safevln::TorchBackendImpl backend;
  return &backend;
}
