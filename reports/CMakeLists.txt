# glassbench_reports: metrics, matching, aggregation, tables and plots (issue: reports). Sees datasets and
# their ground truth (glassbench_ground_truth), nothing else.
file(GLOB reports_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
glassbench_module(reports SOURCES ${reports_sources} PUBLIC_DEPS glassbench::datasets glassbench::ground_truth
                  PRIVATE_DEPS nanoflann::nanoflann nlohmann_json::nlohmann_json TBB::tbb opencv_imgproc
                               opencv_imgcodecs)
# Published reference tables (papers' numbers printed beside ours) are data files read at run time.
if(reports_sources)
  target_compile_definitions(glassbench_reports PRIVATE
                             GLASSBENCH_REFERENCES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/references")
endif()
