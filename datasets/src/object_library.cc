#include "glassbench/datasets/object_library.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"

namespace glassbench::datasets {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMm = 1e-3;
// Largest gap between a revolved polygon and the true circle, metres. The continuous-symmetry tests
// accept 0.1 mm; 0.04 mm leaves room for the profile's own chords.
constexpr double kMaxSagitta = 0.04e-3;
// Profile curves are sampled densely and then simplified to this chord error, metres.
constexpr double kProfileTolerance = 0.02e-3;
constexpr int kEvalPoints = 4096;

using Point2 = Eigen::Vector2d;  // (r, z) in a profile, metres

// ---- Profiles
// --------------------------------------------------------------------------------------------

// A polyline in the (r, z) half plane. A closed shell's profile starts and ends on the axis (r =
// 0).
class Profile {
 public:
  void Add(double r, double z) { Add(Point2(r, z)); }
  void Add(const Point2& p) {
    if (points_.empty() || (points_.back() - p).norm() > 1e-9) points_.push_back(p);
  }
  void Append(const std::vector<Point2>& line) {
    for (const Point2& p : line) Add(p);
  }
  // Straight line to (r, z), split into pieces no longer than `max_step` so that long walls do not
  // give needle triangles.
  void LineTo(double r, double z, double max_step = 15 * kMm) {
    GB_CHECK(!points_.empty());
    const Point2 from = points_.back();
    const Point2 to(r, z);
    const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / max_step)));
    for (int i = 1; i <= n; ++i) Add(from + (to - from) * (static_cast<double>(i) / n));
  }
  // Circular arc about (cr, cz) from angle a0 to a1 (radians from +r towards +z), about 3 degrees a
  // step.
  void Arc(double cr, double cz, double radius, double a0, double a1) {
    const int n = std::max(2, static_cast<int>(std::ceil(std::abs(a1 - a0) / (kPi / 60.0))));
    for (int i = 0; i <= n; ++i) {
      const double a = a0 + (a1 - a0) * i / n;
      const double r = cr + radius * std::cos(a);
      // cos(pi / 2) is 6e-17, not 0: an arc that ends on the axis must end exactly there.
      Add(std::abs(r) < 1e-12 ? 0.0 : r, cz + radius * std::sin(a));
    }
  }
  const std::vector<Point2>& points() const { return points_; }

 private:
  std::vector<Point2> points_;
};

// Samples r = radius(z) for z in [z0, z1] every 0.25 mm (simplified later).
std::vector<Point2> SampleRadius(const std::function<double(double)>& radius, double z0,
                                 double z1) {
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(z1 - z0) / (0.25 * kMm))));
  std::vector<Point2> line;
  for (int i = 0; i <= n; ++i) {
    const double z = z0 + (z1 - z0) * i / n;
    line.emplace_back(radius(z), z);
  }
  return line;
}

// Offsets a polyline by `distance` along its normal (dz, -dr)/|d|: to the right of the direction of
// travel, which is outward for a wall walked upwards.
std::vector<Point2> OffsetLine(const std::vector<Point2>& line, double distance) {
  GB_CHECK(line.size() >= 2);
  std::vector<Point2> out;
  out.reserve(line.size());
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Point2 d = line[std::min(i + 1, line.size() - 1)] - line[i == 0 ? 0 : i - 1];
    const Point2 n = Point2(d.y(), -d.x()).normalized();
    out.push_back(line[i] + distance * n);
  }
  return out;
}

// The part of a polyline with z in [z_lo, z_hi] (crossings interpolated). The lines clipped here
// cross each bound at most once.
std::vector<Point2> ClipZ(const std::vector<Point2>& line, double z_lo, double z_hi) {
  std::vector<Point2> out;
  auto push = [&](const Point2& p) {
    if (out.empty() || (out.back() - p).norm() > 1e-12) out.push_back(p);
  };
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Point2& a = line[i];
    const Point2& b = line[i + 1];
    double t0 = 0.0;
    double t1 = 1.0;
    const double dz = b.y() - a.y();
    if (dz == 0.0) {
      if (a.y() < z_lo || a.y() > z_hi) continue;
    } else {
      double ta = (z_lo - a.y()) / dz;
      double tb = (z_hi - a.y()) / dz;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) continue;
    }
    push(a + t0 * (b - a));
    push(a + t1 * (b - a));
  }
  return out;
}

// Douglas-Peucker: drops points of a densely sampled curve that lie within `tolerance` of the
// chord.
void SimplifyRange(const std::vector<Point2>& line, std::size_t first, std::size_t last,
                   double tolerance, std::vector<bool>& keep) {
  if (last <= first + 1) return;
  const Point2 a = line[first];
  const Point2 ab = line[last] - a;
  const double length = ab.norm();
  double worst = -1.0;
  std::size_t worst_index = first;
  for (std::size_t i = first + 1; i < last; ++i) {
    const Point2 ap = line[i] - a;
    const double d =
        length > 0.0 ? std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / length : ap.norm();
    if (d > worst) {
      worst = d;
      worst_index = i;
    }
  }
  if (worst <= tolerance) return;
  keep[worst_index] = true;
  SimplifyRange(line, first, worst_index, tolerance, keep);
  SimplifyRange(line, worst_index, last, tolerance, keep);
}

std::vector<Point2> Simplify(const std::vector<Point2>& line,
                             double tolerance = kProfileTolerance) {
  if (line.size() <= 2) return line;
  std::vector<bool> keep(line.size(), false);
  keep.front() = keep.back() = true;
  SimplifyRange(line, 0, line.size() - 1, tolerance, keep);
  std::vector<Point2> out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (keep[i]) out.push_back(line[i]);
  }
  return out;
}

std::vector<Point2> Reversed(std::vector<Point2> line) {
  std::reverse(line.begin(), line.end());
  return line;
}

// Replaces every sharp corner (turn over 20 degrees) of a profile by a circular fillet of `radius`,
// shrunk where the adjacent segments are short (a rim of width w gets an almost semicircular fillet
// of ~w/2). Glass edges are never knife-sharp, and smooth vertex normals need the fillet's extra
// rings. The two ends (the poles on the axis) stay as they are.
std::vector<Point2> RoundCorners(const std::vector<Point2>& in, double radius) {
  if (in.size() < 3) return in;
  std::vector<Point2> out = {in.front()};
  for (std::size_t i = 1; i + 1 < in.size(); ++i) {
    const Point2 p = in[i];
    Point2 d1 = p - in[i - 1];
    Point2 d2 = in[i + 1] - p;
    const double l1 = d1.norm();
    const double l2 = d2.norm();
    d1 /= l1;
    d2 /= l2;
    const double turn = std::acos(std::clamp(d1.dot(d2), -1.0, 1.0));
    if (turn < 20.0 * kPi / 180.0 || turn > 175.0 * kPi / 180.0) {
      out.push_back(p);
      continue;
    }
    const double half_tan = std::tan(0.5 * turn);
    const double tangent = std::min(radius * half_tan, 0.45 * std::min(l1, l2));
    const double r = tangent / half_tan;
    const double cross = d1.x() * d2.y() - d1.y() * d2.x();
    const Point2 left(-d1.y(), d1.x());
    const Point2 t1 = p - d1 * tangent;
    const Point2 center = t1 + (cross > 0 ? left : Point2(-left)) * r;
    const double sweep = cross > 0 ? turn : -turn;
    const Point2 v0 = t1 - center;
    const double a0 = std::atan2(v0.y(), v0.x());
    const int n = std::max(2, static_cast<int>(std::ceil(turn / (kPi / 12.0))));
    for (int k = 0; k <= n; ++k) {
      const double a = a0 + sweep * k / n;
      const Point2 q = center + r * Point2(std::cos(a), std::sin(a));
      if ((out.back() - q).norm() > 1e-9) out.push_back(q);
    }
  }
  out.push_back(in.back());
  return out;
}

// ---- Surfaces of revolution
// ------------------------------------------------------------------------------

