#pragma once
/// assets/KiteMesh: the painted mesh of a kite, as the renderer draws it. A kite's
/// mesh sits next to its definition with the same stem: content/kites/NAME.json ↔
/// NAME.glb (the shipped kites), content/kites/NAME/kite.json ↔ NAME/kite.glb
/// (imported kites). The .glb is stored in the kite file's frame (x across the
/// span, y along the chord toward the top, z the normal toward the windward face,
/// m) with one embedded PNG; loadKiteMesh moves it to the body frame (origin at the
/// CG that aero derives from the rectangles), the frame the renderer and physics use.

#include "tako/aero/KiteDef.h"
#include "tako/assets/Image.h"
#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tako::assets {

/// A painted kite mesh: indexed triangles with one texture.
struct KiteMesh {
  std::vector<Vec3> positionsM;        ///< vertex positions (m; body frame from loadKiteMesh, file frame in the .glb)
  std::vector<Vec3> normals;           ///< unit vertex normals (same frame)
  std::vector<Vec2> uv;                ///< texture coordinates (u right, v up; v = 0 is the texture's row 0)
  std::vector<Vec4> colours;           ///< per-vertex RGBA in [0, 1], multiplied with the texture (white = none)
  std::vector<std::uint32_t> indices;  ///< three per triangle, counter-clockwise seen from the +z (windward) face
  Image texture;                       ///< RGBA8, bottom row first (upload as is); never empty

  /// Number of triangles.
  std::size_t triangleCount() const { return indices.size() / 3; }
  /// Sanity of the arrays (sizes agree, indices in range, texture present); an error names `label`.
  Status validate(const std::string& label) const;
};

/// Writes `mesh` (file frame) as a binary glTF with its texture embedded as PNG, through assimp's exporter.
Status writeKiteGlb(const KiteMesh& mesh, const std::filesystem::path& path);
/// Reads a kite .glb as stored (file frame). Several materials are baked into one texture.
Result<KiteMesh> readKiteGlb(const std::filesystem::path& path);
/// Reads a kite .glb and moves it into the body frame of `def` (origin at its CG).
Result<KiteMesh> loadKiteMesh(const std::filesystem::path& glbPath, const aero::KiteDef& def);
/// The mesh file of a kite name: next to assets::kitePath(name), same stem, .glb (whether or not it exists).
std::filesystem::path kiteMeshPath(const std::string& name);
/// Loads a kite's definition and its mesh, in the body frame.
Result<KiteMesh> loadKiteMeshNamed(const std::string& name);

}  // namespace tako::assets
