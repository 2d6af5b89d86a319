#pragma once
/// assets/EnvironmentLoader: environment files into fluid's EnvironmentDef plus the
/// terrain's Heightfield (analytic shapes, or a heightmap PNG decoded with stb).

#include "tako/core/Heightfield.h"
#include "tako/core/Result.h"
#include "tako/fluid/EnvironmentDef.h"

#include <filesystem>
#include <string>

namespace tako::assets {

struct Environment {
  fluid::EnvironmentDef def;
  Heightfield terrain;
};

/// Reads an environment file; a heightmap image is found relative to the file's folder.
Result<Environment> loadEnvironmentFile(const std::filesystem::path& path);
/// Reads content/environments/<name>.json.
Result<Environment> loadEnvironment(const std::string& name);

}  // namespace tako::assets
