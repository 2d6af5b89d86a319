#pragma once

#include <unistd.h>
// Shared helpers for the aero tests: the shipped tables and kites, loaded once.

#include "tako/aero/Coefficients.h"
#include "tako/aero/KiteAero.h"
#include "tako/aero/KiteDef.h"

#include "tako/core/Paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace tako::aero::test {

inline const CoefficientTables& tables() {
  static const CoefficientTables t = [] {
    auto r = loadCoefficientTables();
    if (!r.ok()) {
      ADD_FAILURE() << r.error().describe();
      return CoefficientTables{};
    }
    return *r;
  }();
  return t;
}

inline KiteDef kiteDef(const std::string& name) {
  auto r = loadKiteFile(paths::contentPath("kites/" + name + ".json"));
  if (!r.ok()) {
    ADD_FAILURE() << r.error().describe();
    return {};
  }
  return *r;
}

inline KiteAero kite(const std::string& name, std::optional<CoefficientModel> model = std::nullopt) {
  auto r = KiteAero::create(kiteDef(name), tables(), model);
  EXPECT_TRUE(r.ok());
  return std::move(r).value();
}

// Writes `text` to a fresh file in the test temp folder and returns its path.
inline std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  // One folder per process: CTest runs each test as its own process, in parallel.
  const auto dir = std::filesystem::temp_directory_path() / ("tako_aero_tests-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace tako::aero::test
