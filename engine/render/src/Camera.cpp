#include "tako/render/Camera.h"

#include <cmath>

namespace tako::render {

const char* cameraModeName(CameraMode mode) {
  switch (mode) {
    case CameraMode::Flyer: return "flyer";
    case CameraMode::Chase: return "chase";
    case CameraMode::Orbit: return "orbit";
  }
  return "?";
}

std::optional<CameraMode> parseCameraMode(const std::string& name) {
  if (name == "flyer") return CameraMode::Flyer;
  if (name == "chase") return CameraMode::Chase;
  if (name == "orbit") return CameraMode::Orbit;
  return std::nullopt;
}

Camera makeCamera(CameraMode mode, const sim::WorldSnapshot& snapshot, std::size_t focusKite, const OrbitState& orbit) {
  const Vec3 flyer = snapshot.flyerPositionM;
  Vec3 wind = snapshot.meanWindDirection;
  wind.y() = 0.0;
  wind = wind.norm() > 1e-9 ? Vec3(wind.normalized()) : Vec3(Vec3::UnitX());
  const bool hasKite = focusKite < snapshot.kites.size();
  const Vec3 hand = hasKite ? snapshot.kites[focusKite].sample.handPositionM : Vec3(flyer + Vec3(0.4, 1.3, 0.0));
  const Vec3 kite = hasKite ? snapshot.kites[focusKite].positionWorldM : Vec3(flyer + 20.0 * wind + Vec3(0.0, 15.0, 0.0));
  const Vec3 side = wind.cross(Vec3::UnitY()).normalized();
  Camera c;
  switch (mode) {
    case CameraMode::Flyer: {
      // Over the flyer's shoulder: 12 m upwind, a little to the side, at eye height. The
      // view pitches to the middle of the kite's and the flyer's feet's elevation angles,
      // and widens (up to 85°) when both would not fit, so figure, string and kite all show.
      c.eyeM = flyer - 12.0 * wind + 1.5 * side + Vec3(0.0, 1.8, 0.0);
      Vec3 ahead = kite - c.eyeM;
      ahead.y() = 0.0;
      ahead = ahead.norm() > 1e-6 ? Vec3(ahead.normalized()) : wind;
      auto elevation = [&](const Vec3& p) {
        const Vec3 d = p - c.eyeM;
        return std::atan2(d.y(), std::max(1e-6, d.dot(ahead)));
      };
      const double up = elevation(kite) + degToRad(6.0), down = elevation(flyer) - degToRad(4.0);
      const double pitch = 0.5 * (up + down);
      c.fovYRad = std::clamp(up - down, degToRad(60.0), degToRad(85.0));
      c.targetM = c.eyeM + Vec3(ahead * std::cos(pitch) + Vec3::UnitY() * std::sin(pitch));
      break;
    }
    case CameraMode::Chase: {
      // 7 m from the kite, on the flyer's side of it and slightly above.
      Vec3 back = hand - kite;
      back = back.norm() > 1e-6 ? Vec3(back.normalized()) : Vec3(-wind);
      c.eyeM = kite + 7.0 * back + Vec3(0.0, 1.0, 0.0) + 1.5 * side;
      c.targetM = kite;
      c.fovYRad = 55.0 * kPi / 180.0;
      break;
    }
    case CameraMode::Orbit: {
      // Around the middle of the flyer and the kites; distance 0 frames them all.
      Vec3 kites = kite;
      double extent = (kite - flyer).norm();
      if (!snapshot.kites.empty()) {
        kites.setZero();
        for (const auto& k : snapshot.kites) kites += k.positionWorldM;
        kites /= static_cast<double>(snapshot.kites.size());
        for (const auto& k : snapshot.kites) extent = std::max(extent, (k.positionWorldM - flyer).norm());
      }
      c.targetM = 0.5 * (flyer + kites);
      const double distance = orbit.distanceM > 0.0 ? orbit.distanceM : 1.3 * std::max(extent, 10.0);
      const double cp = std::cos(orbit.pitchRad);
      c.eyeM = c.targetM + distance * Vec3(std::cos(orbit.yawRad) * cp, std::sin(orbit.pitchRad), std::sin(orbit.yawRad) * cp);
      c.fovYRad = 60.0 * kPi / 180.0;
      break;
    }
  }
  return c;
}

Mat4 viewMatrix(const Camera& camera) {
  const Vec3 f = (camera.targetM - camera.eyeM).normalized();
  Vec3 s = f.cross(camera.up);
  // Looking straight up or down: any side vector will do.
  if (s.norm() < 1e-9) s = f.cross(Vec3::UnitX());
  s.normalize();
  const Vec3 u = s.cross(f);
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(camera.eyeM);
  m(1, 3) = -u.dot(camera.eyeM);
  m(2, 3) = f.dot(camera.eyeM);
  return m;
}

Mat4 projectionMatrix(const Camera& camera, double aspect) {
  const double t = 1.0 / std::tan(0.5 * camera.fovYRad);
  const double n = camera.nearM, f = camera.farM;
  Mat4 m = Mat4::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2.0 * f * n / (n - f);
  m(3, 2) = -1.0;
  return m;
}

}  // namespace tako::render
