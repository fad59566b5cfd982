// Reader for the compact voxmap file (formats/VXM_SPEC.md). Validates every header field before exposing a
// view, so that a truncated or corrupt file yields a status and never an out-of-bounds read.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "brick_layout.h"
#include "byte_order.h"
#include "voxel_value.h"
#include "voxshell/voxmap.h"
#include "voxshell/vxm_layout.h"

namespace {

using voxshell::detail::rd_f64;
using voxshell::detail::rd_u32;
using voxshell::detail::rd_u64;
uint64_t header_hash(const unsigned char* b, uint32_t header_size) {
  return voxshell::detail::header_hash(b, header_size, VS_VXM_OFF_HEADER_HASH);
}

vs_status fail(vs_voxmap* out, vs_status s) {
  std::memset(out, 0, sizeof *out);
  return s;
}

bool is_finite(double v) {
  return std::isfinite(v);
}

// The header's numbers, beyond being finite: a voxel size and bands in range, a grid whose corners are
// coordinates a float distance can span, and a value range that the bands and the grid's diagonal allow
// (value_min is the far exterior, -band_out voxels; no depth exceeds the diagonal, or band_in voxels).
bool header_ranges_ok(const vs_voxmap& m) {
  const double h = m.voxel_size;
  if (!(h >= VS_VXM_MIN_VOXEL_SIZE && h <= VS_VXM_MAX_VOXEL_SIZE) || !(m.band_out >= 0) ||
      !(m.band_out <= VS_VXM_MAX_BAND) || !(m.band_in <= VS_VXM_MAX_BAND))
    return false;
  double diagonal2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double far = m.origin[a] + double(m.dims[a]) * h;
    if (!(std::fabs(m.origin[a]) <= VS_VXM_MAX_COORDINATE && std::fabs(far) <= VS_VXM_MAX_COORDINATE))
      return false;
    diagonal2 += double(m.dims[a]) * m.dims[a];
  }
  const double slack = 1 + 1e-6;  // the float rounding of the stored values
  const double deepest =
      (m.band_in >= 0 ? std::min(m.band_in, std::sqrt(diagonal2)) : std::sqrt(diagonal2)) * h;
  const double far_exterior = -m.band_out * h;
  return m.value_min <= 0 && m.value_max >= 0 && m.value_max <= deepest * slack &&
         m.value_min >= far_exterior * slack && m.value_min <= far_exterior / slack;
}

// Every stored value: finite and inside [value_min, value_max] (int16 codes within one code of it, the
// rounding of the encoding); every class code one of the three. O(voxels), branch-free in the loops.
vs_status check_payload(const vs_voxmap& m) {
  bool bad = false;
  if (m.encoding == VS_ENCODING_F32) {
    const float lo = float(m.value_min), hi = float(m.value_max);
    for (uint64_t v = 0; v < m.voxel_count; ++v) {
      const float f = voxshell::detail::stored_value(m, v);
      bad |= !(f >= lo && f <= hi);  // NaN fails too
    }
  } else {
    const double lo = m.value_min / m.value_scale - 1, hi = m.value_max / m.value_scale + 1;
    for (uint64_t v = 0; v < m.voxel_count; ++v) {
      const unsigned char* p = m.values + 2 * v;
      const double q = double(int16_t(uint16_t(p[0]) | uint16_t(p[1]) << 8));
      bad |= !(q >= lo && q <= hi && q >= -32767);
    }
  }
  const uint64_t full_bytes = m.voxel_count / 4;
  for (uint64_t i = 0; i < full_bytes; ++i) {
    const unsigned c = m.classes[i];
    // A code of 3 has both bits set: bit 1 of a 2-bit field and bit 0 below it.
    bad |= ((c & (c >> 1)) & 0x55u) != 0;
  }
  for (uint64_t v = full_bytes * 4; v < m.voxel_count; ++v)
    bad |= ((m.classes[v >> 2] >> (2 * (v & 3))) & 3u) == 3u;
  return bad ? VS_ERR_BAD_PAYLOAD : VS_OK;
}

}  // namespace

