// glTF 2.0 and GLB (the Khronos glTF 2.0 specification): tinygltf parses the JSON and the buffers; the
// geometry is read here, KHR_draco_mesh_compression decoded with Draco directly, every reference and count
// checked. The scene graph is flattened: every mesh instance is transformed by its node's world matrix
// (column-major, as glTF stores it), in double precision. Images are never decoded.
// Before tinygltf sees a byte: the GLB container is checked and the JSON's nesting bounded (tinygltf turns
// "extras" into values recursively). External URIs resolve only to regular files under one folder. The node
// graph must be the disjoint trees the specification requires: each node is reached once, so a file cannot
// multiply instances by listing a child twice; the triangles it instances are capped.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <draco/compression/decode.h>
#include <limits.h>
#include <stdlib.h>
#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <utility>

#include "formats/atomic_file.h"
#include "formats/mesh.h"
#include "formats/mesh_builder.h"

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

// One primitive's geometry in its mesh's frame, read once however many nodes instance it.
struct Geometry {
  std::vector<Vec3> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
};

class Reader {
 public:
  Reader(const tinygltf::Model& model, const std::string& path, uint64_t max_triangles)
      : model_(model), path_(path), max_triangles_(max_triangles), out_(path) {}

  Status read_scene();
  TriangleMesh take() { return out_.take(); }

 private:
  Status fail(const std::string& what) const { return {Code::kInvalidInput, path_ + ": " + what}; }
  StatusOr<const unsigned char*> view(int accessor_index, int expect_type, size_t& stride, size_t& count,
                                      int& component_type) const;
  Status read_accessors(const tinygltf::Primitive& prim, Geometry& g) const;
  Status read_draco(const tinygltf::Primitive& prim, const tinygltf::Value& ext, Geometry& g) const;
  StatusOr<const Geometry*> geometry(int mesh, size_t primitive);
  Status instance(int mesh, const Mat4& world, int node);

  const tinygltf::Model& model_;
  const std::string& path_;
  uint64_t max_triangles_;
  MeshBuilder out_;
  uint64_t triangles_ = 0;
  std::map<std::pair<int, size_t>, std::unique_ptr<Geometry>> cache_;
  std::vector<int64_t> corners_;
};

double component(const unsigned char* p, int type, bool normalized) {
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

// Bounds-checked view of an accessor's elements; a corrupt file gives an error, never a wild read.
StatusOr<const unsigned char*> Reader::view(int accessor_index, int expect_type, size_t& stride,
                                            size_t& count, int& component_type) const {
  if (accessor_index < 0 || size_t(accessor_index) >= model_.accessors.size())
    return fail("accessor " + std::to_string(accessor_index) + " does not exist");
  const auto& acc = model_.accessors[size_t(accessor_index)];
  const std::string name = "accessor " + std::to_string(accessor_index);
  if (acc.sparse.isSparse) return fail(name + " is sparse; sparse accessors are not supported (re-export)");
  if (acc.type != expect_type) return fail(name + " has an unexpected type");
  if (acc.bufferView < 0 || size_t(acc.bufferView) >= model_.bufferViews.size())
    return fail(name + " refers to bufferView " + std::to_string(acc.bufferView) + ", which does not exist");
  const auto& bv = model_.bufferViews[size_t(acc.bufferView)];
  if (bv.buffer < 0 || size_t(bv.buffer) >= model_.buffers.size())
    return fail("bufferView " + std::to_string(acc.bufferView) + " refers to a missing buffer");
  const auto& buf = model_.buffers[size_t(bv.buffer)];
  const int comp = tinygltf::GetComponentSizeInBytes(uint32_t(acc.componentType));
  const int ncomp = tinygltf::GetNumComponentsInType(uint32_t(acc.type));
  if (comp <= 0 || ncomp <= 0) return fail(name + " has an invalid component type");
  const size_t elem = size_t(comp) * size_t(ncomp);
  stride = bv.byteStride ? bv.byteStride : elem;
  count = acc.count;
  component_type = acc.componentType;
  if (count == 0) return buf.data.data();
  if (stride < elem || count > bv.byteLength / stride + 1)  // also keeps the products below from overflowing
    return fail(name + " declares " + std::to_string(count) + " elements, more than its buffer view holds");
  const size_t need = acc.byteOffset + stride * (count - 1) + elem;
  if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset ||
      need > bv.byteLength || need < acc.byteOffset)
    return fail(name + " reaches beyond its buffer (truncated or corrupt buffer data)");
  return buf.data.data() + bv.byteOffset + acc.byteOffset;
}

