#include "methods/ppf/ppf.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <opencv2/surface_matching.hpp>
#include <opencv2/surface_matching/ppf_helpers.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/engine/depth_agreement.h"
#include "glassbench/engine/icp.h"
#include "glassbench/engine/point_cloud.h"

namespace glassbench::engine {

// What Train keeps of one model: its samples (obj frame, metres, with normals), the same as the
// N x 6 CV_32F matrix OpenCV reads, and the trained detector behind its lock.
struct PpfEstimator::Model {
  int obj_id = 0;
  PointCloud samples;  // what the detector and OpenCV's ICP are given
  cv::Mat samples_cv;
  cv::Mat icp_samples_cv;  // the subsample OpenCV's ICP aligns
  PointCloud dense;        // what the score uses (model_sample_spacing_m)
  std::unique_ptr<IcpTarget> dense_target;
  cv::ppf_match_3d::PPF3DDetector detector;
  std::mutex mutex;  // match() writes detector state

  Model(double sampling, double distance, double angles) : detector(sampling, distance, angles) {}
};

namespace {

// Points and normals as OpenCV's N x 6 CV_32F point cloud (x y z nx ny nz per row, metres).
cv::Mat ToCvCloud(const PointCloud& cloud) {
  GB_CHECK(cloud.normals.size() == cloud.points.size());
  cv::Mat out(static_cast<int>(cloud.size()), 6, CV_32F);
  for (int i = 0; i < out.rows; ++i) {
    float* row = out.ptr<float>(i);
    const Eigen::Vector3d& p = cloud.points[static_cast<std::size_t>(i)];
    const Eigen::Vector3d& n = cloud.normals[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) {
      row[k] = static_cast<float>(p[k]);
      row[3 + k] = static_cast<float>(n[k]);
    }
  }
  return out;
}

datasets::Rigid3d FromMatx(const cv::Matx44d& m) {
  Eigen::Matrix4d e;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) e(r, c) = m(r, c);
  }
  datasets::Rigid3d pose = datasets::Rigid3d::FromMatrix(e);
  // OpenCV composes in doubles from float data: re-orthonormalise.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(pose.rotation,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  pose.rotation = svd.matrixU() * svd.matrixV().transpose();
  if (pose.rotation.determinant() < 0.0) pose.rotation = -pose.rotation;
  return pose;
}

}  // namespace

bool PpfOptions::IsValid(std::string* error) const {
  if (!clusters.IsValid(error)) return false;
  if (clusters.min_cluster_points < 20) {
    return FailValidation(error, "min_cluster_points must be >= 20 (got " +
                                     std::to_string(clusters.min_cluster_points) + ")");
  }
  if (!(fitness_distance_m > 0.0)) {
    return FailValidation(
        error, "fitness_distance_m must be > 0 (got " + std::to_string(fitness_distance_m) + ")");
  }
  if (!(model_sample_spacing_m >= 0.0005)) {
    return FailValidation(error, "model_sample_spacing_m must be >= 0.0005 (got " +
                                     std::to_string(model_sample_spacing_m) + ")");
  }
  if (model_points < 10)
    return FailValidation(error,
                          "model_points must be >= 10 (got " + std::to_string(model_points) + ")");
  auto fraction = [&](const char* name, double v, double lo) {
    if (v >= lo && v <= 1.0) return true;
    return FailValidation(error, std::string(name) + " must lie in [" + std::to_string(lo) +
                                     ", 1] (got " + std::to_string(v) + ")");
  };
  if (!fraction("sampling_step_relative", sampling_step_relative, 0.005)) return false;
  if (!fraction("distance_step_relative", distance_step_relative, 0.005)) return false;
  if (!fraction("reference_point_fraction", reference_point_fraction, 0.001)) return false;
  if (!fraction("scene_distance_relative", scene_distance_relative, 0.005)) return false;
  if (num_angles < 4)
    return FailValidation(error,
                          "num_angles must be >= 4 (got " + std::to_string(num_angles) + ")");
  if (num_candidates < 1)
    return FailValidation(
        error, "num_candidates must be >= 1 (got " + std::to_string(num_candidates) + ")");
  if (icp_iterations < 1)
    return FailValidation(
        error, "icp_iterations must be >= 1 (got " + std::to_string(icp_iterations) + ")");
  if (icp_model_points < 10) {
    return FailValidation(
        error, "icp_model_points must be >= 10 (got " + std::to_string(icp_model_points) + ")");
  }
  if (icp_levels < 1 || icp_levels > 10)
    return FailValidation(
        error, "icp_levels must lie in [1, 10] (got " + std::to_string(icp_levels) + ")");
  if (!(agreement_tolerance_m > 0.0)) {
    return FailValidation(error, "agreement_tolerance_m must be > 0 (got " +
                                     std::to_string(agreement_tolerance_m) + ")");
  }
  if (!(min_score > 0.0 && min_score <= 1.0))
    return FailValidation(error,
                          "min_score must lie in (0, 1] (got " + std::to_string(min_score) + ")");
  return true;
}

