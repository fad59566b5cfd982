// Safe outputs and inputs. An output is written to a temporary file beside its target and renamed over it, so
// that an interrupted or failed write never leaves a half-written file at the output path and never damages
// the file that was there:
//  - the target is a regular file or nothing; a symlink is written through (its target replaced, the link
//    kept); a directory, FIFO, device or socket is refused, as is a target that is one of the inputs;
//  - the temporary's name is `.NAME.voxshell-tmp.PID` in the target's folder, NAME shortened so that it fits
//    the file system's name limit; it is removed if the write fails, when the process is stopped by SIGINT,
//    SIGTERM or SIGHUP (install_temp_cleanup()), and, if a killed process left one, by the next write to the
//    same target.
// Inputs are read only from regular files: a FIFO or a device is refused without blocking on it.
#pragma once
#include <string>
#include <vector>

#include "core/status.h"

namespace voxshell {

// The file an output at `out` will replace (out, or where a symlink at out points), after the checks above;
// `inputs` are the files the command reads. The error names `out` and the problem.
StatusOr<std::string> resolve_output(const std::string& out, const std::vector<std::string>& inputs = {});

class AtomicFile {
 public:
  // Check ok() (or status()) before writing to temp_path().
  explicit AtomicFile(const std::string& target);
  ~AtomicFile();  // removes the temporary unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  const std::string& temp_path() const { return temp_; }
  const std::string& target() const { return target_; }
  // Flushes the temporary to disk and renames it to the target.
  Status commit();

 private:
  Status status_;
  std::string requested_, target_, temp_;
  int slot_ = -1;  // in the table of temporaries the signal handler removes
  bool committed_ = false;
};

Status write_file_atomic(const std::string& path, const void* data, size_t size);

// Removes every output's temporary when the process receives SIGINT, SIGTERM or SIGHUP, then ends it as the
// signal would have. Call once, early in main().
void install_temp_cleanup();

// Reads a whole regular file; the error names the file and the problem.
StatusOr<std::string> read_file_bytes(const std::string& path);
// The same for its first max_bytes bytes (fewer if the file is shorter).
StatusOr<std::string> read_file_prefix(const std::string& path, size_t max_bytes);

}  // namespace voxshell
