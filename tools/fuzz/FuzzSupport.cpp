#include "FuzzTargets.h"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>

namespace tako::fuzz {

std::span<const Target> targets() {
  static const Target kTargets[] = {
      {"content", contentFile},
      {"coefficients", coefficientTable},
      {"heightmap", heightmapImage},
      {"osc", oscMessages},
      {"meshes", meshFile},
  };
  return kTargets;
}

const std::filesystem::path& scratchDir() {
  // One folder per process: libFuzzer's parallel jobs and parallel tests never share files.
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    auto p = std::filesystem::temp_directory_path(ec) / ("tako-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p, ec);
    return p;
  }();
  // Removed at a normal exit, so test runs do not leave one folder per process behind.
  // Registered after `dir` is built, so it runs before `dir` is destroyed.
  static const bool removeAtExit = std::atexit([] {
                                     std::error_code ignored;
                                     std::filesystem::remove_all(scratchDir(), ignored);
                                   }) == 0;
  (void)removeAtExit;
  return dir;
}

std::filesystem::path writeScratch(const char* name, const std::uint8_t* data, std::size_t size) {
  const auto path = scratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

void violated(const char* what, const char* file, int line) {
  std::fprintf(stderr, "tako-fuzz: invariant violated at %s:%d: %s\n", file, line, what);
  std::abort();
}

}  // namespace tako::fuzz
