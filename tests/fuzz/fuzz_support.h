#pragma once
// The shared half of the libFuzzer targets in tests/fuzz/ (docs/reliability.md).
//
// Every glassbench reader takes a path, so a target writes the fuzzer's bytes into a private
// scratch folder and reads them back through the same function the commands call. The one accepted
// outcome of a bad input is glassbench::Error (the "file: what" message the CLI prints with exit
// 2); any other exception escapes the target (libFuzzer reports it as a crash), a GB_CHECK failure
// ends the process (exit 3, or abort with GLASSBENCH_ABORT_ON_CHECK=1), and the sanitizers report
// the rest.
//
// Inputs that are several files (a dataset, an evaluation folder) use a plain archive: sections
// that each start with a line "@@ RELATIVE/PATH", the rest of the section being the file's bytes
// (the newline before the next "@@ " line belongs to the separator).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "glassbench/datasets/error.h"

namespace glassbench::fuzz {

// This process's scratch folder (under TMPDIR or /tmp), created on first use and removed at exit.
const std::filesystem::path& ScratchDir();

// Writes `bytes` to ScratchDir()/name (replacing it) and returns the path.
std::filesystem::path WriteScratchFile(const std::string& name, std::string_view bytes);

// The sections of an archive input, in order; text before the first "@@ " line is dropped, and so
// are sections whose path is empty, absolute, holds "..", a backslash or a control character.
std::vector<std::pair<std::string, std::string>> SplitArchive(std::string_view input);

// Writes the archive's files under a fresh ScratchDir()/tree (the previous input's tree removed)
// and returns that folder. A section whose path is a folder of another is written as far as it can
// be; the conflict is left for the reader to meet.
std::filesystem::path WriteArchive(std::string_view input);

// Packs files into the archive format (for the corpus tool).
std::string PackArchive(const std::vector<std::pair<std::string, std::string>>& files);

// Inputs that ExpectCleanOutcome saw rejected with an Error, and the last message (replay_main.cc
// prints them: a seed corpus should read without one).
struct Rejections {
  std::size_t count = 0;
  std::string last_message;
};
Rejections& SeenRejections();

// Runs `read`; a glassbench::Error is a clean outcome, anything else escapes.
template <class Read>
void ExpectCleanOutcome(Read&& read) {
  try {
    std::forward<Read>(read)();
  } catch (const Error& e) {
    ++SeenRejections().count;
    SeenRejections().last_message = e.what();
  }
}

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace glassbench::fuzz
