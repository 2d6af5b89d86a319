#include "tako/assets/EnvironmentLoader.h"
#include "tako/assets/Image.h"

#include "tako/core/Json.h"
#include "tako/core/Paths.h"

#include <stb_image.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

namespace tako::assets {

namespace {

constexpr const char* kImageField = "terrain.heightmap.image";

// Why: Debian's libstb already contains stb_image's implementation, so this file
// only declares its use; 16-bit loading keeps the precision of 16-bit heightmaps
// and widens 8-bit ones exactly (×257). The file is read once and decoded from memory.
Result<Heightfield> decodeHeightmap(const fluid::EnvironmentDef& def, const std::filesystem::path& file) {
  const std::filesystem::path image = file.parent_path() / def.terrain.heightmap.image;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image, ec))
    return makeError(file.string(), kImageField, "heightmap image " + image.string() + " does not exist");
  std::ifstream in(image, std::ios::binary | std::ios::ate);
  const std::streamoff fileBytes = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  if (fileBytes < 0) return makeError(file.string(), kImageField, "cannot read heightmap image " + image.string());
  // stb takes the length as an int; a heightmap of 8192 x 8192 16-bit pixels is far smaller.
  if (fileBytes > std::numeric_limits<int>::max())
    return makeError(file.string(), kImageField, "heightmap image " + image.string() + " is larger than 2 GB");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(fileBytes));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), fileBytes))
    return makeError(file.string(), kImageField, "cannot read heightmap image " + image.string());
  // Why: stb_image grows its buffer to an IDAT chunk's declared length before reading it
  // (fuzzing: a 79-byte PNG declaring a 1.7 GB chunk allocated 1.7 GB), so the chunks are
  // checked against the file's size first.
  TAKO_TRY(checkPngChunks(bytes.data(), bytes.size(), file.string() + " (" + def.terrain.heightmap.image + ")", kImageField));
  const int length = static_cast<int>(bytes.size());
  int width = 0, height = 0, channels = 0;
  // Why: the header's size is checked against the declared one before decoding, so a
  // small file claiming a huge image (found by fuzzing: 79 KB → 800 MB) is refused
  // without allocating it.
  const auto& hm = def.terrain.heightmap;
  if (stbi_info_from_memory(bytes.data(), length, &width, &height, &channels) != 0 &&
      (width != hm.widthPx || height != hm.heightPx))
    return makeError(file.string(), "terrain.heightmap.width_px",
                     "the image " + hm.image + " is " + std::to_string(width) + " x " + std::to_string(height) +
                         " pixels, but width_px x height_px declare " + std::to_string(hm.widthPx) + " x " +
                         std::to_string(hm.heightPx));
  std::unique_ptr<stbi_us, void (*)(void*)> pixels(
      stbi_load_16_from_memory(bytes.data(), length, &width, &height, &channels, 1), stbi_image_free);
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

// Why: Bullet stores positions in float (Debian's build); its step is 1 mm at 10 km from
// the origin, already the stretch of a 10 cm rope segment at the 1 % limit, and a flyer
// at 1e300 m loaded as a world no float can hold.
constexpr double kMaxFlyerDistanceM = 1e4;
// Why: a wind step's worst case is cells³ × max_iterations conjugate-gradient cell
// updates, about 13 ns each on the reference machine (tako-bench-fluid BM_WindStepHill/64:
// 57.6 ms CPU for 7.9 iterations on 64³, half of it the solve). 128 cells with the
// parser's 100 000 iterations could take 45 minutes a step; 2^27 cell-iterations (64³ at
// 512 iterations, 128³ at 64) bounds it to ≈ 2 s. Flights converge in 5–8 iterations.
constexpr std::int64_t kMaxSolverCellIterations = std::int64_t{1} << 27;

Status checkEnvironment(const fluid::EnvironmentDef& def, const std::string& file) {
  if (std::abs(def.flyerXM) > kMaxFlyerDistanceM || std::abs(def.flyerZM) > kMaxFlyerDistanceM)
    return makeError(file, std::abs(def.flyerXM) > kMaxFlyerDistanceM ? "flyer.x_m" : "flyer.z_m",
                     "expected the flyer within 10 km of the origin (the physics holds positions in float: 1 mm "
                     "steps at 10 km)");
  const std::int64_t cells = def.solver.cells;
  const std::int64_t cellIterations = cells * cells * cells * def.solver.maxIterations;
  if (cellIterations > kMaxSolverCellIterations)
    return makeError(file, "solver.max_iterations",
                     std::to_string(cells) + "^3 cells x " + std::to_string(def.solver.maxIterations) +
                         " iterations could take seconds to minutes a wind step; expected cells^3 x max_iterations "
                         "<= 2^27 (at " + std::to_string(cells) + " cells, max_iterations <= " +
                         std::to_string(kMaxSolverCellIterations / (cells * cells * cells)) + ")");
  return Status::success();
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
  TAKO_TRY(checkEnvironment(env.def, path.string()));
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
