#include "tako/assets/EnvironmentLoader.h"

#include "tako/core/Json.h"
#include "tako/core/Paths.h"

#include <stb_image.h>

#include <vector>

namespace tako::assets {

Result<Environment> loadEnvironmentFile(const std::filesystem::path& path) {
  auto doc = json::parseFile(path);
  if (!doc.ok()) return doc.error();
  json::Reader reader(*doc, path.string());
  Environment env;
  if (auto o = reader.root()) env.def = fluid::parseEnvironmentDef(*o);
  TAKO_TRY(reader.finish());
  if (env.def.terrain.kind != fluid::TerrainKind::Heightmap) {
    env.terrain = fluid::buildAnalyticTerrain(env.def);
    return env;
  }
  const std::filesystem::path image = path.parent_path() / env.def.terrain.heightmap.image;
  int w = 0, h = 0, channels = 0;
  stbi_us* pixels = stbi_load_16(image.string().c_str(), &w, &h, &channels, 1);
  if (pixels == nullptr)
    return makeError(path.string(), "terrain.heightmap.image",
                     "cannot read the heightmap image " + image.string() + ": " + stbi_failure_reason());
  std::vector<double> levels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (std::size_t i = 0; i < levels.size(); ++i) levels[i] = pixels[i] / 65535.0;
  stbi_image_free(pixels);
  auto terrain = fluid::heightfieldFromLevels(env.def, static_cast<std::size_t>(w), static_cast<std::size_t>(h), levels,
                                              path.string());
  if (!terrain.ok()) return terrain.error();
  env.terrain = std::move(*terrain);
  return env;
}

Result<Environment> loadEnvironment(const std::string& name) {
  return loadEnvironmentFile(paths::contentPath("environments/" + name + ".json"));
}

}  // namespace tako::assets
