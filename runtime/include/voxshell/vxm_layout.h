/* Byte offsets of the .vxm header, shared by the runtime reader and the offline writer.
 * The normative description is formats/VXM_SPEC.md; this header is its machine-readable half. */
#ifndef VOXSHELL_VXM_LAYOUT_H
#define VOXSHELL_VXM_LAYOUT_H

#define VS_VXM_MAGIC "VOXSHVXM"
#define VS_VXM_VERSION 1u
#define VS_VXM_FIXED_HEADER 256u /* fixed fields; build parameters follow */
#define VS_VXM_ALIGN 64u         /* header size and section offsets are multiples of this */

/* The ranges a reader accepts (formats/VXM_SPEC.md, "Limits"); the writer produces nothing else. */
#define VS_VXM_MAX_DIM (1u << 20)      /* voxels along an axis */
#define VS_VXM_MAX_VOXELS (1ull << 40) /* voxels in all */
#define VS_VXM_MIN_VOXEL_SIZE 1e-9     /* mesh units */
#define VS_VXM_MAX_VOXEL_SIZE 1e9      /* mesh units */
#define VS_VXM_MAX_BAND 1048576.0      /* band_in and band_out, voxels */
#define VS_VXM_MAX_COORDINATE 1e15     /* |origin| and |origin + dims * voxel_size|, mesh units */

#define VS_VXM_OFF_MAGIC 0u            /* char[8] */
#define VS_VXM_OFF_VERSION 8u          /* u32 */
#define VS_VXM_OFF_HEADER_SIZE 12u     /* u32 */
#define VS_VXM_OFF_DIMS 16u            /* u32[3] */
#define VS_VXM_OFF_ENCODING 28u        /* u32 */
#define VS_VXM_OFF_METHOD 32u          /* u32 */
#define VS_VXM_OFF_SIGN_MODE 36u       /* u32 */
#define VS_VXM_OFF_ORIGIN 40u          /* f64[3] */
#define VS_VXM_OFF_VOXEL_SIZE 64u      /* f64 */
#define VS_VXM_OFF_BAND_IN 72u         /* f64, voxels, negative = whole interior */
#define VS_VXM_OFF_BAND_OUT 80u        /* f64, voxels */
#define VS_VXM_OFF_VALUE_SCALE 88u     /* f64 */
#define VS_VXM_OFF_VALUE_MIN 96u       /* f64 */
#define VS_VXM_OFF_VALUE_MAX 104u      /* f64 */
#define VS_VXM_OFF_SOURCE_HASH 112u    /* u64 */
#define VS_VXM_OFF_COUNTS 120u         /* u64[3]: exterior, surface, interior */
#define VS_VXM_OFF_VALUES_OFFSET 144u  /* u64 */
#define VS_VXM_OFF_VALUES_SIZE 152u    /* u64 */
#define VS_VXM_OFF_CLASSES_OFFSET 160u /* u64 */
#define VS_VXM_OFF_CLASSES_SIZE 168u   /* u64 */
#define VS_VXM_OFF_PARAMS_SIZE 176u    /* u32, JSON bytes at VS_VXM_FIXED_HEADER */
#define VS_VXM_OFF_PAYLOAD_HASH 184u   /* u64, XXH64 of bytes [values_offset, end of classes) */
#define VS_VXM_OFF_HEADER_HASH 192u    /* u64, XXH64 of bytes [0, header_size) with this field zero */

#include <stdint.h>

#include "voxshell/export.h"
#ifdef __cplusplus
extern "C" {
#endif
/* XXH64 of header bytes [0, VS_VXM_OFF_HEADER_HASH), seeded with XXH64 of [VS_VXM_OFF_HEADER_HASH + 8,
 * header_size): the value stored at VS_VXM_OFF_HEADER_HASH. */
VS_API uint64_t vs_vxm_header_hash(const unsigned char* header, uint32_t header_size);
#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_VXM_LAYOUT_H */
