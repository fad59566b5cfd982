#include "formats/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace voxshell {

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  temp_ = target_ + ".tmp." + std::to_string(::getpid());
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

Status AtomicFile::commit() {
  int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd < 0)
    return {Code::kIoError, target_ + ": cannot reopen the temporary output: " + std::strerror(errno)};
  ::fsync(fd);
  ::close(fd);
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    return {Code::kIoError, target_ + ": cannot write the output: " + std::strerror(errno)};
  committed_ = true;
  return Status::Ok();
}

Status write_file_atomic(const std::string& path, const void* data, size_t size) {
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
  if (!f) return {Code::kIoError, path + ": cannot create the output file: " + std::strerror(errno)};
  size_t written = size ? std::fwrite(data, 1, size, f) : 0;
  bool ok = written == size && std::fflush(f) == 0;
  int err = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) return {Code::kIoError, path + ": writing the output failed: " + std::strerror(err)};
  return file.commit();
}

StatusOr<std::string> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status{Code::kNotFound, path + ": cannot open the file: " + std::strerror(errno)};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status{Code::kIoError, path + ": reading the file failed"};
  return ss.str();
}

}  // namespace voxshell
