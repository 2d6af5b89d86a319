#pragma once
/// assets/KiteImport: turns any mesh file assimp reads into a kite asset under
/// content/kites/NAME/ — kite.glb (the painted mesh in the kite file's frame, one
/// embedded PNG) and kite.json (the definition aero and physics fly: rectangles from
/// the outline, bridle, frame, tails). It finds the kite's plane (principal axes of
/// its surface), its up direction, its unit, centres it and says what it did. The
/// folder is written under a temporary name, checked by loading it back, and only
/// then moved into place, so a failure leaves nothing behind. `./tako import` is
/// the command-line face of this (tools/import).

#include "tako/aero/KiteDef.h"
#include "tako/assets/KiteMesh.h"
#include "tako/assets/Outline.h"
#include "tako/core/Json.h"
#include "tako/core/Result.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tako::assets {

/// What the importer may be told; everything has a default.
struct ImportOptions {
  std::string name;                        ///< kite name (folder); empty → the mesh file's stem
  std::filesystem::path kitesDir;          ///< where kite folders go; empty → content/kites
  std::optional<std::filesystem::path> rectanglesFile;  ///< hand-written rectangles (a partial kite file) instead of auto
  double arealDensityKgM2 = 0.2;           ///< sail mass per area (kg/m²), the paper's value by default
  std::optional<double> metresPerUnit;     ///< the file's unit (m per unit); absent → guessed from the size
  std::optional<double> spanM;             ///< scale so the span (x extent) is this (m); overrides the unit
  std::optional<Vec3> upAxis;              ///< the file's axis that points to the kite's top; absent → +Y, or −Z when the kite lies flat
  double warnDepthFraction = 0.02;         ///< warn when vertices leave the plane by more than this × the longest side
  double maxDepthFraction = 0.25;          ///< refuse beyond this (the mesh is not a kite sail)
  int rasterCells = 256;                   ///< outline raster cells along the longer side
  BandOptions bands;                       ///< shape tolerance of the auto rectangles
  bool overwrite = false;                  ///< replace an existing imported kite of that name
};

/// What was done, for the user and for tests.
struct ImportReport {
  std::filesystem::path folder;        ///< content/kites/NAME
  std::vector<std::string> notes;      ///< normalisation and decomposition, one line each
  std::vector<std::string> warnings;   ///< non-fatal problems (depth, textures, …)
  aero::KiteDef def;                   ///< the kite as written
  BandDecomposition outline;           ///< the auto decomposition (also computed when a file overrides it)
  KiteMesh mesh;                       ///< the mesh as written (file frame)
  double metresPerUnit = 1.0;          ///< the unit used
  double maxDepthM = 0.0;              ///< largest distance of a vertex from the plane (m)
  Vec3 normalInFile = Vec3::UnitZ();   ///< the kite's +z (windward normal) in the file's axes
  Vec3 upInFile = Vec3::UnitY();       ///< the kite's +y (top) in the file's axes
  double meshAreaM2 = 0.0;             ///< Σ projected triangle areas of the front faces (m²)
};

/// An import before it is written: the report (with the def and mesh) and the kite JSON.
struct ImportedKite {
  ImportReport report;     ///< what was done, the def and the mesh (file frame)
  json::OrderedJson json;  ///< kite.json as it will be written (fields in file order)
};
/// Everything but the writing: reads, normalises, decomposes, bakes. Errors name the
/// mesh file (or the rectangles file) and the field or option.
Result<ImportedKite> buildImportedKite(const std::filesystem::path& meshFile, const ImportOptions& options);

/// Imports `meshFile` and writes the kite folder. Errors name the file and the field or option.
Result<ImportReport> importKite(const std::filesystem::path& meshFile, const ImportOptions& options);

/// Checks a kite name for a folder under content/kites: letters, digits, '-', '_', at most 64.
Status checkKiteName(const std::string& name);

}  // namespace tako::assets
