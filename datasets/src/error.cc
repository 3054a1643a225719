#include "glassbench/datasets/error.h"

#include <cstdio>
#include <cstdlib>

namespace glassbench::internal {

void CheckFailed(const char* file, int line, const char* condition, const std::string& message) {
  // Exit code 3, "internal error" (2 is bad input), without unwinding: the state is broken. Under
  // a debugger or a sanitizer, set GLASSBENCH_ABORT_ON_CHECK=1 for a core dump and a stack.
  std::fprintf(stderr, "glassbench: internal error: %s:%d: check failed: %s%s%s\n", file, line,
               condition, message.empty() ? "" : ": ", message.c_str());
  std::fflush(stderr);
  if (const char* abort_on_check = std::getenv("GLASSBENCH_ABORT_ON_CHECK");
      abort_on_check != nullptr && abort_on_check[0] == '1')
    std::abort();
  std::_Exit(3);
}

}  // namespace glassbench::internal
