#pragma once
/// tools/fuzz/FuzzTargets: every loader that reads outside input, as a fuzz target. Each
/// target takes raw bytes, feeds them through the same loader the engine uses (a file is
/// written to a scratch folder first where the loader reads files), and checks that what
/// the loader accepts is usable: a bad input must give an error value, never a crash, a
/// hang, a non-finite value or a broken invariant (the check aborts, so a fuzzer and
/// the replay tests see it as a crash). Built as libFuzzer programs by tools/fuzz (clang
/// only) and replayed by tests/fuzz in the normal build.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>

namespace tako::fuzz {

/// A content file (JSON) read as a kite (aero::loadKiteFile, then KiteAero and the frame),
/// as an environment (assets::loadEnvironmentFile) and as a scenario
/// (sim::loadScenarioFile, then assets::resolveScenario).
int contentFile(const std::uint8_t* data, std::size_t size);
/// A coefficient table (CSV) read as a lift/drag table and as a working-point table
/// (aero::loadLiftDragTable, loadWorkingPointTable), then evaluated over α and AR.
int coefficientTable(const std::uint8_t* data, std::size_t size);
/// A heightmap image (PNG or anything stb reads) behind an environment file
/// (assets::loadEnvironmentFile with terrain.type "heightmap").
int heightmapImage(const std::uint8_t* data, std::size_t size);
/// A mesh file through the import path: the first byte picks the format (glb, gltf, obj,
/// fbx: assimp chooses its reader by extension), the rest is the file, read by
/// assets::readMeshFile, assets::readKiteGlb and assets::buildImportedKite.
int meshFile(const std::uint8_t* data, std::size_t size);
/// OSC datagrams: decoded (haptics::decodeOsc) and sent over loopback UDP to a
/// haptics::OscDevice, whose sample and limits must stay safe. The first byte splits the
/// rest into 1–4 datagrams, so sequences (hello, state, bye) are reached too.
int oscMessages(const std::uint8_t* data, std::size_t size);

/// One target: its name (tako-fuzz-NAME, tests/fuzz/corpus/NAME) and its function.
struct Target {
  const char* name;
  int (*run)(const std::uint8_t* data, std::size_t size);
};
/// Every target.
std::span<const Target> targets();

/// A folder of this process's own for the files the targets write (created on first use).
const std::filesystem::path& scratchDir();
/// Writes bytes to a file in scratchDir() and returns its path.
std::filesystem::path writeScratch(const char* name, const std::uint8_t* data, std::size_t size);

/// Aborts with a message when a loader broke an invariant (a finding).
[[noreturn]] void violated(const char* what, const char* file, int line);

}  // namespace tako::fuzz

/// Checks an invariant of what a loader accepted; a violation aborts (a finding).
#define TAKO_FUZZ_CHECK(cond)                                       \
  do {                                                              \
    if (!(cond)) ::tako::fuzz::violated(#cond, __FILE__, __LINE__); \
  } while (false)
