/* voxshell runtime: the status every function of the C API returns.
 *
 * Codes tell a caller's own bug (VS_ERR_INVALID_ARGUMENT: a null, non-finite or out-of-range argument; fix
 * the call) from bad data (VS_ERR_TRUNCATED to VS_ERR_PAYLOAD_CHECKSUM, VS_ERR_BAD_PAYLOAD: the bytes are
 * not a valid file; get another file) and from an exhausted or failing system (VS_ERR_OUT_OF_MEMORY,
 * VS_ERR_SYSTEM: the call was right and may succeed later or elsewhere). Values are stable: new codes are
 * appended. */
#ifndef VOXSHELL_STATUS_H
#define VOXSHELL_STATUS_H

#include "voxshell/export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vs_status {
  VS_OK = 0,
  VS_ERR_TRUNCATED = 1,           /* fewer bytes than the header or its sections claim */
  VS_ERR_BAD_MAGIC = 2,           /* not a voxshell file of the expected kind */
  VS_ERR_UNSUPPORTED_VERSION = 3, /* written by a newer voxshell */
  VS_ERR_BAD_HEADER = 4,          /* a field is out of range or inconsistent */
  VS_ERR_HEADER_CHECKSUM = 5,     /* header bytes do not match their checksum */
  VS_ERR_PAYLOAD_CHECKSUM = 6,    /* values or classes do not match their checksum */
  VS_ERR_INVALID_ARGUMENT = 7,    /* a null pointer, a non-finite value or an option out of its range */
  VS_ERR_UNSTABLE = 8,      /* the stiffness cannot be integrated stably at this time step (dynamics.h) */
  VS_ERR_OUT_OF_MEMORY = 9, /* an allocation the call needs failed */
  VS_ERR_SYSTEM = 10,       /* the operating system refused a resource (a thread could not start) */
  VS_ERR_BAD_PAYLOAD = 11   /* a value, point, normal or hierarchy sphere is out of its range */
} vs_status;

/* A static English sentence for a status (never null; "unknown status" for a value not listed above). */
VS_API const char* vs_status_message(vs_status status);

#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_STATUS_H */
