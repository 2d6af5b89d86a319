#include "tako/assets/KiteImport.h"

#include "Bake.h"
#include "tako/assets/MeshImport.h"
#include "tako/core/Log.h"
#include "tako/core/Paths.h"

#include <Eigen/Eigenvalues>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <system_error>

namespace tako::assets {
namespace fs = std::filesystem;
namespace {

// Sizes a kite can have (m): a 10 cm toy to the 20 m giant wan-wan of Naruto.
constexpr double kMinSideM = 0.1;
constexpr double kMaxSideM = 20.0;
// Texture sides (px) of the baked picture: at least enough for a bold painting, at
// most 1 mm per pixel on a 2 m kite.
constexpr int kMinTexturePx = 512;
constexpr int kMaxTexturePx = 2048;

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}
// A percentage with one decimal ("2.6 %" reads better than "2.6e-13").
std::string pct(double fraction) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * fraction + 0.0 << " %";
  return s.str();
}

std::string fmtVec(const Vec3& v) {
  std::ostringstream s;
  s << std::setprecision(3) << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

// Rounds file coordinates to a nanometre: it only trims the binary noise of sums
// (0.30000000000000004) from kite.json; the rectangles are on a micrometre grid.
double tidy(double x) { return std::round(x * 1e9) / 1e9 + 0.0; }
json::OrderedJson vec2(const Vec2& v) { return json::OrderedJson::array({tidy(v.x()), tidy(v.y())}); }

json::OrderedJson rectJson(const aero::RectangleDef& r) {
  return {{"center_m", vec2(r.centerM)}, {"size_m", vec2(r.sizeM)}, {"cells", {r.cellsX, r.cellsY}}};
}

// Why: the surface's second moment about its centroid is what "principal axes of the
// vertices" means for a mesh whose vertices may be unevenly spread; each triangle
// contributes exactly A/12·(Σ vᵢvᵢᵀ + s sᵀ) (s = Σ vᵢ) and its centroid ·A.
struct SurfaceMoments {
  double areaM2 = 0.0;
  Vec3 centroid = Vec3::Zero();
  Mat3 covariance = Mat3::Zero();
  Vec3 windingNormalSum = Vec3::Zero();  ///< Σ area-weighted triangle normals (from winding)
};

SurfaceMoments surfaceMoments(const std::vector<Vec3>& P, const std::vector<std::uint32_t>& idx) {
  SurfaceMoments m;
  Mat3 second = Mat3::Zero();
  // Relative to the first vertex, so far-from-origin meshes lose no precision.
  const Vec3 o = P[idx[0]];
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    const Vec3 a = P[idx[t]] - o, b = P[idx[t + 1]] - o, c = P[idx[t + 2]] - o;
    const Vec3 cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    m.windingNormalSum += 0.5 * cross;
    if (!(area > 0.0)) continue;
    const Vec3 s = a + b + c;
    m.areaM2 += area;
    m.centroid += area * s / 3.0;
    second += area / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (m.areaM2 > 0.0) {
    m.centroid /= m.areaM2;
    m.covariance = second / m.areaM2 - m.centroid * m.centroid.transpose();
    m.centroid += o;
  }
  return m;
}

std::string axisName(const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i]) > 0.999) {
      std::string s(1, v[i] > 0 ? '+' : '-');
      s.push_back("xyz"[i]);
      return s;
    }
  }
  return fmtVec(v);
}

// The unit guess: metres when the longest side is a plausible kite in metres, else
// centimetres (FBX's default, Blender's "cm" scenes), else millimetres (CAD).
std::optional<double> guessUnit(double longestUnits, std::string& why) {
  for (const auto& [scale, name] : {std::pair{1.0, "m"}, std::pair{0.01, "cm"}, std::pair{0.001, "mm"}}) {
    const double l = longestUnits * scale;
    if (l >= kMinSideM && l <= 10.0) {
      why = std::string("guessed unit: ") + name + " (longest side " + fmt(longestUnits) + " units → " + fmt(l) +
            " m; pass --unit or --span-m to say otherwise)";
      return scale;
    }
  }
  return std::nullopt;
}

std::string fieldList(const json::Json& object) {
  std::string keys;
  for (const auto& item : object.items()) {
    if (!keys.empty()) keys.append(", ");
    keys.append(item.key());
  }
  return keys;
}

