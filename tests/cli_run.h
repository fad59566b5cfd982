// The voxshell command run as a user would, its exit code and output captured.
#pragma once
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "formats/atomic_file.h"
#include "test_util.h"

namespace voxshell::test {

struct CliRun {
  int code;  // the exit status; -1 when a signal ended it
  std::string out, err;
};

inline CliRun voxshell(const TempDir& tmp, const std::string& args) {
  const std::string out = tmp.file("stdout.txt"), err = tmp.file("stderr.txt");
  const std::string cmd = std::string(VOXSHELL_CLI) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", ""};
  r.out = read_file_bytes(out).value();
  r.err = read_file_bytes(err).value();
  return r;
}

}  // namespace voxshell::test
