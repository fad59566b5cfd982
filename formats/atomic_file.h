// Outputs are written to a temporary file beside the target and renamed over it, so that an interrupted or
// failed write never leaves a half-written file at the output path.
#pragma once
#include <string>

#include "core/status.h"

namespace voxshell {

class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  ~AtomicFile();  // removes the temporary unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& target() const { return target_; }
  // Flushes the temporary to disk and renames it to the target.
  Status commit();

 private:
  std::string target_, temp_;
  bool committed_ = false;
};

Status write_file_atomic(const std::string& path, const void* data, size_t size);

// Reads a whole file; the error names the file and the problem.
StatusOr<std::string> read_file_bytes(const std::string& path);

}  // namespace voxshell