extern "C" {

uint64_t vs_vxm_header_hash(const unsigned char* header, uint32_t header_size) {
  return header_hash(header, header_size);
}

vs_status vs_voxmap_open(const void* data, size_t size, uint32_t flags, vs_voxmap* out) {
  if (!out) return VS_ERR_INVALID_ARGUMENT;
  if (!data) return fail(out, VS_ERR_INVALID_ARGUMENT);
  const unsigned char* b = static_cast<const unsigned char*>(data);
  if (size < 8 || std::memcmp(b, VS_VXM_MAGIC, 8) != 0)
    return fail(out, size < 8 ? VS_ERR_TRUNCATED : VS_ERR_BAD_MAGIC);
  if (size < VS_VXM_FIXED_HEADER) return fail(out, VS_ERR_TRUNCATED);
  const uint32_t version = rd_u32(b + VS_VXM_OFF_VERSION);
  if (version == 0) return fail(out, VS_ERR_BAD_HEADER);
  if (version > VS_VXM_VERSION) return fail(out, VS_ERR_UNSUPPORTED_VERSION);
  const uint32_t header_size = rd_u32(b + VS_VXM_OFF_HEADER_SIZE);
  if (header_size < VS_VXM_FIXED_HEADER || header_size % VS_VXM_ALIGN) return fail(out, VS_ERR_BAD_HEADER);
  if (header_size > size) return fail(out, VS_ERR_TRUNCATED);
  if (header_hash(b, header_size) != rd_u64(b + VS_VXM_OFF_HEADER_HASH))
    return fail(out, VS_ERR_HEADER_CHECKSUM);

  vs_voxmap m;
  std::memset(&m, 0, sizeof m);
  m.version = version;
  uint64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    m.dims[a] = rd_u32(b + VS_VXM_OFF_DIMS + 4 * a);
    if (m.dims[a] == 0 || m.dims[a] > VS_VXM_MAX_DIM) return fail(out, VS_ERR_BAD_HEADER);
    count *= m.dims[a];
    m.origin[a] = rd_f64(b + VS_VXM_OFF_ORIGIN + 8 * a);
    if (!is_finite(m.origin[a])) return fail(out, VS_ERR_BAD_HEADER);
  }
  if (count > VS_VXM_MAX_VOXELS) return fail(out, VS_ERR_BAD_HEADER);
  m.voxel_count = count;
  m.encoding = rd_u32(b + VS_VXM_OFF_ENCODING);
  m.method = rd_u32(b + VS_VXM_OFF_METHOD);
  m.sign_mode = rd_u32(b + VS_VXM_OFF_SIGN_MODE);
  if (m.encoding > VS_ENCODING_I16 || m.method > VS_METHOD_EDT || m.sign_mode > VS_SIGN_WINDING)
    return fail(out, VS_ERR_BAD_HEADER);
  m.voxel_size = rd_f64(b + VS_VXM_OFF_VOXEL_SIZE);
  m.band_in = rd_f64(b + VS_VXM_OFF_BAND_IN);
  m.band_out = rd_f64(b + VS_VXM_OFF_BAND_OUT);
  m.value_scale = rd_f64(b + VS_VXM_OFF_VALUE_SCALE);
  m.value_min = rd_f64(b + VS_VXM_OFF_VALUE_MIN);
  m.value_max = rd_f64(b + VS_VXM_OFF_VALUE_MAX);
  if (!is_finite(m.voxel_size) || !(m.voxel_size > 0) || !is_finite(m.band_in) || !is_finite(m.band_out) ||
      m.band_out < 0 || !is_finite(m.value_scale) || !(m.value_scale > 0) || !is_finite(m.value_min) ||
      !is_finite(m.value_max) || m.value_min > m.value_max || !header_ranges_ok(m))
    return fail(out, VS_ERR_BAD_HEADER);
  m.source_hash = rd_u64(b + VS_VXM_OFF_SOURCE_HASH);
  uint64_t total = 0;
  for (int c = 0; c < 3; ++c) {
    m.counts[c] = rd_u64(b + VS_VXM_OFF_COUNTS + 8 * c);
    if (m.counts[c] > count) return fail(out, VS_ERR_BAD_HEADER);
    total += m.counts[c];
  }
  if (total != count) return fail(out, VS_ERR_BAD_HEADER);

  const uint64_t values_offset = rd_u64(b + VS_VXM_OFF_VALUES_OFFSET);
  const uint64_t values_size = rd_u64(b + VS_VXM_OFF_VALUES_SIZE);
  const uint64_t classes_offset = rd_u64(b + VS_VXM_OFF_CLASSES_OFFSET);
  const uint64_t classes_size = rd_u64(b + VS_VXM_OFF_CLASSES_SIZE);
  const uint64_t value_bytes = m.encoding == VS_ENCODING_F32 ? 4 : 2;
  if (values_offset < header_size || values_offset % VS_VXM_ALIGN || values_size != count * value_bytes ||
      classes_offset % VS_VXM_ALIGN || classes_offset < values_offset + values_size ||
      classes_size != (count + 3) / 4)
    return fail(out, VS_ERR_BAD_HEADER);
  if (classes_offset > size || classes_size > size - classes_offset) return fail(out, VS_ERR_TRUNCATED);
  m.build_params_size = rd_u32(b + VS_VXM_OFF_PARAMS_SIZE);
  if (m.build_params_size > header_size - VS_VXM_FIXED_HEADER) return fail(out, VS_ERR_BAD_HEADER);
  m.build_params = reinterpret_cast<const char*>(b + VS_VXM_FIXED_HEADER);
  m.values = b + values_offset;
  m.classes = b + classes_offset;
  if (flags & VS_VERIFY_PAYLOAD) {
    const uint64_t payload_end = classes_offset + classes_size;
    if (vs_xxh64(b + values_offset, size_t(payload_end - values_offset), 0) !=
        rd_u64(b + VS_VXM_OFF_PAYLOAD_HASH))
      return fail(out, VS_ERR_PAYLOAD_CHECKSUM);
  }
  // A checksum proves integrity, not sanity: what the kernels rely on is checked whatever the flags.
  if (const vs_status s = check_payload(m); s != VS_OK) return fail(out, s);
  *out = m;
  return VS_OK;
}

