#include "methods/teng_surface/teng_surface.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <tuple>

#include <Eigen/Geometry>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/random.h"
#include "glassbench/engine/icp.h"
#include "glassbench/engine/point_cloud.h"
#include "methods/teng_surface/surface_pose.h"

namespace glassbench::engine {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kHsvBins = 16 * 4 * 4;
constexpr int kMinKeypointsForWords = 10;  // fewer: the ASIFT half is 0 (spec 004 S2)
constexpr int kMaxVocabularyDescriptors = 100000;
constexpr std::uint64_t kCacheVersion = 1;

bool Usable(float z) { return std::isfinite(z) && z > 0.0f; }

cv::Mat L2Normalised(const cv::Mat& row) {
  cv::Mat out = row.clone();
  const double n = cv::norm(out, cv::NORM_L2);
  if (n > 0.0) out /= n;
  return out;
}

// The median of the valid depths in the 3x3 around (u, v); 0 when none.
float MedianDepth3x3(const cv::Mat& depth, int u, int v) {
  float values[9];
  int n = 0;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
      const float z = depth.at<float>(y, x);
      if (Usable(z)) values[n++] = z;
    }
  }
  if (n == 0) return 0.0f;
  std::nth_element(values, values + n / 2, values + n);
  return values[n / 2];
}

Eigen::Vector3d Unproject(const datasets::CameraIntrinsics& c, double u, double v, double z) {
  return {(u - c.cx) / c.fx * z, (v - c.cy) / c.fy * z, z};
}

// The raw-depth points of a segment (every pixel of the mask with valid depth), row order.
std::vector<Eigen::Vector3d> SegmentPoints(const cv::Mat& depth, const cv::Mat& mask,
                                           const cv::Rect& box,
                                           const datasets::CameraIntrinsics& camera,
                                           int max_points) {
  std::vector<Eigen::Vector3d> points;
  for (int v = box.y; v < box.y + box.height; ++v) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    const float* d = depth.ptr<float>(v);
    for (int u = box.x; u < box.x + box.width; ++u)
      if (m[u] != 0 && Usable(d[u])) points.push_back(Unproject(camera, u, v, d[u]));
  }
  if (static_cast<int>(points.size()) > max_points) {
    const std::size_t step =
        (points.size() + max_points - 1) / static_cast<std::size_t>(max_points);
    std::vector<Eigen::Vector3d> kept;
    for (std::size_t i = 0; i < points.size(); i += step) kept.push_back(points[i]);
    points = std::move(kept);
  }
  return points;
}

double RotationAngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / kPi;
}

// 64-bit content hash of bytes (word-wise Mix64 chain).
class ContentHash {
 public:
  void Bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= size; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      h_ = datasets::Mix64(h_ ^ w);
    }
    std::uint64_t tail = size;
    for (; i < size; ++i) tail = (tail << 8) ^ p[i];
    h_ = datasets::Mix64(h_ ^ tail);
  }
  void Value(double x) { Bytes(&x, sizeof x); }
  void Text(const std::string& s) { Bytes(s.data(), s.size()); }
  void Image(const cv::Mat& m) {
    const int header[4] = {m.rows, m.cols, m.type(), m.empty() ? 0 : 1};
    Bytes(header, sizeof header);
    for (int r = 0; r < m.rows; ++r) Bytes(m.ptr(r), m.cols * m.elemSize());
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0x9e3779b97f4a7c15ull;
};

}  // namespace

const std::vector<int>& TengSweepKs() {
  static const std::vector<int> ks = {1, 3, 5, 10, 15, 20, 30, 50};
  return ks;
}

bool TengSurfaceOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) { return FailValidation(error, m); };
  if (k < 1 || k > 50) return fail("k must lie in [1, 50] (got " + std::to_string(k) + ")");
  if (signature != "both" && signature != "hsv" && signature != "asift")
    return fail("signature must be both, hsv or asift (got " + signature + ")");
  if (detector != "asift" && detector != "sift")
    return fail("detector must be asift or sift (got " + detector + ")");
  if (max_crop_px < 32)
    return fail("max_crop_px must be >= 32 (got " + std::to_string(max_crop_px) + ")");
  if (max_keypoints < 10)
    return fail("max_keypoints must be >= 10 (got " + std::to_string(max_keypoints) + ")");
  if (vocabulary_size < 2)
    return fail("vocabulary_size must be >= 2 (got " + std::to_string(vocabulary_size) + ")");
  if (!(label_fraction > 0.5 && label_fraction <= 1.0))
    return fail("label_fraction must lie in (0.5, 1] (got " + std::to_string(label_fraction) + ")");
  if (!(ratio > 0.0 && ratio <= 1.0))
    return fail("ratio must lie in (0, 1] (got " + std::to_string(ratio) + ")");
  RigidRansacOptions ransac;
  ransac.max_iterations = ransac_iterations;
  ransac.inlier_distance_m = ransac_inlier_m;
  ransac.min_inliers = min_inliers;
  ransac.min_second_singular_m = min_spread_m;
  if (!ransac.IsValid(error)) return false;
  if (!ValidIcpRefinement(icp_iterations, icp_min_correspondence_m, icp_max_correspondence_m,
                          model_sample_spacing_m, error))
    return false;
  if (pose_candidates < 1)
    return fail("pose_candidates must be >= 1 (got " + std::to_string(pose_candidates) + ")");
  if (max_segment_points < 10)
    return fail("max_segment_points must be >= 10 (got " + std::to_string(max_segment_points) +
                ")");
  if (!(fitness_max_mm > 0.0))
    return fail("fitness_max_mm must be > 0 (got " + std::to_string(fitness_max_mm) + ")");
  if (!(join_fitness_mm > 0.0))
    return fail("join_fitness_mm must be > 0 (got " + std::to_string(join_fitness_mm) + ")");
  if (!(agree_translation_d > 0.0) || !(agree_rotation_deg > 0.0))
    return fail("agree_translation_d and agree_rotation_deg must be > 0");
  return true;
}

