#include "tako/assets/Outline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace tako::assets {
namespace {

// One column (or row) of the raster seen as a profile: its covered extent and length.
struct Strip {
  double lowM = 0.0, highM = 0.0;  ///< first and last covered position (m); equal when empty
  double coveredM = 0.0;           ///< covered length (m); less than high − low when it has holes
};

struct Band {
  std::size_t first = 0, last = 0;  ///< strips [first, last)
  double lengthM = 0.0, centreM = 0.0;  ///< the band rectangle's extent across the strips and its centre
};

// Why: a band of strips [a, b) is replaced by one rectangle of the same area (the mean
// covered length) centred on the strips' area-weighted centre, which keeps the band's
// area and first moment (what lift and the pitch or roll moment depend on).
Band fitBand(const std::vector<Strip>& s, std::size_t a, std::size_t b) {
  double sumLen = 0.0, sumMoment = 0.0;
  for (std::size_t j = a; j < b; ++j) {
    sumLen += s[j].coveredM;
    sumMoment += s[j].coveredM * 0.5 * (s[j].lowM + s[j].highM);
  }
  Band band{a, b, sumLen / static_cast<double>(b - a), sumLen > 0 ? sumMoment / sumLen : 0.0};
  return band;
}

// Symmetric difference (per unit strip width) between the strips and the band's rectangle.
double bandError(const std::vector<Strip>& s, const Band& band) {
  const double lo = band.centreM - 0.5 * band.lengthM, hi = band.centreM + 0.5 * band.lengthM;
  double err = 0.0;
  for (std::size_t j = band.first; j < band.last; ++j) {
    const double overlap = std::max(0.0, std::min(hi, s[j].highM) - std::max(lo, s[j].lowM));
    // Holes inside a strip are outside the outline but inside the rectangle's overlap.
    const double holes = (s[j].highM - s[j].lowM) - s[j].coveredM;
    err += s[j].coveredM + band.lengthM - 2.0 * std::max(0.0, overlap - holes);
  }
  return err;
}

struct Segmentation {
  std::vector<Band> bands;
  double errorM2 = 0.0;
};

// Why: the fewest bands within the tolerance is an optimal segmentation of a 1D profile;
// dynamic programming over (bands, strips) finds the least-error split for each band
// count, and the first count under the tolerance wins (O(n³) for the cost table, n ≤ 512).
Result<Segmentation> segment(const std::vector<Strip>& s, double stripWidthM, double areaM2, const BandOptions& opt,
                             const char* setName) {
  const std::size_t n = s.size();
  std::vector<double> cost(n * (n + 1), 0.0);
  auto at = [&](std::size_t a, std::size_t b) -> double& { return cost[a * (n + 1) + b]; };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b <= n; ++b) at(a, b) = bandError(s, fitBand(s, a, b)) * stripWidthM;
  const double inf = std::numeric_limits<double>::infinity();
  const auto maxBands = static_cast<std::size_t>(std::max(1, opt.maxBands));
  std::vector<double> prev(n + 1, inf), cur(n + 1, inf);
  std::vector<std::vector<std::size_t>> cut(maxBands + 1, std::vector<std::size_t>(n + 1, 0));
  prev[0] = 0.0;
  double best = inf;
  for (std::size_t k = 1; k <= std::min(maxBands, n); ++k) {
    std::fill(cur.begin(), cur.end(), inf);
    for (std::size_t b = 1; b <= n; ++b)
      for (std::size_t a = k - 1; a < b; ++a) {
        // Ties go to the later cut; with strict "<" below a mirror-symmetric profile keeps
        // its symmetric split, which the DP meets first from the left on the best path.
        const double e = prev[a] + at(a, b);
        if (e < cur[b] - 1e-15 * areaM2) cur[b] = e, cut[k][b] = a;
      }
    best = cur[n];
    if (best <= opt.shapeTolerance * areaM2) {
      Segmentation out;
      out.errorM2 = best;
      std::size_t b = n;
      for (std::size_t kk = k; kk >= 1; --kk) {
        const std::size_t a = cut[kk][b];
        out.bands.push_back(fitBand(s, a, b));
        b = a;
      }
      std::reverse(out.bands.begin(), out.bands.end());
      return out;
    }
    std::swap(prev, cur);
  }
  std::ostringstream msg;
  msg << "the outline cannot be followed by " << maxBands << " " << setName << " bands within "
      << 100.0 * opt.shapeTolerance << " % (best: " << 100.0 * best / areaM2
      << " %); it may have holes or a ring shape: write the rectangles by hand (--rectangles FILE.json)";
  return makeError("", setName, msg.str());
}

std::int64_t cellsAlong(double lengthM, std::int64_t atLeast) {
  // One evaluation cell per ~0.4 m (the shipped rectangle's 2 × 3 over 0.8 × 1.2 m).
  const auto n = static_cast<std::int64_t>(std::ceil(lengthM / 0.4 - 1e-9));
  return std::clamp<std::int64_t>(std::max(n, atLeast), 1, 16);
}

}  // namespace

double OutlineRaster::areaM2() const {
  const auto n = std::count(covered.begin(), covered.end(), std::uint8_t{1});
  return static_cast<double>(n) * cellWidthM() * cellHeightM();
}

