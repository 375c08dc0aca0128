cmake_minimum_required(VERSION 3.20)
project(libclouds VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLOUDS_BUILD_APPS "Build cloudrender and noisebake" ON)
option(CLOUDS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CLOUDS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CLOUDS_BUILD_GPU_PORT "Build cloudgpu, the GLSL port run headless through EGL (needs libepoxy)" ON)
set(CLOUDS_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(CLOUDS_BUILD_PYTHON "Build the Python module libclouds (python/; needs nanobind in Python_EXECUTABLE's environment)" OFF)
option(CLOUDS_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; instruments the whole build)" OFF)
include(cmake/Fuzz.cmake)

if(CLOUDS_SANITIZE)
  # -O1: sanitizer builds are for finding bugs, and compile in half the time of -O3;
  # no recovery, so that any report fails its test.
  add_compile_options(-fsanitize=${CLOUDS_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  add_link_options(-fsanitize=${CLOUDS_SANITIZE})
  # One register per varying value (kernel/lanes_pumped.h) and no forced inlining in the
  # kernels: instrumented, the four-register AVX2 unit alone compiles for 12 minutes, and
  # the forced inlining doubles the library's build. The pumped lanes read and write exactly
  # the addresses of one register's lanes, and the Release suite checks their bits.
  add_compile_definitions(CLOUDS_SSE4_REGISTERS=1 CLOUDS_AVX2_REGISTERS=1 CLOUDS_AVX512_REGISTERS=1
                          CLOUDS_NO_FORCED_INLINE)
endif()

include(cmake/Dependencies.cmake)

add_subdirectory(libclouds)
if(CLOUDS_BUILD_APPS)
  add_subdirectory(apps/noisebake)
  add_subdirectory(apps/cloudrender)
  add_subdirectory(apps/cloudcheck)
  add_subdirectory(apps/cloudstitch)
  if(CLOUDS_HAVE_OPENVDB)
    add_subdirectory(apps/cloudvdb)
  endif()
  if(CLOUDS_BUILD_GPU_PORT)
    add_subdirectory(apps/cloudgpu)
  endif()
endif()
# (not in a sanitizer build: a plain Python cannot load an instrumented library)
if(CLOUDS_BUILD_PYTHON AND NOT CLOUDS_SANITIZE)
  add_subdirectory(python)
endif()
if(CLOUDS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CLOUDS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CLOUDS_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