struct RevolveOptions {
  int segments = 64;  // around the axis
  // Cross-section: the actual radius is r * radius_scale(theta, (r, z)); empty = circular.
  std::function<double(double, const Point2&)> radius_scale;
  // Material of the faces swept by a profile segment, from the segment's midpoint; empty = 0.
  std::function<int(const Point2&)> segment_material;
  // Texture coordinates from (theta / 2 pi, (r, z)); when set, each ring gets a seam vertex at 2
  // pi.
  std::function<Eigen::Vector2f(double, const Point2&)> uv;
};

// Number of segments around the axis so that the polygon deviates from the circle of radius `r_max`
// by at most kMaxSagitta, rounded up to a multiple of `multiple` (discrete symmetries need vertices
// that map onto vertices).
int SegmentsFor(double r_max, int multiple) {
  const double n = kPi / std::acos(1.0 - kMaxSagitta / r_max);
  int segments = std::max(24, static_cast<int>(std::ceil(n)));
  segments = (segments + multiple - 1) / multiple * multiple;
  return segments;
}

// Sweeps a profile that starts and ends on the axis around z and appends the closed shell to
// `mesh`. Walking the profile and turning counter-clockwise about +z, (d theta) x (d profile) is
// the face normal, so a profile that runs outward along the bottom, up the outside and back down
// the inside gives outward normals.
void Revolve(const std::vector<Point2>& profile, const RevolveOptions& options,
             TriangleMesh& mesh) {
  const int p = static_cast<int>(profile.size());
  GB_CHECK_MSG(p >= 3, "a revolved profile needs at least 3 points (got " << p << ")");
  GB_CHECK(profile.front().x() == 0.0 && profile.back().x() == 0.0);
  const int n = options.segments;
  const int ring = n + (options.uv ? 1 : 0);
  const bool with_uv = static_cast<bool>(options.uv);

  // Vertex index of profile point j at angle step k.
  std::vector<int> first_of(p);
  for (int j = 0; j < p; ++j) {
    const Point2& rz = profile[j];
    first_of[j] = static_cast<int>(mesh.vertices.size());
    if (j == 0 || j == p - 1) {
      mesh.vertices.emplace_back(0.0, 0.0, rz.y());
      if (with_uv) mesh.uvs.push_back(options.uv(0.5, rz));
      continue;
    }
    GB_CHECK_MSG(rz.x() > 0.0, "profile point " << j << " lies on the axis");
    for (int k = 0; k < ring; ++k) {
      const int kk = k % n;  // the seam vertex repeats the position of k = 0 exactly
      const double theta = 2.0 * kPi * kk / n;
      const double scale = options.radius_scale ? options.radius_scale(theta, rz) : 1.0;
      const double r = rz.x() * scale;
      mesh.vertices.emplace_back(r * std::cos(theta), r * std::sin(theta), rz.y());
      if (with_uv) mesh.uvs.push_back(options.uv(static_cast<double>(k) / n, rz));
    }
  }
  auto vertex = [&](int j, int k) {
    if (j == 0 || j == p - 1) return first_of[j];
    return first_of[j] + (with_uv ? k : k % n);
  };
  for (int j = 0; j + 1 < p; ++j) {
    const int material = options.segment_material
                             ? options.segment_material(0.5 * (profile[j] + profile[j + 1]))
                             : 0;
    for (int k = 0; k < n; ++k) {
      const int a = vertex(j, k);
      const int b = vertex(j, k + 1);
      const int c = vertex(j + 1, k);
      const int d = vertex(j + 1, k + 1);
      if (j != 0) {
        mesh.faces.emplace_back(a, b, c);
        mesh.face_materials.push_back(material);
      }
      if (j + 1 != p - 1) {
        mesh.faces.emplace_back(b, d, c);
        mesh.face_materials.push_back(material);
      }
    }
  }
}

double MaxRadius(const std::vector<Point2>& profile) {
  double r = 0.0;
  for (const Point2& p : profile) r = std::max(r, p.x());
  return r;
}

// A superellipse |x/a|^e + |y/b|^e = 1 as a radius scale relative to a (a rounded rectangle for e
// ~ 6..10).
double SuperellipseScale(double theta, double b_over_a, double exponent) {
  const double c = std::abs(std::cos(theta));
  const double s = std::abs(std::sin(theta)) / b_over_a;
  return std::pow(std::pow(c, exponent) + std::pow(s, exponent), -1.0 / exponent);
}

// A heart-shaped cross-section (dimple towards +y, point towards -y): star-shaped about the origin
// and mirror-symmetric about the y axis only, so no rotation maps it onto itself.
double HeartScale(double theta) {
  const double phi = std::abs(std::atan2(std::cos(theta), std::sin(theta)));  // 0 at +y, pi at -y
  auto bump = [](double x, double width) { return std::exp(-(x * x) / (width * width)); };
  return 1.0 - 0.22 * bump(phi, 0.32) + 0.28 * bump(phi - kPi, 0.55) + 0.08 * bump(phi - 0.9, 0.5);
}

double SmoothStep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// ---- Vessel profiles
// -------------------------------------------------------------------------------------

// A vessel with a straight (possibly tapered) wall: outer radius r_bottom at z = 0 to r_top at the
// rim (height), wall thickness measured perpendicular to the wall, base thickness at the axis.
std::vector<Point2> StraightVesselProfile(double r_bottom, double r_top, double height, double wall,
                                          double base, double corner_radius) {
  const double slope = (r_top - r_bottom) / height;
  const double horizontal_wall = wall * std::sqrt(1.0 + slope * slope);
  Profile profile;
  profile.Add(0.0, 0.0);
  profile.LineTo(r_bottom, 0.0);
  profile.LineTo(r_top, height);
  profile.LineTo(r_top - horizontal_wall, height);
  profile.LineTo(r_bottom + slope * base - horizontal_wall, base);
  profile.LineTo(0.0, base);
  return RoundCorners(profile.points(), corner_radius);
}

// A vessel whose outer wall is r = radius(z), z in [0, height]; the inner wall is the outer one
// offset inward by `wall` along its normal and cut at the base.
std::vector<Point2> CurvedVesselProfile(const std::function<double(double)>& radius, double height,
                                        double wall, double base, double corner_radius) {
  const std::vector<Point2> outer = SampleRadius(radius, 0.0, height);
  const std::vector<Point2> inner = ClipZ(OffsetLine(outer, -wall), base, height);
  GB_CHECK(inner.size() >= 2 && std::abs(inner.front().y() - base) < 1e-9);
  Profile profile;
  profile.Add(0.0, 0.0);
  profile.LineTo(outer.front().x(), 0.0);
  profile.Append(Simplify(outer));
  profile.Append(Reversed(Simplify(inner)));
  profile.LineTo(0.0, base);
  return RoundCorners(profile.points(), corner_radius);
}

// A stemmed glass: `stem` runs from the foot's outer bottom edge up to the stem's top; the bowl's
// inner surface `inner_bowl` (dense, from the axis at its bottom to the rim) is offset by `wall`
// for the outer surface, which joins the stem where its radius first exceeds the stem's.
std::vector<Point2> StemmedGlassProfile(const Profile& stem, const std::vector<Point2>& inner_bowl,
                                        double wall, double corner_radius) {
  GB_CHECK(std::abs(inner_bowl.front().x()) < 1e-12);
  const double rim_z = inner_bowl.back().y();
  const double stem_r = stem.points().back().x();
  std::vector<Point2> outer_bowl = ClipZ(OffsetLine(inner_bowl, wall), 0.0, rim_z);
  const auto join = std::find_if(outer_bowl.begin(), outer_bowl.end(),
                                 [&](const Point2& q) { return q.x() > 1.3 * stem_r; });
  GB_CHECK(join != outer_bowl.end());
  outer_bowl.erase(outer_bowl.begin(), join);
  Profile profile = stem;
  profile.Append(Simplify(outer_bowl));
  std::vector<Point2> inner = Reversed(Simplify(inner_bowl));
  inner.back().x() = 0.0;
  profile.Append(inner);
  return RoundCorners(profile.points(), corner_radius);
}

