#include "tako/render/Image.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <cassert>
#include <cstring>

namespace tako::render {

Image Image::filled(int width, int height, Rgba8 colour) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) std::memcpy(&image.rgba[i], colour.data(), 4);
  return image;
}

Rgba8 Image::at(int x, int y) const {
  assert(x >= 0 && y >= 0 && x < width && y < height);
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

void Image::set(int x, int y, Rgba8 colour) {
  assert(x >= 0 && y >= 0 && x < width && y < height);
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  std::memcpy(&rgba[i], colour.data(), 4);
}

Status writePng(const std::filesystem::path& path, const Image& image) {
  if (image.empty()) return makeError(path.string(), "", "nothing to write: the image is empty");
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  if (stbi_write_png(path.string().c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4) == 0)
    return makeError(path.string(), "", "could not write the PNG (is the folder writable?)");
  return Status::success();
}

Result<Image> readImage(const std::filesystem::path& path) {
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load(path.string().c_str(), &w, &h, &channels, 4);
  if (pixels == nullptr) {
    const char* why = stbi_failure_reason();
    return makeError(path.string(), "", std::string("cannot read the image: ") + (why ? why : "unknown reason"));
  }
  Image image;
  image.width = w;
  image.height = h;
  image.rgba.assign(pixels, pixels + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  stbi_image_free(pixels);
  return image;
}

}  // namespace tako::render
