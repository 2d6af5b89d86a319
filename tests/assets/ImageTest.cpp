// assets/Image's decoder on hostile PNGs: stb_image grows its buffer to an IDAT chunk's
// declared length before it reads the chunk, so a few bytes declaring a huge chunk cost
// that much memory before failing (found by fuzzing the meshes target: a texture inside a
// .glb, tests/fuzz/crashes/meshes/texture-idat-length-512mb.glb; and the heightmap target).
// checkPngChunks refuses them first.
#include "tako/assets/Image.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace tako::assets {
namespace {

std::vector<std::uint8_t> smallPng() {
  auto png = encodePng(Image::solid(16, 8, Vec4(0.2, 0.4, 0.6, 1.0)));
  EXPECT_TRUE(png.ok()) << png.error().describe();
  return png.ok() ? *png : std::vector<std::uint8_t>{};
}

std::size_t find(const std::vector<std::uint8_t>& bytes, const char* type) {
  const std::string s(bytes.begin(), bytes.end());
  return s.find(type);
}

TEST(Image, APngWhoseChunkIsLongerThanTheFileIsRefusedBeforeDecoding) {
  std::vector<std::uint8_t> png = smallPng();
  ASSERT_FALSE(png.empty());
  ASSERT_TRUE(decodeImage(png.data(), png.size(), "ok.png").ok());
  const std::size_t idat = find(png, "IDAT");
  ASSERT_NE(idat, std::string::npos);
  ASSERT_GE(idat, 4u);
  // The IDAT's length field says 0x20000000 bytes (512 MB) in a file of under 100.
  std::vector<std::uint8_t> huge = png;
  huge[idat - 4] = 0x20;
  huge[idat - 3] = 0x00;
  huge[idat - 2] = 0x00;
  huge[idat - 1] = 0x00;
  const Status check = checkPngChunks(huge.data(), huge.size(), "huge.png", "texture");
  ASSERT_FALSE(check.ok());
  EXPECT_NE(check.error().describe().find("texture"), std::string::npos) << check.error().describe();
  auto decoded = decodeImage(huge.data(), huge.size(), "huge.png");
  ASSERT_FALSE(decoded.ok());
  const std::string msg = decoded.error().describe();
  EXPECT_NE(msg.find("huge.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a chunk declares 536870912 bytes"), std::string::npos) << msg;
  // A PNG cut inside its IDAT is refused the same way.
  const std::vector<std::uint8_t> cut(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(idat + 6));
  decoded = decodeImage(cut.data(), cut.size(), "cut.png");
  ASSERT_FALSE(decoded.ok());
  EXPECT_NE(decoded.error().describe().find("truncated or corrupt"), std::string::npos) << decoded.error().describe();
}

TEST(Image, BytesThatAreNotAPngPassTheChunkCheck) {
  const std::string text = "GIF89a, or anything else";
  EXPECT_TRUE(checkPngChunks(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), "x", "").ok());
  const std::vector<std::uint8_t> png = smallPng();
  EXPECT_TRUE(checkPngChunks(png.data(), png.size(), "ok.png", "").ok());
}

}  // namespace
}  // namespace tako::assets
