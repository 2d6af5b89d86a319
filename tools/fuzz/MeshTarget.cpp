// The mesh target: the bytes as a mesh file through the import path — assimp's reader
// (assets::readMeshFile), the game's kite mesh loader (assets::readKiteGlb) and the kite
// importer's whole normalisation and decomposition (assets::buildImportedKite).

#include "FuzzTargets.h"

#include "tako/aero/KiteAero.h"
#include "tako/assets/KiteImport.h"
#include "tako/assets/KiteMesh.h"
#include "tako/assets/MeshImport.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace tako::fuzz {
namespace {

// The formats a kite arrives in (docs/import.md); assimp picks its reader by extension
// first, so the first byte chooses one and the rest is the file.
constexpr const char* kExtensions[] = {"glb", "gltf", "obj", "fbx"};

bool unitInterval(double x) { return std::isfinite(x) && x >= 0.0 && x <= 1.0; }

void checkImage(const assets::Image& img) {
  TAKO_FUZZ_CHECK(img.width > 0 && img.height > 0);
  TAKO_FUZZ_CHECK(img.rgba.size() == static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4);
}

// What readMeshFile accepts: arrays of one length per vertex, whole triangles whose
// indices and materials exist, finite positions, unit normals, finite texture
// coordinates, colours in [0, 1], and textures whose pixels match their size.
void checkSource(const assets::SourceMesh& m) {
  const std::size_t n = m.positions.size();
  TAKO_FUZZ_CHECK(n > 0 && m.normals.size() == n && m.uv.size() == n && m.colours.size() == n);
  TAKO_FUZZ_CHECK(!m.indices.empty() && m.indices.size() % 3 == 0);
  TAKO_FUZZ_CHECK(std::all_of(m.indices.begin(), m.indices.end(), [n](std::uint32_t i) { return i < n; }));
  TAKO_FUZZ_CHECK(m.triangleMaterial.size() == m.triangleCount());
  TAKO_FUZZ_CHECK(!m.materials.empty());
  TAKO_FUZZ_CHECK(std::all_of(m.triangleMaterial.begin(), m.triangleMaterial.end(),
                              [&](std::uint32_t k) { return k < m.materials.size(); }));
  for (std::size_t v = 0; v < n; ++v) {
    TAKO_FUZZ_CHECK(m.positions[v].allFinite());
    TAKO_FUZZ_CHECK(m.normals[v].allFinite() && std::abs(m.normals[v].norm() - 1.0) < 1e-6);
    TAKO_FUZZ_CHECK(m.uv[v].allFinite());
    for (int c = 0; c < 4; ++c) TAKO_FUZZ_CHECK(unitInterval(m.colours[v][c]));
  }
  for (const assets::SourceMaterial& mat : m.materials) {
    for (int c = 0; c < 4; ++c) TAKO_FUZZ_CHECK(unitInterval(mat.baseColour[c]));
    if (mat.texture) checkImage(*mat.texture);
  }
}

// What the game's mesh loader accepts passes its own validation and has finite values.
void checkKiteMesh(const assets::KiteMesh& m) {
  TAKO_FUZZ_CHECK(m.validate("<fuzz>").ok());
  checkImage(m.texture);
  for (const Vec3& p : m.positionsM) TAKO_FUZZ_CHECK(p.allFinite());
  for (const Vec2& t : m.uv) TAKO_FUZZ_CHECK(t.allFinite());
}

// The shipped tables, read once, to fly what the importer builds.
const aero::CoefficientTables& tables() {
  static const aero::CoefficientTables t = [] {
    auto loaded = aero::loadCoefficientTables();
    TAKO_FUZZ_CHECK(loaded.ok());
    return *loaded;
  }();
  return t;
}

}  // namespace

int meshFile(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string name = std::string("mesh.") + kExtensions[data[0] % std::size(kExtensions)];
  const auto path = writeScratch(name.c_str(), data + 1, size - 1);
  auto source = assets::readMeshFile(path);
  if (!source.ok()) {
    TAKO_FUZZ_CHECK(!source.error().describe().empty());
    return 0;
  }
  checkSource(*source);
  auto glb = assets::readKiteGlb(path);
  if (glb.ok()) checkKiteMesh(*glb);
  else TAKO_FUZZ_CHECK(!glb.error().describe().empty());
  // The importer, short of writing: a coarse raster keeps an input fast.
  assets::ImportOptions options;
  options.name = "fuzz";
  options.kitesDir = scratchDir() / "kites";
  options.rasterCells = 48;
  auto kite = assets::buildImportedKite(path, options);
  if (!kite.ok()) {
    TAKO_FUZZ_CHECK(!kite.error().describe().empty());
    return 0;
  }
  // Accepted: a mesh the game can draw and a kite aero can fly, with a finite mass.
  checkKiteMesh(kite->report.mesh);
  TAKO_FUZZ_CHECK(std::isfinite(kite->report.metresPerUnit) && kite->report.metresPerUnit > 0.0);
  auto aero = aero::KiteAero::create(kite->report.def, tables());
  if (aero.ok()) {
    TAKO_FUZZ_CHECK(std::isfinite(aero->massProperties().massKg) && aero->massProperties().massKg > 0.0);
    TAKO_FUZZ_CHECK(std::isfinite(aero->sailAreaM2()) && aero->sailAreaM2() > 0.0);
  } else {
    TAKO_FUZZ_CHECK(!aero.error().describe().empty());
  }
  return 0;
}

}  // namespace tako::fuzz
