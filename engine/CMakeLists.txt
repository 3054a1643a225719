# glassbench_engine: pose estimators and their building blocks (issue: engine). Sees datasets only, never the
# simulator, the reports or any ground truth.
file(GLOB engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
glassbench_module(engine SOURCES ${engine_sources} PUBLIC_DEPS glassbench::datasets
                  PRIVATE_DEPS Ceres::ceres opencv_imgproc opencv_calib3d nanoflann::nanoflann TBB::tbb)
