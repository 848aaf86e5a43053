// The batch SO(3) kernels for the baseline ISA (see so3_kernels_impl.inc).
#define RIEMBEZ_KERNEL_NS generic
#include "so3_kernels_impl.inc"
