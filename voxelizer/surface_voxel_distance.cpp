#include "voxelizer/surface_voxel_distance.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace voxshell {
namespace {

// Set bits of x, inline (the baseline x86-64 build has no POPCNT instruction: __builtin_popcountll is a call
// into libgcc there).
inline uint32_t popcount64(uint64_t x) {
  x -= (x >> 1) & 0x5555555555555555ull;
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return uint32_t((x * 0x0101010101010101ull) >> 56);
}

constexpr double kInf = std::numeric_limits<double>::infinity();
// sqrt(3)/2 and a margin for the scan conversion's touching tolerance and rounding.
constexpr double kReach = 0.8660254037844386 + 1e-9;
constexpr int kSlab = 4;      // z-slices a task owns
constexpr size_t kAhead = 4;  // triangles prefetched ahead
constexpr TriangleBvh::Hit kUnknown{kInf, TriangleBvh::kNone, Vec3{}, TriFeature::kFace};

// A triangle's voxel range: centers i + 0.5 within [lo - reach, hi + reach], clipped to the grid.
struct Range {
  int i0, i1, j0, j1, k0, k1;
  bool empty() const { return i0 > i1 || j0 > j1 || k0 > k1; }
};
Range range_of(const GridSpec& g, const Triangle& t) {
  const Vec3 lo{std::min({t.a.x, t.b.x, t.c.x}), std::min({t.a.y, t.b.y, t.c.y}),
                std::min({t.a.z, t.b.z, t.c.z})};
  const Vec3 hi{std::max({t.a.x, t.b.x, t.c.x}), std::max({t.a.y, t.b.y, t.c.y}),
                std::max({t.a.z, t.b.z, t.c.z})};
  auto first = [](double x) { return int(std::max(-1.0, std::ceil(x - kReach - 0.5))); };
  auto last = [](double x, uint32_t n) { return int(std::min(double(n), std::floor(x + kReach - 0.5))); };
  Range r{first(lo.x), last(hi.x, g.nx), first(lo.y), last(hi.y, g.ny), first(lo.z), last(hi.z, g.nz)};
  r.i0 = std::max(r.i0, 0), r.j0 = std::max(r.j0, 0), r.k0 = std::max(r.k0, 0);
  r.i1 = std::min(r.i1, int(g.nx) - 1), r.j1 = std::min(r.j1, int(g.ny) - 1),
  r.k1 = std::min(r.k1, int(g.nz) - 1);
  return r;
}

// The triangles binned by the slabs their range meets (counting sort): slab s holds bins[start[s] ..
// start[s + 1]).
struct SlabBins {
  std::vector<Range> ranges;
  std::vector<size_t> start;
  std::vector<uint32_t> bins;
};
SlabBins bin_by_slab(const GridSpec& g, const std::vector<Triangle>& tris, int slabs) {
  SlabBins b;
  b.start.assign(size_t(slabs) + 1, 0);
  b.ranges.resize(tris.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, tris.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t t = r.begin(); t != r.end(); ++t) b.ranges[t] = range_of(g, tris[t]);
                    });
  for (const Range& r : b.ranges)
    if (!r.empty())
      for (int s = r.k0 / kSlab; s <= r.k1 / kSlab; ++s) ++b.start[size_t(s) + 1];
  for (int s = 0; s < slabs; ++s) b.start[size_t(s) + 1] += b.start[size_t(s)];
  b.bins.resize(b.start.back());
  std::vector<size_t> fill(b.start.begin(), b.start.end() - 1);
  for (size_t t = 0; t < tris.size(); ++t) {
    const Range& r = b.ranges[t];
    if (!r.empty())
      for (int s = r.k0 / kSlab; s <= r.k1 / kSlab; ++s) b.bins[fill[size_t(s)]++] = uint32_t(t);
  }
  return b;
}

// One slab's seeds as one bit a voxel, rows padded to whole 64-bit words, with each word's rank (the seeds
// before it in its row): a triangle finds a row's seeds in its stretch with a word or two and popcounts
// rather than a binary search in the row. hits: the slab's seeds' answers so far, from its first seed on.
struct Slab {
  int z0 = 0, z1 = 0;
  size_t first = 0, end = 0;  // the slab's seeds
  std::vector<uint64_t> bits;
  std::vector<uint32_t> rank;
  std::vector<TriangleBvh::Hit> hits;

