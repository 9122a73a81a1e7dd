#include "io/png.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/atomic_file.hpp"
#include "core/json_reader.hpp"

// stb is compiled here, once, with internal linkage and without its own file I/O (errors are
// reported with the file name below). Its warnings are not ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wpedantic"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#include "stb_image_write.h"
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_NO_STDIO
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include "stb_image.h"
#pragma GCC diagnostic pop

namespace flowsculpt::io {

namespace {

std::string quoted(const std::string& path) { return "'" + path + "'"; }

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* p = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), p, p + size);
}

}  // namespace

core::Status write_png(const std::string& path, int w, int h, std::span<const std::uint8_t> rgba) {
  if (w < 1 || h < 1 || w > 65535 || h > 65535) {
    return core::Error{"PNG " + quoted(path) + ": image size " + std::to_string(w) + "x" +
                       std::to_string(h) + " out of range (1..65535 per side)"};
  }
  const std::size_t expected = std::size_t(w) * std::size_t(h) * 4;
  if (rgba.size() != expected) {
    return core::Error{"PNG " + quoted(path) + ": got " + std::to_string(rgba.size()) +
                       " bytes for a " + std::to_string(w) + "x" + std::to_string(h) +
                       " RGBA image, expected " + std::to_string(expected)};
  }
  std::vector<std::uint8_t> encoded;
  encoded.reserve(expected / 2 + 1024);
  if (stbi_write_png_to_func(append_bytes, &encoded, w, h, 4, rgba.data(), w * 4) == 0) {
    return core::Error{"PNG " + quoted(path) + ": encoding failed (out of memory?)"};
  }
  const core::Status st = core::write_file_atomic(
      path, std::span<const char>(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
  if (!st.ok()) {
    // "PATH: cannot write file: ..." -> "PNG 'PATH': cannot write file: ...", like our other errors.
    const std::string msg = st.error().message;
    const std::string prefix = path + ": ";
    if (msg.compare(0, prefix.size(), prefix) == 0) {
      return core::Error{"PNG " + quoted(path) + ": " + msg.substr(prefix.size())};
    }
    return core::Error{"PNG " + quoted(path) + ": " + msg};
  }
  return {};
}

namespace {

/// The largest image file read [bytes].
constexpr std::size_t kMaxImageFileBytes = std::size_t{256} << 20;

/// Decodes the file at `path` (PNG, or also JPEG when `jpeg`) to RGBA8; errors start with
/// `name` (the file as messages show it).
core::Result<Image> decode_file(const std::string& path, const std::string& name, bool jpeg) {
  core::Result<std::string> bytes = core::json::read_file(path, kMaxImageFileBytes);
  if (!bytes.ok()) {
    // "PATH: cannot open file: reason" -> "NAME: cannot open (reason)".
    std::string why = bytes.error().message;
    const std::string printed = core::json::printable(path);
    if (why.compare(0, printed.size() + 2, printed + ": ") == 0) why.erase(0, printed.size() + 2);
    if (const auto colon = why.find(": "); colon != std::string::npos)
      why = why.substr(0, colon) + " (" + why.substr(colon + 2) + ")";
    return core::Error{name + ": " + why};
  }
  const std::string& data = bytes.value();
  const auto* p = reinterpret_cast<const stbi_uc*>(data.data());
  int w = 0, h = 0, channels = 0;
  if (stbi_info_from_memory(p, int(data.size()), &w, &h, &channels) != 0 &&
      (w > kMaxImageSide || h > kMaxImageSide)) {
    return core::Error{name + ": " + std::to_string(w) + "x" + std::to_string(h) +
                       " px is larger than " + std::to_string(kMaxImageSide) + " per side"};
  }
  const bool is_png = data.size() >= 8 && std::memcmp(data.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
  if (!jpeg && !is_png) {
    return core::Error{name + ": cannot decode (not a PNG file)"};
  }
  stbi_uc* pixels = stbi_load_from_memory(p, int(data.size()), &w, &h, &channels, 4);
  if (pixels == nullptr) {
    return core::Error{name + ": cannot decode (" + stbi_failure_reason() + ")"};
  }
  Image img;
  img.w = w;
  img.h = h;
  img.rgba.assign(pixels, pixels + std::size_t(w) * std::size_t(h) * 4);
  stbi_image_free(pixels);
  return img;
}

}  // namespace

core::Result<Image> read_png(const std::string& path) {
  return decode_file(path, "PNG " + quoted(path), false);
}

core::Result<Image> read_image(const std::string& path) {
  return decode_file(path, quoted(path), true);
}

void unpremultiply(std::span<std::uint8_t> rgba) {
  for (std::size_t i = 0; i + 3 < rgba.size(); i += 4) {
    const unsigned a = rgba[i + 3];
    if (a == 255) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      const unsigned c = rgba[i + k];
      rgba[i + k] = a == 0 ? 0 : std::uint8_t(std::min(255u, (c * 255u + a / 2) / a));
    }
  }
}

}  // namespace flowsculpt::io
