#pragma once
/// assets/Outline: a kite's outline rasterised on its plane and decomposed into the
/// rectangles of the seed paper's §3.7 — the pitch set as vertical bands (each band
/// a run of columns sharing one height) and the roll set as horizontal bands (rows
/// sharing one width). MODEL.md §3.7 does this by hand; here the fewest bands are
/// found whose shape matches the outline within a tolerance. Each band keeps the
/// area and the centroid of the part of the outline it replaces, so the set's area
/// equals the rasterised outline's (to rounding) and its first moment too.

#include "tako/aero/KiteDef.h"
#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <vector>

namespace tako::assets {

/// Cell coverage of an outline over its bounding box (m, sail plane).
struct OutlineRaster {
  Vec2 minM = Vec2::Zero();           ///< lower-left corner of the bounding box (m)
  Vec2 maxM = Vec2::Zero();           ///< upper-right corner (m)
  int nx = 0;                         ///< cells across x
  int ny = 0;                         ///< cells along y
  std::vector<std::uint8_t> covered;  ///< nx · ny, row-major from the bottom row: 1 = inside

  /// Cell width along x (m).
  double cellWidthM() const { return (maxM.x() - minM.x()) / nx; }
  /// Cell height along y (m).
  double cellHeightM() const { return (maxM.y() - minM.y()) / ny; }
  /// Whether cell (ix from the left, iy from the bottom) is inside the outline.
  bool at(int ix, int iy) const { return covered[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix)] != 0; }
  /// Area of the covered cells (m²).
  double areaM2() const;
};

/// Rasterises triangles given by sail-plane points (m) over their bounding box, with
/// `longSideCells` cells along the longer side (cells nearly square; the box is cut
/// exactly, so a rectangular outline is covered exactly). A cell is inside when its
/// centre is inside (or on the edge of) some triangle.
OutlineRaster rasteriseOutline(const std::vector<Vec2>& pointsM, const std::vector<std::uint32_t>& indices, int longSideCells);

/// How far the decomposition may depart from the outline.
struct BandOptions {
  /// The largest symmetric difference between a set and the outline, as a fraction of
  /// the outline's area. 0.10 keeps a 1 m diamond to 9 bands (the paper's hand-made 5
  /// bands depart by 18 %); shapes made of rectangles need no more bands than they have.
  double shapeTolerance = 0.10;
  int maxBands = 16;  ///< at most this many rectangles per set (each costs an evaluation)
};

/// The two sets and how well they match.
struct BandDecomposition {
  std::vector<aero::RectangleDef> pitchSet;  ///< vertical bands, left to right (m, sail plane)
  std::vector<aero::RectangleDef> rollSet;   ///< horizontal bands, bottom to top
  double outlineAreaM2 = 0.0;                ///< the raster's area (m²)
  double pitchAreaM2 = 0.0;                  ///< Σ pitch rectangles (m²)
  double rollAreaM2 = 0.0;                   ///< Σ roll rectangles (m²)
  double pitchShapeError = 0.0;              ///< symmetric difference / outline area (–)
  double rollShapeError = 0.0;               ///< likewise for the roll set (–)
};

/// Decomposes a raster. Errors: an empty raster; an outline that no `maxBands` bands
/// can follow within the tolerance (holes, a ring): write the rectangles by hand.
Result<BandDecomposition> decomposeOutline(const OutlineRaster& raster, const BandOptions& options = {});

}  // namespace tako::assets
