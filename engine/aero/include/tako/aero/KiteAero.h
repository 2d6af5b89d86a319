#pragma once
/// aero/KiteAero — the aerodynamics module's main interface.
///
/// Owns: the kite's evaluation elements (the pitch set's and the roll set's rectangles,
/// each split into cells), lift and drag per element (Eq. 1, 2) from the coefficient
/// models, the two-dimensional working point (§3.2, §3.3), the sum of forces and
/// moments about the centre of gravity, and yaw damping. Must not know: Bullet, the
/// wind grid, strings, tails or time stepping. Plain state in, plain loads out; the
/// simulation samples the wind at elementPointsBody() and applies the loads.
///
/// The rules (docs/aero.md "Force and moment"):
///  - each element feels the full relative airflow U = wind − (v + ω × r) at its cell
///    centre; α = asin(|Û·n|); one lift and one drag per element;
///  - that force acts at a working point moved from the cell centre by the rectangle's
///    working-point offset: chordwise from r(α) of U projected on the body y–z plane,
///    spanwise from r(α) of U projected on the z–x plane, toward the edge where the
///    air arrives;
///  - with two sets, the force is the mean of the two sets (both cover the whole sail,
///    so nothing is counted twice); the pitch moment (body x) comes from the pitch set,
///    the roll moment (body y) from the roll set, the yaw moment (body z) from both;
///  - yaw damping τ = −C·½ρ|U|·S·c²·(ω·n)·n.

#include "tako/aero/Coefficients.h"
#include "tako/aero/KiteDef.h"

#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <optional>
#include <span>
#include <vector>

namespace tako::aero {

/// The kite's rigid-body state as the simulation knows it.
struct KiteAeroState {
  Vec3 cgPositionWorldM = Vec3::Zero();              ///< centre of gravity (m, world)
  Quat orientationWorldFromBody = Quat::Identity();  ///< rotates body vectors into the world
  Vec3 velocityWorldMps = Vec3::Zero();              ///< CG velocity (m/s, world)
  Vec3 angularVelocityWorldRadps = Vec3::Zero();     ///< (rad/s, world)
  double areaFactor = 1.0;                           ///< S / S_init from FrameDeflection (–), in (0, 1]
};

/// The aerodynamic loads on the kite.
struct AeroLoads {
  Vec3 forceWorldN = Vec3::Zero();           ///< total aerodynamic force (N, world)
  Vec3 momentAboutCgWorldNm = Vec3::Zero();  ///< total moment about the CG incl. yaw damping (N·m, world)
  Vec3 yawDampingWorldNm = Vec3::Zero();     ///< the yaw-damping part of the moment (N·m, world)
  double meanAirspeedMps = 0.0;              ///< area-weighted mean |U| over elements (m/s)
};

/// Which set an element belongs to.
enum class ElementSet { Both, Pitch, Roll };

/// One element's evaluation, for debug drawing and tests (off the hot path).
struct ElementDiagnostics {
  ElementSet set = ElementSet::Both;
  Vec3 cellCentreBodyM = Vec3::Zero();          ///< where the wind was sampled (m, body)
  Vec3 workingPointBodyM = Vec3::Zero();        ///< where the force acts (m, body)
  Vec3 workingPointWorldM = Vec3::Zero();       ///< the same point in the world (m)
  Vec3 relativeAirflowWorldMps = Vec3::Zero();  ///< U (m/s, world)
  Vec3 forceWorldN = Vec3::Zero();              ///< lift + drag of this element before set weighting (N, world)
  double forceWeight = 1.0;                     ///< the element's share in the total force (1, or ½ with two sets)
  Vec3 momentWeightBody = Vec3::Ones();         ///< per body axis, the element's share in the moment
  double alphaRad = 0.0;                        ///< angle of attack of the full U (rad)
  double alphaPitchRad = 0.0;                   ///< α of U projected on the body y–z plane (rad)
  double alphaRollRad = 0.0;                    ///< α of U projected on the body z–x plane (rad)
  double cl = 0.0, cd = 0.0;                    ///< coefficients used (–)
};

/// A kite's aerodynamics, built once from its def.
class KiteAero {
 public:
  /// Builds the evaluator. `modelOverride` replaces the kite file's coefficient model
  /// (a global setting). Fails on a def without rectangles.
  static Result<KiteAero> create(const KiteDef& def, const CoefficientTables& tables,
                                 std::optional<CoefficientModel> modelOverride = std::nullopt);

  /// Where to sample the wind: one point per element (m, body frame).
  std::span<const Vec3> elementPointsBody() const { return m_points; }
  /// The number of elements (pitch-set cells, then roll-set cells).
  std::size_t elementCount() const { return m_points.size(); }

