// Interpolation between two snapshots: positions blend, orientation slerps, the rest is the newer.
#include "tako/render/Interpolate.h"

#include <gtest/gtest.h>

namespace tako::render {
namespace {

sim::WorldSnapshot snapshotAt(double t, const Vec3& kite, const Quat& q, int nodes) {
  sim::WorldSnapshot s;
  s.timeS = t;
  sim::KiteView k;
  k.positionWorldM = kite;
  k.orientationWorld = q;
  k.sample.tensionAtHandN = 10.0 * t;
  for (int i = 0; i < nodes; ++i) k.string.nodesWorldM.push_back(kite * (static_cast<double>(i) / (nodes - 1)));
  s.kites.push_back(k);
  return s;
}

TEST(Interpolate, HalfwayBlendsPositionsAndSlerpsOrientation) {
  const Quat q0 = Quat::Identity();
  const Quat q1(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()));
  const auto a = snapshotAt(1.0, Vec3(0, 10, 0), q0, 5), b = snapshotAt(1.002, Vec3(2, 12, 0), q1, 5);
  sim::WorldSnapshot out;
  interpolateSnapshots(a, b, 0.5, out);
  EXPECT_NEAR(out.timeS, 1.001, 1e-12);
  EXPECT_TRUE(out.kites[0].positionWorldM.isApprox(Vec3(1, 11, 0), 1e-12));
  EXPECT_NEAR(out.kites[0].orientationWorld.angularDistance(q0), kPi / 4, 1e-9);
  EXPECT_TRUE(out.kites[0].string.nodesWorldM.back().isApprox(Vec3(1, 11, 0), 1e-12));
  // Measurements are not blended: the newer step's.
  EXPECT_DOUBLE_EQ(out.kites[0].sample.tensionAtHandN, b.kites[0].sample.tensionAtHandN);
}

TEST(Interpolate, ShapesThatDisagreeTakeTheNewerAndAlphaIsClamped) {
  const auto a = snapshotAt(0.0, Vec3(0, 10, 0), Quat::Identity(), 5), b = snapshotAt(0.1, Vec3(4, 10, 0), Quat::Identity(), 7);
  sim::WorldSnapshot out;
  interpolateSnapshots(a, b, 0.5, out);
  EXPECT_EQ(out.kites[0].string.nodesWorldM.size(), 7u);
  EXPECT_TRUE(out.kites[0].string.nodesWorldM.back().isApprox(Vec3(4, 10, 0)));
  interpolateSnapshots(a, b, 3.0, out);
  EXPECT_TRUE(out.kites[0].positionWorldM.isApprox(Vec3(4, 10, 0)));
}

}  // namespace
}  // namespace tako::render