Status Reader::read_accessors(const tinygltf::Primitive& prim, Geometry& g) const {
  const auto it = prim.attributes.find("POSITION");
  if (it == prim.attributes.end()) return Status::Ok();
  size_t stride, count;
  int ctype;
  ASSIGN_OR_RETURN(const unsigned char* base, view(it->second, TINYGLTF_TYPE_VEC3, stride, count, ctype));
  const bool normalized = model_.accessors[size_t(it->second)].normalized;
  const int csize = tinygltf::GetComponentSizeInBytes(uint32_t(ctype));
  g.positions.resize(count);
  for (size_t i = 0; i < count; ++i) {
    const unsigned char* p = base + i * stride;
    g.positions[i] = {component(p, ctype, normalized), component(p + csize, ctype, normalized),
                      component(p + 2 * csize, ctype, normalized)};
  }
  std::vector<uint32_t> idx;
  if (prim.indices >= 0) {
    size_t istride, icount;
    int itype;
    ASSIGN_OR_RETURN(const unsigned char* ib,
                     view(prim.indices, TINYGLTF_TYPE_SCALAR, istride, icount, itype));
    if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      return fail("index accessor " + std::to_string(prim.indices) + " has a non-integer component type");
    idx.resize(icount);
    for (size_t i = 0; i < icount; ++i) {
      const double v = component(ib + i * istride, itype, false);
      if (!(v < double(count)))
        return fail("index accessor " + std::to_string(prim.indices) + " holds the index " +
                    std::to_string(uint64_t(v)) + " but its primitive has " + std::to_string(count) +
                    " vertices");
      idx[i] = uint32_t(v);
    }
  } else {
    if (count > 0xFFFFFFFFu) return fail("a primitive has more than 2^32 vertices");
    idx.resize(count);
    for (size_t i = 0; i < count; ++i) idx[i] = uint32_t(i);
  }
  if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 2; i < idx.size(); ++i)
      g.triangles.push_back(i % 2 ? std::array<uint32_t, 3>{idx[i - 1], idx[i - 2], idx[i]}
                                  : std::array<uint32_t, 3>{idx[i - 2], idx[i - 1], idx[i]});
  } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 2; i < idx.size(); ++i) g.triangles.push_back({idx[0], idx[i - 1], idx[i]});
  } else {
    for (size_t i = 0; i + 2 < idx.size(); i += 3) g.triangles.push_back({idx[i], idx[i + 1], idx[i + 2]});
  }
  return Status::Ok();
}

