#include "formats/voxmap_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "formats/atomic_file.h"
#include "formats/byte_writer.h"
#include "voxshell/vxm_layout.h"

namespace voxshell {
namespace {

size_t align_up(size_t v) {
  return (v + VS_VXM_ALIGN - 1) / VS_VXM_ALIGN * VS_VXM_ALIGN;
}

}  // namespace

const char* method_name(vs_method m) {
  switch (m) {
    case VS_METHOD_EXACT:
      return "exact";
    case VS_METHOD_CHAMFER:
      return "chamfer";
    case VS_METHOD_CHAMFER5:
      return "chamfer5";
    case VS_METHOD_EDT:
      return "edt";
  }
  return "unknown";
}

bool parse_method(const std::string& s, vs_method* m) {
  for (vs_method c : {VS_METHOD_EXACT, VS_METHOD_CHAMFER, VS_METHOD_CHAMFER5, VS_METHOD_EDT})
    if (s == method_name(c)) {
      *m = c;
      return true;
    }
  return false;
}

std::string encode_voxmap(const VoxmapData& m, vs_encoding encoding) {
  const size_t n = m.count();
  const uint32_t params = uint32_t(m.build_params.size());
  const size_t header_size = align_up(VS_VXM_FIXED_HEADER + params);
  const size_t value_bytes = encoding == VS_ENCODING_F32 ? 4 : 2;
  const size_t values_offset = header_size;
  const size_t values_size = n * value_bytes;
  const size_t classes_offset = align_up(values_offset + values_size);
  const size_t classes_size = (n + 3) / 4;
  std::string s(classes_offset + classes_size, '\0');

  double vmin = 0, vmax = 0;
  for (float v : m.values) {
    vmin = std::min(vmin, double(v));
    vmax = std::max(vmax, double(v));
  }
  vmin = std::min(vmin, m.value_min());
  const double scale = encoding == VS_ENCODING_I16 ? std::max(std::max(-vmin, vmax), 1e-300) / 32767.0 : 1.0;

  std::memcpy(&s[0], VS_VXM_MAGIC, 8);
  put_u32(s, VS_VXM_OFF_VERSION, VS_VXM_VERSION);
  put_u32(s, VS_VXM_OFF_HEADER_SIZE, uint32_t(header_size));
  for (int a = 0; a < 3; ++a) {
    put_u32(s, VS_VXM_OFF_DIMS + 4 * a, m.dims[a]);
    put_f64(s, VS_VXM_OFF_ORIGIN + 8 * a, m.origin[a]);
  }
  put_u32(s, VS_VXM_OFF_ENCODING, encoding);
  put_u32(s, VS_VXM_OFF_METHOD, m.method);
  put_u32(s, VS_VXM_OFF_SIGN_MODE, m.sign_mode);
  put_f64(s, VS_VXM_OFF_VOXEL_SIZE, m.voxel_size);
  put_f64(s, VS_VXM_OFF_BAND_IN, m.band_in);
  put_f64(s, VS_VXM_OFF_BAND_OUT, m.band_out);
  put_f64(s, VS_VXM_OFF_VALUE_SCALE, scale);
  put_f64(s, VS_VXM_OFF_VALUE_MIN, vmin);
  put_f64(s, VS_VXM_OFF_VALUE_MAX, vmax);
  put_u64(s, VS_VXM_OFF_SOURCE_HASH, m.source_hash);
  uint64_t counts[3] = {0, 0, 0};
  for (uint8_t c : m.classes) ++counts[c > 2 ? 2 : c];
  for (int c = 0; c < 3; ++c) put_u64(s, VS_VXM_OFF_COUNTS + 8 * c, counts[c]);
  put_u64(s, VS_VXM_OFF_VALUES_OFFSET, values_offset);
  put_u64(s, VS_VXM_OFF_VALUES_SIZE, values_size);
  put_u64(s, VS_VXM_OFF_CLASSES_OFFSET, classes_offset);
  put_u64(s, VS_VXM_OFF_CLASSES_SIZE, classes_size);
  put_u32(s, VS_VXM_OFF_PARAMS_SIZE, params);
  std::memcpy(&s[VS_VXM_FIXED_HEADER], m.build_params.data(), params);

  unsigned char* out = reinterpret_cast<unsigned char*>(&s[values_offset]);
  for (size_t v = 0; v < n; ++v) {
    if (encoding == VS_ENCODING_F32) {
      uint32_t bits;
      std::memcpy(&bits, &m.values[v], 4);
      for (int i = 0; i < 4; ++i) out[4 * v + i] = (bits >> (8 * i)) & 0xFF;
    } else {
      const double q = std::clamp(std::nearbyint(double(m.values[v]) / scale), -32767.0, 32767.0);
      const uint16_t u = uint16_t(int16_t(q));
      out[2 * v] = u & 0xFF;
      out[2 * v + 1] = u >> 8;
    }
  }
  unsigned char* cls = reinterpret_cast<unsigned char*>(&s[classes_offset]);
  for (size_t v = 0; v < n; ++v) cls[v >> 2] |= (m.classes[v] & 3) << (2 * (v & 3));

  const unsigned char* b = reinterpret_cast<const unsigned char*>(s.data());
  put_u64(s, VS_VXM_OFF_PAYLOAD_HASH, vs_xxh64(b + values_offset, s.size() - values_offset, 0));
  put_u64(s, VS_VXM_OFF_HEADER_HASH, vs_vxm_header_hash(b, uint32_t(header_size)));
  return s;
}

Status write_voxmap(const VoxmapData& map, vs_encoding encoding, const std::string& path) {
  const std::string bytes = encode_voxmap(map, encoding);
  return write_file_atomic(path, bytes.data(), bytes.size());
}

StatusOr<VoxmapData> read_voxmap(const std::string& path, vs_encoding* encoding) {
  ASSIGN_OR_RETURN(const std::string bytes, read_file_bytes(path));
  vs_voxmap v;
  vs_status st = vs_voxmap_open(bytes.data(), bytes.size(), VS_VERIFY_PAYLOAD, &v);
  if (st != VS_OK)
    return Status{Code::kInvalidInput, path + ": " + vs_status_message(st) + " (not a valid .vxm voxmap)"};
  VoxmapData m;
  for (int a = 0; a < 3; ++a) {
    m.dims[a] = v.dims[a];
    m.origin[a] = v.origin[a];
  }
  m.voxel_size = v.voxel_size;
  m.method = vs_method(v.method);
  m.sign_mode = vs_sign_mode(v.sign_mode);
  m.band_in = v.band_in;
  m.band_out = v.band_out;
  m.source_hash = v.source_hash;
  m.build_params.assign(v.build_params, v.build_params_size);
  const size_t n = m.count();
  m.values.resize(n);
  m.classes.resize(n);
  size_t idx = 0;
  for (uint32_t k = 0; k < v.dims[2]; ++k)
    for (uint32_t j = 0; j < v.dims[1]; ++j)
      for (uint32_t i = 0; i < v.dims[0]; ++i, ++idx) {
        m.values[idx] = vs_voxmap_value(&v, i, j, k);
        m.classes[idx] = uint8_t(vs_voxmap_class(&v, i, j, k));
      }
  if (encoding) *encoding = vs_encoding(v.encoding);
  return m;
}

bool is_voxmap_file(const std::string& path) {
  const auto head = read_file_prefix(path, 8);
  return head.ok() && head->size() == 8 && std::memcmp(head->data(), VS_VXM_MAGIC, 8) == 0;
}

}  // namespace voxshell
