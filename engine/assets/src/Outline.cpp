#include "tako/assets/Outline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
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

// The band costs of every strip range [a, b) (m²), one O(n³) table shared by both searches.
class CostTable {
 public:
  CostTable(const std::vector<Strip>& s, double stripWidthM) : m_n(s.size()), m_cost(m_n * (m_n + 1), 0.0) {
    for (std::size_t a = 0; a < m_n; ++a)
      for (std::size_t b = a + 1; b <= m_n; ++b) m_cost[a * (m_n + 1) + b] = bandError(s, fitBand(s, a, b)) * stripWidthM;
  }
  double operator()(std::size_t a, std::size_t b) const { return m_cost[a * (m_n + 1) + b]; }

 private:
  std::size_t m_n;
  std::vector<double> m_cost;
};

Segmentation fromCuts(const std::vector<Strip>& s, const CostTable& cost, std::vector<std::size_t> cuts) {
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  Segmentation out;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    out.bands.push_back(fitBand(s, cuts[i], cuts[i + 1]));
    out.errorM2 += cost(cuts[i], cuts[i + 1]);
  }
  return out;
}

// Why: the fewest bands within the tolerance is an optimal segmentation of a 1D
// profile; dynamic programming over (bands, strips) finds the least-error split for
// each band count, and the first count under the tolerance wins.
std::optional<Segmentation> segmentFree(const std::vector<Strip>& s, const CostTable& cost, double limitM2, std::size_t maxBands) {
  const std::size_t n = s.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> best(maxBands + 1, std::vector<double>(n + 1, inf));
  std::vector<std::vector<std::size_t>> from(maxBands + 1, std::vector<std::size_t>(n + 1, 0));
  best[0][0] = 0.0;
  for (std::size_t k = 1; k <= std::min(maxBands, n); ++k) {
    for (std::size_t b = 1; b <= n; ++b)
      for (std::size_t a = k - 1; a < b; ++a) {
        const double e = best[k - 1][a] + cost(a, b);
        if (e < best[k][b]) best[k][b] = e, from[k][b] = a;
      }
    if (best[k][n] <= limitM2) {
      std::vector<std::size_t> cuts{n};
      for (std::size_t kk = k, b = n; kk >= 1; --kk) b = from[kk][b], cuts.push_back(b);
      return fromCuts(s, cost, cuts);
    }
  }
  return std::nullopt;
}

// Strips i and n−1−i alike to a cell: the outline is mirror-symmetric across the strips.
bool mirrored(const std::vector<Strip>& s, double cellM) {
  for (std::size_t i = 0; i < s.size() / 2; ++i) {
    const Strip& a = s[i];
    const Strip& b = s[s.size() - 1 - i];
    if (std::abs(a.lowM - b.lowM) > 1.01 * cellM || std::abs(a.highM - b.highM) > 1.01 * cellM ||
        std::abs(a.coveredM - b.coveredM) > 2.01 * cellM)
      return false;
  }
  return true;
}

// Why: a symmetric kite must get symmetric bands, or its rectangles would roll it on
// their own; the unconstrained optimum of a symmetric profile is often a tie broken
// to one side. This search builds the right half and mirrors it: a middle band
// [n−b, b) (or none, for an even strip count) and right bands each counted twice.
std::optional<Segmentation> segmentMirrored(const std::vector<Strip>& s, const CostTable& cost, double limitM2, std::size_t maxBands) {
  const std::size_t n = s.size();
  const double inf = std::numeric_limits<double>::infinity();
  // g[c][b]: least error of a symmetric split with c bands whose right part ends at b.
  std::vector<std::vector<double>> g(maxBands + 1, std::vector<double>(n + 1, inf));
  std::vector<std::vector<std::size_t>> from(maxBands + 1, std::vector<std::size_t>(n + 1, 0));
  if (n % 2 == 0) g[0][n / 2] = 0.0;
  for (std::size_t b = n / 2 + 1; b <= n; ++b) g[1][b] = cost(n - b, b);
  for (std::size_t c = 0; c + 2 <= maxBands; ++c)
    for (std::size_t a = n / 2; a < n; ++a) {
      if (g[c][a] == inf) continue;
      for (std::size_t b = a + 1; b <= n; ++b) {
        const double e = g[c][a] + 2.0 * cost(a, b);
        if (e < g[c + 2][b]) g[c + 2][b] = e, from[c + 2][b] = a;
      }
    }
  for (std::size_t c = 1; c <= maxBands; ++c) {
    if (g[c][n] == inf) continue;
    std::vector<std::size_t> cuts{0, n};
    std::size_t b = n;
    for (std::size_t cc = c; cc >= 2; cc -= 2) b = from[cc][b], cuts.push_back(b), cuts.push_back(n - b);
    Segmentation seg = fromCuts(s, cost, cuts);
    // The mirror is exact only to a cell: judge the split by its true error.
    if (seg.errorM2 <= limitM2) return seg;
  }
  return std::nullopt;
}

