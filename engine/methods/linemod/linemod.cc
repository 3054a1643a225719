#include "methods/linemod/linemod.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd/linemod.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/engine/depth_agreement.h"
#include "glassbench/engine/point_cloud.h"

namespace glassbench::engine {

namespace {

// Mask pixels a template keeps for the depth offset and for selecting ICP's scene points.
constexpr int kMaxDepthPixels = 400;
// Pairs of (scene, template) depth the offset needs; fewer: the template's own depth is used.
constexpr int kMinDepthPairs = 10;

std::string ClassId(int obj_id) { return "obj_" + std::to_string(obj_id); }

double BoxIou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

// Depth in metres (0 or NaN = none) as linemod's millimetres.
cv::Mat DepthMillimetres(const cv::Mat& depth_m) {
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* in = depth_m.ptr<float>(v);
    std::uint16_t* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const float d = in[u];
      o[u] = (std::isfinite(d) && d > 0.0f)
                 ? static_cast<std::uint16_t>(std::min(65535.0f, std::round(d * 1000.0f)))
                 : std::uint16_t{0};
    }
  }
  return out;
}

float DepthAt(const cv::Mat& depth_m, int u, int v) {
  if (u < 0 || v < 0 || u >= depth_m.cols || v >= depth_m.rows) return 0.0f;
  const float d = depth_m.at<float>(v, u);
  return std::isfinite(d) && d > 0.0f ? d : 0.0f;
}

double Median(std::vector<double> values) {
  GB_CHECK(!values.empty());
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  return values[mid];
}

}  // namespace

// One template: the view's pose and what the initial pose needs.
struct LinemodTemplate {
  int obj_id = 0;
  datasets::Rigid3d cam_from_obj;      // of the training view
  cv::Size size;                       // the feature box at level 0, px
  Eigen::Vector2d centre_offset_px;    // model centre's projection minus the anchor
  Eigen::Vector3d centre_in_cam;       // model centre in the training camera
  std::vector<cv::Point> mask_pixels;  // mask pixels on the ICP stride grid, relative to the anchor
  std::vector<cv::Point> depth_pixels;  // sampled mask pixels with training depth, ditto
  std::vector<float> depth_m;           // their training depth
};

struct LinemodModel {
  int obj_id = 0;
  Eigen::Vector3d centre_in_obj = Eigen::Vector3d::Zero();  // mean of the surface samples
  PointCloud samples;                                       // obj frame, with normals
  std::unique_ptr<IcpTarget> target;
};

struct LinemodEstimator::Impl {
  cv::Ptr<cv::linemod::Detector> detector;
  std::vector<LinemodModel> models;
  std::map<std::string, std::vector<LinemodTemplate>> templates;  // class id -> by template_id
  std::map<std::string, int> obj_of_class;
  int refused = 0;
  int multiple = 80;  // image sizes padded to multiples of this
};