  void load(const GridSpec& g, int s, const std::vector<uint64_t>& seeds,
            const std::vector<size_t>& row_start, size_t words_per_row) {
    const uint64_t nx = g.nx, ny = g.ny;
    bits.resize(size_t(kSlab) * ny * words_per_row);
    rank.resize(bits.size());
    z0 = s * kSlab, z1 = std::min(int(g.nz), z0 + kSlab) - 1;
    first = row_start[size_t(z0) * ny], end = row_start[size_t(z1 + 1) * ny];
    hits.assign(end - first, kUnknown);
    std::fill(bits.begin(), bits.end(), 0);
    for (int k = z0; k <= z1; ++k)
      for (uint64_t j = 0; j < ny; ++j) {
        const uint64_t row = j + uint64_t(k) * ny;
        const size_t base = (size_t(k - z0) * ny + j) * words_per_row;
        for (size_t q = row_start[row]; q < row_start[row + 1]; ++q) {
          const uint64_t i = seeds[q] - row * nx;
          bits[base + i / 64] |= uint64_t(1) << (i % 64);
        }
        uint32_t before = 0;
        for (size_t q = 0; q < words_per_row; ++q) {
          rank[base + q] = before;
          before += popcount64(bits[base + q]);
        }
      }
  }
};

// Triangle t against the slab's seeds in its range: each seed keeps the nearest triangle, the lowest index
// among equidistant ones.
void scatter(const GridSpec& g, const std::vector<Triangle>& tris, uint32_t t, const Range& r,
             const std::vector<size_t>& row_start, size_t words_per_row, Slab& slab) {
  const uint64_t ny = g.ny;
  const Triangle& tri = tris[t];
  // Supporting plane (unit normal): most centers in the box are farther than the reach from it.
  Vec3 nrm = cross(tri.b - tri.a, tri.c - tri.a);
  const double len = std::sqrt(norm2(nrm));
  const bool use_plane = !tri.degenerate && len > 0;
  if (use_plane) nrm = nrm * (1.0 / len);
  for (int k = std::max(r.k0, slab.z0); k <= std::min(r.k1, slab.z1); ++k)
    for (int j = r.j0; j <= r.j1; ++j) {
      const uint64_t row = uint64_t(j) + uint64_t(k) * ny;
      const size_t base = (size_t(k - slab.z0) * ny + size_t(j)) * words_per_row;
      for (int q = r.i0 / 64; q <= r.i1 / 64; ++q) {
        const uint64_t word = slab.bits[base + size_t(q)];
        const int lo_bit = std::max(r.i0 - 64 * q, 0), hi_bit = std::min(r.i1 - 64 * q, 63);
        const uint64_t m0 = word & (~uint64_t(0) << lo_bit) & (~uint64_t(0) >> (63 - hi_bit));
        if (!m0) continue;
        // The seeds of the word below lo_bit, then one more for each bit taken.
        size_t next_id = row_start[row] + slab.rank[base + size_t(q)] +
                         size_t(popcount64(word & ((uint64_t(1) << lo_bit) - 1)));
        for (uint64_t m = m0; m; m &= m - 1) {
          const int bit = __builtin_ctzll(m);
          const size_t id = next_id++;
          const Vec3 p{double(64 * q + bit) + 0.5, j + 0.5, k + 0.5};
          TriangleBvh::Hit& h = slab.hits[id - slab.first];
          // The plane's distance bounds the triangle's from below: beyond the reach, or beyond the best so
          // far (ties go on, for the lowest index), the triangle cannot win.
          if (use_plane) {
            const double hp = dot(nrm, p - tri.a);
            if (std::fabs(hp) > kReach || hp * hp > h.dist2) continue;
          }
          const ClosestPoint cp = closest_on_triangle(p, tri.a, tri.b, tri.c, tri.degenerate);
          if (cp.dist2 < h.dist2 || (cp.dist2 == h.dist2 && t < h.triangle))
            h = {cp.dist2, t, cp.point, cp.feature};
        }
      }
    }
}

