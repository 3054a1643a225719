#include "glassbench/datasets/library_message.h"

namespace glassbench {

std::string WithoutLibraryTag(const std::string& library_message) {
  if (library_message.size() > 2 && library_message.front() == '[') {
    const std::size_t close = library_message.find("] ");
    if (close != std::string::npos) return library_message.substr(close + 2);
  }
  return library_message;
}

}  // namespace glassbench
