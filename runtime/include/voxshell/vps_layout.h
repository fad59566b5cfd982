/* Byte offsets of the .vps (point shell) header, shared by the runtime reader and the offline writer.
 * The normative description is formats/VPS_SPEC.md; this header is its machine-readable half. */
#ifndef VOXSHELL_VPS_LAYOUT_H
#define VOXSHELL_VPS_LAYOUT_H

#define VS_VPS_MAGIC "VOXSHVPS"
#define VS_VPS_VERSION 1u
#define VS_VPS_FIXED_HEADER 512u /* fixed fields; build parameters follow */
#define VS_VPS_ALIGN 64u         /* header size and section offsets are multiples of this */
#define VS_VPS_NODE_SIZE 48u     /* bytes per hierarchy node */
#define VS_VPS_MAX_POINTS 0x40000000u

#define VS_VPS_OFF_MAGIC 0u               /* char[8] */
#define VS_VPS_OFF_VERSION 8u             /* u32 */
#define VS_VPS_OFF_HEADER_SIZE 12u        /* u32 */
#define VS_VPS_OFF_POINT_COUNT 16u        /* u32, 1 .. VS_VPS_MAX_POINTS */
#define VS_VPS_OFF_NODE_COUNT 20u         /* u32, 1 .. point count */
#define VS_VPS_OFF_METHOD 24u             /* u32: vs_sampling */
#define VS_VPS_OFF_FLAGS 28u              /* u32: VS_VPS_FLAG_* */
#define VS_VPS_OFF_SPACING 32u            /* f64, mesh units */
#define VS_VPS_OFF_COVERAGE 40u           /* f64: measured largest gap, mesh units (<= spacing) */
#define VS_VPS_OFF_SURFACE_ERROR 48u      /* f64: measured largest distance from a stored point to the mesh */
#define VS_VPS_OFF_BBOX_MIN 56u           /* f64[3] */
#define VS_VPS_OFF_BBOX_MAX 80u           /* f64[3] */
#define VS_VPS_OFF_MASS 104u              /* f64 */
#define VS_VPS_OFF_VOLUME 112u            /* f64 */
#define VS_VPS_OFF_DENSITY 120u           /* f64 */
#define VS_VPS_OFF_CENTER_OF_MASS 128u    /* f64[3] */
#define VS_VPS_OFF_INERTIA 152u           /* f64[9], row-major, about the center of mass */
#define VS_VPS_OFF_PRINCIPAL_MOMENTS 224u /* f64[3], ascending */
#define VS_VPS_OFF_PRINCIPAL_AXES 248u    /* f64[9], row r = unit axis of moment r, right-handed */
#define VS_VPS_OFF_SOURCE_HASH 320u       /* u64 */
#define VS_VPS_OFF_POINTS_OFFSET 328u     /* u64: f32[3] per point */
#define VS_VPS_OFF_NORMALS_OFFSET 336u    /* u64: f32[3] per point */
#define VS_VPS_OFF_NODES_OFFSET 344u      /* u64: VS_VPS_NODE_SIZE bytes per node */
#define VS_VPS_OFF_PARAMS_SIZE 352u       /* u32, JSON bytes at VS_VPS_FIXED_HEADER */
#define VS_VPS_OFF_PAYLOAD_HASH 360u      /* u64, XXH64 of bytes [points offset, end of nodes) */
#define VS_VPS_OFF_HEADER_HASH 368u       /* u64, as for .vxm: vs_vps_header_hash() */

#define VS_VPS_FLAG_CLOSED_MESH 1u /* mass properties from the closed mesh; else from its voxelization */

#include <stdint.h>

#include "voxshell/export.h"
#ifdef __cplusplus
extern "C" {
#endif
/* XXH64 of header bytes [0, VS_VPS_OFF_HEADER_HASH), seeded with XXH64 of [VS_VPS_OFF_HEADER_HASH + 8,
 * header_size): the value stored at VS_VPS_OFF_HEADER_HASH. */
VS_API uint64_t vs_vps_header_hash(const unsigned char* header, uint32_t header_size);
#ifdef __cplusplus
}
#endif

#endif /* VOXSHELL_VPS_LAYOUT_H */
