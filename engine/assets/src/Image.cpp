#include "tako/assets/Image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>

namespace tako::assets {
namespace {

// Why: stb stores rows top first and PNG does too; Image keeps OpenGL's bottom-first
// order, so every crossing between the two flips the rows.
void flipRows(std::vector<std::uint8_t>& rgba, int width, int height) {
  const auto row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = rgba.data() + static_cast<std::size_t>(y) * row;
    std::uint8_t* b = rgba.data() + static_cast<std::size_t>(height - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
}

// stbi_write_png_to_mem is not declared by Debian's stb (STACK.md): collect through the callback.
void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

Vec4 Image::pixel(int x, int y) const {
  x = std::clamp(x, 0, width - 1);
  y = std::clamp(y, 0, height - 1);
  const std::uint8_t* p = rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  return Vec4(p[0], p[1], p[2], p[3]) / 255.0;
}

Vec4 Image::sample(double u, double v) const {
  if (empty()) return Vec4::Ones();
  // Why: texel centres sit at (i + ½)/width; repeat wrapping is glTF's default sampler.
  const double fx = (u - std::floor(u)) * width - 0.5;
  const double fy = (v - std::floor(v)) * height - 0.5;
  const double x0 = std::floor(fx), y0 = std::floor(fy);
  const double tx = fx - x0, ty = fy - y0;
  auto wrap = [](double i, int n) { return static_cast<int>(((static_cast<long long>(i) % n) + n) % n); };
  const int xa = wrap(x0, width), xb = wrap(x0 + 1, width), ya = wrap(y0, height), yb = wrap(y0 + 1, height);
  return (1 - ty) * ((1 - tx) * pixel(xa, ya) + tx * pixel(xb, ya)) + ty * ((1 - tx) * pixel(xa, yb) + tx * pixel(xb, yb));
}

Image Image::solid(int w, int h, const Vec4& c) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  for (std::size_t i = 0; i < img.rgba.size(); ++i)
    img.rgba[i] = static_cast<std::uint8_t>(std::lround(std::clamp(c[static_cast<Eigen::Index>(i % 4)], 0.0, 1.0) * 255.0));
  return img;
}

// Why: stb_image grows its buffer to an IDAT chunk's declared length before it reads the
// chunk, so a PNG of a few bytes declaring a chunk of 0.5–1.7 GB (found by fuzzing, as a
// heightmap and as a texture inside a mesh) allocated that much before failing.
Status checkPngChunks(const std::uint8_t* bytes, std::size_t size, const std::string& label, const std::string& field) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes == nullptr || size < 8 || !std::equal(std::begin(kSignature), std::end(kSignature), bytes)) return Status::success();
  std::size_t at = 8;
  // Each chunk: a 4-byte big-endian length, a 4-byte type, the data, a 4-byte CRC.
  while (size - at >= 8) {
    const std::uint64_t length = (std::uint64_t{bytes[at]} << 24) | (std::uint64_t{bytes[at + 1]} << 16) |
                                 (std::uint64_t{bytes[at + 2]} << 8) | std::uint64_t{bytes[at + 3]};
    const bool end = std::memcmp(bytes + at + 4, "IEND", 4) == 0;
    const std::uint64_t remaining = size - at - 8;
    if (length + 4 > remaining)
      return makeError(label, field,
                       "the PNG is truncated or corrupt: a chunk declares " + std::to_string(length) +
                           " bytes where the file holds " + std::to_string(remaining < 4 ? 0 : remaining - 4));
    at += 12 + static_cast<std::size_t>(length);
    if (end) break;
  }
  return Status::success();
}

// Why: 8192 pixels a side (256 MB as RGBA) is far past any kite texture (the importer
// writes at most 2048) and bounds what one image may cost.
constexpr int kMaxDecodedSidePx = 8192;

Result<Image> decodeImage(const std::uint8_t* bytes, std::size_t size, const std::string& label) {
  if (bytes == nullptr || size == 0) return makeError(label, "", "the image is empty");
  if (size > static_cast<std::size_t>(1) << 30) return makeError(label, "", "the image is larger than 1 GiB");
  TAKO_TRY(checkPngChunks(bytes, size, label, ""));
  int w = 0, h = 0, channels = 0;
  // Why: the header is read before the pixels, so a few bytes claiming a huge picture
  // (a texture inside a mesh file: the heightmap loader met a 79 KB PNG of 9000 × 9000)
  // are refused before stb allocates width × height × 4 bytes.
  if (stbi_info_from_memory(bytes, static_cast<int>(size), &w, &h, &channels) != 0 &&
      (w > kMaxDecodedSidePx || h > kMaxDecodedSidePx))
    return makeError(label, "", "the image is " + std::to_string(w) + " x " + std::to_string(h) +
                                    " pixels; at most " + std::to_string(kMaxDecodedSidePx) + " a side are read");
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
      stbi_load_from_memory(bytes, static_cast<int>(size), &w, &h, &channels, 4), stbi_image_free);
  if (!pixels) {
    const char* why = stbi_failure_reason();
    return makeError(label, "", std::string("cannot decode the image: ") + (why ? why : "unknown stb error"));
  }
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  flipRows(img.rgba, w, h);
  return img;
}

Result<Image> readImageFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(path.string(), "", "cannot open the image file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decodeImage(bytes.data(), bytes.size(), path.string());
}

Result<std::vector<std::uint8_t>> encodePng(const Image& image) {
  if (image.empty() || image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4)
    return makeError("<png>", "", "cannot encode an empty or inconsistent picture");
  std::vector<std::uint8_t> top = image.rgba;
  flipRows(top, image.width, image.height);
  std::vector<std::uint8_t> out;
  if (stbi_write_png_to_func(appendBytes, &out, image.width, image.height, 4, top.data(), image.width * 4) == 0)
    return makeError("<png>", "", "stb could not encode the PNG");
  return out;
}

}  // namespace tako::assets
