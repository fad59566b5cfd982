// OBJ, STL, PLY and OFF through OpenMesh's readers: an independent reference for voxshell's own (tests
// compare the two on the shared meshes). A raw importer collects vertices and faces as the file lists them:
// OpenMesh's half-edge meshes refuse non-manifold faces, and CAD exports have plenty, so nothing may be
// dropped on the way in. Only for well-formed files: OpenMesh 9 can hang or over-allocate on corrupt ones.
#include "tests/openmesh_reader.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cctype>
#include <fstream>

namespace voxshell {
namespace {

using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::Vec2f;
using OpenMesh::Vec3d;
using OpenMesh::Vec3f;
using OpenMesh::Vec3uc;
using OpenMesh::Vec4f;
using OpenMesh::Vec4uc;
using OpenMesh::VertexHandle;
using OpenMesh::Attributes::StatusInfo;

class RawImporter : public OpenMesh::IO::BaseImporter {
 public:
  explicit RawImporter(TriangleMesh& m) : mesh_(m) {}
  VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p[0], p[1], p[2])); }
  VertexHandle add_vertex(const Vec3d& p) override {
    mesh_.vertices.push_back({p[0], p[1], p[2]});
    return VertexHandle(int(mesh_.vertices.size() - 1));
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3d(0, 0, 0)); }
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(const VHandles& idx) override {
    const size_t n = idx.size();
    if (n < 3) return FaceHandle();
    for (const auto& h : idx)
      if (!h.is_valid() || size_t(h.idx()) >= mesh_.vertices.size()) {
        bad_index_ = true;
        return FaceHandle();
      }
    ++faces_;
    if (n > 3) ++mesh_.polygons_triangulated;
    for (size_t i = 1; i + 1 < n; ++i)
      mesh_.triangles.push_back({uint32_t(idx[0].idx()), uint32_t(idx[i].idx()), uint32_t(idx[i + 1].idx())});
    return FaceHandle(int(mesh_.triangles.size() - 1));
  }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_point(VertexHandle v, const Vec3f& p) override {
    if (v.is_valid() && size_t(v.idx()) < mesh_.vertices.size()) mesh_.vertices[v.idx()] = {p[0], p[1], p[2]};
  }
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}
  bool is_triangle_mesh() const override { return false; }
  size_t n_vertices() const override { return mesh_.vertices.size(); }
  size_t n_faces() const override { return mesh_.triangles.size(); }
  size_t n_edges() const override { return 0; }
  bool bad_index() const { return bad_index_; }
  int64_t faces() const { return faces_; }

 private:
  TriangleMesh& mesh_;
  bool bad_index_ = false;
  int64_t faces_ = 0;
};

}  // namespace

StatusOr<TriangleMesh> load_mesh_openmesh(const std::string& path) {
  // OpenMesh reports problems on its own streams; the caller gets one clear message instead.
  omerr().disable();
  omout().disable();
  omlog().disable();
  TriangleMesh mesh;
  RawImporter importer(mesh);
  OpenMesh::IO::Options opt;
  if (!OpenMesh::IO::IOManager().read(path, importer, opt))
    return Status{Code::kInvalidInput,
                  path +
                      ": the mesh reader could not parse this file (corrupt or not the format "
                      "its extension says); check the file or convert it"};
  if (importer.bad_index())
    return Status{Code::kInvalidInput,
                  path + ": a face refers to a vertex that does not exist; the file is corrupt"};
  return mesh;
}

}  // namespace voxshell
