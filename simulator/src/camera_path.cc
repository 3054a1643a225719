#include "glassbench/simulator/camera_path.h"

#include <cctype>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "glassbench/datasets/error.h"

namespace glassbench::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr CameraPathKind kKinds[] = {CameraPathKind::kHemisphere, CameraPathKind::kFixed,
                                     CameraPathKind::kOrbit, CameraPathKind::kBurst,
                                     CameraPathKind::kViews};

// The view direction of a camera must not be (nearly) parallel to its up direction: the image's
// horizontal axis would be undefined.
bool Aimable(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = target - eye;
  if (!(forward.norm() > 1e-9) || !(up.norm() > 1e-9)) return false;
  return forward.normalized().cross(up.normalized()).norm() > 1e-6;
}

bool Fail(std::string* error, const std::string& field, const std::string& what) {
  if (error != nullptr) *error = field + ": " + what;
  return false;
}

bool CheckView(const CameraView& v, const std::string& field, std::string* error) {
  if (!v.eye.allFinite() || !v.up.allFinite() || (v.target && !v.target->allFinite())) {
    return Fail(error, field, "eye, target and up must be finite");
  }
  if (v.target && !Aimable(v.eye, *v.target, v.up)) {
    return Fail(error, field, "eye and target must differ and the view must not be parallel to up");
  }
  if (!(v.up.norm() > 1e-9)) return Fail(error, field + ".up", "must not be zero");
  return true;
}

}  // namespace

std::string_view ToString(CameraPathKind k) {
  switch (k) {
    case CameraPathKind::kHemisphere:
      return "hemisphere";
    case CameraPathKind::kFixed:
      return "fixed";
    case CameraPathKind::kOrbit:
      return "orbit";
    case CameraPathKind::kBurst:
      return "burst";
    case CameraPathKind::kViews:
      return "views";
  }
  return "hemisphere";
}

CameraPathKind ParseCameraPathKind(std::string_view text) {
  std::string known;
  for (CameraPathKind k : kKinds) {
    if (ToString(k) == text) return k;
    known += (known.empty() ? "" : ", ") + std::string(ToString(k));
  }
  throw Error("camera.path", "unknown path \"" + std::string(text) + "\" (known: " + known + ")");
}

int CameraPath::Length() const {
  int total = 0;
  for (const CameraSegment& s : segments) {
    if (s.Length() == 0) return 0;
    total += s.Length();
  }
  return total;
}

std::pair<int, int> CameraPath::Locate(int frame) const {
  GB_CHECK_MSG(!segments.empty() && frame >= 0, "CameraPath::Locate: bad frame");
  int first = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const int n = segments[i].Length();
    if (n == 0 || frame < first + n) return {static_cast<int>(i), frame - first};
    first += n;
  }
  GB_CHECK_MSG(false, "CameraPath::Locate: frame beyond the path");
  return {0, 0};
}

const std::string& CameraPath::RoleOf(int frame) const {
  return segments[static_cast<std::size_t>(Locate(frame).first)].role;
}

bool CameraPath::HasRoles() const {
  for (const CameraSegment& s : segments) {
    if (!s.role.empty()) return true;
  }
  return false;
}

