// Draco point-cloud export of a point shell (positions and normals), in its own translation unit: Draco's
// headers are heavy.
#include <draco/compression/encode.h>
#include <draco/point_cloud/point_cloud_builder.h>

#include "formats/atomic_file.h"
#include "formats/pointshell_file.h"

namespace voxshell {

Status write_points_draco(const PointShellData& m, const std::string& path) {
  if (m.points.empty()) return Status{Code::kInvalidInput, path + ": the point shell has no points"};
  draco::PointCloudBuilder builder;
  builder.Start(uint32_t(m.points.size()));
  const int pos = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int nrm = builder.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
  builder.SetAttributeValuesForAllPoints(pos, m.points.data(), int(sizeof(m.points[0])));
  builder.SetAttributeValuesForAllPoints(nrm, m.normals.data(), int(sizeof(m.normals[0])));
  std::unique_ptr<draco::PointCloud> pc = builder.Finalize(false);
  if (!pc) return Status{Code::kInternal, path + ": Draco could not build the point cloud"};
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 14);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 10);
  // Sequential coding keeps the points in the shell's order (point i of the .drc is point i of the .vps),
  // which the kd-tree coder would not.
  encoder.SetEncodingMethod(draco::POINT_CLOUD_SEQUENTIAL_ENCODING);
  draco::EncoderBuffer buffer;
  const draco::Status st = encoder.EncodePointCloudToBuffer(*pc, &buffer);
  if (!st.ok()) return Status{Code::kInternal, path + ": Draco encoding failed: " + st.error_msg_string()};
  return write_file_atomic(path, buffer.data(), buffer.size());
}

}  // namespace voxshell