cv::Mat HsvHistogram(const cv::Mat& bgr, const cv::Mat& mask) {
  GB_CHECK(bgr.type() == CV_8UC3 && mask.type() == CV_8UC1 && bgr.size() == mask.size());
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const int channels[3] = {0, 1, 2};
  const int bins[3] = {16, 4, 4};
  const float h_range[2] = {0.0f, 180.0f}, sv_range[2] = {0.0f, 256.0f};
  const float* ranges[3] = {h_range, sv_range, sv_range};
  cv::Mat hist;
  cv::calcHist(&hsv, 1, channels, mask, hist, 3, bins, ranges, true, false);
  cv::Mat row = hist.reshape(1, 1).clone();
  row.convertTo(row, CV_32F);
  return L2Normalised(row);
}

SegmentFeatures ComputeSegmentFeatures(const cv::Mat& bgr, const cv::Mat& mask,
                                       const TengSurfaceOptions& options) {
  GB_CHECK(bgr.type() == CV_8UC3 && mask.type() == CV_8UC1 && bgr.size() == mask.size());
  SegmentFeatures out;
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return out;
  const cv::Ptr<cv::SIFT> sift = cv::SIFT::create(0, 3, 0.04, 10, 1.6, CV_8U);
  cv::Ptr<cv::Feature2D> detector = sift;
  if (options.detector == "asift")
    detector = cv::AffineFeature::create(sift, 5, 0, std::sqrt(2.0f), 72.0f);

  // The keep mask: the segment eroded by 3 px (key points on its rim describe its neighbours).
  cv::Mat keep;
  cv::erode(mask, keep, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));

  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  if (options.crop_segments) {
    const cv::Rect crop =
        (box + cv::Size(8, 8) - cv::Point(4, 4)) & cv::Rect(0, 0, bgr.cols, bgr.rows);
    cv::Mat image = bgr(crop).clone();
    cv::Mat inside;
    cv::dilate(mask(crop), inside, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
    const cv::Scalar mean = cv::mean(bgr(crop), mask(crop));
    image.setTo(mean, inside == 0);
    double scale = 1.0;
    const int longer = std::max(crop.width, crop.height);
    if (longer > options.max_crop_px) {
      scale = static_cast<double>(options.max_crop_px) / longer;
      cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_AREA);
    }
    // SIFT honours a mask, AffineFeature does not (opencv#22627): the filter below catches both.
    detector->detectAndCompute(image, cv::noArray(), keypoints, descriptors);
    for (cv::KeyPoint& k : keypoints) {
      k.pt.x = static_cast<float>(k.pt.x / scale + crop.x);
      k.pt.y = static_cast<float>(k.pt.y / scale + crop.y);
      k.size = static_cast<float>(k.size / scale);
    }
  } else {
    detector->detectAndCompute(bgr, cv::noArray(), keypoints, descriptors);
  }
  std::vector<int> kept;
  for (int i = 0; i < static_cast<int>(keypoints.size()); ++i) {
    const int u = static_cast<int>(std::lround(keypoints[i].pt.x));
    const int v = static_cast<int>(std::lround(keypoints[i].pt.y));
    if (u >= 0 && v >= 0 && u < keep.cols && v < keep.rows && keep.at<std::uint8_t>(v, u) != 0)
      kept.push_back(i);
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [&](int a, int b) { return keypoints[a].response > keypoints[b].response; });
  if (static_cast<int>(kept.size()) > options.max_keypoints) kept.resize(options.max_keypoints);
  out.descriptors.create(static_cast<int>(kept.size()),
                         descriptors.cols > 0 ? descriptors.cols : 128, CV_8U);
  for (std::size_t r = 0; r < kept.size(); ++r) {
    out.keypoints.push_back(keypoints[kept[r]]);
    descriptors.row(kept[r]).copyTo(out.descriptors.row(static_cast<int>(r)));
  }
  return out;
}

