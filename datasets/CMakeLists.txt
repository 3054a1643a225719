# glassbench_datasets: value types and file formats, the bottom layer (depends on no other module).
file(GLOB datasets_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
glassbench_module(datasets
  SOURCES ${datasets_sources}
  PUBLIC_DEPS Eigen3::Eigen opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json OpenEXR::OpenEXR Imath::Imath
               TinyGLTF::TinyGLTF nanoflann::nanoflann TBB::tbb)
add_subdirectory(ground_truth)
if(GLASSBENCH_TSAN)
  # datasets/parallel.h's loops on std::thread (ThreadSanitizer cannot see inside Debian's libtbb).
  set_source_files_properties(src/parallel.cc PROPERTIES COMPILE_DEFINITIONS GLASSBENCH_PARALLEL_STD_THREAD)
endif()
