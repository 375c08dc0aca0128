# One test binary per area; each area's sources are the files in its folder.
include(GoogleTest)
function(clouds_test_area area)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(clouds_tests_${area} ${_src})
  target_include_directories(clouds_tests_${area} PRIVATE ${PROJECT_SOURCE_DIR}/libclouds/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(clouds_tests_${area} PRIVATE -ffp-contract=off)
  target_link_libraries(clouds_tests_${area} PRIVATE clouds GTest::gtest GTest::gtest_main glm::glm xsimd nlohmann_json::nlohmann_json)
  target_compile_definitions(clouds_tests_${area} PRIVATE
    CLOUDS_SEED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/seed-assets"
    CLOUDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CLOUDS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  foreach(_app cloudrender noisebake cloudcheck cloudstitch cloudvdb)
    if(TARGET ${_app})
      string(TOUPPER ${_app} _APP)
      target_compile_definitions(clouds_tests_${area} PRIVATE CLOUDS_${_APP}="$<TARGET_FILE:${_app}>")
      add_dependencies(clouds_tests_${area} ${_app})
    endif()
  endforeach()
  # the tests' texture cache is the build's, never the user's
  gtest_discover_tests(clouds_tests_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area}
    ENVIRONMENT CLOUDS_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache)
endfunction()

foreach(area model noise io render terrain check query)
  clouds_test_area(${area})
endforeach()
add_subdirectory(docs)  # links and wording of the documents (tests/docs/CMakeLists.txt)
# The EXR tests read headers with OpenEXR itself, not only through libclouds' reader.
target_link_libraries(clouds_tests_io PRIVATE OpenEXR::OpenEXR)
target_link_libraries(clouds_tests_query PRIVATE OpenEXR::OpenEXR)
target_link_libraries(clouds_tests_render PRIVATE OpenEXR::OpenEXR)  # (cloudrender's sky domes: cli_test.cpp)
# The VDB export read back with OpenVDB itself, and opened by its own tools (vdb_print).
if(CLOUDS_HAVE_OPENVDB)
  clouds_test_area(vdb)
  target_link_libraries(clouds_tests_vdb PRIVATE clouds_vdb clouds_openvdb)
endif()

# The GLSL port on this machine's GL (llvmpipe in CI) against cloudcheck (tests/gpu/port_suite_test.cpp).
if(TARGET cloudgpu_port)
  clouds_test_area(gpu)
  target_link_libraries(clouds_tests_gpu PRIVATE cloudgpu_port OpenEXR::OpenEXR)
endif()

# find_package(libclouds) from an installed tree, as an offline tool would (not in a
# sanitizer build: the plain consumer cannot load an instrumented library).
if(NOT CLOUDS_SANITIZE)
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer-work)
set_tests_properties(consumer.find_package PROPERTIES LABELS consumer TIMEOUT 300)
# the same program built with pkg-config's flags alone, as a Makefile or Meson project would
add_test(NAME consumer.pkg_config
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/pkg_config.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer-pkg-config)
set_tests_properties(consumer.pkg_config PROPERTIES LABELS consumer TIMEOUT 300)
endif()

# The Python module (python/): pytest against the C++ library, and its wheel used from outside.
if(CLOUDS_BUILD_PYTHON AND NOT CLOUDS_SANITIZE)
  add_subdirectory(python)
endif()

# The faults a render farm has, on cloudrender's output (killed, concurrent, unwritable, full
# disk; tests/farm/fault_test.cpp). Then tools/cloudfarm (docs/FARM.md): its plan, scripts and
# resubmission with stand-ins for Slurm's commands, and the same on a real one-node Slurm that
# the test starts and stops itself (exit 77, a skip, where Slurm or munge cannot be installed or
# started here).
clouds_test_area(farm)
find_package(Python3 COMPONENTS Interpreter)
if(TARGET cloudrender AND TARGET cloudcheck AND Python3_Interpreter_FOUND)
  add_test(NAME farm.cloudfarm
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/farm/cloudfarm_test.py $<TARGET_FILE:cloudrender>)
  set(_stitch "")
  if(TARGET cloudstitch)
    set(_stitch $<TARGET_FILE:cloudstitch>)
  endif()
  set_tests_properties(farm.cloudfarm PROPERTIES LABELS farm TIMEOUT 120
    ENVIRONMENT CLOUDS_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache)
  # not in a sanitizer build: it tests the farm's plumbing, which the plain pass covers
  if(NOT CLOUDS_SANITIZE)
    add_test(NAME farm.slurm
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm/slurm_test.sh $<TARGET_FILE:cloudrender> $<TARGET_FILE:cloudcheck> ${_stitch})
    # TIMEOUT: the farm itself takes under 30 s and ends itself at 100 s; the rest is a first
    # run's apt-get install of the daemons
    # (the Slurm jobs inherit the environment, and with it the build's texture cache)
    set_tests_properties(farm.slurm PROPERTIES LABELS farm TIMEOUT 300 SKIP_RETURN_CODE 77
      ENVIRONMENT CLOUDS_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache)
  endif()
endif()

# The fuzz regressions (render/fuzz_regressions_test.cpp) call cloudrender's option parsers.
target_sources(clouds_tests_render PRIVATE ${PROJECT_SOURCE_DIR}/apps/cloudrender/frame_range.cpp ${PROJECT_SOURCE_DIR}/apps/cloudrender/crop_box.cpp)
target_include_directories(clouds_tests_render PRIVATE ${PROJECT_SOURCE_DIR}/apps/cloudrender)
