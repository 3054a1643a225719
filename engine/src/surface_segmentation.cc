#include "glassbench/engine/surface_segmentation.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool Usable(float z) { return std::isfinite(z) && z > 0.0f; }

template <typename T>
bool Fail(std::string* error, const char* field, const char* rule, T value) {
  if (error != nullptr) {
    std::ostringstream what;
    what << field << " must " << rule << " (got " << value << ")";
    *error = what.str();
  }
  return false;
}

void CheckInputs(const char* where, const cv::Mat& depth, const datasets::CameraIntrinsics& camera,
                 const SurfaceSegmentationOptions& options, const cv::Mat& valid_mask) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(where, "invalid SurfaceSegmentationOptions: " + why);
  if (depth.empty()) throw Error(where, "depth must not be empty");
  if (depth.type() != CV_32FC1)
    throw Error(where,
                "depth must be CV_32FC1 metres (got " + cv::typeToString(depth.type()) + ")");
  if (!camera.IsValid(&why)) throw Error(where, "invalid camera: " + why);
  if (camera.width != depth.cols || camera.height != depth.rows) {
    std::ostringstream what;
    what << "depth is " << depth.cols << "x" << depth.rows << " but the camera is " << camera.width
         << "x" << camera.height;
    throw Error(where, what.str());
  }
  if (!valid_mask.empty() && (valid_mask.type() != CV_8UC1 || valid_mask.size() != depth.size()))
    throw Error(where, "valid_mask must be empty or CV_8UC1 of the depth's size");
}

// The depth with every unusable pixel (and every pixel outside valid_mask) set to 0.
cv::Mat CleanDepth(const cv::Mat& depth, const cv::Mat& valid_mask) {
  cv::Mat clean(depth.size(), CV_32FC1);
  for (int v = 0; v < depth.rows; ++v) {
    const float* in = depth.ptr<float>(v);
    const std::uint8_t* keep = valid_mask.empty() ? nullptr : valid_mask.ptr<std::uint8_t>(v);
    float* out = clean.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u)
      out[u] = (Usable(in[u]) && (keep == nullptr || keep[u] != 0)) ? in[u] : 0.0f;
  }
  return clean;
}

// The depth-jump threshold at depth z (metres).
double DepthJump(const SurfaceSegmentationOptions& o, double z) {
  return std::max({o.depth_jump_min_m, o.depth_jump_relative * z, o.depth_jump_per_m2 * z * z});
}

cv::Vec3f NanVec() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  return {nan, nan, nan};
}

bool Defined(const cv::Vec3f& n) { return std::isfinite(n[0]); }

// Unit normals facing the camera; NaN where undefined.
cv::Mat Normals(const cv::Mat& depth, const cv::Mat& points, const datasets::CameraIntrinsics& cam,
                const SurfaceSegmentationOptions& o) {
  cv::Mat normals(depth.size(), CV_32FC3, cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  if (o.normal_method == SurfaceNormalMethod::kFals) {
    cv::Matx33f k(static_cast<float>(cam.fx), 0.0f, static_cast<float>(cam.cx), 0.0f,
                  static_cast<float>(cam.fy), static_cast<float>(cam.cy), 0.0f, 0.0f, 1.0f);
    cv::rgbd::RgbdNormals estimator(depth.rows, depth.cols, CV_32F, cv::Mat(k), o.normal_window_px,
                                    cv::rgbd::RgbdNormals::RGBD_NORMALS_METHOD_FALS);
    cv::Mat raw;
    estimator(points, raw);
    // FALS fits whatever points its window holds; beside an invalid pixel (a silhouette against
    // nothing, the table's far edge) that fit is skewed, so those normals count as undefined.
    cv::Mat near_invalid;
    cv::dilate(depth <= 0.0f, near_invalid,
               cv::getStructuringElement(cv::MORPH_RECT, {o.normal_window_px, o.normal_window_px}));
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        if (near_invalid.at<std::uint8_t>(v, u) != 0) continue;
        cv::Vec3f n = raw.at<cv::Vec3f>(v, u);
        const float len = static_cast<float>(cv::norm(n));
        if (!std::isfinite(len) || len < 1e-6f) continue;
        n /= len;
        if (n.dot(points.at<cv::Vec3f>(v, u)) > 0.0f) n = -n;
        normals.at<cv::Vec3f>(v, u) = n;
      }
    }
    return normals;
  }
  const int k = o.difference_step_px;
  for (int v = k; v + k < depth.rows; ++v) {
    for (int u = k; u + k < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (z <= 0.0f) continue;
      const float zl = depth.at<float>(v, u - k), zr = depth.at<float>(v, u + k);
      const float zu = depth.at<float>(v - k, u), zd = depth.at<float>(v + k, u);
      if (zl <= 0.0f || zr <= 0.0f || zu <= 0.0f || zd <= 0.0f) continue;
      const double jump = DepthJump(o, z);
      if (std::abs(zr - zl) > 2.0 * jump || std::abs(zd - zu) > 2.0 * jump) continue;
      const cv::Vec3f dx = points.at<cv::Vec3f>(v, u + k) - points.at<cv::Vec3f>(v, u - k);
      const cv::Vec3f dy = points.at<cv::Vec3f>(v + k, u) - points.at<cv::Vec3f>(v - k, u);
      cv::Vec3f n = dx.cross(dy);
      const float len = static_cast<float>(cv::norm(n));
      if (len < 1e-12f) continue;
      n /= len;
      if (n.dot(points.at<cv::Vec3f>(v, u)) > 0.0f) n = -n;
      normals.at<cv::Vec3f>(v, u) = n;
    }
  }
  return normals;
}

}  // namespace

