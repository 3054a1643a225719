// User models from files: the real point-cloud models of the transparent_objects sample, and a
// library export read back through the BOP reader.

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/model_file.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/datasets/ply.h"
#include "test_support.h"

namespace glassbench::datasets {
namespace {

namespace fs = std::filesystem;

Material Glass() {
  Material m;
  m.name = "glass";
  m.kind = SurfaceKind::kDielectric;
  return m;
}

TEST(LoadModelFile, RealPointCloudModelsAreUsable) {
  const fs::path dir = testing::RealDataDir() / "wg_transparent_objects_kinect_sample";
  // (file, name, height of the glass in m: the z extent of the file, measured independently with
  // awk)
  const struct {
    const char* file;
    const char* name;
    double height;
  } cases[] = {{"trainObject_1.ply", "glass", 0.178011 + 0.000542805},
               {"trainObject_2.ply", "middle_cup", 0.125602 + 0.000573118}};
  int id = 1;
  for (const auto& c : cases) {
    ModelFileOptions options;
    options.id = id++;
    options.name = c.name;
    options.material = Glass();
    options.symmetry.continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
    const ObjectModel m = LoadModelFile(dir / c.file, options);
    EXPECT_EQ(m.name, c.name);
    EXPECT_TRUE(m.mesh.IsPointCloud());
    ASSERT_EQ(m.mesh.vertices.size(), m.mesh.normals.size());
    EXPECT_GT(m.mesh.vertices.size(), 1000u);
    EXPECT_EQ(m.material_class, MaterialClass::kTransparent);
    // Eval points: the cloud itself (it has fewer than 4096 points).
    EXPECT_EQ(m.eval_points_in_obj.size(), m.mesh.vertices.size());
    // Normals are unit vectors, consistently oriented: along the radial direction on the wall of
    // the cup. (The captured clouds differ: trainObject_1's normals point out of the glass,
    // trainObject_2's into it.)
    int outward = 0;
    for (std::size_t i = 0; i < m.mesh.vertices.size(); ++i) {
      EXPECT_NEAR(m.mesh.normals[i].norm(), 1.0, 1e-3);
      const Eigen::Vector3d radial(m.mesh.vertices[i].x(), m.mesh.vertices[i].y(), 0.0);
      outward += radial.dot(m.mesh.normals[i]) > 0.0;
    }
    const int n = static_cast<int>(m.mesh.vertices.size());
    EXPECT_GT(std::max(outward, n - outward), static_cast<int>(0.7 * n)) << c.file;
    // Metres, a glass-sized object standing on z = 0: the base point is the lowest point on the
    // axis.
    double min_z = 1e9;
    for (const Eigen::Vector3d& v : m.mesh.vertices) min_z = std::min(min_z, v.z());
    EXPECT_NEAR(m.base_point_in_obj.z(), min_z, 1e-12);
    EXPECT_LT(m.base_point_in_obj.head<2>().norm(), 0.01);
    EXPECT_GT(m.diameter, c.height);  // the diagonal exceeds the height
    EXPECT_LT(m.diameter, c.height * 1.6);
    EXPECT_EQ(m.diameter, ComputeDiameter(m.mesh.vertices));
  }
}

TEST(LoadModelFile, RejectsUnknownTypesAndMissingFiles) {
  testing::ScratchDir dir("model-file");
  testing::WriteText(dir / "x.obj", "v 0 0 0\n");
  GB_EXPECT_ERROR(LoadModelFile(dir / "x.obj"), "x.obj", "unknown model file type");
  GB_EXPECT_ERROR(LoadModelFile(dir / "absent.ply"), "absent.ply");
}

TEST(ModelsExport, OlderEvalPointCloudsAreStillRead) {
  std::vector<ObjectModel> models = {MakeLibraryObject("glass")};
  models[0].id = 3;
  testing::ScratchDir dir("models-export-old");
  WriteModels(dir.path(), models);
  // A folder of an older glassbench: models_eval/ held the points alone.
  TriangleMesh cloud;
  cloud.vertices = models[0].eval_points_in_obj;
  WritePly(dir / "models_eval" / ModelFileName(3), cloud, PlyWriteOptions{.scale = 1e-3});
  const std::vector<ObjectModel> back = LoadBopModels(dir.path());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].eval_points_in_obj.size(), models[0].eval_points_in_obj.size());
  EXPECT_TRUE(back[0].eval_faces.empty());
  // Written again, the folder is BOP's: the same points with faces.
  WriteModels(dir.path(), back);
  const TriangleMesh eval = ReadPly(dir / "models_eval" / ModelFileName(3));
  EXPECT_EQ(eval.vertices.size(), models[0].eval_points_in_obj.size());
  EXPECT_FALSE(eval.faces.empty());
}

