#include "test_support.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"

namespace glassbench::testing {

std::filesystem::path SharedDir() { return std::filesystem::path(GLASSBENCH_SHARED_DIR); }
std::filesystem::path RealDataDir() { return SharedDir() / "data" / "real"; }
std::filesystem::path SourceDir() { return std::filesystem::path(GLASSBENCH_SOURCE_DIR); }
std::filesystem::path BinaryDir() { return std::filesystem::path(GLASSBENCH_BINARY_DIR); }

CommandResult RunGlassbench(const std::string& args, const std::filesystem::path& stdout_file) {
  const std::string command =
      (BinaryDir() / "glassbench").string() + " " + args +
      (stdout_file.empty() ? " 2>&1" : " > " + stdout_file.string() + " 2>/dev/null");
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (!stdout_file.empty()) {
    std::ifstream in(stdout_file);
    std::stringstream text;
    text << in.rdbuf();
    result.output = text.str();
  }
  return result;
}

ScratchDir::ScratchDir(const std::string& tag) {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto candidate = std::filesystem::temp_directory_path() /
                     (tag + "-" + std::to_string(rd()) + "-" + std::to_string(attempt));
    if (std::filesystem::create_directories(candidate)) {
      path_ = candidate;
      return;
    }
  }
  GB_CHECK_MSG(false, "cannot create a scratch folder for " << tag);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void WriteText(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << content;
  GB_CHECK_MSG(out.good(), "cannot write " << path);
}

std::map<std::string, std::string> FilesUnder(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  for (const std::filesystem::directory_entry& e :
       std::filesystem::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) {
      files[std::filesystem::relative(e.path(), root).string()] =
          datasets::ReadFileToString(e.path());
    }
  }
  return files;
}

double RotationDistance(const datasets::Rigid3d& a, const datasets::Rigid3d& b) {
  return (a.rotation - b.rotation).cwiseAbs().maxCoeff();
}
double TranslationDistance(const datasets::Rigid3d& a, const datasets::Rigid3d& b) {
  return (a.translation - b.translation).norm();
}

}  // namespace glassbench::testing
