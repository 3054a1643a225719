// External methods (issue 14): a suite variant that is a program of the user's, `command: [...]`,
// runs once over the dataset through `glassbench run`, and its BOP results are scored like any
// built-in method's. A failing, a hanging and a garbage-writing program are each a clear error
// naming the command, the stage is skipped when nothing changed and re-run when the program's bytes
// change, and nothing is written outside --out.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "test_support.h"

namespace glassbench {
namespace {

namespace fs = std::filesystem;
using testing::RunGlassbench;

// True while `pid` exists and is not a zombie (a killed child of a reaped parent is reaped by
// init).
bool ProcessAlive(pid_t pid) {
  for (int i = 0; i < 100; ++i) {  // a SIGKILL takes effect asynchronously: up to 2 s
    if (::kill(pid, 0) != 0) return false;
    const std::string stat = "/proc/" + std::to_string(pid) + "/stat";
    if (fs::exists(stat) && datasets::ReadFileToString(stat).find(") Z") != std::string::npos)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// One glass, two frames; the variant `ext` runs `sh {suite_dir}/method.sh` with `args`.
void WriteSuite(const fs::path& dir, const std::string& args, double timeout_s = 60) {
  testing::WriteText(dir / "suite.yaml", R"(suite: external
seed: 3
sensor: {preset: kinect_v1}
render: {samples_per_pixel: 1}
scenes:
  - name: one
    objects: [glass]
    frames: 2
    camera: {distance: [0.9, 1.0], elevation_deg: [35, 50]}
variants:
  - name: ext
    command: [sh, "{suite_dir}/method.sh", )" +
                                             args +
                                             R"(]
    timeout_s: )" + std::to_string(timeout_s) +
                                             R"(
reports:
  formats: [md, json]
  overlays: 0
expectations:
  - variant: ext
    metric: success_rate
    at_least: 0.0
)");
}

// Writes one estimate of the glass (obj_id 4) per RGB image of scene 1, 1 m in front of the camera.
const char* kGoodMethod = R"(#!/bin/sh
set -e
dataset=$1; out=$2
echo "external method: $dataset"
echo "scene_id,im_id,obj_id,score,R,t,time" > "$out.tmp"
for f in "$dataset"/test/000001/rgb/*.png; do
  im=$(basename "$f" .png | sed 's/^0*//'); im=${im:-0}
  echo "1,$im,4,0.5,1 0 0 0 1 0 0 0 1,0 0 1000,0.25" >> "$out.tmp"
done
mv "$out.tmp" "$out"
)";

TEST(ExternalMethod, RunsThroughASuiteAndIsScoredLikeAnyMethod) {
  testing::ScratchDir dir("external-good");
  WriteSuite(dir.path(), R"("{dataset}", "{out}")");
  testing::WriteText(dir.path() / "method.sh", kGoodMethod);
  const fs::path run = dir.path() / "run";
  const auto first = RunGlassbench("run " + (dir.path() / "suite.yaml").string() + " --out " +
                                   run.string() + " --quiet");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_TRUE(Contains(first.output, "ran external method ext")) << first.output;
  // Its rows reach the results file and the evaluation like a built-in method's.
  const std::string csv = datasets::ReadFileToString(run / "results" / "ext_glassbench-test.csv");
  EXPECT_TRUE(Contains(csv, "1,0,4,0.5,")) << csv;
  EXPECT_TRUE(Contains(csv, "1,1,4,0.5,")) << csv;
  const nlohmann::json results =
      nlohmann::json::parse(datasets::ReadFileToString(run / "results.json"));
  bool scored = false;
  for (const nlohmann::json& m : results.at("metrics")) {
    scored = scored || m.dump().find("\"ext\"") != std::string::npos;
  }
  EXPECT_TRUE(scored) << results.dump(1);
  EXPECT_TRUE(
      Contains(datasets::ReadFileToString(run / "external/ext/log.txt"), "external method: "));

  // Nothing changed: skipped. The program's bytes changed: run again.
  const auto again = RunGlassbench("run " + (dir.path() / "suite.yaml").string() + " --out " +
                                   run.string() + " --quiet");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_FALSE(Contains(again.output, "ran external method")) << again.output;
  testing::WriteText(dir.path() / "method.sh", std::string(kGoodMethod) + "# changed\n");
  const auto changed = RunGlassbench("run " + (dir.path() / "suite.yaml").string() + " --out " +
                                     run.string() + " --quiet");
  ASSERT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_TRUE(Contains(changed.output, "ran external method ext")) << changed.output;

  // Nothing outside --out: the scratch folder holds the suite, the script and the run only.
  std::set<std::string> entries;
  for (const auto& e : fs::directory_iterator(dir.path())) entries.insert(e.path().filename());
  EXPECT_EQ(entries, (std::set<std::string>{"suite.yaml", "method.sh", "run"}));
}

// The same program writing a stage-times side file, run in two shards: the merge carries every
// shard's rows of it into the merged run, and evaluation reads them (the report's time table).
TEST(ExternalMethod, ShardsMergeTheProgramsSideFiles) {
  testing::ScratchDir dir("external-shards");
  WriteSuite(dir.path(), R"("{dataset}", "{out}")");
  testing::WriteText(dir.path() / "method.sh",
                     std::string(kGoodMethod) + R"(stages=${out%.csv}.stages.csv
echo "scene_id,im_id,stage,seconds" > "$stages"
for f in "$dataset"/test/000001/rgb/*.png; do
  im=$(basename "$f" .png | sed 's/^0*//'); im=${im:-0}
  echo "1,$im,think,0.125" >> "$stages"
done
)");
  const std::string suite = (dir.path() / "suite.yaml").string();
  std::string shards;
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir.path() / ("shard" + std::to_string(k));
    const auto r = RunGlassbench("run " + suite + " --shard " + std::to_string(k) + "/2 --out " +
                                 out.string() + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    shards += " " + out.string();
  }
  const fs::path merged = dir.path() / "merged";
  const auto m =
      RunGlassbench("merge " + suite + shards + " --out " + merged.string() + " --quiet");
  ASSERT_EQ(m.exit_code, 0) << m.output;
  const std::string stages =
      datasets::ReadFileToString(merged / "external/ext/ext_glassbench-test.stages.csv");
  EXPECT_EQ(stages, "scene_id,im_id,stage,seconds\n1,0,think,0.125\n1,1,think,0.125\n") << stages;
  EXPECT_TRUE(Contains(datasets::ReadFileToString(merged / "report" / "report.md"), "think"));
}

struct BadMethod {
  const char* name;
  const char* script;
  double timeout_s;
  std::vector<std::string> message;
};

TEST(ExternalMethod, FailingHangingAndGarbageProgramsAreClearErrors) {
  const std::vector<BadMethod> cases = {
      {"fails",
       "#!/bin/sh\necho 'cannot find my weights' >&2\nexit 3\n",
       60,
       {"suite.yaml:", "variant ext", "external method", "method.sh", "exited with status 3",
        "cannot find my weights"}},
      {"hangs",
       "#!/bin/sh\necho started\nsleep 30 &\necho $! > \"$2.pid\"\nwait\n",
       1,
       {"variant ext", "method.sh", "timeout_s (1 s)", "killed", "started"}},
      {"garbage",
       "#!/bin/sh\necho 'scene_id,im_id,obj_id\nnot,a,csv' > \"$2\"\n",
       60,
       {"variant ext", "malformed results file", "ext_glassbench-test.csv:"}},
      {"silent", "#!/bin/sh\nexit 0\n", 60, {"variant ext", "did not write its results file"}},
      {"stranger",
       "#!/bin/sh\necho '1,77,4,0.5,1 0 0 0 1 0 0 0 1,0 0 1000,0.25' > \"$2\"\n",
       60,
       {"variant ext", "malformed results file", "77"}},
  };
  for (const BadMethod& c : cases) {
    SCOPED_TRACE(c.name);
    testing::ScratchDir dir(std::string("external-") + c.name);
    WriteSuite(dir.path(), R"("{dataset}", "{out}")", c.timeout_s);
    testing::WriteText(dir.path() / "method.sh", c.script);
    const auto start = std::chrono::steady_clock::now();
    const auto r = RunGlassbench("run " + (dir.path() / "suite.yaml").string() + " --out " +
                                 (dir.path() / "run").string() + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    for (const std::string& part : c.message) {
      EXPECT_TRUE(Contains(r.output, part)) << "lacks \"" << part << "\":\n" << r.output;
    }
    // The hanging program is killed at its timeout with everything it started (its grandchild
    // `sleep` too), not waited for.
    if (std::string(c.name) == "hangs") {
      const fs::path pid_file = dir.path() / "run/external/ext/ext_glassbench-test.csv.pid";
      ASSERT_TRUE(fs::exists(pid_file));
      const pid_t grandchild = std::stoi(datasets::ReadFileToString(pid_file));
      EXPECT_FALSE(ProcessAlive(grandchild)) << "sleep " << grandchild << " survived";
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              25.0);
    std::set<std::string> entries;
    for (const auto& e : fs::directory_iterator(dir.path())) entries.insert(e.path().filename());
    EXPECT_EQ(entries, (std::set<std::string>{"suite.yaml", "method.sh", "run"}));
  }
}

TEST(ExternalMethod, AnInterruptedRunKillsTheProgramItStarted) {
  testing::ScratchDir dir("external-interrupted");
  WriteSuite(dir.path(), R"("{dataset}", "{out}")");
  testing::WriteText(dir.path() / "method.sh",
                     "#!/bin/sh\nsleep 60 &\necho $! > \"$2.pid\"\nwait\n");
  const fs::path run = dir.path() / "run";
  const pid_t glassbench = ::fork();
  if (glassbench == 0) {
    const std::string program = (testing::BinaryDir() / "glassbench").string();
    const std::string suite = (dir.path() / "suite.yaml").string();
    ::execl(program.c_str(), program.c_str(), "run", suite.c_str(), "--out", run.c_str(), "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path pid_file = run / "external/ext/ext_glassbench-test.csv.pid";
  for (int i = 0; i < 3000 && !fs::exists(pid_file); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(pid_file));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the pid is written whole
  const pid_t grandchild = std::stoi(datasets::ReadFileToString(pid_file));
  ::kill(glassbench, SIGTERM);
  int status = 0;
  ::waitpid(glassbench, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  EXPECT_FALSE(ProcessAlive(grandchild)) << "sleep " << grandchild << " survived";
}

TEST(ExternalMethod, RunsWithARelativeOutFolder) {
  // The program runs in OUT/external/LABEL/cwd: a relative --out must still find its log and
  // results (the spawn changes folder before it opens the log).
  testing::ScratchDir dir("external-relative");
  WriteSuite(dir.path(), R"("{dataset}", "{out}")");
  testing::WriteText(dir.path() / "method.sh", kGoodMethod);
  const fs::path relative = fs::relative(dir.path() / "run", fs::current_path());
  ASSERT_TRUE(relative.is_relative());
  const auto r = RunGlassbench("run " + (dir.path() / "suite.yaml").string() + " --out " +
                               relative.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir.path() / "run/external/ext/log.txt"));
}

TEST(ExternalMethod, BadCommandsAreErrorsNamingTheLine) {
  testing::ScratchDir dir("external-bad-command");
  WriteSuite(dir.path(), R"("{dataset}", "{output}")");
  const auto unknown = RunGlassbench("validate " + (dir.path() / "suite.yaml").string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(Contains(unknown.output, "suite.yaml:12: variants[0].command")) << unknown.output;
  EXPECT_TRUE(Contains(unknown.output, "unknown placeholder")) << unknown.output;
  EXPECT_TRUE(Contains(unknown.output, "{threads}")) << unknown.output;
  // "{{" and "}}" are literal braces: an awk program is a valid argument.
  WriteSuite(dir.path(), R"("{dataset}", "{{print $1}}", "{out}")");
  const auto braces = RunGlassbench("validate " + (dir.path() / "suite.yaml").string());
  EXPECT_EQ(braces.exit_code, 0) << braces.output;
  // A name that would make its folder OUT/external/.. (the run folder itself) is refused.
  std::string text = datasets::ReadFileToString(dir.path() / "suite.yaml");
  text.replace(text.find("name: ext"), 9, "name: \"..\"");
  testing::WriteText(dir.path() / "suite.yaml", text);
  const auto dots = RunGlassbench("validate " + (dir.path() / "suite.yaml").string());
  EXPECT_EQ(dots.exit_code, 2) << dots.output;
  EXPECT_TRUE(Contains(dots.output, "variants[0].name")) << dots.output;
}

}  // namespace
}  // namespace glassbench
