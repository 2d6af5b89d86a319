#pragma once
/// render/Camera: the three ways of looking at a flight — from behind the flyer up at
/// the kite, chasing the kite, and a free orbit — and the view and projection
/// matrices they give (OpenGL clip conventions).

#include "tako/core/Math.h"
#include "tako/sim/Snapshot.h"

#include <optional>
#include <string>

namespace tako::render {

enum class CameraMode { Flyer, Chase, Orbit };
const char* cameraModeName(CameraMode mode);
/// "flyer", "chase" or "orbit".
std::optional<CameraMode> parseCameraMode(const std::string& name);

/// A pinhole camera (world frame, m).
struct Camera {
  Vec3 eyeM = Vec3(-10.0, 2.0, 0.0);
  Vec3 targetM = Vec3::Zero();
  Vec3 up = Vec3::UnitY();
  double fovYRad = 1.0;   ///< vertical field of view (rad)
  double nearM = 0.1;
  double farM = 3000.0;
};

/// The free orbit's state, changed by the mouse: angles about the target (rad), distance (m).
struct OrbitState {
  double yawRad = 2.6;       ///< about +Y, 0 looking along +X
  double pitchRad = 0.15;    ///< above the horizontal
  double distanceM = 0.0;    ///< from the target (m); 0 = far enough to frame the flyer and every kite
};

/// The camera of `mode` for kite `focusKite` of the snapshot (any index past the last
/// kite looks at the flyer).
///  - Flyer: behind and above the flyer's head, looking between the hand and the kite,
///    so the figure, its string and the kite are all in view.
///  - Chase: behind the kite as seen from the flyer, looking at the kite.
///  - Orbit: around the midpoint of flyer and kite.
Camera makeCamera(CameraMode mode, const sim::WorldSnapshot& snapshot, std::size_t focusKite, const OrbitState& orbit = {});

/// World → view (right-handed, camera looks along −z).
Mat4 viewMatrix(const Camera& camera);
/// View → clip, for a width / height aspect ratio.
Mat4 projectionMatrix(const Camera& camera, double aspect);

}  // namespace tako::render
