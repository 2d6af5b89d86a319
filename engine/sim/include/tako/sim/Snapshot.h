#pragma once
/// sim/Snapshot: a read-only copy of everything a viewer needs from one simulation
/// step — kite poses and sails, string and tail nodes, the loads on each kite, the
/// hand and the flyer, and (on request) the wind grid and per-element aerodynamics.
/// The simulation thread fills one with World::snapshot(); the renderer, the debug
/// overlays and recorders read it on their own threads, so they never touch the live
/// world. Filling reuses the vectors' capacity: a steady state does not allocate.

#include "tako/aero/KiteAero.h"
#include "tako/core/Math.h"
#include "tako/fluid/WindField.h"
#include "tako/sim/FlightStats.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tako::sim {

/// One rope (a string or a tail) as a polyline.
struct RopeView {
  std::vector<Vec3> nodesWorldM;  ///< from the hand (string) or the kite (tail) outward (m, world)
  double widthM = 0.001;          ///< drawn thickness: line diameter or tail ribbon width (m)
};

/// One kite at the snapshot's step.
struct KiteView {
  std::string name;                             ///< content name ("inline" for inline kites)
  Vec3 positionWorldM = Vec3::Zero();           ///< centre of gravity (m, world)
  Quat orientationWorld = Quat::Identity();     ///< body → world rotation (body frame: docs/DESIGN.md)
  Vec3 velocityWorldMps = Vec3::Zero();         ///< CG velocity (m/s, world)
  Vec3 angularVelocityWorldRadps = Vec3::Zero();
  KiteSample sample;                            ///< this step's measurements (tension, α, line out, state)
  RopeView string;                              ///< nodes from the hand to the bridle
  std::vector<RopeView> tails;                  ///< nodes from the kite's attachment point down
  /// The sail as an n × n grid in the body frame (m), flat outline plus the frame's bow
  /// (Eq. 6): index ix + n·iy, ix across the span, iy along the chord.
  int sailGridPoints = 0;
  std::vector<Vec3> sailGridBodyM;
  /// The flat (unbowed) grid's corners: grid point (ix, iy) lies flat at
  /// min + (max − min)·(ix, iy)/(n − 1) (m, body x–y); the bow is the difference.
  Vec2 sailFlatMinBodyM = Vec2::Zero();
  Vec2 sailFlatMaxBodyM = Vec2::Zero();
  Vec3 bridleBodyM = Vec3::Zero();              ///< where the string attaches (m, body)
  double areaFactor = 1.0;                      ///< S / S_init from the bow (–)
  double bowCentreM = 0.0;                      ///< the frame's centre deflection (m)
  // The loads of the last step, for force overlays (N, world; acting at the CG unless said).
  Vec3 aeroForceWorldN = Vec3::Zero();          ///< total lift + drag
  Vec3 aeroMomentWorldNm = Vec3::Zero();        ///< about the CG (N·m, world)
  Vec3 gravityForceWorldN = Vec3::Zero();
  Vec3 stringForceAtKiteWorldN = Vec3::Zero();  ///< the line's pull on the bridle, filtered (acts at the bridle)
  // Kenka-dako (all zero/empty for a kite never in a fight).
  bool cut = false;                             ///< the string has parted
  double lineWearFraction = 0.0;                ///< the most worn segment: wear / strength (–, 0–1)
  /// Per segment of `string` (from the hand): wear / strength (–, 0–1).
  std::vector<double> stringWearFraction;
  /// After a cut: the piece of line still tied to the kite, from the cut to the bridle
  /// (`string` is then the flyer's piece, from the hand to the cut). Empty before.
  RopeView freeString;
  Vec3 cutPointWorldM = Vec3::Zero();           ///< where the string parted (m, world)
  /// Per element (pitch-set cells, then roll-set cells): working point, α, CL, CD, force.
  /// Filled only when SnapshotOptions::elements is set.
  std::vector<aero::ElementDiagnostics> elements;
};

/// A contact between two kites' strings (or a string and a kite's sail) at the step.
struct ContactView {
  int kiteA = -1;                     ///< the string's owner
  int kiteB = -1;                     ///< the other string's owner, or the kite whose sail it touches
  bool withKiteBody = false;          ///< B is a kite's sail, not its string
  Vec3 pointWorldM = Vec3::Zero();    ///< where (m, world)
  double normalForceN = 0.0;          ///< how hard they press (N)
  double slidingSpeedMps = 0.0;       ///< how fast they saw (m/s)
};

/// What a snapshot should include beyond the always-present kinematics.
struct SnapshotOptions {
  bool elements = false;  ///< per-element aero diagnostics (re-evaluates each kite's aero once)
  bool wind = false;      ///< the wind grid (a shared, immutable copy; only when the grid is on)
};

/// A whole world at one step.
struct WorldSnapshot {
  double timeS = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t stateHash = 0;       ///< World::stateHash() at this step (0 unless asked for)
  Vec3 flyerPositionM = Vec3::Zero();  ///< where the flyers stand (m, world)
  Vec3 meanWindDirection = Vec3::UnitX();
  std::vector<KiteView> kites;
  std::vector<ContactView> contacts;  ///< this step's string contacts (kenka-dako)
  std::shared_ptr<const fluid::WindSnapshot> wind;  ///< null unless SnapshotOptions::wind and a grid
};

}  // namespace tako::sim
