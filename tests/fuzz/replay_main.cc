// A main for the fuzz targets in builds without libFuzzer (GCC, the Release build): runs each
// file given, and each file of each folder given, through LLVMFuzzerTestOneInput once, so that
// ctest replays the seed corpora and the regression inputs on every build. Prints the count.
//   fuzz_NAME [--expect-accepted] FILE_OR_FOLDER...
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::vector<fs::path> inputs;
  // --expect-accepted: every input must read without an Error (the seed corpora are valid files).
  const bool expect_accepted = argc > 1 && std::string(argv[1]) == "--expect-accepted";
  for (int i = expect_accepted ? 2 : 1; i < argc; ++i) {
    const fs::path arg = argv[i];
    if (fs::is_directory(arg)) {
      for (const auto& entry : fs::recursive_directory_iterator(arg)) {
        if (entry.is_regular_file()) inputs.push_back(entry.path());
      }
    } else if (fs::is_regular_file(arg)) {
      inputs.push_back(arg);
    } else {
      std::fprintf(stderr, "replay: no such file or folder: %s\n", argv[i]);
      return 2;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  const bool verbose = std::getenv("GLASSBENCH_FUZZ_VERBOSE") != nullptr;
  auto& rejections = glassbench::fuzz::SeenRejections();
  for (const fs::path& input : inputs) {
    std::ifstream in(input, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t before = rejections.count;
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    if (verbose && rejections.count != before) {
      std::printf("%s: rejected: %s\n", input.c_str(), rejections.last_message.c_str());
    }
  }
  std::printf(
      "replay: %zu inputs, no finding (%zu rejected with an error; GLASSBENCH_FUZZ_VERBOSE=1 "
      "names them)\n",
      inputs.size(), rejections.count);
  if (expect_accepted && rejections.count > 0) {
    std::fprintf(stderr, "replay: %zu seed inputs were rejected (expected none); last: %s\n",
                 rejections.count, rejections.last_message.c_str());
    return 1;
  }
  return inputs.empty() ? 1 : 0;
}
