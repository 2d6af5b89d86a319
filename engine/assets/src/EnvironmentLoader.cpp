#include "tako/assets/EnvironmentLoader.h"

#include "tako/core/Json.h"
#include "tako/core/Paths.h"

#include <stb_image.h>

#include <memory>
#include <system_error>
#include <vector>

namespace tako::assets {

namespace {

constexpr const char* kImageField = "terrain.heightmap.image";

// Why: Debian's libstb already contains stb_image's implementation, so this file
// only declares its use; 16-bit loading keeps the precision of 16-bit heightmaps
// and widens 8-bit ones exactly (×257).
Result<Heightfield> decodeHeightmap(const fluid::EnvironmentDef& def, const std::filesystem::path& file) {
  const std::filesystem::path image = file.parent_path() / def.terrain.heightmap.image;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image, ec))
    return makeError(file.string(), kImageField, "heightmap image " + image.string() + " does not exist");
  int width = 0, height = 0, channels = 0;
  // Why: the header's size is checked against the declared one before decoding, so a
  // small file claiming a huge image (found by fuzzing: 79 KB → 800 MB) is refused
  // without allocating it.
  const auto& hm = def.terrain.heightmap;
  if (stbi_info(image.string().c_str(), &width, &height, &channels) != 0 && (width != hm.widthPx || height != hm.heightPx))
    return makeError(file.string(), "terrain.heightmap.width_px",
                     "the image " + hm.image + " is " + std::to_string(width) + " x " + std::to_string(height) +
                         " pixels, but width_px x height_px declare " + std::to_string(hm.widthPx) + " x " +
                         std::to_string(hm.heightPx));
  std::unique_ptr<stbi_us, void (*)(void*)> pixels(stbi_load_16(image.string().c_str(), &width, &height, &channels, 1),
                                                   stbi_image_free);
  if (!pixels) {
    const char* why = stbi_failure_reason();
    return makeError(file.string(), kImageField,
                     "cannot read heightmap image " + image.string() + ": " + (why ? why : "unknown stb error"));
  }
  std::vector<double> levels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (std::size_t i = 0; i < levels.size(); ++i) levels[i] = static_cast<double>(pixels.get()[i]) / 65535.0;
  // Why: image rows run top to bottom; row r is taken as grid row iz = r (toward +Z), as written in docs/environment-format.md.
  return fluid::heightfieldFromLevels(def, static_cast<std::size_t>(width), static_cast<std::size_t>(height), levels,
                                      file.string());
}

}  // namespace

Result<Environment> loadEnvironmentFile(const std::filesystem::path& path) {
  auto doc = json::parseFile(path);
  if (!doc.ok()) return doc.error();
  json::Reader reader(*doc, path.string());
  auto root = reader.root();
  Environment env;
  env.file = path;
  if (root) env.def = fluid::parseEnvironmentDef(*root);
  TAKO_TRY(reader.finish());
  if (env.def.terrain.kind == fluid::TerrainKind::Heightmap) {
    auto terrain = decodeHeightmap(env.def, path);
    if (!terrain.ok()) return terrain.error();
    env.terrain = std::move(*terrain);
  } else {
    env.terrain = fluid::buildAnalyticTerrain(env.def);
  }
  return env;
}

Result<Environment> loadEnvironment(const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos || name.find("..") != std::string::npos)
    return makeError("<environment>", "name", "expected a plain environment name such as \"hill\", got \"" + name + "\"");
  const auto path = paths::contentPath("environments/" + name + ".json");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return makeError(path.string(), "", "no environment named \"" + name + "\" (looked for " + path.string() + ")");
  return loadEnvironmentFile(path);
}

}  // namespace tako::assets
