#include "methods/lysenkov2012/lysenkov2012.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/parallel.h"

namespace glassbench::engine {
namespace {

struct Fit {
  datasets::Rigid3d cam_from_obj;
  double cost = std::numeric_limits<double>::infinity();
  bool found = false;
};

// Removes the raw (8-connected) invalid regions whose centroid lies off the table before the
// morphology: the invalid band beyond the table's far edge (no surface, or a wall out of range) is
// otherwise joined by the closings to an object standing near that edge, and the joined segment's
// centroid falls off the table, losing the object (the authors' refineGlassMaskByTableHull tests
// the segments only afterwards).
void DropInvalidRegionsOffTable(const SupportPlane& support, cv::Mat* invalid) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(*invalid, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i) {
    keep[static_cast<std::size_t>(i)] =
        PointOnTable({centroids.at<double>(i, 0), centroids.at<double>(i, 1)}, support);
  }
  for (int y = 0; y < labels.rows; ++y) {
    const int* row = labels.ptr<int>(y);
    std::uint8_t* out = invalid->ptr<std::uint8_t>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (out[x] != 0 && !keep[static_cast<std::size_t>(row[x])]) out[x] = 0;
    }
  }
}

bool CheckSub(bool valid, const std::string& prefix, const std::string& sub_error,
              std::string* error) {
  if (!valid && error != nullptr) *error = prefix + "." + sub_error;
  return valid;
}

}  // namespace

bool LysenkovOptions::IsValid(std::string* error) const {
  std::string sub;
  if (!CheckSub(segmentation.IsValid(&sub), "segmentation", sub, error)) return false;
  if (!CheckSub(support_plane.IsValid(&sub), "support_plane", sub, error)) return false;
  if (!CheckSub(training.IsValid(&sub), "training", sub, error)) return false;
  if (!CheckSub(initial_poses.IsValid(&sub), "initial_poses", sub, error)) return false;
  if (!CheckSub(edge_maps.IsValid(&sub), "edge_maps", sub, error)) return false;
  if (!CheckSub(refinement.IsValid(&sub), "refinement", sub, error)) return false;
  if (!CheckSub(plane_sweep.IsValid(&sub), "plane_sweep", sub, error)) return false;
  if (max_refined_hypotheses < 1) {
    if (error) {
      *error = "max_refined_hypotheses must be >= 1 (got " +
               std::to_string(max_refined_hypotheses) + ")";
    }
    return false;
  }
  if (!(max_cost_px > 0.0) || !std::isfinite(max_cost_px)) {
    if (error)
      *error = "max_cost_px must be a finite number > 0 (got " + std::to_string(max_cost_px) + ")";
    return false;
  }
  if (!(max_segment_area_fraction > 0.0 && max_segment_area_fraction <= 1.0)) {
    if (error) {
      *error = "max_segment_area_fraction must lie in (0, 1] (got " +
               std::to_string(max_segment_area_fraction) + ")";
    }
    return false;
  }
  if (!(min_iou_gain >= 0.0 && min_iou_gain <= 1.0)) {
    if (error)
      *error = "min_iou_gain must lie in [0, 1] (got " + std::to_string(min_iou_gain) + ")";
    return false;
  }
  if (!(min_inside_fraction >= 0.0 && min_inside_fraction <= 1.0)) {
    if (error) {
      *error = "min_inside_fraction must lie in [0, 1] (got " +
               std::to_string(min_inside_fraction) + ")";
    }
    return false;
  }
  return true;
}

double ScoreFromCost(double cost_px) { return 1.0 / (1.0 + std::max(0.0, cost_px)); }

LysenkovOptions Lysenkov2012PaperOptions() {
  LysenkovOptions o;
  o.refinement.use_reverse_cost = false;
  o.use_plane_sweep = false;
  o.several_objects_per_segment = false;
  o.use_extended_icp2d = false;
  o.initial_poses.symmetric_chamfer = false;
  o.initial_poses.align_to_viewing_ray = false;
  o.drop_off_table_regions_first = false;
  o.max_segment_area_fraction = 1.0;
  o.crease_surface_edges = false;
  o.every_model_alone = true;
  return o;
}

