/* Plain C against the installed runtime header: the C API must be usable from C. */
#include <stdio.h>
#include <string.h>
#include <voxshell/contact.h>
#include <voxshell/contact_pool.h>
#include <voxshell/dynamics.h>
#include <voxshell/pointshell.h>
#include <voxshell/voxmap.h>

int main(void) {
  /* XXH64 of empty input, seed 0, from the xxHash specification. */
  if (vs_xxh64("", 0, 0) != 0xEF46DB3751D8E999ull) {
    fprintf(stderr, "xxh64 mismatch\n");
    return 1;
  }
  vs_voxmap map;
  const char junk[16] = "VOXSHVXM";
  if (vs_voxmap_open(junk, sizeof junk, 0, &map) != VS_ERR_TRUNCATED) {
    fprintf(stderr, "a 16-byte file must be reported truncated\n");
    return 1;
  }
  vs_pointshell shell;
  const char shell_junk[16] = "VOXSHVPS";
  if (vs_pointshell_open(shell_junk, sizeof shell_junk, 0, &shell) != VS_ERR_TRUNCATED) {
    fprintf(stderr, "a 16-byte point shell must be reported truncated\n");
    return 1;
  }
  vs_contact_result result;
  vs_pose pose = {{0, 0, 0}, {1, 0, 0, 0}};
  vs_contact_params params = {1.0, VS_DEPTH_NEAREST, 0, 0};
  if (vs_contact_pair(NULL, &shell, &pose, &params, &result) != VS_ERR_INVALID_ARGUMENT ||
      result.contacts != 0) {
    fprintf(stderr, "a null voxmap must be refused\n");
    return 1;
  }
  params.flags = VS_CONTACT_REVERSE;
  if (vs_voxmap_clearance_size(NULL) != 0 ||
      vs_voxmap_attach_clearance(NULL, &result, sizeof result) != VS_ERR_INVALID_ARGUMENT) {
    fprintf(stderr, "a null voxmap's clearance must be refused\n");
    return 1;
  }
  if (vs_voxmap_bricks_size_as(NULL, VS_ENCODING_I16) != 0 ||
      vs_voxmap_attach_bricks_as(NULL, VS_ENCODING_I16, &result, sizeof result) != VS_ERR_INVALID_ARGUMENT) {
    fprintf(stderr, "a null voxmap's int16 bricks must be refused\n");
    return 1;
  }
  vs_contact_pool* pool = NULL;
  if (vs_contact_pool_create(NULL, 2, &pool) != VS_ERR_INVALID_ARGUMENT || pool != NULL) {
    fprintf(stderr, "a pool without a shell must be refused\n");
    return 1;
  }
  vs_contact_pool_destroy(pool);
  vs_body body = {0.2, {{1e-4, 0, 0}, {0, 2e-4, 0}, {0, 0, 3e-4}}};
  vs_coupling coupling;
  if (vs_coupling_defaults(&body, 2000.0, &coupling) != VS_OK || coupling.k_t != 2000.0) {
    fprintf(stderr, "coupling defaults failed\n");
    return 1;
  }
  printf("runtime consumer: ok (%s)\n", vs_status_message(VS_ERR_TRUNCATED));
  return 0;
}
