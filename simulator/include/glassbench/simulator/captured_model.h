#pragma once
// Captured models (issue 20, item 2): what a method trains on when, as in papers/000 (section VI:
// "models of the objects were created with KinectFusion", the glasses painted to be seen by the
// sensor), the model is a scan of the object and not its exact mesh. The simulator makes the scan:
// the object painted opaque (every material diffuse), rendered by the scene's depth sensor (model A
// with the sensor's opaque-surface noise and, for a `_real` preset, its depth realism) from a ring
// of views, the depth maps fused into a truncated signed distance field (Curless and Levoy 1996,
// the projective TSDF of KinectFusion, Newcombe et al. 2011) at a given voxel size, and the zero
// level set extracted by marching tetrahedra. Camera poses are the true ones (KinectFusion's ICP
// tracking error is not simulated; its effect on scale is the scale_error option).
//
// OpenCV 4.6 contrib's TSDF (cv::kinfu::Volume, opencv2/rgbd/volume.hpp) fuses depth maps but
// exposes no voxel values, only a raycast and the zero-crossing points (fetchPointsNormals), so no
// mesh can be extracted from it; the fusion here is the same projective TSDF, a few lines of code.
//
// Frames: the captured mesh is in the exact model's object frame (a scan registered to the object,
// as the paper's ground truth assumes); the scale error scales it about the base point.

#include <cstdint>
#include <string>
#include <string_view>

#include "glassbench/datasets/object_model.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

// What the scan makes of the object's bottom and of what it stood on.
enum class CaptureBase {
  kOpen,    // the object in the air, seen from above only: the bottom is never seen, the mesh is
            // open there (a turntable scan that never turned the object over)
  kClosed,  // seen from above and from below (two rings): the whole surface
  kStand,   // standing on the table, seen from above: a disc of the table under the object (out to
            // stand_margin beyond its footprint, stand_depth thick) is fused into the model
};
std::string_view ToString(CaptureBase base);
CaptureBase ParseCaptureBase(std::string_view text);  // throws Error on an unknown name

struct CaptureOptions {
  // TSDF voxel edge, metres. KinectFusion's 512^3 volume over a 1 m cube is 2 mm.
  double voxel_size = 0.002;
  // Truncation distance in voxels (KinectFusion's mu is a few voxels; 4 covers the Kinect's axial
  // noise at 0.9 m, about 2 mm, twice over at 2 mm voxels).
  double truncation_voxels = 4.0;
  // Views on the ring (each ring with kClosed), evenly spaced in azimuth.
  int views = 24;
  // Elevation of the ring above the object's base plane (below it for the second ring of kClosed),
  // degrees, and the camera's distance from the object's centre, metres (beyond the Kinect v1's 0.8
  // m near limit).
  double elevation_deg = 30.0;
  double distance = 0.9;
  // Relative scale error of the scan, about the base point (0.03: 3 % too large).
  double scale_error = 0.0;
  CaptureBase base = CaptureBase::kOpen;
  double stand_margin = 0.01;  // metres (kStand)
  double stand_depth = 0.01;   // metres (kStand)
  // 0: the model is the scan's mesh. N > 0: the scan resampled into a point cloud of N points with
  // normals and no faces, evenly spaced (farthest-point sampling over a dense uniform sample of
  // the mesh: the spacing of a Poisson-disk sample), the form papers/000's models take in the
  // authors' sample (trainObject_*.ply of the WG Kinect sample: 1,076 and 1,081 points, nearest
  // neighbours 5.5 and 4.8 mm apart, p10-p90 within 10 %, written by VCGLIB).
  int points = 0;
  // Root seed of the views' depth noise (each view's from (seed, obj_id, view)).
  std::uint64_t seed = 0;
  // Threads of the renderer and the fusion; results never depend on it. 0 = all cores.
  int threads = 0;

  // False with a message naming the field, its value and the rule broken.
  bool IsValid(std::string* error) const;
};

struct CaptureReport {
  int views = 0;
  int voxels = 0;           // of the TSDF grid
  int observed_voxels = 0;  // with a fused distance
  int triangles = 0;        // of the scan's mesh (before any resampling into points)
  int points = 0;           // of the model: the mesh's vertices, or the resampled cloud's points
};

// The captured model of `exact` seen by `sensor`: the exact model's id, name, materials, symmetry
// and up axis; the mesh the fused scan's zero level set (scaled), base point scaled with it,
// diameter and eval points (FinalizeModel) of the captured mesh. Throws Error for invalid options
// or when the scan sees nothing (an empty mesh).
datasets::ObjectModel CaptureModel(const datasets::ObjectModel& exact, const SensorRig& sensor,
                                   const CaptureOptions& options, CaptureReport* report = nullptr);

}  // namespace glassbench::sim
