#include "methods/depth_icp/depth_icp.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include <Eigen/Geometry>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/engine/depth_agreement.h"

namespace glassbench::engine {

// What Train keeps of one model.
struct DepthIcpEstimator::Model {
  int obj_id = 0;
  std::string name;
  PointCloud samples;  // obj frame, with normals
  IcpTarget target;
  Eigen::Vector3d up_in_obj = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d base_in_obj = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre_in_obj = Eigen::Vector3d::Zero();  // mean of the samples
  double radius_m = 0.0;    // largest distance of a sample from the up axis through the base
  double diameter_m = 0.0;  // ObjectModel::diameter

  Model(int id, std::string n, PointCloud s)
      : obj_id(id),
        name(std::move(n)),
        samples(std::move(s)),
        target(samples.points, samples.normals) {}
};

namespace {

// A rotation taking the unit vector `from` to the unit vector `to`.
Eigen::Matrix3d RotationBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

}  // namespace

bool DepthIcpOptions::IsValid(std::string* error) const {
  if (!clusters.IsValid(error)) return false;
  if (!ValidIcpRefinement(icp_iterations, min_correspondence_m, max_correspondence_m,
                          model_sample_spacing_m, error))
    return false;
  if (num_yaw_starts < 1)
    return FailValidation(
        error, "num_yaw_starts must be >= 1 (got " + std::to_string(num_yaw_starts) + ")");
  if (coarse_points < 10)
    return FailValidation(
        error, "coarse_points must be >= 10 (got " + std::to_string(coarse_points) + ")");
  if (max_icp_points < coarse_points) {
    return FailValidation(error, "max_icp_points must be >= coarse_points (got " +
                                     std::to_string(max_icp_points) + " < " +
                                     std::to_string(coarse_points) + ")");
  }
  if (!(agreement_tolerance_m > 0.0)) {
    return FailValidation(error, "agreement_tolerance_m must be > 0 (got " +
                                     std::to_string(agreement_tolerance_m) + ")");
  }
  if (!(min_score > 0.0 && min_score <= 1.0))
    return FailValidation(error,
                          "min_score must lie in (0, 1] (got " + std::to_string(min_score) + ")");
  return true;
}

IcpOptions DepthIcpOptions::Icp() const {
  IcpOptions o;
  o.metric = point_to_plane ? IcpMetric::kPointToPlane : IcpMetric::kPointToPoint;
  o.max_iterations = icp_iterations;
  o.max_correspondence_m = max_correspondence_m;
  o.min_correspondence_m = min_correspondence_m;
  return o;
}

DepthIcpEstimator::DepthIcpEstimator(std::string name, const DepthIcpOptions& options)
    : name_(std::move(name)), options_(options) {
  RequireValid(options_, name_ + " options");
}

DepthIcpEstimator::~DepthIcpEstimator() = default;

void DepthIcpEstimator::Train(const TrainingData& data) {
  if (data.models.empty()) throw Error(name_, "no models to train (got an empty model list)");
  std::vector<std::unique_ptr<Model>> models;
  for (const datasets::ObjectModel& m : data.models) {
    PointCloud samples = SampleModelForMatching(m, 0, options_.model_sample_spacing_m);
    auto model = std::make_unique<Model>(m.id, m.name, std::move(samples));
    model->up_in_obj = m.up_axis_in_obj.normalized();
    model->diameter_m = m.diameter;
    model->base_in_obj = m.base_point_in_obj;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : model->samples.points) {
      sum += p;
      const Eigen::Vector3d d = p - model->base_in_obj;
      model->radius_m =
          std::max(model->radius_m, (d - d.dot(model->up_in_obj) * model->up_in_obj).norm());
    }
    model->centre_in_obj = sum / static_cast<double>(model->samples.size());
    models.push_back(std::move(model));
  }
  models_ = std::move(models);
}

EstimationResult DepthIcpEstimator::Estimate(const datasets::Observation& observation,
                                             const OracleInputs& oracle) const {
  return EstimateWithFits(observation, oracle).result;
}

