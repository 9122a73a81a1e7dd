#include "io/png.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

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

/// Writes `bytes` to `path` via a temporary file in the same folder, fsync and rename.
core::Status write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::string tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) {
    return os_error("cannot create a temporary file next to it", path, errno);
  }
  auto fail = [&](const char* what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return os_error(what, path, err);
  };
  ::fchmod(fd, 0644);  // mkstemp makes the file private; images are for sharing
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      return fail("cannot write", errno);
    }
    done += std::size_t(n);
  }
  if (::fsync(fd) != 0) {
    return fail("cannot flush to disk", errno);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return os_error("cannot close", path, err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return os_error("cannot rename the temporary file into place", path, err);
  }
  // Make the rename itself durable; failure here loses nothing already written.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return {};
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
  return write_file_atomic(path, encoded);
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
