#include "daemon/app/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <fmt/format.h>

namespace saloam::app {
namespace {

void fsync_path(const std::filesystem::path& path, int flags, const char* what) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw AtomicFileError(fmt::format("{}: cannot open {} for fsync: {}", path.string(), what, std::strerror(errno)));
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (rc != 0) throw AtomicFileError(fmt::format("{}: fsync of {} failed: {}", path.string(), what, std::strerror(error)));
}

}  // namespace

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path&)>& write) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(folder))
    throw AtomicFileError(fmt::format("{}: the folder {} does not exist", path.string(), folder.string()));
  const std::filesystem::path temporary = folder / fmt::format(".{}.tmp-{}", path.filename().string(), ::getpid());
  try {
    write(temporary);
    fsync_path(temporary, O_RDONLY, "the temporary file");
    if (std::rename(temporary.c_str(), path.c_str()) != 0)
      throw AtomicFileError(fmt::format("{}: rename from {} failed: {}", path.string(), temporary.string(),
                                        std::strerror(errno)));
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  fsync_path(folder, O_RDONLY | O_DIRECTORY, "its folder");
}

}  // namespace saloam::app