Result<Segmentation> segment(const std::vector<Strip>& s, double stripWidthM, double cellAlongM, double areaM2,
                             const BandOptions& opt, const char* setName) {
  const CostTable cost(s, stripWidthM);
  const auto maxBands = static_cast<std::size_t>(std::max(1, opt.maxBands));
  const double limit = opt.shapeTolerance * areaM2;
  if (mirrored(s, cellAlongM))
    if (auto seg = segmentMirrored(s, cost, limit, maxBands)) return *seg;
  if (auto seg = segmentFree(s, cost, limit, maxBands)) return *seg;
  std::ostringstream msg;
  msg << "the outline cannot be followed by " << maxBands << " " << setName << " bands within "
      << 100.0 * opt.shapeTolerance << " % of its area; it may have holes or a ring shape: write the rectangles by "
      << "hand (--rectangles FILE.json)";
  return makeError("", setName, msg.str());
}

std::int64_t cellsAlong(double lengthM, std::int64_t atLeast) {
  // One evaluation cell per ~0.4 m (the shipped rectangle's 2 × 3 over 0.8 × 1.2 m).
  const auto n = static_cast<std::int64_t>(std::ceil(lengthM / 0.4 - 1e-9));
  return std::clamp<std::int64_t>(std::max(n, atLeast), 1, 16);
}

// Why: edges on a micrometre grid, so that neighbouring bands share an edge exactly
// once written to kite.json (the loader refuses overlaps beyond round-off).
aero::RectangleDef snapped(double x0, double x1, double y0, double y1) {
  auto um = [](double v) { return std::round(v * 1e6); };
  aero::RectangleDef rect;
  rect.centerM = Vec2(0.5 * (um(x0) + um(x1)), 0.5 * (um(y0) + um(y1))) * 1e-6;
  rect.sizeM = Vec2(um(x1) - um(x0), um(y1) - um(y0)) * 1e-6;
  return rect;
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

  auto pitch = segment(cols, cw, ch, out.outlineAreaM2, opt, "pitch_set");
  if (!pitch.ok()) return pitch.error();
  auto roll = segment(rows, ch, cw, out.outlineAreaM2, opt, "roll_set");
  if (!roll.ok()) return roll.error();
  for (const Band& b : pitch->bands) {
    if (!(b.lengthM > 0.0)) continue;  // a gap between separate parts
    aero::RectangleDef rect = snapped(r.minM.x() + static_cast<double>(b.first) * cw, r.minM.x() + static_cast<double>(b.last) * cw,
                                      b.centreM - 0.5 * b.lengthM, b.centreM + 0.5 * b.lengthM);
    rect.cellsX = cellsAlong(rect.sizeM.x(), 1);
    rect.cellsY = cellsAlong(rect.sizeM.y(), 2);  // ≥ 2 along y: pitch damping (docs/kite-format.md)
    out.pitchAreaM2 += rect.sizeM.prod();
    out.pitchSet.push_back(rect);
  }
  for (const Band& b : roll->bands) {
    if (!(b.lengthM > 0.0)) continue;
    aero::RectangleDef rect = snapped(b.centreM - 0.5 * b.lengthM, b.centreM + 0.5 * b.lengthM,
                                      r.minM.y() + static_cast<double>(b.first) * ch, r.minM.y() + static_cast<double>(b.last) * ch);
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
