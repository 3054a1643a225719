#pragma once
// Atomic file writes: the content goes to a temporary file in the same folder, which is flushed and
// then renamed over the target, so a killed process never leaves a half-written file behind.

#include <cstdint>
#include <filesystem>
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace glassbench::datasets {

// Writes `content` to `path` atomically, creating parent folders. Throws Error naming the path on
// failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// Encodes `image` in the format of `path`'s extension (".png", ".jpg", ".exr" via OpenCV) and
// writes it atomically. Throws Error when OpenCV cannot encode it.
void WriteImageAtomically(const std::filesystem::path& path, const cv::Mat& image);

// Refuses an output folder that holds a symbolic link anywhere below it (the folder itself may be
// one): glassbench writes only inside --out, and a link inside it (O/test -> elsewhere) would carry
// its writes outside. Throws Error naming the first link found. An absent folder, or a path that
// is a file, passes.
void RefuseLinksInside(const std::filesystem::path& out_dir);

// The largest input file glassbench reads whole (docs/datasets.md, limits): 2 GiB, far above any
// model, annotation or results file of a BOP dataset, and a bound on the memory a wrong path costs.
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{2} << 30;

// Reads a whole regular file (a symbolic link is followed to one). Throws Error naming the path
// when it does not exist, is a folder, is not a regular file (a FIFO, a device such as /dev/zero,
// a socket: they may never end), is larger than kMaxInputFileBytes, or cannot be read.
std::string ReadFileToString(const std::filesystem::path& path);

}  // namespace glassbench::datasets
