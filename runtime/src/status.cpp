// vs_status_message (voxshell/status.h).
#include "voxshell/status.h"

const char* vs_status_message(vs_status status) {
  switch (status) {
    case VS_OK:
      return "ok";
    case VS_ERR_TRUNCATED:
      return "the file is truncated (shorter than its header says)";
    case VS_ERR_BAD_MAGIC:
      return "not a voxshell file of this kind (bad magic bytes)";
    case VS_ERR_UNSUPPORTED_VERSION:
      return "written by an unsupported format version";
    case VS_ERR_BAD_HEADER:
      return "the header or the file's structure is inconsistent or out of range";
    case VS_ERR_HEADER_CHECKSUM:
      return "the header is corrupt (checksum mismatch)";
    case VS_ERR_PAYLOAD_CHECKSUM:
      return "the data is corrupt (checksum mismatch)";
    case VS_ERR_INVALID_ARGUMENT:
      return "invalid argument (a null, misaligned or non-finite input)";
    case VS_ERR_UNSTABLE:
      return "the coupling and contact stiffness cannot be integrated stably at this time step for this "
             "body: lower the stiffness or the time step";
    case VS_ERR_OUT_OF_MEMORY:
      return "out of memory (an allocation the call needs failed)";
    case VS_ERR_SYSTEM:
      return "the operating system refused a resource the call needs (a thread could not start)";
    case VS_ERR_BAD_PAYLOAD:
      return "the data is out of range (a non-finite or out-of-range value, a normal that is not of unit "
             "length, or a hierarchy sphere that does not bound its points)";
  }
  return "unknown status";
}
