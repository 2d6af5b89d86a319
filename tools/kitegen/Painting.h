#pragma once
// The shipped kites' paintings, in the manner of Japanese kite painting (edo-dako,
// yakko-dako): bold sumi outlines, vermilion and indigo on paper white. Each painting
// is a function from a sail point (m, kite file frame) to a colour, so it can be
// sampled at any resolution; the outline decides what is paper and what is air.

#include "tako/core/Math.h"

#include <functional>
#include <string>
#include <vector>

namespace tako::kitegen {

/// A kite to paint: its outline (inside test, m) and its painting (RGBA in [0, 1]).
struct Painting {
  std::string name;
  Vec2 minM, maxM;                                 ///< the outline's box (m, file frame)
  std::function<bool(const Vec2&)> inside;         ///< the outline
  std::function<Vec4(const Vec2&)> colour;         ///< the painting at a point inside
  /// The sail as quads to mesh (each a convex quadrilateral, CCW seen from +z).
  std::vector<std::array<Vec2, 4>> patches;
};

/// The paper's three kites (docs/kite-format.md): a warrior's face on the 0.8 × 1.2 m
/// rectangle, a crest (mitsudomoe) over waves on the 1 m diamond, a yakko footman.
std::vector<Painting> traditionalKites();

}  // namespace tako::kitegen
