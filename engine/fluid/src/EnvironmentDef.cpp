#include "tako/fluid/EnvironmentDef.h"

#include <algorithm>
#include <cmath>

namespace tako::fluid {

namespace {

void parseDomain(json::Object o, DomainDef& d) {
  // Why: the size is all-or-nothing (every side > 0); a box with one derived side would be ambiguous.
  o.optVec3("size_m", d.sizeM, json::Range::above(0.0));
  o.optNumber("line_margin_m", d.lineMarginM, json::Range::atLeast(0.0));
  o.optNumber("default_line_length_m", d.defaultLineLengthM, json::Range::above(0.0));
}

void parseSolver(json::Object o, SolverDef& s) {
  o.optInteger("cells", s.cells, 4, 128);
  o.optNumber("tolerance", s.tolerance, json::Range{1e-12, 0.5, false, false});
  o.optInteger("max_iterations", s.maxIterations, 1, 100000);
  o.optNumber("viscosity_m2ps", s.viscosityM2ps, json::Range::between(0.0, 10.0));
}

void parseShape(json::Object o, TerrainShapeDef& s) {
  o.enumeration("type", s.kind, {{"gaussian_hill", ShapeKind::GaussianHill}, {"ridge", ShapeKind::Ridge}});
  o.number("x_m", s.xM);
  o.number("z_m", s.zM);
  // Why: within Earth's relief (±10 km), so heights summed over shapes stay finite (an
  // edge input to the content fuzz target loaded 1e308 + 1e308 as an infinite terrain).
  o.number("height_m", s.heightM, json::Range::between(-1e4, 1e4));
  o.number("width_m", s.widthM, json::Range::above(0.0));
  if (s.kind == ShapeKind::Ridge) o.optNumber("crest_direction_deg", s.crestDirectionDeg, json::Range::between(-360.0, 360.0));
}

void parseTerrain(json::Object o, TerrainDef& t) {
  o.enumeration("type", t.kind, {{"flat", TerrainKind::Flat}, {"shapes", TerrainKind::Shapes}, {"heightmap", TerrainKind::Heightmap}});
  o.optNumber("base_height_m", t.baseHeightM, json::Range::between(-1e4, 1e4));
  if (t.kind != TerrainKind::Heightmap) {
    o.optNumber("extent_m", t.extentM, json::Range::above(0.0));
    o.optNumber("spacing_m", t.spacingM, json::Range::above(0.0));
    if (t.spacingM > 0.0 && t.extentM / t.spacingM > 4096.0)
      o.fail("spacing_m", "gives more than 4096 samples per side of extent_m; use a coarser spacing");
  }
  if (t.kind == TerrainKind::Shapes) {
    o.array("shapes", [&](const json::Value& v, std::size_t) {
      if (auto so = v.asObject()) {
        TerrainShapeDef s;
        parseShape(*so, s);
        t.shapes.push_back(s);
      }
    }, 1);
  }
  if (t.kind == TerrainKind::Heightmap) {
    if (auto h = o.object("heightmap")) {
      h->string("image", t.heightmap.image);
      h->integer("width_px", t.heightmap.widthPx, 2, 8192);
      h->integer("height_px", t.heightmap.heightPx, 2, 8192);
      h->number("extent_x_m", t.heightmap.extentXM, json::Range::above(0.0));
      h->number("vertical_scale_m", t.heightmap.verticalScaleM, json::Range::between(0.0, 1e4));
      if (t.heightmap.image.empty()) h->fail("image", "expected a path to a PNG heightmap, got an empty string");
    }
  }
}

void parseWind(json::Object o, WindDef& w) {
  o.number("speed_mps", w.speedMps, json::Range::between(0.0, 60.0));
  o.optNumber("direction_deg", w.directionDeg, json::Range::between(-360.0, 360.0));
  o.optNumber("reference_height_m", w.referenceHeightM, json::Range::above(0.0));
  o.optNumber("roughness_length_m", w.roughnessLengthM, json::Range{0.0, 2.0, true, false});
  if (w.roughnessLengthM >= w.referenceHeightM)
    o.fail("roughness_length_m", "must be below reference_height_m (the log law needs z0 < z_ref)");
  if (auto g = o.optObject("gust")) {
    g->number("amplitude_fraction", w.gust.amplitudeFraction, json::Range::between(0.0, 1.0));
    g->optNumber("time_scale_s", w.gust.timeScaleS, json::Range::above(0.0));
  }
  if (auto t = o.optObject("turbulence")) {
    t->number("intensity", w.turbulence.intensity, json::Range::between(0.0, 1.0));
    t->optNumber("time_scale_s", w.turbulence.timeScaleS, json::Range::above(0.0));
  }
}

double shapeHeight(const TerrainShapeDef& s, double dxM, double dzM) {
  // Why: a Gaussian is smooth (no slope discontinuity for physics to snag on) and
  // its width is one number; the ridge is the same profile across a crest line.
  if (s.kind == ShapeKind::GaussianHill) {
    const double r2 = dxM * dxM + dzM * dzM;
    return s.heightM * std::exp(-0.5 * r2 / (s.widthM * s.widthM));
  }
  const double a = degToRad(s.crestDirectionDeg);
  const double across = -std::sin(a) * dxM + std::cos(a) * dzM;
  return s.heightM * std::exp(-0.5 * across * across / (s.widthM * s.widthM));
}

}  // namespace

EnvironmentDef parseEnvironmentDef(json::Object& root) {
  EnvironmentDef def;
  root.string("name", def.name);
  root.optString("description", def.description);
  if (auto f = root.optObject("flyer")) {
    f->number("x_m", def.flyerXM);
    f->number("z_m", def.flyerZM);
  }
  if (auto d = root.optObject("domain")) parseDomain(*d, def.domain);
  if (auto s = root.optObject("solver")) parseSolver(*s, def.solver);
  if (auto t = root.object("terrain")) parseTerrain(*t, def.terrain);
  if (auto w = root.object("wind")) parseWind(*w, def.wind);
  return def;
}

Result<EnvironmentDef> parseEnvironmentText(std::string_view text, const std::string& fileLabel) {
  auto doc = json::parseText(text, fileLabel);
  if (!doc.ok()) return doc.error();
  json::Reader reader(*doc, fileLabel);
  auto root = reader.root();
  EnvironmentDef def;
  if (root) def = parseEnvironmentDef(*root);
  TAKO_TRY(reader.finish());
  return def;
}

Heightfield buildAnalyticTerrain(const EnvironmentDef& def) {
  const TerrainDef& t = def.terrain;
  const auto count = static_cast<std::size_t>(std::ceil(t.extentM / t.spacingM)) + 1;
  const double originX = def.flyerXM - 0.5 * t.extentM, originZ = def.flyerZM - 0.5 * t.extentM;
  std::vector<double> h(count * count, t.baseHeightM);
  if (t.kind == TerrainKind::Shapes) {
    for (std::size_t iz = 0; iz < count; ++iz) {
      for (std::size_t ix = 0; ix < count; ++ix) {
        const double x = originX + static_cast<double>(ix) * t.spacingM;
        const double z = originZ + static_cast<double>(iz) * t.spacingM;
        for (const auto& s : t.shapes) h[iz * count + ix] += shapeHeight(s, x - (def.flyerXM + s.xM), z - (def.flyerZM + s.zM));
      }
    }
  }
  return Heightfield(count, count, t.spacingM, originX, originZ, std::move(h));
}

Result<Heightfield> heightfieldFromLevels(const EnvironmentDef& def, std::size_t widthPx, std::size_t heightPx,
                                          const std::vector<double>& levels01, const std::string& file) {
  const HeightmapDef& hm = def.terrain.heightmap;
  if (static_cast<std::int64_t>(widthPx) != hm.widthPx || static_cast<std::int64_t>(heightPx) != hm.heightPx) {
    return makeError(file, "terrain.heightmap.width_px",
                     "the image " + hm.image + " is " + std::to_string(widthPx) + " x " + std::to_string(heightPx) +
                         " pixels, but width_px x height_px declare " + std::to_string(hm.widthPx) + " x " +
                         std::to_string(hm.heightPx));
  }
  if (levels01.size() != widthPx * heightPx) return makeError(file, "terrain.heightmap.image", "pixel count does not match the image size");
  const double spacing = hm.extentXM / static_cast<double>(widthPx - 1);
  const double extentZ = spacing * static_cast<double>(heightPx - 1);
  std::vector<double> h(levels01.size());
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = def.terrain.baseHeightM + hm.verticalScaleM * levels01[i];
  // Why: the image is centred on the flyer, as the analytic terrain is.
  return Heightfield(widthPx, heightPx, spacing, def.flyerXM - 0.5 * hm.extentXM, def.flyerZM - 0.5 * extentZ, std::move(h));
}

Domain resolveDomain(const EnvironmentDef& def, const Heightfield& terrain, double lineLengthM) {
  const double line = lineLengthM > 0.0 ? lineLengthM : def.domain.defaultLineLengthM;
  Domain d;
  const bool explicitSize = (def.domain.sizeM.array() > 0.0).all();
  const double lo = terrain.empty() ? 0.0 : terrain.minHeightM();
  const double hi = terrain.empty() ? 0.0 : terrain.maxHeightM();
  if (explicitSize) {
    d.sizeM = def.domain.sizeM;
  } else {
    // Why: the kite flies anywhere on a hemisphere of radius L around the flyer
    // (the paper's box is 2·(L + 1) m wide); the height also clears the relief.
    const double reach = line + def.domain.lineMarginM;
    d.sizeM = Vec3(2.0 * reach, reach + (hi - lo), 2.0 * reach);
  }
  d.originM = Vec3(def.flyerXM - 0.5 * d.sizeM.x(), lo, def.flyerZM - 0.5 * d.sizeM.z());
  return d;
}

}  // namespace tako::fluid
