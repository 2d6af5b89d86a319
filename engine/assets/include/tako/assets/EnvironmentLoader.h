#pragma once
/// assets/EnvironmentLoader: an environment file (content/environments/<name>.json)
/// into fluid's EnvironmentDef plus the terrain Heightfield that fluid, physics and
/// render share. Analytic terrain is built by fluid; heightmap PNGs (8- or 16-bit,
/// grey or colour, read as luminance) are decoded here with stb, the only place
/// images are read. Every error names the file and the field.

#include "tako/core/Heightfield.h"
#include "tako/core/Result.h"
#include "tako/fluid/EnvironmentDef.h"

#include <filesystem>
#include <string>

namespace tako::assets {

/// A loaded environment: its definition and its terrain (m, world frame).
struct Environment {
  fluid::EnvironmentDef def;
  Heightfield terrain;
  std::filesystem::path file;  ///< the file it came from
};

/// Loads an environment file; a heightmap's image path is relative to the file's folder.
Result<Environment> loadEnvironmentFile(const std::filesystem::path& path);
/// Loads content/environments/<name>.json (the content root from tako::paths).
Result<Environment> loadEnvironment(const std::string& name);

}  // namespace tako::assets