PpfEstimator::PpfEstimator(std::string name, const PpfOptions& options)
    : name_(std::move(name)), options_(options) {
  RequireValid(options_, name_ + " options");
}

PpfEstimator::~PpfEstimator() = default;

void PpfEstimator::Train(const TrainingData& data) {
  if (data.models.empty()) throw Error(name_, "no models to train (got an empty model list)");
  std::vector<std::unique_ptr<Model>> models;
  for (const datasets::ObjectModel& m : data.models) {
    auto model = std::make_unique<Model>(options_.sampling_step_relative,
                                         options_.distance_step_relative, options_.num_angles);
    model->obj_id = m.id;
    model->samples = SampleModelForMatching(m, options_.model_points);
    model->samples_cv = ToCvCloud(model->samples);
    model->icp_samples_cv = ToCvCloud(SubsampleEvenly(model->samples, options_.icp_model_points));
    model->dense = SampleModelForMatching(m, 0, options_.model_sample_spacing_m);
    model->dense_target = std::make_unique<IcpTarget>(model->dense.points, model->dense.normals);
    model->detector.trainModel(model->samples_cv);
    models.push_back(std::move(model));
  }
  models_ = std::move(models);
}

EstimationResult PpfEstimator::Estimate(const datasets::Observation& obs,
                                        const OracleInputs&) const {
  if (models_.empty()) throw Error(name_, "Estimate before Train");
  RequireValid(obs.intrinsics, name_ + " observation intrinsics");
  EstimationResult result;
  const datasets::CameraIntrinsics& camera = obs.intrinsics;

  const ObjectClusters objects =
      FindObjectClusters(obs.depth, camera, options_.clusters, /*with_normals=*/true,
                         WithoutSupportPlane::kOneScene, &result.stage_times);
  if (objects.status == EstimationStatus::kNoSupportPlane) {
    result.status = EstimationStatus::kNoSupportPlane;
    return result;
  }
  const PointCloud& cloud = objects.cloud;
  const std::vector<std::vector<int>>& clusters = objects.clusters;

  const Eigen::Vector3d camera_centre = Eigen::Vector3d::Zero();
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    const PointCloud cluster = SelectPoints(cloud, clusters[c]);
    const cv::Mat scene_cv = ToCvCloud(cluster);
    double cluster_best = -1.0;
    datasets::Rigid3d cluster_pose;
    int cluster_obj = 0;
    for (const std::unique_ptr<Model>& model : models_) {
      std::vector<cv::ppf_match_3d::Pose3DPtr> poses;
      {
        StageTimer timer(&result.stage_times, "ppf_match");
        std::lock_guard<std::mutex> lock(model->mutex);
        model->detector.match(scene_cv, poses, options_.reference_point_fraction,
                              options_.scene_distance_relative);
      }
      if (poses.empty()) continue;
      if (static_cast<int>(poses.size()) > options_.num_candidates)
        poses.resize(static_cast<std::size_t>(options_.num_candidates));
      {
        StageTimer timer(&result.stage_times, "icp");
        cv::ppf_match_3d::ICP icp(options_.icp_iterations, 0.005f, 2.5f, options_.icp_levels);
        icp.registerModelToScene(model->icp_samples_cv, scene_cv, poses);
      }
      StageTimer timer(&result.stage_times, "scoring");
      for (const cv::ppf_match_3d::Pose3DPtr& pose : poses) {
        const datasets::Rigid3d cam_from_obj = FromMatx(pose->pose);
        if (!cam_from_obj.translation.allFinite() || !cam_from_obj.rotation.allFinite()) continue;
        const double fitness =
            model->dense_target
                ->Evaluate(cluster.points, cam_from_obj.Inverse(), options_.fitness_distance_m,
                           IcpMetric::kPointToPlane, camera_centre)
                .fitness;
        const double score = fitness * MeasureDepthAgreement(model->dense, cam_from_obj, obs.depth,
                                                             camera, options_.agreement_tolerance_m)
                                           .Support();
        if (score > cluster_best) {
          cluster_best = score;
          cluster_pose = cam_from_obj;
          cluster_obj = model->obj_id;
        }
      }
    }
    if (cluster_best >= options_.min_score) {
      result.estimates.push_back(
          {obs.scene_id, obs.im_id, cluster_obj, cluster_best, cluster_pose, -1.0});
    }
  }
  FinishResult(&result);
  return result;
}