LysenkovOptions EffectiveOptions(const LysenkovOptions& options) {
  LysenkovOptions o = options;
  if (!o.use_extended_icp2d) {
    // Besl-McKay point-to-point ICP over every pair of the two point sets, from the Procrustes
    // start (rotation 0) only, on every template: one ICP run (the coarse stage on all points,
    // then the fine one, continues it to the same iteration limit).
    o.initial_poses.icp.closed_polylines = false;
    o.initial_poses.icp.bidirectional = false;
    o.initial_poses.icp.tangential_weight = 1.0;
    o.initial_poses.icp.trim_fraction = 1.0;
    o.initial_poses.num_initial_rotations = 1;
    o.initial_poses.coarse_max_points = 0;
    o.initial_poses.refine_ratio = std::numeric_limits<double>::infinity();
  }
  o.training.surface_edges = o.crease_surface_edges
                                 ? TrainingOptions::SurfaceEdgeSource::kCreases
                                 : TrainingOptions::SurfaceEdgeSource::kCannyViews;
  // One way of drawing silhouettes for the templates and the refinement alike (the options bind the
  // training's).
  o.refinement.silhouette = o.training.silhouette;
  return o;
}

Lysenkov2012Estimator::Lysenkov2012Estimator(std::string name, const LysenkovOptions& options)
    : name_(std::move(name)), options_(EffectiveOptions(options)) {
  RequireValid(options_, name_ + " options");
}

void Lysenkov2012Estimator::Train(const TrainingData& data) {
  const std::vector<datasets::ObjectModel>& models = data.models;
  const datasets::CameraIntrinsics& camera = data.camera;
  std::string error;
  if (!camera.IsValid(&error)) throw Error(name_ + " training camera", error);
  if (models.empty()) throw Error(name_, "no models to train (got an empty model list)");
  for (const datasets::ObjectModel& model : models) {
    if (model.mesh.vertices.empty()) {
      throw Error("model " + std::to_string(model.id) + " (" + model.name + ")",
                  "has no points to train on");
    }
  }
  // Models train independently, in parallel, each into its own slot (the order stays the models').
  std::vector<TrainedObject> trained(models.size());
  datasets::ParallelFor(std::size_t{0}, models.size(), [&](std::size_t i) {
    trained[i] = TrainObject(models[i], camera, options_.training);
  });
  trained_ = std::move(trained);
}

std::optional<SegmentFit> Lysenkov2012Estimator::FitModel(
    const TrainedObject& object, const Segment& segment, const EdgeMaps& maps,
    const datasets::CameraIntrinsics& camera, const Plane3d* plane,
    std::vector<datasets::StageTime>* times) const {
  std::vector<PoseHypothesis> hypotheses;
  {
    StageTimer timer(times, "initial_poses");
    hypotheses = EstimateInitialPoses(object, segment.contour, maps.silhouette_distance,
                                      options_.initial_poses);
  }
  if (hypotheses.size() > static_cast<std::size_t>(options_.max_refined_hypotheses)) {
    hypotheses.resize(static_cast<std::size_t>(options_.max_refined_hypotheses));
  }
  auto refine = [&](const PoseHypothesis& h) -> Fit {
    if (!options_.refine) {
      StageTimer timer(times, "scoring");
      return {h.cam_from_obj,
              PoseCost(object.model, h.cam_from_obj, maps, camera, options_.refinement), true};
    }
    RefinementResult refined;
    {
      StageTimer timer(times, "refinement");
      refined = RefinePose(object.model, h.cam_from_obj, maps, camera, options_.refinement);
    }
    if (plane != nullptr) {
      StageTimer timer(times, "plane_constraint");
      refined = RefinePoseOnPlane(object.model, refined.cam_from_obj, *plane, maps, camera,
                                  options_.refinement);
    }
    return {refined.cam_from_obj, refined.cost, true};
  };
  // Minimum cost; ties keep the better initial hypothesis (the earlier one).
  Fit best;
  for (const PoseHypothesis& h : hypotheses) {
    const Fit fit = refine(h);
    if (fit.cost < best.cost) best = fit;
  }
  // The plane sweep only where the templates found no good fit: a segment the model explains
  // needs no other starts, and the sweep's hypotheses cost as much to refine as the templates'.
  if (plane != nullptr && options_.use_plane_sweep &&
      !(best.cost <= options_.plane_sweep_below_cost_px)) {
    std::vector<PoseHypothesis> sweep;
    {
      StageTimer timer(times, "plane_sweep");
      sweep = PlaneSweepPoses(object, segment, maps, *plane, options_.plane_sweep);
    }
    for (const PoseHypothesis& h : sweep) {
      const Fit fit = refine(h);
      if (fit.cost < best.cost) best = fit;
    }
  }
  if (!best.found || !std::isfinite(best.cost)) return std::nullopt;
  SegmentFit d;
  d.obj_id = object.model.obj_id;
  d.cost = best.cost;
  d.cam_from_obj = best.cam_from_obj;
  d.segment_contour = segment.contour;
  return d;
}

