#include "tako/aero/KiteDef.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tako::aero {
namespace {

// Points on an edge count as on the kite; rounding in a file must not move a bridle off it.
constexpr double kEdgeToleranceM = 1e-9;

// Why: the largest kites are tens of metres across; bounding every coordinate and size at
// 100 m keeps areas, masses and inertias finite (an edge input to the content fuzz
// target, a 1e200 m sail, loaded with an infinite mass).
const json::Range kCoordinateM = json::Range::between(-100.0, 100.0);
const json::Range kSizeM{0.0, 100.0, true, false};

// A point [x, y] (the sail is flat, so most kite coordinates are 2D).
bool readVec2(json::Object& o, std::string_view key, Vec2& out, bool required, json::Range range = {}) {
  auto v = required ? o.value(key) : o.optValue(key);
  if (!v) return false;
  if (!v->isArray() || v->raw().size() != 2) {
    v->fail("expected [x, y] (two numbers), got " + json::describeValue(v->raw()));
    return false;
  }
  Vec2 r;
  for (std::size_t i = 0; i < 2; ++i) {
    json::Value item(o.reader(), v->raw()[i], v->path() + "[" + std::to_string(i) + "]");
    auto x = item.asNumber(range);
    if (!x) return false;
    r[static_cast<Eigen::Index>(i)] = *x;
  }
  out = r;
  return true;
}

// Cells [nx, ny]: whole numbers in [1, 16] (more would only cost time, not accuracy).
void readCells(json::Object& o, RectangleDef& rect) {
  auto v = o.optValue("cells");
  if (!v) return;
  if (!v->isArray() || v->raw().size() != 2) {
    v->fail("expected [nx, ny] (two whole numbers), got " + json::describeValue(v->raw()));
    return;
  }
  std::int64_t* outs[2] = {&rect.cellsX, &rect.cellsY};
  for (std::size_t i = 0; i < 2; ++i) {
    json::Value item(o.reader(), v->raw()[i], v->path() + "[" + std::to_string(i) + "]");
    auto x = item.asNumber(json::Range::between(1.0, 16.0));
    if (!x) return;
    if (std::floor(*x) != *x) {
      item.fail("expected a whole number in [1, 16], got " + json::describeValue(item.raw()));
      return;
    }
    *outs[i] = static_cast<std::int64_t>(*x);
  }
}

bool contains(const RectangleDef& r, const Vec2& p) {
  const Vec2 d = (p - r.centerM).cwiseAbs() - 0.5 * r.sizeM;
  return d.x() <= kEdgeToleranceM && d.y() <= kEdgeToleranceM;
}

double overlapArea(const RectangleDef& a, const RectangleDef& b) {
  const Vec2 lo = (a.centerM - 0.5 * a.sizeM).cwiseMax(b.centerM - 0.5 * b.sizeM);
  const Vec2 hi = (a.centerM + 0.5 * a.sizeM).cwiseMin(b.centerM + 0.5 * b.sizeM);
  const Vec2 d = (hi - lo).cwiseMax(Vec2::Zero());
  return d.x() * d.y();
}

double areaOf(const std::vector<RectangleDef>& set) {
  double a = 0.0;
  for (const auto& r : set) a += r.sizeM.prod();
  return a;
}

bool onKite(const KiteDef& def, const Vec2& p) {
  return std::any_of(def.pitchSet.begin(), def.pitchSet.end(), [&](const RectangleDef& r) { return contains(r, p); });
}

void readRectangleSet(json::Object& o, std::string_view key, std::vector<RectangleDef>& out, bool required) {
  o.array(
      key,
      [&](const json::Value& v, std::size_t) {
        auto r = v.asObject();
        if (!r) return;
        RectangleDef rect;
        readVec2(*r, "center_m", rect.centerM, true, kCoordinateM);
        // A zero-size rectangle has no area and no chord: reject it rather than divide by it.
        readVec2(*r, "size_m", rect.sizeM, true, kSizeM);
        readCells(*r, rect);
        out.push_back(rect);
      },
      1, required);
}

// Rectangles of one set tile the sail; overlapping ones would count area twice.
void checkNoOverlap(json::Object& o, std::string_view key, const std::vector<RectangleDef>& set) {
  for (std::size_t j = 0; j < set.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      const double a = overlapArea(set[i], set[j]);
      if (a > 1e-9 * std::min(set[i].sizeM.prod(), set[j].sizeM.prod()) && a > 1e-12) {
        o.reader().fail(o.pathOf(key) + "[" + std::to_string(j) + "]",
                        "overlaps " + std::string(key) + "[" + std::to_string(i) + "] by " + std::to_string(a) +
                            " m² (rectangles of one set must not overlap)");
        return;
      }
    }
  }
}

}  // namespace

