#pragma once
/// render/Camera: the ways of looking at a flight — from behind the flyer up at the
/// kite, chasing the kite, a free orbit, and (kenka-dako) a shared match view that keeps
/// every kite and every flyer in frame — and the view and projection matrices they give
/// (OpenGL clip conventions).

#include "tako/core/Math.h"
#include "tako/sim/Snapshot.h"

#include <optional>
#include <string>
#include <vector>

namespace tako::render {

enum class CameraMode { Flyer, Chase, Orbit, Match };
const char* cameraModeName(CameraMode mode);
/// "flyer", "chase", "orbit" or "match".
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
///  - Match: matchFraming() of every kite and flyer, unsmoothed, at a 16:9 aspect
///    (MatchCamera smooths it and knows the real aspect).
Camera makeCamera(CameraMode mode, const sim::WorldSnapshot& snapshot, std::size_t focusKite, const OrbitState& orbit = {});

/// The shared match view's settings.
struct MatchFramingDef {
  double pitchDeg = 4.0;        ///< the view looks this far above the horizontal (deg)
  double yawOffWindDeg = 30.0;   ///< and this far across the wind, so the row of flyers shows depth (deg)
  double fovYDeg = 50.0;         ///< vertical field of view (deg)
  double fill = 0.85;            ///< the framed points reach this far to the sides and the top (normalised frame coordinates, 0–1)
  double bottomFill = 0.55;      ///< and this far down (the HUD's cards take the bottom of the frame)
  double kiteRadiusM = 1.0;      ///< room around each kite's centre (m)
  double minDistanceM = 12.0;    ///< never closer than this to the framing centre (m)
  double minEyeHeightM = 1.5;    ///< the eye stays this far above the flyers' feet (m)
};

/// The points the match view must show: each kite still flying (and, when
/// `includeOut[i]` is set, kite i even if its string is cut: a kite sailing away is
/// kept in view for a while), each flyer from the feet to a head above the hand.
/// `includeOut` may be empty (all kites that are not cut).
std::vector<Vec3> matchFramingPoints(const sim::WorldSnapshot& snapshot, const std::vector<bool>& includeOut = {},
                                     double kiteRadiusM = 1.0);

/// A camera that looks along the def's fixed direction (downwind, pitched and turned a
/// little across) from just far enough back that every point projects inside the
/// window the def leaves (`fill` to the sides and the top, `bottomFill` down) at
/// `aspect` (width / height), the points' extent balanced in it. Exact for a pinhole
/// camera: each point sets a least distance from its own offset from the centre.
Camera frameMatch(const std::vector<Vec3>& points, const Vec3& windDirection, double aspect, const MatchFramingDef& def = {});

/// The match view with smoothing: the centre and the distance follow the framing with
/// a time constant, but the distance never falls short of what keeps every point
/// inside the frame (it backs off at once, closes in slowly), so the view neither
/// jitters nor loses a kite.
class MatchCamera {
 public:
  explicit MatchCamera(const MatchFramingDef& def = {}, double timeConstantS = 0.8, double cutLingerS = 6.0);
  /// The camera for this frame, `dtS` (s) after the last; the first call (or after
  /// reset()) jumps straight to the framing.
  Camera update(const sim::WorldSnapshot& snapshot, double aspect, double dtS);
  /// Forgets the smoothing and the cut kites (a new match).
  void reset();

 private:
  MatchFramingDef m_def;
  double m_tauS;
  double m_lingerS;
  bool m_started = false;
  Vec3 m_centreM = Vec3::Zero();
  double m_distanceM = 0.0;
  std::vector<double> m_cutForS;  // per kite: how long it has been cut (s), −1 while attached
};

/// World → view (right-handed, camera looks along −z).
Mat4 viewMatrix(const Camera& camera);
/// View → clip, for a width / height aspect ratio.
Mat4 projectionMatrix(const Camera& camera, double aspect);

}  // namespace tako::render