TEST(ModelsExport, LibraryRoundTripsThroughTheBopReader) {
  std::vector<ObjectModel> models;
  for (const ObjectLibraryEntry& e : ListLibraryObjects())
    models.push_back(MakeLibraryObject(e.name));
  testing::ScratchDir dir("models-export");
  WriteModels(dir.path(), models);
  const std::vector<ObjectModel> back = LoadBopModels(dir.path());
  ASSERT_EQ(back.size(), models.size());
  ModelsInfo expected_info;
  for (std::size_t i = 0; i < models.size(); ++i) {
    const ObjectModel& a = models[i];
    const ObjectModel& b = back[i];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.material_class, a.material_class);
    // Lengths come back within one ulp: not every double in metres is x / 1000 of a double x in
    // millimetres; the files themselves round-trip byte for byte (below).
    EXPECT_NEAR(b.diameter, a.diameter, 1e-15);
    EXPECT_EQ(b.up_axis_in_obj, a.up_axis_in_obj);
    EXPECT_LE((b.base_point_in_obj - a.base_point_in_obj).norm(), 1e-15);
    ASSERT_EQ(b.mesh.vertices.size(), a.mesh.vertices.size());
    ASSERT_EQ(b.mesh.faces.size(), a.mesh.faces.size());
    EXPECT_EQ(b.mesh.faces, a.mesh.faces);
    EXPECT_EQ(b.mesh.face_materials, a.mesh.face_materials);
    EXPECT_EQ(b.mesh.uvs.size(), a.mesh.uvs.size());
    double worst = 0.0;
    for (std::size_t v = 0; v < a.mesh.vertices.size(); ++v) {
      worst = std::max(worst, (a.mesh.vertices[v] - b.mesh.vertices[v]).norm());
    }
    EXPECT_LT(worst, 1e-7);  // float millimetres: ~1e-5 mm relative
    ASSERT_EQ(b.eval_points_in_obj.size(), a.eval_points_in_obj.size());
    // models_eval/ is BOP's eval model: a mesh whose vertices are the eval points (float mm) and
    // whose faces cover them; the reader keeps both.
    {
      double eval_worst = 0.0;
      for (std::size_t v = 0; v < a.eval_points_in_obj.size(); ++v)
        eval_worst =
            std::max(eval_worst, (a.eval_points_in_obj[v] - b.eval_points_in_obj[v]).norm());
      EXPECT_LT(eval_worst, 1e-7);
      EXPECT_EQ(b.eval_faces, MakeEvalFaces(a.mesh, a.eval_points_in_obj));
      EXPECT_GT(b.eval_faces.size(),
                a.eval_points_in_obj.size());  // about 2 per point on a closed surface
    }
    ASSERT_EQ(b.materials.size(), a.materials.size());
    for (std::size_t m = 0; m < a.materials.size(); ++m) {
      EXPECT_EQ(b.materials[m].kind, a.materials[m].kind);
      EXPECT_EQ(b.materials[m].ior_visible, a.materials[m].ior_visible);
      EXPECT_EQ(b.materials[m].absorption_per_m, a.materials[m].absorption_per_m);
      EXPECT_EQ(b.materials[m].albedo, a.materials[m].albedo);
      EXPECT_EQ(b.materials[m].texture.size(), a.materials[m].texture.size());
      if (!a.materials[m].texture.empty()) {
        EXPECT_EQ(cv::norm(b.materials[m].texture, a.materials[m].texture, cv::NORM_INF), 0.0);
      }
    }
    ASSERT_EQ(b.symmetry.discrete.size(), a.symmetry.discrete.size());
    ASSERT_EQ(b.symmetry.continuous.size(), a.symmetry.continuous.size());
    for (std::size_t k = 0; k < a.symmetry.discrete.size(); ++k) {
      EXPECT_EQ(b.symmetry.discrete[k].rotation, a.symmetry.discrete[k].rotation);
      EXPECT_LE((b.symmetry.discrete[k].translation - a.symmetry.discrete[k].translation).norm(),
                1e-15);
    }
    expected_info[a.id] = MakeModelInfo(a);
  }
  // The toolkit reads the eval models' own models_info.json: the same file.
  EXPECT_EQ(ReadFileToString(dir / "models_eval/models_info.json"),
            ReadFileToString(dir / "models/models_info.json"));
  // models_info.json equals the one written from the in-memory models, and rewriting it gives the
  // same bytes.
  const ModelsInfo info = ReadModelsInfo(dir / "models/models_info.json");
  ASSERT_EQ(info.size(), expected_info.size());
  for (const auto& [obj_id, e] : expected_info) {
    EXPECT_NEAR(info.at(obj_id).diameter, e.diameter, 1e-15);
    EXPECT_LE((info.at(obj_id).min - e.min).norm(), 1e-15);
    EXPECT_LE((info.at(obj_id).size - e.size).norm(), 1e-15);
  }
  WriteModelsInfo(dir / "again.json", info);
  EXPECT_EQ(ReadFileToString(dir / "again.json"),
            ReadFileToString(dir / "models/models_info.json"));
}

}  // namespace
}  // namespace glassbench::datasets
