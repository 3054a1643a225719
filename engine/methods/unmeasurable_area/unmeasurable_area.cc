#include "methods/unmeasurable_area/unmeasurable_area.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <nanoflann.hpp>
#include <opencv2/imgproc.hpp>

#include <nlohmann/json.hpp>
#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/csv.h"
#include "glassbench/datasets/error.h"
#include "glassbench/engine/support_plane.h"
#include "methods/unmeasurable_area/occupancy_grid.h"

namespace glassbench::engine {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
constexpr double kKeyRange = 0.05;  // m per scaled key unit
constexpr double kKeyAngle = 5.0;   // deg per scaled key unit
constexpr int kBackgroundSamples = 5;
constexpr int kFringePx = 3;

float At(const cv::Mat& depth, int v, int u) {
  const float z = depth.at<float>(v, u);
  return std::isfinite(z) && z > 0.0f ? z : 0.0f;
}

struct KeyCloud {
  std::vector<Eigen::Vector3d> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return points[i][static_cast<int>(d)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KeyTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, KeyCloud>,
                                                    KeyCloud, 3, std::size_t>;

}  // namespace

// ---- options ------------------------------------------------------------------------------------

bool UnmeasurableOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { return FailValidation(error, m); };
  if (window_px < 2 || window_px % 2 != 0)
    return fail("window_px must be an even number >= 2 (got " + std::to_string(window_px) + ")");
  if (!(sigma_rows > 0.0)) return fail("sigma_rows must be > 0");
  if (!(baseline_m > 0.0)) return fail("baseline_m must be > 0");
  if (band_px < 0) return fail("band_px must be >= 0");
  if (!(min_sigma_px > 0.0)) return fail("min_sigma_px must be > 0");
  if (min_cluster_px < 1) return fail("min_cluster_px must be >= 1");
  if (!(background_fraction > 0.0 && background_fraction <= 1.0))
    return fail("background_fraction must lie in (0, 1]");
  if (max_extra_run_px < 0) return fail("max_extra_run_px must be >= 0");
  if (min_candidate_px < 1) return fail("min_candidate_px must be >= 1");
  return true;
}

// ---- table --------------------------------------------------------------------------------------

Eigen::Vector3d ScaledKey(double r1_m, double r2_m, double theta_deg) {
  return {r1_m / kKeyRange, r2_m / kKeyRange, theta_deg / kKeyAngle};
}

struct ShadowTable::Tree {
  KeyCloud cloud;
  std::vector<std::size_t> index;  // cloud point -> entry
  std::unique_ptr<KeyTree> tree;
};

namespace {
std::shared_ptr<const ShadowTable::Tree> BuildTree(const std::vector<ShadowEntry>& entries,
                                                   bool right) {
  auto t = std::make_shared<ShadowTable::Tree>();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (right && !std::isfinite(entries[i].g_right_px)) continue;
    t->cloud.points.push_back(ScaledKey(entries[i].r1_m, entries[i].r2_m, entries[i].theta_deg));
    t->index.push_back(i);
  }
  if (t->cloud.points.empty()) return nullptr;
  t->tree = std::make_unique<KeyTree>(3, t->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  t->tree->buildIndex();
  return t;
}

std::size_t NearestIn(const ShadowTable::Tree& t, double r1, double r2, double theta) {
  const Eigen::Vector3d q = ScaledKey(r1, r2, theta);
  std::size_t index = 0;
  double d2 = 0.0;
  t.tree->knnSearch(q.data(), 1, &index, &d2);
  return t.index[index];
}
}  // namespace

ShadowTable::ShadowTable(std::vector<ShadowEntry> entries, int window_px)
    : entries_(std::move(entries)), window_px_(window_px) {
  if (entries_.empty()) throw Error("ShadowTable", "the table has no entries");
  for (const ShadowEntry& e : entries_) {
    if (!std::isfinite(e.r1_m) || !std::isfinite(e.r2_m) || !std::isfinite(e.theta_deg) ||
        !std::isfinite(e.g_left_px))
      throw Error("ShadowTable", "an entry has a non-finite key or g_left");
  }
  tree_ = BuildTree(entries_, false);
  right_tree_ = BuildTree(entries_, true);
}

const ShadowEntry& ShadowTable::Nearest(double r1_m, double r2_m, double theta_deg) const {
  GB_CHECK(tree_ != nullptr);
  return entries_[NearestIn(*tree_, r1_m, r2_m, theta_deg)];
}

const ShadowEntry* ShadowTable::NearestRight(double r1_m, double r2_m, double theta_deg) const {
  if (!right_tree_) return nullptr;
  return &entries_[NearestIn(*right_tree_, r1_m, r2_m, theta_deg)];
}

namespace {
const char* kTableHeader =
    "r1_m,r2_m,theta_deg,window_px,g_left_px,g_right_px,sigma_left_px,sigma_right_px";
std::string Opt(double v) { return std::isfinite(v) ? datasets::NumberText(v) : ""; }
}  // namespace

void ShadowTable::Save(const std::filesystem::path& path) const {
  std::ostringstream text;
  text << kTableHeader << "\n";
  for (const ShadowEntry& e : entries_) {
    text << datasets::NumberText(e.r1_m) << "," << datasets::NumberText(e.r2_m) << ","
         << datasets::NumberText(e.theta_deg) << "," << window_px_ << ","
         << datasets::NumberText(e.g_left_px) << "," << Opt(e.g_right_px) << ","
         << Opt(e.sigma_left_px) << "," << Opt(e.sigma_right_px) << "\n";
  }
  datasets::WriteFileAtomically(path, text.str());
}

ShadowTable ShadowTable::Load(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    throw Error(path.string(), "no such table file (the learn stage writes it)");
  datasets::CsvReader reader(path, {{kTableHeader}, false});
  datasets::CsvRow row;
  std::vector<ShadowEntry> entries;
  int window = -1;
  auto optional = [&](const std::string& text, const char* field) {
    return text.empty() ? kNaN : datasets::ParseCsvNonNegative(text, row.where, field);
  };
  while (reader.Next(&row)) {
    datasets::CheckCsvFieldCount(row, 8, kTableHeader);
    ShadowEntry e;
    e.r1_m = datasets::ParseCsvNonNegative(row.fields[0], row.where, "r1_m");
    e.r2_m = datasets::ParseCsvDouble(row.fields[1], row.where, "r2_m");
    e.theta_deg = datasets::ParseCsvDouble(row.fields[2], row.where, "theta_deg");
    const int w = datasets::ParseCsvInt(row.fields[3], row.where, "window_px");
    if (window >= 0 && w != window)
      throw Error(row.where, "field window_px: " + std::to_string(w) + " differs from line 2's " +
                                 std::to_string(window));
    window = w;
    e.g_left_px = datasets::ParseCsvNonNegative(row.fields[4], row.where, "g_left_px");
    e.g_right_px = optional(row.fields[5], "g_right_px");
    e.sigma_left_px = optional(row.fields[6], "sigma_left_px");
    e.sigma_right_px = optional(row.fields[7], "sigma_right_px");
    entries.push_back(e);
  }
  if (entries.empty()) throw Error(path.string(), "the table has no entries");
  return ShadowTable(std::move(entries), window);
}

double AnalyticShadowWidthPx(double f_px, double baseline_m, double r1_m, double r2_m,
                             double theta_deg) {
  if (r1_m <= 0.0 || r2_m <= 0.0) return 0.0;
  return f_px * baseline_m * r2_m / (r1_m * (r1_m + r2_m) * std::cos(theta_deg * kPi / 180.0));
}

// ---- measurements -------------------------------------------------------------------------------

double DepthThreshold(const SurfaceSegmentationOptions& o, double z_m) {
  return std::max(
      {o.depth_jump_min_m, o.depth_jump_relative * z_m, o.depth_jump_per_m2 * z_m * z_m});
}

namespace {

// The edge of `label` on row v (leftmost when dir = -1, rightmost when +1), and its measurement.
EdgeMeasurement MeasureEdge(const cv::Mat& depth, const cv::Mat& key_depth,
                            const datasets::CameraIntrinsics& camera, const cv::Mat& labels,
                            int label, int v_c, int dir, const SurfaceSegmentationOptions& growing,
                            const UnmeasurableOptions& options) {
  EdgeMeasurement m;
  const int width = depth.cols, height = depth.rows;
  const int* row = labels.ptr<int>(v_c);
  int u_edge = -1;
  if (dir < 0) {
    for (int u = 0; u < width && u_edge < 0; ++u)
      if (row[u] == label) u_edge = u;
  } else {
    for (int u = width - 1; u >= 0 && u_edge < 0; --u)
      if (row[u] == label) u_edge = u;
  }
  if (u_edge < 0) return m;
  m.u_edge = u_edge;
  const double z_edge = At(key_depth, v_c, u_edge);
  const double z_edge_sensor = At(depth, v_c, u_edge);
  if (z_edge <= 0.0 || z_edge_sensor <= 0.0) return m;
  m.z_edge_m = z_edge;
  const int half = options.window_px / 2;
  // Scan outwards past an invalid run of at most m/2 + extra px to the first valid pixel.
  const int max_run = half + options.max_extra_run_px;
  // The surface's own fringe: up to kFringePx valid pixels of the edge's depth that the growing
  // left out (their normals undefined); the edge is the outermost of them.
  const double thr_edge = DepthThreshold(growing, z_edge_sensor);
  for (int k = 0; k < kFringePx; ++k) {
    const int next = u_edge + dir;
    if (next < 0 || next >= width) break;
    const double z = At(depth, v_c, next);
    if (z <= 0.0 || std::abs(z - z_edge_sensor) > thr_edge) break;
    u_edge = next;
  }
  m.u_edge = u_edge;
  int u = u_edge + dir, run = 0;
  while (u >= 0 && u < width && At(depth, v_c, u) <= 0.0f && run <= max_run) {
    u += dir;
    ++run;
  }
  if (u < 0 || u >= width || run > max_run) return m;
  const double z_first = At(depth, v_c, u);
  if (!(z_first > z_edge_sensor + thr_edge)) return m;
  // The background: the median range of the next valid pixels beyond the run (key depth).
  std::vector<double> ranges;
  for (int k = u; k >= 0 && k < width && static_cast<int>(ranges.size()) < kBackgroundSamples;
       k += dir) {
    const double z = At(key_depth, v_c, k);
    if (z <= 0.0) continue;
    const double x = z * (k - camera.cx) / camera.fx;
    ranges.push_back(std::hypot(x, z));
  }
  if (ranges.empty()) return m;
  std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
  const double range_b = ranges[ranges.size() / 2];
  const double x_edge = z_edge * (u_edge - camera.cx) / camera.fx;
  m.r1_m = std::hypot(x_edge, z_edge);
  m.theta_deg = std::atan2(x_edge, z_edge) * 180.0 / kPi;
  m.r2_m = range_b - m.r1_m;
  if (!(m.r2_m > 0.0)) return m;
  // g: the window around the edge; rows: the window rows the cluster occupies.
  for (int v = std::max(0, v_c - half); v <= std::min(height - 1, v_c + half); ++v) {
    const int* lrow = labels.ptr<int>(v);
    bool occupied = false;
    for (int uu = std::max(0, u_edge - half); uu <= std::min(width - 1, u_edge + half); ++uu) {
      if (At(depth, v, uu) <= 0.0f) ++m.g_px;
      if (lrow[uu] == label) occupied = true;
    }
    if (occupied) ++m.rows_px;
  }
  m.qualifies = true;
  return m;
}

}  // namespace

SurfaceSegmentationOptions UnmeasurableGrowingOptions(const UnmeasurableOptions& options,
                                                      const datasets::CameraIntrinsics& camera) {
  SurfaceSegmentationOptions g =
      SurfaceSegmentationOptions::Unmeasurable(camera.fx, options.baseline_m);
  g.min_segment_px = options.min_cluster_px;
  g.bilateral_diameter_px = options.bilateral_diameter_px;
  if (options.difference_step_px > 0) g.difference_step_px = options.difference_step_px;
  if (options.normal_offset_px > 0) g.normal_offset_px = options.normal_offset_px;
  if (!options.use_normals) g.max_normal_angle_deg = 180.0;
  return g;
}

std::vector<ClusterMeasurement> MeasureClusters(const cv::Mat& depth, const cv::Mat& key_depth,
                                                const datasets::CameraIntrinsics& camera,
                                                const SurfaceSegmentation& seg,
                                                const SurfaceSegmentationOptions& growing,
                                                const UnmeasurableOptions& options) {
  std::vector<ClusterMeasurement> out;
  const double image_px = static_cast<double>(depth.rows) * depth.cols;
  for (std::size_t i = 0; i < seg.segments.size(); ++i) {
    const SurfaceSegment& s = seg.segments[i];
    ClusterMeasurement c;
    c.segment = static_cast<int>(i);
    c.area_px = s.area_px;
    c.v_c = std::clamp(static_cast<int>(std::lround(s.centroid_px.y)), 0, depth.rows - 1);
    c.background = s.area_px > options.background_fraction * image_px;
    // x_c: the mean of the cluster's points.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int v = s.box.y; v < s.box.y + s.box.height; ++v) {
      const int* lrow = seg.labels.ptr<int>(v);
      const cv::Vec3f* prow = seg.points.ptr<cv::Vec3f>(v);
      for (int u = s.box.x; u < s.box.x + s.box.width; ++u) {
        if (lrow[u] != s.label || !std::isfinite(prow[u][2])) continue;
        sum += Eigen::Vector3d(prow[u][0], prow[u][1], prow[u][2]);
        ++n;
      }
    }
    if (n > 0) c.centroid_in_cam = sum / n;
    if (!c.background) {
      c.left =
          MeasureEdge(depth, key_depth, camera, seg.labels, s.label, c.v_c, -1, growing, options);
      c.right =
          MeasureEdge(depth, key_depth, camera, seg.labels, s.label, c.v_c, +1, growing, options);
    }
    out.push_back(c);
  }
  return out;
}

