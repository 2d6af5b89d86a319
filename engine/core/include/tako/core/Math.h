#pragma once
/// core/Math: the engine's vector, matrix and rotation types (Eigen, double precision).
/// Every physical quantity is SI (m, s, kg, N, rad). World frame: right-handed,
/// +Y up, ground near y = 0, default wind along +X (docs/DESIGN.md).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace tako {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = std::numbers::pi;

/// Degrees to radians (degrees appear only at the edges: files, tables, UI).
constexpr double degToRad(double deg) { return deg * (kPi / 180.0); }
/// Radians to degrees.
constexpr double radToDeg(double rad) { return rad * (180.0 / kPi); }

/// World up axis (+Y).
inline Vec3 worldUp() { return Vec3::UnitY(); }

/// True when every component is finite (no NaN, no infinity).
template <class Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

/// Linear interpolation a + t (b - a).
constexpr double lerp(double a, double b, double t) { return a + t * (b - a); }

/// Clamp x to [lo, hi].
constexpr double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace tako
