# glassbench_scenarios: suites, the runner and the CLI commands; the only module that sees all the others.
file(GLOB scenarios_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
glassbench_module(scenarios
  SOURCES ${scenarios_sources}
  PUBLIC_DEPS glassbench::datasets glassbench::ground_truth glassbench::simulator glassbench::engine
              glassbench::reports
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs TBB::tbb
               OpenSSL::Crypto)
target_compile_definitions(glassbench_scenarios PRIVATE GLASSBENCH_VERSION="${PROJECT_VERSION}")

# The executable: CLI11 is confined to main.cc (it costs ~15 s to compile a file that includes it).
add_executable(glassbench ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
target_link_libraries(glassbench PRIVATE glassbench::scenarios CLI11::CLI11 glassbench_warnings)
set_target_properties(glassbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(glassbench PRIVATE GLASSBENCH_VERSION="${PROJECT_VERSION}")
