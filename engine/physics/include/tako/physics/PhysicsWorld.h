#pragma once
/// physics/PhysicsWorld: the Bullet world. It owns the kites' rigid bodies, the strings
/// and tails as soft-body ropes (drag per link, the 1 % extension limit by the paper's
/// fast projection, tension sensors at both ends of a string, the reel), the terrain
/// collision and the `grounded` state. It knows nothing of aerodynamics or the wind:
/// the sim hands it forces and sampled wind each step. Bullet stays behind this header
/// (pimpl); nothing here exposes a Bullet type.
///
/// Per simulation step the sim calls, in order: setHandTarget / reel (inputs) →
/// ropeNodePositions / Velocities (to sample the wind) → applyKiteLoads, applyRopeDrag →
/// step(dt). Forces are consumed by that step and must be given again the next one.
/// An input that is not finite (a NaN force, wind or target) is refused, and the next
/// step reports it as StepStatus::Kind::nonFinite, naming the call and the kite or rope.

#include "tako/core/Heightfield.h"
#include "tako/core/Math.h"
#include "tako/core/Result.h"
#include "tako/core/StateHash.h"
#include "tako/physics/PhysicsDefs.h"

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace tako::physics {

/// A kite in the world (an index, valid for the world's lifetime).
struct KiteHandle {
  std::uint32_t index = UINT32_MAX;
  bool valid() const { return index != UINT32_MAX; }
};

/// A rope (string or tail) in the world.
struct RopeHandle {
  std::uint32_t index = UINT32_MAX;
  bool valid() const { return index != UINT32_MAX; }
};

/// A rigid pose: the body frame's origin (the CG) and the rotation body → world.
struct Pose {
  Vec3 positionWorldM = Vec3::Zero();        ///< CG position (m, world)
  Quat orientationWorld = Quat::Identity();  ///< rotation from body to world axes
};

/// A kite's motion state after the last step.
struct KiteState {
  Pose pose;                                         ///< CG pose (m, world)
  Vec3 velocityWorldMps = Vec3::Zero();              ///< CG velocity (m/s, world)
  Vec3 angularVelocityWorldRadps = Vec3::Zero();     ///< angular velocity (rad/s, world)
  bool inGroundContact = false;  ///< the kite's box touches the terrain this step
  /// The kite lies on the terrain: in ground contact with CG speed below
  /// PhysicsWorldDef::groundedSpeedMps and angular speed below groundedAngularSpeedRadps,
  /// continuously for groundedTimeS.
  bool grounded = false;
};

/// The string's end forces after the last step, read before the extension limit (Eq. 5, §3.5).
struct LineReading {
  Vec3 handForceWorldN = Vec3::Zero();  ///< force of the line on the hand, raw (N, world; points along the line)
  Vec3 kiteForceWorldN = Vec3::Zero();  ///< force of the line on the kite's bridle, raw (N, world)
  /// The same, through a one-pole low-pass of time constant PhysicsWorldDef::tensionFilterTimeS
  /// (its delay at low frequency equals that time constant).
  Vec3 handForceFilteredWorldN = Vec3::Zero();
  Vec3 kiteForceFilteredWorldN = Vec3::Zero();
  /// The extra force the extension limit put through each end this step (N, world): the
  /// part of a hard pull that Bullet's iterations did not carry. Not in the readings
  /// above (those come before the shortening pass, as in the paper); add it for the total.
  Vec3 handLimitForceWorldN = Vec3::Zero();
  Vec3 kiteLimitForceWorldN = Vec3::Zero();
  /// Sensor reading plus limit force, through the same filter: the whole pull of the line
  /// (N, world). Prefer these for haptics when the limit is busy (gusts, hard pulls).
  Vec3 handForceTotalFilteredWorldN = Vec3::Zero();
  Vec3 kiteForceTotalFilteredWorldN = Vec3::Zero();
  double tensionAtHandN = 0.0;          ///< |handForceWorldN| (N)
  double tensionAtKiteN = 0.0;          ///< |kiteForceWorldN| (N)
  double tensionAtHandFilteredN = 0.0;  ///< |handForceFilteredWorldN| (N)
  double tensionAtKiteFilteredN = 0.0;  ///< |kiteForceFilteredWorldN| (N)
  Vec3 handPositionWorldM = Vec3::Zero();  ///< where the hand end is now (m, world)
  double lengthM = 0.0;                 ///< unstretched line length now (sum of rest lengths, m)
  int segments = 0;                     ///< segments now
};

/// Strain of all strings and tails (largest segment strain, –).
struct StrainReport {
  double beforeLimitThisStep = 0.0;  ///< after Bullet's step, before the extension limit
  double thisStep = 0.0;             ///< after the extension limit
  double beforeLimitRun = 0.0;       ///< the largest beforeLimitThisStep so far
  double run = 0.0;                  ///< the largest thisStep so far
  std::uint64_t projections = 0;           ///< rope projections that had work to do, so far
  std::uint64_t followTheLeaderPasses = 0; ///< of those, how many needed the finishing pass
};

/// One contact of the last step between a string and another kite's string or body.
struct StringContact {
  KiteHandle kiteA;                        ///< owner of the first string
  KiteHandle kiteB;                        ///< owner of the second string, or the kite body touched
  bool withKiteBody = false;               ///< B is kite B's rigid body (its sail), not its string
  Vec3 pointWorldM = Vec3::Zero();         ///< midpoint of the two closest points (m, world)
  Vec3 normalWorld = Vec3::UnitY();        ///< unit normal from B toward A (world)
  double normalForceN = 0.0;               ///< normal force between them this step (N)
  double slidingSpeedMps = 0.0;            ///< speed at which they slide over each other, after friction (m/s)
};

/// A string's wear and whether it has been cut.
struct LineWear {
  double maxWearFraction = 0.0;  ///< the most worn segment's wear / the line's cut strength (–, 0–1)
  int mostWornSegment = -1;      ///< that segment, counted from the hand (−1 when unworn)
  bool cut = false;              ///< the string has parted
  std::uint64_t cutStep = 0;     ///< the step in which it parted (PhysicsWorld::stepCount() after it)
  KiteHandle cutBy;              ///< whose string sawed it through (invalid for a cut by cutString)
  Vec3 cutPointWorldM = Vec3::Zero();  ///< where it parted (m, world)
};

/// A cut, as it happened.
struct CutEvent {
  KiteHandle kite;               ///< whose string parted
  KiteHandle by;                 ///< whose string sawed it through (invalid for cutString)
  std::uint64_t step = 0;        ///< stepCount() after the step that cut it
  Vec3 pointWorldM = Vec3::Zero();  ///< where (m, world)
};

/// How the last step went.
struct StepStatus {
  enum class Kind { ok, nonFinite, runaway };
  Kind kind = Kind::ok;
  std::string message;  ///< what went wrong and where (empty when ok)
  bool ok() const { return kind == Kind::ok; }
};

class PhysicsWorld {
 public:
  /// A world with the given settings and terrain (the heights are copied).
  static Result<std::unique_ptr<PhysicsWorld>> create(const PhysicsWorldDef& def, const Heightfield& terrain);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Adds a kite with its CG at `pose`, moving at `velocityWorldMps` (m/s, world).
  Result<KiteHandle> addKite(const KiteBodyDef& def, const Pose& pose, const Vec3& velocityWorldMps = Vec3::Zero());
  /// Ties a string from the hand at `handPositionWorldM` (m, world) to the kite's bridle point,
  /// laid straight; segments of def.segmentLengthM (the last one takes the remainder). One per kite.
  Result<RopeHandle> attachString(KiteHandle kite, const Vec3& handPositionWorldM, const LineDef& def);
  /// Hangs a tail from the kite's tail point `attachIndex` (KiteBodyDef::tailPointsBodyM), straight down.
  Result<RopeHandle> addTail(KiteHandle kite, std::size_t attachIndex, const TailDef& def);

  /// Where the hand should go (m, world); it moves there at most PhysicsWorldDef::maxHandSpeedMps.
  void setHandTarget(KiteHandle kite, const Vec3& positionWorldM);
  /// Pays line out (rateMps > 0) or reels it in (< 0) at the hand (m/s), adding or removing
  /// segments there so that every segment stays between 0.5 and 1.5 times its rest length.
  /// Stops at LineDef::maxLengthM and at two segments. Holds until changed.
  void reel(KiteHandle kite, double rateMps);
  /// Holds the kite still in the air (a helper holding it before launch; also fixed-end tests).
  void setKiteHeld(KiteHandle kite, bool held);

  /// The kite's string (invalid if none) and its tails.
  RopeHandle stringOf(KiteHandle kite) const;
  std::span<const RopeHandle> tailsOf(KiteHandle kite) const;
  /// Nodes of a rope now: a string runs from the hand (0) to the kite; a tail from the kite to its free end.
  std::size_t ropeNodeCount(RopeHandle rope) const;
  /// Copies the node positions (m, world) into `out` (size ropeNodeCount).
  void ropeNodePositions(RopeHandle rope, std::span<Vec3> out) const;
  /// Copies the node velocities (m/s, world) into `out` (size ropeNodeCount).
  void ropeNodeVelocities(RopeHandle rope, std::span<Vec3> out) const;
  /// Rest length of each segment (m), ropeNodeCount − 1 entries.
  void ropeRestLengths(RopeHandle rope, std::span<double> out) const;

  /// Aerodynamic force at the CG (N, world) and moment about the CG (N m, world) for the next step.
  void applyKiteLoads(KiteHandle kite, const Vec3& forceWorldN, const Vec3& momentWorldNm);
  /// Drag on the rope's links for the next step from the wind at each node (m/s, world;
  /// ropeNodeCount entries), relative to each link's velocity: a string as a cylinder
  /// (cross-flow only), a tail as a ribbon (cross-flow Cd and tangential Cf). See RopeDrag.h.
  void applyRopeDrag(RopeHandle rope, std::span<const Vec3> windWorldMps);

  /// Advances by dtS (s): hand and reel, one Bullet step, tension read-out, rope–ground
  /// contact, extension limit (velocities corrected by Δx/dt), grounded detection, checks.
  StepStatus step(double dtS);

  /// The kite's state after the last step.
  KiteState kiteState(KiteHandle kite) const;
  /// The string's end forces after the last step (zeros if the kite has no string).
  LineReading lineReading(KiteHandle kite) const;
  /// Strains of all ropes.
  StrainReport strain() const;
  /// Steps taken and simulated time (s).
  std::uint64_t stepCount() const;
  /// Adds every body's and node's position and velocity, the line lengths, wear and cuts, to `hash`.
  void hashInto(StateHash& hash) const;

  // String–string contact, wear and cutting (docs/kenka.md). After a cut, stringOf() is
  // the piece the flyer still holds (from the hand to the cut) and freeLineOf() the
  // piece that stays tied to the kite; lineReading() then reads the hand end of the first
  // and the kite end of the second.

  /// This step's contacts, in a fixed order.
  std::span<const StringContact> contacts() const;
  /// The string's wear and cut state.
  LineWear lineWear(KiteHandle kite) const;
  /// Wear / cut strength of each segment of stringOf(kite), from the hand (–; ropeNodeCount − 1 entries).
  void lineWearFractions(KiteHandle kite, std::span<double> out) const;
  /// The piece of a cut string that stays with the kite (invalid before a cut).
  RopeHandle freeLineOf(KiteHandle kite) const;
  /// Every cut so far, in order.
  std::span<const CutEvent> cuts() const;
  /// The total contact force on a rope in the last step (N, world): the sum over its contacts.
  Vec3 ropeContactForce(RopeHandle rope) const;
  /// Cuts the string now at `fractionFromHand` (0–1) of its length, as a sawn-through cut
  /// would (for tests and scripted events). Does nothing to a string already cut.
  Status cutString(KiteHandle kite, double fractionFromHand);

 private:
  struct Impl;
  explicit PhysicsWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> m_impl;
};

}  // namespace tako::physics
