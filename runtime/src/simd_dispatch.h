// The SIMD dispatch layer, one header for the whole project: the runtime's contact kernel and the offline
// stages' kernels (closest triangles, the EDT, the triangle-frame batch, the vectorised byte loops) all take
// their compile-time gates, target attributes and run-time choice from here. The choice is vs_cpu_isa()
// (voxshell/cpu.h): the CPU's widest level, lowered by VOXSHELL_ISA.
//
// Levels and what they need (the x86-64 micro-architecture levels, psABI): AVX-512 = F, DQ, BW and VL
// (x86-64-v4 without CD, which nothing here uses); AVX2 = AVX2 and FMA (x86-64-v3's arithmetic).
// Not part of the installed API: offline code includes it as "runtime/src/simd_dispatch.h".
#pragma once
#include "voxshell/cpu.h"

// Bodies written with intrinsics and target attributes: x86-64 with GCC or clang.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define VOXSHELL_X86_SIMD 1
#else
#define VOXSHELL_X86_SIMD 0
#endif

// The offline stages' SIMD bodies are compiled by GCC only and not under the sanitizers: they use
// target_clones (GCC function multi-versioning), whose ifunc resolvers run before a sanitizer's runtime is
// set up, and the sanitizer builds test the portable bodies.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
#define VOXSHELL_OFFLINE_SIMD 1
#else
#define VOXSHELL_OFFLINE_SIMD 0
#endif

// A function compiled for a level; the pragma form for a region of several.
#define VOXSHELL_TARGET_AVX512 __attribute__((target("avx512f,avx512dq,avx512bw,avx512vl")))
#define VOXSHELL_TARGET_AVX2 __attribute__((target("avx2,fma")))
#define VOXSHELL_BEGIN_AVX512 \
  _Pragma("GCC push_options") _Pragma("GCC target(\"avx512f,avx512dq,avx512bw,avx512vl\")")
#define VOXSHELL_END_TARGET _Pragma("GCC pop_options")

// Loops the compiler vectorises get one body per level, picked when the program starts (GCC function
// multi-versioning, by the CPU alone: VOXSHELL_ISA does not reach them; they hold integer and byte loops,
// and float ones without fused operations, whose results do not depend on the body). The build targets
// baseline x86-64, whose 4-float SSE vectors would otherwise be all a 16-float AVX-512 machine uses.
#if VOXSHELL_OFFLINE_SIMD
#define VOXSHELL_WIDE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#define VOXSHELL_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define VOXSHELL_WIDE_CLONES
#define VOXSHELL_AVX2_CLONES
#endif

namespace voxshell::simd {

// The run-time choice, for the bodies above.
inline bool avx512() {
  return vs_cpu_isa() >= VS_ISA_AVX512;
}
inline bool avx2() {
  return vs_cpu_isa() >= VS_ISA_AVX2;
}

}  // namespace voxshell::simd
