// `glassbench run` on scenarios/suites/smoke.yaml end to end: the same results with 1 and 2 jobs,
// stages skipped when current, a run killed with SIGKILL at several points resumes to the same
// results, more frames keep the frames done, shards merge to the results of one machine, the CI
// gates (exit 1, JUnit, baseline), and bad suites exit 2 naming file, line and key.

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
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

fs::path SmokeSuite() { return testing::SourceDir() / "scenarios/suites/smoke.yaml"; }

std::string RunArgs(const fs::path& suite, const fs::path& out, const std::string& extra = "") {
  return "run " + suite.string() + " --out " + out.string() + " --quiet " + extra;
}

std::string ResultsJson(const fs::path& run) {
  return datasets::ReadFileToString(run / "results.json");
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The smoke suite with `from` replaced by `to`, written to `path`.
fs::path EditedSuite(const fs::path& path, const std::string& from, const std::string& to) {
  std::string text = datasets::ReadFileToString(SmokeSuite());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  testing::WriteText(path, text);
  return path;
}

// Starts `glassbench ARGS` as a child process (stdout and stderr to `log`) and returns its pid.
pid_t Spawn(const std::string& args, const fs::path& log) {
  const std::string command = "exec " + (testing::BinaryDir() / "glassbench").string() + " " +
                              args + " > " + log.string() + " 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Waits until `path` exists (or the child ends, or 120 s pass), then kills the child with SIGKILL.
// Returns true when it was killed while still running.
bool KillWhenExists(pid_t pid, const fs::path& path) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(path) && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;  // ended before the kill point
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

TEST(SuiteRun, SameResultsWithOneAndTwoJobsAndCurrentStagesAreSkipped) {
  testing::ScratchDir dir("suite-run");
  const testing::CommandResult one = RunGlassbench(RunArgs(SmokeSuite(), dir / "one", "--jobs 1"));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  for (const char* part : {"rendered 3 frames of single/glass", "estimated 3 images",
                           "PASS lysenkov2012 success_rate >= 0.5", "smoke: PASSED"})
    EXPECT_TRUE(Contains(one.output, part)) << part << "\n" << one.output;
  for (const char* file : {"results.json", "junit.xml", "report/report.html", "report/report.md",
                           "dataset/test/000002/scene_gt.json",
                           "results/lysenkov2012_glassbench-test.csv", "evaluation"}) {
    EXPECT_TRUE(fs::exists(dir / "one" / file)) << file;
  }
  const testing::CommandResult two = RunGlassbench(RunArgs(SmokeSuite(), dir / "two", "--jobs 2"));
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_EQ(ResultsJson(dir / "one"), ResultsJson(dir / "two"));
  const nlohmann::json results = nlohmann::json::parse(ResultsJson(dir / "one"));
  EXPECT_TRUE(results.at("passed").get<bool>());
  EXPECT_FALSE(results.at("metrics").empty());
  const std::string junit = datasets::ReadFileToString(dir / "one/junit.xml");
  EXPECT_TRUE(Contains(junit, "<testcase")) << junit;
  EXPECT_FALSE(Contains(junit, "<failure")) << junit;

  // Nothing changed: every stage is skipped.
  const testing::CommandResult again = RunGlassbench(RunArgs(SmokeSuite(), dir / "one"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_FALSE(Contains(again.output, "rendered")) << again.output;
  EXPECT_FALSE(Contains(again.output, "estimated")) << again.output;
  EXPECT_TRUE(Contains(again.output, "evaluation up to date")) << again.output;
  EXPECT_TRUE(Contains(again.output, "report up to date")) << again.output;

  // A report option only: the report is written again, nothing is rendered or estimated.
  const fs::path overlays = EditedSuite(dir / "overlays.yaml", "overlays: 2", "overlays: 1");
  const testing::CommandResult report = RunGlassbench(RunArgs(overlays, dir / "one"));
  ASSERT_EQ(report.exit_code, 0) << report.output;
  EXPECT_FALSE(Contains(report.output, "rendered")) << report.output;
  EXPECT_FALSE(Contains(report.output, "estimated")) << report.output;
  EXPECT_TRUE(Contains(report.output, "evaluation up to date")) << report.output;
  EXPECT_TRUE(Contains(report.output, "wrote the report")) << report.output;

  // A variant added: only it is estimated.
  const fs::path more = EditedSuite(dir / "more.yaml", "  - lysenkov2012\n",
                                    "  - lysenkov2012\n  - lysenkov2012/no-refine\n");
  const testing::CommandResult added = RunGlassbench(RunArgs(more, dir / "one"));
  ASSERT_EQ(added.exit_code, 0) << added.output;
  EXPECT_FALSE(Contains(added.output, "rendered")) << added.output;
  EXPECT_TRUE(Contains(added.output, "with lysenkov2012-no-refine")) << added.output;
  EXPECT_FALSE(Contains(added.output, "with lysenkov2012 in")) << added.output;
  EXPECT_TRUE(Contains(added.output, "evaluated 2 variant(s)")) << added.output;

  // A failing expectation: exit 1, one line naming it, a JUnit failure; nothing re-runs.
  // (An impossible bound such as at_least: 1.01 is an error of the suite file, exit 2.)
  const fs::path strict = EditedSuite(dir / "strict.yaml", "at_least: 0.5", "at_most: 0.01");
  const testing::CommandResult fail = RunGlassbench(RunArgs(strict, dir / "one"));
  EXPECT_EQ(fail.exit_code, 1) << fail.output;
  EXPECT_TRUE(Contains(fail.output, "FAIL lysenkov2012 success_rate <= 0.01")) << fail.output;
  EXPECT_TRUE(Contains(fail.output, "smoke: FAILED")) << fail.output;
  EXPECT_FALSE(Contains(fail.output, "rendered")) << fail.output;
  EXPECT_TRUE(Contains(datasets::ReadFileToString(dir / "one/junit.xml"), "<failure"));

  // --baseline: a baseline far better than the run beyond its interval is a regression.
  nlohmann::json baseline = results;
  for (nlohmann::json& m : baseline["metrics"]) {
    if (m["metric"] == "mean_abs_translation_error_m" && m["object"] == "all") {
      m["value"] = 1e-6;
      m["ci"] = {1e-6, 2e-6};
    }
  }
  testing::WriteText(dir / "baseline.json", baseline.dump());
  const testing::CommandResult regressed = RunGlassbench(
      RunArgs(SmokeSuite(), dir / "one", "--baseline " + (dir / "baseline.json").string()));
  EXPECT_EQ(regressed.exit_code, 1) << regressed.output;
  EXPECT_TRUE(Contains(regressed.output, "mean_abs_translation_error_m")) << regressed.output;
  const testing::CommandResult same = RunGlassbench(
      RunArgs(SmokeSuite(), dir / "one", "--baseline " + (dir / "two/results.json").string()));
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_TRUE(Contains(same.output, "0 regressed")) << same.output;

  // A stage alone needs the stages before it.
  const testing::CommandResult alone =
      RunGlassbench("estimate " + SmokeSuite().string() + " --out " + (dir / "fresh").string());
  EXPECT_EQ(alone.exit_code, 2) << alone.output;
  EXPECT_TRUE(Contains(alone.output, "render stage is missing or out of date")) << alone.output;
  const testing::CommandResult report_alone =
      RunGlassbench("report " + SmokeSuite().string() + " --out " + (dir / "two").string());
  EXPECT_EQ(report_alone.exit_code, 0) << report_alone.output;
}

TEST(SuiteRun, AKilledRunResumesToTheSameResults) {
  testing::ScratchDir dir("suite-kill");
  const testing::CommandResult reference = RunGlassbench(RunArgs(SmokeSuite(), dir / "reference"));
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  // Kill points: after the first rendered frame, once the second scene's render has begun, and
  // once estimation has begun.
  const std::vector<std::string> kill_points = {"dataset/test/000001/scene_gt_info.json",
                                                "dataset/test/000002/scene_gt_info.json",
                                                ".stages/estimate-lysenkov2012-000001.json"};
  for (std::size_t i = 0; i < kill_points.size(); ++i) {
    const fs::path run = dir / ("killed" + std::to_string(i));
    const pid_t pid = Spawn(RunArgs(SmokeSuite(), run, "--jobs 2"), dir / "log.txt");
    const bool killed = KillWhenExists(pid, run / kill_points[i]);
    EXPECT_TRUE(killed) << "the run ended before " << kill_points[i];
    EXPECT_FALSE(fs::exists(run / "results.json"));
    const testing::CommandResult resumed = RunGlassbench(RunArgs(SmokeSuite(), run, "--jobs 1"));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    EXPECT_EQ(ResultsJson(run), ResultsJson(dir / "reference")) << kill_points[i];
  }
  // A journal line cut in half by a kill: the cut line is dropped and that image estimated again.
  const fs::path journal = dir / "killed0/estimates/lysenkov2012/000002.jsonl";
  const std::string text = datasets::ReadFileToString(journal);
  const auto second = text.find('\n') + 1;
  datasets::WriteFileAtomically(journal, text.substr(0, second + (text.size() - second) / 3));
  const fs::path stamp = dir / "killed0/.stages/estimate-lysenkov2012-000002.json";
  nlohmann::json incomplete = nlohmann::json::parse(datasets::ReadFileToString(stamp));
  incomplete["complete"] = false;  // as a kill leaves it
  testing::WriteText(stamp, incomplete.dump());
  const testing::CommandResult cut = RunGlassbench(RunArgs(SmokeSuite(), dir / "killed0"));
  ASSERT_EQ(cut.exit_code, 0) << cut.output;
  EXPECT_TRUE(Contains(cut.output,
                       "estimated 2 images of single/middle_cup with lysenkov2012 "
                       "(resumed)"))
      << cut.output;
  EXPECT_TRUE(Contains(cut.output, "evaluated")) << cut.output;  // a stage that ran is evaluated
  EXPECT_EQ(ResultsJson(dir / "killed0"), ResultsJson(dir / "reference"));
}

// A scene given more frames keeps the frames it has (render and estimate) and gives the results of
// a fresh run; given fewer, it is rendered again from scratch.
TEST(SuiteRun, MoreFramesAddToTheFramesDone) {
  testing::ScratchDir dir("suite-frames");
  const fs::path two = EditedSuite(dir / "two.yaml", "frames: 3", "frames: 2");
  const testing::CommandResult small = RunGlassbench(RunArgs(two, dir / "grown"));
  ASSERT_EQ(small.exit_code, 0) << small.output;
  const std::string results_of_two = ResultsJson(dir / "grown");
  const testing::CommandResult grown = RunGlassbench(RunArgs(SmokeSuite(), dir / "grown"));
  ASSERT_EQ(grown.exit_code, 0) << grown.output;
  for (const char* part :
       {"rendered 1 frames of single/glass (resumed)",
        "rendered 1 frames of single/middle_cup (resumed)",
        "estimated 1 images of single/glass with lysenkov2012 (resumed)", "evaluated"})
    EXPECT_TRUE(Contains(grown.output, part)) << part << "\n" << grown.output;
  const testing::CommandResult fresh = RunGlassbench(RunArgs(SmokeSuite(), dir / "fresh"));
  ASSERT_EQ(fresh.exit_code, 0) << fresh.output;
  EXPECT_EQ(ResultsJson(dir / "grown"), ResultsJson(dir / "fresh"));
  EXPECT_NE(ResultsJson(dir / "grown"), results_of_two);
  // Fewer frames again: the frames no longer wanted go with a fresh render.
  const testing::CommandResult shrunk = RunGlassbench(RunArgs(two, dir / "grown"));
  ASSERT_EQ(shrunk.exit_code, 0) << shrunk.output;
  EXPECT_TRUE(Contains(shrunk.output, "rendered 2 frames of single/glass in")) << shrunk.output;
  EXPECT_EQ(ResultsJson(dir / "grown"), results_of_two);
}

TEST(SuiteRun, ShardsMergeToTheResultsOfOneMachine) {
  testing::ScratchDir dir("suite-shards");
  const testing::CommandResult whole = RunGlassbench(RunArgs(SmokeSuite(), dir / "whole"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  for (int i = 0; i < 2; ++i) {
    const testing::CommandResult shard = RunGlassbench(RunArgs(
        SmokeSuite(), dir / ("shard" + std::to_string(i)), "--shard " + std::to_string(i) + "/2"));
    ASSERT_EQ(shard.exit_code, 0) << shard.output;
    EXPECT_TRUE(Contains(shard.output, "glassbench merge")) << shard.output;
    EXPECT_FALSE(fs::exists(dir / ("shard" + std::to_string(i)) / "results.json"));
  }
  // Shard 0 of 2 takes frames 0 and 2 of scene 1 and frame 1 of scene 2.
  EXPECT_TRUE(fs::exists(dir / "shard0/dataset/test/000001/rgb/000002.png"));
  EXPECT_FALSE(fs::exists(dir / "shard0/dataset/test/000001/rgb/000001.png"));
  EXPECT_TRUE(fs::exists(dir / "shard1/dataset/test/000001/rgb/000001.png"));
  const std::string shards = (dir / "shard1").string() + " " + (dir / "shard0").string();
  const testing::CommandResult merged = RunGlassbench(
      "merge " + SmokeSuite().string() + " " + shards + " --out " + (dir / "merged").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(ResultsJson(dir / "merged"), ResultsJson(dir / "whole"));
  // The merged folder is a complete run: running the suite there renders nothing.
  const testing::CommandResult rerun = RunGlassbench(RunArgs(SmokeSuite(), dir / "merged"));
  EXPECT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_FALSE(Contains(rerun.output, "rendered")) << rerun.output;
  // A missing or repeated shard is an error.
  const testing::CommandResult missing =
      RunGlassbench("merge " + SmokeSuite().string() + " " + (dir / "shard0").string() + " --out " +
                    (dir / "m2").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(Contains(missing.output, "shard 1/2 is missing")) << missing.output;
  const testing::CommandResult twice =
      RunGlassbench("merge " + SmokeSuite().string() + " " + (dir / "shard0").string() + " " +
                    (dir / "shard0").string() + " --out " + (dir / "m3").string());
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_TRUE(Contains(twice.output, "given twice")) << twice.output;
  // A shard folder is not reused for another shard.
  const testing::CommandResult other =
      RunGlassbench(RunArgs(SmokeSuite(), dir / "shard0", "--shard 1/2"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_TRUE(Contains(other.output, "holds shard 0/2")) << other.output;
}

// docs/scale-out.md: a suite run as the tasks of a scheduler's array, each finding its shard in
// the scheduler's variables (`--shard auto` in a Slurm job array, `--shard auto/N` in a
// Kubernetes Indexed Job), merges to the results of one machine.
TEST(SuiteRun, ShardsFromSchedulerVariablesMergeToTheResultsOfOneMachine) {
  testing::ScratchDir dir("suite-scheduler-shards");
  const testing::CommandResult whole = RunGlassbench(RunArgs(SmokeSuite(), dir / "whole"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const auto unset = [] {
    for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN",
                          "SLURM_ARRAY_TASK_MAX", "JOB_COMPLETION_INDEX"})
      ::unsetenv(v);
  };
  // Slurm `--array=1-3` (MIN 1, MAX 3): tasks 1 and 2 are shards 0/3 and 1/3.
  for (int task : {1, 2}) {
    unset();
    ::setenv("SLURM_ARRAY_TASK_ID", std::to_string(task).c_str(), 1);
    ::setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
    ::setenv("SLURM_ARRAY_TASK_MAX", "3", 1);
    const testing::CommandResult r =
        RunGlassbench(RunArgs(SmokeSuite(), dir / ("task" + std::to_string(task)), "--shard auto"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  // A Kubernetes Indexed Job of 3 completions, index 2: shard 2/3.
  unset();
  ::setenv("JOB_COMPLETION_INDEX", "2", 1);
  const testing::CommandResult k8s =
      RunGlassbench(RunArgs(SmokeSuite(), dir / "task3", "--shard auto/3"));
  ASSERT_EQ(k8s.exit_code, 0) << k8s.output;
  // Outside a scheduler `auto` says what it looked for.
  unset();
  const testing::CommandResult none =
      RunGlassbench(RunArgs(SmokeSuite(), dir / "none", "--shard auto"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(Contains(none.output, "SLURM_ARRAY_TASK_ID is not set")) << none.output;
  const testing::CommandResult merged =
      RunGlassbench("merge " + SmokeSuite().string() + " " + (dir / "task1").string() + " " +
                    (dir / "task2").string() + " " + (dir / "task3").string() + " --out " +
                    (dir / "merged").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(ResultsJson(dir / "merged"), ResultsJson(dir / "whole"));
}

TEST(SuiteRun, BadSuitesExitTwoNamingFileLineAndKey) {
  testing::ScratchDir dir("suite-bad");
  const testing::CommandResult valid = RunGlassbench("validate " + SmokeSuite().string());
  EXPECT_EQ(valid.exit_code, 0) << valid.output;
  EXPECT_TRUE(Contains(valid.output, "2 scene(s), 6 frames")) << valid.output;
  const fs::path bad = EditedSuite(dir / "bad.yaml", "frames: 3", "frames: -3");
  for (const std::string& out : {std::string(), " --out " + (dir / "out").string()}) {
    const testing::CommandResult r =
        RunGlassbench((out.empty() ? "validate " : "run ") + bad.string() + out);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(Contains(r.output, bad.string() + ":14: scenes[0].frames")) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  const fs::path typo = EditedSuite(dir / "typo.yaml", "overlays: 2", "overlay: 2");
  const testing::CommandResult t = RunGlassbench("validate " + typo.string());
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_TRUE(Contains(t.output, "reports.overlay")) << t.output;
  EXPECT_TRUE(Contains(t.output, "unknown key")) << t.output;
  EXPECT_EQ(RunGlassbench("run " + (dir / "none.yaml").string() + " --out x").exit_code, 2);
}

// The CI-sized baselines suite (issue 14): every registered baseline beside lysenkov2012 runs
// through `glassbench run` and is scored, and the depth-only method finds the opaque carton that
// it can see while it cannot find the glass it cannot see.
TEST(SuiteRun, BaselinesSmokeRunsAndScoresEveryMethod) {
  testing::ScratchDir dir("suite-baselines");
  const auto r = RunGlassbench(
      RunArgs(testing::SourceDir() / "scenarios/suites/baselines_smoke.yaml", dir.path() / "run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json results = nlohmann::json::parse(ResultsJson(dir.path() / "run"));
  std::map<std::pair<std::string, std::string>, double> adds;
  for (const nlohmann::json& m : results.at("metrics")) {
    if (m.at("metric") == "adds_accuracy" && !m.at("value").is_null())
      adds[{m.at("method"), m.at("object")}] = m.at("value").get<double>();
  }
  // Labels are the variants' names with '/' and '_' as '-' (BOP's METHOD has no '_').
  for (const char* method : {"lysenkov2012", "depth-icp", "ppf", "linemod"}) {
    EXPECT_TRUE(adds.count({method, "all"})) << method;
  }
  auto value = [&](const char* method, const char* object) {
    return adds[std::make_pair(std::string(method), std::string(object))];
  };
  EXPECT_EQ(value("depth-icp", "glass"), 0.0);
  EXPECT_GT(value("depth-icp", "milk_box_1"), 0.0);
  EXPECT_GT(value("lysenkov2012", "glass"), 0.0);
  // linemod learned its templates from the suite's train split (rendered beside test) and finds
  // an opaque or partly transparent object.
  EXPECT_TRUE(fs::is_directory(dir.path() / "run" / "dataset" / "train"));
  EXPECT_GT(value("linemod", "labelled_bottle") + value("linemod", "milk_box_1"), 0.0);
}

}  // namespace
}  // namespace glassbench
