#pragma once
// Reads the shipped environment files for the fluid tests (no assets module here:
// analytic terrain only; coast's heightmap is covered by tests/assets).

#include "tako/fluid/EnvironmentDef.h"
#include "tako/fluid/MacVelocity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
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

// How far the projection's own residual (the divergence of the single-precision field,
// measured in single-precision arithmetic) may lie from a measurement in double: each
// cell's −((du·(1/hx) + dv·(1/hy)) + dw·(1/hz)) rounds the differences, the float
// reciprocals, the products and the two sums, each to 2⁻²⁴ of its size, so its error is
// at most 5·2⁻²⁴·Σ|term| (the face differences of close values are exact, and this
// bounds them anyway); the RMS of the errors bounds the difference of the RMS values.
// solid(i, j, k): whether a cell is terrain (not a pressure unknown).
template <typename Solid>
double divergenceRoundingRms(const MacVelocity& v, Solid solid) {
  double sum = 0.0;
  int cells = 0;
  const auto f = [](float x) { return static_cast<double>(x); };
  for (int k = 0; k < v.nz; ++k)
    for (int j = 0; j < v.ny; ++j)
      for (int i = 0; i < v.nx; ++i) {
        if (solid(i, j, k)) continue;
        const double terms = std::abs(f(v.u[v.uIndex(i + 1, j, k)]) - f(v.u[v.uIndex(i, j, k)])) / v.cellM.x() +
                             std::abs(f(v.v[v.vIndex(i, j + 1, k)]) - f(v.v[v.vIndex(i, j, k)])) / v.cellM.y() +
                             std::abs(f(v.w[v.wIndex(i, j, k + 1)]) - f(v.w[v.wIndex(i, j, k)])) / v.cellM.z();
        sum += terms * terms;
        ++cells;
      }
  return 5.0 * 0x1p-24 * std::sqrt(sum / std::max(cells, 1));
}

// The same for a wind field's last projection (its own solid cells).
template <typename Field>
double roundingOf(const Field& wind) {
  return divergenceRoundingRms(wind.velocity(), [&wind](int i, int j, int k) { return wind.isSolid(i, j, k); }) + 1e-15;
}

}  // namespace tako::fluid::test
