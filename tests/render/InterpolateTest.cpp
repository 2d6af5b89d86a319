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

// A kenka-dako cut: the view between two steps keeps what the newer says of the cut (the
// renderer draws the kite's piece of line and the HUD shows CUT from it), and the cut-off
// piece blends like the string once both steps have it.
TEST(Interpolate, TheCutTheWearTheContactsAndTheCutOffPieceComeThrough) {
  auto a = snapshotAt(1.0, Vec3(0, 10, 0), Quat::Identity(), 5);
  auto b = snapshotAt(1.002, Vec3(2, 10, 0), Quat::Identity(), 5);
  for (auto* s : {&a, &b}) {
    sim::KiteView& k = s->kites[0];
    k.cut = true;
    k.lineWearFraction = 1.0;
    k.stringWearFraction = {0.1, 1.0, 0.2, 0.0};
    k.cutPointWorldM = Vec3(1, 5, 0);
    k.freeString.widthM = 0.002;
  }
  a.kites[0].freeString.nodesWorldM = {Vec3(1, 5, 0), Vec3(0, 10, 0)};
  b.kites[0].freeString.nodesWorldM = {Vec3(3, 5, 0), Vec3(2, 10, 0)};
  sim::ContactView c;
  c.kiteA = 0;
  c.kiteB = 1;
  c.normalForceN = 3.0;
  b.contacts.push_back(c);
  sim::WorldSnapshot out;
  interpolateSnapshots(a, b, 0.5, out);
  const sim::KiteView& k = out.kites[0];
  EXPECT_TRUE(k.cut);
  EXPECT_EQ(k.lineWearFraction, 1.0);
  EXPECT_EQ(k.stringWearFraction, b.kites[0].stringWearFraction);
  EXPECT_TRUE(k.cutPointWorldM.isApprox(Vec3(1, 5, 0)));
  EXPECT_EQ(k.freeString.widthM, 0.002);
  ASSERT_EQ(k.freeString.nodesWorldM.size(), 2u);
  EXPECT_TRUE(k.freeString.nodesWorldM[0].isApprox(Vec3(2, 5, 0), 1e-12));
  ASSERT_EQ(out.contacts.size(), 1u);
  EXPECT_EQ(out.contacts[0].normalForceN, 3.0);
  // The step of the cut: the older step has no piece yet, the newer's is drawn as it is.
  a.kites[0].freeString.nodesWorldM.clear();
  interpolateSnapshots(a, b, 0.5, out);
  EXPECT_EQ(out.kites[0].freeString.nodesWorldM, b.kites[0].freeString.nodesWorldM);
}

}  // namespace
}  // namespace tako::render
