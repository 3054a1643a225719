#pragma once
// depth_icp: the classical depth-only baseline every depth-based pipeline starts from (and the one
// that fails on glass, which has no valid depth). Per observation:
//  1. the support plane (table) by RANSAC (support_plane.h);
//  2. the valid-depth points (every stride_px-th pixel) in a height band above the plane and inside
//     the table's hull, split into objects by connected components on the pixel grid
//     (object_clusters.h);
//  3. per cluster and trained model, starts upright on the plane (the model's up axis along the
//     plane normal, its base point on the plane under the cluster's centroid, shifted away from
//     the camera by half the model's radius since only the front is seen) at num_yaw_starts yaws;
//     each start is aligned by ICP on a subsample of the cluster (icp.h; point-to-plane, the
//     model's back faces never matched), the best start is refined on an even subsample of the
//     cluster (max_icp_points);
//  4. a fit's score is fitness x support: the fraction of the cluster's points within
//     min_correspondence_m of the model's visible surface, times the fraction of the model's
//     visible surface that the depth confirms (depth_agreement.h; a model larger than the object
//     sees the table through itself). A cluster is recognised as the model of the best score when
//     it reaches min_score. A model smaller than the cluster (its diameter shorter than the
//     cluster's reach from its centroid) is not fitted, except with report_every_model.
// Without the plane ("depth_icp/no-plane") every valid point is clustered, the starts are upright
// along the camera's -y axis at the cluster centroid, and ICP is free 6DoF: the table joins the
// objects touching it, which is what the ablation shows.
//
// Frames: poses are cam_from_obj (camera frame of the observation, metres).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/engine/icp.h"
#include "glassbench/engine/object_clusters.h"
#include "glassbench/engine/point_cloud.h"
#include "glassbench/engine/pose_estimator.h"
#include "glassbench/engine/registry.h"

namespace glassbench::engine {

struct DepthIcpOptions {
  // The table, the object points above it and their clusters (object_clusters.h). Without the
  // plane ("/no-plane") every valid point is clustered.
  ObjectClusterOptions clusters;
  // Spacing of the surface samples of each model (points with face normals) that ICP matches and
  // the depth agreement checks, metres: one sample per spacing x spacing of surface (a 19 x 7 x
  // 28 cm box gets 10.7k). 4 mm puts a sample within 2.8 mm of every surface point, inside
  // min_correspondence_m, so that a correct fit explains all its points.
  double model_sample_spacing_m = 0.004;
  // Yaw starts about the plane normal, evenly spaced over 360 degrees. 8 (45 degrees apart): ICP
  // converges from about 25 degrees off.
  int num_yaw_starts = 8;
  // Cluster points used by the ICP of each start (evenly subsampled), and by the final refinement
  // of the best start. 300 / 2000: the starts only need to find the basin.
  int coarse_points = 300;
  int max_icp_points = 2000;
  // ICP of every start and of the refinement (icp.h, IcpOptions): iterations of the refinement
  // (the starts run half as many), the first and the final correspondence distances, metres (the
  // refinement starts from min(max, 2 min)), and the metric: point-to-plane (Chen & Medioni), or
  // point-to-point (Besl & McKay) for the "/point-to-point" row. 30 iterations, 2 cm (the offset
  // of a visible-surface centroid from an object's axis), 5 mm (twice a Kinect's noise at 1 m).
  int icp_iterations = 30;
  double max_correspondence_m = 0.02;
  double min_correspondence_m = 0.005;
  bool point_to_plane = true;
  // Depth agreement tolerance, metres (depth_agreement.h): 1 cm takes in a Kinect's noise at 1.5 m.
  double agreement_tolerance_m = 0.01;
  // Recognition threshold on the score fitness x support in [0, 1]: a cluster whose best model
  // scores below it is explained by no model. 0.5: a correct fit scores 0.8-1.0, a wrong model
  // well under 0.5 on the library objects.
  double min_score = 0.5;
  // Write an estimate for every model fitted to a recognised cluster, not only the recognised one
  // (their scores keep the recognised one first), so that recognition and the pose accuracy of
  // each model given its identity can both be scored. False: one estimate per recognised cluster.
  bool report_every_model = false;
  // Read OracleInputs::depth_ideal (the true depth, glass included) instead of the sensor's: a
  // perfect depth completion, the upper bound of the depth-completion family (ClearGrasp +
  // DenseFusion, papers/002 Table 1). Only the "/oracle-ideal-depth" row declares that input.
  bool use_oracle_ideal_depth = false;

  bool IsValid(std::string* error) const;
  // The ICP options of the refinement that these fields give.
  IcpOptions Icp() const;
};

// One fit of one model to one cluster.
struct ClusterFit {
  int cluster_index = -1;
  int obj_id = 0;
  datasets::Rigid3d cam_from_obj;
  double fitness = 0.0;  // fraction of the cluster's points explained by the model
  double support = 0.0;  // fraction of the model's checkable visible surface confirmed by depth
  double rms_m = 0.0;    // point-to-plane RMS of the explained points
  double score = 0.0;    // fitness x support
  bool recognised = false;
};

struct DepthIcpResult {
  EstimationResult result;
  std::vector<std::vector<int>> clusters;  // indices into `cloud`
  PointCloud cloud;                        // the observation's grid cloud (camera frame)
  std::vector<ClusterFit> fits;            // sorted by (cluster, score desc, obj_id)
};

class DepthIcpEstimator final : public PoseEstimator {
 public:
  // Throws Error naming the field for invalid options.
  DepthIcpEstimator(std::string name, const DepthIcpOptions& options);
  ~DepthIcpEstimator() override;

  std::string_view Name() const override { return name_; }
  void Train(const TrainingData& data) override;
  EstimationResult Estimate(const datasets::Observation& observation,
                            const OracleInputs& oracle = {}) const override;
  DepthIcpResult EstimateWithFits(const datasets::Observation& observation) const;
  // The same with the oracle's ideal depth in place of the sensor's when use_oracle_ideal_depth.
  DepthIcpResult EstimateWithFits(const datasets::Observation& observation,
                                  const OracleInputs& oracle) const;

  const DepthIcpOptions& options() const { return options_; }

 private:
  struct Model;
  std::string name_;
  DepthIcpOptions options_;
  std::vector<std::unique_ptr<Model>> models_;
};

// The registry entry of depth_icp and its rows (no-plane, point-to-point, oracle-ideal-depth).
MethodEntry DepthIcpMethod();

}  // namespace glassbench::engine
