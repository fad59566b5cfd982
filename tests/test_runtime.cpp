// The runtime's voxmap reader: checksums, golden header bytes, sampling, and corrupt input.
#include <gtest/gtest.h>
#include <xxhash.h>

#include <cmath>
#include <cstring>
#include <random>

#include "formats/voxmap_file.h"
#include "voxshell/voxmap.h"
#include "voxshell/vxm_layout.h"

namespace voxshell {
namespace {

TEST(XXH64, MatchesLibxxhash) {
  std::mt19937_64 rng(7);
  std::string data(1000, '\0');
  for (char& c : data) c = char(rng());
  for (size_t len : {0, 1, 3, 4, 7, 8, 15, 31, 32, 33, 63, 64, 100, 999, 1000})
    for (uint64_t seed : {0ull, 1ull, 0x9E3779B97F4A7C15ull})
      EXPECT_EQ(vs_xxh64(data.data(), len, seed), XXH64(data.data(), len, seed)) << len;
}

// A 3x2x2 map whose values are a known linear function of the voxel center.
VoxmapData linear_map() {
  VoxmapData m;
  m.dims[0] = 3;
  m.dims[1] = 2;
  m.dims[2] = 2;
  m.origin = {10, -5, 0.25};
  m.voxel_size = 0.5;
  m.method = VS_METHOD_EDT;
  m.band_in = 4;
  m.band_out = 2;
  m.source_hash = 0x0123456789ABCDEFull;
  m.build_params = "{\"test\":true}";
  for (uint32_t k = 0; k < 2; ++k)
    for (uint32_t j = 0; j < 2; ++j)
      for (uint32_t i = 0; i < 3; ++i) {
        m.values.push_back(float(0.25 * i - 0.5 * j + 0.125 * k));
        m.classes.push_back(uint8_t((i + j + k) % 3));
      }
  return m;
}

TEST(VoxmapFile, HeaderHasTheSpecifiedLayout) {
  const std::string b = encode_voxmap(linear_map(), VS_ENCODING_F32);
  // Golden bytes of the fixed header fields (formats/VXM_SPEC.md).
  EXPECT_EQ(b.substr(0, 8), "VOXSHVXM");
  auto u32 = [&](size_t o) {
    uint32_t v;
    std::memcpy(&v, b.data() + o, 4);
    return v;
  };
  auto f64 = [&](size_t o) {
    double v;
    std::memcpy(&v, b.data() + o, 8);
    return v;
  };
  auto u64 = [&](size_t o) {
    uint64_t v;
    std::memcpy(&v, b.data() + o, 8);
    return v;
  };
  EXPECT_EQ(u32(8), 1u);
  EXPECT_EQ(u32(12), 320u);  // 256 fixed + 13 bytes of JSON, padded to 64
  EXPECT_EQ(u32(16), 3u);
  EXPECT_EQ(u32(20), 2u);
  EXPECT_EQ(u32(24), 2u);
  EXPECT_EQ(u32(28), uint32_t(VS_ENCODING_F32));
  EXPECT_EQ(u32(32), uint32_t(VS_METHOD_EDT));
  EXPECT_EQ(f64(40), 10.0);
  EXPECT_EQ(f64(48), -5.0);
  EXPECT_EQ(f64(56), 0.25);
  EXPECT_EQ(f64(64), 0.5);
  EXPECT_EQ(f64(72), 4.0);
  EXPECT_EQ(f64(80), 2.0);
  EXPECT_EQ(f64(96), -1.0);  // value_min = -band_out * voxel_size
  EXPECT_EQ(u64(112), 0x0123456789ABCDEFull);
  EXPECT_EQ(u64(144), 320u);     // values offset
  EXPECT_EQ(u64(152), 12u * 4);  // values size
  EXPECT_EQ(u64(160), 384u);     // classes offset, 64-aligned
  EXPECT_EQ(u64(168), 3u);       // 12 voxels at 2 bits
  EXPECT_EQ(b.size(), 387u);
  EXPECT_EQ(u32(176), 13u);
  EXPECT_EQ(b.substr(256, 13), "{\"test\":true}");
  // Little-endian float32 of voxel 1 (0.25) at the values offset + 4.
  const unsigned char* p = reinterpret_cast<const unsigned char*>(b.data()) + 324;
  EXPECT_EQ(p[0], 0x00);
  EXPECT_EQ(p[1], 0x00);
  EXPECT_EQ(p[2], 0x80);
  EXPECT_EQ(p[3], 0x3E);
}

TEST(VoxmapFile, RoundTripAndSampling) {
  const VoxmapData m = linear_map();
  for (vs_encoding enc : {VS_ENCODING_F32, VS_ENCODING_I16}) {
    const std::string b = encode_voxmap(m, enc);
    vs_voxmap v;
    ASSERT_EQ(vs_voxmap_open(b.data(), b.size(), VS_VERIFY_PAYLOAD, &v), VS_OK);
    EXPECT_EQ(v.counts[0] + v.counts[1] + v.counts[2], 12u);
    const double tol = enc == VS_ENCODING_F32 ? 0 : v.value_scale / 2 + 1e-7;
    size_t idx = 0;
    for (uint32_t k = 0; k < 2; ++k)
      for (uint32_t j = 0; j < 2; ++j)
        for (uint32_t i = 0; i < 3; ++i, ++idx) {
          EXPECT_NEAR(vs_voxmap_value(&v, i, j, k), m.values[idx], tol);
          EXPECT_EQ(vs_voxmap_class(&v, i, j, k), m.classes[idx]);
          // Nearest: any point inside the voxel gives its value.
          const double p[3] = {10 + 0.5 * (i + 0.9), -5 + 0.5 * (j + 0.1), 0.25 + 0.5 * (k + 0.5)};
          EXPECT_NEAR(vs_voxmap_sample_nearest(&v, p), m.values[idx], tol);
        }
    // Trilinear reproduces a linear field between centers: value = 0.25 i - 0.5 j + 0.125 k at center
    // (i,j,k).
    const double ci = 1.3, cj = 0.6, ck = 0.2;
    const double p[3] = {10 + 0.5 * (ci + 0.5), -5 + 0.5 * (cj + 0.5), 0.25 + 0.5 * (ck + 0.5)};
    EXPECT_NEAR(vs_voxmap_sample_trilinear(&v, p), 0.25 * ci - 0.5 * cj + 0.125 * ck, 1e-6 + 4 * tol);
    // Outside the grid, and NaN: the far exterior.
    const double far[3] = {0, 0, 0}, nan[3] = {NAN, -4.5, 0.5};
    EXPECT_EQ(vs_voxmap_sample_nearest(&v, far), float(v.value_min));
    EXPECT_EQ(vs_voxmap_sample_trilinear(&v, nan), float(v.value_min));
  }
}

TEST(VoxmapFile, EveryTruncationIsRejected) {
  const std::string b = encode_voxmap(linear_map(), VS_ENCODING_F32);
  for (size_t len = 0; len < b.size(); ++len) {
    vs_voxmap v;
    const vs_status s = vs_voxmap_open(b.data(), len, VS_VERIFY_PAYLOAD, &v);
    EXPECT_NE(s, VS_OK) << len;
    EXPECT_EQ(v.values, nullptr);
  }
}

TEST(VoxmapFile, EveryFlippedByteIsRejected) {
  const std::string good = encode_voxmap(linear_map(), VS_ENCODING_I16);
  for (size_t i = 0; i < good.size(); ++i) {
    std::string b = good;
    b[i] = char(b[i] ^ 0x5A);
    vs_voxmap v;
    const vs_status s = vs_voxmap_open(b.data(), b.size(), VS_VERIFY_PAYLOAD, &v);
    EXPECT_NE(s, VS_OK) << "byte " << i;
  }
  vs_voxmap v;
  std::string b = good;
  b[b.size() - 1] ^= 1;  // a class bit: only the payload check sees it
  EXPECT_EQ(vs_voxmap_open(b.data(), b.size(), 0, &v), VS_OK);
  EXPECT_EQ(vs_voxmap_open(b.data(), b.size(), VS_VERIFY_PAYLOAD, &v), VS_ERR_PAYLOAD_CHECKSUM);
}

TEST(VoxmapFile, RandomGarbageNeverCrashes) {
  std::mt19937 rng(3);
  const std::string good = encode_voxmap(linear_map(), VS_ENCODING_F32);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string b = good;
    const int flips = 1 + int(rng() % 8);
    for (int f = 0; f < flips; ++f) b[rng() % b.size()] = char(rng());
    b.resize(rng() % (b.size() + 1));
    vs_voxmap v;
    if (vs_voxmap_open(b.data(), b.size(), VS_VERIFY_PAYLOAD, &v) == VS_OK) {
      // Only an unchanged prefix can pass; then reading every voxel stays in bounds.
      for (uint32_t k = 0; k < v.dims[2]; ++k)
        for (uint32_t j = 0; j < v.dims[1]; ++j)
          for (uint32_t i = 0; i < v.dims[0]; ++i) (void)vs_voxmap_value(&v, i, j, k);
    }
  }
  vs_voxmap v;
  EXPECT_EQ(vs_voxmap_open(nullptr, 10, 0, &v), VS_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(vs_voxmap_open(good.data(), good.size(), 0, nullptr), VS_ERR_INVALID_ARGUMENT);
}

TEST(VoxmapFile, NewerVersionIsReportedAsSuch) {
  std::string b = encode_voxmap(linear_map(), VS_ENCODING_F32);
  b[8] = 2;
  vs_voxmap v;
  EXPECT_EQ(vs_voxmap_open(b.data(), b.size(), 0, &v), VS_ERR_UNSUPPORTED_VERSION);
  EXPECT_STRNE(vs_status_message(VS_ERR_UNSUPPORTED_VERSION), "");
}

}  // namespace
}  // namespace voxshell