// ---- Flat-faced solids (boxes, cartons)
// ------------------------------------------------------------------

// A convex planar polygon, counter-clockwise seen from outside.
using Polygon3 = std::vector<Eigen::Vector3d>;

// A rectangle of the texture atlas that one polygon maps onto, with the polygon's in-plane axes: u
// to the right and v down the image when the face is seen from outside (u x v = -normal), so prints
// are not mirrored; on side faces v points down (-z).
struct Panel {
  Eigen::Vector3d u_axis;
  Eigen::Vector3d v_axis;
  double u0 = 0.0, v0 = 0.0;         // metres, the polygon's minimum along each axis
  double width = 0.0, height = 0.0;  // metres
  cv::Rect rect;                     // pixels
};

Eigen::Vector3d PolygonNormal(const Polygon3& polygon) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
    n += (polygon[i] - polygon[0]).cross(polygon[i + 1] - polygon[0]);
  }
  return n.normalized();
}

// Lays the polygons out in rows of an atlas `max_width_px` wide at `px_per_m`, with a 4 px gutter.
std::vector<Panel> LayoutPanels(const std::vector<Polygon3>& polygons, double px_per_m,
                                int max_width_px, cv::Size& atlas_size) {
  constexpr int kGutter = 4;
  std::vector<Panel> panels;
  int x = kGutter, y = kGutter, row_height = 0, width = 0;
  for (const Polygon3& polygon : polygons) {
    Panel panel;
    const Eigen::Vector3d n = PolygonNormal(polygon);
    panel.u_axis = std::abs(n.z()) > 0.99
                       ? Eigen::Vector3d::UnitX()
                       : Eigen::Vector3d(Eigen::Vector3d::UnitZ().cross(n)).normalized();
    panel.v_axis = panel.u_axis.cross(n);
    double u1 = -1e9, v1 = -1e9;
    panel.u0 = panel.v0 = 1e9;
    for (const Eigen::Vector3d& p : polygon) {
      panel.u0 = std::min(panel.u0, p.dot(panel.u_axis));
      panel.v0 = std::min(panel.v0, p.dot(panel.v_axis));
      u1 = std::max(u1, p.dot(panel.u_axis));
      v1 = std::max(v1, p.dot(panel.v_axis));
    }
    panel.width = u1 - panel.u0;
    panel.height = v1 - panel.v0;
    const int w = static_cast<int>(std::ceil(panel.width * px_per_m));
    const int h = static_cast<int>(std::ceil(panel.height * px_per_m));
    if (x + w + kGutter > max_width_px && x > kGutter) {
      x = kGutter;
      y += row_height + kGutter;
      row_height = 0;
    }
    panel.rect = cv::Rect(x, y, w, h);
    x += w + kGutter;
    row_height = std::max(row_height, h);
    width = std::max(width, x);
    panels.push_back(panel);
  }
  atlas_size = cv::Size(width, y + row_height + kGutter);
  return panels;
}

// Separate vertices per polygon (flat normals, own uvs); fan-triangulated. `panels` may be empty
// (no uvs).
TriangleMesh MeshFromPolygons(const std::vector<Polygon3>& polygons, const Eigen::Vector3d& inside,
                              const std::vector<Panel>& panels, const cv::Size& atlas_size) {
  TriangleMesh mesh;
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const Polygon3& polygon = polygons[f];
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : polygon) centroid += p / static_cast<double>(polygon.size());
    // The solids built here are convex: every face must look away from an interior point.
    GB_CHECK_MSG(PolygonNormal(polygon).dot(centroid - inside) > 0.0,
                 "polygon " << f << " faces inward");
    const int first = static_cast<int>(mesh.vertices.size());
    for (const Eigen::Vector3d& p : polygon) {
      mesh.vertices.push_back(p);
      if (!panels.empty()) {
        const Panel& panel = panels[f];
        const double px_per_m = panel.width > 0.0 ? panel.rect.width / panel.width : 0.0;
        const double u = panel.rect.x + (p.dot(panel.u_axis) - panel.u0) * px_per_m;
        const double v = panel.rect.y + (p.dot(panel.v_axis) - panel.v0) * px_per_m;
        mesh.uvs.emplace_back(static_cast<float>(u / atlas_size.width),
                              static_cast<float>(v / atlas_size.height));
      }
    }
    for (int i = 1; i + 1 < static_cast<int>(polygon.size()); ++i) {
      mesh.faces.emplace_back(first, first + i, first + i + 1);
    }
  }
  return mesh;
}

// An axis-aligned box standing on z = 0, centred on the z axis: bottom, top, +x, -x, +y, -y.
std::vector<Polygon3> BoxPolygons(double size_x, double size_y, double size_z) {
  const double x = 0.5 * size_x, y = 0.5 * size_y, h = size_z;
  using V = Eigen::Vector3d;
  return {
      {V(-x, -y, 0), V(-x, y, 0), V(x, y, 0), V(x, -y, 0)},
      {V(-x, -y, h), V(x, -y, h), V(x, y, h), V(-x, y, h)},
      {V(x, -y, 0), V(x, y, 0), V(x, y, h), V(x, -y, h)},
      {V(-x, y, 0), V(-x, -y, 0), V(-x, -y, h), V(-x, y, h)},
      {V(x, y, 0), V(-x, y, 0), V(-x, y, h), V(x, y, h)},
      {V(-x, -y, 0), V(x, -y, 0), V(x, -y, h), V(-x, -y, h)},
  };
}

// A gable-top carton: a square body of `side` x `side` x `body_height` and a roof whose ridge runs
// along y at body_height + roof_height (the sealing fin is left out).
std::vector<Polygon3> GableCartonPolygons(double side, double body_height, double roof_height) {
  const double x = 0.5 * side, y = 0.5 * side, h = body_height, g = body_height + roof_height;
  using V = Eigen::Vector3d;
  return {
      {V(-x, -y, 0), V(-x, y, 0), V(x, y, 0), V(x, -y, 0)},
      {V(x, -y, 0), V(x, y, 0), V(x, y, h), V(x, -y, h)},
      {V(-x, y, 0), V(-x, -y, 0), V(-x, -y, h), V(-x, y, h)},
      {V(-x, -y, 0), V(x, -y, 0), V(x, -y, h), V(0, -y, g), V(-x, -y, h)},
      {V(x, y, 0), V(-x, y, 0), V(-x, y, h), V(0, y, g), V(x, y, h)},
      {V(x, -y, h), V(x, y, h), V(0, y, g), V(0, -y, g)},
      {V(-x, y, h), V(-x, -y, h), V(0, -y, g), V(0, y, g)},
  };
}

// ---- Procedural prints
// -------------------------------------------------------------------------------------

struct Brand {
  std::string name;
  std::string tagline;
  cv::Scalar background;  // BGR
  cv::Scalar accent;
  cv::Scalar text;
  std::uint64_t seed;
};

void PutTextFitted(cv::Mat& image, const std::string& text, const cv::Rect& box,
                   const cv::Scalar& colour, int font) {
  int baseline = 0;
  const cv::Size unit = cv::getTextSize(text, font, 1.0, 2, &baseline);
  const double scale = std::min(box.width / static_cast<double>(unit.width),
                                box.height / static_cast<double>(unit.height));
  if (scale <= 0.05) return;
  const int thickness = std::max(1, static_cast<int>(scale * 2.0));
  const cv::Size size = cv::getTextSize(text, font, scale, thickness, &baseline);
  const cv::Point origin(box.x + (box.width - size.width) / 2,
                         box.y + (box.height + size.height) / 2);
  cv::putText(image, text, origin, font, scale, colour, thickness, cv::LINE_AA);
}

