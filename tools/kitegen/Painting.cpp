#include "Painting.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tako::kitegen {
namespace {

// The palette: washi paper, vermilion (shu), indigo (ai), sumi ink.
const Vec4 kPaper(0.96, 0.93, 0.85, 1.0);
const Vec4 kRed(0.80, 0.16, 0.10, 1.0);
const Vec4 kIndigo(0.12, 0.19, 0.40, 1.0);
const Vec4 kInk(0.07, 0.06, 0.06, 1.0);
constexpr double kPi = 3.14159265358979323846;

// Signed distances (m): negative inside. Shapes are drawn as fill + a bold ink rim.
double circle(const Vec2& p, const Vec2& c, double r) { return (p - c).norm() - r; }
double ellipse(const Vec2& p, const Vec2& c, const Vec2& r) {
  // Scaled-circle approximation: exact on the axes, good enough for a brush.
  const Vec2 q = (p - c).cwiseQuotient(r);
  return (q.norm() - 1.0) * std::min(r.x(), r.y());
}
double box(const Vec2& p, const Vec2& lo, const Vec2& hi) {
  const Vec2 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const Vec2 d = (p - c).cwiseAbs() - h;
  return d.cwiseMax(0.0).norm() + std::min(std::max(d.x(), d.y()), 0.0);
}
// A brush stroke: a segment with a width tapering from w0 to w1.
double stroke(const Vec2& p, const Vec2& a, const Vec2& b, double w0, double w1) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm() - 0.5 * (w0 + t * (w1 - w0));
}

// Paints `fill` inside a shape and a sumi rim of width `rim` on its edge.
void layer(Vec4& out, double d, const Vec4& fill, double rim) {
  if (d < 0.0) out = fill;
  if (rim > 0.0 && std::abs(d) < 0.5 * rim) out = kInk;
}

// Seigaiha, the blue-sea-wave pattern: rows of concentric arcs, each row overlapping
// the one above. `scale` is the arc radius (m).
Vec4 seigaiha(const Vec2& p, double scale, const Vec4& sea, const Vec4& foam) {
  const double dy = 0.5 * scale;
  const int row0 = static_cast<int>(std::floor(p.y() / dy)) - 1;
  for (int row = row0; row <= row0 + 3; ++row) {
    const double cy = row * dy;
    const double shift = (row % 2 == 0) ? 0.0 : scale;
    const double cx = std::round((p.x() - shift) / (2.0 * scale)) * 2.0 * scale + shift;
    for (double x : {cx - 2.0 * scale, cx, cx + 2.0 * scale}) {
      const double d = (p - Vec2(x, cy)).norm();
      if (d < scale && p.y() >= cy) {
        // Four rings per scale, alternating sea and foam; the centre is sea.
        const int ring = static_cast<int>(d / (scale / 4.0));
        return ring % 2 == 1 ? foam : sea;
      }
    }
  }
  return sea;
}

// The three commas of mitsudomoe: a round head on the rim, a tail that thins along it.
bool tomoe(const Vec2& p, const Vec2& c, double radius) {
  const Vec2 q = p - c;
  const double r = q.norm(), th = std::atan2(q.y(), q.x());
  const double head = 0.28 * radius;
  for (int k = 0; k < 3; ++k) {
    const double a = kPi / 2 + k * 2.0 * kPi / 3.0;
    const Vec2 hc = c + (radius - head) * Vec2(std::cos(a), std::sin(a));
    if ((p - hc).norm() < head) return true;
    double delta = a - th;
    while (delta < 0) delta += 2.0 * kPi;
    while (delta >= 2.0 * kPi) delta -= 2.0 * kPi;
    const double span = 0.62 * kPi;
    if (delta < span) {
      const double t = delta / span;
      // The tail hugs the rim, then spirals in as it thins.
      const double outer = radius * (1.0 - 0.3 * t * t);
      const double width = 2.0 * head * (1.0 - t);
      if (r < outer && r > outer - width) return true;
    }
  }
  return false;
}

