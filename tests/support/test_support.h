#pragma once
// Helpers shared by the test folders: where the shared data lies, scratch folders, domain matchers.

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/rigid.h"

namespace glassbench::testing {

// ../shared beside the repository (configure-time path); tests read real samples from there.
std::filesystem::path SharedDir();
std::filesystem::path RealDataDir();  // SharedDir() / "data/real"
std::filesystem::path SourceDir();    // the repository root
std::filesystem::path BinaryDir();    // the build folder (the glassbench executable lies here)

// A fresh, empty folder under the system temp dir, removed with its content on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag = "gbtest");
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Writes `content` to `path` (creating folders), for malformed-input fixtures.
void WriteText(const std::filesystem::path& path, const std::string& content);

// Runs the glassbench executable of this build with `args` (a shell command line's arguments).
// `output` is stdout and stderr together; with `stdout_file`, stdout goes to that file and
// `output` is its content (stderr is dropped).
struct CommandResult {
  int exit_code = -1;  // -1 when the process did not exit normally (e.g. killed)
  std::string output;
};
CommandResult RunGlassbench(const std::string& args, const std::filesystem::path& stdout_file = {});

// Max abs difference of rotation entries and translation norm, for EXPECT_LE checks.
double RotationDistance(const datasets::Rigid3d& a, const datasets::Rigid3d& b);
double TranslationDistance(const datasets::Rigid3d& a, const datasets::Rigid3d& b);

// Every file under `root`: relative path -> content (to compare folders byte for byte).
std::map<std::string, std::string> FilesUnder(const std::filesystem::path& root);

}  // namespace glassbench::testing

// EXPECT_THROW_WITH(statement, substring): statement throws glassbench::Error whose message
// contains every given substring (the file name, the field, ...).
#define GB_EXPECT_ERROR(statement, ...)                                                     \
  do {                                                                                      \
    try {                                                                                   \
      statement;                                                                            \
      ADD_FAILURE() << "expected glassbench::Error from " #statement;                       \
    } catch (const ::glassbench::Error& gb_error_) {                                        \
      for (const std::string& gb_part_ : std::initializer_list<std::string>{__VA_ARGS__}) { \
        EXPECT_NE(std::string(gb_error_.what()).find(gb_part_), std::string::npos)          \
            << "message \"" << gb_error_.what() << "\" lacks \"" << gb_part_ << "\"";       \
      }                                                                                     \
    }                                                                                       \
  } while (false)