namespace {

// One segment of the database (S3).
struct DatabaseSegment {
  int label = 0;  // obj_id, 0 = background
  int view = 0;
  cv::Mat hsv;                                 // 1 x 256 CV_32F
  cv::Mat words;                               // 1 x vocabulary CV_32F
  cv::Mat descriptors;                         // CV_8U, object segments: key points with depth
  std::vector<Eigen::Vector3d> points_in_obj;  // one per descriptor row
};

struct Database {
  cv::Mat vocabulary;  // CV_32F
  std::vector<DatabaseSegment> segments;
};

cv::Mat Words(const cv::Mat& vocabulary, const cv::Mat& descriptors) {
  cv::Mat words = cv::Mat::zeros(1, vocabulary.rows, CV_32F);
  if (descriptors.rows < kMinKeypointsForWords) return words;
  cv::Mat d;
  descriptors.convertTo(d, CV_32F);
  cv::BOWImgDescriptorExtractor bow(cv::makePtr<cv::BFMatcher>(cv::NORM_L2));
  bow.setVocabulary(vocabulary);
  bow.compute(d, words);
  return L2Normalised(words);
}

cv::Mat Signature(const cv::Mat& hsv, const cv::Mat& words, const std::string& mode) {
  cv::Mat row(1, hsv.cols + words.cols, CV_32F, cv::Scalar(0));
  const float s = static_cast<float>(1.0 / std::sqrt(2.0));
  if (mode != "asift") row.colRange(0, hsv.cols) = hsv * (mode == "both" ? s : 1.0f);
  if (mode != "hsv") row.colRange(hsv.cols, row.cols) = words * (mode == "both" ? s : 1.0f);
  return row;
}

// --- the cache file: little-endian raw values.
template <typename T>
void Put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
T Take(std::istream& in) {
  T v{};
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!in) throw Error("teng_surface cache", "truncated file");
  return v;
}
void PutMat(std::ostream& out, const cv::Mat& m) {
  Put<std::int32_t>(out, m.rows);
  Put<std::int32_t>(out, m.cols);
  Put<std::int32_t>(out, m.type());
  for (int r = 0; r < m.rows; ++r)
    out.write(reinterpret_cast<const char*>(m.ptr(r)),
              static_cast<std::streamsize>(m.cols * m.elemSize()));
}
cv::Mat TakeMat(std::istream& in) {
  const int rows = Take<std::int32_t>(in), cols = Take<std::int32_t>(in),
            type = Take<std::int32_t>(in);
  if (rows < 0 || cols < 0 || rows > 100000000 || cols > 100000)
    throw Error("teng_surface cache", "corrupt matrix header");
  cv::Mat m(rows, cols, type);
  for (int r = 0; r < rows; ++r)
    in.read(reinterpret_cast<char*>(m.ptr(r)), static_cast<std::streamsize>(m.cols * m.elemSize()));
  if (!in) throw Error("teng_surface cache", "truncated file");
  return m;
}

void WriteDatabase(const fs::path& path, std::uint64_t hash, const Database& db) {
  // Built in memory, then written atomically (a unique temporary file, fsync, rename): a full disk
  // or two shards writing the same cache never leave a truncated file under the cache's name.
  std::ostringstream out(std::ios::binary);
  Put<std::uint64_t>(out, kCacheVersion);
  Put<std::uint64_t>(out, hash);
  PutMat(out, db.vocabulary);
  Put<std::uint64_t>(out, db.segments.size());
  for (const DatabaseSegment& s : db.segments) {
    Put<std::int32_t>(out, s.label);
    Put<std::int32_t>(out, s.view);
    PutMat(out, s.hsv);
    PutMat(out, s.words);
    PutMat(out, s.descriptors);
    Put<std::uint64_t>(out, s.points_in_obj.size());
    for (const Eigen::Vector3d& p : s.points_in_obj) {
      Put(out, p.x());
      Put(out, p.y());
      Put(out, p.z());
    }
  }
  datasets::WriteFileAtomically(path, out.view());
}

Database ReadDatabase(const fs::path& path, std::uint64_t hash) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), "cannot read the teng_surface database cache");
  try {
    if (Take<std::uint64_t>(in) != kCacheVersion || Take<std::uint64_t>(in) != hash)
      throw Error("teng_surface cache", "version or hash differs from the file name's");
    Database db;
    db.vocabulary = TakeMat(in);
    const std::uint64_t n = Take<std::uint64_t>(in);
    for (std::uint64_t i = 0; i < n; ++i) {
      DatabaseSegment s;
      s.label = Take<std::int32_t>(in);
      s.view = Take<std::int32_t>(in);
      s.hsv = TakeMat(in);
      s.words = TakeMat(in);
      s.descriptors = TakeMat(in);
      const std::uint64_t m = Take<std::uint64_t>(in);
      for (std::uint64_t j = 0; j < m; ++j) {
        const double x = Take<double>(in), y = Take<double>(in), z = Take<double>(in);
        s.points_in_obj.emplace_back(x, y, z);
      }
      db.segments.push_back(std::move(s));
    }
    return db;
  } catch (const Error& e) {
    throw Error(path.string(), std::string("unreadable teng_surface database cache: ") + e.what());
  }
}

struct TengModel {
  int obj_id = 0;
  double diameter = 0.0;
  std::unique_ptr<IcpTarget> target;
  std::unique_ptr<SurfaceFitness> fitness;
};

// A segment of a test image.
struct TestSegment {
  cv::Mat mask;  // CV_8UC1, image size
  cv::Rect box;
  int area = 0;
};

