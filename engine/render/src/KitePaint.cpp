#include "tako/render/KitePaint.h"

#include "tako/aero/KiteDef.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tako::render {
namespace {

// Washi paper is not flat white: a small per-pixel fibre variation (a hash, not RNG
// state, so the same kite always gets the same picture).
double fibre(int x, int y) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<double>(h & 0xffffu) / 65535.0;
}

Rgba8 shade(Rgba8 c, double factor) {
  auto ch = [&](std::uint8_t v) { return static_cast<std::uint8_t>(std::clamp(v * factor, 0.0, 255.0)); };
  return {ch(c[0]), ch(c[1]), ch(c[2]), c[3]};
}

bool inRect(const aero::RectangleDef& r, double x, double y) {
  return std::abs(x - r.centerM.x()) <= 0.5 * r.sizeM.x() && std::abs(y - r.centerM.y()) <= 0.5 * r.sizeM.y();
}

// Distance from (x, y) to the segment a–b (m).
double segmentDistance(const Vec2& a, const Vec2& b, double x, double y) {
  const Vec2 p(x, y), ab = b - a;
  const double t = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// The picture itself, in outline-relative coordinates: u across [−1, 1] of the span,
// v up [−1, 1] of the chord, (x, y) the file-frame point (m).
Rgba8 edoDako(double u, double v, double aspect) {
  if (std::abs(u) > 0.86 || std::abs(v) > 0.9) return kIndigo;  // the indigo border
  // The red sun: a true circle on the sail (v scaled by the chord / span ratio).
  const double r = std::hypot(u, (v - 0.12) * aspect);
  // Thick ink brush strokes of a stylised 凧 (kite) over the sun: the frame 几 and the
  // cloth 巾 inside it.
  const double vv = v - 0.05;
  const bool frameTop = std::abs(vv - 0.55) < 0.07 && u > -0.55 && u < 0.5;
  const bool frameLeft = std::abs(u + 0.5 + 0.25 * (vv - 0.55)) < 0.08 && vv < 0.6 && vv > -0.7;
  const bool frameRight = std::abs(u - 0.48) < 0.08 && vv < 0.6 && vv > -0.55;
  const bool hook = std::abs(vv + 0.6 + 0.5 * (u - 0.55)) < 0.07 && u > 0.4 && u < 0.72;
  const bool clothBar = std::abs(vv - 0.22) < 0.06 && std::abs(u) < 0.3;
  const bool clothStem = std::abs(u) < 0.06 && vv < 0.3 && vv > -0.5;
  const bool clothSides = (std::abs(u + 0.27) < 0.055 || std::abs(u - 0.27) < 0.055) && vv < 0.22 && vv > -0.2;
  if (frameTop || frameLeft || frameRight || hook || clothBar || clothStem || clothSides) return kInk;
  if (r < 0.6) return kVermilion;
  return kPaperWhite;
}

Rgba8 diamondPaint(double u, double v) {
  const double r = std::hypot(u, v);
  if (r < 0.12) return kVermilion;
  if (r < 0.3) return kPaperWhite;
  if (std::abs(std::abs(u) + std::abs(v) - 0.93) < 0.05) return kInk;  // an ink line along the edge
  return (u * v > 0.0) ? kIndigo : kVermilion;
}

// The yakko (a footman with outstretched sleeves): x, y in the file frame (m).
Rgba8 yakkoPaint(double x, double y) {
  const double face = std::hypot(x, (y - 0.24) * 1.1);
  if (y > 0.31 && std::abs(x) < 0.12 && face < 0.16) return kInk;          // hair and topknot
  if (face < 0.11) {
    if (std::abs(std::abs(x) - 0.04) < 0.015 && std::abs(y - 0.25) < 0.012) return kInk;  // eyes
    if (std::abs(x) < 0.03 && std::abs(y - 0.19) < 0.008) return kVermilion;            // mouth
    return {240, 200, 160, 255};
  }
  if (y > 0.1 && std::abs(x) > 0.2) {  // the sleeves, each with a white crest
    const double crest = std::hypot(std::abs(x) - 0.36, y - 0.25);
    if (crest < 0.07) return crest < 0.04 ? kVermilion : kPaperWhite;
    return kIndigo;
  }
  if (std::abs(y + 0.02) < 0.025) return kInk;  // the belt
  if (y < -0.1) return std::abs(x) < 0.015 ? kPaperWhite : kInk;  // hakama with a fold
  if (std::abs(std::abs(x) - (0.13 - y * 0.5)) < 0.02 && y > -0.05) return kPaperWhite;  // the collar
  return kVermilion;
}

Rgba8 bands(double v) { return (static_cast<int>(std::floor((v + 1.0) * 3.0)) % 2 == 0) ? kVermilion : kIndigo; }

}  // namespace

bool onSail(const aero::KiteDef& def, const std::string& name, double xM, double yM) {
  const aero::Outline outline = aero::outlineOf(def);
  if (name == "diamond") {
    const Vec2 centre = 0.5 * (outline.minM + outline.maxM);
    return std::abs(xM - centre.x()) / (0.5 * outline.widthM()) + std::abs(yM - centre.y()) / (0.5 * outline.heightM()) <= 1.0;
  }
  for (const auto& r : def.pitchSet)
    if (inRect(r, xM, yM)) return true;
  for (const auto& r : def.rollSet)
    if (inRect(r, xM, yM)) return true;
  return false;
}

Image paintKite(const aero::KiteDef& def, const std::string& name, int sizePx) {
  const aero::Outline outline = aero::outlineOf(def);
  const double w = std::max(outline.widthM(), 1e-3), h = std::max(outline.heightM(), 1e-3);
  // The longer side gets sizePx pixels; the other keeps the kite's proportions.
  const int width = std::max(8, static_cast<int>(std::lround(sizePx * std::min(1.0, w / h))));
  const int height = std::max(8, static_cast<int>(std::lround(sizePx * std::min(1.0, h / w))));
  Image image = Image::filled(width, height, {0, 0, 0, 0});
  const double sparHalfWidthM = 0.006;
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px) {
      const double x = outline.minM.x() + (px + 0.5) / width * w;
      const double y = outline.maxM.y() - (py + 0.5) / height * h;
      if (!onSail(def, name, x, y)) continue;
      const double u = 2.0 * (x - outline.minM.x()) / w - 1.0, v = 2.0 * (y - outline.minM.y()) / h - 1.0;
      Rgba8 c = name == "rectangle" ? edoDako(u, v, h / w) : name == "diamond" ? diamondPaint(u, v) : name == "yakko" ? yakkoPaint(x, y) : bands(v);
      // The bamboo spars show through the paper as thin darker lines.
      for (const auto& spar : def.frame.spars)
        if (segmentDistance(spar.fromM, spar.toM, x, y) < sparHalfWidthM) c = shade(c, 0.7);
      image.set(px, py, shade(c, 0.93 + 0.07 * fibre(px, py)));
    }
  return image;
}

}  // namespace tako::render
