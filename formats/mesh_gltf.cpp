// glTF 2.0 and GLB through tinygltf, with KHR_draco_mesh_compression decoded by Draco. The scene graph is
// flattened: every mesh instance is transformed by its node's world matrix (column-major, as glTF stores it),
// in double precision. Images are never decoded.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_ENABLE_DRACO
#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "formats/mesh.h"

namespace voxshell {
namespace {

using Mat4 = std::array<double, 16>;  // column-major

Mat4 identity() {
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = s;
    }
  return r;
}

Mat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    Mat4 m;
    for (int i = 0; i < 16; ++i) m[i] = n.matrix[i];
    return m;
  }
  double t[3] = {0, 0, 0}, s[3] = {1, 1, 1}, q[4] = {0, 0, 0, 1};
  if (n.translation.size() == 3)
    for (int i = 0; i < 3; ++i) t[i] = n.translation[i];
  if (n.scale.size() == 3)
    for (int i = 0; i < 3; ++i) s[i] = n.scale[i];
  if (n.rotation.size() == 4)
    for (int i = 0; i < 4; ++i) q[i] = n.rotation[i];
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                       2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                       2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};  // columns
  Mat4 m = identity();
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m[c * 4 + row] = r[c * 3 + row] * s[c];
  m[12] = t[0];
  m[13] = t[1];
  m[14] = t[2];
  return m;
}

Vec3 transform(const Mat4& m, const Vec3& p) {
  return {m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
          m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
}

double det3(const Mat4& m) {
  return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) +
         m[8] * (m[1] * m[6] - m[5] * m[2]);
}

struct Loader {
  const tinygltf::Model& model;
  const std::string& path;
  TriangleMesh out;
  std::string error;