// ---- the rectangle: a warrior's face (musha-e) under a horned helmet, waves below ----
Vec4 warrior(const Vec2& p) {
  Vec4 c = kPaper;
  // Sea below, a red sky behind the helmet.
  if (p.y() < -0.36) c = seigaiha(p, 0.06, kIndigo, kPaper);
  if (p.y() > 0.28) c = kRed;
  // The helmet's bowl and its neck guard.
  layer(c, std::max(ellipse(p, Vec2(0, 0.12), Vec2(0.35, 0.34)), 0.14 - p.y()), kIndigo, 0.014);
  layer(c, box(p, Vec2(-0.37, 0.08), Vec2(0.37, 0.16)), kRed, 0.012);
  // Kuwagata horns and the crest between them.
  for (double s : {-1.0, 1.0}) {
    layer(c, stroke(p, Vec2(0.05 * s, 0.42), Vec2(0.26 * s, 0.56), 0.07, 0.03), kPaper, 0.012);
  }
  layer(c, circle(p, Vec2(0, 0.40), 0.06), kRed, 0.012);
  // The armour's collar, under the chin.
  layer(c, box(p, Vec2(-0.36, -0.40), Vec2(0.36, -0.34)), kRed, 0.012);
  // The face.
  layer(c, ellipse(p, Vec2(0, -0.09), Vec2(0.26, 0.27)), kPaper, 0.016);
  for (double s : {-1.0, 1.0}) {
    // Kumadori: red stage make-up sweeping up from the eyes and the cheeks.
    layer(c, stroke(p, Vec2(0.08 * s, -0.01), Vec2(0.24 * s, 0.06), 0.035, 0.012), kRed, 0.0);
    layer(c, stroke(p, Vec2(0.07 * s, -0.13), Vec2(0.21 * s, -0.08), 0.03, 0.01), kRed, 0.0);
    // Eyebrows: thick sumi, angled in anger.
    layer(c, stroke(p, Vec2(0.04 * s, 0.02), Vec2(0.20 * s, 0.08), 0.035, 0.02), kInk, 0.0);
    // Eyes with a glaring pupil.
    layer(c, ellipse(p, Vec2(0.11 * s, -0.02), Vec2(0.055, 0.028)), kPaper, 0.012);
    layer(c, circle(p, Vec2(0.10 * s, -0.02), 0.016), kInk, 0.0);
  }
  // Nose and the open, shouting mouth.
  layer(c, stroke(p, Vec2(0, -0.04), Vec2(-0.025, -0.12), 0.012, 0.012), kInk, 0.0);
  layer(c, stroke(p, Vec2(-0.025, -0.12), Vec2(0.03, -0.125), 0.012, 0.012), kInk, 0.0);
  layer(c, ellipse(p, Vec2(0, -0.22), Vec2(0.09, 0.04)), kRed, 0.014);
  layer(c, box(p, Vec2(-0.06, -0.215), Vec2(0.06, -0.2)), kPaper, 0.0);
  // A sumi border frames the kite, as on edo-dako.
  if (std::abs(p.x()) > 0.385 || std::abs(p.y()) > 0.585) c = kInk;
  return c;
}

// ---- the diamond: a mitsudomoe crest in a vermilion sun over waves ----
Vec4 crest(const Vec2& p) {
  Vec4 c = kPaper;
  const double edge = (std::abs(p.x()) + std::abs(p.y()) - 0.5) / std::sqrt(2.0);
  if (p.y() < -0.12) c = seigaiha(p, 0.05, kIndigo, kPaper);
  layer(c, circle(p, Vec2(0, 0.04), 0.25), kRed, 0.014);
  layer(c, circle(p, Vec2(0, 0.04), 0.19), kPaper, 0.010);
  if (tomoe(p, Vec2(0, 0.04), 0.18)) c = kIndigo;
  // The border: an indigo band inside the edge with sumi lines.
  if (edge > -0.035) c = kIndigo;
  if (std::abs(edge + 0.035) < 0.005 || edge > -0.006) c = kInk;
  return c;
}