DepthIcpResult DepthIcpEstimator::EstimateWithFits(const datasets::Observation& observation,
                                                   const OracleInputs& oracle) const {
  if (!options_.use_oracle_ideal_depth) return EstimateWithFits(observation);
  if (!oracle.provided || oracle.depth_ideal.empty()) {
    throw Error(name_,
                "use_oracle_ideal_depth needs the oracle ideal depth (only a variant named "
                "oracle that declares it gets it)");
  }
  if (oracle.depth_ideal.size() != observation.depth.size() ||
      oracle.depth_ideal.type() != CV_32FC1) {
    throw Error(name_, "the oracle ideal depth must be CV_32FC1 of the depth's size");
  }
  datasets::Observation ideal = observation;
  ideal.depth = oracle.depth_ideal;
  return EstimateWithFits(ideal);
}

DepthIcpResult DepthIcpEstimator::EstimateWithFits(const datasets::Observation& obs) const {
  if (models_.empty()) throw Error(name_, "Estimate before Train");
  RequireValid(obs.intrinsics, name_ + " observation intrinsics");
  DepthIcpResult out;
  EstimationResult& result = out.result;
  const datasets::CameraIntrinsics& camera = obs.intrinsics;

  // 1-2. The table, the object points and their clusters.
  ObjectClusters objects =
      FindObjectClusters(obs.depth, camera, options_.clusters, /*with_normals=*/false,
                         WithoutSupportPlane::kClusterEveryPoint, &result.stage_times);
  if (objects.status == EstimationStatus::kNoSupportPlane) {
    result.status = EstimationStatus::kNoSupportPlane;
    return out;
  }
  const std::optional<SupportPlane>& support = objects.support;
  out.cloud = std::move(objects.cloud);
  out.clusters = std::move(objects.clusters);

  // 3. Every (cluster, model) pair is fitted independently into its own slot.
  const std::size_t num_models = models_.size();
  std::vector<ClusterFit> fits(out.clusters.size() * num_models);
  {
    StageTimer timer(&result.stage_times, "icp");
    const IcpOptions fine_defaults = options_.Icp();
    IcpOptions coarse = fine_defaults;
    coarse.max_iterations = std::max(1, fine_defaults.max_iterations / 2);
    IcpOptions fine = fine_defaults;
    fine.max_correspondence_m =
        std::min(fine.max_correspondence_m, 2.0 * fine.min_correspondence_m);
    const Eigen::Vector3d camera_centre = Eigen::Vector3d::Zero();
    datasets::ParallelFor(std::size_t{0}, fits.size(), [&](std::size_t slot) {
      const std::size_t c = slot / num_models;
      const Model& model = *models_[slot % num_models];
      const PointCloud cluster = SelectPoints(out.cloud, out.clusters[c]);
      const PointCloud few = SubsampleEvenly(cluster, options_.coarse_points);
      const PointCloud many = SubsampleEvenly(cluster, options_.max_icp_points);
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& p : cluster.points) centroid += p;
      centroid /= static_cast<double>(cluster.size());
      // A cluster reaching farther from its centroid than the model's diameter cannot be that
      // model (the farthest point of a set lies within its diameter of the centroid): no fit,
      // unless every model's fit is reported. 1 cm for noise and mixed pixels.
      if (!options_.report_every_model && model.diameter_m > 0.0) {
        double reach = 0.0;
        for (const Eigen::Vector3d& p : cluster.points)
          reach = std::max(reach, (p - centroid).norm());
        if (reach > model.diameter_m + 0.01) {
          ClusterFit none;
          none.cluster_index = static_cast<int>(c);
          none.obj_id = model.obj_id;
          fits[slot] = none;
          return;
        }
      }

      // The starts: upright, the centroid's foot on the plane pushed back by half the radius.
      Eigen::Vector3d up_in_cam = -Eigen::Vector3d::UnitY();
      Eigen::Vector3d anchor_in_cam;  // where `anchor_in_obj` goes
      Eigen::Vector3d anchor_in_obj;
      if (support) {
        const Plane3d& plane = support->plane;
        up_in_cam = plane.normal;
        const Eigen::Vector3d foot = plane.Project(centroid);
        Eigen::Vector3d away = foot - plane.Project(camera_centre);
        if (away.norm() > 1e-9) away.normalize();
        anchor_in_cam = foot + 0.5 * model.radius_m * away;
        anchor_in_obj = model.base_in_obj;
      } else {
        anchor_in_cam = centroid + 0.5 * model.radius_m * centroid.normalized();
        anchor_in_obj = model.centre_in_obj;
      }
      const Eigen::Matrix3d upright = RotationBetween(model.up_in_obj, up_in_cam);
      ClusterFit best;
      best.score = -1.0;
      for (int k = 0; k < options_.num_yaw_starts; ++k) {
        const double yaw = 2.0 * std::numbers::pi * k / options_.num_yaw_starts;
        datasets::Rigid3d start;
        start.rotation = datasets::AxisAngle(up_in_cam, yaw) * upright;
        start.translation = anchor_in_cam - start.rotation * anchor_in_obj;
        const IcpResult r = model.target.Align(few.points, start.Inverse(), coarse, camera_centre);
        const datasets::Rigid3d cam_from_obj = r.target_from_source.Inverse();
        const double support_fraction =
            MeasureDepthAgreement(model.samples, cam_from_obj, obs.depth, camera,
                                  options_.agreement_tolerance_m)
                .Support();
        const double score = r.fitness * support_fraction;
        if (score > best.score) {
          best.score = score;
          best.cam_from_obj = cam_from_obj;
        }
      }
      const IcpResult r =
          model.target.Align(many.points, best.cam_from_obj.Inverse(), fine, camera_centre);
      ClusterFit fit;
      fit.cluster_index = static_cast<int>(c);
      fit.obj_id = model.obj_id;
      fit.cam_from_obj = r.target_from_source.Inverse();
      fit.fitness = r.fitness;
      fit.rms_m = r.rms_m;
      fit.support = MeasureDepthAgreement(model.samples, fit.cam_from_obj, obs.depth, camera,
                                          options_.agreement_tolerance_m)
                        .Support();
      fit.score = fit.fitness * fit.support;
      fits[slot] = fit;
    });
  }

  // 4. Recognition per cluster: the model of the best score, when it reaches min_score.
  std::stable_sort(fits.begin(), fits.end(), [](const ClusterFit& a, const ClusterFit& b) {
    return std::tie(a.cluster_index, b.score, a.obj_id) <
           std::tie(b.cluster_index, a.score, b.obj_id);
  });
  for (std::size_t c = 0; c < out.clusters.size(); ++c) {
    const std::size_t first = c * num_models;
    ClusterFit& top = fits[first];
    if (top.score < options_.min_score) continue;
    top.recognised = true;
    for (std::size_t i = first; i < first + num_models; ++i) {
      const ClusterFit& f = fits[i];
      if (!f.recognised && !options_.report_every_model) continue;
      // Scores must lie in (0, 1]; an unrecognised model's fit may have scored 0.
      result.estimates.push_back(
          {obs.scene_id, obs.im_id, f.obj_id, std::max(f.score, 1e-6), f.cam_from_obj, -1.0});
    }
    const cv::Point& px = out.cloud.pixels[static_cast<std::size_t>(out.clusters[c].front())];
    DebugPrimitive label;
    label.kind = DebugPrimitive::Kind::kText;
    label.points = {cv::Point2f(static_cast<float>(px.x), static_cast<float>(px.y))};
    label.text =
        "obj " + std::to_string(top.obj_id) + " score " + std::to_string(top.score).substr(0, 4);
    result.debug.push_back(std::move(label));
  }
  for (std::size_t c = 0; c < out.clusters.size(); ++c) {
    DebugPrimitive points;
    points.kind = DebugPrimitive::Kind::kPoints;
    points.colour = fits[c * num_models].recognised ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255);
    for (int i : out.clusters[c]) {
      const cv::Point& px = out.cloud.pixels[static_cast<std::size_t>(i)];
      points.points.emplace_back(static_cast<float>(px.x), static_cast<float>(px.y));
    }
    result.debug.push_back(std::move(points));
  }
  FinishResult(&result);
  out.fits = std::move(fits);
  return out;
}

