#pragma once
// Reads the shipped environment files for the fluid tests (no assets module here:
// analytic terrain only; coast's heightmap is covered by tests/assets).

#include "tako/fluid/EnvironmentDef.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace tako::fluid::test {

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline EnvironmentDef shippedDef(const std::string& name) {
  const std::string path = std::string(TAKO_SOURCE_DIR) + "/content/environments/" + name + ".json";
  auto def = parseEnvironmentText(readText(path), path);
  EXPECT_TRUE(def.ok()) << (def.ok() ? "" : def.error().describe());
  return def.ok() ? *def : EnvironmentDef{};
}

}  // namespace tako::fluid::test