// KHR_draco_mesh_compression: the extension's bufferView holds a Draco mesh; its attributes map names the
// Draco attribute (by unique id) that holds each glTF attribute. Only POSITION is needed.
Status Reader::read_draco(const tinygltf::Primitive& prim, const tinygltf::Value& ext, Geometry& g) const {
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
    return fail("a Draco-compressed primitive is not made of triangles");
  const tinygltf::Value& bv = ext.Get("bufferView");
  if (!ext.IsObject() || !bv.IsInt() || bv.GetNumberAsInt() < 0 ||
      size_t(bv.GetNumberAsInt()) >= model_.bufferViews.size())
    return fail("a Draco-compressed primitive names a bufferView that does not exist");
  const auto& view = model_.bufferViews[size_t(bv.GetNumberAsInt())];
  if (view.buffer < 0 || size_t(view.buffer) >= model_.buffers.size())
    return fail("a Draco-compressed primitive's bufferView names a buffer that does not exist");
  const auto& data = model_.buffers[size_t(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    return fail("a Draco-compressed primitive's bufferView lies outside its buffer");
  const tinygltf::Value& id = ext.Get("attributes").Get("POSITION");
  if (!id.IsInt() || id.GetNumberAsInt() < 0)
    return fail("a Draco-compressed primitive names no Draco attribute for POSITION");
  // The accessors still describe what the Draco data decodes to; they must exist.
  if (prim.indices >= 0 && size_t(prim.indices) >= model_.accessors.size())
    return fail("a Draco-compressed primitive names an indices accessor that does not exist");
  for (const auto& [name, accessor] : prim.attributes)
    if (accessor < 0 || size_t(accessor) >= model_.accessors.size())
      return fail("a Draco-compressed primitive's attribute " + name + " has no accessor");
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data.data() + view.byteOffset), view.byteLength);
  draco::Decoder decoder;
  std::unique_ptr<draco::Mesh> mesh;
  try {
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) return fail("the Draco data does not decode: " + decoded.status().error_msg_string());
    mesh = std::move(decoded).value();
  } catch (const std::bad_alloc&) {
    return fail("the Draco data declares more geometry than memory holds (corrupt)");
  }
  const draco::PointAttribute* att = mesh->GetAttributeByUniqueId(uint32_t(id.GetNumberAsInt()));
  if (!att)
    return fail("Draco attribute " + std::to_string(id.GetNumberAsInt()) +
                " (POSITION) is not in the primitive's Draco data");
  if (att->num_components() < 3) return fail("the Draco POSITION attribute has fewer than 3 components");
  const uint32_t n = mesh->num_points();
  g.positions.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const draco::AttributeValueIndex v = att->mapped_index(draco::PointIndex(i));
    float p[3];
    if (v.value() >= att->size() || !att->ConvertValue<float>(v, 3, p))
      return fail("the Draco POSITION attribute has no value for point " + std::to_string(i));
    g.positions[i] = {p[0], p[1], p[2]};
  }
  g.triangles.resize(mesh->num_faces());
  for (uint32_t f = 0; f < mesh->num_faces(); ++f) {
    const auto& face = mesh->face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) {
      if (face[k].value() >= n) return fail("a Draco face refers to a point that does not exist");
      g.triangles[f][size_t(k)] = face[k].value();
    }
  }
  return Status::Ok();
}

StatusOr<const Geometry*> Reader::geometry(int mesh, size_t primitive) {
  auto& slot = cache_[{mesh, primitive}];
  if (slot) return slot.get();
  auto g = std::make_unique<Geometry>();
  const tinygltf::Primitive& prim = model_.meshes[size_t(mesh)].primitives[primitive];
  const auto draco = prim.extensions.find("KHR_draco_mesh_compression");
  if (draco != prim.extensions.end()) {
    RETURN_IF_ERROR(read_draco(prim, draco->second, *g));
  } else if (prim.mode == TINYGLTF_MODE_TRIANGLES || prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
             prim.mode == TINYGLTF_MODE_TRIANGLE_FAN || prim.mode == -1) {
    RETURN_IF_ERROR(read_accessors(prim, *g));
  }  // points and lines carry no surface
  slot = std::move(g);
  return slot.get();
}

Status Reader::instance(int mesh, const Mat4& world, int node) {
  if (size_t(mesh) >= model_.meshes.size())
    return fail("node " + std::to_string(node) + " refers to mesh " + std::to_string(mesh) +
                ", which does not exist");
  const bool flip = det3(world) < 0;  // a mirroring transform turns the winding around
  for (size_t p = 0; p < model_.meshes[size_t(mesh)].primitives.size(); ++p) {
    ASSIGN_OR_RETURN(const Geometry* g, geometry(mesh, p));
    triangles_ += g->triangles.size();
    if (triangles_ > max_triangles_)
      return fail("the scene instances more than " + std::to_string(max_triangles_) + " triangles (at node " +
                  std::to_string(node) + ")");
    const int64_t first = int64_t(out_.vertex_count());
    for (const Vec3& v : g->positions) {
      const Vec3 w = transform(world, v);
      RETURN_IF_ERROR(out_.vertex(w.x, w.y, w.z, {}));
    }
    for (const auto& t : g->triangles) {
      int64_t c[3] = {first + t[0], first + (flip ? t[2] : t[1]), first + (flip ? t[1] : t[2])};
      RETURN_IF_ERROR(out_.face(c, 3, {}));
    }
  }
  return Status::Ok();
}