namespace {

const OptionBinder<DepthIcpOptions>& Binder() {
  using O = DepthIcpOptions;
  static const OptionBinder<O> binder = [] {
    OptionBinder<O> b;
    BindObjectClusterOptions<O>(
        b, [](O& o) -> ObjectClusterOptions& { return o.clusters; },
        "find the table; keep the points above it; start upright on it")
        .Bool("point_to_plane", "point-to-plane ICP (false: point-to-point)",
              [](O& o) -> bool& { return o.point_to_plane; })
        .Bool("report_every_model", "write every model's fit of a recognised cluster",
              [](O& o) -> bool& { return o.report_every_model; })
        .Bool("use_oracle_ideal_depth",
              "read the ORACLE ideal depth instead of the sensor's (the oracle row only)",
              [](O& o) -> bool& { return o.use_oracle_ideal_depth; })
        .Double("model_sample_spacing_m", 0.0005, 0.1,
                "spacing of the model surface samples (ICP target, depth check), m",
                [](O& o) -> double& { return o.model_sample_spacing_m; })
        .Int("num_yaw_starts", 1, 360, "upright ICP starts per cluster and model, evenly in yaw",
             [](O& o) -> int& { return o.num_yaw_starts; })
        .Int("coarse_points", 10, 10000000, "cluster points aligned from each start",
             [](O& o) -> int& { return o.coarse_points; })
        .Int("max_icp_points", 10, 10000000, "cluster points of the best start's refinement",
             [](O& o) -> int& { return o.max_icp_points; })
        .Int("icp_iterations", 1, 1000, "ICP iterations of the refinement (starts: half)",
             [](O& o) -> int& { return o.icp_iterations; })
        .Double("max_correspondence_m", 0.0001, 1.0, "first ICP correspondence distance, m",
                [](O& o) -> double& { return o.max_correspondence_m; })
        .Double("min_correspondence_m", 0.0001, 1.0,
                "final ICP correspondence distance and inlier distance of the fitness, m",
                [](O& o) -> double& { return o.min_correspondence_m; })
        .Double("agreement_tolerance_m", 0.0001, 1.0, "depth agreement tolerance of the support, m",
                [](O& o) -> double& { return o.agreement_tolerance_m; })
        .Double("min_score", 1e-9, 1.0, "recognition threshold on fitness x support",
                [](O& o) -> double& { return o.min_score; });
    return b;
  }();
  return binder;
}

}  // namespace

MethodEntry DepthIcpMethod() {
  MethodEntry m;
  m.info = {"depth_icp", "",
            "baseline: table plane, clusters of valid depth above it, upright multi-start "
            "point-to-plane ICP per model",
            MethodNeeds{.rgb = false, .depth = true}};
  m.options = Binder().Specs(DepthIcpOptions{});
  m.variants = {
      {"", "depth-only baseline: clusters above the table, ICP from upright yaw starts", {}, {}},
      {"no-plane",
       "depth_icp without the support plane: every valid point clustered, free 6DoF ICP",
       {{"use_support_plane", false}},
       {}},
      {"point-to-point",
       "depth_icp with point-to-point ICP (Besl & McKay) instead of point-to-plane",
       {{"point_to_plane", false}},
       {}},
      {"oracle-ideal-depth",
       "depth_icp on the ORACLE ideal depth (glass measured perfectly): a perfect depth "
       "completion, the upper bound of papers/002's ClearGrasp + DenseFusion family",
       {{"use_oracle_ideal_depth", true}},
       {.ideal_depth = true}},
  };
  m.factory = BoundFactory<DepthIcpEstimator>(Binder());
  return m;
}

}  // namespace glassbench::engine
