# Tests: GoogleTest executables discovered by CTest, labelled unit / analytic / golden / io / e2e; Google
# Benchmark programs in bench/. Test sources are collected by folder, one executable per folder.
set(GLASSBENCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared/ folder beside the repository (real data samples, papers)")

if(GLASSBENCH_BUILD_TESTS)
  include(GoogleTest)
  add_library(glassbench_test_support STATIC support/test_support.cc)
  target_include_directories(glassbench_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(glassbench_test_support PUBLIC glassbench::datasets GTest::gtest GTest::gmock
                        PRIVATE glassbench_warnings)
  target_compile_definitions(glassbench_test_support PRIVATE
                             GLASSBENCH_SHARED_DIR="${GLASSBENCH_SHARED_DIR}"
                             GLASSBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             GLASSBENCH_BINARY_DIR="${PROJECT_BINARY_DIR}")

  # glassbench_test_folder(FOLDER LABEL DEPS...): one executable <folder>_tests from FOLDER/*_test.cc.
  function(glassbench_test_folder folder label)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
    if(NOT sources)
      return()
    endif()
    set(target ${folder}_tests)
    add_executable(${target} ${sources})
    target_link_libraries(${target} PRIVATE ${ARGN} glassbench_test_support GTest::gtest_main
                          glassbench_warnings)
    gtest_discover_tests(${target} PROPERTIES LABELS ${label} DISCOVERY_MODE PRE_TEST
                         WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  endfunction()

  glassbench_test_folder(unit unit glassbench::scenarios nanoflann::nanoflann Ceres::ceres opencv_imgproc opencv_imgcodecs
                       nlohmann_json::nlohmann_json TBB::tbb)
  # stage_code_hash_test.cc reads the suite runner's internal hashing.h.
  target_include_directories(unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/scenarios/src)
  target_compile_definitions(unit_tests PRIVATE GLASSBENCH_TEST_VERSION="${PROJECT_VERSION}")
  glassbench_test_folder(io io glassbench::datasets glassbench::ground_truth nlohmann_json::nlohmann_json opencv_imgcodecs TinyGLTF::TinyGLTF)
  glassbench_test_folder(e2e e2e glassbench::scenarios)
  # datasets/parallel.h alone: small, so that scripts/tsan.sh builds it beside the CLI and no more.
  glassbench_test_folder(parallel unit glassbench::datasets TBB::tbb)
  if(TARGET e2e_tests)
    add_dependencies(e2e_tests glassbench)
  endif()

  # The reproduction pages' scripts: reproduction_doc.py (markers and --keep), recognition_by_segment.py.
  find_program(GLASSBENCH_PYTHON3 python3)
  if(GLASSBENCH_PYTHON3)
    add_test(NAME reproduction_doc_python
             COMMAND ${GLASSBENCH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/reproduction_doc_test.py)
    set_tests_properties(reproduction_doc_python PROPERTIES LABELS io)
    add_test(NAME recognition_by_segment_python
             COMMAND ${GLASSBENCH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/recognition_by_segment_test.py)
    set_tests_properties(recognition_by_segment_python PROPERTIES LABELS io)
  endif()

  # An independent Python reader (Debian's python3-numpy, python3-opencv) of a rendered train + test
  # dataset and its targets file, by the BOP toolkit's conventions; skipped without them.
  if(TARGET glassbench)
    add_test(NAME bop_python_reader
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_bop_reader.sh $<TARGET_FILE:glassbench>
                     ${PROJECT_BINARY_DIR}/bop_python_reader)
    set_tests_properties(bop_python_reader PROPERTIES LABELS e2e SKIP_RETURN_CODE 77)
    # glassbench's VSD against an independent numpy VSD on the real LM-O image with depth, on the
    # same Embree renderings of the eval models (vsd_dump writes them).
    add_executable(vsd_dump python/vsd_dump.cc)
    target_link_libraries(vsd_dump PRIVATE glassbench::scenarios nlohmann_json::nlohmann_json
                          glassbench_warnings)
    add_test(NAME vsd_python
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_vsd_check.sh $<TARGET_FILE:vsd_dump>
                     ${PROJECT_BINARY_DIR}/vsd_python
                     ${GLASSBENCH_SHARED_DIR}/data/real/lmo_bop_scene2_im3)
    set_tests_properties(vsd_python PROPERTIES LABELS e2e SKIP_RETURN_CODE 77)
    # The depth-completion metrics of `inspect` on the imported real ClearGrasp frames against numpy.
    add_test(NAME depth_completion_metrics_python
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_depth_metrics.sh $<TARGET_FILE:glassbench>
                     ${PROJECT_BINARY_DIR}/depth_metrics_python
                     ${GLASSBENCH_SHARED_DIR}/data/real/cleargrasp_real_val_d435)
    set_tests_properties(depth_completion_metrics_python PROPERTIES LABELS e2e SKIP_RETURN_CODE 77)
    # A full disk (a small tmpfs; skipped without root or where mounting is refused).
    add_test(NAME full_disk
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/full_disk_test.sh $<TARGET_FILE:glassbench>
                     ${PROJECT_SOURCE_DIR}/scenarios/suites/smoke.yaml ${PROJECT_BINARY_DIR}/full_disk)
    set_tests_properties(full_disk PROPERTIES LABELS e2e SKIP_RETURN_CODE 77)
    # The authors' implementation's protocol scripts (subset_dataset.py, authors_fig8.sh) with a
    # stand-in driver.
    add_test(NAME authors_scripts
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/authors_scripts_test.sh $<TARGET_FILE:glassbench>
                     ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/authors_scripts)
    set_tests_properties(authors_scripts PROPERTIES LABELS e2e)
    # glassbench's RGB light transport against Blender Cycles (docs/pathtrace.md), only where
    # blender is installed (optional: nothing else needs it).
    find_program(GLASSBENCH_BLENDER blender)
    if(GLASSBENCH_BLENDER)
      add_test(NAME pathtrace_check
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pathtrace_check.sh $<TARGET_FILE:glassbench>
                       ${PROJECT_BINARY_DIR}/pathtrace_check ${GLASSBENCH_BLENDER})
      set_tests_properties(pathtrace_check PROPERTIES LABELS pathtrace SKIP_RETURN_CODE 77 TIMEOUT 300)
    endif()
  endif()

  # The fuzz targets of every reader; ctest replays their corpora (label fuzz).
  add_subdirectory(fuzz)

  # The layer rules of DESIGN.md that links cannot enforce (scripts/check_layers.sh).
  add_test(NAME layer_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(layer_check PROPERTIES LABELS format)

  # One style for the whole tree: clang-format in check mode over every C++ file.
  find_program(GLASSBENCH_CLANG_FORMAT clang-format)
  if(GLASSBENCH_CLANG_FORMAT)
    add_test(NAME format_check
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/format.sh --check
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(format_check PROPERTIES LABELS format)
  endif()
endif()

if(GLASSBENCH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
