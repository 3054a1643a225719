#include "methods/unmeasurable_area/occupancy_grid.h"

#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/csv.h"
#include "glassbench/datasets/error.h"
#include "glassbench/engine/method_options.h"

namespace glassbench::engine {

bool OccupancyGridOptions::IsValid(std::string* error) const {
  if (!(voxel_m > 0.0)) return FailValidation(error, "voxel_m must be > 0");
  if (!(size_x_m >= voxel_m && size_y_m >= voxel_m && size_z_m >= voxel_m))
    return FailValidation(error, "the grid must hold at least one voxel");
  if (!(surface_tolerance_m > 0.0)) return FailValidation(error, "surface_tolerance_m must be > 0");
  if (min_candidate_views < 1) return FailValidation(error, "min_candidate_views must be >= 1");
  return true;
}

OccupancyGrid::OccupancyGrid(const Eigen::Vector2d& centre_xy, const OccupancyGridOptions& options)
    : options_(options) {
  RequireValid(options_, "OccupancyGrid options");
  nx_ = static_cast<int>(std::lround(options.size_x_m / options.voxel_m));
  ny_ = static_cast<int>(std::lround(options.size_y_m / options.voxel_m));
  nz_ = static_cast<int>(std::lround(options.size_z_m / options.voxel_m));
  origin_ = Eigen::Vector3d(centre_xy.x() - 0.5 * nx_ * options.voxel_m,
                            centre_xy.y() - 0.5 * ny_ * options.voxel_m, 0.0);
  const auto n = static_cast<std::size_t>(size());
  transparent_.assign(n, 0.0f);
  opaque_.assign(n, 0.0f);
  candidate_views_.assign(n, 0);
}

Eigen::Vector3d OccupancyGrid::Centre(int index) const {
  const int x = index % nx_, y = (index / nx_) % ny_, z = index / (nx_ * ny_);
  return origin_ + options_.voxel_m * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
}

int OccupancyGrid::IndexOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - origin_) / options_.voxel_m;
  const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y())),
            z = static_cast<int>(std::floor(q.z()));
  if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) return -1;
  return x + nx_ * (y + ny_ * z);
}

double OccupancyGrid::TransparentProbability(int i) const {
  return 1.0 / (1.0 + std::exp(-transparent_[static_cast<std::size_t>(i)]));
}
double OccupancyGrid::OpaqueProbability(int i) const {
  return 1.0 / (1.0 + std::exp(-opaque_[static_cast<std::size_t>(i)]));
}
bool OccupancyGrid::Transparent(int i) const {
  return TransparentProbability(i) > 0.5 && CandidateViews(i) >= options_.min_candidate_views;
}
std::vector<int> OccupancyGrid::TransparentVoxels() const {
  std::vector<int> out;
  for (int i = 0; i < size(); ++i)
    if (Transparent(i)) out.push_back(i);
  return out;
}

void OccupancyGrid::Integrate(const cv::Mat& depth, const cv::Mat& candidates,
                              const datasets::CameraIntrinsics& camera,
                              const datasets::Rigid3d& world_from_cam) {
  if (depth.type() != CV_32FC1 || candidates.type() != CV_8UC1 || depth.size() != candidates.size())
    throw Error("OccupancyGrid::Integrate", "depth CV_32FC1 and candidates CV_8UC1 of one size");
  const datasets::Rigid3d cam_from_world = world_from_cam.Inverse();
  const Eigen::Matrix3d r = cam_from_world.rotation;
  const Eigen::Vector3d t = cam_from_world.translation;
  const double tol = options_.surface_tolerance_m;
  for (int i = 0; i < size(); ++i) {
    const Eigen::Vector3d p = r * Centre(i) + t;
    if (p.z() <= 0.0) continue;
    const int u = static_cast<int>(std::lround(camera.fx * p.x() / p.z() + camera.cx));
    const int v = static_cast<int>(std::lround(camera.fy * p.y() / p.z() + camera.cy));
    if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) continue;
    const float d = depth.at<float>(v, u);
    const auto k = static_cast<std::size_t>(i);
    if (std::isfinite(d) && d > 0.0f) {
      if (p.z() < d - tol) {
        transparent_[k] += static_cast<float>(options_.l_free);
      } else if (std::abs(p.z() - d) <= tol) {
        opaque_[k] += static_cast<float>(options_.l_opaque);
      }
    } else if (candidates.at<unsigned char>(v, u) != 0) {
      transparent_[k] += static_cast<float>(options_.l_transparent);
      ++candidate_views_[k];
    }
  }
  ++views_;
}

void OccupancyGrid::WritePly(const std::filesystem::path& path) const {
  const std::vector<int> voxels = TransparentVoxels();
  std::ostringstream text;
  text << "ply\nformat ascii 1.0\ncomment glassbench papers/003 occupancy: transparent voxels\n"
       << "element vertex " << voxels.size()
       << "\nproperty float x\nproperty float y\nproperty float z\nproperty float p\nend_header\n";
  for (int i : voxels) {
    const Eigen::Vector3d c = Centre(i);
    text << datasets::NumberText(c.x()) << " " << datasets::NumberText(c.y()) << " "
         << datasets::NumberText(c.z()) << " " << datasets::NumberText(TransparentProbability(i))
         << "\n";
  }
  datasets::WriteFileAtomically(path, text.str());
}

Eigen::Vector3d AxesCentre(const std::vector<datasets::Rigid3d>& world_from_cam) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const datasets::Rigid3d& w : world_from_cam) {
    const Eigen::Vector3d d = w.rotation.col(2).normalized();
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - d * d.transpose();
    a += m;
    b += m * w.translation;
  }
  if (world_from_cam.size() < 2)
    return world_from_cam.empty() ? Eigen::Vector3d::Zero() : world_from_cam.front().translation;
  return a.ldlt().solve(b);
}

}  // namespace glassbench::engine
