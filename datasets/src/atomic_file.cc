#include "glassbench/datasets/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "glassbench/datasets/error.h"

namespace glassbench::datasets {
namespace fs = std::filesystem;

void WriteFileAtomically(const fs::path& path, std::string_view content) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) throw Error(path.parent_path().string(), "cannot create folder (" + ec.message() + ")");

  // A unique temporary name in the same folder: rename() is atomic only within one file system.
  static std::atomic<unsigned> counter{0};
  const fs::path tmp =
      path.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw Error(path.string(),
                "cannot create temporary file " + tmp.string() + " (" + std::strerror(errno) + ")");
  }
  // On any failure the temporary file goes: a full disk leaves no half-written file behind.
  const auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw Error(path.string(), what + " (" + reason + ")");
  };
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      const int saved = errno;
      ::close(fd);
      errno = saved;
      fail("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  // fsync before rename: after a crash the file is either the old one or the complete new one.
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    fail("cannot flush temporary file");
  }
  if (::close(fd) != 0) fail("cannot flush temporary file");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename temporary file into place");
}

void WriteImageAtomically(const fs::path& path, const cv::Mat& image) {
  std::vector<uchar> buffer;
  bool ok = false;
  try {
    ok = cv::imencode(path.extension().string(), image, buffer);
  } catch (const cv::Exception& e) {
    throw Error(path.string(), std::string("cannot encode image: ") + e.what());
  }
  if (!ok) throw Error(path.string(), "cannot encode image");
  WriteFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(buffer.data()), buffer.size()));
}

void RefuseLinksInside(const fs::path& out_dir) {
  std::error_code ec;
  if (!fs::is_directory(out_dir, ec)) return;
  // recursive_directory_iterator does not descend into linked folders: every link is seen once.
  for (auto it = fs::recursive_directory_iterator(out_dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_symlink(ec)) {
      throw Error(it->path().string(),
                  "is a symbolic link inside the output folder " + out_dir.string() +
                      "; glassbench writes only inside its output folder and does not follow "
                      "links there (remove the link, or give the folder it points to as --out)");
    }
  }
}

std::string ReadFileToString(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw Error(path.string(), "cannot open file (no such file)");
  // An ifstream opens a folder and reads nothing from it, and a FIFO or a device forever.
  if (fs::is_directory(status)) throw Error(path.string(), "is a folder, not a file");
  if (!fs::is_regular_file(status))
    throw Error(path.string(),
                "is not a regular file (a FIFO, device or socket), which glassbench "
                "does not read");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxInputFileBytes)
    throw Error(path.string(), "is " + std::to_string(size) + " bytes, over the limit of " +
                                   std::to_string(kMaxInputFileBytes) + " bytes for an input file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace glassbench::datasets
