#pragma once
/// assets/Image: RGBA8 pictures as the kite meshes carry them, decoded and encoded
/// with stb (the only image code in Tako). Rows run from v = 0 (the picture's
/// bottom) up to v = 1 (its top), the order OpenGL's glTexImage2D takes, so a
/// texture coordinate (u, v) with v up samples the picture the way it was painted.

#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tako::assets {

/// An RGBA8 picture (sRGB-encoded bytes as stored in PNG), bottom row first.
struct Image {
  int width = 0;                    ///< pixels across (u)
  int height = 0;                   ///< pixels up (v)
  std::vector<std::uint8_t> rgba;   ///< width · height · 4 bytes, row 0 = bottom of the picture

  /// True when the picture has no pixels.
  bool empty() const { return width <= 0 || height <= 0; }
  /// One pixel as RGBA in [0, 1] (x from the left, y from the bottom), clamped to the picture.
  Vec4 pixel(int x, int y) const;
  /// Bilinear sample at (u, v) with repeat wrapping, RGBA in [0, 1] (the glTF sampler's default).
  Vec4 sample(double u, double v) const;
  /// A picture of one colour (RGBA in [0, 1]).
  static Image solid(int width, int height, const Vec4& rgba);
};

/// Checks a PNG's chunks before it is decoded: every chunk's declared length must fit in
/// the bytes that follow it (stb_image grows its buffer to an IDAT chunk's declared length
/// before reading the chunk). Bytes that are not a PNG pass (other formats are bounded by
/// their header's size). Errors name `label` and `field`.
Status checkPngChunks(const std::uint8_t* bytes, std::size_t size, const std::string& label, const std::string& field);
/// Decodes PNG/JPEG/… bytes (a PNG's chunks checked first); `label` names the source in errors.
Result<Image> decodeImage(const std::uint8_t* bytes, std::size_t size, const std::string& label);
/// Reads and decodes an image file.
Result<Image> readImageFile(const std::filesystem::path& path);
/// Encodes a picture as PNG bytes.
Result<std::vector<std::uint8_t>> encodePng(const Image& image);

}  // namespace tako::assets
