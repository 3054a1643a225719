#pragma once
// Library exception texts in glassbench's messages.

#include <string>

namespace glassbench {

// A library's exception text without its tag: nlohmann's "[json.exception.parse_error.101] parse
// error at line 1, column 5: ..." becomes "parse error at line 1, column 5: ...", so that a message
// reads as glassbench's own ("FILE: invalid JSON (parse error ...)").
std::string WithoutLibraryTag(const std::string& library_message);

}  // namespace glassbench
