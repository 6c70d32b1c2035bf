#pragma once
// Writes a file so that readers see the old content or the new one, never a part: the data go
// to a temporary file in the same folder, which is fsync'ed and renamed over the target, and
// the folder is fsync'ed so that the rename survives a power cut.

#include <filesystem>
#include <functional>
#include <stdexcept>

namespace saloam::app {

class AtomicFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Calls `write(temporary_path)`, which writes the whole file there, then publishes it as
/// `path`. Throws AtomicFileError naming the path and the failing step (the temporary file is
/// removed); whatever `write` throws propagates the same way.
void write_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

}  // namespace saloam::app