// One printed panel: colour blocks, a brand name, scattered blobs and small print, and on some
// panels a bar code: corners and blobs at many scales, so that SIFT-like detectors find key points
// everywhere.
void PaintPanel(cv::Mat image, const cv::Rect& rect, const Brand& brand, int index) {
  std::mt19937_64 rng(brand.seed * 1000003ULL + static_cast<std::uint64_t>(index));
  auto uniform = [&](int lo, int hi) {
    return lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
  };
  cv::Mat roi = image(rect);
  const int w = rect.width, h = rect.height;
  roi.setTo(brand.background);
  // A diagonal accent band.
  const std::vector<cv::Point> band = {
      {0, h * 55 / 100}, {w, h * 35 / 100}, {w, h * 50 / 100}, {0, h * 70 / 100}};
  cv::fillConvexPoly(roi, band, brand.accent, cv::LINE_AA);
  // Blobs of varied size and colour.
  const int blobs = 6 + (w * h) / 6000;
  for (int i = 0; i < blobs; ++i) {
    const cv::Point c(uniform(0, std::max(1, w - 1)), uniform(h / 2, std::max(h / 2, h - 1)));
    const int radius = uniform(3, std::max(4, std::min(w, h) / 10));
    const cv::Scalar colour(uniform(0, 255), uniform(0, 255), uniform(0, 255));
    if (i % 3 == 0) {
      cv::rectangle(roi, cv::Rect(c.x, c.y, radius * 2, radius), colour, cv::FILLED);
    } else {
      cv::circle(roi, c, radius, colour, cv::FILLED, cv::LINE_AA);
      cv::circle(roi, c, radius / 2, brand.text, 2, cv::LINE_AA);
    }
  }
  // Brand name in the upper part, small print below it.
  PutTextFitted(roi, brand.name, cv::Rect(w / 20, h / 20, w * 9 / 10, h / 4), brand.text,
                cv::FONT_HERSHEY_DUPLEX);
  PutTextFitted(roi, brand.tagline, cv::Rect(w / 10, h * 3 / 10, w * 8 / 10, h / 12), brand.text,
                cv::FONT_HERSHEY_SIMPLEX);
  if (index % 3 == 2 && w > 60 && h > 60) {
    // A bar code.
    const cv::Rect code(w / 10, h * 78 / 100, w / 3, h / 8);
    cv::rectangle(roi, code, cv::Scalar(255, 255, 255), cv::FILLED);
    for (int x = code.x + 3; x < code.x + code.width - 3; x += uniform(2, 5)) {
      cv::line(roi, {x, code.y + 2}, {x, code.y + code.height - 3}, cv::Scalar(0, 0, 0),
               uniform(1, 2));
    }
  }
  cv::rectangle(roi, cv::Rect(2, 2, w - 4, h - 4), brand.text, 2);
}

// ---- Materials
// ---------------------------------------------------------------------------------------------

// Soda-lime glass (SENSORS.md values for the indices); the slight green tint of real glass is a
// small absorption in red and blue.
Material Glass() {
  Material m;
  m.name = "glass";
  m.kind = SurfaceKind::kDielectric;
  m.ior_visible = 1.5168;
  m.ior_ir = 1.510;
  m.absorption_per_m = Eigen::Vector3d(1.0, 0.5, 1.2);
  m.ir_absorption_per_m = 1.5;
  m.specular = 0.0;
  return m;
}

// Glass dyed yellow: strong absorption in blue (about 83 % lost through two 6 mm walls), little in
// red.
Material YellowGlass() {
  Material m = Glass();
  m.name = "yellow_glass";
  m.absorption_per_m = Eigen::Vector3d(3.0, 12.0, 150.0);
  m.ir_absorption_per_m = 1.0;
  return m;
}

// PET (n_D = 1.575, about 1.56 in the near infrared).
Material Pet() {
  Material m = Glass();
  m.name = "pet";
  m.ior_visible = 1.575;
  m.ior_ir = 1.56;
  m.absorption_per_m = Eigen::Vector3d(0.4, 0.4, 0.6);
  m.ir_absorption_per_m = 0.8;
  return m;
}

Material Diffuse(std::string name, const Eigen::Vector3d& albedo, double ir_albedo) {
  Material m;
  m.name = std::move(name);
  m.kind = SurfaceKind::kDiffuse;
  m.albedo = albedo;
  m.ir_albedo = ir_albedo;
  return m;
}

Material Specular(std::string name, const Eigen::Vector3d& albedo, double ir_albedo,
                  double specular, double shininess) {
  Material m = Diffuse(std::move(name), albedo, ir_albedo);
  m.kind = SurfaceKind::kSpecular;
  m.specular = specular;
  m.shininess = shininess;
  return m;
}

// ---- Symmetries
// --------------------------------------------------------------------------------------------

Rigid3d RotationAbout(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& center) {
  return {rotation, center - rotation * center};
}

Symmetry ContinuousAboutZ() {
  Symmetry s;
  s.continuous.push_back(ContinuousSymmetry{});
  return s;
}

Symmetry FoldAboutZ(int folds) {
  Symmetry s;
  for (int i = 1; i < folds; ++i) {
    s.discrete.emplace_back(AxisAngle(Eigen::Vector3d::UnitZ(), 2.0 * kPi * i / folds),
                            Eigen::Vector3d::Zero());
  }
  return s;
}

// The 23 non-identity rotations of the cube group (signed permutation matrices with det +1) about
// the cube's centre.
Symmetry CubeGroup(const Eigen::Vector3d& center) {
  Symmetry s;
  std::array<int, 3> perm = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) r(i, perm[i]) = (signs >> i & 1) ? -1.0 : 1.0;
      if (r.determinant() < 0.0 || r.isIdentity()) continue;
      s.discrete.push_back(RotationAbout(r, center));
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  GB_CHECK(s.discrete.size() == 23);
  return s;
}

// ---- The objects
// -------------------------------------------------------------------------------------------

// What a recipe makes; MakeLibraryObject fills in the rest.
struct Built {
  TriangleMesh mesh;
  std::vector<Material> materials;
  Symmetry symmetry;
};

Built RevolvedGlass(const std::vector<Point2>& profile, Material material = Glass()) {
  Built b;
  RevolveOptions options;
  options.segments = SegmentsFor(MaxRadius(profile), 8);
  Revolve(profile, options, b.mesh);
  b.mesh.face_materials.clear();  // one material
  b.materials = {std::move(material)};
  b.symmetry = ContinuousAboutZ();
  return b;
}

Built StraightGlass(double r_bottom_mm, double r_top_mm, double height_mm, double wall_mm,
                    double base_mm, Material material = Glass(), double corner_mm = 2.5) {
  return RevolvedGlass(StraightVesselProfile(r_bottom_mm * kMm, r_top_mm * kMm, height_mm * kMm,
                                             wall_mm * kMm, base_mm * kMm, corner_mm * kMm),
                       std::move(material));
}

Built MakeBank() {
  // A glass jar with a shoulder and a wide mouth: the money-box jar of the household set.
  auto radius = [](double z) {
    const double zm = z / kMm;
    return (30.0 + 15.0 * (1.0 - SmoothStep((zm - 90.0) / 18.0))) * kMm;
  };
  return RevolvedGlass(CurvedVesselProfile(radius, 120 * kMm, 3 * kMm, 6 * kMm, 3 * kMm));
}

Built MakeBottle() {
  auto radius = [](double z) {
    const double zm = z / kMm;
    return (14.0 + 23.0 * (1.0 - SmoothStep((zm - 175.0) / 60.0))) * kMm;
  };
  return RevolvedGlass(CurvedVesselProfile(radius, 280 * kMm, 3 * kMm, 8 * kMm, 4 * kMm));
}

Built MakeWineGlass() {
  Profile stem;
  stem.Add(0.0, 0.0);
  stem.LineTo(35 * kMm, 0.0);
  stem.LineTo(35 * kMm, 2.5 * kMm);
  stem.LineTo(8 * kMm, 7 * kMm);
  stem.LineTo(3.5 * kMm, 14 * kMm);
  stem.LineTo(3.5 * kMm, 80 * kMm);
  // Inner bowl: a half ellipse (38 x 40 mm semi-axes) from the bottom at z = 90 mm to its equator,
  // then a tulip taper to the 33 mm rim at 190 mm.
  std::vector<Point2> inner;
  for (int i = 0; i <= 180; ++i) {
    const double a = -kPi / 2 + (kPi / 2) * i / 180.0;
    inner.emplace_back(38 * kMm * std::cos(a), 130 * kMm + 40 * kMm * std::sin(a));
  }
  for (int i = 1; i <= 240; ++i) {
    const double t = i / 240.0;
    inner.emplace_back((38.0 - 5.0 * t * t) * kMm, (130.0 + 60.0 * t) * kMm);
  }
  return RevolvedGlass(StemmedGlassProfile(stem, inner, 1.5 * kMm, 2 * kMm));
}