namespace {

const OptionBinder<PpfOptions>& Binder() {
  using O = PpfOptions;
  static const OptionBinder<O> binder = [] {
    OptionBinder<O> b;
    BindObjectClusterOptions<O>(
        b, [](O& o) -> ObjectClusterOptions& { return o.clusters; },
        "match only the points above the table (false: the whole scene)",
        /*min_cluster_points_lo=*/20)
        .Double("fitness_distance_m", 0.0001, 1.0,
                "a cluster point this close to the posed model is explained, m",
                [](O& o) -> double& { return o.fitness_distance_m; })
        .Double("model_sample_spacing_m", 0.0005, 0.1,
                "spacing of the model surface samples of the score, m",
                [](O& o) -> double& { return o.model_sample_spacing_m; })
        .Int("model_points", 10, 10000000, "surface samples with normals per model for training",
             [](O& o) -> int& { return o.model_points; })
        .Double(
            "sampling_step_relative", 0.005, 1.0,
            "PPF model sampling step, fraction of the diameter (finer than 0.1 trains for seconds)",
            [](O& o) -> double& { return o.sampling_step_relative; })
        .Double("distance_step_relative", 0.005, 1.0,
                "PPF point-pair distance step, fraction of the diameter",
                [](O& o) -> double& { return o.distance_step_relative; })
        .Int("num_angles", 4, 360, "PPF angle bins", [](O& o) -> int& { return o.num_angles; })
        .Double("reference_point_fraction", 0.001, 1.0,
                "fraction of the resampled scene points used as reference points",
                [](O& o) -> double& { return o.reference_point_fraction; })
        .Double("scene_distance_relative", 0.005, 1.0,
                "scene resampling step, fraction of the model's diameter",
                [](O& o) -> double& { return o.scene_distance_relative; })
        .Int("num_candidates", 1, 1000,
             "best PPF poses refined by ICP and verified per cluster and model",
             [](O& o) -> int& { return o.num_candidates; })
        .Int("icp_iterations", 1, 10000, "OpenCV ICP iterations",
             [](O& o) -> int& { return o.icp_iterations; })
        .Int("icp_model_points", 10, 10000000, "model points aligned by OpenCV's ICP",
             [](O& o) -> int& { return o.icp_model_points; })
        .Int("icp_levels", 1, 10, "OpenCV ICP pyramid levels",
             [](O& o) -> int& { return o.icp_levels; })
        .Double("agreement_tolerance_m", 0.0001, 1.0, "depth agreement tolerance of the score, m",
                [](O& o) -> double& { return o.agreement_tolerance_m; })
        .Double("min_score", 1e-9, 1.0, "recognition threshold on fitness x support",
                [](O& o) -> double& { return o.min_score; });
    return b;
  }();
  return binder;
}

}  // namespace

MethodEntry PpfMethod() {
  MethodEntry m;
  m.info = {"ppf", "",
            "baseline: OpenCV contrib point-pair features (Drost et al. 2010) + OpenCV ICP",
            MethodNeeds{.rgb = false, .depth = true}};
  m.options = Binder().Specs(PpfOptions{});
  m.variants = {
      {"",
       "point-pair features on the points above the table, OpenCV ICP, depth verification",
       {},
       {}},
      {"whole-scene",
       "ppf matching every valid point, as OpenCV's sample (no table removal)",
       {{"use_support_plane", false}},
       {}},
  };
  m.factory = BoundFactory<PpfEstimator>(Binder());
  return m;
}

}  // namespace glassbench::engine