std::vector<TestSegment> SegmentsOf(const SurfaceSegmentation& s) {
  std::vector<TestSegment> out;
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    TestSegment t;
    t.mask = s.Mask(static_cast<int>(i));
    t.box = s.segments[i].box;
    t.area = s.segments[i].area_px;
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

struct TengSurfaceEstimator::Impl {
  Database db;
  cv::Mat signatures;  // N x D CV_32F in the options' signature mode
  std::vector<int> labels;
  std::vector<TengModel> models;
  int object_segments = 0;
  bool from_cache = false;
  std::uint64_t hash = 0;
  const TengModel* Model(int obj_id) const {
    for (const TengModel& m : models)
      if (m.obj_id == obj_id) return &m;
    return nullptr;
  }
};

TengSurfaceEstimator::TengSurfaceEstimator(std::string name, const TengSurfaceOptions& options)
    : name_(std::move(name)), options_(options) {
  RequireValid(options_, name_ + " options");
}

TengSurfaceEstimator::~TengSurfaceEstimator() = default;

int TengSurfaceEstimator::database_segments() const {
  return impl_ ? static_cast<int>(impl_->db.segments.size()) : 0;
}
int TengSurfaceEstimator::database_object_segments() const {
  return impl_ ? impl_->object_segments : 0;
}
bool TengSurfaceEstimator::database_from_cache() const { return impl_ && impl_->from_cache; }
std::uint64_t TengSurfaceEstimator::database_hash() const { return impl_ ? impl_->hash : 0; }

void TengSurfaceEstimator::Train(const TrainingData& data) {
  if (data.models.empty()) throw Error(name_, "no models to train (got an empty model list)");
  auto impl = std::make_unique<Impl>();
  for (const datasets::ObjectModel& m : data.models) {
    TengModel model;
    model.obj_id = m.id;
    model.diameter = m.diameter;
    const PointCloud samples = SampleModelForMatching(m, 0, options_.model_sample_spacing_m);
    model.target = std::make_unique<IcpTarget>(samples.points, samples.normals);
    model.fitness = std::make_unique<SurfaceFitness>(samples.points);
    impl->models.push_back(std::move(model));
  }

  // The views of the models looked for, checked, and the content hash of everything the database
  // depends on.
  std::vector<int> used;
  ContentHash hash;
  hash.Value(static_cast<double>(kCacheVersion));
  hash.Text(options_.detector);
  hash.Value(options_.crop_segments);
  hash.Value(options_.max_crop_px);
  hash.Value(options_.max_keypoints);
  hash.Value(options_.vocabulary_size);
  hash.Value(options_.seed);
  hash.Value(options_.label_fraction);
  for (std::size_t i = 0; i < data.views.size(); ++i) {
    const TrainingView& view = data.views[i];
    if (impl->Model(view.obj_id) == nullptr) continue;
    const datasets::Observation& obs = view.observation;
    const std::string where = name_ + " training view " + std::to_string(i) + " (obj " +
                              std::to_string(view.obj_id) + ")";
    if (obs.rgb.type() != CV_8UC3 || obs.depth.type() != CV_32FC1 ||
        obs.rgb.size() != obs.depth.size())
      throw Error(where, "needs a BGR image and a CV_32FC1 depth image of one size");
    if (view.mask.empty() || view.mask.type() != CV_8UC1 || view.mask.size() != obs.rgb.size())
      throw Error(where, "needs a CV_8UC1 mask of the image's size");
    used.push_back(static_cast<int>(i));
    hash.Value(view.obj_id);
    hash.Bytes(view.cam_from_obj.rotation.data(), 9 * sizeof(double));
    hash.Bytes(view.cam_from_obj.translation.data(), 3 * sizeof(double));
    const double k[4] = {obs.intrinsics.fx, obs.intrinsics.fy, obs.intrinsics.cx,
                         obs.intrinsics.cy};
    hash.Bytes(k, sizeof k);
    hash.Image(obs.rgb);
    hash.Image(obs.depth);
    hash.Image(view.mask);
  }
  if (used.empty()) {
    throw Error(name_, "no training views of the models (got " + std::to_string(data.views.size()) +
                           " views): teng_surface builds its database from a train split");
  }
  impl->hash = hash.value();

  std::ostringstream file_name;
  file_name << "teng_surface-" << std::hex << impl->hash << ".bin";
  const fs::path cache = options_.database_cache_dir.empty()
                             ? fs::path()
                             : fs::path(options_.database_cache_dir) / file_name.str();
  if (!cache.empty() && fs::exists(cache)) {
    impl->db = ReadDatabase(cache, impl->hash);
    impl->from_cache = true;
  } else {
    Database& db = impl->db;
    std::vector<SegmentFeatures> features;
    for (const int i : used) {
      const TrainingView& view = data.views[static_cast<std::size_t>(i)];
      const datasets::Observation& obs = view.observation;
      const SurfaceSegmentation seg =
          SegmentSurfaces(obs.depth, obs.intrinsics, SurfaceSegmentationOptions::Teng2014());
      const datasets::Rigid3d obj_from_cam = view.cam_from_obj.Inverse();
      for (std::size_t s = 0; s < seg.segments.size(); ++s) {
        const cv::Mat mask = seg.Mask(static_cast<int>(s));
        const int on_object = cv::countNonZero(mask & view.mask);
        DatabaseSegment d;
        d.view = i;
        d.label = on_object >= options_.label_fraction * seg.segments[s].area_px ? view.obj_id : 0;
        d.hsv = HsvHistogram(obs.rgb, mask);
        SegmentFeatures f = ComputeSegmentFeatures(obs.rgb, mask, options_);
        if (d.label != 0) {
          // Key points with depth keep their 3D point in the object frame (spec 004 S3).
          std::vector<int> rows;
          for (int r = 0; r < static_cast<int>(f.keypoints.size()); ++r) {
            const cv::Point2f& pt = f.keypoints[static_cast<std::size_t>(r)].pt;
            const float z = MedianDepth3x3(obs.depth, static_cast<int>(std::lround(pt.x)),
                                           static_cast<int>(std::lround(pt.y)));
            if (z <= 0.0f) continue;
            rows.push_back(r);
            d.points_in_obj.push_back(obj_from_cam * Unproject(obs.intrinsics, pt.x, pt.y, z));
          }
          d.descriptors.create(static_cast<int>(rows.size()), f.descriptors.cols, CV_8U);
          for (std::size_t r = 0; r < rows.size(); ++r)
            f.descriptors.row(rows[r]).copyTo(d.descriptors.row(static_cast<int>(r)));
        }
        features.push_back(std::move(f));
        db.segments.push_back(std::move(d));
      }
    }
    // The vocabulary: k-means++ over at most 100k descriptors (an even subsample), seeded.
    std::size_t total = 0;
    for (const SegmentFeatures& f : features) total += static_cast<std::size_t>(f.descriptors.rows);
    const std::size_t step = std::max<std::size_t>(
        1, (total + kMaxVocabularyDescriptors - 1) / kMaxVocabularyDescriptors);
    cv::Mat pool;
    std::size_t index = 0;
    for (const SegmentFeatures& f : features) {
      for (int r = 0; r < f.descriptors.rows; ++r, ++index) {
        if (index % step != 0) continue;
        cv::Mat row;
        f.descriptors.row(r).convertTo(row, CV_32F);
        pool.push_back(row);
      }
    }
    if (pool.rows < options_.vocabulary_size) {
      throw Error(name_, "the training views gave " + std::to_string(pool.rows) +
                             " key points, fewer than vocabulary_size (" +
                             std::to_string(options_.vocabulary_size) + ")");
    }
    cv::theRNG().state = static_cast<std::uint64_t>(options_.seed) * 0x9e3779b97f4a7c15ull + 1;
    cv::BOWKMeansTrainer trainer(
        options_.vocabulary_size,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-3), 3,
        cv::KMEANS_PP_CENTERS);
    db.vocabulary = trainer.cluster(pool);
    for (std::size_t s = 0; s < db.segments.size(); ++s)
      db.segments[s].words = Words(db.vocabulary, features[s].descriptors);
    if (!cache.empty()) WriteDatabase(cache, impl->hash, db);
  }

  const int dims = kHsvBins + impl->db.vocabulary.rows;
  impl->signatures.create(static_cast<int>(impl->db.segments.size()), dims, CV_32F);
  for (std::size_t s = 0; s < impl->db.segments.size(); ++s) {
    const DatabaseSegment& d = impl->db.segments[s];
    Signature(d.hsv, d.words, options_.signature).copyTo(impl->signatures.row(static_cast<int>(s)));
    impl->labels.push_back(d.label);
    if (d.label != 0) ++impl->object_segments;
  }
  if (impl->db.segments.empty()) throw Error(name_, "the training views gave no segments");
  impl_ = std::move(impl);
}

