#pragma once
// `glassbench run SUITE --out DIR`: render every scene of a suite, estimate every variant on it,
// evaluate, report, and check the expectations (docs/suites.md). Every stage writes files under
// DIR and a stamp with the content hash of what it was made from (the program itself, the resolved
// options and the hashes of its inputs); a stage whose stamp matches is skipped, one whose stamp
// differs starts again, and an interrupted stage (stamp marked incomplete) resumes: rendered frames
// and estimated images are kept one by one, so a run killed at any point ends, when run again,
// with the same files as an uninterrupted run (times aside).
//
// DIR/suite.json           the resolved suite
// DIR/dataset/             the BOP dataset (models, camera.json, test/SCENE_ID/ per suite scene)
// DIR/estimates/LABEL/SCENE_ID.jsonl   one line per estimated image (the resumable journal)
// DIR/results/LABEL_glassbench-test.csv (+ .stages.csv)   BOP results per variant
// DIR/evaluation/          `glassbench evaluate`'s folder
// DIR/report/              `glassbench report`'s folder
// DIR/results.json         metrics with intervals, expectations, baseline comparison (no times)
// DIR/junit.xml            one test case per expectation (and per baseline comparison)
// DIR/.stages/             the stamps

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "glassbench/scenarios/suite.h"

namespace glassbench::scenarios {

enum class SuiteStage { kRender, kEstimate, kEvaluate, kReport };

// --shard i/N: frames are numbered over the whole suite (scene by scene, frame by frame) and shard
// i of N (0 <= i < N) takes the frames whose number is i modulo N.
struct Shard {
  int index = 0;
  int count = 1;
};
// "2/8"; "auto" in a Slurm job array task (SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT, or of
// SLURM_ARRAY_TASK_MIN..MAX); "auto/N" in a Kubernetes Indexed Job (JOB_COMPLETION_INDEX of N).
// Throws Error("--shard", ...) when malformed or the scheduler's variables are missing.
Shard ParseShard(const std::string& text);

struct SuiteRunOptions {
  std::filesystem::path out;
  int jobs = 0;  // threads (0: all cores); results never depend on it
  bool progress = true;
  // The stages to run; the others must be up to date (their stamps match) or it is an Error
  // saying which command to run first. Empty = every stage.
  std::set<SuiteStage> stages;
  std::optional<Shard> shard;      // render and estimate only this shard's frames
  std::filesystem::path baseline;  // results.json of an earlier run: flag regressions
  std::filesystem::path junit;     // default DIR/junit.xml
  int estimate_batch = 0;          // images per checkpoint (0: 2 x threads, at least 4)
};

// Runs the suite. Returns 0 when every expectation holds and nothing regressed, 1 otherwise (one
// line per expectation on `out`), and 0 after a shard or a stage alone that checks nothing. Bad
// input throws Error.
int RunSuite(const Suite& suite, const SuiteRunOptions& options, std::ostream& out,
             std::ostream& progress);

// `glassbench merge SUITE --out DIR SHARD_DIR...`: the shard runs of one suite (every shard of
// 0..N-1 exactly once, each rendered and estimated) combined into DIR as if one machine had run
// them, then evaluated, reported and checked like `run`.
int MergeShards(const Suite& suite, const std::vector<std::filesystem::path>& shard_dirs,
                const SuiteRunOptions& options, std::ostream& out, std::ostream& progress);

// `glassbench validate SUITE`: parses the suite and prints what a run would do (scenes, frames,
// variants, expectations). Returns 0; a bad suite throws Error.
int ValidateSuite(const Suite& suite, std::ostream& out);

}  // namespace glassbench::scenarios
