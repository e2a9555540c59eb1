cmake_minimum_required(VERSION 3.16)
project(vpbench VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: vpbench is a benchmark, a Debug default would mislead.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Unity builds: each target's sources are compiled in batches, so that the
# heavy headers (nlohmann/json, gtest, fmt, Eigen) are parsed once a batch
# rather than once a file (docs/performance.md, "Clean Release build").
# -DVPBENCH_UNITY=OFF compiles file by file, for short edit-compile loops.
option(VPBENCH_UNITY "Compile each target's sources in batches of VPBENCH_UNITY_BATCH" ON)
set(VPBENCH_UNITY_BATCH 6 CACHE STRING "Sources per unity batch")
if(VPBENCH_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${VPBENCH_UNITY_BATCH})
endif()
option(VPBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VPBENCH_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ON)
option(VPBENCH_FUZZ "Build the libFuzzer targets (clang; tests/fuzz/run.sh)" OFF)
if(VPBENCH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VPBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# The commit the binary was built from, recorded in every result for
# provenance: regenerated at each build (cmake/version.cmake).
add_custom_target(vpbench_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/vpbench_version.hpp
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/vpbench_version.hpp
  COMMENT "vpbench version stamp")

# Warnings of every vpbench library and the binary. Designated initializers
# name only the fields that differ from their defaults, so GCC's
# missing-field-initializers warning (part of -Wextra) is off.
set(VPBENCH_WARNINGS -Wall -Wextra -Wno-missing-field-initializers)

add_subdirectory(src)
add_subdirectory(solvers)
add_subdirectory(src/campaign)
add_subdirectory(src/tours)
add_subdirectory(src/explore)
add_subdirectory(src/cli)

enable_testing()
add_subdirectory(tests)
if(VPBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(VPBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
