#pragma once
// unmeasurable_area: papers/003 ("An Object Classification Framework Based on Unmeasurable Area
// Patterns Found in 3D Range Images", specs/003.md) - classification of the objects in one depth
// image into non-transparent (opaque), partly transparent and transparent from the pattern of
// pixels without depth beside them.
//
// Per observation (section V, spec 2):
//  1. normals from depth and region growing on depth and normals (surface_segmentation.h, preset
//     SurfaceSegmentationOptions::Unmeasurable(f, b); `/depth-only-growing` drops the normal rule);
//  2. per cluster (not the background: more than background_fraction of the image) its left edge
//     u_le on the row v_c of its 2D centre (P(e|z) = 1 there, V-C; moved out over up to 3 valid
//     pixels of the edge's own depth that the growing left out: a measured departure, the Kinect
//     edge's fringe pixels have undefined normals and would stop every scan); it qualifies when,
//     scanning left past an invalid run of at most m/2 + 16 px, the first valid pixel lies farther
//     than z_le + d_thr (a background; else no decision: a crease, an occluder in front);
//  3. keys (V-D, the sign of the paper's "u_le + u_0" fixed): x_le = z_le (u_le - c_x) / f,
//     R1 = |(x_le, z_le)|, theta = atan2(x_le, z_le), background B = the median range of the next
//     5 valid pixels left of the run, R2 = |B| - R1;
//  4. g = the pixels without depth in the window u_le - m/2 <= u <= u_le + m/2,
//     v_c - n/2 <= v <= v_c + n/2 (m = n = window_px);
//  5. mu = g of the nearest neighbour of (R1 / 0.05 m, R2 / 0.05 m, theta / 5 deg) in the table
//     learned in advance (nanoflann k-d tree, exact), or the shadow formula (`/analytic-table`);
//     L = exp(-(g - mu)^2 / 2 sigma^2), sigma = sigma_rows * n (normalised Gaussian, eq. 1);
//  6. L >= e^-2 (|g - mu| <= 2 sigma): opaque, else partly transparent, at the cluster's 3D
//     centroid;
//  7. transparent candidates: the invalid pixels no shadow explains (spec 2.8; own: a row's invalid
//     run is explained when it lies left of a nearer surface and is no wider than the formula's
//     shadow + band + 2 px, or no wider than band + 2 px beside any depth jump), opened 2x and
//     closed 4x (3x3), components >= min_candidate_px off the image border whose lowest centre
//     pixel lies on the table: the largest plane facing up in the image (support_plane.h; own: at
//     the papers/003 rig the board is the largest plane, so it is removed and the next tried);
//     position = that pixel's ray met with the table plane.
// The output is pose-free Detections (label "opaque", "partly_transparent", "transparent").
//
// Frames: the observation's camera frame (OpenCV: x right, y down, z forward), metres; the
// projector is at +x of the camera (Kinect v1), so the shadow lies left of an object.

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/engine/pose_estimator.h"
#include "glassbench/engine/registry.h"
#include "glassbench/engine/surface_segmentation.h"

