// Small string helpers shared by the command line, the benchmarks and the tests.
#pragma once
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace voxshell {

// v as printf's %g prints it (six significant digits): for messages that quote a value.
inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// "a,b,,c" -> {"a", "b", "c"}: the non-empty items of a comma-separated list.
inline std::vector<std::string> split_list(const std::string& s, char separator = ',') {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, separator))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace voxshell
