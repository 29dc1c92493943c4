cmake_minimum_required(VERSION 3.22)
project(decobench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

option(DECOBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DECOBENCH_BUILD_BENCH "Build the benchmark programs" ON)
option(DECOBENCH_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
include(cmake/sanitize.cmake)  # DECOBENCH_SANITIZE and its fast part (scripts/sanitize.sh)

# Every dependency comes from a Debian 12 package (scripts/setup.sh installs them).
find_package(mujoco REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Paths baked into the binaries so that the CLI and tests find the shipped assets and tasks.
set(DECOBENCH_ASSET_DIR "${CMAKE_SOURCE_DIR}/assets")
set(DECOBENCH_TASK_DIR "${CMAKE_SOURCE_DIR}/tasks")
configure_file(include/decobench/config.h.in "${CMAKE_BINARY_DIR}/generated/decobench/config.h")

# One static library per room (src/<room>), each globbing its own sources.
function(decobench_room name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  decobench_room_is_prebuilt(${name} prebuilt)
  if(prebuilt)  # a sanitizer fast part links it from a Release tree (cmake/sanitize.cmake)
    decobench_import_room(${name} DEPS ${ARG_DEPS})
    return()
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/${name}/*.cc")
  if(sources)
    add_library(decobench_${name} STATIC ${sources})
    set(scope PUBLIC)
  else()  # a room whose sources are still to come
    add_library(decobench_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(decobench_${name} ${scope}
    "${CMAKE_SOURCE_DIR}/include" "${CMAKE_BINARY_DIR}/generated")
  target_link_libraries(decobench_${name} ${scope} ${ARG_DEPS})
  if(sources)
    decobench_sanitize_room(${name})
  endif()
endfunction()

decobench_room(sim DEPS mujoco::mujoco Eigen3::Eigen fmt::fmt)
# Provenance: content hashes (OpenSSL's SHA-256), the code version computed at build time from
# every source file that goes into the binary, output-folder locks (docs/provenance.md).
find_package(OpenSSL REQUIRED)
file(GLOB_RECURSE decobench_versioned_sources CONFIGURE_DEPENDS
  "${CMAKE_SOURCE_DIR}/src/*" "${CMAKE_SOURCE_DIR}/include/*" "${CMAKE_SOURCE_DIR}/assets/*"
  "${CMAKE_SOURCE_DIR}/cmake/*")
set(decobench_code_version_cc "${CMAKE_BINARY_DIR}/generated/code_version.cc")
add_custom_command(OUTPUT "${decobench_code_version_cc}"
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${decobench_code_version_cc}
          "-DBUILD_INFO=${CMAKE_BUILD_TYPE} build, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P "${CMAKE_SOURCE_DIR}/cmake/code_version.cmake"
  DEPENDS ${decobench_versioned_sources} "${CMAKE_SOURCE_DIR}/CMakeLists.txt"
  COMMENT "Computing the code version (hash of the sources)")
decobench_room(provenance DEPS OpenSSL::Crypto nlohmann_json::nlohmann_json fmt::fmt)
decobench_room_is_prebuilt(provenance decobench_provenance_prebuilt)
if(NOT decobench_provenance_prebuilt)  # a prebuilt library already holds its code version
  target_sources(decobench_provenance PRIVATE "${decobench_code_version_cc}")
endif()
# Forked worker processes for generation and evaluation.
decobench_room(parallel DEPS fmt::fmt)
decobench_room(render DEPS decobench_sim PkgConfig::OSMESA PNG::PNG)
decobench_room(robot DEPS decobench_sim)
decobench_room(task DEPS decobench_sim yaml-cpp)
add_library(decobench_ompl INTERFACE)  # OMPL 1.5 ships variables, not a target
target_include_directories(decobench_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(decobench_ompl INTERFACE ${OMPL_LIBRARIES})
decobench_room(motion DEPS decobench_robot fcl decobench_ompl)
find_package(ZLIB REQUIRED)
pkg_check_modules(HDF5_C REQUIRED IMPORTED_TARGET hdf5)  # Debian's serial HDF5 (C API)
decobench_room(dataset DEPS decobench_sim decobench_provenance PkgConfig::HDF5_C nlohmann_json::nlohmann_json ZLIB::ZLIB)
decobench_room(demo DEPS decobench_motion decobench_render decobench_dataset decobench_task)
# Decomposition reads datasets and validates segments on the recorded simulator state.
decobench_room(decompose DEPS decobench_demo decobench_dataset decobench_task)
# Policies (oracle, remote, learned) behind one interface; the evaluator runs them with or
# without DeCo, and DeCo perceives their observations (a policy never knows it is composed).
# The remote policy's codec uses Debian's header-only msgpack-cxx (target msgpackc-cxx).
find_package(msgpack CONFIG REQUIRED)
# Its WebSocket client is Boost.Beast (header-only, with Boost.Asio).
find_package(Boost 1.74 REQUIRED)
# The oracle runs its scripted skill on a thread of its own, in turn with the evaluator.
decobench_room(policy DEPS decobench_demo decobench_render decobench_task decobench_dataset msgpackc-cxx Boost::headers Threads::Threads)
# DeCo at inference: planner backends, scheduler/monitor, spatially-aware chaining.
# The VLM planner backend talks HTTP (libcurl) and JSON.
find_package(CURL REQUIRED)
decobench_room(deco DEPS decobench_policy decobench_motion decobench_render decobench_task CURL::libcurl nlohmann_json::nlohmann_json)
# The learned reference policy: segmented point clouds → object-centric keyframes.
decobench_room(learn DEPS decobench_policy decobench_dataset decobench_render decobench_sim nlohmann_json::nlohmann_json)
decobench_room(eval DEPS decobench_provenance decobench_parallel decobench_learn decobench_decompose decobench_policy decobench_deco decobench_demo decobench_task nlohmann_json::nlohmann_json)
# Export of the datasets into other layouts (RLBench's folders: pickles written in C++, PNGs).
decobench_room(export DEPS decobench_dataset decobench_task PNG::PNG fmt::fmt Eigen3::Eigen)
decobench_room(cli DEPS decobench_export decobench_provenance decobench_parallel decobench_eval decobench_learn decobench_policy decobench_decompose decobench_deco decobench_demo decobench_motion decobench_render decobench_dataset decobench_task CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(decobench src/cli_main/main.cc)
target_link_libraries(decobench PRIVATE decobench_cli)

if(DECOBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DECOBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DECOBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()
