#pragma once
// Props (issue 20, item 2: acquisition realism): geometry a real scene has around the objects but
// that is no object of the dataset: a room around the table (floor, walls, furniture at their real
// distances, so that the depth missing in a frame is only what a real room leaves missing) and 3-D
// opaque clutter on the table (dark and shiny objects near the glasses, which real sensors lose:
// low IR albedo, mirror-like surfaces). Props are placed as instances after the scene's objects
// (Scene::objects, obj_id >= kFirstPropId); they are rendered, occlude and cast shadows like
// objects, and `RenderSceneFrames` leaves them out of the recorded ground truth (they are not
// annotated, as the furniture of a real frame is not). Frames: world (scene.h), metres.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/object_model.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

// obj_ids of the props: the room kFirstPropId, clutter kind k kFirstPropId + 1 + k. Far above any
// library or file model's id.
inline constexpr int kFirstPropId = 900000;
inline bool IsProp(int obj_id) { return obj_id >= kFirstPropId; }

struct RoomOptions {
  bool enabled = false;
  // The table top's height over the floor, metres (an office desk: 0.72-0.76 m).
  double table_height = 0.75;
  // The walls' distances from the table centre, metres: -x, +x, -y (behind the camera side),
  // +y (beyond the table). An office of 4 x 4.5 m with the desk 1 m from a wall.
  Eigen::Vector4d wall_distance = Eigen::Vector4d(2.0, 2.0, 3.5, 1.0);
  double height = 2.6;  // the walls' height over the floor, metres
  // Boxes along the -x, +x and +y walls (cabinets, shelves, chairs), drawn from the scene seed:
  // 0.4-1.0 m wide, 0.35-0.6 m deep, 0.45-1.9 m tall, albedo 0.15-0.7.
  int furniture = 4;
  double floor_albedo = 0.35;  // RGB and IR (a grey carpet or linoleum)
  double wall_albedo = 0.7;    // RGB and IR (painted plaster)
  bool operator==(const RoomOptions&) const = default;
};

// Clutter kinds made in code (each its own maker in props.cc's one table, listed with its
// dimensions by ProceduralClutterKinds): "dark_mug" (a black ceramic mug, 80 mm wide, 95 mm tall,
// albedo 0.03, IR albedo 0.03), "metal_can" (a polished can, 66 x 122 mm, specular),
// "black_box" (a remote or phone, 160 x 80 x 25 mm, albedo 0.02, IR 0.04), and the things of an
// office desk as on the real WG Kinect frame (../shared/data/real/wg_transparent_objects_kinect_
// sample): "keyboard" (a black keyboard, 440 x 150 mm, six rows of raised keys with light
// legends), "monitor" (a flat screen on a stand: a 24" panel, a bright screen in a black bezel, a
// silver foot), "power_strip" (a grey strip of six black sockets, 400 x 55 mm), "mouse" (a black
// mouse, 110 x 62 x 36 mm), "legal_pad" (a yellow writing pad, 216 x 297 mm), "plastic_cup" (a red
// party cup, 120 mm tall); as measured on that frame's own view (kinect_wg_desk.yaml):
// "keyboard_palm_rest" (its ThinkPad keyboard, 305 x 225 mm: seven rows of satin keys with light
// legends, a touchpad and its buttons), "monitor_v_foot" (its screen with a taskbar along the
// screen's foot on a silver V-shaped foot), "glossy_mouse" (IR albedo 0.02: the real mouse
// returns depth on 8 % of its pixels), "bowl" (a bowl upside down, 160 mm wide, 65 mm tall, pink
// with a white top), "phone" (a dark grey phone, 60 x 115 x 11 mm), "foam_cube" (a black foam
// cube, 100 mm); any opaque library object by name (e.g. cereal_box) is a kind too.
std::vector<std::string> ProceduralClutterKinds();

// A prop at a fixed place on the table in every frame (a desk's layout): upright, the origin of its
// own frame at `at` (table frame, metres; the procedural kinds' origin is their footprint's
// centre), turned by `yaw_deg` about +z (keyboard, monitor and power strip have their long side
// along x, the pad and the phone along y; the monitor's screen faces -y, the camera side), its
// base `height_m` over the table top (0: on the table; a phone on a pad: the pad's thickness). Its
// origin must lie over the table and all of it before the wall (an Error otherwise); the rest may
// overhang the table's edges, as a stiff pad or keyboard over a desk's edge does when its middle
// rests on the desk. Fixed props are not checked against each other (a layout is the user's).
struct FixedProp {
  std::string kind;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;
  double height_m = 0.0;
  bool operator==(const FixedProp&) const = default;
};

struct ClutterOptions {
  int count_min = 0, count_max = 0;  // props per arrangement, uniform in [min, max]; 0: none
  std::vector<std::string> kinds = {"dark_mug", "metal_can", "black_box"};
  // Distance of a prop's footprint centre from the centre of the objects' footprints, metres.
  Eigen::Vector2d radius = Eigen::Vector2d(0.10, 0.30);
  double min_gap = 0.01;         // metres between footprint circles (objects and other props)
  std::vector<FixedProp> fixed;  // placed before the random ones, which keep clear of them
  bool enabled() const { return count_max > 0 || !fixed.empty(); }
  // The kinds with a model: `kinds`, then the fixed props' kinds not among them (prop model
  // kFirstPropId + 1 + k is AllKinds()[k]).
  std::vector<std::string> AllKinds() const;
  bool operator==(const ClutterOptions&) const = default;
};

// The prop models of a scene: the room (when enabled; its furniture drawn from `seed`) and one
// model per clutter kind (when clutter is enabled). Throws Error for an unknown or transparent
// kind.
std::vector<datasets::ObjectModel> MakePropModels(const RoomOptions& room,
                                                  const ClutterOptions& clutter,
                                                  std::uint64_t seed);

// The clutter of one arrangement: first the fixed props at their places (a fixed prop whose
// footprint rectangle comes within min_gap of an object's footprint circle is left out of this
// arrangement: the layout yields to the objects; one whose origin lies off the table or any part
// behind the wall is an Error), then the random
// ones, each upright with a random yaw at a random radius and angle about `centre`, on the table,
// in front of the wall, and min_gap clear of `taken` (the objects' footprints), of the fixed props
// and of the props before it; a prop that finds no place in 200 attempts is left out. A pure
// function of its arguments (`random`: the arrangement's stream).
std::vector<PlacedObject> PlaceClutter(const ClutterOptions& clutter,
                                       const std::vector<datasets::ObjectModel>& prop_models,
                                       const std::vector<Eigen::Vector3d>& taken,  // x, y, radius
                                       const Eigen::Vector2d& centre, const Table& table,
                                       const Wall& wall, std::uint64_t random_key);

}  // namespace glassbench::sim
