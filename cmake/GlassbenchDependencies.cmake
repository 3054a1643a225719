# Every dependency comes from a Debian 12 package (scripts/install_deps.sh installs them).
# Versions are those of bookworm; see ../shared/LIBRARIES.md for the pitfalls noted beside each.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d rgbd
             surface_matching)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(Imath 3.1 REQUIRED CONFIG)
find_package(OpenEXR 3.1 REQUIRED CONFIG)
find_package(TinyGLTF 2.7 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(TBB 2021 REQUIRED)
find_package(nanoflann 1.4 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 content hashes of the suite runner
if(GLASSBENCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GLASSBENCH_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED)
endif()

# glassbench_module(NAME SOURCES... DEPS ...): a static library glassbench_NAME with public headers in
# NAME/include (included as "glassbench/NAME/x.h") and the given link dependencies. An empty source list
# gives an INTERFACE library (a module whose code lands with a later issue).
function(glassbench_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target glassbench_${name})
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} glassbench_warnings)
  else()
    add_library(${target} INTERFACE)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
      target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    endif()
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
  endif()
  add_library(glassbench::${name} ALIAS ${target})
endfunction()
