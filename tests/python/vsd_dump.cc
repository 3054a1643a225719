// vsd_dump DATASET SCENE_ID IM_ID OUT_DIR: the test helper of tests/python/vsd_check.py. For every
// ground-truth instance of the image, renders the eval model's depth (Embree, as VSD does) at the
// true pose and at a few perturbed poses, computes glassbench's VSD of each pair against the
// image's depth, and writes OUT_DIR/cases.json (intrinsics, diameter in mm, delta, taus, the poses,
// glassbench's errors per case) and the renderings as .npy (float32, mm) for an independent numpy
// VSD to recompute from the same renderings and the dataset's own depth PNG.

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/reports/vsd.h"
#include "glassbench/scenarios/vsd_renderer.h"

namespace {

using glassbench::datasets::Rigid3d;

// NumPy's .npy format, version 1.0: a float32 C-order array of rows x cols.
void WriteNpy(const std::string& path, const cv::Mat& image) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" +
                       std::to_string(image.rows) + ", " + std::to_string(image.cols) + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const auto length = static_cast<std::uint16_t>(header.size());
  out.put(static_cast<char>(length & 0xff));
  out.put(static_cast<char>(length >> 8));
  out << header;
  for (int r = 0; r < image.rows; ++r)
    out.write(reinterpret_cast<const char*>(image.ptr<float>(r)), image.cols * sizeof(float));
  if (!out) throw glassbench::Error(path, "could not write");
}

nlohmann::json PoseJson(const Rigid3d& pose) {
  nlohmann::json R = nlohmann::json::array(), t = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R.push_back(pose.rotation(r, c));
    t.push_back(glassbench::datasets::MetresToMillimetres(pose.translation[r]));
  }
  return {{"R", R}, {"t_mm", t}};
}

}  // namespace

int main(int argc, char** argv) {
  namespace gd = glassbench::datasets;
  namespace gr = glassbench::reports;
  if (argc != 5) {
    std::cerr << "usage: vsd_dump DATASET SCENE_ID IM_ID OUT_DIR\n";
    return 2;
  }
  try {
    const std::string out_dir = argv[4];
    const int scene_id = std::stoi(argv[2]), im_id = std::stoi(argv[3]);
    const gd::AnnotatedDataset annotated = gd::AnnotatedDataset::Open(argv[1], "test");
    const gd::BopDataset& dataset = annotated.dataset();
    const std::vector<gd::GtPose>& gts = annotated.annotations(scene_id).gt.at(im_id);
    std::vector<gd::ObjectModel> models;
    for (const gd::GtPose& gt : gts) models.push_back(dataset.LoadModel(gt.obj_id));
    std::map<int, const gd::ObjectModel*> model_of;
    for (const gd::ObjectModel& m : models) model_of[m.id] = &m;
    const auto renderer = glassbench::scenarios::MakeEmbreeDepthRenderer(models);
    const gd::SceneCameraEntry& camera = dataset.scene(scene_id).camera.at(im_id);
    const gd::CameraIntrinsics& k = camera.intrinsics;
    const cv::Mat test =
        gd::ReadDepthPngMillimetres(dataset.DepthFile(scene_id, im_id), camera.depth_scale, &k);

    // Perturbations: the truth, 5 mm sideways, 10 degrees about a tilted axis with 20 mm towards
    // the camera, 30 mm back, and far away (no overlap of the sphere projections: no rendering).
    struct Perturbation {
      const char* name;
      Eigen::Vector3d shift_m;
      Eigen::Vector3d axis;
      double angle_deg;
    };
    const Perturbation perturbations[] = {
        {"true", {0, 0, 0}, {0, 0, 1}, 0.0},
        {"shift5mm", {0.005, 0, 0}, {0, 0, 1}, 0.0},
        {"rot10deg", {0, 0, -0.02}, Eigen::Vector3d(1, 2, 3).normalized(), 10.0},
        {"back30mm", {0, 0, 0.03}, {0, 0, 1}, 0.0},
        {"far", {0.4, 0, 0}, {0, 0, 1}, 0.0},
    };
    nlohmann::json cases = nlohmann::json::array();
    for (std::size_t g = 0; g < gts.size(); ++g) {
      const gd::ObjectModel& model = *model_of.at(gts[g].obj_id);
      const Rigid3d& gt = gts[g].cam_from_obj;
      const std::string gt_file = "gt_" + std::to_string(g) + ".npy";
      WriteNpy(out_dir + "/" + gt_file,
               gr::DepthMetresToMillimetresF32(renderer->RenderDepth(model.id, gt, k)));
      for (const Perturbation& p : perturbations) {
        Rigid3d est = gt;
        est.rotation =
            gt.rotation * gd::AxisAngle(p.axis, p.angle_deg * 3.14159265358979323846 / 180.0);
        est.translation = gt.translation + p.shift_m;
        const gr::VsdErrors errors = gr::Vsd(*renderer, model.id, model.diameter, est, gt, test, k);
        const std::string est_file =
            "est_" + std::to_string(g) + "_" + std::string(p.name) + ".npy";
        WriteNpy(out_dir + "/" + est_file,
                 gr::DepthMetresToMillimetresF32(renderer->RenderDepth(model.id, est, k)));
        cases.push_back({{"gt_id", g},
                         {"obj_id", model.id},
                         {"perturbation", p.name},
                         {"est", PoseJson(est)},
                         {"gt", PoseJson(gt)},
                         {"depth_est", est_file},
                         {"depth_gt", gt_file},
                         {"vsd", std::vector<double>(errors.begin(), errors.end())}});
      }
    }
    const nlohmann::json root = {
        {"K", {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}},
        {"width", k.width},
        {"height", k.height},
        {"delta_mm", gr::VsdOptions{}.delta_mm},
        {"taus", std::vector<double>(gr::VsdTaus().begin(), gr::VsdTaus().end())},
        {"diameters_mm",
         [&] {
           nlohmann::json d = nlohmann::json::object();
           for (const gd::ObjectModel& m : models)
             d[std::to_string(m.id)] = gd::MetresToMillimetres(m.diameter);
           return d;
         }()},
        {"cases", cases}};
    std::ofstream(out_dir + "/cases.json") << root.dump(1);
    std::cout << "wrote " << cases.size() << " cases to " << out_dir << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "vsd_dump: " << e.what() << "\n";
    return 2;
  }
}
