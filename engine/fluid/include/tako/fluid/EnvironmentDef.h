#pragma once
/// fluid/EnvironmentDef: what an environment file (content/environments/*.json)
/// says — the flying field's domain, the wind grid's size, the terrain, where the
/// flyer stands and the wind's statistics — and how analytic terrain becomes a
/// tako::Heightfield. It reads JSON through core's json::Object; decoding heightmap
/// images is the assets module's job (fluid never sees stb). Field names, units and
/// defaults are listed one to one in docs/environment-format.md.

#include "tako/core/Heightfield.h"
#include "tako/core/Json.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tako::fluid {

/// The box the wind grid fills. Either an explicit size, or derived from the line
/// length the simulation passes: the paper's box is 2·(L + 1) m wide (MODEL.md).
struct DomainDef {
  /// Explicit size (m) along world X, Y, Z; all zero means "derive from the line length".
  Vec3 sizeM = Vec3::Zero();
  /// Extra room beyond the line length (m): width = 2·(L + margin), height = L + margin + terrain relief.
  double lineMarginM = 1.0;
  /// Line length (m) used when the simulation passes none.
  double defaultLineLengthM = 30.0;
};

/// One analytic terrain feature added to the base height.
enum class ShapeKind { GaussianHill, Ridge };
struct TerrainShapeDef {
  ShapeKind kind = ShapeKind::GaussianHill;
  /// Centre (m), world X and Z, relative to the flyer's position.
  double xM = 0.0, zM = 0.0;
  /// Peak height above the base (m); negative makes a hollow.
  double heightM = 5.0;
  /// Gaussian standard deviation of the profile (m).
  double widthM = 10.0;
  /// Ridge only: direction of the ridge's crest line (deg; 0 = along +X, 90 = along +Z).
  double crestDirectionDeg = 90.0;
};

/// A heightmap image: grey level 0 → base height, full scale → base + verticalScale.
struct HeightmapDef {
  std::string image;           ///< path, relative to the environment file's folder
  std::int64_t widthPx = 0;    ///< declared image width (pixels, along +X)
  std::int64_t heightPx = 0;   ///< declared image height (pixels, along +Z)
  double extentXM = 0.0;       ///< horizontal extent along X (m) from the first to the last pixel
  double verticalScaleM = 1.0; ///< height (m) of a full-scale (white) pixel above the base
};

enum class TerrainKind { Flat, Shapes, Heightmap };
struct TerrainDef {
  TerrainKind kind = TerrainKind::Flat;
  /// Height of the flat base (m, world Y).
  double baseHeightM = 0.0;
  /// Side of the square the analytic terrain covers (m), centred on the flyer.
  double extentM = 400.0;
  /// Sample spacing of the analytic terrain's heightfield (m).
  double spacingM = 2.0;
  std::vector<TerrainShapeDef> shapes;
  HeightmapDef heightmap;
};

/// Along-wind gusts: an Ornstein–Uhlenbeck process multiplying the mean speed.
struct GustDef {
  /// Standard deviation of the speed factor, as a FRACTION of the mean speed (0.1 = ±10 % rms).
  double amplitudeFraction = 0.0;
  /// Integral time scale (s): the autocorrelation falls to 1/e after this long.
  double timeScaleS = 4.0;
};

/// Cross-wind and vertical fluctuation of the inflow, as a fraction of the mean speed.
struct TurbulenceDef {
  /// Turbulence intensity: rms of each cross component / mean speed.
  double intensity = 0.0;
  /// Integral time scale of the cross components (s).
  double timeScaleS = 1.0;
};

struct WindDef {
  /// Mean wind speed at the reference height (m/s).
  double speedMps = 6.0;
  /// The direction the wind blows TOWARD (deg): 0 = +X, 90 = +Z.
  double directionDeg = 0.0;
  /// Height above ground where speedMps holds (m).
  double referenceHeightM = 10.0;
  /// Aerodynamic roughness length z0 of the log law (m): 0.0002 sea, 0.03 grass, 0.1 crops.
  double roughnessLengthM = 0.03;
  GustDef gust;
  TurbulenceDef turbulence;
};

/// Numerical settings of the grid solver.
struct SolverDef {
  /// Cells per side of the cubic grid (4–128; the paper uses 16).
  std::int64_t cells = 16;
  /// Relative divergence residual the projection must reach each step.
  double tolerance = 1e-3;
  /// Upper bound on conjugate-gradient iterations per projection.
  std::int64_t maxIterations = 200;
  /// Kinematic viscosity (m²/s); 0 turns diffusion off (air's 1.5e-5 is far below the grid's numerical diffusion).
  double viscosityM2ps = 0.0;
};

struct EnvironmentDef {
  std::string name;
  std::string description;
  /// Where the flyer stands (m, world X and Z); the ground height there gives Y.
  double flyerXM = 0.0, flyerZM = 0.0;
  DomainDef domain;
  SolverDef solver;
  TerrainDef terrain;
  WindDef wind;
};

/// Reads an environment object into a def; every problem is recorded in `root`'s
/// reader (file + field path). The caller runs reader.finish().
EnvironmentDef parseEnvironmentDef(json::Object& root);
/// Parses a whole JSON text (for tests and tools); `fileLabel` names it in errors.
Result<EnvironmentDef> parseEnvironmentText(std::string_view text, const std::string& fileLabel);

/// The heightfield of flat or analytic terrain (not heightmaps: see assets).
Heightfield buildAnalyticTerrain(const EnvironmentDef& def);
/// The heightfield of a decoded heightmap: `levels01` row-major (x fastest), each in
/// [0, 1]. Errors (naming `file` and the terrain.heightmap field) when the image's
/// size differs from the declared one.
Result<Heightfield> heightfieldFromLevels(const EnvironmentDef& def, std::size_t widthPx, std::size_t heightPx,
                                          const std::vector<double>& levels01, const std::string& file);

/// The resolved box of the wind grid (world frame, m).
struct Domain {
  Vec3 originM = Vec3::Zero();  ///< minimum corner
  Vec3 sizeM = Vec3::Ones();    ///< extent along X, Y, Z
};
/// The domain for a line of `lineLengthM` (≤ 0: the def's default): centred on the
/// flyer horizontally, from the lowest ground up.
Domain resolveDomain(const EnvironmentDef& def, const Heightfield& terrain, double lineLengthM = 0.0);

}  // namespace tako::fluid
