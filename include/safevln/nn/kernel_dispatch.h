// Which CPU kernels LibTorch (ATen), oneDNN and OpenBLAS run. Each picks the widest
// instruction set the CPU has, and different kernels round differently: on an AVX-512 machine
// oneDNN's AVX-512 convolutions, OpenBLAS's SkylakeX kernels and ATen's scalar fallback each
// change a training run's result bits (docs/model-card.md). Training pins ATen and oneDNN to
// AVX2, which every x86-64 CPU of the last decade has. OpenBLAS reads OPENBLAS_CORETYPE when
// it is loaded (with libtorch, when the process makes its first model); it is left to the
// environment (OPENBLAS_CORETYPE=Haswell), where the user sees and records it.
#pragma once

#include <nlohmann/json.hpp>

namespace safevln {

// Sets ATEN_CPU_CAPABILITY=avx2 and DNNL_MAX_CPU_ISA=AVX2 unless the environment already sets
// them (the user's choice wins and is recorded), and warns on stderr when OPENBLAS_CORETYPE is
// unset. Must run before the process's first tensor operation: both libraries read the
// variables once, at first use. Returns the values in effect, for manifests.
nlohmann::json PinTrainingKernels();

// The values in effect ("(unset)" = the machine's widest), without changing them.
nlohmann::json KernelDispatch();

}  // namespace safevln
