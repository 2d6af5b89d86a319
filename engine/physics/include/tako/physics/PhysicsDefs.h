#pragma once
/// physics/PhysicsDefs: the plain definition structs the physics world is built from.
/// They carry no Bullet types; the sim maps aero's KiteDef (and the scenario) onto them.
/// Kite body frame (docs/DESIGN.md, the paper's Fig. 7): origin at the centre of gravity,
/// x across the span, y along the chord toward the top edge, z along the normal toward
/// the windward (bridle) face.

#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <vector>

namespace tako::physics {

/// The kite as a rigid body.
struct KiteBodyDef {
  double massKg = 0.192;  ///< total mass (kg); the paper's rectangle: 0.8 × 1.2 m at 0.2 kg/m²
  /// Inertia tensor about the CG in body axes (kg m²). The default is a 0.8 × 1.2 m plate of 0.192 kg.
  Mat3 inertiaBodyKgM2 = (Mat3() << 0.192 * 1.2 * 1.2 / 12.0, 0.0, 0.0,  //
                          0.0, 0.192 * 0.8 * 0.8 / 12.0, 0.0,            //
                          0.0, 0.0, 0.192 * (0.8 * 0.8 + 1.2 * 1.2) / 12.0)
                             .finished();
  /// Half extents of the collision box in body axes (m); z is the (thin) normal direction.
  Vec3 collisionHalfExtentsM = Vec3(0.4, 0.6, 0.02);
  /// Bridle (string attachment) point, body frame, relative to the CG (m).
  Vec3 bridlePointBodyM = Vec3(0.0, 0.6 - 0.3 * 1.2, 0.0);
  /// Tail attachment points, body frame, relative to the CG (m).
  std::vector<Vec3> tailPointsBodyM = {Vec3(-0.3, -0.6, 0.0), Vec3(0.3, -0.6, 0.0)};
};

/// A flying line (the string): a chain of rope segments from the hand to the bridle.
struct LineDef {
  double lengthM = 30.0;           ///< unstretched line length (m)
  double segmentLengthM = 0.5;     ///< target rest length of one segment (m); 30 m → 60 segments
  double diameterM = 0.001;        ///< line diameter (m), for drag
  double massPerMeterKg = 0.001;   ///< linear density (kg/m)
  double dragCoefficient = 1.2;    ///< cross-flow drag coefficient of a cylinder (–)
  double maxStrain = 0.01;         ///< extension limit per segment (–), the paper's 1 %
  double maxLengthM = 300.0;       ///< most line the reel can pay out (m)
  /// How hard this line abrades a line it saws against (–): the other line's wear grows by
  /// abrasiveness × normal force × sliding speed (N m/s). Plain cotton 0.1; glass-coated
  /// bidoro line 1 (LineMaterial in sim/Match.h; docs/kenka.md).
  double abrasiveness = 0.1;
  /// Wear a segment of this line takes before it parts (N m).
  double cutStrengthNm = 20.0;
};

/// A tail: a ribbon hung from one of the kite's tail points.
struct TailDef {
  double lengthM = 0.8;          ///< unstretched length (m)
  double widthM = 0.05;          ///< ribbon width (m)
  double massKg = 0.005;         ///< total mass (kg)
  int segments = 10;             ///< number of segments (–)
  double crossFlowCd = 1.2;      ///< drag coefficient of the flow across the ribbon (–), on width × length
  double tangentialCf = 0.1;     ///< friction coefficient of the flow along the ribbon (–), on width × length
  double maxStrain = 0.01;       ///< extension limit per segment (–)
};

/// The world's settings.
struct PhysicsWorldDef {
  Vec3 gravityWorldMps2 = Vec3(0.0, -9.8, 0.0);  ///< gravity (m/s², world), rigid and soft bodies alike
  double airDensityKgM3 = 1.21;                   ///< air density for rope drag (kg/m³), the paper's value
  /// Bullet's soft-body position iterations (piterations) for strings; ≥ 2 (STACK.md). 15, not 10:
  /// at 10 a 25 N line creeps to the 1 % limit in steady flight, and each catch by the
  /// projection drops the pull Bullet transmits, jolting the kite (docs/physics.md).
  int ropeIterations = 15;
  /// The same for tails: they carry little load, nobody reads their tension and the
  /// projection bounds their strain, so fewer iterations do (≥ 2).
  int tailIterations = 4;
  /// Bullet's soft-body velocity damping kDP (per step, 0–1): every node's velocity loses this
  /// fraction each step. Not physical (it damps rigid motion too); 0 in flight, used to settle statics.
  double ropeVelocityDamping = 0.0;
  bool extensionProjection = true;  ///< run the fast projection after Bullet's step
  int projectionIterations = 8;   ///< most iterations of the fast projection per rope per step
  double maxHandSpeedMps = 20.0;  ///< the hand end moves toward its target at most this fast (m/s)
  /// The hand end never goes lower than this above the terrain under it (m): a hand target
  /// inside the ground is lifted to this height (docs/physics.md, "Inputs").
  double handGroundClearanceM = 0.05;
  double tensionFilterTimeS = 0.01;  ///< time constant of the one-pole tension filter (s); its delay
  double groundedSpeedMps = 0.3;     ///< below this CG speed (m/s) a kite in ground contact may be grounded
  double groundedAngularSpeedRadps = 1.0;  ///< ... and below this angular speed (rad/s)
  double groundedTimeS = 0.5;        ///< ... continuously for this long (s)
  double runawaySpeedMps = 1000.0;   ///< any body or node faster than this (m/s) is a runaway
  double runawayTensionN = 10000.0;  ///< any line force above this (N) is a runaway
  double groundFriction = 0.8;       ///< Coulomb friction of kite and ropes on the terrain (–)
  /// String–string and kite–string contact between different kites (docs/kenka.md). It
  /// runs only when the world has two kites or more, so a lone kite pays nothing.
  bool stringContact = true;
  /// Contact radius of a string (m): two strings touch when their centre lines come closer
  /// than twice this. Larger than a real line (~0.5 mm) on purpose: at 1 kHz a line
  /// crossing another at 10 m/s moves 1 cm a step, and the skin must be thicker than that
  /// for the pushed-apart lines to keep their sides (crossings are also caught from the
  /// step's start positions, see docs/kenka.md).
  double stringContactRadiusM = 0.01;
  double stringFriction = 0.3;       ///< Coulomb friction between two strings (–), cotton on cotton ~0.3
  bool kiteCollisions = true;        ///< kites' rigid bodies collide with each other (Bullet)
};

/// Checks a definition's values (positive lengths and masses, finite numbers); the error names the field.
Status validate(const KiteBodyDef& def);
Status validate(const LineDef& def);
Status validate(const TailDef& def);
Status validate(const PhysicsWorldDef& def);

}  // namespace tako::physics
