#include "Analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace tako::design {

Oscillation analyseOscillation(const std::vector<double>& timesS, const std::vector<double>& values, double fromS,
                               double noiseFloor) {
  Oscillation out;
  const std::size_t n = std::min(timesS.size(), values.size());
  if (n < 8) return out;
  // The settled value: the mean of the last quarter, where a damped kite has stopped
  // moving and a limit cycle averages out.
  double settled = 0.0;
  const std::size_t tail = n - n / 4;
  for (std::size_t i = tail; i < n; ++i) settled += values[i];
  settled /= static_cast<double>(n - tail);

  // One extreme per half-cycle (a lobe between two crossings of the settled value), so
  // a wobble on a lobe cannot count as a cycle of its own. The lobe under way at `fromS`
  // is skipped: it is cut short and its extreme would be wherever the cut fell.
  std::vector<double> peakT, peakA;
  int sign = 0;            // the current lobe's side: +1, −1, 0 before the first crossing
  bool counting = false;   // after the first crossing past fromS
  double lobeMax = 0.0, lobeT = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (timesS[i] < fromS) continue;
    const double d = values[i] - settled;
    const int s = d > 0.0 ? 1 : -1;
    if (sign != 0 && s != sign) {
      if (counting) {
        if (lobeMax < noiseFloor) {
          if (!peakA.empty()) break;  // the oscillation has died into the noise
        } else {
          peakT.push_back(lobeT);
          peakA.push_back(lobeMax);
        }
      }
      counting = true;
      lobeMax = 0.0;
    }
    sign = s;
    if (std::abs(d) > lobeMax) { lobeMax = std::abs(d); lobeT = timesS[i]; }
  }
  out.peaks = static_cast<int>(peakA.size());
  if (peakA.empty()) return out;
  out.firstAmplitude = peakA.front();
  if (peakA.size() < 3) return out;
  // Frequency from the mean half-period; damping from the logarithmic decrement per full
  // cycle over all the half-cycles fitted, δ = 2 ln(A₁/Aₙ)/(n−1), and
  // ζ = δ/√(4π² + δ²) (the exact relation for a linear second-order system, not the
  // small-damping approximation δ/2π).
  const double halfCycles = static_cast<double>(peakA.size() - 1);
  out.frequencyHz = halfCycles / (2.0 * (peakT.back() - peakT.front()));
  const double delta = 2.0 * std::log(peakA.front() / peakA.back()) / halfCycles;
  out.dampingRatio = delta / std::sqrt(4.0 * std::numbers::pi * std::numbers::pi + delta * delta);
  return out;
}

const std::vector<DesignField>& designFields() {
  static const std::vector<DesignField> fields = {
      {"bridle_y_m", "the bridle point along the chord (m, file frame; + toward the top edge)"},
      {"bridle_z_m", "the bridle point's height in front of the sail (m, ≥ 0)"},
      {"tail_length_m", "every tail's length (m)"},
      {"youngs_modulus_gpa", "the frame's Young's modulus, its stiffness (GPa)"},
      {"aspect_ratio", "span / chord, reshaping the sail, spars, bridle and tails at constant area (–)"},
      {"areal_density_kg_m2", "the sail's mass per area (kg/m²)"},
      {"yaw_damping", "the yaw damping coefficient C (–)"},
  };
  return fields;
}

namespace {

Error unknownField(const std::string& field) {
  std::string names;
  for (const DesignField& f : designFields()) names += std::string(names.empty() ? "" : ", ") + f.name;
  return makeError("", "--vary", "unknown design field \"" + field + "\" (known: " + names + ")");
}

// Scales every x in the file frame by sx and every y by sy (the aspect-ratio reshape).
void scaleFileFrame(aero::KiteDef& k, double sx, double sy) {
  auto scale2 = [&](Vec2& v) { v = Vec2(v.x() * sx, v.y() * sy); };
  for (auto* set : {&k.pitchSet, &k.rollSet})
    for (aero::RectangleDef& r : *set) { scale2(r.centerM); scale2(r.sizeM); }
  for (aero::SparDef& s : k.frame.spars) { scale2(s.fromM); scale2(s.toM); }
  k.bridleM = Vec3(k.bridleM.x() * sx, k.bridleM.y() * sy, k.bridleM.z());
  for (aero::TailDef& t : k.tails) scale2(t.attachM);
}

}  // namespace

