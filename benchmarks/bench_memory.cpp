// bench_memory: what the contact kernel's memory costs on this machine (benchmarks/RESULTS.md, "Runtime"):
//   1. streaming read bandwidth by working-set size (where the second-level cache ends),
//   2. 16-lane gathers of cache lines spread over a given number of 4 KiB pages of a 512 MB buffer, and over
//      buffers of growing size (how many pages the TLB holds; whether huge pages reach it),
//   3. what one 16-lane gather costs with all, a quarter, or none of its lanes on.
// Prints Markdown tables; every figure is the median of many repetitions (ns or GB/s). Sections 1-3 use
// AVX-512 and are skipped on CPUs without it.
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "runtime/src/simd_dispatch.h"

#if defined(__x86_64__)
// GCC 12's AVX-512 reduction intrinsics start from an uninitialized register (a false positive).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#endif

namespace {

using clock_type = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// 2 MiB-aligned memory, offered as transparent huge pages or refused them, every byte touched.
char* pages_alloc(size_t size, bool huge) {
  const size_t align = size_t(2) << 20;
  char* p = static_cast<char*>(std::aligned_alloc(align, (size + align - 1) / align * align));
  if (!p) return nullptr;
#if defined(MADV_HUGEPAGE)
  madvise(p, size, huge ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
#endif
  std::memset(p, 1, size);
  return p;
}

#if defined(__x86_64__)
VOXSHELL_TARGET_AVX512 double stream_gbs(size_t bytes) {
  const size_t n = bytes / sizeof(float);
  auto* a = static_cast<float*>(std::aligned_alloc(64, n * sizeof(float)));
  for (size_t i = 0; i < n; ++i) a[i] = 1;
  std::vector<double> t;
  for (int r = 0; r < 100; ++r) {
    const auto t0 = clock_type::now();
    __m512 s0 = _mm512_setzero_ps(), s1 = s0, s2 = s0, s3 = s0;
    for (size_t i = 0; i + 64 <= n; i += 64) {
      s0 = _mm512_add_ps(s0, _mm512_load_ps(a + i));
      s1 = _mm512_add_ps(s1, _mm512_load_ps(a + i + 16));
      s2 = _mm512_add_ps(s2, _mm512_load_ps(a + i + 32));
      s3 = _mm512_add_ps(s3, _mm512_load_ps(a + i + 48));
    }
    volatile float sink = _mm512_reduce_add_ps(_mm512_add_ps(_mm512_add_ps(s0, s1), _mm512_add_ps(s2, s3)));
    (void)sink;
    t.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
  }
  std::free(a);
  return double(bytes) / median(t) / 1e9;
}

// ns a read: 16-lane gathers of `offsets` (in ints) into p, in a fixed shuffled order, repeated.
VOXSHELL_TARGET_AVX512 double gather_ns(const char* p, const std::vector<int32_t>& offsets) {
  std::vector<double> t;
  __m512i acc = _mm512_setzero_si512();
  for (int r = 0; r < 100; ++r) {
    const auto t0 = clock_type::now();
    for (size_t i = 0; i + 16 <= offsets.size(); i += 16) {
      const __m512i idx = _mm512_loadu_si512(offsets.data() + i);
      acc = _mm512_add_epi32(acc, _mm512_i32gather_epi32(idx, reinterpret_cast<const int*>(p), 4));
    }
    t.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
  }
  volatile int sink = _mm512_reduce_add_epi32(acc);
  (void)sink;
  return median(t) * 1e9 / double(offsets.size() / 16 * 16);
}

// K lines: in `pages` random 4 KiB pages of a buffer of `size` bytes (0: anywhere in it), as int offsets.
std::vector<int32_t> line_offsets(size_t size, int lines, int pages, std::mt19937& rng) {
  std::vector<int32_t> off(static_cast<size_t>(lines));
  if (pages == 0) {
    for (auto& o : off) o = int32_t(rng() % (size / 64) * 16);
  } else {
    std::vector<size_t> pg(static_cast<size_t>(pages));
    for (auto& x : pg) x = rng() % (size / 4096);
    for (int i = 0; i < lines; ++i) off[size_t(i)] = int32_t(pg[size_t(i % pages)] * 1024 + rng() % 64 * 16);
  }
  std::shuffle(off.begin(), off.end(), rng);
  return off;
}

// ns a gather of 16 random indices into 16 KB (first-level cache), with the lanes of `mask_kind` on: 0 all,
// 1 about a quarter, 2 none.
VOXSHELL_TARGET_AVX512 double masked_gather_ns(int mask_kind) {
  std::vector<int32_t> data(4096, 1);
  std::mt19937 rng(1);
  const int n = 1 << 12;
  std::vector<int32_t> idx(size_t(16) * n);
  for (auto& i : idx) i = int32_t(rng() % 4096);
  std::vector<uint16_t> masks(static_cast<size_t>(n), 0);
  for (auto& m : masks)
    for (int l = 0; l < 16; ++l) m = uint16_t(m | (rng() % 4 == 0) << l);
  std::vector<double> t;
  __m512i acc = _mm512_setzero_si512();
  for (int r = 0; r < 200; ++r) {
    const auto t0 = clock_type::now();
    for (int i = 0; i < n; ++i) {
      const __m512i ix = _mm512_loadu_si512(idx.data() + 16 * i);
      const __mmask16 k = mask_kind == 0   ? __mmask16(0xFFFF)
                          : mask_kind == 1 ? masks[size_t(i)]
                                           : __mmask16(0);
      acc = _mm512_add_epi32(acc, _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), k, ix, data.data(), 4));
    }
    t.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
  }
  volatile int sink = _mm512_reduce_add_epi32(acc);
  (void)sink;
  return median(t) * 1e9 / n;
}
#endif

}  // namespace

