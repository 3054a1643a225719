#include "external_method.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "hashing.h"

extern char** environ;

namespace glassbench::scenarios {
namespace {

namespace fs = std::filesystem;
using internal::Hasher;

std::string Quoted(const std::vector<std::string>& argv) {
  std::string text;
  for (const std::string& a : argv) {
    text += (text.empty() ? "" : " ");
    text += a.find_first_of(" \t\"'") == std::string::npos ? a : "'" + a + "'";
  }
  return text;
}

// The last `lines` lines of a log file, indented, for error messages.
std::string LogTail(const fs::path& log, int lines) {
  std::string text;
  try {
    text = datasets::ReadFileToString(log);
  } catch (const Error&) {
    return "";
  }
  std::size_t begin = text.size();
  for (int n = 0; n <= lines && begin > 0; ++n) {
    begin = text.rfind('\n', begin - 1);
    if (begin == std::string::npos) {
      begin = 0;
      break;
    }
  }
  std::string tail = text.substr(begin == 0 ? 0 : begin + 1);
  if (tail.empty()) return "";
  std::string out = "\n  its output ends:";
  std::istringstream in(tail);
  for (std::string line; std::getline(in, line);) out += "\n    " + line;
  return out;
}

// The process group of the external program running now (0: none), for the signal handler below.
volatile sig_atomic_t g_child_group = 0;

// glassbench interrupted (Ctrl-C, a CI job cancelled, the terminal closed) while an external
// program runs in its own process group, which those signals do not reach: kill the group, then
// die of the signal as without the handler.
void KillChildAndDie(int signal_number) {
  if (g_child_group > 0) ::kill(-static_cast<pid_t>(g_child_group), SIGKILL);
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

// Installs KillChildAndDie for SIGINT, SIGTERM and SIGHUP while it lives.
class KillChildOnSignals {
 public:
  explicit KillChildOnSignals(pid_t group) {
    g_child_group = group;
    struct sigaction action = {};
    action.sa_handler = KillChildAndDie;
    sigemptyset(&action.sa_mask);
    for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &action, &previous_[i]);
  }
  ~KillChildOnSignals() {
    for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &previous_[i], nullptr);
    g_child_group = 0;
  }
  KillChildOnSignals(const KillChildOnSignals&) = delete;
  KillChildOnSignals& operator=(const KillChildOnSignals&) = delete;

 private:
  static constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction previous_[3];
};

// argv[0] as the shell would find it, or empty.
fs::path FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return fs::path(name);
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

}  // namespace

const std::vector<std::string>& ExternalPlaceholders() {
  static const std::vector<std::string> names = {"dataset", "split", "out", "threads", "suite_dir"};
  return names;
}

void CheckExternalCommand(const std::vector<std::string>& command, const std::string& where) {
  if (command.empty()) throw Error(where, "expected a non-empty list [program, arguments...]");
  for (const std::string& written : command) {
    std::string arg = written;  // without the escaped braces "{{" and "}}"
    for (const char* escaped : {"{{", "}}"}) {
      for (std::size_t at = arg.find(escaped); at != std::string::npos; at = arg.find(escaped, at))
        arg.erase(at, 2);
    }
    for (std::size_t open = arg.find('{'); open != std::string::npos;
         open = arg.find('{', open + 1)) {
      const std::size_t close = arg.find('}', open);
      const std::string name =
          arg.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
      bool known = false;
      std::string list;
      for (const std::string& p : ExternalPlaceholders()) {
        known = known || p == name;
        list += (list.empty() ? "{" : ", {") + p + "}";
      }
      if (close == std::string::npos || !known) {
        throw Error(where, "unknown placeholder in \"" + arg + "\" (known: " + list + ")");
      }
    }
  }
}

std::vector<std::string> SubstitutePlaceholders(const std::vector<std::string>& command,
                                                const std::map<std::string, std::string>& values) {
  std::vector<std::string> argv;
  for (const std::string& arg : command) {
    // One left-to-right pass: an inserted value is never scanned again.
    std::string out;
    for (std::size_t i = 0; i < arg.size(); ++i) {
      if ((arg[i] == '{' || arg[i] == '}') && i + 1 < arg.size() && arg[i + 1] == arg[i]) {
        out += arg[i++];  // "{{" and "}}" are literal braces
        continue;
      }
      const std::size_t close = arg[i] == '{' ? arg.find('}', i) : std::string::npos;
      const auto it =
          close == std::string::npos ? values.end() : values.find(arg.substr(i + 1, close - i - 1));
      if (it == values.end()) {
        out += arg[i];
        continue;
      }
      out += it->second;
      i = close;
    }
    argv.push_back(std::move(out));
  }
  return argv;
}

void RunExternalCommand(const std::vector<std::string>& argv, const fs::path& work_dir_given,
                        const fs::path& log_given, double timeout_s, const std::string& where) {
  GB_CHECK(!argv.empty());
  // Absolute: the spawn changes into the working folder before it opens the log.
  const fs::path work_dir = fs::absolute(work_dir_given);
  const fs::path log = fs::absolute(log_given);
  const std::string what = "external method `" + Quoted(argv) + "`";
  fs::create_directories(work_dir);
  fs::create_directories(log.parent_path());
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attributes);
  posix_spawn_file_actions_addchdir_np(&actions, work_dir.c_str());
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  // Its own process group, so that a timeout kills whatever it started too.
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) {
    throw Error(where, what + " cannot start: " + std::string(std::strerror(spawned)));
  }
  const KillChildOnSignals guard(pid);
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0) {
      ::kill(-pid, SIGKILL);
      throw Error(where, what + ": waitpid failed: " + std::string(std::strerror(errno)));
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
        timeout_s) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      std::ostringstream t;
      t << timeout_s;
      throw Error(where, what + " ran longer than its timeout_s (" + t.str() +
                             " s) and was killed" + LogTail(log, 5));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Whatever it left running in its group goes too.
  ::kill(-pid, SIGKILL);
  if (WIFSIGNALED(status)) {
    throw Error(where,
                what + " died of signal " + std::to_string(WTERMSIG(status)) + LogTail(log, 5));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    const int code = WEXITSTATUS(status);
    throw Error(where, what + " exited with status " + std::to_string(code) +
                           (code == 127 ? " (program not found?)" : "") + LogTail(log, 5));
  }
}

std::string ExternalCommandIdentity(const std::vector<std::string>& command_as_written,
                                    const std::vector<std::string>& argv) {
  Hasher h;
  for (const std::string& a : command_as_written) h.Add(a);
  for (std::size_t i = 0; i < argv.size(); ++i) {
    // The dataset and the results are the stage's input and output, hashed by the runner.
    const std::string& written = command_as_written.at(i);
    if (written.find("{dataset}") != std::string::npos ||
        written.find("{out}") != std::string::npos)
      continue;
    const fs::path file = i == 0 ? FindProgram(argv[0]) : fs::path(argv[i]);
    std::error_code ec;
    if (!file.empty() && fs::is_regular_file(file, ec)) {
      h.Add(argv[i]).Add(datasets::ReadFileToString(file));
    }
  }
  return h.Hex();
}

}  // namespace glassbench::scenarios
