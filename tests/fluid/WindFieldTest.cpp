#include "tako/fluid/WindField.h"

#include "TestEnvironments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tako::fluid {
namespace {

using test::roundingOf;
using test::shippedDef;

constexpr double kDtS = 0.01;

WindField makeField(EnvironmentDef def, std::uint64_t seed = 7) {
  Heightfield terrain = buildAnalyticTerrain(def);
  return WindField(def, std::move(terrain), Rng(seed));
}

EnvironmentDef calm(EnvironmentDef def) {
  def.wind.gust.amplitudeFraction = 0.0;
  def.wind.turbulence.intensity = 0.0;
  return def;
}

// The projection's own report and an independent measurement of the divergence.
TEST(WindField, ProjectionReachesItsToleranceAndReportsIt) {
  for (const char* name : {"flat-field", "hill"}) {
    const auto def = shippedDef(name);
    WindField wind = makeField(def);
    int iterations = 0;
    for (int i = 0; i < 100; ++i) {
      wind.step(kDtS);
      iterations += wind.stats().iterations;
      const SolverStats& s = wind.stats();
      ASSERT_GT(s.residualBeforeRms, 0.0) << name << " step " << i;  // gusts always disturb the field
      EXPECT_LE(s.relativeResidual(), def.solver.tolerance) << name << " step " << i;
      // In a gusty wind the single-precision floor (SolverStats::residualFloorRms, an upper
      // estimate of the rounding divergence: 2⁻²³/√12 ≈ 3.4e-8 of the largest speeds over h,
      // ≈ 1e-7 s⁻¹ here) is below the target (a step leaves ≥ 2e-4 s⁻¹ to remove: the
      // inflow moves ~0.1 m/s a step), so the relative tolerance can be met.
      EXPECT_LT(s.residualFloorRms, def.solver.tolerance * s.residualBeforeRms) << name << " step " << i;
      // The CG residual is by construction the divergence left (A φ = −∇·u*); measured
      // afresh (in double) it agrees to the single-precision arithmetic's rounding
      // (test::roundingOf derives the bound from the field).
      EXPECT_NEAR(wind.divergenceRms(), s.residualAfterRms, roundingOf(wind)) << name;
    }
    // The warm start alone sometimes suffices, but not on every step.
    EXPECT_GT(iterations, 50) << name;
  }
}

TEST(WindField, TighterToleranceGivesSmallerResidual) {
  auto def = shippedDef("hill");
  def.solver.tolerance = 1e-6;
  WindField wind = makeField(def);
  for (int i = 0; i < 20; ++i) {
    wind.step(kDtS);
    // Down to 1e-6 of the divergence before, or to the single-precision field's own
    // rounding floor if that is larger (SolverStats::residualFloorRms): on the hill at
    // 16³ that floor is 5e-6 to 3e-5 of the divergence a step leaves (measured), so the
    // residual must reach at least 1e-4, ten times below the default tolerance.
    const SolverStats& s = wind.stats();
    EXPECT_LE(s.residualAfterRms, std::max(1e-6 * s.residualBeforeRms, s.residualFloorRms)) << i;
    EXPECT_LE(s.relativeResidual(), 1e-4) << i;
  }
}

TEST(WindField, UniformInflowOverFlatGroundStaysUniform) {
  const auto def = calm(shippedDef("flat-field"));
  WindField wind = makeField(def);
  const MacVelocity& v = wind.velocity();
  for (int i = 0; i < 300; ++i) wind.step(kDtS);
  // Every interior u face carries the log-law speed of its height; nothing vertical or
  // sideways. A horizontally uniform, parallel flow is an exact fixed point of advection
  // and projection, so only round-off may remain: advection works in single precision,
  // whose rounding is 2⁻²⁴ ≈ 6e-8 of the value, ≈ 5e-7 m/s at the top's 8 m/s; the
  // tolerance 1e-6 m/s is two such roundings (and 1e-7 of the speed).
  double worst = 0.0;
  for (int k = 1; k < v.nz - 1; ++k)
    for (int j = 0; j < v.ny; ++j)
      for (int i = 1; i < v.nx; ++i) {
        const Vec3 p = v.facePosition(0, i, j, k);
        const double expected = def.wind.speedMps * logLawFactor(p.y(), def.wind.referenceHeightM, def.wind.roughnessLengthM);
        worst = std::max(worst, std::abs(static_cast<double>(v.u[v.uIndex(i, j, k)]) - expected));
      }
  EXPECT_LT(worst, 1e-6);
  for (float x : v.v) EXPECT_LT(std::abs(x), 1e-6f);
  for (float x : v.w) EXPECT_LT(std::abs(x), 1e-6f);
  // With nothing to remove but rounding, the solve ends at the single-precision floor
  // (or below the tolerance): it neither chases the rounding nor reports more than it.
  const SolverStats& s = wind.stats();
  EXPECT_LE(s.residualAfterRms, std::max(def.solver.tolerance * s.residualBeforeRms, s.residualFloorRms));
  EXPECT_LT(s.iterations, 20);
}

// Flux balance over the whole boundary, in a gusty wind: the net outflow equals the
// sum of the cells' divergence × volume, so it is bounded (Cauchy–Schwarz) by
// √N · RMS divergence · cell volume, and small against the throughflow.
TEST(WindField, FluxInEqualsFluxOut) {
  const auto def = shippedDef("flat-field");
  WindField wind = makeField(def);
  for (int step = 0; step < 50; ++step) wind.step(kDtS);
  const MacVelocity& v = wind.velocity();
  const double ax = v.cellM.y() * v.cellM.z(), ay = v.cellM.x() * v.cellM.z(), az = v.cellM.x() * v.cellM.y();
  double in = 0.0, out = 0.0;
  const auto account = [&](double outwardFlux) { (outwardFlux > 0 ? out : in) += std::abs(outwardFlux); };
  for (int k = 0; k < v.nz; ++k)
    for (int j = 0; j < v.ny; ++j) {
      account(-static_cast<double>(v.u[v.uIndex(0, j, k)]) * ax);
      account(static_cast<double>(v.u[v.uIndex(v.nx, j, k)]) * ax);
    }
  for (int j = 0; j < v.ny; ++j)
    for (int i = 0; i < v.nx; ++i) {
      account(-static_cast<double>(v.w[v.wIndex(i, j, 0)]) * az);
      account(static_cast<double>(v.w[v.wIndex(i, j, v.nz)]) * az);
    }
  for (int k = 0; k < v.nz; ++k)
    for (int i = 0; i < v.nx; ++i) {
      account(-static_cast<double>(v.v[v.vIndex(i, 0, k)]) * ay);
      account(static_cast<double>(v.v[v.vIndex(i, v.ny, k)]) * ay);
    }
  const double cellVolume = v.cellM.x() * v.cellM.y() * v.cellM.z();
  const double cells = static_cast<double>(v.nx * v.ny * v.nz);
  // Σ|d_c| ≤ √N·‖d‖₂ = N·RMS(d).
  const double bound = cells * wind.divergenceRms() * cellVolume;
  EXPECT_GT(in, 1000.0);  // 62 m × 31 m of 6 m/s-ish wind: thousands of m³/s
  EXPECT_LE(std::abs(out - in), bound * (1.0 + 1e-9) + 1e-9);
  EXPECT_LT(std::abs(out - in) / in, 1e-5);
}

TEST(WindField, NoFlowIntoTerrain) {
  const auto def = shippedDef("hill");
  WindField wind = makeField(def);
  for (int i = 0; i < 100; ++i) wind.step(kDtS);
  const MacVelocity& v = wind.velocity();
  int solids = 0;
  for (int k = 0; k < v.nz; ++k)
    for (int j = 0; j < v.ny; ++j)
      for (int i = 0; i < v.nx; ++i) {
        if (!wind.isSolid(i, j, k)) continue;
        ++solids;
        // Every face of a terrain cell carries exactly zero flow.
        EXPECT_EQ(v.u[v.uIndex(i, j, k)], 0.0);
        EXPECT_EQ(v.u[v.uIndex(i + 1, j, k)], 0.0);
        EXPECT_EQ(v.v[v.vIndex(i, j, k)], 0.0);
        EXPECT_EQ(v.v[v.vIndex(i, j + 1, k)], 0.0);
        EXPECT_EQ(v.w[v.wIndex(i, j, k)], 0.0);
        EXPECT_EQ(v.w[v.wIndex(i, j, k + 1)], 0.0);
      }
  EXPECT_GT(solids, 5);  // the 9 m hill fills several cells
  // The ground and the lid carry no vertical flow.
  for (int k = 0; k < v.nz; ++k)
    for (int i = 0; i < v.nx; ++i) {
      EXPECT_EQ(v.v[v.vIndex(i, 0, k)], 0.0);
      EXPECT_EQ(v.v[v.vIndex(i, v.ny, k)], 0.0);
    }
}

TEST(WindField, FlowRisesOverTheHillAndSpeedsUpAtTheCrest) {
  const auto def = calm(shippedDef("hill"));
  WindField wind = makeField(def);
  for (int i = 0; i < 300; ++i) wind.step(kDtS);
  const auto& hill = def.terrain.shapes.at(0);
  const Heightfield& ground = wind.terrain();
  const double z = hill.zM;
  // Upwind slope: between 1.5 and 0.5 widths before the crest, 3 m above the ground.
  double rising = 0.0;
  int samples = 0;
  for (double x = hill.xM - 1.5 * hill.widthM; x <= hill.xM - 0.5 * hill.widthM; x += 1.0) {
    rising += wind.velocityAt(Vec3(x, ground.heightAt(x, z) + 3.0, z)).y();
    ++samples;
  }
  EXPECT_GT(rising / samples, 0.05 * def.wind.speedMps);  // a slope of ~0.5 turns a few % of the wind upward
  // Speed-up: at the same height above ground, faster over the crest than far upwind.
  const double h = 5.0;
  const double upwindX = wind.domain().originM.x() + 4.0;
  const double upwind = wind.velocityAt(Vec3(upwindX, ground.heightAt(upwindX, z) + h, z)).norm();
  const double crest = wind.velocityAt(Vec3(hill.xM, ground.heightAt(hill.xM, z) + h, z)).norm();
  EXPECT_GT(crest, upwind);
}

TEST(WindField, SamplingIsExactAtFacesAndContinuous) {
  WindField wind = makeField(shippedDef("hill"));
  for (int i = 0; i < 30; ++i) wind.step(kDtS);
  const MacVelocity& v = wind.velocity();
  for (int k = 0; k < v.nz; k += 3)
    for (int j = 0; j < v.ny; j += 3)
      for (int i = 0; i <= v.nx; i += 3) {
        const double stored = v.u[v.uIndex(i, j, k)];
        // Exact up to one rounding of a lerp at weight 1 on the lattice's last sample.
        EXPECT_NEAR(wind.velocityAt(v.facePosition(0, i, j, k)).x(), stored, 1e-12 * (1.0 + std::abs(stored)));
      }
  for (int k = 0; k < v.nz; k += 3)
    for (int j = 0; j <= v.ny; j += 3)
      for (int i = 0; i < v.nx; i += 3)
        EXPECT_NEAR(wind.velocityAt(v.facePosition(1, i, j, k)).y(), v.v[v.vIndex(i, j, k)], 1e-12);
  // Continuity (Lipschitz): along a line through the domain and beyond its edges, the
  // biggest jump between neighbouring samples shrinks in proportion to the spacing.
  const Vec3 a = wind.domain().originM - Vec3(5, -2, 5);
  const Vec3 b = wind.domain().originM + wind.domain().sizeM + Vec3(5, 5, 5);
  const auto maxJump = [&](int n) {
    double worst = 0.0;
    Vec3 prev = wind.velocityAt(a);
    for (int s = 1; s <= n; ++s) {
      const Vec3 cur = wind.velocityAt(a + (b - a) * (static_cast<double>(s) / n));
      worst = std::max(worst, (cur - prev).norm());
      prev = cur;
    }
    return worst;
  };
  const double coarse = maxJump(2000), fine = maxJump(20000);
  EXPECT_LT(fine, 0.15 * coarse);  // 10× finer spacing: ≈ 10× smaller jumps (0.15 leaves room for kinks)
  // Clamped outside: beyond the edge the edge value continues.
  const Vec3 edge = wind.domain().originM + Vec3(0.0, 10.0, 20.0);
  EXPECT_EQ(wind.velocityAt(edge - Vec3(30.0, 0.0, 0.0)), wind.velocityAt(edge));
  // The batch version gives the same numbers.
  std::vector<Vec3> pts{a, b, edge, 0.5 * (a + b)}, out(4);
  wind.sample(pts, out);
  for (std::size_t n = 0; n < pts.size(); ++n) EXPECT_EQ(out[n], wind.velocityAt(pts[n]));
}

TEST(WindField, SameSeedSameWindBitForBit) {
  const auto def = shippedDef("hill");  // terrain, gusts and turbulence: every source of state
  WindField a = makeField(def, 11), b = makeField(def, 11), c = makeField(def, 12);
  for (int i = 0; i < 50; ++i) {
    a.step(kDtS);
    b.step(kDtS);
    c.step(kDtS);
  }
  StateHash ha, hb, hc;
  a.hashInto(ha);
  b.hashInto(hb);
  c.hashInto(hc);
  EXPECT_EQ(ha.value(), hb.value());
  EXPECT_NE(ha.value(), hc.value());
  EXPECT_EQ(a.velocity().u, b.velocity().u);
}

TEST(WindField, WindChangesWhileRunning) {
  WindField wind = makeField(calm(shippedDef("flat-field")));
  EXPECT_TRUE(wind.isOutflow(Side::MaxX));
  EXPECT_FALSE(wind.isOutflow(Side::MaxZ));
  wind.setWind(4.0, 90.0);
  EXPECT_TRUE(wind.isOutflow(Side::MaxZ));
  EXPECT_FALSE(wind.isOutflow(Side::MaxX));
  for (int i = 0; i < 1000; ++i) wind.step(kDtS);
  // The new inflow sweeps the old wind out at the new speed: after 10 s, 40 m of the
  // 62 m box. At 10 m above the ground, 4 m/s toward +Z within 10 % of the speed
  // (what is left of the old wind's eddies).
  const Vec3 centre = wind.domain().originM + 0.5 * wind.domain().sizeM;
  const Vec3 v = wind.velocityAt(Vec3(centre.x(), 10.0, centre.z()));
  EXPECT_NEAR(v.z(), 4.0, 0.4);
  EXPECT_LT(std::abs(v.x()), 0.4);
  EXPECT_LE(wind.stats().relativeResidual(), 1e-3);
}

// Each step's CG starts from the projection onto the last steps' corrections; those
// belong to one operator, so a change of operator (the wind turned across 90°, the
// sides reclassified) must drop them, and the steps after it still converge.
TEST(WindField, ProjectionKeepsItsToleranceWhenTheOperatorChanges) {
  const auto def = shippedDef("flat-field");
  WindField wind = makeField(def);
  for (int i = 0; i < 200; ++i) {
    if (i == 100) wind.setWind(6.0, 90.0);
    wind.step(kDtS);
    const SolverStats& s = wind.stats();
    EXPECT_LE(s.relativeResidual(), def.solver.tolerance) << "step " << i;
    // The same agreement as in ProjectionReachesItsToleranceAndReportsIt.
    EXPECT_NEAR(wind.divergenceRms(), s.residualAfterRms, roundingOf(wind)) << "step " << i;
  }
  EXPECT_TRUE(wind.isOutflow(Side::MaxZ));
}

TEST(WindField, SnapshotIsACopy) {
  WindField wind = makeField(shippedDef("flat-field"));
  wind.step(kDtS);
  const Vec3 p(3.0, 8.0, -4.0);
  const auto snap = wind.snapshot();
  const Vec3 then = wind.velocityAt(p);
  EXPECT_EQ(snap->velocityAt(p), then);
  for (int i = 0; i < 20; ++i) wind.step(kDtS);
  EXPECT_EQ(snap->velocityAt(p), then);
  EXPECT_NE(wind.velocityAt(p), then);
  EXPECT_DOUBLE_EQ(snap->timeS, kDtS);
}

TEST(WindField, SmallestGridWorks) {
  auto def = shippedDef("hill");
  def.solver.cells = 4;
  WindField wind = makeField(def);
  for (int i = 0; i < 20; ++i) {
    wind.step(kDtS);
    EXPECT_LE(wind.stats().relativeResidual(), 1e-3);
  }
}

TEST(WindField, ViscosityDiffusesButKeepsTheProjection) {
  auto def = shippedDef("hill");
  def.solver.viscosityM2ps = 0.5;  // far above air, so diffusion is visible
  WindField wind = makeField(def);
  for (int i = 0; i < 20; ++i) {
    wind.step(kDtS);
    EXPECT_LE(wind.stats().relativeResidual(), 1e-3);
  }
}

}  // namespace
}  // namespace tako::fluid
