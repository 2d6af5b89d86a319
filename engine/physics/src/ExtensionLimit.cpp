#include "tako/physics/ExtensionLimit.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tako::physics {

double maxChainStrain(std::span<const Vec3> positionsWorldM, std::span<const double> restLengthsM) {
  double maxStrain = 0.0;
  for (std::size_t j = 0; j < restLengthsM.size(); ++j) {
    const double strain = (positionsWorldM[j + 1] - positionsWorldM[j]).norm() / restLengthsM[j] - 1.0;
    maxStrain = std::max(maxStrain, strain);
  }
  return maxStrain;
}

ChainProjectionStats projectChainExtension(std::span<Vec3> positionsWorldM, std::span<const double> inverseMasses,
                                           std::span<const double> restLengthsM, double maxStrain, int maxIterations,
                                           ChainProjectionScratch& scratch) {
  const std::size_t nodes = positionsWorldM.size();
  assert(inverseMasses.size() == nodes && restLengthsM.size() + 1 == nodes);
  ChainProjectionStats stats;
  stats.maxStrainBefore = maxChainStrain(positionsWorldM, restLengthsM);
  stats.maxStrainAfter = stats.maxStrainBefore;
  if (nodes < 2 || stats.maxStrainBefore <= maxStrain) return stats;

  const std::size_t segments = nodes - 1;
  scratch.directions.resize(segments);
  scratch.lower.resize(segments);
  scratch.diagonal.resize(segments);
  scratch.upper.resize(segments);
  scratch.rhs.resize(segments);
  scratch.lambda.resize(segments);
  scratch.active.resize(segments);
  // Aim below the limit: one linearised step leaves a second-order residual, and the
  // margin keeps it inside the limit so that few iterations suffice.
  const double targetStrain = 0.9 * maxStrain;

  while (stats.iterations < maxIterations && stats.maxStrainAfter > maxStrain) {
    ++stats.iterations;
    // Active set: every taut segment (strain > 0) is constrained. One stretched past
    // the target is pulled back to it; one below keeps its present length (rhs 0), so
    // shortening a segment does not re-stretch its taut neighbours. Slack segments get
    // the identity row (δλ = 0). A segment once active stays active for this
    // projection, so that the set grows instead of oscillating.
    for (std::size_t j = 0; j < segments; ++j) {
      const Vec3 d = positionsWorldM[j + 1] - positionsWorldM[j];
      const double lengthM = d.norm();
      const double wSum = inverseMasses[j] + inverseMasses[j + 1];
      const bool wasActive = stats.iterations > 1 && scratch.active[j];
      const bool isActive = (wasActive || lengthM > restLengthsM[j]) && wSum > 0.0;
      scratch.active[j] = isActive ? 1 : 0;
      scratch.directions[j] = lengthM > 0.0 ? Vec3(d / lengthM) : Vec3::Zero();
      scratch.diagonal[j] = isActive ? wSum : 1.0;
      scratch.rhs[j] = isActive ? std::max(0.0, lengthM - (1.0 + targetStrain) * restLengthsM[j]) : 0.0;
    }
    // ∇C M⁻¹ ∇Cᵀ couples neighbouring segments through their shared node j+1:
    // ∂C_j/∂x_{j+1} = n_j, ∂C_{j+1}/∂x_{j+1} = −n_{j+1}, so the entry is −w_{j+1}·n_j·n_{j+1}.
    for (std::size_t j = 0; j + 1 < segments; ++j) {
      const bool both = scratch.active[j] && scratch.active[j + 1];
      const double coupling = both ? -inverseMasses[j + 1] * scratch.directions[j].dot(scratch.directions[j + 1]) : 0.0;
      scratch.upper[j] = coupling;
      scratch.lower[j + 1] = coupling;
    }
    scratch.lower[0] = 0.0;
    scratch.upper[segments - 1] = 0.0;
    // Thomas algorithm: the matrix is a Gram matrix (symmetric positive definite on
    // the active rows, identity elsewhere), so elimination without pivoting is stable.
    for (std::size_t j = 1; j < segments; ++j) {
      const double factor = scratch.lower[j] / scratch.diagonal[j - 1];
      scratch.diagonal[j] -= factor * scratch.upper[j - 1];
      scratch.rhs[j] -= factor * scratch.rhs[j - 1];
    }
    scratch.lambda[segments - 1] = scratch.rhs[segments - 1] / scratch.diagonal[segments - 1];
    for (std::size_t j = segments - 1; j-- > 0;) {
      scratch.lambda[j] = (scratch.rhs[j] - scratch.upper[j] * scratch.lambda[j + 1]) / scratch.diagonal[j];
    }
    // The end segments' multipliers are the impulses through the chain's ends.
    stats.startImpulseKgM += scratch.directions[0] * scratch.lambda[0];
    stats.endImpulseKgM -= scratch.directions[segments - 1] * scratch.lambda[segments - 1];
    // x ← x − M⁻¹ ∇Cᵀ δλ: node i is pulled along its two segments' directions.
    scratch.previous.assign(positionsWorldM.begin(), positionsWorldM.end());
    for (std::size_t i = 0; i < nodes; ++i) {
      if (inverseMasses[i] == 0.0) continue;
      Vec3 move = Vec3::Zero();
      if (i < segments) move += scratch.directions[i] * scratch.lambda[i];
      if (i > 0) move -= scratch.directions[i - 1] * scratch.lambda[i - 1];
      positionsWorldM[i] += inverseMasses[i] * move;
    }
    // A nearly straight taut chain between heavy ends is shortened mostly by sideways
    // moves, to which its length is only second-order sensitive: the linearised step
    // overshoots. Halve it (at most three times) while it makes the worst strain worse.
    const double previousStrain = stats.maxStrainAfter;
    stats.maxStrainAfter = maxChainStrain(positionsWorldM, restLengthsM);
    for (int halving = 0; halving < 3 && stats.maxStrainAfter > previousStrain; ++halving) {
      for (std::size_t i = 0; i < nodes; ++i)
        positionsWorldM[i] = 0.5 * (positionsWorldM[i] + scratch.previous[i]);
      stats.maxStrainAfter = maxChainStrain(positionsWorldM, restLengthsM);
    }
  }
  // Still over the limit after the iterations: finish with one follow-the-leader pass
  // (Müller et al. 2012) from the first node, which puts every segment within the limit
  // exactly, at the price of ignoring the masses in this last correction. The chain's
  // first node is the anchored one (the hand, or a tail's top); fixed nodes stay.
  if (stats.maxStrainAfter > maxStrain) {
    stats.usedFollowTheLeader = true;
    for (std::size_t j = 0; j < segments; ++j) {
      const Vec3 d = positionsWorldM[j + 1] - positionsWorldM[j];
      const double lengthM = d.norm();
      const double limitM = (1.0 + targetStrain) * restLengthsM[j];
      if (lengthM > limitM && inverseMasses[j + 1] > 0.0) positionsWorldM[j + 1] = positionsWorldM[j] + d * (limitM / lengthM);
    }
    stats.maxStrainAfter = maxChainStrain(positionsWorldM, restLengthsM);
  }
  return stats;
}

}  // namespace tako::physics
