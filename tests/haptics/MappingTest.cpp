#include "tako/haptics/Mapping.h"

#include <gtest/gtest.h>

namespace tako::haptics {
namespace {

// Mapping is a product and a sum of exact small numbers; 1e-12 m covers rounding.
constexpr double kTolM = 1e-12;

MappingDef identity(double scale, const Vec3& origin) {
  MappingDef def;
  def.scale = scale;
  def.originWorldM = origin;
  def.axes = {0, 1, 2};
  def.signs = {1, 1, 1};
  return def;
}

TEST(Mapping, ScaleAndOrigin) {
  WorkspaceMapping m(identity(10.0, Vec3(2.0, 1.0, -1.0)));
  EXPECT_TRUE(m.update(Vec3::Zero(), false).isApprox(Vec3(2.0, 1.0, -1.0), kTolM));
  const Vec3 hand = m.update(Vec3(0.01, -0.02, 0.03), false);
  EXPECT_NEAR(hand.x(), 2.1, kTolM);
  EXPECT_NEAR(hand.y(), 0.8, kTolM);
  EXPECT_NEAR(hand.z(), -0.7, kTolM);
}

TEST(Mapping, DefaultAxesFaceDownwind) {
  // Default: device z toward the user becomes world −X (upwind), device x (right) world +Z.
  MappingDef def;
  def.scale = 1.0;
  def.originWorldM = Vec3::Zero();
  WorkspaceMapping m(def);
  EXPECT_TRUE(m.update(Vec3(0, 0, 0.05), false).isApprox(Vec3(-0.05, 0, 0), kTolM));
  EXPECT_TRUE(m.update(Vec3(0.05, 0, 0), false).isApprox(Vec3(0, 0, 0.05), kTolM));
  EXPECT_TRUE(m.update(Vec3(0, 0.05, 0), false).isApprox(Vec3(0, 0.05, 0), kTolM));
  // Forces go back through the transpose: a pull toward the kite (+X) is −z on the device.
  EXPECT_TRUE(m.worldToDevice(Vec3(1, 0, 0)).isApprox(Vec3(0, 0, -1), kTolM));
  EXPECT_TRUE(m.deviceToWorld(m.worldToDevice(Vec3(0.3, -0.2, 0.7))).isApprox(Vec3(0.3, -0.2, 0.7), kTolM));
}

TEST(Mapping, ClutchHoldsTheHandAndReleasesWithoutAJump) {
  WorkspaceMapping m(identity(10.0, Vec3::Zero()));
  EXPECT_NEAR(m.update(Vec3(0.05, 0, 0), false).x(), 0.5, kTolM);
  // Clutch held: the device goes back to its centre, the hand stays at 0.5 m.
  EXPECT_NEAR(m.update(Vec3(0.03, 0, 0), true).x(), 0.5, kTolM);
  EXPECT_NEAR(m.update(Vec3(0.0, 0, 0), true).x(), 0.5, kTolM);
  EXPECT_TRUE(m.clutched());
  // Released at the centre: no jump, and motion continues from 0.5 m.
  EXPECT_NEAR(m.update(Vec3(0.0, 0, 0), false).x(), 0.5, kTolM);
  EXPECT_NEAR(m.update(Vec3(0.02, 0, 0), false).x(), 0.7, kTolM);
  EXPECT_TRUE(m.clutchOffsetWorldM().isApprox(Vec3(0.5, 0, 0), kTolM));
  // Re-centre drops the offset.
  m.recentre();
  EXPECT_NEAR(m.update(Vec3(0.02, 0, 0), false).x(), 0.2, kTolM);
}

TEST(Mapping, RejectsBadDefinitions) {
  MappingDef def;
  def.scale = 0.0;
  EXPECT_FALSE(validate(def).ok());
  def = MappingDef{};
  def.axes = {0, 0, 2};
  EXPECT_FALSE(validate(def).ok());
  def = MappingDef{};
  def.signs = {1, 2, 1};
  EXPECT_FALSE(validate(def).ok());
  def = MappingDef{};
  def.originWorldM.x() = std::nan("");
  EXPECT_FALSE(validate(def).ok());
  EXPECT_TRUE(validate(MappingDef{}).ok());
}

}  // namespace
}  // namespace tako::haptics
