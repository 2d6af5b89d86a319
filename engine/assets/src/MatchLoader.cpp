#include "tako/assets/MatchLoader.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/core/Json.h"

namespace tako::assets {

Result<LoadedMatch> loadMatchFile(const std::filesystem::path& path) {
  auto document = json::parseFile(path);
  if (!document.ok()) return document.error();
  auto match = sim::parseMatch(*document, path.string());
  if (!match.ok()) return match.error();
  // The match's scenario names its environment and kites as any scenario does.
  auto world = resolveScenario(match->scenario);
  if (!world.ok()) return world.error();
  return LoadedMatch{std::move(*match), std::move(*world)};
}

bool isMatchFile(const std::filesystem::path& path) {
  auto document = json::parseFile(path);
  return document.ok() && sim::isMatchDocument(*document);
}

}  // namespace tako::assets
