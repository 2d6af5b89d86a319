#pragma once
/// assets/MeshImport: reading any mesh file assimp reads (glTF 2.0 .gltf/.glb, OBJ +
/// MTL, FBX, …) into one merged triangle soup with its materials: node transforms
/// applied, texture transforms applied to the texture coordinates, base-colour
/// textures decoded (embedded or external), per-vertex colours kept. Units and axes
/// are the file's own; normalising them to a kite is assets/KiteImport's job. This
/// file and KiteMesh.cpp are the only users of assimp.

#include "tako/assets/Image.h"
#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tako::assets {

/// One material as the kite needs it: a base colour and, maybe, its texture.
struct SourceMaterial {
  std::string name;                ///< the file's material name (for messages)
  Vec4 baseColour = Vec4::Ones();  ///< RGBA in [0, 1] (glTF baseColorFactor, OBJ Kd)
  std::optional<Image> texture;    ///< base-colour texture; absent when none or unreadable
};

/// Every mesh of a file merged into one (file units and axes, after node transforms).
struct SourceMesh {
  std::vector<Vec3> positions;              ///< (file units, file axes)
  std::vector<Vec3> normals;                ///< unit, file axes (generated when the file has none)
  std::vector<Vec2> uv;                     ///< texture coordinates, v up, texture transforms applied
  std::vector<Vec4> colours;                ///< per-vertex RGBA in [0, 1]; white when the file has none
  std::vector<std::uint32_t> indices;       ///< three per triangle
  std::vector<std::uint32_t> triangleMaterial;  ///< per triangle: index into materials
  std::vector<SourceMaterial> materials;    ///< every material of the file (assimp adds a default one)
  bool hasVertexColours = false;            ///< some mesh carried colours
  std::size_t meshCount = 0;                ///< meshes merged
  /// FBX's UnitScaleFactor (cm per file unit) when the file declares one. Only a hint:
  /// assimp 5.2 writes 1 (cm) whatever its vertices' unit, so sizes decide (KiteImport).
  std::optional<double> declaredCmPerUnit;
  std::vector<std::string> warnings;        ///< missing or corrupt textures, dropped points and lines, …

  /// Number of triangles.
  std::size_t triangleCount() const { return indices.size() / 3; }
};

/// Reads a mesh file. Errors (named by file): unreadable or unsupported, no triangles.
/// A missing or corrupt texture is a warning and the material keeps its base colour.
Result<SourceMesh> readMeshFile(const std::filesystem::path& path);

}  // namespace tako::assets