void parseKiteDef(json::Object& o, KiteDef& def) {
  o.string("name", def.name);
  o.enumeration("coefficient_model", def.coefficientModel,
                {{"paper", CoefficientModel::Paper}, {"bounded", CoefficientModel::Bounded}}, false);
  double ar = 0.0;
  if (o.optNumber("aspect_ratio", ar, json::Range::above(0.0))) def.aspectRatio = ar;
  // A negative or zero areal density would give a kite of no or negative mass; above
  // 10 kg/m² (plywood) is no kite, and 1e308 gave an infinite inertia (the content fuzz target).
  o.optNumber("areal_density_kg_m2", def.arealDensityKgM2, json::Range{0.0, 10.0, true, false});
  readRectangleSet(o, "pitch_set", def.pitchSet, true);
  readRectangleSet(o, "roll_set", def.rollSet, false);
  o.vec3("bridle_m", def.bridleM, kCoordinateM);
  o.optNumber("yaw_damping", def.yawDamping, json::Range::atLeast(0.0));

  if (auto f = o.optObject("frame")) {
    // Why: from a 0.1 mm fibre to a 1 m beam, and from soft polymers (0.01 GPa) to steel and
    // beyond; a vanishing stiffness (the content fuzz target: 1e-300 GPa) overflowed
    // Eq. 6's bow to NaN.
    f->optNumber("section_width_m", def.frame.sectionWidthM, json::Range::between(1e-4, 1.0));
    f->optNumber("section_height_m", def.frame.sectionHeightM, json::Range::between(1e-4, 1.0));
    f->optNumber("youngs_modulus_gpa", def.frame.youngsModulusGpa, json::Range::between(0.01, 1000.0));
    f->optNumber("linear_density_kg_per_m", def.frame.linearDensityKgPerM, json::Range::atLeast(0.0));
    f->array(
        "spars",
        [&](const json::Value& v, std::size_t) {
          auto s = v.asObject();
          if (!s) return;
          SparDef spar;
          readVec2(*s, "from_m", spar.fromM, true, kCoordinateM);
          readVec2(*s, "to_m", spar.toM, true, kCoordinateM);
          if ((spar.toM - spar.fromM).norm() <= 0.0) s->fail("to_m", "a spar must have a length > 0");
          def.frame.spars.push_back(spar);
        },
        0, false);
    f->optInteger("bow_grid_points", def.frame.bowGridPoints, 2, 64);
    if (f->optInteger("bow_spar", def.frame.bowSpar, -1, 1000)) {
      const auto n = static_cast<std::int64_t>(def.frame.spars.size());
      if (def.frame.bowSpar >= n) {
        f->fail("bow_spar", "expected −1 or a spar index below " + std::to_string(n) + ", got " +
                                std::to_string(def.frame.bowSpar));
      } else if (def.frame.bowSpar >= 0) {
        // Eq. 6 bends a spar across the span about the y axis; a tilted spar is another model.
        const SparDef& s = def.frame.spars[static_cast<std::size_t>(def.frame.bowSpar)];
        if (std::abs(s.toM.y() - s.fromM.y()) > 1e-6 * (s.toM - s.fromM).norm()) {
          f->fail("bow_spar", "the bowing spar must lie along x (same y at both ends)");
        }
      }
    }
  }

  if (auto l = o.optObject("line")) {
    l->optNumber("diameter_m", def.line.diameterM, json::Range::above(0.0));
    l->optNumber("mass_per_m_kg", def.line.massPerMKg, json::Range::above(0.0));
    l->optNumber("drag_coefficient", def.line.dragCoefficient, json::Range::atLeast(0.0));
    l->optNumber("breaking_strength_n", def.line.breakingStrengthN, json::Range::above(0.0));
  }

  o.array(
      "tails",
      [&](const json::Value& v, std::size_t) {
        auto t = v.asObject();
        if (!t) return;
        TailDef tail;
        if (readVec2(*t, "attach_m", tail.attachM, true) && !def.pitchSet.empty() && !onKite(def, tail.attachM)) {
          t->fail("attach_m", "the tail is attached off the kite (the point lies outside every pitch_set rectangle)");
        }
        t->optNumber("length_m", tail.lengthM, json::Range::above(0.0));
        t->optNumber("width_m", tail.widthM, json::Range::above(0.0));
        t->optNumber("mass_kg", tail.massKg, json::Range::above(0.0));
        t->optInteger("segments", tail.segments, 1, 1000);
        t->optNumber("cross_flow_cd", tail.crossFlowCd, json::Range::atLeast(0.0));
        t->optNumber("tangential_cf", tail.tangentialCf, json::Range::atLeast(0.0));
        def.tails.push_back(tail);
      },
      0, false);

  // Checks across fields, reported at the field that is wrong.
  checkNoOverlap(o, "pitch_set", def.pitchSet);
  checkNoOverlap(o, "roll_set", def.rollSet);
  if (!def.rollSet.empty() && !def.pitchSet.empty()) {
    // Both sets describe the same sail (§3.7): their areas must agree.
    const double ap = areaOf(def.pitchSet), ar2 = areaOf(def.rollSet);
    if (std::abs(ap - ar2) > 0.01 * ap) {
      o.fail("roll_set", "covers " + std::to_string(ar2) + " m² but pitch_set covers " + std::to_string(ap) +
                             " m² (both sets must describe the same sail, within 1 %)");
    }
  }
  if (!def.pitchSet.empty() && o.has("bridle_m")) {
    if (!onKite(def, def.bridleM.head<2>())) {
      o.fail("bridle_m", "the bridle is off the kite (its x, y lie outside every pitch_set rectangle)");
    } else if (def.bridleM.z() < 0.0) {
      o.fail("bridle_m", "the bridle must be on the windward side (z ≥ 0), got z = " + std::to_string(def.bridleM.z()));
    }
  }
}

