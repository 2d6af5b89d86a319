#pragma once
/// sim/Pilot: an AI flyer for kenka-dako. It sees what a flyer on the field sees (where
/// the kites and hands are, whether its line touches another, the pull on its hand) and
/// acts only through the hand target and the reel, as a player does
/// (World::setHandInput); no forces of its own. Behaviour (docs/kenka.md):
///   settle — hold still while the kite climbs after the launch;
///   approach — pick the nearest opponent still flying; the more skilled of the two
///     brings its hand to the height at which the lines cross a set distance up and
///     walks just past the other's hand, so that its line lies across the other's; the
///     less skilled holds its ground;
///   saw — once the lines touch, lean on the other line (hand toward it) and pull and
///     release along its own line, so that it slides over the other's; back off before
///     the contact creeps up to the kites or the kites come close (retreat);
///   recover — if its kite sinks low, stop and step back upwind until it climbs again.
/// Difficulty (0–1) sets walking and sawing speed, stroke, pressing depth, reaction
/// time and aim. Seeded: the same seed gives the same choices.

#include "tako/core/Math.h"
#include "tako/core/Rng.h"

#include <cstddef>
#include <vector>

namespace tako::sim {

class World;

/// What the pilot does with the hand this step.
struct HandCommand {
  Vec3 handFromFlyerM = Vec3::Zero();  ///< hand target relative to the flyer's standing point (m, world axes)
  double reelRateMps = 0.0;            ///< line out (+) or in (−) (m/s)
};

class AiPilot {
 public:
  enum class Phase { Settle, Approach, Saw, Retreat, Recover };

  /// Flies kite `self` of `world`; `flying` (per kite) tells it which opponents are still in.
  AiPilot(std::size_t self, double difficulty, Rng rng, const World& world);
  /// How skilled every kite's flyer is (0–1; players count as 0.5): of two pilots, the
  /// more skilled walks across and the other holds its ground.
  void setOpponentDifficulties(std::vector<double> difficulties);
  /// The next command, one call per step of dtS (s).
  HandCommand update(const World& world, const std::vector<bool>& flying, double dtS);
  Phase phase() const { return m_phase; }
  int target() const { return m_target; }

 private:
  std::size_t m_self;
  double m_difficulty;
  Rng m_rng;
  Phase m_phase = Phase::Settle;
  double m_phaseS = 0.0;         // time in the current phase (s)
  double m_settleS;              // how long to hold after the launch (s)
  double m_crossFraction;        // where up the opponent's line it aims to cross (–)
  int m_target = -1;
  double m_sweepSign = 1.0;      // which way across it walks (+z or −z)
  double m_noContactS = 0.0;     // time since its line last touched the target's (s)
  double m_fishS = 0.0;          // time spent across the other line, fishing for it (s)
  double m_sawPhaseM = 0.0;      // the stroke's position (m)
  double m_sawDirection = 1.0;
  Vec3 m_pressed = Vec3::Zero(); // how far it has leaned its hand onto the other line (m)
  std::vector<double> m_opponentDifficulty;
  Vec3 m_hand;                   // its hand target now (m, world)
  Vec3 m_home;                   // where it stood at the start (m, world)
};

}  // namespace tako::sim