EstimationResult TengSurfaceEstimator::Estimate(const datasets::Observation& observation,
                                                const OracleInputs& oracle) const {
  return EstimateWithSegments(observation, oracle, nullptr);
}

EstimationResult TengSurfaceEstimator::EstimateWithSegments(
    const datasets::Observation& obs, const OracleInputs& oracle,
    std::vector<TengSegmentRecord>* records_out) const {
  if (!impl_) throw Error(name_, "Estimate before Train");
  RequireValid(obs.intrinsics, name_ + " observation intrinsics");
  if (obs.rgb.type() != CV_8UC3 || obs.depth.type() != CV_32FC1 ||
      obs.rgb.size() != obs.depth.size())
    throw Error(name_, "the observation needs a BGR image and a CV_32FC1 depth image of one size");
  EstimationResult result;
  const datasets::CameraIntrinsics& camera = obs.intrinsics;

  // S1 (or the oracle's visible masks, each split by S1).
  std::vector<TestSegment> segments;
  {
    StageTimer timer(&result.stage_times, "segmentation");
    const SurfaceSegmentationOptions so = SurfaceSegmentationOptions::Teng2014();
    if (options_.oracle_segments) {
      if (!oracle.provided) throw Error(name_, "needs the oracle masks (OracleInputs), got none");
      for (const OracleInstance& inst : oracle.instances) {
        if (inst.mask_visib.empty()) continue;
        std::vector<TestSegment> part =
            SegmentsOf(SegmentSurfaces(obs.depth, camera, so, inst.mask_visib));
        for (TestSegment& t : part) segments.push_back(std::move(t));
      }
    } else {
      segments = SegmentsOf(SegmentSurfaces(obs.depth, camera, so));
    }
  }

  std::vector<TengSegmentRecord> records(segments.size());
  std::vector<SegmentFeatures> features(segments.size());
  std::vector<std::vector<int>> order(segments.size());
  const std::vector<int>& sweep = TengSweepKs();
  std::vector<int> ks = sweep;
  ks.push_back(options_.k);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    TengSegmentRecord& r = records[s];
    r.box = segments[s].box;
    r.area_px = segments[s].area;
    cv::Mat signature;
    {
      StageTimer timer(&result.stage_times, "signatures");
      const cv::Mat hsv = HsvHistogram(obs.rgb, segments[s].mask);
      features[s] = ComputeSegmentFeatures(obs.rgb, segments[s].mask, options_);
      r.keypoints = static_cast<int>(features[s].keypoints.size());
      signature =
          Signature(hsv, Words(impl_->db.vocabulary, features[s].descriptors), options_.signature);
    }
    StageTimer timer(&result.stage_times, "labelling");
    std::vector<int> labels = KnnLabels(impl_->signatures, impl_->labels, signature, ks);
    r.label = labels.back();
    labels.pop_back();
    r.labels = labels;
    if (r.label != 0) order[s] = NearestRows(impl_->signatures, signature, impl_->signatures.rows);
  }

  // S5-S7 per labelled segment.
  struct Posed {
    int segment = 0;
    int label = 0;
    datasets::Rigid3d cam_from_obj;
    double fitness_m = 0.0;
    std::vector<Eigen::Vector3d> points;
  };
  std::vector<Posed> posed;
  RigidRansacOptions ransac;
  ransac.max_iterations = options_.ransac_iterations;
  ransac.inlier_distance_m = options_.ransac_inlier_m;
  ransac.min_inliers = options_.min_inliers;
  ransac.min_second_singular_m = options_.min_spread_m;
  IcpOptions icp;
  icp.metric = IcpMetric::kPointToPoint;
  icp.max_iterations = options_.icp_iterations;
  icp.max_correspondence_m = options_.icp_max_correspondence_m;
  icp.min_correspondence_m = options_.icp_min_correspondence_m;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    TengSegmentRecord& r = records[s];
    const TengModel* model = r.label != 0 ? impl_->Model(r.label) : nullptr;
    if (model == nullptr || features[s].descriptors.rows < 1) continue;
    // "the most similar image of the surface segment with the same object label" (the paper: one;
    // pose_candidates > 1, /top3: the nearest few, the best fitness kept).
    std::vector<int> candidates;
    for (int row : order[s]) {
      if (static_cast<int>(candidates.size()) >= options_.pose_candidates) break;
      if (impl_->labels[static_cast<std::size_t>(row)] == r.label) candidates.push_back(row);
    }
    std::vector<Eigen::Vector3d> points;  // the segment's, read once
    std::optional<Posed> best;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const DatabaseSegment& nearest = impl_->db.segments[static_cast<std::size_t>(candidates[c])];
      if (nearest.descriptors.rows < 2) continue;
      std::vector<Eigen::Vector3d> a, b;
      RigidRansacResult fit;
      {
        StageTimer timer(&result.stage_times, "pose");
        cv::BFMatcher matcher(cv::NORM_L2);
        std::vector<std::vector<cv::DMatch>> matches;
        matcher.knnMatch(features[s].descriptors, nearest.descriptors, matches, 2);
        for (const std::vector<cv::DMatch>& m : matches) {
          if (m.size() < 2 || !(m[0].distance < options_.ratio * m[1].distance)) continue;
          const cv::Point2f& pt = features[s].keypoints[static_cast<std::size_t>(m[0].queryIdx)].pt;
          const float z = MedianDepth3x3(obs.depth, static_cast<int>(std::lround(pt.x)),
                                         static_cast<int>(std::lround(pt.y)));
          if (z <= 0.0f) continue;
          a.push_back(nearest.points_in_obj[static_cast<std::size_t>(m[0].trainIdx)]);
          b.push_back(Unproject(camera, pt.x, pt.y, z));
        }
        const std::uint64_t seed =
            datasets::HashValues({static_cast<std::uint64_t>(obs.scene_id),
                                  static_cast<std::uint64_t>(obs.im_id), s, c});
        fit = EstimateRigidRansac(a, b, ransac, seed);
      }
      if (c == 0 || (fit.found && !r.posed)) {  // the record keeps the first or the first posed
        r.nearest_row = candidates[c];
        r.matches = static_cast<int>(a.size());
        r.pairs_in_obj = a;
        r.pairs_in_cam = b;
        r.inliers = static_cast<int>(fit.inliers.size());
        r.spread_mm = fit.second_singular_m * 1000.0;
      }
      if (!fit.found) continue;
      r.posed = true;
      if (points.empty())
        points = SegmentPoints(obs.depth, segments[s].mask, segments[s].box, camera,
                               options_.max_segment_points);
      Posed p;
      p.segment = static_cast<int>(s);
      p.label = r.label;
      p.cam_from_obj = fit.b_from_a;
      if (options_.icp && !points.empty()) {
        StageTimer timer(&result.stage_times, "icp");
        const IcpResult ir =
            model->target->Align(points, p.cam_from_obj.Inverse(), icp, Eigen::Vector3d::Zero());
        p.cam_from_obj = ir.target_from_source.Inverse();
      }
      {
        StageTimer timer(&result.stage_times, "fitness");
        p.fitness_m = model->fitness->Mean(points, p.cam_from_obj);
      }
      if (!best || p.fitness_m < best->fitness_m) best = std::move(p);
    }
    if (!best) continue;
    best->points = std::move(points);
    r.fitness_mm = best->fitness_m * 1000.0;
    if (!(r.fitness_mm <= options_.fitness_max_mm)) {
      r.gated = true;
      continue;
    }
    posed.push_back(std::move(*best));
  }

  // S8: instances per label.
  {
    StageTimer timer(&result.stage_times, "instances");
    std::stable_sort(posed.begin(), posed.end(), [](const Posed& x, const Posed& y) {
      return std::make_tuple(x.label, x.fitness_m, x.segment) <
             std::make_tuple(y.label, y.fitness_m, y.segment);
    });
    struct Instance {
      int label = 0;
      std::vector<int> members;  // indices into posed
      datasets::Rigid3d cam_from_obj;
      double fitness_m = 0.0;
    };
    std::vector<Instance> instances;
    for (std::size_t i = 0; i < posed.size(); ++i) {
      const Posed& p = posed[i];
      const TengModel& model = *impl_->Model(p.label);
      bool joined = false;
      for (Instance& inst : instances) {
        if (inst.label != p.label) continue;
        const Posed& seed_pose = posed[static_cast<std::size_t>(inst.members.front())];
        const double f = model.fitness->Mean(p.points, seed_pose.cam_from_obj);
        const bool agree =
            (p.cam_from_obj.translation - seed_pose.cam_from_obj.translation).norm() <
                options_.agree_translation_d * model.diameter &&
            RotationAngleDeg(p.cam_from_obj.rotation, seed_pose.cam_from_obj.rotation) <
                options_.agree_rotation_deg;
        if (f * 1000.0 <= options_.join_fitness_mm || agree) {
          inst.members.push_back(static_cast<int>(i));
          joined = true;
          break;
        }
      }
      if (!joined) instances.push_back({p.label, {static_cast<int>(i)}, {}, 0.0});
    }
    for (Instance& inst : instances) {
      const TengModel& model = *impl_->Model(inst.label);
      double best = std::numeric_limits<double>::infinity();
      for (int candidate : inst.members) {
        const datasets::Rigid3d& pose = posed[static_cast<std::size_t>(candidate)].cam_from_obj;
        double sum = 0.0;
        for (int m : inst.members)
          sum += model.fitness->Mean(posed[static_cast<std::size_t>(m)].points, pose);
        const double mean = sum / static_cast<double>(inst.members.size());
        if (mean < best) {
          best = mean;
          inst.cam_from_obj = pose;
        }
      }
      inst.fitness_m = best;
    }
    if (options_.single_instance) {
      std::map<int, const Instance*> best_of;
      for (const Instance& inst : instances) {
        const auto it = best_of.find(inst.label);
        if (it == best_of.end() || inst.fitness_m < it->second->fitness_m)
          best_of[inst.label] = &inst;
      }
      std::vector<Instance> kept;
      for (const auto& [label, inst] : best_of) kept.push_back(*inst);
      instances = std::move(kept);
    }
    std::map<int, int> per_label;
    for (const Instance& inst : instances) {
      const int index = per_label[inst.label]++;
      for (int m : inst.members) {
        const int seg = posed[static_cast<std::size_t>(m)].segment;
        records[static_cast<std::size_t>(seg)].instance = index;
      }
      result.estimates.push_back({obs.scene_id, obs.im_id, inst.label,
                                  1.0 / (1.0 + inst.fitness_m * 1000.0), inst.cam_from_obj, -1.0});
    }
  }

  // The segment-level side output and the overlay.
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const TengSegmentRecord& r = records[s];
    datasets::Detection d;
    d.scene_id = obs.scene_id;
    d.im_id = obs.im_id;
    d.obj_id = r.label;
    std::ostringstream label;
    label << "segment";
    for (std::size_t i = 0; i < sweep.size(); ++i) label << " k" << sweep[i] << ' ' << r.labels[i];
    d.label = label.str();
    d.score = 1.0;
    d.box = {r.box.x, r.box.y, r.box.width, r.box.height};
    d.mask = segments[s].mask;
    result.detections.push_back(std::move(d));
    if (r.label != 0) {
      DebugPrimitive text;
      text.kind = DebugPrimitive::Kind::kText;
      text.points = {cv::Point2f(static_cast<float>(r.box.x), static_cast<float>(r.box.y + 10))};
      text.text =
          "obj " + std::to_string(r.label) +
          (r.fitness_mm >= 0.0 ? " f " + std::to_string(static_cast<int>(std::lround(r.fitness_mm)))
                               : "");
      result.debug.push_back(std::move(text));
    }
  }
  if (records_out != nullptr) *records_out = std::move(records);
  FinishResult(&result);
  return result;
}

