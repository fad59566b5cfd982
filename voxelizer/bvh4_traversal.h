// The node step shared by TriangleBvh's queries: the squared distances from a query box (a point: lo == hi)
// to a 4-wide node's child boxes, four at a time, and pushing the children within a threshold, farthest
// first, so that the nearest is visited next.
#pragma once
#include <algorithm>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace voxshell::bvh4 {

struct Entry {
  uint32_t ref;
  float d2;
};

inline void child_d2(const float (&lo_n)[3][4], const float (&hi_n)[3][4], const float lo[3],
                     const float hi[3], float d2[4]) {
#if defined(__SSE2__)
  const __m128 zero = _mm_setzero_ps();
  __m128 sum = zero;
  for (int a = 0; a < 3; ++a) {
    const __m128 d = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_loadu_ps(lo_n[a]), _mm_set1_ps(hi[a])),
                                           _mm_sub_ps(_mm_set1_ps(lo[a]), _mm_loadu_ps(hi_n[a]))),
                                zero);
    sum = _mm_add_ps(sum, _mm_mul_ps(d, d));
  }
  _mm_storeu_ps(d2, sum);
#else
  for (int s = 0; s < 4; ++s) {
    d2[s] = 0;
    for (int a = 0; a < 3; ++a) {
      const float d = std::max(std::max(lo_n[a][s] - hi[a], lo[a] - hi_n[a][s]), 0.0f);
      d2[s] += d * d;
    }
  }
#endif
}

// Pushes the children with d2 <= thr onto stack[top...], farthest first; returns the new top.
inline int push_children(const uint32_t (&child)[4], const float d2[4], float thr, Entry* stack, int top) {
  Entry kids[4];
  int n = 0;
  for (int s = 0; s < 4; ++s) {
    if (!(d2[s] <= thr)) continue;
    int k = n++;
    while (k > 0 && kids[k - 1].d2 < d2[s]) {
      kids[k] = kids[k - 1];
      --k;
    }
    kids[k] = {child[s], d2[s]};
  }
  for (int k = 0; k < n; ++k) stack[top++] = kids[k];
  return top;
}

}  // namespace voxshell::bvh4