SurfaceSegmentationOptions SurfaceSegmentationOptions::Teng2014() { return {}; }

SurfaceSegmentationOptions SurfaceSegmentationOptions::Unmeasurable(double f_px,
                                                                    double baseline_m) {
  SurfaceSegmentationOptions o;
  o.bilateral_diameter_px = 0;
  o.normal_method = SurfaceNormalMethod::kCentralDifference;
  o.difference_step_px = 2;
  o.depth_jump_min_m = 0.015;
  o.depth_jump_relative = 0.0;
  o.depth_jump_per_m2 = (f_px > 0.0 && baseline_m > 0.0) ? 3.0 / (8.0 * f_px * baseline_m) : 0.0;
  o.max_normal_angle_deg = 20.0;
  o.normal_offset_px = 2;
  o.connectivity = 4;
  o.min_segment_px = 150;
  o.crease_angle_deg = 40.0;
  o.fringe_steps = 1;
  return o;
}

bool SurfaceSegmentationOptions::IsValid(std::string* error) const {
  if (bilateral_diameter_px < 0 || bilateral_diameter_px > 31)
    return Fail(error, "bilateral_diameter_px", "be in [0, 31]", bilateral_diameter_px);
  if (bilateral_diameter_px > 0 && !(bilateral_sigma_depth_m > 0.0))
    return Fail(error, "bilateral_sigma_depth_m", "be > 0", bilateral_sigma_depth_m);
  if (bilateral_diameter_px > 0 && !(bilateral_sigma_space_px > 0.0))
    return Fail(error, "bilateral_sigma_space_px", "be > 0", bilateral_sigma_space_px);
  if (normal_window_px != 1 && normal_window_px != 3 && normal_window_px != 5 &&
      normal_window_px != 7)
    return Fail(error, "normal_window_px", "be 1, 3, 5 or 7", normal_window_px);
  if (difference_step_px < 1 || difference_step_px > 16)
    return Fail(error, "difference_step_px", "be in [1, 16]", difference_step_px);
  if (!(depth_jump_min_m >= 0.0))
    return Fail(error, "depth_jump_min_m", "be >= 0", depth_jump_min_m);
  if (!(depth_jump_relative >= 0.0))
    return Fail(error, "depth_jump_relative", "be >= 0", depth_jump_relative);
  if (!(depth_jump_per_m2 >= 0.0))
    return Fail(error, "depth_jump_per_m2", "be >= 0", depth_jump_per_m2);
  if (!(depth_jump_min_m > 0.0 || depth_jump_relative > 0.0 || depth_jump_per_m2 > 0.0))
    return Fail(error, "depth_jump_min_m", "be > 0 when the other depth-jump terms are 0",
                depth_jump_min_m);
  if (!(max_normal_angle_deg >= 0.0 && max_normal_angle_deg <= 180.0))
    return Fail(error, "max_normal_angle_deg", "be in [0, 180]", max_normal_angle_deg);
  if (fringe_steps < 0 || fringe_steps > 16)
    return Fail(error, "fringe_steps", "be in [0, 16]", fringe_steps);
  if (!(crease_angle_deg >= 0.0 && crease_angle_deg <= 180.0))
    return Fail(error, "crease_angle_deg", "be in [0, 180]", crease_angle_deg);
  if (normal_offset_px < 1 || normal_offset_px > 16)
    return Fail(error, "normal_offset_px", "be in [1, 16]", normal_offset_px);
  if (connectivity != 4 && connectivity != 8)
    return Fail(error, "connectivity", "be 4 or 8", connectivity);
  if (min_segment_px < 1) return Fail(error, "min_segment_px", "be >= 1", min_segment_px);
  return true;
}

