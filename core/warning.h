// Warnings as data: what an offline stage noticed and went on with, with a code and the numbers behind it,
// and a sentence for people. Callers and tests act on code, count and total; the message is for display.
// A command line or a batch report maps a code to its own advice (the CLI suggests --sign winding for
// kFloodFillLeak).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace voxshell {

enum class WarningCode {
  kReorientedFaces,  // count faces of total are oriented against their neighbours: taken reversed
  kFloodFillLeak,    // count of total sampled voxels disagree with the winding number: the mesh has holes
  kMassFromVoxelization,  // count = 0: the mesh is open; 1: it encloses no volume. Mass from a voxelization
  kDefaultDensity,        // neither a density nor a mass was given: density 1
};

struct Warning {
  WarningCode code;
  uint64_t count = 0, total = 0;
  std::string message;
};

using Warnings = std::vector<Warning>;

// "reoriented_faces", "flood_fill_leak", "mass_from_voxelization", "default_density": the code's stable name
// (JSON reports).
const char* warning_code_name(WarningCode code);

// The first warning with this code, or null.
inline const Warning* find_warning(const Warnings& w, WarningCode code) {
  for (const Warning& x : w)
    if (x.code == code) return &x;
  return nullptr;
}

}  // namespace voxshell