float vs_voxmap_value(const vs_voxmap* m, uint32_t i, uint32_t j, uint32_t k) {
  return voxshell::detail::stored_value(*m, i + uint64_t(m->dims[0]) * (j + uint64_t(m->dims[1]) * k));
}

vs_voxel_class vs_voxmap_class(const vs_voxmap* m, uint32_t i, uint32_t j, uint32_t k) {
  uint64_t v = i + uint64_t(m->dims[0]) * (j + uint64_t(m->dims[1]) * k);
  unsigned c = (m->classes[v >> 2] >> (2 * (v & 3))) & 3u;
  return c > VS_VOXEL_INTERIOR ? VS_VOXEL_INTERIOR : vs_voxel_class(c);
}

float vs_voxmap_sample_nearest(const vs_voxmap* m, const double p[3]) {
  uint32_t idx[3];
  for (int a = 0; a < 3; ++a) {
    double u = (p[a] - m->origin[a]) / m->voxel_size;
    // Written so that NaN fails the test too.
    if (!(u >= 0.0 && u < double(m->dims[a]))) return float(m->value_min);
    idx[a] = uint32_t(u);
    if (idx[a] >= m->dims[a]) idx[a] = m->dims[a] - 1;
  }
  return vs_voxmap_value(m, idx[0], idx[1], idx[2]);
}

float vs_voxmap_sample_trilinear(const vs_voxmap* m, const double p[3]) {
  uint32_t i0[3], i1[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    double u = (p[a] - m->origin[a]) / m->voxel_size;
    if (!(u >= 0.0 && u <= double(m->dims[a]))) return float(m->value_min);
    double c = u - 0.5;  // center coordinates
    double hi = double(m->dims[a] - 1);
    if (c < 0) c = 0;
    if (c > hi) c = hi;
    uint32_t f = uint32_t(c);
    if (f >= m->dims[a] - 1) f = m->dims[a] > 1 ? m->dims[a] - 2 : 0;
    i0[a] = f;
    i1[a] = m->dims[a] > 1 ? f + 1 : f;
    t[a] = c - double(f);
  }
  double acc = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int bx = corner & 1, by = (corner >> 1) & 1, bz = corner >> 2;
    double w = (bx ? t[0] : 1 - t[0]) * (by ? t[1] : 1 - t[1]) * (bz ? t[2] : 1 - t[2]);
    if (w == 0) continue;
    acc += w * double(vs_voxmap_value(m, bx ? i1[0] : i0[0], by ? i1[1] : i0[1], bz ? i1[2] : i0[2]));
  }
  return float(acc);
}

}  // extern "C"

extern "C" size_t vs_voxmap_bricks_size_as(const vs_voxmap* map, vs_encoding bricks) {
  if (!map || (bricks != VS_ENCODING_F32 && bricks != VS_ENCODING_I16)) return 0;
  if (!voxshell::detail::bricks_indexable(*map, bricks)) return 0;
  uint64_t n[3];
  voxshell::detail::brick_counts(*map, bricks, n);
  // Tiles of 4 KiB; slack: their alignment to a page, after 64 bytes for the kernel's 32-bit reads that end
  // at an int16 (the first one's start 2 bytes before the tiles).
  return size_t(n[0] * n[1] * n[2] * 4096 + 4096 + 64);
}

