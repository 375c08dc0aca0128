# The fuzz build (CLOUDS_BUILD_FUZZ, tests/fuzz, docs/FUZZING.md): libFuzzer needs clang, and
# every library the targets reach is built with AddressSanitizer and UndefinedBehaviorSanitizer
# and with libFuzzer's coverage instrumentation (fuzzer-no-link: the counters without
# libFuzzer's main, which only the targets link). The sanitizer settings of CLOUDS_SANITIZE
# (no recovery, -O1, one register per varying value) apply as they do there.
if(CLOUDS_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CLOUDS_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(CLOUDS_SANITIZE)
    message(FATAL_ERROR "CLOUDS_BUILD_FUZZ brings its own sanitizers: leave CLOUDS_SANITIZE empty")
  endif()
  set(CLOUDS_SANITIZE "fuzzer-no-link,address,undefined")
endif()