EstimationResult Lysenkov2012Estimator::Estimate(const datasets::Observation& obs,
                                                 const OracleInputs& oracle) const {
  LysenkovResult r = EstimateWithFits(obs, oracle);
  // What the overlay draws: every segment (yellow); each recognised fit's silhouette (green),
  // labelled with obj_id and cost, and its projected surface-edge points (red).
  std::vector<DebugPrimitive>& debug = r.result.debug;
  auto to_float = [](const std::vector<cv::Point>& c) {
    return std::vector<cv::Point2f>(c.begin(), c.end());
  };
  for (const SegmentFit& d : r.fits) {
    debug.push_back({DebugPrimitive::Kind::kContour, to_float(d.segment_contour), "",
                     cv::Scalar(0, 255, 255), 1});
  }
  for (const SegmentFit& d : r.fits) {
    if (!d.recognised) continue;
    if (!d.fitted_contour.empty()) {
      debug.push_back({DebugPrimitive::Kind::kContour, to_float(d.fitted_contour), "",
                       cv::Scalar(0, 220, 0), 2});
    }
    debug.push_back(
        {DebugPrimitive::Kind::kPoints, d.surface_edge_points, "", cv::Scalar(0, 0, 255), 1});
    if (!d.fitted_contour.empty()) {
      const cv::Rect box = cv::boundingRect(d.fitted_contour);
      std::ostringstream label;
      label << "obj " << d.obj_id << "  cost " << std::fixed;
      label.precision(2);
      label << d.cost;
      debug.push_back(
          {DebugPrimitive::Kind::kText,
           {cv::Point2f(static_cast<float>(box.x), static_cast<float>(std::max(12, box.y - 4)))},
           label.str(),
           cv::Scalar(0, 220, 0),
           1});
    }
  }
  return std::move(r.result);
}

