// voxshell export FILE ...: a voxmap as an OpenVDB level set (negative inside; formats/vdb_file.h), or a
// point shell as a PLY point cloud with normals or a Draco point cloud.
#include <cstdio>

#include "cli/common.h"
#include "formats/pointshell_file.h"
#include "formats/vdb_file.h"
#include "formats/voxmap_file.h"

namespace voxshell::cli {

void add_export(CLI::App& app, Runner& run) {
  struct A {
    std::string in, vdb, ply, drc;
  };
  auto a = std::make_shared<A>();
  CLI::App* c = app.add_subcommand("export", "Convert a voxmap or a point shell to another format");
  c->add_option("file", a->in, "A .vxm voxmap or a .vps point shell")->required();
  c->add_option("--vdb", a->vdb, "Voxmap to OpenVDB (level set: negative inside, as OpenVDB expects)");
  c->add_option("--ply", a->ply, "Point shell to PLY with per-vertex nx ny nz (inward normals)");
  c->add_option("--drc", a->drc, "Point shell to a Draco point cloud (positions and normals)");
  c->callback([a, &run] {
    run = [a] {
      for (const auto& [out, option] : {std::pair{a->vdb, "--vdb"}, {a->ply, "--ply"}, {a->drc, "--drc"}})
        if (!out.empty())
          if (int rc = check_output(out, {a->in}, option)) return rc;
      // By the file's magic; a file with neither (corrupt, truncated) is read as what the outputs ask for, so
      // that its reader names the problem.
      const bool shell = is_pointshell_file(a->in) ||
                         (!is_voxmap_file(a->in) && a->vdb.empty() && (!a->ply.empty() || !a->drc.empty()));
      if (shell) {
        if (!a->vdb.empty())
          return fail(a->in + ": --vdb exports voxmaps; a point shell goes to --ply or --drc", 2);
        if (a->ply.empty() && a->drc.empty()) return fail("export: give --ply OUT.ply or --drc OUT.drc", 2);
        auto s = read_pointshell(a->in);
        if (!s.ok()) return fail(s.status());
        if (!a->ply.empty()) {
          if (Status st = write_points_ply(s.value(), a->ply); !st.ok()) return fail(st);
          std::printf("%s: PLY, %zu points with inward normals\n", a->ply.c_str(), s->points.size());
        }
        if (!a->drc.empty()) {
          if (Status st = write_points_draco(s.value(), a->drc); !st.ok()) return fail(st);
          std::printf("%s: Draco point cloud, %zu points with normals\n", a->drc.c_str(), s->points.size());
        }
        return 0;
      }
      if (!a->ply.empty() || !a->drc.empty())
        return fail(a->in + ": --ply and --drc export point shells (.vps); a voxmap goes to --vdb", 2);
      if (a->vdb.empty()) return fail("export: give --vdb OUT.vdb", 2);
      auto m = read_voxmap(a->in);
      if (!m.ok()) return fail(m.status());
      if (Status s = write_vdb(m.value(), a->vdb); !s.ok()) return fail(s);
      std::printf("%s: OpenVDB level set 'voxmap', %ux%ux%u, negative inside\n", a->vdb.c_str(), m->dims[0],
                  m->dims[1], m->dims[2]);
      return 0;
    };
  });
}

}  // namespace voxshell::cli
