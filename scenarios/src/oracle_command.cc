#include <cmath>
#include <cstdint>
#include <ostream>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/random.h"
#include "glassbench/scenarios/commands.h"

namespace glassbench::scenarios {
namespace {

// A standard normal from two uniforms of the stream (Box-Muller).
double Gaussian(const datasets::RandomStream& stream, std::uint64_t index) {
  const double u1 = 1.0 - stream.Uniform(2 * index);  // in (0, 1]: log(u1) is finite
  const double u2 = stream.Uniform(2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace

int OracleCommand(const OracleCommandOptions& options, std::ostream& out) {
  if (!(options.noise_m >= 0.0) || !std::isfinite(options.noise_m)) {
    throw Error("--noise",
                "must be a finite value >= 0 (got " + std::to_string(options.noise_m) + ")");
  }
  const datasets::BopDataset dataset = datasets::BopDataset::Open(options.dataset, options.split);
  std::vector<datasets::Estimate> estimates;
  for (const auto& [scene_id, unused] : dataset.scenes()) {
    for (const auto& [im_id, poses] : datasets::LoadSceneAnnotations(dataset, scene_id).gt) {
      for (std::size_t gt_id = 0; gt_id < poses.size(); ++gt_id) {
        datasets::Estimate e{scene_id, im_id, poses[gt_id].obj_id, 1.0, poses[gt_id].cam_from_obj,
                             -1.0};
        if (options.noise_m > 0.0) {
          // The noise of an instance is a pure function of (seed, scene, image, instance).
          const datasets::RandomStream stream(
              options.seed, "oracle_noise",
              {static_cast<std::uint64_t>(scene_id), static_cast<std::uint64_t>(im_id), gt_id});
          for (int axis = 0; axis < 3; ++axis) {
            e.cam_from_obj.translation[axis] += options.noise_m * Gaussian(stream, axis);
          }
        }
        estimates.push_back(e);
      }
    }
  }
  datasets::WriteBopResults(options.out, estimates);
  out << "wrote " << estimates.size() << " oracle estimates (ground truth"
      << (options.noise_m > 0.0
              ? " + " + std::to_string(options.noise_m) + " m Gaussian translation noise"
              : "")
      << ") to " << options.out.string() << "\n";
  return 0;
}

}  // namespace glassbench::scenarios
