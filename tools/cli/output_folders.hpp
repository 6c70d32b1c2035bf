#pragma once
// The folders of a tool's output files, made before anything is written, as saloam-decode and
// saloam-label make theirs: `-o runs/today/drive.pcap` works, and a folder that cannot be made
// is an error naming it (not "cannot write" from whichever file is opened first).

#include <filesystem>
#include <initializer_list>

namespace saloam::cli {

/// Makes the parent folder of each non-empty path; throws std::runtime_error naming the folder
/// and the file when one cannot be made.
void make_output_folders(std::initializer_list<std::filesystem::path> files);

}  // namespace saloam::cli
