#pragma once
// tako-bench-fluid's benchmarks load their environment the same way: the content file,
// its grid set to `cells`. A file that does not load stops the benchmark with its error.

#include "tako/fluid/EnvironmentDef.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace tako::bench {

inline fluid::EnvironmentDef loadBenchEnvironment(const std::string& name, int cells) {
  const std::string path = std::string(TAKO_SOURCE_DIR) + "/content/environments/" + name + ".json";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  auto def = fluid::parseEnvironmentText(text.str(), path);
  if (!def.ok()) {
    std::fprintf(stderr, "%s\n", def.error().describe().c_str());
    std::abort();
  }
  def->solver.cells = cells;
  return *def;
}

}  // namespace tako::bench
