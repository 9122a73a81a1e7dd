#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace flowsculpt::core {

namespace {

Error write_error(const std::string& path, const char* what, int err) {
  return Error{path + ": cannot write file: " + what + " (" + std::strerror(err) + ")"};
}

}  // namespace

Status write_file_atomic(const std::string& path, std::span<const char> bytes) {
  std::string tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);
  if (fd < 0) {
    return write_error(path, "cannot create a temporary file next to it", errno);
  }
  const auto give_up = [&](const char* what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return write_error(path, what, err);
  };
  // mkstemp makes the file private (0600); our outputs are for sharing.
  if (::fchmod(fd, 0644) != 0) {
    return give_up("cannot set the permissions of the temporary file", errno);
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      return give_up("write failed", errno);
    }
    done += std::size_t(n);
  }
  if (::fsync(fd) != 0) {
    return give_up("cannot flush to disk", errno);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return write_error(path, "cannot close the temporary file", err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return write_error(path, "cannot rename the temporary file into place", err);
  }
  // Make the rename itself durable (best effort: some file systems refuse a directory fsync);
  // failure here loses nothing already written.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
  return {};
}

}  // namespace flowsculpt::core