Built MakeGoblet() {
  Profile stem;
  stem.Add(0.0, 0.0);
  stem.LineTo(40 * kMm, 0.0);
  stem.LineTo(40 * kMm, 4 * kMm);
  stem.LineTo(12 * kMm, 9 * kMm);
  stem.LineTo(6 * kMm, 15 * kMm);
  stem.LineTo(6 * kMm, 35 * kMm);
  for (int i = 1; i <= 40; ++i) {  // a knop
    const double t = i / 40.0;
    stem.Add((6.0 + 4.0 * std::sin(kPi * t)) * kMm, (35.0 + 20.0 * t) * kMm);
  }
  stem.LineTo(6 * kMm, 70 * kMm);
  std::vector<Point2> inner;
  for (int i = 0; i <= 180; ++i) {
    const double a = -kPi / 2 + (kPi / 2) * i / 180.0;
    inner.emplace_back(40 * kMm * std::cos(a), 122 * kMm + 42 * kMm * std::sin(a));
  }
  for (int i = 1; i <= 180; ++i) {
    const double t = i / 180.0;
    inner.emplace_back((40.0 - 2.0 * t * t) * kMm, (122.0 + 45.0 * t) * kMm);
  }
  return RevolvedGlass(StemmedGlassProfile(stem, inner, 2.5 * kMm, 3 * kMm));
}

Built MakePerfumeBall() {
  // A glass sphere (32 mm outer radius, 4 mm wall) with a flat spot to stand on and a short neck.
  const double c = 30 * kMm, r_out = 32 * kMm, r_in = 28 * kMm;
  const double neck_out = 7 * kMm, neck_in = 5 * kMm;
  const double neck_top = c + std::sqrt(r_out * r_out - neck_out * neck_out) + 9 * kMm;
  Profile profile;
  profile.Add(0.0, 0.0);
  profile.Arc(0.0, c, r_out, std::asin(-c / r_out), std::acos(neck_out / r_out));
  profile.LineTo(neck_out, neck_top);
  profile.LineTo(neck_in, neck_top);
  profile.LineTo(neck_in, c + std::sqrt(r_in * r_in - neck_in * neck_in));
  profile.Arc(0.0, c, r_in, std::acos(neck_in / r_in), -kPi / 2);
  return RevolvedGlass(RoundCorners(profile.points(), 1.5 * kMm));
}

Built MakePerfumeBottle() {
  // A heavy glass body with a rounded-rectangle section (55 x 35 mm, solid: the glass is what one
  // sees), a round neck and an opaque black cap. The section blends from the rectangle to a circle
  // over the shoulder.
  Profile profile;
  profile.Add(0.0, 0.0);
  profile.LineTo(27.5 * kMm, 0.0);
  profile.LineTo(27.5 * kMm, 75 * kMm);
  profile.LineTo(8 * kMm, 81 * kMm);
  profile.LineTo(8 * kMm, 85 * kMm);
  profile.LineTo(11 * kMm, 85 * kMm);
  profile.LineTo(11 * kMm, 104 * kMm);
  profile.LineTo(0.0, 104 * kMm);
  const std::vector<Point2> points = RoundCorners(profile.points(), 2 * kMm);
  Built b;
  RevolveOptions options;
  options.segments = SegmentsFor(33 * kMm, 8);
  options.radius_scale = [](double theta, const Point2& rz) {
    const double blend = std::clamp((81 * kMm - rz.y()) / (6 * kMm), 0.0, 1.0);
    return blend * SuperellipseScale(theta, 17.5 / 27.5, 6.0) + (1.0 - blend);
  };
  options.segment_material = [](const Point2& mid) { return mid.y() >= 84.5 * kMm ? 1 : 0; };
  Revolve(points, options, b.mesh);
  b.materials = {Glass(), Specular("black_cap", Eigen::Vector3d::Constant(0.04), 0.08, 0.5, 60.0)};
  b.symmetry = FoldAboutZ(2);  // the cap is round; the rectangle maps onto itself under a half turn
  return b;
}

Built MakeBox(double x_mm, double y_mm, double z_mm, Material material) {
  Built b;
  b.mesh = MeshFromPolygons(BoxPolygons(x_mm * kMm, y_mm * kMm, z_mm * kMm),
                            Eigen::Vector3d(0, 0, 0.5 * z_mm * kMm), {}, cv::Size());
  b.materials = {std::move(material)};
  return b;
}

Built MakePerfumeBox() {
  Built b = MakeBox(60, 45, 30, Glass());
  // The three half turns of a box with unequal sides, about its centre.
  const Eigen::Vector3d center(0, 0, 15 * kMm);
  for (int axis = 0; axis < 3; ++axis) {
    b.symmetry.discrete.push_back(
        RotationAbout(AxisAngle(Eigen::Vector3d::Unit(axis), kPi), center));
  }
  return b;
}

Built MakeFlower() {
  constexpr int kPetals = 6;
  auto radius = [](double z) { return (36.0 + 8.0 * std::sin(kPi * (z / kMm) / 130.0)) * kMm; };
  const std::vector<Point2> profile =
      CurvedVesselProfile(radius, 120 * kMm, 3 * kMm, 8 * kMm, 3 * kMm);
  Built b;
  RevolveOptions options;
  options.segments = SegmentsFor(1.1 * MaxRadius(profile), 2 * kPetals);
  options.radius_scale = [](double theta, const Point2&) {
    return 1.0 + 0.1 * std::cos(kPetals * theta);
  };
  Revolve(profile, options, b.mesh);
  b.mesh.face_materials.clear();
  b.materials = {Glass()};
  b.symmetry = FoldAboutZ(kPetals);
  return b;
}

Built MakeHeart() {
  auto radius = [](double z) { return (40.0 + 4.0 * (z / kMm) / 90.0) * kMm; };
  const std::vector<Point2> profile =
      CurvedVesselProfile(radius, 90 * kMm, 3 * kMm, 7 * kMm, 3 * kMm);
  Built b;
  RevolveOptions options;
  options.segments = SegmentsFor(1.3 * MaxRadius(profile), 8);
  options.radius_scale = [](double theta, const Point2&) { return HeartScale(theta); };
  Revolve(profile, options, b.mesh);
  b.mesh.face_materials.clear();
  // Centre the section's bounding box on the axis (the heart's point reaches farther than its
  // lobes).
  const Aabb box = ComputeBounds(b.mesh.vertices);
  const Eigen::Vector3d shift(-0.5 * (box.min.x() + box.max.x()),
                              -0.5 * (box.min.y() + box.max.y()), 0.0);
  for (Eigen::Vector3d& v : b.mesh.vertices) v += shift;
  b.materials = {Glass()};
  return b;
}

Built MakeSquare() {
  const std::vector<Point2> profile =
      StraightVesselProfile(32 * kMm, 32 * kMm, 95 * kMm, 3 * kMm, 10 * kMm, 2.5 * kMm);
  Built b;
  RevolveOptions options;
  options.segments = SegmentsFor(1.1 * MaxRadius(profile), 8);
  options.radius_scale = [](double theta, const Point2&) {
    return SuperellipseScale(theta, 1.0, 10.0);
  };
  Revolve(profile, options, b.mesh);
  b.mesh.face_materials.clear();
  b.materials = {Glass()};
  b.symmetry = FoldAboutZ(4);
  return b;
}

