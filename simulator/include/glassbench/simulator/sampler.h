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
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/object_model.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/simulator/camera_path.h"
#include "glassbench/simulator/props.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

enum class PlacementPose {
  kUpright,  // base_point_in_obj on z = 0, up_axis_in_obj along +z
  kLying,    // up axis horizontal, the lowest vertex on z = 0
  kMixed,    // each object upright or lying with probability lying_probability
};
std::string_view ToString(PlacementPose p);               // "upright", "lying", "mixed"
PlacementPose ParsePlacementPose(std::string_view text);  // throws Error on an unknown name

// What the gap test between two objects compares in the table plane.
enum class FootprintShape {
  kCircle,  // the bounding circle of the vertices' x/y about their mean (FootprintOf): coarse,
            // yaw-independent; two boxes stand at least their half-diagonals apart
  kHull,    // the exact 2D convex hull of the posed vertices' x/y (FootprintHull): objects may
            // stand as close as min_gap, and touch with `contact`
};
std::string_view ToString(FootprintShape f);                // "circle", "hull"
FootprintShape ParseFootprintShape(std::string_view text);  // throws Error on an unknown name

struct PlacementOptions {
  PlacementPose pose = PlacementPose::kUpright;
  double lying_probability = 0.5;  // kMixed only, in [0, 1]
  // Where object centres (the centre of the footprint) may lie, world x/y in metres. Whatever the
  // region, each object's hull lies wholly on the table (Table::size) and min_gap in front of the
  // wall (y < Wall::distance - min_gap when the wall is enabled): an attempt that hangs over an
  // edge or reaches the wall is drawn again, never cut or left floating.
  Eigen::Vector2d region_min = Eigen::Vector2d(-0.15, -0.10);
  Eigen::Vector2d region_max = Eigen::Vector2d(0.15, 0.10);
  // Fixed footprint centres instead of drawn ones, world x/y in metres: one per placed instance in
  // placement order (a scene that dresses a real frame puts its objects where the frame has them).
  // Empty (the default): drawn in the region. An object given a place that hangs over the table's
  // edge, reaches the wall or comes within min_gap of an object before it is an Error naming it.
  std::vector<Eigen::Vector2d> at;
  bool random_yaw = true;  // uniform yaw about +z; else `yaw_deg` for every object
  double yaw_deg = 0.0;
  // The footprint the gap test uses. Circle, the default, keeps the arrangements of the scenes
  // written before hulls existed (papers/000's reproductions depend on them).
  FootprintShape footprint = FootprintShape::kCircle;
  // Footprints of two objects keep at least this gap, metres: a few millimetres so that glass
  // walls never touch (touching closed meshes confuse refraction: a ray leaving one glass is
  // offset by the ray epsilon, 10 um, past the other's coincident entry face and travels inside
  // it as if in air). With `contact`, the gap objects slide to: 0 for touching opaque objects.
  double min_gap = 0.005;
  // true (footprint hull only): every object after the first is drawn as usual, then slid along
  // the line to the centre of the nearest object placed before it until its hull is min_gap from
  // the first hull it meets (exact to 1 um, never overlapping), so that objects touch and occlude
  // each other like papers/004's clutter. Scenes with glass or partly transparent models need
  // min_gap >= kContactGap (0.1 mm, ten ray epsilons) with contact (Error otherwise).
  bool contact = false;
  int max_attempts = 2000;  // rejection-sampling attempts per object before giving up (Error)
  // false: one arrangement per scene, only the camera moves between frames (a BOP scene: static
  // objects, world_from_cam per image), and the random object counts and subsets (ObjectEntry)
  // are drawn once. true: a new arrangement, counts and subsets included, every frame.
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

// An inclusive range of whole numbers, drawn uniformly.
struct CountRange {
  int min = 1;
  int max = 1;
  bool operator==(const CountRange&) const = default;
};

// One entry of a scene's `objects` list: `count` distinct names drawn from `names` (all of them,
// in list order, when count is [n, n] for n names, e.g. one plain name), each placed `copies`
// times. Drawn once per arrangement (PlacementOptions::per_frame), uniformly: the count, then the
// names (a uniform random subset), then each name's copies.
struct ObjectEntry {
  ObjectEntry() = default;
  // One instance of the object `name` (implicit: `objects = {"glass", "bottle"}` reads as the
  // scene file's list of names).
  ObjectEntry(std::string name) : names{std::move(name)} {}  // NOLINT(google-explicit-constructor)
  ObjectEntry(const char* name) : names{name} {}             // NOLINT(google-explicit-constructor)
  std::vector<std::string> names;  // library or model-file names, distinct
  CountRange count;                // how many distinct names; 0 <= min <= max <= names.size()
  CountRange copies;               // instances of each drawn name; 0 <= min <= max
  // A plain name: one name, one instance (the JSON and YAML form is the bare name).
  bool IsSingle() const {
    return names.size() == 1 && count == CountRange{} && copies == CountRange{};
  }
  bool operator==(const ObjectEntry&) const = default;
};

// An error of the recorded ground truth (issue 20): papers/000's evaluation poses were measured
// with about 4 mm of systematic error (section VI-A), glassbench's are exact. With a bias, each
// placement's recorded pose (scene_gt.json) is its true pose composed with a seeded rigid offset
// in the object's frame, cam_from_obj_recorded = cam_from_obj * offset, the translation drawn per
// axis from N(0, translation_sigma^2) and the rotation vector per axis from N(0,
// rotation_sigma_deg^2); the images show the true pose. The offset is systematic: the same for a
// placement in every frame of its arrangement (one per scene; one per frame with
// placement.per_frame). Both zero (the default): the ground truth is exact.
struct GroundTruthBias {
  double translation_sigma = 0.0;   // metres, per axis
  double rotation_sigma_deg = 0.0;  // degrees, per axis of the rotation vector
  bool enabled() const { return translation_sigma > 0.0 || rotation_sigma_deg > 0.0; }
  bool operator==(const GroundTruthBias&) const = default;
};

struct SceneDescription {
  std::string name = "scene";
  // The objects, in placement order; may be empty (a background image: table and wall only).
  std::vector<ObjectEntry> objects;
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
  GroundTruthBias ground_truth_bias;      // exact ground truth by default
  RoomOptions room;                       // props.h: the room around the table (off by default)
  ClutterOptions clutter;                 // props.h: 3-D opaque clutter (none by default)

