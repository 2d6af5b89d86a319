#pragma once
/// render/Image: an 8-bit RGBA picture in memory (row 0 at the top), for kite
/// textures, screenshots and pixel read-back, and its PNG reading and writing.

#include "tako/core/Result.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace tako::render {

/// One pixel, 8 bits per channel, sRGB-encoded colour and linear alpha.
using Rgba8 = std::array<std::uint8_t, 4>;

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< width × height × 4 bytes, row-major, row 0 at the top

  /// A width × height image filled with one colour.
  static Image filled(int width, int height, Rgba8 colour);
  bool empty() const { return width <= 0 || height <= 0; }
  /// The pixel at (x, y), x to the right, y downward; must be inside.
  Rgba8 at(int x, int y) const;
  void set(int x, int y, Rgba8 colour);
};

/// Writes a PNG; the error names the file.
Status writePng(const std::filesystem::path& path, const Image& image);
/// Reads a PNG (or any format stb_image knows) as RGBA; the error names the file and why.
Result<Image> readImage(const std::filesystem::path& path);

}  // namespace tako::render
