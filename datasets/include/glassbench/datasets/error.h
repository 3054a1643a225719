#pragma once
// Errors and invariant checks shared by every glassbench module.
//
// Two kinds of failure, kept apart (STYLE.md):
//  - Bad input (a file, a YAML key, an unknown variant name, an invalid option) throws
//  glassbench::Error,
//    whose message reads "where: what (got X)", where `where` names the file and the field or line.
//  - A broken invariant is a bug: GB_CHECK aborts with file:line. (glog, pulled in by Ceres,
//  defines CHECK;
//    our macros carry a prefix so that the two never collide.)

#include <sstream>
#include <stdexcept>
#include <string>

namespace glassbench {

class Error : public std::runtime_error {
 public:
  // `where`: the file (and field, line or key) the problem is in; `what`: what was expected and
  // what was found.
  Error(std::string where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what),
        where_(std::move(where)),
        message_(what) {}

  const std::string& where() const { return where_; }
  // `what` as given, without `where` (to rethrow it with more context).
  const std::string& message() const { return message_; }

 private:
  std::string where_;
  std::string message_;
};

namespace internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition,
                              const std::string& message);
}  // namespace internal

}  // namespace glassbench

#define GB_CHECK(condition)                                                                    \
  do {                                                                                         \
    if (!(condition)) ::glassbench::internal::CheckFailed(__FILE__, __LINE__, #condition, ""); \
  } while (false)

// GB_CHECK_MSG(x > 0, "x = " << x): the message is streamed only when the check fails.
#define GB_CHECK_MSG(condition, stream_expr)                                                       \
  do {                                                                                             \
    if (!(condition)) {                                                                            \
      std::ostringstream gb_check_stream_;                                                         \
      gb_check_stream_ << stream_expr;                                                             \
      ::glassbench::internal::CheckFailed(__FILE__, __LINE__, #condition, gb_check_stream_.str()); \
    }                                                                                              \
  } while (false)
