// Loops that the compiler vectorises get one body per instruction set, chosen when the program starts (GCC
// function multi-versioning): the build targets baseline x86-64, whose 4-float SSE vectors would otherwise be
// all a 16-float AVX-512 machine uses. Not under the sanitizers (an ifunc resolver runs before their runtime
// is set up) nor with other compilers: there the baseline body is the only one.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
#define VOXSHELL_WIDE_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define VOXSHELL_WIDE_CLONES
#endif
