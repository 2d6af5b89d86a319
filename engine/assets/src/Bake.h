#pragma once
// Private: bakes every material of a merged mesh (texture × base colour, texture
// transforms already applied by assimp) into one picture over the kite's outline,
// seen from the windward (+z) face. One picture with planar texture coordinates is
// what the renderer takes and what survives any number of materials or tiled textures.

#include "tako/assets/Image.h"
#include "tako/assets/MeshImport.h"

#include <vector>

namespace tako::assets::detail {

/// The picture covering [minM, maxM] of the sail plane (x, y of `framePositions`, m),
/// `longSidePx` pixels along the longer side. Pixels outside the outline get alpha 0
/// and the colour of the nearest painted pixel (so filtering at the edge stays clean).
Image bakeTexture(const SourceMesh& src, const std::vector<Vec3>& framePositions, const Vec2& minM, const Vec2& maxM,
                  int longSidePx);

/// The planar texture coordinate of a sail point (m) for a picture over [minM, maxM].
inline Vec2 planarUv(const Vec3& p, const Vec2& minM, const Vec2& maxM) {
  return Vec2((p.x() - minM.x()) / (maxM.x() - minM.x()), (p.y() - minM.y()) / (maxM.y() - minM.y()));
}

}  // namespace tako::assets::detail
