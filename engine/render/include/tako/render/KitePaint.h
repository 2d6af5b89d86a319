#pragma once
/// render/KitePaint: procedural paintings for the built-in kites, in the colours of
/// traditional Japanese kites (vermilion and indigo ink on white washi paper), made in
/// code so the game needs no texture files. The alpha channel cuts out the kite's
/// outline from its bounding box; the spars show through as thin bamboo lines.

#include "tako/render/Image.h"

#include <string>

namespace tako::aero {
struct KiteDef;
}

namespace tako::render {

/// The palette (sRGB).
inline constexpr Rgba8 kPaperWhite{244, 238, 220, 255};
inline constexpr Rgba8 kVermilion{206, 44, 34, 255};
inline constexpr Rgba8 kIndigo{30, 42, 96, 255};
inline constexpr Rgba8 kInk{26, 22, 20, 255};

/// A painting for kite `name` ("rectangle": an Edo-dako with a red sun and ink strokes;
/// "diamond": quartered vermilion and indigo; "yakko": the footman figure; anything
/// else: bands of both colours), `sizePx` pixels on its longer side, covering the
/// outline's bounding box of `def` (the image's top row is the kite's top edge).
Image paintKite(const aero::KiteDef& def, const std::string& name, int sizePx = 256);

/// True when the file-frame point (x, y) (m) lies on the kite's sail (inside a
/// pitch- or roll-set rectangle; for "diamond", inside the rhombus they approximate).
bool onSail(const aero::KiteDef& def, const std::string& name, double xM, double yM);

}  // namespace tako::render
