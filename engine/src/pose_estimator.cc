#include "glassbench/engine/pose_estimator.h"

#include <algorithm>
#include <chrono>
#include <tuple>

#include <opencv2/core.hpp>

namespace glassbench::engine {
namespace {

double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string_view ToString(EstimationStatus status) {
  switch (status) {
    case EstimationStatus::kOk:
      return "ok";
    case EstimationStatus::kNothingFound:
      return "nothing_found";
    case EstimationStatus::kNoSupportPlane:
      return "no_support_plane";
  }
  return "unknown";
}

void AddStageTime(std::vector<datasets::StageTime>* times, const datasets::StageTime& time) {
  for (datasets::StageTime& t : *times) {
    if (t.stage == time.stage) {
      t.seconds += time.seconds;
      return;
    }
  }
  times->push_back(time);
}

StageTimer::StageTimer(std::vector<datasets::StageTime>* times, std::string stage)
    : times_(times), stage_(std::move(stage)), start_s_(NowSeconds()) {}

StageTimer::~StageTimer() {
  AddStageTime(times_, {.stage = stage_, .seconds = NowSeconds() - start_s_});
}

void FinishResult(EstimationResult* result) {
  std::stable_sort(result->estimates.begin(), result->estimates.end(),
                   [](const datasets::Estimate& a, const datasets::Estimate& b) {
                     return std::tie(b.score, a.obj_id) < std::tie(a.score, b.obj_id);
                   });
  result->status =
      result->estimates.empty() ? EstimationStatus::kNothingFound : EstimationStatus::kOk;
}

cv::Mat OracleInputs::ObjectMask(cv::Size size) const {
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  for (const OracleInstance& i : instances) {
    if (!i.mask_visib.empty()) mask |= i.mask_visib;
  }
  return mask;
}

std::vector<EstimationResult> PoseEstimator::EstimateSequence(
    const std::vector<datasets::Observation>& views,
    const std::vector<OracleInputs>& oracle) const {
  std::vector<EstimationResult> results;
  results.reserve(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    results.push_back(Estimate(views[i], i < oracle.size() ? oracle[i] : OracleInputs{}));
  }
  return results;
}

}  // namespace glassbench::engine