  // Bounds-checked view of an accessor's elements; a corrupt file gives an error, never a wild read.
  const unsigned char* element_base(int accessor_index, int expect_type, size_t& stride, size_t& count,
                                    int& component_type) {
    if (accessor_index < 0 || size_t(accessor_index) >= model.accessors.size()) {
      error = "an accessor index is out of range";
      return nullptr;
    }
    const auto& acc = model.accessors[accessor_index];
    if (acc.sparse.isSparse) {
      error = "sparse accessors are not supported; re-export without sparse storage";
      return nullptr;
    }
    if (acc.type != expect_type) {
      error = "an accessor has an unexpected type";
      return nullptr;
    }
    if (acc.bufferView < 0 || size_t(acc.bufferView) >= model.bufferViews.size()) {
      error = "an accessor refers to a missing buffer view";
      return nullptr;
    }
    const auto& bv = model.bufferViews[acc.bufferView];
    if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size()) {
      error = "a buffer view refers to a missing buffer";
      return nullptr;
    }
    const auto& buf = model.buffers[bv.buffer];
    const int comp = tinygltf::GetComponentSizeInBytes(uint32_t(acc.componentType));
    const int ncomp = tinygltf::GetNumComponentsInType(uint32_t(acc.type));
    if (comp <= 0 || ncomp <= 0) {
      error = "an accessor has an invalid component type";
      return nullptr;
    }
    const size_t elem = size_t(comp) * size_t(ncomp);
    stride = bv.byteStride ? bv.byteStride : elem;
    count = acc.count;
    component_type = acc.componentType;
    if (count == 0) return buf.data.data();
    if (count > bv.byteLength / stride + 1) {  // also keeps the products below from overflowing
      error = "an accessor declares more elements than its buffer view holds (truncated or corrupt)";
      return nullptr;
    }
    const size_t need = acc.byteOffset + stride * (count - 1) + elem;
    if (stride < elem || bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset ||
        need > bv.byteLength || need < acc.byteOffset) {
      error = "an accessor reaches beyond its buffer (truncated or corrupt buffer data)";
      return nullptr;
    }
    return buf.data.data() + bv.byteOffset + acc.byteOffset;
  }

  static double component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t v = int8_t(*p);
        return normalized ? std::fmax(v / 127.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? *p / 255.0 : *p;
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::fmax(v / 32767.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
    }
    return NAN;
  }

  bool add_primitive(const tinygltf::Primitive& prim, const Mat4& world) {
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        prim.mode != TINYGLTF_MODE_TRIANGLE_FAN && prim.mode != -1)
      return true;  // points and lines carry no surface
    auto it = prim.attributes.find("POSITION");
    if (it == prim.attributes.end()) return true;
    size_t stride, count;
    int ctype;
    const unsigned char* base = element_base(it->second, TINYGLTF_TYPE_VEC3, stride, count, ctype);
    if (!base) return false;
    const bool normalized = model.accessors[it->second].normalized;
    const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(ctype));
    const uint32_t first = uint32_t(out.vertices.size());
    for (size_t i = 0; i < count; ++i) {
      const unsigned char* p = base + i * stride;
      Vec3 v{component(p, ctype, normalized), component(p + csize, ctype, normalized),
             component(p + 2 * csize, ctype, normalized)};
      out.vertices.push_back(transform(world, v));
    }
    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
      size_t istride, icount;
      int itype;
      const unsigned char* ib = element_base(prim.indices, TINYGLTF_TYPE_SCALAR, istride, icount, itype);
      if (!ib) return false;
      if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        error = "an index accessor has a non-integer component type";
        return false;
      }
      idx.resize(icount);
      for (size_t i = 0; i < icount; ++i) {
        double v = component(ib + i * istride, itype, false);
        if (!(v >= 0 && v < double(count))) {
          error = "an index is out of range of its primitive's vertices";
          return false;
        }
        idx[i] = uint32_t(v);
      }
    } else {
      idx.resize(count);
      for (size_t i = 0; i < count; ++i) idx[i] = uint32_t(i);
    }
    const bool flip = det3(world) < 0;  // a mirroring transform turns the winding around
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
      if (flip) std::swap(b, c);
      out.triangles.push_back({first + a, first + b, first + c});
    };
    if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 2; i < idx.size(); ++i)
        (i % 2) ? emit(idx[i - 1], idx[i - 2], idx[i]) : emit(idx[i - 2], idx[i - 1], idx[i]);
    } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
      for (size_t i = 2; i < idx.size(); ++i) emit(idx[0], idx[i - 1], idx[i]);
    } else {
      for (size_t i = 0; i + 2 < idx.size(); i += 3) emit(idx[i], idx[i + 1], idx[i + 2]);
    }
    return true;
  }

  bool visit(int node_index, const Mat4& parent, size_t depth) {
    if (node_index < 0 || size_t(node_index) >= model.nodes.size() || depth > model.nodes.size()) {
      error = "the node hierarchy is broken (bad index or a cycle)";
      return false;
    }
    const auto& node = model.nodes[node_index];
    const Mat4 world = mul(parent, local_matrix(node));
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= model.meshes.size()) {
        error = "a node refers to a missing mesh";
        return false;
      }
      for (const auto& prim : model.meshes[node.mesh].primitives)
        if (!add_primitive(prim, world)) return false;
    }
    for (int child : node.children)
      if (!visit(child, world, depth + 1)) return false;
    return true;
  }
};

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                void*) {
  return true;
}

