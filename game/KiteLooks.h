#pragma once
// game/KiteLooks: how each kite is drawn. A kite with a painted mesh next to its
// definition (content/kites/NAME.glb, or NAME/kite.glb for an imported one; see
// docs/import.md) is drawn from that mesh; a kite without one gets the renderer's
// built-in painting on a plain sail grid. A mesh that exists but cannot be read is
// reported, and the built-in painting is used instead: the game goes on.

#include "tako/aero/KiteDef.h"
#include "tako/assets/KiteMesh.h"
#include "tako/core/Result.h"
#include "tako/render/MeshData.h"

#include <optional>
#include <string>

namespace tako::game {

/// The renderer's form of an assets kite mesh (already in the body frame): float
/// positions and normals, the texture flipped to row 0 at the top with v flipped to
/// match, vertex colours in 8 bits.
render::MeshData toRenderMesh(const assets::KiteMesh& mesh);

/// The painted mesh of kite `name` (content name) in the body frame of `def`, when the
/// kite has one; nullopt when it has none; an error naming the file when it has one that
/// cannot be used.
Result<std::optional<render::MeshData>> loadPaintedKite(const std::string& name, const aero::KiteDef& def);

}  // namespace tako::game
