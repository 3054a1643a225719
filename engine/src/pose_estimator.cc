#include "glassbench/engine/pose_estimator.h"

namespace glassbench::engine {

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

}  // namespace glassbench::engine
