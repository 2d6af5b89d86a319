// The step's passes outside the CG iterations (fluid5a, fluid7, fluid9): the projection's
// last pass fills the ghost slots and the largest speeds the next advection reads
// (checked exactly after every step here), and the fused row passes run in whole blocks
// of four or eight cells or, on other rows, four-lane vectors with scalar tails. These
// tests drive the paths that arrangement adds: a field moved between steps (what the
// pass left must move with it), grid sizes whose rows are whole blocks and sizes whose
// rows are not (the tails), and a step too long for the Courant ≤ 1 path (advection then
// takes the general lookup, and makes the ghosts itself).

#include "tako/core/StateHash.h"
#include "tako/fluid/WindField.h"

#include "TestEnvironments.h"

#include <gtest/gtest.h>

#include <initializer_list>
#include <utility>

namespace tako::fluid {
namespace {

using test::roundingOf;
using test::shippedDef;

constexpr double kDtS = 0.01;

WindField makeField(const EnvironmentDef& def, std::uint64_t seed = 7) {
  return WindField(def, buildAnalyticTerrain(def), Rng(seed));
}

// The projection's report against a fresh measurement, as in
// WindFieldTest.ProjectionReachesItsToleranceAndReportsIt (to the rounding of the
// single-precision measurement, test::roundingOf; formerly 1e-9 relative: round-off of
// the double divergence, far above 1e-16 per operation).
void expectProjected(const WindField& wind, double tolerance, const char* what, int step) {
  // What the projection left for the next advection is exact: each ghost slot the
  // nearest face's value, and the Courant test's maxima the faces' largest speeds.
  EXPECT_EQ(wind.advectionGhostMismatchMps(), 0.0) << what << " step " << step;
  const SolverStats& s = wind.stats();
  EXPECT_LE(s.relativeResidual(), tolerance) << what << " step " << step;
  EXPECT_NEAR(wind.divergenceRms(), s.residualAfterRms, roundingOf(wind)) << what << " step " << step;
}

TEST(StepPasses, MovedFieldStepsExactlyLikeTheOriginal) {
  const auto def = shippedDef("hill");
  WindField a = makeField(def), b = makeField(def);
  for (int i = 0; i < 30; ++i) {
    a.step(kDtS);
    b.step(kDtS);
  }
  // The ghosts the last projection filled for the next advection belong to b's storage.
  WindField c = std::move(b);
  WindField d = makeField(shippedDef("flat-field"));
  d = std::move(c);
  for (int i = 0; i < 30; ++i) {
    a.step(kDtS);
    d.step(kDtS);
  }
  EXPECT_EQ(d.advectionGhostMismatchMps(), 0.0);
  EXPECT_EQ(a.velocity().u, d.velocity().u);
  EXPECT_EQ(a.velocity().v, d.velocity().v);
  EXPECT_EQ(a.velocity().w, d.velocity().w);
  StateHash ha, hd;
  a.hashInto(ha);
  d.hashInto(hd);
  EXPECT_EQ(ha.value(), hd.value());
}

// 30 steps on flat-field and on the hill at each grid size, each step checked by expectProjected.
void expectGridsProject(std::initializer_list<int> sizes) {
  for (const char* name : {"flat-field", "hill"})
    for (int cells : sizes) {
      auto def = shippedDef(name);
      def.solver.cells = cells;
      WindField wind = makeField(def);
      for (int i = 0; i < 30; ++i) {
        wind.step(kDtS);
        expectProjected(wind, def.solver.tolerance, name, i);
      }
    }
}

// Rows of 5, 6, 7, 13 and 23 cells (u rows one more): every four-lane row pass has a
// scalar tail, and the norms' aligned groups straddle the rows' ends.
TEST(StepPasses, GridsWhoseRowsAreNotWholeVectorsProjectAndReport) { expectGridsProject({5, 6, 7, 13, 23}); }

// Rows that are whole blocks of four or eight cells take the row passes' block loops
// (fluid9): 4, 12 and 20 cells the four-lane divergence, 8, 24 and 32 the eight-lane one,
// 16 the loops specialised to the 16³ grid. Each must leave what the projection reports
// (the norm summed behind the rows) and the exact ghosts and maxima.
TEST(StepPasses, GridsWhoseRowsAreWholeBlocksProjectAndReport) { expectGridsProject({4, 8, 12, 16, 20, 24, 32}); }

// 6 m/s over 3.9 m cells for 1 s is a Courant number of 1.5: advection takes the general
// lookup (floor and clamp, its own ghost fill), then the short steps take the fast one
// again, from the ghosts the projection filled.
TEST(StepPasses, LongStepTakesTheGeneralAdvectionThenTheFastOneAgain) {
  const auto def = shippedDef("flat-field");
  WindField wind = makeField(def);
  for (int i = 0; i < 10; ++i) {
    wind.step(i == 4 ? 1.0 : kDtS);
    expectProjected(wind, def.solver.tolerance, "flat-field", i);
  }
  // The same steps again from the same seed give the same wind (nothing stale survives).
  WindField again = makeField(def);
  for (int i = 0; i < 10; ++i) again.step(i == 4 ? 1.0 : kDtS);
  EXPECT_EQ(wind.velocity().u, again.velocity().u);
  EXPECT_EQ(wind.velocity().w, again.velocity().w);
}

// After the wind turns across 90° the operator, its masks and the inflow faces change;
// the fused passes must use the new ones from the first step on.
TEST(StepPasses, TurnedWindProjectsWithTheNewOperatorAtOnce) {
  const auto def = shippedDef("hill");
  WindField wind = makeField(def);
  for (int i = 0; i < 40; ++i) {
    if (i == 20) wind.setWind(7.0, 200.0);
    wind.step(kDtS);
    expectProjected(wind, def.solver.tolerance, "hill", i);
  }
  EXPECT_TRUE(wind.isOutflow(Side::MinX));
  EXPECT_FALSE(wind.isOutflow(Side::MaxX));
}

}  // namespace
}  // namespace tako::fluid