std::vector<cv::Mat> LinemodSources(const datasets::Observation& obs, int multiple) {
  GB_CHECK(multiple >= 1);
  if (obs.rgb.empty() || obs.rgb.type() != CV_8UC3)
    throw Error("linemod", "the observation needs a BGR image (CV_8UC3)");
  if (obs.depth.empty() || obs.depth.type() != CV_32FC1 || obs.depth.size() != obs.rgb.size()) {
    throw Error("linemod", "the observation needs a CV_32FC1 depth image of the BGR image's size");
  }
  const int pad_x = (multiple - obs.rgb.cols % multiple) % multiple;
  const int pad_y = (multiple - obs.rgb.rows % multiple) % multiple;
  std::vector<cv::Mat> sources = {obs.rgb, DepthMillimetres(obs.depth)};
  if (pad_x > 0 || pad_y > 0) {
    for (cv::Mat& m : sources) {
      cv::copyMakeBorder(m, m, 0, pad_y, 0, pad_x, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    }
  }
  return sources;
}

bool LinemodOptions::IsValid(std::string* error) const {
  if (!(threshold > 0.0 && threshold <= 100.0))
    return FailValidation(error,
                          "threshold must lie in (0, 100] (got " + std::to_string(threshold) + ")");
  if (!(nms_iou >= 0.0 && nms_iou <= 1.0))
    return FailValidation(error,
                          "nms_iou must lie in [0, 1] (got " + std::to_string(nms_iou) + ")");
  if (num_candidates < 1)
    return FailValidation(
        error, "num_candidates must be >= 1 (got " + std::to_string(num_candidates) + ")");
  if (max_instances < 1 || max_instances > num_candidates) {
    return FailValidation(error, "max_instances must lie in [1, num_candidates] (got " +
                                     std::to_string(max_instances) + ")");
  }
  if (depth_stride_px < 1)
    return FailValidation(
        error, "depth_stride_px must be >= 1 (got " + std::to_string(depth_stride_px) + ")");
  if (max_icp_points < 10)
    return FailValidation(
        error, "max_icp_points must be >= 10 (got " + std::to_string(max_icp_points) + ")");
  if (!ValidIcpRefinement(icp_iterations, min_correspondence_m, max_correspondence_m,
                          model_sample_spacing_m, error))
    return false;
  if (!(agreement_tolerance_m > 0.0)) {
    return FailValidation(error, "agreement_tolerance_m must be > 0 (got " +
                                     std::to_string(agreement_tolerance_m) + ")");
  }
  return true;
}

IcpOptions LinemodOptions::Icp() const {
  IcpOptions o;
  o.metric = IcpMetric::kPointToPlane;
  o.max_iterations = icp_iterations;
  o.max_correspondence_m = max_correspondence_m;
  o.min_correspondence_m = min_correspondence_m;
  return o;
}

LinemodEstimator::LinemodEstimator(std::string name, const LinemodOptions& options)
    : name_(std::move(name)), options_(options) {
  RequireValid(options_, name_ + " options");
}

LinemodEstimator::~LinemodEstimator() = default;

int LinemodEstimator::templates() const { return impl_ ? impl_->detector->numTemplates() : 0; }
int LinemodEstimator::templates_refused() const { return impl_ ? impl_->refused : 0; }

void LinemodEstimator::Train(const TrainingData& data) {
  if (data.models.empty()) throw Error(name_, "no models to train (got an empty model list)");
  auto impl = std::make_unique<Impl>();
  impl->detector = cv::linemod::getDefaultLINEMOD();
  // Each level's size must divide by its T, the level's size being the image's / 2^level.
  int multiple = 1;
  for (int l = 0; l < impl->detector->pyramidLevels(); ++l)
    multiple = std::lcm(multiple, impl->detector->getT(l) << l);
  impl->multiple = multiple;

  std::map<int, const LinemodModel*> model_of;
  for (const datasets::ObjectModel& m : data.models) {
    LinemodModel model;
    model.obj_id = m.id;
    model.samples = SampleModelForMatching(m, 0, options_.model_sample_spacing_m);
    for (const Eigen::Vector3d& p : model.samples.points) model.centre_in_obj += p;
    model.centre_in_obj /= static_cast<double>(model.samples.size());
    model.target = std::make_unique<IcpTarget>(model.samples.points, model.samples.normals);
    impl->models.push_back(std::move(model));
  }
  for (const LinemodModel& m : impl->models) model_of[m.obj_id] = &m;

  int used = 0;
  for (std::size_t i = 0; i < data.views.size(); ++i) {
    const TrainingView& view = data.views[i];
    const auto model_it = model_of.find(view.obj_id);
    if (model_it == model_of.end()) continue;  // a view of an object not looked for
    const std::string where = name_ + " training view " + std::to_string(i) + " (obj " +
                              std::to_string(view.obj_id) + ", scene " +
                              std::to_string(view.observation.scene_id) + " image " +
                              std::to_string(view.observation.im_id) + ")";
    const datasets::Observation& obs = view.observation;
    if (view.mask.empty() || view.mask.type() != CV_8UC1 || view.mask.size() != obs.rgb.size())
      throw Error(where, "needs a CV_8UC1 mask of the image's size");
    ++used;
    const std::vector<cv::Mat> sources = LinemodSources(obs, multiple);
    cv::Mat mask;
    cv::copyMakeBorder(view.mask, mask, 0, sources[0].rows - obs.rgb.rows, 0,
                       sources[0].cols - obs.rgb.cols, cv::BORDER_CONSTANT, cv::Scalar(0));
    const std::string class_id = ClassId(view.obj_id);
    cv::Rect box;
    const int template_id = impl->detector->addTemplate(sources, class_id, mask, &box);
    if (template_id < 0) {
      ++impl->refused;
      continue;
    }
    impl->obj_of_class[class_id] = view.obj_id;
    const cv::linemod::Template& level0 =
        impl->detector->getTemplates(class_id, template_id).front();
    LinemodTemplate t;
    t.obj_id = view.obj_id;
    t.cam_from_obj = view.cam_from_obj;
    t.size = cv::Size(level0.width, level0.height);
    t.centre_in_cam = view.cam_from_obj * model_it->second->centre_in_obj;
    t.centre_offset_px = obs.intrinsics.Project(t.centre_in_cam) - Eigen::Vector2d(box.x, box.y);
    std::vector<cv::Point> with_depth;
    for (int v = 0; v < view.mask.rows; ++v) {
      const std::uint8_t* row = view.mask.ptr<std::uint8_t>(v);
      for (int u = 0; u < view.mask.cols; ++u) {
        if (row[u] == 0) continue;
        const cv::Point rel(u - box.x, v - box.y);
        if (u % options_.depth_stride_px == 0 && v % options_.depth_stride_px == 0)
          t.mask_pixels.push_back(rel);
        if (DepthAt(obs.depth, u, v) > 0.0f) with_depth.push_back(cv::Point(u, v));
      }
    }
    const std::size_t step =
        std::max<std::size_t>(1, (with_depth.size() + kMaxDepthPixels - 1) / kMaxDepthPixels);
    for (std::size_t k = 0; k < with_depth.size(); k += step) {
      const cv::Point& p = with_depth[k];
      t.depth_pixels.push_back(cv::Point(p.x - box.x, p.y - box.y));
      t.depth_m.push_back(DepthAt(obs.depth, p.x, p.y));
    }
    std::vector<LinemodTemplate>& list = impl->templates[class_id];
    GB_CHECK(static_cast<int>(list.size()) == template_id);
    list.push_back(std::move(t));
  }
  if (used == 0) {
    throw Error(name_, "no training views of the models (got " + std::to_string(data.views.size()) +
                           " views): linemod learns from a train split");
  }
  impl_ = std::move(impl);
}

EstimationResult LinemodEstimator::Estimate(const datasets::Observation& observation,
                                            const OracleInputs&) const {
  return EstimateWithCandidates(observation).result;
}

LinemodResult LinemodEstimator::EstimateWithCandidates(const datasets::Observation& obs) const {
  if (!impl_) throw Error(name_, "Estimate before Train");
  RequireValid(obs.intrinsics, name_ + " observation intrinsics");
  LinemodResult out;
  EstimationResult& result = out.result;
  const datasets::CameraIntrinsics& camera = obs.intrinsics;
  if (impl_->detector->numTemplates() == 0) {  // every view refused (glass only)
    FinishResult(&result);
    return out;
  }

  std::vector<cv::linemod::Match> matches;
  {
    StageTimer timer(&result.stage_times, "linemod_match");
    const std::vector<cv::Mat> sources = LinemodSources(obs, impl_->multiple);
    impl_->detector->match(sources, static_cast<float>(options_.threshold), matches);
  }
  out.matches = static_cast<int>(matches.size());

  // Per object: greedy suppression over its matches in OpenCV's order (similarity desc, then
  // template id), made total by the position so that the result never depends on sort stability.
  std::stable_sort(matches.begin(), matches.end(),
                   [](const cv::linemod::Match& a, const cv::linemod::Match& b) {
                     return std::make_tuple(a.class_id, -a.similarity, a.template_id, a.y, a.x) <
                            std::make_tuple(b.class_id, -b.similarity, b.template_id, b.y, b.x);
                   });
  std::vector<LinemodCandidate>& candidates = out.candidates;
  std::map<std::string, std::vector<cv::Rect>> kept_boxes;
  for (const cv::linemod::Match& m : matches) {
    std::vector<cv::Rect>& boxes = kept_boxes[m.class_id];
    if (static_cast<int>(boxes.size()) >= options_.num_candidates) continue;
    const LinemodTemplate& t =
        impl_->templates.at(m.class_id).at(static_cast<std::size_t>(m.template_id));
    const cv::Rect box(m.x, m.y, t.size.width, t.size.height);
    bool suppressed = false;
    for (const cv::Rect& b : boxes) suppressed = suppressed || BoxIou(b, box) > options_.nms_iou;
    if (suppressed) continue;
    boxes.push_back(box);
    LinemodCandidate c;
    c.obj_id = t.obj_id;
    c.template_id = m.template_id;
    c.similarity = m.similarity;
    c.box = box;
    candidates.push_back(c);
  }

  // Initial poses and their refinement.
  const IcpOptions icp = options_.Icp();
  const Eigen::Vector3d camera_centre = Eigen::Vector3d::Zero();
  for (LinemodCandidate& c : candidates) {
    const LinemodTemplate& t =
        impl_->templates.at(ClassId(c.obj_id)).at(static_cast<std::size_t>(c.template_id));
    const LinemodModel& model =
        *std::find_if(impl_->models.begin(), impl_->models.end(),
                      [&](const LinemodModel& m) { return m.obj_id == c.obj_id; });
    const cv::Point anchor = c.box.tl();
    std::vector<double> differences;
    for (std::size_t k = 0; k < t.depth_pixels.size(); ++k) {
      const float d =
          DepthAt(obs.depth, anchor.x + t.depth_pixels[k].x, anchor.y + t.depth_pixels[k].y);
      if (d > 0.0f) differences.push_back(static_cast<double>(d) - t.depth_m[k]);
    }
    const double dz =
        static_cast<int>(differences.size()) >= kMinDepthPairs ? Median(differences) : 0.0;
    const Eigen::Vector2d centre_px = Eigen::Vector2d(anchor.x, anchor.y) + t.centre_offset_px;
    const double z = std::max(0.05, t.centre_in_cam.z() + dz);
    const Eigen::Vector3d centre_in_cam((centre_px.x() - camera.cx) / camera.fx * z,
                                        (centre_px.y() - camera.cy) / camera.fy * z, z);
    const Eigen::Matrix3d turn =
        Eigen::Quaterniond::FromTwoVectors(t.centre_in_cam, centre_in_cam).toRotationMatrix();
    datasets::Rigid3d initial;
    initial.rotation = turn * t.cam_from_obj.rotation;
    initial.translation = centre_in_cam - initial.rotation * model.centre_in_obj;
    c.initial_cam_from_obj = initial;
    c.cam_from_obj = initial;
    if (!options_.refine) continue;

    StageTimer timer(&result.stage_times, "icp");
    PointCloud scene;
    for (const cv::Point& rel : t.mask_pixels) {
      const int u = anchor.x + rel.x, v = anchor.y + rel.y;
      const float d = DepthAt(obs.depth, u, v);
      if (d <= 0.0f) continue;
      scene.points.emplace_back((u - camera.cx) / camera.fx * d, (v - camera.cy) / camera.fy * d,
                                d);
    }
    scene = SubsampleEvenly(scene, options_.max_icp_points);
    c.icp_points = static_cast<int>(scene.size());
    if (scene.size() < static_cast<std::size_t>(kMinDepthPairs)) continue;  // no depth: glass
    const IcpResult r = model.target->Align(scene.points, initial.Inverse(), icp, camera_centre);
    c.cam_from_obj = r.target_from_source.Inverse();
    c.verification = r.fitness * MeasureDepthAgreement(model.samples, c.cam_from_obj, obs.depth,
                                                       camera, options_.agreement_tolerance_m)
                                     .Support();
  }

  // Selection: per object the best verified (then most similar) candidates, then across objects.
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const LinemodCandidate& x = candidates[a];
    const LinemodCandidate& y = candidates[b];
    return std::make_tuple(-x.verification, -x.similarity, x.obj_id) <
           std::make_tuple(-y.verification, -y.similarity, y.obj_id);
  });
  std::map<int, int> per_object;
  std::vector<const LinemodCandidate*> kept;
  for (std::size_t i : order) {
    LinemodCandidate& c = candidates[i];
    if (per_object[c.obj_id] >= options_.max_instances) continue;
    bool taken = false;
    for (const LinemodCandidate* k : kept)
      taken = taken || (k->obj_id != c.obj_id && BoxIou(k->box, c.box) > options_.nms_iou);
    if (taken) continue;
    ++per_object[c.obj_id];
    c.kept = true;
    kept.push_back(&c);
  }
  for (const LinemodCandidate* c : kept) {
    result.estimates.push_back({obs.scene_id, obs.im_id, c->obj_id,
                                std::clamp(c->similarity / 100.0, 1e-6, 1.0), c->cam_from_obj,
                                -1.0});
    DebugPrimitive box;
    box.kind = DebugPrimitive::Kind::kContour;
    const cv::Rect& b = c->box;
    box.points = {cv::Point2f(b.x, b.y), cv::Point2f(b.x + b.width, b.y),
                  cv::Point2f(b.x + b.width, b.y + b.height), cv::Point2f(b.x, b.y + b.height)};
    result.debug.push_back(box);
    DebugPrimitive label;
    label.kind = DebugPrimitive::Kind::kText;
    label.points = {cv::Point2f(b.x, std::max(10, b.y - 4))};
    label.text = "obj " + std::to_string(c->obj_id) + " sim " +
                 std::to_string(static_cast<int>(std::round(c->similarity)));
    result.debug.push_back(std::move(label));
  }
  FinishResult(&result);
  return out;
}

