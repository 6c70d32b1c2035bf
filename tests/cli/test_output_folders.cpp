// The tools' output folders: made when missing, and a folder that cannot be made is an error
// naming it and the file.

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "tools/cli/output_folders.hpp"

namespace saloam::cli {
namespace {

class OutputFolders : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("saloam_test_output_folders_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(OutputFolders, MakesEveryMissingFolderAndSkipsEmptyPaths) {
  const auto a = dir_ / "one" / "two" / "drive.pcap";
  const auto b = dir_ / "other" / "drive.labels";
  make_output_folders({a, b, std::filesystem::path(), std::filesystem::path("here.txt")});
  EXPECT_TRUE(std::filesystem::is_directory(a.parent_path()));
  EXPECT_TRUE(std::filesystem::is_directory(b.parent_path()));
  EXPECT_FALSE(std::filesystem::exists(a));  // folders only: the files are the tool's to write
  make_output_folders({a});                  // already there: nothing to do
}

TEST_F(OutputFolders, AFolderThatCannotBeMadeNamesItAndTheFile) {
  const auto file = dir_ / "a-file";
  std::ofstream(file) << "x";
  const auto inside = file / "drive.pcap";
  try {
    make_output_folders({inside});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string() + ": cannot make the folder for " + inside.string() + ": "), std::string::npos)
        << message;
  }
}

}  // namespace
}  // namespace saloam::cli
