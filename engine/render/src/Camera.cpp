#include "tako/render/Camera.h"

#include <algorithm>
#include <cmath>

namespace tako::render {
namespace {

Vec3 horizontalWind(const Vec3& windDirection) {
  Vec3 wind = windDirection;
  wind.y() = 0.0;
  return wind.norm() > 1e-9 ? Vec3(wind.normalized()) : Vec3(Vec3::UnitX());
}

// The match view's direction: downwind, turned across by the yaw, pitched by the pitch.
Vec3 matchViewDirection(const Vec3& windDirection, const MatchFramingDef& def) {
  const Vec3 wind = horizontalWind(windDirection);
  const Vec3 across = wind.cross(Vec3::UnitY()).normalized();
  const double yaw = degToRad(def.yawOffWindDeg), pitch = degToRad(def.pitchDeg);
  const Vec3 flat = std::cos(yaw) * wind + std::sin(yaw) * across;
  return (std::cos(pitch) * flat + std::sin(pitch) * Vec3::UnitY()).normalized();
}

// The frame's axes for a view along f: s to the right, u up.
void frameAxes(const Vec3& f, Vec3& s, Vec3& u) {
  s = f.cross(Vec3::UnitY());
  if (s.norm() < 1e-9) s = f.cross(Vec3::UnitX());
  s.normalize();
  u = s.cross(f);
}

// Where in the frame the points may go (normalised device coordinates, −1 to 1).
struct Window {
  double halfX = 0.85, loY = -0.6, hiY = 0.85;
};

// The least distance back from `centre` along `f` at which every point projects inside
// the window: a point at lateral offsets (x, y) and depth z past the centre projects to
// x / (tan(fovX/2)·(d + z)), so each side of the window bounds d from below.
double framingDistance(const std::vector<Vec3>& points, const Vec3& centre, const Vec3& f, double aspect, double fovYRad,
                       const Window& w, double minDistanceM) {
  Vec3 s, u;
  frameAxes(f, s, u);
  const double tanY = std::tan(0.5 * fovYRad), tanX = tanY * aspect;
  double d = minDistanceM;
  for (const Vec3& p : points) {
    const Vec3 o = p - centre;
    const double z = o.dot(f), x = o.dot(s), y = o.dot(u);
    d = std::max({d, std::abs(x) / (w.halfX * tanX) - z, (y >= 0.0 ? y / (w.hiY * tanY) : -y / (-w.loY * tanY)) - z});
  }
  return d;
}

// The middle of the points' extent across the view (in the frame's s–u plane) and
// along it: a first guess, balanced under perspective by balancedFraming().
Vec3 framingCentre(const std::vector<Vec3>& points, const Vec3& f) {
  Vec3 s, u;
  frameAxes(f, s, u);
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : points) {
    const Vec3 q(p.dot(s), p.dot(u), p.dot(f));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec3 mid = 0.5 * (lo + hi);
  return mid.x() * s + mid.y() * u + mid.z() * f;
}

// Perspective makes near points look bigger: the points' projected extent is moved to
// the middle of the window by shifting the centre across the view (a few rounds, each
// followed by the distance that fits). The distance is always the exact fit for the
// centre it goes with, so every point is inside the window whatever the balance.
void balancedFraming(const std::vector<Vec3>& points, const Vec3& f, double aspect, double fovYRad, const Window& w, double minDistanceM,
                     Vec3& centre, double& distance) {
  Vec3 s, u;
  frameAxes(f, s, u);
  const double tanY = std::tan(0.5 * fovYRad), tanX = tanY * aspect;
  centre = framingCentre(points, f);
  distance = framingDistance(points, centre, f, aspect, fovYRad, w, minDistanceM);
  for (int round = 0; round < 4; ++round) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec3& p : points) {
      const Vec3 o = p - centre;
      const double depth = std::max(1e-6, distance + o.dot(f));
      x0 = std::min(x0, o.dot(s) / (tanX * depth));
      x1 = std::max(x1, o.dot(s) / (tanX * depth));
      y0 = std::min(y0, o.dot(u) / (tanY * depth));
      y1 = std::max(y1, o.dot(u) / (tanY * depth));
    }
    // Shift so the extent's middle lands on the window's middle (at the centre's depth).
    const double dx = 0.5 * (x0 + x1), dy = 0.5 * (y0 + y1) - 0.5 * (w.loY + w.hiY);
    centre += dx * tanX * distance * s + dy * tanY * distance * u;
    distance = framingDistance(points, centre, f, aspect, fovYRad, w, minDistanceM);
  }
}

Camera matchCameraAt(const Vec3& centre, double distanceM, const Vec3& f, double groundM, const MatchFramingDef& def) {
  Camera c;
  c.targetM = centre;
  c.eyeM = centre - distanceM * f;
  // Never under the ground: lifted, the eye still looks at the centre.
  c.eyeM.y() = std::max(c.eyeM.y(), groundM + def.minEyeHeightM);
  c.fovYRad = degToRad(def.fovYDeg);
  c.farM = std::max(3000.0, 4.0 * distanceM);
  return c;
}

double lowest(const std::vector<Vec3>& points) {
  double y = 1e300;
  for (const Vec3& p : points) y = std::min(y, p.y());
  return points.empty() ? 0.0 : y;
}

}  // namespace

