// The process's instruction-set level (voxshell/cpu.h): the CPU's, lowered by VOXSHELL_ISA.
#include "voxshell/cpu.h"

#include <cstdlib>
#include <cstring>

namespace {

uint32_t cpu_level() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl"))
    return VS_ISA_AVX512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return VS_ISA_AVX2;
#endif
  return VS_ISA_PORTABLE;
}

uint32_t process_level() {
  const uint32_t cpu = cpu_level();
  const char* env = std::getenv("VOXSHELL_ISA");
  if (!env) return cpu;
  for (uint32_t isa = VS_ISA_PORTABLE; isa <= VS_ISA_AVX512; ++isa)
    if (std::strcmp(env, vs_isa_name(isa)) == 0) return isa < cpu ? isa : cpu;
  return cpu;
}

}  // namespace

extern "C" uint32_t vs_cpu_isa(void) {
  // Decided once, the first time anyone asks (the kernels' tables do so while the library loads).
  static const uint32_t level = process_level();
  return level;
}

extern "C" const char* vs_isa_name(uint32_t isa) {
  switch (isa) {
    case VS_ISA_PORTABLE:
      return "portable";
    case VS_ISA_AVX2:
      return "avx2";
    case VS_ISA_AVX512:
      return "avx512";
  }
  return "unknown";
}