// ---- the yakko: a footman with outstretched sleeves ----
Vec4 yakko(const Vec2& p) {
  Vec4 c = kPaper;
  const bool sleeve = std::abs(p.x()) > 0.2 && p.y() > 0.1;
  if (sleeve) {
    // Indigo sleeves with waves, a red cuff.
    c = seigaiha(p, 0.045, kIndigo, kPaper);
    if (std::abs(p.x()) > 0.44) c = kRed;
  } else if (p.y() < 0.12) {
    // The kimono: vermilion with an indigo obi and a white crest on the chest.
    c = kRed;
    layer(c, box(p, Vec2(-0.2, -0.2), Vec2(0.2, -0.13)), kIndigo, 0.012);
    layer(c, circle(p, Vec2(0, -0.01), 0.075), kPaper, 0.012);
    if (tomoe(p, Vec2(0, -0.01), 0.06)) c = kRed;
    // Hakama folds below the obi.
    for (double x : {-0.1, 0.0, 0.1})
      if (p.y() < -0.2 && std::abs(p.x() - x) < 0.006) c = kInk;
    // The collar's V.
    if (std::abs(std::abs(p.x()) - (0.12 - p.y()) * 0.6) < 0.008 && p.y() > 0.0) c = kInk;
  } else {
    c = kPaper;
  }
  // The face: white with a sumi topknot, fierce brows and a red mouth.
  layer(c, ellipse(p, Vec2(0, 0.24), Vec2(0.13, 0.13)), kPaper, 0.014);
  layer(c, std::max(ellipse(p, Vec2(0, 0.29), Vec2(0.135, 0.1)), 0.30 - p.y()), kInk, 0.0);
  layer(c, ellipse(p, Vec2(0, 0.385), Vec2(0.03, 0.018)), kInk, 0.0);
  for (double s : {-1.0, 1.0}) {
    layer(c, stroke(p, Vec2(0.02 * s, 0.25), Vec2(0.09 * s, 0.28), 0.022, 0.012), kInk, 0.0);
    layer(c, circle(p, Vec2(0.05 * s, 0.225), 0.012), kInk, 0.0);
    layer(c, stroke(p, Vec2(0.06 * s, 0.21), Vec2(0.1 * s, 0.23), 0.016, 0.006), kRed, 0.0);
  }
  layer(c, ellipse(p, Vec2(0, 0.165), Vec2(0.035, 0.015)), kRed, 0.008);
  // Sumi outline of the whole figure.
  const double out = std::min(box(p, Vec2(-0.2, -0.4), Vec2(0.2, 0.4)), box(p, Vec2(-0.5, 0.1), Vec2(0.5, 0.4)));
  if (out > -0.008) c = kInk;
  return c;
}

std::array<Vec2, 4> rect(double x0, double y0, double x1, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

}  // namespace

std::vector<Painting> traditionalKites() {
  std::vector<Painting> kites;
  {
    Painting k;
    k.name = "rectangle";
    k.minM = Vec2(-0.4, -0.6);
    k.maxM = Vec2(0.4, 0.6);
    k.inside = [](const Vec2& p) { return std::abs(p.x()) <= 0.4 && std::abs(p.y()) <= 0.6; };
    k.colour = warrior;
    k.patches = {rect(-0.4, -0.6, 0.4, 0.6)};
    kites.push_back(k);
  }
  {
    Painting k;
    k.name = "diamond";
    k.minM = Vec2(-0.5, -0.5);
    k.maxM = Vec2(0.5, 0.5);
    k.inside = [](const Vec2& p) { return std::abs(p.x()) + std::abs(p.y()) <= 0.5; };
    k.colour = crest;
    k.patches = {{Vec2(0, -0.5), Vec2(0.5, 0), Vec2(0, 0.5), Vec2(-0.5, 0)}};
    kites.push_back(k);
  }
  {
    Painting k;
    k.name = "yakko";
    k.minM = Vec2(-0.5, -0.4);
    k.maxM = Vec2(0.5, 0.4);
    k.inside = [](const Vec2& p) {
      return (std::abs(p.x()) <= 0.2 && std::abs(p.y()) <= 0.4) || (std::abs(p.x()) <= 0.5 && p.y() >= 0.1 && p.y() <= 0.4);
    };
    k.colour = yakko;
    k.patches = {rect(-0.2, -0.4, 0.2, 0.4), rect(-0.5, 0.1, -0.2, 0.4), rect(0.2, 0.1, 0.5, 0.4)};
    kites.push_back(k);
  }
  return kites;
}

}  // namespace tako::kitegen