// Depth first without recursion (a chain of nodes can be as long as the file allows); each node once.
Status Reader::read_scene() {
  const size_t n = model_.nodes.size();
  std::vector<int> roots;
  if (!model_.scenes.empty()) {
    const size_t s = model_.defaultScene >= 0 && size_t(model_.defaultScene) < model_.scenes.size()
                         ? size_t(model_.defaultScene)
                         : 0;
    roots = model_.scenes[s].nodes;
  } else {
    std::vector<char> is_child(n, 0);
    for (const auto& node : model_.nodes)
      for (int c : node.children)
        if (c >= 0 && size_t(c) < n) is_child[size_t(c)] = 1;
    for (size_t i = 0; i < n; ++i)
      if (!is_child[i]) roots.push_back(int(i));
  }
  std::vector<char> reached(n, 0);
  std::vector<std::pair<int, Mat4>> stack;
  for (auto r = roots.rbegin(); r != roots.rend(); ++r) stack.push_back({*r, identity()});
  while (!stack.empty()) {
    const auto [index, parent] = stack.back();
    stack.pop_back();
    if (index < 0 || size_t(index) >= n)
      return fail("the node hierarchy refers to node " + std::to_string(index) + ", which does not exist");
    if (reached[size_t(index)]++)
      return fail("node " + std::to_string(index) +
                  " is reached twice (listed as a child twice, in a cycle or under two parents); glTF "
                  "nodes must form disjoint trees");
    const tinygltf::Node& node = model_.nodes[size_t(index)];
    const Mat4 world = mul(parent, local_matrix(node));
    if (node.mesh >= 0) RETURN_IF_ERROR(instance(node.mesh, world, index));
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.push_back({*c, world});
  }
  // Meshes no node instances are read too: corrupt geometry is an error wherever it is in the file.
  for (size_t m = 0; m < model_.meshes.size(); ++m)
    for (size_t p = 0; p < model_.meshes[m].primitives.size(); ++p) RETURN_IF_ERROR(geometry(int(m), p));
  return Status::Ok();
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                void*) {
  return true;
}

// The deepest nesting of JSON arrays and objects in text (strings skipped); stops counting past limit.
int json_depth(const char* p, const char* end, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (; p < end; ++p) {
    const char c = *p;
    if (in_string) {
      if (c == '\\')
        ++p;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}
constexpr int kMaxJsonDepth = 64;

// URIs resolve to regular files under one folder only (after links): a model must not read the host.
struct UriRoot {
  std::string root;  // realpath, with a trailing '/'; empty: nothing resolves
  std::string refused;
};

bool under_root(const std::string& file, UriRoot* r, std::string* resolved) {
  char buf[PATH_MAX];
  if (r->root.empty() || !::realpath(file.c_str(), buf)) return false;
  *resolved = buf;
  if (resolved->compare(0, r->root.size(), r->root) != 0) {
    r->refused = file;
    return false;
  }
  return true;
}
bool fs_exists(const std::string& file, void* user) {
  std::string resolved;
  return under_root(file, static_cast<UriRoot*>(user), &resolved);
}
std::string fs_expand(const std::string& file, void*) {
  return file;
}  // no ~ or $VAR expansion
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& file, void* user) {
  std::string resolved;
  if (!under_root(file, static_cast<UriRoot*>(user), &resolved)) {
    if (err) *err += "a URI names '" + file + "', outside the folder URIs may reach";
    return false;
  }
  auto bytes = read_file_bytes(resolved);
  if (!bytes.ok()) {
    if (err) *err += bytes.status().message();
    return false;
  }
  out->assign(bytes->begin(), bytes->end());
  return true;
}
bool fs_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}

// tinygltf requires every indices accessor to have a bufferView, which a Draco-compressed primitive's does
// not (its indices are in the Draco data). The JSON is given to tinygltf without those "indices" (checked to
// name an accessor first); nothing else changes. Returns an empty string when nothing needs to change.
StatusOr<std::string> without_draco_indices(std::string_view json, const std::string& path) {
  if (json.find("KHR_draco_mesh_compression") == std::string_view::npos) return std::string();
  nlohmann::json j = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("meshes") || !j["meshes"].is_array())
    return std::string();
  const size_t accessors = j.contains("accessors") && j["accessors"].is_array() ? j["accessors"].size() : 0;
  bool changed = false;
  for (auto& mesh : j["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (auto& prim : mesh["primitives"]) {
      if (!prim.is_object() || !prim.contains("indices") || !prim.contains("extensions") ||
          !prim["extensions"].is_object() || !prim["extensions"].contains("KHR_draco_mesh_compression"))
        continue;
      const auto& idx = prim["indices"];
      if (!idx.is_number_integer() || idx.get<int64_t>() < 0 || uint64_t(idx.get<int64_t>()) >= accessors)
        return Status{Code::kInvalidInput,
                      path + ": a Draco-compressed primitive names an indices accessor that does not exist"};
      prim.erase("indices");
      changed = true;
    }
  }
  return changed ? j.dump() : std::string();
}

