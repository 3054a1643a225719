# glassbench_ground_truth: the answer of a dataset (scene_gt.json and scene_gt_info.json, GroundTruth,
# their loading, the dataset writer). A target of its own so that the engine, which links only
# glassbench_datasets, cannot name it.
file(GLOB ground_truth_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
glassbench_module(ground_truth SOURCES ${ground_truth_sources} PUBLIC_DEPS glassbench::datasets
                  PRIVATE_DEPS opencv_imgcodecs nlohmann_json::nlohmann_json)
# The BOP files' JSON conventions (bop_json.h, json_util.h), private to glassbench_datasets and this
# target: the ground-truth files are BOP files like the others.
target_include_directories(glassbench_ground_truth PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
