#pragma once
/// assets/MatchLoader: reads a kenka-dako match (content/matches/*.json,
/// docs/match-format.md) into a sim::MatchDef and resolves its scenario part (the
/// environment, each kite) into the sim::WorldDef that sim::Match::create takes.

#include "tako/core/Result.h"
#include "tako/sim/Match.h"
#include "tako/sim/World.h"

#include <filesystem>

namespace tako::assets {

struct LoadedMatch {
  sim::MatchDef match;
  sim::WorldDef world;
};

/// Reads and resolves a match file; every error names the file and the field.
Result<LoadedMatch> loadMatchFile(const std::filesystem::path& path);
/// Whether a file is a match (it has time_limit_s) rather than a plain scenario.
bool isMatchFile(const std::filesystem::path& path);

}  // namespace tako::assets
