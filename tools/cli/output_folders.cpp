#include "tools/cli/output_folders.hpp"

#include <stdexcept>
#include <system_error>

namespace saloam::cli {

void make_output_folders(std::initializer_list<std::filesystem::path> files) {
  for (const std::filesystem::path& file : files) {
    const std::filesystem::path folder = file.parent_path();
    if (file.empty() || folder.empty()) continue;
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (error) {
      throw std::runtime_error(folder.string() + ": cannot make the folder for " + file.string() + ": " +
                               error.message());
    }
  }
}

}  // namespace saloam::cli
