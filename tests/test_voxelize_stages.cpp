// The voxelizer's stages one at a time (voxelize.cpp chains them): the set-up, the sign tests, the band
// dilation, the voxel classes, the signing rule and each method's distance pass, run alone on a box whose
// signed distance is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/test_util.h"
#include "voxelizer/band_dilation.h"
#include "voxelizer/chamfer_distance_pass.h"
#include "voxelizer/edt_distance_pass.h"
#include "voxelizer/exact_distance_pass.h"
#include "voxelizer/flood_fill.h"
#include "voxelizer/inside_outside.h"
#include "voxelizer/scan_convert.h"
#include "voxelizer/sign_tests.h"
#include "voxelizer/signed_clamp.h"
#include "voxelizer/surface_seeds.h"
#include "voxelizer/voxelize_setup.h"

namespace voxshell {
namespace {

const Vec3 kLo{0.1, 0.2, 0.15}, kHi{0.9, 0.7, 0.8};

// The stages before the distance passes, for a flood-mode voxelization of `mesh`: what voxelize() does up
// to there, without its side tasks.
struct Prepared {
  TriangleMesh mesh;
  VoxelizeReport report;
  VoxelGeometry geo;
  std::unique_ptr<SignTests> signs;
  VoxelStates state;
  std::vector<RowSpan> solid;
  std::unique_ptr<TriangleBvh> bvh;
  GridVector<float> values;
  SignedClamp clamp{};
};

void prepare(Prepared& p, const VoxelizeOptions& opt) {
  ASSERT_TRUE(check_voxelize_options(p.mesh, opt).ok());
  auto geo = set_up_geometry(p.mesh, opt, p.report);
  ASSERT_TRUE(geo.ok()) << geo.status().message();
  p.geo = std::move(geo.value());
  const GridSpec& g = p.geo.grid;
  p.signs = std::make_unique<SignTests>(p.geo.vertices, p.mesh.triangles);
  p.signs->orient();
  p.signs->build_flood_signs();
  p.state = open_states(g.count());
  Progress progress(nullptr);
  ASSERT_TRUE(scan_convert(g, p.geo.triangles, p.state, nullptr, progress).ok());
  flood_fill_exterior(g, p.state, &p.solid);
  p.bvh = std::make_unique<TriangleBvh>(p.geo.triangles);
  p.clamp = SignedClamp::of(opt.band_in, opt.band_out, g.voxel_size);
  p.values.assign(g.count(), p.clamp.far_exterior());
}

// The box's signed distance at the center of voxel v, mesh units.
double box_distance_at(const GridSpec& g, size_t v) {
  return test::box_signed_distance(g.origin + (g.corner_local(v) + Vec3{0.5, 0.5, 0.5}) * g.voxel_size, kLo,
                                   kHi);
}

// Runs one method's pass over the prepared box and checks every voxel against the closed form: within
// [lo_error, hi_error] voxels of the clamped true distance (positive: farther from the surface than true).
void check_pass(vs_method method, double lo_error, double hi_error) {
  Prepared p;
  p.mesh = test::make_box(kLo, kHi);
  VoxelizeOptions opt;
  opt.resolution = 40;
  opt.method = method;
  opt.band_out = 2.5;
  ASSERT_NO_FATAL_FAILURE(prepare(p, opt));
  const GridSpec& g = p.geo.grid;
  Progress progress(nullptr);
  StageTimer clock(nullptr);
  // The exact pass measures to the tree's triangles (in the tree's order); the others need no tree.
  const bool exact = method == VS_METHOD_EXACT;
  const DistancePassInput in{g,
                             &p.solid,
                             exact ? p.bvh->triangles() : p.geo.triangles,
                             exact ? p.bvh.get() : nullptr,
                             *p.signs,
                             p.clamp,
                             true};
  DistancePassOutput out{p.state, p.values};
  SurfaceSeeds seeds;
  if (method != VS_METHOD_EXACT) {
    ASSERT_TRUE(
        find_surface_seeds(g, p.state, &p.solid, p.geo.triangles, nullptr, *p.signs, progress, &seeds).ok());
  }
  Status s = method == VS_METHOD_EXACT ? exact_distance_pass(in, out, progress, clock)
             : method == VS_METHOD_EDT
                 ? edt_distance_pass(in, seeds, out, clock)
                 : chamfer_distance_pass(
                       in, seeds,
                       method == VS_METHOD_CHAMFER ? ChamferMask::kChamfer345 : ChamferMask::kChamfer5x5x5,
                       out, clock);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(out.counts[0] + out.counts[1] + out.counts[2], g.count());
  const double h = g.voxel_size, band = opt.band_out * h;
  size_t inside = 0, checked = 0;
  for (size_t v = 0; v < g.count(); ++v) {
    const double truth = box_distance_at(g, v);
    const uint8_t cls = p.state[v];
    // Classes: a voxel whose center is a voxel or more inside is interior, a voxel or more outside exterior.
    if (truth > h) {
      EXPECT_EQ(cls, VS_VOXEL_INTERIOR) << v;
    }
    if (truth < -h) {
      EXPECT_EQ(cls, VS_VOXEL_EXTERIOR) << v;
    }
    inside += cls == VS_VOXEL_INTERIOR;
    const double got = p.values[v];
    if (truth <= -band - 2 * h) {  // beyond the band: the far exterior
      EXPECT_EQ(got, double(p.clamp.far_exterior())) << v;
      continue;
    }
    const double want = std::max(truth, -band);
    // Error away from the surface: deeper inside, or farther outside, is positive.
    const double away = (truth >= 0 ? got - want : want - got) / h;
    if (truth >= 0 || truth > -band + 2 * h) {  // inside, or well within the band (no clamp at its edge)
      EXPECT_GE(away, lo_error - 1e-5) << "voxel " << v << " true " << truth / h << " got " << got / h;
      EXPECT_LE(away, hi_error + 1e-5) << "voxel " << v << " true " << truth / h << " got " << got / h;
      ++checked;
    }
  }
  EXPECT_GT(inside, size_t(1000));
  EXPECT_GT(checked, size_t(5000));
}

TEST(VoxelizeStages, ExactPassIsTheClosedFormDistance) {
  check_pass(VS_METHOD_EXACT, -1e-6, 1e-6);
}

// Never below exact, at most sqrt(3) voxels above (edt_distance_pass.h).
TEST(VoxelizeStages, EdtPassIsWithinItsEnvelope) {
  check_pass(VS_METHOD_EDT, -1e-6, std::sqrt(3.0));
}

// Exact seeds plus chamfer paths: the <3,4,5> mask's -5.7 % .. +10.6 % of the distance from the seeds, on a
// box depth of at most 12 voxels; the 5x5x5 mask's 0 .. +4.9 %.
TEST(VoxelizeStages, ChamferPassesAreWithinTheirEnvelopes) {
  check_pass(VS_METHOD_CHAMFER, -0.057 * 12, 0.106 * 12);
  check_pass(VS_METHOD_CHAMFER5, -1e-6, 0.049 * 12 + 0.5);
}

TEST(VoxelizeStages, SignedClampSignsAndClampsToTheBands) {
  const SignedClamp c = SignedClamp::of(2.0, 1.5, 0.1);
  EXPECT_FLOAT_EQ(c(1.0, true), 0.1f);
  EXPECT_FLOAT_EQ(c(5.0, true), 0.2f);  // band_in
  EXPECT_FLOAT_EQ(c(1.0, false), -0.1f);
  EXPECT_FLOAT_EQ(c(5.0, false), -0.15f);  // band_out
  EXPECT_EQ(c.far_exterior(), c(HUGE_VAL, false));
  const SignedClamp whole = SignedClamp::of(-1, 3, 0.5);
  EXPECT_FLOAT_EQ(whole(1e6, true), 5e5f);  // no inner band
}

// The band equals a brute-force Chebyshev dilation of the surface voxels.
TEST(VoxelizeStages, SurfaceBandIsTheChebyshevDilation) {
  GridSpec g;
  g.nx = 23, g.ny = 17, g.nz = 11;
  VoxelStates state = open_states(g.count());
  std::mt19937 rng(5);
  for (int s = 0; s < 12; ++s) state[rng() % g.count()] = kSurface;
  for (int r : {0, 1, 2, 3}) {
    const GridVector<uint8_t> band = surface_band(g, state, r);
    for (uint32_t k = 0; k < g.nz; ++k)
      for (uint32_t j = 0; j < g.ny; ++j)
        for (uint32_t i = 0; i < g.nx; ++i) {
          bool near = false;
          for (int dk = -r; dk <= r && !near; ++dk)
            for (int dj = -r; dj <= r && !near; ++dj)
              for (int di = -r; di <= r && !near; ++di) {
                const int64_t x = int64_t(i) + di, y = int64_t(j) + dj, z = int64_t(k) + dk;
                if (x < 0 || y < 0 || z < 0 || x >= g.nx || y >= g.ny || z >= g.nz) continue;
                near = state[g.index(uint32_t(x), uint32_t(y), uint32_t(z))] == kSurface;
              }
          ASSERT_EQ(band[g.index(i, j, k)], near ? 1 : 0) << "r " << r << " at " << i << " " << j << " " << k;
        }
  }
}

// classify_row() writes the voxels outside the span as exterior without reading them and counts them so.
TEST(VoxelizeStages, ClassifyRowTakesTheSpanAsTheOnlyNonExterior) {
  uint8_t row[10] = {kOpen, kOpen, kSurface, kOpen, kOpen, kExterior, kSurface, kOpen, kOpen, kOpen};
  uint64_t counts[3] = {0, 0, 0};
  classify_row(row, 10, RowSpan{2, 7}, counts);
  const uint8_t want[10] = {
      0, 0, VS_VOXEL_SURFACE, VS_VOXEL_INTERIOR, VS_VOXEL_INTERIOR, VS_VOXEL_EXTERIOR, VS_VOXEL_SURFACE, 0,
      0, 0};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(row[i], want[i]) << i;
  EXPECT_EQ(counts[VS_VOXEL_EXTERIOR], 6u);
  EXPECT_EQ(counts[VS_VOXEL_SURFACE], 2u);
  EXPECT_EQ(counts[VS_VOXEL_INTERIOR], 2u);
}

// The leak check finds nothing on a closed box (flood mode, no winding number needed) and flags a box with an
// open face; winding mode classifies the open box's inside as the closed box's flood fill does.
TEST(VoxelizeStages, InsideOutsideChecksTheFloodFillAndClassifiesByWinding) {
  for (bool open : {false, true}) {
    Prepared p;
    p.mesh = test::make_box(kLo, kHi);
    if (open) p.mesh.triangles.erase(p.mesh.triangles.begin() + 2, p.mesh.triangles.begin() + 4);
    VoxelizeOptions opt;
    opt.resolution = 32;
    ASSERT_NO_FATAL_FAILURE(prepare(p, opt));
    Progress progress(nullptr);
    StageTimer clock(nullptr);
    ASSERT_TRUE(classify_inside_outside(p.geo.grid, SignMode::kFlood, p.signs->winding(), p.state, p.report,
                                        progress, clock)
                    .ok());
    EXPECT_EQ(p.report.leak_check_skipped, !open);
    EXPECT_EQ(find_warning(p.report.warnings, WarningCode::kFloodFillLeak) != nullptr, open);
    if (!open) continue;
    p.signs->build_winding();
    ASSERT_TRUE(classify_inside_outside(p.geo.grid, SignMode::kWinding, p.signs->winding(), p.state, p.report,
                                        progress, clock)
                    .ok());
    size_t wrong = 0;
    for (size_t v = 0; v < p.geo.grid.count(); ++v) {
      const double truth = box_distance_at(p.geo.grid, v) / p.geo.grid.voxel_size;
      if (p.state[v] == kSurface || std::fabs(truth) < 1) continue;
      wrong += (p.state[v] == kOpen) != (truth > 0);
    }
    EXPECT_EQ(wrong, 0u);
  }
}

}  // namespace
}  // namespace voxshell