LysenkovResult Lysenkov2012Estimator::EstimateWithFits(const datasets::Observation& obs,
                                                       const OracleInputs& oracle) const {
  if (trained_.empty()) throw Error(name_, "Estimate called before Train");
  const datasets::CameraIntrinsics& camera = trained_.front().camera;
  if (!(obs.intrinsics == camera)) {
    throw Error(
        name_ + " scene " + std::to_string(obs.scene_id) + " image " + std::to_string(obs.im_id),
        "intrinsics differ from those the models were trained for (train again per camera)");
  }
  LysenkovResult out;
  EstimationResult& result = out.result;

  // 1. The support plane first: segments off the table are dropped before GrabCut, whose cost
  // grows with the region (the invalid depth beyond the table's edge or on a far wall can cover a
  // third of the frame).
  std::optional<SupportPlane> support;
  if (options_.use_support_plane) {
    StageTimer timer(&result.stage_times, "support_plane");
    support = FindSupportPlane(obs.depth, camera, options_.support_plane);
    if (!support) {
      result.status = EstimationStatus::kNoSupportPlane;
      return out;
    }
  }
  const double max_area_px = options_.max_segment_area_fraction * camera.width * camera.height;
  auto off_table = [&](const Segment& s) {
    return s.area_px > max_area_px || (support && !SegmentOnTable(s, *support));
  };

  // 2. Segments (V-A).
  std::vector<Segment> segments;
  {
    StageTimer timer(&result.stage_times, "segmentation");
    if (options_.use_oracle_mask) {
      if (!oracle.provided) {
        throw Error(name_, "needs the oracle masks (OracleInputs), got none");
      }
      // The oracle mask is the objects' own: the table test would only repeat what it knows.
      segments =
          SegmentsFromMask(oracle.ObjectMask(obs.depth.size()), options_.segmentation.min_area_px);
    } else {
      cv::Mat invalid = InvalidDepthMask(obs.depth, obs.depth_ignore_mask);
      if (support && options_.drop_off_table_regions_first) {
        DropInvalidRegionsOffTable(*support, &invalid);
      }
      const cv::Mat regions = CleanInvalidMask(invalid, options_.segmentation);
      segments = SegmentsFromMask(regions, options_.segmentation.min_area_px);
      std::erase_if(segments, off_table);
      if (options_.segmentation.use_grabcut && !segments.empty()) {
        cv::Mat kept = cv::Mat::zeros(regions.size(), CV_8UC1);
        for (const Segment& s : segments) kept |= s.mask;
        segments = SegmentsFromMask(RefineWithGrabCut(obs.rgb, kept, options_.segmentation),
                                    options_.segmentation.min_area_px);
        std::erase_if(segments, off_table);
      }
    }
  }

  // 3-5. Every model on every segment.
  for (std::size_t si = 0; si < segments.size(); ++si) {
    const Segment& segment = segments[si];
    EdgeMaps maps;
    {
      StageTimer timer(&result.stage_times, "edge_maps");
      maps = BuildEdgeMaps(obs.rgb, segment.mask, segment.contour, options_.edge_maps);
    }
    // The models are fitted in parallel (each fit reads only shared const data); each writes its
    // own slot and stage times, merged in model order, so the result never depends on threads.
    std::vector<std::optional<SegmentFit>> slots(trained_.size());
    std::vector<std::vector<datasets::StageTime>> slot_times(trained_.size());
    datasets::ParallelFor(std::size_t{0}, trained_.size(), [&](std::size_t mi) {
      slots[mi] = FitModel(trained_[mi], segment, maps, camera, support ? &support->plane : nullptr,
                           &slot_times[mi]);
      if (slots[mi]) slots[mi]->segment_index = static_cast<int>(si);
    });
    std::vector<SegmentFit> fits;
    for (std::size_t mi = 0; mi < trained_.size(); ++mi) {
      for (const datasets::StageTime& t : slot_times[mi]) AddStageTime(&result.stage_times, t);
      if (slots[mi]) fits.push_back(std::move(*slots[mi]));
    }
    if (fits.empty()) continue;

    // 6. Recognition (V-E): the model of minimum cost explains the segment, if any does. A segment
    // may hold more than one object (overlapping glasses form one invalid region): further fits,
    // in cost order, are recognised too when they explain a part of the segment the accepted ones
    // do not (the union's IoU with the segment grows by min_iou_gain) while lying mostly inside it.
    std::sort(fits.begin(), fits.end(), [](const SegmentFit& a, const SegmentFit& b) {
      return std::tie(a.cost, a.obj_id) < std::tie(b.cost, b.obj_id);
    });
    cv::Mat explained = cv::Mat::zeros(segment.mask.size(), CV_8UC1);
    double explained_iou = 0.0;
    const double segment_area = std::max(1, cv::countNonZero(segment.mask));
    bool any = false;
    // Whether each fit, its model trained alone, would be recognised (every_model_alone).
    std::vector<std::uint8_t> alone(fits.size(), 0);
    for (std::size_t fi = 0; fi < fits.size(); ++fi) {
      SegmentFit& d = fits[fi];
      const TrainedObject& object =
          *std::find_if(trained_.begin(), trained_.end(),
                        [&](const TrainedObject& t) { return t.model.obj_id == d.obj_id; });
      const Silhouette silhouette =
          RenderSilhouette(object.model, d.cam_from_obj, camera, options_.refinement.silhouette);
      d.fitted_contour = silhouette.contour;
      for (const Eigen::Vector3d& p : object.model.surface_edge_points_in_obj) {
        const Eigen::Vector3d p_in_cam = d.cam_from_obj * p;
        if (p_in_cam.z() <= 0.0) continue;
        const Eigen::Vector2d uv = camera.Project(p_in_cam);
        d.surface_edge_points.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
      }
      if (d.cost > options_.max_cost_px || silhouette.empty()) continue;
      cv::Mat mask = cv::Mat::zeros(segment.mask.size(), CV_8UC1);
      const cv::Rect inside = silhouette.roi & cv::Rect(0, 0, mask.cols, mask.rows);
      if (inside.empty()) continue;
      silhouette.mask(cv::Rect(inside.tl() - silhouette.roi.tl(), inside.size()))
          .copyTo(mask(inside));
      alone[fi] = 1;
      if (any && !options_.several_objects_per_segment) continue;
      const double area = std::max(1, cv::countNonZero(mask));
      const double in_segment = cv::countNonZero(mask & segment.mask) / area;
      const cv::Mat with = explained | mask;
      const double overlap = cv::countNonZero(with & segment.mask);
      const double iou = overlap / (segment_area + cv::countNonZero(with) - overlap);
      if (any && (iou < explained_iou + options_.min_iou_gain ||
                  in_segment < options_.min_inside_fraction)) {
        continue;
      }
      d.recognised = true;
      any = true;
      explained = with;
      explained_iou = iou;
    }
    for (std::size_t fi = 0; fi < fits.size(); ++fi) {
      SegmentFit& d = fits[fi];
      const bool every =
          options_.report_every_model && (options_.every_model_alone ? alone[fi] != 0 : any);
      if ((any && d.recognised) || every) {
        result.estimates.push_back(
            {obs.scene_id, obs.im_id, d.obj_id, ScoreFromCost(d.cost), d.cam_from_obj, -1.0});
      }
      out.fits.push_back(std::move(d));
    }
  }

  FinishResult(&result);
  return out;
}

