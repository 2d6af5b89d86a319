#include "tako/physics/PhysicsDefs.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>

namespace tako::physics {
namespace {

// A value must be finite and strictly positive to build a body or a rope from it.
bool positive(double v) { return std::isfinite(v) && v > 0.0; }

Status fieldError(const char* def, const char* field, const std::string& message) {
  return makeError("", std::string(def) + "." + field, message);
}

}  // namespace

Status validate(const KiteBodyDef& def) {
  if (!positive(def.massKg)) return fieldError("KiteBodyDef", "massKg", "expected a positive finite mass");
  if (!def.inertiaBodyKgM2.allFinite() || !def.inertiaBodyKgM2.isApprox(def.inertiaBodyKgM2.transpose(), 1e-9))
    return fieldError("KiteBodyDef", "inertiaBodyKgM2", "expected a finite symmetric tensor");
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(def.inertiaBodyKgM2);
  if (!(eig.eigenvalues().minCoeff() > 0.0))
    return fieldError("KiteBodyDef", "inertiaBodyKgM2", "expected a positive definite tensor");
  if (!def.collisionHalfExtentsM.allFinite() || !(def.collisionHalfExtentsM.minCoeff() > 0.0))
    return fieldError("KiteBodyDef", "collisionHalfExtentsM", "expected positive half extents");
  if (!def.bridlePointBodyM.allFinite()) return fieldError("KiteBodyDef", "bridlePointBodyM", "expected finite values");
  for (const Vec3& p : def.tailPointsBodyM)
    if (!p.allFinite()) return fieldError("KiteBodyDef", "tailPointsBodyM", "expected finite values");
  return Status::success();
}

Status validate(const LineDef& def) {
  if (!positive(def.lengthM)) return fieldError("LineDef", "lengthM", "expected a positive length");
  if (!positive(def.segmentLengthM) || def.segmentLengthM > def.lengthM / 2.0)
    return fieldError("LineDef", "segmentLengthM", "expected a positive length of at most half the line");
  if (!positive(def.diameterM)) return fieldError("LineDef", "diameterM", "expected a positive diameter");
  if (!positive(def.massPerMeterKg)) return fieldError("LineDef", "massPerMeterKg", "expected a positive density");
  if (!std::isfinite(def.dragCoefficient) || def.dragCoefficient < 0.0)
    return fieldError("LineDef", "dragCoefficient", "expected a non-negative coefficient");
  if (!positive(def.maxStrain) || def.maxStrain > 0.5) return fieldError("LineDef", "maxStrain", "expected 0 < strain ≤ 0.5");
  if (!std::isfinite(def.maxLengthM) || def.maxLengthM < def.lengthM)
    return fieldError("LineDef", "maxLengthM", "expected at least lengthM");
  if (!std::isfinite(def.abrasiveness) || def.abrasiveness < 0.0)
    return fieldError("LineDef", "abrasiveness", "expected a non-negative number");
  if (!positive(def.cutStrengthNm)) return fieldError("LineDef", "cutStrengthNm", "expected a positive wear");
  return Status::success();
}

Status validate(const TailDef& def) {
  if (!positive(def.lengthM)) return fieldError("TailDef", "lengthM", "expected a positive length");
  if (!positive(def.widthM)) return fieldError("TailDef", "widthM", "expected a positive width");
  if (!positive(def.massKg)) return fieldError("TailDef", "massKg", "expected a positive mass");
  if (def.segments < 1 || def.segments > 1000) return fieldError("TailDef", "segments", "expected 1 to 1000");
  if (!std::isfinite(def.crossFlowCd) || def.crossFlowCd < 0.0)
    return fieldError("TailDef", "crossFlowCd", "expected a non-negative coefficient");
  if (!std::isfinite(def.tangentialCf) || def.tangentialCf < 0.0)
    return fieldError("TailDef", "tangentialCf", "expected a non-negative coefficient");
  if (!positive(def.maxStrain) || def.maxStrain > 0.5) return fieldError("TailDef", "maxStrain", "expected 0 < strain ≤ 0.5");
  return Status::success();
}

Status validate(const PhysicsWorldDef& def) {
  if (!def.gravityWorldMps2.allFinite()) return fieldError("PhysicsWorldDef", "gravityWorldMps2", "expected finite values");
  if (!std::isfinite(def.airDensityKgM3) || def.airDensityKgM3 < 0.0)
    return fieldError("PhysicsWorldDef", "airDensityKgM3", "expected a non-negative density");
  if (def.ropeIterations < 2 || def.ropeIterations > 1000)
    return fieldError("PhysicsWorldDef", "ropeIterations", "expected 2 to 1000 (1 diverges, STACK.md)");
  if (!std::isfinite(def.ropeVelocityDamping) || def.ropeVelocityDamping < 0.0 || def.ropeVelocityDamping > 1.0)
    return fieldError("PhysicsWorldDef", "ropeVelocityDamping", "expected 0 to 1");
  if (def.tailIterations < 2 || def.tailIterations > 1000)
    return fieldError("PhysicsWorldDef", "tailIterations", "expected 2 to 1000 (1 diverges, STACK.md)");
  if (def.projectionIterations < 1 || def.projectionIterations > 100)
    return fieldError("PhysicsWorldDef", "projectionIterations", "expected 1 to 100");
  if (!positive(def.maxHandSpeedMps)) return fieldError("PhysicsWorldDef", "maxHandSpeedMps", "expected a positive speed");
  if (!std::isfinite(def.handGroundClearanceM) || def.handGroundClearanceM < 0.0 || def.handGroundClearanceM > 10.0)
    return fieldError("PhysicsWorldDef", "handGroundClearanceM", "expected 0 to 10 m");
  if (!std::isfinite(def.tensionFilterTimeS) || def.tensionFilterTimeS < 0.0)
    return fieldError("PhysicsWorldDef", "tensionFilterTimeS", "expected a non-negative time");
  if (!positive(def.groundedSpeedMps)) return fieldError("PhysicsWorldDef", "groundedSpeedMps", "expected a positive speed");
  if (!positive(def.groundedAngularSpeedRadps))
    return fieldError("PhysicsWorldDef", "groundedAngularSpeedRadps", "expected a positive rate");
  if (!std::isfinite(def.groundedTimeS) || def.groundedTimeS < 0.0)
    return fieldError("PhysicsWorldDef", "groundedTimeS", "expected a non-negative time");
  if (!positive(def.runawaySpeedMps)) return fieldError("PhysicsWorldDef", "runawaySpeedMps", "expected a positive speed");
  if (!positive(def.runawayTensionN)) return fieldError("PhysicsWorldDef", "runawayTensionN", "expected a positive force");
  if (!std::isfinite(def.groundFriction) || def.groundFriction < 0.0)
    return fieldError("PhysicsWorldDef", "groundFriction", "expected a non-negative coefficient");
  if (!positive(def.stringContactRadiusM) || def.stringContactRadiusM > 0.5)
    return fieldError("PhysicsWorldDef", "stringContactRadiusM", "expected 0 < radius ≤ 0.5 m");
  if (!std::isfinite(def.stringFriction) || def.stringFriction < 0.0)
    return fieldError("PhysicsWorldDef", "stringFriction", "expected a non-negative coefficient");
  return Status::success();
}

}  // namespace tako::physics
