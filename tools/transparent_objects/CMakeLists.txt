# bop_driver: the authors' implementation of papers/000 (wg-perception/transparent_objects) as a
# glassbench external method. Point it at a built copy of that repository:
#   cmake -S . -B build -DTRANSPARENT_OBJECTS_SOURCE=/path/to/transparent_objects \
#         -DTRANSPARENT_OBJECTS_BUILD=/path/to/its/build
cmake_minimum_required(VERSION 3.16)
project(bop_driver CXX)

set(TRANSPARENT_OBJECTS_SOURCE "" CACHE PATH "Source tree of wg-perception/transparent_objects (holds include/edges_pose_refiner)")
set(TRANSPARENT_OBJECTS_BUILD "" CACHE PATH "Its CMake build folder (holds lib/libedges_pose_refiner.so and lib/libfdcm.so)")

if(NOT EXISTS "${TRANSPARENT_OBJECTS_SOURCE}/include/edges_pose_refiner/detector.hpp")
  message(FATAL_ERROR "TRANSPARENT_OBJECTS_SOURCE='${TRANSPARENT_OBJECTS_SOURCE}' has no include/edges_pose_refiner/detector.hpp")
endif()
find_library(EDGES_POSE_REFINER_LIBRARY edges_pose_refiner PATHS "${TRANSPARENT_OBJECTS_BUILD}/lib" NO_DEFAULT_PATH)
find_library(FDCM_LIBRARY fdcm PATHS "${TRANSPARENT_OBJECTS_BUILD}/lib" NO_DEFAULT_PATH)
if(NOT EDGES_POSE_REFINER_LIBRARY OR NOT FDCM_LIBRARY)
  message(FATAL_ERROR "TRANSPARENT_OBJECTS_BUILD='${TRANSPARENT_OBJECTS_BUILD}' has no lib/libedges_pose_refiner.so and lib/libfdcm.so: build their targets edges_pose_refiner and fdcm first")
endif()

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PCL REQUIRED COMPONENTS common)       # the library's public headers include PCL's
# PCL's PLY reader; found as a library: PCL's io component drags in VTK's CMake (MPI) for nothing.
find_library(PCL_IO_LIBRARY NAMES pcl_io pcl_io_ply REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)

add_executable(bop_driver bop_driver.cc)
set_target_properties(bop_driver PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                      BUILD_RPATH "${TRANSPARENT_OBJECTS_BUILD}/lib")
target_include_directories(bop_driver SYSTEM PRIVATE "${TRANSPARENT_OBJECTS_SOURCE}/include" ${PCL_INCLUDE_DIRS})
target_compile_options(bop_driver PRIVATE -Wall -Wextra)
target_link_libraries(bop_driver PRIVATE ${EDGES_POSE_REFINER_LIBRARY} ${FDCM_LIBRARY} ${OpenCV_LIBS} ${PCL_IO_LIBRARY} ${PCL_LIBRARIES}
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