namespace {

// The options a suite or the CLI may set, each bound to one field of LysenkovOptions.
const OptionBinder<LysenkovOptions>& Binder() {
  using O = LysenkovOptions;
  static const OptionBinder<O> binder = [] {
    OptionBinder<O> b;
    b.Bool("use_grabcut", "refine the invalid-depth segments with GrabCut on the RGB image",
           [](O& o) -> bool& { return o.segmentation.use_grabcut; })
        .Bool("use_support_plane", "find the table, drop segments off it, constrain poses to it",
              [](O& o) -> bool& { return o.use_support_plane; })
        .Bool("refine", "refine the initial poses (LM-ICP and the plane QP)",
              [](O& o) -> bool& { return o.refine; })
        .Bool("use_surface_edges",
              "refine against the surface-edge model too, not only silhouettes",
              [](O& o) -> bool& { return o.refinement.use_surface_edges; })
        .Bool("use_plane_sweep", "add plane-sweep hypotheses when the template fits are poor",
              [](O& o) -> bool& { return o.use_plane_sweep; })
        .Bool("report_every_model", "write every model's fit of a kept segment (Fig. 8 + Fig. 9)",
              [](O& o) -> bool& { return o.report_every_model; })
        .Double("max_cost_px", 1e-9, 1000.0, "recognition threshold on the fit cost, px",
                [](O& o) -> double& { return o.max_cost_px; })
        .Double("plane_sweep_below_cost_px", 0.0, 1000.0,
                "run the plane sweep when the best template fit costs more than this, px",
                [](O& o) -> double& { return o.plane_sweep_below_cost_px; })
        .Double("min_iou_gain", 0.0, 1.0, "IoU gain that recognises a further object in a segment",
                [](O& o) -> double& { return o.min_iou_gain; })
        .Double("min_inside_fraction", 0.0, 1.0,
                "fraction of a further object's silhouette inside its segment",
                [](O& o) -> double& { return o.min_inside_fraction; })
        .Double("max_segment_area_fraction", 0.0, 1.0,
                "segments larger than this fraction of the image are dropped",
                [](O& o) -> double& { return o.max_segment_area_fraction; })
        .Bool("every_model_alone",
              "with report_every_model: a model's fit only where it alone would be recognised",
              [](O& o) -> bool& { return o.every_model_alone; })
        .Bool("use_reverse_cost", "glassbench: the cost's reverse term (test contour to model)",
              [](O& o) -> bool& { return o.refinement.use_reverse_cost; })
        .Bool("several_objects_per_segment", "glassbench: recognise several objects in a segment",
              [](O& o) -> bool& { return o.several_objects_per_segment; })
        .Bool("use_extended_icp2d",
              "glassbench: point-to-line, two-way, trimmed 2D ICP from several rotations",
              [](O& o) -> bool& { return o.use_extended_icp2d; })
        .Bool("symmetric_chamfer", "glassbench: two-sided Chamfer score of the templates",
              [](O& o) -> bool& { return o.initial_poses.symmetric_chamfer; })
        .Bool("align_to_viewing_ray",
              "glassbench: perspective correction of the eq. 5 pose (turn to the viewing ray)",
              [](O& o) -> bool& { return o.initial_poses.align_to_viewing_ray; })
        .Bool("drop_off_table_regions_first",
              "glassbench: drop invalid regions off the table before the morphology",
              [](O& o) -> bool& { return o.drop_off_table_regions_first; })
        .Bool("crease_surface_edges",
              "glassbench: surface-edge model from mesh creases (false: Canny on training views)",
              [](O& o) -> bool& { return o.crease_surface_edges; })
        .Int("max_refined_hypotheses", 1, 100, "hypotheses refined per segment and model",
             [](O& o) -> int& { return o.max_refined_hypotheses; })
        .Int("num_tilts", 1, 1000, "template tilts R_x over 0-90 deg (10: the paper's)",
             [](O& o) -> int& { return o.training.num_tilts; })
        .Int("num_yaws", 1, 1000,
             "template yaws R_y of non-symmetric objects (10: the paper's 100 templates)",
             [](O& o) -> int& { return o.training.num_yaws; })
        .Int("point_closing_radius_px", 0, 50,
             "point-cloud models: R > 0 one pixel per point and an elliptical closing of 2R+1 px, "
             "as "
             "the authors' code (R = 10); 0 a disc per point (splat_radius_factor)",
             [](O& o) -> int& { return o.training.silhouette.point_closing_radius_px; })
        .Double("splat_radius_factor", 0.05, 10.0,
                "point-cloud models: each point's disc in the silhouettes, radius as a multiple of "
                "the points' median spacing",
                [](O& o) -> double& { return o.training.splat_radius_factor; });
    return b;
  }();
  return binder;
}

// glassbench's additions, each an option: its name, glassbench's value, the paper's value (that of
// Lysenkov2012PaperOptions()), the row that removes it from lysenkov2012/glassbench, and that
// row's description.
struct Addition {
  const char* option;
  OptionValue glassbench_value;
  OptionValue paper_value;
  const char* row;
  const char* description;
};

const std::vector<Addition>& Additions() {
  static const std::vector<Addition> additions = {
      {"use_reverse_cost", true, false, "glassbench/no-reverse-cost",
       "lysenkov2012/glassbench with the paper's one-sided cost (no test-to-model term)"},
      {"use_plane_sweep", true, false, "glassbench/no-plane-sweep",
       "lysenkov2012/glassbench without the plane-sweep hypotheses"},
      {"several_objects_per_segment", true, false, "glassbench/one-object-per-segment",
       "lysenkov2012/glassbench recognising one object per segment (the paper's V-E)"},
      {"use_extended_icp2d", true, false, "glassbench/paper-icp2d",
       "lysenkov2012/glassbench with the paper's 2D ICP (point-to-point, one start)"},
      {"symmetric_chamfer", true, false, "glassbench/one-sided-chamfer",
       "lysenkov2012/glassbench scoring templates by the one-sided Chamfer distance"},
      {"align_to_viewing_ray", true, false, "glassbench/weak-perspective",
       "lysenkov2012/glassbench with the eq. 5 pose uncorrected (weak perspective)"},
      {"drop_off_table_regions_first", true, false, "glassbench/table-filter-after-morphology",
       "lysenkov2012/glassbench testing segments against the table only after the morphology"},
      {"max_segment_area_fraction", 0.1, 1.0, "glassbench/no-segment-size-limit",
       "lysenkov2012/glassbench keeping segments of any size"},
      {"crease_surface_edges", true, false, "glassbench/canny-surface-edges",
       "lysenkov2012/glassbench with the paper's surface-edge model (Canny on training views)"},
  };
  return additions;
}

// The row settings of lysenkov2012/glassbench: every addition on, every_model_alone off (its
// behaviour before the paper's method got its own name; docs/reproductions/lysenkov2012.md).
std::map<std::string, OptionValue> GlassbenchSettings() {
  std::map<std::string, OptionValue> set;
  for (const Addition& a : Additions()) set[a.option] = a.glassbench_value;
  set["every_model_alone"] = false;
  return set;
}

}  // namespace

