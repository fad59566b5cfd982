// A uniform grid over a fixed set of points for fixed-radius neighbour queries: points sorted by cell, cells
// found through an open-addressing hash table, so memory follows the points and not the bounding box.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace voxshell {

class PointGrid {
 public:
  PointGrid(const std::vector<Vec3>& points, double cell) : pts_(points), inv_(1.0 / cell) {
    std::vector<std::pair<uint64_t, uint32_t>> keyed(points.size());
    for (uint32_t i = 0; i < points.size(); ++i) keyed[i] = {key(cell_of(points[i])), i};
    std::sort(keyed.begin(), keyed.end());
    order_.resize(points.size());
    for (size_t i = 0; i < keyed.size(); ++i) order_[i] = keyed[i].second;
    size_t cap = 16;
    while (cap < 2 * keyed.size() + 16) cap *= 2;
    slots_.assign(cap, Slot{kEmpty, 0, 0});
    for (size_t i = 0; i < keyed.size();) {
      size_t j = i;
      while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
      size_t h = hash(keyed[i].first) & (cap - 1);
      while (slots_[h].key != kEmpty) h = (h + 1) & (cap - 1);
      slots_[h] = {keyed[i].first, uint32_t(i), uint32_t(j)};
      i = j;
    }
  }

  // fn(index, squared distance) for every point within r of p.
  template <class Fn>
  void for_each_within(Vec3 p, double r, Fn&& fn) const {
    const int64_t lo[3] = {cell1(p.x - r), cell1(p.y - r), cell1(p.z - r)};
    const int64_t hi[3] = {cell1(p.x + r), cell1(p.y + r), cell1(p.z + r)};
    const double r2 = r * r;
    for (int64_t z = lo[2]; z <= hi[2]; ++z)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t x = lo[0]; x <= hi[0]; ++x) {
          const Slot* s = find(key({x, y, z}));
          if (!s) continue;
          for (uint32_t k = s->begin; k < s->end; ++k) {
            const uint32_t i = order_[k];
            const double d2 = norm2(pts_[i] - p);
            if (d2 <= r2) fn(i, d2);
          }
        }
  }

  // Point indices sorted by cell: queries in this order reuse cached cells.
  const std::vector<uint32_t>& cell_order() const { return order_; }

  // Squared distance to the nearest point within r of p (infinity if none).
  double nearest2_within(Vec3 p, double r) const {
    double best = HUGE_VAL;
    for_each_within(p, r, [&](uint32_t, double d2) { best = std::min(best, d2); });
    return best;
  }

 private:
  struct Cell {
    int64_t x, y, z;
  };
  struct Slot {
    uint64_t key;
    uint32_t begin, end;
  };
  static constexpr uint64_t kEmpty = ~uint64_t(0);
  int64_t cell1(double v) const { return int64_t(std::floor(v * inv_)); }
  Cell cell_of(Vec3 p) const { return {cell1(p.x), cell1(p.y), cell1(p.z)}; }
  // 21 bits a coordinate; cells farther than 2^20 from the origin wrap and share keys, which costs time (more
  // candidates to test by distance) but never correctness.
  static uint64_t key(Cell c) {
    auto b = [](int64_t v) { return uint64_t(v + (int64_t(1) << 20)) & 0x1FFFFF; };
    return b(c.x) | b(c.y) << 21 | b(c.z) << 42;
  }
  static uint64_t hash(uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return k;
  }
  const Slot* find(uint64_t k) const {
    size_t h = hash(k) & (slots_.size() - 1);
    while (slots_[h].key != kEmpty) {
      if (slots_[h].key == k) return &slots_[h];
      h = (h + 1) & (slots_.size() - 1);
    }
    return nullptr;
  }
  const std::vector<Vec3>& pts_;
  double inv_;
  std::vector<uint32_t> order_;
  std::vector<Slot> slots_;
};

}  // namespace voxshell
