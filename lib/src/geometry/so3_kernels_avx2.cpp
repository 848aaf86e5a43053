// The batch SO(3) kernels built with -mavx2 -mfma (CMakeLists.txt sets the
// flags on this file only, on x86-64); so3_kernels.cpp calls them only where
// the CPU has both. Empty elsewhere.
#if defined(RIEMBEZ_HAVE_AVX2_KERNELS)
#define RIEMBEZ_KERNEL_NS avx2
#include "so3_kernels_impl.inc"
#endif
