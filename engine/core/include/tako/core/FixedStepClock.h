#pragma once
/// core/FixedStepClock: turns variable frame times into a whole number of fixed
/// simulation steps, plus the fraction of a step left over for render interpolation.
/// It never reads a clock itself: the caller feeds elapsed time, so tests use fake time.

#include <cassert>
#include <cstdint>

namespace tako {

class FixedStepClock {
 public:
  /// dt: the fixed step (s). maxStepsPerAdvance: cap against the spiral of death.
  explicit FixedStepClock(double dtS, int maxStepsPerAdvance = 250)
      : m_dtS(dtS), m_maxSteps(maxStepsPerAdvance) {
    assert(dtS > 0.0 && maxStepsPerAdvance > 0);
  }

  /// Adds elapsed real time (s) and returns how many fixed steps to run now.
  /// Time beyond the cap is dropped (the simulation slows rather than stalls).
  int advance(double elapsedS) {
    if (elapsedS > 0.0) m_accumulatorS += elapsedS;
    int steps = static_cast<int>(m_accumulatorS / m_dtS);
    if (steps > m_maxSteps) {
      m_droppedS += (steps - m_maxSteps) * m_dtS;
      steps = m_maxSteps;
    }
    m_accumulatorS -= steps * m_dtS;
    if (m_accumulatorS > m_dtS) m_accumulatorS = m_accumulatorS - static_cast<int>(m_accumulatorS / m_dtS) * m_dtS;
    m_totalSteps += static_cast<std::uint64_t>(steps);
    return steps;
  }

  /// Fraction of a step accumulated but not yet simulated, in [0, 1): the render
  /// interpolation weight between the previous and the current state.
  double alpha() const { return m_accumulatorS / m_dtS; }

  double dtS() const { return m_dtS; }
  std::uint64_t totalSteps() const { return m_totalSteps; }
  /// Simulated time (s) = steps × dt.
  double simTimeS() const { return static_cast<double>(m_totalSteps) * m_dtS; }
  /// Real time (s) dropped because the cap was hit.
  double droppedS() const { return m_droppedS; }
  void reset() { m_accumulatorS = 0.0; m_totalSteps = 0; m_droppedS = 0.0; }

 private:
  double m_dtS;
  int m_maxSteps;
  double m_accumulatorS = 0.0;
  double m_droppedS = 0.0;
  std::uint64_t m_totalSteps = 0;
};

}  // namespace tako
