find_package(GTest REQUIRED)
include(GoogleTest)

# Each tests/<room>/<name>_test.cc is its own executable, linked against every room library.
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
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
  gtest_discover_tests(${target} TEST_PREFIX "${room}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