// ---- learning -----------------------------------------------------------------------------------

std::vector<ShadowEntry> LearnShadowEntries(const datasets::Observation& observation,
                                            const UnmeasurableOptions& options) {
  const SurfaceSegmentationOptions growing =
      UnmeasurableGrowingOptions(options, observation.intrinsics);
  const SurfaceSegmentation seg =
      SegmentSurfaces(observation.depth, observation.intrinsics, growing);
  std::vector<ShadowEntry> entries;
  for (const ClusterMeasurement& c : MeasureClusters(
           observation.depth, observation.depth, observation.intrinsics, seg, growing, options)) {
    if (c.background || !c.left.qualifies) continue;
    ShadowEntry e;
    e.r1_m = c.left.r1_m;
    e.r2_m = c.left.r2_m;
    e.theta_deg = c.left.theta_deg;
    e.g_left_px = c.left.g_px;
    e.g_right_px = c.right.qualifies ? c.right.g_px : kNaN;
    entries.push_back(e);
  }
  return entries;
}

ShadowTable LearnShadowTable(const std::vector<datasets::Observation>& observations,
                             const UnmeasurableOptions& options) {
  std::vector<ShadowEntry> entries;
  for (const datasets::Observation& o : observations) {
    std::vector<ShadowEntry> more = LearnShadowEntries(o, options);
    entries.insert(entries.end(), more.begin(), more.end());
  }
  if (entries.empty())
    throw Error("unmeasurable_area learning",
                "no qualifying edge in " + std::to_string(observations.size()) +
                    " observations (an opaque object in front of a background is needed)");
  // The spread of g per key cell (one scaled unit), for `/learned-sigma`.
  using Cell = std::tuple<long, long, long>;
  std::map<Cell, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Eigen::Vector3d k = ScaledKey(entries[i].r1_m, entries[i].r2_m, entries[i].theta_deg);
    cells[{std::lround(std::floor(k[0])), std::lround(std::floor(k[1])),
           std::lround(std::floor(k[2]))}]
        .push_back(i);
  }
  auto spread = [&](const std::vector<std::size_t>& members, bool right) {
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (std::size_t i : members) {
      const double g = right ? entries[i].g_right_px : entries[i].g_left_px;
      if (!std::isfinite(g)) continue;
      sum += g;
      sum2 += g * g;
      ++n;
    }
    if (n < 2) return kNaN;
    const double mean = sum / n;
    return std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1)));
  };
  for (const auto& [cell, members] : cells) {
    const double sl = spread(members, false), sr = spread(members, true);
    for (std::size_t i : members) {
      entries[i].sigma_left_px = sl;
      entries[i].sigma_right_px = sr;
    }
  }
  return ShadowTable(std::move(entries), options.window_px);
}

