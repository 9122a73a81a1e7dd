#include "io/png.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/atomic_file.hpp"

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
#include "stb_image.h"
#pragma GCC diagnostic pop

namespace flowsculpt::io {

namespace {

std::string quoted(const std::string& path) { return "'" + path + "'"; }

core::Error os_error(const char* what, const std::string& path, int err) {
  return core::Error{std::string("PNG ") + quoted(path) + ": " + what + " (" + std::strerror(err) +
                     ")"};
}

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

core::Result<Image> read_png(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    return os_error("cannot open", path, errno);
  }
  std::vector<std::uint8_t> bytes;
  std::uint8_t buf[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof(buf), f.get());
    bytes.insert(bytes.end(), buf, buf + n);
    if (n < sizeof(buf)) {
      break;
    }
  }
  if (std::ferror(f.get()) != 0) {
    return os_error("cannot read", path, errno);
  }
  if (bytes.size() > std::size_t(1) << 31) {
    return core::Error{"PNG " + quoted(path) + ": file too large"};
  }
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels, 4);
  if (pixels == nullptr) {
    return core::Error{"PNG " + quoted(path) + ": cannot decode (" + stbi_failure_reason() + ")"};
  }
  Image img;
  img.w = w;
  img.h = h;
  img.rgba.assign(pixels, pixels + std::size_t(w) * std::size_t(h) * 4);
  stbi_image_free(pixels);
  return img;
}

}  // namespace flowsculpt::io
