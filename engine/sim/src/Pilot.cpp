#include "tako/sim/Pilot.h"

#include "tako/sim/World.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tako::sim {
namespace {

// A flyer's reach: the hand between knee and overhead height (m above the ground) and
// within 15 m of where the flyer started (a few steps across the field).
constexpr double kLowestHandM = 0.4, kHighestHandM = 2.3, kRoamM = 15.0;
// Below this elevation a kite is in trouble and the pilot stops fighting to save it (deg).
constexpr double kRecoverBelowDeg = 25.0, kRecoveredAboveDeg = 35.0;

double elevationRad(const KiteSample& s) {
  const Vec3 line = s.kitePositionM - s.handPositionM;
  const double length = line.norm();
  return length > 0.0 ? std::asin(std::clamp(line.y() / length, -1.0, 1.0)) : 0.0;
}

// Moves `from` toward `to` by at most `stepM`.
Vec3 approach(const Vec3& from, const Vec3& to, double stepM) {
  const Vec3 d = to - from;
  const double n = d.norm();
  return n <= stepM ? to : Vec3(from + d * (stepM / n));
}

}  // namespace

AiPilot::AiPilot(std::size_t self, double difficulty, Rng rng, const World& world)
    : m_self(self), m_difficulty(std::clamp(difficulty, 0.0, 1.0)), m_rng(rng) {
  // A novice waits longer after the launch; each pilot a little differently.
  m_settleS = 5.0 - 3.0 * m_difficulty + m_rng.uniform(0.0, 2.0);
  m_crossFraction = m_rng.uniform(0.3, 0.5);
  m_hand = world.kiteSample(self).handPositionM;
  m_home = m_hand;
  m_opponentDifficulty.assign(world.kiteCount(), 0.5);
}

void AiPilot::setOpponentDifficulties(std::vector<double> difficulties) { m_opponentDifficulty = std::move(difficulties); }

