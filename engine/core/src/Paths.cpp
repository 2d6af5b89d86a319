#include "tako/core/Paths.h"

#include <cstdlib>

#ifndef TAKO_DEFAULT_CONTENT_DIR
#define TAKO_DEFAULT_CONTENT_DIR "content"
#endif

namespace tako::paths {

std::filesystem::path contentDir() {
  if (const char* env = std::getenv("TAKO_CONTENT_DIR"); env != nullptr && *env != '\0') return env;
  return TAKO_DEFAULT_CONTENT_DIR;
}

std::filesystem::path contentPath(const std::string& relative) { return contentDir() / relative; }

}  // namespace tako::paths
