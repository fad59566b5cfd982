// voxshell export VOXMAP --vdb OUT.vdb: the voxmap as an OpenVDB level set (negative inside; formats/vdb_file.h).
#include <cstdio>

#include "cli/common.h"
#include "formats/vdb_file.h"
#include "formats/voxmap_file.h"

namespace voxshell::cli {

void add_export(CLI::App& app, Runner& run) {
  struct A {
    std::string map, vdb;
  };
  auto a = std::make_shared<A>();
  CLI::App* c = app.add_subcommand("export", "Convert a voxmap to another format");
  c->add_option("voxmap", a->map, "A .vxm voxmap")->required();
  c->add_option("--vdb", a->vdb, "OpenVDB output (level set: negative inside, as OpenVDB expects)")->required();
  c->callback([a, &run] {
    run = [a] {
      auto m = read_voxmap(a->map);
      if (!m.ok()) return fail(m.status());
      if (Status s = write_vdb(m.value(), a->vdb); !s.ok()) return fail(s);
      std::printf("%s: OpenVDB level set 'voxmap', %ux%ux%u, negative inside\n", a->vdb.c_str(), m->dims[0],
                  m->dims[1], m->dims[2]);
      return 0;
    };
  });
}

}  // namespace voxshell::cli
