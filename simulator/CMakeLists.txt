# glassbench_simulator: Embree scenes, RGB / IR / sensor-depth rendering, ground truth (issue: simulator).
# Sees datasets only. Its sources land with the simulator issue; until then it is an interface target so
# that the layer rules are already enforced by the links.
file(GLOB simulator_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
glassbench_module(simulator SOURCES ${simulator_sources} PUBLIC_DEPS glassbench::datasets glassbench::ground_truth
                  PRIVATE_DEPS embree TBB::tbb opencv_imgproc opencv_calib3d)
