/* voxshell runtime: the instruction sets its kernels use, and which one runs on this CPU.
 *
 * Every SIMD kernel (the runtime's contact kernel, the offline voxelizer's) has a portable body and bodies
 * for wider instruction sets, chosen once at run time from what the CPU reports. vs_cpu_isa() is that choice
 * for the whole process. The environment variable VOXSHELL_ISA (portable, avx2 or avx512), read once, lowers
 * it, so that one machine can run and measure the bodies below its best; it never raises it above what the
 * CPU runs (an unknown value is ignored). Thread-safe; no allocation. */
#ifndef VOXSHELL_CPU_H
#define VOXSHELL_CPU_H

#include <stdint.h>

#include "voxshell/export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vs_isa {
  VS_ISA_PORTABLE = 0, /* standard C++ only */
  VS_ISA_AVX2 = 1,     /* x86-64 with AVX2 and FMA */
  VS_ISA_AVX512 =
      2 /* x86-64 with AVX-512 F, DQ, BW and VL (x86-64-v4: Skylake-SP, Ice Lake, Zen 4 and later) */
} vs_isa;

/* The widest instruction set this CPU runs, as lowered by VOXSHELL_ISA: a vs_isa. */
VS_API uint32_t vs_cpu_isa(void);

/* "portable", "avx2", "avx512", or "unknown". */
VS_API const char* vs_isa_name(uint32_t isa);

#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_CPU_H */