Built MakeStemless() {
  auto radius = [](double z) {
    const double zm = z / kMm;
    if (zm < 45.0) return (30.0 + 16.0 * std::sin(0.5 * kPi * zm / 45.0)) * kMm;
    const double t = (zm - 45.0) / 65.0;
    return (46.0 - 10.0 * t * t) * kMm;
  };
  return RevolvedGlass(CurvedVesselProfile(radius, 110 * kMm, 2 * kMm, 6 * kMm, 3 * kMm));
}

Built MakeTestTube() {
  const double r = 8 * kMm, wall = 1 * kMm;
  Profile profile;
  profile.Add(0.0, 0.0);
  profile.Arc(0.0, r, r, -kPi / 2, 0.0);
  profile.LineTo(r, 150 * kMm);
  profile.LineTo(r - wall, 150 * kMm);
  profile.LineTo(r - wall, r);
  profile.Arc(0.0, r, r - wall, 0.0, -kPi / 2);
  return RevolvedGlass(RoundCorners(profile.points(), 0.5 * kMm));
}

Built MakeGraduatedCylinder() {
  Profile profile;
  profile.Add(0.0, 0.0);
  profile.LineTo(40 * kMm, 0.0);
  profile.LineTo(40 * kMm, 6 * kMm);
  profile.LineTo(14 * kMm, 9 * kMm);
  profile.LineTo(14 * kMm, 250 * kMm);
  profile.LineTo(12.5 * kMm, 250 * kMm);
  profile.LineTo(12.5 * kMm, 12 * kMm);
  profile.LineTo(0.0, 12 * kMm);
  return RevolvedGlass(RoundCorners(profile.points(), 1.5 * kMm));
}

Built MakeWoodenCube() {
  Built b = MakeBox(50, 50, 50, Diffuse("wood", Eigen::Vector3d(0.55, 0.38, 0.20), 0.55));
  b.symmetry = CubeGroup(Eigen::Vector3d(0, 0, 25 * kMm));
  return b;
}

Built MakePlasticBottle() {
  // A 0.5 l PET water bottle, open (no cap, as the bottles of the ClearGrasp D435 frames): two grip
  // grooves, a shoulder to the neck, and the moulded parts a real D435 measures on the real frames
  // (docs/realism.md: 80-90 % of the within-1 cm pixels of upright bottles lie on the top fifth,
  // neck and shoulder). Blow moulding stretches the preform's body about tenfold (0.5 mm wall
  // here, as before) but hardly the shoulder near the neck and not the injection-moulded neck
  // finish at all: the wall grows from 0.5 mm at 150 mm to 1.95 mm at 186 mm. Finish: PCO 1881
  // (28 mm) nominal dimensions (approx.): bore 21.7 mm, thread root 25.1 mm, thread crest
  // 27.4 mm at a 2.7 mm pitch (2.7 turns, as rings: a surface of revolution cannot hold the
  // helix), tamper-evidence bead 28 mm, support ring 33 mm x 1.5 mm; moulded edges rounded to
  // 0.3-0.4 mm. Base 1 mm, the injection gate in its centre 2.5 mm.
  auto body = [](double z) {
    const double zm = z / kMm;
    auto groove = [&](double center) { return 2.0 * std::exp(-std::pow((zm - center) / 5.0, 2)); };
    const double r = 32.0 - groove(70.0) - groove(100.0);
    return (12.8 + (r - 12.8) * (1.0 - SmoothStep((zm - 150.0) / 36.0))) * kMm;
  };
  auto wall = [](double z) { return (0.5 + 1.45 * SmoothStep((z / kMm - 150.0) / 36.0)) * kMm; };
  const double neck_top = 186 * kMm;
  const std::vector<Point2> outer_body = SampleRadius(body, 0.0, neck_top);
  // Inner wall: the outer one offset inward by the local wall thickness, cut at the base.
  std::vector<Point2> inner_body;
  for (std::size_t i = 0; i < outer_body.size(); ++i) {
    const Point2 d =
        outer_body[std::min(i + 1, outer_body.size() - 1)] - outer_body[i == 0 ? 0 : i - 1];
    const Point2 n = Point2(d.y(), -d.x()).normalized();
    inner_body.push_back(outer_body[i] - wall(outer_body[i].y()) * n);
  }
  inner_body = ClipZ(inner_body, 1 * kMm, neck_top);
  const double bore = 10.85 * kMm;
  GB_CHECK(inner_body.size() >= 2 && std::abs(inner_body.back().x() - bore) < 0.05 * kMm);

  // The finish above the shoulder, outer side, bottom to top; its corners rounded below.
  Profile finish;
  finish.Add(12.8 * kMm, neck_top);
  finish.LineTo(12.8 * kMm, 188 * kMm);
  finish.LineTo(16.5 * kMm, 188 * kMm);  // support ring
  finish.LineTo(16.5 * kMm, 189.5 * kMm);
  finish.LineTo(12.8 * kMm, 189.5 * kMm);
  finish.LineTo(12.8 * kMm, 191.5 * kMm);
  finish.LineTo(14.0 * kMm, 192.2 * kMm);  // tamper-evidence bead
  finish.LineTo(14.0 * kMm, 193.3 * kMm);
  finish.LineTo(12.55 * kMm, 194.0 * kMm);
  // Thread: three turns of a rounded 2.7 mm-pitch ridge, root to crest as a cosine (crest and root
  // radii about 0.3 mm, as moulded), sampled every 0.135 mm.
  for (int i = 0; i <= 54; ++i) {
    const double t = i / 20.0;  // turns
    finish.Add((12.55 + 0.575 * (1.0 - std::cos(2.0 * kPi * t))) * kMm, (196.0 + 2.7 * t) * kMm);
  }
  finish.LineTo(12.55 * kMm, 210 * kMm);  // lip
  finish.LineTo(bore, 210 * kMm);
  finish.LineTo(bore, neck_top);

  Profile profile;
  profile.Add(0.0, 0.0);
  profile.LineTo(outer_body.front().x(), 0.0);
  profile.Append(Simplify(outer_body));
  std::vector<Point2> top = RoundCorners(finish.points(), 0.35 * kMm);
  top.erase(top.begin());  // the shoulder's last point
  profile.Append(top);
  std::vector<Point2> inner = Reversed(Simplify(inner_body));
  inner.erase(inner.begin());  // the bore's bottom, already in `top`
  profile.Append(inner);
  profile.LineTo(8 * kMm, 1 * kMm);
  profile.LineTo(0.0, 2.5 * kMm);  // the gate: the base thickens toward the axis
  return RevolvedGlass(RoundCorners(profile.points(), 2 * kMm), Pet());
}

Built MakeLabelledBottle() {
  // A glass bottle (3 mm wall) with a paper label band from 50 to 130 mm and an opaque screw cap
  // from 195 to 222 mm. The cap closes the bottle, so the air inside is a second, inward-facing
  // shell.
  auto radius = [](double z) {
    return (13.0 + 20.0 * (1.0 - SmoothStep((z / kMm - 150.0) / 35.0))) * kMm;
  };
  const std::vector<Point2> shoulder = SampleRadius(radius, 150 * kMm, 185 * kMm);
  Profile outer;
  outer.Add(0.0, 0.0);
  outer.LineTo(33 * kMm, 0.0);
  outer.LineTo(33 * kMm, 50 * kMm);
  outer.LineTo(33 * kMm, 130 * kMm);
  outer.LineTo(33 * kMm, 150 * kMm);
  outer.Append(Simplify(shoulder));
  outer.LineTo(13 * kMm, 195 * kMm);
  outer.LineTo(15 * kMm, 195 * kMm);
  outer.LineTo(15 * kMm, 222 * kMm);
  outer.LineTo(0.0, 222 * kMm);
  Profile cavity;  // walked from the top down, so that its normals point into the air
  cavity.Add(0.0, 219 * kMm);
  cavity.LineTo(10 * kMm, 219 * kMm);
  cavity.LineTo(10 * kMm, 185 * kMm);
  cavity.Append(Reversed(Simplify(OffsetLine(shoulder, -3 * kMm))));
  cavity.LineTo(30 * kMm, 6 * kMm);
  cavity.LineTo(0.0, 6 * kMm);

  Built b;
  RevolveOptions options;
  options.segments = SegmentsFor(33 * kMm, 8);
  options.segment_material = [](const Point2& mid) {
    if (mid.y() >= 194 * kMm) return 2;
    if (mid.x() > 32.5 * kMm && mid.y() > 50 * kMm && mid.y() < 130 * kMm) return 1;
    return 0;
  };
  Revolve(RoundCorners(outer.points(), 2 * kMm), options, b.mesh);
  options.segment_material = nullptr;
  Revolve(RoundCorners(cavity.points(), 1.5 * kMm), options, b.mesh);
  b.materials = {Glass(), Diffuse("paper_label", Eigen::Vector3d(0.80, 0.72, 0.45), 0.75),
                 Specular("metal_cap", Eigen::Vector3d(0.65, 0.65, 0.68), 0.6, 0.6, 80.0)};
  b.symmetry = ContinuousAboutZ();  // the band and the cap are uniform all round
  return b;
}

