#pragma once
// Text files glassbench reads (CSV, YAML) end up in JSON, HTML and stage hashes, which hold UTF-8
// only: a byte that is not UTF-8 is refused where it is read, naming the file and line.

#include <cstddef>
#include <string>
#include <string_view>

namespace glassbench::datasets {

// The offset of the first byte of `text` that is not valid UTF-8 (an overlong or surrogate form, a
// stray continuation byte, a truncated sequence, a byte never used: 0xC0, 0xC1, 0xF5-0xFF), or
// npos.
std::size_t FirstInvalidUtf8(std::string_view text);

// Throws Error("FILE:LINE", "invalid UTF-8 (byte 0xXX): KIND files are read as UTF-8") at the first
// invalid byte of `text`, the contents of `file`.
void RequireUtf8(std::string_view text, const std::string& file, const std::string& kind);

}  // namespace glassbench::datasets