namespace {

const OptionBinder<TengSurfaceOptions>& Binder() {
  using O = TengSurfaceOptions;
  static const OptionBinder<O> binder = [] {
    OptionBinder<O> b;
    b.Int("k", 1, 50, "kNN labelling: neighbours voting (the paper: 10)",
          [](O& o) -> int& { return o.k; })
        .String("signature", "signature halves: both, hsv or asift",
                [](O& o) -> std::string& { return o.signature; })
        .String("detector", "key-point detector: asift or sift",
                [](O& o) -> std::string& { return o.detector; })
        .Bool("crop_segments", "detect on the segment's crop (false: the whole frame, filtered)",
              [](O& o) -> bool& { return o.crop_segments; })
        .Int("max_crop_px", 32, 4096, "longer side a crop is scaled down to before detection, px",
             [](O& o) -> int& { return o.max_crop_px; })
        .Int("max_keypoints", 10, 100000, "key points kept per segment, strongest first",
             [](O& o) -> int& { return o.max_keypoints; })
        .Int("vocabulary_size", 2, 4096, "bag-of-words vocabulary size",
             [](O& o) -> int& { return o.vocabulary_size; })
        .Int("seed", 0, 1000000000, "k-means seed of the vocabulary",
             [](O& o) -> int& { return o.seed; })
        .Double("label_fraction", 0.5, 1.0, "a training segment's fraction on its object's mask",
                [](O& o) -> double& { return o.label_fraction; })
        .Double("ratio", 0.01, 1.0, "Lowe ratio of the descriptor matching",
                [](O& o) -> double& { return o.ratio; })
        .Int("ransac_iterations", 1, 1000000, "RANSAC samples at most",
             [](O& o) -> int& { return o.ransac_iterations; })
        .Double("ransac_inlier_m", 0.0001, 1.0, "RANSAC inlier distance, m",
                [](O& o) -> double& { return o.ransac_inlier_m; })
        .Int("min_inliers", 3, 100000, "RANSAC inliers a pose needs",
             [](O& o) -> int& { return o.min_inliers; })
        .Double("min_spread_m", 0.0, 1.0, "second singular value of the inliers a pose needs, m",
                [](O& o) -> double& { return o.min_spread_m; })
        .Int("pose_candidates", 1, 100,
             "nearest same-label training segments tried for the pose (the paper: 1)",
             [](O& o) -> int& { return o.pose_candidates; })
        .Bool("icp", "ICP refinement against the model (false: the RANSAC pose)",
              [](O& o) -> bool& { return o.icp; })
        .Int("icp_iterations", 1, 1000, "ICP iterations",
             [](O& o) -> int& { return o.icp_iterations; })
        .Double("icp_max_correspondence_m", 0.0001, 1.0, "first ICP correspondence distance, m",
                [](O& o) -> double& { return o.icp_max_correspondence_m; })
        .Double("icp_min_correspondence_m", 0.0001, 1.0, "final ICP correspondence distance, m",
                [](O& o) -> double& { return o.icp_min_correspondence_m; })
        .Int("max_segment_points", 10, 10000000, "segment points for ICP and fitness at most",
             [](O& o) -> int& { return o.max_segment_points; })
        .Double("fitness_max_mm", 0.01, 1e9, "fitness gate (eq. 1), mm",
                [](O& o) -> double& { return o.fitness_max_mm; })
        .Double("join_fitness_mm", 0.01, 1e9, "fitness at which a segment joins an instance, mm",
                [](O& o) -> double& { return o.join_fitness_mm; })
        .Double("agree_translation_d", 0.001, 100.0, "pose agreement: translation, x diameter",
                [](O& o) -> double& { return o.agree_translation_d; })
        .Double("agree_rotation_deg", 0.001, 180.0, "pose agreement: rotation, deg",
                [](O& o) -> double& { return o.agree_rotation_deg; })
        .Bool("single_instance", "at most one instance per object (the best fitness)",
              [](O& o) -> bool& { return o.single_instance; })
        .Double("model_sample_spacing_m", 0.0005, 0.1, "model surface sample spacing, m",
                [](O& o) -> double& { return o.model_sample_spacing_m; })
        .String(
            "database_cache_dir", "folder of the database cache (empty: none)",
            [](O& o) -> std::string& { return o.database_cache_dir; }, true);
    return b;
  }();
  return binder;
}

}  // namespace