std::size_t usedMaterials(const SourceMesh& src) {
  std::vector<bool> used(src.materials.size(), false);
  for (std::uint32_t m : src.triangleMaterial) used[m] = true;
  return static_cast<std::size_t>(std::count(used.begin(), used.end(), true));
}

// The kite file as people write it: one field per line, one rectangle, spar or tail per line.
std::string jsonText(const json::OrderedJson& j) {
  std::string out = "{\n";
  std::size_t i = 0;
  for (const auto& item : j.items()) {
    out += "  " + json::OrderedJson(item.key()).dump() + ": ";
    const auto& v = item.value();
    if (v.is_array() && !v.empty() && v.front().is_object()) {
      out += "[\n";
      for (std::size_t k = 0; k < v.size(); ++k) out += "    " + v[k].dump() + (k + 1 < v.size() ? ",\n" : "\n");
      out += "  ]";
    } else {
      out += v.dump();
    }
    out += ++i < j.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

Status writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return makeError(path.string(), "", "cannot write the file");
  return Status::success();
}

}  // namespace

Status checkKiteName(const std::string& name) {
  const bool plain = !name.empty() && name.size() <= 64 && name.front() != '.' && name.front() != '-' &&
                     std::all_of(name.begin(), name.end(), [](char c) {
                       return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
                     });
  if (!plain)
    return makeError("<import>", "--name",
                     "\"" + name + "\" is not a plain kite name: use 1–64 letters, digits, '-' or '_' (the kite goes to "
                     "content/kites/NAME/, and a name must not lead outside it)");
  return Status::success();
}

