// Cameras: each mode keeps what it is for in view.
#include "tako/render/Camera.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/sim/World.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace tako::render {
namespace {

// Normalised device coordinates of a world point; |x|, |y| ≤ 1 is on screen.
Vec3 ndc(const Camera& c, double aspect, const Vec3& p) {
  const Vec4 clip = projectionMatrix(c, aspect) * viewMatrix(c) * Vec4(p.x(), p.y(), p.z(), 1.0);
  EXPECT_GT(clip.w(), 0.0) << "behind the camera";
  return clip.head<3>() / clip.w();
}

sim::WorldSnapshot steadyFlight() {
  auto def = assets::loadWorldDef(std::filesystem::path(TAKO_SOURCE_DIR) / "content/scenarios/steady-flight.json");
  EXPECT_TRUE(def.ok()) << def.error().describe();
  auto world = sim::World::create(*def);
  EXPECT_TRUE(world.ok());
  sim::WorldSnapshot s;
  (*world)->snapshot(s);
  return s;
}

TEST(Camera, FlyerViewShowsTheFlyersFeetAndTheKite) {
  const auto s = steadyFlight();
  const double aspect = 16.0 / 9.0;
  const Camera c = makeCamera(CameraMode::Flyer, s, 0);
  for (const Vec3& p : {s.kites[0].positionWorldM, s.flyerPositionM, s.kites[0].sample.handPositionM}) {
    const Vec3 q = ndc(c, aspect, p);
    EXPECT_LT(std::abs(q.x()), 1.0) << p.transpose();
    EXPECT_LT(std::abs(q.y()), 1.0) << p.transpose();
  }
  // The kite is above the flyer on screen.
  EXPECT_GT(ndc(c, aspect, s.kites[0].positionWorldM).y(), ndc(c, aspect, s.flyerPositionM).y());
}

TEST(Camera, ChaseCentresTheKiteAndOrbitFramesEverything) {
  const auto s = steadyFlight();
  const Vec3 q = ndc(makeCamera(CameraMode::Chase, s, 0), 1.5, s.kites[0].positionWorldM);
  EXPECT_NEAR(q.x(), 0.0, 1e-9);
  EXPECT_NEAR(q.y(), 0.0, 1e-9);
  const Camera orbit = makeCamera(CameraMode::Orbit, s, 0);
  for (const Vec3& p : {s.kites[0].positionWorldM, s.flyerPositionM}) {
    const Vec3 r = ndc(orbit, 1.5, p);
    EXPECT_LT(std::abs(r.x()), 1.0);
    EXPECT_LT(std::abs(r.y()), 1.0);
  }
  EXPECT_EQ(parseCameraMode("orbit"), CameraMode::Orbit);
  EXPECT_FALSE(parseCameraMode("drone").has_value());
}

}  // namespace
}  // namespace tako::render
