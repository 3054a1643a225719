#include "fuzz_support.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <system_error>

namespace fs = std::filesystem;

namespace glassbench::fuzz {
namespace {

struct Scratch {
  fs::path dir;
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    const fs::path base = tmp != nullptr && *tmp != '\0' ? fs::path(tmp) : fs::path("/tmp");
    dir = base / ("glassbench-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

bool SafeRelativePath(std::string_view path) {
  if (path.empty() || path.front() == '/') return false;
  for (const char c : path) {
    if (static_cast<unsigned char>(c) < 0x20 || c == '\\') return false;
  }
  for (const auto& part : fs::path(path)) {
    if (part == "..") return false;
  }
  return true;
}

void WriteBytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

Rejections& SeenRejections() {
  static Rejections rejections;
  return rejections;
}

const fs::path& ScratchDir() {
  static const Scratch scratch;
  return scratch.dir;
}

fs::path WriteScratchFile(const std::string& name, std::string_view bytes) {
  const fs::path path = ScratchDir() / name;
  WriteBytes(path, bytes);
  return path;
}

std::vector<std::pair<std::string, std::string>> SplitArchive(std::string_view input) {
  std::vector<std::pair<std::string, std::string>> files;
  std::size_t pos = input.rfind("@@ ", 0) == 0 ? 0 : input.find("\n@@ ");
  if (pos != 0 && pos != std::string_view::npos) ++pos;
  while (pos != std::string_view::npos && pos < input.size()) {
    const std::size_t line_end = input.find('\n', pos);
    const std::string_view name = input.substr(
        pos + 3, (line_end == std::string_view::npos ? input.size() : line_end) - pos - 3);
    const std::size_t body = line_end == std::string_view::npos ? input.size() : line_end + 1;
    const std::size_t next = input.find("\n@@ ", body == 0 ? 0 : body - 1);
    const std::size_t body_end = next == std::string_view::npos ? input.size() : next;
    if (SafeRelativePath(name)) {
      files.emplace_back(std::string(name),
                         std::string(input.substr(body, body_end > body ? body_end - body : 0)));
    }
    pos = next == std::string_view::npos ? next : next + 1;
  }
  return files;
}

fs::path WriteArchive(std::string_view input) {
  const fs::path root = ScratchDir() / "tree";
  std::error_code ignored;
  fs::remove_all(root, ignored);
  fs::create_directories(root);
  for (const auto& [name, bytes] : SplitArchive(input)) {
    const fs::path path = root / name;
    fs::create_directories(path.parent_path(), ignored);
    if (ignored) continue;
    WriteBytes(path, bytes);
  }
  return root;
}

std::string PackArchive(const std::vector<std::pair<std::string, std::string>>& files) {
  std::string out;
  for (const auto& [name, bytes] : files) {
    if (!out.empty()) out += '\n';
    out += "@@ " + name + "\n" + bytes;
  }
  return out;
}

}  // namespace glassbench::fuzz
