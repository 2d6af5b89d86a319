#pragma once
/// physics/ExtensionLimit: the paper's extension limit (§3.4), done as Goldenthal et
/// al. 2007's fast projection restricted to a chain. Each iteration linearises the
/// active length constraints C_j = |x_{j+1} − x_j| − (1 + ε_t)·l_j, solves the
/// tridiagonal system (∇C M⁻¹ ∇Cᵀ) δλ = C directly (Thomas algorithm, O(n)), and moves
/// the nodes by −M⁻¹ ∇Cᵀ δλ. Plain math, no Bullet; the caller corrects velocities.

#include "tako/core/Math.h"

#include <span>
#include <vector>

namespace tako::physics {

/// What one projection did.
struct ChainProjectionStats {
  int iterations = 0;             ///< iterations run (0 when already within the limit)
  double maxStrainBefore = 0.0;   ///< largest segment strain before the projection (–)
  double maxStrainAfter = 0.0;    ///< largest segment strain after it (–)
  bool usedFollowTheLeader = false;  ///< the iterations did not reach the limit; the finishing pass ran
  /// Position impulses (kg m, world) the projection applied through the first and the last
  /// segment to the first and the last node, whether or not those nodes could move; over a
  /// step dt the force on that end is impulse / dt² (it points into the chain).
  Vec3 startImpulseKgM = Vec3::Zero();
  Vec3 endImpulseKgM = Vec3::Zero();
};

/// Reusable work arrays, so that a projection per step allocates nothing.
struct ChainProjectionScratch {
  std::vector<Vec3> directions, previous;
  std::vector<double> lower, diagonal, upper, rhs, lambda;
  std::vector<unsigned char> active;
};

/// Largest strain |x_{j+1} − x_j| / l_j − 1 over the chain's segments (–).
double maxChainStrain(std::span<const Vec3> positionsWorldM, std::span<const double> restLengthsM);

/// Shortens every segment stretched past 0.9·maxStrain back to that (the margin keeps
/// the linearisation's residual inside the limit) while the other taut segments keep
/// their length and slack ones are free; runs only if some segment exceeds `maxStrain`,
/// for at most `maxIterations`
/// iterations (each step halved while it makes the worst strain worse) or until no
/// segment exceeds `maxStrain`; if some segment still does, one follow-the-leader pass
/// from the first node (Müller et al. 2012) finishes the job, so the result is always
/// within the limit (up to rounding). `positionsWorldM` (n nodes, m)
/// are moved in place; `inverseMasses` (n, 1/kg; 0 = fixed node) weight the moves;
/// `restLengthsM` has n − 1 entries.
ChainProjectionStats projectChainExtension(std::span<Vec3> positionsWorldM, std::span<const double> inverseMasses,
                                           std::span<const double> restLengthsM, double maxStrain, int maxIterations,
                                           ChainProjectionScratch& scratch);

}  // namespace tako::physics