extern "C" size_t vs_voxmap_bricks_size(const vs_voxmap* map) {
  return map ? vs_voxmap_bricks_size_as(map, vs_encoding(map->encoding)) : 0;
}

extern "C" vs_status vs_voxmap_attach_bricks_as(vs_voxmap* map, vs_encoding bricks, void* memory,
                                                size_t size) {
  using namespace voxshell::detail;
  if (!map || !memory || !map->values) return VS_ERR_INVALID_ARGUMENT;
  // f32 bricks of an i16 voxmap would only be larger.
  const bool rounded = map->encoding == VS_ENCODING_F32 && bricks == VS_ENCODING_I16;
  const size_t need = vs_voxmap_bricks_size_as(map, bricks);
  if (!(bricks == map->encoding || rounded) || need == 0 || size < need) return VS_ERR_INVALID_ARGUMENT;
  const uint32_t nx = map->dims[0], ny = map->dims[1], nz = map->dims[2];
  uint64_t n[3];
  brick_counts(*map, bricks, n);
  const int row_bits = brick_row_bits(bricks);
  const uint64_t values = n[0] * n[1] * n[2] * (uint64_t(512) << row_bits);
  void* base = reinterpret_cast<void*>((reinterpret_cast<uintptr_t>(memory) + 64 + 4095) / 4096 * 4096);
  double scale = map->value_scale, error = 0;
  // Padding reads as the far exterior does.
  if (bricks == VS_ENCODING_I16 && !rounded) {
    auto* out = static_cast<int16_t*>(base);
    const int16_t far = far_code(*map);
    for (uint64_t i = 0; i < values; ++i) out[i] = far;
    for (uint32_t k = 0; k < nz; ++k)
      for (uint32_t j = 0; j < ny; ++j)
        for (uint32_t i = 0; i < nx; ++i) {
          const unsigned char* p = map->values + 2 * (i + nx * (j + uint64_t(ny) * k));
          out[brick_slot(n, row_bits, i, j, k)] = int16_t(uint16_t(p[0]) | uint16_t(p[1]) << 8);
        }
  } else if (rounded) {
    // The writer's scale (formats' i16 encoding: the largest magnitude at code 32767), so that these bricks
    // hold what `voxelize --encoding i16` would have stored. What is above the far exterior stays above its
    // code (the kernels' test of it is then the file's), at the price of up to one scale for the values just
    // above it; what is not (NaN too) reads as far.
    const double top = std::max(std::fabs(map->value_min), std::fabs(map->value_max));
    scale = std::isfinite(top) ? std::max(top, 1e-300) / 32767.0 : 0;
    if (!(scale > 0)) return VS_ERR_INVALID_ARGUMENT;  // a header no code can hold
    auto* out = static_cast<int16_t*>(base);
    const int16_t far = far_code(*map, scale);
    const double far_value = far_as_read(*map);  // what the kernels compare the file's floats with
    const double above = std::min(double(far) + 1, 32767.0);  // far itself only for a header past every code
    for (uint64_t i = 0; i < values; ++i) out[i] = far;
    for (uint32_t k = 0; k < nz; ++k)
      for (uint32_t j = 0; j < ny; ++j)
        for (uint32_t i = 0; i < nx; ++i) {
          const double v = vs_voxmap_value(map, i, j, k);
          int16_t code = far;
          if (v > far_value) {
            const double c = std::nearbyint(std::min(std::max(v / scale, -32767.0), 32767.0));
            code = int16_t(std::max(c, above));
            error = std::max(error, std::fabs(code * scale - v));  // inf for an infinite v
          }
          out[brick_slot(n, row_bits, i, j, k)] = code;
        }
  } else {
    auto* out = static_cast<float*>(base);
    const float far =
        float(std::max(map->value_min, -double(FLT_MAX)));  // a float's range, whatever the file
    for (uint64_t i = 0; i < values; ++i) out[i] = far;
    for (uint32_t k = 0; k < nz; ++k)
      for (uint32_t j = 0; j < ny; ++j)
        for (uint32_t i = 0; i < nx; ++i)
          out[brick_slot(n, row_bits, i, j, k)] = vs_voxmap_value(map, i, j, k);
  }
  map->bricks = base;
  map->bricks_encoding = bricks;
  map->bricks_scale = scale;
  map->bricks_error = error;
  return VS_OK;
}

extern "C" vs_status vs_voxmap_attach_bricks(vs_voxmap* map, void* memory, size_t size) {
  return map ? vs_voxmap_attach_bricks_as(map, vs_encoding(map->encoding), memory, size)
             : VS_ERR_INVALID_ARGUMENT;
}