OutlineRaster rasteriseOutline(const std::vector<Vec2>& pts, const std::vector<std::uint32_t>& indices, int longSideCells) {
  OutlineRaster r;
  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < indices.size(); ++i) lo = lo.cwiseMin(pts[indices[i]]), hi = hi.cwiseMax(pts[indices[i]]);
  if (indices.empty() || !((hi - lo).minCoeff() > 0.0)) return r;
  r.minM = lo;
  r.maxM = hi;
  const Vec2 ext = hi - lo;
  const double cell = std::max(ext.x(), ext.y()) / std::max(1, longSideCells);
  r.nx = std::max(1, static_cast<int>(std::lround(ext.x() / cell)));
  r.ny = std::max(1, static_cast<int>(std::lround(ext.y() / cell)));
  r.covered.assign(static_cast<std::size_t>(r.nx) * static_cast<std::size_t>(r.ny), 0);
  const double sx = r.nx / ext.x(), sy = r.ny / ext.y();
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const Vec2 a = (pts[indices[t]] - lo).cwiseProduct(Vec2(sx, sy));
    const Vec2 b = (pts[indices[t + 1]] - lo).cwiseProduct(Vec2(sx, sy));
    const Vec2 c = (pts[indices[t + 2]] - lo).cwiseProduct(Vec2(sx, sy));
    const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (area2 == 0.0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(r.nx - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(r.ny - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py)) / area2;
        const double w1 = ((c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py)) / area2;
        // Edges count, with a margin for round-off, so shared edges leave no gaps.
        if (w0 >= -1e-9 && w1 >= -1e-9 && 1.0 - w0 - w1 >= -1e-9)
          r.covered[static_cast<std::size_t>(y) * static_cast<std::size_t>(r.nx) + static_cast<std::size_t>(x)] = 1;
      }
  }
  return r;
}

Result<BandDecomposition> decomposeOutline(const OutlineRaster& r, const BandOptions& opt) {
  BandDecomposition out;
  out.outlineAreaM2 = r.nx > 0 ? r.areaM2() : 0.0;
  if (!(out.outlineAreaM2 > 0.0)) return makeError("", "outline", "the outline is empty (no cell of the raster is covered)");
  const double cw = r.cellWidthM(), ch = r.cellHeightM();

  // Columns: extent along y (the pitch set); rows: extent along x (the roll set).
  std::vector<Strip> cols(static_cast<std::size_t>(r.nx)), rows(static_cast<std::size_t>(r.ny));
  for (int ix = 0; ix < r.nx; ++ix) {
    int first = -1, last = -1, count = 0;
    for (int iy = 0; iy < r.ny; ++iy)
      if (r.at(ix, iy)) first = first < 0 ? iy : first, last = iy, ++count;
    if (count > 0) cols[static_cast<std::size_t>(ix)] = {r.minM.y() + first * ch, r.minM.y() + (last + 1) * ch, count * ch};
  }
  for (int iy = 0; iy < r.ny; ++iy) {
    int first = -1, last = -1, count = 0;
    for (int ix = 0; ix < r.nx; ++ix)
      if (r.at(ix, iy)) first = first < 0 ? ix : first, last = ix, ++count;
    if (count > 0) rows[static_cast<std::size_t>(iy)] = {r.minM.x() + first * cw, r.minM.x() + (last + 1) * cw, count * cw};
  }

  auto pitch = segment(cols, cw, out.outlineAreaM2, opt, "pitch_set");
  if (!pitch.ok()) return pitch.error();
  auto roll = segment(rows, ch, out.outlineAreaM2, opt, "roll_set");
  if (!roll.ok()) return roll.error();
  for (const Band& b : pitch->bands) {
    if (!(b.lengthM > 0.0)) continue;  // a gap between separate parts
    aero::RectangleDef rect;
    rect.sizeM = Vec2(static_cast<double>(b.last - b.first) * cw, b.lengthM);
    rect.centerM = Vec2(r.minM.x() + 0.5 * static_cast<double>(b.first + b.last) * cw, b.centreM);
    rect.cellsX = cellsAlong(rect.sizeM.x(), 1);
    rect.cellsY = cellsAlong(rect.sizeM.y(), 2);  // ≥ 2 along y: pitch damping (docs/kite-format.md)
    out.pitchAreaM2 += rect.sizeM.prod();
    out.pitchSet.push_back(rect);
  }
  for (const Band& b : roll->bands) {
    if (!(b.lengthM > 0.0)) continue;
    aero::RectangleDef rect;
    rect.sizeM = Vec2(b.lengthM, static_cast<double>(b.last - b.first) * ch);
    rect.centerM = Vec2(b.centreM, r.minM.y() + 0.5 * static_cast<double>(b.first + b.last) * ch);
    rect.cellsX = cellsAlong(rect.sizeM.x(), 2);  // ≥ 2 along x: roll damping
    rect.cellsY = cellsAlong(rect.sizeM.y(), 1);
    out.rollAreaM2 += rect.sizeM.prod();
    out.rollSet.push_back(rect);
  }
  out.pitchShapeError = pitch->errorM2 / out.outlineAreaM2;
  out.rollShapeError = roll->errorM2 / out.outlineAreaM2;
  return out;
}

}  // namespace tako::assets