// The seeds no triangle within the reach decided, by a tree: bvh if given, else one of tris' own (whose
// sources map its reordered triangles back to tris' indices).
void decide_by_tree(const GridSpec& g, const std::vector<Triangle>& tris, const TriangleBvh* bvh,
                    const std::vector<uint64_t>& seeds, const std::vector<size_t>& rest,
                    const std::function<void(size_t, const TriangleBvh::Hit&)>& done) {
  const uint64_t nx = g.nx, ny = g.ny;
  std::unique_ptr<TriangleBvh> own;
  if (!bvh) {
    std::vector<Triangle> copy(tris);
    for (size_t t = 0; t < copy.size(); ++t) copy[t].source = uint32_t(t);
    own = std::make_unique<TriangleBvh>(std::move(copy));
  }
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, rest.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t q = r.begin(); q != r.end(); ++q) {
          const size_t s = rest[q];
          const uint64_t v = seeds[s];
          const Vec3 p{double(v % nx) + 0.5, double(v / nx % ny) + 0.5, double(v / nx / ny) + 0.5};
          if (bvh) {
            done(s, bvh->nearest(p, kInf));
          } else {
            TriangleBvh::Hit h = own->nearest(p, kInf);
            h.triangle = own->triangles()[h.triangle].source;
            done(s, h);
          }
        }
      });
}

}  // namespace

void surface_voxel_distance(const GridSpec& g, const std::vector<Triangle>& tris, const TriangleBvh* bvh,
                            const std::vector<uint64_t>& seeds, const std::vector<size_t>& row_start,
                            Progress& progress,
                            const std::function<void(size_t, const TriangleBvh::Hit&)>& done) {
  if (seeds.empty()) return;
  const int slabs = int((g.nz + kSlab - 1) / kSlab);
  const SlabBins b = bin_by_slab(g, tris, slabs);
  // A candidate beyond the reach may hide a nearer triangle outside the boxes searched; and a voxel may have
  // no candidate at all (a caller's surface voxel that touches none of these triangles): the tree decides
  // those.
  auto decided = [&](const TriangleBvh::Hit& h) {
    return h.triangle != TriangleBvh::kNone && h.dist2 <= kReach * kReach;
  };
  tbb::enumerable_thread_specific<std::vector<size_t>> undecided;
  const size_t words_per_row = (size_t(g.nx) + 63) / 64;
  tbb::parallel_for(tbb::blocked_range<int>(0, slabs, 1), [&](const tbb::blocked_range<int>& sr) {
    Slab slab;
    for (int s = sr.begin(); s != sr.end(); ++s) {
      slab.load(g, s, seeds, row_start, words_per_row);
      for (size_t i = b.start[size_t(s)]; i < b.start[size_t(s) + 1]; ++i) {
        // The bin's triangles lie all over the mesh's arrays: ask for the ones a few steps ahead.
        if (i + kAhead < b.start[size_t(s) + 1]) {
          const uint32_t ahead = b.bins[i + kAhead];
          __builtin_prefetch(&tris[ahead]);
          __builtin_prefetch(reinterpret_cast<const char*>(&tris[ahead]) + 64);
          __builtin_prefetch(&b.ranges[ahead]);
        }
        scatter(g, tris, b.bins[i], b.ranges[b.bins[i]], row_start, words_per_row, slab);
      }
      for (size_t id = slab.first; id < slab.end; ++id) {
        if (decided(slab.hits[id - slab.first]))
          done(id, slab.hits[id - slab.first]);
        else
          undecided.local().push_back(id);
      }
      if (!progress.advance(1)) return;
    }
  });
  std::vector<size_t> rest;
  for (const auto& u : undecided) rest.insert(rest.end(), u.begin(), u.end());
  if (rest.empty() || progress.cancelled()) return;
  decide_by_tree(g, tris, bvh, seeds, rest, done);
}

std::vector<TriangleBvh::Hit> surface_voxel_distance(const GridSpec& g, const std::vector<Triangle>& tris,
                                                     const TriangleBvh* bvh,
                                                     const std::vector<uint64_t>& seeds,
                                                     const std::vector<size_t>& row_start,
                                                     Progress& progress) {
  std::vector<TriangleBvh::Hit> out(
      seeds.size(), TriangleBvh::Hit{HUGE_VAL, TriangleBvh::kNone, Vec3{}, TriFeature::kFace});
  surface_voxel_distance(g, tris, bvh, seeds, row_start, progress,
                         [&](size_t s, const TriangleBvh::Hit& h) { out[s] = h; });
  return out;
}

}  // namespace voxshell
