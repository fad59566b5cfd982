#include "core/proc_stats.h"

#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <string>

namespace voxshell {
namespace {

// The value in kB of the line that starts with `key` in a /proc file; `fallback` if there is none.
uint64_t proc_kib(const char* file, const char* key, uint64_t fallback) {
  std::ifstream in(file);
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0) return std::stoull(line.substr(n));
  return fallback;
}

}  // namespace

uint64_t available_memory() {
  const uint64_t kib = proc_kib("/proc/meminfo", "MemAvailable:", 0);
  uint64_t bytes = kib ? kib * 1024 : uint64_t(8) << 30;
  // An address-space limit (ulimit -v, a batch system's) makes allocations fail long before the machine's
  // memory runs out: what is left of it counts too.
  struct rlimit limit {};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const uint64_t used = proc_kib("/proc/self/status", "VmSize:", 0) * 1024;
    const uint64_t left = uint64_t(limit.rlim_cur) > used ? uint64_t(limit.rlim_cur) - used : 0;
    bytes = std::min(bytes, left);
  }
  return bytes;
}

uint64_t peak_resident_bytes() {
  return proc_kib("/proc/self/status", "VmHWM:", 0) * 1024;
}

uint64_t resident_bytes() {
  return proc_kib("/proc/self/status", "VmRSS:", 0) * 1024;
}

uint64_t reset_peak_resident() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
  return resident_bytes();
}

}  // namespace voxshell
