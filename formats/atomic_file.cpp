#include "formats/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace voxshell {
namespace {

constexpr const char* kTempMark = ".voxshell-tmp.";

// The temporaries a signal handler removes: fixed storage, so that the handler touches no allocator.
constexpr int kSlots = 16;
char g_temp_paths[kSlots][PATH_MAX];
std::atomic<bool> g_slot_used[kSlots];

int register_temp(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slot_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_temp_paths[i], path.c_str(), path.size() + 1);
      return i;
    }
  }
  return -1;  // more outputs at once than slots: that temporary is left to the next write's clean-up
}

void unregister_temp(int slot) {
  if (slot >= 0) g_slot_used[slot].store(false);
}

void remove_temps_and_reraise(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_slot_used[i].load()) ::unlink(g_temp_paths[i]);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

std::string folder_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

std::string name_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// ".NAME.voxshell-tmp." with NAME shortened to fit the folder's name limit together with a pid.
std::string temp_prefix(const std::string& folder, const std::string& name) {
  long limit = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  if (limit <= 0) limit = 255;
  const size_t fixed = 1 + std::strlen(kTempMark) + 10;  // ".", the mark, a pid of 10 digits
  const size_t room = size_t(limit) > fixed + 8 ? size_t(limit) - fixed : 8;
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "." + substr + mark.
  std::string prefix(1, '.');
  prefix.append(name, 0, std::min(name.size(), room));
  prefix.append(kTempMark);
  return prefix;
}

// Temporaries of this target left by processes that no longer run (killed before they could remove them).
void remove_stale_temps(const std::string& folder, const std::string& prefix) {
  DIR* d = ::opendir(folder.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(n.c_str() + prefix.size(), &end, 10);
    if (*end || pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid_t(pid), 0) == -1 && errno == ESRCH) ::unlink((folder + "/" + n).c_str());
  }
  ::closedir(d);
}

const char* kind_of(mode_t m) {
  return S_ISDIR(m)                 ? "a directory"
         : S_ISFIFO(m)              ? "a FIFO"
         : S_ISCHR(m) || S_ISBLK(m) ? "a device"
         : S_ISSOCK(m)              ? "a socket"
                                    : "not a regular file";
}

}  // namespace

StatusOr<std::string> resolve_output(const std::string& out, const std::vector<std::string>& inputs) {
  if (out.empty()) return Status{Code::kInvalidInput, "the output path is empty", "output"};
  std::string target = out;
  struct stat st;
  if (::lstat(out.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    // Written through: the file the link names is replaced, the link kept.
    char* real = ::realpath(out.c_str(), nullptr);
    if (real) {
      target = real;
      std::free(real);
    } else {  // a dangling link: its target does not exist yet
      char buf[PATH_MAX];
      const ssize_t n = ::readlink(out.c_str(), buf, sizeof buf - 1);
      if (n <= 0)
        return Status{Code::kIoError, out + ": cannot read the symbolic link: " + std::strerror(errno),
                      "output"};
      buf[n] = 0;
      target = buf[0] == '/' ? std::string(buf) : folder_of(out) + "/" + buf;
    }
  }
  if (::stat(target.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      return Status{Code::kInvalidInput,
                    out + ": the output is " + std::string(kind_of(st.st_mode)) + ", not a file", "output"};
    for (const std::string& in : inputs) {
      struct stat is;
      if (::stat(in.c_str(), &is) == 0 && is.st_dev == st.st_dev && is.st_ino == st.st_ino)
        return Status{Code::kInvalidInput,
                      out + ": the output is the input " + in + "; give another output path", "output"};
    }
  }
  return target;
}

AtomicFile::AtomicFile(const std::string& target) : requested_(target) {
  auto resolved = resolve_output(target);
  if (!resolved.ok()) {
    status_ = resolved.status();
    return;
  }
  target_ = resolved.value();
  const std::string folder = folder_of(target_), prefix = temp_prefix(folder, name_of(target_));
  remove_stale_temps(folder, prefix);
  temp_ = folder + "/" + prefix + std::to_string(::getpid());
  slot_ = register_temp(temp_);
}

AtomicFile::~AtomicFile() {
  if (!committed_ && !temp_.empty()) std::remove(temp_.c_str());
  unregister_temp(slot_);
}

Status AtomicFile::commit() {
  RETURN_IF_ERROR(status_);
  int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return {Code::kIoError, requested_ + ": cannot reopen the temporary output: " + std::strerror(errno)};
  ::fsync(fd);
  ::close(fd);
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    return {Code::kIoError, requested_ + ": cannot write the output: " + std::strerror(errno)};
  committed_ = true;
  return Status::Ok();
}

Status write_file_atomic(const std::string& path, const void* data, size_t size) {
  AtomicFile file(path);
  RETURN_IF_ERROR(file.status());
  std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
  if (!f) return {Code::kIoError, path + ": cannot create the output file: " + std::strerror(errno)};
  size_t written = size ? std::fwrite(data, 1, size, f) : 0;
  bool ok = written == size && std::fflush(f) == 0;
  int err = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) return {Code::kIoError, path + ": writing the output failed: " + std::strerror(err)};
  return file.commit();
}

void install_temp_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = &remove_temps_and_reraise;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

StatusOr<std::string> read_file_bytes(const std::string& path) {
  return read_file_prefix(path, SIZE_MAX);
}

StatusOr<std::string> read_file_prefix(const std::string& path, size_t max_bytes) {
  // Not blocking on a FIFO's open; read only from a regular file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Status{Code::kNotFound, path + ": cannot open the file: " + std::strerror(errno)};
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const bool stat_ok = ::fstat(fd, &st) == 0;
    ::close(fd);
    return Status{Code::kInvalidInput,
                  path + ": " +
                      (stat_ok ? std::string(kind_of(st.st_mode)) : std::string("cannot be examined")) +
                      ", not a file to read"};
  }
  std::string bytes;
  const size_t expected = std::min(size_t(st.st_size), max_bytes);
  bytes.resize(expected);
  size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd, &bytes[got], bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += size_t(n);
  }
  // A file that grew while read: the rest too.
  char more[65536];
  for (ssize_t n; bytes.size() < max_bytes &&
                  (n = ::read(fd, more, std::min(sizeof more, max_bytes - bytes.size()))) > 0;)
    bytes.append(more, size_t(n));
  const int err = errno;
  ::close(fd);
  if (got < expected)
    return Status{Code::kIoError, path + ": reading the file failed: " + std::strerror(err)};
  return bytes;
}

}  // namespace voxshell
