#pragma once
// The model depth renderer VSD needs (reports::ModelDepthRenderer), over Embree: set up here
// because scenarios/ is the one module that sees both the simulator and the reports.

#include <memory>
#include <vector>

#include "glassbench/datasets/object_model.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/vsd.h"

namespace glassbench::scenarios {

// A renderer of the models' eval meshes (as the toolkit renders models_eval/ for VSD): the eval
// points with eval_faces; a model without eval faces renders MakeEvalFaces over its eval points
// (what WriteModels writes), and one without eval points its mesh. Thread safe.
std::unique_ptr<reports::ModelDepthRenderer> MakeEmbreeDepthRenderer(
    const std::vector<datasets::ObjectModel>& models);

// MakeEmbreeDepthRenderer as EvaluateOptions::depth_renderer takes it.
reports::DepthRendererFactory EmbreeDepthRendererFactory();

}  // namespace glassbench::scenarios