// A printed carton or box: `polygons` with one atlas texture at `px_per_m`.
Built PrintedSolid(const std::vector<Polygon3>& polygons, const Eigen::Vector3d& inside,
                   const Brand& brand, double px_per_m) {
  cv::Size atlas_size;
  const std::vector<Panel> panels = LayoutPanels(polygons, px_per_m, 2048, atlas_size);
  Built b;
  b.mesh = MeshFromPolygons(polygons, inside, panels, atlas_size);
  Material print = Diffuse("print", Eigen::Vector3d::Constant(0.9), 0.7);
  print.specular = 0.1;
  print.texture = cv::Mat(atlas_size, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < panels.size(); ++i)
    PaintPanel(print.texture, panels[i].rect, brand, static_cast<int>(i));
  b.materials = {std::move(print)};
  return b;  // no symmetry: the print tells every side apart
}

Built MakeCerealBox() {
  const Brand brand{"CRUNCHY OATS",          "whole grain - 500 g",  cv::Scalar(40, 190, 250),
                    cv::Scalar(40, 40, 200), cv::Scalar(30, 20, 60), 11};
  return PrintedSolid(BoxPolygons(190 * kMm, 70 * kMm, 280 * kMm), Eigen::Vector3d(0, 0, 0.14),
                      brand, 2500.0);
}

Built MakeMilkBox1() {
  const Brand brand{"FRESH MILK",
                    "1 litre - 3.5 % fat",
                    cv::Scalar(245, 240, 235),
                    cv::Scalar(200, 120, 30),
                    cv::Scalar(120, 50, 10),
                    23};
  return PrintedSolid(GableCartonPolygons(70 * kMm, 195 * kMm, 30 * kMm),
                      Eigen::Vector3d(0, 0, 0.1), brand, 4000.0);
}

Built MakeMilkBox2() {
  const Brand brand{"ALPEN MILCH",           "H-Milch 1 l",          cv::Scalar(235, 245, 240),
                    cv::Scalar(60, 160, 40), cv::Scalar(20, 80, 20), 37};
  return PrintedSolid(BoxPolygons(95 * kMm, 64 * kMm, 166 * kMm), Eigen::Vector3d(0, 0, 0.08),
                      brand, 4000.0);
}

Built MakeCupNoodle() {
  // A printed paper cup (31 mm radius at the base, 47 mm at the top, 86 mm high) with a foil lid;
  // closed, so it is modelled as a solid.
  constexpr double kPrintTop = 86 * kMm;
  Profile profile;
  profile.Add(0.0, 0.0);
  profile.LineTo(31 * kMm, 0.0);
  profile.LineTo(47 * kMm, kPrintTop, 10 * kMm);
  profile.LineTo(48.5 * kMm, kPrintTop);
  profile.LineTo(48.5 * kMm, 90 * kMm);
  profile.LineTo(0.0, 90 * kMm);
  Built b;
  RevolveOptions options;
  options.segments = SegmentsFor(48.5 * kMm, 8);
  options.segment_material = [](const Point2& mid) {
    if (mid.y() >= kPrintTop - 0.5 * kMm) return 1;  // lid and its rolled edge
    if (mid.y() < 0.5 * kMm) return 2;               // bottom
    return 0;
  };
  options.uv = [](double u, const Point2& rz) {
    return Eigen::Vector2f(static_cast<float>(u), static_cast<float>(std::clamp(
                                                      (kPrintTop - rz.y()) / kPrintTop, 0.0, 1.0)));
  };
  Revolve(RoundCorners(profile.points(), 1.5 * kMm), options, b.mesh);

  // The print wraps once around the cup: 4 px/mm along the mean circumference.
  const cv::Size size(static_cast<int>(2 * kPi * 39 * 4), static_cast<int>(kPrintTop / kMm * 4));
  Material print = Diffuse("print", Eigen::Vector3d::Constant(0.9), 0.7);
  print.specular = 0.1;
  print.texture = cv::Mat(size, CV_8UC3);
  const Brand brand{"NOODLE CUP",
                    "instant ramen - chicken",
                    cv::Scalar(250, 250, 250),
                    cv::Scalar(30, 30, 210),
                    cv::Scalar(20, 20, 140),
                    41};
  for (int i = 0; i < 3; ++i) {
    const int x0 = size.width * i / 3;
    const int x1 = size.width * (i + 1) / 3;
    PaintPanel(print.texture, cv::Rect(x0, 0, x1 - x0, size.height), brand, i);
  }
  b.materials = {std::move(print),
                 Specular("foil_lid", Eigen::Vector3d(0.8, 0.8, 0.82), 0.7, 0.5, 40.0),
                 Diffuse("paper", Eigen::Vector3d::Constant(0.85), 0.8)};
  return b;
}

// papers/001's "depth-less opaque" objects: opaque, yet an active depth sensor loses them because
// too little of the projector's light comes back diffusely (docs/objects.md, Materials). The depth
// model's weak-signal rule fires where ir_albedo * cos(incidence) / r^2 < min_ir_signal (0.02 at
// 1 m): for ir_albedo * cos < 0.0072 already at 0.6 m.

// A black mug in an IR-absorbing glaze (carbon-black pigments absorb the 830 nm band as well as
// the visible one): a thick straight-walled vessel, without a handle.
Built MakeBlackMug() {
  Material glaze =
      Specular("black_ir_absorbing_glaze", Eigen::Vector3d::Constant(0.02), 0.005, 0.04, 200.0);
  return RevolvedGlass(
      StraightVesselProfile(40 * kMm, 41 * kMm, 95 * kMm, 4 * kMm, 6 * kMm, 2.5 * kMm),
      std::move(glaze));
}

// A closed chrome-plated can: a mirror in the visible and the near infrared alike, with almost no
// diffuse part, so the projector's light leaves specularly and only its glints come back.
Built MakeChromeCan() {
  Profile profile;
  profile.Add(0.0, 0.0);
  profile.LineTo(33 * kMm, 0.0);
  profile.LineTo(33 * kMm, 120 * kMm, 10 * kMm);
  profile.LineTo(0.0, 120 * kMm);
  Built b;
  RevolveOptions options;
  options.segments = SegmentsFor(33 * kMm, 8);
  Revolve(RoundCorners(profile.points(), 2.0 * kMm), options, b.mesh);
  b.mesh.face_materials.clear();
  b.materials = {Specular("chrome", Eigen::Vector3d::Constant(0.01), 0.003, 0.65, 2000.0)};
  b.symmetry = ContinuousAboutZ();
  return b;
}

// A wide bowl in a glossy dark glaze: its glaze mirrors about 4 % at normal incidence (n about
// 1.5), the dark body under it returns little of the visible and of the near-infrared light.
Built MakeGlossyDarkBowl() {
  Material glaze =
      Specular("glossy_dark_glaze", Eigen::Vector3d(0.05, 0.04, 0.035), 0.006, 0.08, 400.0);
  return RevolvedGlass(
      StraightVesselProfile(38 * kMm, 75 * kMm, 70 * kMm, 5 * kMm, 7 * kMm, 8 * kMm),
      std::move(glaze));
}