namespace {

const OptionBinder<LinemodOptions>& Binder() {
  using O = LinemodOptions;
  static const OptionBinder<O> binder = [] {
    OptionBinder<O> b;
    b.Double("threshold", 1.0, 100.0, "Detector::match similarity threshold, percent",
             [](O& o) -> double& { return o.threshold; })
        .Double("nms_iou", 0.0, 1.0, "template-box IoU above which two matches are one",
                [](O& o) -> double& { return o.nms_iou; })
        .Int("num_candidates", 1, 1000, "matches per object refined and verified",
             [](O& o) -> int& { return o.num_candidates; })
        .Int("max_instances", 1, 1000, "estimates per object and image",
             [](O& o) -> int& { return o.max_instances; })
        .Bool("refine", "ICP refinement and depth verification (false: the template's pose)",
              [](O& o) -> bool& { return o.refine; })
        .Int("depth_stride_px", 1, 64, "pixel spacing of the scene points ICP aligns, px",
             [](O& o) -> int& { return o.depth_stride_px; })
        .Int("max_icp_points", 10, 10000000, "scene points ICP aligns at most",
             [](O& o) -> int& { return o.max_icp_points; })
        .Int("icp_iterations", 1, 1000, "ICP iterations",
             [](O& o) -> int& { return o.icp_iterations; })
        .Double("max_correspondence_m", 0.0001, 1.0, "first ICP correspondence distance, m",
                [](O& o) -> double& { return o.max_correspondence_m; })
        .Double("min_correspondence_m", 0.0001, 1.0,
                "final ICP correspondence distance and inlier distance of the fitness, m",
                [](O& o) -> double& { return o.min_correspondence_m; })
        .Double("model_sample_spacing_m", 0.0005, 0.1,
                "spacing of the model surface samples (ICP target, depth check), m",
                [](O& o) -> double& { return o.model_sample_spacing_m; })
        .Double("agreement_tolerance_m", 0.0001, 1.0,
                "depth agreement tolerance of the verification, m",
                [](O& o) -> double& { return o.agreement_tolerance_m; });
    return b;
  }();
  return binder;
}

}  // namespace

MethodEntry LinemodMethod() {
  MethodEntry m;
  m.info = {"linemod", "",
            "baseline: OpenCV contrib LINEMOD (colour gradients + depth normals, Hinterstoisser et "
            "al. 2012) templates from training views, ICP refinement",
            MethodNeeds{.rgb = true, .depth = true, .training_views = true}};
  m.options = Binder().Specs(LinemodOptions{});
  m.variants = {
      {"",
       "LINEMOD templates of the training views, point-to-plane ICP, depth verification",
       {},
       {}},
      {"no-icp",
       "linemod without refinement: the matched template's pose, the most similar match",
       {{"refine", false}},
       {}},
  };
  m.factory = BoundFactory<LinemodEstimator>(Binder());
  return m;
}

}  // namespace glassbench::engine