cv::Mat SurfaceSegmentation::Mask(int index) const {
  if (index < 0 || index >= static_cast<int>(segments.size()))
    throw Error("SurfaceSegmentation::Mask", "segment index " + std::to_string(index) +
                                                 " out of range (" +
                                                 std::to_string(segments.size()) + " segments)");
  cv::Mat mask;
  cv::compare(labels, segments[index].label, mask, cv::CMP_EQ);
  return mask;
}

SurfaceSegmentation DepthPointsAndNormals(const cv::Mat& depth,
                                          const datasets::CameraIntrinsics& camera,
                                          const SurfaceSegmentationOptions& options,
                                          const cv::Mat& valid_mask) {
  CheckInputs("DepthPointsAndNormals", depth, camera, options, valid_mask);
  SurfaceSegmentation out;
  const cv::Mat clean = CleanDepth(depth, valid_mask);
  if (options.bilateral_diameter_px > 0) {
    cv::bilateralFilter(clean, out.depth, options.bilateral_diameter_px,
                        options.bilateral_sigma_depth_m, options.bilateral_sigma_space_px);
    out.depth.setTo(0.0f, clean == 0.0f);  // invalid stays invalid
  } else {
    out.depth = clean;
  }
  out.points.create(depth.size(), CV_32FC3);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = out.depth.at<float>(v, u);
      if (z <= 0.0f) {
        out.points.at<cv::Vec3f>(v, u) = NanVec();
        continue;
      }
      out.points.at<cv::Vec3f>(v, u) =
          cv::Vec3f(static_cast<float>((u - camera.cx) / camera.fx * z),
                    static_cast<float>((v - camera.cy) / camera.fy * z), z);
    }
  }
  out.normals = Normals(out.depth, out.points, camera, options);
  return out;
}