  // Every model name that may appear in some frame, each once, in first-mention order: the models
  // a renderer, a dataset's models folder and an estimator need.
  std::vector<std::string> ModelNames() const;
  // The fewest and most instances an arrangement may hold.
  CountRange InstanceCount() const;
};

// The offset (obj_from_recorded) of instance `instance` (placement order) of frame `frame`'s
// arrangement under description.ground_truth_bias: a pure function of (seed, arrangement,
// instance); the identity when the bias is off.
Rigid3d GroundTruthBiasOf(const SceneDescription& description, int frame, int instance);

// The scene description of the training views of model `name` (one of `test`'s objects) under
// `test`'s table, lighting, sensor and seed, without the wall (the rings pass behind it);
// `test.train` must be set.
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
// The exact footprint of a posed model: the convex hull of its vertices' x/y, counter-clockwise
// without collinear points, metres (Andrew's monotone chain in double precision).
std::vector<Eigen::Vector2d> FootprintHull(const datasets::ObjectModel& model,
                                           const Rigid3d& world_from_obj);

class SceneSampler {
 public:
  // `models` must contain a model for every name of `description.objects` (Error otherwise) and
  // outlive the sampler. Checks the options (Error naming the field).
  SceneSampler(const std::vector<datasets::ObjectModel>& models, SceneDescription description);

  // The concrete scene of `frame` (0-based): objects, camera, lights, table, wall, sensor. A pure
  // function of (description, frame). Throws Error (where "placement") when the objects do not
  // fit in the region, on the table and in front of the wall within max_attempts.
  Scene Sample(int frame) const;
  // Parts of Sample, for tests.
  // The names of the instances of frame's arrangement, in placement order (ObjectEntry's draws).
  std::vector<std::string> DrawObjects(int frame) const;
  std::vector<PlacedObject> PlaceObjects(int frame) const;
  Rigid3d SampleCamera(const std::vector<PlacedObject>& objects, int frame) const;

  const SceneDescription& description() const { return description_; }
  // The models of the scene's props (props.h; empty without room and clutter): a renderer of the
  // sampled scenes needs them beside the objects' models.
  const std::vector<datasets::ObjectModel>& prop_models() const { return prop_models_; }
  const datasets::ObjectModel& ModelOf(int obj_id) const;

 private:
  const std::vector<datasets::ObjectModel>* models_;
  SceneDescription description_;
  std::vector<datasets::ObjectModel> prop_models_;
  std::map<std::string, int> model_index_;  // name -> index into *models_
};

}  // namespace glassbench::sim
