// What the process and the machine report about memory (Linux /proc; elsewhere the fallbacks said below).
#pragma once
#include <cstdint>

namespace voxshell {

// MemAvailable (/proc/meminfo), bytes: what a new allocation can take without swapping; 8 GiB where the
// kernel does not say. Under an address-space limit (RLIMIT_AS), no more than what is left of it.
uint64_t available_memory();

// The peak resident size of the process (VmHWM, /proc/self/status), bytes; 0 where the kernel does not say.
uint64_t peak_resident_bytes();

// The current resident size (VmRSS), bytes; 0 where the kernel does not say.
uint64_t resident_bytes();

// Resets the peak to the current resident size (Linux: clear_refs 5), after handing freed memory back to the
// system, so that the peak of what runs next can be measured: peak_resident_bytes() - the value returned.
uint64_t reset_peak_resident();

}  // namespace voxshell