namespace glassbench::engine {

struct UnmeasurableOptions {
  // The window of g: m = n = window_px (V-D: "m is experimentally defined as same as n"); 24 px
  // (own; spec 2.5): wider than the largest shadow at the rig (9 + 4 px) and about the wooden
  // cube's height at the back row.
  int window_px = 24;
  // sigma of the Gaussian likelihood in window rows: sigma = sigma_rows * window_px px (own: 0.5,
  // about one pixel of shadow width per row, "experimentally defined" in the paper).
  double sigma_rows = 0.5;
  // The learned table (CSV written by LearnUnmeasurableTable; in a suite `{learn:NAME}`).
  // Required unless analytic_table.
  std::string table_path;
  // `/analytic-table`: mu = rows x min(w + band, m / 2) from the shadow formula
  // w = f b R2 / (R1 (R1 + R2) cos theta) instead of a learned table.
  bool analytic_table = false;
  // The projector-camera baseline the analytic table assumes, metres (Kinect v1: 0.075). The
  // focal length is the observation's fx.
  double baseline_m = 0.075;
  // Pixels lost on the far side of a disparity jump (half a 9 px correlation window, SENSORS.md).
  int band_px = 4;
  // The band is lost only beside a disparity jump larger than this, px (a structured-light
  // matcher bridges smaller steps; the simulator's jump_px, 1 px): a shadow w <= 1 px has no band.
  double band_min_jump_px = 1.0;
  // Bilateral smoothing before normals and growing (SurfaceSegmentationOptions, over the
  // preset's 0). A measured departure from spec 2.1: on the simulated Kinect depth (1/8 px
  // disparity steps, 3.5 mm at 1.1 m, over the 4 px of a k = 2 central difference) raw normals
  // scatter by more than the 20 deg rule between neighbours and the board fragments (the front-left
  // Fig. 12 frame: no segment on the wall at all, the largest segment 22k px); with a 5 px
  // bilateral filter (sigma 10 mm, 3 px) the wall is one segment of 164k px and the cube its own.
  int bilateral_diameter_px = 5;
  // Central-difference step k and the normal comparison offset (0: the preset's 2 and 2).
  int difference_step_px = 0;
  int normal_offset_px = 0;
  // Region growing: the normal rule (false: `/depth-only-growing`, depth continuity alone).
  bool use_normals = true;
  // `/both-sides`: the right edge is judged too (a cluster is opaque only when both sides agree);
  // the paper drops it because the right side shows the band alone whatever R2 (Fig. 6).
  bool both_sides = false;
  // `/learned-sigma`: sigma from the spread of the table's g near the key (the paper's future
  // work, "consider the variance of unmeasurable area"), floored at min_sigma_px.
  bool learned_sigma = false;
  double min_sigma_px = 2.0;
  // `/oracle-keys`: R1, R2, theta from the ideal depth (OracleInputs::depth_ideal) instead of the
  // sensor's. ORACLE: the row says so.
  bool oracle_keys = false;
  // Clusters smaller than this are dropped (own, spec 2.2), px.
  int min_cluster_px = 150;
  // A cluster larger than this fraction of the image is background (floor, board): not classified.
  double background_fraction = 0.10;
  // Scanning left from the edge: the longest invalid run crossed, beyond m / 2, px.
  int max_extra_run_px = 16;
  // Transparent candidates: the smallest component kept, px (own, spec 2.8).
  int min_candidate_px = 300;
  // Classify transparent candidates at all (false: opaque / partly transparent only).
  bool transparent_candidates = true;
  // `/box-bottom-candidates` (an improvement, named apart): the candidate's table point is the ray
  // under its centre column at its lowest row, not the centre column's lowest invalid pixel (the
  // simulated bottle keeps the floor's depth where its axis is seen straight through, so the
  // centre column's lowest invalid pixel lies above the base and its table point far behind it).
  bool candidate_box_bottom = false;
  // `/multiview` (section IV-C, VI; occupancy_grid.h): a camera sequence fused into the log-odds
  // grid over the point nearest every camera's axis, with the revision rule (a partly transparent
  // cluster turns opaque when later views make the voxels behind its unexplained invalid pixels
  // opaque, P > 0.7, in at least half of them); the last view gets the transparent region as a
  // detection. occupancy_dir: where SCENE.ply and SCENE.json are written ("" = nowhere; in a
  // suite "{occupancy}", the run's occupancy/LABEL).
  bool multiview = false;
  std::string occupancy_dir;
  double voxel_m = 0.005;
  int min_candidate_views = 3;

  bool IsValid(std::string* error) const;
};

// ---- the table ----------------------------------------------------------------------------------

// One entry of the table learned in advance (V-A): the keys of one qualifying edge and the
// unmeasured pixel counts of its windows.
struct ShadowEntry {
  double r1_m = 0.0;       // camera to the edge
  double r2_m = 0.0;       // edge to the background
  double theta_deg = 0.0;  // the edge's line of sight off the optical axis (+: right)
  double g_left_px = 0.0;
  double g_right_px = 0.0;  // NaN when the right edge did not qualify
  // The spread of g_left / g_right among the entries of the same key cell (learned sigma), px;
  // NaN when not computed.
  double sigma_left_px = std::numeric_limits<double>::quiet_NaN();
  double sigma_right_px = std::numeric_limits<double>::quiet_NaN();
};

// The key scaling of the nearest-neighbour search (spec 2.6, own): R1 / 0.05 m, R2 / 0.05 m,
// theta / 5 deg.
Eigen::Vector3d ScaledKey(double r1_m, double r2_m, double theta_deg);

// The table and its exact k-d tree (nanoflann). Copyable by shared ownership of the tree.
class ShadowTable {
 public:
  ShadowTable() = default;
  // Builds the tree. Throws Error for an empty table or a non-finite key.
  ShadowTable(std::vector<ShadowEntry> entries, int window_px);

  int window_px() const { return window_px_; }
  const std::vector<ShadowEntry>& entries() const { return entries_; }
  bool empty() const { return entries_.empty(); }
  // The nearest entry of the scaled keys (exact). Precondition: !empty().
  const ShadowEntry& Nearest(double r1_m, double r2_m, double theta_deg) const;
  // The nearest entry that has a right-side value; nullptr when none has.
  const ShadowEntry* NearestRight(double r1_m, double r2_m, double theta_deg) const;

