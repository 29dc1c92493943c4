find_package(GTest REQUIRED)
include(GoogleTest)

# Each tests/<room>/<name>_test.cc is its own executable, linked against every room library.
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
if(DECOBENCH_TEST_SOURCES)  # a chosen part (cmake/sanitize.cmake)
  set(test_sources "")
  foreach(pattern ${DECOBENCH_TEST_SOURCES})
    file(GLOB matched CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${pattern}")
    list(APPEND test_sources ${matched})
  endforeach()
endif()
# googletest's TempDir() is $TEST_TMPDIR: one folder per build tree, so that two test runs on one
# machine (two clones, two engineers) never share the fixed folder names the tests use.
set(test_tmp_dir "${CMAKE_BINARY_DIR}/test-tmp")
file(MAKE_DIRECTORY "${test_tmp_dir}")
foreach(source ${test_sources})
  get_filename_component(test_name ${source} NAME_WE)
  get_filename_component(room_dir ${source} DIRECTORY)
  get_filename_component(room ${room_dir} NAME)
  set(target ${room}_${test_name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE decobench_cli GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    DECOBENCH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DECOBENCH_CLI_PATH="$<TARGET_FILE:decobench>")
  add_dependencies(${target} decobench)
  decobench_sanitize_target(${target})
  gtest_discover_tests(${target} TEST_PREFIX "${room}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "TEST_TMPDIR=${test_tmp_dir}")
endforeach()

# The rvt2mini neural policy (scripts/python/rvt2mini): one ctest per unittest class of
# tests/python/test_rvt2mini.py (python.rvt2mini_train, _checkpoint, _dataset, _server, _eval).
foreach(case train:TrainTest checkpoint:CheckpointTest dataset:DatasetTest server:ServerTest
        eval:EvalTest)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 name)
  list(GET parts 1 class)
  add_test(NAME python.rvt2mini_${name}
           COMMAND /usr/bin/python3 -m unittest -v test_rvt2mini.${class}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.rvt2mini_${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "DECOBENCH_CLI=$<TARGET_FILE:decobench>;OMP_NUM_THREADS=1")
endforeach()
# Its geometry conventions, sample cache and offline evaluation (tests/python/test_rvt2mini_tools.py).
foreach(case geometry:GeometryTest cache:CacheTest offline:OfflineEvalTest)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 name)
  list(GET parts 1 class)
  add_test(NAME python.rvt2mini_${name}
           COMMAND /usr/bin/python3 -m unittest -v test_rvt2mini_tools.${class}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.rvt2mini_${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()

# The rooms' layering (scripts/check_layering.py): every include points to a room above it in the
# README's picture; the script's own cases, then the repository itself.
add_test(NAME layering.rooms
         COMMAND /usr/bin/python3 -m unittest -v test_check_layering
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/scripts)

# Sharded generation and evaluation on a real single-node Slurm (tests/slurm/slurm_test.sh; needs
# root, slurm-wlm, munge and hdf5-tools, and uses both cores of the cluster it starts). Not in a
# chosen part (the sanitizer's fast part: decoder tests only).
if(NOT DECOBENCH_TEST_SOURCES)
  add_test(NAME slurm.shards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh)
  set_tests_properties(slurm.shards PROPERTIES TIMEOUT 300 PROCESSORS 2
    ENVIRONMENT "DECOBENCH_CLI=$<TARGET_FILE:decobench>")
endif()

# decobench export --format rlbench read back through stand-ins of RLBench's classes.
add_test(NAME python.rlbench_export COMMAND /usr/bin/python3 -m unittest -v test_rlbench_export
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python.rlbench_export PROPERTIES TIMEOUT 300
  ENVIRONMENT "DECOBENCH_CLI=$<TARGET_FILE:decobench>")