std::string folder_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

StatusOr<TriangleMesh> parse_gltf(std::string_view bytes, const std::string& path, bool binary,
                                  const MeshReadOptions& options) {
  auto fail = [&path](const std::string& what) { return Status{Code::kInvalidInput, path + ": " + what}; };
  // The JSON text: the whole file, or a GLB's first chunk (12-byte header, then length, type, text).
  std::string_view json = bytes;
  if (binary) {
    uint32_t magic = 0, version = 0, length = 0, chunk = 0, type = 0;
    if (bytes.size() < 20) return fail("not a GLB file (shorter than its 20-byte header)");
    std::memcpy(&magic, bytes.data(), 4);
    std::memcpy(&version, bytes.data() + 4, 4);
    std::memcpy(&length, bytes.data() + 8, 4);
    std::memcpy(&chunk, bytes.data() + 12, 4);
    std::memcpy(&type, bytes.data() + 16, 4);
    if (magic != 0x46546C67u) return fail("not a GLB file (no 'glTF' magic)");
    if (version != 2) return fail("GLB version " + std::to_string(version) + "; only glTF 2.0 is supported");
    if (length > bytes.size())
      return fail("the GLB header declares " + std::to_string(length) + " bytes but the file has " +
                  std::to_string(bytes.size()) + " (truncated)");
    if (type != 0x4E4F534Au || chunk > length - 20)
      return fail("the GLB's first chunk is not a complete JSON chunk");
    json = bytes.substr(20, chunk);
  }
  if (json_depth(json.data(), json.data() + json.size(), kMaxJsonDepth) > kMaxJsonDepth)
    return fail("the JSON nests arrays and objects deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  ASSIGN_OR_RETURN(std::string rewritten, without_draco_indices(json, path));
  if (!rewritten.empty()) {
    if (binary) {  // the same container around the new JSON chunk (padded with spaces, as GLB requires)
      while (rewritten.size() % 4) rewritten += ' ';
      const std::string_view rest = bytes.substr(20 + json.size());
      std::string glb(bytes.substr(0, 20));
      const uint32_t length = uint32_t(20 + rewritten.size() + rest.size()),
                     chunk = uint32_t(rewritten.size());
      std::memcpy(&glb[8], &length, 4);
      std::memcpy(&glb[12], &chunk, 4);
      glb += rewritten;
      glb += rest;
      rewritten = std::move(glb);
    }
    bytes = rewritten;
  }
  UriRoot root;
  {
    char buf[PATH_MAX];
    const std::string folder = options.uri_root.empty() ? folder_of(path) : options.uri_root;
    if (::realpath(folder.c_str(), buf)) root.root = std::string(buf) + (std::string(buf) == "/" ? "" : "/");
  }
  tinygltf::Model model;
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(skip_image, nullptr);
  gltf.SetFsCallbacks({fs_exists, fs_expand, fs_read, fs_write, &root});
  std::string err, warn;
  bool ok = false;
  if (bytes.size() > 0xFFFFFFFFu) return fail("larger than the 4 GiB a glTF file may have");
  try {
    const std::string base = folder_of(path);  // where relative URIs are looked up
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn, data, unsigned(bytes.size()), base)
                : gltf.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    err = e.what();
  }
  if (!ok) {
    if (!root.refused.empty())
      return fail("a buffer URI names '" + root.refused + "', outside " +
                  (options.uri_root.empty() ? "the glTF file's folder" : "the folder URIs may reach") +
                  "; move the buffer beside the file (or allow its folder)");
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    for (char& c : err)
      if (c == '\n') c = ' ';
    return fail("not a readable glTF file: " + (err.empty() ? "parse error" : err));
  }
  Reader reader(model, path, options.max_triangles);
  RETURN_IF_ERROR(reader.read_scene());
  return reader.take();
}

}  // namespace voxshell
