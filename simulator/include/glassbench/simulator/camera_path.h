#pragma once
// Camera paths: where the camera of each image of a scene is (the scene file's `camera:`). A path
// is a list of segments, each a run of images with one rule and, optionally, a role the method
// reads (papers/001 detects over a short linear burst, locates from side views and reports in a
// reference view). The default path is one segment of random viewpoints on a hemisphere over the
// objects (CameraSamplingOptions), every image drawn independently; the other kinds are
// deterministic: a fixed camera, an orbit, a linear burst with the orientation held, and scripted
// views. Objects stay where they are while the camera moves (unless placement.per_frame).
//
// World frame (scene.h): table top z = 0, +z up, the wall at +y. Azimuth 0 puts the camera on the
// -y side looking toward +y; positive azimuth turns it counter-clockwise seen from above. Cameras
// are OpenCV frames: x right, y down, z forward.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/rigid.h"

namespace glassbench::sim {

using datasets::Rigid3d;

// Viewpoints drawn at random on a hemisphere over the objects (the `hemisphere` path).
struct CameraSamplingOptions {
  // Metres, camera to look-at point. 0.85-1.15 m keeps the table in front of the objects beyond
  // the Kinect v1's 0.8 m minimum range (nearer, the strip of table it cannot measure joins the
  // objects' missing depth); the suites of papers/000 use it.
  Eigen::Vector2d distance = Eigen::Vector2d(0.85, 1.15);
  Eigen::Vector2d elevation_deg = Eigen::Vector2d(25.0, 60.0);  // above the table plane
  Eigen::Vector2d azimuth_deg = Eigen::Vector2d(-60.0, 60.0);   // 0 = from -y (see above)
  // The look-at point is the centre of the objects' bounding box plus a uniform offset in
  // [-jitter, jitter]^3, metres, so that objects are not always at the image centre.
  double look_at_jitter = 0.02;
  double roll_deg = 0.0;  // camera roll about its optical axis (uniform in [-roll, roll])
  // A robot-head prior (issue 20): when height[1] > 0, the camera's height over the table top is
  // drawn uniformly in [height[0], height[1]] metres and the distance follows from it and the
  // elevation (distance = (height - target height) / sin(elevation)); `distance` is not used then.
  // A PR2's head Kinect stands 1.2-1.5 m over the floor: 0.45-0.75 m over a 0.75 m desk.
  Eigen::Vector2d height = Eigen::Vector2d::Zero();
};

enum class CameraPathKind {
  kHemisphere,  // random viewpoints (the scene's CameraSamplingOptions), drawn image by image
  kFixed,       // one camera (eye, target, up) for every image of the segment
  kOrbit,       // image i at azimuth start + i * step on a circle of fixed elevation and distance
  kBurst,       // image i at eye + i * step * axis (a camera axis), orientation held
  kViews,       // a scripted list of cameras, one image each
};
std::string_view ToString(CameraPathKind k);  // "hemisphere", "fixed", "orbit", "burst", "views"
CameraPathKind ParseCameraPathKind(std::string_view text);  // Error listing the known names

// One camera placed by hand.
struct CameraView {
  Eigen::Vector3d eye = Eigen::Vector3d(0.0, -0.9, 0.5);  // world, metres
  // World, metres; unset: the centre of the objects' bounding box (of `target_object` when the
  // segment names one), so a view may follow the objects or be independent of them.
  std::optional<Eigen::Vector3d> target;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // the world direction shown upward in the image
};

struct CameraSegment {
  CameraPathKind kind = CameraPathKind::kHemisphere;
  // Images in the segment (>= 1). 0 only in a path of one segment: it spans every frame of the
  // scene. `views` segments have one image per view.
  int frames = 0;
  // Free text (letters, digits, '_', '-'), e.g. detect, locate, reference; "" = no role. Written
  // per image in scene_meta.json and given to methods in Observation::role.
  std::string role;
  CameraView view;  // kFixed; kBurst: the first image; kOrbit: its `target`
  // The model whose first instance's bounding-box centre is the target when view.target is unset
  // ("" = all the objects' box). Used by training views of one object in clutter.
  std::string target_object;
  // kOrbit: azimuth of image 0 and the step between images, degrees; elevation above the target's
  // horizontal plane, degrees; distance to the target, metres.
  double start_azimuth_deg = 0.0;
  double azimuth_step_deg = 45.0;
  double elevation_deg = 30.0;
  double distance = 1.0;
  // kBurst: metres between consecutive images along `axis_in_cam` (unit, the camera frame of image
  // 0: [1, 0, 0] moves right, papers/001's detection move).
  double step = 0.01;
  Eigen::Vector3d axis_in_cam = Eigen::Vector3d::UnitX();
  std::vector<CameraView> views;  // kViews

  int Length() const {
    return kind == CameraPathKind::kViews ? static_cast<int>(views.size()) : frames;
  }
};

struct CameraPath {
  std::vector<CameraSegment> segments = {CameraSegment{}};

  // The images the path defines, or 0 when it spans the scene's frame count (a single segment of
  // frames 0).
  int Length() const;
  // The segment of `frame` (0-based, < Length() when it is not 0) and the index within it.
  std::pair<int, int> Locate(int frame) const;
  // The role of image `frame` ("" when none).
  const std::string& RoleOf(int frame) const;
  bool HasRoles() const;
  // False with a message naming the field ("camera.segments[1].eye") and the rule broken.
  bool IsValid(std::string* error) const;
};

// world_from_cam of a camera at `eye` looking at `target` (OpenCV frame: z forward, x right, y
// down, `up` shown upward in the image). The view direction must not be parallel to `up`.
Rigid3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
               const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// The camera of a deterministic segment's image `index` (kFixed, kOrbit, kBurst, kViews), with
// `objects_centre` as the target of views without their own. kHemisphere is drawn by the sampler.
Rigid3d SegmentCamera(const CameraSegment& segment, int index,
                      const Eigen::Vector3d& objects_centre);

}  // namespace glassbench::sim