bool CameraPath::IsValid(std::string* error) const {
  if (segments.empty()) return Fail(error, "camera.segments", "needs at least one segment");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const CameraSegment& s = segments[i];
    const std::string field =
        segments.size() == 1 ? std::string("camera") : "camera.segments[" + std::to_string(i) + "]";
    if (s.kind == CameraPathKind::kViews) {
      if (s.views.empty()) return Fail(error, field + ".views", "needs at least one view");
      for (std::size_t v = 0; v < s.views.size(); ++v) {
        if (!CheckView(s.views[v], field + ".views[" + std::to_string(v) + "]", error))
          return false;
      }
    } else if (s.frames < 0 || (s.frames == 0 && segments.size() > 1)) {
      return Fail(
          error, field + ".frames",
          "must be >= 1 in a path of several segments (got " + std::to_string(s.frames) + ")");
    }
    for (char c : s.role) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) {
        return Fail(error, field + ".role",
                    "letters, digits, '_' and '-' only (got \"" + s.role + "\")");
      }
    }
    switch (s.kind) {
      case CameraPathKind::kHemisphere:  // checked with the scene's camera options
        break;
      case CameraPathKind::kFixed:
        if (!CheckView(s.view, field, error)) return false;
        break;
      case CameraPathKind::kOrbit:
        if (!(s.distance > 0.0)) return Fail(error, field + ".distance", "must be > 0");
        if (!(std::abs(s.elevation_deg) < 89.9)) {
          return Fail(error, field + ".elevation_deg",
                      "must lie in (-89.9, 89.9): the camera must not look straight down or up");
        }
        if (s.view.target && !s.view.target->allFinite())
          return Fail(error, field + ".target", "must be finite");
        break;
      case CameraPathKind::kBurst:
        if (!CheckView(s.view, field, error)) return false;
        if (!(s.axis_in_cam.norm() > 1e-9) || !s.axis_in_cam.allFinite())
          return Fail(error, field + ".axis", "must be a non-zero direction");
        if (!std::isfinite(s.step)) return Fail(error, field + ".step", "must be finite");
        break;
      case CameraPathKind::kViews:
        break;
    }
  }
  return true;
}

Rigid3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
               const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  Eigen::Vector3d right = forward.cross(up.normalized());
  GB_CHECK_MSG(right.norm() > 1e-9, "LookAt: the view direction is parallel to up");
  right.normalize();
  const Eigen::Vector3d down = forward.cross(right);
  Rigid3d world_from_cam;
  world_from_cam.rotation.col(0) = right;
  world_from_cam.rotation.col(1) = down;
  world_from_cam.rotation.col(2) = forward;
  world_from_cam.translation = eye;
  return world_from_cam;
}

Rigid3d SegmentCamera(const CameraSegment& segment, int index,
                      const Eigen::Vector3d& objects_centre) {
  // A view without its own target aims at the objects, known only now: check it here.
  auto target_of = [&](const CameraView& v) {
    const Eigen::Vector3d target = v.target.value_or(objects_centre);
    if (segment.kind != CameraPathKind::kOrbit && !Aimable(v.eye, target, v.up)) {
      throw Error("camera",
                  "a view without a target looks from its eye straight along `up` at "
                  "the objects' centre (or sits on it): give it a target");
    }
    return target;
  };
  switch (segment.kind) {
    case CameraPathKind::kFixed:
      return LookAt(segment.view.eye, target_of(segment.view), segment.view.up);
    case CameraPathKind::kOrbit: {
      const Eigen::Vector3d target = target_of(segment.view);
      const double azimuth =
          (segment.start_azimuth_deg + index * segment.azimuth_step_deg) * kDegToRad;
      const double elevation = segment.elevation_deg * kDegToRad;
      const Eigen::Vector3d eye =
          target + segment.distance * Eigen::Vector3d(std::cos(elevation) * std::sin(azimuth),
                                                      -std::cos(elevation) * std::cos(azimuth),
                                                      std::sin(elevation));
      return LookAt(eye, target);
    }
    case CameraPathKind::kBurst: {
      Rigid3d world_from_cam = LookAt(segment.view.eye, target_of(segment.view), segment.view.up);
      world_from_cam.translation +=
          world_from_cam.rotation * (index * segment.step * segment.axis_in_cam.normalized());
      return world_from_cam;
    }
    case CameraPathKind::kViews: {
      const CameraView& v = segment.views.at(static_cast<std::size_t>(index));
      return LookAt(v.eye, target_of(v), v.up);
    }
    case CameraPathKind::kHemisphere:
      break;
  }
  GB_CHECK_MSG(false, "SegmentCamera: a hemisphere segment is drawn by the sampler");
  return {};
}

}  // namespace glassbench::sim
