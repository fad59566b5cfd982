/* A complete driver-side program in C: open a voxmap (the static obstacle) and a point shell (the held
 * object), pose the shell against the obstacle, and compute the Voxmap-PointShell contact wrench, as one
 * haptic tick would. Copy it to start a driver.
 *
 *   voxshell voxelize examples/spot.obj -o spot.vxm --resolution 64
 *   voxshell pointshell examples/spot.obj -o spot.vps --points 5000
 *   contact_force_c spot.vxm spot.vps [tx ty tz qw qx qy qz]
 *
 * Without a pose the shell is moved by a third of its width along +x, so that the two copies overlap. Units
 * are the files' (metres and newtons when the meshes were in metres); the stiffness is 1000 per unit depth
 * per point. Build against the installed runtime: find_package(voxshell), link voxshell::runtime. */
#include <stdio.h>
#include <stdlib.h>
#include <voxshell/contact.h>

/* The whole file in one malloc'd buffer (the views read the bytes in place; keep them alive). */
static void* read_file(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  void* data = NULL;
  long n = -1;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
    data = malloc(n > 0 ? (size_t)n : 1);
    if (data && fread(data, 1, (size_t)n, f) != (size_t)n) {
      free(data);
      data = NULL;
    }
  }
  fclose(f);
  *size = (size_t)n;
  return data;
}

int main(int argc, char** argv) {
  if (argc != 3 && argc != 10) {
    fprintf(stderr, "usage: %s VOXMAP.vxm SHELL.vps [tx ty tz qw qx qy qz]\n", argv[0]);
    return 2;
  }
  size_t map_size = 0, shell_size = 0;
  void* map_bytes = read_file(argv[1], &map_size);
  void* shell_bytes = read_file(argv[2], &shell_size);
  if (!map_bytes || !shell_bytes) {
    fprintf(stderr, "cannot read %s\n", map_bytes ? argv[2] : argv[1]);
    return 1;
  }
  vs_voxmap map;
  vs_pointshell shell;
  vs_status s = vs_voxmap_open(map_bytes, map_size, VS_VERIFY_PAYLOAD, &map);
  if (s != VS_OK) {
    fprintf(stderr, "%s: %s\n", argv[1], vs_status_message(s));
    return 1;
  }
  s = vs_pointshell_open(shell_bytes, shell_size, VS_VERIFY_PAYLOAD, &shell);
  if (s != VS_OK) {
    fprintf(stderr, "%s: %s\n", argv[2], vs_status_message(s));
    return 1;
  }
  /* The shell's pose in the voxmap's frame: x_map = R(q) x_shell + p. */
  vs_pose pose = {{(shell.bbox_max[0] - shell.bbox_min[0]) / 3, 0, 0}, {1, 0, 0, 0}};
  if (argc == 10)
    for (int i = 0; i < 7; ++i) {
      const double v = atof(argv[3 + i]);
      if (i < 3)
        pose.p[i] = v;
      else
        pose.q[i - 3] = v;
    }
  const vs_contact_params params = {1000.0, VS_DEPTH_NEAREST, 0, 0, VS_KERNEL_AUTO};
  vs_contact_result r;
  s = vs_contact_pair(&map, &shell, &pose, &params, &r);
  if (s != VS_OK) {
    fprintf(stderr, "contact: %s\n", vs_status_message(s));
    return 1;
  }
  printf("force %.6g %.6g %.6g\ntorque %.6g %.6g %.6g\ncontacts %u of %u points, deepest %.6g\n", r.force[0],
         r.force[1], r.force[2], r.torque[0], r.torque[1], r.torque[2], r.contacts, shell.point_count,
         r.max_depth);
  free(map_bytes);
  free(shell_bytes);
  return 0;
}