MethodEntry TengSurfaceMethod() {
  MethodEntry m;
  m.info = {"teng_surface", "papers/004",
            "Teng & Xiao 2014: smooth-surface segments labelled by kNN over HSV + ASIFT "
            "signatures, 3D key-point RANSAC + SVD pose, ICP, fitness gate, instances",
            MethodNeeds{.rgb = true, .depth = true, .training_views = true}};
  m.options = Binder().Specs(TengSurfaceOptions{});
  m.variants = {
      {"",
       "the paper's method: HSV + ASIFT signatures, k = 10, SVD + RANSAC, ICP, fitness gate",
       {},
       {}},
      {"hsv-only",
       "the HSV colour histogram alone as the signature",
       {{"signature", std::string("hsv")}},
       {}},
      {"asift-only",
       "the ASIFT key-point histogram alone as the signature",
       {{"signature", std::string("asift")}},
       {}},
      {"sift",
       "SIFT instead of ASIFT (signatures and matching)",
       {{"detector", std::string("sift")}},
       {}},
      {"no-icp", "the RANSAC pose without ICP refinement", {{"icp", false}}, {}},
      {"no-fitness-gate", "no segment ruled out by its fitness", {{"fitness_max_mm", 1e9}}, {}},
      {"single-instance",
       "at most one instance per object, the best fitness",
       {{"single_instance", true}},
       {}},
      {"top3",
       "improvement: the pose from the 3 nearest same-label training segments, the best fitness",
       {{"pose_candidates", std::int64_t{3}}},
       {}},
      {"oracle-segments",
       "ORACLE: S1's segments inside the ground-truth visible masks",
       {},
       OracleNeeds{.masks = true}},
  };
  m.factory = [](const EstimatorConfig& config) -> std::unique_ptr<PoseEstimator> {
    TengSurfaceOptions options;
    Binder().Apply(config.options, &options);
    options.oracle_segments = config.oracle.masks;
    return std::make_unique<TengSurfaceEstimator>(config.variant, options);
  };
  return m;
}

}  // namespace glassbench::engine