  // CSV: "# window_px=N" then header r1_m,r2_m,theta_deg,g_left_px,g_right_px,sigma_left_px,
  // sigma_right_px (empty = NaN). Written atomically.
  void Save(const std::filesystem::path& path) const;
  // Throws Error naming FILE:LINE for a malformed file.
  static ShadowTable Load(const std::filesystem::path& path);

  struct Tree;  // the k-d tree (nanoflann stays out of this header)

 private:
  std::vector<ShadowEntry> entries_;
  int window_px_ = 0;
  std::shared_ptr<const Tree> tree_, right_tree_;
};

// The projector shadow's width, px: f b R2 / (R1 (R1 + R2) cos theta) (SENSORS.md), >= 0.
double AnalyticShadowWidthPx(double f_px, double baseline_m, double r1_m, double r2_m,
                             double theta_deg);

// ---- one image ----------------------------------------------------------------------------------

// One cluster's left (or right) edge measurement.
struct EdgeMeasurement {
  bool qualifies = false;  // a background lies beyond the edge (else no decision)
  int u_edge = -1;         // px, on row v_c
  double r1_m = 0.0, r2_m = 0.0, theta_deg = 0.0;
  int g_px = 0;     // unmeasured pixels in the window
  int rows_px = 0;  // window rows the cluster occupies
  double z_edge_m = 0.0;
};

struct ClusterMeasurement {
  int segment = 0;  // index in SurfaceSegmentation::segments
  int v_c = 0;      // row of the cluster's 2D centre
  bool background = false;
  EdgeMeasurement left, right;
  Eigen::Vector3d centroid_in_cam = Eigen::Vector3d::Zero();  // x_c: 3D centroid, metres
  int area_px = 0;
};

// The region growing the method runs: the preset SurfaceSegmentationOptions::Unmeasurable(fx,
// baseline_m) with the method's min_cluster_px, bilateral_diameter_px and (use_normals false) no
// normal rule.
SurfaceSegmentationOptions UnmeasurableGrowingOptions(const UnmeasurableOptions& options,
                                                      const datasets::CameraIntrinsics& camera);

// The largest |z_p - z_q| of the region growing at depth z (the preset's rule), metres.
double DepthThreshold(const SurfaceSegmentationOptions& options, double z_m);

// Steps 2-4 for every segment of `seg` (ordered as seg.segments). `depth` is the sensor depth (the
// unmeasured pixels and the scan); `key_depth` the depth keys are read from (the same, or the
// ideal depth of `/oracle-keys`).
std::vector<ClusterMeasurement> MeasureClusters(const cv::Mat& depth, const cv::Mat& key_depth,
                                                const datasets::CameraIntrinsics& camera,
                                                const SurfaceSegmentation& seg,
                                                const SurfaceSegmentationOptions& growing,
                                                const UnmeasurableOptions& options);

// Learning (V-A, spec 3): the table rows of one observation of a known opaque set-up (the test-time
// code's measurements of every qualifying left edge; g_right where the right edge qualifies too).
std::vector<ShadowEntry> LearnShadowEntries(const datasets::Observation& observation,
                                            const UnmeasurableOptions& options);
// The table of many observations, with the per-cell spread of g (learned sigma): cells of one
// scaled-key unit. Throws Error when no observation gave an entry.
ShadowTable LearnShadowTable(const std::vector<datasets::Observation>& observations,
                             const UnmeasurableOptions& options);

class UnmeasurableAreaEstimator : public PoseEstimator {
 public:
  UnmeasurableAreaEstimator(std::string name, UnmeasurableOptions options);
  std::string_view Name() const override { return name_; }
  void Train(const TrainingData& data) override;
  EstimationResult Estimate(const datasets::Observation& observation,
                            const OracleInputs& oracle = {}) const override;
  // `/multiview`: the grid over the sequence (else every view alone).
  std::vector<EstimationResult> EstimateSequence(
      const std::vector<datasets::Observation>& views,
      const std::vector<OracleInputs>& oracle) const override;

  // One view's analysis: the result, the cleaned candidate mask (CV_8UC1) and the windows of its
  // partly transparent detections (for the revision rule).
  struct PartlyWindow {
    std::size_t detection = 0;
    cv::Rect window;
    double z_edge_m = 0.0;
  };
  EstimationResult Analyse(const datasets::Observation& observation, const OracleInputs& oracle,
                           cv::Mat* candidates, std::vector<PartlyWindow>* partly) const;

  const UnmeasurableOptions& options() const { return options_; }

 private:
  std::string name_;
  UnmeasurableOptions options_;
  ShadowTable table_;
  bool trained_ = false;
};

MethodEntry UnmeasurableAreaMethod();

}  // namespace glassbench::engine