int main() {
#if defined(__x86_64__)
  if (!voxshell::simd::avx512()) {
    std::printf("bench_memory: this CPU has no AVX-512; nothing measured\n");
    return 0;
  }
  std::printf("### Streaming read bandwidth\n\n| working set | GB/s |\n|---:|---:|\n");
  for (size_t kb : {512, 1024, 2048, 4096, 8192, 32768, 131072})
    std::printf("| %zu KB | %.1f |\n", kb, stream_gbs(kb << 10));

  const size_t big = size_t(512) << 20;
  const int lines = 10000;
  std::mt19937 rng(1);
  std::printf("\n### 10k cache lines (640 KB) gathered, ns a read\n\n");
  std::printf("| spread | huge pages | no huge pages |\n|---|---:|---:|\n");
  char* huge = pages_alloc(big, true);
  char* small = pages_alloc(big, false);
  if (!huge || !small) return 1;
  for (int pages : {157, 500, 1000, 1500, 2000, 3000, 8000}) {
    const std::vector<int32_t> off = line_offsets(big, lines, pages, rng);
    std::printf("| over %d pages of 512 MB | %.2f | %.2f |\n", pages, gather_ns(huge, off),
                gather_ns(small, off));
  }
  for (size_t mb : {4, 16, 64, 256, 512}) {
    const std::vector<int32_t> off = line_offsets(mb << 20, lines, 0, rng);
    std::printf("| anywhere in %zu MB | %.2f | %.2f |\n", mb, gather_ns(huge, off), gather_ns(small, off));
  }
  std::free(huge);
  std::free(small);

  std::printf("\n### One 16-lane gather from the first-level cache, ns\n\n| lanes on | ns |\n|---|---:|\n");
  std::printf("| 16 | %.2f |\n| about 4 | %.2f |\n| none | %.2f |\n", masked_gather_ns(0),
              masked_gather_ns(1), masked_gather_ns(2));
#else
  std::printf("bench_memory: x86-64 only; nothing measured\n");
#endif
  return 0;
}