MethodEntry Lysenkov2012Method() {
  MethodEntry m;
  m.info = {"lysenkov2012", "papers/000",
            "Lysenkov et al. RSS 2012: silhouettes of transparent objects from invalid depth",
            MethodNeeds{}};
  // The method's defaults are the paper's; lysenkov2012/glassbench's row switches its additions on.
  m.options = Binder().Specs(Lysenkov2012PaperOptions());
  m.variants = {
      {"",
       "papers/000 as published: invalid-depth + GrabCut segmentation, templates, LM-ICP with the "
       "one-sided cost, support-plane constraint, recognition by minimum cost",
       {},
       {}},
      {"no-grabcut",
       "lysenkov2012 (the paper's) with the invalid-depth mask as the segmentation",
       {{"use_grabcut", false}},
       {}},
      {"no-plane",
       "lysenkov2012 (the paper's) without the support plane (no table filter, unconstrained "
       "poses)",
       {{"use_support_plane", false}},
       {}},
      {"no-surface-edges",
       "lysenkov2012 (the paper's) refining against the silhouette only (no surface-edge model)",
       {{"use_surface_edges", false}},
       {}},
      {"no-refine",
       "lysenkov2012's (the paper's) initial poses only (Procrustes + ICP + eq. 5, best Chamfer)",
       {{"refine", false}},
       {}},
      {"oracle-mask",
       "ORACLE: lysenkov2012 (the paper's) segmenting from the ground-truth visible masks",
       {},
       OracleNeeds{.masks = true}},
      {"glassbench",
       "glassbench's method: lysenkov2012 with every addition (reverse cost term, plane sweep, "
       "several objects per segment, extended 2D ICP, perspective correction, ...)",
       GlassbenchSettings(),
       {}},
  };
  for (const Addition& a : Additions()) {
    std::map<std::string, OptionValue> set = GlassbenchSettings();
    set[a.option] = a.paper_value;
    m.variants.push_back({a.row, a.description, std::move(set), {}});
  }
  m.factory = [](const EstimatorConfig& config) -> std::unique_ptr<PoseEstimator> {
    LysenkovOptions options = Lysenkov2012PaperOptions();
    Binder().Apply(config.options, &options);
    options.use_oracle_mask = config.oracle.masks;
    return std::make_unique<Lysenkov2012Estimator>(config.variant, options);
  };
  return m;
}

}  // namespace glassbench::engine
