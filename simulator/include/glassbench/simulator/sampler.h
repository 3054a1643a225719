#pragma once
// The scene sampler: a scene description (what a scenario's YAML says) and a seed give concrete
// object placements and camera poses. Every random number is a pure function of (seed, frame,
// purpose, index) through random.h; there is no generator state, so frame 17 is the same whether or
// not frames 0-16 were sampled, and on any thread.
//
// World frame (scene.h): table top z = 0, centred at the origin, +z up, the wall at +y. Azimuth 0
// puts the camera on the -y side looking toward +y (toward the wall); positive azimuth turns it
// counter-clockwise seen from above.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/simulator/camera_path.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

enum class PlacementPose {
  kUpright,  // base_point_in_obj on z = 0, up_axis_in_obj along +z
  kLying,    // up axis horizontal, the lowest vertex on z = 0
  kMixed,    // each object upright or lying with probability lying_probability
};
std::string_view ToString(PlacementPose p);               // "upright", "lying", "mixed"
PlacementPose ParsePlacementPose(std::string_view text);  // throws Error on an unknown name

struct PlacementOptions {
  PlacementPose pose = PlacementPose::kUpright;
  double lying_probability = 0.5;  // kMixed only, in [0, 1]
  // Where object centres (the centre of the footprint) may lie, world x/y in metres.
  Eigen::Vector2d region_min = Eigen::Vector2d(-0.15, -0.10);
  Eigen::Vector2d region_max = Eigen::Vector2d(0.15, 0.10);
  bool random_yaw = true;  // uniform yaw about +z; else `yaw_deg` for every object
  double yaw_deg = 0.0;
  // Footprints (bounding circles in the table plane) of two objects keep at least this gap, metres:
  // a few millimetres so that glass walls never touch (touching closed meshes confuse refraction).
  double min_gap = 0.005;
  int max_attempts = 2000;  // rejection-sampling attempts per object before giving up (Error)
  // false: one arrangement per scene, only the camera moves between frames (a BOP scene: static
  // objects, world_from_cam per image). true: a new arrangement every frame.
  bool per_frame = false;
};

enum class LightingPreset {
  kOffice,  // a ceiling area light plus a weaker point light to the side, grey ambient
  kStudio,  // two area lights left and right, darker ambient: strong highlights on glass
  kPoint,   // one point light, little ambient: hard shadows (analytic checks)
};
std::string_view ToString(LightingPreset p);                // "office", "studio", "point"
LightingPreset ParseLightingPreset(std::string_view text);  // throws Error on an unknown name

struct LightingOptions {
  LightingPreset preset = LightingPreset::kOffice;
  double intensity_scale = 1.0;  // multiplies every light's intensity / radiance
  double ambient_scale = 1.0;    // multiplies the preset's ambient term
};

// Lights and environment of a preset, scaled.
void ApplyLighting(const LightingOptions& options, Scene* scene);

// The training views of a scene (a train split beside test; papers/004 learns from 3 elevations x
// 8 azimuths of each object): one BOP scene per model, scene_id = obj_id (the LINEMOD layout),
// its images ring by ring around the object, each ring `azimuths` images 360 / azimuths degrees
// apart from start_azimuth_deg, at `distance` from the object's bounding-box centre.
struct TrainingViewGrid {
  std::vector<double> elevations_deg = {20.0, 40.0, 60.0};
  int azimuths = 8;
  double start_azimuth_deg = 0.0;
  double distance = 0.9;  // metres
  // false: the object alone, upright at the table centre with yaw 0; true: the test scene's
  // arrangement (of frame 0) around it, so the views hold the clutter.
  bool clutter = false;
  int Frames() const { return static_cast<int>(elevations_deg.size()) * azimuths; }
};

struct SceneDescription {
  std::string name = "scene";
  std::vector<std::string> objects;  // library names, one instance each (repeat for copies)
  int frames = 1;
  Table table;
  Wall wall;
  LightingOptions lighting;
  PlacementOptions placement;
  CameraSamplingOptions camera;  // the random viewpoints of `hemisphere` segments
  // Where the camera is in each image (camera_path.h); the default is one hemisphere segment over
  // every frame. A path of several segments defines the scene's frame count (frames <= its
  // Length(): a render may stop early, never run past it).
  CameraPath camera_path;
  SensorRig sensor = MakeSensorPreset("kinect_v1");
  std::uint64_t seed = 0;                 // root seed of this scene
  std::optional<TrainingViewGrid> train;  // a train split of this scene's models, when set
};

// The scene description of the training views of model `name` (one of `test`'s objects) under
// `test`'s table, wall, lighting, sensor and seed; `test.train` must be set.
SceneDescription TrainingSceneOf(const SceneDescription& test, const std::string& name);

// The pose that makes `model` stand on the table before yaw: upright (the minimal rotation taking
// up_axis_in_obj to +z, base_point_in_obj on z = 0) or lying (the minimal rotation taking the up
// axis to +x, the lowest vertex on z = 0). The translation also puts the footprint centre at x = y
// = 0, so that a yaw about +z keeps the footprint where it is.
// Objects rest kContactGap above the table: a glass base exactly coplanar with the table lets rays
// that leave the glass through its bottom start just below the table top and see the sky (white
// speckle in the base, "no surface" depth). 0.1 mm is far below every sensor's resolution and above
// twice the ray epsilon.
constexpr double kContactGap = 1e-4;  // metres
Rigid3d StablePose(const datasets::ObjectModel& model, bool lying);

// The footprint of a posed model in the table plane: a bounding circle of its vertices' x/y about
// their mean, metres.
struct Footprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};
Footprint FootprintOf(const datasets::ObjectModel& model, const Rigid3d& world_from_obj);

class SceneSampler {
 public:
  // `models` must contain a model for every name of `description.objects` (Error otherwise) and
  // outlive the sampler. Checks the options (Error naming the field).
  SceneSampler(const std::vector<datasets::ObjectModel>& models, SceneDescription description);

  // The concrete scene of `frame` (0-based): objects, camera, lights, table, wall, sensor. A pure
  // function of (description, frame). Throws Error when the objects do not fit in the region.
  Scene Sample(int frame) const;
  // Parts of Sample, for tests.
  std::vector<PlacedObject> PlaceObjects(int frame) const;
  Rigid3d SampleCamera(const std::vector<PlacedObject>& objects, int frame) const;

  const SceneDescription& description() const { return description_; }
  const datasets::ObjectModel& ModelOf(int obj_id) const;

 private:
  const std::vector<datasets::ObjectModel>* models_;
  SceneDescription description_;
  std::vector<int> model_index_;  // per description object, index into *models_
};

}  // namespace glassbench::sim
