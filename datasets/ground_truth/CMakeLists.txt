# glassbench_ground_truth: the answer of a dataset (GroundTruth, its loading, the dataset writer). A
# target of its own so that the engine, which links only glassbench_datasets, cannot name it.
file(GLOB ground_truth_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
glassbench_module(ground_truth SOURCES ${ground_truth_sources} PUBLIC_DEPS glassbench::datasets
                  PRIVATE_DEPS opencv_imgcodecs)