Result<double> fieldValue(const aero::KiteDef& kite, const std::string& field) {
  if (field == "bridle_y_m") return kite.bridleM.y();
  if (field == "bridle_z_m") return kite.bridleM.z();
  if (field == "tail_length_m") {
    if (kite.tails.empty()) return makeError("", "--vary", "tail_length_m: the kite \"" + kite.name + "\" has no tails");
    return kite.tails.front().lengthM;
  }
  if (field == "youngs_modulus_gpa") return kite.frame.youngsModulusGpa;
  if (field == "aspect_ratio") return aero::effectiveAspectRatio(kite);
  if (field == "areal_density_kg_m2") return kite.arealDensityKgM2;
  if (field == "yaw_damping") return kite.yawDamping;
  return unknownField(field);
}

Status applyField(aero::KiteDef& kite, const std::string& field, double value) {
  auto bad = [&](const std::string& why) {
    char v[32];
    std::snprintf(v, sizeof v, "%.6g", value);
    return makeError("", "--vary", field + " = " + v + ": " + why);
  };
  if (!std::isfinite(value)) return bad("not a finite number");
  if (field == "bridle_y_m") {
    // The bridle must stay over the sail, as the kite loader requires.
    const aero::Outline o = aero::outlineOf(kite);
    if (value < o.minM.y() || value > o.maxM.y())
    {
      char span[96];
      std::snprintf(span, sizeof span, "off the sail (the outline spans y %.3g to %.3g m)", o.minM.y(), o.maxM.y());
      return bad(span);
    }
    kite.bridleM.y() = value;
  } else if (field == "bridle_z_m") {
    if (value < 0.0) return bad("must be ≥ 0 (the bridle is on the windward face)");
    kite.bridleM.z() = value;
  } else if (field == "tail_length_m") {
    if (kite.tails.empty()) return bad("the kite \"" + kite.name + "\" has no tails");
    if (!(value > 0.0)) return bad("must be > 0");
    for (aero::TailDef& t : kite.tails) t.lengthM = value;
  } else if (field == "youngs_modulus_gpa") {
    if (!(value > 0.0)) return bad("must be > 0");
    kite.frame.youngsModulusGpa = value;
  } else if (field == "aspect_ratio") {
    if (!(value > 0.0)) return bad("must be > 0");
    // Constant area: span × s, chord / s with s = √(AR / AR₀), so AR = AR₀ s².
    const double s = std::sqrt(value / aero::effectiveAspectRatio(kite));
    scaleFileFrame(kite, s, 1.0 / s);
    if (kite.aspectRatio) kite.aspectRatio = value;
  } else if (field == "areal_density_kg_m2") {
    if (!(value > 0.0)) return bad("must be > 0");
    kite.arealDensityKgM2 = value;
  } else if (field == "yaw_damping") {
    if (value < 0.0) return bad("must be ≥ 0");
    kite.yawDamping = value;
  } else {
    return unknownField(field);
  }
  return Status::success();
}

Flyability judgeFlight(const std::string& status, const std::string& kiteState, bool everGrounded,
                       double elevationMeanDeg, double minElevationDeg) {
  if (status != "ok") return {false, "the run ended " + status};
  if (kiteState != "flying") return {false, "the kite ended " + kiteState};
  if (everGrounded) return {false, "the kite touched the ground"};
  if (!(elevationMeanDeg >= minElevationDeg)) {
    char s[96];
    std::snprintf(s, sizeof s, "the line stays low (%.1f° < %.0f°)", elevationMeanDeg, minElevationDeg);
    return {false, s};
  }
  return {true, ""};
}

}  // namespace tako::design
