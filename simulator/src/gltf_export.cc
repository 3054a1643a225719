#include "glassbench/simulator/gltf_export.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/texture.h"

namespace glassbench::sim {
namespace {

// A quad with corners c[0..3] (counter-clockwise seen from the side `normal` points to), uv (0, 0)
// at c[3] and (1, 1) at c[1]: c[0] bottom-left, c[1] bottom-right, c[2] top-right, c[3] top-left
// of the texture image.
datasets::TriangleMesh Quad(const Eigen::Vector3d c[4], const Eigen::Vector3d& normal) {
  datasets::TriangleMesh mesh;
  for (int i = 0; i < 4; ++i) mesh.vertices.push_back(c[i]);
  mesh.normals.assign(4, normal);
  mesh.uvs = {Eigen::Vector2f(0.0f, 1.0f), Eigen::Vector2f(1.0f, 1.0f), Eigen::Vector2f(1.0f, 0.0f),
              Eigen::Vector2f(0.0f, 0.0f)};
  mesh.faces = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  mesh.face_materials = {0, 0};
  return mesh;
}

// The texture over a rectangle of the surface's plane, [lo, hi] in its 2-D coordinates (table:
// world x, y; wall: world x, z), image row 0 at hi.y(): each texel the sRGB encoding of the
// albedo at its centre. Empty for a uniform texture (the material's albedo says it all).
cv::Mat BakeTexture(const SurfaceTexture& texture, const Eigen::Vector2d& lo,
                    const Eigen::Vector2d& hi, double texels_per_m) {
  if (texture.kind == TextureKind::kUniform) return {};
  const int width = std::max(1, static_cast<int>(std::lround((hi.x() - lo.x()) * texels_per_m)));
  const int height = std::max(1, static_cast<int>(std::lround((hi.y() - lo.y()) * texels_per_m)));
  const TextureSampler sampler(texture);
  cv::Mat image(height, width, CV_8UC3);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const Eigen::Vector2d p(lo.x() + (c + 0.5) / width * (hi.x() - lo.x()),
                              hi.y() - (r + 0.5) / height * (hi.y() - lo.y()));
      const Eigen::Vector3d albedo = sampler.Albedo(p);
      cv::Vec3b& texel = image.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) {
        const double encoded = LinearToSrgb(std::clamp(albedo[k], 0.0, 1.0));
        texel[2 - k] = static_cast<unsigned char>(std::lround(255.0 * encoded));
      }
    }
  }
  return image;
}

datasets::GltfSceneMesh SurfaceMesh(const std::string& name, const SurfaceTexture& texture,
                                    const Eigen::Vector3d corners[4], const Eigen::Vector3d& normal,
                                    const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                    double texels_per_m) {
  datasets::GltfSceneMesh mesh;
  mesh.name = name;
  mesh.model.name = name;
  mesh.model.mesh = Quad(corners, normal);
  datasets::Material material = SurfaceMaterial(name, texture);
  material.texture = BakeTexture(texture, lo, hi, texels_per_m);
  // A textured surface's albedo is the texture's (RayScene does not multiply them).
  if (!material.texture.empty()) material.albedo = Eigen::Vector3d::Ones();
  mesh.model.materials = {material};
  return mesh;
}

}  // namespace

datasets::GltfScene SceneToGltf(const Scene& scene,
                                const std::vector<datasets::ObjectModel>& models,
                                const GltfExportOptions& options) {
  if (!(options.texels_per_m > 0.0 && options.texels_per_m <= 10000.0)) {
    throw Error("GltfExportOptions", "texels_per_m must lie in (0, 10000] (got " +
                                         std::to_string(options.texels_per_m) + ")");
  }
  datasets::GltfScene out;
  {
    const double hx = 0.5 * scene.table.size.x(), hy = 0.5 * scene.table.size.y();
    const Eigen::Vector3d c[4] = {{-hx, -hy, 0.0}, {hx, -hy, 0.0}, {hx, hy, 0.0}, {-hx, hy, 0.0}};
    out.meshes.push_back(SurfaceMesh("table", scene.table.texture, c, Eigen::Vector3d::UnitZ(),
                                     Eigen::Vector2d(-hx, -hy), Eigen::Vector2d(hx, hy),
                                     options.texels_per_m));
  }
  if (scene.wall.enabled) {
    const double hx = 0.5 * scene.wall.width, y = scene.wall.distance, h = scene.wall.height;
    const Eigen::Vector3d c[4] = {{-hx, y, 0.0}, {hx, y, 0.0}, {hx, y, h}, {-hx, y, h}};
    // Counter-clockwise seen from -y: the wall faces the table.
    out.meshes.push_back(SurfaceMesh("wall", scene.wall.texture, c, -Eigen::Vector3d::UnitY(),
                                     Eigen::Vector2d(-hx, 0.0), Eigen::Vector2d(hx, h),
                                     options.texels_per_m));
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const PlacedObject& placed = scene.objects[i];
    const auto it = std::find_if(models.begin(), models.end(), [&](const datasets::ObjectModel& m) {
      return m.id == placed.obj_id;
    });
    if (it == models.end()) {
      throw Error("SceneToGltf", "no model for obj_id " + std::to_string(placed.obj_id));
    }
    datasets::GltfSceneMesh& mesh = out.meshes.emplace_back();
    mesh.name = "object_" + std::to_string(i) + "_" + it->name;
    mesh.model = *it;
    mesh.world_from_obj = placed.world_from_obj;
  }
  for (std::size_t l = 0; l < scene.area_lights.size(); ++l) {
    const AreaLight& light = scene.area_lights[l];
    const Eigen::Vector3d c[4] = {light.corner, light.corner + light.edge_u,
                                  light.corner + light.edge_u + light.edge_v,
                                  light.corner + light.edge_v};
    datasets::GltfSceneMesh& mesh = out.meshes.emplace_back();
    mesh.name = "area_light_" + std::to_string(l);
    mesh.model.name = mesh.name;
    mesh.model.mesh = Quad(c, light.edge_u.cross(light.edge_v).normalized());
    datasets::Material material;
    material.name = mesh.name;
    material.albedo = Eigen::Vector3d::Zero();
    material.ir_albedo = 0.0;
    material.specular = 0.0;
    mesh.model.materials = {material};
    mesh.emission = light.radiance;
  }
  for (std::size_t l = 0; l < scene.point_lights.size(); ++l) {
    datasets::GltfPointLight& light = out.point_lights.emplace_back();
    light.name = "point_light_" + std::to_string(l);
    light.position = scene.point_lights[l].position;
    light.intensity = scene.point_lights[l].intensity;
  }
  datasets::GltfCamera camera;
  camera.intrinsics = scene.sensor.camera;
  camera.world_from_cam = scene.world_from_cam;
  out.camera = camera;
  out.sky_color = scene.environment.sky_color;
  out.ambient = scene.environment.ambient;
  out.exposure = options.exposure;
  return out;
}

}  // namespace glassbench::sim