const char* cameraModeName(CameraMode mode) {
  switch (mode) {
    case CameraMode::Flyer: return "flyer";
    case CameraMode::Chase: return "chase";
    case CameraMode::Orbit: return "orbit";
    case CameraMode::Match: return "match";
  }
  return "?";
}

std::optional<CameraMode> parseCameraMode(const std::string& name) {
  if (name == "flyer") return CameraMode::Flyer;
  if (name == "chase") return CameraMode::Chase;
  if (name == "orbit") return CameraMode::Orbit;
  if (name == "match") return CameraMode::Match;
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
    case CameraMode::Match:
      return frameMatch(matchFramingPoints(snapshot), snapshot.meanWindDirection, 16.0 / 9.0);
  }
  return c;
}

std::vector<Vec3> matchFramingPoints(const sim::WorldSnapshot& snapshot, const std::vector<bool>& includeOut, double kiteRadiusM) {
  std::vector<Vec3> points;
  const Vec3 wind = horizontalWind(snapshot.meanWindDirection);
  for (std::size_t i = 0; i < snapshot.kites.size(); ++i) {
    const sim::KiteView& k = snapshot.kites[i];
    // The flyer: feet on the ground under the hand, the head above it, a little room
    // up- and downwind (the figure stands just upwind of its hand).
    const Vec3 hand = k.sample.handPositionM;
    const Vec3 feet(hand.x(), std::min(hand.y(), snapshot.flyerPositionM.y()), hand.z());
    for (double along : {-0.8, 0.4}) {
      points.push_back(feet + along * wind);
      points.push_back(feet + along * wind + Vec3(0.0, 1.9, 0.0));
    }
    const bool keep = !k.cut || (i < includeOut.size() && includeOut[i]);
    if (!keep || !allFinite(k.positionWorldM)) continue;
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {-1.0, 1.0}) {
        Vec3 p = k.positionWorldM;
        p[axis] += sign * kiteRadiusM;
        points.push_back(p);
      }
  }
  return points;
}

Camera frameMatch(const std::vector<Vec3>& points, const Vec3& windDirection, double aspect, const MatchFramingDef& def) {
  const Vec3 f = matchViewDirection(windDirection, def);
  if (points.empty()) return matchCameraAt(Vec3(0.0, 10.0, 0.0), 40.0, f, 0.0, def);
  Vec3 centre;
  double d = 0.0;
  balancedFraming(points, f, aspect, degToRad(def.fovYDeg), Window{def.fill, -def.bottomFill, def.fill}, def.minDistanceM, centre, d);
  return matchCameraAt(centre, d, f, lowest(points), def);
}

MatchCamera::MatchCamera(const MatchFramingDef& def, double timeConstantS, double cutLingerS)
    : m_def(def), m_tauS(timeConstantS), m_lingerS(cutLingerS) {}

void MatchCamera::reset() {
  m_started = false;
  m_cutForS.clear();
}

Camera MatchCamera::update(const sim::WorldSnapshot& snapshot, double aspect, double dtS) {
  // A cut kite stays in the view for the linger time, so the player sees it sail off.
  m_cutForS.resize(snapshot.kites.size(), -1.0);
  std::vector<bool> includeOut(snapshot.kites.size(), false);
  for (std::size_t i = 0; i < snapshot.kites.size(); ++i) {
    if (!snapshot.kites[i].cut) {
      m_cutForS[i] = -1.0;
      continue;
    }
    m_cutForS[i] = m_cutForS[i] < 0.0 ? 0.0 : m_cutForS[i] + std::max(0.0, dtS);
    includeOut[i] = m_cutForS[i] < m_lingerS;
  }
  const std::vector<Vec3> points = matchFramingPoints(snapshot, includeOut, m_def.kiteRadiusM);
  const Vec3 f = matchViewDirection(snapshot.meanWindDirection, m_def);
  if (points.empty()) return matchCameraAt(Vec3(0.0, 10.0, 0.0), 40.0, f, 0.0, m_def);
  const double fovY = degToRad(m_def.fovYDeg);
  Vec3 centre;
  double wanted = 0.0;
  balancedFraming(points, f, aspect, fovY, Window{m_def.fill, -m_def.bottomFill, m_def.fill}, m_def.minDistanceM, centre, wanted);
  if (!m_started || !std::isfinite(m_distanceM)) {
    m_centreM = centre;
    m_distanceM = wanted;
    m_started = true;
  } else {
    // First-order lag toward the framing (frame-rate independent).
    const double k = 1.0 - std::exp(-std::max(0.0, dtS) / std::max(m_tauS, 1e-6));
    m_centreM += k * (centre - m_centreM);
    m_distanceM += k * (wanted - m_distanceM);
  }
  // Whatever the lag, far enough back that every point is inside the frame (with a
  // little less margin than the framing wants, so this only bites when things move fast).
  const Window hard{std::min(0.97, m_def.fill + 0.1), -std::min(0.97, m_def.bottomFill + 0.1), std::min(0.97, m_def.fill + 0.1)};
  m_distanceM = std::max(m_distanceM, framingDistance(points, m_centreM, f, aspect, fovY, hard, m_def.minDistanceM));
  return matchCameraAt(m_centreM, m_distanceM, f, lowest(points), m_def);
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
