#include "Bake.h"

#include <algorithm>
#include <cmath>

namespace tako::assets::detail {

Image bakeTexture(const SourceMesh& src, const std::vector<Vec3>& P, const Vec2& minM, const Vec2& maxM, int longSidePx) {
  const Vec2 extent = maxM - minM;
  const double pxPerM = longSidePx / std::max(extent.x(), extent.y());
  Image img;
  img.width = std::max(1, static_cast<int>(std::lround(extent.x() * pxPerM)));
  img.height = std::max(1, static_cast<int>(std::lround(extent.y() * pxPerM)));
  const auto count = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  std::vector<Vec4> colour(count, Vec4::Zero());
  std::vector<std::uint8_t> painted(count, 0);
  const double sx = img.width / extent.x(), sy = img.height / extent.y();

  // Why: back faces first, then front faces over them, so a two-sided or thick sail
  // shows its windward painting (the face the flyer sees).
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t t = 0; t < src.triangleCount(); ++t) {
      const std::uint32_t i0 = src.indices[3 * t], i1 = src.indices[3 * t + 1], i2 = src.indices[3 * t + 2];
      const Vec2 a((P[i0].x() - minM.x()) * sx, (P[i0].y() - minM.y()) * sy);
      const Vec2 b((P[i1].x() - minM.x()) * sx, (P[i1].y() - minM.y()) * sy);
      const Vec2 c((P[i2].x() - minM.x()) * sx, (P[i2].y() - minM.y()) * sy);
      const double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if ((area2 > 0) != (pass == 1) || area2 == 0.0) continue;
      const SourceMaterial& mat = src.materials[src.triangleMaterial[t]];
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
      const int x1 = std::min(img.width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
      const int y1 = std::min(img.height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          // Barycentric coordinates of the pixel centre; edges count (no gaps between triangles).
          const Vec2 p(x + 0.5, y + 0.5);
          const double w0 = ((b.x() - p.x()) * (c.y() - p.y()) - (c.x() - p.x()) * (b.y() - p.y())) / area2;
          const double w1 = ((c.x() - p.x()) * (a.y() - p.y()) - (a.x() - p.x()) * (c.y() - p.y())) / area2;
          const double w2 = 1.0 - w0 - w1;
          if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
          Vec4 col = mat.baseColour;
          if (mat.texture) {
            const Vec2 uv = w0 * src.uv[i0] + w1 * src.uv[i1] + w2 * src.uv[i2];
            col = col.cwiseProduct(mat.texture->sample(uv.x(), uv.y()));
          }
          const std::size_t k = static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x);
          colour[k] = col;
          painted[k] = 1;
        }
    }
  }

  // Why: texture filtering and mipmaps read pixels just outside the outline; giving them
  // the nearest painted colour (at alpha 0) keeps a dark fringe off the kite's edge.
  Vec4 mean = Vec4::Zero();
  std::size_t n = 0;
  for (std::size_t k = 0; k < count; ++k)
    if (painted[k]) mean += colour[k], ++n;
  mean = n > 0 ? Vec4(mean / static_cast<double>(n)) : Vec4::Ones();
  std::vector<std::uint8_t> filled = painted;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<std::uint8_t> next = filled;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x);
        if (filled[k]) continue;
        for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= img.width || yy >= img.height) continue;
          const std::size_t j = static_cast<std::size_t>(yy) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(xx);
          if (!filled[j]) continue;
          colour[k] = colour[j];
          next[k] = 1;
          break;
        }
      }
    filled = std::move(next);
  }
  img.rgba.resize(count * 4);
  for (std::size_t k = 0; k < count; ++k) {
    Vec4 c = filled[k] ? colour[k] : mean;
    if (!painted[k]) c.w() = 0.0;
    for (int ch = 0; ch < 4; ++ch)
      img.rgba[4 * k + static_cast<std::size_t>(ch)] = static_cast<std::uint8_t>(std::lround(std::clamp(c[ch], 0.0, 1.0) * 255.0));
  }
  return img;
}

}  // namespace tako::assets::detail
