#pragma once
/// aero/KiteDef: a kite as the seed paper describes it (§3.1, §3.6, §3.7): a flat
/// sail made of rectangles (a pitch set and a roll set), a bamboo frame, a bridle
/// point and tail attachment points, plus the plain data of its line and tails that
/// the physics needs. The JSON schema lives here (docs/kite-format.md lists every
/// field); loading validates it and names the file and the field of every error.
///
/// Frames: the kite file uses a "file frame" of its own choosing (usually the
/// outline's centre), with x across the span and y along the chord toward the top
/// edge, sail in the z = 0 plane, +z toward the windward face (the bridle side).
/// The body frame (DESIGN.md) has the same axes with its origin at the centre of
/// gravity; KiteMassProperties::cgM converts one to the other.

#include "tako/aero/Coefficients.h"

#include "tako/core/Json.h"
#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tako::aero {

/// One rectangle of the sail, in the kite file's frame.
struct RectangleDef {
  Vec2 centerM = Vec2::Zero();  ///< centre (m, file frame: x span, y chord)
  Vec2 sizeM = Vec2::Zero();    ///< width along x, height along y (m), both > 0
  /// Evaluation cells across x and along y: each cell samples its own airflow so that
  /// rotation gives pitch and roll damping (STACK.md "A kite that flies").
  std::int64_t cellsX = 1;
  std::int64_t cellsY = 1;
};

/// One straight frame spar, in the sail plane of the file frame.
struct SparDef {
  Vec2 fromM = Vec2::Zero();  ///< one end (m, file frame)
  Vec2 toM = Vec2::Zero();    ///< the other end (m, file frame)
};

/// The bamboo frame (§3.6): one section and material for every spar.
struct FrameDef {
  double sectionWidthM = 0.016;      ///< a: section width in the sail plane (m)
  double sectionHeightM = 0.016;     ///< h: section depth along the normal (m)
  double youngsModulusGpa = 1.0;     ///< E (GPa); bamboo ≈ 1 in the original code
  double linearDensityKgPerM = 0.0;  ///< spar mass per length (kg/m); 0 = included in the sail's areal density
  std::vector<SparDef> spars;        ///< every spar (may be empty)
  std::int64_t bowSpar = -1;         ///< index of the spar that bows under the line tension (Eq. 6), −1 for none
  std::int64_t bowGridPoints = 13;   ///< bow offsets grid size per side (the original's 13 × 13)
};

/// The flying line's plain data (physics builds the rope from it).
struct LineDef {
  double diameterM = 0.001;          ///< (m) real kite line ≈ 1 mm
  double massPerMKg = 0.001;         ///< (kg/m) ≈ 1 g/m
  double dragCoefficient = 1.2;      ///< cross-flow drag coefficient of a cylinder (–)
  double breakingStrengthN = 200.0;  ///< tension at which the line parts (N)
};

/// One ribbon tail (STACK.md's model).
struct TailDef {
  Vec2 attachM = Vec2::Zero();  ///< attachment point (m, file frame, on the sail)
  double lengthM = 0.8;         ///< (m)
  double widthM = 0.05;         ///< ribbon width (m)
  double massKg = 0.005;        ///< whole tail (kg)
  std::int64_t segments = 10;   ///< mass–spring segments
  double crossFlowCd = 1.2;     ///< drag coefficient across the ribbon (–)
  double tangentialCf = 0.1;    ///< friction coefficient along the ribbon (–)
};

/// A kite, one field per field of its JSON file (docs/kite-format.md).
struct KiteDef {
  std::string name;                                               ///< display name
  CoefficientModel coefficientModel = CoefficientModel::Bounded;  ///< "paper" | "bounded"
  /// AR = b/c used for the coefficients; absent → the outline's width / height.
  std::optional<double> aspectRatio;
  double arealDensityKgM2 = 0.2;       ///< sail mass per area (kg/m²)
  std::vector<RectangleDef> pitchSet;  ///< rectangles that differ in height (§3.7)
  std::vector<RectangleDef> rollSet;   ///< rectangles that differ in width; empty → the pitch set
  FrameDef frame;
  Vec3 bridleM = Vec3::Zero();  ///< bridle point (m, file frame; z ≥ 0 toward the windward face)
  LineDef line;
  std::vector<TailDef> tails;
  double yawDamping = 0.2;  ///< C in τ = −C·½ρ|U|·S·c²·(ω·n)·n (–)
};

/// Reads a kite file. Errors name the file and the field.
Result<KiteDef> loadKiteFile(const std::filesystem::path& path);
/// Reads a kite from a JSON object already opened by a reader (e.g. inline in a
/// scenario); errors go to that reader. Checks across fields (overlaps, a bridle off
/// the kite) are reported on `o`'s fields.
void parseKiteDef(json::Object& o, KiteDef& def);

/// Mass, centre of gravity and inertia derived from the sail rectangles (areal
/// density, pitch set) and the frame spars; never typed by hand.
struct KiteMassProperties {
  double massKg = 0.0;                  ///< (kg)
  Vec3 cgM = Vec3::Zero();              ///< centre of gravity (m, file frame)
  Mat3 inertiaBodyKgM2 = Mat3::Zero();  ///< inertia tensor about the CG, body axes (kg·m²)
};

/// Derives the mass properties of a valid def.
KiteMassProperties computeMassProperties(const KiteDef& def);

/// A file-frame point in the body frame (m, relative to the CG).
inline Vec3 fileToBody(const KiteMassProperties& mass, const Vec3& fileM) { return fileM - mass.cgM; }
/// The bridle point in the body frame (m, relative to the CG).
Vec3 bridleBodyM(const KiteDef& def, const KiteMassProperties& mass);
/// Every tail attachment point in the body frame (m, relative to the CG), in file order.
std::vector<Vec3> tailAttachBodyM(const KiteDef& def, const KiteMassProperties& mass);

/// The outline's bounding box in the file frame (m): min and max corners.
struct Outline {
  Vec2 minM = Vec2::Zero();  ///< lower-left corner (m, file frame)
  Vec2 maxM = Vec2::Zero();  ///< upper-right corner (m, file frame)
  /// Extent along x, the span b (m).
  double widthM() const { return maxM.x() - minM.x(); }
  /// Extent along y, the chord c (m).
  double heightM() const { return maxM.y() - minM.y(); }
};
/// The bounding box of the pitch set.
Outline outlineOf(const KiteDef& def);
/// The aspect ratio the coefficients use: the file's, else outline width / height.
double effectiveAspectRatio(const KiteDef& def);

}  // namespace tako::aero
