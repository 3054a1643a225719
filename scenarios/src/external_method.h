#pragma once
// External methods (issue 14): a suite variant may be a program of the user's,
// `command: [prog, ARGS...]`, run once per dataset (or shard) that must write a BOP results CSV,
// scored like any built-in method. Internal to scenarios/.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace glassbench::scenarios {

// The placeholders a command may hold, each written as {NAME} inside an argument:
//   {dataset}    the BOP dataset root (absolute)
//   {split}      the split folder name ("test")
//   {out}        the results CSV the program must write (absolute; the side files beside it, its
//                name with ".csv" replaced by ".stages.csv" / ".labels.csv", are read when present)
//   {threads}    threads the program may use (1 or more)
//   {suite_dir}  the folder of the suite file (absolute), for scripts kept beside it
// "{{" and "}}" are literal braces. The program runs in its own working folder (OUT/external/
// LABEL/cwd): give the paths of scripts and files with {suite_dir} or absolute.
const std::vector<std::string>& ExternalPlaceholders();

// Throws Error(where, ...) for an argument holding an unknown {NAME} (listing the known ones).
void CheckExternalCommand(const std::vector<std::string>& command, const std::string& where);

// The command with every {NAME} replaced by values.at(NAME).
std::vector<std::string> SubstitutePlaceholders(const std::vector<std::string>& command,
                                                const std::map<std::string, std::string>& values);

// Runs `argv` (argv[0] looked up on PATH unless it holds a '/') in `work_dir` (created), stdout and
// stderr to `log`, and waits at most timeout_s seconds; then kills its whole process group. Throws
// Error(where, ...) naming the command for a program that cannot start, exits non-zero, dies of a
// signal, or runs past the timeout, with the last lines of the log.
void RunExternalCommand(const std::vector<std::string>& argv, const std::filesystem::path& work_dir,
                        const std::filesystem::path& log, double timeout_s,
                        const std::string& where);

// The content that decides whether a command must run again: the command as written and the bytes
// of every argument that names an existing file (after substitution, argv[0] looked up on PATH;
// arguments holding {dataset} or {out} are the stage's input and output, not part of it).
std::string ExternalCommandIdentity(const std::vector<std::string>& command_as_written,
                                    const std::vector<std::string>& argv);

}  // namespace glassbench::scenarios
