#pragma once
/// The one write-then-rename of the project (status files, reports, summaries): a reader never
/// sees half a file, and a failure never passes silently.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace scara {

/// Writes `text` to `path` + ".tmp" with write(2) and renames it to `path`. On any error the
/// temporary file is removed (no partial file is left behind) and std::runtime_error names `what`,
/// the file and the errno text (e.g. "No space left on device", "Read-only file system").
inline void write_file_atomically(const std::string& path, const std::string& text, const std::string& what = "") {
  const std::string label = what.empty() ? "" : what + " ";
  const std::string temporary = path + ".tmp";
  const auto fail = [&](const std::string& action, const std::string& reason) {
    ::unlink(temporary.c_str());
    throw std::runtime_error(action + label + "'" + temporary + "'" + reason);
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + label + "'" + temporary + "': " + std::strerror(errno));
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string reason = std::strerror(errno);
      ::close(fd);
      fail("cannot write ", ": " + reason);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail("cannot write ", std::string(": ") + std::strerror(errno));
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    fail("cannot move ", " to '" + path + "': " + std::strerror(errno));
  }
}

}  // namespace scara