// tinygltf (Debian 12's) decodes KHR_draco_mesh_compression while it parses the meshes, before it checks the
// indices that the extension names: a bufferView or a buffer out of range, a view past its buffer or an
// accessor out of range is then read out of bounds (found by tests/fuzz/fuzz_mesh). The same references are
// checked here first, on the file's own JSON (the bytes tinygltf then parses); an empty string means nothing
// wrong was found (what tinygltf rejects by itself is left to it).
std::string check_draco_references(const std::string& bytes, bool binary) {
  const char* text = bytes.data();
  size_t size = bytes.size();
  if (binary) {  // GLB: a 12-byte header, then the JSON chunk (length, type, text)
    if (size < 20) return {};
    uint32_t length;
    std::memcpy(&length, text + 12, 4);
    if (length > size - 20) return {};
    text += 20, size = length;
  }
  const nlohmann::json j = nlohmann::json::parse(text, text + size, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return {};
  static const nlohmann::json none = nlohmann::json::array();
  auto array = [&](const char* key) -> const nlohmann::json& {
    const auto it = j.find(key);
    return it != j.end() && it->is_array() ? *it : none;
  };
  const nlohmann::json &buffers = array("buffers"), &views = array("bufferViews"),
                       &accessors = array("accessors");
  auto index = [](const nlohmann::json& v, size_t n) {
    return v.is_number_integer() && v.get<int64_t>() >= 0 && uint64_t(v.get<int64_t>()) < n;
  };
  auto integer_or = [](const nlohmann::json& o, const char* key, int64_t fallback) {
    const auto it = o.find(key);
    return it == o.end() ? fallback : it->is_number_integer() ? it->get<int64_t>() : -1;
  };
  for (const auto& mesh : array("meshes")) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (const auto& prim : mesh["primitives"]) {
      if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object()) continue;
      const auto ext = prim["extensions"].find("KHR_draco_mesh_compression");
      if (ext == prim["extensions"].end()) continue;
      if (!ext->is_object() || !ext->contains("bufferView") || !index((*ext)["bufferView"], views.size()))
        return "a Draco-compressed primitive names a bufferView that does not exist";
      const auto& view = views[(*ext)["bufferView"].get<size_t>()];
      if (!view.is_object() || !view.contains("buffer") || !index(view["buffer"], buffers.size()))
        return "a Draco-compressed primitive's bufferView names a buffer that does not exist";
      const int64_t offset = integer_or(view, "byteOffset", 0), size = integer_or(view, "byteLength", -1);
      const int64_t buffer_size = integer_or(buffers[view["buffer"].get<size_t>()], "byteLength", -1);
      if (offset < 0 || size < 0 || buffer_size < 0 || offset > buffer_size || size > buffer_size - offset)
        return "a Draco-compressed primitive's bufferView lies outside its buffer";
      if (prim.contains("indices") && !index(prim["indices"], accessors.size()))
        return "a Draco-compressed primitive names an indices accessor that does not exist";
      if (ext->contains("attributes") && (*ext)["attributes"].is_object())
        for (const auto& [name, id] : (*ext)["attributes"].items()) {
          (void)id;
          if (!prim.contains("attributes") || !prim["attributes"].is_object() ||
              !prim["attributes"].contains(name) || !index(prim["attributes"][name], accessors.size()))
            return "a Draco-compressed primitive's attribute " + name + " has no accessor";
        }
    }
  }
  return {};
}

}  // namespace

StatusOr<TriangleMesh> load_mesh_gltf(const std::string& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(skip_image, nullptr);
  std::string err, warn;
  const bool binary = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".glb") == 0 ||
                                           path.compare(path.size() - 4, 4, ".GLB") == 0);
  bool ok = false;
  try {
    // Read once: the references are checked on the same bytes tinygltf parses.
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof())
      err = "cannot read the file";
    else if (bytes.empty())
      err = "empty file";
    else
      err = check_draco_references(bytes, binary);
    const std::string base = tinygltf::GetBaseDir(path);  // where external buffers are looked up
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    if (err.empty())
      ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn, data, unsigned(bytes.size()), base)
                  : gltf.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base);
  } catch (const std::exception& e) {
    err = e.what();
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    for (char& c : err)
      if (c == '\n') c = ' ';
    return Status{Code::kInvalidInput,
                  path + ": not a readable glTF file: " + (err.empty() ? "parse error" : err)};
  }
  Loader loader{model, path, {}, {}};
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    int s =
        model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size() ? model.defaultScene : 0;
    roots = model.scenes[s].nodes;
  } else {
    std::vector<char> is_child(model.nodes.size(), 0);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && size_t(c) < is_child.size()) is_child[c] = 1;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
  }
  for (int r : roots)
    if (!loader.visit(r, identity(), 0)) return Status{Code::kInvalidInput, path + ": " + loader.error};
  return std::move(loader.out);
}

}  // namespace voxshell
