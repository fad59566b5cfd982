#include "core/warning.h"

namespace voxshell {

const char* warning_code_name(WarningCode code) {
  switch (code) {
    case WarningCode::kReorientedFaces:
      return "reoriented_faces";
    case WarningCode::kFloodFillLeak:
      return "flood_fill_leak";
    case WarningCode::kMassFromVoxelization:
      return "mass_from_voxelization";
    case WarningCode::kDefaultDensity:
      return "default_density";
  }
  return "unknown";
}

}  // namespace voxshell
