# glassbench_engine: estimation methods and their building blocks (issue 14). Sees datasets only,
# never the simulator, the reports or any ground truth.
#   include/glassbench/engine/  the platform (pose_estimator.h, registry.h, method_options.h) and the
#                               building blocks every method may use (segmentation, support plane, ...)
#   src/                        their code, and builtin_methods.cc: the one registration table
#   methods/NAME/               one folder per method, headers and code side by side, included as
#                               "methods/NAME/x.h"
file(GLOB engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/methods/*/*.cc)
glassbench_module(engine SOURCES ${engine_sources} PUBLIC_DEPS glassbench::datasets Eigen3::Eigen
                  PRIVATE_DEPS Ceres::ceres opencv_imgproc opencv_calib3d opencv_features2d opencv_video opencv_surface_matching opencv_rgbd opencv_dnn nanoflann::nanoflann TBB::tbb)
target_include_directories(glassbench_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
