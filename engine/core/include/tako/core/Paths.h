#pragma once
/// core/Paths: where content lives. The content root is $TAKO_CONTENT_DIR when set,
/// otherwise the source tree's content/ folder that the build was configured from.

#include <filesystem>
#include <string>

namespace tako::paths {

/// The content root folder.
std::filesystem::path contentDir();
/// A path relative to the content root, e.g. contentPath("kites/rectangle.json").
std::filesystem::path contentPath(const std::string& relative);

}  // namespace tako::paths
