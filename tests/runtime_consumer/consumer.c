/* Plain C against the installed runtime header: the C API must be usable from C. */
#include <stdio.h>
#include <string.h>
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
  printf("runtime consumer: ok (%s)\n", vs_status_message(VS_ERR_TRUNCATED));
  return 0;
}
