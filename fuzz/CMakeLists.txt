# libFuzzer targets, one per decoder of outside input (scripts/fuzz.sh builds and runs them).
# Clang only. scripts/fuzz.sh instruments every compiled file with
# -fsanitize=fuzzer-no-link,address,undefined; each target compiles only the rooms or files of the
# decoder it fuzzes, so the fuzz build stays small.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DECOBENCH_FUZZ needs clang with libFuzzer: configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 "
                      "(Debian packages clang-14 libfuzzer-14-dev; see scripts/fuzz.sh)")
endif()

# fuzz_<name> from <name>_fuzzer.cc plus SOURCES (paths under src/) and LIBS.
function(decobench_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND "${CMAKE_SOURCE_DIR}/src/")
  add_executable(fuzz_${name} ${name}_fuzzer.cc ${ARG_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE
    "${CMAKE_SOURCE_DIR}/include" "${CMAKE_BINARY_DIR}/generated")
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

decobench_fuzzer(remote_codec SOURCES policy/remote_codec.cc render/camera_frame.cc
                 LIBS decobench_sim msgpackc-cxx)
decobench_fuzzer(websocket SOURCES policy/remote_websocket.cc
                 LIBS Boost::headers fmt::fmt Threads::Threads)
decobench_fuzzer(task_yaml LIBS decobench_task)
decobench_fuzzer(episode_log SOURCES eval/results.cc eval/chart.cc eval/table_format.cc
                 provenance/atomic_file.cc
                 LIBS decobench_sim nlohmann_json::nlohmann_json)
decobench_fuzzer(learned_model SOURCES learn/model.cc learn/features.cc render/camera_frame.cc
                 policy/instruction_tokens.cc
                 LIBS decobench_sim nlohmann_json::nlohmann_json)
decobench_fuzzer(dataset_reader LIBS decobench_dataset)