// ---- the estimator ------------------------------------------------------------------------------

UnmeasurableAreaEstimator::UnmeasurableAreaEstimator(std::string name, UnmeasurableOptions options)
    : name_(std::move(name)), options_(std::move(options)) {
  RequireValid(options_, name_ + " options");
}

void UnmeasurableAreaEstimator::Train(const TrainingData&) {
  // The method knows no object model: it learns only the shadow table (in advance, from the
  // learning scenes).
  if (!options_.analytic_table) {
    if (options_.table_path.empty()) {
      throw Error(name_ + ".table",
                  "missing: give the learned table (a suite's learn stage: table: "
                  "\"{learn:NAME}\"), or use unmeasurable_area/analytic-table");
    }
    table_ = ShadowTable::Load(options_.table_path);
    if (table_.window_px() != options_.window_px) {
      throw Error(options_.table_path,
                  "the table was learned with window_px " + std::to_string(table_.window_px()) +
                      ", the method uses " + std::to_string(options_.window_px));
    }
  }
  trained_ = true;
}

namespace {

struct Expectation {
  double mu = 0.0, sigma = 0.0;
};

// The table: the largest plane whose normal points up in the image (n_y < -0.5, camera y down). At
// papers/003's rig the board facing the camera is the largest plane (FindSupportPlane's first
// answer); its pixels are removed and the next plane tried, up to three planes (own).
std::optional<SupportPlane> FindTable(const cv::Mat& depth,
                                      const datasets::CameraIntrinsics& camera) {
  cv::Mat rest = depth.clone();
  for (int attempt = 0; attempt < 3; ++attempt) {
    std::optional<SupportPlane> plane = FindSupportPlane(rest, camera, SupportPlaneOptions{});
    if (!plane) return std::nullopt;
    if (plane->plane.normal.y() < -0.5) return plane;
    const double tolerance = SupportPlaneOptions{}.ransac.inlier_threshold_m;
    for (int v = 0; v < rest.rows; ++v) {
      float* row = rest.ptr<float>(v);
      for (int u = 0; u < rest.cols; ++u) {
        if (!(row[u] > 0.0f)) continue;
        const Eigen::Vector3d p((u - camera.cx) / camera.fx * row[u],
                                (v - camera.cy) / camera.fy * row[u], row[u]);
        if (std::abs(plane->plane.SignedDistance(p)) < tolerance) row[u] = 0.0f;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

EstimationResult UnmeasurableAreaEstimator::Estimate(const datasets::Observation& observation,
                                                     const OracleInputs& oracle) const {
  return Analyse(observation, oracle, nullptr, nullptr);
}

EstimationResult UnmeasurableAreaEstimator::Analyse(const datasets::Observation& observation,
                                                    const OracleInputs& oracle,
                                                    cv::Mat* candidate_mask,
                                                    std::vector<PartlyWindow>* partly) const {
  if (!trained_) throw Error(name_, "Estimate before Train");
  RequireValid(observation.intrinsics, name_ + " observation intrinsics");
  EstimationResult result;
  const datasets::CameraIntrinsics& camera = observation.intrinsics;
  const cv::Mat& depth = observation.depth;
  cv::Mat key_depth = depth;
  if (options_.oracle_keys) {
    if (!oracle.provided || oracle.depth_ideal.empty())
      throw Error(name_, "the oracle row needs OracleInputs::depth_ideal");
    key_depth = oracle.depth_ideal;
  }
  const SurfaceSegmentationOptions growing = UnmeasurableGrowingOptions(options_, camera);
  SurfaceSegmentation seg;
  {
    StageTimer t(&result.stage_times, "region_growing");
    seg = SegmentSurfaces(
        depth, camera, growing,
        observation.depth_ignore_mask.empty() ? cv::Mat() : (observation.depth_ignore_mask == 0));
  }
  std::vector<ClusterMeasurement> clusters;
  {
    StageTimer t(&result.stage_times, "edges");
    clusters = MeasureClusters(depth, key_depth, camera, seg, growing, options_);
  }
  const double n = options_.window_px;
  const double sigma_fixed = options_.sigma_rows * n;
  auto expect = [&](const EdgeMeasurement& e, bool right) -> std::optional<Expectation> {
    Expectation x;
    x.sigma = sigma_fixed;
    if (options_.analytic_table) {
      const double w = right ? 0.0
                             : AnalyticShadowWidthPx(camera.fx, options_.baseline_m, e.r1_m, e.r2_m,
                                                     e.theta_deg);
      // The band only beside a disparity jump (w is the jump) of more than band_min_jump_px.
      const double band = w > options_.band_min_jump_px ? options_.band_px : 0.0;
      x.mu = e.rows_px * std::min(w + band, n / 2);
      return x;
    }
    const ShadowEntry* entry = right ? table_.NearestRight(e.r1_m, e.r2_m, e.theta_deg)
                                     : &table_.Nearest(e.r1_m, e.r2_m, e.theta_deg);
    if (entry == nullptr) return std::nullopt;
    x.mu = right ? entry->g_right_px : entry->g_left_px;
    if (options_.learned_sigma) {
      const double s = right ? entry->sigma_right_px : entry->sigma_left_px;
      x.sigma = std::max(options_.min_sigma_px, std::isfinite(s) ? s : sigma_fixed);
    }
    return x;
  };
  {
    StageTimer t(&result.stage_times, "classification");
    for (const ClusterMeasurement& c : clusters) {
      if (c.background || !c.left.qualifies) continue;
      const std::optional<Expectation> left = expect(c.left, false);
      if (!left) continue;
      double likelihood = std::exp(-(c.left.g_px - left->mu) * (c.left.g_px - left->mu) /
                                   (2.0 * left->sigma * left->sigma));
      if (options_.both_sides && c.right.qualifies) {
        if (const std::optional<Expectation> right = expect(c.right, true)) {
          likelihood = std::min(likelihood,
                                std::exp(-(c.right.g_px - right->mu) * (c.right.g_px - right->mu) /
                                         (2.0 * right->sigma * right->sigma)));
        }
      }
      const bool opaque = likelihood >= std::exp(-2.0);
      Detection d;
      d.label = opaque ? "opaque" : "partly_transparent";
      d.score = opaque ? likelihood : 1.0 - likelihood;
      const SurfaceSegment& s = seg.segments[static_cast<std::size_t>(c.segment)];
      d.box = {s.box.x, s.box.y, s.box.width, s.box.height};
      d.position_in_cam = c.centroid_in_cam;
      if (!opaque && partly != nullptr) {
        const int half = options_.window_px / 2;
        partly->push_back({result.detections.size(),
                           cv::Rect(c.left.u_edge - half, c.v_c - half, options_.window_px + 1,
                                    options_.window_px + 1) &
                               cv::Rect(0, 0, depth.cols, depth.rows),
                           c.left.z_edge_m});
      }
      result.detections.push_back(d);
      DebugPrimitive text;
      text.kind = DebugPrimitive::Kind::kText;
      text.points = {cv::Point2f(static_cast<float>(c.left.u_edge), static_cast<float>(c.v_c))};
      std::ostringstream label;
      label.precision(3);
      label << d.label << " g=" << c.left.g_px << " mu=" << left->mu;
      text.text = label.str();
      result.debug.push_back(text);
    }
  }
  if (options_.transparent_candidates || candidate_mask != nullptr) {
    StageTimer t(&result.stage_times, "transparent_candidates");
    // Unexplained invalid pixels: a run of invalid pixels on a row is explained when it lies left
    // of a nearer surface and is no wider than the predicted shadow and band (+2 px), or when it
    // is no wider than the band + 2 px beside any depth jump (own, spec 2.8, by the shadow formula
    // row by row rather than per cluster).
    cv::Mat unexplained(depth.size(), CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < depth.rows; ++v) {
      int u = 0;
      while (u < depth.cols) {
        if (At(depth, v, u) > 0.0f ||
            (!observation.depth_ignore_mask.empty() &&
             observation.depth_ignore_mask.at<unsigned char>(v, u) != 0)) {
          ++u;
          continue;
        }
        const int start = u;
        while (u < depth.cols && At(depth, v, u) <= 0.0f) ++u;
        const int length = u - start;
        bool explained = false;
        if (start > 0 && u < depth.cols) {
          const double z_left = At(depth, v, start - 1), z_right = At(depth, v, u);
          const double jump = std::abs(z_left - z_right);
          const double thr = DepthThreshold(growing, std::min(z_left, z_right));
          if (jump > thr && length <= options_.band_px + 2) explained = true;
          if (z_left > z_right + thr) {
            const double xr = z_right * (u - camera.cx) / camera.fx;
            const double xl = z_left * (start - 1 - camera.cx) / camera.fx;
            const double r1 = std::hypot(xr, z_right);
            const double w = AnalyticShadowWidthPx(camera.fx, options_.baseline_m, r1,
                                                   std::hypot(xl, z_left) - r1,
                                                   std::atan2(xr, z_right) * 180.0 / kPi);
            if (length <= w + options_.band_px + 2) explained = true;
          }
        }
        if (!explained) unexplained.row(v).colRange(start, u).setTo(255);
      }
    }
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
    cv::morphologyEx(unexplained, unexplained, cv::MORPH_OPEN, kernel, {-1, -1}, 2);
    cv::morphologyEx(unexplained, unexplained, cv::MORPH_CLOSE, kernel, {-1, -1}, 4);
    cv::Mat components, stats, centroids;
    const int count =
        cv::connectedComponentsWithStats(unexplained, components, stats, centroids, 8, CV_32S);
    if (candidate_mask != nullptr) {
      *candidate_mask = cv::Mat(depth.size(), CV_8UC1, cv::Scalar(0));
      for (int k = 1; k < count; ++k) {
        const int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
        const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
        if (stats.at<int>(k, cv::CC_STAT_AREA) < options_.min_candidate_px) continue;
        if (x == 0 || y == 0 || x + w >= depth.cols || y + h >= depth.rows) continue;
        // Only the invalid pixels of the component (the closing filled some valid ones).
        candidate_mask->setTo(255, (components == k) & (depth <= 0.0f));
      }
    }
    std::optional<SupportPlane> support;
    if (count > 1 && options_.transparent_candidates) support = FindTable(depth, camera);
    for (int k = 1; k < count && support; ++k) {
      const int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
      const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
      const int area = stats.at<int>(k, cv::CC_STAT_AREA);
      if (area < options_.min_candidate_px) continue;
      if (x == 0 || y == 0 || x + w >= depth.cols || y + h >= depth.rows) continue;
      const int uc =
          std::clamp(static_cast<int>(std::lround(centroids.at<double>(k, 0))), x, x + w - 1);
      int v_low = -1;
      if (options_.candidate_box_bottom) {
        v_low = y + h - 1;  // the component's lowest row, under its centre
      } else {
        for (int v = y + h - 1; v >= y && v_low < 0; --v)
          if (components.at<int>(v, uc) == k) v_low = v;
      }
      if (v_low < 0) continue;
      if (!PointOnTable(cv::Point2d(uc, v_low), *support)) continue;
      const Eigen::Vector3d ray((uc - camera.cx) / camera.fx, (v_low - camera.cy) / camera.fy, 1.0);
      const double denom = support->plane.normal.dot(ray);
      if (std::abs(denom) < 1e-9) continue;
      const double s = -support->plane.offset / denom;
      if (!(s > 0.0)) continue;
      Detection d;
      d.label = "transparent";
      d.score = std::min(1.0, area / (4.0 * options_.min_candidate_px));
      d.box = {x, y, w, h};
      d.position_in_cam = s * ray;
      result.detections.push_back(d);
    }
  }
  FinishResult(&result);
  if (!result.detections.empty()) result.status = EstimationStatus::kOk;
  return result;
}

// ---- multi-view --------------------------------------------------------------------------------

std::vector<EstimationResult> UnmeasurableAreaEstimator::EstimateSequence(
    const std::vector<datasets::Observation>& views,
    const std::vector<OracleInputs>& oracle) const {
  if (!options_.multiview) return PoseEstimator::EstimateSequence(views, oracle);
  std::vector<datasets::Rigid3d> poses;
  for (const datasets::Observation& v : views) {
    if (!v.world_from_cam)
      throw Error(name_, "view " + std::to_string(v.im_id) + " of scene " +
                             std::to_string(v.scene_id) +
                             " has no world_from_cam (the multi-view grid needs the camera poses)");
    poses.push_back(*v.world_from_cam);
  }
  std::vector<EstimationResult> results;
  if (views.empty()) return results;
  OccupancyGridOptions grid_options;
  grid_options.voxel_m = options_.voxel_m;
  grid_options.min_candidate_views = options_.min_candidate_views;
  const Eigen::Vector3d centre = AxesCentre(poses);
  OccupancyGrid grid(centre.head<2>(), grid_options);
  std::vector<std::vector<PartlyWindow>> windows(views.size());
  nlohmann::ordered_json snapshots = nlohmann::ordered_json::object();
  const std::vector<int> snapshot_views = {1, 2, 3, 4, 6, 12};
  for (std::size_t i = 0; i < views.size(); ++i) {
    cv::Mat candidates;
    results.push_back(Analyse(views[i], i < oracle.size() ? oracle[i] : OracleInputs{}, &candidates,
                              &windows[i]));
    StageTimer t(&results.back().stage_times, "occupancy");
    grid.Integrate(views[i].depth, candidates, views[i].intrinsics, poses[i]);
    const int k = static_cast<int>(i) + 1;
    if (std::find(snapshot_views.begin(), snapshot_views.end(), k) != snapshot_views.end())
      snapshots[std::to_string(k)] = grid.TransparentVoxels();
  }
  // Revision (VI): the voxels behind a partly transparent cluster's invalid window pixels.
  int revised = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const datasets::Observation& view = views[i];
    const datasets::CameraIntrinsics& k = view.intrinsics;
    for (const PartlyWindow& w : windows[i]) {
      std::set<int> voxels;
      for (int v = w.window.y; v < w.window.y + w.window.height; ++v) {
        for (int u = w.window.x; u < w.window.x + w.window.width; ++u) {
          if (At(view.depth, v, u) > 0.0f) continue;
          const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
          for (double z = w.z_edge_m - 0.03; z <= w.z_edge_m + 0.06; z += 0.5 * options_.voxel_m) {
            const int index = grid.IndexOf(poses[i] * (z * ray));
            if (index >= 0) voxels.insert(index);
          }
        }
      }
      if (voxels.empty()) continue;
      int opaque = 0;
      for (int index : voxels) opaque += grid.OpaqueProbability(index) > 0.7 ? 1 : 0;
      if (2 * opaque >= static_cast<int>(voxels.size())) {
        results[i].detections[w.detection].label = "opaque";
        ++revised;
      }
    }
  }
  // The transparent region, in the last view's camera frame.
  const std::vector<int> region = grid.TransparentVoxels();
  if (!region.empty()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double p = 0.0;
    for (int index : region) {
      sum += grid.Centre(index);
      p += grid.TransparentProbability(index);
    }
    Detection d;
    d.label = "transparent";
    d.score = p / static_cast<double>(region.size());
    d.position_in_cam = poses.back().Inverse() * (sum / static_cast<double>(region.size()));
    results.back().detections.push_back(d);
    results.back().status = EstimationStatus::kOk;
  }
  if (!options_.occupancy_dir.empty()) {
    const std::filesystem::path dir(options_.occupancy_dir);
    std::filesystem::create_directories(dir);
    char scene[16];
    std::snprintf(scene, sizeof(scene), "%06d", views.front().scene_id);
    grid.WritePly(dir / (std::string(scene) + ".ply"));
    nlohmann::ordered_json j;
    j["format"] = "glassbench-occupancy";
    j["scene_id"] = views.front().scene_id;
    j["views"] = static_cast<int>(views.size());
    j["origin"] = {grid.origin().x(), grid.origin().y(), grid.origin().z()};
    j["voxel_m"] = options_.voxel_m;
    j["dims"] = {grid.nx(), grid.ny(), grid.nz()};
    j["min_candidate_views"] = options_.min_candidate_views;
    j["revised_partly_to_opaque"] = revised;
    j["transparent_after_views"] = snapshots;
    j["transparent"] = region;
    datasets::WriteFileAtomically(dir / (std::string(scene) + ".json"), j.dump() + "\n");
  }
  return results;
}

// ---- registration -------------------------------------------------------------------------------

namespace {

const OptionBinder<UnmeasurableOptions>& Binder() {
  using O = UnmeasurableOptions;
  static const OptionBinder<O> binder = [] {
    OptionBinder<O> b;
    b.Int("window_px", 2, 400, "m = n: the window of g beside the edge, px (even)",
          [](O& o) -> int& { return o.window_px; })
        .Double("sigma_rows", 1e-6, 100.0, "sigma of the likelihood in window rows (x window_px)",
                [](O& o) -> double& { return o.sigma_rows; })
        .String(
            "table", "the learned table (CSV of the learn stage; in a suite {learn:NAME})",
            [](O& o) -> std::string& { return o.table_path; }, true)
        .Bool("analytic_table", "mu from the shadow formula, no learned table",
              [](O& o) -> bool& { return o.analytic_table; })
        .Double("baseline_m", 1e-4, 1.0, "projector baseline the analytic shadow assumes, m",
                [](O& o) -> double& { return o.baseline_m; })
        .Int("band_px", 0, 100, "pixels lost beside a disparity jump (half a window), px",
             [](O& o) -> int& { return o.band_px; })
        .Int("bilateral_diameter_px", 0, 31,
             "bilateral smoothing of the depth before normals and growing, px (0: none)",
             [](O& o) -> int& { return o.bilateral_diameter_px; })
        .Int("difference_step_px", 0, 50,
             "normals: central difference step k, px (0: the preset's 2)",
             [](O& o) -> int& { return o.difference_step_px; })
        .Int("normal_offset_px", 0, 50,
             "growing: normals compared this many px apart (0: the preset's 2)",
             [](O& o) -> int& { return o.normal_offset_px; })
        .Double("band_min_jump_px", 0.0, 100.0,
                "disparity jump beyond which the band is lost (analytic table), px",
                [](O& o) -> double& { return o.band_min_jump_px; })
        .Bool("use_normals", "region growing by depth and normals (false: depth only)",
              [](O& o) -> bool& { return o.use_normals; })
        .Bool("both_sides", "judge the right edge too", [](O& o) -> bool& { return o.both_sides; })
        .Bool("learned_sigma", "sigma from the table's spread of g near the key",
              [](O& o) -> bool& { return o.learned_sigma; })
        .Double("min_sigma_px", 1e-6, 1000.0, "floor of the learned sigma, px",
                [](O& o) -> double& { return o.min_sigma_px; })
        .Bool("oracle_keys", "ORACLE: keys from the ideal depth",
              [](O& o) -> bool& { return o.oracle_keys; })
        .Int("min_cluster_px", 1, 10000000, "smallest cluster kept, px",
             [](O& o) -> int& { return o.min_cluster_px; })
        .Double("background_fraction", 1e-6, 1.0,
                "a cluster larger than this fraction of the image is background",
                [](O& o) -> double& { return o.background_fraction; })
        .Int("min_candidate_px", 1, 10000000, "smallest transparent candidate, px",
             [](O& o) -> int& { return o.min_candidate_px; })
        .Bool("transparent_candidates", "report transparent candidates (unexplained invalid areas)",
              [](O& o) -> bool& { return o.transparent_candidates; })
        .Bool("candidate_box_bottom",
              "a candidate's table point under its centre at its lowest row (not the centre "
              "column's lowest pixel)",
              [](O& o) -> bool& { return o.candidate_box_bottom; })
        .Bool("multiview", "fuse a camera sequence into the occupancy grid (eq. 2) and revise",
              [](O& o) -> bool& { return o.multiview; })
        .String(
            "occupancy_dir",
            "where the grids are written (SCENE.ply, .json); in a suite {occupancy}",
            [](O& o) -> std::string& { return o.occupancy_dir; }, true)
        .Double("voxel_m", 0.0005, 0.1, "occupancy voxel edge, m",
                [](O& o) -> double& { return o.voxel_m; })
        .Int("min_candidate_views", 1, 1000, "views with a candidate a transparent voxel needs",
             [](O& o) -> int& { return o.min_candidate_views; });
    return b;
  }();
  return binder;
}

}  // namespace

MethodEntry UnmeasurableAreaMethod() {
  MethodEntry m;
  m.info = {"unmeasurable_area", "papers/003",
            "classification into opaque / partly / fully transparent from the unmeasured pixels "
            "beside each cluster's left edge against a table learned in advance",
            MethodNeeds{.rgb = false, .depth = true}};
  m.options = Binder().Specs(UnmeasurableOptions{});
  OracleNeeds ideal;
  ideal.ideal_depth = true;
  m.variants = {
      {"", "papers/003 V: learned table (option table), n 24, sigma 0.5 n", {}, {}},
      {"analytic-table",
       "the shadow formula instead of the learned table",
       {{"analytic_table", true}},
       {}},
      {"oracle-keys",
       "ORACLE: R1, R2, theta from the ideal depth (the spec's /gt-keys)",
       {{"oracle_keys", true}},
       ideal},
      {"depth-only-growing",
       "region growing on depth alone (no normal rule)",
       {{"use_normals", false}},
       {}},
      {"both-sides",
       "the right edge judged too (why the paper drops it)",
       {{"both_sides", true}},
       {}},
      {"learned-sigma",
       "sigma per table cell (the paper's future work)",
       {{"learned_sigma", true}},
       {}},
      {"box-bottom-candidates",
       "improvement: a transparent candidate's table point at its lowest row under its centre",
       {{"candidate_box_bottom", true}},
       {}},
      {"multiview",
       "a camera sequence fused into the occupancy grid, with the revision rule",
       {{"multiview", true}},
       {},
       MethodNeeds{.rgb = false, .depth = true, .sequence = true}},
  };
  m.factory = BoundFactory<UnmeasurableAreaEstimator>(Binder());
  m.learner = [](const std::vector<datasets::Observation>& observations,
                 const MethodOptions& values, const std::filesystem::path& out) {
    UnmeasurableOptions o;
    Binder().Apply(values, &o);
    LearnShadowTable(observations, o).Save(out);
  };
  return m;
}

}  // namespace glassbench::engine