  /// Loads from the wind at each element (m/s, world; one per elementPointsBody(), in
  /// order) and the air density (kg/m³). The hot path: no allocation.
  AeroLoads evaluate(const KiteAeroState& state, std::span<const Vec3> windWorldAtElements,
                     double airDensityKgM3) const;
  /// The same with one wind for the whole kite (m/s, world).
  AeroLoads evaluate(const KiteAeroState& state, const Vec3& uniformWindWorldMps, double airDensityKgM3) const;
  /// The same, also filling one ElementDiagnostics per element.
  AeroLoads evaluateWithDiagnostics(const KiteAeroState& state, std::span<const Vec3> windWorldAtElements,
                                    double airDensityKgM3, std::vector<ElementDiagnostics>& out) const;

  /// CL, CD at α (rad) from this kite's cached curves (1024 steps of tan α/(1 + tan α), linear).
  Coefficients coefficientsAt(double alphaRad) const;
  /// r(α) (–) from the cached curve.
  double workingPointAt(double alphaRad) const;

  /// The coefficient model in use (the file's, or the override).
  CoefficientModel model() const { return m_model; }
  double aspectRatio() const { return m_aspectRatio; }  ///< b/c used for the coefficients (–)
  double sailAreaM2() const { return m_areaM2; }        ///< S_init of the pitch set (m²)
  double chordM() const { return m_chordM; }            ///< outline height c (m)
  double spanM() const { return m_spanM; }              ///< outline width b (m)
  /// Mass (kg), CG (m, file frame) and inertia about the CG (kg·m², body axes).
  const KiteMassProperties& massProperties() const { return m_mass; }
  Vec3 bridleBodyM() const { return m_bridleBodyM; }                         ///< (m, body)
  const std::vector<Vec3>& tailAttachBodyM() const { return m_tailsBodyM; }  ///< (m, body)
  double yawDamping() const { return m_yawDamping; }                         ///< C (–)

 private:
  struct Element {
    Vec3 centreBodyM;       // cell centre (m, body)
    double areaM2;          // cell area (m²)
    double halfChordM;      // half the parent rectangle's height (m)
    double halfSpanM;       // half the parent rectangle's width (m)
    double chordM;          // parent height (m)
    double spanM;           // parent width (m)
    double forceWeight;     // share of the total force
    Vec3 momentWeightBody;  // share of the moment per body axis
    ElementSet set;
  };
  // The hot path works on batches of kBatch elements held as arrays (structure of
  // arrays), so that Eigen evaluates two elements per SIMD instruction.
  static constexpr int kBatch = 8;
  using Lane = Eigen::Array<double, kBatch, 1>;
  struct Batch {
    Lane cx, cy;            // cell centre (m, body; z = 0)
    Lane area;              // cell area (m²); 0 for padding
    Lane halfChord, chord;  // parent rectangle's height (m)
    Lane halfSpan, span;    // parent rectangle's width (m)
    Lane forceWeight;       // share of the force
    Lane mwx, mwy, mwz;     // share of the moment per body axis
  };
  AeroLoads evaluateBatches(const KiteAeroState& state, const Vec3* windWorld, const Vec3* uniformWindBody,
                            double rho) const;
  // The scalar reference path (diagnostics); the batched path must agree with it.
  template <class WindAt>
  AeroLoads evaluateImpl(const KiteAeroState& state, WindAt windAt, double rho,
                         std::vector<ElementDiagnostics>* diag) const;
  double lookup(const std::vector<double>& curve, double pseudoAngle) const;
  // The yaw damping and the world-frame loads from the body-frame sums (both paths end here).
  AeroLoads assembleLoads(const Mat3& worldFromBody, const Vec3& forceBody, const Vec3& momentBody,
                          double meanAirspeedMps, double yawRateBodyRadps, double rho, double areaFactor) const;
  Coefficients lookupLiftDrag(double pseudoAngle) const;

  std::vector<Element> m_elements;
  std::vector<Batch> m_batches;
  double m_weightedAreaM2 = 0.0;  // Σ forceWeight·area, the normaliser of the mean airspeed
  std::vector<Vec3> m_points;
  std::vector<double> m_clcd;  // CL, CD interleaved, over 0–90° on the pseudo-angle grid (KiteAero.cpp)
  std::vector<double> m_r;     // r on the same grid
  CoefficientModel m_model = CoefficientModel::Bounded;
  double m_aspectRatio = 1.0;
  double m_areaM2 = 0.0;
  double m_chordM = 0.0;
  double m_spanM = 0.0;
  double m_yawDamping = 0.2;
  KiteMassProperties m_mass;
  Vec3 m_bridleBodyM = Vec3::Zero();
  std::vector<Vec3> m_tailsBodyM;
};

}  // namespace tako::aero
