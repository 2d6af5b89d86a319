// The heightmap target: the bytes as the image behind an environment file.

#include "FuzzTargets.h"

#include "tako/assets/EnvironmentLoader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>

namespace tako::fuzz {
namespace {

// A PNG's declared size from its IHDR chunk (big-endian width and height at bytes
// 16–23), so that the environment file can declare the same and the decoder is
// reached; anything else is declared 65 × 65 (the loader then reports the mismatch).
std::pair<std::uint32_t, std::uint32_t> declaredSize(const std::uint8_t* data, std::size_t size) {
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t{data[at]} << 24) | (std::uint32_t{data[at + 1]} << 16) | (std::uint32_t{data[at + 2]} << 8) |
           std::uint32_t{data[at + 3]};
  };
  if (size >= 24 && data[1] == 'P' && data[2] == 'N' && data[3] == 'G') {
    const std::uint32_t w = be32(16), h = be32(20);
    // The file format allows 2–8192 pixels a side; outside, declare the default.
    if (w >= 2 && w <= 8192 && h >= 2 && h <= 8192) return {w, h};
  }
  return {65, 65};
}

}  // namespace

int heightmapImage(const std::uint8_t* data, std::size_t size) {
  writeScratch("heightmap.png", data, size);
  const auto [w, h] = declaredSize(data, size);
  const std::string env = R"({"name": "fuzz", "terrain": {"type": "heightmap", "base_height_m": -2,
      "heightmap": {"image": "heightmap.png", "width_px": )" +
                          std::to_string(w) + R"(, "height_px": )" + std::to_string(h) +
                          R"(, "extent_x_m": 128, "vertical_scale_m": 6}},
      "wind": {"speed_mps": 6}})";
  const auto path = writeScratch("heightmap-env.json", reinterpret_cast<const std::uint8_t*>(env.data()), env.size());
  auto loaded = assets::loadEnvironmentFile(path);
  if (!loaded.ok()) {
    TAKO_FUZZ_CHECK(!loaded.error().describe().empty());
    return 0;
  }
  // Accepted: every height between the base and base + vertical scale, as the format says.
  const auto& heights = loaded->terrain.heightsM();
  TAKO_FUZZ_CHECK(heights.size() == static_cast<std::size_t>(w) * h);
  TAKO_FUZZ_CHECK(
      std::all_of(heights.begin(), heights.end(), [](double y) { return std::isfinite(y) && y >= -2.0 && y <= 4.0; }));
  return 0;
}

}  // namespace tako::fuzz
