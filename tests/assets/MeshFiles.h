#pragma once
// Test helpers: mesh files written by hand (OBJ + MTL, glTF 2.0 with a base64 buffer
// and an external PNG), so the importer is checked against files whose every number
// the test chose, not against another exporter's idea of them.

#include "tako/assets/Image.h"
#include "tako/core/Math.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tako::assets::test {

/// Four quadrants: top-left red, top-right indigo, bottom-left paper white, bottom-right black.
Image quadrantPicture(int sizePx);
extern const Vec4 kRed, kIndigo, kPaper, kBlack;

/// Writes a PNG; returns its path.
std::filesystem::path writePng(const std::filesystem::path& path, const Image& image);

/// One triangle mesh for the writers: positions (file units), uv, optional colours.
struct TestMesh {
  std::vector<Vec3> positions;
  std::vector<Vec2> uv;            ///< the format's own convention (OBJ: v up; glTF: v down)
  std::vector<Vec4> colours;       ///< empty: none
  std::vector<std::uint32_t> indices;
  Vec4 baseColour = Vec4::Ones();
  std::string texture;             ///< image file name next to the mesh; empty: none
  bool textureTransformHalf = false;  ///< glTF: KHR_texture_transform scale [0.5, 0.5]
};

/// OBJ + MTL (one material per mesh, named m0, m1, …).
void writeObj(const std::filesystem::path& objPath, const std::vector<TestMesh>& meshes);
/// glTF 2.0 with an embedded base64 buffer and external images (one node per mesh).
void writeGltf(const std::filesystem::path& gltfPath, const std::vector<TestMesh>& meshes);

/// A flat quad (two triangles) over [x0, x1] × [y0, y1] at z, CCW seen from +z, uv 0–1 with v up.
TestMesh quad(double x0, double y0, double x1, double y1, double z = 0.0);

}  // namespace tako::assets::test