SurfaceSegmentation SegmentSurfaces(const cv::Mat& depth, const datasets::CameraIntrinsics& camera,
                                    const SurfaceSegmentationOptions& options,
                                    const cv::Mat& valid_mask) {
  SurfaceSegmentation out = DepthPointsAndNormals(depth, camera, options, valid_mask);
  const int rows = depth.rows, cols = depth.cols;
  const double cos_max = std::cos(options.max_normal_angle_deg * kPi / 180.0);
  const int offset = options.normal_offset_px;
  static constexpr int kDu[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  static constexpr int kDv[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  const int directions = options.connectivity;
  const bool check_normals = options.max_normal_angle_deg < 180.0;

  // Whether q = p + d joins p.
  auto joins = [&](int u, int v, int du, int dv) {
    const float zp = out.depth.at<float>(v, u), zq = out.depth.at<float>(v + dv, u + du);
    if (zq <= 0.0f) return false;
    if (std::abs(zp - zq) > DepthJump(options, zp)) return false;
    const cv::Vec3f& np = out.normals.at<cv::Vec3f>(v, u);
    if (!check_normals || !Defined(np)) return true;
    const int uo = std::clamp(u + offset * du, 0, cols - 1);
    const int vo = std::clamp(v + offset * dv, 0, rows - 1);
    const cv::Vec3f& nq = out.normals.at<cv::Vec3f>(vo, uo);
    if (!Defined(nq)) return true;
    return np.dot(nq) >= cos_max;
  };

  // Whether p grows its segment (and may seed one): its normal is defined and, when creases are
  // checked, within crease_angle_deg of the normals offset px away along +-u and +-v.
  const bool creases = options.crease_angle_deg < 180.0;
  const double crease_cos = std::cos(options.crease_angle_deg * kPi / 180.0);
  cv::Mat grows(depth.size(), CV_8UC1, cv::Scalar(1));
  if (check_normals) {
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        const cv::Vec3f& n = out.normals.at<cv::Vec3f>(v, u);
        if (!Defined(n)) {
          grows.at<std::uint8_t>(v, u) = 0;
          continue;
        }
        if (!creases) continue;
        for (int d = 0; d < 4; ++d) {
          const int uo = u + offset * kDu[d], vo = v + offset * kDv[d];
          if (uo < 0 || vo < 0 || uo >= cols || vo >= rows) continue;
          const cv::Vec3f& m = out.normals.at<cv::Vec3f>(vo, uo);
          if (Defined(m) && n.dot(m) < crease_cos) {
            grows.at<std::uint8_t>(v, u) = 0;
            break;
          }
        }
      }
    }
  }

  // The fringe: per pixel its L1 distance in px to the nearest growing pixel.
  cv::Mat fringe_distance;
  if (options.fringe_steps > 0)
    cv::distanceTransform(grows == 0, fringe_distance, cv::DIST_L1, 3, CV_32F);

  cv::Mat labels(depth.size(), CV_32SC1, cv::Scalar(0));
  std::vector<cv::Point> members;
  std::deque<cv::Point> queue;
  int next_label = 1;
  for (int v0 = 0; v0 < rows; ++v0) {
    for (int u0 = 0; u0 < cols; ++u0) {
      if (labels.at<int>(v0, u0) != 0 || out.depth.at<float>(v0, u0) <= 0.0f) continue;
      if (grows.at<std::uint8_t>(v0, u0) == 0) continue;
      // -1 marks "visited, dropped": a small region is grown once and then left out.
      members.clear();
      queue.clear();
      labels.at<int>(v0, u0) = next_label;
      queue.emplace_back(u0, v0);
      while (!queue.empty()) {
        const cv::Point p = queue.front();
        queue.pop_front();
        members.push_back(p);
        // A pixel without a normal (beside a depth jump or an invalid pixel) joins on depth alone
        // but grows nothing: growth through such pixels would leak across the crease where an
        // object stands on the table, whose silhouette meets the table's depth at the contact.
        // A crease pixel (crease_angle_deg) likewise. The one exception, fringe_steps: a pixel
        // without a normal adds its neighbours without a normal that lie within fringe_steps + 1
        // px (L1) of a growing pixel (the rest of the fringe), never one with a normal.
        const bool fringe = grows.at<std::uint8_t>(p) == 0;
        if (fringe &&
            (options.fringe_steps == 0 || !check_normals || Defined(out.normals.at<cv::Vec3f>(p))))
          continue;
        for (int d = 0; d < directions; ++d) {
          const int u = p.x + kDu[d], v = p.y + kDv[d];
          if (u < 0 || v < 0 || u >= cols || v >= rows || labels.at<int>(v, u) != 0) continue;
          if (fringe && (Defined(out.normals.at<cv::Vec3f>(v, u)) ||
                         fringe_distance.at<float>(v, u) > options.fringe_steps + 1.0f))
            continue;
          if (!joins(p.x, p.y, kDu[d], kDv[d])) continue;
          labels.at<int>(v, u) = next_label;
          queue.emplace_back(u, v);
        }
      }
      if (static_cast<int>(members.size()) < options.min_segment_px) {
        for (const cv::Point& p : members) labels.at<int>(p) = -1;
        continue;
      }
      SurfaceSegment segment;
      segment.label = next_label++;
      segment.area_px = static_cast<int>(members.size());
      segment.box = cv::boundingRect(members);
      double su = 0.0, sv = 0.0;
      for (const cv::Point& p : members) {
        su += p.x;
        sv += p.y;
      }
      segment.centroid_px = {su / members.size(), sv / members.size()};
      out.segments.push_back(segment);
    }
  }
  labels.setTo(0, labels < 0);
  out.labels = labels;
  return out;
}

}  // namespace glassbench::engine