Result<ImportedKite> buildImportedKite(const fs::path& meshFile, const ImportOptions& opt) {
  const std::string file = meshFile.string();
  auto srcResult = readMeshFile(meshFile);
  if (!srcResult.ok()) return srcResult.error();
  SourceMesh& src = *srcResult;
  ImportedKite out;
  ImportReport& rep = out.report;
  rep.warnings = src.warnings;
  rep.notes.push_back("read " + std::to_string(src.meshCount) + " mesh(es), " + std::to_string(src.triangleCount()) +
                      " triangles, " + std::to_string(src.positions.size()) + " vertices, " + std::to_string(usedMaterials(src)) +
                      " material(s)" + (src.hasVertexColours ? ", vertex colours" : "") + "; merged into one kite");

  // --- the plane: principal axes of the surface ---
  const SurfaceMoments mom = surfaceMoments(src.positions, src.indices);
  if (!(mom.areaM2 > 0.0) || !mom.covariance.allFinite())
    return makeError(file, "", "every triangle of the mesh has zero area: a kite needs a surface");
  Eigen::SelfAdjointEigenSolver<Mat3> eig(mom.covariance);
  Vec3 normal = eig.eigenvectors().col(0).normalized();  // the smallest spread: across the sail
  if (!(eig.eigenvalues()(1) > 1e-12 * eig.eigenvalues()(2)))
    return makeError(file, "", "the mesh is a line or a point, not a surface (its second principal spread is zero)");

  // --- the windward face: the faces' winding, else the file's +Z ---
  const double windingShare = mom.windingNormalSum.dot(normal) / mom.areaM2;
  std::string faceWhy;
  if (std::abs(windingShare) > 0.3) {
    if (windingShare < 0) normal = -normal;
    faceWhy = "the side its faces' winding shows (" + pct(std::abs(windingShare)) + " of the area faces it)";
  } else {
    const Vec3 ref = std::abs(normal.z()) > 0.2 ? Vec3::UnitZ() : (std::abs(normal.x()) > 0.2 ? Vec3::UnitX() : Vec3::UnitY());
    if (normal.dot(ref) < 0) normal = -normal;
    faceWhy = "toward the file's " + axisName(ref) + " (the faces are two-sided, so their winding does not tell)";
  }

  // --- up: the declared axis, else the file's +Y, else −Z for a kite lying flat ---
  Vec3 upSrc;
  std::string upWhy;
  if (opt.upAxis) {
    upSrc = opt.upAxis->normalized();
    upWhy = "declared (--up " + axisName(upSrc) + ")";
  } else if (std::abs(normal.y()) < 0.9) {
    upSrc = Vec3::UnitY();
    upWhy = "the file's +y (glTF, OBJ and FBX are y-up)";
  } else {
    upSrc = -Vec3::UnitZ();
    upWhy = "the file's -z (the kite lies flat in a y-up file, its top toward -z)";
  }
  Vec3 up = upSrc - upSrc.dot(normal) * normal;
  if (!(up.norm() > 0.1))
    return makeError(file, "--up", "the up axis " + axisName(upSrc) + " is along the kite's normal; choose an axis in the sail's plane");
  up.normalize();
  const Vec3 across = up.cross(normal);  // x = y × z: right-handed with x × y = z
  Mat3 toKite;
  toKite.row(0) = across.transpose();
  toKite.row(1) = up.transpose();
  toKite.row(2) = normal.transpose();
  rep.normalInFile = normal;
  rep.upInFile = up;
  rep.notes.push_back("plane by principal axes: normal " + fmtVec(normal) + " (windward face: " + faceWhy + ")");
  rep.notes.push_back("up: " + fmtVec(up) + ", " + upWhy + "; span axis " + fmtVec(across));

  // --- in the kite's axes, file units ---
  std::vector<Vec3> K(src.positions.size());
  for (std::size_t i = 0; i < K.size(); ++i) K[i] = toKite * (src.positions[i] - mom.centroid);
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (std::uint32_t i : src.indices) lo = lo.cwiseMin(K[i]), hi = hi.cwiseMax(K[i]);
  const double longestUnits = std::max(hi.x() - lo.x(), hi.y() - lo.y());

  // --- the unit ---
  double scale = 1.0;
  if (opt.spanM) {
    if (!(*opt.spanM >= kMinSideM && *opt.spanM <= kMaxSideM))
      return makeError(file, "--span-m", "a span of " + fmt(*opt.spanM) + " m is outside the kites Tako flies (" + fmt(kMinSideM) + "–" + fmt(kMaxSideM) + " m)");
    scale = *opt.spanM / (hi.x() - lo.x());
    rep.notes.push_back("scale: " + fmt(scale, 6) + " m per unit, so that the span is " + fmt(*opt.spanM) + " m (--span-m)");
  } else if (opt.metresPerUnit) {
    scale = *opt.metresPerUnit;
    rep.notes.push_back("unit: declared, " + fmt(scale, 6) + " m per unit");
  } else {
    std::string why;
    auto guess = guessUnit(longestUnits, why);
    if (!guess)
      return makeError(file, "size", "the mesh's longest side is " + fmt(longestUnits) +
                                         " units, which is no kite in m, cm or mm (" + fmt(kMinSideM) + "–10 m); pass --unit or --span-m");
    scale = *guess;
    if (src.declaredCmPerUnit)
      why += "; the file declares " + fmt(*src.declaredCmPerUnit) + " cm per unit (FBX UnitScaleFactor), which exporters often " +
             "leave at 1 whatever the unit: pass --unit " + fmt(0.01 * *src.declaredCmPerUnit, 6) + " to follow it";
    rep.notes.push_back(why);
  }
  rep.metresPerUnit = scale;
  const Vec2 sizeM = (hi - lo).head<2>() * scale;
  if (!(sizeM.maxCoeff() >= kMinSideM && sizeM.maxCoeff() <= kMaxSideM) || !(sizeM.minCoeff() >= 0.01))
    return makeError(file, "size", "the kite would be " + fmt(sizeM.x()) + " × " + fmt(sizeM.y()) + " m; Tako flies kites whose sides are 0.01–" +
                                       fmt(kMaxSideM) + " m with the longer at least " + fmt(kMinSideM) + " m (check --unit / --span-m)");

  // --- planarity ---
  rep.maxDepthM = std::max(std::abs(lo.z()), std::abs(hi.z())) * scale;
  const double depthFraction = rep.maxDepthM / sizeM.maxCoeff();
  const std::string depthText = "the mesh leaves its plane by up to " + fmt(1000.0 * rep.maxDepthM) + " mm (" +
                                pct(depthFraction) + " of its longest side " + fmt(sizeM.maxCoeff()) + " m)";
  if (depthFraction > opt.maxDepthFraction)
    return makeError(file, "planarity", depthText + ", more than the " + pct(opt.maxDepthFraction) +
                                            " a kite sail may have: this is not a flat kite");
  if (depthFraction > opt.warnDepthFraction) rep.warnings.push_back(file + ": " + depthText + "; it is flown as its projection on the plane");
  else rep.notes.push_back("planar: " + depthText);

  // --- centring: the outline's centre in the plane, the surface's centroid across it ---
  const Vec3 centre(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
  for (Vec3& p : K) p = (p - centre) * scale;
  rep.notes.push_back("centred: outline " + fmt(sizeM.x()) + " × " + fmt(sizeM.y()) + " m, its centre moved from " +
                      fmtVec(mom.centroid + toKite.transpose() * centre) + " (file units) to the kite file's origin; the body frame's origin is the CG aero derives");

  // --- the outline ---
  std::vector<Vec2> plane(K.size());
  for (std::size_t i = 0; i < K.size(); ++i) plane[i] = K[i].head<2>();
  for (std::size_t t = 0; t + 2 < src.indices.size(); t += 3) {
    const Vec2 a = plane[src.indices[t]], b = plane[src.indices[t + 1]], c = plane[src.indices[t + 2]];
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (area2 > 0) rep.meshAreaM2 += 0.5 * area2;
  }
  const OutlineRaster raster = rasteriseOutline(plane, src.indices, opt.rasterCells);
  auto bands = decomposeOutline(raster, opt.bands);
  if (!bands.ok()) return makeError(file, bands.error().field, bands.error().message);
  rep.outline = *bands;
  const BandDecomposition& d = rep.outline;
  rep.notes.push_back("outline: " + fmt(d.outlineAreaM2, 4) + " m² on a " + std::to_string(raster.nx) + " × " + std::to_string(raster.ny) +
                      " raster (front faces' projected area " + fmt(rep.meshAreaM2, 4) + " m²)");
  rep.notes.push_back("auto rectangles: pitch set " + std::to_string(d.pitchSet.size()) + " (area " + fmt(d.pitchAreaM2, 4) + " m², shape " +
                      pct(d.pitchShapeError) + " off), roll set " + std::to_string(d.rollSet.size()) + " (area " +
                      fmt(d.rollAreaM2, 4) + " m², shape " + pct(d.rollShapeError) + " off); shape tolerance " +
                      pct(opt.bands.shapeTolerance) + " (symmetric difference / outline area)");

  // --- bridle, frame, tails from the outline, the shipped kites' rules (docs/kite-format.md) ---
  const double topY = raster.maxM.y(), chord = raster.maxM.y() - raster.minM.y();
  const aero::RectangleDef* spine = &d.pitchSet.front();
  for (const auto& r : d.pitchSet)
    if (std::abs(r.centerM.x()) < std::abs(spine->centerM.x())) spine = &r;
  const double spineX = std::clamp(0.0, spine->centerM.x() - 0.5 * spine->sizeM.x(), spine->centerM.x() + 0.5 * spine->sizeM.x());
  const double spineLo = spine->centerM.y() - 0.5 * spine->sizeM.y(), spineHi = spine->centerM.y() + 0.5 * spine->sizeM.y();
  // On the rectangles' micrometre grid, so float noise of the mesh (0.24000001) stays out of kite.json.
  const double bridleY = std::clamp(std::round((topY - 0.3 * chord) * 1e6) * 1e-6, spineLo, spineHi);
  const aero::RectangleDef* widest = &d.rollSet.front();
  for (const auto& r : d.rollSet) {
    const bool holdsBridle = std::abs(r.centerM.y() - bridleY) <= 0.5 * r.sizeM.y();
    if (r.sizeM.x() > widest->sizeM.x() + 1e-9 || (std::abs(r.sizeM.x() - widest->sizeM.x()) <= 1e-9 && holdsBridle)) widest = &r;
  }
  const double bowY = std::abs(widest->centerM.y() - bridleY) <= 0.5 * widest->sizeM.y() ? bridleY : widest->centerM.y();
  const double bowLo = widest->centerM.x() - 0.5 * widest->sizeM.x(), bowHi = widest->centerM.x() + 0.5 * widest->sizeM.x();
  json::OrderedJson tails = json::OrderedJson::array();
  const double spanM = raster.maxM.x() - raster.minM.x();
  if (spine->sizeM.x() >= 0.25 * spanM) {
    tails.push_back({{"attach_m", vec2(Vec2(spine->centerM.x() - 0.5 * spine->sizeM.x(), spineLo))}});
    tails.push_back({{"attach_m", vec2(Vec2(spine->centerM.x() + 0.5 * spine->sizeM.x(), spineLo))}});
  } else {
    tails.push_back({{"attach_m", vec2(Vec2(spineX, spineLo))}});
  }

  json::OrderedJson& j = out.json;
  const std::string name = opt.name.empty() ? meshFile.stem().string() : opt.name;
  j["name"] = name;
  j["coefficient_model"] = "bounded";
  // Why: the coefficients' AR = b/c is the outline's; the bands' box is shorter than a
  // pointed outline (a diamond's tips are not in any band), so say it when they differ.
  {
    double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
    for (const auto& r : d.pitchSet) {
      bx0 = std::min(bx0, r.centerM.x() - 0.5 * r.sizeM.x()), bx1 = std::max(bx1, r.centerM.x() + 0.5 * r.sizeM.x());
      by0 = std::min(by0, r.centerM.y() - 0.5 * r.sizeM.y()), by1 = std::max(by1, r.centerM.y() + 0.5 * r.sizeM.y());
    }
    const double outlineAr = (raster.maxM.x() - raster.minM.x()) / chord, bandsAr = (bx1 - bx0) / (by1 - by0);
    if (std::abs(outlineAr - bandsAr) > 1e-6 * outlineAr) j["aspect_ratio"] = std::round(outlineAr * 1e6) / 1e6;
  }
  j["areal_density_kg_m2"] = opt.arealDensityKgM2;
  j["pitch_set"] = json::OrderedJson::array();
  for (const auto& r : d.pitchSet) j["pitch_set"].push_back(rectJson(r));
  // The roll set is left out when it is the pitch set (the file format's "empty → the pitch set").
  const bool sameSets = d.rollSet.size() == 1 && d.pitchSet.size() == 1 &&
                        (d.rollSet[0].centerM - d.pitchSet[0].centerM).norm() < 1e-9 && (d.rollSet[0].sizeM - d.pitchSet[0].sizeM).norm() < 1e-9;
  if (!sameSets) {
    j["roll_set"] = json::OrderedJson::array();
    for (const auto& r : d.rollSet) j["roll_set"].push_back(rectJson(r));
  }
  j["bridle_m"] = {tidy(spineX), tidy(bridleY), 0.0};
  j["yaw_damping"] = 0.2;
  j["frame"] = {{"spars", {{{"from_m", vec2(Vec2(spineX, spineLo))}, {"to_m", vec2(Vec2(spineX, spineHi))}},
                           {{"from_m", vec2(Vec2(bowLo, bowY))}, {"to_m", vec2(Vec2(bowHi, bowY))}}}},
                {"bow_spar", 1}};
  j["tails"] = tails;

  // --- a hand-written file overrides what it names ---
  std::string label = "<import of " + file + ">";
  if (opt.rectanglesFile) {
    auto doc = json::parseFile(*opt.rectanglesFile);
    if (!doc.ok()) return doc.error();
    if (!doc->is_object()) return makeError(opt.rectanglesFile->string(), "", "expected a JSON object with pitch_set (and roll_set, bridle_m, …)");
    if (!doc->contains("pitch_set")) return makeError(opt.rectanglesFile->string(), "pitch_set", "required: the rectangles of the pitch set");
    if (!doc->contains("roll_set")) j.erase("roll_set");
    for (const auto& [key, value] : doc->items()) j[key] = value;
    label = opt.rectanglesFile->string() + " (over the generated kite of " + file + ")";
    rep.notes.push_back("rectangles: " + opt.rectanglesFile->string() + " overrides the auto rectangles (fields: " +
                        fieldList(*doc) + ")");
  }
  {
    const json::Json plain = json::Json::parse(j.dump());
    json::Reader reader(plain, label);
    if (auto o = reader.root()) aero::parseKiteDef(*o, rep.def);
    TAKO_TRY(reader.finish());
  }
  if (!(opt.arealDensityKgM2 > 0.0 && opt.arealDensityKgM2 < 10.0))
    return makeError(file, "--areal-density", "expected a density in (0, 10) kg/m², got " + fmt(opt.arealDensityKgM2));

  // --- the mesh as written: kite file frame, one baked picture, planar texture coordinates ---
  int longSide = kMinTexturePx;
  for (const auto& m : src.materials)
    if (m.texture) longSide = std::max({longSide, m.texture->width, m.texture->height});
  longSide = std::min(longSide, kMaxTexturePx);
  KiteMesh& mesh = rep.mesh;
  mesh.texture = detail::bakeTexture(src, K, raster.minM, raster.maxM, longSide);
  mesh.positionsM = K;
  mesh.normals.resize(K.size());
  for (std::size_t i = 0; i < K.size(); ++i) mesh.normals[i] = (toKite * src.normals[i]).normalized();
  mesh.uv.resize(K.size());
  for (std::size_t i = 0; i < K.size(); ++i) mesh.uv[i] = detail::planarUv(K[i], raster.minM, raster.maxM);
  mesh.colours = src.colours;
  mesh.indices = src.indices;
  rep.notes.push_back("texture: " + std::to_string(mesh.texture.width) + " × " + std::to_string(mesh.texture.height) +
                      " px baked from " + std::to_string(std::count_if(src.materials.begin(), src.materials.end(), [](const SourceMaterial& m) { return m.texture.has_value(); })) +
                      " texture(s) and every material's base colour, seen from the windward face");
  return out;
}

Result<ImportReport> importKite(const fs::path& meshFile, const ImportOptions& opt) {
  ImportOptions o = opt;
  if (o.name.empty()) o.name = meshFile.stem().string();
  TAKO_TRY(checkKiteName(o.name));
  const fs::path kites = o.kitesDir.empty() ? paths::contentPath("kites") : o.kitesDir;
  const fs::path dest = kites / o.name;
  std::error_code ec;
  if (fs::exists(kites / (o.name + ".json"), ec))
    return makeError(dest.string(), "--name", "\"" + o.name + "\" is a shipped kite (" + (kites / (o.name + ".json")).string() + "); choose another name");
  if (fs::exists(dest, ec) && !o.overwrite)
    return makeError(dest.string(), "--name", "a kite named \"" + o.name + "\" exists already; pass --force to replace it");

  auto built = buildImportedKite(meshFile, o);
  if (!built.ok()) return built.error();
  ImportReport rep = std::move(built->report);

  // Why: write everything under a temporary name beside the destination, load it back
  // as the engine will, and only then rename: a failure at any point leaves no half kite.
  fs::create_directories(kites, ec);
  if (ec) return makeError(kites.string(), "", "cannot create the folder: " + ec.message());
  const fs::path tmp = kites / ("." + o.name + ".importing-" + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return makeError(tmp.string(), "", "cannot create the folder: " + ec.message());
  auto fail = [&](Error e) -> Result<ImportReport> {
    std::error_code ignore;
    fs::remove_all(tmp, ignore);
    return e;
  };
  if (Status s = writeText(tmp / "kite.json", jsonText(built->json)); !s.ok()) return fail(s.error());
  if (Status s = writeKiteGlb(rep.mesh, tmp / "kite.glb"); !s.ok()) return fail(s.error());
  auto def = aero::loadKiteFile(tmp / "kite.json");
  if (!def.ok()) return fail(def.error());
  auto back = loadKiteMesh(tmp / "kite.glb", *def);
  if (!back.ok()) return fail(back.error());
  if (back->triangleCount() != rep.mesh.triangleCount())
    return fail(makeError((tmp / "kite.glb").string(), "", "the written mesh reads back with " + std::to_string(back->triangleCount()) +
                                                               " triangles instead of " + std::to_string(rep.mesh.triangleCount())));
  const fs::path old = kites / ("." + o.name + ".replaced-" + std::to_string(::getpid()));
  if (fs::exists(dest, ec)) {
    fs::rename(dest, old, ec);
    if (ec) return fail(makeError(dest.string(), "", "cannot move the old kite aside: " + ec.message()));
  }
  fs::rename(tmp, dest, ec);
  if (ec) {
    std::error_code ignore;
    if (fs::exists(old, ignore)) fs::rename(old, dest, ignore);
    return fail(makeError(dest.string(), "", "cannot move the kite into place: " + ec.message()));
  }
  fs::remove_all(old, ec);
  rep.folder = dest;
  return rep;
}

}  // namespace tako::assets
