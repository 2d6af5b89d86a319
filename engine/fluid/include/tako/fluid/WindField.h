#pragma once
/// fluid/WindField: the wind. Stam's stable fluids (1999) on a staggered grid that
/// fills the flying field: semi-Lagrangian advection, optional implicit diffusion,
/// and a pressure projection solved to a stated residual by MIC(0)-preconditioned
/// conjugate gradients. Terrain cells are solid (no flow into them), the upwind
/// faces take the log-law inflow with seeded gusts (the paper's "force on a plane",
/// §4.1), downwind faces are open (p = 0), the top is a free-slip lid. Velocity
/// anywhere by trilinear interpolation. One-way: nothing here knows kites or
/// Bullet, and nothing here starts threads (the simulation owns them).

#include "tako/core/Heightfield.h"
#include "tako/core/Math.h"
#include "tako/core/Rng.h"
#include "tako/core/StateHash.h"
#include "tako/fluid/EnvironmentDef.h"
#include "tako/fluid/Gusts.h"
#include "tako/fluid/MacVelocity.h"

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace tako::fluid {

/// What the last projection did.
struct SolverStats {
  int iterations = 0;             ///< conjugate-gradient iterations
  double residualBeforeRms = 0.0; ///< RMS divergence (1/s) over fluid cells before projection
  double residualAfterRms = 0.0;  ///< RMS divergence (1/s) after (the solver's own residual)
  double residualWarmStartRms = 0.0; ///< RMS residual (1/s) of the warm start, before the first iteration
  /// Estimate (an upper one) of the RMS divergence (1/s) that rounding the
  /// single-precision face values leaves, which no solve can go below: the solve stops at
  /// tolerance × before, or when a round no longer reduces the divergence (at this floor).
  double residualFloorRms = 0.0;
  /// after / before (0 when there was nothing to remove).
  double relativeResidual() const { return residualBeforeRms > 0.0 ? residualAfterRms / residualBeforeRms : 0.0; }
};

/// A read-only copy of the wind for the renderer, safe to read while the solver steps.
struct WindSnapshot {
  MacVelocity velocity;
  std::vector<std::uint8_t> solidCells;  ///< 1 = terrain cell, index i + nx·(j + ny·k)
  double timeS = 0.0;                    ///< wind time (s) since the field was built
  SolverStats stats;
  Vec3 velocityAt(const Vec3& pointWorldM) const { return velocity.velocityAt(pointWorldM); }
};

class PressureSolver;
struct GhostedField;

/// The domain's six faces, in the order −X, +X, −Y (ground), +Y (top), −Z, +Z.
enum class Side { MinX = 0, MaxX = 1, MinY = 2, MaxY = 3, MinZ = 4, MaxZ = 5 };

class WindField {
 public:
  /// Builds the grid for `def` over `terrain` (m, world), sized for a line of
  /// `lineLengthM` (≤ 0: the def's default), with gusts drawn from sub-streams of
  /// `rng`. Starts from the log-law profile, projected to be divergence-free.
  WindField(const EnvironmentDef& def, Heightfield terrain, const Rng& rng, double lineLengthM = 0.0);
  WindField(WindField&&) noexcept;
  WindField& operator=(WindField&&) noexcept;
  ~WindField();

  /// Advances the wind by dtS (s); the simulation calls it every 10 ms by default.
  void step(double dtS);
  /// Wind velocity (m/s, world) at a point (m, world), trilinear; continuous everywhere,
  /// the edge values continue outside the grid, faces inside terrain are zero.
  Vec3 velocityAt(const Vec3& pointWorldM) const { return m_vel.velocityAt(pointWorldM); }
  /// velocityAt for many points (string and tail nodes); out.size() == points.size().
  void sample(std::span<const Vec3> pointsWorldM, std::span<Vec3> outMps) const { m_vel.sample(pointsWorldM, outMps); }
  /// Changes the mean speed (m/s, at the reference height) and direction (deg toward,
  /// 0 = +X, 90 = +Z) while running; the air inside follows through the inflow. Speeds
  /// below 0 are taken as 0. Crossing a multiple of 90° rebuilds the operator (see docs/wind.md).
  void setWind(double speedMps, double directionDeg);
  double speedMps() const { return m_speedMps; }
  double directionDeg() const { return m_directionDeg; }

  const Heightfield& terrain() const { return m_terrain; }
  const Domain& domain() const { return m_domain; }
  const MacVelocity& velocity() const { return m_vel; }
  /// True for a terrain cell (i, j, k).
  bool isSolid(int i, int j, int k) const;
  /// True when the side is open (outflow, p = 0); otherwise its velocity is prescribed.
  bool isOutflow(Side side) const { return m_outflow[static_cast<std::size_t>(side)]; }
  /// The prescribed inflow velocity (m/s, world) at a height above ground (m), now.
  Vec3 inflowVelocity(double heightAboveGroundM) const;
  /// The gust and turbulence state driving the inflow.
  const GustModel& gusts() const { return m_gusts; }

  /// A copy of the current wind for other threads.
  std::shared_ptr<const WindSnapshot> snapshot() const;
  /// What the last projection did.
  const SolverStats& stats() const { return m_stats; }
  /// RMS discrete divergence (1/s) of the current field over fluid cells, measured afresh.
  double divergenceRms() const;
  double timeS() const { return m_timeS; }
  void hashInto(StateHash& h) const;
  /// For tests: the largest difference (m/s) between what the next advection will read
  /// (the field's ghost slots and the Courant test's maxima) and a fresh fill of them
  /// from the faces; 0 when they agree, −1 when the next advection will make them itself.
  double advectionGhostMismatchMps() const;

 private:
  struct InflowFace {
    std::uint32_t index;  // into the component's array
    double factor;        // log-law factor at the face
  };
  struct InnerFace {
    std::uint32_t inner = 0, outer = 0;        // the plane's inner and outer normal faces
    std::array<std::uint32_t, 4> tangent{};    // the cell's tangential faces: (a0, a1) on tangentAxis[0], (b0, b1) on [1]
    std::array<std::uint8_t, 2> tangentAxis{};
    std::uint8_t axis = 0;                     // the plane's normal axis
    double sign = 1.0;                         // +1 on a min side, −1 on a max side
    double keep = 1.0;                         // 0 when the inner face touches terrain
  };
  void buildGeometry();
  void buildInnerFaces();
  void imposeInflow(MacVelocity& field, const Vec3& inflowMps) const;
  void classifySides();
  void advect(double dtS);
  void advectNear(double dtS);
  void diffuse(double dtS);
  void applyBoundaries();
  SolverStats projectAndCopy(double tolerance, int maxIterations, const Vec3& inflowChange);

  EnvironmentDef m_def;
  Heightfield m_terrain;
  Domain m_domain;
  MacVelocity m_vel, m_next;
  std::vector<std::uint8_t> m_solid;
  std::vector<double> m_uKeep, m_vKeep, m_wKeep;
  std::array<std::vector<std::uint32_t>, 3> m_closedFaces;  // faces with keep 0: terrain, ground, lid
  // Faces forced to the inflow, indexed by Side (the ±Y lists stay empty) and component.
  std::array<std::array<std::vector<InflowFace>, 3>, 6> m_inflow;
  // The same faces (and the closed ones) as runs of equally spaced indices, in list order,
  // for the boundary pass: a run of faces one apart is one vectorised loop.
  struct FaceRun {
    std::uint32_t start = 0, count = 0, stride = 1;
    std::uint32_t from = 0;  // the run's first face in its list (and factor array)
  };
  std::array<std::array<std::vector<FaceRun>, 3>, 6> m_inflowRuns;
  std::array<std::array<std::vector<double>, 3>, 6> m_inflowFactors;  // factor per face, list order
  std::array<std::vector<FaceRun>, 3> m_closedRuns;
  static std::vector<FaceRun> faceRuns(const std::vector<std::uint32_t>& indices);
  std::vector<InnerFace> m_innerFaces;
  // The same faces as runs of one plane orientation (the ±X planes', then the ±Z planes'),
  // each field in its own array, for the boundary pass's vectorised loop.
  struct InnerRun {
    std::uint8_t axis = 0, tangentA = 0, tangentB = 0;
    std::vector<std::uint32_t> inner, outer, a0, a1, b0, b1;
    std::vector<double> signH, keep;  // sign·h along the axis, and keep
  };
  std::vector<InnerRun> m_innerRuns;
  static void innerFacesRun(float* n, const float* a, const float* b, double ha, double hb, const InnerRun& run);
  // The field's lattice (MacVelocity's ghost-padded one, shared by the three components)
  // as advection's kernels index it.
  struct Lattice {
    int px = 0, py = 0, pz = 0;
    std::ptrdiff_t sy = 0, sz = 0;
    std::ptrdiff_t at(int i, int j, int k) const { return (i + 1) + sy * (j + 1) + sz * (k + 1); }
  };
  Lattice m_lattice;
  // The projection fills the ghost slots as it finishes (see PressureSolver's
  // GhostedField), so advection need not; `fresh` says they are current.
  std::unique_ptr<GhostedField> m_ghosts;
  std::array<std::vector<std::uint8_t>, 3> m_skipPlane;  // per component and z-plane: 1 = all overwritten by the boundary
  std::array<int, 2> m_uColumns{};  // the first column of u advection computes, and how many (the rest are prescribed)
  std::array<bool, 6> m_outflow{};
  std::unique_ptr<PressureSolver> m_pressure;
  GustModel m_gusts;
  SolverStats m_stats;
  Vec3 m_inflowMps = Vec3::Zero(), m_lastInflowMps = Vec3::Zero();
  double m_speedMps = 0.0, m_directionDeg = 0.0, m_timeS = 0.0;
};

}  // namespace tako::fluid