HandCommand AiPilot::update(const World& world, const std::vector<bool>& flying, double dtS) {
  const double d = m_difficulty;
  const double walkMps = 0.6 + 0.9 * d;     // walking pace across the field
  const double sawMps = 0.4 + 1.2 * d;      // hand speed of the pull and release
  const double strokeM = 0.3 + 0.4 * d;     // length of one stroke
  const double pressM = 0.5 + 1.5 * d;      // how far it leans its hand onto the other line
  const Vec3 flyer = world.flyerPositionM();
  const KiteSample& me = world.kiteSample(m_self);
  m_phaseS += dtS;
  HandCommand out;
  // Whenever its line touches another's (after the launch), it saws: pull and release
  // along its own line, a triangle wave of the stroke's length.
  bool touchingAny = false;
  for (std::size_t j = 0; j < world.kiteCount(); ++j)
    touchingAny = touchingAny || (j != m_self && world.stringsTouch(m_self, j));
  Vec3 sawOffset = Vec3::Zero();
  if (touchingAny && m_phase != Phase::Settle) {
    m_sawPhaseM += m_sawDirection * sawMps * dtS;
    if (m_sawPhaseM > strokeM) {
      m_sawPhaseM = strokeM;
      m_sawDirection = -1.0;
    } else if (m_sawPhaseM < 0.0) {
      m_sawPhaseM = 0.0;
      m_sawDirection = 1.0;
    }
    sawOffset = -(me.kitePositionM - me.handPositionM).normalized() * m_sawPhaseM;
  }
  const auto command = [&](const Vec3& handWorld) {
    // Reach: hand height and roaming range.
    Vec3 h = handWorld + sawOffset;
    h.y() = std::clamp(h.y(), flyer.y() + kLowestHandM, flyer.y() + kHighestHandM);
    Vec3 fromHome = h - m_home;
    fromHome.y() = 0.0;
    if (fromHome.norm() > kRoamM) h = Vec3(m_home.x(), h.y(), m_home.z()) + fromHome * (kRoamM / fromHome.norm());
    out.handFromFlyerM = h - flyer;
    return out;
  };
  if (m_self >= flying.size() || !flying[m_self]) return command(m_hand);

  const double myElevationDeg = radToDeg(elevationRad(me));
  if (m_phase != Phase::Settle && m_phase != Phase::Recover && myElevationDeg < kRecoverBelowDeg) {
    m_phase = Phase::Recover;
    m_phaseS = 0.0;
  }
  // The nearest opponent still flying (ties: the lower index).
  const auto chooseTarget = [&] {
    int best = -1;
    double bestM = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < world.kiteCount(); ++j) {
      if (j == m_self || j >= flying.size() || !flying[j]) continue;
      const double dist = (world.kiteSample(j).handPositionM - me.handPositionM).norm();
      if (dist < bestM) {
        bestM = dist;
        best = static_cast<int>(j);
      }
    }
    return best;
  };
  if (m_target >= 0 && (static_cast<std::size_t>(m_target) >= flying.size() || !flying[static_cast<std::size_t>(m_target)]))
    m_target = -1;

  switch (m_phase) {
    case Phase::Settle:
      if (m_phaseS >= m_settleS) {
        m_phase = Phase::Approach;
        m_phaseS = 0.0;
      }
      return command(m_hand);

    case Phase::Recover: {
      // Step back upwind and hold the hand high: the apparent wind lifts the kite.
      const Vec3 upwind = -world.meanWindDirection();
      m_hand = approach(m_hand, Vec3(m_hand.x(), flyer.y() + 1.8, m_hand.z()) + upwind * 2.0, walkMps * dtS);
      if (myElevationDeg > kRecoveredAboveDeg || m_phaseS > 6.0) {
        m_phase = Phase::Approach;
        m_phaseS = 0.0;
      }
      return command(m_hand);
    }

    case Phase::Approach: {
      if (m_target < 0) {
        m_target = chooseTarget();
        if (m_target < 0) return command(m_hand);
        const double side = world.kiteSample(static_cast<std::size_t>(m_target)).handPositionM.z() - me.handPositionM.z();
        m_sweepSign = side >= 0.0 ? 1.0 : -1.0;
      }
      const std::size_t target = static_cast<std::size_t>(m_target);
      // Only one of two pilots walks across: the more skilled (ties: the lower index);
      // the other holds its ground and saws back when the lines touch. Two walking at
      // each other would cross at their hands and drive their kites together.
      const bool attacker = m_difficulty > m_opponentDifficulty[target] ||
                            (m_difficulty == m_opponentDifficulty[target] && m_self < target);
      if (!attacker) {
        m_hand = approach(m_hand, m_home, walkMps * dtS);
        for (std::size_t j = 0; j < world.kiteCount(); ++j)
          if (j != m_self && world.stringsTouch(m_self, j)) {
            m_target = static_cast<int>(j);
            m_phase = Phase::Saw;
            m_phaseS = 0.0;
            m_noContactS = 0.0;
            m_pressed = Vec3::Zero();
          }
        return command(m_hand);
      }
      const KiteSample& them = world.kiteSample(target);
      // Two lines whose kites fly at one height from hands at one height lie in one
      // sheet and meet where they cross sideways; a kite higher by Δe lifts its line
      // above the other's by about d·Δ(sin e) at d up the line, which a hand lower by as
      // much makes good at the crossing. So the pilot sets its hand height for a crossing
      // a fraction up the line (a novice misjudges it by up to 0.3 m) and walks to a
      // point just past the other's hand, so that its line lies across the other's.
      const double crossM = m_crossFraction * me.lineOutM;
      const double heightM = them.handPositionM.y() -
                             crossM * (std::sin(elevationRad(me)) - std::sin(elevationRad(them))) +
                             (1.0 - d) * 0.3 * std::sin(3.0 * m_phaseS);
      // Passing the other flyer, it ducks under the other's hand (0.7 m lower), so that
      // the hands never meet; past it, the hand comes up into the other line.
      const bool passing = std::abs(m_hand.z() - them.handPositionM.z()) < 1.2;
      // Standing across, if the lines still miss each other (the estimate is off), it
      // fishes: its hand rises and falls through its reach until its line meets the other.
      const bool across = m_sweepSign * (m_hand.z() - them.handPositionM.z()) > 1.5;
      if (across) m_fishS += dtS;
      const double fishM = across ? 0.8 * std::sin(0.6 * (0.5 + d) * m_fishS) : 0.0;
      const Vec3 goal(them.handPositionM.x(),
                      passing ? std::min(heightM, them.handPositionM.y() - 0.7) : heightM + fishM,
                      them.handPositionM.z() + m_sweepSign * 2.0);
      m_hand = approach(m_hand, goal, walkMps * dtS);
      if (world.stringsTouch(m_self, target)) {
        m_phase = Phase::Saw;
        m_phaseS = 0.0;
        m_noContactS = 0.0;
        m_pressed = Vec3::Zero();
      } else if (m_fishS > 20.0) {
        // Standing across without touching: try again from home, aiming elsewhere.
        m_phase = Phase::Retreat;
        m_phaseS = 0.0;
        m_fishS = 0.0;
        m_crossFraction = m_rng.uniform(0.25, 0.5);
      }
      return command(m_hand);
    }

    case Phase::Retreat: {
      m_fishS = 0.0;
      m_hand = approach(m_hand, m_home, 1.5 * walkMps * dtS);
      if ((m_hand - m_home).norm() < 0.05 || m_phaseS > 8.0) {
        m_phase = Phase::Approach;
        m_phaseS = 0.0;
      }
      return command(m_hand);
    }

    case Phase::Saw: {
      if (m_target < 0) {
        m_phase = Phase::Approach;
        m_phaseS = 0.0;
        return command(m_hand);
      }
      const std::size_t target = static_cast<std::size_t>(m_target);
      Vec3 point = Vec3::Zero(), normal = Vec3::UnitY();
      const bool touching = world.stringContact(m_self, target, point, normal);
      (void)point;
      m_noContactS = touching ? 0.0 : m_noContactS + dtS;
      if (m_noContactS > 1.5) {
        m_phase = Phase::Approach;
        m_phaseS = 0.0;
        return command(m_hand);
      }
      // The kites must not meet: the one who walked across backs off when they come close.
      const KiteSample& them = world.kiteSample(target);
      const bool attacker = m_difficulty > m_opponentDifficulty[target] ||
                            (m_difficulty == m_opponentDifficulty[target] && m_self < target);
      if (attacker && (me.kitePositionM - them.kitePositionM).norm() < 2.0) {
        m_phase = Phase::Retreat;
        m_phaseS = 0.0;
        return command(m_hand);
      }
      // Press: lean the line onto the other (the hand moves toward the other line,
      // against the contact normal), as far as pressM over two seconds.
      if (touching && m_pressed.norm() < pressM) {
        const Vec3 push = -normal * (0.5 * pressM * dtS);
        m_pressed += push;
        m_hand += push;
      }
      return command(m_hand);
    }
  }
  return command(m_hand);
}

}  // namespace tako::sim