Result<KiteDef> loadKiteFile(const std::filesystem::path& path) {
  auto doc = json::parseFile(path);
  if (!doc.ok()) return doc.error();
  json::Reader reader(*doc, path.string());
  KiteDef def;
  if (auto o = reader.root()) parseKiteDef(*o, def);
  TAKO_TRY(reader.finish());
  return def;
}

KiteMassProperties computeMassProperties(const KiteDef& def) {
  // Thin plates and thin rods, each about its own centre, then moved to the CG
  // with the parallel-axis theorem.
  struct Piece {
    double massKg;
    Vec3 centreM;
    Mat3 inertiaKgM2;
  };
  std::vector<Piece> pieces;
  for (const auto& r : def.pitchSet) {
    const double m = def.arealDensityKgM2 * r.sizeM.prod();
    const double w2 = r.sizeM.x() * r.sizeM.x(), h2 = r.sizeM.y() * r.sizeM.y();
    Mat3 i = Mat3::Zero();
    i.diagonal() << m * h2 / 12.0, m * w2 / 12.0, m * (w2 + h2) / 12.0;
    pieces.push_back({m, Vec3(r.centerM.x(), r.centerM.y(), 0.0), i});
  }
  for (const auto& s : def.frame.spars) {
    const Vec3 a(s.fromM.x(), s.fromM.y(), 0.0), b(s.toM.x(), s.toM.y(), 0.0);
    const double len = (b - a).norm();
    const double m = def.frame.linearDensityKgPerM * len;
    if (m <= 0.0) continue;
    const Vec3 u = (b - a) / len;
    pieces.push_back({m, 0.5 * (a + b), m * len * len / 12.0 * (Mat3::Identity() - u * u.transpose())});
  }
  KiteMassProperties out;
  for (const auto& p : pieces) {
    out.massKg += p.massKg;
    out.cgM += p.massKg * p.centreM;
  }
  out.cgM /= out.massKg;
  for (const auto& p : pieces) {
    const Vec3 d = p.centreM - out.cgM;
    out.inertiaBodyKgM2 += p.inertiaKgM2 + p.massKg * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return out;
}

Vec3 bridleBodyM(const KiteDef& def, const KiteMassProperties& mass) { return fileToBody(mass, def.bridleM); }

std::vector<Vec3> tailAttachBodyM(const KiteDef& def, const KiteMassProperties& mass) {
  std::vector<Vec3> out;
  for (const auto& t : def.tails) out.push_back(fileToBody(mass, Vec3(t.attachM.x(), t.attachM.y(), 0.0)));
  return out;
}

Outline outlineOf(const KiteDef& def) {
  Outline o;
  o.minM = Vec2::Constant(std::numeric_limits<double>::infinity());
  o.maxM = -o.minM;
  for (const auto& r : def.pitchSet) {
    o.minM = o.minM.cwiseMin(r.centerM - 0.5 * r.sizeM);
    o.maxM = o.maxM.cwiseMax(r.centerM + 0.5 * r.sizeM);
  }
  return o;
}

double effectiveAspectRatio(const KiteDef& def) {
  if (def.aspectRatio) return *def.aspectRatio;
  const Outline o = outlineOf(def);
  return o.widthM() / o.heightM();
}

}  // namespace tako::aero
