// Loads the torch half of nn (libsafevln_nn_torch.so) on first use.
#include "torch_backend.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>

#include <algorithm>
#include <mutex>
#include <string>

#include "safevln/core/error.h"

namespace safevln {
namespace {

// SetTorchThreads before the backend is loaded records the value; loading applies it.
std::mutex g_threads_mutex;
bool g_loaded = false;
int g_pending_threads = 0;

// The directory of the library (or executable) holding this function: the build tree and an
// installation both put libsafevln_nn_torch.so beside libsafevln_nn.so.
std::string OwnDirectory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&OwnDirectory), &info) == 0 || info.dli_fname == nullptr) {
    return ".";
  }
  const std::string self = info.dli_fname;
  const size_t slash = self.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : self.substr(0, slash);
  // Canonical, so that a message names <prefix>/lib, not <prefix>/bin/../lib.
  char resolved[PATH_MAX];
  return realpath(dir.c_str(), resolved) ? std::string(resolved) : dir;
}

const TorchBackend* LoadTorchBackend() {
  const std::string path = OwnDirectory() + "/" + kTorchBackendLibrary;
  // RTLD_LOCAL: torch's symbols stay out of the global scope (nothing else should bind to them).
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    std::string why = dlerror();
    if (why.rfind(path + ": ", 0) == 0) why.erase(0, path.size() + 2);  // named once
    ThrowInput(path, "LibTorch backend", "cannot load: " + why);
  }
  using Entry = const TorchBackend* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, kTorchBackendEntry));
  if (entry == nullptr) {
    ThrowInput(path, "LibTorch backend", std::string("no symbol ") + kTorchBackendEntry);
  }
  const TorchBackend* backend = entry();
  std::lock_guard<std::mutex> lock(g_threads_mutex);
  if (g_pending_threads > 0) backend->SetThreads(g_pending_threads);
  g_loaded = true;
  return backend;
}

}  // namespace

const TorchBackend& Torch() {
  // Never unloaded: objects made by the backend (models, tensors) live until exit.
  static const TorchBackend* const backend = LoadTorchBackend();
  return *backend;
}

// A process that has not loaded torch has no torch threads to set: the value is applied when
// it loads, before its first tensor operation, exactly as if it had been set now.
void SetTorchThreads(int threads) {
  std::lock_guard<std::mutex> lock(g_threads_mutex);
  if (g_loaded) {
    Torch().SetThreads(threads);
  } else {
    g_pending_threads = std::max(1, threads);
  }
}

}  // namespace safevln