struct Recipe {
  ObjectLibraryEntry entry;
  Built (*build)();
};

const std::vector<Recipe>& Recipes() {
  static const std::vector<Recipe> recipes = {
      {{"bank", "papers/000",
        "glass jar money bank, 120 mm tall, 90 mm wide, 60 mm mouth, 3 mm wall"},
       MakeBank},
      {{"bottle", "papers/000", "glass bottle, 280 mm tall, 74 mm wide, 28 mm neck, 3 mm wall"},
       MakeBottle},
      {{"bucket", "papers/000",
        "small tapered glass bucket, 90 mm tall, 96 to 126 mm wide, 3 mm wall"},
       [] { return StraightGlass(48, 63, 90, 3, 5); }},
      {{"glass", "papers/000",
        "glass tumbler, 100 mm tall, 62 to 74 mm wide, 2.5 mm wall, 8 mm base"},
       [] { return StraightGlass(31, 37, 100, 2.5, 8); }},
      {{"wine_glass", "papers/000",
        "wine glass, 190 mm tall, 79 mm bowl, 70 mm foot, 7 mm stem, 1.5 mm wall"},
       MakeWineGlass},
      {{"tall_glass", "papers/000", "tall glass, 150 mm tall, 62 to 68 mm wide, 2 mm wall"},
       [] { return StraightGlass(31, 34, 150, 2, 7); }},
      {{"small_cup", "papers/000", "small glass cup, 60 mm tall, 60 to 68 mm wide, 2.5 mm wall"},
       [] { return StraightGlass(30, 34, 60, 2.5, 5); }},
      {{"middle_cup", "papers/000", "middle glass cup, 80 mm tall, 68 to 78 mm wide, 2.5 mm wall"},
       [] { return StraightGlass(34, 39, 80, 2.5, 5); }},
      {{"yellow_cup", "papers/000",
        "yellow-tinted glass cup, 95 mm tall, 74 to 84 mm wide, 3 mm wall"},
       [] { return StraightGlass(37, 42, 95, 3, 6, YellowGlass()); }},
      {{"perfume_bottle", "papers/000",
        "solid glass perfume bottle, 55 x 35 x 75 mm body, round neck, black cap, 104 mm tall"},
       MakePerfumeBottle},
      {{"perfume_ball", "papers/000",
        "glass perfume ball, 64 mm sphere, 14 mm neck, 70 mm tall, 4 mm wall"},
       MakePerfumeBall},
      {{"perfume_box", "papers/000", "solid glass block, 60 x 45 x 30 mm"}, MakePerfumeBox},
      {{"cup", "papers/002", "glass cup, 95 mm tall, 72 to 80 mm wide, 2.5 mm wall"},
       [] { return StraightGlass(36, 40, 95, 2.5, 6); }},
      {{"flower", "papers/002", "six-petal flower vase, 120 mm tall, up to 97 mm wide, 3 mm wall"},
       MakeFlower},
      {{"heart", "papers/002", "heart-section glass, 90 mm tall, about 107 mm wide, 3 mm wall"},
       MakeHeart},
      {{"square", "papers/002", "square-section glass, 95 mm tall, 64 mm square, 3 mm wall"},
       MakeSquare},
      {{"stemless", "papers/002",
        "stemless wine glass, 110 mm tall, 92 mm bowl, 72 mm rim, 2 mm wall"},
       MakeStemless},
      {{"goblet", "papers/001", "goblet, 167 mm tall, 85 mm bowl, 80 mm foot, 2.5 mm wall"},
       MakeGoblet},
      {{"beaker", "papers/001", "250 ml lab beaker, 95 mm tall, 70 mm wide, 1.6 mm wall"},
       [] { return StraightGlass(35, 35, 95, 1.6, 1.8, Glass(), 4.0); }},
      {{"test_tube", "papers/001", "round-bottom test tube, 150 mm long, 16 mm wide, 1 mm wall"},
       MakeTestTube},
      {{"graduated_cylinder", "papers/001",
        "graduated cylinder on a round foot, 250 mm tall, 28 mm tube, 80 mm foot, 1.5 mm wall"},
       MakeGraduatedCylinder},
      {{"wooden_cube", "papers/003", "opaque wooden cube, 50 mm, uniform colour"}, MakeWoodenCube},
      {{"plastic_bottle", "papers/003",
        "PET water bottle, 210 mm tall, 64 mm wide, 0.5 mm wall, 28 mm threaded finish"},
       MakePlasticBottle},
      {{"labelled_bottle", "papers/003",
        "glass bottle with paper label band and opaque cap, 222 mm tall, 66 mm wide, 3 mm wall"},
       MakeLabelledBottle},
      {{"cereal_box", "papers/004", "printed cereal box, 190 x 70 x 280 mm"}, MakeCerealBox},
      {{"cup_noodle", "papers/004",
        "printed instant-noodle cup with foil lid, 90 mm tall, 62 to 97 mm wide"},
       MakeCupNoodle},
      {{"milk_box_1", "papers/004", "printed gable-top milk carton, 70 x 70 x 225 mm"},
       MakeMilkBox1},
      {{"milk_box_2", "papers/004", "printed brick milk carton, 95 x 64 x 166 mm"}, MakeMilkBox2},
      {{"black_mug", "papers/001",
        "black IR-absorbing glazed mug (no handle), 95 mm tall, 82 mm wide, 4 mm wall"},
       MakeBlackMug},
      {{"chrome_can", "papers/001", "closed chrome-plated can, 120 mm tall, 66 mm wide"},
       MakeChromeCan},
      {{"glossy_dark_bowl", "papers/001",
        "glossy dark-glazed bowl, 70 mm tall, 76 to 150 mm wide, 5 mm wall"},
       MakeGlossyDarkBowl},
  };
  return recipes;
}

}  // namespace

const std::vector<ObjectLibraryEntry>& ListLibraryObjects() {
  static const std::vector<ObjectLibraryEntry> entries = [] {
    std::vector<ObjectLibraryEntry> list;
    for (const Recipe& recipe : Recipes()) list.push_back(recipe.entry);
    return list;
  }();
  return entries;
}

namespace {

ObjectModel BuildLibraryObject(std::string_view name) {
  const std::vector<Recipe>& recipes = Recipes();
  for (std::size_t i = 0; i < recipes.size(); ++i) {
    if (recipes[i].entry.name != name) continue;
    Built built = recipes[i].build();
    ObjectModel model;
    model.id = static_cast<int>(i) + 1;
    model.name = recipes[i].entry.name;
    model.mesh = std::move(built.mesh);
    if (model.mesh.face_materials.size() != model.mesh.faces.size() ||
        std::all_of(model.mesh.face_materials.begin(), model.mesh.face_materials.end(),
                    [](std::int32_t m) { return m == 0; })) {
      model.mesh.face_materials.clear();
    }
    ComputeVertexNormals(model.mesh);
    model.materials = std::move(built.materials);
    model.symmetry = std::move(built.symmetry);
    model.up_axis_in_obj = Eigen::Vector3d::UnitZ();
    model.base_point_in_obj = Eigen::Vector3d::Zero();
    // A fixed seed per model, so that eval points never change between runs.
    FinalizeModel(model, kEvalPoints, 0x6c62'0000ULL + static_cast<std::uint64_t>(model.id));
    return model;
  }
  std::string known;
  for (const Recipe& recipe : recipes) known += (known.empty() ? "" : ", ") + recipe.entry.name;
  throw Error("object library",
              "unknown object '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace

ObjectModel MakeLibraryObject(std::string_view name) {
  // Building a model (its mesh, diameter and eval points) costs milliseconds and a suite asks for
  // the same few once per scene: each is built once per process. The models are pure functions of
  // their names, so the copies are the same bit for bit as a fresh build.
  static std::mutex mutex;
  static std::map<std::string, ObjectModel, std::less<>> built;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = built.find(name);
  if (it == built.end()) it = built.emplace(std::string(name), BuildLibraryObject(name)).first;
  return it->second;
}

}  // namespace glassbench::datasets
