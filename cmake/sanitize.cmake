# AddressSanitizer + UndefinedBehaviorSanitizer builds (driven by scripts/sanitize.sh).
#
#   -DDECOBENCH_SANITIZE=ON                  every room, test and program instrumented (--all)
#   -DDECOBENCH_SANITIZE_ROOMS="task;..."    only these rooms (and the tests) instrumented
#   -DDECOBENCH_PREBUILT_DIR=<Release tree>  with a room list: the other rooms are linked from
#                                            that tree's libraries instead of being compiled
#   -DDECOBENCH_TEST_SOURCES="task/*_test.cc;..."  only these tests (globs under tests/)
#
# Mixing instrumented and plain objects is sound with GCC's libstdc++ (no container
# annotations by default): the plain code is simply not checked.
option(DECOBENCH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
set(DECOBENCH_SANITIZE_ROOMS "" CACHE STRING "Rooms to instrument (empty: all)")
set(DECOBENCH_PREBUILT_DIR "" CACHE PATH "Release tree whose libraries the other rooms link")
set(DECOBENCH_TEST_SOURCES "" CACHE STRING "Test sources to build, globs under tests/ (empty: all)")

# EIGEN_MALLOC_ALREADY_ALIGNED: under ASan Eigen switches to its own aligned allocator, so memory
# that an uninstrumented (prebuilt Release) room allocates with malloc would be freed by Eigen's
# handmade_aligned_free in an instrumented one; glibc's malloc is 16-byte aligned already.
set(DECOBENCH_SANITIZE_FLAGS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
    -DEIGEN_MALLOC_ALREADY_ALIGNED=1)

if(DECOBENCH_SANITIZE)
  add_link_options(-fsanitize=address,undefined)
  if(NOT DECOBENCH_SANITIZE_ROOMS)
    add_compile_options(${DECOBENCH_SANITIZE_FLAGS})
  endif()
endif()

# Instruments one target when only some rooms are (with all rooms the flags are global).
function(decobench_sanitize_target target)
  if(DECOBENCH_SANITIZE AND DECOBENCH_SANITIZE_ROOMS)
    target_compile_options(${target} PRIVATE ${DECOBENCH_SANITIZE_FLAGS})
  endif()
endfunction()

function(decobench_sanitize_room name)
  if(DECOBENCH_SANITIZE AND name IN_LIST DECOBENCH_SANITIZE_ROOMS)
    decobench_sanitize_target(decobench_${name})
  endif()
endfunction()

# Sets `out` to whether room `name` is linked from DECOBENCH_PREBUILT_DIR.
function(decobench_room_is_prebuilt name out)
  set(result FALSE)
  if(DECOBENCH_SANITIZE AND DECOBENCH_SANITIZE_ROOMS AND DECOBENCH_PREBUILT_DIR
     AND NOT name IN_LIST DECOBENCH_SANITIZE_ROOMS)
    set(result TRUE)
  endif()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# The room's library as an imported target with the same interface as decobench_room's.
function(decobench_import_room name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(lib "${DECOBENCH_PREBUILT_DIR}/libdecobench_${name}.a")
  if(NOT EXISTS "${lib}")
    message(FATAL_ERROR "DECOBENCH_PREBUILT_DIR: ${lib} does not exist; build it first "
                        "(cmake --build ${DECOBENCH_PREBUILT_DIR} --target decobench_${name})")
  endif()
  add_library(decobench_${name} STATIC IMPORTED GLOBAL)
  set_target_properties(decobench_${name} PROPERTIES IMPORTED_LOCATION "${lib}")
  target_include_directories(decobench_${name} INTERFACE
    "${CMAKE_SOURCE_DIR}/include" "${CMAKE_BINARY_DIR}/generated")
  target_link_libraries(decobench_${name} INTERFACE ${ARG_DEPS})
endfunction()
