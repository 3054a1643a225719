# glassbench_datasets: value types and file formats, the bottom layer (depends on no other module).
file(GLOB datasets_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
glassbench_module(datasets
  SOURCES ${datasets_sources}
  PUBLIC_DEPS Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json OpenEXR::OpenEXR Imath::Imath
               TinyGLTF::TinyGLTF nanoflann::nanoflann TBB::tbb)
add_subdirectory(ground_truth)
