// Which CPU kernels LibTorch (ATen) and oneDNN run. Both pick the widest instruction set the
// CPU has, and different kernels round differently: on an AVX-512 machine oneDNN's AVX-512
// convolutions and ATen's scalar fallback each change a training run's result bits, while
// OpenBLAS's core type does not (docs/model-card.md). Training pins both to AVX2, which every
// x86-64 CPU of the last decade has, so that the bits do not depend on the machine's ISA.
#pragma once

#include <nlohmann/json.hpp>

namespace safevln {

// Sets ATEN_CPU_CAPABILITY=avx2 and DNNL_MAX_CPU_ISA=AVX2 unless the environment already sets
// them (the user's choice wins and is recorded). Must run before the process's first tensor
// operation: both libraries read the variables once, at first use. Returns the values in
// effect, for manifests.
nlohmann::json PinTrainingKernels();

// The values in effect ("(unset)" = the machine's widest), without changing them.
nlohmann::json KernelDispatch();

}  // namespace safevln
